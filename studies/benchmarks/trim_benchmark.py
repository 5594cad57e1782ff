"""Benchmark: trim of the paper's 4-bladed rotor at mu = 0.15 (the case's [trim] targets,
default modes and harmonics) from zero controls, on the CasADi virtual machine (the
baseline) and as compiled C code cached on disk, measured in the same run.

Run: ``python studies/benchmarks/trim_benchmark.py``. The first run compiles the NLP
(minutes, reported separately); later runs load it from the cache.
"""

from __future__ import annotations

import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import CASES  # noqa: E402
from symrotor.cases import load_case  # noqa: E402
from symrotor.trim import TrimProblem  # noqa: E402


def timed_solve(problem: TrimProblem, mu: float, repeats: int = 3) -> tuple[float, dict]:
    best, info = float("inf"), {}
    for _ in range(repeats):
        t0 = time.perf_counter()
        _, info = problem.solve(mu)
        best = min(best, time.perf_counter() - t0)
    return best, info


def main() -> None:
    case = load_case(CASES / "rotor4_mu015.toml")
    t0 = time.perf_counter()
    vm = TrimProblem(case, case.trim)
    build = time.perf_counter() - t0
    t_first = time.perf_counter()
    vm.solve(case.mu)  # the first solve also builds CasADi's derivative functions
    first = time.perf_counter() - t_first
    t_vm, info_vm = timed_solve(vm, case.mu)
    compiled = TrimProblem(case, case.trim, compiled=True, announce=lambda s: print("  ..", s, flush=True))
    t_c, info_c = timed_solve(compiled, case.mu)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    cg = compiled.codegen
    print(f"model + NLP build (one-off):      {build:8.2f} s")
    print(f"first VM solve (derivatives):     {first:8.2f} s")
    print(f"code generation / compile:        {cg['generate_s']:8.2f} s / {cg['compile_s']:.1f} s"
          f"{' (cached: 0 this run)' if cg['cached'] else ''}")
    print(f"trim, virtual machine (baseline): {t_vm:8.3f} s  {info_vm['iterations']} IPOPT iterations  {info_vm['status']}")
    print(f"trim, compiled code:              {t_c:8.3f} s  {info_c['iterations']} IPOPT iterations  {info_c['status']}")
    print(f"speed-up compiled / VM:           {t_vm / t_c:8.1f} x")
    print(f"goal: <= 1 s and <= 15 iterations: {'met' if t_c <= 1 and info_c['iterations'] <= 15 else 'NOT met'}")
    print(f"peak memory:                      {peak:8.0f} MB")


if __name__ == "__main__":
    main()
