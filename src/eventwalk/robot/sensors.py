"""The robot's sensors in MJCF, and where their readings lie in ``sensordata``.

Sensors. ``jointpos``/``jointvel`` per joint (``q_{joint}``, ``qd_{joint}``); per foot a
``force`` and ``torque`` sensor on site ``{s}_ft`` (in the foot body, ``ft_sensor_height``
above the sole bottom) named ``{s}_ft_force``/``{s}_ft_torque``; ``touch`` sensors
``{s}_heel_touch`` (site on the foot, covering the heel segment's bottom) and
``{s}_toe_touch`` (site on the toe); ``imu_quat`` (framequat), ``imu_gyro``, ``imu_accel``
on site ``imu``. :func:`sensor_slices` maps names to slices of ``sensordata``. The raw MuJoCo
readings are converted to the conventions of :mod:`eventwalk.records` by
:class:`eventwalk.sim.simulator.Simulator`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco

from eventwalk.robot.params import JOINT_NAMES
from eventwalk.types import SIDES


def add_sensors(root: ET.Element) -> None:
    """The ``<sensor>`` section: encoders, F/T sensors, touch sensors and the IMU."""
    sen = ET.SubElement(root, "sensor")
    for name in JOINT_NAMES:
        ET.SubElement(sen, "jointpos", name=f"q_{name}", joint=name)
    for name in JOINT_NAMES:
        ET.SubElement(sen, "jointvel", name=f"qd_{name}", joint=name)
    for side in SIDES:
        ET.SubElement(sen, "force", name=f"{side}_ft_force", site=f"{side}_ft")
        ET.SubElement(sen, "torque", name=f"{side}_ft_torque", site=f"{side}_ft")
    for side in SIDES:
        ET.SubElement(sen, "touch", name=f"{side}_heel_touch", site=f"{side}_heel_touch")
        ET.SubElement(sen, "touch", name=f"{side}_toe_touch", site=f"{side}_toe_touch")
    ET.SubElement(sen, "framequat", name="imu_quat", objtype="site", objname="imu")
    ET.SubElement(sen, "gyro", name="imu_gyro", site="imu")
    ET.SubElement(sen, "accelerometer", name="imu_accel", site="imu")


def sensor_slices(model: mujoco.MjModel) -> dict[str, slice]:
    """Sensor name -> its slice of ``data.sensordata``."""
    out: dict[str, slice] = {}
    for i in range(model.nsensor):
        adr = int(model.sensor_adr[i])
        out[model.sensor(i).name] = slice(adr, adr + int(model.sensor_dim[i]))
    return out


def joint_slice(model: mujoco.MjModel, prefix: str) -> slice:
    """The ``sensordata`` slice of the ``{prefix}_{joint}`` sensors, in JOINT_NAMES order."""
    sl = sensor_slices(model)
    first = sl[f"{prefix}_{JOINT_NAMES[0]}"].start
    for i, name in enumerate(JOINT_NAMES):
        s = sl[f"{prefix}_{name}"]
        if s.start != first + i or s.stop != first + i + 1:
            raise RuntimeError(f"sensors {prefix}_* are not contiguous in JOINT_NAMES order")
    return slice(first, first + len(JOINT_NAMES))
