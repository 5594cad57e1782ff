"""Benchmark: trim of the paper's 4-bladed rotor at mu = 0.15 (the case's [trim]: Table 4's
collective held, cyclic to zero hub moments), on the default path and beside it, in one run.

* The command a user types, ``symrotor trim models/cases/rotor4_mu015.toml``, as a new
  process: from an empty cache (it generates and compiles the blade Functions it needs) and
  again with the cache warm; wall time of the whole process.
* In the process, IPOPT's time (the solve alone, model built) on the default path
  (the lean model's Functions compiled), on CasADi's virtual machine (lean), and with the
  exact-kinematics model on the virtual machine (the default path before issue 11).

Each in-process time is the median of five solves from zero (this machine's timings scatter
by 25 % and more); the spread is printed.

Run: ``python studies/benchmarks/trim_benchmark.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import CASES, ROOT  # noqa: E402
from symrotor.cases import load_case  # noqa: E402
from symrotor.trim import TrimProblem  # noqa: E402

CASE = CASES / "rotor4_mu015.toml"
REPEATS = 5


def command(cache: str) -> tuple[float, dict]:
    """Wall time of ``symrotor trim CASE --json`` as a new process with the cache ``cache``."""
    env = dict(os.environ, SYMROTOR_CACHE=cache)
    env.pop("SYMROTOR_COMPILE", None)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "symrotor", "trim", str(CASE), "--json"], env=env, cwd=ROOT,
                          capture_output=True, text=True, check=True)
    return time.perf_counter() - t0, json.loads(proc.stdout)


def solves(problem: TrimProblem, mu: float) -> tuple[np.ndarray, dict]:
    """IPOPT wall times of REPEATS solves from zero (after one to build the derivatives)."""
    problem.solve(mu)
    times, info = [], {}
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        _, info = problem.solve(mu)
        times.append(time.perf_counter() - t0)
    return np.array(times), info


def main() -> None:
    with tempfile.TemporaryDirectory() as cold:
        cold_wall, out = command(cold)
        warm = [command(cold)[0] for _ in range(3)]
    print(f"symrotor trim {CASE.relative_to(ROOT)} (a new process):")
    print(f"  cold cache (generates and compiles its blade Functions): {cold_wall:6.1f} s wall   (goal <= 60 s)")
    print(f"  warm cache: median {np.median(warm):5.2f} s wall ({min(warm):.2f}-{max(warm):.2f})   (goal <= 3 s)")
    print(f"  theta0 {out['theta0_deg']:.4f}  theta1c {out['theta1c_deg']:.4f}  theta1s {out['theta1s_deg']:.4f} deg, "
          f"{out['iterations']} IPOPT iterations, IPOPT {out['solve_time_s']:.3f} s")
    case = load_case(CASE)
    exact = replace(case, rotor=replace(case.rotor, discretisation=replace(case.rotor.discretisation, ordering="full")))
    rows = [("default: lean, compiled", case, True), ("lean, virtual machine", case, False),
            ("before: exact kinematics, virtual machine", exact, False)]
    print("IPOPT time in the process (median of five solves from zero, min-max):")
    default = None
    for label, c, compiled in rows:
        t0 = time.perf_counter()
        problem = TrimProblem(c, c.trim, compiled=compiled)
        build = time.perf_counter() - t0
        times, info = solves(problem, c.mu)
        default = np.median(times) if default is None else default
        print(f"  {label:42s}: {np.median(times):6.3f} s ({times.min():.3f}-{times.max():.3f}), "
              f"{info['iterations']} iterations, {info['status']}; NLP build {build:.2f} s")
    print(f"goal: IPOPT <= 0.3 s on the default path: {'met' if default <= 0.3 else 'NOT met'} ({default:.3f} s)")


if __name__ == "__main__":
    main()
