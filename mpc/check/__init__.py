"""Checks: the schema, the graph (networkx) and the parameters; every diagnostic of a file in one run."""

from __future__ import annotations

from pathlib import Path

from mpc.asm.model import Asm
from mpc.diagnostics import Diagnostic, Severity, finalize


def check_asm(asm: Asm) -> list[Diagnostic]:
    """Graph and parameter diagnostics of a model (schema diagnostics come with reading)."""
    from mpc.check import graph, params

    g = graph.state_graph(asm)
    out: list[Diagnostic] = []
    for rule in graph.RULES:
        out.extend(rule(asm, g))
    for state in asm.states:
        for state_rule in params.STATE_RULES:
            out.extend(state_rule(asm, state))
    out.extend(params.environment_rules(asm))
    return out


def validate_file(path: str | Path, strict: bool = False) -> tuple[Asm | None, list[Diagnostic]]:
    """Read and check one file: the model (None if unreadable) and all its diagnostics, sorted."""
    from mpc.asm import load

    return _checked(*load(path), strict)


def validate_bytes(raw: bytes, file: str, strict: bool = False) -> tuple[Asm | None, list[Diagnostic]]:
    """`validate_file` for bytes already read (a pipe can be read only once)."""
    from mpc.asm import read_bytes

    return _checked(*read_bytes(raw, file), strict)


def _checked(asm: Asm | None, diags: list[Diagnostic], strict: bool) -> tuple[Asm | None, list[Diagnostic]]:
    if asm is not None:
        diags = diags + check_asm(asm)
    if strict:
        diags = [
            Diagnostic(d.code, d.message, d.span, d.hint, d.notes, Severity.ERROR)
            if d.level is Severity.WARNING else d
            for d in diags
        ]
    return asm, finalize(diags)
