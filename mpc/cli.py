"""The command line: a thin click layer that parses options, calls the library, prints, picks exit codes."""

from __future__ import annotations

import contextlib
import gc
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click

from mpc import __version__

OK, FAILED, USAGE = 0, 1, 2


class Failed(Exception):
    """The input had errors or the run failed: exit 1 (the message was already printed)."""


class BadRunInput(Failed):
    """`mpc run` was given input it cannot run (an invalid task, bundle or scene): exit 2, so a
    caller can tell bad input from a run that failed (issue: 0 success, 1 failure, 2 bad input)."""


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
    where = f"{d.span.file}:{d.span.line}:{d.span.col}"
    head = f"{where}: {_colour(f'{level}[{d.code.code}]', level)} {d.message}"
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


def print_diagnostics(diags: list[Any], fmt: str, *, json_out: list[Any] | None = None,
                      err: bool = False) -> None:
    """Text for people (on stderr when stdout carries other output); JSON objects collected for tools."""
    if fmt == "json":
        if json_out is not None:
            json_out.extend(d.to_data() for d in diags)
        return
    if fmt == "quiet":
        return
    from mpc.asm.read import source_line

    cache: dict[tuple[str, int], str] = {}
    for d in diags:
        key = (d.span.file, d.span.line)
        if key not in cache:
            cache[key] = source_line(*key)
        click.echo(format_diagnostic(d, cache[key]), err=err)
        click.echo(err=err)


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
        with _no_gc():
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


def _front_end(file: str, fmt: str, collected: list[Any], *, err: bool = False,
               only_if_invalid: bool = False, raw: bytes | None = None) -> Any:
    """Validate `file` (or its bytes `raw`, already read); print its diagnostics (with
    `only_if_invalid`, only when it has errors); return the model, or raise Failed when it has errors."""
    from mpc.check import validate_bytes, validate_file
    from mpc.diagnostics import has_errors

    with _no_gc():
        asm, diags = validate_file(file) if raw is None else validate_bytes(raw, file)
    if has_errors(diags) or not only_if_invalid:
        print_diagnostics(diags, fmt, json_out=collected, err=err)
    if has_errors(diags) or asm is None:
        _flush_json(fmt, collected, err=err)
        raise Failed
    return asm


def _check_outputs(fmt: str, *checks: Any) -> None:
    """Run the library's output checks (mpc.fileio) before any work; their diagnostics exit 2."""
    from mpc.diagnostics import DiagnosticError

    try:
        for check in checks:
            check()
    except DiagnosticError as e:
        _refused(e, fmt, [])
        raise BadRunInput from e


def _flush_json(fmt: str, collected: list[Any], *, err: bool = False) -> None:
    if fmt == "json":
        click.echo(json.dumps(collected, indent=2), err=err)


def _compile(asm: Any, target: str, fmt: str, collected: list[Any], *, err: bool = False) -> dict[str, Any]:
    from mpc.lower import compile_asm

    bundle, diags = compile_asm(asm, target)
    print_diagnostics(diags, fmt, json_out=collected, err=err)
    if bundle is None:
        _flush_json(fmt, collected, err=err)
        raise Failed
    return bundle


# --- compile ------------------------------------------------------------------------------
@cli.command("compile")
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--target", "-t", required=True,
              help="embodiment name (see `mpc targets`) or a description file")
@click.option("--output", "-o", type=click.Path(dir_okay=False),
              help="default: ./<stem>.<target>.bundle.json")
@format_option
def compile_cmd(file: str, target: str, output: str | None, fmt: str) -> None:
    """Lower an ASM through an embodiment description into an FSM bundle."""
    from mpc import bundle as bundles
    from mpc.fileio import check_output, writes_through

    if output is not None:
        _check_outputs(fmt, lambda: check_output(output, what="bundle"))
    piped = output is not None and writes_through(output)  # -o /dev/stdout: the bundle alone
    collected: list[Any] = []
    asm = _front_end(file, fmt, collected, err=piped)
    bundle = _compile(asm, target, fmt, collected, err=piped)
    out = Path(output) if output else Path(f"{Path(file).stem}.{bundle['target']}.bundle.json")
    bundles.write(out, bundle)
    if fmt == "json":
        _flush_json(fmt, collected, err=piped)
    else:
        states, transitions = len(bundle["fsm"]["states"]), len(bundle["fsm"]["transitions"])
        click.echo(f"wrote {out} ({bundle['target']}: {states} states, {transitions} transitions)",
                   err=piped)


# --- targets and explain ------------------------------------------------------------------
@cli.command()
@click.option("--task", type=click.Path(exists=True, dir_okay=False),
              help="tell for each target whether it compiles")
@format_option
def targets(task: str | None, fmt: str) -> None:
    """The embodiments mpc can compile for; with --task, the task's portability matrix."""
    from mpc import lower
    from mpc.lower import report

    if task is None:
        rows = lower.targets()
        click.echo(json.dumps(rows, indent=2) if fmt == "json" else report.targets_text(rows))
        return
    collected: list[Any] = []
    asm = _front_end(task, "json" if fmt == "json" else "quiet", collected)
    rows = lower.portability(asm)
    click.echo(json.dumps(rows, indent=2) if fmt == "json" else report.portability_text(rows))


@cli.command()
@click.option("--target", "-t", required=True, help="embodiment name or description file")
@format_option
def explain(target: str, fmt: str) -> None:
    """How an embodiment maps each abstract primitive and event (the paper's Tables 3 and 5)."""
    from mpc import lower
    from mpc.lower import report

    try:
        info = lower.explain(target)
    except lower.EmbodimentError as e:
        print_diagnostics(list(e.diagnostics), fmt if fmt == "text" else "text")
        raise Failed from e
    click.echo(json.dumps(info, indent=2) if fmt == "json" else report.explain_text(info))


# --- render -------------------------------------------------------------------------------
def _refused(e: Any, fmt: str, collected: list[Any], *, err: bool = True) -> Failed:
    """Print a DiagnosticError's diagnostics (JSON collected and flushed); the Failed to raise."""
    print_diagnostics(list(e.diagnostics), fmt, json_out=collected, err=err)
    _flush_json(fmt, collected, err=err)
    return Failed()


def _read_input(file: str, fmt: str, collected: list[Any], *, err: bool = False) -> tuple[Any, bytes | None]:
    """FILE read once (bounded: a pipe works, /dev/zero does not fill memory), told apart by its
    content: (the verified bundle, None) or (None, the ASM's bytes). Failed when unusable."""
    from mpc import bundle as bundles
    from mpc.diagnostics import DiagnosticError
    from mpc.strictload import MAX_ASM_BYTES, MAX_BUNDLE_BYTES, read_bounded

    def limit(head: bytes) -> int:
        return MAX_BUNDLE_BYTES if bundles.looks_like_bundle(head) else MAX_ASM_BYTES

    try:
        raw = read_bounded(file, MAX_BUNDLE_BYTES, "task or bundle", limit)
        if not bundles.looks_like_bundle(raw):
            return None, raw
        return bundles.parse(raw, file), None
    except DiagnosticError as e:
        raise _refused(e, fmt, collected, err=err) from e
    except bundles.BundleError as e:
        click.echo(f"error[MPC601]: {e}", err=True)
        raise Failed from e


def _read_trace(file: str, fmt: str, collected: list[Any]) -> dict[str, Any]:
    from mpc.diagnostics import UNKNOWN_FORMAT, Diagnostic, DiagnosticError, Span
    from mpc.strictload import MAX_TRACE_BYTES, load_json, read_bounded

    try:
        trace = load_json(read_bounded(file, MAX_TRACE_BYTES, "trace"), file).data
        if not isinstance(trace, dict) or not isinstance(trace.get("visited"), list):
            hint = "give the JSON that `mpc run --trace FILE` wrote"
            raise DiagnosticError(Diagnostic(UNKNOWN_FORMAT, "not a run trace (no \"visited\" list)",
                                             Span(file), hint))
    except DiagnosticError as e:
        raise _refused(e, fmt, collected) from e
    return trace


@cli.command()
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False),
              help="the diagram: .svg, .png, .pdf (need graphviz's dot), .dot or .mmd")
@click.option("--trace", "trace_file", type=click.Path(exists=True, dir_okay=False),
              help="a run's trace (from `mpc run --trace`) to highlight")
@format_option
def render(file: str, output: str, trace_file: str | None, fmt: str) -> None:
    """Draw an ASM, a bundle, or a run's path through them."""
    from mpc.fileio import check_output
    from mpc.render import SUFFIXES, RenderError, render_to_file

    _check_outputs(fmt, lambda: check_output(output, suffixes=SUFFIXES, what="diagram"))
    collected: list[Any] = []
    data, raw = _read_input(file, fmt, collected)
    if data is None:
        data = _front_end(file, fmt, collected, only_if_invalid=True, raw=raw).to_data()
    trace = _read_trace(trace_file, fmt, collected) if trace_file else None
    try:
        render_to_file(data, Path(output), trace=trace)
    except RenderError as e:
        click.echo(f"error: {e}", err=True)
        raise Failed from e
    if fmt == "text":
        click.echo(f"wrote {output}")


# --- run ----------------------------------------------------------------------------------
@cli.command()
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--target", "-t", help="compile FILE (an ASM) for this embodiment in memory")
@click.option("--seed", type=int, default=0, show_default=True, help="seed of sensor noise and the scene")
@click.option("--scene", type=click.Path(exists=True, dir_okay=False), help="a scene file (YAML)")
@click.option("--max-time", type=click.FloatRange(min=0.1), default=120.0, show_default=True,
              help="simulated seconds after which the run ends in failure")
@click.option("--inject", multiple=True, metavar="FAULT@STATE",
              help="force hardware_failure or grasp_lost when STATE is entered (repeatable)")
@click.option("--trace", "trace_out", type=click.Path(dir_okay=False), help="write the trace as JSON")
@click.option("--record", type=click.Path(dir_okay=False), help="record the run as a GIF")
@click.option("--gui", is_flag=True, help="open a PyBullet window")
@format_option
def run(file: str, target: str | None, seed: int, scene: str | None, max_time: float,
        inject: tuple[str, ...], trace_out: str | None, record: str | None, gui: bool, fmt: str) -> None:
    """Execute a bundle (or an ASM with --target) in PyBullet with reactive controllers."""
    from mpc.diagnostics import DiagnosticError
    from mpc.fileio import check_output
    from mpc.sim.execution.runner import check_recording

    _check_outputs(fmt, lambda: trace_out is None or check_output(trace_out, what="trace"),
                   lambda: record is None or check_recording(record))
    collected: list[Any] = []
    try:
        bundle, raw = _read_input(file, fmt, collected, err=True)
        if bundle is None and target is None:
            raise click.UsageError("FILE is an ASM: name the robot with --target (or compile it first)")
        if bundle is None:
            asm = _front_end(file, fmt, collected, err=True, raw=raw)
            bundle = _compile(asm, target, fmt, collected, err=True)
    except Failed as e:
        raise BadRunInput from e
    from mpc.sim.execution.runner import RunError, trace_text
    from mpc.sim.execution.runner import run as run_bundle
    from mpc.sim.execution.trace import write as write_trace

    try:
        trace = run_bundle(bundle, seed=seed, scene=scene, max_time=max_time, inject=inject,
                           record=record, gui=gui)
    except RunError as e:
        click.echo(f"error: {e}", err=True)
        raise BadRunInput from e
    except DiagnosticError as e:  # a scene file that cannot be read
        raise BadRunInput from _refused(e, fmt, collected)
    if trace_out:
        write_trace(trace_out, trace)
    if fmt == "json":
        click.echo(json.dumps(trace, indent=2, sort_keys=True))
    else:
        click.echo(trace_text(trace).rstrip("\n"))
        for path, what in ((trace_out, "trace"), (record, "recording")):
            if path:
                click.echo(f"wrote {what} {path}")
    if trace["outcome"] != "success":
        raise Failed


# --- experiment ---------------------------------------------------------------------------
EXPERIMENTS = {
    "grasp": "run_grasp",  # Sec. 5.1: robust vs naive grasp on uji (Table 4, Fig. 12)
    "empty-box": "run_empty_box",  # Sec. 5.2: empty a box, three approach strategies (Fig. 17)
    "cross-embodiment": "run_cross_embodiment",  # Sec. 5.3: push, then pick and place (Figs. 18-19)
}


class _Progress:
    """A progress bar with the time left, on stderr (stdout stays for the summary)."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled and sys.stderr.isatty()
        self.last = ""

    def __call__(self, done: int, total: int, eta: float | None) -> None:
        if not self.enabled and done < total:
            return
        width = 30
        filled = int(width * done / total) if total else width
        left = "" if eta is None else f", {eta:5.0f} s left"
        line = f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total} trials{left}"
        if line != self.last:
            click.echo("\r" + line, nl=done >= total, err=True)
            self.last = line


@cli.command()
@click.argument("name", type=click.Choice(sorted(EXPERIMENTS)))
@click.option("--trials", type=click.IntRange(min=1),
              help="trials per condition (default: the paper's: 10 per object, controller and condition; "
                   "10 runs per strategy; 1 per robot)")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--workers", type=click.IntRange(min=1), help="worker processes (default: all cores)")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), help="default: out/experiment-NAME")
@click.option("--backend", type=click.Choice(["process", "ray", "inline"]), default="process",
              show_default=True, help="ray needs `pip install mpc[ray]`")
@click.option("--address", help="Ray cluster address (with --backend ray)")
@format_option
def experiment(name: str, trials: int | None, seed: int, workers: int | None, out_dir: str | None,
               backend: str, address: str | None, fmt: str) -> None:
    """Reproduce one of the paper's experiments in simulation: grasp (Sec. 5.1), empty-box
    (Sec. 5.2) or cross-embodiment (Sec. 5.3). Resumable: trials already in OUT/results.jsonl
    are not run again."""
    import mpc.experiment as experiments
    from mpc.experiment.campaign import CampaignError
    from mpc.experiment.report import report
    from mpc.fileio import check_output_dir

    out = Path(out_dir or f"out/experiment-{name}")
    _check_outputs(fmt, lambda: check_output_dir(out))
    kwargs: dict[str, Any] = {"seed": seed, "workers": workers, "backend": backend, "address": address,
                              "progress": _Progress(fmt == "text")}
    if trials is not None:
        kwargs["trials_per_condition"] = trials
    from mpc.diagnostics import DiagnosticError

    try:
        summary = getattr(experiments, EXPERIMENTS[name])(out, **kwargs)
    except (CampaignError, ImportError) as e:
        click.echo(f"error: {e}", err=True)
        raise Failed from e
    except DiagnosticError as e:  # a results.jsonl or campaign.json that cannot be read
        raise _refused(e, fmt, []) from e
    if fmt == "json":
        click.echo(json.dumps(summary, indent=2, sort_keys=True))
    else:
        click.echo(report(name, summary).rstrip("\n"))
        click.echo(f"results in {out}/ (results.jsonl, summary.json and plots)")


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and map outcomes to exit codes in one place: 0 ok, 1 input errors, 2 usage."""
    try:
        cli.main(args=argv, prog_name="mpc", standalone_mode=False)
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
