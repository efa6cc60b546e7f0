"""The command line: a thin click layer that parses options, calls the library, prints, picks exit codes."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from mpc import __version__
from mpc.cli_experiment import embodiment, experiment
from mpc.cli_support import (
    FAILED,
    OK,
    RUN_SEED,
    USAGE,
    BadRunInput,
    Failed,
    Reported,
    Reporter,
    _check_inputs,
    _check_outputs,
    _counts,
    _file_target,
    _no_gc,
    _target_input,
    embodiments_option,
    format_option,
    reporting,
    sarif_format_option,
)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mpc")
def cli() -> None:
    """mpc: compile abstract manipulation state machines (ASMs) for real robots and run them."""


# --- validate -----------------------------------------------------------------------------
@cli.command()
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option("--strict", is_flag=True, help="treat warnings as errors")
@sarif_format_option
@reporting("list")
def validate(files: tuple[str, ...], strict: bool, rep: Reporter) -> int:
    """Check ASM files (XML or YAML): schema, graph and parameter checks."""
    from mpc.check import validate_file
    from mpc.diagnostics import has_errors
    from mpc.fileio import input_problems

    failed = False
    for file in files:
        missing = input_problems([(file, "task file")])  # reported, and the other files go on
        if missing:
            failed = True
            rep.report(missing)
            rep.say(f"{file}: invalid ({_counts(missing)})")
            continue
        with _no_gc():
            _, diags = validate_file(file, strict=strict)
        failed |= has_errors(diags)
        rep.report(diags)
        rep.say(f"{file}: {'invalid' if has_errors(diags) else 'ok'} ({_counts(diags)})")
    return FAILED if failed else OK


def _front_end(file: str, rep: Reporter, *, only_if_invalid: bool = False,
               raw: bytes | None = None) -> Any:
    """Validate `file` (or its bytes `raw`, already read) and report its diagnostics (with
    `only_if_invalid`, only when it has errors); the model, or Reported when it has errors."""
    from mpc.check import validate_bytes, validate_file
    from mpc.diagnostics import has_errors

    with _no_gc():
        asm, diags = validate_file(file) if raw is None else validate_bytes(raw, file)
    if has_errors(diags) or not only_if_invalid:
        rep.report(diags)
    if has_errors(diags) or asm is None:
        raise Reported
    return asm


def _compile(asm: Any, target: str, rep: Reporter) -> dict[str, Any]:
    from mpc.lower import compile_asm

    bundle, diags = compile_asm(asm, target)
    rep.report(diags)
    if bundle is None:
        raise Reported
    return bundle


# --- compile ------------------------------------------------------------------------------
@cli.command("compile")
@embodiments_option
@click.argument("file", type=click.Path())
@click.option("--target", "-t", required=True,
              help="embodiment name (see `mpc targets`) or a description file")
@click.option("--output", "-o", type=click.Path(),
              help="default: ./<stem>.<target>.bundle.json")
@sarif_format_option
@reporting("list")
def compile_cmd(file: str, target: str, output: str | None, rep: Reporter) -> None:
    """Lower an ASM through an embodiment description into an FSM bundle."""
    from mpc import bundle as bundles
    from mpc.fileio import check_distinct, check_output, writes_through

    _check_inputs((file, "task file"), (_target_input(target), "embodiment description"))
    if output is not None:
        _check_outputs(lambda: check_output(output, what="bundle"),
                       lambda: check_distinct([(output, "bundle")], [file, _file_target(target)]))
        if writes_through(output):  # -o /dev/stdout: the bundle alone on stdout
            rep.pipe()
    asm = _front_end(file, rep)
    bundle = _compile(asm, target, rep)
    out = Path(output) if output else Path(f"{Path(file).stem}.{bundle['target']}.bundle.json")
    bundles.write(out, bundle)
    states, transitions = len(bundle["fsm"]["states"]), len(bundle["fsm"]["transitions"])
    rep.say(f"wrote {out} ({bundle['target']}: {states} states, {transitions} transitions)")


# --- targets and explain ------------------------------------------------------------------
@cli.command()
@embodiments_option
@click.option("--task", type=click.Path(),
              help="tell for each target whether it compiles")
@sarif_format_option
@reporting("result")
def targets(task: str | None, rep: Reporter) -> None:
    """The embodiments mpc can compile for; with --task, the task's portability matrix.

    With --format sarif (needs --task) the output is the task's own diagnostics."""
    from mpc import lower
    from mpc.lower import report

    _check_inputs((task, "task file"))
    if task is None:
        if rep.fmt == "sarif":
            raise click.UsageError("--format sarif needs --task")
        rows, skipped = lower.targets()
        rep.err = True  # warnings on stderr: stdout carries the table (or the JSON rows)
        rep.report(skipped)
        rep.result(rows, report.targets_text(rows))
        return
    asm = _front_end(task, rep, only_if_invalid=rep.fmt != "sarif")
    rows = lower.portability(asm)
    rep.result(rows, report.portability_text(rows))


@cli.command()
@embodiments_option
@click.option("--target", "-t", required=True, help="embodiment name or description file")
@format_option
@reporting("result")
def explain(target: str, rep: Reporter) -> None:
    """How an embodiment maps each abstract primitive and event (the paper's Tables 3 and 5)."""
    from mpc import lower
    from mpc.lower import report

    _check_inputs((_target_input(target), "embodiment description"))
    info = lower.explain(target)
    rep.result(info, report.explain_text(info))


# --- render -------------------------------------------------------------------------------
def _read_input(file: str) -> tuple[Any, bytes]:
    """FILE read once (bounded: a pipe works, /dev/zero does not fill memory), told apart by its
    content: (the verified bundle, its bytes) or (None, the ASM's bytes); DiagnosticError when
    unusable."""
    from mpc import bundle as bundles
    from mpc.strictload import MAX_ASM_BYTES, MAX_BUNDLE_BYTES, read_bounded

    def limit(head: bytes) -> int:
        return MAX_BUNDLE_BYTES if bundles.looks_like_bundle(head) else MAX_ASM_BYTES

    raw = read_bounded(file, MAX_BUNDLE_BYTES, "task or bundle", limit)
    if not bundles.looks_like_bundle(raw):
        return None, raw
    return bundles.parse(raw, file), raw


def _bundle_locator(raw: bytes, file: str) -> Any:
    """Where a path of a bundle's ASM (("environment", "objects", 0, "position")) is written in
    the bundle file `raw` (mpc.strictload.json_span: the file as a whole when not found)."""
    from mpc.strictload import json_span

    return lambda path: json_span(raw, file, ("asm", *path))


def _read_trace(file: str) -> dict[str, Any]:
    """A run's trace, read by the strict loader; DiagnosticError when it is not one."""
    from mpc.diagnostics import BAD_TRACE, Diagnostic, DiagnosticError, Span
    from mpc.render.trace_check import shape_problems
    from mpc.strictload import MAX_TRACE_BYTES, json_span, load_json, read_bounded

    raw = read_bounded(file, MAX_TRACE_BYTES, "trace")
    trace = load_json(raw, file).data
    if not isinstance(trace, dict) or not isinstance(trace.get("visited"), list):
        raise DiagnosticError.of(BAD_TRACE, "not a run trace (no \"visited\" list)", Span.of_file(file),
                                 "give the JSON that `mpc run --trace FILE` wrote")
    found = [Diagnostic(BAD_TRACE, f"not a run trace: {message}", json_span(raw, file, path),
                        "give the JSON that `mpc run --trace FILE` wrote, unedited")
             for path, message in list(shape_problems(trace))[:20]]
    if found:
        raise DiagnosticError(found)
    return trace


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--output", "-o", required=True, type=click.Path(),
              help="the diagram: .svg, .png, .pdf (need graphviz's dot), .dot or .mmd")
@click.option("--trace", "trace_file", type=click.Path(),
              help="a run's trace (from `mpc run --trace`) to highlight")
@format_option
@reporting("result", err=True)
def render(file: str, output: str, trace_file: str | None, rep: Reporter) -> None:
    """Draw an ASM, a bundle, or a run's path through them."""
    from mpc.fileio import check_distinct, check_output
    from mpc.render import SUFFIXES, render_to_file

    _check_inputs((file, "task or bundle"), (trace_file, "trace"))
    _check_outputs(lambda: check_output(output, suffixes=SUFFIXES, what="diagram"),
                   lambda: check_distinct([(output, "diagram")], [file, trace_file]))
    data, raw = _read_input(file)
    if data is None:
        data = _front_end(file, rep, only_if_invalid=True, raw=raw).to_data()
    trace = _read_trace(trace_file) if trace_file else None
    render_to_file(data, Path(output), trace=trace)
    rep.say(f"wrote {output}")


# --- run ----------------------------------------------------------------------------------
@cli.command()
@embodiments_option
@click.argument("file", type=click.Path())
@click.option("--target", "-t", help="compile FILE (an ASM) for this embodiment in memory")
@click.option("--seed", type=RUN_SEED, default=0, show_default=True,
              help="seed of sensor noise and the scene")
@click.option("--scene", type=click.Path(), help="a scene file (YAML)")
@click.option("--max-time", type=click.FloatRange(min=0.1), default=120.0, show_default=True,
              help="simulated seconds after which the run ends in failure")
@click.option("--max-wall", type=float, default=None,
              help="wall-clock seconds after which the run ends in failure [default: 20 x --max-time]")
@click.option("--inject", multiple=True, metavar="FAULT@STATE",
              help="force hardware_failure or grasp_lost when STATE is entered (repeatable)")
@click.option("--trace", "trace_out", type=click.Path(), help="write the trace as JSON")
@click.option("--record", type=click.Path(), help="record the run as a GIF")
@click.option("--gui", is_flag=True, help="open a PyBullet window")
@format_option
@reporting("result", err=True, bad_input=BadRunInput)
def run(file: str, target: str | None, seed: int, scene: str | None, max_time: float,
        max_wall: float | None, inject: tuple[str, ...], trace_out: str | None, record: str | None,
        gui: bool, rep: Reporter) -> int:
    """Execute a bundle (or an ASM with --target) in PyBullet with reactive controllers."""
    from mpc.diagnostics import NEEDS_TARGET, DiagnosticError, Span
    from mpc.fileio import check_distinct, check_output
    from mpc.sim.execution.runner import check_recording

    _check_inputs((file, "bundle or task"), (scene, "scene file"),
                  (_target_input(target), "embodiment description"))
    _check_outputs(lambda: trace_out is None or check_output(trace_out, what="trace"),
                   lambda: record is None or check_recording(record),
                   lambda: check_distinct([(trace_out, "trace"), (record, "recording")],
                                          [file, scene, _file_target(target)]))
    bundle, raw = _read_input(file)
    if bundle is None and target is None:
        _front_end(file, rep, only_if_invalid=True, raw=raw)  # garbage is not "an ASM": its errors
        raise DiagnosticError.of(NEEDS_TARGET, "this is an ASM: name the robot to run it on",
                                 Span.of_file(file), "add --target NAME, or compile it first")
    if bundle is None:
        asm = _front_end(file, rep, raw=raw)
        bundle, locate = _compile(asm, target, rep), asm.spans.at
    elif target is not None and target != bundle.get("target"):
        from mpc.diagnostics import ROBOT_MISMATCH

        raise DiagnosticError.of(ROBOT_MISMATCH, f"this bundle was compiled for "
                                 f"'{bundle.get('target')}', not for '{target}'", Span.of_file(file),
                                 f"drop --target, or run the ASM with --target {target}")
    else:  # a path of the bundle's ASM, where the bundle file writes it (it keeps no task spans)
        locate = _bundle_locator(raw, file)
    from mpc.sim.execution.runner import run as run_bundle
    from mpc.sim.execution.runner import trace_text
    from mpc.sim.execution.trace import write as write_trace

    trace = run_bundle(bundle, seed=seed, scene=scene, max_time=max_time, inject=inject,
                       record=record, gui=gui, max_wall=max_wall, locate=locate)
    if trace_out:
        write_trace(trace_out, trace)
    rep.result(trace, trace_text(trace).rstrip("\n"), sort_keys=True)
    for path, what in ((trace_out, "trace"), (record, "recording")):
        if path:
            rep.say(f"wrote {what} {path}")
    return OK if trace["outcome"] == "success" else FAILED


# --- experiment and embodiment: their own module (mpc/cli_experiment.py) -------------------
cli.add_command(experiment)
cli.add_command(embodiment)


LIST_COMMANDS = ("validate", "compile")  # their JSON output is the list of diagnostics


def _requested_format(argv: list[str]) -> str | None:
    """The `--format` of a command line click may not have parsed (None when not given)."""
    fmt = next((a.split("=", 1)[1] for a in argv if a.startswith("--format=")), None)
    if fmt is None and "--format" in argv[:-1]:
        fmt = argv[argv.index("--format") + 1]
    return fmt


def _report_outside(diagnostic: Any, argv: list[str]) -> bool:
    """Report a diagnostic raised outside any command's Reporter (a refused command line, an
    internal bug) in the `--format` asked for; False when that is text (the caller prints)."""
    from mpc.formatters import FORMATTERS

    fmt = _requested_format(argv)
    if fmt not in FORMATTERS or fmt == "text":
        return False
    command = next((a for a in argv if not a.startswith("-")), "")
    shape = "list" if command in LIST_COMMANDS else "result"
    click.echo(FORMATTERS[fmt]().document([diagnostic], shape=shape))
    return True


def _usage_error(e: click.ClickException, argv: list[str]) -> None:
    """A command line click refused: click's own text, or a coded diagnostic in the `--format`
    asked for (so a tool reading JSON or SARIF gets JSON or SARIF for this error too)."""
    from mpc.diagnostics import NO_FILE, USAGE, Diagnostic

    if not _report_outside(Diagnostic(USAGE, e.format_message(), NO_FILE, "see mpc COMMAND --help"), argv):
        e.show()


def _internal_error(e: Exception, argv: list[str]) -> None:
    """A bug in mpc: say so and where, never show a traceback; JSON/SARIF when asked for."""
    import traceback

    from mpc.diagnostics import INTERNAL, NO_FILE, Diagnostic

    where = traceback.extract_tb(e.__traceback__)[-1]
    message = f"internal error: {type(e).__name__}: {e} (at {Path(where.filename).name}:{where.lineno})"
    hint = "please report it with the input file and the command line"
    if not _report_outside(Diagnostic(INTERNAL, message, NO_FILE, hint), argv):
        click.echo(f"mpc: {message}; {hint}", err=True)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and map outcomes to exit codes in one place: 0 ok, 1 input errors or a failed
    run, 2 usage (and `mpc run`'s bad input)."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        cli.main(args=args, prog_name="mpc", standalone_mode=False)
    except BadRunInput:
        return USAGE
    except Failed:
        return FAILED
    except click.exceptions.Exit as e:
        return int(e.exit_code)
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return FAILED
    except click.ClickException as e:
        _usage_error(e, args)
        return USAGE if isinstance(e, click.UsageError) else FAILED
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return FAILED
    except Exception as e:  # an internal bug: say so, never show a traceback to the user
        _internal_error(e, args)
        return FAILED
    return OK


def entry() -> None:
    sys.exit(main())


if __name__ == "__main__":
    entry()
