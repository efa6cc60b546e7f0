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
    small = {"format": "mpc-bundle", "version": "1.0"}  # MPC606: intact, but not a bundle's shape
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


if __name__ == "__main__":
    main()
