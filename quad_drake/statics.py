"""Statics of point feet: the grasp matrix G, which maps the foot forces to
the wrench they exert about a reference point (paper eqs. (12)–(14))."""

import numba
import numpy as np


# Entries of [p]× (row-major 3 × 3) and the components of p that fill them.
_SKEW_ENTRIES = np.array([1, 2, 3, 5, 6, 7])
_SKEW_COMPONENTS = np.array([2, 1, 2, 0, 1, 0])
_SKEW_SIGNS = np.array([-1.0, 1.0, 1.0, -1.0, -1.0, 1.0])


def skew(p) -> np.ndarray:
    """[p]× for each row of p (k × 3) → (k × 3 × 3)."""
    p = np.atleast_2d(np.asarray(p, dtype=float))
    S = np.zeros((len(p), 9))
    S[:, _SKEW_ENTRIES] = p[:, _SKEW_COMPONENTS] * _SKEW_SIGNS
    return S.reshape(-1, 3, 3)


@numba.njit(cache=True)
def flat_grasp_matrix(p_RF) -> np.ndarray:
    """``grasp_matrix`` on flat ground (contact frames the world's): G = [I
    I …; [p_1]× [p_2]× …] for a (k, 3) array; compiled (the force
    optimizer's per-sample G)."""
    k = p_RF.shape[0]
    G = np.zeros((6, 3 * k))
    for foot in range(k):
        x, y, z = p_RF[foot, 0], p_RF[foot, 1], p_RF[foot, 2]
        c = 3 * foot
        G[0, c] = G[1, c + 1] = G[2, c + 2] = 1.0
        G[3, c + 1], G[3, c + 2] = -z, y
        G[4, c], G[4, c + 2] = z, -x
        G[5, c], G[5, c + 1] = -y, x
    return G


def grasp_matrix(p_RF, R_WC=None) -> np.ndarray:
    """G (6 × 3k), eqs. (12)–(14): G_i = [R_i; [p_i]× R_i].

    ``p_RF`` (k × 3, m): foot contact points relative to the wrench's
    reference point R, world frame. ``R_WC`` (k × 3 × 3, optional): contact
    frames [o_i t_i n_i] in the world; identity (flat ground) by default.
    """
    p_RF = np.asarray(p_RF, dtype=float)
    if p_RF.ndim != 2 or p_RF.shape[1] != 3:
        raise ValueError(f"p_RF: expected shape (k, 3), got {p_RF.shape}")
    k = len(p_RF)
    if R_WC is None:
        return flat_grasp_matrix(p_RF)
    R = np.asarray(R_WC, dtype=float)
    if R.shape != (k, 3, 3):
        raise ValueError(f"R_WC: expected shape ({k}, 3, 3), got {R.shape}")
    blocks = np.concatenate([R, skew(p_RF) @ R], axis=1)  # (k, 6, 3)
    return blocks.transpose(1, 0, 2).reshape(6, 3 * k)


@numba.njit(cache=True)
def null_space_projector(p_RF) -> np.ndarray:
    """N = I − G⁺ G (3k × 3k) for feet at ``p_RF`` (k × 3, m, flat ground):
    the foot forces that exert no net wrench (internal squeeze and the
    statically indeterminate redistribution). The reference point does not
    matter: moving it multiplies G by an invertible matrix. Compiled (the
    hybrid law's force integral takes it at every sample); G⁺ by the SVD
    with numpy's default cut-off, 1e-15 of the largest singular value."""
    G = flat_grasp_matrix(np.ascontiguousarray(p_RF))
    return np.eye(G.shape[1]) - np.linalg.pinv(G) @ G


def _cross2(a, b) -> float:
    """The z component of a × b for 2-D vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def convex_hull(points) -> np.ndarray:
    """The convex hull of 2-D points (k, 2), counter-clockwise (Andrew's
    monotone chain)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) <= 2:
        return np.array(pts)

    def half(sequence):
        chain = []
        for p in sequence:
            while len(chain) >= 2 and _cross2(np.subtract(chain[-1], chain[-2]),
                                              np.subtract(p, chain[-2])) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return np.array(half(pts) + half(reversed(pts)))


def _segment_distance(p, a, b) -> float:
    ab = b - a
    s = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + s * ab)))


def support_margin(feet_xy, p_xy) -> float:
    """The signed distance (m) of the point ``p_xy`` (2) inside the support
    polygon, the convex hull of ``feet_xy`` (k, 2): positive inside (the
    static stability margin), negative outside; with fewer than three feet
    the polygon is a segment or a point and the margin is minus the distance
    to it; NaN with no foot."""
    p = np.asarray(p_xy, dtype=float)
    hull = convex_hull(feet_xy)
    if len(hull) == 0:
        return float("nan")
    if len(hull) == 1:
        return -float(np.linalg.norm(p - hull[0]))
    edges = list(zip(hull, np.roll(hull, -1, axis=0)))
    distance = min(_segment_distance(p, a, b) for a, b in edges)
    if len(hull) == 2:
        return -distance
    inside = all(_cross2(b - a, p - a) >= 0 for a, b in edges)
    return distance if inside else -distance
