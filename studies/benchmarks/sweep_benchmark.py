"""Benchmark: ``symrotor sweep`` cases per second with 1 and 2 local workers and on a Dask
LocalCluster of 2, and the per-case overhead.

The sweep is a small Monte Carlo study on the paper's 4-bladed rotor at mu = 0.05 (the
periodic response at Table 4's controls; blade 1's lift slope scaled by a normal draw,
1 % standard deviation), run as the command a user types, in a new process, into a new
output directory each time, on compiled code (the cache warmed first). The three set-ups
run in turn, ``--repeats`` times (default 3), so that a change of the machine's load
touches all of them alike; ``uptime``'s load averages are printed before and after (the
machine has 2 cores: a load above about 2 means other work competed with the benchmark).
Reported, each as the median of the repeats with their range:

* cases per second of each run (the command's own ``cases_per_s``: the cases it ran over
  its wall time, worker start-up and model building included) and the speed-up from 1 to
  2 workers, and from 1 worker to the LocalCluster of 2;
* the per-case overhead: the run's wall time per case (times the workers) against the
  solve alone (:func:`symrotor.response.solve_periodic` of the same cases in this process,
  model built, one BLAS thread as in a sweep), i.e. everything but the solve: starting the
  workers and building their models, reading and hashing, the pool or the cluster,
  writing the case files and the table;
* the same against the run's own solves (``solve_s`` of each case file: the solve in the
  worker, at the load of that moment), which a change of the machine's load between the
  sweep and the solve-alone measurement does not touch;
* its part outside the cases: the run's wall time times the workers less the cases' own
  wall times (``wall_time_s`` of each case file), i.e. start-up and scheduling; and the
  slowest cases, each worker's first, which builds the blade model;
* the CPU time of a case (``cpu_s``, median) and the share of the run its workers spent on a
  core: on a machine that other work loads, the wall-clock speed-up says little, but a CPU
  time a case that does not grow from 1 to 2 workers says that the workers do not get in
  each other's way (no thread oversubscription), so that 2 free cores give about 2x less
  the start-up.

Run: ``python studies/benchmarks/sweep_benchmark.py [--cases N] [--repeats R] [--no-dask]``
(default 40 cases, 3 repeats).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import CASES, ROOT  # noqa: E402
from symrotor.cases import parse_case  # noqa: E402
from symrotor.response import solve_periodic  # noqa: E402
from symrotor.sweep import load_sweep  # noqa: E402

CASE = CASES / "rotor4_mu005.toml"
#: The set-ups: name and the command's options.
SETUPS = {"1 worker": ["--workers", "1"], "2 workers": ["--workers", "2"],
          "LocalCluster of 2": ["--scheduler", "local:2"]}


def sweep_file(directory: Path, samples: int) -> Path:
    """The benchmark's sweep file."""
    path = directory / "benchmark_sweep.toml"
    path.write_text(f'case = "{CASE}"\nrun = "response"\nseed = 2026\nsamples = {samples}\n[vary.random]\n'
                    'blades.1.scale.lift_slope = { distribution = "normal", mean = 1.0, std = 0.01 }\n')
    return path


def run(path: Path, out: Path, options: list[str]) -> dict:
    """``symrotor sweep`` as a new process: its JSON summary, the process's wall time and
    the sum of the cases' own wall times."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "symrotor", "sweep", str(path), "--out", str(out), *options,
                           "--compiled", "--json"], cwd=ROOT, capture_output=True, text=True, check=True)
    records = [json.loads(p.read_text()) for p in (out / "cases").glob("*.json")]
    return {**json.loads(proc.stdout), "process_s": time.perf_counter() - t0,
            "in_cases_s": sum(r["wall_time_s"] for r in records), "solving_s": sum(r["solve_s"] for r in records),
            "first_s": sorted(r["wall_time_s"] for r in records)[-min(len(records), 2):],
            "cpu_s": statistics.median(r["cpu_s"] for r in records), "cpu_sum_s": sum(r["cpu_s"] for r in records)}


def solve_times(path: Path, count: int) -> list[float]:
    """Wall time of the solve alone for the first ``count`` cases (after one to build the model)."""
    from threadpoolctl import threadpool_limits
    sweep = load_sweep(path)
    cases = [parse_case(*_inputs(sweep, plan)) for plan in sweep.cases[:count + 1]]
    times = []
    with threadpool_limits(1):
        solve_periodic(cases[0])
        for case in cases[1:]:
            t0 = time.perf_counter()
            solve_periodic(case)
            times.append(time.perf_counter() - t0)
    return times


def _inputs(sweep, plan) -> tuple:
    case_raw, rotor_raw = sweep.inputs(plan)
    return case_raw, sweep.case_path, rotor_raw


def uptime() -> str:
    """The load averages (1, 5, 15 min) of ``os.getloadavg``."""
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def _spread(values: list[float], fmt: str) -> str:
    """Median and range of the repeats."""
    return f"{fmt.format(statistics.median(values))} ({fmt.format(min(values))}-{fmt.format(max(values))})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-dask", action="store_true", help="leave out the LocalCluster")
    args = ap.parse_args()
    setups = {k: v for k, v in SETUPS.items() if not (args.no_dask and "--scheduler" in v)}
    load_before = uptime()
    results = {name: [] for name in setups}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        path = sweep_file(tmp, args.cases)
        (tmp / "warm").mkdir()
        run(sweep_file(tmp / "warm", 1), tmp / "warm_out", ["--workers", "1"])  # builds the compiled code
        for r in range(args.repeats):
            for name, options in setups.items():
                results[name].append(run(path, tmp / f"out{r}_{len(results[name])}_{options[-1]}", options))
        solve = solve_times(path, min(args.cases, 10))
    mean_solve = sum(solve) / len(solve)
    print(f"{args.cases} cases of {CASE.name} (response, compiled), {args.repeats} repeats, "
          f"os.cpu_count() = {os.cpu_count()}; load averages before {load_before}, after {uptime()}")
    print(f"  solve alone: {mean_solve:.3f} s a case (mean of {len(solve)}, range {min(solve):.3f}-{max(solve):.3f})")
    rates = {}
    for name, runs in results.items():
        w = runs[0]["workers"]
        rates[name] = [r["cases_per_s"] for r in runs]
        per_case = [r["wall_time_s"] * w / r["ran"] for r in runs]
        overhead = [1 - mean_solve / p for p in per_case]
        outside = [1 - r["in_cases_s"] / (r["wall_time_s"] * w) for r in runs]
        own = [1 - r["solving_s"] / (r["wall_time_s"] * w) for r in runs]
        print(f"  {name}: {_spread(rates[name], '{:.3g}')} cases/s; {_spread(per_case, '{:.3f}')} s per case per "
              f"worker: overhead against the solve alone {_spread(overhead, '{:.1%}')}, against the run's own "
              f"solves {_spread(own, '{:.1%}')}, of which outside the cases {_spread(outside, '{:.1%}')}; "
              f"slowest cases (model built) {', '.join(f'{v:.2f}' for v in runs[0]['first_s'])} s")
        on_cpu = [r["cpu_sum_s"] / (r["wall_time_s"] * w) for r in runs]
        print(f"    CPU time a case (median) {_spread([r['cpu_s'] for r in runs], '{:.3f}')} s; the workers were on a "
              f"core {_spread(on_cpu, '{:.0%}')} of the run (the rest: waiting for one, or start-up)")
    base = rates["1 worker"]
    for name in list(setups)[1:]:
        ratios = [b / a for a, b in zip(base, rates[name])]
        print(f"  speed-up 1 worker -> {name}: {_spread(ratios, '{:.2f}')} x (per repeat)")


if __name__ == "__main__":
    main()
