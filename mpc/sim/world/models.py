"""Simulation stage: where robot models may come from, and the private cache of rewritten URDFs.

A description names its model as `pybullet_data:NAME` or as a path. A path is looked up in the
description's own folder (for the shipped robots, the package's embodiments/), then in each
directory of `MPC_MODEL_PATH` (os.pathsep separated); after symlinks are resolved the file must
lie inside one of those roots or pybullet_data. Anything else (`/etc/passwd`, `../../x.urdf`)
is refused: a bundle or description must not make mpc open arbitrary files.

The meshes and textures a URDF names are files pybullet opens: after symlinks are resolved they
must lie inside the same roots (MPC840 at the URDF's line otherwise). A URDF naming a mesh
`package://NAME/...` is rewritten, every mesh and texture path made absolute, into a cache directory
private to the user (`$XDG_CACHE_HOME/mpc` or `~/.cache/mpc`, mode 0700, refused when another
user owns it or others can write it); a cached file is named by the sha256 of its content and
that hash is checked before every use, so a planted or damaged file is replaced, never loaded.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import stat
import tempfile
from pathlib import Path

from mpc.diagnostics import (
    CACHE_UNSAFE,
    MODEL_MISSING,
    MODEL_OUTSIDE,
    Code,
    Diagnostic,
    DiagnosticError,
    Span,
)

ENV = "MPC_MODEL_PATH"
PYBULLET_PREFIX = "pybullet_data:"
_PACKAGE_RE = re.compile(r"package://([^/\"']+)/")
_STEM_RE = re.compile(r"[^A-Za-z0-9_.-]")


def pybullet_root() -> Path:
    import pybullet_data

    return Path(pybullet_data.getDataPath()).resolve()


def search_path() -> list[Path]:
    """The directories of MPC_MODEL_PATH, resolved (empty entries ignored)."""
    return [Path(p).expanduser().resolve() for p in os.environ.get(ENV, "").split(os.pathsep) if p]


def roots(base: Path) -> list[Path]:
    """Where a model may lie: the description's folder, pybullet_data, MPC_MODEL_PATH."""
    return [Path(base).resolve(), pybullet_root(), *search_path()]


def _refuse(code: Code, message: str, where: str, hint: str) -> DiagnosticError:
    return DiagnosticError(Diagnostic(code, message, Span.of_file(where), hint))


def resolve(urdf: str, base: Path, where: str = "<embodiment>") -> Path:
    """The model file `urdf` names, inside the allowed roots; DiagnosticError (MPC840, MPC841)."""
    if urdf.startswith(PYBULLET_PREFIX):
        candidates, allowed = [pybullet_root() / urdf[len(PYBULLET_PREFIX):]], [pybullet_root()]
    else:
        allowed = roots(base)
        candidates = [Path(base) / urdf, *(d / urdf for d in search_path())]
    for candidate in candidates:
        real = candidate.resolve()
        if not any(real.is_relative_to(r) for r in allowed):
            raise _refuse(MODEL_OUTSIDE, f"the model '{urdf}' resolves to {real}, outside the "
                          "embodiment's folder, pybullet_data and MPC_MODEL_PATH", where,
                          f"put the model beside the description, or add its directory to {ENV}")
        if real.is_file():
            return real
    looked = "in pybullet_data" if urdf.startswith(PYBULLET_PREFIX) else \
        "beside the description or in MPC_MODEL_PATH"
    raise _refuse(MODEL_MISSING, f"the model '{urdf}' does not exist ({looked})", where,
                  "check model.urdf in the description (relative to the description's folder)")


def cache_dir() -> Path:
    """The private cache directory, created 0700; DiagnosticError (MPC842) when it is not private."""
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    path = root / "mpc"
    try:
        with contextlib.suppress(FileExistsError):  # a file or link there: refused below
            path.mkdir(mode=0o700, parents=True)
        info = path.lstat()
    except OSError as err:
        raise _refuse(CACHE_UNSAFE, f"cannot create the model cache {path}: {err.strerror}",
                      str(path), "set XDG_CACHE_HOME to a directory you can write") from None
    problem = ("is a symbolic link" if stat.S_ISLNK(info.st_mode) else
               "is not a directory" if not stat.S_ISDIR(info.st_mode) else
               "belongs to another user" if info.st_uid != os.getuid() else
               "can be written by others" if info.st_mode & 0o022 else "")
    if problem:
        raise _refuse(CACHE_UNSAFE, f"the model cache {path} {problem}", str(path),
                      "remove it (mpc recreates it with mode 0700), or set XDG_CACHE_HOME "
                      "to a directory of your own")
    return path


def cached(text: str, stem: str) -> Path:
    """A file in the private cache holding exactly `text`, named by its sha256 and checked."""
    data = text.encode("utf-8")
    digest = hashlib.sha256(data).hexdigest()
    directory = cache_dir()
    out = directory / f"{_STEM_RE.sub('_', stem)[:64]}-{digest}.urdf"
    if _holds(out, digest):
        return out
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".urdf")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def _holds(path: Path, digest: str) -> bool:
    try:
        if path.is_symlink() or not path.is_file():
            return False
        return hashlib.sha256(path.read_bytes()).hexdigest() == digest
    except OSError:
        return False


# a <mesh filename> or <texture filename> attribute (URDF's only file references); the value
# cannot hold an entity (read_bounded_urdf refuses DOCTYPEs), only the five predefined ones
_FILENAME_RE = re.compile(r"""(<(?:mesh|texture)\b[^>]*?\bfilename\s*=\s*)(["'])(.*?)\2""", re.S)
_XML_UNESCAPE = {"&lt;": "<", "&gt;": ">", "&quot;": '"', "&apos;": "'", "&amp;": "&"}
_XML_ESCAPE = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&apos;"}


def _unescape(value: str) -> str:
    return re.sub(r"&(?:lt|gt|quot|apos|amp);", lambda m: _XML_UNESCAPE[m.group(0)], value)


def mesh_file(name: str, folder: Path, data: Path) -> Path | None:
    """Where the documented search finds the mesh or texture `name` of a URDF in `folder`
    (docs/ADD_A_ROBOT.md, 1. The model): `package://NAME/REST` is FOLDER/NAME/REST when NAME is a
    folder beside the URDF, else pybullet_data/NAME/REST; a relative path is FOLDER/PATH, else
    pybullet_data/PATH (pybullet's additional search path); an absolute path is itself. None when
    the file is not there (pybullet then says it cannot find it)."""
    if name.startswith("package://"):
        package, _, rest = name.removeprefix("package://").partition("/")
        base = folder if (folder / package).is_dir() else data
        places = [base / package / rest]
    elif Path(name).is_absolute():
        places = [Path(name)]
    else:
        places = [folder / name, data / name]
    return next((p for p in places if p.is_file()), None)


def loadable(urdf: str, base: Path, where: str = "<embodiment>") -> str:
    """A path pybullet can load for `urdf`: the resolved model itself, or, when it names a mesh
    `package://NAME/...` (pybullet's search path does not apply to package:// URIs), its cached
    rewrite in which every mesh and texture path is absolute (`mesh_file`), so the rewrite loads
    from any working directory. Every mesh and texture the search finds must lie, after symlinks
    are resolved, inside the roots a model may lie in (`roots`): one escaping them
    (`../../etc/x.stl`, an absolute path elsewhere) is refused, MPC840 at the URDF's line."""
    path = resolve(urdf, base, where)
    if urdf.startswith(PYBULLET_PREFIX):
        return str(path)
    text = path.read_text(encoding="utf-8")
    data, allowed = pybullet_root(), roots(base)
    package = False

    def _sub(m: re.Match[str]) -> str:
        nonlocal package
        name = _unescape(m.group(3))
        found = mesh_file(name, path.parent, data)
        if found is None:  # left as written: pybullet's "cannot find" names it
            return m.group(0)
        real = found.resolve()
        if not any(real.is_relative_to(r) for r in allowed):
            line = text.count("\n", 0, m.start(3)) + 1
            col = m.start(3) - (text.rfind("\n", 0, m.start(3)) + 1) + 1
            raise DiagnosticError(Diagnostic(
                MODEL_OUTSIDE, f"the model's mesh '{name}' resolves to {real}, outside the "
                "embodiment's folder, pybullet_data and MPC_MODEL_PATH", Span(str(path), line, col),
                f"copy the mesh beside the URDF and name it relative to it, or add its directory "
                f"to {ENV}"))
        package = package or name.startswith("package://")
        value = "".join(_XML_ESCAPE.get(c, c) for c in real.as_posix())
        return f"{m.group(1)}{m.group(2)}{value}{m.group(2)}"

    new = _FILENAME_RE.sub(_sub, text)
    return str(cached(new, path.stem)) if package else str(path)
