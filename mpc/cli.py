"""The command line: a thin click layer that parses options, calls the library, prints, picks exit codes."""

from __future__ import annotations

import contextlib
import functools
import gc
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click

from mpc import __version__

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


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mpc")
def cli() -> None:
    """mpc: compile abstract manipulation state machines (ASMs) for real robots and run them."""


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
            click.echo(self.formatter.batch(list(diagnostics)), err=self.err, nl=False)
        else:
            self.collected.extend(diagnostics)

    def say(self, line: str) -> None:
        """A line for people (a status, "wrote FILE"): text only."""
        if self.text:
            click.echo(line, err=self.piped)

    def result(self, data: Any, text: str, *, sort_keys: bool = False) -> None:
        """The command's result: `text` for people, `data` as JSON for tools (not in sarif)."""
        if self.text:
            click.echo(text)
        elif self.fmt == "json":
            from mpc.fileio import json_text

            click.echo(json_text(data, indent=2, sort_keys=sort_keys))

    def finish(self, *, failed: bool) -> None:
        if self.text or (self.fmt == "json" and self.shape == "result" and not failed):
            return
        click.echo(self.formatter.document(self.collected, shape=self.shape), err=self.piped)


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


# --- validate -----------------------------------------------------------------------------
@cli.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@click.option("--strict", is_flag=True, help="treat warnings as errors")
@sarif_format_option
@reporting("list")
def validate(files: tuple[str, ...], strict: bool, rep: Reporter) -> int:
    """Check ASM files (XML or YAML): schema, graph and parameter checks."""
    from mpc.check import validate_file
    from mpc.diagnostics import has_errors

    failed = False
    for file in files:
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
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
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
@click.option("--task", type=click.Path(exists=True, dir_okay=False),
              help="tell for each target whether it compiles")
@sarif_format_option
@reporting("result")
def targets(task: str | None, rep: Reporter) -> None:
    """The embodiments mpc can compile for; with --task, the task's portability matrix.

    With --format sarif (needs --task) the output is the task's own diagnostics."""
    from mpc import lower
    from mpc.lower import report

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

    info = lower.explain(target)
    rep.result(info, report.explain_text(info))


# --- render -------------------------------------------------------------------------------
def _read_input(file: str) -> tuple[Any, bytes | None]:
    """FILE read once (bounded: a pipe works, /dev/zero does not fill memory), told apart by its
    content: (the verified bundle, None) or (None, the ASM's bytes); DiagnosticError when unusable."""
    from mpc import bundle as bundles
    from mpc.strictload import MAX_ASM_BYTES, MAX_BUNDLE_BYTES, read_bounded

    def limit(head: bytes) -> int:
        return MAX_BUNDLE_BYTES if bundles.looks_like_bundle(head) else MAX_ASM_BYTES

    raw = read_bounded(file, MAX_BUNDLE_BYTES, "task or bundle", limit)
    if not bundles.looks_like_bundle(raw):
        return None, raw
    return bundles.parse(raw, file), None


def _read_trace(file: str) -> dict[str, Any]:
    """A run's trace, read by the strict loader; DiagnosticError when it is not one."""
    from mpc.diagnostics import BAD_TRACE, DiagnosticError, Span
    from mpc.strictload import MAX_TRACE_BYTES, load_json, read_bounded

    trace = load_json(read_bounded(file, MAX_TRACE_BYTES, "trace"), file).data
    if not isinstance(trace, dict) or not isinstance(trace.get("visited"), list):
        raise DiagnosticError.of(BAD_TRACE, "not a run trace (no \"visited\" list)", Span.of_file(file),
                                 "give the JSON that `mpc run --trace FILE` wrote")
    return trace


@cli.command()
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--output", "-o", required=True, type=click.Path(),
              help="the diagram: .svg, .png, .pdf (need graphviz's dot), .dot or .mmd")
@click.option("--trace", "trace_file", type=click.Path(exists=True, dir_okay=False),
              help="a run's trace (from `mpc run --trace`) to highlight")
@format_option
@reporting("result", err=True)
def render(file: str, output: str, trace_file: str | None, rep: Reporter) -> None:
    """Draw an ASM, a bundle, or a run's path through them."""
    from mpc.fileio import check_distinct, check_output
    from mpc.render import SUFFIXES, render_to_file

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
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--target", "-t", help="compile FILE (an ASM) for this embodiment in memory")
@click.option("--seed", type=RUN_SEED, default=0, show_default=True,
              help="seed of sensor noise and the scene")
@click.option("--scene", type=click.Path(exists=True, dir_okay=False), help="a scene file (YAML)")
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

    _check_outputs(lambda: trace_out is None or check_output(trace_out, what="trace"),
                   lambda: record is None or check_recording(record),
                   lambda: check_distinct([(trace_out, "trace"), (record, "recording")],
                                          [file, scene, _file_target(target)]))
    bundle, raw = _read_input(file)
    if bundle is None and target is None:
        raise DiagnosticError.of(NEEDS_TARGET, "this is an ASM: name the robot to run it on",
                                 Span.of_file(file), "add --target NAME, or compile it first")
    if bundle is None:
        bundle = _compile(_front_end(file, rep, raw=raw), target, rep)
    elif target is not None and target != bundle.get("target"):
        from mpc.diagnostics import ROBOT_MISMATCH

        raise DiagnosticError.of(ROBOT_MISMATCH, f"this bundle was compiled for "
                                 f"'{bundle.get('target')}', not for '{target}'", Span.of_file(file),
                                 f"drop --target, or run the ASM with --target {target}")
    from mpc.sim.execution.runner import run as run_bundle
    from mpc.sim.execution.runner import trace_text
    from mpc.sim.execution.trace import write as write_trace

    trace = run_bundle(bundle, seed=seed, scene=scene, max_time=max_time, inject=inject,
                       record=record, gui=gui, max_wall=max_wall)
    if trace_out:
        write_trace(trace_out, trace)
    rep.result(trace, trace_text(trace).rstrip("\n"), sort_keys=True)
    for path, what in ((trace_out, "trace"), (record, "recording")):
        if path:
            rep.say(f"wrote {what} {path}")
    return OK if trace["outcome"] == "success" else FAILED


# --- experiment ---------------------------------------------------------------------------
EXPERIMENTS = {
    "grasp": "run_grasp",  # Sec. 5.1: robust vs naive grasp on uji (Table 4, Fig. 12)
    "empty-box": "run_empty_box",  # Sec. 5.2: empty a box, three approach strategies (Fig. 17)
    "cross-embodiment": "run_cross_embodiment",  # Sec. 5.3: push, then pick and place (Figs. 18-19)
}


# Trials per condition: the grasp experiment runs 40 conditions, so 1,000 is 40,000 trials,
# about 40 MB of results.jsonl (whose reader's limit is 256 MiB); 10**20 once ran out of memory.
MAX_TRIALS = 1000
MAX_ATTEMPTS = 10_000  # empty-box: a run's attempt cap (a run of 10,000 is about 4 h of one core)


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
@embodiments_option
@click.argument("name", type=click.Choice(sorted(EXPERIMENTS)))
@click.option("--trials", type=click.IntRange(min=1, max=MAX_TRIALS),
              help="trials per condition (default: the paper's: 10 per object, controller and condition; "
                   "10 runs per strategy; 1 per robot)")
@click.option("--seed", type=SEED, default=0, show_default=True)
@click.option("--workers", type=click.IntRange(min=1), help="worker processes (default: all cores)")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), help="default: out/experiment-NAME")
@click.option("--backend", type=click.Choice(["process", "ray", "inline"]), default="process",
              show_default=True, help="ray needs `pip install mpc[ray]`")
@click.option("--address", help="Ray cluster address (with --backend ray)")
@click.option("--objects", "object_file", type=click.Path(dir_okay=False),
              help="grasp: the objects to grasp, a scene file (default: the ten shipped objects)")
@click.option("--estimate", type=click.Choice(["bbox", "camera"]),
              help="grasp: the planner's estimate of the object (default: bbox)")
@click.option("--sweep-trials", type=click.IntRange(min=0),
              help="grasp: trials per point of the error-magnitude sweep (default: 3; 0: no sweep)")
@click.option("--attempt-cap", type=click.IntRange(min=1, max=MAX_ATTEMPTS),
              help="empty-box: attempts (grasps tried) after which a run stops unemptied (default: 50)")
@format_option
@reporting("result", err=True)
def experiment(name: str, trials: int | None, seed: int, workers: int | None, out_dir: str | None,
               backend: str, address: str | None, object_file: str | None, estimate: str | None,
               sweep_trials: int | None, attempt_cap: int | None, rep: Reporter) -> None:
    """Reproduce one of the paper's experiments in simulation: grasp (Sec. 5.1), empty-box
    (Sec. 5.2) or cross-embodiment (Sec. 5.3). Resumable: trials already in OUT/results.jsonl
    are not run again."""
    import mpc.experiment as experiments
    from mpc.experiment.report import report
    from mpc.fileio import check_output_dir

    if address is not None and backend != "ray":
        raise click.UsageError("--address needs --backend ray")
    if attempt_cap is not None and name != "empty-box":
        raise click.UsageError("--attempt-cap applies to empty-box only")
    grasp_only = {"object_file": object_file, "estimate": estimate, "sweep_trials": sweep_trials}
    given = {k: v for k, v in grasp_only.items() if v is not None}
    if given and name != "grasp":
        raise click.UsageError("--objects, --estimate and --sweep-trials apply to grasp only")
    out = Path(out_dir if out_dir is not None else f"out/experiment-{name}")
    _check_outputs(lambda: check_output_dir(out_dir if out_dir is not None else out))
    kwargs: dict[str, Any] = {"seed": seed, "workers": workers, "backend": backend, "address": address,
                              "progress": _Progress(rep.text)}
    if trials is not None:
        kwargs["trials_per_condition"] = trials
    kwargs.update(given)
    if attempt_cap is not None:
        kwargs["attempt_cap"] = attempt_cap
    summary = getattr(experiments, EXPERIMENTS[name])(out, **kwargs)
    rep.result(summary, report(name, summary).rstrip("\n"), sort_keys=True)
    rep.say(f"results in {out}/ (results.jsonl, summary.json and plots)")


# --- embodiment ---------------------------------------------------------------------------
@cli.group()
def embodiment() -> None:
    """Describe a new robot from its URDF (init) and check a description against its model."""


@embodiment.command("init")
@click.argument("urdf", type=click.Path(dir_okay=False))
@click.option("--name", required=True, help="the robot's name (the --target of compile and run)")
@click.option("--output", "-o", required=True, type=click.Path(), help="the description, NAME.yaml")
@click.option("--tool", help="the tool link (default: the arm's last link, at the fingertips)")
@click.option("--hand", help="the hand's joints, comma-separated (default: those after the arm)")
@format_option
@reporting("result")
def embodiment_init(urdf: str, name: str, output: str, tool: str | None, hand: str | None,
                    rep: Reporter) -> None:
    """Write a complete, runnable starting description of the robot in URDF."""
    from mpc.fileio import check_output, write_atomic
    from mpc.lower.embodiment_init import init_description

    _check_outputs(lambda: check_output(output, what="description"))
    joints = [j.strip() for j in hand.split(",") if j.strip()] if hand else None
    text, data = init_description(urdf, name, output, tool=tool, hand=joints)
    write_atomic(output, text)
    rep.result({"output": output, "description": data},
               f"wrote {output} ({name}: {len(data['arm']['joints'])} arm joints, "
               f"{len(data['hand']['joints'])} hand joints); check it with "
               f"`mpc embodiment check {output}`")


@embodiment.command("check")
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@sarif_format_option
@reporting("list")
def embodiment_check(file: str, rep: Reporter) -> int:
    """Check a description: the static checks of compile, then against its model in pybullet."""
    from mpc.diagnostics import finalize, has_errors
    from mpc.lower.embodiment_probe import check

    diags = finalize(check(file))
    rep.report(diags)
    rep.say(f"{file}: {'invalid' if has_errors(diags) else 'ok'} ({_counts(diags)})")
    return FAILED if has_errors(diags) else OK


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
