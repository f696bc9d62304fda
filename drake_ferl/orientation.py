"""Scalar rotation formulas for a unit quaternion [w, x, y, z] (the floating base's layout in
Drake's state), in Drake's RollPitchYaw convention R = Rz(yaw) Ry(pitch) Rx(roll).

The env and the capture-step reference evaluate these at every control step, where a few
scalar formulas cost less than building Drake rotation objects; tests/test_systems.py checks
them against ``pydrake.math.RollPitchYaw``."""

from __future__ import annotations

import math
from collections.abc import Sequence


def roll_pitch_yaw(quaternion_wxyz: Sequence[float]) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of the rotation ``quaternion_wxyz``, in rad."""
    w, x, y, z = (float(c) for c in quaternion_wxyz)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(min(1.0, max(-1.0, 2.0 * (w * y - z * x))))
    return roll, pitch, heading_yaw(quaternion_wxyz)


def heading_yaw(quaternion_wxyz: Sequence[float]) -> float:
    """Yaw (rad) of a body with world orientation ``quaternion_wxyz``."""
    w, x, y, z = (float(c) for c in quaternion_wxyz)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
