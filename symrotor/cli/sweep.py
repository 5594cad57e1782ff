"""``symrotor sweep SWEEP.toml --out DIR``: many cases from one base case, resumable."""

from __future__ import annotations

import os
from dataclasses import dataclass

from ..codegen import compile_default
from ..errors import InputError
from ..sweep import load_sweep
from ..sweepdask import cluster, parse_scheduler, worker_count
from ..sweeprun import CASES, MEMBERS, run_sweep
from .harness import Field, JsonResult, Output, Progress, compiled_option, option

NAME = "sweep"
HELP = "a sweep or Monte Carlo study over a base case: one row per case, resumable"

#: The output options, checked before the work starts: a new or empty directory, or one a
#: sweep wrote (resumed), so that a sweep's files never mix with others.
OUTPUTS = {"out": Output("directory", members=MEMBERS)}
#: Most local worker processes.
MAX_WORKERS = 256


def add_arguments(p) -> None:
    compiled_option(p)
    p.add_argument("sweep", help="sweep file (TOML): base case, [vary] parameters, what each case runs")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output directory: cases/ (one JSON file per finished case) and results.csv; "
                        "the same command resumes an interrupted sweep there")
    p.add_argument("--workers", type=option(Field(int, "", 1, MAX_WORKERS)), default=None,
                   help="local worker processes (default 1: the cases run in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run the cases on a Dask cluster: a running scheduler's address (tcp://HOST:PORT), or "
                        "local / local:N for a LocalCluster of N processes here (local: one per core); "
                        "needs symrotor[dask]")


@dataclass(frozen=True)
class SweepOutput(JsonResult):
    """The result of ``symrotor sweep`` (keys in ``docs/cli.md``)."""

    sweep: str
    out: str
    cases: int
    skipped: int
    ran: int
    failed: int
    workers: int
    scheduler: str | None
    wall_time_s: float
    cases_per_s: float | None
    table: str
    parquet: str | None


def _reporter(progress: Progress):
    """The status line: cases done and failed, the rate of this run and the time left."""
    def report(done: int, failed: int, total: int, ran: int, elapsed: float) -> None:
        rate = ran / elapsed if ran and elapsed > 0 else None
        eta = f"{(total - done) / rate:.0f} s left" if rate else "time left unknown"
        speed = f"{rate:.3g} cases/s" if rate else "-- cases/s"
        progress.status(f"sweep: {done}/{total} done, {failed} failed, {speed}, {eta}")
    return report


def run(args, progress: Progress) -> SweepOutput:
    if args.scheduler is not None:
        if args.workers is not None:
            raise InputError("argument", "--workers", "give either --workers (local processes) or --scheduler "
                                                      "(local:N for N Dask workers here), not both")
        parse_scheduler(args.scheduler)  # a bad value stops before the sweep file is read
    sweep = load_sweep(args.sweep)
    compiled = compile_default() if args.compiled is None else args.compiled
    progress.stage(f"{len(sweep.cases)} cases of {sweep.run}"
                   + (" and vibration" if sweep.vibration else "") + f" into {os.path.join(args.out, CASES)}")
    if args.scheduler is None:
        workers = args.workers or 1
        done = run_sweep(sweep, args.out, workers, compiled, _reporter(progress))
    else:
        progress.stage(f"Dask cluster {args.scheduler}")
        with cluster(args.scheduler) as client:
            workers = worker_count(client)
            done = run_sweep(sweep, args.out, workers, compiled, _reporter(progress), client=client)
    progress.close()
    files = done.files
    rate = done.ran / done.wall_time_s if done.ran and done.wall_time_s > 0 else None
    return SweepOutput(args.sweep, args.out, done.total, done.skipped, done.ran, done.failed, workers, args.scheduler,
                       done.wall_time_s, rate, files["csv"], files["parquet"])


def show(out: SweepOutput) -> None:
    rate = f", {out.cases_per_s:.3g} cases/s" if out.cases_per_s else ""
    where = f" on Dask {out.scheduler}" if out.scheduler else ""
    print(f"{out.sweep}: {out.cases} cases, {out.ran} run now ({out.workers} worker{'s' * (out.workers > 1)}{where}"
          f"{rate}), {out.skipped} already done, {out.failed} failed")
    print(f"table: {out.table}" + (f" and {out.parquet}" if out.parquet else " (results.parquet needs pyarrow)"))
