"""The legs' constants per :class:`~eventwalk.robot.params.RobotParams`, shared by the
forward kinematics (:mod:`~eventwalk.control.leg_fk`) and the inverse kinematics
(:mod:`~eventwalk.control.ik`): the legs' lengths and the knee's range as one vector for the
compiled kernels, the joints' software ranges and the default pose, built once per robot and
cached; the joint vector's check and the range clip (compiled,
:func:`~eventwalk.jit.jit`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.jit import jit
from eventwalk.robot.params import JOINT_NAMES, LEG_JOINTS, N_JOINTS, RobotParams
from eventwalk.types import FloatArray

__all__ = ["RELAXED_ARM_POSE", "default_q"]

RELAXED_ARM_POSE: dict[str, float] = {
    "r_shoulder_pitch": 0.0,
    "r_shoulder_roll": -0.12,
    "r_elbow": -0.35,
    "l_shoulder_pitch": 0.0,
    "l_shoulder_roll": 0.12,
    "l_elbow": -0.35,
}
"""Arms hanging slightly out and bent (inside the software ranges) [rad]."""

_IL, _IR = JOINT_NAMES.index("l_hip_yaw"), JOINT_NAMES.index("r_hip_yaw")
_LEG_IDX = frozenset(JOINT_NAMES.index(f"{s}_{j}") for s in "lr" for j in LEG_JOINTS)
_UPPER_IDX = np.array([i for i in range(N_JOINTS) if i not in _LEG_IDX])
_NAME_IDX = {n: i for i, n in enumerate(JOINT_NAMES)}
# the entries of ``_Geom.consts``
_L1, _L2, _HALF_SPACING, _PELVIS_TO_HIP, _KNEE_LO, _KNEE_HI, _COS_KNEE_LO, _COS_KNEE_HI = range(8)


class _Geom:
    """Per-``RobotParams`` constants of the legs' kinematics, built once and cached."""

    __slots__ = ("params", "consts", "lo", "hi", "default_q")

    def __init__(self, params: RobotParams) -> None:
        self.params = params
        rng = [params.software_range(n) for n in JOINT_NAMES]
        self.lo = np.array([r[0] for r in rng])
        self.hi = np.array([r[1] for r in rng])
        klo, khi = params.software_range("l_knee")
        if khi <= 0.0 or khi > math.pi:
            raise ValueError(f"knee software range {klo, khi} leaves no flexed leg")
        knee_lo = max(klo, 0.0)
        self.consts = np.array([
            params.thigh_length, params.shank_length, 0.5 * params.hip_spacing,
            params.pelvis_to_hip, knee_lo, khi, math.cos(knee_lo), math.cos(khi),
        ])  # fmt: skip
        """The legs' lengths and the knee's range (indices ``_L1`` .. ``_COS_KNEE_HI``)."""
        q = np.zeros(N_JOINTS)
        for name, v in RELAXED_ARM_POSE.items():
            q[_NAME_IDX[name]] = v
        _clip(q, _UPPER_IDX, self.lo, self.hi)  # 0 may lie outside a software range
        self.default_q = q


_CACHE: dict[int, _Geom] = {}


def _geom(params: RobotParams) -> _Geom:
    g = _CACHE.get(id(params))
    if g is None or g.params is not params:
        if len(_CACHE) > 64:
            _CACHE.clear()
        g = _Geom(params)
        _CACHE[id(params)] = g
    return g


def default_q(params: RobotParams) -> FloatArray:
    """The default joint vector: legs and pelvis 0, relaxed arms, head 0 (clipped)."""
    return _geom(params).default_q.copy()


def _q_array(q: ArrayLike) -> FloatArray:
    qa = np.asarray(q, dtype=float)
    if qa.shape != (N_JOINTS,):
        raise ValueError(f"q must have {N_JOINTS} entries, got shape {qa.shape}")
    return qa


@jit
def _clip(q: FloatArray, idx: np.ndarray, lo: FloatArray, hi: FloatArray) -> int:
    """Clip ``q[i]`` for ``i`` in ``idx`` into ``[lo[i], hi[i]]``; the clipped ``i`` as bits."""
    clipped = 0
    for i in idx:
        if q[i] < lo[i]:
            q[i] = lo[i]
            clipped |= 1 << i
        elif q[i] > hi[i]:
            q[i] = hi[i]
            clipped |= 1 << i
    return clipped
