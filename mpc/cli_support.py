"""The command line's shared parts (mpc.cli and mpc.cli_experiment use them): exit codes,
shared options, the `Reporter` every command prints through and the `reporting` decorator that
maps outcomes to exit codes."""

from __future__ import annotations

import contextlib
import functools
import gc
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click

OK, FAILED, USAGE = 0, 1, 2


class Failed(Exception):
    """The input had errors or the run failed: exit 1 (the diagnostics were already reported)."""


class BadRunInput(Failed):
    """`mpc run` was given input it cannot run (an invalid task, bundle or scene): exit 2, so a
    caller can tell bad input from a run that failed (issue: 0 success, 1 failure, 2 bad input)."""


def _format_option(*names: str) -> Any:
    return click.option("--format", "fmt", type=click.Choice(list(names)), default="text",
                        show_default=True, help=f"{' / '.join(names)}: text for people, the rest for tools")


format_option = _format_option("text", "json")
sarif_format_option = _format_option("text", "json", "sarif")


def _add_embodiments(ctx: click.Context, param: click.Parameter, value: tuple[str, ...]) -> None:
    from mpc.lower.embodiment import add_embodiment_dirs

    add_embodiment_dirs(value)


embodiments_option = click.option(
    "--embodiments", multiple=True, type=click.Path(exists=True, file_okay=False),
    expose_value=False, callback=_add_embodiments, is_eager=True,
    help="a folder of your robots' descriptions (repeatable; also MPC_EMBODIMENTS)")


# --- diagnostics output -------------------------------------------------------------------
class Seed(click.ParamType):
    """A whole number in ASCII digits (int() also takes other scripts' digits); the range is
    the runner's and the campaigns' check (MPC802)."""

    name = "integer"

    def __init__(self, signed: bool = False) -> None:
        self.signed = signed   # `mpc run` leaves a negative seed to the runner's MPC802

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> int:
        text = str(value)
        digits = text[1:] if self.signed and text.startswith("-") else text
        if not (digits.isascii() and digits.isdigit()) or int(digits) >= 2 ** 64:
            self.fail(f"{value!r} is not a seed: give a whole number from 0 to {2 ** 64 - 1} "
                      "in ASCII digits", param, ctx)
        return int(text)


SEED, RUN_SEED = Seed(), Seed(signed=True)


class Reporter:
    """The one path from diagnostics to the terminal in an invocation, through the formatter that
    `--format` names. Text is printed as it comes (on stderr with `err`: stdout then carries a
    result); json and sarif print one document on stdout when the command ends (`finish`).

    `shape` "list": the output is the diagnostics (validate, compile); "result": the command has
    a result of its own and its errors come as `{"diagnostics": [...]}` instead."""

    def __init__(self, fmt: str, shape: str = "result", *, err: bool = False) -> None:
        from mpc.formatters import FORMATTERS

        self.formatter = FORMATTERS[fmt]()
        self.fmt, self.shape, self.err = fmt, shape, err
        self.piped = False  # stdout carries the output itself (-o /dev/stdout): all else on stderr
        self.collected: list[Any] = []

    def pipe(self) -> None:
        self.piped = self.err = True

    @property
    def text(self) -> bool:
        return self.formatter.streams

    def report(self, diagnostics: Any) -> None:
        if not diagnostics:
            return
        if self.text:
            echo(self.formatter.batch(list(diagnostics)), err=self.err, nl=False)
        else:
            self.collected.extend(diagnostics)

    def say(self, line: str) -> None:
        """A line for people (a status, "wrote FILE"): text only."""
        if self.text:
            echo(line, err=self.piped)

    def result(self, data: Any, text: str, *, sort_keys: bool = False) -> None:
        """The command's result: `text` for people, `data` as JSON for tools (not in sarif)."""
        if self.text:
            echo(text)
        elif self.fmt == "json":
            from mpc.diagnostics import valid_data
            from mpc.fileio import json_text

            out = json_text(data, indent=2, sort_keys=sort_keys)
            if "\\ud" in out:  # a lone surrogate escaped: a file name that is not UTF-8
                out = json_text(valid_data(data), indent=2, sort_keys=sort_keys)
            echo(out)

    def finish(self, *, failed: bool) -> None:
        if self.text or (self.fmt == "json" and self.shape == "result" and not failed):
            return
        echo(self.formatter.document(self.collected, shape=self.shape), err=self.piped)


def echo(text: str | None, **options: Any) -> None:
    """click.echo of `text` made valid Unicode (mpc.diagnostics.valid_text): a file name that is
    not UTF-8 printed as is was an internal error on a strict UTF-8 stdout
    (PYTHONIOENCODING=utf-8, a pipe into a tool), and mojibake on a terminal."""
    from mpc.diagnostics import valid_text

    click.echo(None if text is None else valid_text(text), **options)


class Reported(Exception):
    """Errors that were reported already: the command ends as failed."""


class Refused(Exception):
    """Diagnostics of a check made before any work (an output path): exit 2 like a usage error."""

    def __init__(self, diagnostics: Any) -> None:
        super().__init__()
        self.diagnostics = diagnostics


def _file_target(target: str | None) -> str | None:
    """`--target` when it names a description file (an input), else None."""
    return target if target is not None and Path(target).is_file() else None


def _target_input(target: str | None) -> str | None:
    """`--target` when it is meant as a description file: not a known embodiment's name, and an
    existing path or one written as a path (a suffix or a folder: `my_arm.yaml`, `robots/x`).
    A bare unknown name stays the compiler's MPC306 with its "did you mean"."""
    if target is None:
        return None
    from mpc.lower.embodiment import list_embodiments

    if target in list_embodiments():
        return None
    looks_like_path = bool(Path(target).suffix) or "/" in target or os.sep in target
    return target if looks_like_path or os.path.lexists(target) else None


def _check_inputs(*inputs: tuple[str | None, str]) -> None:
    """Every input file is there to be read, before any work (mpc.fileio.check_inputs): a
    missing, unreadable or directory input is MPC007 with its path, an error in the input."""
    from mpc.fileio import check_inputs

    check_inputs(inputs)


def _check_outputs(*checks: Any) -> None:
    """Run the library's output checks (mpc.fileio) before any work; Refused when one fails."""
    from mpc.diagnostics import DiagnosticError

    try:
        for check in checks:
            check()
    except DiagnosticError as e:
        raise Refused(e.diagnostics) from e


def reporting(shape: str = "result", *, err: bool = False, bad_input: type[Failed] = Failed) -> Any:
    """Run a command with a Reporter (its `fmt` option becomes `rep`): every DiagnosticError it
    raises is reported through the formatter and ends it with `bad_input`; a command returns
    FAILED to fail without errors to report (a run that ended in failure)."""

    def decorate(fn: Any) -> Any:
        @functools.wraps(fn)
        def command(*args: Any, fmt: str, **kwargs: Any) -> None:
            from mpc.diagnostics import DiagnosticError

            rep = Reporter(fmt, shape, err=err)
            try:
                status = fn(*args, rep=rep, **kwargs)
            except (DiagnosticError, Refused) as e:
                if isinstance(e, Refused):  # refused before any work: text on stderr
                    rep.err = True
                rep.report(e.diagnostics)
                rep.finish(failed=True)
                raise (BadRunInput if isinstance(e, Refused) else bad_input) from e
            except Reported as e:
                rep.finish(failed=True)
                raise bad_input from e
            rep.finish(failed=False)
            if status == FAILED:
                raise Failed

        return command

    return decorate


def _counts(diags: list[Any]) -> str:
    from collections import Counter

    c = Counter(d.level.value for d in diags)
    parts = [f"{c[k]} {k}{'s' if c[k] != 1 else ''}" for k in ("error", "warning", "note") if c[k]]
    return ", ".join(parts) or "no problems"


@contextlib.contextmanager
def _no_gc() -> Iterator[None]:
    """Pause the cyclic garbage collector while a big model is built (it has no cycles to find):
    with it running, reading a 100,000-state file spends most of its time in collections."""
    gc.disable()
    try:
        yield
    finally:
        gc.enable()
