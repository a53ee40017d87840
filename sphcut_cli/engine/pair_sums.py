"""The CPU's neighbour loop: each pair evaluated once and added to both its particles.

A pair's terms (physics.rates.pair_increments) cost as much as everything else in a step; the
gather (rates_i, the GPU's way) evaluates each twice, once from either side. Adding a pair to the
other particle too is a scatter, which threads may only do on sums no other thread touches: each
case's particles are split by id into chunks (engine.chunks), a chunk is walked by one thread in
id order and adds into its own layer acc[chunk] of the sums, and rates_finish_i adds the layers
in chunk order. Every sum then adds the same terms in the same order whatever the thread count,
the batch or the particles' places in memory: a run's numbers stay those of the run alone,
resumed or not.
"""
from functools import lru_cache

import numpy as np
from numba import njit, prange

from ..physics.build import PhysicsOptions, make_physics, rates_build
from ..physics.layout import FLAGS, RESTING, SUM_MIN_R2, VX, VY, X, Y
from ..physics.rates import KINEMATIC_VIEW, THERMAL_VIEW
from .compile_cache import keyed
from .tool_stencil import make_apply
from .vector_width import vector_lanes

# a particle's pairs are evaluated BLOCK at a time from a scratch of their views (field-major, a
# constant row stride): in that form the compiler evaluates a vector of pairs at once (four in
# fp64 with AVX2, eight with 512-bit vectors), where a loop over the neighbour list itself, with a
# scatter into acc in it, stays one pair at a time
BLOCK = 32
VIEW_FIELDS = 27          # physics.rates.pair_view
ROW_DX, ROW_DY, ROW_R2 = VIEW_FIELDS, VIEW_FIELDS + 1, VIEW_FIELDS + 2
ROW_OUT = VIEW_FIELDS + 3  # then the 11 terms to the particle, the 11 to its neighbours
SCRATCH_ROWS = ROW_OUT + 22
# batches of at least this many particles take the blocks: their ~30 s more compilation is
# then a small part of a run (a 29-row quick cut, 5 694 particles, runs ~200 s); the small
# validation scenes (the rings at 1 mm spacing, 4 400 particles) stay below
BLOCKS_FROM_PARTICLES = 5000


def empty_scratch(n_items):
    """Each chunk's block scratch: (pair views, offsets and terms [n_items, rows × BLOCK],
    neighbour indices [n_items, BLOCK]), allocated once, not every step."""
    return (np.zeros((n_items, SCRATCH_ROWS * BLOCK)),
            np.empty((n_items, BLOCK), dtype=np.int64))


def view_width(options):
    """Entries of a particle's row in the views: the corrected gradient's rows only with it."""
    return VIEW_FIELDS if options.gradient_correction else 17


def make_pair_sums(options: PhysicsOptions, blocks=True, terms="all"):
    """The compiled pair loop of one physics build: pair_sums(items, where, s, aux, iv, wbeg,
    wend, wlist, mat, num, acc, views, scratch, scratch_j, *stencil) adds every pair of the walk
    lists closer than 2h, and the tool's pairs from its stencil (engine.tool_stencil), into acc
    (engine particle index); views (n × view_width) holds each particle's pair_view in a row,
    scratch and scratch_j (empty_scratch) each chunk's block.

    blocks: the pairs 32 at a time (vectorised; some 30 s more compilation), else one at a time;
    the sums are the same bit for bit. Builds that agree on the rates' fields
    (physics.build.rates_build) share the loop. terms "kinematic": the velocity gradient and
    the XSPH velocity alone (physics.rates.make_rates_i), no pair of a thermal-only particle and
    no tool stencil."""
    return _make_pair_sums(rates_build(options), blocks, terms)


@lru_cache(maxsize=None)
def _make_pair_sums(options, blocks, terms):
    ph = make_physics(options)
    F = ph.F
    KIN = terms == "kinematic"
    pair_constants, pair_view, pair_offset = ph.pair_constants, ph.pair_view, ph.pair_offset
    pair_increments = ph.pair_increments_kinematic if KIN else ph.pair_increments
    CORRECT = options.gradient_correction
    # the view entries a mechanical pair's kinematic terms read of the neighbour, and the sums
    # they add to it (L, the XSPH velocity); the full terms keep their loops over ranges
    KINEMATIC_READ = KINEMATIC_VIEW + (tuple(range(17, VIEW_FIELDS)) if CORRECT else ())
    KINEMATIC_SUMS = (0, 1, 2, 3, 6, 7)
    VW = view_width(options)
    zero, four = F(0.0), F(4.0)
    B = BLOCK
    U = np.uint64   # an index known not to be negative: no wrap-around code
    LANES = vector_lanes(np.dtype(F).itemsize)
    tool_stencil = make_apply(F)

    @njit(inline="always", cache=False)
    def store_view(v, buf, o, st):
        """buf[o + f st] = v[f]: a pair_view into a scratch (st = 1: a particle's row of the
        views; st = B: column o of the block)."""
        buf[o + 0 * st] = v[0]
        buf[o + 1 * st] = v[1]
        buf[o + 2 * st] = v[2]
        buf[o + 3 * st] = v[3]
        buf[o + 4 * st] = v[4]
        buf[o + 5 * st] = v[5]
        buf[o + 6 * st] = v[6]
        buf[o + 7 * st] = v[7]
        buf[o + 8 * st] = v[8]
        buf[o + 9 * st] = v[9]
        buf[o + 10 * st] = v[10]
        buf[o + 11 * st] = v[11]
        buf[o + 12 * st] = v[12]
        buf[o + 13 * st] = v[13]
        buf[o + 14 * st] = v[14]
        buf[o + 15 * st] = v[15]
        buf[o + 16 * st] = 1.0 if v[16] else 0.0
        if CORRECT:
            buf[o + 17 * st] = v[17]
            buf[o + 18 * st] = v[18]
            buf[o + 19 * st] = v[19]
            buf[o + 20 * st] = v[20]
            buf[o + 21 * st] = v[21]
            buf[o + 22 * st] = v[22]
            buf[o + 23 * st] = v[23]
            buf[o + 24 * st] = v[24]
            buf[o + 25 * st] = v[25]
            buf[o + 26 * st] = v[26]

    @njit(inline="always", cache=False)
    def load_view(buf, o, st):
        """The pair_view stored by store_view at o, st (the same values and types)."""
        return (buf[o], buf[o + st], buf[o + 2 * st], buf[o + 3 * st],
                F(buf[o + 4 * st]), F(buf[o + 5 * st]), F(buf[o + 6 * st]), F(buf[o + 7 * st]),
                F(buf[o + 8 * st]), F(buf[o + 9 * st]), F(buf[o + 10 * st]),
                F(buf[o + 11 * st]), F(buf[o + 12 * st]), F(buf[o + 13 * st]),
                F(buf[o + 14 * st]), F(buf[o + 15 * st]), buf[o + 16 * st] > 0.5,
                F(buf[o + 17 * st]) if CORRECT else zero,
                F(buf[o + 18 * st]) if CORRECT else zero,
                F(buf[o + 19 * st]) if CORRECT else zero,
                F(buf[o + 20 * st]) if CORRECT else zero,
                F(buf[o + 21 * st]) if CORRECT else zero,
                F(buf[o + 22 * st]) if CORRECT else zero,
                F(buf[o + 23 * st]) if CORRECT else zero,
                F(buf[o + 24 * st]) if CORRECT else zero,
                F(buf[o + 25 * st]) if CORRECT else zero,
                F(buf[o + 26 * st]) if CORRECT else zero)

    @njit(inline="always", cache=False)
    def block_increments(a, buf, nm, pc):
        """Columns 0 … nm − 1 of the scratch: each pair's terms (pair_increments), in rows."""
        for m in range(nm):
            to_i, to_j = pair_increments(a, load_view(buf, m, B), F(buf[ROW_DX * B + m]),
                                         F(buf[ROW_DY * B + m]), F(buf[ROW_R2 * B + m]), pc)
            o = ROW_OUT * B + m
            buf[o] = to_i[0]
            buf[o + B] = to_i[1]
            buf[o + 2 * B] = to_i[2]
            buf[o + 3 * B] = to_i[3]
            buf[o + 4 * B] = to_i[4]
            buf[o + 5 * B] = to_i[5]
            buf[o + 6 * B] = to_i[6]
            buf[o + 7 * B] = to_i[7]
            buf[o + 8 * B] = to_i[8]
            buf[o + 9 * B] = to_i[9]
            buf[o + 10 * B] = to_i[10]
            buf[o + 11 * B] = to_j[0]
            buf[o + 12 * B] = to_j[1]
            buf[o + 13 * B] = to_j[2]
            buf[o + 14 * B] = to_j[3]
            buf[o + 15 * B] = to_j[4]
            buf[o + 16 * B] = to_j[5]
            buf[o + 17 * B] = to_j[6]
            buf[o + 18 * B] = to_j[7]
            buf[o + 19 * B] = to_j[8]
            buf[o + 20 * B] = to_j[9]
            buf[o + 21 * B] = to_j[10]

    @njit(inline="always", cache=False)
    def whole_vectors(nm):
        """The block's columns evaluated for nm pairs: nm rounded up to whole vectors, so that
        no pair is left to the compiler's one-at-a-time remainder loop (each costs about a
        vector's time). The columns beyond nm hold an earlier pair's finite values (the scratch
        starts zeroed); their terms are not added."""
        return min(B, (nm + LANES - 1) // LANES * LANES)

    @njit(inline="always", cache=False)
    def thermal_only(a):
        """A thermal-only particle's pair_view, its `carries stress` a constant False."""
        return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12],
                a[13], a[14], a[15], False, a[17], a[18], a[19], a[20], a[21], a[22], a[23],
                a[24], a[25], a[26])

    # the thermal-only and the any-exponent forms of a block's arithmetic are functions of their
    # own, each compiled once: numba's inlining of all three forms into the walk took twice the
    # compilation; the mechanical particles' form with Gray's exponent, the hot one, stays inlined
    @njit(cache=False, error_model="numpy", boundscheck=False)
    def thermal_block(a, buf, nm, pc):
        """A thermal-only particle's block (block_increments with `carries stress` False)."""
        block_increments(thermal_only(a), buf, nm, pc)

    @njit(cache=False, error_model="numpy", boundscheck=False)
    def general_block(a, buf, nm, pc):
        """A block with any exponent."""
        block_increments(a, buf, nm, pc)

    @njit(inline="always", cache=False)
    def add_block(a, buf, jb, nm, pc, c, acc, sums):
        """The block's pairs into particle a's sums (returned) and its neighbours' (in acc), in
        list order."""
        # what holds for the whole block as constants, so that the compiler drops the code they
        # rule out (a vectorised loop computes both sides of a branch): a thermal-only
        # particle's pairs carry heat alone; Gray's usual exponent gives f⁴ by two
        # multiplications, not a pow() call that would keep the loop from being vectorised
        lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work = sums
        if not a[16]:
            thermal_block(a, buf, whole_vectors(nm), pc)
            o = (ROW_OUT + 8) * B
            for m in range(nm):   # the other terms are zero
                heat += buf[U(o + m)]
                j = U(jb[U(m)])
                acc[U(c), j, 8] += buf[U(o + 11 * B + m)]
                acc[U(c), j, SUM_MIN_R2] = min(acc[U(c), j, SUM_MIN_R2], buf[U(ROW_R2 * B + m)])
            return lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work
        if pc[6] == four:
            block_increments(a, buf, whole_vectors(nm),
                             (pc[0], pc[1], pc[2], pc[3], pc[4], pc[5], four, pc[7]))
        else:
            general_block(a, buf, whole_vectors(nm), pc)
        for m in range(nm):
            o = ROW_OUT * B + m
            lxx += buf[U(o)]
            lxy += buf[U(o + B)]
            lyx += buf[U(o + 2 * B)]
            lyy += buf[U(o + 3 * B)]
            xsx += buf[U(o + 6 * B)]
            xsy += buf[U(o + 7 * B)]
            if not KIN:
                ax += buf[U(o + 4 * B)]
                ay += buf[U(o + 5 * B)]
                heat += buf[U(o + 8 * B)]
                visc += buf[U(o + 9 * B)]
                work += buf[U(o + 10 * B)]
            j = U(jb[U(m)])
            if KIN:
                for f in KINEMATIC_SUMS:
                    acc[U(c), j, U(f)] += buf[U(o + (11 + f) * B)]
                continue
            for f in range(11):
                acc[U(c), j, U(f)] += buf[U(o + (11 + f) * B)]
            acc[U(c), j, SUM_MIN_R2] = min(acc[U(c), j, SUM_MIN_R2], buf[U(ROW_R2 * B + m)])
        return lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work

    @njit(inline="always", cache=False)
    def sums_of(acc, c, i):
        """Particle i's 11 pair sums in layer c of acc (physics.layout: L, a, XSPH, heat, the
        two power books), as a tuple."""
        return (acc[c, i, 0], acc[c, i, 1], acc[c, i, 2], acc[c, i, 3], acc[c, i, 4],
                acc[c, i, 5], acc[c, i, 6], acc[c, i, 7], acc[c, i, 8], acc[c, i, 9],
                acc[c, i, 10])

    @njit(inline="always", cache=False)
    def put_sums(acc, c, i, sums):
        """sums (as sums_of returns them) back into layer c of acc."""
        (acc[c, i, 0], acc[c, i, 1], acc[c, i, 2], acc[c, i, 3], acc[c, i, 4], acc[c, i, 5],
         acc[c, i, 6], acc[c, i, 7], acc[c, i, 8], acc[c, i, 9], acc[c, i, 10]) = sums

    @njit(inline="always", cache=False)
    def flush(i, views, buf, jb, nm, pc, c, acc):
        """The block's nm pairs of particle i (their neighbours' indices in jb, offsets in buf):
        the neighbours' views into the block, then each pair's terms into i's sums and its
        neighbour's, in list order, as one pair at a time adds them."""
        a = load_view(views, i * VW, 1)
        if a[16] and KIN:
            for m in range(nm):
                o = jb[U(m)] * VW
                for f in KINEMATIC_READ:
                    buf[U(f * B + m)] = views[U(o + f)]
        elif a[16]:
            for m in range(nm):   # all but the position, which the pair reads as dx, dy
                o = jb[U(m)] * VW
                for f in range(2, VW):
                    buf[U(f * B + m)] = views[U(o + f)]
        else:   # the kinematic walk skips thermal-only particles (walk_chunk)
            for m in range(nm):
                o = jb[U(m)] * VW
                for f in THERMAL_VIEW:
                    buf[U(f * B + m)] = views[U(o + f)]
        put_sums(acc, c, i, add_block(a, buf, jb, nm, pc, c, acc, sums_of(acc, c, i)))

    # the chunk's walk is its own function: the parallel loop's array analysis would take the
    # pair terms' tuples for shapes
    @njit(cache=False, error_model="numpy", boundscheck=False)
    def walk_chunk(c, first, end_id, where, s, iv, wbeg, wend, wlist, views, pc, acc, buf, jb):
        # a particle's list entries of higher id are gathered B at a time without a branch on
        # the distance (half of them lie beyond 2h, in no predictable order): every entry is
        # written at the block's end, which moves on only for those within 2h; a pair of two
        # particles kept at rest is left out (neither takes rates)
        r2max = pc[2]
        for pid in range(first, end_id):
            i = where[pid]
            if KIN and views[U(i * VW + 16)] < 0.5:   # thermal-only: no kinematic terms
                continue
            xi, yi = s[X, i], s[Y, i]
            k, end = wbeg[pid], wend[pid]
            mind2 = acc[c, i, SUM_MIN_R2]
            resting = (iv[FLAGS, i] & RESTING) != 0
            nm = 0
            while k < end:
                while k < end and nm < B:
                    j = wlist[U(k)]
                    dx, dy, r2 = pair_offset(xi, yi, s, U(j))
                    inside = r2 < r2max
                    if resting:
                        inside = inside and (iv[FLAGS, U(j)] & RESTING) == 0
                    mind2 = min(mind2, r2 if inside else mind2)
                    jb[U(nm)] = j
                    buf[U(ROW_DX * B + nm)] = dx
                    buf[U(ROW_DY * B + nm)] = dy
                    buf[U(ROW_R2 * B + nm)] = r2
                    nm += inside
                    k += 1
                if nm == B:
                    flush(i, views, buf, jb, nm, pc, c, acc)
                    nm = 0
            if nm > 0:
                flush(i, views, buf, jb, nm, pc, c, acc)
            acc[c, i, SUM_MIN_R2] = mind2

    @njit(parallel=True, cache=False, error_model="numpy", boundscheck=False)
    def pair_sums_in_blocks(items, where, s, aux, iv, wbeg, wend, wlist, mat, num, acc, views,
                            scratch, scratch_j, sbeg, send, spartner, scoef_a, scoef_b, snear2):
        pc = pair_constants(num)
        for i in prange(s.shape[1]):   # what each particle shows its neighbours, in a row
            if KIN:   # after the step's full walk: its views, but for the kicked velocity
                views[i * VW + 2], views[i * VW + 3] = s[VX, i], s[VY, i]
            else:
                store_view(pair_view(i, s, aux, iv, mat), views, i * VW, 1)
        for item in prange(items.shape[0]):
            c, first, end_id = items[item, 0], items[item, 1], items[item, 2]
            walk_chunk(c, first, end_id, where, s, iv, wbeg, wend, wlist, views, pc, acc,
                       scratch[item], scratch_j[item])
            if not KIN:
                tool_stencil(c, first, end_id, where, s, acc, sbeg, send, spartner, scoef_a,
                             scoef_b, snear2)

    @njit(cache=False, error_model="numpy", boundscheck=False)
    def walk_pairs(c, first, end_id, where, s, aux, iv, wbeg, wend, wlist, mat, pc, acc):
        """The chunk one pair at a time, straight from the list (compiles in a third of the
        blocks' time)."""
        r2max = pc[2]
        for pid in range(first, end_id):
            i = where[pid]
            a = pair_view(i, s, aux, iv, mat)
            xi, yi = a[0], a[1]
            lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work = sums_of(acc, c, i)
            mind2 = acc[c, i, SUM_MIN_R2]
            resting = (iv[FLAGS, i] & RESTING) != 0
            if KIN and not a[16]:   # thermal-only: no kinematic terms
                continue
            for k in range(wbeg[pid], wend[pid]):
                j = wlist[k]
                dx, dy, r2 = pair_offset(xi, yi, s, j)
                if r2 >= r2max or (resting and (iv[FLAGS, j] & RESTING) != 0):
                    continue
                mind2 = min(mind2, r2)
                to_i, to_j = pair_increments(a, pair_view(j, s, aux, iv, mat), dx, dy, r2, pc)
                lxx += to_i[0]
                lxy += to_i[1]
                lyx += to_i[2]
                lyy += to_i[3]
                xsx += to_i[6]
                xsy += to_i[7]
                acc[c, j, 0] += to_j[0]
                acc[c, j, 1] += to_j[1]
                acc[c, j, 2] += to_j[2]
                acc[c, j, 3] += to_j[3]
                acc[c, j, 6] += to_j[6]
                acc[c, j, 7] += to_j[7]
                if KIN:
                    continue
                ax += to_i[4]
                ay += to_i[5]
                heat += to_i[8]
                visc += to_i[9]
                work += to_i[10]
                acc[c, j, 4] += to_j[4]
                acc[c, j, 5] += to_j[5]
                acc[c, j, 8] += to_j[8]
                acc[c, j, 9] += to_j[9]
                acc[c, j, 10] += to_j[10]
                acc[c, j, SUM_MIN_R2] = min(acc[c, j, SUM_MIN_R2], r2)
            put_sums(acc, c, i, (lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work))
            acc[c, i, SUM_MIN_R2] = mind2

    @njit(parallel=True, cache=False, error_model="numpy", boundscheck=False)
    def pair_sums_one_at_a_time(items, where, s, aux, iv, wbeg, wend, wlist, mat, num, acc,
                                views, scratch, scratch_j, sbeg, send, spartner, scoef_a,
                                scoef_b, snear2):
        pc = pair_constants(num)
        for item in prange(items.shape[0]):
            c, first, end_id = items[item, 0], items[item, 1], items[item, 2]
            walk_pairs(c, first, end_id, where, s, aux, iv, wbeg, wend, wlist, mat, pc, acc)
            if not KIN:
                tool_stencil(c, first, end_id, where, s, acc, sbeg, send, spartner, scoef_a,
                             scoef_b, snear2)

    form = ".kinematic" if KIN else ""
    if blocks:
        return keyed(pair_sums_in_blocks, "pair_sums.blocks" + form, options)
    return keyed(pair_sums_one_at_a_time, "pair_sums.one_at_a_time" + form, options)
