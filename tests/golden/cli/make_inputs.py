"""Regenerate the derived inputs of the golden command lines (run from anywhere:
`python tests/golden/cli/make_inputs.py`) after a change to embodiments/melfa.yaml, the
shipped tasks or the bundle format; then `pytest tests/test_cli_golden.py --update-golden`."""

from __future__ import annotations

import copy
import json
import shutil
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT))

from mpc import bundle  # noqa: E402
from mpc.lower.embodiment import description  # noqa: E402


def dump(name: str, data: object) -> None:
    (HERE / name).write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")


def main() -> None:
    melfa = description("melfa")
    # a user's description names its model relative to itself: the copies below use this copy
    (HERE / "models").mkdir(exist_ok=True)
    shutil.copy(ROOT / "embodiments" / melfa["model"]["urdf"], HERE / melfa["model"]["urdf"])
    weak = copy.deepcopy(melfa)  # no tactile pads (MPC302), no grasp_lost detector (MPC308)
    weak["name"] = "weak"
    del weak["sensors"]["tactile"]
    for finger in weak["hand"].get("fingers", {}).values():
        finger.pop("pad", None)
    weak["events"]["grasp_lost"] = None
    dump("weak.yaml", weak)
    bad = copy.deepcopy(melfa)  # MPC307
    bad["workspace"] = {"min": [0, 0], "max": [1, 1, 1]}
    dump("bad_schema.yaml", bad)
    bad = copy.deepcopy(melfa)  # MPC310
    bad["primitives"]["grasp"]["controller"] = "gripper"
    dump("bad_reference.yaml", bad)
    panda = (ROOT / "embodiments" / "models" / "panda.urdf").read_text(encoding="utf-8")
    start = panda.index("<inertial>", panda.index('<link name="panda_leftfinger">'))
    end = panda.index("</inertial>", start) + len("</inertial>")
    light = panda[:start] + panda[end:]  # MPC337: a finger without inertia
    (HERE / "models" / "panda_light.urdf").write_text(light, encoding="utf-8")
    _descriptions()
    shutil.copy(ROOT / "tasks" / "grasp_and_lift.xml", HERE / "task.xml")
    shutil.copy(ROOT / "tasks" / "grasp_and_lift.yaml", HERE / "task.yaml")
    shutil.copy(ROOT / "tests" / "golden" / "validate" / "graph_errors.xml", HERE / "invalid.xml")
    far = (ROOT / "tasks" / "grasp_and_lift.xml").read_text(encoding="utf-8")
    (HERE / "far.xml").write_text(far.replace("<position>0.2 0.6 0.25</position>",
                                              "<position>0.2 0.6 2.5</position>"), encoding="utf-8")
    good = json.loads((ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.melfa.json")
                      .read_text(encoding="utf-8"))
    (HERE / "good.bundle.json").write_text(bundle.dumps(good), encoding="utf-8")
    missing = copy.deepcopy(good)  # MPC804: intact, but its robot model is not there
    missing["embodiment"]["description"]["model"]["urdf"] = "models/missing.urdf"
    missing["integrity"] = bundle.integrity(missing)
    (HERE / "no_model.bundle.json").write_text(bundle.dumps(missing), encoding="utf-8")
    trust_inputs(melfa, good)
    small = {"format": "mpc-bundle", "version": bundle.VERSION}  # MPC606: intact, but not a bundle's shape
    small["integrity"] = bundle.integrity(small)
    (HERE / "schema.bundle.json").write_text(json.dumps(small) + "\n", encoding="utf-8")


def resealed(name: str, good: dict, edit: object) -> None:
    """A bundle the compiler never wrote: `good` changed by `edit`, its integrity recomputed."""
    data = copy.deepcopy(good)
    edit(data)  # type: ignore[operator]
    data["integrity"] = bundle.integrity(data)
    (HERE / name).write_text(bundle.dumps(data), encoding="utf-8")


def _timeout_into_success(b: dict) -> None:
    tr = b["fsm"]["transitions"][0]
    tr["destination"] = "success_end"
    tr["events"] = [{"event": "timeout", "span": tr["span"], "combine": "all", "detectors": [
        {"implementation": "timer", "params": {"duration": -1}, "negate": False}]}]


def trust_inputs(melfa: dict, good: dict) -> None:
    """Inputs of the cases of issue 10's trust and limits sections (MPC31x, 62x, 84x, 86x, 90x)."""
    (HERE / "models").mkdir(exist_ok=True)  # the model beside the descriptions made here
    shutil.copy(ROOT / "embodiments" / "models" / "melfa.urdf", HERE / "models" / "melfa.urdf")
    fsm = "fsm"
    resealed("sem_duplicate.bundle.json", good,
             lambda b: b[fsm]["states"].append(copy.deepcopy(b[fsm]["states"][1])))  # MPC621
    resealed("sem_unknown_state.bundle.json", good,
             lambda b: b[fsm]["transitions"][0].update(destination="nowhere"))  # MPC622
    resealed("sem_terminal_initial.bundle.json", good,
             lambda b: b[fsm].update(initial="success_end"))  # MPC623
    resealed("sem_no_events.bundle.json", good,
             lambda b: b[fsm]["transitions"][0].update(events=[]))  # MPC624
    resealed("sem_no_detectors.bundle.json", good,
             lambda b: b[fsm]["transitions"][1]["events"][0].update(detectors=[]))  # MPC625
    resealed("sem_timeout.bundle.json", good, _timeout_into_success)  # MPC626
    resealed("sem_target.bundle.json", good, lambda b: b.update(target="uji"))  # MPC627
    resealed("model_outside.bundle.json", good,
             lambda b: b["embodiment"]["description"]["model"].update(urdf="/etc/passwd"))  # MPC840
    resealed("model_sha.bundle.json", good,  # MPC804: the model is not the one compiled for
             lambda b: b["embodiment"]["description"]["model"].update(sha256="0" * 64))
    panda = json.loads((ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.panda.json")
                       .read_text(encoding="utf-8"))
    (HERE / "panda.bundle.json").write_text(bundle.dumps(panda), encoding="utf-8")
    for name, edit in (("emb_length.yaml", lambda d: d["arm"].update(home=[0.0, 0.1])),  # MPC310
                       ("emb_shipped_name.yaml", lambda d: d.update(name="uji")),  # MPC312
                       ("emb_hook.yaml", lambda d: d.update(lowering_hook="nohook")),  # MPC313
                       ("emb_model.yaml",  # MPC314
                        lambda d: d["model"].update(urdf="/etc/passwd"))):
        data = copy.deepcopy(melfa)
        data["name"] = "mine"
        edit(data)
        dump(name, data)
    trace = {"format": "mpc-trace", "visited": ["approach"], "transitions": [],
             "final_state": "approach", "bundle_sha256": good["integrity"]}
    (HERE / "melfa_trace.json").write_text(json.dumps(trace, indent=2) + "\n", encoding="utf-8")
    trace["visited"].append("teleport")  # MPC904
    (HERE / "teleport_trace.json").write_text(json.dumps(trace, indent=2) + "\n", encoding="utf-8")
    dump("scene_fps60.yaml", {"camera": {"fps": 60}})  # MPC861 at --max-time 120
    (HERE / "cache_file").mkdir(exist_ok=True)  # XDG_CACHE_HOME whose mpc is a file: MPC842
    (HERE / "cache_file" / "mpc").write_text("not a directory\n", encoding="utf-8")


def _edit(text: str, *pairs: tuple[str, str]) -> str:
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def _descriptions() -> None:
    """names.yaml (MPC331-334) and reach.yaml (MPC335-337, MPC339): `mpc embodiment init` of
    pybullet_data's Panda, then broken on purpose."""
    import re

    from mpc.lower.embodiment_init import init_description
    from mpc.sim.world.world import pybullet_data

    urdf = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
    text, data = init_description(urdf, "mypanda", HERE / "mypanda.yaml")
    home = [str(v) for v in data["arm"]["home"]]
    home[5] = "-1.0"  # panda_joint6: -0.0873 .. 3.8223
    names = _edit(text, ("name: mypanda", "name: names"),
                  ("panda_joint3, panda_joint4", "panda_joint3, panda_jiont4"),
                  ("wrist_ft: {joint: panda_hand_joint}", "wrist_ft: {joint: panda_joint6}"),
                  ("pads: [panda_leftfinger, panda_rightfinger]",
                   "pads: [panda_leftfinger, panda_rightfingr]"),
                  ("pad: panda_rightfinger", "pad: panda_rightfingr"))
    names = re.sub(r"  home: \[[^\]]*\]", "  home: [" + ", ".join(home) + "]", names, count=1)
    (HERE / "names.yaml").write_text(names, encoding="utf-8")
    reach = _edit(text, ("name: mypanda", "name: reach"),
                  ("model: {urdf: 'pybullet_data:franka_panda/panda.urdf'}",
                   "model: {urdf: models/panda_light.urdf}"),
                  ("wrist_ft: {joint: panda_hand_joint}", "wrist_ft: {joint: panda_ft_joint}"),
                  ("closed: [0.0, 0.0]", "closed: [0.04, 0.04]"))
    reach = re.sub(r"workspace:\n  min: \[[^\]]*\]\n  max: \[[^\]]*\]",
                   "workspace:\n  min: [-0.5, 0.2, 0.0]\n  max: [0.9, 1.5, 0.8]", reach, count=1)
    (HERE / "reach.yaml").write_text(reach, encoding="utf-8")


if __name__ == "__main__":
    main()
