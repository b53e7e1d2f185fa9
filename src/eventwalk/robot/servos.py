"""The robot's joint servos in MJCF, and their bandwidths.

Actuators. One ``position`` actuator per joint, named like the joint:
``tau = kp (a - q) - kv qd`` clipped to ``+-torque_limit``, where the activation ``a``
follows the command through a first-order lag (``timeconst`` = ``ServoParams.time_constant``,
MuJoCo's ``filterexact`` dynamics; checked to work with 4.0.1). The joint carries the
rotor ``armature``. Servo bandwidth with Lola's default servo parameters, per joint
``sqrt(kp / I) / 2 pi`` with ``I`` the joint's own inertia plus armature at the zero pose (the
rest of the robot held still) and damping ratio ``kv / (2 sqrt(kp I))``: hip yaw 27 Hz
(0.85), hip roll/pitch 13.5 Hz (0.42; they swing the whole leg), knee 21 Hz (0.67), ankle
and toe 31-32 Hz (1.0), pelvis yaw 25 Hz, pelvis roll 7 Hz (0.23; it swings both legs),
arms 12-20 Hz, head 16-21 Hz; all behind the 2 ms motor lag (a corner at 80 Hz). Standing,
the ankle servos carry the whole body: its sway on them is a lightly damped 2-5 Hz mode.
:func:`servo_bandwidths` computes them for any parameter set.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from eventwalk.robot.bodies import nums
from eventwalk.robot.params import JOINT_NAMES, RobotParams


def add_actuators(root: ET.Element, params: RobotParams) -> None:
    """Per joint a position servo with velocity feedforward (a PD on the tracking error).

    Actuator ``i`` (named like the joint) is the position loop ``kp (a - q)``, ``a`` the
    command through the motor lag; actuator ``N_JOINTS + i`` (``{joint}_damp``) the velocity
    loop ``kv (qd_cmd - qd)``. Together ``tau = kp (a - q) + kv (qd_cmd - qd)``, limited to
    ``+-torque_limit`` by the joint's ``actuatorfrcrange``.
    """
    act = ET.SubElement(root, "actuator")
    for name in JOINT_NAMES:
        s = params.servo(name)
        lo, hi = params.hardware_range(name)
        attrs = {
            "name": name,
            "joint": name,
            "kp": nums(s.kp),
            "ctrlrange": nums(lo, hi),
            "ctrllimited": "true",
            "forcerange": nums(-s.torque_limit, s.torque_limit),
            "forcelimited": "true",
        }
        if s.time_constant > 0.0:
            attrs["timeconst"] = nums(s.time_constant)
        ET.SubElement(act, "position", attrs)
    for name in JOINT_NAMES:
        s = params.servo(name)
        ET.SubElement(
            act,
            "general",
            {
                "name": f"{name}_damp",
                "joint": name,
                "gaintype": "fixed",
                "gainprm": nums(s.kv),
                "biastype": "affine",
                "biasprm": nums(0.0, 0.0, -s.kv),
                "ctrllimited": "false",
                "forcerange": nums(-s.torque_limit, s.torque_limit),
                "forcelimited": "true",
            },
        )


def servo_bandwidths(model: mujoco.MjModel) -> dict[str, tuple[float, float]]:
    """Natural frequency ``sqrt(kp / I) / 2 pi`` [Hz] and damping ratio of each joint servo.

    ``I`` is the joint's diagonal of the mass matrix at ``qpos0`` (links plus armature, the
    rest of the robot held fixed); the damping ratio is ``kv / (2 sqrt(kp I))``.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    m_full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, m_full)
    out: dict[str, tuple[float, float]] = {}
    for i in range(model.nu):
        j = int(model.actuator_trnid[i, 0])
        dof = int(model.jnt_dofadr[j])
        kp = float(model.actuator_gainprm[i, 0])
        kv = -float(model.actuator_biasprm[i, 2])
        inertia = float(m_full[dof, dof])
        hz = math.sqrt(kp / inertia) / (2 * math.pi)
        out[model.actuator(i).name] = (hz, kv / (2 * math.sqrt(kp * inertia)))
    return out
