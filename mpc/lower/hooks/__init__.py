"""Lowering: optional per-embodiment factory hooks, `mpc/lower/hooks/<embodiment>.py`.

A hook module may define, each taking `(state, obj, embodiment)` and returning None to keep
the description's choice:
  - `choose_controller(...) -> str | None`: a controller name from the catalogue;
  - `hand_shape(...) -> str | None`: the abstract hand shape when the state names none.
"""
