"""Checks: the schema, the graph (networkx) and the parameters; every diagnostic of a file in one run."""

from __future__ import annotations

from pathlib import Path

from mpc.asm.model import Asm
from mpc.asm.source import MAX_BYTES
from mpc.diagnostics import Diagnostic, Severity, finalize


def check_asm(asm: Asm) -> list[Diagnostic]:
    """Graph and parameter diagnostics of a model (the schema is checked on its plain data:
    `check_bytes`)."""
    from mpc.check import environment, graph, holds, params, paths, slides

    g = graph.state_graph(asm)
    out: list[Diagnostic] = []
    for rule in graph.RULES:
        out.extend(rule(asm, g))
    for state in asm.states:
        for state_rule in params.STATE_RULES:
            out.extend(state_rule(asm, state))
    out.extend(params.environment_rules(asm))
    out.extend(environment.mesh_rules(asm))
    out.extend(environment.surface_rules(asm))
    out.extend(paths.path_rules(asm))
    out.extend(slides.slide_rules(asm))
    out.extend(holds.hold_rules(asm))
    return out


def check_bytes(raw: bytes, file: str, max_bytes: int = MAX_BYTES) -> tuple[Asm | None, list[Diagnostic]]:
    """Read and check an ASM's bytes: reading, then the schema on the plain data, then the graph
    and parameter checks on the model (None if unreadable); diagnostics unsorted."""
    from mpc.asm.read import parse_bytes
    from mpc.check.schema import schema_diagnostics

    data, spans, diags = parse_bytes(raw, file, max_bytes)
    if data is None:
        return None, diags
    diags = diags + list(schema_diagnostics(data, spans))
    asm = Asm.from_data(data, spans)
    return asm, diags + check_asm(asm)


def validate_file(path: str | Path, strict: bool = False) -> tuple[Asm | None, list[Diagnostic]]:
    """Read and check one file: the model (None if unreadable) and all its diagnostics, sorted."""
    from mpc.asm.read import read_file

    raw, diags = read_file(path)
    if raw is None:
        return _finish(None, diags, strict)
    return validate_bytes(raw, str(path), strict)


def validate_bytes(raw: bytes, file: str, strict: bool = False) -> tuple[Asm | None, list[Diagnostic]]:
    """`validate_file` for bytes already read (a pipe can be read only once)."""
    return _finish(*check_bytes(raw, file), strict)


def _finish(asm: Asm | None, diags: list[Diagnostic], strict: bool) -> tuple[Asm | None, list[Diagnostic]]:
    if strict:
        diags = [
            Diagnostic(d.code, d.message, d.span, d.hint, d.notes, Severity.ERROR)
            if d.level is Severity.WARNING else d
            for d in diags
        ]
    return asm, finalize(diags)
