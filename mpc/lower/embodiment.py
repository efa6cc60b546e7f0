"""Lowering: embodiment descriptions (embodiments/NAME.yaml), loaded, validated and queried."""

from __future__ import annotations

import copy
import hashlib
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from mpc import schema
from mpc.asm import vocabulary
from mpc.diagnostics import (
    BAD_EMBODIMENT,
    EMBODIMENT_REFERENCE,
    NO_FILE,
    UNKNOWN_TARGET,
    Code,
    Diagnostic,
    DiagnosticError,
    Severity,
    Span,
    did_you_mean,
)
from mpc.lower import embodiment_check, model_check
from mpc.resources import data_dir
from mpc.strictload import MAX_DESCRIPTION_BYTES, SpanTable, load_yaml, read_bounded, too_large

# Capabilities every embodiment has; the rest are the keys of its `sensors` section.
BASE_CAPABILITIES = vocabulary.BASE_CAPABILITIES
# The shapes a hand is assumed to have while its description lists no `hand.shapes`.
DEFAULT_SHAPES = vocabulary.HAND_KINDS


class EmbodimentError(DiagnosticError):
    """An embodiment that cannot be loaded; `diagnostics` says why."""


@dataclass(frozen=True)
class Embodiment:
    """A validated embodiment description: the YAML as data, its file and its hash."""

    name: str
    file: str  # as shown in diagnostics: embodiments/NAME.yaml or the path given
    data: Mapping[str, Any]
    sha256: str

    @cached_property
    def capabilities(self) -> frozenset[str]:
        return frozenset(BASE_CAPABILITIES) | frozenset(self.data.get("sensors") or {})

    @cached_property
    def shapes(self) -> tuple[str, ...]:
        hand = self.data["hand"]
        if hand.get("shapes"):
            return tuple(hand["shapes"])
        return DEFAULT_SHAPES[hand["kind"]]

    @property
    def fallbacks(self) -> Mapping[str, str]:
        return self.data["hand"].get("fallbacks") or {}

    def primitive(self, name: str) -> Mapping[str, Any] | None:
        return (self.data.get("primitives") or {}).get(name)

    def controller(self, name: str) -> Mapping[str, Any]:
        return self.data["controllers"][name]

    def event(self, name: str) -> Mapping[str, Any] | None:
        return (self.data.get("events") or {}).get(name)

    @property
    def mapped_primitives(self) -> list[str]:
        return [p for p, m in (self.data.get("primitives") or {}).items() if m]

    @property
    def workspace(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        ws = self.data["workspace"]
        return tuple(ws["min"]), tuple(ws["max"])

    def pads(self) -> list[str]:
        return list((self.data["sensors"].get("tactile") or {}).get("pads") or [])

    def finger_joints(self) -> list[str]:
        return list(self.data["hand"]["joints"])


def controller_params(target: str, controller: str,
                      overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Parameters to run a controller directly (tests, experiments, tools): the catalogue
    defaults of embodiment `target`'s controller `controller` (an entry name; else the first
    entry with that implementation), `overrides` over them. Bundles get theirs from the factory,
    which merges the same defaults with the state's parameters."""
    return {**controller_defaults(require(target), controller), **dict(overrides or {})}


def controller_defaults(embodiment: Embodiment, controller: str) -> dict[str, Any]:
    """The catalogue defaults of `embodiment`'s controller `controller` (an entry name; else
    the first entry with that implementation), a fresh dict; KeyError naming the catalogue."""
    catalogue = embodiment.data["controllers"]
    entry = catalogue.get(controller) or next(
        (e for e in catalogue.values() if e["implementation"] == controller), None)
    if entry is None:
        raise KeyError(f"{embodiment.name} has no controller {controller!r} (its catalogue has "
                       f"{', '.join(catalogue)})")
    return dict(entry["defaults"])


ENV = "MPC_EMBODIMENTS"  # more folders of descriptions, os.pathsep-separated


def embodiment_dirs() -> list[Path]:
    """Where descriptions are found, in order: the shipped folder, then each directory of
    MPC_EMBODIMENTS (`--embodiments DIR` adds to it)."""
    extra = [Path(p) for p in os.environ.get(ENV, "").split(os.pathsep) if p]
    return [data_dir("embodiments"), *extra]


def add_embodiment_dirs(dirs: list[str] | tuple[str, ...]) -> None:
    """Search `dirs` too, before the MPC_EMBODIMENTS already set (in the environment, so the
    worker processes of a campaign see them as well)."""
    if dirs:
        old = [p for p in os.environ.get(ENV, "").split(os.pathsep) if p]
        os.environ[ENV] = os.pathsep.join([*dirs, *old])


def _catalogue() -> dict[str, Path]:
    found: dict[str, Path] = {}
    for folder in embodiment_dirs():
        for path in sorted(folder.glob("*.yaml")) if folder.is_dir() else []:
            found.setdefault(path.stem, path)  # the shipped robot, or the first folder's, wins
    return found


def list_embodiments() -> list[str]:
    """The names of the embodiments (shipped and in the user's folders), sorted."""
    return sorted(_catalogue())


def load_embodiment(
    target: str, span: Span | None = None
) -> tuple[Embodiment | None, list[Diagnostic]]:
    """Load and validate the embodiment `target` (a shipped name or a path to a .yaml file)."""
    where = span or NO_FILE
    path, shown = _locate(target)
    if path is None:
        return None, [_unknown(target, where)]
    try:
        raw = read_bounded(path, MAX_DESCRIPTION_BYTES, "embodiment description")
    except DiagnosticError as err:
        return None, [_shown(d, str(path), shown) for d in err.diagnostics]
    return parse_embodiment(raw, shown, path)


def _shown(d: Diagnostic, file: str, shown: str) -> Diagnostic:
    """`d` with its file named as diagnostics show it (embodiments/NAME.yaml)."""
    if d.span.file != file:
        return d
    return Diagnostic(d.code, d.message, Span(shown, d.span.line, d.span.col), d.hint, d.notes)


def require(target: str) -> Embodiment:
    """The embodiment `target`, raising EmbodimentError when it cannot be loaded."""
    embodiment, diags = load_embodiment(target)
    if embodiment is None:
        raise EmbodimentError(diags)
    return embodiment


def description(target: str) -> dict[str, Any]:
    """The validated description of `target` as plain data (the YAML), a fresh copy the caller
    may change; raises EmbodimentError when it cannot be loaded. Simulations, experiments and
    tests load descriptions through this, never from the YAML files directly."""
    return copy.deepcopy(dict(require(target).data))


def parse_embodiment(raw: bytes, file: str,
                     source: Path | None = None) -> tuple[Embodiment | None, list[Diagnostic]]:
    """Validate description bytes: strict YAML (mpc.strictload), then the schema, then cross
    references, then the complete checks of mpc.lower.embodiment_check, then (with `source`,
    the file the bytes came from) the names and limits against the model
    (mpc.lower.model_check); each problem at the key it concerns. A user's description (not a
    shipped one) gets its model path resolved here, at compile time: `model.urdf` absolute and
    `model.sha256` its hash, so its bundles run from anywhere."""
    try:
        if len(raw) > MAX_DESCRIPTION_BYTES:
            raise too_large(file, len(raw), MAX_DESCRIPTION_BYTES, "embodiment description")
        loaded = load_yaml(raw, file)
    except DiagnosticError as err:
        return None, list(err.diagnostics)
    data = loaded.data
    diags = [finding_at(loaded.spans, path, code, msg, hint) for path, code, msg, hint in _problems(data)]
    if not diags:
        diags = [finding_at(loaded.spans, path, code, msg, hint)
                 for code, path, msg, hint in embodiment_check.problems(data, file, source)]
    if not diags and source is not None:
        diags = [finding_at(loaded.spans, path, code, msg, hint)
                 for path, code, msg, hint in model_check.problems(data, source.parent)]
    if diags:
        return None, diags
    if source is not None and not _shipped(source):
        data = _with_model(data, source.parent)
    return Embodiment(data["name"], file, data, hashlib.sha256(raw).hexdigest()), []


def _shipped(source: Path) -> bool:
    return source.resolve().parent == data_dir("embodiments").resolve()


def _with_model(data: dict[str, Any], base: Path) -> dict[str, Any]:
    """A user's description with its model resolved: absolute path and SHA-256."""
    urdf = str(data["model"]["urdf"])
    if urdf.startswith("pybullet_data:"):
        return data
    path = model_check.model_path(data, base)
    model = {**data["model"], "urdf": str(path), "root": str(Path(base).resolve())}
    model.setdefault("sha256", hashlib.sha256(path.read_bytes()).hexdigest())
    return {**data, "model": model}


def _locate(target: str) -> tuple[Path | None, str]:
    found = _catalogue().get(target)
    if found is not None:
        shipped = found.parent == data_dir("embodiments")
        return found, f"embodiments/{target}.yaml" if shipped else str(found)
    # Any existing path is read as a description, whatever its suffix (JSON is YAML: `x.json`
    # was "no embodiment"); a directory or device is refused by the reader (MPC007, MPC001).
    path = Path(target)
    if path.exists():
        return path, target
    return None, target


def _unknown(target: str, span: Span) -> Diagnostic:
    names = list_embodiments()
    if Path(target).suffix or "/" in target or os.sep in target:
        return Diagnostic(UNKNOWN_TARGET, f"no embodiment '{target}': no such file", span,
                          f"give the path of an existing description (YAML or JSON), or a "
                          f"shipped robot: {', '.join(names)}")
    hint = did_you_mean(target, names) or f"the embodiments are {', '.join(names)}"
    return Diagnostic(UNKNOWN_TARGET, f"no embodiment '{target}'", span, hint)


Problem = tuple[tuple[Any, ...], Code, str, str | None]  # (path, code, message, hint or None)


def _problems(data: Any) -> Iterator[Problem]:
    # jsonschema-rs (where installed) says first whether there is any error to explain, as for
    # the ASMs (mpc.check.schema): a valid description then costs no import of python-jsonschema
    # (~50 ms a process, on a campaign's first trial) and no Python validation (~30 ms)
    fast = schema.fast_validator("embodiment")
    try:
        valid = fast is not None and bool(fast.is_valid(data))
    except (TypeError, ValueError, OverflowError):  # what it cannot convert: the reference decides
        valid = False
    errors = [] if valid else sorted(schema.validator("embodiment").iter_errors(data),
                                     key=lambda e: list(e.path))
    for error in errors:
        if error.validator == "additionalProperties" and "properties" in error.schema:
            yield from _unknown_keys(error)
        else:
            yield tuple(error.absolute_path), BAD_EMBODIMENT, schema.message(error), None
    if not errors:
        for path, message, *hint in _references(data):  # a reference may carry its own hint
            yield path, EMBODIMENT_REFERENCE, message, hint[0] if hint else None


def _unknown_keys(error: Any) -> Iterator[Problem]:
    """A key the schema does not know (a typo such as `pad_fricton`), at the key, with the
    closest known key or the list of known keys."""
    known = sorted(error.schema["properties"])
    where = "/".join(str(p) for p in error.absolute_path) or "the top level"
    for key in sorted(set(error.instance) - set(known)):
        listed = f"the keys of {where} are {', '.join(known)}" if known else f"{where} takes no keys"
        hint = did_you_mean(str(key), known) or listed
        yield (*error.absolute_path, key), BAD_EMBODIMENT, f"unknown key '{key}' in {where}", hint


def _references(data: Mapping[str, Any]) -> Iterator[tuple[Any, ...]]:
    controllers = data["controllers"]
    for prim, entry in data["primitives"].items():  # absent or null: not mapped
        if entry and entry["controller"] not in controllers:
            yield ("primitives", prim, "controller"), (
                f"primitive '{prim}' names the controller '{entry['controller']}', "
                f"which is not in the catalogue ({', '.join(controllers)})")
    hand = data["hand"]
    shapes = set(hand.get("shapes") or DEFAULT_SHAPES[hand["kind"]])
    reachable = shapes | set(hand.get("fallbacks") or {})
    for name, entry in controllers.items():
        shape = entry["defaults"].get("hand_shape")
        if shape is not None and shape not in reachable:
            yield ("controllers", name, "defaults", "hand_shape"), (
                f"the default hand shape '{shape}' is not a shape of the hand")
    for lacking, closest in (hand.get("fallbacks") or {}).items():
        if closest not in shapes:
            yield ("hand", "fallbacks", lacking), (
                f"fallback '{lacking}' -> '{closest}': the hand has no shape '{closest}'")
    tactile = data["sensors"].get("tactile") or {}
    yield from _finger_references(hand, tactile.get("pads") or [])
    for pad in tactile.get("links") or {}:
        if pad not in (tactile.get("pads") or []):
            pads = tactile.get("pads") or []
            yield ("sensors", "tactile", "links", pad), (
                f"links names the pad '{pad}', which is not in sensors.tactile.pads"), (
                did_you_mean(str(pad), pads) or f"name one of the pads: {', '.join(pads)}")


def _finger_references(hand: Mapping[str, Any],
                       pads: list[str]) -> Iterator[tuple[tuple[Any, ...], str]]:
    """Finger joints and the spread joint are hand joints, pads are tactile pads, and the
    opposition groups name fingers."""
    joints, fingers = set(hand["joints"]), hand["fingers"]
    for name, finger in fingers.items():
        for joint in finger["joints"]:
            if joint not in joints:
                yield ("hand", "fingers", name, "joints"), (
                    f"finger '{name}': '{joint}' is not one of the hand's joints")
        if "pad" in finger and finger["pad"] not in pads:
            yield ("hand", "fingers", name, "pad"), (
                f"finger '{name}': '{finger['pad']}' is not a tactile pad (sensors.tactile.pads)")
    spread = (hand.get("spread") or {}).get("joint")
    if spread is not None and spread not in joints:
        yield ("hand", "spread", "joint"), f"spread joint '{spread}' is not one of the hand's joints"
    for k, group in enumerate(hand.get("opposition") or []):
        for side in group["sides"]:
            for name in side:
                if name not in fingers:
                    yield ("hand", "opposition", k, "sides"), (
                        f"opposition names the finger '{name}', which is not in hand.fingers")


def finding_at(spans: SpanTable, path: tuple[Any, ...], code: Code, message: str,
               hint: str | None) -> Diagnostic:
    """A finding about the description's key `path` as a diagnostic at that key's file:line:col;
    an error says the description is invalid there, a warning or note only names the key."""
    where = "/".join(str(p) for p in path) or "the document"
    lead = "invalid embodiment description at" if code.severity is Severity.ERROR \
        else "embodiment description at"
    return Diagnostic(code, f"{lead} {where}: {message}", spans.at(path),
                      hint or "see schemas/embodiment.schema.json and docs/DESIGN.md")
