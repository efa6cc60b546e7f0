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


def dump(name: str, data: object) -> None:
    (HERE / name).write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")


def main() -> None:
    melfa = yaml.safe_load((ROOT / "embodiments" / "melfa.yaml").read_text(encoding="utf-8"))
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
    small = {"format": "mpc-bundle", "version": "1.0"}  # MPC606: intact, but not a bundle's shape
    small["integrity"] = bundle.integrity(small)
    (HERE / "schema.bundle.json").write_text(json.dumps(small) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
