"""Bundles: the executable FSM as plain data (schemas/bundle.schema.json); build, write, read."""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import PurePath
from typing import TYPE_CHECKING, Any

from mpc import __version__
from mpc.diagnostics import (
    BAD_BUNDLE,
    BUNDLE_VERSION,
    NOT_A_BUNDLE,
    DiagnosticError,
    Span,
)

if TYPE_CHECKING:
    from mpc.asm.model import Asm
    from mpc.lower.embodiment import Embodiment

FORMAT = "mpc-bundle"
# The bundle format's version, MAJOR.MINOR (docs/DESIGN.md, "Bundle versions"): the major changes
# with the structure (a key renamed, removed or given another meaning), the minor with content a
# reader of this mpc needs that older bundles lack (1.1: controller parameters the factory now
# writes and the controllers require). This mpc reads its major at its minor or newer (a newer
# minor only adds; what this mpc cannot use, the schema check refuses, MPC604); an older minor
# is refused with "recompile", another major as not supported.
VERSION = "1.1"
MAJOR, MINOR = (int(v) for v in VERSION.split("."))
_VERSION = re.compile(r"\A([0-9]{1,6})\.([0-9]{1,6})\Z")


class BundleError(DiagnosticError):
    """A bundle that cannot be used: unreadable, not JSON, tampered with, or of another version."""


def canonical_json(data: Any) -> str:
    """The canonical JSON the integrity hash is taken of."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False)


def integrity(bundle: dict[str, Any]) -> str:
    """sha256 of the canonical JSON of everything in `bundle` but its "integrity"."""
    body = {k: v for k, v in bundle.items() if k != "integrity"}
    return hashlib.sha256(canonical_json(body).encode("utf-8")).hexdigest()


def build(asm: Asm, fsm: dict[str, Any], embodiment: Embodiment, source: bytes) -> dict[str, Any]:
    """The bundle for `fsm`, lowered from `asm` (read from the bytes `source`) for `embodiment`."""
    bundle: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "compiler": f"mpc {__version__}",
        "target": embodiment.name,
        "source": {"file": PurePath(asm.file).name, "sha256": hashlib.sha256(source).hexdigest()},
        "embodiment": {"name": embodiment.name, "sha256": embodiment.sha256,
                       "description": _plain(embodiment.data)},
        "asm": _plain(asm.to_data()),
        "fsm": fsm,
    }
    try:
        bundle["integrity"] = integrity(bundle)
    except UnicodeEncodeError:  # a source file name that is not UTF-8 (in its spans): %NN
        from mpc.diagnostics import valid_data

        bundle = valid_data(bundle)
        bundle["integrity"] = integrity(bundle)
    return bundle


def _plain(data: Any) -> Any:
    """`data` as JSON would give it back (tuples to lists), so a read bundle equals a built one."""
    return json.loads(canonical_json(data))


def dumps(bundle: dict[str, Any]) -> str:
    """The bundle's text: keys sorted, 2-space indent, trailing newline; deterministic.

    orjson writes the same bytes as `json.dumps(sort_keys=True, indent=2, ensure_ascii=False)`
    (tests/test_bundle.py checks it) but in native code: Python's json falls back to its pure
    Python encoder whenever it indents, which made writing a 100,000-state bundle take 27 s.
    """
    import orjson

    return orjson.dumps(bundle, option=orjson.OPT_INDENT_2 | orjson.OPT_SORT_KEYS).decode() + "\n"


# Content, not the suffix, tells a bundle: a JSON object whose first key is a quoted string other
# than "statemachine" (mpc writes "asm" first). A YAML ASM in flow style (`{statemachine: ...}`,
# even `{"statemachine": ...}`) is not a bundle.
_FIRST_KEY = re.compile(rb'\A(?:\xef\xbb\xbf)?\s*\{\s*"([^"\\]{0,64})"')


def looks_like_bundle(raw: bytes) -> bool:
    """Whether `raw` should be read as a bundle (JSON) rather than as an ASM (XML or YAML)."""
    first = _FIRST_KEY.match(raw)
    return first is not None and first.group(1) != b"statemachine"


def read(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and verify a bundle: DiagnosticError when it cannot be read as strict JSON
    (mpc.strictload: size limit, UTF-8, duplicate keys, depth, NaN), BundleError when it is not
    an intact bundle of a version this mpc reads."""
    from mpc.strictload import MAX_BUNDLE_BYTES, read_bounded

    return parse(read_bounded(path, MAX_BUNDLE_BYTES, "bundle"), str(path))


def parse(raw: bytes, name: str = "<bundle>") -> dict[str, Any]:
    """Parse and verify bundle bytes (read once: a pipe cannot be read again); see `read`."""
    from mpc.strictload import load_json

    data = load_json(raw, name).data
    verify(data, name, raw)
    return data


def loads(text: str, name: str = "<bundle>") -> dict[str, Any]:
    """Parse and verify bundle text; see `read`."""
    return parse(text.encode("utf-8"), name)


def verify(data: Any, name: str = "<bundle>", raw: bytes | None = None) -> None:
    """Raise BundleError unless `data` is an intact bundle of a version this mpc reads (with
    `raw`, the bytes it was read from, a problem at a path is placed at its line:col)."""
    whole = Span.of_file(name)
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise BundleError.of(NOT_A_BUNDLE, f"not an mpc bundle (no \"format\": \"{FORMAT}\")",
                             whole, "compile a task with `mpc compile` to get a bundle")
    _check_version(data.get("version"), whole)
    if data.get("integrity") != integrity(data):
        raise BundleError.of(BAD_BUNDLE, "integrity check failed: the bundle was modified or "
                             "truncated after it was written", whole, "recompile it")
    from mpc import bundle_semantics  # the FSM's graph, then the schema's types and ranges

    problems = bundle_semantics.problems(data, name, raw)
    if problems:
        raise BundleError(problems)


def _check_version(version: Any, whole: Span) -> None:
    """BundleError (MPC603) unless `version` is this mpc's major at its minor or newer: an
    older minor was compiled by an older mpc and lacks what this one needs (recompile it);
    another major is a format this mpc does not know."""
    found = _VERSION.match(version) if isinstance(version, str) else None
    if found and int(found.group(1)) == MAJOR and int(found.group(2)) >= MINOR:
        return
    if found and int(found.group(1)) == MAJOR and int(found.group(2)) < MINOR:
        raise BundleError.of(BUNDLE_VERSION, f"compiled by an older mpc (format {version}); "
                             "recompile the task with `mpc compile`", whole,
                             f"this mpc runs format {VERSION}: `mpc compile TASK --target NAME "
                             "-o BUNDLE` writes one")
    raise BundleError.of(BUNDLE_VERSION, f"bundle format {version!r} is not supported; this mpc "
                         f"reads format {MAJOR}.x from {VERSION} on", whole,
                         "recompile the task with this mpc (`mpc compile`), or use the mpc that "
                         "compiled it")


def write(path: str | os.PathLike[str], bundle: dict[str, Any]) -> None:
    """Write a bundle by the output rule of mpc.fileio (a failed write leaves the old file)."""
    from mpc.fileio import write_atomic

    write_atomic(path, dumps(bundle))
