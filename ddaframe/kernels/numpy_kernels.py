"""Reference kernels in plain numpy (see ddaframe/kernels/__init__.py).

Shapes: n discs, m contacts; ``topology`` a contact.topology.PairTopology (``dofs`` (m, 8)
the global unknowns of each pair, ``scatter`` the sparse sum into them), ``geom`` a
contact.geometry.ContactGeometry (its rows ``U`` (m, 2, 8) = [E; G]), ``C`` (m, 2, 2) the
contact-frame stiffness, vectors flat (4n,).
"""
from __future__ import annotations

import numpy as np

NAME = "numpy"


def pair_frame(position, radius, strain, length: float, i, j):
    """Contact geometry of pairs (i, j) (formulas in ddaframe/contact/geometry.py):
    (distance (m,), dn0 (m,), normal (m, 2), arms (m, 4) = [r_i, r_j, l_i, l_j] / l)."""
    vec = position[j] - position[i]
    dist = np.sqrt(vec[:, 0] ** 2 + vec[:, 1] ** 2)
    ri, rj = radius[i] * (1.0 + strain[i]), radius[j] * (1.0 + strain[j])
    dn0 = ri + rj - dist
    arms = np.stack([radius[i], radius[j], ri - 0.5 * dn0, rj - 0.5 * dn0], axis=1) / length
    with np.errstate(invalid="ignore", divide="ignore"):    # coincident centres: no normal
        normal = vec / dist[:, None]                       # (NaN; refused as an overlap)
    return dist, dn0, normal, arms


def close_pairs(position, radius, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i, j), i < j, with gap = |x_j - x_i| - r_i - r_j < margin, sorted by (i, j),
    of n >= 2 discs; two int64 arrays. One query on a k-d tree over the centres, with the
    search radius of the typical disc; discs more than 4 times the median radius (the
    "big" ones) are queried separately with their own radius, so that one big disc does
    not inflate the search radius of all others."""
    from scipy.spatial import cKDTree      # (here: importing this module, as the compiled
    #                                        kernels do for their short arrays, does not load it)
    n = radius.shape[0]
    empty = np.zeros(0, dtype=np.int64)
    tree = cKDTree(position, balanced_tree=False, compact_nodes=False)   # faster to build here
    big = radius > 4.0 * np.median(radius)
    r_small = radius[~big].max() if np.any(~big) else 0.0
    pairs = tree.query_pairs(2.0 * r_small + margin, output_type="ndarray").astype(np.int64).reshape(-1, 2)
    if np.any(big):
        bi = np.flatnonzero(big)
        lists = tree.query_ball_point(position[bi], radius[bi] + radius.max() + margin)
        counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        others = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists]) if counts.sum() else empty
        owners = np.repeat(bi, counts)
        extra = np.stack([np.minimum(owners, others), np.maximum(owners, others)], axis=1)
        pairs = np.concatenate([pairs, extra[owners != others]])
    if pairs.size == 0:
        return empty, empty
    keys = np.sort(pairs[:, 0] * n + pairs[:, 1])      # sorted by (i, j) ...
    if keys.size > 1:
        keys = keys[np.concatenate([[True], keys[1:] != keys[:-1]])]   # ... duplicates removed
    i, j = keys // n, keys % n
    gap = np.linalg.norm(position[j] - position[i], axis=1) - radius[i] - radius[j]
    keep = gap < margin
    return i[keep], j[keep]


def max_speed(rate, radius, length: float) -> float:
    """Largest |(V1, V2)| + |V4| r / l over the discs (0 for none; NaN if any is NaN):
    a bound of how fast any disc's surface moves (the search margin of a step)."""
    speed = np.hypot(rate[:, 0], rate[:, 1]) + np.abs(rate[:, 3]) * (radius / length)
    return float(speed.max(initial=0.0))


def largest_two_moves(position, position0, radius, radius0) -> float:
    """Sum of the two largest |x - x0| + |r - r0| over the discs (at least two discs)."""
    dx = position - position0
    moved = np.sqrt(dx[:, 0] ** 2 + dx[:, 1] ** 2) + np.abs(radius - radius0)
    return float(np.sum(np.partition(moved, moved.shape[0] - 2)[-2:]))


def largest_overlap(dn0, dz, i, j, radius) -> tuple[int, float]:
    """(c, ratio) of the pair c with the largest (dn0 + dz[:, 0]) / min(radius[i], radius[j])
    (the first of equal ones; the first NaN, if any, as numpy's argmax); at least one pair."""
    ratio = (dn0 + dz[:, 0]) / np.minimum(radius[i], radius[j])
    c = int(np.argmax(ratio))
    return c, float(ratio[c])


def largest_move(d, radius) -> tuple[int, float]:
    """(k, ratio) of the disc k with the largest |(d_k1, d_k2)| / radius_k (as
    ``largest_overlap``); at least one disc."""
    ratio = np.hypot(d[:, 0], d[:, 1]) / radius
    k = int(np.argmax(ratio))
    return k, float(ratio[k])


def newmark_update(d, v0, a0, dt: float, beta: float, gamma: float):
    """(v1, a1) of Newmark's scheme from the step's increments d and the start v0, a0 (all
    (n, 4)): a1 = (d - dt v0 - dt^2 (1/2 - beta) a0) / (beta dt^2), v1 = v0 + dt (gamma a1
    + (1 - gamma) a0); the a0 terms are not formed where their coefficient is 0."""
    a1 = d - dt * v0
    if beta != 0.5:                            # shi: beta = 1/2, gamma = 1 drop these terms
        a1 -= dt * dt * (0.5 - beta) * a0
    a1 /= beta * dt * dt
    v1 = v0 + (dt * gamma) * a1
    if gamma != 1.0:
        v1 += (dt * (1.0 - gamma)) * a0
    return v1, a1


def advance_discs(position, rotation, strain, d, length: float) -> None:
    """In place: position += d[:, :2], rotation += d[:, 2] / l, strain += d[:, 3] / l."""
    position += d[:, :2]
    rotation += d[:, 2] / length
    strain += d[:, 3] / length


def spring_points(position, rotation, strain, disc, reference_offset, anchor, restoring):
    """Fixed springs' points on discs ``disc`` (k,) at ``reference_offset`` (k, 2): their
    current offsets (1 + eps) R(phi) reference_offset (``DiscState.attached_offset``) and
    stretches w0 = p - anchor (0 where not ``restoring``), both (k, 2)."""
    from ..state import point_offsets
    offset = point_offsets(rotation, strain, disc, reference_offset)
    w = position[disc] + offset - anchor
    return offset, np.where(restoring[:, None], w, 0.0)


def spring_blocks(offset, length: float, kf, w0, stretch):
    """Fixed springs at points of current offsets (k, 2) from their discs' centres, of
    stiffness kf (k,) and stretch w0 (k, 2), on discs of 1 + eps ``stretch`` (k,):
    K = kf T^T T (k, 4, 4), F = -kf T^T w0 (k, 4) with T (k, 2, 4) of eq. (1)
    (``state.displacement_matrix``)."""
    from ..state import displacement_matrix
    t = displacement_matrix(offset, length, stretch)
    k = kf[:, None, None] * np.einsum("kai,kaj->kij", t, t)
    f = -kf[:, None] * np.einsum("kai,ka->ki", t, w0)
    return k, f


def gather_pairs(topology, x: np.ndarray) -> np.ndarray:
    """(m, 8) values of the flat (4n,) x at each pair's unknowns."""
    return x[topology.dofs]


def elastic_plastic(closed, locked, old_plastic, old_sign, exceeds, total, increment, history=False):
    """(plastic, sign, changed) of an elastic-plastic spring's trial judgement, per contact
    (``ddaframe.terms.contact_terms.elastic_plastic_judge``): elastic -> plastic where it
    ``exceeds`` its cap and is not ``locked``, sign that of ``total``; plastic only where
    ``closed``. Plastic -> elastic: without ``history`` (the spring acts on the step's
    increment only) where the increment reverses the sliding, ``old_sign * increment <= 0``;
    with ``history`` (``total`` = the kept displacement + the increment) where the trial
    spring is back within its cap (not ``exceeds``), and a plastic spring takes the sign of
    ``total`` (the return mapping); a ``locked`` one that would slide the other way sticks
    instead (the lock allows only moves to the more constrained state)."""
    start = ~old_plastic & exceeds & ~locked
    if history:     # (a locked contact that would slide the other way sticks instead)
        stop = old_plastic & (~exceeds | (locked & (old_sign * total < 0.0)))
    else:
        stop = old_plastic & (old_sign * increment <= 0.0)
    plastic = closed & ((old_plastic & ~stop) | start)
    signed = plastic if history else start
    sign = np.where(signed, np.where(total >= 0.0, 1.0, -1.0), old_sign)
    return plastic, sign, (plastic != old_plastic) | (plastic & (sign != old_sign))


def friction_judge(closed, force0, tangent, dn, factor, ks, s, ds, locked, old_plastic, old_sign,
                   history=False):
    """``elastic_plastic`` of a friction spring ks on s, capped at factor max(fn, 0) with the
    normal law's linearised fn = force0 + tangent dn on ``closed`` contacts (zero on the
    others); ds the step's shear increment (``ShearLaw.judge``). factor, ks: numbers or (m,)."""
    fn = np.where(closed, force0 + tangent * dn, 0.0)
    exceeds = ks * np.abs(s) > factor * np.maximum(fn, 0.0)
    return elastic_plastic(closed, locked, old_plastic, old_sign, exceeds, s, ds, history)


def normal_response(kp, closed, touching, dn0):
    """The linear normal spring's response (``NormalContact.response``): (closed, force0,
    tangent) with closed those of the state less ``touching`` (None: none), force0 = kp dn0
    and tangent = kp on them, 0 elsewhere; kp a number or (m,). New arrays."""
    closed = closed.copy()
    if touching is not None:
        closed &= ~touching
    return closed, np.where(closed, kp * dn0, 0.0), np.where(closed, kp, 0.0)


def normal_judge(dn0, dz, distance, tolerance: float, locked, closed, judged_open, predicting: bool):
    """The open-close judgement of a normal spring (``NormalContact.judge``) on the trial
    increments' (dn - dn0, ds) ``dz`` (m, 2): closed where dn = dn0 + dz[:, 0] > tolerance
    L (L = ``distance``), or where ``locked`` and ``closed`` already. When ``predicting``
    (the first trial), also closed where touching: |dn0| <= band and dn > -band, open by
    that test and not ``judged_open`` on the last solve (a bool (m,)). Returns (new
    closed, its open-by-the-test flags (None when predicting), the touching contacts (None
    unless predicting and some), changed)."""
    band = tolerance * distance
    dn = dn0 + dz[:, 0]
    new = dn > band
    opened, touching = None, None
    if not predicting:
        opened = ~new
    else:
        touch = (np.abs(dn0) <= band) & (dn > -band) & ~new & ~judged_open
        if touch.any():
            touching = touch
            new = new | touch
    new |= locked & closed
    return new, opened, touching, new != closed


def add_normal_frame(kp, closed, dn0, c, f) -> None:
    """c (m, 2, 2), f (m, 2) += the linear normal spring of the ``closed`` contacts in the
    contact frame (``NormalContact.add_frame_blocks``): C_nn += kp, f_n += -kp dn0."""
    k = kp * closed
    c[:, 0, 0] += k
    f[:, 0] += -k * dn0


def add_slip_stick_frame(ks, friction, factor: float, closed, slipping, sign, force0, tangent, c, f) -> None:
    """c (m, 2, 2), f (m, 2) += the paper's shear law in the contact frame
    (``ShearContact.add_frame_blocks``): the stick spring C_ss += ks where closed and not
    slipping; where slipping, with a = sign factor mu, C_ns = C_sn += a tangent and
    f_s += -a force0 (force0, tangent: the normal response)."""
    a = (closed & slipping) * sign * factor * friction
    c[:, 1, 1] += (1.0 * ks) * (closed & ~slipping)
    coupling = a * tangent
    c[:, 0, 1] += coupling
    c[:, 1, 0] += coupling
    f[:, 1] += -a * force0


def normal_force(kp, closed, dn0, dz):
    """kp dn on the ``closed`` contacts, 0 elsewhere, with dn = dn0 + dz[:, 0] (dz (m, 2)
    the increments' (dn - dn0, ds)): ``NormalContact.commit``."""
    return np.where(closed, kp * (dn0 + dz[:, 0]), 0.0)


def friction_force(ks, factor, closed, slipping, sign, force0, tangent, dz):
    """The shear force of a stick/slip law without tangential history
    (``ShearLaw.commit``): -ks ds where closed and sticking, -sign factor max(fn, 0) where
    closed and slipping (fn = force0 + tangent (dn - dn0), the normal law's linearised
    force; factor the law's c mu), 0 on open contacts; dz (m, 2) is (dn - dn0, ds)."""
    fn = np.where(closed, force0 + tangent * dz[:, 0], 0.0)
    stick = -ks * dz[:, 1]
    slip = -sign * (factor * np.maximum(fn, 0.0))
    return np.where(closed & ~slipping, stick, np.where(closed & slipping, slip, 0.0))


def predicted_increments(rate, accel, dt: float):
    """The kinematic predictor dt V0 + dt^2 / 2 a0 of a step's increments (n, 4)."""
    return dt * rate + (0.5 * dt * dt) * accel


def inertia_loads(mass, rate, accel, c_rate: float, c_accel: float | None):
    """The inertia term's F (n, 4): M S V0 c_rate (+ M S a0 c_accel unless None), M S the
    mass diagonal ``mass`` (n, 4)."""
    f = mass * rate * c_rate
    if c_accel is not None:
        f += mass * accel * c_accel
    return f


def kinetic_terms(mass, rate):
    """M S V0^2 entry by entry (n, 4): the kinetic energy is half their sum."""
    return mass * rate**2


def zeros(shape) -> np.ndarray:
    """A new float64 array of zeros."""
    return np.zeros(shape)


def copy(x: np.ndarray) -> np.ndarray:
    """A new C-ordered copy of x."""
    return x.copy()


def add_into(target: np.ndarray, values: np.ndarray) -> None:
    """target += values in place (arrays of one size)."""
    target += values.reshape(target.shape)


def assign(target: np.ndarray, value) -> None:
    """target[...] = value in place."""
    target[...] = value


def count_changes(flips: np.ndarray, changed: np.ndarray) -> None:
    """flips += changed in place (int64 counts, bool changes)."""
    flips += changed


def at_least(counts: np.ndarray, k: int) -> np.ndarray:
    """counts >= k (a new bool array)."""
    return counts >= k


def nonzero_frames(C: np.ndarray) -> np.ndarray:
    """Indices, in order, of the contacts whose contact-frame C (m, 2, 2) is not all zero
    (an open contact's is: it adds nothing to a product)."""
    return np.flatnonzero((C.reshape(C.shape[0], 4) != 0.0).any(axis=1))


def largest_abs(v: np.ndarray) -> float:
    """max |v| of a flat vector (0 for none; NaN if any entry is NaN)."""
    return float(np.abs(v).max(initial=0.0))


def largest_quotient(a: np.ndarray, b: np.ndarray, initial: float) -> float:
    """max(initial, max a / b) of flat vectors (NaN if any quotient is NaN)."""
    return float(np.max(a / b, initial=initial))


def penetrating(dn0: np.ndarray, distance: np.ndarray, tolerance: float) -> np.ndarray:
    """dn0 > tolerance L: the contacts a linear normal spring closes at the start of a step."""
    return dn0 > tolerance * distance


def spring_energy(force: np.ndarray, stiffness) -> np.ndarray:
    """f^2 / (2 k) of linear springs holding forces f (k a number or one per spring)."""
    return 0.5 * force * force / stiffness


def strain_loads(modulus: np.ndarray, strain: np.ndarray, length: float) -> np.ndarray:
    """The elastic term's F (n, 4): -2 c eps / l in the strain column, 0 elsewhere (c the
    discs' pi r^2 E / (1 - nu), eps their strains)."""
    f = np.zeros((modulus.shape[0], 4))
    f[:, 3] = -2.0 * modulus * strain / length
    return f


def all_finite(x) -> bool:
    """Whether every entry of x is finite."""
    return bool(np.isfinite(x).all())


def add_blocks(data: np.ndarray, flat: np.ndarray, blocks: np.ndarray) -> None:
    """data (nnzb, 4, 4) += the local blocks ``blocks`` (n_e, k, k, 4, 4), their entries
    summed into the flat positions ``flat`` (n_e k k 16,) of the data, in that order
    (``assembly.BlockPattern.add``): the contributions are summed first, then added."""
    data.reshape(-1)[...] += np.bincount(flat, weights=blocks.reshape(-1), minlength=data.size)


def add_frame_blocks(data: np.ndarray, flat: np.ndarray, u: np.ndarray, c: np.ndarray) -> None:
    """data (nnzb, 4, 4) += the contact blocks U^T C U of m contacts (frame rows U (m, 2, 8),
    contact-frame stiffnesses C (m, 2, 2)), the 8x8 block of contact e scattered by
    ``flat[64 e: 64 (e + 1)]`` as ``add_blocks`` does; the open contacts (C = 0) are skipped
    (they add zeros). U^T C U as two batched matrix products (a three-operand einsum, which
    numpy runs as a plain loop, is 20 times slower)."""
    m = c.shape[0]
    rows = np.flatnonzero(c.reshape(m, 4).any(axis=1))
    if rows.shape[0] == 0:
        return
    local = np.swapaxes(u[rows], 1, 2) @ (c[rows] @ u[rows])
    blocks = local.reshape(rows.shape[0], 2, 4, 2, 4).transpose(0, 1, 3, 2, 4)
    add_blocks(data, flat.reshape(m, 64)[rows].reshape(-1), blocks)


def csc_order(major: np.ndarray, minor: np.ndarray, n: int):
    """The permutation that sorts entries by (major, minor), both in [0, n), stable, and the
    pointers (n + 1,) of ``major`` (a compressed layout of the sorted entries)."""
    # one key per entry: one sort, not lexsort's two
    order = np.argsort(np.asarray(major, dtype=np.int64) * n + minor, kind="stable")
    pointers = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(major, minlength=n), out=pointers[1:])
    return order, pointers


def distinct_pairs(major: np.ndarray, minor: np.ndarray, n: int):
    """The distinct pairs (major, minor), both in [0, n), in compressed order (by major,
    then minor): (pointers (n + 1,), the minor of each distinct pair, the position of every
    given pair among them)."""
    keys, index = np.unique(np.asarray(major, dtype=np.int64) * n + minor, return_inverse=True)
    pointers = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(keys // n, minlength=n), out=pointers[1:])
    return pointers, keys % n, index.reshape(-1)


def reduced_layout(row: np.ndarray, col: np.ndarray, inverse: np.ndarray, size: int):
    """The CSR layout (indptr, indices, take) of the entries of 4x4 blocks (row, col) whose
    unknowns are both kept (``inverse``: each block unknown's index among the kept ones, -1
    when not kept), in the order of (kept row, kept column); ``take``: each entry's position
    in the blocks' data flattened (block, entry row, entry column)."""
    from ..assembly import entry_rows_cols
    rows, cols = (inverse[x] for x in entry_rows_cols(row, col))
    keep = np.flatnonzero((rows >= 0) & (cols >= 0))
    order, indptr = csc_order(rows[keep], cols[keep], size)
    return indptr, cols[keep][order], keep[order]


def block_row_abs_sum_max(data: np.ndarray, indptr: np.ndarray) -> float:
    """max over the scalar rows of a BSR matrix (4x4 blocks ``data``, block rows ``indptr``,
    every block row non-empty) of the sum of |entries|."""
    per_block = np.abs(data).sum(axis=2)               # (nnzb, 4): each block's row sums
    return float(np.add.reduceat(per_block, indptr[:-1], axis=0).max())


def scatter_pairs(topology, local: np.ndarray) -> np.ndarray:
    """(4n,) sum of local (m, 8) pair vectors into the discs' unknowns."""
    return topology.scatter @ local.reshape(-1)


def scatter_local(dofs: np.ndarray, local: np.ndarray, out: np.ndarray) -> None:
    """out (flat) += local values (n_e, p) at the unknowns dofs (n_e, p), in entity order
    (repeated unknowns summed one after the other)."""
    np.add.at(out, dofs.reshape(-1), local.reshape(-1))


def local_product(dofs: np.ndarray, k: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """out (flat) += local matrices k (n_e, p, p) times x gathered at the unknowns dofs
    (n_e, p), scattered back to them."""
    scatter_local(dofs, np.einsum("eij,ej->ei", k, x[dofs]), out)


def frame_loads(topology, geom, f: np.ndarray, out: np.ndarray) -> None:
    """out (4n,) += sum over contacts of U^T f, f (m, 2) the contact-frame loads."""
    U = geom.U
    out += topology.scatter @ (U[:, 0] * f[:, 0, None] + U[:, 1] * f[:, 1, None]).reshape(-1)


def frame_displacements(topology, geom, x: np.ndarray) -> np.ndarray:
    """(m, 2) contact-frame displacements (E . x_local, G . x_local) of global x."""
    return np.einsum("mai,mi->ma", geom.U, x.reshape(-1)[topology.dofs])


def frame_product(topology, geom, C, x: np.ndarray, out: np.ndarray) -> None:
    """out (4n,) += sum over contacts of U^T C U x_local, scattered to the discs."""
    U = geom.U
    xl = x[topology.dofs]                          # (m, 8)
    z = np.einsum("mai,mi->ma", U, xl)             # (dn, ds) of x
    w = np.einsum("mab,mb->ma", C, z)
    out += topology.scatter @ np.einsum("mai,ma->mi", U, w).reshape(-1)


def frame_diagonal(topology, geom, C, out: np.ndarray) -> None:
    """out (4n,) += diagonal of sum U^T C U: C_nn E^2 + (C_ns + C_sn) E G + C_ss G^2."""
    e, g = geom.E, geom.G
    local = (C[:, 0, 0, None] * e * e + (C[:, 0, 1] + C[:, 1, 0])[:, None] * e * g
             + C[:, 1, 1, None] * g * g)
    out += topology.scatter @ local.reshape(-1)


def frame_abs_row_sums(topology, geom, C, out: np.ndarray) -> None:
    """out (4n,) += row sums of sum |U^T| |C| |U| (a bound of the row sums of |U^T C U|)."""
    a = np.abs(geom.U)
    s = a.sum(axis=2)                              # (m, 2)
    w = np.einsum("mab,mb->ma", np.abs(C), s)
    out += topology.scatter @ np.einsum("mai,ma->mi", a, w).reshape(-1)


def cg_update(x, r, p, q, inv_diag, alpha: float) -> tuple[float, float]:
    """x += alpha p, r -= alpha q in place; returns (r . r, r . (inv_diag r))."""
    x += alpha * p
    r -= alpha * q
    return float(r @ r), float(r @ (inv_diag * r))


def cg_direction(p, r, inv_diag, beta: float) -> None:
    """p = inv_diag r + beta p in place."""
    p *= beta
    p += inv_diag * r


def diagonal_product(d: np.ndarray, x: np.ndarray) -> np.ndarray:
    """d * x of flat vectors (a new array)."""
    return d * x


def dot(a: np.ndarray, b: np.ndarray) -> float:
    """a . b of flat vectors."""
    return float(a @ b)


def total(x: np.ndarray) -> float:
    """The sum of every entry of x (numpy's pairwise sum)."""
    return float(np.add.reduce(x, axis=None))


def gravity_energy(mass: np.ndarray, position: np.ndarray, position0: np.ndarray, g: np.ndarray) -> float:
    """-sum over discs of m (x - x0) . g: the potential energy of gravity gained since x0."""
    return -float(np.add.reduce(mass * ((position - position0) @ g), axis=None))


def difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a - b of flat vectors (a new array)."""
    return a - b


def positive_inverse(d: np.ndarray) -> np.ndarray | None:
    """1 / d of a flat vector whose entries are all > 0 and finite, else None (a NaN fails)."""
    if not (d.min(initial=np.inf) > 0.0 and d.max(initial=0.0) < np.inf):
        return None
    return 1.0 / d


def set_threads(count: int) -> None:
    """The numpy kernels run on one thread (``count`` 1)."""


def threads() -> int:
    return 1


def pool_size() -> int:
    return 1


def small_pcg(operator, b, x0, inv_diag, tolerance: float, max_iterations: int, free=None):
    """None: the numpy kernels have no one-call conjugate gradients (``solvers.pcg`` runs)."""
    return None
