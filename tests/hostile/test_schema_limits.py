"""Input surface: oversized lists in scenes and bundles are refused at once with a short message
(jsonschema repeats the whole value in its messages and checks every item first)."""

from __future__ import annotations

import copy
import json
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from support import compiled

from mpc import bundle as bundles
from mpc.cli import main

ROOT = Path(__file__).resolve().parents[2]
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


def _bundle() -> dict[str, Any]:
    return compiled("grasp_and_lift.xml", "melfa")


def test_a_scene_with_5000_objects_gets_one_short_diagnostic(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    objects = [{"name": f"b{i}", "shape": "box", "size": [0.05, 0.05, 0.05],
                "position": [0.1 * (i % 70), 0.1 * (i // 70), 0.025]} for i in range(5000)]
    path = tmp_path / "many.yaml"
    path.write_text(yaml.safe_dump({"objects": objects}), encoding="utf-8")
    assert main(["run", FIG2, "-t", "melfa", "--scene", str(path)]) == 2
    err = capsys.readouterr().err
    (line,) = [x for x in err.splitlines() if "MPC701" in x]
    assert line.endswith("error[MPC701] objects: 5,000 items, but at most 200 are allowed"), line
    assert len(err.split("MPC701")[1]) < 300  # it was 1.4 MB: the whole list


def test_a_resealed_bundle_with_200000_waypoints_is_refused_at_once(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = copy.deepcopy(_bundle())
    point = data["fsm"]["states"][0]["params"]["waypoints"][0]
    data["fsm"]["states"][0]["params"]["waypoints"] = [point] * 200_000
    data["integrity"] = bundles.integrity(data)
    path = tmp_path / "long.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    # CPU time, not wall time: the bound is about the work done, and a loaded machine (the
    # suite under -n 2 beside a campaign) stretched the wall clock to 29 s
    start = time.process_time()
    assert main(["render", str(path), "-o", str(tmp_path / "x.dot")]) == 1
    assert time.process_time() - start < 20  # the schema alone took minutes
    err = capsys.readouterr().err
    assert "error[MPC604] does not match schemas/bundle.schema.json at fsm/states/0/params/" \
           "waypoints: 200,000 waypoints, but at most 1,000 are allowed" in err, err


def test_a_camera_slower_than_a_gif_can_store_is_refused(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "slow.yaml"
    path.write_text("camera: {fps: 0.001}\n", encoding="utf-8")
    code = main(["run", FIG2, "-t", "melfa", "--scene", str(path), "--max-time", "1",
                 "--record", str(tmp_path / "r.gif")])
    assert code == 2
    assert "error[MPC701] camera/fps: 0.001 is less than the minimum of 0.01" in \
        capsys.readouterr().err
