"""The DCM feedback: the ZMP reference follows the measured divergent component (a stage of
the stabilizer; beyond the paper, ``EventConfig.dcm_feedback``).

The paper's stabilizer (method.md §6) rights the upper body from its inclination alone; the
CoM itself is left to the pattern, so a CoM that leaves its plan (a foot that landed on an
edge, a heavier upper body, a push of the ground) is corrected only through the body's
tilt, once it has tilted. The linear inverted pendulum says what corrects it directly: the
divergent component of motion ``xi = c + c' / omega`` (``omega = sqrt(g / z_c)``) obeys
``xi' = omega (xi - p)``, so a ZMP moved by ``k`` times the DCM error pulls the error back
with the rate ``omega (k - 1)`` (Englsberger et al., 2015; lipm_walking_controller's DCM
tracking). Per axis, every control cycle:

* the error of the whole-body CoM the controller estimates (encoders, IMU, anchored at the
  supporting foot) against the CoM of the command (``PhaseFeedback.com_error``), less its
  slow part ``b`` (a first-order low-pass of time constant ``dcm_bias_tau``: a model error,
  e.g. an upper body heavier than the model, biases the estimate and is not a fall)::

      e = c_est - c_cmd,   b' = (e - b) / tau_b,   e_h = e - b                     (X1)

* its rate ``r`` through a first-order filter (time constant ``dcm_filter``) and the DCM
  error::

      r' = (e_h' - r) / tau_r,   e_xi = e_h + r / omega                            (X2)

* the ZMP shift, zero within the deadband ``d`` (``dcm_deadband``, above the DCM error of
  undisturbed walking, so the flat-ground walks are the paper's bit for bit), at most
  ``dcm_max_shift``::

      dp = clip(K dz_d(e_xi), -dp_max, dp_max),   dz_d(x) = sign(x) max(|x| - d, 0)  (X3)

  (``K``: ``dcm_gain``). The stabilizer adds it to the correcting moment of its inclination
  control, ``dT += m g (dp_y, -dp_x)`` (control/stabilizer.py), so every loaded foot's
  centre of pressure moves by ``dp``: in double support that includes the rear foot, whose
  push is what a CoM lagging behind a front foot on an edge needs.
"""

from __future__ import annotations

import math

from eventwalk.config import EventConfig
from eventwalk.filters import filter_gain, filtered_rate
from eventwalk.types import GRAVITY

XY = tuple[float, float]


def deadzone(x: float, d: float) -> float:
    """``sign(x) max(|x| - d, 0)`` (eq. X3's ``dz_d``)."""
    return x - d if x > d else x + d if x < -d else 0.0


class DcmFeedback:
    """Eqs. (X1-X3): the ZMP shift from the measured DCM error (module doc).

    Args:
        ev: the gains (``dcm_gain``, ``dcm_deadband``, ``dcm_filter``, ``dcm_bias_tau``,
            ``dcm_max_shift``).
        cog_height: the pendulum's height ``z_c`` [m].
        dt: the control cycle [s].
    """

    def __init__(self, ev: EventConfig, cog_height: float, dt: float) -> None:
        self.omega = math.sqrt(GRAVITY / cog_height)
        self.gain = ev.dcm_gain
        self.deadband = ev.dcm_deadband
        self.max_shift = ev.dcm_max_shift
        self.dt = dt
        self._a_bias = filter_gain(dt, ev.dcm_bias_tau)
        self._a_rate = filter_gain(dt, ev.dcm_filter)
        self._bias: XY | None = None
        self._last: XY = (0.0, 0.0)
        self._rate: XY = (0.0, 0.0)

    def update(self, com_error: XY | None) -> XY:
        """One cycle: the ZMP shift ``dp`` (x, y) [m] for the CoM error ``com_error`` (eq.
        X1's ``e``; ``None`` before the first estimate: no shift)."""
        if com_error is None:
            return 0.0, 0.0
        if self._bias is None:  # the first estimate: no error yet
            self._bias = com_error
            return 0.0, 0.0
        b, last, rate = self._bias, self._last, self._rate
        x = self._axis(com_error[0], b[0], last[0], rate[0])
        y = self._axis(com_error[1], b[1], last[1], rate[1])
        self._bias, self._last, self._rate = (x[0], y[0]), (x[1], y[1]), (x[2], y[2])
        return x[3], y[3]

    def _axis(
        self, e: float, bias: float, last: float, rate: float
    ) -> tuple[float, float, float, float]:
        """Eqs. (X1-X3) on one axis: the new slow part, high-passed error and rate, and the
        ZMP shift."""
        bias += self._a_bias * (e - bias)
        e_h = e - bias
        rate = filtered_rate(rate, e_h, last, self._a_rate, self.dt)
        shift = self.gain * deadzone(e_h + rate / self.omega, self.deadband)
        return bias, e_h, rate, min(max(shift, -self.max_shift), self.max_shift)
