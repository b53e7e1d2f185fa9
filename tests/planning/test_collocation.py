"""Cubic B-spline collocation of linear second-order BVPs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import CollocationConfig
from eventwalk.planning.bspline import bspline_basis
from eventwalk.planning.collocation import CollocationGrid, EndRow, solve_bvp
from eventwalk.planning.zmp import PiecewiseLinear

G = 9.81
H = 0.9
W = np.sqrt(G / H)


def _dense_reference(
    grid: CollocationGrid,
    a: np.ndarray,
    b: np.ndarray,
    r: np.ndarray,
    w: np.ndarray,
    x0: float,
    v0: float,
    acc0: float,
    wa: float,
    rows: list[tuple[float, float, float, float]],
) -> np.ndarray:
    """The same weighted least-squares problem, dense, with the hard rows by KKT."""
    n, p, h = grid.n, grid.p, grid.h
    N = n + 3
    A = np.zeros((n * p + 1 + len(rows), N))
    y = np.zeros(A.shape[0])
    for j in range(n):
        for q in range(p):
            i = j * p + q
            u = grid.u[j, q]
            assert grid.points[i] == pytest.approx(grid.knot0 + (j + u) * h)
            A[i, j : j + 4] = w[i] * (
                a[i] * bspline_basis(u, 2) / h**2 + b[i] * bspline_basis(u, 0)
            )
            y[i] = w[i] * r[i]
    A[n * p, 0:4] = wa * bspline_basis(grid.u0, 2) / h**2
    y[n * p] = wa * acc0
    for k, (pos, vel, target, wt) in enumerate(rows):
        A[n * p + 1 + k, n - 1 :] = wt * (
            pos * bspline_basis(1.0, 0) + vel * bspline_basis(1.0, 1) / h
        )
        y[n * p + 1 + k] = wt * target
    E = np.zeros((2, N))
    E[0, :4] = bspline_basis(grid.u0, 0)
    E[1, :4] = bspline_basis(grid.u0, 1) / h
    K = np.block([[A.T @ A, E.T], [E, np.zeros((2, 2))]])
    sol = np.linalg.solve(K, np.concatenate([A.T @ y, [x0, v0]]))
    return sol[:N]


@pytest.mark.parametrize("align", [(), (0.23, 0.43), (0.27, 0.47)])
def test_banded_solution_equals_dense_least_squares(align: tuple[float, ...]) -> None:
    """Band assembly and hard-condition elimination against a dense KKT solve; also on grids
    shifted for alignment (t0 inside the first interval, u0 below and above 1/2)."""
    cfg = replace(CollocationConfig(), knot_spacing=0.1, points_per_interval=3)
    grid = CollocationGrid(0.2, 1.45, cfg, align=align, free_end=bool(align))
    if align:
        assert grid.h == pytest.approx(0.1)
        assert grid.u0 == pytest.approx(0.7 if align[0] < 0.25 else 0.3)
        assert grid.points[0] >= 0.2
    rng = np.random.default_rng(3)
    m = grid.points.size
    a = -0.9 + 0.1 * rng.normal(size=m)
    b = 9.8 + rng.normal(size=m)
    r = rng.normal(size=m)
    w = rng.uniform(0.5, 2.0, size=m)
    omega = 3.0
    sp = grid.solve(
        a,
        b,
        r,
        0.3,
        -0.2,
        weights=w,
        acc0=0.7,
        acc_weight=5.0,
        x1=0.1,
        v1=0.4,
        end_rows=[EndRow(pos=1.0, vel=1 / omega, target=0.05, weight=20.0)],
    )
    bw = cfg.boundary_weight
    rows = [(1.0, 0.0, 0.1, bw), (0.0, 1.0, 0.4, bw), (1.0, 1 / omega, 0.05, 20.0)]
    ref = _dense_reference(grid, a, b, r, w, 0.3, -0.2, 0.7, 5.0, rows)
    np.testing.assert_allclose(sp.coeffs[:, 0], ref, rtol=1e-8, atol=1e-8)
    # the hard conditions hold exactly
    assert sp.eval(0.2)[0] == pytest.approx(0.3, abs=1e-12)
    assert sp.eval(0.2, 1)[0] == pytest.approx(-0.2, abs=1e-11)


def _lipm_closed_form(
    times_: list[float], values_: list[float], x0: float, t: np.ndarray
) -> tuple[np.ndarray, float]:
    """LIPM xdd = w^2 (x - x_p), x_p piecewise linear; x(0) = x0 and the divergent component
    x + xd/w on the ZMP at the end. Returns x(t) and the initial velocity."""
    times = np.asarray(times_, float)
    values = np.asarray(values_, float)
    beta = np.diff(values) / np.diff(times)
    xi = values[-1]  # at the end
    for i in range(len(beta) - 1, -1, -1):
        c = xi - values[i + 1] - beta[i] / W
        xi = values[i] + beta[i] / W + c * np.exp(-W * (times[i + 1] - times[i]))
    v0 = W * (xi - x0)
    out = np.empty_like(t)
    x, xd = x0, v0
    for i in range(len(beta)):
        A = x - values[i]
        B = (xd - beta[i]) / W
        sel = (t >= times[i]) & (t <= times[i + 1])
        tau = t[sel] - times[i]
        out[sel] = values[i] + beta[i] * tau + A * np.cosh(W * tau) + B * np.sinh(W * tau)
        d = times[i + 1] - times[i]
        x = values[i + 1] + A * np.cosh(W * d) + B * np.sinh(W * d)
        xd = beta[i] + W * (A * np.sinh(W * d) + B * np.cosh(W * d))
    return out, v0


def test_massless_collocation_matches_the_closed_form_pendulum() -> None:
    """Massless feet, constant height: the linear inverted pendulum, piecewise-linear ZMP."""
    times = [0.0, 0.37, 0.53, 1.17, 1.33, 1.97, 2.4]  # breakpoints off the knots
    values = [0.0, 0.02, 0.27, 0.31, 0.57, 0.61, 0.6]
    zmp = PiecewiseLinear(times, values)
    x0 = -0.01
    t = np.linspace(0.0, 2.4, 2401)
    exact, v0 = _lipm_closed_form(times, values, x0, t)
    cfg = CollocationConfig()
    sp = solve_bvp(
        0.0,
        2.4,
        -H,
        G,
        lambda s: G * zmp.eval(s)[:, 0],
        x0,
        v0,
        cfg,
        end_rows=[EndRow(pos=1.0, vel=1.0 / W, target=values[-1])],
    )
    err = np.abs(sp.eval(t)[:, 0] - exact)
    assert err.max() < 1e-3
    assert sp.eval(0.0)[0] == pytest.approx(x0, abs=1e-12)
    assert sp.eval(0.0, 1)[0] == pytest.approx(v0, abs=1e-10)
    # the planned motion's ZMP: kinks between knots cost about slope change * h / 8 ...
    zmp_err = np.abs(sp.eval(t)[:, 0] - H / G * sp.eval(t, 2)[:, 0] - zmp.eval(t)[:, 0])
    assert 1e-3 < zmp_err.max() < 1e-2


def test_knots_aligned_with_the_zmp_kinks_remove_the_zmp_error() -> None:
    times = [0.0, 0.36, 0.54, 1.17, 1.35, 1.98, 2.4]  # multiples of 0.03, not all of 0.04
    values = [0.0, 0.02, 0.27, 0.31, 0.57, 0.61, 0.6]
    zmp = PiecewiseLinear(times, values)
    t = np.linspace(0.0, 2.4, 2401)
    exact, v0 = _lipm_closed_form(times, values, 0.0, t)
    errs = []
    for align in ((), times[1:-1]):
        grid = CollocationGrid(0.0, 2.4, CollocationConfig(), align=align)
        ts = grid.points
        sp = grid.solve(
            np.full(ts.size, -H),
            np.full(ts.size, G),
            G * zmp.eval(ts)[:, 0],
            0.0,
            v0,
            end_rows=[EndRow(pos=1.0, vel=1.0 / W, target=values[-1])],
        )
        assert np.abs(sp.eval(t)[:, 0] - exact).max() < 1e-3
        errs.append(np.abs(sp.eval(t)[:, 0] - H / G * sp.eval(t, 2)[:, 0] - zmp.eval(t)[:, 0]))
        if align:
            assert grid.h == pytest.approx(0.03)
    assert errs[0].max() > 2e-3
    assert errs[1].max() < 2e-4


def test_aligned_grid_with_a_free_end() -> None:
    cfg = CollocationConfig()  # spacing 0.04
    grid = CollocationGrid(0.0, 2.0, cfg, align=[0.14, 0.7, 0.84], free_end=True)
    assert grid.h == pytest.approx(0.035)
    assert grid.t1 >= 2.0 and grid.t1 - 2.0 < grid.h
    for k in (0.14, 0.7, 0.84):
        assert k / grid.h == pytest.approx(round(k / grid.h), abs=1e-9)
    plain = CollocationGrid(0.0, 2.0, cfg)
    assert plain.h == pytest.approx(0.04) and plain.t1 == 2.0


def test_several_right_hand_sides_in_one_factorization() -> None:
    cfg = CollocationConfig()
    grid = CollocationGrid(0.0, 1.6, cfg)
    ts = grid.points
    a = -(0.9 + 0.02 * np.sin(ts))
    b = G + 0.5 * np.cos(3 * ts)
    r = np.stack([np.sin(ts), 0.1 * ts**2], axis=1)
    both = grid.solve(a, b, r, [0.1, -0.2], [0.0, 0.3], x1=[0.2, 0.1], v1=[0.0, 0.0])
    for k in range(2):
        one = grid.solve(a, b, r[:, k], [0.1, -0.2][k], [0.0, 0.3][k], x1=[0.2, 0.1][k], v1=0.0)
        np.testing.assert_allclose(both.coeffs[:, k], one.coeffs[:, 0], atol=1e-12)


def test_manufactured_cubic_and_free_parameters_are_recovered() -> None:
    """x(t) cubic is exactly representable: with r = a x'' + b x - C rho the solver returns
    x and C exactly (time-varying a, b; the free parameters through the bordered system)."""
    cfg = replace(CollocationConfig(), knot_spacing=0.05, points_per_interval=2)
    grid = CollocationGrid(0.0, 1.0, cfg)
    ts = grid.points
    x = np.stack([1 + ts - 2 * ts**2 + 0.5 * ts**3, -(ts**3)], axis=1)
    xdd = np.stack([-4 + 3 * ts, -6 * ts], axis=1)
    a = -(0.8 + 0.1 * ts)
    b = 9.0 + np.sin(5 * ts)
    rho = np.stack([np.interp(ts, [0, 0.3, 0.6], [0, 1, 0]), np.exp(-((ts - 0.7) ** 2) / 0.01)], 1)
    C_true = np.array([[0.2, -0.1], [0.05, 0.3]])
    r = a[:, None] * xdd + b[:, None] * x - rho @ C_true
    T = 1.0
    xT = np.array([1 + T - 2 * T**2 + 0.5 * T**3, -(T**3)])
    vT = np.array([1 - 4 * T + 1.5 * T**2, -3 * T**2])
    sp, C = grid.solve_free(a, b, r, [1.0, 0.0], [1.0, 0.0], x1=xT, v1=vT, free=rho)
    np.testing.assert_allclose(C, C_true, atol=1e-8)
    t = np.linspace(0, 1, 101)
    x_exact = np.stack([1 + t - 2 * t**2 + 0.5 * t**3, -(t**3)], axis=1)
    np.testing.assert_allclose(sp.eval(t), x_exact, atol=1e-9)


def test_converges_with_the_knot_spacing() -> None:
    def solve(spacing: float) -> float:
        cfg = replace(CollocationConfig(), knot_spacing=spacing)
        # x = sin(3t): a x'' + b x = r with a = -(1 + 0.1t), b = 9 + sin t
        sp = solve_bvp(
            0.0,
            2.0,
            lambda s: -(1 + 0.1 * s),
            lambda s: 9 + np.sin(s),
            lambda s: (9 * (1 + 0.1 * s) + 9 + np.sin(s)) * np.sin(3 * s),
            0.0,
            3.0,
            cfg,
            x1=np.sin(6.0),
            v1=3 * np.cos(6.0),
        )
        t = np.linspace(0, 2, 401)
        return float(np.abs(sp.eval(t)[:, 0] - np.sin(3 * t)).max())

    e1, e2 = solve(0.1), solve(0.05)
    assert e1 < 1e-3
    assert e2 < e1 / 3.0  # at least second order


def test_underdetermined_rows_raise() -> None:
    cfg = replace(CollocationConfig(), points_per_interval=1)
    grid = CollocationGrid(0.0, 1.0, cfg)
    m = grid.points.size
    with pytest.raises(np.linalg.LinAlgError):
        grid.solve(np.zeros(m), np.zeros(m), np.zeros(m), 0.0, 0.0)
    with pytest.raises(ValueError):
        CollocationGrid(1.0, 1.0, cfg)
