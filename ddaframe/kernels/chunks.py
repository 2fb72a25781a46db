"""Runs of whole discs for the threaded scatter kernels (numba_kernels.py).

The candidate pairs are sorted by key i n + j with i < j, so the contacts of disc i are
one run of the list, and every contribution to a disc d comes from a contact with j = d
(i < d: earlier in the list) or with i = d. The list is cut into ``parts`` runs at disc
boundaries; run u owns the discs [first[u], first[u+1]) and the contacts
[cstart[u], cstart[u+1]). A contact's j side may fall in a later run: ``dlist`` lists, run
by run (``dptr``), in contact order, the contacts of earlier runs whose j is in the run.
A thread adding those first and then its own contacts adds every disc's terms in the
order of the one-thread loop over contacts, so the sums are the same to the bit.

A list not sorted that way (never, from ddaframe.contact) gets one run: the plain loop.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Runs(NamedTuple):
    cstart: np.ndarray      # (parts + 1,) first contact of each run, then m
    first: np.ndarray       # (parts + 1,) first disc (body) of each run, then the body count
    dptr: np.ndarray        # (parts + 1,) run u's entries of dlist: dptr[u]:dptr[u + 1]
    dlist: np.ndarray       # contacts of earlier runs that reach run u's discs, in order


def plan(i: np.ndarray, j: np.ndarray, bodies: int, parts: int) -> Runs:
    """The pairs (i, j) of ``bodies`` bodies cut into ``parts`` runs of about equal
    contact counts at disc boundaries (some runs may be empty)."""
    m = int(i.shape[0])
    keys = i.astype(np.int64) * bodies + j
    if parts <= 1 or m == 0 or not (np.all(i < j) and np.all(keys[1:] > keys[:-1])):
        return Runs(np.array([0, m], dtype=np.int64), np.array([0, bodies], dtype=np.int64),
                    np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64))
    starts = np.flatnonzero(np.r_[True, i[1:] != i[:-1]])       # first contact of each disc
    at = np.searchsorted(starts, (np.arange(1, parts) * m) // parts)
    inner = np.where(at < starts.shape[0], starts[np.minimum(at, starts.shape[0] - 1)], m)
    cstart = np.concatenate([[0], inner, [m]]).astype(np.int64)
    first = np.concatenate([[0], np.where(inner < m, i[np.minimum(inner, m - 1)], bodies),
                            [bodies]]).astype(np.int64)
    own = np.searchsorted(cstart, np.arange(m), side="right") - 1        # run of each contact
    reach = np.searchsorted(first, j, side="right") - 1                 # run of its j
    later = np.flatnonzero(reach != own)
    order = later[np.argsort(reach[later], kind="stable")]
    dptr = np.concatenate([[0], np.cumsum(np.bincount(reach[later], minlength=parts))]).astype(np.int64)
    return Runs(cstart, first, dptr, order.astype(np.int64))
