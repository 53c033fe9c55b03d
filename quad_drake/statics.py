"""Statics of point feet: the grasp matrix G, which maps the foot forces to
the wrench they exert about a reference point (paper eqs. (12)–(14))."""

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
        # Flat ground: G = [I I …; [p_1]× [p_2]× …], built without products.
        G = np.empty((6, k, 3))
        G[:3] = np.eye(3)[:, None, :]
        G[3:] = skew(p_RF).transpose(1, 0, 2)
        return G.reshape(6, 3 * k)
    R = np.asarray(R_WC, dtype=float)
    if R.shape != (k, 3, 3):
        raise ValueError(f"R_WC: expected shape ({k}, 3, 3), got {R.shape}")
    blocks = np.concatenate([R, skew(p_RF) @ R], axis=1)  # (k, 6, 3)
    return blocks.transpose(1, 0, 2).reshape(6, 3 * k)


def null_space_projector(p_RF) -> np.ndarray:
    """N = I − G⁺ G (3k × 3k) for feet at ``p_RF`` (k × 3, m, flat ground):
    the foot forces that exert no net wrench (internal squeeze and the
    statically indeterminate redistribution). The reference point does not
    matter: moving it multiplies G by an invertible matrix."""
    G = grasp_matrix(p_RF)
    return np.eye(G.shape[1]) - np.linalg.pinv(G) @ G
