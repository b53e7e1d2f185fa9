from __future__ import annotations

import importlib.util
import os
import sys
import time
from collections.abc import Generator, Iterator
from typing import Any

import pytest
from sweep_fakes import boom, pid_of, sleepy, square

from eventwalk.config import ConfigError
from eventwalk.experiments.executors import (
    RAY_MISSING,
    LocalExecutor,
    RayExecutor,
    SerialExecutor,
    make_executor,
)

HAVE_RAY = importlib.util.find_spec("ray") is not None or bool(
    os.environ.get("EVENTWALK_REQUIRE_RAY")  # CI: a missing Ray fails these tests
)


@pytest.fixture(scope="module")
def pool() -> Any:
    with LocalExecutor(2) as ex:
        yield ex


def test_serial_in_order() -> None:
    ex = SerialExecutor()
    assert list(ex.map_unordered(square, [3, 1, 2])) == [(3, 9), (1, 1), (2, 4)]
    assert ex.workers == 1


def test_local_yields_as_each_finishes(pool: LocalExecutor) -> None:
    out = list(pool.map_unordered(sleepy, [0.5, 0.05, 0.1]))
    assert sorted(out) == [(0.05, 0.05), (0.1, 0.1), (0.5, 0.5)]
    assert [item for item, _ in out] == [0.05, 0.1, 0.5]  # not in item order


def test_local_runs_in_other_processes(pool: LocalExecutor) -> None:
    pids = {pid for _, pid in pool.map_unordered(pid_of, range(6))}
    assert os.getpid() not in pids
    assert len(pids) <= 2


def test_local_many_items(pool: LocalExecutor) -> None:
    out = dict(pool.map_unordered(square, range(20)))
    assert out == {i: i * i for i in range(20)}


def test_local_error_propagates_and_pool_recovers(pool: LocalExecutor) -> None:
    with pytest.raises(ValueError, match="boom at 3"):
        list(pool.map_unordered(boom, range(10)))
    assert dict(pool.map_unordered(square, [4, 5])) == {4: 16, 5: 25}


def test_local_early_stop_stops_the_runs_in_flight() -> None:
    ex = LocalExecutor(2)
    try:
        assert dict(ex.map_unordered(square, [1, 2])) == {1: 1, 2: 4}  # workers started
        gen = ex.map_unordered(sleepy, [0.05, 3.0, 3.0, 3.0])
        t0 = time.monotonic()
        assert next(gen) == (0.05, 0.05)
        assert isinstance(gen, Generator)
        gen.close()
        ex.close()  # would wait for a 3 s run still in flight
        assert time.monotonic() - t0 < 2.0
        assert dict(ex.map_unordered(square, [2])) == {2: 4}  # a new pool on demand
    finally:
        ex.close()


def test_local_takes_items_lazily(pool: LocalExecutor) -> None:
    pulled: list[int] = []

    def items() -> Iterator[int]:
        for i in range(10):
            pulled.append(i)
            yield i

    gen = pool.map_unordered(square, items())
    next(gen)
    assert len(pulled) <= pool.workers + 1  # at most `workers` in flight
    assert len(dict(gen)) == 9 and len(pulled) == 10


@pytest.mark.parametrize("workers", [0, -1, True, 1.5, "2"])
def test_bad_workers(workers: Any) -> None:
    with pytest.raises(ConfigError, match="workers"):
        make_executor("local", workers)
    with pytest.raises(ConfigError, match="workers"):
        LocalExecutor(workers)


def test_make_executor() -> None:
    assert isinstance(make_executor("local", 1), SerialExecutor)
    ex = make_executor("local", 3)
    assert isinstance(ex, LocalExecutor) and ex.workers == 3
    ex.close()
    with pytest.raises(ConfigError, match="'dask' is not one of local, ray"):
        make_executor("dask", 2)
    with pytest.raises(ConfigError, match="ray executor only"):
        make_executor("local", 2, address="auto")


def test_ray_missing_is_a_one_line_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # makes `import ray` fail
    with pytest.raises(ConfigError) as info:
        make_executor("ray", 2)
    assert str(info.value) == RAY_MISSING == "ray is not installed: pip install 'eventwalk[ray]'"


@pytest.mark.skipif(not HAVE_RAY, reason="ray is not installed")
def test_ray_ships_the_package_and_uses_the_cluster_cpus() -> None:
    import ray

    from eventwalk.experiments.executors import runtime_env
    from eventwalk.experiments.scenarios import fmt_cm, mode_config

    assert not ray.is_initialized()
    with RayExecutor() as ex:  # starts its own local cluster
        assert ex.workers == int(ray.cluster_resources()["CPU"]) >= 1
        env = ray.get_runtime_context().runtime_env
        assert env.get("py_modules"), env  # eventwalk itself goes to the workers
        out = dict(ex.map_unordered(fmt_cm, [0.034, 0.1, 0.2, 0.0, 0.05]))
        # a run that raises: the error comes back, the runs not started are cancelled
        with pytest.raises(ConfigError, match="mode 'fast' is not one of"):
            list(ex.map_unordered(mode_config, ["normal", "fast", "impact"]))
    assert out == {0.034: "3.4", 0.1: "10", 0.2: "20", 0.0: "0", 0.05: "5"}
    assert not ray.is_initialized()  # the executor that started Ray shuts it down
    assert runtime_env()["py_modules"][0].endswith("eventwalk")
