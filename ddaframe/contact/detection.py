"""Broad phase: candidate pairs of discs whose gap is below a margin.

A k-d tree (scipy.spatial.cKDTree, O(n log n)) over the centres. Discs much larger than
the typical one (boundary discs, radius ratios up to 1:100) are queried separately with
their own radius so that one big disc does not inflate the search radius of all others.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def candidate_pairs(position: np.ndarray, radius: np.ndarray, margin: float):
    """Pairs (i, j), i < j, with gap = |x_j - x_i| - r_i - r_j < margin, sorted by (i, j).

    ``radius`` is the current radius r(1 + eps). Returns two int64 arrays.
    """
    n = radius.shape[0]
    if n < 2:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    tree = cKDTree(position)
    big = radius > 4.0 * np.median(radius)
    r_small = radius[~big].max() if np.any(~big) else 0.0
    pairs = tree.query_pairs(2.0 * r_small + margin, output_type="ndarray").astype(np.int64)
    if np.any(big):
        bi = np.flatnonzero(big)
        lists = tree.query_ball_point(position[bi], radius[bi] + radius.max() + margin)
        counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        others = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists]) if counts.sum() else np.zeros(0, np.int64)
        owners = np.repeat(bi, counts)
        extra = np.stack([np.minimum(owners, others), np.maximum(owners, others)], axis=1)
        pairs = np.concatenate([pairs.reshape(-1, 2), extra[owners != others]])
    if pairs.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    pairs = np.unique(pairs, axis=0)   # sorted by (i, j), duplicates removed
    i, j = pairs[:, 0], pairs[:, 1]
    gap = np.linalg.norm(position[j] - position[i], axis=1) - radius[i] - radius[j]
    keep = gap < margin
    return i[keep], j[keep]
