"""Checks: environment meshes resolve inside pybullet_data, by the scene's own resolver, so
`mpc validate` refuses what `mpc run` would (an absolute or `../` path, a link out)."""

from __future__ import annotations

from collections.abc import Iterator

from mpc.asm.model import Asm
from mpc.diagnostics import Diagnostic, DiagnosticError


def mesh_rules(asm: Asm) -> Iterator[Diagnostic]:
    """A diagnostic (MPC704) for each mesh object or obstacle whose URDF is not in pybullet_data."""
    for group in ("objects", "obstacles"):
        for i, obj in enumerate(getattr(asm.environment, group)):
            mesh = obj.data.get("mesh")
            if obj.shape == "mesh" and isinstance(mesh, str):
                yield from _mesh(asm, (group, i), obj.name, mesh)


def _mesh(asm: Asm, at: tuple[str, int], name: str, mesh: str) -> Iterator[Diagnostic]:
    from mpc.sim.world.scene import mesh_path  # the resolver `mpc run` uses

    try:
        mesh_path(mesh)
    except DiagnosticError as err:
        d = err.diagnostics[0]
        yield Diagnostic(d.code, f"{at[0][:-1]} '{name}': {d.message}",
                         asm.spans.at(("environment", *at, "mesh")), d.hint)
