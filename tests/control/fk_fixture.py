"""The leg FK as arrays, for the control tests that build targets or check poses with it."""

from __future__ import annotations

import mujoco
import numpy as np

from eventwalk.control import leg_fk
from eventwalk.control.kinematics import matrix_to_quat
from eventwalk.robot.params import RobotParams

P = RobotParams()


def forward_feet(
    q: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`leg_fk.forward_feet` of the default robot as arrays ``(p_left, R_left, p_right,
    R_right)``."""
    pl, rl, pr, rr = leg_fk.forward_feet(P, q, body_pos, body_rot)
    return np.array(pl), np.reshape(rl, (3, 3)), np.array(pr), np.reshape(rr, (3, 3))


def assert_model_feet(
    model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray, body_pos: np.ndarray,
    body_rot: np.ndarray, feet: tuple[np.ndarray, ...], drop: float,
) -> None:
    """MuJoCo's kinematics at the upper body ``(body_pos, body_rot)`` and joints ``q`` put
    each foot body at ``feet`` (``p_left, R_left, p_right, R_right``) and its F/T site
    ``drop`` below it along the sole's normal, with the foot's rotation (to 1e-9)."""
    data.qpos[:3] = body_pos
    data.qpos[3:7] = matrix_to_quat(body_rot)
    data.qpos[7:] = q
    mujoco.mj_kinematics(model, data)
    for side, (p, r) in (("l", feet[:2]), ("r", feet[2:])):
        foot = data.body(f"{side}_foot")
        np.testing.assert_allclose(foot.xpos, p, atol=1e-9)
        np.testing.assert_allclose(foot.xmat.reshape(3, 3), r, atol=1e-9)
        site = data.site(f"{side}_ft")
        np.testing.assert_allclose(site.xpos, p - drop * r[:, 2], atol=1e-9)
        np.testing.assert_allclose(site.xmat.reshape(3, 3), r, atol=1e-9)
