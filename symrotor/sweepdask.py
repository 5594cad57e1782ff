"""A sweep's cases on a Dask distributed cluster (``symrotor sweep --scheduler``).

``--scheduler`` takes the address of a running scheduler (``tcp://HOST:PORT`` or
``HOST:PORT``), or ``local`` / ``local:N`` for a LocalCluster of N single-threaded worker
processes on this machine (``local``: one per core), started for the sweep and stopped
after it. Each case runs as one task (:func:`symrotor.sweeprun.solve_case`); its record
comes back to this process, which writes it atomically into ``DIR/cases`` as it arrives,
so the case files, the resumption and the table are those of a local run. A worker is a
long-lived process: the blade model, the compiled code it loads and the airframe are
built once per worker and serve all its cases; with compiled code the first case runs
alone first, so that the code is built once and the other workers load it from the cache
(on a cluster of several machines, once per machine unless ``$SYMROTOR_CACHE`` is a
shared directory). The workers of a remote cluster must see the base case's fuselage file
at the same path.

Needs the optional extra ``symrotor[dask]`` (dask and distributed).
"""

from __future__ import annotations

import os
import time
from contextlib import contextmanager
from typing import Callable, Iterator

from . import interrupts
from .errors import InputError, SymrotorError
from .validation import Field, check_value

__all__ = ["LOCAL", "cluster", "parse_scheduler", "run_on_cluster", "worker_count"]

#: The scheduler argument that starts a LocalCluster (``local`` or ``local:N``).
LOCAL = "local"
#: Most processes of a LocalCluster.
MAX_LOCAL_WORKERS = 256
#: Seconds to wait for a remote scheduler to answer.
CONNECT_TIMEOUT_S = 20.0


def parse_scheduler(text: str) -> tuple[str | None, int | None]:
    """``(address, None)`` for a scheduler's address, ``(None, N)`` for ``local[:N]``.

    Raises
    ------
    InputError
        Naming ``--scheduler``: an empty address or a bad worker count.
    """
    text = text.strip()
    if text == LOCAL:
        return None, os.cpu_count() or 1
    if text.startswith(LOCAL + ":"):
        count = text[len(LOCAL) + 1:]
        if not count.isdigit():
            raise InputError("argument", "--scheduler", f"local:N needs a whole number of workers, got '{count}'")
        spec = Field(int, "", 1, MAX_LOCAL_WORKERS)
        return None, check_value("argument", "--scheduler", int(count), spec)
    if not text or ":" not in text:
        raise InputError("argument", "--scheduler", f"'{text}' is neither local, local:N nor a scheduler address "
                                                    "(tcp://HOST:PORT or HOST:PORT)")
    return text, None


def _distributed():
    """The distributed package, or a clear message naming the extra."""
    try:
        import distributed
    except ImportError:
        raise InputError("argument", "--scheduler", "needs dask's distributed scheduler: "
                                                    "pip install 'symrotor[dask]'") from None
    return distributed


@contextmanager
def cluster(scheduler: str) -> Iterator[object]:
    """A Dask client: of a LocalCluster started here (stopped after the block), or of the
    running scheduler at the address.

    Raises
    ------
    InputError
        Without the dask extra, or for a bad ``--scheduler``.
    SymrotorError
        If the scheduler at the address does not answer.
    """
    address, n_local = parse_scheduler(scheduler)
    distributed = _distributed()
    import logging
    if address is None:
        # Single-threaded processes; dask's nanny also sets OMP_NUM_THREADS=1 and the like in them.
        local = distributed.LocalCluster(n_workers=n_local, threads_per_worker=1, processes=True,
                                         dashboard_address=None, silence_logs=logging.ERROR)
        try:
            with distributed.Client(local) as client:
                yield client
        finally:
            local.close()
        return
    try:
        client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise SymrotorError(f"--scheduler {address}: no Dask scheduler answered ({exc})") from None
    with client:
        yield client


def worker_count(client) -> int:
    """Workers of the cluster now."""
    return len(client.scheduler_info().get("workers", {}))


def run_on_cluster(client, solve_case: Callable[..., dict], todo: list, args: tuple, first_alone: bool,
                   done: Callable[[dict], None], write: Callable[[dict], None]) -> None:
    """Run the cases ``todo`` on the cluster; ``write`` then ``done`` each record as it comes.

    Parameters
    ----------
    client : distributed.Client
    solve_case : callable
        ``solve_case(plan, *args)``, a case's record (:func:`symrotor.sweeprun.solve_case`).
    todo : list of CasePlan
    args : tuple
        The other arguments of ``solve_case``.
    first_alone : bool
        Run the first case before submitting the others (it builds the compiled code).

    Raises
    ------
    SymrotorError
        If a case's worker died as often as the scheduler allows (``KilledWorker``); the
        finished cases are kept.
    """
    if first_alone and todo:
        _gather(client, [client.submit(solve_case, todo[0], *args, key=f"case-{todo[0].key}", pure=False)],
                done, write)
        todo = todo[1:]
    futures = [client.submit(solve_case, plan, *args, key=f"case-{plan.key}", pure=False) for plan in todo]
    _gather(client, futures, done, write)


def _gather(client, futures: list, done: Callable[[dict], None], write: Callable[[dict], None]) -> None:
    """Pass on the futures' records as they finish; cancel the rest on an interrupt or error."""
    pending = list(futures)
    try:
        while pending:
            ready = [f for f in pending if f.done()]
            if not ready:
                time.sleep(0.05)
                interrupts.check()
                continue
            for future in ready:
                pending.remove(future)
                try:
                    record = future.result()
                except Exception as exc:
                    if interrupts.caused(exc):
                        raise
                    raise SymrotorError(f"a case failed on the cluster ({type(exc).__name__}: {exc}); the finished "
                                        "cases are kept: run the same command again to resume") from None
                write(record)
                done(record)
    except BaseException:
        client.cancel(pending)
        raise
