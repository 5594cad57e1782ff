"""Benchmark: ``symrotor sweep`` cases per second with 1 and 2 local workers, and the per-case overhead.

The sweep is a small Monte Carlo study on the paper's 4-bladed rotor at mu = 0.05 (the
periodic response at Table 4's controls; blade 1's lift slope scaled by a normal draw,
1 % standard deviation), run as the command a user types, in a new process, into a new
output directory each time, on compiled code (the cache warmed first). Reported:

* cases per second of each run (the command's own ``cases_per_s``: the cases it ran over
  its wall time, model building included) and the speed-up from 1 to 2 workers;
* the per-case overhead: the run's wall time per case (times the workers) against the
  solve alone (:func:`symrotor.response.solve_periodic` of the same cases in this process,
  model built), i.e. everything but the solve: reading and hashing, the process pool,
  writing the case files and the table.

Run: ``python studies/benchmarks/sweep_benchmark.py [CASES]`` (default 24).
"""

from __future__ import annotations

import json
import os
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


def sweep_file(directory: Path, samples: int) -> Path:
    """The benchmark's sweep file."""
    path = directory / "benchmark_sweep.toml"
    path.write_text(f'case = "{CASE}"\nrun = "response"\nseed = 2026\nsamples = {samples}\n[vary.random]\n'
                    'blades.1.scale.lift_slope = { distribution = "normal", mean = 1.0, std = 0.01 }\n')
    return path


def run(path: Path, out: Path, workers: int) -> dict:
    """``symrotor sweep`` as a new process: its JSON summary and the wall time of the process."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "symrotor", "sweep", str(path), "--out", str(out),
                           "--workers", str(workers), "--json"], cwd=ROOT, capture_output=True, text=True, check=True)
    return {**json.loads(proc.stdout), "process_s": time.perf_counter() - t0}


def solve_times(path: Path, count: int) -> list[float]:
    """Wall time of the solve alone for the first ``count`` cases (after one to build the model)."""
    sweep = load_sweep(path)
    cases = [parse_case(*_inputs(sweep, plan)) for plan in sweep.cases[:count + 1]]
    solve_periodic(cases[0])
    times = []
    for case in cases[1:]:
        t0 = time.perf_counter()
        solve_periodic(case)
        times.append(time.perf_counter() - t0)
    return times


def _inputs(sweep, plan) -> tuple:
    case_raw, rotor_raw = sweep.inputs(plan)
    return case_raw, sweep.case_path, rotor_raw


def main() -> None:
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        path = sweep_file(tmp, samples)
        (tmp / "warm").mkdir()
        run(sweep_file(tmp / "warm", 1), tmp / "warm_out", 1)  # builds the compiled code into the cache
        results = {w: run(path, tmp / f"out{w}", w) for w in (1, 2)}
        solve = solve_times(path, min(samples, 8))
    mean_solve = sum(solve) / len(solve)
    print(f"{samples} cases of {CASE.name} (response, compiled), os.cpu_count() = {os.cpu_count()}")
    for w, r in results.items():
        per_case = r["wall_time_s"] * w / r["ran"]
        overhead = 1 - mean_solve / per_case
        print(f"  {w} worker{'s' * (w > 1)}: {r['cases_per_s']:.3g} cases/s ({r['wall_time_s']:.1f} s, process "
              f"{r['process_s']:.1f} s); {per_case:.3f} s per case per worker against {mean_solve:.3f} s solving: "
              f"overhead {overhead:.1%}")
    print(f"  speed-up 1 -> 2 workers: {results[2]['cases_per_s'] / results[1]['cases_per_s']:.2f} x")


if __name__ == "__main__":
    main()
