"""Diagnostics shared by every stage: spans, severities, the code table, sorting."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Self


@dataclass(frozen=True, order=True, slots=True)
class Span:
    """A position in a source file: 1-based line and column.

    Line and column 0 mean "the file as a whole" (`Span.of_file`: a failure with no position in
    it, e.g. a bundle whose hash does not match); an empty file means "no file at all"
    (`NO_FILE`: a bad option such as `--inject`)."""

    file: str
    line: int = 1
    col: int = 1

    @classmethod
    def of_file(cls, file: str | object) -> Span:
        return cls(str(file), 0, 0)

    @property
    def has_position(self) -> bool:
        return self.line > 0

    def to_data(self) -> dict[str, object]:
        return {"file": self.file, "line": self.line, "col": self.col}


NO_FILE = Span("", 0, 0)


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class Code:
    """A stable diagnostic code with a short name (like mypy's error codes)."""

    code: str
    name: str
    severity: Severity
    summary: str


# The one table of codes. Messages are built by the checks; code and name never change.
CODES: dict[str, Code] = {}


def _code(code: str, name: str, severity: Severity, summary: str) -> Code:
    entry = Code(code, name, severity, summary)
    CODES[code] = entry
    return entry


E, W, N = Severity.ERROR, Severity.WARNING, Severity.NOTE
# Reading (MPC0xx)
FILE_TOO_LARGE = _code("MPC001", "file-too-large", E, "the file is larger than the size limit")
BAD_ENCODING = _code("MPC002", "bad-encoding", E, "the file is not valid UTF-8")
XML_SYNTAX = _code("MPC003", "xml-syntax", E, "the XML is not well formed")
YAML_SYNTAX = _code("MPC004", "yaml-syntax", E, "the YAML is not well formed")
FORBIDDEN = _code("MPC005", "forbidden-construct", E, "DTDs, entities, YAML tags and aliases are refused")
UNKNOWN_FORMAT = _code("MPC006", "unknown-format", E, "the file is neither XML nor YAML")
UNREADABLE = _code("MPC007", "unreadable", E, "the file cannot be read")
SCHEMA = _code("MPC010", "schema", E, "the document does not match schemas/asm.schema.json")
UNKNOWN_ELEMENT = _code("MPC011", "unknown-element", E, "an element or key that mpc does not know")
DUPLICATE_KEY = _code("MPC008", "duplicate-key", E, "a key given twice in one mapping or object")
TOO_DEEP = _code("MPC009", "too-deep", E, "lists and mappings nested past the depth limit")
BAD_NUMBER = _code("MPC012", "bad-number", E, "NaN, infinity, or an integer past the digit limit")
JSON_SYNTAX = _code("MPC013", "json-syntax", E, "the JSON is not well formed")
BAD_KEY = _code("MPC014", "bad-key", E, "a mapping key that is a list or a mapping")
# Graph (MPC1xx)
UNKNOWN_PRIMITIVE = _code("MPC101", "unknown-primitive", E, "a state type that is not a primitive")
UNKNOWN_EVENT = _code("MPC102", "unknown-event", E, "a transition event that is not in Table 2")
DUPLICATE_STATE = _code("MPC103", "duplicate-state", E, "two states share a name")
UNREACHABLE = _code("MPC104", "unreachable-state", E, "no path leads from the initial state here")
UNKNOWN_STATE = _code("MPC105", "unknown-state", E, "a transition names a state that does not exist")
NO_INITIAL = _code("MPC106", "missing-initial", E, "the initial state is missing")
NO_TERMINAL_PATH = _code("MPC107", "no-terminal-path", E, "no terminal state is reachable")
DEAD_END = _code("MPC108", "dead-end", E, "a non-terminal state has no outgoing transition")
TERMINAL_EXIT = _code("MPC109", "terminal-exit", E, "a terminal state has outgoing transitions")
OVERLAP = _code("MPC110", "ambiguous-transitions", E, "two transitions can be enabled at once")
UNKNOWN_OBJECT = _code("MPC111", "unknown-object", E, "a state names an object not in the environment")
NO_STATES = _code("MPC112", "no-states", E, "the state machine has no states")
DUPLICATE_OBJECT = _code("MPC113", "duplicate-object", E, "two environment objects share a name")
IMPOSSIBLE = _code("MPC114", "impossible-transition", E, "a transition whose events exclude each other")
# Parameters (MPC2xx)
MISSING_PARAM = _code("MPC201", "missing-parameter", E, "a required parameter is missing")
UNEXPECTED_PARAM = _code("MPC202", "unexpected-parameter", E, "a parameter the primitive lacks")
BAD_VALUE = _code("MPC203", "bad-value", E, "a value out of range or of the wrong form")
NO_TARGET = _code("MPC204", "no-motion-target", W, "an arm motion has neither path nor object")
BELOW_SURFACE = _code("MPC205", "object-below-surface", E,
                      "an object that starts below the surface it stands on")
APPROACH_FROM_BELOW = _code("MPC206", "approach-from-below", E,
                            "an approach that brings the hand up from under the object")
# Lowering (MPC3xx)
UNMAPPED_PRIMITIVE = _code("MPC301", "unmapped-primitive", E, "the target has no controller for it")
MISSING_SENSOR = _code("MPC302", "missing-sensor", E, "the target lacks a sensor it needs")
OUT_OF_WORKSPACE = _code("MPC303", "outside-workspace", E, "a waypoint outside the workspace")
NO_FALLBACK = _code("MPC304", "no-hand-shape", E, "a hand shape with no fallback on the target")
FALLBACK = _code("MPC305", "hand-shape-fallback", N, "a hand shape replaced by the closest one")
UNKNOWN_TARGET = _code("MPC306", "unknown-target", E, "no such embodiment")
BAD_EMBODIMENT = _code("MPC307", "bad-embodiment", E, "the embodiment description is invalid")
UNMAPPED_EVENT = _code("MPC308", "unmapped-event", E, "the target has no detector for an event")
# Embodiment descriptions (MPC306, MPC307 above, MPC309; reading them: MPC0xx)
EMBODIMENT_REFERENCE = _code("MPC309", "embodiment-reference", E,
                             "the description names a controller or hand shape it lacks")
# Embodiment descriptions, checked completely at compile time (MPC310-329)
EMB_LENGTH = _code("MPC310", "embodiment-vector-length", E,
                   "a home, velocity or hand-shape vector of the wrong length for its joints")
EMB_SHIPPED_NAME = _code("MPC312", "embodiment-shipped-name", E,
                         "a description named like a shipped robot with other content")
EMB_UNKNOWN_HOOK = _code("MPC313", "embodiment-unknown-hook", E, "lowering_hook names no hook module")
EMB_MODEL_PATH = _code("MPC314", "embodiment-model-path", E,
                       "the model lies outside the allowed model directories")
# Embodiment descriptions against their model (MPC330-349: `mpc embodiment init` and `check`;
# the static part also at compile time)
MODEL_LOAD = _code("MPC330", "model-load", E, "the robot model does not load (pybullet's own message)")
UNKNOWN_MODEL_JOINT = _code("MPC331", "unknown-model-joint", E, "a joint the model does not have")
UNKNOWN_MODEL_LINK = _code("MPC332", "unknown-model-link", E, "a link the model does not have")
MODEL_JOINT_TYPE = _code("MPC333", "model-joint-type", E,
                         "a joint of the wrong type (a fixed arm or hand joint, a movable F/T joint)")
HOME_LIMITS = _code("MPC334", "home-outside-limits", E,
                    "a home or hand-shape target outside the joint's limits")
UNREACHABLE_WORKSPACE = _code("MPC335", "unreachable-workspace", E,
                              "a workspace corner or centre IK cannot reach with a top-down tool")
SIDE_UNREACHABLE = _code("MPC336", "side-unreachable", W,
                         "a workspace corner or centre IK cannot reach with a side approach")
NO_INERTIA = _code("MPC337", "no-inertia", W, "a link of the model without inertia")
INIT_ARM = _code("MPC338", "init-no-arm", E, "init finds no arm chain before the hand")
INIT_HAND = _code("MPC339", "init-hand", E,
                  "init cannot describe the hand (no two fingers, or joints that do not move them)")
INIT_WORKSPACE = _code("MPC340", "init-workspace", E, "init finds no reachable workspace or home")
# Lowering: an object against the hand (MPC350-359)
TOO_WIDE = _code("MPC350", "object-too-wide", E,
                 "an object wider across the hand than its opposing pads open")
PADS_MISS = _code("MPC351", "pads-miss-object", W,
                  "a grasp point from which the closing pads would reach too little of the object")
# Outputs (MPC4xx): checked before any work is done
OUTPUT_EMPTY = _code("MPC401", "empty-output-path", E, "an output path that is empty")
OUTPUT_IS_DIRECTORY = _code("MPC402", "output-is-directory", E, "an output file path that is a directory")
OUTPUT_NO_DIRECTORY = _code("MPC403", "missing-output-directory", E, "the output's directory does not exist")
OUTPUT_UNWRITABLE = _code("MPC404", "unwritable-output", E, "the output's directory cannot be written")
OUTPUT_NOT_DIRECTORY = _code("MPC405", "output-under-file", E, "an output path under a file")
OUTPUT_SUFFIX = _code("MPC406", "unsupported-output-suffix", E, "an output suffix mpc cannot write")
OUTPUT_IS_INPUT = _code("MPC407", "output-is-input", E,
                        "an output path that is one of the inputs, or another output of the command")
# Warnings (MPC5xx)
NO_FAILURE_EXIT = _code("MPC501", "no-failure-exit", W, "a state without timeout/hardware_failure")
UNGRASPED = _code("MPC502", "ungrasped-transport", W, "reachable without a grasp before it")
UNREACHABLE_APPROACH = _code("MPC503", "unreachable-approach", W,
                             "an object's approach pose the arm cannot reach")
HOOK_CONTROLLER = _code("MPC504", "hook-controller", N,
                        "a lowering hook chose another controller than the mapping table's, "
                        "or another hand shape than the state's")
JAWS_BLOCKED = _code("MPC505", "jaws-blocked", W,
                     "no roll about the approach keeps the open hand clear of a known obstacle")
ROLL_FOR_CLEARANCE = _code("MPC506", "roll-for-clearance", N,
                           "the compiler turned the open hand about the approach to clear an obstacle")
TIGHT_OPENING = _code("MPC507", "tight-opening", W,
                      "an object that fits the open hand with less clearance than the approach needs")
PATH_THROUGH_OBSTACLE = _code("MPC508", "path-through-obstacle", W,
                              "a straight-line motion whose tool path runs through a known obstacle")
MOVED_OBJECT_AMBIGUOUS = _code("MPC509", "moved-object-ambiguous", W,
                               "a state whose object a slide or push moves on some ways to it, not on others")
SLIDE_NOT_OVER_OBJECT = _code("MPC510", "slide-not-over-object", W,
                              "a slide whose hand is known not to start over its object")
SLIDE_TIPS_OBJECT = _code("MPC511", "slide-tips-object", W,
                          "a slide whose drag on the object's top would tip it over")
HOLD_ENDS_UNSUPPORTED = _code("MPC512", "hold-ends-unsupported", W,
                              "a move that opens the hand on a held object, or a release of it "
                              "where nothing supports it")
FORCE_UNRESOLVED = _code("MPC515", "force-threshold-unresolved", W,
                         "a force_threshold outside what the wrist force sensor resolves")
# Bundles (MPC6xx)
BAD_BUNDLE = _code("MPC601", "bad-bundle", E, "a bundle that fails its integrity check")
# (reading a bundle, as every file: MPC0xx)
NOT_A_BUNDLE = _code("MPC602", "not-a-bundle", E, "JSON without \"format\": \"mpc-bundle\"")
BUNDLE_VERSION = _code("MPC603", "bundle-version", E,
                       "a bundle of another format version than this mpc's (older: recompile it)")
BUNDLE_SCHEMA = _code("MPC604", "bundle-schema", E, "the bundle does not match schemas/bundle.schema.json")
# Bundle semantics, verified on every read and run (MPC620-639; the schema's: MPC604)
BUNDLE_DUPLICATE_STATE = _code("MPC621", "bundle-duplicate-state", E, "two FSM states share a name")
BUNDLE_UNKNOWN_STATE = _code("MPC622", "bundle-unknown-state", E,
                             "a transition or the initial state names a missing state")
BUNDLE_TERMINAL_INITIAL = _code("MPC623", "bundle-terminal-initial", E,
                                "the initial state is terminal")
BUNDLE_NO_EVENTS = _code("MPC624", "bundle-no-events", E, "a transition without events")
BUNDLE_NO_DETECTORS = _code("MPC625", "bundle-no-detectors", E, "an event without detectors")
BUNDLE_BAD_TIMEOUT = _code("MPC626", "bundle-bad-timeout", E, "a timer that is not positive")
BUNDLE_TARGET = _code("MPC627", "bundle-target-mismatch", E,
                      "the bundle's target is not the embodiment it carries")
# Scenes (MPC7xx; reading them: MPC0xx)
SCENE_SCHEMA = _code("MPC701", "scene-schema", E, "the scene does not match schemas/scene.schema.json")
SCENE_IS_TASK = _code("MPC702", "scene-is-task", E, "a task (ASM) file given as a scene")
SCENE_DUPLICATE = _code("MPC703", "duplicate-scene-name", E, "two scene objects or obstacles share a name")
UNKNOWN_MESH = _code("MPC704", "unknown-mesh", E, "a mesh that is not a URDF in pybullet_data")
SCENE_OVERLAP = _code("MPC705", "scene-interpenetration", E,
                      "movable bodies that start inside each other (checked before the first tick)")
UNGRASPABLE_OBJECT = _code("MPC706", "ungraspable-object", E,
                           "an object of a grasp campaign's set that no trial can grasp "
                           "(too wide for the hand, too heavy to hold, out of the arm's reach)")
SCENE_MISSING_OBJECT = _code("MPC707", "scene-missing-object", E,
                             "a --scene with objects, but not one the task's states act on")
# Runs (MPC8xx)
BAD_INJECTION = _code("MPC801", "bad-injection", E, "an --inject that is not FAULT@STATE[+DELAY]")
BAD_RUN_OPTION = _code("MPC802", "bad-run-option", E, "a seed, maximum time or noise level out of range")
NO_DISPLAY = _code("MPC803", "no-display", E, "--gui without a display")
ROBOT_MISMATCH = _code("MPC804", "robot-mismatch", E, "the bundle does not fit its robot or robot model")
NEEDS_TARGET = _code("MPC805", "needs-target", E, "an ASM run without --target")
# Runs: models and limits (MPC840-859)
MODEL_OUTSIDE = _code("MPC840", "model-outside-roots", E,
                      "a model path outside the embodiment folder, pybullet_data and MPC_MODEL_PATH")
MODEL_MISSING = _code("MPC841", "model-missing", E, "the model file does not exist")
CACHE_UNSAFE = _code("MPC842", "cache-unsafe", E,
                     "the model cache directory is not private to this user")
BAD_LIMIT = _code("MPC843", "bad-limit", E, "a run limit that is not a positive number")
# Recording (MPC860-869)
RECORD_TOO_MANY_FRAMES = _code("MPC861", "record-too-many-frames", E,
                               "the run could take more frames than the recording limit")
# Rendering (MPC9xx) and campaigns (MPC95x)
GRAPHVIZ = _code("MPC901", "graphviz", E, "graphviz's dot is missing or failed")
BAD_TRACE = _code("MPC902", "bad-trace", E, "a --trace file that is not a run's trace")
TRACE_OTHER_BUNDLE = _code("MPC903", "trace-other-bundle", E, "the trace is of another bundle")
TRACE_UNKNOWN_STATE = _code("MPC904", "trace-unknown-state", E,
                            "the trace names a state the drawing lacks")
CAMPAIGN_MISMATCH = _code("MPC951", "campaign-mismatch", E, "OUT holds another campaign's results")
BAD_RECORD = _code("MPC952", "bad-campaign-record", E,
                   "a results.jsonl record of another shape, or made for another trial")
# Usage (MPC99x)
USAGE = _code("MPC990", "usage", E, "a command line mpc cannot carry out (missing file, bad option)")
INTERNAL = _code("MPC999", "internal-error", E, "a bug in mpc itself (never the input's fault)")


@dataclass(frozen=True)
class Diagnostic:
    """One finding: what is wrong, where, and how to fix it."""

    code: Code
    message: str
    span: Span
    hint: str | None = None
    notes: tuple[str, ...] = field(default=())
    severity: Severity | None = None  # overrides code.severity (e.g. --strict)

    @property
    def level(self) -> Severity:
        return self.severity or self.code.severity

    def sort_key(self) -> tuple[str, int, int, str, str]:
        return (self.span.file, self.span.line, self.span.col, self.code.code, self.message)

    def to_data(self) -> dict[str, object]:
        """The JSON form; file, line and column are null where the span has none. Text is
        valid Unicode (`valid_text`: a file name's undecodable bytes as %NN)."""
        positioned = self.span.has_position
        return {
            "file": valid_text(self.span.file) if self.span.file else None,
            "line": self.span.line if positioned else None,
            "column": self.span.col if positioned else None,
            "severity": self.level.value,
            "code": self.code.code,
            "name": self.code.name,
            "message": valid_text(self.message),
            "hint": None if self.hint is None else valid_text(self.hint),
            "notes": [valid_text(n) for n in self.notes],
        }


def valid_text(text: str) -> str:
    """`text` as valid Unicode. A file name whose bytes are not UTF-8 reaches Python as lone
    surrogates (os.fsdecode's surrogateescape, U+DC80-U+DCFF), which UTF-8 cannot encode and
    JSON readers refuse (mpc's own: MPC002): each such byte is written `%NN`, as in a URI (no
    backslash or slash, which a bundle's file names may not hold), any other lone surrogate as
    U+FFFD. Text without surrogates is returned as it is."""
    try:
        text.encode("utf-8")
        return text
    except UnicodeEncodeError:
        return "".join(f"%{ord(c) - 0xDC00:02X}" if 0xDC80 <= ord(c) <= 0xDCFF else
                       "\ufffd" if 0xD800 <= ord(c) <= 0xDFFF else c for c in text)


def valid_data(data: Any) -> Any:
    """`data` (plain JSON data) with every string made `valid_text`."""
    if isinstance(data, str):
        return valid_text(data)
    if isinstance(data, dict):
        return {valid_text(k) if isinstance(k, str) else k: valid_data(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [valid_data(v) for v in data]
    return data


def finalize(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """Sort by position and drop exact duplicates."""
    seen: set[tuple[object, ...]] = set()
    out = []
    for d in sorted(diagnostics, key=Diagnostic.sort_key):
        key = (*d.sort_key(), d.hint)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    return any(d.level is Severity.ERROR for d in diagnostics)


def did_you_mean(word: str, choices: list[str] | tuple[str, ...]) -> str | None:
    """A 'did you mean' hint for a misspelt vocabulary word."""
    import difflib

    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


class DiagnosticError(Exception):
    """A failure that crosses a stage boundary: it carries coded diagnostics, never preformatted text.

    Every stage raises this (or a subclass) for bad input; the CLI routes `diagnostics` through its
    one formatter. `str()` gives the first message, for logs and tests only.
    """

    def __init__(self, diagnostics: Diagnostic | list[Diagnostic] | tuple[Diagnostic, ...]) -> None:
        diags = (diagnostics,) if isinstance(diagnostics, Diagnostic) else tuple(diagnostics)
        if not diags:
            raise ValueError("DiagnosticError needs at least one diagnostic")
        self.diagnostics: tuple[Diagnostic, ...] = diags
        super().__init__(diags[0].message)

    @classmethod
    def of(cls, code: Code, message: str, span: Span = NO_FILE, hint: str | None = None) -> Self:
        """The error of one diagnostic."""
        return cls(Diagnostic(code, message, span, hint))
