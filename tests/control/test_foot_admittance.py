"""The foot admittance's laws (method.md §6; eqs. A1-A4 beyond the paper;
control/foot_admittance.py), driven through the stabilizer one cycle at a time."""

import pytest
from stabilizer_fixture import CONFORM, LEVEL, NAN2, OPEN, SOLE, L, R, update

from eventwalk.config import ControlConfig
from eventwalk.control.stabilizer import XY, FootTask, Stabilizer


def _step(st: Stabilizer, cop_x: float, fz: float = 600.0, n: int = 1, both: bool = False):
    out = None
    for _ in range(n):
        out = update(
            st, feet={L: (0.0, 0.1), R: (0.0, -0.1)},
            meas={L: (fz, (cop_x, 0.1)), R: (0.0 if not both else fz, (cop_x, -0.1))},
            cop_ref={L: (0.0, 0.1), R: (0.0, -0.1)}, load_left=1.0,
            contact={L: True, R: both}, force={L: True, R: both},
        )  # fmt: skip
    assert out is not None
    return out


def test_heel_loaded_foot_turns_toes_down():
    # CoP 2 cm behind the desired one: the compliant foot yields heel-up (positive pitch),
    # which moves the CoP forward
    st = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=-0.02, n=10)
    assert off.left.pitch > 0.0
    assert (off.right.roll, off.right.pitch) == pytest.approx([0.0, 0.0])


def test_admittance_returns_to_zero_without_error():
    st = Stabilizer(ControlConfig(torque_tau=0.05), total_mass=600.0 / 9.81, dt=0.001)
    _step(st, cop_x=-0.02, n=50)
    before = st.rot[L][1]
    off = _step(st, cop_x=0.0, n=200)
    assert 0.0 < off.left.pitch < 0.05 * before


def test_force_difference_lowers_the_underloaded_foot():
    # load share 1 on the left, but both feet carry 600 N: the left foot must go down
    st = Stabilizer(ControlConfig(), total_mass=1200.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=0.0, n=20, both=True)
    assert off.left.dz < 0.0 < off.right.dz
    assert off.left.dz == pytest.approx(-off.right.dz)


def test_unreachable_reference_cop_does_not_wind_up_the_roll():
    # the right foot is asked for a CoP 9.5 cm inside it (beyond its sole) while its CoP
    # is 5 cm inside: the clipped reference (5.5 cm) leaves an error of 0.5 cm, not 4.5 cm
    def roll_after(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        for _ in range(100):
            update(
                st, feet={L: (0.0, 0.095), R: (0.0, -0.095)},
                meas={L: (300.0, (0.0, 0.095)), R: (300.0, (0.0, -0.095 + 0.05))},
                cop_ref={L: (0.0, 0.095), R: (0.0, 0.0)}, load_left=0.5,
                contact={L: True, R: True}, force={L: True, R: True},
            )  # fmt: skip
        return st.rot[R][0]

    clipped = roll_after(ControlConfig())
    unclipped = roll_after(ControlConfig(cop_side=0.2))
    assert clipped < 0.0  # still pushes the CoP inwards, towards the reference
    assert abs(clipped) < 0.25 * abs(unclipped)


def test_roll_and_pitch_gains_are_separate():
    # CoP 2 cm behind and 1 cm outside the reference
    st = Stabilizer(
        ControlConfig(torque_gain=0.006, torque_gain_roll=0.0), total_mass=600.0 / 9.81,
        dt=0.001,
    )
    update(
        st, feet={L: (0.0, 0.1), R: (0.0, -0.1)},
        meas={L: (600.0, (-0.02, 0.11)), R: (0.0, NAN2)},
        cop_ref={L: (0.0, 0.1), R: (0.0, -0.1)}, load_left=1.0,
        contact={L: True, R: False}, force={L: True, R: False},
    )  # fmt: skip
    assert st.rot[L][0] == 0.0
    assert st.rot[L][1] > 0.0


def test_touchdown_lowers_a_foot_that_takes_load_without_ground():
    # DSP, the load moving to the left foot, which has not found the ground (0 N)
    feet = {L: (0.3, 0.1), R: (0.0, -0.1)}

    def dz_left(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        off = None
        for k in range(10):
            off = update(
                st, feet=feet, meas={L: (0.0, NAN2), R: (600.0, (0.0, -0.1))},
                cop_ref=feet, load_left=0.01 * k,
                contact={L: False, R: True}, force={L: True, R: True},
            )  # fmt: skip
        assert off is not None
        return off.left.dz

    slow = dz_left(ControlConfig(touchdown_speed=0.0))
    fast = dz_left(ControlConfig(touchdown_speed=0.1))
    assert fast < slow < 0.0
    # about 9 cycles at 0.1 m/s on top (the first cycle has no rising share yet)
    assert slow - fast == pytest.approx(0.5 * 9 * 0.1e-3, rel=0.05)


@pytest.mark.parametrize("swing_yield", [True, False])
def test_early_touching_swing_foot_yields_only_with_the_impact_modes(swing_yield: bool):
    # SSP on the left; the position-controlled right swing foot touches with 200 N
    feet = {L: (0.0, 0.1), R: (0.3, -0.1)}
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, swing_yield=swing_yield)
    off = None
    for _ in range(10):
        off = update(
            st, feet=feet, meas={L: (400.0, (0.0, 0.1)), R: (200.0, (0.3, -0.1))},
            cop_ref=feet, load_left=1.0,
            contact={L: True, R: True}, force={L: True, R: False},
        )  # fmt: skip
    assert off is not None
    if swing_yield:  # lifted by K_S F dt per cycle (less the small release)
        assert off.right.dz == pytest.approx(10 * 3e-3 * 200.0 * 1e-3, rel=0.05)
    else:  # purely position controlled (the paper's normal mode)
        assert off.right.dz == 0.0


def _roll_under_side_load(
    st: Stabilizer, n: int, *, miss: float = 0.05, fz: float = 600.0, contact: bool = True
) -> float:
    """The left foot carries ``fz`` with its CoP ``miss`` outside its reference (a foot
    across a tile's edge, only its outer part supported): a constant roll moment error of
    ``miss * fz``. The robot weighs 600 N."""
    for _ in range(n):
        update(
            st, feet={L: (0.0, 0.1), R: (0.0, -0.1)},
            meas={L: (fz, (0.0, 0.1 + miss)), R: (0.0, NAN2)},
            cop_ref={L: (0.0, 0.1), R: (0.0, -0.1)}, load_left=1.0,
            contact={L: contact, R: False}, force={L: True, R: False},
        )  # fmt: skip
    return st.rot[L][0]


def test_foot_on_tilted_support_keeps_the_tilt_it_found():
    # eq. (A2): d(dphi)/dt = K (T_meas - T_des) - dphi / tau; a constant error dT settles
    # at K tau dT. The paper's law (K_T 0.002, tau 0.2 s): 0.002 * 0.2 * 30 = 0.012 rad
    # (0.7 deg). Held (K_T,s 0.006, tau_s 2 s): 0.36 rad, clamped at the admittance's
    # 0.15 rad; after 0.3 s it has turned 0.006 * 30 * 2 (1 - e^-0.15) = 0.0501 rad, where
    # the paper's has nearly settled at 0.012 (1 - e^-1.5) = 0.00932
    cfg = ControlConfig()
    paper = Stabilizer(cfg, 600.0 / 9.81, 0.001)
    conform = Stabilizer(cfg, 600.0 / 9.81, 0.001, conform=CONFORM)
    assert _roll_under_side_load(paper, 300) == pytest.approx(0.00932, rel=2e-3)
    assert _roll_under_side_load(conform, 300) == pytest.approx(0.0501, rel=2e-3)
    assert conform.state.hold_left_roll == 1.0 and conform.state.hold_left_pitch == 0.0
    assert _roll_under_side_load(paper, 5000) == pytest.approx(0.012, rel=1e-3)
    assert _roll_under_side_load(conform, 5000) == pytest.approx(cfg.max_foot_rotation)


def test_small_cop_errors_and_light_feet_keep_the_papers_law():
    # (A1): a CoP 1.5 cm off (under e_c = 2 cm), or 5 cm off on a foot carrying 150 N
    # (under 0.3 of 600 N), is not held: the rotations are the paper's, bit for bit
    for kwargs in ({"miss": 0.015}, {"fz": 150.0}):
        paper = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001)
        conform = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=CONFORM)
        assert _roll_under_side_load(conform, 500, **kwargs) == _roll_under_side_load(
            paper, 500, **kwargs
        )
        assert conform.state.hold_left_roll == 0.0


def test_held_foot_returns_to_flat_off_the_ground():
    # a held axis stays held while the foot is loaded, even once its CoP is back within e_c;
    # off the ground the hold ends and the paper's tau brings the tilt back
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=CONFORM)
    first = _roll_under_side_load(st, 300)
    held = _roll_under_side_load(st, 100, miss=0.0)
    assert held == pytest.approx(first * (1.0 - 0.001 / 2.0) ** 100, rel=1e-9)
    assert st.state.hold_left_roll == 1.0
    after = _roll_under_side_load(st, 200, contact=False)
    assert st.state.hold_left_roll == 0.0
    assert after == pytest.approx(held * (1.0 - 0.001 / 0.2) ** 200, rel=1e-9)


EDGE = CONFORM._replace(edge=0.06, edge_speed=1.5)
"""eq. (A3): a CoP 6 cm or more inside the ankle is at the sole's inner edge (the default
sole's 7.5 cm less the 1.5 cm band); roll at 1.5 rad/s."""


def _pinned_inside(st: Stabilizer, n: int, shift_y: float, cop_y: float = 0.03) -> float:
    """The left foot (ankle at y = 0.1) carries 600 N on its inner edge (``cop_y``, 7 cm
    inside its ankle for the default) while the DCM feedback shifts the ZMP by ``shift_y``."""
    task = FootTask(True, True, 1.0, (0.0, 0.1), (0.0, 0.1), 600.0, (0.0, cop_y), SOLE)
    idle = FootTask(False, False, 0.0, (0.0, -0.1), (0.0, -0.1), 0.0, NAN2, OPEN)
    for _ in range(n):
        st.update(LEVEL, task, idle, (0.0, shift_y))
    return st.rot[L][0]


def test_foot_pinned_at_its_inner_edge_rolls_towards_the_dcm():
    # (A3): the CoP pinned 7 cm inside (past the 6 cm edge) while the DCM feedback asks
    # the ZMP 3 cm outwards (+y): the sole rolls its outer side down at w_e = 1.5 rad/s,
    # returning with tau_s = 2 s: r_n = -w_e dt sum_{j<n} (1 - dt/tau_s)^j; 50 cycles:
    # -0.0015 (1 - 0.9995^50) / 0.0005 = -0.07409 rad (the moment law's rate here, K_T,s
    # (T_meas - T_des) = 0.006 * (-42 - 18) = -0.36 rad/s, would turn 0.0180 rad)
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=EDGE)
    expected = -0.0015 * (1.0 - 0.9995**50) / 0.0005
    assert expected == pytest.approx(-0.07409, abs=1e-5)
    assert _pinned_inside(st, 50, 0.03) == pytest.approx(expected, rel=1e-9)
    assert st.state.hold_left_roll == 1.0


def test_edge_roll_only_against_the_pinned_side():
    # no shift, a shift towards the pinned edge, a CoP inside the edge band, or a CoP at
    # the outer edge (7 cm outside) with the DCM outside it (the walk's own weight shift):
    # eq. (A2)'s moment law, the same rotation as without eq. (A3)
    for shift_y, cop_y in ((0.0, 0.03), (-0.03, 0.03), (0.03, 0.045), (0.03, 0.17)):
        with_edge = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=EDGE)
        without = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=CONFORM)
        got = _pinned_inside(with_edge, 50, shift_y, cop_y)
        assert got == _pinned_inside(without, 50, shift_y, cop_y) and got != 0.0


PITCH = CONFORM._replace(pitch_error=0.04, pitch_speed=1.5, pitch_max=0.35, touch=2.0)
"""eq. (A4): a held foot's CoP 4 cm or more off its reference along the sole turns the foot
at 1.5 rad/s, to 0.35 rad, while the sole area it lowers carries at most 2 N."""


def _pinned_along(
    st: Stabilizer, n: int, cop_x: float, sole: XY | None = None, contact: bool = True,
    share: float = 1.0,
) -> float:
    """The left foot (ankle at x = 0, its reference CoP there) carries 600 N with its CoP
    at ``cop_x``: behind it, a heel on an edge with the toe over lower ground (the toe's
    switch open); ahead of it, a toe on a box with the heel in the air (the heel's open).
    ``sole``: the switch forces (heel, toe) [N], by default the end away from the CoP open."""
    if sole is None:
        sole = (600.0, 0.0) if cop_x < 0.0 else (0.0, 600.0)
    task = FootTask(True, contact, share, (0.0, 0.1), (0.0, 0.1), 600.0, (cop_x, 0.1), sole)
    idle = FootTask(False, False, 0.0, (0.0, -0.1), (0.0, -0.1), 0.0, NAN2, OPEN)
    for _ in range(n):
        st.update(LEVEL, task, idle)
    return st.rot[L][1]


def test_foot_pinned_behind_its_reference_turns_its_toe_down():
    # (A4): the CoP 5 cm behind the reference, a moment error of 0.05 * 600 = 30 N m over
    # e_p fz = 24 N m, the toe's switch open: the toe goes down at w_p = 1.5 rad/s,
    # returning with tau_s = 2 s: r_n = w_p dt sum_{j<n} (1 - dt/tau_s)^j; 200 cycles:
    # 0.0015 (1 - 0.9995^200) / 0.0005 = 0.2855 rad, past the paper's 0.15 rad bound;
    # eq. (A2)'s moment law turns it at K_T err = 0.006 * 30 = 0.18 rad/s:
    # 0.00018 (1 - 0.9995^200) / 0.0005 = 0.03427 rad
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    expected = 0.0015 * (1.0 - 0.9995**200) / 0.0005
    assert expected == pytest.approx(0.2855, abs=1e-4)
    assert _pinned_along(st, 200, -0.05) == pytest.approx(expected, rel=1e-9)
    assert st.state.hold_left_pitch == 1.0
    without = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=CONFORM)
    assert _pinned_along(without, 200, -0.05) == pytest.approx(0.03427, abs=1e-5)
    # a toe on a box (the CoP 5 cm ahead, the heel's switch open): the heel goes down
    ahead = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    assert _pinned_along(ahead, 200, 0.05) == pytest.approx(-expected, rel=1e-9)
    # bounded at pitch_max: 1000 cycles would turn 0.0015 (1 - 0.9995^1000) / 0.0005 = 1.18
    assert _pinned_along(st, 800, -0.05) == pytest.approx(0.35)


def test_pitch_turn_only_lowers_an_end_in_the_air():
    # the same CoP errors with the end to be lowered on the ground (its switch at 2.5 N,
    # over the 2 N threshold: a sole pinned at its own end, a robot leaning on its heel),
    # or the CoP 3 cm behind (under e_p = 4 cm): eq. (A2)'s moment law, bit for bit
    for cop_x, sole in ((-0.05, (600.0, 2.5)), (0.05, (2.5, 600.0)), (-0.03, None)):
        st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
        without = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=CONFORM)
        got = _pinned_along(st, 300, cop_x, sole)
        assert got == _pinned_along(without, 300, cop_x, sole) and got != 0.0


def test_pitch_beyond_the_papers_bound_returns_off_the_ground():
    # off the ground a pitch beyond the paper's 0.15 rad returns with tau = 0.2 s, not at once
    turned = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    pitched = _pinned_along(turned, 200, -0.05)
    lifted = _pinned_along(turned, 1, -0.05, contact=False)
    assert turned.state.hold_left_pitch == 0.0
    assert lifted == pytest.approx(pitched * (1.0 - 0.001 / 0.2), rel=1e-9) and lifted > 0.15



def test_moment_law_does_not_turn_a_pitch_beyond_the_papers_bound_further():
    # eq. (A4) turned the toe down to 0.2855 rad; the toe's switch then closes (the end
    # found the ground) with the CoP still 5 cm behind: the moment law would add
    # K_T err dt = 0.00018 rad a cycle, but beyond the paper's 0.15 rad the pitch only
    # returns, with tau_s = 2 s while held: 0.2855 (1 - 0.0005)^100
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    pitched = _pinned_along(st, 200, -0.05)
    got = _pinned_along(st, 100, -0.05, sole=(600.0, 600.0))
    assert got == pytest.approx(pitched * 0.9995**100, rel=1e-9)
    # below the bound the moment law turns it as before, up to the paper's 0.15 rad
    low = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    assert _pinned_along(low, 3000, -0.05, sole=(600.0, 600.0)) == pytest.approx(0.15)


def test_pitch_turn_stops_in_double_support():
    # eq. (A4) turns the toe down for 50 cycles in single support, 0.0015 (1 - a^50) / 0.0005
    # with a = 1 - dt / tau_s = 0.9995; then the DSP begins (share 0.5 < s_c = 0.95) with
    # the same CoP error (30 N m, the reference at the ankle) and the toe's switch open: the
    # held axis follows the moment law, c = K_T err dt = 0.006 * 30 * 0.001 a cycle,
    # r_n = r_0 a^n + c (1 - a^n) / (1 - a), where eq. (A4) would have gone on at w_p
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, conform=PITCH)
    a, c = 0.9995, 0.006 * 30.0 * 0.001
    r0 = _pinned_along(st, 50, -0.05)
    assert r0 == pytest.approx(0.0015 * (1.0 - a**50) / 0.0005, rel=1e-9)
    got = _pinned_along(st, 50, -0.05, share=0.5)
    assert st.state.hold_left_pitch == 1.0
    assert got == pytest.approx(r0 * a**50 + c * (1.0 - a**50) / (1.0 - a), rel=1e-9)
    assert got == pytest.approx(0.08115, abs=1e-5)  # eq. (A4) on: 0.1463
