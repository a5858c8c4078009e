"""What the recorded signals are: units, a readable name and the labels of their components.

The numerical core records signals by name as arrays ``(member, time, [agent,] component...)``
in SI units (radians inside). This table describes the bundled signals for labelled data
(:meth:`attlab.RunResult.to_xarray`) and plots. A component from another package may add its
own signals and describe them with a ``signal_units`` class attribute (name -> units).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

QUAT = ("w", "x", "y", "z")
XYZ = ("x", "y", "z")
RPY = ("roll", "pitch", "yaw")


@dataclass(frozen=True)
class SignalInfo:
    """Units (SI, ``"1"`` for dimensionless, ``""`` when they depend on the actuator),
    a long name and, when fixed, the labels of the last axis."""

    units: str
    long_name: str
    components: tuple[str, ...] | None = None


SIGNALS: dict[str, SignalInfo] = {
    "q": SignalInfo("1", "attitude quaternion, body to inertial (scalar first)", QUAT),
    "q_measured": SignalInfo("1", "measured attitude quaternion", QUAT),
    "q_tilde": SignalInfo("1", "observer attitude error quaternion", QUAT),
    "omega": SignalInfo("rad/s", "body angular velocity", XYZ),
    "omega_hat": SignalInfo("rad/s", "estimated body angular velocity", XYZ),
    "omega_error": SignalInfo("rad/s", "angular velocity estimation error", XYZ),
    "accel_injection": SignalInfo("rad/s^2", "observer acceleration injection", XYZ),
    "wheel_speed": SignalInfo("rad/s", "reaction wheel speeds"),
    "wheel_torque": SignalInfo("N m", "reaction wheel torques"),
    "torque": SignalInfo("N m", "body torque delivered to the plant", XYZ),
    "force": SignalInfo("N", "body force delivered to the plant", XYZ),
    "command": SignalInfo("", "controller command (torque in N m; force and torque for the relative-pose plant)"),
    "actuator_output": SignalInfo("", "actuator channel outputs after saturation, lag and faults"),
    "actuator_before_faults": SignalInfo("", "actuator channel outputs before faults"),
    "rotor_thrust": SignalInfo("N", "rotor thrusts"),
    "disturbance": SignalInfo("", "external disturbance d(t) (N m; N and N m for the relative-pose plant)"),
    "lumped_disturbance": SignalInfo("rad/s^2", "lumped disturbance of the quadrotor model", RPY),
    "disturbance_hat": SignalInfo("rad/s^2", "estimated lumped disturbance", RPY),
    "disturbance_estimate_error": SignalInfo("rad/s^2", "disturbance estimation error", RPY),
    "attitude_error": SignalInfo("1", "attitude error quaternion q_r* ⊗ q", QUAT),
    "attitude_error_angle": SignalInfo("rad", "attitude error angle"),
    "attitude_error_vector": SignalInfo("1", "vector part of the attitude error quaternion", XYZ),
    "euler321": SignalInfo("rad", "3-2-1 Euler angles", ("yaw", "pitch", "roll")),
    "euler": SignalInfo("rad", "Euler angles", RPY),
    "euler_rate": SignalInfo("rad/s", "Euler angle rates", RPY),
    "euler_error": SignalInfo("rad", "Euler angle error", RPY),
    "p": SignalInfo("m", "relative position", XYZ),
    "v": SignalInfo("m/s", "relative velocity", XYZ),
    "nu": SignalInfo("rad", "leader true anomaly"),
    "position_error": SignalInfo("m", "position error", XYZ),
    "dual_quaternion": SignalInfo("", "relative pose dual quaternion (real part 1, dual part m)"),
    "dual_part": SignalInfo("m", "dual part of the relative pose", QUAT),
    "dual_part_error": SignalInfo("m", "dual part error", QUAT),
    "sync_attitude_error": SignalInfo("1", "attitude synchronization error against agent 0 (vector part)", XYZ),
    "sync_rate_error": SignalInfo("rad/s", "rate synchronization error against agent 0", XYZ),
}

#: metric kinds whose value is in seconds, dimensionless, or derived from the signal's units
_METRIC_UNITS = {"settling_time": "s", "overshoot": "1", "euler_path_length": "rad"}


def signal_info(name: str, extra: dict[str, str] | None = None) -> SignalInfo:
    """The description of signal ``name``; ``extra`` (a component's ``signal_units``) first."""
    if extra and name in extra:
        return SignalInfo(extra[name], name)
    return SIGNALS.get(name, SignalInfo("", name))


def metric_units(kind: str, signal_units: str) -> str:
    """Units of a metric of ``kind`` over a signal in ``signal_units``."""
    if kind in _METRIC_UNITS:
        return _METRIC_UNITS[kind]
    if not signal_units:
        return ""
    if kind == "energy":
        return f"({signal_units})^2 s"
    if kind == "effort":
        return f"{signal_units} s"
    return signal_units


def component_units(classes: Iterable[type]) -> dict[str, str]:
    """The ``signal_units`` that the given component classes declare, merged."""
    out: dict[str, str] = {}
    for cls in classes:
        out.update(getattr(cls, "signal_units", {}) or {})
    return out
