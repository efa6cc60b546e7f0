"""Experiment stage: the campaign engine: trials as plain dicts, a worker pool, a resumable log.

A campaign is a list of trials (plain dicts with `experiment`, `condition`, `object`, `index`)
and a trial function (a module-level callable: picklable by reference) mapping a trial to a
result dict. Each trial's `seed` comes from the campaign seed and the trial's key through
numpy's SeedSequence, never from worker order, so the results do not depend on the number of
workers. Every finished trial is appended to OUT/results.jsonl at once (one JSON line,
flushed and fsync'd); a campaign started again on the same OUT skips the keys already there.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import multiprocessing
import os
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.diagnostics import (
    BAD_RECORD,
    CAMPAIGN_MISMATCH,
    USAGE,
    Diagnostic,
    DiagnosticError,
    Span,
)
from mpc.fileio import check_output_dir, finite, json_text, write_atomic
from mpc.strictload import MAX_CAMPAIGN_BYTES, MAX_DESCRIPTION_BYTES, load_json, read_bounded

__all__ = [
    "BACKENDS",
    "CampaignError",
    "Progress",
    "TrialFn",
    "key_of",
    "read_results",
    "run_campaign",
    "trial_seed",
]

RESULTS = "results.jsonl"
META = "campaign.json"
BACKENDS = ("process", "inline", "ray")
TrialFn = Callable[[dict[str, Any]], dict[str, Any]]
Progress = Callable[[int, int, float | None], None]
KEY_FIELDS = ("experiment", "condition", "object", "index")


class CampaignError(DiagnosticError):
    """The campaign cannot run as asked (Ray missing, OUT belongs to another campaign); a bad
    trial list or backend name is a bug of the caller (ValueError)."""


# -- keys and seeds ------------------------------------------------------------------------
def key_of(trial: Mapping[str, Any]) -> str:
    """The trial's identity: `experiment/condition/object/index` (its `key` field if given)."""
    if "key" in trial:
        return str(trial["key"])
    return "/".join(str(trial.get(f, "")) for f in KEY_FIELDS)


def trial_seed(seed: int, key: str) -> int:
    """A 32-bit seed from the campaign seed and the trial key (SeedSequence: no worker order)."""
    digest = hashlib.sha256(key.encode("utf-8")).digest()
    words = [int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4)]
    return int(np.random.SeedSequence([int(seed), *words]).generate_state(1)[0])


def _prepare(trials: Iterable[Mapping[str, Any]], seed: int) -> list[dict[str, Any]]:
    out, seen = [], set()
    for t in trials:
        key = key_of(t)
        if key in seen:
            raise ValueError(f"two trials have the key {key!r}")  # a bug in the experiment
        seen.add(key)
        out.append({**t, "key": key, "seed": trial_seed(seed, key)})
    return out


# -- files ---------------------------------------------------------------------------------
def read_results(out: Path) -> dict[str, dict[str, Any]]:
    """The records of OUT/results.jsonl by key; a torn last line (a crash mid-write) is ignored.

    A record is `{"key", "trial", "result", "wall"}`; `result` has `error` when the trial raised.
    Any other line that is not strict JSON (mpc.strictload) raises DiagnosticError at its line,
    and so does a record of another shape or whose trial has another key (MPC952)."""
    return {key: rec for key, (_, rec) in _read_lines(Path(out)).items()}


def _read_lines(out: Path) -> dict[str, tuple[int, dict[str, Any]]]:
    """The records of OUT/results.jsonl by key, with their line numbers."""
    path = out / RESULTS
    records: dict[str, tuple[int, dict[str, Any]]] = {}
    if not path.exists():
        return records
    raw = read_bounded(path, MAX_CAMPAIGN_BYTES, "results file")
    lines = raw.split(b"\n")
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            rec = load_json(line, str(path)).data
        except DiagnosticError as err:
            if number == len(lines):
                continue  # a last line with no newline is torn (a crash mid-write): it runs again
            d = err.diagnostics[0]
            raise DiagnosticError(Diagnostic(d.code, d.message, Span(str(path), number, d.span.col),
                                             f"delete {path} to run the campaign again")) from None
        problem = _record_problem(rec)
        if problem is not None:
            raise _bad_record(path, number, problem)
        records[rec["key"]] = (number, rec)
    return records


def _record_problem(rec: Any) -> str | None:
    """What is wrong with the shape of a record, or None."""
    if not isinstance(rec, dict) or not isinstance(rec.get("key"), str):
        return "a record is an object {\"key\": \"...\", \"trial\": {...}, \"result\": {...}}"
    if not isinstance(rec.get("trial"), dict) or not isinstance(rec.get("result"), dict):
        return f"the record '{rec['key']}' needs a trial and a result that are objects"
    if key_of(rec["trial"]) != rec["key"]:
        return f"the record '{rec['key']}' holds the trial '{key_of(rec['trial'])}'"
    return None


def _bad_record(path: Path, line: int, problem: str) -> DiagnosticError:
    return CampaignError(Diagnostic(BAD_RECORD, problem, Span(str(path), line, 1),
                                    f"delete {path} (or the line) to run those trials again"))


def _check_records(out: Path, prepared: Sequence[Mapping[str, Any]],
                   stored: Mapping[str, tuple[int, dict[str, Any]]]) -> None:
    """A stored record counts for a trial only if it was made for that very trial (the same
    condition, object, seed...): one made for another is refused, never counted."""
    for trial in map(finite, prepared):  # as JSON gives it back: tuples are lists
        line, rec = stored.get(trial["key"], (0, None))
        if rec is not None and rec["trial"] != trial:
            diff = sorted(k for k in {*trial, *rec["trial"]} if trial.get(k) != rec["trial"].get(k))
            field = diff[0]
            raise _bad_record(out / RESULTS, line, f"the record '{trial['key']}' was made for "
                              f"another trial ({field} {rec['trial'].get(field)!r}, not "
                              f"{trial.get(field)!r})")


def _repair_tail(path: Path) -> None:
    """Cut a torn last line so appends start on a fresh line."""
    if not path.exists() or path.stat().st_size == 0:
        return
    raw = path.read_bytes()
    if raw.endswith(b"\n"):
        return
    cut = raw.rfind(b"\n") + 1
    with path.open("r+b") as f:
        f.truncate(cut)
        f.flush()
        os.fsync(f.fileno())


def _check_meta(out: Path, meta: Mapping[str, Any]) -> None:
    path = out / META
    if path.exists():
        old = load_json(read_bounded(path, MAX_DESCRIPTION_BYTES, "campaign file"), str(path)).data
        if not isinstance(old, dict):
            raise CampaignError.of(CAMPAIGN_MISMATCH, "not a campaign file", Span.of_file(path),
                                   "use another --out")
        # objects: a user's object set digest; attempt_cap: empty-box's bound on a run (a
        # campaign file written before the cap was recorded is taken as this one's)
        default = {"attempt_cap": meta.get("attempt_cap")}
        for field in ("experiment", "seed", "objects", "attempt_cap"):
            if old.get(field, default.get(field)) != meta.get(field):
                raise CampaignError.of(
                    CAMPAIGN_MISMATCH, f"{out} holds a campaign with {field}={old.get(field)!r}, "
                    f"not {meta.get(field)!r}", Span.of_file(path),
                    f"use another --out or delete {out / RESULTS}")
    write_atomic(path, json_text(dict(meta), indent=2, sort_keys=True) + "\n")


class _Log:
    """OUT/results.jsonl opened for appending; every record flushed and fsync'd."""

    def __init__(self, path: Path) -> None:
        _repair_tail(path)
        self.file = path.open("a", encoding="utf-8", buffering=1)

    def append(self, record: Mapping[str, Any]) -> None:
        self.file.write(json_text(record, sort_keys=True, default=_jsonable) + "\n")
        self.file.flush()
        os.fsync(self.file.fileno())

    def close(self) -> None:
        self.file.close()


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


# -- running one trial (in a worker) -------------------------------------------------------
def execute(fn: TrialFn, trial: dict[str, Any]) -> dict[str, Any]:
    """Run one trial and wrap it as a record; an exception becomes `result.error`."""
    t0 = time.perf_counter()
    try:
        result = dict(fn(trial))
    except Exception as exc:  # a trial's bug must not stop the campaign; it is recorded
        tb = traceback.extract_tb(exc.__traceback__)
        where = f"{Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else "?"
        result = {"error": f"{type(exc).__name__}: {exc} ({where})"}
    return {"key": trial["key"], "trial": trial, "result": result,
            "wall": round(time.perf_counter() - t0, 3)}


def _backend_iter(backend: str, fn: TrialFn, todo: Sequence[dict[str, Any]],
                  workers: int | None, address: str | None) -> Iterator[dict[str, Any]]:
    if backend == "inline":
        for trial in todo:
            yield execute(fn, trial)
    elif backend == "process":
        yield from _process_iter(fn, todo, workers or 1)
    elif backend == "ray":
        yield from _ray_iter(fn, todo, workers, address)
    else:
        raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")


def _process_iter(fn: TrialFn, todo: Sequence[dict[str, Any]],
                  workers: int) -> Iterator[dict[str, Any]]:
    methods = multiprocessing.get_all_start_methods()
    # Linux's fork, while this process runs one thread (pool, library or caller threads would
    # make a fork unsafe): the workers start with this process's imports and loaded
    # descriptions (a worker of the fork server imports numpy, pybullet and mpc again, 0.2-0.3
    # s of CPU a campaign, which is 15 ms a trial of a 16-trial campaign). The trials read
    # nothing of the parent but their arguments: the results are the same either way.
    fork = sys.platform.startswith("linux") and "fork" in methods and (
        threading.active_count() == 1)
    ctx = multiprocessing.get_context(
        "fork" if fork else "forkserver" if "forkserver" in methods else "spawn")
    warm = getattr(fn, "warm", None)
    if fork and workers > 1 and callable(warm):
        # what every worker would load before its first trial (a trial function's `warm`:
        # descriptions, tables), loaded once here and inherited by the forked workers
        with contextlib.suppress(Exception):  # a trial that needs it reports what failed
            warm()
    if ctx.get_start_method() == "forkserver":
        # the fork server imports the trial's module (numpy, pybullet, mpc: 0.2-0.4 s) once,
        # before any worker is forked from it, instead of every worker importing it anew
        ctx.set_forkserver_preload([m for m in (__name__, fn.__module__) if m != "__main__"])
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        pending = {pool.submit(execute, fn, t) for t in todo}
        try:
            while pending:
                done, pending = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    yield fut.result()
        finally:
            for fut in pending:
                fut.cancel()


def _ray_iter(fn: TrialFn, todo: Sequence[dict[str, Any]], workers: int | None,
              address: str | None) -> Iterator[dict[str, Any]]:
    """Ray tasks (the optional extra `mpc[ray]`): `address` None starts a local instance.

    At most `workers` trials are in flight, so a big cluster is not flooded at once."""
    try:
        import ray
    except ImportError as exc:
        raise CampaignError.of(USAGE, "the ray backend needs Ray",
                               hint="pip install 'mpc[ray]'") from exc
    started = not ray.is_initialized()
    if started:
        ray.init(address=address, include_dashboard=False, log_to_driver=False,
                 configure_logging=False)
    remote = ray.remote(num_cpus=1)(execute)
    if not workers:
        workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
    try:
        queue, pending = list(todo), []
        while queue or pending:
            while queue and len(pending) < workers:
                pending.append(remote.remote(fn, queue.pop(0)))
            ready, pending = ray.wait(pending, num_returns=1)
            yield ray.get(ready[0])
    finally:
        if started:
            ray.shutdown()


# -- the campaign --------------------------------------------------------------------------
def run_campaign(
    out: Path,
    trials: Iterable[Mapping[str, Any]],
    fn: TrialFn,
    *,
    seed: int = 0,
    workers: int | None = None,
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
    meta: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Run the trials not yet in OUT/results.jsonl; return every record in trial order.

    `workers` defaults to os.cpu_count() (the ray backend: the cluster's CPUs); `progress` is
    called as progress(done, total, eta_seconds) after each trial (eta None until one trial of
    this run has finished). Errors inside a trial are recorded (`result.error`) and retried
    when the campaign is resumed; other records are kept. The process backend forks its
    workers from this process on Linux (it runs one thread), after calling `fn.warm()` if
    `fn` has one and more than one worker runs: what each worker would load before its first
    trial, loaded once (it must not change what a trial computes)."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2 ** 64:
        raise ValueError(f"the campaign seed must be a whole number from 0 to 2**64 - 1, not {seed!r}")
    out = check_output_dir(out, what="campaign directory")
    prepared = _prepare(trials, seed)
    experiment = prepared[0].get("experiment") if prepared else None
    _check_meta(out, {"experiment": experiment, "seed": int(seed), **dict(meta or {})})
    stored = _read_lines(out)
    _check_records(out, prepared, stored)
    records = {k: r for k, (_, r) in stored.items() if "error" not in r["result"]}
    todo = [t for t in prepared if t["key"] not in records]
    total, done = len(prepared), len(prepared) - len(todo)
    if progress is not None:
        progress(done, total, None if todo else 0.0)
    if todo:
        n = None if backend == "ray" and not workers else max(
            1, min(int(workers or os.cpu_count() or 1), len(todo)))
        log, t0, fresh = _Log(out / RESULTS), time.monotonic(), 0
        try:
            for raw in _backend_iter(backend, fn, todo, n, address):
                rec = finite(raw)  # NaN -> null: what is kept is what a resumed campaign reads
                log.append(rec)
                records[rec["key"]] = rec
                done, fresh = done + 1, fresh + 1
                if progress is not None:
                    rate = (time.monotonic() - t0) / fresh
                    progress(done, total, rate * (total - done))
        finally:
            log.close()
    return [records[t["key"]] for t in prepared if t["key"] in records]
