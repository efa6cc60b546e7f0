"""Writing outputs: the one writer of every file mpc produces, and the check made before a run.

The rule: a regular file (or none) is replaced atomically (readers see the old file or the new
one, never a part of either); a symlink is followed and its target replaced atomically; a
character device, a FIFO or a socket (`/dev/null`, `/dev/stdout`, a pipe) is written through
directly; a directory is an error. `check_output` reports, before any work is done, why a path
cannot be written, as a coded diagnostic.
"""

from __future__ import annotations

import json
import math
import os
import stat
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from mpc.diagnostics import (
    OUTPUT_EMPTY,
    OUTPUT_IS_DIRECTORY,
    OUTPUT_IS_INPUT,
    OUTPUT_NO_DIRECTORY,
    OUTPUT_NOT_DIRECTORY,
    OUTPUT_SUFFIX,
    OUTPUT_UNWRITABLE,
    UNREADABLE,
    Code,
    Diagnostic,
    DiagnosticError,
    Span,
)


def write_atomic(path: str | os.PathLike[str], data: bytes | str) -> None:
    """Write `data` to `path` by the output rule (see the module docstring).

    A replaced file keeps its permissions (a new one gets rw-r--r--); on any error the temporary
    file is removed and the target is untouched. Raises DiagnosticError for a path that cannot be
    an output (check_output), WriteError (MPC404, also an OSError) for a failure while writing.
    """
    payload = data.encode("utf-8") if isinstance(data, str) else data
    check_output(path)
    try:
        if writes_through(Path(path)):
            _write_through(Path(path), payload)
        else:
            _replace(Path(os.path.realpath(path)), payload)
    except OSError as err:
        raise write_error(path, err) from err


def write_error(path: str | os.PathLike[str], err: OSError) -> WriteError:
    """MPC404 for an OSError while writing the output `path` (its temporary file included)."""
    text = os.fspath(path)
    return WriteError(Diagnostic(
        OUTPUT_UNWRITABLE, f"cannot write '{text}': {err.strerror or err}", Span(text, 0, 0),
        "check the disk space and the path; an existing file there is unchanged"))


class WriteError(DiagnosticError, OSError):
    """A failure while writing an output (a full disk, an I/O error): a coded diagnostic
    (MPC404) for the CLI, and an OSError for callers that handle those."""


def finite(data: Any) -> Any:
    """`data` with every NaN or infinite float (and numpy scalar or array) made JSON: a
    non-finite number becomes null, so no output mpc writes holds `NaN`, which is not JSON."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if type(data).__module__ == "numpy" and hasattr(data, "tolist"):  # numpy, not imported here
        return finite(data.tolist())
    if isinstance(data, Mapping):
        return {k: finite(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [finite(v) for v in data]
    return data


def json_text(data: Any, **options: Any) -> str:
    """`json.dumps(finite(data), allow_nan=False, **options)`: JSON for every output mpc writes."""
    return json.dumps(finite(data), allow_nan=False, **options)


def check_output(path: str | os.PathLike[str] | None, *, suffixes: Iterable[str] | None = None,
                 what: str = "output") -> Path:
    """The output path `path` when it can be written; raises DiagnosticError saying why not.

    Checks, in order: an empty path, a suffix outside `suffixes` (when given), a directory, and,
    for a file replaced by rename (not a stream, see writes_through), a parent directory that is
    missing, is a file, or cannot be written.
    """
    text = "" if path is None else os.fspath(path)
    if not text.strip():
        raise _error(OUTPUT_EMPTY, f"the {what} path is empty", text, "name a file to write")
    target = Path(text)
    if suffixes is not None:
        _check_suffix(target, tuple(suffixes), what)
    if target.is_dir():
        raise _error(OUTPUT_IS_DIRECTORY, f"the {what} '{text}' is a directory", text,
                     "name a file inside it")
    if writes_through(target):
        return target
    _check_parent(Path(os.path.realpath(target)), text, what)
    return target


def check_distinct(outputs: Iterable[tuple[str | os.PathLike[str] | None, str]],
                   inputs: Iterable[str | os.PathLike[str] | None]) -> None:
    """Refuse (MPC407) an output that would replace one of `inputs` (`mpc compile t.xml -o
    t.xml` would destroy the task) or that two outputs share (`--trace x.gif --record x.gif`).
    `outputs` are (path, what) pairs; streams (writes_through) are exempt, None is skipped."""
    seen: dict[str, str] = {}
    sources = [os.path.realpath(p) for p in inputs if p is not None and os.path.exists(p)]
    for path, what in outputs:
        if path is None or writes_through(path):
            continue
        real, text = os.path.realpath(path), os.fspath(path)
        if real in sources:
            raise _error(OUTPUT_IS_INPUT, f"the {what} '{text}' is an input of this command: "
                         "writing it would destroy the input", text, f"choose another {what} path")
        if real in seen:
            raise _error(OUTPUT_IS_INPUT, f"the {what} '{text}' is also the {seen[real]}", text,
                         "give each output its own path")
        seen[real] = what


def check_inputs(inputs: Iterable[tuple[str | os.PathLike[str] | None, str]]) -> None:
    """Refuse, before any work, every input that is not there to be read: for each (path, what)
    (None skipped) a path that does not exist, is a directory or may not be read is MPC007 with
    the path, all of them in one DiagnosticError. Nothing is opened (a FIFO is left to the
    reader, which waits for it a bounded time), so what the file holds is the reader's to check."""
    found = input_problems(inputs)
    if found:
        raise DiagnosticError(found)


def input_problems(inputs: Iterable[tuple[str | os.PathLike[str] | None, str]]) -> list[Diagnostic]:
    """check_inputs' findings as a list (`mpc validate` reports a missing file and goes on)."""
    return [d for path, what in inputs if path is not None
            for d in [_input_problem(os.fspath(path), what)] if d is not None]


def _input_problem(path: str, what: str) -> Diagnostic | None:
    article = "an" if what[:1] in "aeiou" else "a"
    if path == "":
        return Diagnostic(UNREADABLE, f"the {what} path is empty", Span.of_file(path),
                          f"give the path of {article} {what}")
    try:
        info = os.stat(path)
    except OSError as err:
        missing = isinstance(err, FileNotFoundError | NotADirectoryError)
        why = "does not exist" if missing else f"cannot be read: {err.strerror or err}"
        cwd = "" if os.path.isabs(path) else " (relative to the working directory)"
        return Diagnostic(UNREADABLE, f"the {what} '{path}' {why}", Span.of_file(path),
                          f"check the path{cwd} and its spelling")
    if stat.S_ISDIR(info.st_mode):
        return Diagnostic(UNREADABLE, f"'{path}' is a directory, not {article} {what}",
                          Span.of_file(path), f"give the path of {article} {what}")
    if not os.access(path, os.R_OK):
        return Diagnostic(UNREADABLE, f"the {what} '{path}' cannot be read: permission denied",
                          Span.of_file(path), "check its permissions (`chmod u+r FILE`)")
    return None


def check_output_dir(path: str | os.PathLike[str] | None, *, what: str = "output directory") -> Path:
    """A directory that outputs go into, created if missing (with its parents).

    Raises DiagnosticError for an empty path, a path that is (or lies under) a file, or a
    directory that cannot be created or written.
    """
    text = "" if path is None else os.fspath(path)
    if not text.strip():
        raise _error(OUTPUT_EMPTY, f"the {what} path is empty", text, "name a directory")
    target = Path(text)
    blocker = _existing_non_directory(target)
    if blocker is not None:
        code = OUTPUT_NOT_DIRECTORY
        where = "is a file" if blocker == target else f"lies under the file '{blocker}'"
        raise _error(code, f"the {what} '{text}' {where}", text, "choose a directory path")
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise _error(OUTPUT_UNWRITABLE, f"cannot create the {what} '{text}': {err.strerror}", text,
                     "choose a directory you can write") from err
    if not os.access(target, os.W_OK | os.X_OK):
        raise _error(OUTPUT_UNWRITABLE, f"the {what} '{text}' is not writable", text,
                     "choose a directory you can write")
    return target


def writes_through(path: str | os.PathLike[str]) -> bool:
    """Whether `path` is written through rather than replaced: a character device, a FIFO, a
    socket, or a process's own descriptor (`/dev/stdout`, even when redirected to a file)."""
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode):
        return True
    return _through_descriptor(path)


def _through_descriptor(path: Path) -> bool:
    """Whether `path` or a link on the way to its target lies in /proc or /dev/fd."""
    current = Path(os.path.abspath(path))
    for _ in range(40):
        if current.parts[1:2] == ("proc",) or str(current).startswith("/dev/fd/"):
            return True
        if not current.is_symlink():
            return False
        current = Path(os.path.abspath(current.parent / os.readlink(current)))
    return False


def _check_suffix(target: Path, suffixes: tuple[str, ...], what: str) -> None:
    if target.suffix.lower() not in suffixes:
        shown = target.suffix or "(none)"
        raise _error(OUTPUT_SUFFIX, f"the {what} '{target}' has an unsupported suffix {shown}",
                     str(target), f"use one of {', '.join(suffixes)}")


def _check_parent(real: Path, text: str, what: str) -> None:
    parent = real.parent
    blocker = _existing_non_directory(parent)
    if blocker is not None:
        raise _error(OUTPUT_NOT_DIRECTORY, f"cannot write the {what} '{text}': '{blocker}' is a file",
                     text, "choose a path inside a directory")
    if not parent.exists():
        raise _error(OUTPUT_NO_DIRECTORY,
                     f"cannot write the {what} '{text}': directory '{parent}' does not exist",
                     text, "create the directory first")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise _error(OUTPUT_UNWRITABLE,
                     f"cannot write the {what} '{text}': directory '{parent}' is not writable",
                     text, "choose a directory you can write")


def _existing_non_directory(path: Path) -> Path | None:
    """The first existing path among `path` and its ancestors when it is not a directory."""
    for candidate in (path, *path.parents):
        if candidate.exists():
            return None if candidate.is_dir() else candidate
    return None


def _write_through(target: Path, payload: bytes) -> None:
    with open(target, "wb") as fh:
        fh.write(payload)
        fh.flush()


def _replace(target: Path, payload: bytes) -> None:
    try:
        mode = target.stat().st_mode & 0o777
    except OSError:
        mode = 0o644
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _error(code: Code, message: str, path: str, hint: str) -> DiagnosticError:
    """A diagnostic about an output: its span names the path, at line 0 (the file as a whole)."""
    return DiagnosticError(Diagnostic(code, message, Span(path or "<output>", 0, 0), hint))
