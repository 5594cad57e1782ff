"""Running a sweep (:mod:`symrotor.sweep`): cases in local processes, each kept as it finishes.

Every finished case is one JSON file ``DIR/cases/KEY.json`` (``KEY`` the hash of its
resolved inputs), written atomically by the process that ran it; a run of the same sweep
skips the cases whose files exist, so an interrupted sweep resumes where it stopped and a
finished case is never run again. A case that fails (no convergence, a value the files
refuse) is a file too, with its reason. The table ``DIR/results.csv`` (and
``DIR/results.parquet`` when pyarrow is installed) is rebuilt from the case files, in the
sweep's order, so it does not depend on how the cases were spread over processes.
"""

from __future__ import annotations

import csv
import fcntl
import io
import json
import math
import multiprocessing
import os
import signal
import time
import warnings
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

import numpy as np
from threadpoolctl import ThreadpoolController

from . import interrupts
from .cases import Case, parse_case
from .codegen import compiling
from .errors import ConvergenceError, InputError, SymrotorError
from .harmonics import as_list
from .io import write_text
from .response import solve_periodic
from .sweep import CasePlan, Sweep, case_inputs, fuselage_inputs, fuselage_values
from .targets import CONTROL_NAMES
from .trim import solve_trim

__all__ = ["CASES", "LOCK", "MEMBERS", "SweepRun", "exclusive", "finished_cases", "run_case", "run_sweep", "solve_case",
           "table_rows", "write_record", "write_tables"]

#: The directory of the case files inside the output directory.
CASES = "cases"
#: Columns before the parameters and after them, before the results.
LEAD, STATUS = ("index", "case"), ("converged", "reason", "wall_time_s")

_frames: dict = {}


@dataclass(frozen=True)
class SweepRun:
    """What a run of a sweep did.

    Attributes
    ----------
    total : int
        Cases of the sweep (distinct inputs).
    skipped : int
        Cases already finished by an earlier run.
    ran : int
        Cases run now.
    failed : int
        Cases of the sweep that failed (earlier runs' included).
    wall_time_s : float
        Wall time of this run, s.
    files : dict
        The tables written (:func:`write_tables`).
    """

    total: int
    skipped: int
    ran: int
    failed: int
    wall_time_s: float
    files: dict


def _finite(value):
    """A float, or None for one that is not finite (JSON has no NaN)."""
    value = float(value)
    return value if math.isfinite(value) else None


def _harmonic_columns(prefix: str, coeffs) -> dict:
    """``PREFIX_n_amp`` and ``PREFIX_n_phase_deg`` of complex harmonics 0..N."""
    out = {}
    for row in as_list(coeffs):
        out[f"{prefix}_{row['n']}_amp"] = _finite(row["amplitude"])
        out[f"{prefix}_{row['n']}_phase_deg"] = _finite(row["phase_deg"])
    return out


def response_columns(response) -> dict:
    """The scalar results of a periodic response: controls (deg), inflow, C_T and the hub-load
    harmonics (``hub_T_1_amp`` in N, moments in N m, phases in deg)."""
    case = response.case
    out = {f"{k}_deg": _finite(math.degrees(getattr(case.controls, k))) for k in CONTROL_NAMES}
    out.update(inflow=_finite(response.inflow), CT=_finite(response.ct))
    for load, coeffs in response.hub_harmonics().items():
        out.update(_harmonic_columns(f"hub_{load}", coeffs))
    return out


def vibration_columns(points: list) -> dict:
    """Seat-acceleration harmonics (``port_z_1_g``: amplitude in g, ``port_z_1_phase_deg`` its
    phase in deg, n = 1 .. 2N + 1), ISO 2631-1 weighted r.m.s. (m/s^2), total value ``a_v``
    and comfort of every point."""
    out = {}
    for p in points:
        block = p.to_json()
        for d, rows in block["harmonics"].items():
            for h in rows:
                out[f"{p.point}_{d}_{h['n']}_g"] = _finite(h["amplitude_g"])
                out[f"{p.point}_{d}_{h['n']}_phase_deg"] = _finite(h["phase_deg"])
        for d, v in block["weighted_rms_ms2"].items():
            out[f"{p.point}_weighted_rms_{d}_ms2"] = _finite(v)
        out[f"{p.point}_a_v_ms2"] = _finite(block["total_value_ms2"])
        out[f"{p.point}_comfort"] = " / ".join(block["comfort"])
    return out


def _airframe(task: dict, case: Case, values: dict):
    """The airframe of the vibration, built once per process for each fuselage, its
    parameters' ``values`` (:func:`symrotor.sweep.fuselage_values`) and the points."""
    from .cabin_vibration import airframe
    vib = task["vibration"]
    path = vib["fuselage"] or case.fuselage
    key = (path, tuple(sorted(values.items())), tuple(vib["points"]), vib["damping"])
    if key not in _frames:
        model = None
        if values:
            from .fe.model import parse_fuselage
            from .validation import load_toml
            model = parse_fuselage(fuselage_inputs(load_toml(path), values), path)
        _frames[key] = airframe(vib["fuselage"], case, tuple(vib["points"]), vib["damping"], model=model)
    return _frames[key]


def gust_columns(case: Case, options: dict, compiled: bool) -> dict:
    """The hub loads through the case's gust: a march (Radau) from the case's periodic state
    (trimmed to its ``[trim]`` targets if it has them) ``lead_s`` before the gust's onset to
    ``tail_s`` after it has passed. Columns ``gust_T_mean_before`` (the mean over the last
    revolution before the onset), ``gust_T_max`` and ``gust_T_min`` (from the onset on), N
    for forces and N m for moments, and the march's wall time.

    Raises
    ------
    ConvergenceError
        If the march stopped early (its reason).
    """
    from .simulation import simulate
    gust, omega = case.gust, case.rotor.omega
    start = max(gust.onset - options["lead_s"], 0.0)
    duration = gust.onset - start + gust.duration(case.flight_speed) + options["tail_s"]
    sim = simulate(case, duration * omega / (2 * math.pi), options["dpsi_deg"], start="trim",
                   gust_time_offset=start, method="radau", compiled=compiled)
    result = sim.result
    if result.stopped:
        raise ConvergenceError(f"the gust march stopped: {result.stopped}")
    clock = result.t + start
    before = (clock < gust.onset) & (clock >= gust.onset - 2 * math.pi / omega)
    during = clock >= gust.onset
    out = {}
    for load, history in result.hub.items():
        history = np.asarray(history)
        out[f"gust_{load}_mean_before"] = _finite(history[before].mean()) if before.any() else None
        out[f"gust_{load}_max"] = _finite(history[during].max())
        out[f"gust_{load}_min"] = _finite(history[during].min())
    out["march_wall_time_s"] = _finite(result.wall_time)
    return out


def _solve(case: Case, task: dict, compiled: bool, values: dict) -> dict:
    """Run what the sweep asks of one case (``values`` its fuselage parameters); its result columns."""
    if task["run"] == "gust":
        return gust_columns(case, task["march"], compiled)
    if task["vibration"] is not None:
        from .cabin_vibration import case_vibration
        frame = _airframe(task, case, values)
        result = case_vibration(case, frame, trim=task["run"] == "trim", compiled=compiled)
        return {**response_columns(result.response), **vibration_columns(result.points)}
    if task["run"] == "trim":
        res = solve_trim(case, case.trim)
        return {**response_columns(res.response), "trim_iterations": res.iterations,
                "trim_violation": _finite(res.constraint_violation)}
    return response_columns(solve_periodic(case))


def solve_case(plan: CasePlan, task: dict, case_path: str, base: tuple, compiled: bool) -> dict:
    """Run one case (``base`` the parsed case and rotor files); its record, not written.

    Every error but an interrupt is the case's failure, with its reason. The case runs on one
    BLAS thread wherever it runs (this process, a local worker, a Dask worker): the thread
    count changes the last bits of OpenBLAS's sums, and a row must not depend on where it ran.
    """
    with _blas().limit(limits=1, user_api="blas"):
        return _solve_record(plan, task, case_path, base, compiled)


_controller: list = []


def _blas() -> ThreadpoolController:
    """The process's BLAS libraries, found once (a new search each case costs 10 ms)."""
    if not _controller:
        # SciPy brings its own OpenBLAS, loaded on the first import of scipy.linalg: a search
        # before that would leave it on two threads in this process (and a case's last bits
        # would then depend on whether it ran here or in a worker started with one thread).
        import scipy.linalg  # noqa: F401
        _controller.append(ThreadpoolController())
    return _controller[0]


def _solve_record(plan: CasePlan, task: dict, case_path: str, base: tuple, compiled: bool) -> dict:
    """:func:`solve_case` on the threads it was given; ``solve_s`` the solve alone and
    ``cpu_s`` the process's CPU time in the case, s (``cpu_s`` below ``wall_time_s``: the
    process waited for a core)."""
    t0, cpu0 = time.perf_counter(), time.process_time()
    record = {"key": plan.key, "index": plan.index, "values": plan.values, "converged": False, "reason": "",
              "results": {}, "pid": os.getpid()}
    try:
        case_raw, rotor_raw = case_inputs(*base, plan.values)
        case = parse_case(case_raw, case_path, rotor_raw)
        t_solve = time.perf_counter()
        with compiling(compiled):
            record["results"] = _solve(case, task, compiled, fuselage_values(plan.values))
        record["solve_s"] = time.perf_counter() - t_solve
        record["converged"] = True
    except Exception as exc:
        if interrupts.caused(exc):
            raise
        record["reason"] = str(exc) or type(exc).__name__
    record["wall_time_s"] = time.perf_counter() - t0
    record["cpu_s"] = time.process_time() - cpu0
    return record


def write_record(out_dir: str | Path, record: dict) -> None:
    """Write a case's record atomically as ``DIR/cases/KEY.json``."""
    write_text(Path(out_dir) / CASES / f"{record['key']}.json", json.dumps(record, allow_nan=False) + "\n")


def run_case(plan: CasePlan, task: dict, case_path: str, base: tuple, out_dir: str, compiled: bool) -> dict:
    """:func:`solve_case`, its file written atomically by the process that ran it; its record."""
    record = solve_case(plan, task, case_path, base, compiled)
    write_record(out_dir, record)
    return record


def _read_record(out_dir: Path, key: str) -> dict | None:
    """The record of case ``key`` in ``DIR/cases``, or None (none, or unreadable: to be run)."""
    path = Path(out_dir) / CASES / f"{key}.json"
    try:
        record = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and record.get("key") == key else None


def finished_cases(out_dir: str | Path, sweep: Sweep) -> dict[str, dict]:
    """The records of the sweep's cases already in ``DIR/cases`` (unreadable ones left out, to be run)."""
    found = {}
    for plan in sweep.cases:
        if plan.key not in found and (record := _read_record(Path(out_dir), plan.key)) is not None:
            found[plan.key] = record
    return found


#: The lock file of an output directory a sweep is running in.
LOCK = "sweep.lock"
#: What a sweep's output directory holds.
MEMBERS = (CASES, LOCK, "results.csv", "results.parquet")


@contextmanager
def exclusive(out_dir: str | Path) -> Iterator[None]:
    """Hold the output directory for one run: a second run there at the same time is refused
    (it would run the same cases), and temporary files that a killed run left are removed.

    Raises
    ------
    InputError
        If another sweep holds the directory.
    """
    out_dir = Path(out_dir)
    (out_dir / CASES).mkdir(parents=True, exist_ok=True)
    fd = os.open(out_dir / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise InputError("argument", "--out", f"{out_dir} is in use by another sweep running there") from None
    try:
        for tmp in (out_dir / CASES).glob(".*.json*"):  # a case file a killed process did not finish writing
            tmp.unlink(missing_ok=True)
        yield
    finally:
        os.close(fd)


def _worker_init() -> None:
    """A worker leaves Ctrl-C to the parent, which stops the workers itself."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _stop(executor: ProcessPoolExecutor) -> None:
    """Stop the workers at once (the case each was running is lost; the finished ones are on disk)."""
    # The executor has no public way to end running tasks: terminate its processes.
    for proc in list(getattr(executor, "_processes", {}).values()):
        if proc.is_alive():
            proc.terminate()
    executor.shutdown(wait=True, cancel_futures=True)


#: The environment of worker processes: one BLAS / OpenMP thread each, so that N workers
#: keep N cores busy instead of fighting over them (numpy's OpenBLAS starts a thread per core).
WORKER_THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@contextmanager
def _worker_environment() -> Iterator[None]:
    """:data:`WORKER_THREADS` in the environment the worker processes start with (a value
    the user set is kept); the parent's own environment after the block as before."""
    before = {k: os.environ.get(k) for k in WORKER_THREADS}
    for key, value in WORKER_THREADS.items():
        os.environ.setdefault(key, value)
    try:
        yield
    finally:
        for key, value in before.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def _in_pool(todo: list, args: tuple, workers: int, done: Callable[[dict], None]) -> None:
    """Run ``todo`` in ``workers`` processes, calling ``done`` with each record as it comes."""
    with _worker_environment():  # the processes start at the first submit
        executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                       initializer=_worker_init)
        futures = {executor.submit(run_case, plan, *args) for plan in todo}
    try:
        while futures:
            ready, futures = wait(futures, timeout=0.5, return_when=FIRST_COMPLETED)
            interrupts.check()
            for future in ready:
                done(future.result())
    except BaseException:
        _stop(executor)
        raise
    executor.shutdown(wait=True)


#: How often the pool is started again after a worker died, in one run.
RESTARTS = 3


def _in_pools(todo: list, args: tuple, workers: int, records: dict, done: Callable[[dict], None]) -> None:
    """:func:`_in_pool`, started again on the cases left when a worker process dies (killed,
    out of memory): the case it was running runs again, the finished ones do not.

    Raises
    ------
    SymrotorError
        After :data:`RESTARTS` restarts; the finished cases are kept.
    """
    out_dir = Path(args[3])
    for attempt in range(RESTARTS + 1):
        for plan in todo:  # cases a worker finished whose result the broken pool did not pass on
            if plan.key not in records and (record := _read_record(out_dir, plan.key)) is not None:
                done(record)
        left = [p for p in todo if p.key not in records]
        try:
            return _in_pool(left, args, min(workers, len(left)), done) if left else None
        except BrokenExecutor as exc:
            if attempt == RESTARTS:
                raise SymrotorError(f"worker processes died {RESTARTS + 1} times ({exc}); the finished cases are "
                                    "kept: run the same command again to resume") from None
            warnings.warn(f"a worker process died; starting the workers again for the "
                          f"{len([p for p in todo if p.key not in records])} cases left", stacklevel=1)


def run_sweep(sweep: Sweep, out_dir: str | Path, workers: int = 1, compiled: bool = False,
              report: Callable[[int, int, int, int, float], None] | None = None, client=None) -> SweepRun:
    """Run the cases of ``sweep`` not yet finished in ``out_dir``, then rebuild its tables.

    Parameters
    ----------
    sweep : Sweep
    out_dir : str or Path
        The output directory (``cases/`` and the tables).
    workers : int
        Processes; 1 runs the cases in this process.
    compiled : bool
        Whether the blade Functions run as compiled code (built once, shared through the cache).
    report : callable, optional
        ``report(done, failed, total, ran, elapsed_s)`` after each case.
    client : distributed.Client, optional
        Run the cases on this Dask cluster instead (:mod:`symrotor.sweepdask`; ``workers`` unused).

    Returns
    -------
    SweepRun
    """
    with exclusive(out_dir):
        t0 = time.perf_counter()
        records = finished_cases(out_dir, sweep)
        skipped = len(records)
        _run_todo(sweep, out_dir, workers, compiled, records, report, client)
        failed = sum(not r["converged"] for r in records.values())
        return SweepRun(len({p.key for p in sweep.cases}), skipped, len(records) - skipped, failed,
                        time.perf_counter() - t0, write_tables(sweep, out_dir))


def _run_todo(sweep: Sweep, out_dir: str | Path, workers: int, compiled: bool, records: dict, report,
              client=None) -> None:
    """Run the cases without a record, adding their records to ``records`` as they finish."""
    t0 = time.perf_counter()
    skipped = len(records)
    todo = list({p.key: p for p in sweep.cases if p.key not in records}.values())
    total = len({p.key for p in sweep.cases})
    args = (sweep.task(), sweep.case_path, sweep.base, str(out_dir), compiled)

    def done(record: dict) -> None:
        records[record["key"]] = record
        if report:
            failed = sum(not r["converged"] for r in records.values())
            report(len(records), failed, total, len(records) - skipped, time.perf_counter() - t0)

    if report:
        report(len(records), sum(not r["converged"] for r in records.values()), total, 0, 0.0)
    # Compiled code not in the cache yet: the first case builds it, alone, before the workers load it.
    build_first = bool(todo) and _code_to_build(sweep, compiled)
    if client is not None:
        from .sweepdask import run_on_cluster
        task = (sweep.task(), sweep.case_path, sweep.base, compiled)
        return run_on_cluster(client, solve_case, todo, task, build_first, done,
                              lambda record: write_record(out_dir, record))
    if todo and (workers == 1 or build_first):
        done(run_case(todo.pop(0), *args))
    if workers == 1 or len(todo) <= 1:
        for plan in todo:
            done(run_case(plan, *args))
    else:
        _in_pools(todo, args, workers, records, done)


def _code_to_build(sweep: Sweep, compiled: bool) -> bool:
    """Whether the cases run compiled code that is not in the cache yet (for the base case's
    blade model; a sweep of the model's fields builds the others in the workers)."""
    if not compiled:
        return False
    from .models import build_blade_model
    from .response import PERIODIC_FUNCTIONS
    try:
        case = parse_case(sweep.base[0], sweep.case_path, sweep.base[1])
    except InputError:
        return True
    return not build_blade_model(case.rotor.discretisation).fast_is_cached(PERIODIC_FUNCTIONS)


def table_rows(sweep: Sweep, records: dict) -> tuple[list, list]:
    """The columns and rows of the table: one row per case of the sweep, in its order."""
    rows, result_keys = [], {}
    for plan in sweep.cases:
        rec = records.get(plan.key)
        if rec is None:
            continue
        row = {"index": plan.index, "case": plan.key, **plan.values, "converged": rec["converged"],
               "reason": rec["reason"], "wall_time_s": rec["wall_time_s"], **rec["results"]}
        result_keys.update(dict.fromkeys(rec["results"]))
        rows.append(row)
    return [*LEAD, *sweep.parameters, *STATUS, *result_keys], rows


def _csv_text(columns: list, rows: list) -> str:
    """The table as CSV (empty cells for missing values, floats as Python writes them)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row.get(c) is None else repr(row[c]) if isinstance(row[c], float) else row[c]
                         for c in columns])
    return buf.getvalue()


def _write_parquet(target: Path, columns: list, rows: list) -> bool:
    """Write the table as Parquet if pyarrow is installed; whether it was."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ModuleNotFoundError:
        return False
    except Exception as exc:  # installed but broken, e.g. built for numpy 2 beside numpy 1
        warnings.warn(f"pyarrow is installed but does not import ({exc}); no Parquet table, only {target.stem}.csv",
                      stacklevel=2)
        return False
    from .io import atomic_path
    table = pa.table({c: [row.get(c) for row in rows] for c in columns})
    with atomic_path(target) as tmp:
        pq.write_table(table, tmp)
    return True


def write_tables(sweep: Sweep, out_dir: str | Path) -> dict[str, str]:
    """Rebuild ``results.csv`` (and ``results.parquet`` with pyarrow) from the case files.

    Returns
    -------
    dict
        ``{"csv": path, "parquet": path or None}``.
    """
    out_dir = Path(out_dir)
    columns, rows = table_rows(sweep, finished_cases(out_dir, sweep))
    write_text(out_dir / "results.csv", _csv_text(columns, rows))
    parquet = out_dir / "results.parquet"
    return {"csv": str(out_dir / "results.csv"),
            "parquet": str(parquet) if _write_parquet(parquet, columns, rows) else None}
