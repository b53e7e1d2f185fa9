"""The tunables of contact detection and the event phases (method.md §5, paper eqs. 2-10),
and of the responses beyond the paper (partial footholds, the glide's deadband, the capture
step, the stub re-lift): the ``events`` section of :class:`~eventwalk.config.RunConfig`,
typed and validated like the others (:mod:`eventwalk.checks`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from eventwalk.checks import Range, validate_fields


@dataclass(frozen=True)
class EventConfig:
    """Contact detection and the event phases (method.md §5, paper eqs. 2-10)."""

    contact_force: Annotated[float, Range(1.0, 600.0, "N")] = 60.0
    """F/T normal force above which a foot is in contact [N]."""
    contact_touch: Annotated[float, Range(0.1, 600.0, "N")] = 2.0
    """Sole switch force above which a sole area reports contact [N] (a switch: a foot
    resting on the ground with no load yet must register, or every on-time touchdown of a
    lag-free swing would start a glide)."""
    contact_debounce: Annotated[int, Range(1, 50)] = 3
    """Consecutive cycles a contact must persist before it counts."""
    ft_inertia: bool = False
    """Beyond the paper, experimental (``eventwalk.paper.EXPERIMENTAL``, off by default): the
    contact test takes the F/T normal force without the foot's own inertial force, from the
    encoders and the IMU (eq. F1, control/foot_inertia.py), so a swing foot the servos
    accelerate hard does not read as a touchdown. Event-based modes only. Measured worse
    on the benchmark (docs/robustness.md section 9): the responses lean on those readings."""
    liftoff_ignore: Annotated[float, Range(0.0, 0.9)] = 0.3
    """Share of the SSP at its start during which contact is ignored (lift-off)."""
    safety_margin: Annotated[float, Range(0.0, 0.1, "m")] = 0.03
    """ZMP safety margin behind the stance foot's front edge in the glide phase, eq. (4) [m]."""
    energy_k: Annotated[float, Range(0.0, 2.0)] = 0.75
    """Heuristic factor ``k`` of eq. (8)."""
    replan_glide_time: Annotated[float, Range(0.0, 5.0, "s")] = 0.2
    """Glide duration above which footstep ``n+1`` is replanned, eq. (10) [s]."""
    t_min: Annotated[float, Range(0.001, 0.5, "s")] = 0.001
    """Minimum DSP duration ``t_min`` of eq. (3) [s] (one control cycle)."""
    glide_lower_speed: Annotated[float, Range(0.0, 2.0, "m/s")] = 0.5
    """Speed at which the force control lowers a gliding swing foot at most [m/s]."""
    glide_force_gain: Annotated[float, Range(0.0, 0.1, "m / (N s)")] = 3e-3
    """Vertical admittance ``K_F`` lowering a gliding swing foot [m / (N s)]: with the load
    shifting towards the foot over a DSP's duration it reaches ``glide_lower_speed`` after
    about a quarter of it."""
    glide_blend_time: Annotated[float, Range(0.0, 1.0, "s")] = 0.0
    """Time over which the swing foot's eq. (8) motion is blended in at the glide start
    [s]. 0 (the default) is the paper's rule unblended: the foot starts moving with the
    CoG at once. A blend softens the foot's landing after a glide of a few milliseconds,
    but it leaves the foot behind the CoG in long glides (drops of 6-9 cm fall with 0.1 s);
    with the swing height feedback (``ControlConfig.swing_height_gain``) such short glides
    no longer occur on flat ground."""
    glide_estimated_com: bool = True
    """Beyond the paper (``eventwalk.paper.BEYOND_PAPER``): the glide's foothold rule,
    eq. (8), takes the CoG as the controller estimates it (the command plus
    ``PhaseFeedback.com_error``, eq. 8a of phases/glide.py) instead of the command alone: a
    robot already behind its plan when the glide starts gets its foot where its CoM needs
    it, not where the plan's CoG would. Event-based glide modes only."""
    glide_lateral: bool = True
    """Apply the orbital-energy foothold rule (eqs. 7-9) in the frontal plane too (the paper
    derives it in the sagittal plane, "equivalent for the frontal plane"): without it the
    CoG's sideways drift during a long glide tips the robot over its landing foot."""
    glide_body_share: Annotated[float, Range(0.0, 1.0)] = 0.5
    """Share of a gliding swing foot's descent by which the upper body is lowered too (as
    the DSP's force-difference law shares it between the legs)."""
    nominal_window: Annotated[float, Range(0.0, 0.2, "s")] = 0.04
    """A touchdown this close to the planned end of the SSP is reported ``nominal`` [s]."""
    stop_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.05
    """Duration of the impact phase's stop trajectory of the swing foot [s] (at most the
    rest of the SSP)."""
    stop_at_contact: bool = True
    """Beyond the paper (``eventwalk.paper.BEYOND_PAPER``): the impact phase's stop
    trajectory ends at the height where the foot touched (eq. I1 of phases/impact.py)
    instead of the least-jerk end below it, so a foot that hits ground it did not expect
    at speed is not driven into it and does not lift the robot off its stance foot.
    Event-based modes only."""
    ankle_conform: bool = True
    """Beyond the paper (``eventwalk.paper.BEYOND_PAPER``): a loaded foot whose CoP misses
    its reference by ``conform_cop_error`` keeps the tilt its torque admittance finds until
    it lifts (eqs. A1-A2 of control/foot_admittance.py: the return time constant
    ``conform_tau``, the roll gain ``conform_gain_roll``), so a sole across a tile's edge
    settles on both levels instead of staying on the edge; one pinned at its inner edge
    while the DCM feedback shifts the ZMP outwards rolls at ``conform_edge_speed`` (eq.
    A3); one whose CoP stays ``conform_pitch_error`` off along the sole while the end its
    reference lies towards has its switch open (a heel on a drop's edge, a toe on a box)
    turns that end down at ``conform_pitch_speed`` (eq. A4). Event-based modes only."""
    conform_tau: Annotated[float, Range(0.005, 100.0, "s")] = 2.0
    """Return time constant of a loaded foot's admittance rotation [s] (the paper's is
    ``ControlConfig.torque_tau``, 0.2 s)."""
    conform_gain_roll: Annotated[float, Range(0.0, 1.0, "rad / (N m s)")] = 0.006
    """Roll admittance ``K_T`` of a loaded foot [rad / (N m s)] (``ControlConfig.
    torque_gain_roll`` otherwise; this is the pitch axis's ``torque_gain``)."""
    conform_cop_error: Annotated[float, Range(0.0, 0.2, "m")] = 0.02
    """CoP error (moment error over normal force) above which an axis is held [m]."""
    conform_load: Annotated[float, Range(0.0, 2.0)] = 0.3
    """Share of the robot's weight a foot must carry for eq. (A1) to hold an axis."""
    conform_share: Annotated[float, Range(0.0, 1.0)] = 0.95
    """Planned load share from which a foot counts as standing alone in eq. (A1) (in double
    support the CoP runs off its reference on flat ground too)."""
    conform_edge_band: Annotated[float, Range(0.0, 0.1, "m")] = 0.015
    """A held foot's CoP within this of the sole's inner side edge is pinned there (eq. A3
    of control/foot_admittance.py) [m]."""
    conform_edge_speed: Annotated[float, Range(0.0, 5.0, "rad/s")] = 1.5
    """Roll speed of a held foot whose CoP is pinned at its inner edge while the DCM
    feedback shifts the ZMP outwards: the outer side goes down (eq. A3; 0: off) [rad/s]."""
    conform_pitch_error: Annotated[float, Range(0.0, 0.2, "m")] = 0.04
    """``e_p``: a held foot standing alone whose CoP is this far from its reference along
    the sole, while the sole area on the reference's side carries at most
    ``contact_touch``, turns that end down at ``conform_pitch_speed`` (eq. A4 of
    control/foot_admittance.py) [m]."""
    conform_pitch_speed: Annotated[float, Range(0.0, 5.0, "rad/s")] = 1.5
    """``w_p``: the pitch speed of eq. (A4), the sole's unsupported end going down (0: off)
    [rad/s]."""
    conform_pitch_max: Annotated[float, Range(0.0, 0.6, "rad")] = 0.35
    """``phi_p``: the bound on a foot's admittance pitch under eq. (A4) (the paper's law keeps
    ``ControlConfig.max_foot_rotation``) [rad]."""
    partial_foothold: bool = False
    """Beyond the paper (``eventwalk.paper.BEYOND_PAPER``): keep the ZMP on the part of a
    standing foot's sole that carries load when its CoP cannot reach the reference (a heel
    or toe on an edge; control/foot_support.py, phases/partial_foothold.py). Event-based
    modes only. Off by default (``eventwalk.paper.EXPERIMENTAL``): measured, it breaks the
    paper's platform protocol at 6 cm and the obstacle scenario at 5.5-7 cm (docs/results.md)."""
    glide_deadband: bool = False
    """Beyond the paper: the glide's foothold rule (eq. 8) is weighted by how far the swing
    foot has been lowered, zero within ``deadband_height`` (planning/deadband.py). Off by
    default (``eventwalk.paper.EXPERIMENTAL``): measured, it ties the paper's controller on
    the benchmark (4 courses per family, seeds 0 and 1) and walks one obstacle height fewer
    (docs/results.md)."""
    deadband_height: Annotated[float, Range(0.0, 0.05, "m")] = 0.01
    """Descent below the planned height that moves no foothold [m]."""
    deadband_ramp: Annotated[float, Range(0.0, 0.05, "m")] = 0.01
    """Further descent over which the rule is blended in [m]."""
    partial_cop_error: Annotated[float, Range(0.005, 0.1, "m")] = 0.03
    """CoP error along the sole above which a loaded foot counts as partially supported [m]."""
    partial_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.04
    """How long that error must last [s]."""
    partial_load: Annotated[float, Range(0.0, 1.0)] = 0.6
    """Share of the robot's weight the foot must carry for the test."""
    partial_margin: Annotated[float, Range(0.0, 0.05, "m")] = 0.015
    """The ZMP is kept this far inside the supported part of the sole [m]."""
    capture_step: bool = True
    """Beyond the paper: in the SSP, while the ZMP is pinned on the wrong side of its
    reference (along the walk; sideways see ``capture_sideways``), the running step's
    foothold (and every later one) moves to capture the measured error of the CoM's
    divergent component, on a stance foot whose touchdown was not late (eqs. C1-C5,
    phases/capture_step.py); event-based modes only."""
    capture_deadband: Annotated[float, Range(0.0, 0.2, "m")] = 0.04
    """DCM error that moves no foothold [m] (above the error of undisturbed walking)."""
    capture_speed: Annotated[float, Range(0.0, 5.0, "m/s")] = 1.0
    """Speed limit of that motion [m/s]."""
    capture_max_x: Annotated[float, Range(0.0, 0.3, "m")] = 0.15
    """Largest foothold shift along the walk per step [m]."""
    capture_max_y: Annotated[float, Range(0.0, 0.3, "m")] = 0.08
    """Largest sideways foothold shift per step [m]."""
    capture_min_width: Annotated[float, Range(0.0, 0.3, "m")] = 0.14
    """Sideways distance the swing foot's foothold keeps from the stance foot [m]."""
    capture_until: Annotated[float, Range(0.0, 1.0)] = 0.7
    """Share of the SSP after which the foothold is no longer moved."""
    capture_zmp_error: Annotated[float, Range(0.0, 0.2, "m")] = 0.05
    """Distance of the measured ZMP from the commanded one, on the wrong side of the DCM
    error, beyond which the foot counts as unable to stop the CoG [m] (eq. C4)."""
    capture_zmp_time: Annotated[float, Range(0.0, 0.5, "s")] = 0.03
    """How long that must last before the foothold moves [s]."""
    capture_settle: Annotated[float, Range(0.0, 0.5, "s")] = 0.05
    """Time into the SSP at which the CoM error's measurement starts (``e_0``) [s]: the
    estimate settles on the new stance foot."""
    capture_sideways: bool = True
    """Sideways the DCM error alone moves the foothold: eq. C4 (the ZMP pinned on the wrong
    side of its reference) gates the motion along the walk only (phases/capture_step.py)."""
    capture_after_early: bool = True
    """Eq. C5 admits an early touchdown as well as a nominal one: only after a late one (a
    glide) is the next SSP left to the glide's response."""
    capture_after_late: bool = True
    """Eq. C5 admits a late touchdown too, for a CoM that lags along the walk only (the
    foothold moves back, not sideways): after a glide whose foot landed further ahead than
    the CoM's energy carries it."""
    capture_lag_after_early: bool = True
    """Eq. C4x: on a stance foot that touched down early, a CoM lagging along the walk moves
    the foothold back by its DCM error alone, without eq. C4's pinned ZMP (a step up found:
    the CoM must climb onto it; phases/capture_step.py)."""
    capture_filter: Annotated[float, Range(0.001, 1.0, "s")] = 0.02
    """Time constant of the CoM error's rate filter [s]; the foothold moves from
    ``capture_settle + capture_filter`` into the SSP."""
    stub_relift: bool = True
    """Beyond the paper: a swing contact far from the foothold is a stub: the foot is lifted
    over it and goes on to its foothold (eqs. R0-R1, phases/stub.py); event-based modes."""
    stub_distance: Annotated[float, Range(0.0, 1.0, "m")] = 0.1
    """A contact this far from the foothold (horizontally) or further is a stub [m]."""
    stub_lift: Annotated[float, Range(0.0, 0.2, "m")] = 0.04
    """How high above where it touched the foot is lifted [m]."""
    stub_rest: Annotated[float, Range(0.0, 1.0, "s")] = 0.12
    """A stub needs at least this much of the SSP left [s] (else: an early contact)."""
    stub_ignore: Annotated[float, Range(0.0, 0.5, "s")] = 0.05
    """Contacts ignored after a re-lift while the foot lifts off [s]."""
    stub_max: Annotated[int, Range(0, 10)] = 2
    """Re-lifts per step at most."""
    reglide: bool = True
    """Beyond the paper: an early touchdown whose foot has lost its contact by the planned
    DSP was no foothold (the F/T sensor read the foot's own inertia, or the foot yielded
    off what it touched): the glide phase lowers the foot from where it stopped until it
    touches again (eq. RG1, phases/impact.py); ``impact+glide`` only."""
    reglide_off: Annotated[float, Range(0.0, 0.5, "s")] = 0.02
    """The contact must have been off this long at the planned DSP for the re-glide [s] (a
    shorter gap is a bounce of a foot that is down)."""
    capture_replan: Annotated[float, Range(0.0, 0.1, "m")] = 0.005
    """Foothold motion after which the CoG is replanned [m]."""

    edge_hold: bool = True
    """Beyond the paper: a foot that touched down early and, in the DSP that follows, cannot
    bring its CoP back to its reference (its rear is over an edge, e.g. a step up under the
    mid-foot) gets the ZMP planned on it kept on its supported front part, and the DSP is
    extended so that the CoG gets over that part before the rear foot lifts (eqs. E1-E3,
    phases/edge_hold.py); event-based modes only. On by default since it was measured with
    the ankle conform on the whole benchmark at seeds 0 and 1 (docs/results.md)."""
    hold_cop_error: Annotated[float, Range(0.005, 0.1, "m")] = 0.03
    """CoP ahead of its reference by which the foot taking the load counts as resting on its
    front part only [m] (eq. E1)."""
    hold_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.02
    """How long that must last [s]."""
    hold_load: Annotated[float, Range(0.0, 1.0)] = 0.2
    """Share of the robot's weight the foot must carry for the test."""
    hold_margin: Annotated[float, Range(0.0, 0.05, "m")] = 0.02
    """The ZMP is kept this far in front of the measured edge [m] (eq. E2)."""
    hold_min_rise: Annotated[float, Range(0.0, 0.1, "m")] = 0.005
    """The early touchdown must have found the ground at least this much above the stance
    foot's foothold for the edge hold [m]."""
    hold_extend: Annotated[float, Range(0.0, 3.0)] = 1.0
    """The DSP is extended by this share of its planned duration [-] (eq. E3)."""
    heel_lift: bool = True
    """Beyond the paper: a leg that would stretch past its reach lifts its heel about the toe
    joint instead of locking its knee (eq. H1 of control/toe_off.py): the swing foot in the
    SSP, the rear foot in a DSP, the stance foot in a glide (a trailing foot below a body over
    a higher foot, a stance foot whose CoG runs over its toe); event-based modes only (the
    height mode has its own heel lift)."""
    stance_hold: bool = True
    """Beyond the paper: a stance ankle that the plan would flex past its software range holds
    the upper body's target back along the walk instead of being clipped (eq. H2 of
    control/stance_hold.py; a CoG that lags its plan over a stance foot); event-based modes
    only."""

    dcm_feedback: bool = True
    """Beyond the paper: the stabilizer moves the ZMP reference by ``dcm_gain`` times the
    measured DCM error beyond ``dcm_deadband`` (eqs. X1-X3, control/dcm_feedback.py), so a
    CoM that leaves its plan is pulled back by the feet, not only through the upper body's
    tilt; event-based modes only. On by default since it was measured on the whole
    benchmark at seeds 0 and 1 (docs/results.md)."""
    dcm_gain: Annotated[float, Range(0.0, 10.0)] = 1.5
    """``K`` of eq. (X3): the ZMP shift per metre of DCM error [-]."""
    dcm_deadband: Annotated[float, Range(0.0, 0.2, "m")] = 0.02
    """DCM error that moves no ZMP [m] (above the error of undisturbed walking)."""
    dcm_filter: Annotated[float, Range(0.001, 1.0, "s")] = 0.05
    """Time constant of the CoM error's rate filter [s] (eq. X2)."""
    dcm_bias_tau: Annotated[float, Range(0.01, 100.0, "s")] = 1.0
    """Time constant of the CoM error's slow part, which is not fed back [s] (eq. X1)."""
    dcm_max_shift: Annotated[float, Range(0.0, 0.2, "m")] = 0.05
    """Largest ZMP shift [m] (eq. X3)."""

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "events")
