"""Zero-moment point and support-polygon geometry on flat ground (z = 0), in pure numpy.

Two ZMP models:
- ``cart_table_zmp``: the cart-table (linear inverted pendulum) model, p_zmp = p_com_xy -
  z_com / g * a_com_xy: the whole robot as one point mass at a constant height.
- ``center_of_pressure``: the point on the ground where the ground's wrenches have no
  horizontal moment. Fed with the contact wrenches that whole-body inverse dynamics needs, it
  is the exact multibody ZMP of the motion (it includes the legs' angular momentum and the
  CoM's vertical acceleration, which the cart-table model leaves out).

A margin is the signed distance from the ZMP to the edge of the support polygon: positive
inside, negative outside (then the Euclidean distance to the polygon, negated).
"""

from __future__ import annotations

import numpy as np


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Vertices (m, 2) of the convex hull of ``points`` (n, 2), counter-clockwise.

    Andrew's monotone chain; collinear points on an edge are dropped.
    """
    pts = np.unique(np.asarray(points, dtype=float)[:, :2], axis=0)  # sorted by x, then y
    if len(pts) < 3:
        return pts

    def half(sequence: np.ndarray) -> list[np.ndarray]:
        chain: list[np.ndarray] = []
        for p in sequence:
            while len(chain) >= 2 and _cross(chain[-2], chain[-1], p) <= 1e-15:
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def signed_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    """Signed distance (m) from ``point`` (2,) to the edge of a convex CCW ``polygon`` (m, 2):
    positive inside, negative outside."""
    p = np.asarray(point, dtype=float)[:2]
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    edge = b - a
    length = np.linalg.norm(edge, axis=1)
    # Inward normal of a CCW edge is the edge rotated +90 degrees.
    inward = np.stack([-edge[:, 1], edge[:, 0]], axis=1) / length[:, None]
    to_edge = np.einsum("ij,ij->i", p - a, inward)
    if np.all(to_edge >= 0):
        return float(to_edge.min())
    s = np.clip(np.einsum("ij,ij->i", p - a, edge) / length**2, 0.0, 1.0)
    nearest = a + s[:, None] * edge
    return -float(np.linalg.norm(p - nearest, axis=1).min())


def cart_table_zmp(p_com: np.ndarray, a_com: np.ndarray, gravity: float = 9.81) -> np.ndarray:
    """Cart-table ZMP (..., 2) from CoM positions and accelerations (..., 3) in the world."""
    p_com, a_com = np.asarray(p_com), np.asarray(a_com)
    return p_com[..., :2] - p_com[..., 2:3] / gravity * a_com[..., :2]


def center_of_pressure(p_W_points: np.ndarray, wrenches: np.ndarray) -> tuple[np.ndarray, float]:
    """Point on the ground z = 0 where wrenches applied at points have no horizontal moment.

    ``p_W_points`` (k, 3) are the points (on the ground) and ``wrenches`` (k, 6) the spatial
    forces [torque; force] applied there, in the world. Returns (p_zmp (2,), total normal
    force). With a non-positive normal force there is no centre of pressure: NaN is returned.
    """
    p = np.asarray(p_W_points, dtype=float)
    tau, f = np.asarray(wrenches)[:, :3], np.asarray(wrenches)[:, 3:]
    # Moment about the world origin of all wrenches, then shift it to Z = (x, y, 0):
    # M_Z = M_O - Z x F. Its x and y components vanish at x = -M_Oy / F_z, y = M_Ox / F_z.
    M_O = (tau + np.cross(p, f)).sum(axis=0)
    F = f.sum(axis=0)
    if F[2] <= 0:
        return np.full(2, np.nan), float(F[2])
    return np.array([-M_O[1] / F[2], M_O[0] / F[2]]), float(F[2])
