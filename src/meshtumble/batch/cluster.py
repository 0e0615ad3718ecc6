"""Where the tasks run: a local Dask cluster of processes, or an existing one (``--scheduler``).

A local cluster has ``workers`` processes of one thread each (meshtumble's work is numpy under
the GIL; one thread per process shares the cores without contention), listening on 127.0.0.1
only, with no dashboard; each worker imports meshtumble once, on its first task, and keeps it.
Dask's nannies start workers with ``MALLOC_TRIM_THRESHOLD_=65536`` (memory handed back to the
system early); with numpy's many short-lived temporaries of a few hundred kB that doubles the time
of a sweep's chunk (measured: 50k directions 0.67 s against 1.72 s), so a local cluster's workers
keep glibc's default (:data:`WORKER_ENVIRON`; the thread limits of one-thread workers are kept).
The tasks and results are plain picklable values, so the same job runs unchanged on any
``tcp://HOST:PORT`` scheduler whose workers have meshtumble installed.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterator
from contextlib import contextmanager

from ..errors import MeshtumbleError

__all__ = ["RETRIES", "check_scheduler", "check_workers", "dask_client", "default_workers"]

#: times a task is re-run after its worker died (Dask's ``retries``)
RETRIES = 2
#: environment of a local cluster's worker processes (Dask's ``distributed.nanny.pre-spawn-environ``
#: without its ``MALLOC_TRIM_THRESHOLD_``: module docstring)
WORKER_ENVIRON = {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1}
#: longest wait to connect to a ``--scheduler``, s
CONNECT_TIMEOUT = 10.0


def default_workers() -> int:
    """One worker per CPU the process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


#: most local workers per CPU: one-thread processes of numpy work gain nothing beyond one a CPU
WORKERS_PER_CPU = 4
#: memory a local worker process holds before its first file (Python, numpy, Dask, meshtumble), bytes
BYTES_PER_WORKER = 250e6


def check_workers(workers: int | None) -> int:
    """``--workers`` checked (a positive integer, at most :data:`WORKERS_PER_CPU` a CPU and what
    the memory holds at :data:`BYTES_PER_WORKER` each), or its default (one per CPU)."""
    if workers is None:
        return default_workers()
    if workers < 1:
        raise MeshtumbleError(f"--workers {workers}: must be at least 1")
    most = WORKERS_PER_CPU * default_workers()
    if workers > most:
        raise MeshtumbleError(
            f"--workers {workers}: at most {most} ({WORKERS_PER_CPU} per CPU of the {default_workers()} this "
            "process may use; more only add memory)"
        )
    from ..limits import check_memory

    check_memory(f"--workers {workers}", workers * BYTES_PER_WORKER)
    return workers


#: the protocols of Dask's comms a ``--scheduler`` address may name
SCHEDULER_PROTOCOLS = ("tcp", "tls", "ws", "wss", "ucx", "inproc")


def check_scheduler(address: str | None) -> str | None:
    """``--scheduler`` checked: ``PROTOCOL://HOST:PORT`` (:data:`SCHEDULER_PROTOCOLS`), PORT a
    whole number in [1, 65535], an IPv6 HOST in brackets; ``inproc://`` takes any name."""
    if address is None:
        return None
    protocol, sep, rest = address.partition("://")
    expected = f"--scheduler {address!r}: expected an address such as tcp://HOST:PORT"
    if not sep or protocol not in SCHEDULER_PROTOCOLS or not rest:
        raise MeshtumbleError(expected)
    if protocol == "inproc":
        return address
    host, colon, port = rest.rpartition(":")
    bracketed = host.startswith("[") and host.endswith("]")
    if not colon or not host or (":" in host and not bracketed) or not port.isdigit() or not 0 < int(port) < 65536:
        raise MeshtumbleError(expected + " (PORT in 1..65535, an IPv6 host in brackets)")
    return address


def _connect(client_class, scheduler: str):
    """A client of ``scheduler``, or a one-line refusal when it is not reached and greeted within
    :data:`CONNECT_TIMEOUT`: the scheduler is first asked who it is (:func:`_probe`), under a
    bound of its own, since a listener that accepts and never answers holds Dask's handshake
    past its connect timeout."""
    import asyncio

    try:
        asyncio.run(asyncio.wait_for(_probe(scheduler), CONNECT_TIMEOUT))
        return client_class(scheduler, timeout=CONNECT_TIMEOUT)
    except TimeoutError:
        raise MeshtumbleError(
            f"--scheduler {scheduler}: no Dask scheduler answered within {CONNECT_TIMEOUT:g} s"
        ) from None
    except Exception as exc:  # OSError, ValueError of a bad address, Dask's own
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MeshtumbleError(f"--scheduler {scheduler}: cannot connect ({first})") from None


async def _probe(scheduler: str) -> None:
    """Connect to ``scheduler``, ask for its identity and close: what a client does first."""
    from distributed.comm import connect

    comm = await connect(scheduler, timeout=CONNECT_TIMEOUT)
    try:
        await comm.write({"op": "identity", "reply": True})
        await comm.read()
    finally:
        await comm.close()


def _quiet_dask() -> None:
    """Dask's own log lines (a worker restarted, a closed comm at shutdown) off the terminal:
    the batch's rows say what happened to each file."""
    for name in ("distributed", "distributed.nanny", "distributed.worker", "distributed.scheduler", "tornado"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


@contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None) -> Iterator:
    """A ``distributed.Client``: of a new local cluster of ``workers`` processes, closed on exit,
    or connected to ``scheduler`` (left running on exit).

    Raises
    ------
    MeshtumbleError
        When the scheduler cannot be reached within :data:`CONNECT_TIMEOUT`.
    """
    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError as exc:
        raise MeshtumbleError(
            f"batch and sweep run on Dask, which is not installed ({exc.name}): pip install 'meshtumble[batch]'"
        ) from None

    _quiet_dask()
    settings = {
        # the whole connection, the handshake with it, within CONNECT_TIMEOUT (a listener that
        # accepts and never answers is given up on, not waited for)
        "distributed.comm.timeouts.connect": f"{CONNECT_TIMEOUT}s",
        "distributed.logging.distributed": "critical",
        "distributed.nanny.pre-spawn-environ": WORKER_ENVIRON,
        # a task whose worker died is run again elsewhere, up to RETRIES times (a local scheduler)
        "distributed.scheduler.allowed-failures": RETRIES,
    }
    with dask.config.set(settings):
        if scheduler is not None:
            client = _connect(Client, scheduler)
            try:
                yield client
            finally:
                client.close()
            return
        cluster = LocalCluster(
            n_workers=check_workers(workers),
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        )
        try:
            with Client(cluster) as client:
                yield client
        finally:
            cluster.close()
