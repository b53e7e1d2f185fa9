"""Where the runs of a sweep execute: in-process, in a local process pool, or on Ray.

An :class:`Executor` maps a picklable top-level function over items and yields
``(item, result)`` pairs as each run finishes (not in item order). At most ``workers``
items are in flight at once; items are taken from the iterable lazily. If the consumer
stops early or a run raises, the runs not yet started are cancelled and the local
pool's workers are stopped, so nothing keeps running in the background. Local workers
ignore Ctrl-C (their parent stops them) and exit within a second if their parent dies
(``kill -9``).

Ray: the workers get the ``eventwalk`` package itself through the job's ``runtime_env``
(``py_modules``: the imported package's folder is uploaded), so a cluster needs only the
dependencies installed; without a worker count the executor uses the cluster's CPUs.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, Protocol, TypeVar

from eventwalk.closing import Closing
from eventwalk.config import ConfigError

T = TypeVar("T")
R = TypeVar("R")

EXECUTORS = ("local", "ray")
RAY_MISSING = "ray is not installed: pip install 'eventwalk[ray]'"


def _check_workers(workers: int) -> int:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be an integer >= 1, got {workers!r}")
    return workers


class Executor(Protocol):
    """Runs ``fn(item)`` for each item, yielding ``(item, result)`` as each finishes."""

    @property
    def workers(self) -> int:
        """Runs in flight at once, at most."""
        ...

    def map_unordered(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[tuple[T, R]]: ...

    def close(self) -> None: ...


class SerialExecutor(Closing):
    """Runs every item in this process, one after the other, in item order."""

    workers = 1

    def map_unordered(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[tuple[T, R]]:
        for item in items:
            yield item, fn(item)


def _init_worker(parent: int) -> None:
    """In a pool worker: ignore Ctrl-C (the terminal sends it to the whole process group;
    the parent stops its workers itself, so a worker idle at that moment cannot break the
    pool first) and exit as soon as the parent process ``parent`` is gone (``kill -9``)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="eventwalk-parent-watch", daemon=True).start()


class LocalExecutor(Closing):
    """A local process pool (``spawn`` context) of ``workers`` processes.

    The pool starts on first use and is kept for later calls (a sweep calls
    :meth:`map_unordered` once per batch); :meth:`close` shuts it down.
    """

    def __init__(self, workers: int) -> None:
        self.workers = _check_workers(workers)
        self._pool: cf.ProcessPoolExecutor | None = None

    def _get_pool(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            ctx = multiprocessing.get_context("spawn")
            self._pool = cf.ProcessPoolExecutor(
                max_workers=self.workers, mp_context=ctx, initializer=_init_worker,
                initargs=(os.getpid(),),
            )
        return self._pool

    def map_unordered(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[tuple[T, R]]:
        pool = self._get_pool()
        pending: dict[cf.Future[R], T] = {}
        finished = False
        try:
            yield from _keep_busy(
                items, self.workers, pending, lambda item: pool.submit(fn, item),
                lambda p: cf.wait(p, return_when=cf.FIRST_COMPLETED)[0],
                lambda fut: fut.result(),
            )  # fmt: skip
            finished = True
        finally:
            if not finished:
                self._abort(pending)

    def _abort(self, pending: dict[cf.Future[Any], Any]) -> None:
        for fut in pending:
            fut.cancel()
        if any(not fut.done() for fut in pending) or self._broken():
            self._terminate()

    def _broken(self) -> bool:
        return bool(self._pool is not None and getattr(self._pool, "_broken", False))

    def _terminate(self) -> None:
        """Stop the pool's worker processes now (runs in flight are abandoned)."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        procs = list((getattr(pool, "_processes", None) or {}).values())
        for p in procs:
            if p.is_alive():
                p.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            p.join(timeout=5.0)

    def close(self) -> None:
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


_END: Any = object()


def _keep_busy(
    items: Iterable[T],
    window: int,
    pending: dict[Any, T],
    submit: Callable[[T], Any],
    wait: Callable[[dict[Any, T]], Iterable[Any]],
    result: Callable[[Any], R],
) -> Iterator[tuple[T, R]]:
    """``(item, result)`` for each of ``items`` as it finishes, at most ``window`` in flight:
    ``submit(item)`` starts one and returns its handle, ``wait(pending)`` returns finished
    handles, ``result(handle)`` its result. ``pending`` holds the handles in flight (the
    caller cancels them if the loop stops early)."""
    source = iter(items)
    for item in source:
        pending[submit(item)] = item
        if len(pending) >= window:
            break
    while pending:
        for handle in wait(pending):
            item = pending.pop(handle)
            yield item, result(handle)
            nxt = next(source, _END)
            if nxt is not _END:
                pending[submit(nxt)] = nxt


def _ray_call(fn: Callable[[Any], Any], item: Any) -> Any:
    return fn(item)


def runtime_env() -> dict[str, Any]:
    """The Ray ``runtime_env`` that ships this ``eventwalk`` package to the workers."""
    import eventwalk

    return {"py_modules": [str(Path(eventwalk.__file__).resolve().parent)]}


class RayExecutor(Closing):
    """Runs on a Ray cluster (``address``; ``None`` starts a local one), ``workers`` at once
    (``None``: the cluster's CPUs). The cluster is reached at once: an address that does
    not answer is a :class:`~eventwalk.config.ConfigError` before any work."""

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        if workers is not None:
            _check_workers(workers)
        try:
            import ray
        except ImportError:
            raise ConfigError(RAY_MISSING) from None
        self._ray: Any = ray
        self.address = address
        self._workers = workers
        self._remote: Any = None
        self._owns_ray = False
        try:
            self._ensure()
        except Exception as e:  # ray raises ValueError, ConnectionError, RuntimeError...
            where = "a local Ray" if address is None else f"the Ray cluster at {address!r}"
            text = " ".join(str(e).split())[:200]
            raise ConfigError(f"cannot start or reach {where}: {text}") from None

    @property
    def workers(self) -> int:
        if self._workers is None:
            self._ensure()
            cpus = int(self._ray.cluster_resources().get("CPU", 1))
            self._workers = max(1, cpus)
        return self._workers

    def _ensure(self) -> Any:
        ray = self._ray
        if self._remote is None:
            if not ray.is_initialized():
                ray.init(address=self.address, ignore_reinit_error=True,
                         runtime_env=runtime_env(), log_to_driver=False)
                self._owns_ray = True
            self._remote = ray.remote(num_cpus=1)(_ray_call)
        return self._remote

    def map_unordered(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[tuple[T, R]]:
        ray = self._ray
        remote = self._ensure()
        pending: dict[Any, T] = {}
        finished = False
        try:
            yield from _keep_busy(
                items, self.workers, pending, lambda item: remote.remote(fn, item),
                lambda p: ray.wait(list(p), num_returns=1)[0], ray.get,
            )  # fmt: skip
            finished = True
        finally:
            if not finished:
                for ref in pending:
                    ray.cancel(ref, force=True)

    def close(self) -> None:
        if self._owns_ray and self._ray.is_initialized():
            self._ray.shutdown()
        self._owns_ray = False
        self._remote = None


def make_executor(name: str, workers: int | None = 1, address: str | None = None) -> Executor:
    """``local`` (a process pool; in-process for ``workers == 1``; ``None``: the CPU count)
    or ``ray`` (``None``: the cluster's CPUs)."""
    if workers is not None:
        _check_workers(workers)
    if name == "local":
        workers = workers if workers is not None else (os.cpu_count() or 1)
        if address is not None:
            raise ConfigError("an address applies to the ray executor only, not 'local'")
        return SerialExecutor() if workers == 1 else LocalExecutor(workers)
    if name == "ray":
        return RayExecutor(address=address, workers=workers)
    raise ConfigError(f"executor {name!r} is not one of {', '.join(EXECUTORS)}")
