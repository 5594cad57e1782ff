"""Benchmark: time march of the paper's 4-bladed rotor at mu = 0.15 from its trimmed state.

In one run, on the same equations (the paper's ordering, shipped), with the tip flap of
blade 1 checked at every 2 deg sample against a converged reference (Newmark at 0.25 deg)
and the 4/rev in-plane hub force against the time-spectral solution:

* the default route of ``symrotor simulate``: Radau IIA in generated code (symrotor/radau.py);
* Radau at other steps (``--radau-steps``), same code (the step is an input of it);
* Newmark at 2 deg with its step loop in generated code (symrotor/newmark_block.py:
  modified Newton, effective Jacobian shared by a block of steps), compiled, lean model;
* Newmark at 2 deg, compiled, on the lean model (Python step loop);
* Newmark at 2 deg on CasADi's virtual machine, lean model;
* the march before issue 11: Newmark at 2 deg, compiled, on the exact-kinematics model;
* SciPy's Radau (solve_ivp) on the same equations with their exact Jacobian, at the
  loosest tolerance that matches the default route's tip accuracy.

Each route is timed five times, the routes interleaved (this machine's timings scatter by
25 % and more); the median and the spread are printed. Code generation and compilation
happen before the clock starts (the first run of a cold cache compiles for a few minutes).
Also printed: operations per blade of the residual and of one Newton update, lean against
the reference forms.

Run: ``python studies/benchmarks/march_benchmark.py [--revs R] [--radau-steps DEG[:J] ...] [--newmark-tols TOL ...] [--lean-only]``.
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import CASES, radau_options  # noqa: E402
from symrotor.blade import BladeModel  # noqa: E402
from symrotor.cases import load_case  # noqa: E402
from symrotor.codegen import shared_subexpressions  # noqa: E402
from symrotor.harmonics import complex_harmonics  # noqa: E402
from symrotor.march import RotorMarch, march, periodic_start  # noqa: E402
from symrotor.models import build_blade_model  # noqa: E402
from symrotor.newmark import newton_update  # noqa: E402
from symrotor.newmark_block import NewmarkBlockOptions  # noqa: E402
from symrotor.radau import RadauOptions  # noqa: E402
from symrotor.response import solve_periodic  # noqa: E402
from symrotor.trim import solve_trim  # noqa: E402

REPEATS = 5


def with_ordering(case, ordering: str):
    rotor = case.rotor
    return replace(case, rotor=replace(rotor, discretisation=replace(rotor.discretisation, ordering=ordering)))


def operation_counts(disc) -> list[str]:
    """Operations per blade (CasADi instructions, subexpressions shared) of the residual and the update."""
    forms = (("lean (default)", build_blade_model(disc)), ("ordered reference", BladeModel(disc)),
             ("exact kinematics", BladeModel(replace(disc, ordering="full"))))
    lines = []
    for label, model in forms:
        res = shared_subexpressions(model.residual).n_instructions()
        upd = shared_subexpressions(newton_update(model.residual)).n_instructions()
        lines.append(f"  {label:18s}: residual {res:7d}, Newton update {upd:7d}")
    return lines


def tip(q: np.ndarray, disc) -> np.ndarray:
    return disc.tip_deflection(q)["w_tip_over_R"]


def scipy_radau(rm: RotorMarch, start, revs: float, rtol: float, samples: np.ndarray):
    """solve_ivp Radau on the same equations in first-order form, with their exact Jacobian."""
    nb, n = rm.nb, rm.n

    def split(y):
        return y[: nb * n].reshape(nb, n), y[nb * n:].reshape(nb, n)

    def rhs(tau, y):
        q, v = split(y)
        return np.concatenate([v.ravel(), rm.initial_acceleration(q, v, tau).ravel()])

    def jac(tau, y):
        q, v = split(y)
        a = rm.initial_acceleration(q, v, tau)
        _, dq, dv, m = rm.residual_fn()(q, v, a, tau)
        out = np.zeros((2 * nb * n, 2 * nb * n))
        out[: nb * n, nb * n:] = np.eye(nb * n)
        for b in range(nb):
            rows = slice(nb * n + b * n, nb * n + (b + 1) * n)
            out[rows, b * n:(b + 1) * n] = -np.linalg.solve(m[b], dq[b])
            out[rows, nb * n + b * n: nb * n + (b + 1) * n] = -np.linalg.solve(m[b], dv[b])
        return out

    y0 = np.concatenate([start[0].ravel(), start[1].ravel()])
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, revs * 2 * np.pi), y0, method="Radau", rtol=rtol, atol=rtol * 1e-2, t_eval=samples, jac=jac)
    wall = time.perf_counter() - t0
    q = sol.y[: nb * n].T.reshape(len(samples), nb, n)
    return q, wall, sol.nfev, sol.njev


def four_per_rev_error(res, per) -> float:
    """Relative error of the last revolution's 4/rev H force against the time-spectral solution."""
    ref = per.hub_harmonics()["H"][4]
    return abs(complex_harmonics(res.hub["H"][-181:-1], 8)[4] - ref) / abs(ref)


def scipy_comparison(case, start, lam: float, revs: float, disc, ref_tip: np.ndarray, radau_err: float,
                     radau_wall: float, sim: float) -> None:
    """SciPy's Radau at tightening tolerances until its tip flap is as accurate as the default
    route's; prints each and the default route's share of its wall time."""
    rm = RotorMarch(case, lam, compiled=True)
    rm.jac, rm.residual_mass  # noqa: B018 - load the compiled Functions before the clock starts
    samples = np.arange(int(round(revs * 180)) + 1) * math.radians(2)
    for rtol in (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6):
        runs = [scipy_radau(rm, start, revs, rtol, samples) for _ in range(3)]
        q, wall, nfev, njev = min(runs, key=lambda r: r[1])
        err = float(np.max(np.abs(tip(q[:, 0], disc) - ref_tip)))
        print(f"SciPy Radau rtol {rtol:.0e}: {sim / wall:6.2f} x real time, {nfev} right-hand sides, {njev} Jacobians, "
              f"tip error {err:.2e}")
        if err <= radau_err:
            print(f"at the same tip accuracy the default route takes {radau_wall / wall:.3f} of SciPy Radau's wall time")
            break


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--revs", type=float, default=2.0)
    ap.add_argument("--radau-steps", nargs="*", default=[], metavar="DEG[:J]",
                    help="Radau steps to time beside the default, deg, each optionally with the steps that "
                         "share a Newton matrix (36:1)")
    ap.add_argument("--newmark-tols", type=float, nargs="*", default=[], metavar="TOL",
                    help="generated-loop Newmark residual tolerances to time beside the default (1e-10)")
    ap.add_argument("--lean-only", action="store_true",
                    help="time only the routes on the lean model (not the exact model, not SciPy's Radau)")
    args = ap.parse_args()
    revs = args.revs
    case = load_case(CASES / "rotor4_mu015.toml")
    trimmed = solve_trim(case, case.trim)
    case = case.replace_controls(trimmed.controls)
    start, lam = periodic_start(trimmed.response), trimmed.inflow
    per = solve_periodic(replace(case, inflow_model="fixed", fixed_inflow=lam, harmonics=14))
    disc = case.rotor.discretisation
    sim = revs * 2 * np.pi / case.rotor.omega
    print(f"4-bladed rotor, mu = 0.15, trimmed, {disc.n_dof} coordinates per blade ({disc.ordering}), "
          f"{revs:g} revolutions ({sim:.3f} s simulated), output every 2 deg")
    print("operations per blade (CasADi instructions, subexpressions shared):")
    print("\n".join(operation_counts(disc)))
    ref = march(case, revs, 0.25, start=start, inflow=lam, compiled=True)
    ref_tip = np.interp(np.arange(int(round(revs * 180)) + 1) * math.radians(2), ref.psi, tip(ref.q[:, 0], disc))
    default = f"Radau IIA {RadauOptions().step_deg:g} deg (default, compiled)"
    routes = {default: lambda: march(case, revs, 2.0, start=start, inflow=lam, method="radau", compiled=True)}
    for spec in args.radau_steps:
        opts = radau_options(spec)
        routes[f"Radau IIA {opts.step_deg:g} deg, matrix every {opts.jacobian_every}"] = (
            lambda opts=opts: march(case, revs, 2.0, start=start, inflow=lam, method="radau", compiled=True,
                                    radau=opts))
    routes |= {
        "Newmark 2 deg, generated step loop, lean": lambda: march(case, revs, 2.0, start=start, inflow=lam,
                                                                  method="implicit_block", compiled=True),
    }
    for tol in args.newmark_tols:
        routes[f"Newmark 2 deg, generated step loop, tol {tol:g}"] = (
            lambda tol=tol: march(case, revs, 2.0, start=start, inflow=lam, method="implicit_block", compiled=True,
                                  newmark_block=NewmarkBlockOptions(tol=tol)))
    routes |= {
        "Newmark 2 deg, compiled, lean": lambda: march(case, revs, 2.0, start=start, inflow=lam, compiled=True),
        "Newmark 2 deg, virtual machine, lean": lambda: march(case, revs, 2.0, start=start, inflow=lam, compiled=False),
    }
    if not args.lean_only:
        full = with_ordering(case, "full")
        full_start = periodic_start(solve_periodic(replace(full, inflow_model="fixed", fixed_inflow=lam)))
        routes["Newmark 2 deg, compiled, exact model (before)"] = (
            lambda: march(full, revs, 2.0, start=full_start, inflow=lam, compiled=True))
    for run in routes.values():  # build or load the generated code before any clock starts
        run()
    walls = {k: [] for k in routes}
    results = {}
    for _ in range(REPEATS):
        for label, run in routes.items():
            results[label] = run()
            walls[label].append(results[label].wall_time)
    print(f"route{'':43s}  x real time: median (min-max)   tip error  H 4/rev error  iterations/step")
    for label, res in results.items():
        w = np.array(walls[label])
        err = float(np.max(np.abs(tip(res.q[:, 0], disc) - ref_tip)))
        print(f"{label:48s}  {sim / np.median(w):6.2f} ({sim / w.max():5.2f}-{sim / w.min():5.2f})"
              f"      {err:9.2e}  {four_per_rev_error(res, per):13.2e}  {np.mean(res.newton_iterations):6.2f}")
    radau_err = float(np.max(np.abs(tip(results[default].q[:, 0], disc) - ref_tip)))
    if not args.lean_only:
        scipy_comparison(case, start, lam, revs, disc, ref_tip, radau_err, np.median(walls[default]), sim)
    best = sim / np.median(walls[default])
    newmark = sim / np.median(walls["Newmark 2 deg, generated step loop, lean"])
    print(f"goal: default route >= 20 x real time with tip within 1e-5 R: {'met' if best >= 20 and radau_err < 1e-5 else 'NOT met'} "
          f"({best:.1f} x, tip error {radau_err:.1e})")
    print(f"goal: Newmark 2 deg >= 10 x real time (generated step loop): {'met' if newmark >= 10 else 'NOT met'} "
          f"({newmark:.1f} x)")
    print(f"peak memory: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
