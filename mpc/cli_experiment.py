"""The command line's experiment and embodiment commands (`mpc experiment`, `mpc embodiment
init|check`): thin click commands over mpc.experiment and mpc.lower, registered on the `mpc`
group by mpc.cli."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from mpc.cli_support import (
    FAILED,
    OK,
    SEED,
    Reporter,
    _check_inputs,
    _check_outputs,
    _counts,
    embodiments_option,
    format_option,
    reporting,
    sarif_format_option,
)

# --- experiment ---------------------------------------------------------------------------
EXPERIMENTS = {
    "grasp": "run_grasp",  # Sec. 5.1: robust vs naive grasp on uji (Table 4, Fig. 12)
    "empty-box": "run_empty_box",  # Sec. 5.2: empty a box, three approach strategies (Fig. 17)
    #                                and two beyond the paper (vision_plus, random_plus)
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


@click.command()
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
@click.option("--objects", "object_file", type=click.Path(),
              help="grasp: the objects to grasp, a scene file (default: the ten shipped objects)")
@click.option("--estimate", type=click.Choice(["bbox", "camera"]),
              help="grasp: the planner's estimate of the object (default: bbox)")
@click.option("--sweep-trials", type=click.IntRange(min=0),
              help="grasp: trials per point of the error-magnitude sweep (default: 3; 0: no sweep)")
@click.option("--attempt-cap", type=click.IntRange(min=1, max=MAX_ATTEMPTS),
              help="empty-box: attempts (grasps tried) after which a run stops unemptied (default: 274, "
                   "derived from the paper's spread: README)")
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
    _check_inputs((object_file, "object set"))
    if object_file is not None:  # before OUT is made and any trial: a set no trial can use
        from mpc.experiment.grasp import load_objects  # the check run_grasp runs, once

        load_objects(object_file)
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
@click.group()
def embodiment() -> None:
    """Describe a new robot from its URDF (init) and check a description against its model."""


@embodiment.command("init")
@click.argument("urdf", type=click.Path())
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

    _check_inputs((urdf, "URDF model"))
    _check_outputs(lambda: check_output(output, what="description"))
    joints = [j.strip() for j in hand.split(",") if j.strip()] if hand else None
    text, data = init_description(urdf, name, output, tool=tool, hand=joints)
    write_atomic(output, text)
    rep.result({"output": output, "description": data},
               f"wrote {output} ({name}: {len(data['arm']['joints'])} arm joints, "
               f"{len(data['hand']['joints'])} hand joints); check it with "
               f"`mpc embodiment check {output}`")


@embodiment.command("check")
@click.argument("file", type=click.Path())
@sarif_format_option
@reporting("list")
def embodiment_check(file: str, rep: Reporter) -> int:
    """Check a description: the static checks of compile, then against its model in pybullet."""
    from mpc.diagnostics import finalize, has_errors
    from mpc.lower.embodiment_probe import check

    _check_inputs((file, "embodiment description"))
    diags = finalize(check(file))
    rep.report(diags)
    rep.say(f"{file}: {'invalid' if has_errors(diags) else 'ok'} ({_counts(diags)})")
    return FAILED if has_errors(diags) else OK
