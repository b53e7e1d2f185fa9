"""Lumping the multibody robot into the three-mass model of eq. (1).

The foot masses of eq. (1) stand for the legs' dynamics (paper, "Walking pattern
generation"). A leg swinging about its hip moves a link at height ``z_k`` above the sole
roughly in proportion to its distance below the hip, ``w_k = (z_hip - z_k) / (z_hip -
z_sole)`` of the foot's motion. Matching the legs' gravity and inertia terms of the
zero-moment equation to one point mass on the foot trajectory gives

    m_j = sum_k w_k m_k,       z_j = sum_k w_k m_k (z_k - z_sole) / m_j,

the foot mass and its height above the sole (``ThreeMassParams.foot_height``). The upper
body is the rest of the mass, at the rest of the centre of mass. All of it is computed once,
in the standing pose, with the controller's own kinematic model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eventwalk.control.estimation import StateEstimator
from eventwalk.planning.three_mass import ThreeMassParams
from eventwalk.types import SIDES, FloatArray

LEG_BODIES = ("hip_yaw_link", "hip_roll_link", "thigh", "shank", "ankle_link", "foot", "toe")


@dataclass(frozen=True)
class Lumping:
    """The three-mass model of a robot and where its upper-body mass sits.

    Attributes:
        masses: ``m_body``, ``m_foot`` and the foot masses' height above the sole.
        body_offset: from the ``upper_body`` origin to the upper-body mass (standing pose).
    """

    masses: ThreeMassParams
    body_offset: FloatArray


def lump_three_mass(
    estimator: StateEstimator, q: FloatArray, body_pos: FloatArray, ankle_height: float
) -> Lumping:
    """Lump the robot in the joint configuration ``q`` with the upper body at ``body_pos``."""
    model, data = estimator.model, estimator.data
    com = np.array(estimator.com(q, body_pos, np.array([1.0, 0.0, 0.0, 0.0])))
    mass = model.body_mass
    m_total = float(mass.sum())
    m_feet, z_feet, moment = 0.0, 0.0, np.zeros(3)
    for side in SIDES:
        z_hip = float(data.xpos[model.body(f"{side}_thigh").id][2])
        foot = data.xpos[model.body(f"{side}_foot").id]
        z_sole = float(foot[2]) - ankle_height
        m_j = mz = 0.0
        for name in LEG_BODIES:
            b = model.body(f"{side}_{name}").id
            z = float(data.xipos[b][2])
            w = min(1.0, max(0.0, (z_hip - z) / (z_hip - z_sole)))
            m_j += w * float(mass[b])
            mz += w * float(mass[b]) * (z - z_sole)
        z_j = mz / m_j
        m_feet += m_j
        z_feet += 0.5 * z_j
        moment += m_j * np.array([foot[0], foot[1], z_sole + z_j])
    m_foot = 0.5 * m_feet
    m_body = m_total - m_feet
    body = (m_total * com - moment) / m_body
    return Lumping(
        masses=ThreeMassParams(m_body=m_body, m_foot=m_foot, foot_height=z_feet),
        body_offset=np.asarray(body - body_pos),
    )
