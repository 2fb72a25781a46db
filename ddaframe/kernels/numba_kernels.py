"""The kernels of numpy_kernels compiled with numba: one pass over the contacts, the
rows E and G formed in registers from the compact geometry (normal, arms), no
temporaries (see ddaframe/kernels/__init__.py). Import fails without numba.

For contact c with n = (cs, sn) and arms a = [r_i, r_j, l_i, l_j] / l:
    E = ( cs,  sn,  0,  a0, -cs, -sn,  0,  a1)
    G = (-sn,  cs,  a2, 0,   sn, -cs,  a3, 0 )

Threads (``ddaframe.kernels.set_threads``). The per-contact and per-entry loops that only
gather or work element by element run on numba's thread pool as they are (``prange``).
The loops that add contacts into the discs' unknowns run on runs of whole discs
(``chunks.plan``): each thread adds, for the discs of its run, first the contacts of
earlier runs that reach them and then its own contacts, in contact order, which is the
order of the one-thread loop; the vector reductions of conjugate gradients sum fixed
blocks of ``BLOCK`` entries, then the blocks in order; the largest-value searches take
each run's largest, then the runs' in order. Every result is therefore bit for bit the
same for every thread count (tests/step/test_threads.py). Below the pool's thresholds
some kernels call the numpy module's form (``_numpy``): the same operations, which numpy
does faster on short arrays (docs/formulation.md §7.4).
"""
from __future__ import annotations

import math
import types

import numba
import numpy as np

from . import numpy_kernels as _numpy     # the forms of short arrays, where numpy's are faster

NAME = "numba"
_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")   # x / 0 -> inf, as numpy
_jit = numba.njit(**_OPTIONS)
_pjit = numba.njit(parallel=True, **_OPTIONS)

#: contacts, and vector entries, below which a loop runs on one thread. The pool's threads
#: fall asleep during the step's numpy passes, so every parallel region pays their wake-up
#: (tens of microseconds): measured on 2 cores, 2 threads made a 4,000-disc step (8,000
#: contacts) 5 to 30 % slower with no threshold, and broke even at 10,000 discs; the frame
#: product alone broke even at 20,000 contacts and saved 40 % at 40,000
PARALLEL_CONTACTS = 32768
PARALLEL_ENTRIES = 131072
#: entries per block of the vector reductions; at most this many, one block: the one-thread
#: sums of earlier releases, and numpy's dot below OpenBLAS's threading threshold (10,000)
BLOCK = 8192

_threads = 1
_pool_threads = 0       # the count numba's pool was last given (0: the pool is not started)


def set_threads(count: int) -> None:
    """The threads the kernels use (1 up to numba's pool size, ``numba.config.NUMBA_NUM_THREADS``).
    Numba's pool starts at the first loop that runs on it, so a scene too small for threads
    never starts it."""
    global _threads
    _threads = count


def threads() -> int:
    return _threads


def pool_size() -> int:
    return numba.config.NUMBA_NUM_THREADS


def _pool() -> bool:
    """Give numba's pool the thread count in use (starting it the first time); True."""
    global _pool_threads
    if _pool_threads != _threads:
        numba.set_num_threads(_threads)
        _pool_threads = _threads
    return True


def _parts(size: int) -> int:
    """Runs to split a loop of ``size`` items into: the thread count, or 1 when small."""
    return _threads if _threads > 1 and size >= PARALLEL_CONTACTS and _pool() else 1


def _long(n: int) -> bool:
    """Whether a vector loop of n entries (more than one block) runs on the pool."""
    return n > BLOCK and n >= PARALLEL_ENTRIES and _threads > 1 and _pool()


def _renamed(f, suffix: str):
    """A copy of f under its own name: compiled with other options, it gets its own cache
    files (numba's cache is named by the function, not by the compile options)."""
    g = types.FunctionType(f.__code__, f.__globals__, f.__name__ + suffix, f.__defaults__, f.__closure__)
    g.__qualname__ = f.__qualname__ + suffix
    return g


def _both(f):
    """(f compiled for one thread, f compiled for the pool): prange is range in the first."""
    return _jit(f), _pjit(_renamed(f, "_threads"))


@_jit
def _rows(normal, arms, c):
    cs, sn = normal[c, 0], normal[c, 1]
    a0, a1, a2, a3 = arms[c, 0], arms[c, 1], arms[c, 2], arms[c, 3]
    e = (cs, sn, 0.0, a0, -cs, -sn, 0.0, a1)
    g = (-sn, cs, a2, 0.0, sn, -cs, a3, 0.0)
    return e, g


@_jit
def _project(dofs, e, g, x, c):
    """(E . x_c, G . x_c) of contact c."""
    zn = 0.0
    zs = 0.0
    for k in range(8):
        xk = x[dofs[c, k]]
        zn += e[k] * xk
        zs += g[k] * xk
    return zn, zs


@_jit
def _is_open(C, c):
    return C[c, 0, 0] == 0.0 and C[c, 0, 1] == 0.0 and C[c, 1, 0] == 0.0 and C[c, 1, 1] == 0.0


@_jit
def _nonzero_frames(C, out):
    k = 0
    for c in range(C.shape[0]):
        if not _is_open(C, c):
            out[k] = c
            k += 1
    return k


def nonzero_frames(C: np.ndarray) -> np.ndarray:
    """Indices, in order, of the contacts whose C (m, 2, 2) is not all zero (``_is_open``:
    the contacts the products skip). One pass; not on the pool (it is one pass per round,
    against the several products it spares)."""
    out = np.empty(C.shape[0], dtype=np.int64)
    return out[:_nonzero_frames(C, out)]


def _pair_frame(position, radius, strain, length, i, j, dist, dn0, normal, arms):
    for c in numba.prange(i.shape[0]):
        a, b = i[c], j[c]
        vx = position[b, 0] - position[a, 0]
        vy = position[b, 1] - position[a, 1]
        L = np.sqrt(vx * vx + vy * vy)
        ri = radius[a] * (1.0 + strain[a])
        rj = radius[b] * (1.0 + strain[b])
        d0 = ri + rj - L
        dist[c], dn0[c] = L, d0
        normal[c, 0], normal[c, 1] = vx / L, vy / L
        arms[c, 0], arms[c, 1] = radius[a] / length, radius[b] / length
        arms[c, 2], arms[c, 3] = (ri - 0.5 * d0) / length, (rj - 0.5 * d0) / length


_pair_frame = _both(_pair_frame)


def pair_frame(position, radius, strain, length: float, i, j):
    m = i.shape[0]
    dist, dn0, normal, arms = np.empty(m), np.empty(m), np.empty((m, 2)), np.empty((m, 4))
    _pair_frame[_parts(m) > 1](position, radius, strain, length, i, j, dist, dn0, normal, arms)
    return dist, dn0, normal, arms


# The two per-step scans of the Verlet list in one pass each, with numpy's arithmetic
# (hypot, x*x + y*y then sqrt; no FMA without fastmath), so the same numbers: about 1 us
# each against 6-9 us of array passes at 400 discs.
@_jit
def _gap_below(position, radius, a, b, margin):
    """|x_b - x_a| - r_a - r_b < margin, in the numpy kernels' order of operations; the
    pairs clearly apart (squared distance above (r_a + r_b + margin)^2 by more than
    round-off) are told without the square root."""
    dx = position[b, 0] - position[a, 0]
    dy = position[b, 1] - position[a, 1]
    q = dx * dx + dy * dy
    reach = radius[a] + radius[b] + margin
    if q > reach * reach * (1.0 + 1e-9):
        return False
    return np.sqrt(q) - radius[a] - radius[b] < margin


@_jit
def _cell_pairs(position, radius, small, margin, x0, y0, h, nx, ny, capacity):
    """The small-small pairs with gap < margin, sorted by (i, j): the small discs binned
    into nx x ny cells of side h (>= the largest small search diameter), each disc i
    tested against the discs j > i of its cell and the 8 around it. The partners are
    written into ``capacity`` places; when there are more, a second pass writes them into
    as many as were counted."""
    n = position.shape[0]
    cell = np.full(n, -1, dtype=np.int64)
    count = np.zeros(nx * ny + 1, dtype=np.int64)
    for k in range(n):
        if small[k]:
            cx = min(int((position[k, 0] - x0) / h), nx - 1)
            cy = min(int((position[k, 1] - y0) / h), ny - 1)
            cell[k] = cy * nx + cx
            count[cell[k] + 1] += 1
    start = np.cumsum(count)
    fill = start[:-1].copy()
    members = np.empty(start[-1], dtype=np.int64)
    for k in range(n):                     # each cell's discs in index order
        if cell[k] >= 0:
            members[fill[cell[k]]] = k
            fill[cell[k]] += 1
    offsets = np.zeros(n + 1, dtype=np.int64)
    out = np.empty(capacity, dtype=np.int64)
    for sweep in range(2):
        w = 0
        for i in range(n):
            offsets[i] = w
            if cell[i] < 0:
                continue
            cx, cy = cell[i] % nx, cell[i] // nx
            for yy in range(max(cy - 1, 0), min(cy + 2, ny)):
                for xx in range(max(cx - 1, 0), min(cx + 2, nx)):
                    c = yy * nx + xx
                    for q in range(start[c], start[c + 1]):
                        j = members[q]
                        if j > i and _gap_below(position, radius, i, j, margin):
                            if w < out.shape[0]:
                                out[w] = j
                            w += 1
            if w <= out.shape[0]:          # insertion sort of i's few partners
                for a in range(offsets[i] + 1, w):
                    v, b = out[a], a - 1
                    while b >= offsets[i] and out[b] > v:
                        out[b + 1] = out[b]
                        b -= 1
                    out[b + 1] = v
        offsets[n] = w
        if w <= out.shape[0]:
            break
        out = np.empty(w, dtype=np.int64)  # more than the capacity: again, into as many
    i_out = np.empty(w, dtype=np.int64)
    for i in range(n):
        i_out[offsets[i]:offsets[i + 1]] = i
    return i_out, out[:w].copy()


@_jit
def _big_pairs(position, radius, big_index, margin):
    """Keys i n + j (i < j) of the pairs of a big disc with any other disc, gap < margin."""
    n = position.shape[0]
    keys = []
    for b in big_index:
        for k in range(n):
            if k != b and _gap_below(position, radius, min(b, k), max(b, k), margin):
                keys.append(min(b, k) * n + max(b, k))
    return np.array(keys, dtype=np.int64)


@_jit
def _small_bounds(position, radius, big):
    """(largest radius, x0, y0, x1, y1) of the small discs (not ``big``); NaN bounds when a
    centre or radius is not finite."""
    r, x0, y0, x1, y1 = 0.0, np.inf, np.inf, -np.inf, -np.inf
    for k in range(position.shape[0]):
        if not big[k]:
            x, y, rk = position[k, 0], position[k, 1], radius[k]
            if not (np.isfinite(x) and np.isfinite(y) and np.isfinite(rk)):
                return np.nan, np.nan, np.nan, np.nan, np.nan
            r = max(r, rk)
            x0, x1 = min(x0, x), max(x1, x)
            y0, y1 = min(y0, y), max(y1, y)
    return r, x0, y0, x1, y1


def close_pairs(position, radius, margin: float):
    n = radius.shape[0]
    big = radius > 4.0 * np.median(radius)
    big_index = np.flatnonzero(big)
    r_small, x0, y0, x1, y1 = _small_bounds(position, radius, big)
    h = 2.0 * r_small + margin                 # (as the numpy kernels' query radius)
    with np.errstate(over="ignore", invalid="ignore"):
        nx, ny = np.floor((x1 - x0) / h) + 1.0, np.floor((y1 - y0) / h) + 1.0
    # cells for scenes that fill their box; a sparse or huge box (few discs, far apart;
    # no finite search radius or centre), no small disc, or many big discs go to the k-d tree
    if (big_index.size == n or not (h > 0.0 and np.isfinite(h) and nx * ny <= 4.0 * n + 64)
            or big_index.size * n > 64 * n):
        from . import numpy_kernels
        return numpy_kernels.close_pairs(position, radius, margin)
    i, j = _cell_pairs(position, radius, ~big, float(margin), x0, y0, float(h), int(nx), int(ny),
                       4 * n)          # (a packing of equal discs has about 2 pairs a disc)
    if big_index.size:       # their pairs are not among the cells' (those are small-small)
        extra = np.unique(_big_pairs(position, radius, big_index, float(margin)))
        at = np.searchsorted(i * n + j, extra)
        i, j = np.insert(i, at, extra // n), np.insert(j, at, extra % n)
    return i, j


# The largest-value searches of a step (the search margin, the Verlet list's rebuild test,
# the health checks) run on ``parts`` runs of the discs or contacts, on the pool when large:
# each run gives its own largest (the first of equal ones, or its first NaN), and the runs'
# results are taken in order by the same rule, so the result is the one-run loop's, bit for
# bit, for every thread count (maxima are exact in any order).
@_jit
def _bounds(size, parts, u):
    return u * size // parts, (u + 1) * size // parts


@_jit
def _speed_approx(rate, radius, length, k):
    return np.sqrt(rate[k, 0] * rate[k, 0] + rate[k, 1] * rate[k, 1]) + abs(rate[k, 3]) * (radius[k] / length)


@_jit
def _first_above(value, top):
    """The running largest after value: ``not value <= top`` also takes NaN (a first pass:
    the result only sets the second pass's threshold, which a NaN turns off)."""
    return value if not value <= top else top


@_jit
def _nan_first_max(value, best):
    """(best, stop) after value: the larger, a NaN kept and ending the search (numpy's max)."""
    if value > best or value != value:
        return value, value != value
    return best, False


def _max_speed(rate, radius, length, parts):
    # as largest_move: a first pass with sqrt(x^2 + y^2) for hypot (a few ulps apart, and
    # exact in the order of the sums), hypot only within 1e-9 of the largest
    n = rate.shape[0]
    tops = np.zeros(parts)
    for u in numba.prange(parts):      # (each run's value in a local: no shared cache line)
        lo, hi = _bounds(n, parts, u)
        top = 0.0
        for k in range(lo, hi):
            top = _first_above(_speed_approx(rate, radius, length, k), top)
        tops[u] = top
    top = 0.0
    for u in range(parts):
        top = _first_above(tops[u], top)
    below = top * (1.0 - 1e-9) if top > 1e-140 and top < 1e140 else -1.0
    bests = np.zeros(parts)
    for u in numba.prange(parts):
        lo, hi = _bounds(n, parts, u)
        best = 0.0
        for k in range(lo, hi):
            if _speed_approx(rate, radius, length, k) < below:
                continue
            best, stop = _nan_first_max(np.hypot(rate[k, 0], rate[k, 1]) + abs(rate[k, 3]) * (radius[k] / length),
                                        best)
            if stop:
                break
        bests[u] = best
    best = 0.0
    for u in range(parts):
        best, stop = _nan_first_max(bests[u], best)
        if stop:
            break
    return best


_max_speed = _both(_max_speed)


def max_speed(rate, radius, length: float) -> float:
    parts = _parts(rate.shape[0])
    return _max_speed[parts > 1](rate, radius, float(length), parts)


def _largest_two_moves(position, position0, radius, radius0, parts):
    n = position.shape[0]
    firsts, seconds = np.full(parts, -np.inf), np.full(parts, -np.inf)    # the two largest so far
    for u in numba.prange(parts):
        lo, hi = _bounds(n, parts, u)
        first, second = -np.inf, -np.inf
        for k in range(lo, hi):
            dx = position[k, 0] - position0[k, 0]
            dy = position[k, 1] - position0[k, 1]
            m = np.sqrt(dx * dx + dy * dy) + abs(radius[k] - radius0[k])
            if m != m:                  # NaN: numpy's partition puts it last
                first = m
                break
            if m > first:
                second = first
                first = m
            elif m > second:
                second = m
        firsts[u], seconds[u] = first, second
    first = -np.inf
    second = -np.inf
    for u in range(parts):
        if firsts[u] != firsts[u]:
            return firsts[u]
        for m in (firsts[u], seconds[u]):
            if m > first:
                second = first
                first = m
            elif m > second:
                second = m
    return second + first


_largest_two_moves = _both(_largest_two_moves)


def largest_two_moves(position, position0, radius, radius0) -> float:
    parts = _parts(position.shape[0])
    return _largest_two_moves[parts > 1](position, position0, radius, radius0, parts)


@_jit
def _first_largest(ratio, c, best, k):
    """(c, best) after ratio k: numpy's argmax keeps the first largest, or the first NaN."""
    if best != best:
        return c, best
    if ratio > best or ratio != ratio:
        return k, ratio
    return c, best


@_jit
def _overlap_ratio(dn0, dz, i, j, radius, k):
    return (dn0[k] + dz[k, 0]) / min(radius[i[k]], radius[j[k]])


@_jit
def _run_largest_overlap(dn0, dz, i, j, radius, lo, hi):
    """(c, best, nan) of the pairs lo..hi: the first largest ratio by > (c = lo and best =
    -inf when none is above -inf) and the first NaN (-1: none). A NaN never compares >, so
    the hot loop is a plain running maximum; ``_first_largest`` in it (NaN tests of best on
    every pair, a tuple return) took 3 times as long (335 against 106 us on 79k pairs)."""
    c, best, nan = lo, -np.inf, -1
    for k in range(lo, hi):
        ratio = _overlap_ratio(dn0, dz, i, j, radius, k)
        if ratio > best:
            c, best = k, ratio
        elif ratio != ratio and nan < 0:
            nan = k
    return c, best, nan


def _largest_overlap(dn0, dz, i, j, radius, parts):
    m = dn0.shape[0]
    cs, bests = np.zeros(parts, dtype=np.int64), np.full(parts, -np.inf)
    nans = np.full(parts, -1, dtype=np.int64)
    for u in numba.prange(parts):
        lo, hi = _bounds(m, parts, u)
        cs[u], bests[u], nans[u] = _run_largest_overlap(dn0, dz, i, j, radius, lo, hi)
    c, best = 0, -np.inf
    for u in range(parts):           # in order: the first NaN, else the first largest
        if nans[u] >= 0:
            return nans[u], _overlap_ratio(dn0, dz, i, j, radius, nans[u])
        if bests[u] > best:
            c, best = cs[u], bests[u]
    return c, _overlap_ratio(dn0, dz, i, j, radius, c)


_largest_overlap = _both(_largest_overlap)


def largest_overlap(dn0, dz, i, j, radius):
    parts = _parts(dn0.shape[0])
    return _largest_overlap[parts > 1](dn0, dz, i, j, radius, parts)


@_jit
def _move_square(d, radius, k):
    return (d[k, 0] * d[k, 0] + d[k, 1] * d[k, 1]) / (radius[k] * radius[k])


def _largest_move(d, radius, parts):
    # hypot (libm's, as numpy's) is slow: a first pass finds the largest squared ratio, and
    # hypot decides among the discs within 1e-9 of it, relatively (sqrt(x^2 + y^2) and
    # hypot differ by a few ulps); non-finite squares (NaN, overflow) and squares near
    # the underflow go to hypot too
    n = d.shape[0]
    tops = np.zeros(parts)
    for u in numba.prange(parts):
        lo, hi = _bounds(n, parts, u)
        top = 0.0
        for k in range(lo, hi):
            top = _first_above(_move_square(d, radius, k), top)
        tops[u] = top
    top = 0.0
    for u in range(parts):
        top = _first_above(tops[u], top)
    below = top * (1.0 - 1e-9) if top > 1e-280 and top < np.inf else -1.0
    cs, bests = np.zeros(parts, dtype=np.int64), np.full(parts, -np.inf)
    for u in numba.prange(parts):
        lo, hi = _bounds(n, parts, u)
        c, best = lo, -np.inf
        for k in range(lo, hi):
            if not _move_square(d, radius, k) < below:
                c, best = _first_largest(np.hypot(d[k, 0], d[k, 1]) / radius[k], c, best, k)
        cs[u], bests[u] = c, best
    c, best = 0, -np.inf
    for u in range(parts):
        c, best = _first_largest(bests[u], c, best, cs[u])
    return c, np.hypot(d[c, 0], d[c, 1]) / radius[c]


_largest_move = _both(_largest_move)


def largest_move(d, radius):
    parts = _parts(d.shape[0])
    return _largest_move[parts > 1](d, radius, parts)


def _newmark_update(d, v0, a0, dt, beta, gamma, v1, a1):
    # the numpy kernels' operations in their order (no FMA: the same numbers)
    c0, c1, c2 = dt * dt * (0.5 - beta), beta * dt * dt, dt * gamma
    c3 = dt * (1.0 - gamma)
    for k in numba.prange(d.shape[0]):
        for u in range(4):
            a = d[k, u] - dt * v0[k, u]
            if beta != 0.5:
                a = a - c0 * a0[k, u]
            a = a / c1
            v = v0[k, u] + c2 * a
            if gamma != 1.0:
                v = v + c3 * a0[k, u]
            a1[k, u], v1[k, u] = a, v


_newmark_update = _both(_newmark_update)


def newmark_update(d, v0, a0, dt: float, beta: float, gamma: float):
    v1, a1 = np.empty_like(v0), np.empty_like(v0)
    _newmark_update[_long(v0.size)](d, v0, a0, float(dt), float(beta), float(gamma), v1, a1)
    return v1, a1


def _advance_discs(position, rotation, strain, d, length):
    for k in numba.prange(d.shape[0]):
        position[k, 0] += d[k, 0]
        position[k, 1] += d[k, 1]
        rotation[k] += d[k, 2] / length
        strain[k] += d[k, 3] / length


_advance_discs = _both(_advance_discs)


def advance_discs(position, rotation, strain, d, length: float) -> None:
    _advance_discs[_long(d.size)](position, rotation, strain, d, float(length))


@_jit
def _spring_points(position, rotation, strain, disc, ref, anchor, restoring, offset, w):
    for e in range(disc.shape[0]):
        k = disc[e]
        c, s = np.cos(rotation[k]), np.sin(rotation[k])
        scale = 1.0 + strain[k]
        ox, oy = ref[e, 0], ref[e, 1]
        offset[e, 0] = scale * (c * ox - s * oy)
        offset[e, 1] = scale * (s * ox + c * oy)
        if restoring[e]:
            w[e, 0] = position[k, 0] + offset[e, 0] - anchor[e, 0]
            w[e, 1] = position[k, 1] + offset[e, 1] - anchor[e, 1]
        else:
            w[e, 0] = w[e, 1] = 0.0


def spring_points(position, rotation, strain, disc, reference_offset, anchor, restoring):
    # the offsets and stretches in one pass (the same operations as numpy's, element by
    # element): ~1 us against ~8 us of small-array passes for the springs of a small scene
    m = disc.shape[0]
    offset, w = np.empty((m, 2)), np.empty((m, 2))
    _spring_points(position, rotation, strain, np.ascontiguousarray(disc, dtype=np.int64),
                   np.ascontiguousarray(reference_offset, dtype=np.float64),
                   np.ascontiguousarray(anchor, dtype=np.float64), np.ascontiguousarray(restoring),
                   offset, w)
    return offset, w


@_jit
def _spring_blocks(offset, length, kf, w0, stretch, k, f):
    for e in range(offset.shape[0]):
        dx, dy = offset[e, 0] / length, offset[e, 1] / length
        sx, sy = dx / stretch[e], dy / stretch[e]
        t0 = (1.0, 0.0, -dy, sx)        # the rows of T (eq. 1)
        t1 = (0.0, 1.0, dx, sy)
        for a in range(4):
            # the sums over T's two rows have one addition each: numpy's einsum gives the
            # same numbers (up to the sign of an exact zero)
            for b in range(4):
                k[e, a, b] = kf[e] * (t0[a] * t0[b] + t1[a] * t1[b])
            f[e, a] = -kf[e] * (t0[a] * w0[e, 0] + t1[a] * w0[e, 1])


def spring_blocks(offset, length: float, kf, w0, stretch):
    # T, T^T T and T^T w0 in one pass: ~2 us against ~12 us of array passes for the ~60
    # springs of a small scene
    m = offset.shape[0]
    k, f = np.empty((m, 4, 4)), np.empty((m, 4))
    _spring_blocks(np.ascontiguousarray(offset), float(length), np.ascontiguousarray(kf, dtype=np.float64),
                   np.ascontiguousarray(w0), np.ascontiguousarray(stretch, dtype=np.float64), k, f)
    return k, f


def _gather_pairs(dofs, x, out):
    for c in numba.prange(dofs.shape[0]):
        for k in range(8):
            out[c, k] = x[dofs[c, k]]


_gather_pairs = _both(_gather_pairs)


def gather_pairs(topology, x: np.ndarray) -> np.ndarray:
    out = np.empty((topology.count, 8))
    _gather_pairs[_parts(topology.count) > 1](topology.dofs, x, out)
    return out


@_jit
def _judge_one(closed, locked, was, old, exceeds, total, increment, history):
    """(plastic, sign, changed) of one contact (``elastic_plastic``), on bytes 0/1 and with
    no branch but selects."""
    start = (1 - was) & exceeds & (1 - locked)
    # (history: a locked contact that would slide the other way sticks instead)
    stop = was & (((1 - exceeds) | (locked & np.uint8(old * total < 0.0))) if history
                  else np.uint8(old * increment <= 0.0))
    now = closed & ((was & (1 - stop)) | start)
    s = (1.0 if total >= 0.0 else -1.0) if (now if history else start) else old
    return now, s, (now ^ was) | (now & (s != old))


def _elastic_plastic(closed, locked, old_plastic, old_sign, exceeds, total, increment, history,
                     plastic, sign, changed):
    # the flags as bytes 0/1 (views of the bool arrays), so that the loop vectorises
    for c in numba.prange(closed.shape[0]):
        plastic[c], sign[c], changed[c] = _judge_one(closed[c], locked[c], old_plastic[c], old_sign[c],
                                                     exceeds[c], total[c], increment[c], history)


_elastic_plastic = _both(_elastic_plastic)


def _friction_judge(closed, force0, tangent, dn, factor, ks, s, ds, locked, old_plastic, old_sign, history,
                    plastic, sign, changed):
    # the numpy kernels' arithmetic: fn = fn0 + kn dn where closed, limit = (c mu) max(fn, 0)
    for c in numba.prange(closed.shape[0]):
        fn = force0[c] + tangent[c] * dn[c] if closed[c] else 0.0
        limit = factor[c] * (0.0 if fn < 0.0 else fn)       # NaN stays NaN, as np.maximum
        exceeds = np.uint8(ks[c] * abs(s[c]) > limit)
        plastic[c], sign[c], changed[c] = _judge_one(closed[c], locked[c], old_plastic[c], old_sign[c],
                                                     exceeds, s[c], ds[c], history)


_friction_judge = _both(_friction_judge)


def _values(a, m: int) -> np.ndarray:
    """(m,) float64 of a number or an (m,) array, without a copy (a number: a view of stride 0)."""
    if type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (m,):
        return a
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 0:               # (np.broadcast_to's checks cost more than this kernel at 1,000)
        return np.ndarray((m,), np.float64, buffer=a.reshape(1), strides=(0,))
    return np.ascontiguousarray(np.broadcast_to(a, (m,)))


def _bytes(a, m: int) -> np.ndarray:
    """(m,) bytes 0/1 of a boolean (m,) array (a view, no copy, when contiguous) or value."""
    if not (type(a) is np.ndarray and a.dtype == np.bool_ and a.shape == (m,)):
        a = np.broadcast_to(np.asarray(a, dtype=np.bool_), (m,))
    return np.ascontiguousarray(a).view(np.uint8)


# The linear normal spring and the paper's shear law on many contacts: the numpy forms'
# operations element by element on the pool (the same bits); short arrays take numpy's
# (a call's ten arguments cost what its few passes over them do, formulation.md §7.3).
def _normal_response(kp, closed, touching, dn0, out_closed, force0, tangent):
    for c in numba.prange(closed.shape[0]):
        k = closed[c] != 0 and touching[c] == 0
        out_closed[c] = k
        force0[c] = kp[c] * dn0[c] if k else 0.0
        tangent[c] = kp[c] if k else 0.0


_normal_response = _pjit(_normal_response)


def normal_response(kp, closed, touching, dn0):
    m = closed.shape[0]
    if _parts(m) == 1:
        return _numpy.normal_response(kp, closed, touching, dn0)
    out, force0, tangent = np.empty(m, dtype=np.bool_), np.empty(m), np.empty(m)
    _normal_response(_values(kp, m), _bytes(closed, m), _bytes(False if touching is None else touching, m),
                     _values(dn0, m), out.view(np.uint8), force0, tangent)
    return out, force0, tangent


def _normal_judge(dn0, dz, distance, tolerance, locked, closed, judged_open, predicting,
                  new, opened, touching):
    count = 0
    for c in numba.prange(dn0.shape[0]):
        band = tolerance * distance[c]
        dn = dn0[c] + dz[c, 0]
        k = dn > band
        t = False
        if not predicting:
            opened[c] = not k
        else:
            t = abs(dn0[c]) <= band and dn > -band and not k and judged_open[c] == 0
            touching[c] = t
        count += 1 if t else 0
        new[c] = k or t or (locked[c] != 0 and closed[c] != 0)
    return count


_normal_judge = _pjit(_normal_judge)


def normal_judge(dn0, dz, distance, tolerance: float, locked, closed, judged_open, predicting: bool):
    m = dn0.shape[0]
    if _parts(m) == 1:
        return _numpy.normal_judge(dn0, dz, distance, tolerance, locked, closed, judged_open, predicting)
    new, opened, touching = (np.empty(m, dtype=np.bool_) for _ in range(3))
    count = _normal_judge(dn0, dz, distance, float(tolerance), _bytes(locked, m), _bytes(closed, m),
                          _bytes(judged_open, m), bool(predicting), new.view(np.uint8),
                          opened.view(np.uint8), touching.view(np.uint8))
    return (new, None if predicting else opened, touching if count else None, new != closed)


def _add_normal_frame(kp, closed, dn0, c, f):
    for e in numba.prange(closed.shape[0]):
        k = kp[e] * (1.0 if closed[e] != 0 else 0.0)
        c[e, 0, 0] += k
        f[e, 0] += -k * dn0[e]


_add_normal_frame = _pjit(_add_normal_frame)


def add_normal_frame(kp, closed, dn0, c, f) -> None:
    m = closed.shape[0]
    if _parts(m) == 1:
        return _numpy.add_normal_frame(kp, closed, dn0, c, f)
    _add_normal_frame(_values(kp, m), _bytes(closed, m), _values(dn0, m), c, f)


def _add_slip_stick_frame(ks, friction, factor, closed, slipping, sign, force0, tangent, c, f):
    for e in numba.prange(closed.shape[0]):
        cl, sl = closed[e] != 0, slipping[e] != 0
        a = (1.0 if cl and sl else 0.0) * sign[e] * factor * friction[e]
        c[e, 1, 1] += (1.0 * ks[e]) * (1.0 if cl and not sl else 0.0)
        coupling = a * tangent[e]
        c[e, 0, 1] += coupling
        c[e, 1, 0] += coupling
        f[e, 1] += -a * force0[e]


_add_slip_stick_frame = _pjit(_add_slip_stick_frame)


def add_slip_stick_frame(ks, friction, factor: float, closed, slipping, sign, force0, tangent, c, f) -> None:
    m = closed.shape[0]
    if _parts(m) == 1:
        return _numpy.add_slip_stick_frame(ks, friction, factor, closed, slipping, sign, force0, tangent, c, f)
    _add_slip_stick_frame(_values(ks, m), _values(friction, m), float(factor), _bytes(closed, m),
                          _bytes(slipping, m), _values(sign, m), _values(force0, m), _values(tangent, m), c, f)


def _normal_force(kp, closed, dn0, dz, out):
    for c in numba.prange(closed.shape[0]):
        out[c] = kp[c] * (dn0[c] + dz[c, 0]) if closed[c] != 0 else 0.0


_normal_force = _pjit(_normal_force)


def normal_force(kp, closed, dn0, dz):
    m = closed.shape[0]
    if _parts(m) == 1:
        return _numpy.normal_force(kp, closed, dn0, dz)
    out = np.empty(m)
    _normal_force(_values(kp, m), _bytes(closed, m), _values(dn0, m), dz, out)
    return out


def _friction_force(ks, factor, closed, slipping, sign, force0, tangent, dz, out):
    for c in numba.prange(closed.shape[0]):
        if closed[c] == 0:
            out[c] = 0.0
        elif slipping[c] == 0:
            out[c] = -ks[c] * dz[c, 1]
        else:
            fn = force0[c] + tangent[c] * dz[c, 0]
            out[c] = -sign[c] * (factor[c] * (0.0 if fn < 0.0 else fn))    # NaN stays NaN


_friction_force = _pjit(_friction_force)


def friction_force(ks, factor, closed, slipping, sign, force0, tangent, dz):
    m = closed.shape[0]
    if _parts(m) == 1:
        return _numpy.friction_force(ks, factor, closed, slipping, sign, force0, tangent, dz)
    out = np.empty(m)
    _friction_force(_values(ks, m), _values(factor, m), _bytes(closed, m), _bytes(slipping, m), _values(sign, m),
                    _values(force0, m), _values(tangent, m), dz, out)
    return out


def friction_judge(closed, force0, tangent, dn, factor, ks, s, ds, locked, old_plastic, old_sign,
                   history=False):
    m = closed.shape[0]
    plastic, changed = np.empty(m, dtype=np.bool_), np.empty(m, dtype=np.bool_)
    sign = np.empty(m)
    _friction_judge[_parts(m) > 1](_bytes(closed, m), _values(force0, m), _values(tangent, m), _values(dn, m),
                                   _values(factor, m), _values(ks, m), _values(s, m), _values(ds, m),
                                   _bytes(locked, m), _bytes(old_plastic, m), _values(old_sign, m),
                                   np.uint8(history), plastic.view(np.uint8), sign, changed.view(np.uint8))
    return plastic, sign, changed


def elastic_plastic(closed, locked, old_plastic, old_sign, exceeds, total, increment, history=False):
    m = closed.shape[0]
    plastic, changed = np.empty(m, dtype=np.bool_), np.empty(m, dtype=np.bool_)
    sign = np.empty(m)
    flags = [_bytes(a, m) for a in (closed, locked, old_plastic, exceeds)]
    values = [_values(a, m) for a in (old_sign, total, increment)]
    _elastic_plastic[_parts(m) > 1](flags[0], flags[1], flags[2], values[0], flags[3], values[1], values[2],
                                   np.uint8(history), plastic.view(np.uint8), sign, changed.view(np.uint8))
    return plastic, sign, changed


# The scatters, each as a pair (plain loop over contacts, threaded runs) adding one
# contribution function's 8 values per contact: on the pool, for each run u of the plan
# (chunks.py), the contacts of earlier runs that reach its discs (their j side), then its
# own contacts (their i side, and their j side where j is in the run), each in contact
# order: the additions of the plain loop, in its order. (The plain loop is kept beside the
# runs: the runs' driver on a single run is 25 % slower.)
@_jit
def _add(dofs, y, c, v, lo, hi, own):
    """y += v (an 8-tuple) at contact c's unknowns in [lo, hi): disc i's if ``own``, and
    disc j's if they are in the range."""
    if own:
        for k in range(4):
            y[dofs[c, k]] += v[k]
    d = dofs[c, 4]
    if lo <= d and d < hi:
        for k in range(4, 8):
            y[dofs[c, k]] += v[k]


@_jit
def _run_bounds(cstart, first, u):
    return 4 * first[u], 4 * first[u + 1], cstart[u], cstart[u + 1]


def _scatter_pairs(dofs, local, y, cstart, first, dptr, dlist):
    for u in numba.prange(cstart.shape[0] - 1):
        lo, hi, c0, c1 = _run_bounds(cstart, first, u)
        for q in range(dptr[u], dptr[u + 1]):
            c = dlist[q]
            v = (local[c, 0], local[c, 1], local[c, 2], local[c, 3],
                 local[c, 4], local[c, 5], local[c, 6], local[c, 7])
            _add(dofs, y, c, v, lo, hi, False)
        for c in range(c0, c1):
            v = (local[c, 0], local[c, 1], local[c, 2], local[c, 3],
                 local[c, 4], local[c, 5], local[c, 6], local[c, 7])
            _add(dofs, y, c, v, lo, hi, True)


@_jit
def _scatter_pairs_loop(dofs, local, y):
    for c in range(dofs.shape[0]):
        for k in range(8):
            y[dofs[c, k]] += local[c, k]


_scatter_pairs = _scatter_pairs_loop, _pjit(_scatter_pairs)


def _scatter(pair, topology, *args) -> None:
    """Run a scatter ``pair`` (plain loop, threaded runs) on ``args``: the plain loop on one
    thread or a small list, else the threaded runs on the topology's plan (kept on it)."""
    parts = _parts(topology.count)
    if parts == 1:
        pair[0](*args)
    else:
        pair[1](*args, *topology.chunks(parts))


def scatter_pairs(topology, local: np.ndarray) -> np.ndarray:
    y = np.zeros(4 * topology.n)
    _scatter(_scatter_pairs, topology, topology.dofs, local, y)
    return y


@_jit
def _add_blocks(data, flat, blocks):
    buf = np.zeros(data.shape[0])
    q = 0
    n_e, k = blocks.shape[0], blocks.shape[1]
    for e in range(n_e):                # in flat's order: the same sums as np.bincount
        for a in range(k):
            for b in range(k):
                for i in range(4):
                    for j in range(4):
                        buf[flat[q]] += blocks[e, a, b, i, j]
                        q += 1
    for q in range(data.shape[0]):
        data[q] += buf[q]


def add_blocks(data: np.ndarray, flat: np.ndarray, blocks: np.ndarray) -> None:
    # the numpy kernel's bincount and addition, bitwise equal, without the copy of the
    # (strided) blocks into its weights: 0.05 against 0.19 ms for the 752 contacts of the
    # stiff rockfall
    _add_blocks(data.reshape(-1), flat, blocks)


@_jit
def csc_order(major, minor, n):
    """The permutation that sorts entries by (major, minor), both in [0, n), stable, and the
    pointers (n + 1,) of ``major``: two counting sorts, least significant first, O(entries +
    n) (numpy's sort of combined keys, in the numpy kernels, costs a log factor more)."""
    m = major.shape[0]
    count = np.zeros(n + 1, dtype=np.int64)
    by_minor = np.empty(m, dtype=np.int64)
    for e in range(m):
        count[minor[e] + 1] += 1
    for j in range(n):
        count[j + 1] += count[j]
    for e in range(m):
        by_minor[count[minor[e]]] = e
        count[minor[e]] += 1
    pointers = np.zeros(n + 1, dtype=np.int64)
    for e in range(m):
        pointers[major[e] + 1] += 1
    for j in range(n):
        pointers[j + 1] += pointers[j]
    fill = pointers[:n].copy()
    order = np.empty(m, dtype=np.int64)
    for t in range(m):
        e = by_minor[t]
        order[fill[major[e]]] = e
        fill[major[e]] += 1
    return order, pointers


@_jit
def _distinct_pairs(major, minor, n):
    order, _ = csc_order(major, minor, n)
    m = major.shape[0]
    index = np.empty(m, dtype=np.int64)
    kept = np.empty(m, dtype=np.int64)
    pointers = np.zeros(n + 1, dtype=np.int64)
    k = -1
    last_major, last_minor = -1, -1
    for t in range(m):
        e = order[t]
        if major[e] != last_major or minor[e] != last_minor:
            k += 1
            kept[k] = minor[e]
            pointers[major[e] + 1] += 1
            last_major, last_minor = major[e], minor[e]
        index[e] = k
    for j in range(n):
        pointers[j + 1] += pointers[j]
    return pointers, kept[:k + 1].copy(), index


def distinct_pairs(major: np.ndarray, minor: np.ndarray, n: int):
    return _distinct_pairs(np.ascontiguousarray(major, dtype=np.int64),
                           np.ascontiguousarray(minor, dtype=np.int64), int(n))


@_jit
def _reduced_layout(row, col, inverse, size):
    rows = np.empty(16 * row.shape[0], dtype=np.int64)
    cols = np.empty(16 * row.shape[0], dtype=np.int64)
    take = np.empty(16 * row.shape[0], dtype=np.int64)
    m = 0
    for k in range(row.shape[0]):       # the entries in the data's order, as numpy's
        for a in range(4):
            r = inverse[4 * row[k] + a]
            if r < 0:
                continue
            for b in range(4):
                c = inverse[4 * col[k] + b]
                if c < 0:
                    continue
                rows[m], cols[m], take[m] = r, c, 16 * k + 4 * a + b
                m += 1
    order, indptr = csc_order(rows[:m], cols[:m], size)
    return indptr, cols[:m][order], take[:m][order]


def reduced_layout(row: np.ndarray, col: np.ndarray, inverse: np.ndarray, size: int):
    return _reduced_layout(np.ascontiguousarray(row, dtype=np.int64), np.ascontiguousarray(col, dtype=np.int64),
                           np.ascontiguousarray(inverse, dtype=np.int64), int(size))


@_jit
def _add_frame_blocks(data, flat, u, c):
    buf = np.zeros(data.shape[0])
    cu = np.empty((2, 8))
    for e in range(c.shape[0]):         # in flat's order, as _add_blocks
        if _is_open(c, e):
            continue
        for k in range(2):
            for q in range(8):
                cu[k, q] = c[e, k, 0] * u[e, 0, q] + c[e, k, 1] * u[e, 1, q]
        q0 = 64 * e
        for a in range(2):
            for b in range(2):
                for i in range(4):
                    p = 4 * a + i
                    for j in range(4):
                        r = 4 * b + j
                        buf[flat[q0]] += u[e, 0, p] * cu[0, r] + u[e, 1, p] * cu[1, r]
                        q0 += 1
    for q in range(data.shape[0]):
        data[q] += buf[q]


def add_frame_blocks(data: np.ndarray, flat: np.ndarray, u: np.ndarray, c: np.ndarray) -> None:
    # U^T C U formed and scattered in one pass, the open contacts skipped (the numpy
    # kernel's two batched products, gather and bincount: 0.23 against about 0.05 ms for
    # the stiff column's contacts)
    _add_frame_blocks(data.reshape(-1), flat, u, c)


@_jit
def _block_row_abs_sum_max(data, indptr):
    best = 0.0
    for r in range(indptr.shape[0] - 1):
        for i in range(4):
            s = 0.0
            for b in range(indptr[r], indptr[r + 1]):
                s += abs(data[b, i, 0]) + abs(data[b, i, 1]) + abs(data[b, i, 2]) + abs(data[b, i, 3])
            best = max(best, s)
    return best


def block_row_abs_sum_max(data: np.ndarray, indptr: np.ndarray) -> float:
    # positive terms summed in row order (numpy's reduceat sums in its own order: the two
    # agree to a few ulps); 0.01 against 0.2 ms on the stiff rockfall's 1,905 blocks. The
    # norm only scales the reported backward error of a direct solve.
    return _block_row_abs_sum_max(data, indptr)


@_jit
def _scatter_local(dofs, local, y):
    for e in range(dofs.shape[0]):
        for k in range(dofs.shape[1]):
            y[dofs[e, k]] += local[e, k]


def scatter_local(dofs: np.ndarray, local: np.ndarray, out: np.ndarray) -> None:
    # the same additions in the same order as np.add.at (bitwise equal), without its
    # per-call overhead: 1 us against 5-10 us for the ~100 springs of a small scene
    _scatter_local(dofs, local, out)


@_jit
def _local_product(dofs, k, x, y):
    for e in range(dofs.shape[0]):
        p = dofs.shape[1]
        for a in range(p):
            acc = 0.0
            for b in range(p):
                acc += k[e, a, b] * x[dofs[e, b]]
            y[dofs[e, a]] += acc


def local_product(dofs: np.ndarray, k: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    # one pass for gather, product and scatter: about 2 us against 25 us for the einsum
    # and scatter of the ~100 fixed springs of a small scene, called by every cg iteration
    _local_product(dofs, k, x, out)


@_jit
def _load_contribution(normal, arms, f, c):
    e, g = _rows(normal, arms, c)
    fn, fs = f[c, 0], f[c, 1]
    return (e[0] * fn + g[0] * fs, e[1] * fn + g[1] * fs, e[2] * fn + g[2] * fs, e[3] * fn + g[3] * fs,
            e[4] * fn + g[4] * fs, e[5] * fn + g[5] * fs, e[6] * fn + g[6] * fs, e[7] * fn + g[7] * fs)


def _frame_loads(dofs, normal, arms, f, y, cstart, first, dptr, dlist):
    for u in numba.prange(cstart.shape[0] - 1):
        lo, hi, c0, c1 = _run_bounds(cstart, first, u)
        for q in range(dptr[u], dptr[u + 1]):
            c = dlist[q]
            if f[c, 0] != 0.0 or f[c, 1] != 0.0:
                _add(dofs, y, c, _load_contribution(normal, arms, f, c), lo, hi, False)
        for c in range(c0, c1):
            if f[c, 0] != 0.0 or f[c, 1] != 0.0:
                _add(dofs, y, c, _load_contribution(normal, arms, f, c), lo, hi, True)


@_jit
def _frame_loads_loop(dofs, normal, arms, f, y):
    for c in range(dofs.shape[0]):
        if f[c, 0] != 0.0 or f[c, 1] != 0.0:
            v = _load_contribution(normal, arms, f, c)
            for k in range(8):
                y[dofs[c, k]] += v[k]


_frame_loads = _frame_loads_loop, _pjit(_frame_loads)


def frame_loads(topology, geom, f: np.ndarray, out: np.ndarray) -> None:
    _scatter(_frame_loads, topology, topology.dofs, geom.normal, geom.arms, f, out)


def _frame_displacements(dofs, normal, arms, x, z):
    for c in numba.prange(dofs.shape[0]):
        e, g = _rows(normal, arms, c)
        z[c, 0], z[c, 1] = _project(dofs, e, g, x, c)


_frame_displacements = _both(_frame_displacements)


def frame_displacements(topology, geom, x: np.ndarray) -> np.ndarray:
    z = np.empty((topology.count, 2))
    _frame_displacements[_parts(topology.count) > 1](topology.dofs, geom.normal, geom.arms,
                                                      x.reshape(-1), z)
    return z


@_jit
def _product_contribution(dofs, normal, arms, C, x, c):
    e, g = _rows(normal, arms, c)
    zn, zs = _project(dofs, e, g, x, c)
    wn = C[c, 0, 0] * zn + C[c, 0, 1] * zs
    ws = C[c, 1, 0] * zn + C[c, 1, 1] * zs
    return (e[0] * wn + g[0] * ws, e[1] * wn + g[1] * ws, e[2] * wn + g[2] * ws, e[3] * wn + g[3] * ws,
            e[4] * wn + g[4] * ws, e[5] * wn + g[5] * ws, e[6] * wn + g[6] * ws, e[7] * wn + g[7] * ws)


def _frame_product(dofs, normal, arms, C, x, y, cstart, first, dptr, dlist):
    for u in numba.prange(cstart.shape[0] - 1):
        lo, hi, c0, c1 = _run_bounds(cstart, first, u)
        for q in range(dptr[u], dptr[u + 1]):
            c = dlist[q]
            if not _is_open(C, c):             # an open contact: nothing to add
                _add(dofs, y, c, _product_contribution(dofs, normal, arms, C, x, c), lo, hi, False)
        for c in range(c0, c1):
            if not _is_open(C, c):
                _add(dofs, y, c, _product_contribution(dofs, normal, arms, C, x, c), lo, hi, True)


@_jit
def _frame_product_loop(dofs, normal, arms, C, x, y):
    for c in range(dofs.shape[0]):
        if not _is_open(C, c):             # an open contact: nothing to add
            v = _product_contribution(dofs, normal, arms, C, x, c)
            for k in range(8):
                y[dofs[c, k]] += v[k]


_frame_product = _frame_product_loop, _pjit(_frame_product)


def frame_product(topology, geom, C, x: np.ndarray, out: np.ndarray) -> None:
    _scatter(_frame_product, topology, topology.dofs, geom.normal, geom.arms, C, x, out)


@_jit
def _diagonal_contribution(normal, arms, C, c):
    e, g = _rows(normal, arms, c)
    cnn, cx, css = C[c, 0, 0], C[c, 0, 1] + C[c, 1, 0], C[c, 1, 1]
    return (cnn * e[0] * e[0] + cx * e[0] * g[0] + css * g[0] * g[0],
            cnn * e[1] * e[1] + cx * e[1] * g[1] + css * g[1] * g[1],
            cnn * e[2] * e[2] + cx * e[2] * g[2] + css * g[2] * g[2],
            cnn * e[3] * e[3] + cx * e[3] * g[3] + css * g[3] * g[3],
            cnn * e[4] * e[4] + cx * e[4] * g[4] + css * g[4] * g[4],
            cnn * e[5] * e[5] + cx * e[5] * g[5] + css * g[5] * g[5],
            cnn * e[6] * e[6] + cx * e[6] * g[6] + css * g[6] * g[6],
            cnn * e[7] * e[7] + cx * e[7] * g[7] + css * g[7] * g[7])


def _frame_diagonal(dofs, normal, arms, C, y, cstart, first, dptr, dlist):
    for u in numba.prange(cstart.shape[0] - 1):
        lo, hi, c0, c1 = _run_bounds(cstart, first, u)
        for q in range(dptr[u], dptr[u + 1]):
            c = dlist[q]
            if not _is_open(C, c):
                _add(dofs, y, c, _diagonal_contribution(normal, arms, C, c), lo, hi, False)
        for c in range(c0, c1):
            if not _is_open(C, c):
                _add(dofs, y, c, _diagonal_contribution(normal, arms, C, c), lo, hi, True)


@_jit
def _frame_diagonal_loop(dofs, normal, arms, C, y):
    for c in range(dofs.shape[0]):
        if not _is_open(C, c):
            v = _diagonal_contribution(normal, arms, C, c)
            for k in range(8):
                y[dofs[c, k]] += v[k]


_frame_diagonal = _frame_diagonal_loop, _pjit(_frame_diagonal)


def frame_diagonal(topology, geom, C, out: np.ndarray) -> None:
    _scatter(_frame_diagonal, topology, topology.dofs, geom.normal, geom.arms, C, out)


@_jit
def _abs_row_contribution(normal, arms, C, c):
    e, g = _rows(normal, arms, c)
    sn = 0.0
    ss = 0.0
    for k in range(8):
        sn += abs(e[k])
        ss += abs(g[k])
    wn = abs(C[c, 0, 0]) * sn + abs(C[c, 0, 1]) * ss
    ws = abs(C[c, 1, 0]) * sn + abs(C[c, 1, 1]) * ss
    return (abs(e[0]) * wn + abs(g[0]) * ws, abs(e[1]) * wn + abs(g[1]) * ws,
            abs(e[2]) * wn + abs(g[2]) * ws, abs(e[3]) * wn + abs(g[3]) * ws,
            abs(e[4]) * wn + abs(g[4]) * ws, abs(e[5]) * wn + abs(g[5]) * ws,
            abs(e[6]) * wn + abs(g[6]) * ws, abs(e[7]) * wn + abs(g[7]) * ws)


def _frame_abs_row_sums(dofs, normal, arms, C, y, cstart, first, dptr, dlist):
    for u in numba.prange(cstart.shape[0] - 1):
        lo, hi, c0, c1 = _run_bounds(cstart, first, u)
        for q in range(dptr[u], dptr[u + 1]):
            c = dlist[q]
            if not _is_open(C, c):
                _add(dofs, y, c, _abs_row_contribution(normal, arms, C, c), lo, hi, False)
        for c in range(c0, c1):
            if not _is_open(C, c):
                _add(dofs, y, c, _abs_row_contribution(normal, arms, C, c), lo, hi, True)


@_jit
def _frame_abs_row_sums_loop(dofs, normal, arms, C, y):
    for c in range(dofs.shape[0]):
        if not _is_open(C, c):
            v = _abs_row_contribution(normal, arms, C, c)
            for k in range(8):
                y[dofs[c, k]] += v[k]


_frame_abs_row_sums = _frame_abs_row_sums_loop, _pjit(_frame_abs_row_sums)


def frame_abs_row_sums(topology, geom, C, out: np.ndarray) -> None:
    _scatter(_frame_abs_row_sums, topology, topology.dofs, geom.normal, geom.arms, C, out)


# The vector loops of conjugate gradients. Up to BLOCK entries: plain loops (and numpy's
# dot), the sums of earlier releases. Longer vectors: blocks of BLOCK entries, each block
# summed by one compiled function (``_sums``: fastmath "reassoc" lets LLVM keep several
# partial sums in a vector register; no FMA), then the blocks' sums in block order. Every
# block is summed by the same machine code whichever thread (and whichever driver, one
# thread or the pool) calls it, so the results are the same for every thread count.
_sums = numba.njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc"})


def _cg_update_range(x, r, p, q, inv_diag, alpha):
    rr = 0.0
    rz = 0.0
    for k in range(x.shape[0]):
        x[k] += alpha * p[k]
        rk = r[k] - alpha * q[k]
        r[k] = rk
        rr += rk * rk
        rz += rk * inv_diag[k] * rk
    return rr, rz


#: one vector in entry order; one block of a long vector (its sums vectorised)
_cg_update_loop, _cg_update_part = _jit(_cg_update_range), _sums(_renamed(_cg_update_range, "_block"))


def _cg_update_blocks(x, r, p, q, inv_diag, alpha, partial):
    n = x.shape[0]
    for b in numba.prange(partial.shape[0]):
        lo, hi = b * BLOCK, min((b + 1) * BLOCK, n)
        partial[b, 0], partial[b, 1] = _cg_update_part(x[lo:hi], r[lo:hi], p[lo:hi], q[lo:hi],
                                                       inv_diag[lo:hi], alpha)
    total_rr = partial[0, 0]
    total_rz = partial[0, 1]
    for b in range(1, partial.shape[0]):
        total_rr += partial[b, 0]
        total_rz += partial[b, 1]
    return total_rr, total_rz


_cg_update_blocks = _both(_cg_update_blocks)


def _blocks(n: int) -> int:
    return -(-n // BLOCK)


def cg_update(x, r, p, q, inv_diag, alpha: float) -> tuple[float, float]:
    n = x.shape[0]
    if n <= BLOCK:
        return _cg_update_loop(x, r, p, q, inv_diag, alpha)
    return _cg_update_blocks[_long(n)](x, r, p, q, inv_diag, alpha, np.empty((_blocks(n), 2)))


def _cg_direction(p, r, inv_diag, beta):
    for k in numba.prange(p.shape[0]):
        p[k] = inv_diag[k] * r[k] + beta * p[k]


_cg_direction = _both(_cg_direction)


def cg_direction(p, r, inv_diag, beta: float) -> None:
    _cg_direction[_long(p.shape[0])](p, r, inv_diag, beta)


@_pjit
def _diagonal_product_blocks(d, x, y):
    for k in numba.prange(x.shape[0]):
        y[k] = d[k] * x[k]


def _elementwise(kernel, short, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A new vector of a binary operation entry by entry: numpy's ``short`` on a short
    vector, the pool's ``kernel(a, b, out)`` on a long one (the same bits)."""
    if not _long(a.shape[0]):
        return short(a, b)
    out = np.empty_like(a)
    kernel(a, b, out)
    return out


def diagonal_product(d: np.ndarray, x: np.ndarray) -> np.ndarray:
    return _elementwise(_diagonal_product_blocks, np.multiply, d, x)


@_sums
def _sum_products(a, b):
    s = 0.0
    for k in range(a.shape[0]):
        s += a[k] * b[k]
    return s


@_jit
def _in_block_order(partial):
    """The blocks' sums added in block order (the reductions' last pass, on one thread)."""
    total = partial[0]
    for u in range(1, partial.shape[0]):
        total += partial[u]
    return total


def _dot_blocks(a, b, partial):
    n = a.shape[0]
    for u in numba.prange(partial.shape[0]):
        lo, hi = u * BLOCK, min((u + 1) * BLOCK, n)
        partial[u] = _sum_products(a[lo:hi], b[lo:hi])
    return _in_block_order(partial)


_dot_blocks = _both(_dot_blocks)


def dot(a: np.ndarray, b: np.ndarray) -> float:
    """a . b: numpy's (one thread) up to BLOCK entries, else block sums (the same for every
    thread count, where OpenBLAS's threaded dot is not)."""
    n = a.shape[0]
    if n <= BLOCK:
        return float(a @ b)
    return _dot_blocks[_long(n)](a, b, np.empty(_blocks(n)))


@_sums
def _sum_values(a):
    s = 0.0
    for k in range(a.shape[0]):
        s += a[k]
    return s


def _total_blocks(a, partial):
    n = a.shape[0]
    for u in numba.prange(partial.shape[0]):
        partial[u] = _sum_values(a[u * BLOCK:min((u + 1) * BLOCK, n)])
    return _in_block_order(partial)


_total_blocks = _both(_total_blocks)


def total(x: np.ndarray) -> float:
    """The sum of x's entries: numpy's up to BLOCK entries, else block sums (the same for
    every thread count, as ``dot``)."""
    if type(x) is not np.ndarray or x.size <= BLOCK or x.dtype != np.float64:
        return _numpy.total(x)
    n = x.size
    return float(_total_blocks[_long(n)](np.ascontiguousarray(x).reshape(-1), np.empty(_blocks(n))))


@_sums
def _gravity_terms(mass, position, position0, g0, g1):
    s = 0.0
    for k in range(mass.shape[0]):
        s += mass[k] * ((position[k, 0] - position0[k, 0]) * g0 + (position[k, 1] - position0[k, 1]) * g1)
    return s


def _gravity_blocks(mass, position, position0, g0, g1, partial):
    n = mass.shape[0]
    for u in numba.prange(partial.shape[0]):
        lo, hi = u * BLOCK, min((u + 1) * BLOCK, n)
        partial[u] = _gravity_terms(mass[lo:hi], position[lo:hi], position0[lo:hi], g0, g1)
    return _in_block_order(partial)


_gravity_blocks = _both(_gravity_blocks)


def gravity_energy(mass, position, position0, g) -> float:
    """numpy's up to BLOCK discs, else one pass of block sums (the same for every thread
    count)."""
    n = mass.shape[0]
    if n <= BLOCK or mass.dtype != np.float64 or position.shape[1:] != (2,):
        return _numpy.gravity_energy(mass, position, position0, g)
    return -float(_gravity_blocks[_long(n)](mass, np.ascontiguousarray(position), np.ascontiguousarray(position0),
                                            float(g[0]), float(g[1]), np.empty(_blocks(n))))


_cg_direction_loop = _cg_direction[0]


@_pjit
def _predicted_increments(rate, accel, dt, half_dt2, out):
    for k in numba.prange(rate.shape[0]):
        for a in range(4):
            out[k, a] = dt * rate[k, a] + half_dt2 * accel[k, a]


def predicted_increments(rate, accel, dt: float):
    if not _long(rate.size) or rate.shape[1:] != (4,):
        return _numpy.predicted_increments(rate, accel, dt)
    out = np.empty_like(rate)
    _predicted_increments(rate, accel, float(dt), 0.5 * dt * dt, out)
    return out


@_pjit
def _inertia_loads(mass, rate, accel, c_rate, c_accel, with_accel, out):
    for k in numba.prange(mass.shape[0]):
        for a in range(4):
            f = mass[k, a] * rate[k, a] * c_rate
            if with_accel:
                f = f + mass[k, a] * accel[k, a] * c_accel
            out[k, a] = f


def inertia_loads(mass, rate, accel, c_rate: float, c_accel: float | None):
    if not _long(rate.size) or rate.shape[1:] != (4,):
        return _numpy.inertia_loads(mass, rate, accel, c_rate, c_accel)
    out = np.empty_like(rate)
    _inertia_loads(mass, rate, accel, float(c_rate), 0.0 if c_accel is None else float(c_accel),
                   c_accel is not None, out)
    return out


@_pjit
def _kinetic_terms(mass, rate, out):
    for k in numba.prange(mass.shape[0]):
        for a in range(4):
            out[k, a] = mass[k, a] * (rate[k, a] * rate[k, a])


def kinetic_terms(mass, rate):
    if not _long(rate.size) or rate.shape[1:] != (4,):
        return _numpy.kinetic_terms(mass, rate)
    out = np.empty_like(rate)
    _kinetic_terms(mass, rate, out)
    return out


@_pjit
def _fill(x, value):
    for k in numba.prange(x.shape[0]):
        x[k] = value


def zeros(shape) -> np.ndarray:
    if not _long(math.prod(shape)):
        return np.zeros(shape)
    out = np.empty(shape)
    _fill(out.reshape(-1), 0.0)
    return out


@_pjit
def _copy(x, out):
    for k in numba.prange(x.shape[0]):
        out[k] = x[k]


def copy(x: np.ndarray) -> np.ndarray:
    if not _long(x.size) or x.dtype != np.float64 or not x.flags.c_contiguous:
        return x.copy()
    out = np.empty_like(x)
    _copy(x.reshape(-1), out.reshape(-1))
    return out


@_pjit
def _add_into(target, values):
    for k in numba.prange(target.shape[0]):
        target[k] += values[k]


def add_into(target: np.ndarray, values: np.ndarray) -> None:
    if (not _long(target.size) or target.dtype != np.float64 or values.dtype != np.float64
            or not (target.flags.c_contiguous and values.flags.c_contiguous)):
        return _numpy.add_into(target, values)
    _add_into(target.reshape(-1), values.reshape(-1))


def assign(target: np.ndarray, value) -> None:
    if (not _long(target.size) or type(value) is not np.ndarray or value.shape != target.shape
            or value.dtype != target.dtype or target.dtype != np.float64
            or not (target.flags.c_contiguous and value.flags.c_contiguous)):
        return _numpy.assign(target, value)
    _copy(value.reshape(-1), target.reshape(-1))


@_pjit
def _count_changes(flips, changed):
    for c in numba.prange(flips.shape[0]):
        flips[c] += changed[c]


def count_changes(flips: np.ndarray, changed: np.ndarray) -> None:
    if not _long(flips.shape[0]) or flips.dtype != np.int64:
        return _numpy.count_changes(flips, changed)
    _count_changes(flips, _bytes(changed, flips.shape[0]))


@_pjit
def _at_least(counts, k, out):
    for c in numba.prange(counts.shape[0]):
        out[c] = counts[c] >= k


def at_least(counts: np.ndarray, k: int) -> np.ndarray:
    if not _long(counts.shape[0]) or counts.dtype != np.int64:
        return _numpy.at_least(counts, k)
    out = np.empty(counts.shape[0], dtype=np.bool_)
    _at_least(counts, int(k), out.view(np.uint8))
    return out


# The largest entry of a long vector, as numpy's maximum gives it: eight running maxima per
# run (a maximum is exact in any order, and eight break the loop's chain of dependent
# comparisons), the runs' in order; a NaN is counted apart and returned as numpy would.
@_jit
def _run_largest(v, w, lo, hi, quotient):
    m0 = m1 = m2 = m3 = m4 = m5 = m6 = m7 = -np.inf
    nan = 0
    k = lo
    while k + 8 <= hi:
        if quotient:
            a0, a1, a2, a3 = v[k] / w[k], v[k + 1] / w[k + 1], v[k + 2] / w[k + 2], v[k + 3] / w[k + 3]
            a4, a5, a6, a7 = v[k + 4] / w[k + 4], v[k + 5] / w[k + 5], v[k + 6] / w[k + 6], v[k + 7] / w[k + 7]
        else:
            a0, a1, a2, a3 = abs(v[k]), abs(v[k + 1]), abs(v[k + 2]), abs(v[k + 3])
            a4, a5, a6, a7 = abs(v[k + 4]), abs(v[k + 5]), abs(v[k + 6]), abs(v[k + 7])
        nan += ((a0 != a0) + (a1 != a1) + (a2 != a2) + (a3 != a3) + (a4 != a4) + (a5 != a5)
                + (a6 != a6) + (a7 != a7))
        m0 = a0 if a0 > m0 else m0
        m1 = a1 if a1 > m1 else m1
        m2 = a2 if a2 > m2 else m2
        m3 = a3 if a3 > m3 else m3
        m4 = a4 if a4 > m4 else m4
        m5 = a5 if a5 > m5 else m5
        m6 = a6 if a6 > m6 else m6
        m7 = a7 if a7 > m7 else m7
        k += 8
    while k < hi:
        a0 = v[k] / w[k] if quotient else abs(v[k])
        nan += a0 != a0
        m0 = a0 if a0 > m0 else m0
        k += 1
    for m in (m1, m2, m3, m4, m5, m6, m7):
        m0 = m if m > m0 else m0
    return np.nan if nan else m0


@_pjit
def _largest(v, w, initial, quotient, parts):
    n = v.shape[0]
    ms = np.empty(parts)
    for u in numba.prange(parts):
        lo, hi = _bounds(n, parts, u)
        ms[u] = _run_largest(v, w, lo, hi, quotient)
    best = initial
    for u in range(parts):
        if ms[u] != ms[u]:
            return ms[u]
        best = ms[u] if ms[u] > best else best
    return best


def largest_abs(v: np.ndarray) -> float:
    if not _long(v.shape[0]) or v.ndim != 1 or v.dtype != np.float64:
        return _numpy.largest_abs(v)
    return float(_largest(v, v, 0.0, False, _threads))


def largest_quotient(a: np.ndarray, b: np.ndarray, initial: float) -> float:
    if not _long(a.shape[0]) or a.ndim != 1 or a.dtype != np.float64 or b.dtype != np.float64:
        return _numpy.largest_quotient(a, b, initial)
    return float(_largest(a, b, float(initial), True, _threads))


@_pjit
def _penetrating(dn0, distance, tolerance, out):
    for c in numba.prange(dn0.shape[0]):
        out[c] = dn0[c] > tolerance * distance[c]


def penetrating(dn0: np.ndarray, distance: np.ndarray, tolerance: float) -> np.ndarray:
    if _parts(dn0.shape[0]) == 1:
        return _numpy.penetrating(dn0, distance, tolerance)
    out = np.empty(dn0.shape[0], dtype=np.bool_)
    _penetrating(dn0, distance, float(tolerance), out.view(np.uint8))
    return out


@_pjit
def _spring_energy(force, stiffness, out):
    for c in numba.prange(force.shape[0]):
        out[c] = 0.5 * force[c] * force[c] / stiffness[c]


def spring_energy(force: np.ndarray, stiffness) -> np.ndarray:
    m = force.shape[0]
    if _parts(m) == 1:
        return _numpy.spring_energy(force, stiffness)
    out = np.empty(m)
    _spring_energy(force, _values(stiffness, m), out)
    return out


@_pjit
def _strain_loads(modulus, strain, length, out):
    for k in numba.prange(modulus.shape[0]):
        out[k, 0] = out[k, 1] = out[k, 2] = 0.0
        out[k, 3] = -2.0 * modulus[k] * strain[k] / length


def strain_loads(modulus: np.ndarray, strain: np.ndarray, length: float) -> np.ndarray:
    if not _long(4 * modulus.shape[0]):
        return _numpy.strain_loads(modulus, strain, length)
    out = np.empty((modulus.shape[0], 4))
    _strain_loads(modulus, strain, float(length), out)
    return out


@_pjit
def _count_non_finite(x):
    bad = 0
    for k in numba.prange(x.shape[0]):
        bad += 0 if np.isfinite(x[k]) else 1
    return bad


def all_finite(x) -> bool:
    if not _long(x.size):
        return _numpy.all_finite(x)
    return _count_non_finite(np.ascontiguousarray(x).reshape(-1)) == 0


# The solvers' element-wise passes of a long vector, on the pool (each entry's operation
# alone: numpy's bits, which shorter vectors keep; their largest entries: ``_largest``).
@_pjit
def _difference(a, b, out):
    for k in numba.prange(a.shape[0]):
        out[k] = a[k] - b[k]


def difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _elementwise(_difference, np.subtract, a, b)


@_pjit
def _positive_inverse(d, out):
    bad = 0
    for k in numba.prange(d.shape[0]):
        bad += 0 if d[k] > 0.0 and d[k] < np.inf else 1
        out[k] = 1.0 / d[k]
    return bad == 0


def positive_inverse(d: np.ndarray) -> np.ndarray | None:
    if not _long(d.shape[0]):
        return _numpy.positive_inverse(d)
    out = np.empty_like(d)
    return out if _positive_inverse(d, out) else None


# Conjugate gradients of a small system in one call. Up to BLOCK unknowns (and so fewer
# contacts than PARALLEL_CONTACTS) every piece of ``solvers.pcg`` runs on one thread: the
# product K x of ``system.StepSystem.matvec`` (the diagonal terms, the contact-frame laws,
# the local blocks), numpy's dot (BLAS ddot; numba's np.dot calls it too) and the fused
# vector loops; of a reduced system (``constraints.ReducedSystem``), the same on the free
# unknowns. Here the same compiled pieces are called in the same order from one
# compiled loop, so x, the iterations and the residual are bit for bit pcg's
# (tests/step/test_kernels.py), without pcg's ~10 Python calls per iteration.
@_jit
def _small_product(kdiag, fdofs, normal, arms, C, ldofs, lk, x, y):
    for k in range(x.shape[0]):
        y[k] = kdiag[k] * x[k]
    _frame_product_loop(fdofs, normal, arms, C, x, y)
    for i in range(len(ldofs)):
        _local_product(ldofs[i], lk[i], x, y)


@_jit
def _free_product(kdiag, fdofs, normal, arms, C, ldofs, lk, reduced, free, x, y, full_x, full_y):
    """y = K x of the free unknowns (``constraints.ReducedSystem.matvec``): x into the
    free entries of a zero vector of every unknown, K of it, its free entries. Not
    ``reduced``: no constraint, x and y are every unknown (``free`` unused). A reduced
    system may have no free unknown at all (every unknown prescribed): x and y are empty
    then, and an empty ``free`` must not be read as "no constraint" (K of every unknown
    was written into an empty y: a heap corruption)."""
    if not reduced:
        _small_product(kdiag, fdofs, normal, arms, C, ldofs, lk, x, y)
        return
    full_x[:] = 0.0
    for k in range(free.shape[0]):
        full_x[free[k]] = x[k]
    _small_product(kdiag, fdofs, normal, arms, C, ldofs, lk, full_x, full_y)
    for k in range(free.shape[0]):
        y[k] = full_y[free[k]]


@_jit
def _largest_abs(v):
    """np.abs(v).max(initial=0.0), NaN propagated as numpy does (one run of ``_largest``)."""
    m = _run_largest(v, v, 0, v.shape[0], False)
    return m if m != m or m > 0.0 else 0.0


@_jit
def _small_pcg(kdiag, fdofs, normal, arms, C, ldofs, lk, labs, reduced, free, b, x0, inv_diag, tolerance,
               max_iterations):
    n = b.shape[0]
    full_x, full_y = np.empty(kdiag.shape[0]), np.empty(kdiag.shape[0])
    x = x0.copy()
    q = np.empty(n)
    _free_product(kdiag, fdofs, normal, arms, C, ldofs, lk, reduced, free, x, q, full_x, full_y)
    r = b - q
    bb = np.dot(b, b)
    goal = tolerance * tolerance * bb
    its, ok = 0, np.dot(r, r) <= goal
    if not ok:
        p = inv_diag * r
        rz = np.dot(r, p)
        its = max_iterations
        for it in range(1, max_iterations + 1):
            _free_product(kdiag, fdofs, normal, arms, C, ldofs, lk, reduced, free, p, q, full_x, full_y)
            pq = np.dot(p, q)
            if not pq > 0.0:
                its = it
                break
            rr, rz_new = _cg_update_loop(x, r, p, q, inv_diag, rz / pq)
            if rr <= goal:
                its, ok = it, True
                break
            _cg_direction_loop(p, r, inv_diag, rz_new / rz)
            rz = rz_new
    residual = np.empty(n)          # the true residual K x - b
    _free_product(kdiag, fdofs, normal, arms, C, ldofs, lk, reduced, free, x, residual, full_x, full_y)
    for k in range(n):
        residual[k] -= b[k]
    # what solvers._measure needs: the norms, the largest entries, the bound of ||K||_inf
    # (``StepSystem.norm_inf_bound``: |kdiag|, the frame's and the local blocks' row sums)
    rows = np.abs(kdiag)
    _frame_abs_row_sums_loop(fdofs, normal, arms, C, rows)
    for i in range(len(ldofs)):
        _scatter_local(ldofs[i], labs[i], rows)
    finite = True
    for k in range(n):
        if not np.isfinite(x[k]):
            finite = False
            break
    return x, its, ok, residual, (np.dot(residual, residual), bb, _largest_abs(x), _largest_abs(b),
                                  _largest_abs(residual), _largest_abs(rows), finite)


_NO_FREE = np.zeros(0, dtype=np.int64)      # (unused where not reduced)


def small_pcg(operator, b, x0, inv_diag, tolerance: float, max_iterations: int, free=None):
    """``solvers.pcg`` on the system whose pieces ``operator()`` gives
    (``StepSystem.kernel_operator``: kdiag, the frame's dofs, normal, arms and C, the local
    blocks' dofs, K and absolute row sums; None without them; called only for a small system),
    with its true residual r = K x - b: (x, iterations, converged, r, (r.r, b.b, max |x|,
    max |b|, max |r|, the system's ``norm_inf_bound``, x finite)); ``free``: the unknowns
    solved for, the others held at 0 (a ``ReducedSystem``; None: all). None when the
    system is too large for one block (then pcg runs)."""
    if b.shape[0] > BLOCK:
        return None
    pieces = operator()
    if pieces is None or pieces[0].shape[0] >= PARALLEL_ENTRIES or pieces[1].shape[0] >= PARALLEL_CONTACTS:
        return None
    return _small_pcg(*pieces, free is not None, _NO_FREE if free is None else free, b, x0, inv_diag,
                      tolerance, max_iterations)
