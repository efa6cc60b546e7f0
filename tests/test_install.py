"""A plain (non-editable) wheel carries schemas/, embodiments/ and tasks/ and works from any directory."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_ships_data_and_validates_from_elsewhere(tmp_path: Path) -> None:
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(wheels), str(ROOT)], check=True, capture_output=True)
    (wheel,) = wheels.glob("mpc-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for expected in ("mpc/_data/schemas/asm.schema.json", "mpc/_data/embodiments/melfa.yaml",
                     "mpc/_data/embodiments/models/melfa.urdf", "mpc/_data/tasks/grasp_and_lift.xml"):
        assert expected in names
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site),
                    str(wheel)], check=True, capture_output=True)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    script = (
        "import mpc, mpc.resources as r; from mpc.cli import main; "
        f"assert str(r.data_dir('schemas')).startswith({str(site)!r}), r.data_dir('schemas'); "
        "raise SystemExit(main(['validate', str(r.data_dir('tasks') / 'pick_and_place.xml')]))"
    )
    out = subprocess.run([sys.executable, "-c", script], cwd=elsewhere, env=env, capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "pick_and_place.xml: ok" in out.stdout
    bundle = subprocess.run(
        [sys.executable, "-c", "from mpc.cli import main; import mpc.resources as r; raise SystemExit(main("
         "['compile', str(r.data_dir('tasks') / 'grasp_and_lift.xml'), '--target', 'melfa']))"],
        cwd=elsewhere, env=env, capture_output=True, text=True, check=False)
    assert bundle.returncode == 0, bundle.stdout + bundle.stderr
    assert (elsewhere / "grasp_and_lift.melfa.bundle.json").exists()
