"""The command line: a thin click layer that parses options, calls the library, prints, picks exit codes."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from mpc import __version__

OK, FAILED, USAGE = 0, 1, 2


class Failed(Exception):
    """The input had errors or the run failed: exit 1 (the message was already printed)."""


format_option = click.option(
    "--format", "fmt", type=click.Choice(["text", "json"]), default="text", show_default=True,
    help="text for people, json for tools",
)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mpc")
def cli() -> None:
    """mpc: compile abstract manipulation state machines (ASMs) for real robots and run them."""


# --- diagnostics output -------------------------------------------------------------------
def _colour(text: str, level: str) -> str:
    colours = {"error": "red", "warning": "yellow", "note": "cyan"}
    return click.style(text, fg=colours.get(level), bold=True)


def format_diagnostic(d: Any, line_text: str) -> str:
    level = d.level.value
    head = f"{d.span.file}:{d.span.line}:{d.span.col}: {_colour(f'{level}[{d.code.code}]', level)} {d.message}"
    lines = [head]
    if line_text:
        gutter = " " * len(str(d.span.line))
        caret_pad = "".join("\t" if ch == "\t" else " " for ch in line_text[: max(d.span.col - 1, 0)])
        lines += [f"{gutter} |", f"{d.span.line} | {line_text}", f"{gutter} | {caret_pad}^"]
    gutter = " " * len(str(d.span.line))
    if d.hint:
        lines.append(f"{gutter} = help: {d.hint}")
    lines += [f"{gutter} = note: {n}" for n in d.notes]
    return "\n".join(lines)


def print_diagnostics(diags: list[Any], fmt: str, *, json_out: list[Any] | None = None) -> None:
    """Text to stderr-free stdout for people; JSON objects collected for tools."""
    if fmt == "json":
        if json_out is not None:
            json_out.extend(d.to_data() for d in diags)
        return
    from mpc.asm.read import source_line

    cache: dict[tuple[str, int], str] = {}
    for d in diags:
        key = (d.span.file, d.span.line)
        if key not in cache:
            cache[key] = source_line(*key)
        click.echo(format_diagnostic(d, cache[key]))
        click.echo()


def _counts(diags: list[Any]) -> str:
    from collections import Counter

    c = Counter(d.level.value for d in diags)
    parts = [f"{c[k]} {k}{'s' if c[k] != 1 else ''}" for k in ("error", "warning", "note") if c[k]]
    return ", ".join(parts) or "no problems"


# --- validate -----------------------------------------------------------------------------
@cli.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@click.option("--strict", is_flag=True, help="treat warnings as errors")
@format_option
def validate(files: tuple[str, ...], strict: bool, fmt: str) -> None:
    """Check ASM files (XML or YAML): schema, graph and parameter checks."""
    from mpc.check import validate_file
    from mpc.diagnostics import has_errors

    collected: list[Any] = []
    failed = False
    for file in files:
        _, diags = validate_file(file, strict=strict)
        failed |= has_errors(diags)
        print_diagnostics(diags, fmt, json_out=collected)
        if fmt == "text":
            status = "invalid" if has_errors(diags) else "ok"
            click.echo(f"{file}: {status} ({_counts(diags)})")
    if fmt == "json":
        click.echo(json.dumps(collected, indent=2))
    if failed:
        raise Failed


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and map outcomes to exit codes in one place: 0 ok, 1 input errors, 2 usage."""
    try:
        cli.main(args=argv, prog_name="mpc", standalone_mode=False)
    except Failed:
        return FAILED
    except click.exceptions.Exit as e:
        return int(e.exit_code)
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return FAILED
    except click.ClickException as e:
        e.show()
        return USAGE if isinstance(e, click.UsageError) else FAILED
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return FAILED
    except Exception as e:  # an internal bug: say so, never show a traceback to the user
        import traceback

        where = traceback.extract_tb(e.__traceback__)[-1]
        click.echo(
            f"mpc: internal error: {type(e).__name__}: {e} (at {Path(where.filename).name}:{where.lineno}); "
            "please report it with the input file", err=True,
        )
        return FAILED
    return OK


def entry() -> None:
    sys.exit(main())


if __name__ == "__main__":
    entry()
