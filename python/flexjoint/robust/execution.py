"""Where the batches run: in this process (serial), or on dask.distributed.

``DaskExecutor()`` starts a ``LocalCluster`` on 127.0.0.1 (one single-threaded worker process per
core, no dashboard unless asked for); ``DaskExecutor(address)`` connects to an existing scheduler
(``--scheduler tcp://HOST:PORT`` or ``$DASK_SCHEDULER_ADDRESS``) and fails at once, before any work,
when it cannot be reached. The FMUs go to the workers as bytes (scattered once, to every worker);
each worker writes them to a temporary folder and keeps its FMU instances for the whole study.

``map_batches`` returns the batch results in the order of the batches given, whatever the order in
which they finished; a worker that dies has its tasks rescheduled by Dask on the others (a batch is
a pure function of its inputs, so a rerun gives the same records).
"""

from __future__ import annotations

import itertools
import os
import re
import sys
import time
import uuid

from .evaluation import Batch, FmuBundle, run_batch

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
_ADDRESS = re.compile(r"^(tcp|tls|ws|wss|inproc|ucx)://[^\s/]+$")
WORKER_SATURATION = 2.0
WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


class SchedulerUnreachable(OSError):
    """The scheduler address does not answer (or is not an address)."""


class ProgressBar:
    """A text progress bar on stderr: redrawn in place on a terminal, a line every `interval` s
    otherwise (logs, CI)."""

    def __init__(
        self,
        label: str,
        total: int,
        unit: str = "batches",
        enabled: bool = True,
        stream=None,
        interval: float | None = None,
    ):
        self.label, self.total, self.unit, self.enabled = label, total, unit, enabled
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval = interval if interval is not None else (0.2 if self.tty else 5.0)
        self.start = self.last = time.perf_counter()
        self.done = 0

    def update(self, done: int, extra: str = "", force: bool = False) -> None:
        self.done = done
        now = time.perf_counter()
        if not self.enabled or (not force and now - self.last < self.interval):
            return
        self.last = now
        frac = done / self.total if self.total else 1.0
        width = 30
        bar = "#" * int(round(frac * width)) + "-" * (width - int(round(frac * width)))
        elapsed = now - self.start
        eta = f", ETA {elapsed / frac - elapsed:.0f} s" if 0 < frac < 1 else ""
        text = (
            f"[{self.label}] [{bar}] {done}/{self.total} {self.unit} ({100 * frac:.0f} %), "
            f"{elapsed:.1f} s{eta}{extra and ', ' + extra}"
        )
        if self.tty:
            self.stream.write("\r" + text.ljust(110) + ("\n" if done >= self.total else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and (self.tty or self.done < self.total or self.total == 0):
            self.update(self.done, force=True)


class SerialExecutor:
    """Every batch in this process, one after the other: the reference of the tests."""

    kind = "serial"

    def __init__(self, bundle: FmuBundle):
        self.bundle = bundle
        self.workers = 1

    def map_batches(self, batches: list[Batch], progress: ProgressBar | None = None, on_result=None) -> list[dict]:
        out = []
        for i, b in enumerate(batches, 1):
            out.append(run_batch(self.bundle, b))
            if on_result is not None:
                on_result(out[-1])
            if progress is not None:
                progress.update(i)
        return out

    def map_tasks(self, fn, items: list) -> list:
        """fn(bundle, item) for every item, in order."""
        return [fn(self.bundle, item) for item in items]

    def describe(self) -> dict:
        return {"executor": "serial", "workers": 1, "address": None}

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def check_address(address: str) -> str:
    address = address.strip()
    if not _ADDRESS.match(address):
        raise SchedulerUnreachable(f"{address!r} is not a scheduler address (expected tcp://HOST:PORT)")
    return address


class DaskExecutor:
    """Batches as tasks on dask.distributed: a LocalCluster (default) or an existing scheduler."""

    kind = "dask"

    def __init__(
        self,
        bundle: FmuBundle,
        address: str | None = None,
        workers: int | None = None,
        connect_timeout: float = 10.0,
        dashboard: bool = False,
    ):
        from distributed import Client, LocalCluster

        self.bundle = bundle
        self.cluster = None
        self.address = None if address is None else check_address(address)
        if self.address is None:
            import dask

            n = workers or os.cpu_count() or 1
            # Two tasks per worker thread instead of the default 1.1: the next batch is already on
            # the worker when one finishes, so the worker does not wait a scheduler round trip.
            with dask.config.set({"distributed.scheduler.worker-saturation": WORKER_SATURATION}):
                self.cluster = LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address="127.0.0.1:8787" if dashboard else None,
                    env=WORKER_ENV,
                )
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(self.address, timeout=connect_timeout)
            except (OSError, TimeoutError) as error:
                raise SchedulerUnreachable(
                    f"the Dask scheduler at {self.address} cannot be reached within "
                    f"{connect_timeout:g} s ({type(error).__name__}: {error})"
                ) from None
        try:
            self._bundle_future = self.client.scatter(bundle, broadcast=True, hash=False)
        except Exception:
            self.close()
            raise
        self._token = uuid.uuid4().hex[:8]
        self._counter = itertools.count()

    @property
    def workers(self) -> int:
        return max(1, len(self.client.scheduler_info(n_workers=-1).get("workers", {})))

    def map_batches(self, batches: list[Batch], progress: ProgressBar | None = None, on_result=None) -> list[dict]:
        from distributed import as_completed

        futures = [
            self.client.submit(
                run_batch,
                self._bundle_future,
                b,
                pure=False,
                key=f"flexjoint-robust-{self._token}-{next(self._counter)}",
            )
            for b in batches
        ]
        index = {f.key: i for i, f in enumerate(futures)}
        out: list[dict | None] = [None] * len(batches)
        try:
            for n, future in enumerate(as_completed(futures), 1):
                out[index[future.key]] = future.result()
                if on_result is not None:
                    on_result(out[index[future.key]])
                if progress is not None:
                    progress.update(n)
        finally:
            for f in futures:
                f.release()
        return out

    def map_tasks(self, fn, items: list) -> list:
        """fn(bundle, item) for every item, one task each, on the workers; results in order."""
        futures = [
            self.client.submit(
                fn, self._bundle_future, item, pure=False, key=f"flexjoint-robust-{self._token}-{next(self._counter)}"
            )
            for item in items
        ]
        try:
            return [f.result() for f in futures]
        finally:
            for f in futures:
                f.release()

    def describe(self) -> dict:
        info = self.client.scheduler_info(n_workers=-1)
        return {
            "executor": "dask",
            "address": info.get("address"),
            "workers": len(info.get("workers", {})),
            "local_cluster": self.cluster is not None,
            "threads": sum(w.get("nthreads", 0) for w in info.get("workers", {}).values()),
        }

    def close(self) -> None:
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def executor(
    bundle: FmuBundle,
    *,
    serial: bool = False,
    address: str | None = None,
    workers: int | None = None,
    connect_timeout: float = 10.0,
    dashboard: bool = False,
):
    """Serial, an existing cluster (address or $DASK_SCHEDULER_ADDRESS), or a LocalCluster."""
    if serial:
        return SerialExecutor(bundle)
    address = address or os.environ.get(SCHEDULER_ENV) or None
    return DaskExecutor(bundle, address, workers, connect_timeout, dashboard)


__all__ = [
    "DaskExecutor",
    "ProgressBar",
    "SCHEDULER_ENV",
    "SchedulerUnreachable",
    "SerialExecutor",
    "check_address",
    "executor",
]
