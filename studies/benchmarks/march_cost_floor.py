"""What a march step costs on the lean model, and the floor it sets for each route.

For the paper's blade (default modes, 16 Gauss points, the paper's ordering in its lean form):

* operations per blade (CasADi instructions, subexpressions shared) of the residual, of the
  Radau stage residual (three residuals) and Newton matrix, and of the Newmark one-call
  update;
* their compiled evaluation times for four blades, amortised over many evaluations in one
  call (what a step loop in generated code pays, without Python);
* the budget of one revolution at 20 times real time, and what each route needs per
  revolution at its minimum: Newmark at 2 deg must evaluate at least two residuals per
  verified step (the predictor's and the converged iterate's; in the generated loop one
  more per further correction, and an effective Jacobian per block), Radau at 24 deg one
  stage residual per correction plus one, and a Newton matrix every two steps.

Run: ``python studies/benchmarks/march_cost_floor.py`` (the compiled Functions come from
the cache, or take a minute or two to build).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import CASES  # noqa: E402
from symrotor.cases import load_case  # noqa: E402
from symrotor.codegen import cache_key, compiled_function, shared_subexpressions  # noqa: E402
from symrotor.models import build_blade_model  # noqa: E402
from symrotor.newmark import Scheme, newton_update  # noqa: E402
from symrotor.newmark_block import NewmarkBlockOptions, effective_jacobian_function, step_residual_function  # noqa: E402
from symrotor.radau import RadauOptions, newton_matrix_function, stage_residual_function  # noqa: E402

BLADES, BATCH = 4, 400


def per_evaluation(fun) -> float:
    """Seconds per evaluation of a compiled Function, amortised over BATCH in one call."""
    mapped = fun.map(BATCH)
    args = [np.full((fun.size1_in(i), fun.size2_in(i) * BATCH), 0.01) for i in range(fun.n_in())]
    mapped(*args)
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        mapped(*args)
        best = min(best, (time.perf_counter() - t0) / BATCH)
    return best


def main() -> None:
    case = load_case(CASES / "rotor4_mu015.toml")
    disc = case.rotor.discretisation
    model = build_blade_model(disc)
    funs = {"residual": model.residual,
            "Radau stage residual (3 residuals)": stage_residual_function(shared_subexpressions(model.residual)),
            "Radau Newton matrix": newton_matrix_function(shared_subexpressions(model.jacobians)),
            "Newmark one-call update": newton_update(model.residual),
            "Newmark step residual (generated loop)": step_residual_function(shared_subexpressions(model.residual),
                                                                             Scheme()),
            "Newmark effective Jacobian": effective_jacobian_function(shared_subexpressions(model.jacobians),
                                                                      Scheme())}
    cost = {}
    print(f"{type(model).__name__}, {disc.n_dof} coordinates, {disc.n_gauss} Gauss points; per blade:")
    for label, fun in funs.items():
        ops = shared_subexpressions(fun).n_instructions()
        compiled, _ = compiled_function(fun, cache_key("cost-floor", label, disc), prepare=shared_subexpressions)
        cost[label] = per_evaluation(compiled)
        print(f"  {label:36s} {ops:7d} operations, {cost[label] * 1e6:7.1f} us compiled "
              f"({ops / cost[label] / 1e9:.2f} G operations/s)")
    rev = 2 * math.pi / case.rotor.omega
    budget = rev / 20
    print(f"one revolution: {rev * 1e3:.1f} ms; at 20 x real time {budget * 1e3:.2f} ms for {BLADES} blades")
    newmark = 180 * BLADES * 2 * cost["residual"]
    print(f"Newmark 2 deg, two residuals per verified step and nothing else: {newmark * 1e3:.2f} ms per revolution "
          f"-> at most {rev / newmark:.1f} x real time (one update per step: "
          f"{rev / (180 * BLADES * cost['Newmark one-call update']):.1f} x)")
    block = NewmarkBlockOptions()
    for corrections in (1, 1.5, 2):
        newmark = 180 * BLADES * ((1 + corrections) * cost["Newmark step residual (generated loop)"]
                                  + cost["Newmark effective Jacobian"] / block.jacobian_every)
        print(f"Newmark 2 deg in generated code, {corrections:g} corrections per step, effective Jacobian every "
              f"{block.jacobian_every} steps: {newmark * 1e3:.2f} ms per revolution -> {rev / newmark:.1f} x real time")
    opt = RadauOptions()
    steps = 360 / opt.step_deg
    # The shipped tolerance (1e-8) takes about 3.5 corrections per step on the trimmed orbit
    # (march_benchmark.py prints the mean); 1e-6 took 2.5.
    for corrections in (1, 2, 2.5, 3.5):
        radau = steps * BLADES * ((1 + corrections) * cost["Radau stage residual (3 residuals)"]
                                  + cost["Radau Newton matrix"] / opt.jacobian_every)
        print(f"Radau {opt.step_deg:g} deg, {corrections:g} corrections per step, Newton matrix every "
              f"{opt.jacobian_every} steps: {radau * 1e3:.2f} ms per revolution -> {rev / radau:.1f} x real time")


if __name__ == "__main__":
    main()
