"""The paper's analytic leg IK (equations 1-5) and the matching forward kinematics.

The IK target is the *ankle point*: the origin of the foot-roll (ankle-roll) joint, given in
the trunk frame T. The foot is kept parallel to the trunk (eq. 4 and 5).

Why this point: on the KHR-3HV the hip-roll and foot-roll axes are collinear at the zero
pose, and the two 39.5 mm roll-to-pitch brackets cancel sideways. With the foot parallel to
the trunk, the vector from the hip-roll origin to the ankle point then lies in the plane of
the rolled leg, so eq. (1), theta_hip = -arctan(p_y / p_z), is exact, and the pitch chain is
the paper's two-link problem with the 65 mm thigh and 65 mm shank.

Sign conventions are Drake's right-hand rule with every roll axis +x and every pitch axis +y
for both legs (the paper's own signs are not self-consistent). Positive pitch swings the
distal link backward, so the knee bends positive. In this convention eq. (2) reads
theta_thigh = -theta_sta - sgn(p_x) * theta_sgn: a target ahead of the hip swings the thigh
forward. Equations (1), (3), (4) and (5) are as printed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from drake_ferl.robot import LegGeometry

# A target closer than this to the edge of reach is still solved (within float rounding).
_REACH_TOLERANCE = 1e-12


def _rot_x(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(angle), np.zeros_like(angle)
    return np.stack([np.stack([one, zero, zero], -1),
                     np.stack([zero, c, -s], -1),
                     np.stack([zero, s, c], -1)], -2)


def _rot_y(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(angle), np.zeros_like(angle)
    return np.stack([np.stack([c, zero, s], -1),
                     np.stack([zero, one, zero], -1),
                     np.stack([-s, zero, c], -1)], -2)


def leg_ik(p_T_ankle: ArrayLike, leg: LegGeometry) -> np.ndarray:
    """Joint angles [hip_roll, thigh, knee, ankle_pitch, foot_roll] that put the ankle point
    at ``p_T_ankle`` (trunk frame) with the foot parallel to the trunk.

    Accepts one target (3,) or a batch (..., 3) and returns (5,) or (..., 5). Raises
    ValueError naming the target and the leg's reach if a target cannot be reached.
    """
    p = np.asarray(p_T_ankle, dtype=float)
    v = p - leg.p_T_hip  # hip-roll origin -> ankle point, in T
    # Eq. (1): hip roll from the target's lateral and vertical offsets.
    below = v[..., 2] < 0
    theta_hip = np.arctan2(v[..., 1], -v[..., 2])  # == -arctan(v_y / v_z) for v_z < 0
    # In the rolled leg plane the ankle point sits r below the hip roll; the pitch chain
    # spans the part of that drop left after the two roll-to-pitch brackets.
    r = np.hypot(v[..., 1], v[..., 2])
    w_x = v[..., 0]
    w_z = -r + leg.bracket_drop
    d = np.hypot(w_x, w_z)
    reach_max = leg.thigh + leg.shank
    reach_min = abs(leg.thigh - leg.shank)
    ok = below & (w_z < 0) & (d <= reach_max + _REACH_TOLERANCE) & (d >= reach_min)
    if not np.all(ok):
        bad = p.reshape(-1, 3)[np.argmin(ok.reshape(-1))]
        bad_d = float(np.atleast_1d(d).reshape(-1)[np.argmin(ok.reshape(-1))])
        raise ValueError(
            f"ankle target {np.round(bad, 5).tolist()} m (trunk frame) is out of reach of the "
            f"{leg.side} leg: hip-pitch to ankle-pitch distance {bad_d:.4f} m, reach "
            f"{reach_min:.4f}..{reach_max:.4f} m, and the ankle must lie below the hip by more "
            f"than {leg.bracket_drop:.4f} m")
    d = np.minimum(d, reach_max)
    # Cosine theorem for the two-link chain (Figure 3).
    cos_tsa = (leg.thigh**2 + leg.shank**2 - d**2) / (2 * leg.thigh * leg.shank)
    theta_tsa = np.arccos(np.clip(cos_tsa, -1.0, 1.0))  # thigh-shank angle, pi when straight
    safe_d = np.maximum(d, 1e-15)
    cos_sta = (leg.thigh**2 + d**2 - leg.shank**2) / (2 * leg.thigh * safe_d)
    theta_sta = np.arccos(np.clip(cos_sta, -1.0, 1.0))  # thigh vs hip->ankle line
    theta_sgn = np.arctan2(np.abs(w_x), -w_z)  # hip->ankle line vs the leg's vertical
    theta_thigh = -theta_sta - np.sign(w_x) * theta_sgn  # eq. (2), in Drake's signs
    theta_shank = np.pi - theta_tsa  # eq. (3)
    theta_ankle = -theta_thigh - theta_shank  # eq. (4): foot pitch parallel to the trunk
    theta_foot = -theta_hip  # eq. (5): foot roll parallel to the trunk
    return np.stack([theta_hip, theta_thigh, theta_shank, theta_ankle, theta_foot], axis=-1)


def leg_fk(q: ArrayLike, leg: LegGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Ankle point and foot orientation in the trunk frame for leg angles ``q`` (..., 5).

    Returns (p_T_ankle (..., 3), R_T_foot (..., 3, 3)). It does not assume the foot is
    parallel to the trunk, so it also checks poses the IK did not make.
    """
    q = np.asarray(q, dtype=float)
    hip, thigh, knee, ankle, foot = (q[..., i] for i in range(5))
    down = np.array([0.0, 0.0, -1.0])
    R_hip = _rot_x(hip)
    R_thigh = R_hip @ _rot_y(thigh)
    R_shank = R_thigh @ _rot_y(knee)
    R_ankle = R_shank @ _rot_y(ankle)
    p = (leg.p_T_hip
         + np.einsum("...ij,j->...i", R_hip, leg.hip_to_pitch)
         + np.einsum("...ij,j->...i", R_thigh, leg.thigh * down)
         + np.einsum("...ij,j->...i", R_shank, leg.shank * down)
         + np.einsum("...ij,j->...i", R_ankle, leg.pitch_to_roll))
    return p, R_ankle @ _rot_x(foot)
