"""Bundles: round trip, byte-identical output, tampering, truncation, versions, atomic writes."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from mpc import bundle
from mpc.asm.model import Asm, SpanTable
from mpc.diagnostics import DiagnosticError
from mpc.fileio import write_atomic
from mpc.lower import compile_asm, list_embodiments

DATA = {
    "name": "lift",
    "initial": "approach",
    "environment": {"objects": [{"name": "box", "shape": "box", "size": [0.05, 0.05, 0.1],
                                 "position": [0.2, 0.6, 0.05], "approach": [0, 0, -1]}]},
    "states": [
        {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open"},
        {"name": "grasp_it", "type": "grasp", "hand_shape": "parallel"},
        {"name": "lift", "type": "transport", "movement": "guarded",
         "path": [{"position": [0.2, 0.6, 0.25]}]},
        {"name": "done", "type": "success"},
        {"name": "failed", "type": "failure"},
    ],
    "transitions": [
        {"origin": "approach", "destination": "grasp_it", "events": [{"type": "success"}]},
        {"origin": "grasp_it", "destination": "lift",
         "events": [{"type": "success"}, {"type": "grasp_stable"}]},
        {"origin": "lift", "destination": "done", "events": [{"type": "success"}]},
        {"origin": "lift", "destination": "failed", "events": [{"type": "grasp_lost"}]},
    ],
}
SOURCE = json.dumps(DATA).encode()


def compiled(target: str = "melfa", file: str = "/some/where/lift.yaml") -> dict[str, Any]:
    bun, diags = compile_asm(Asm.from_data(DATA, SpanTable(file)), target, SOURCE)
    assert bun is not None, diags
    return bun


def test_bundle_header() -> None:
    bun = compiled()
    assert bun["format"] == "mpc-bundle" and bun["version"] == "1.1"
    assert bun["compiler"].startswith("mpc ")
    assert bun["target"] == "melfa" and bun["embodiment"]["name"] == "melfa"
    assert bun["source"]["file"] == "lift.yaml"  # basename only
    assert len(bun["source"]["sha256"]) == 64 and len(bun["embodiment"]["sha256"]) == 64
    assert bun["asm"]["states"][0]["name"] == "approach"
    assert bun["integrity"] == bundle.integrity(bun)
    assert {s["span"]["file"] for s in bun["fsm"]["states"]} == {"lift.yaml"}


def test_round_trip(tmp_path: Path) -> None:
    bun = compiled()
    path = tmp_path / "lift.melfa.json"
    bundle.write(path, bun)
    assert bundle.read(path) == bun
    text = path.read_text()
    assert text.endswith("}\n") and text == bundle.dumps(json.loads(text))
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


def test_dumps_is_byte_identical() -> None:
    assert bundle.dumps(compiled()) == bundle.dumps(compiled(file="other/dir/lift.yaml"))
    assert "/some/where" not in bundle.dumps(compiled())


@pytest.mark.parametrize("target", list_embodiments())
def test_every_target_matches_the_schema(target: str) -> None:
    bundle.verify(json.loads(bundle.dumps(compiled(target))))


def test_tampered_bundle(tmp_path: Path) -> None:
    bun = compiled()
    bun["fsm"]["states"][0]["params"]["max_velocity"] = 9.0
    path = tmp_path / "b.json"
    path.write_text(bundle.dumps(bun))
    with pytest.raises(bundle.BundleError, match="integrity check failed"):
        bundle.read(path)


def test_truncated_bundle(tmp_path: Path) -> None:
    text = bundle.dumps(compiled())
    path = tmp_path / "b.json"
    path.write_text(text[: len(text) // 2])
    with pytest.raises(DiagnosticError, match="not valid JSON") as info:
        bundle.read(path)
    assert info.value.diagnostics[0].code.code == "MPC013"


def test_unknown_major_version(tmp_path: Path) -> None:
    bun = compiled()
    bun["version"] = "2.0"
    bun["integrity"] = bundle.integrity(bun)
    path = tmp_path / "b.json"
    path.write_text(bundle.dumps(bun))
    with pytest.raises(bundle.BundleError, match=r"format '2.0' is not supported"):
        bundle.read(path)


def test_older_minor_version_is_refused_with_recompile() -> None:
    bun = compiled()
    bun["version"] = "1.0"  # before the controller parameters 1.1 requires
    bun["integrity"] = bundle.integrity(bun)
    with pytest.raises(bundle.BundleError) as info:
        bundle.verify(bun)
    (diag,) = info.value.diagnostics
    assert diag.code.code == "MPC603"
    assert diag.message == "compiled by an older mpc (format 1.0); recompile the task with `mpc compile`"


@pytest.mark.parametrize("version", ["1", "1.x", "01.1.1", "", 1.1])
def test_malformed_versions_are_refused(version: Any) -> None:
    bun = compiled()
    bun["version"] = version
    with pytest.raises(bundle.BundleError, match="is not supported"):
        bundle.verify(bun)


def test_newer_minor_version_is_read() -> None:
    bun = compiled()
    bun["version"] = "1.7"
    bun["integrity"] = bundle.integrity(bun)
    bundle.verify(bun)


def test_schema_invalid_bundle() -> None:
    bun = compiled()
    del bun["fsm"]["states"][0]["params"]["waypoints"]
    bun["integrity"] = bundle.integrity(bun)
    with pytest.raises(bundle.BundleError, match=r"does not match schemas/bundle\.schema\.json"):
        bundle.verify(bun)


@pytest.mark.parametrize("text", ["[]", "{}", '{"format": "mpc-bundle"}', "null"])
def test_not_a_bundle(text: str) -> None:
    with pytest.raises((bundle.BundleError, DiagnosticError)):
        bundle.loads(text)


def test_unreadable(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError, match="cannot read") as info:
        bundle.read(tmp_path / "missing.json")
    assert info.value.diagnostics[0].code.code == "MPC007"


def test_failed_write_leaves_the_old_bundle(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "b.json"
    path.write_text("old\n")

    def broken_replace(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk full"):
        write_atomic(path, "new\n")
    assert path.read_text() == "old\n"
    assert list(tmp_path.iterdir()) == [path]


def test_dumps_matches_the_standard_library_byte_for_byte() -> None:
    import json
    from pathlib import Path

    golden = sorted((Path(__file__).parent / "golden" / "bundles").glob("*.json"))
    assert golden
    for path in golden:
        data = json.loads(path.read_text(encoding="utf-8"))
        expected = json.dumps(data, sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
        assert bundle.dumps(data) == expected, path.name


def test_every_parameter_a_controller_requires_is_in_the_bundle_schema() -> None:
    """A parameter the embodiment schema requires of an implementation (the factory writes it
    into every bundle) must be one the bundle schema allows: uji's `regrasp_shape` was added to
    the one and not the other, and every uji bundle read from a file was refused (MPC604)."""
    root = Path(bundle.__file__).resolve().parents[1] / "schemas"
    emb = json.loads((root / "embodiment.schema.json").read_text(encoding="utf-8"))["$defs"]
    bun = json.loads((root / "bundle.schema.json").read_text(encoding="utf-8"))["$defs"]
    for name, node in emb.items():
        if name.startswith("params_") and name in bun:
            missing = set(node.get("required", [])) - set(bun[name]["properties"])
            assert not missing, (name, sorted(missing))


@pytest.mark.parametrize("target", list_embodiments())
def test_a_compiled_bundle_is_read_back(target: str, tmp_path: Path) -> None:
    path = tmp_path / "b.json"
    bundle.write(path, compiled(target))
    bundle.read(path)  # the schema check, as `mpc run` does it
