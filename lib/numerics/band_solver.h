/*
 * The banded solve of a factored symmetric positive definite matrix:
 * L D L' with L's strictly lower part kept as diagonal blocks of narrow
 * bands, swept without an index per nonzero.  sparse_solver.c builds it
 * from the CHOLMOD factor's envelope and solves with it.
 *
 * A block's sweeps are fastest with its half-bandwidth a compile-time
 * constant (every loop unrolls, the last rows stay in registers), and two
 * independent blocks solved together overlap their dependency chains.
 * band_solver.c has one sweep for each half-bandwidth 0..VTB_BAND_MAX,
 * block by block.  A caller that knows its matrix's two blocks (the rail:
 * rail_fe.c) instantiates a solve of the pair for their widths with
 * VTB_BAND_PAIR_SOLVER and hands it over as a struct vtb_band_pair:
 * the widths come from the caller, never from a table in here.  A band
 * cut in two halves by a separator (the rail's twisted ordering) solves
 * its halves and the other block as three chains together
 * (VTB_BAND_TWIST_SOLVER), the halves as pairs of doubles if they are
 * twins.
 */
#ifndef VTB_BAND_SOLVER_H
#define VTB_BAND_SOLVER_H

#include <stddef.h>

#include "internal.h"
#include "pair.h"

/* The widest band kept; a wider block leaves the solve to the envelope. */
#define VTB_BAND_MAX 8

/* The most rows a separator may have (struct vtb_band). */
#define VTB_BAND_SEP_MAX 8

/* The factor as diagonal blocks of narrow bands: block b is rows
 * block_start[b] .. block_start[b + 1] - 1 with half-bandwidth
 * block_bw[b]; row i of it keeps L[i][i - k] at
 * band_fwd[band_off[b] + (i - start) bw + k - 1] and L[i + k][i] at
 * band_bwd[...] likewise, zeros outside the block.
 *
 * At most one block may be a separator (block_bw -1, sep_block its index,
 * -1 if none): at most VTB_BAND_SEP_MAX rows whose envelope reaches back
 * across earlier blocks (an ordering that cuts a band in two halves, each
 * swept towards the separator, which comes after both: "burning at both
 * ends").  Its rows are kept sparsely: row r of it (0 ..) holds
 * L[start + r][sep_col[q]] = sep_val[q], q = sep_ptr[r] .. sep_ptr[r + 1] - 1,
 * every column either one of the last max(bw, 1) rows of an earlier block
 * (q < sep_mid[r]), which is then joined (block_joined[b] 1) and no
 * longer a block of its own, or a separator row.  No later row reaches back to the separator.
 * sep_corr (one a row before the separator, zeros but while a solve uses
 * them) carries the separator's terms into those last rows' backward
 * sweep.  Halves 0 and 1 of the same rows and width before the separator
 * (the twisted ordering's) are also kept interleaved, row i of both as a
 * pair (twins 1): twin_fwd and twin_bwd as band_fwd and band_bwd with two
 * doubles an entry, twin_dinv their 1 / D, twin_work scratch, 16-byte
 * aligned in twin_mem, so that a sweep of pairs runs both at once;
 * twin_perm their rows of perm likewise (row i of the halves at 2 i and
 * 2 i + 1).  perm, dinv and
 * work are the owner's (the factor's ordering, 1 / D, n doubles of
 * scratch). */
struct vtb_band {
    int n_blocks; /* 0: some block is wider than VTB_BAND_MAX */
    int *block_start, *block_bw;
    size_t *band_off;
    double *band_fwd, *band_bwd;
    int sep_block;
    unsigned char *block_joined;
    int *sep_ptr, *sep_mid, *sep_col;
    double *sep_val, *sep_corr;
    int twins;
    double *twin_mem, *twin_fwd, *twin_bwd, *twin_dinv, *twin_work;
    int *twin_perm;
    const int *perm;
    const double *dinv;
    double *work;
};

/* A solve of the blocks together (VTB_BAND_PAIR_SOLVER makes one):
 * twisted 0: blocks 0 and 1, of half-bandwidths bw[0] and bw[1];
 * twisted 1 (VTB_BAND_TWIST_SOLVER): blocks 0 and 1 of half-bandwidth
 * bw[0] joined by the separator, block 2, and block 3 of bw[1]. */
struct vtb_band_pair {
    int bw[2];
    int twisted;
    void (*solve)(const struct vtb_band *band, const double *b, double *x);
};

/* Split the envelope of an n x n unit lower factor (row i holds columns
 * row_first[i] .. i - 1 from row_val + row_start[i]) into diagonal blocks
 * (a row's envelope never reaches back before its block) and copy each
 * into a band of its own width; rows whose envelope is wider than
 * VTB_BAND_MAX (and the rows between them) are a separator if they can
 * be (struct vtb_band).  VTB_OK (n_blocks 0 if a block is too wide, or
 * wide rows are no separator) or VTB_E_NOMEM. */
VTB_HIDDEN int vtb_band_build(struct vtb_band *band, int n, const int *row_first,
                              const size_t *row_start, const double *row_val);
VTB_HIDDEN void vtb_band_free(struct vtb_band *band);

/* x = A^-1 b, x and b may alias: with pair's solve when the blocks are
 * exactly its own (pair may be NULL), else block by block.  0 if it did
 * not solve: a separator that pair does not solve (the caller solves
 * otherwise), 1 if it did. */
VTB_HIDDEN int vtb_band_solve(const struct vtb_band *band, const struct vtb_band_pair *pair,
                              const double *b, double *x);

/* x += A_blk^-1 b on block blk's rows alone (A_blk: the rows and columns
 * of A the block holds, which couple with no other row): reads those rows
 * of b and adds to those of x; b is not written, x must not alias it. */
VTB_HIDDEN void vtb_band_solve_block_add(const struct vtb_band *band, int blk, const double *b,
                                         double *x);

/* vtb_band_solve_block_add where b is +0 outside the block's rows
 * r0..r1 (0 <= r0 <= r1 < the block's rows) and a response decays below
 * round-off within w rows (the rail's axial band, whose stored point
 * responses are cut at that width): on a tridiagonal block the forward
 * sweep runs from row r0 (before it the whole sweep's values are +0,
 * the same arithmetic) to r1 + w, the backward one from there to r0 - w,
 * and x is untouched beyond; other blocks are solved whole. */
/* A tridiagonal block's decay: the largest |L[i][i-1]|, the factor by
 * which each row of its sweeps at least shrinks a response beyond the
 * right-hand side's rows (1 for other blocks). */
VTB_HIDDEN double vtb_band_block_decay(const struct vtb_band *band, int blk);
VTB_HIDDEN void vtb_band_solve_block_add_near(const struct vtb_band *band, int blk,
                                              const double *b, double *x, int r0, int r1, int w);

/* ---- the sweeps, for VTB_BAND_PAIR_SOLVER and band_solver.c ---- */

#if defined(__GNUC__)
#define VTB_BAND_INLINE static inline __attribute__((always_inline))
#else
#define VTB_BAND_INLINE static inline
#endif

/* Full unrolling of the band sweeps' short loops of constant length. */
#if defined(__GNUC__) && !defined(__clang__)
#define VTB_UNROLL _Pragma("GCC unroll 8")
#else
#define VTB_UNROLL
#endif

/* One block's sweep in progress: the next row i, its coefficients f, and
 * the last values in r, row j's in slot j % BW (forward) or
 * (rows - 1 - j) % BW (backward).  Kept in the caller's registers: every
 * use is inlined with BW a constant. */
struct band_sweep {
    int rows, i;
    const int *perm;
    const double *f, *dinv;
    double *w;
    double r[VTB_BAND_MAX];
};

VTB_BAND_INLINE void sweep_start(struct band_sweep *s, const struct vtb_band *sp, int blk,
                                 int backward)
{
    const int start = sp->block_start[blk], bw = sp->block_bw[blk];
    s->rows = sp->block_start[blk + 1] - start;
    s->perm = sp->perm + start;
    s->dinv = sp->dinv + start;
    s->w = sp->work + start;
    s->i = backward ? s->rows - 1 : 0;
    s->f = backward ? sp->band_bwd + sp->band_off[blk] + (size_t)s->rows * bw
                    : sp->band_fwd + sp->band_off[blk];
    for (int k = 0; k < VTB_BAND_MAX; ++k) s->r[k] = 0.0;
}

/* The sweeps of a struct SW of values T (ZERO: T's zero), named P##...:
 * B_OF(s, b, i), X_PUT(s, x, i, v) and CORR_OF(s, corr, i) read row i's
 * right-hand side, write its result and read its separator terms.
 *
 * P##forward_rows: forward (L y = P b), BW rows, which the block has left
 * (P##forward_chunk: if it has them).  The chain from one row to the next
 * is one multiply and one subtract, the newest term coming last.
 * P##forward_rest: the last rows, fewer than BW.
 * P##backward_rows_corr: backward (D L' z = y, x = P' z), BW rows from the
 * end, which are left (P##backward_chunk: if they are); corr (NULL: none)
 * the separator's terms, by the block's rows, subtracted first.
 * P##backward_rest: the first rows, fewer than BW; the chunks' last rows,
 * which they kept in r alone, go to w first (none if there was no chunk). */
#define VTB_BAND_SWEEPS(P, SW, T, ZERO, B_OF, X_PUT, CORR_OF)                                  \
    VTB_BAND_INLINE void P##forward_rows(struct SW *s, const double *b, const int BW)           \
    {                                                                                          \
        VTB_UNROLL                                                                             \
        for (int c = 0; c < BW; ++c, s->f += BW) {                                             \
            T acc = B_OF(s, b, s->i + c);                                                      \
            VTB_UNROLL                                                                         \
            for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW]; \
            s->r[c] = acc;                                                                     \
            s->w[s->i + c] = acc;                                                              \
        }                                                                                      \
        s->i += BW;                                                                            \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE int P##forward_chunk(struct SW *s, const double *b, const int BW)           \
    {                                                                                          \
        if (s->i + BW > s->rows) return 0;                                                     \
        P##forward_rows(s, b, BW);                                                             \
        return 1;                                                                              \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE void P##forward_rest(struct SW *s, const double *b, const int BW)           \
    {                                                                                          \
        for (; s->i < s->rows; ++s->i, s->f += BW) {                                           \
            const int i = s->i;                                                                \
            T acc = B_OF(s, b, i);                                                             \
            for (int k = BW - 1; k >= 0; --k)                                                  \
                acc -= s->f[k] * (i - 1 - k >= 0 ? s->w[i - 1 - k] : (ZERO));                  \
            s->w[i] = acc;                                                                     \
        }                                                                                      \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE void P##backward_rows_corr(struct SW *s, double *x, const int BW,           \
                                               const double *corr)                             \
    {                                                                                          \
        VTB_UNROLL                                                                             \
        for (int c = 0; c < BW; ++c) {                                                         \
            s->f -= BW;                                                                        \
            const int i = s->i - c;                                                            \
            T acc = s->w[i] * s->dinv[i];                                                      \
            if (corr != NULL) acc -= CORR_OF(s, corr, i);                                      \
            VTB_UNROLL                                                                         \
            for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW]; \
            s->r[c] = acc;                                                                     \
            X_PUT(s, x, i, acc);                                                               \
        }                                                                                      \
        s->i -= BW;                                                                            \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE void P##backward_rows(struct SW *s, double *x, const int BW)                \
    {                                                                                          \
        P##backward_rows_corr(s, x, BW, NULL);                                                 \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE int P##backward_chunk(struct SW *s, double *x, const int BW)                \
    {                                                                                          \
        if (s->i - BW + 1 < 0) return 0;                                                       \
        P##backward_rows(s, x, BW);                                                            \
        return 1;                                                                              \
    }                                                                                          \
                                                                                               \
    VTB_BAND_INLINE void P##backward_rest(struct SW *s, double *x, const int BW)                \
    {                                                                                          \
        for (int c = 0; c < BW; ++c)                                                           \
            if (s->i + BW - c < s->rows) s->w[s->i + BW - c] = s->r[c];                        \
        for (; s->i >= 0; --s->i) {                                                            \
            const int i = s->i;                                                                \
            s->f -= BW;                                                                        \
            T acc = s->w[i] * s->dinv[i];                                                      \
            for (int k = BW - 1; k >= 0; --k)                                                  \
                acc -= s->f[k] * (i + 1 + k < s->rows ? s->w[i + 1 + k] : (ZERO));             \
            s->w[i] = acc;                                                                     \
            X_PUT(s, x, i, acc);                                                               \
        }                                                                                      \
    }

#define VTB_BAND_B_OF(s, b, i) ((b)[(s)->perm[i]])
#define VTB_BAND_X_PUT(s, x, i, v) ((x)[(s)->perm[i]] = (v))
#define VTB_BAND_CORR_OF(s, corr, i) ((corr)[i])
VTB_BAND_SWEEPS(, band_sweep, double, 0.0, VTB_BAND_B_OF, VTB_BAND_X_PUT, VTB_BAND_CORR_OF)

/* Whether block B is behind block A in proportion to their rows (done:
 * the rows each has swept). */
VTB_BAND_INLINE int lagging(const struct band_sweep *A, int a_done, const struct band_sweep *B,
                        int b_done)
{
    return (long long)b_done * A->rows <= (long long)a_done * B->rows;
}

/* The fixed schedules of band_solve_pair and band_solve_twist: for
 * c = 0 .. 7, chunk c of a and of a2 (if c < CA), then chunk c of b (if
 * c < CB), written out (a loop over c, even with VTB_UNROLL, stays a loop
 * with tests in it). */
#define VTB_BAND_STEP(c, STEP_A, STEP_A2, STEP_B)                                              \
    do {                                                                                       \
        if ((c) < CA) {                                                                        \
            STEP_A;                                                                            \
            STEP_A2;                                                                           \
        }                                                                                      \
        if ((c) < CB) STEP_B;                                                                  \
    } while (0)
#define VTB_BAND_SCHEDULE(STEP_A, STEP_A2, STEP_B)                                             \
    do {                                                                                       \
        VTB_BAND_STEP(0, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(1, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(2, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(3, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(4, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(5, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(6, STEP_A, STEP_A2, STEP_B);                                             \
        VTB_BAND_STEP(7, STEP_A, STEP_A2, STEP_B);                                             \
    } while (0)

/* How many times a fixed schedule of sa rows of one sweep with sb of
 * another fits in the ra and rb rows they have left. */
VTB_BAND_INLINE int schedule_count(int ra, int sa, int rb, int sb)
{
    const int na = ra / sa, nb = rb / sb;
    return na < nb ? na : nb;
}

/* Solve blocks a and b (half-bandwidths BWA, BWB) together: the two
 * sweeps' chains are independent, so interleaving their rows keeps the
 * processor busy while each row waits for the one before.  CA > 0: a
 * fixed schedule first, CA chunks of a and CB of b at a time unrolled
 * together with no test between them (for blocks whose rows are about
 * CA BWA : CB BWB; CA, CB <= 8), then the rest as for CA = 0: a chunk of
 * a, then chunks of b while b lags behind in proportion to the rows.  The
 * schedule changes no value: each row's arithmetic is the same.
 * b_blk < 0: block a alone.  Every forward sweep ends before a backward
 * one starts, so x may alias b. */
VTB_BAND_INLINE void band_solve_pair(const struct vtb_band *sp, int a, int b_blk, const double *b,
                                     double *x, const int BWA, const int BWB, const int CA,
                                     const int CB)
{
    struct band_sweep A, B;
    sweep_start(&A, sp, a, 0);
    if (b_blk >= 0) sweep_start(&B, sp, b_blk, 0);
    else B = (struct band_sweep){.rows = 0, .i = 0}; /* block a alone: B has no rows */
    if (CA > 0)
        for (int n = schedule_count(A.rows - A.i, CA > 0 ? CA * BWA : 1, B.rows - B.i,
                                    CB > 0 ? CB * BWB : 1);
             n > 0; --n) {
            VTB_BAND_SCHEDULE(forward_rows(&A, b, BWA), (void)0, forward_rows(&B, b, BWB));
        }
    while (forward_chunk(&A, b, BWA))
        while (lagging(&A, A.i, &B, B.i) && forward_chunk(&B, b, BWB)) continue;
    forward_rest(&A, b, BWA);
    if (b_blk >= 0) {
        while (forward_chunk(&B, b, BWB)) continue;
        forward_rest(&B, b, BWB);
    }
    sweep_start(&A, sp, a, 1);
    if (b_blk >= 0) sweep_start(&B, sp, b_blk, 1);
    else B = (struct band_sweep){.rows = 0, .i = -1};
    if (CA > 0)
        for (int n = schedule_count(A.i + 1, CA > 0 ? CA * BWA : 1, B.i + 1,
                                    CB > 0 ? CB * BWB : 1);
             n > 0; --n) {
            VTB_BAND_SCHEDULE(backward_rows(&A, x, BWA), (void)0, backward_rows(&B, x, BWB));
        }
    while (backward_chunk(&A, x, BWA))
        while (lagging(&A, A.rows - 1 - A.i, &B, B.rows - 1 - B.i) && backward_chunk(&B, x, BWB))
            continue;
    backward_rest(&A, x, BWA);
    if (b_blk >= 0) {
        while (backward_chunk(&B, x, BWB)) continue;
        backward_rest(&B, x, BWB);
    }
}

/* Define `static void NAME(const struct vtb_band *, const double *b,
 * double *x)`: blocks 0 and 1 of half-bandwidths BWA and BWB together,
 * CA chunks of block 0 with CB of block 1 at a time (band_solve_pair;
 * CA BWA : CB BWB the blocks' rows). */
#define VTB_BAND_PAIR_SOLVER(NAME, BWA, BWB, CA, CB)                                           \
    _Static_assert((CA) >= 1 && (CA) <= 8 && (CB) >= 1 && (CB) <= 8,                         \
                   "VTB_BAND_SCHEDULE writes out 8 steps");                                    \
    static void NAME(const struct vtb_band *band, const double *b, double *x)                  \
    {                                                                                          \
        band_solve_pair(band, 0, 1, b, x, BWA, BWB, CA, CB);                                   \
    }

/* The separator's rows (struct vtb_band), after every forward sweep of
 * the blocks before it: forward, then backward, leaving in sep_corr the
 * terms of its rows in the backward sweeps of the blocks it joins, the
 * twisted factor's halves 0 and 1 of half-bandwidth BW: the separator's
 * columns there are among their last BW rows (vtb_band_build), which the
 * halves' first backward rows read. */
VTB_BAND_INLINE void separator_solve(const struct vtb_band *sp, const double *b, double *x,
                                     const int BW)
{
    const int a = sp->block_start[sp->sep_block], e = sp->block_start[sp->sep_block + 1];
    const int *restrict perm = sp->perm, *restrict ptr = sp->sep_ptr, *restrict col = sp->sep_col,
                       *restrict mid = sp->sep_mid;
    const double *restrict val = sp->sep_val, *restrict dinv = sp->dinv;
    double *restrict w = sp->work, *restrict corr = sp->sep_corr;
    for (int i = a; i < e; ++i) {
        double acc = b[perm[i]];
        for (int q = ptr[i - a]; q < ptr[i - a + 1]; ++q) acc -= val[q] * w[col[q]];
        w[i] = acc;
    }
    for (int i = a; i < e; ++i) w[i] *= dinv[i];
    for (int h = 0; h < 2; ++h) {
        double *restrict c = corr + sp->block_start[h + 1] - BW;
        VTB_UNROLL
        for (int k = 0; k < BW; ++k) c[k] = 0.0;
    }
    for (int i = e - 1; i >= a; --i) {
        const double z = w[i];
        x[perm[i]] = z;
        for (int q = mid[i - a]; q < ptr[i - a + 1]; ++q) w[col[q]] -= val[q] * z;
        for (int q = ptr[i - a]; q < mid[i - a]; ++q) corr[col[q]] += val[q] * z;
    }
}

/* Solve the twisted factor (struct vtb_band_pair, twisted 1): the halves
 * 0 and 1 (half-bandwidth BW, at least BW rows each) and block 3 (BWB)
 * swept together, CA chunks of each half with CB of block 3 at a time
 * (their rows about CA BW : CB BWB) then chunk by chunk, three chains of
 * about a third of the rows each; the separator (block 2) between the
 * forward and the backward sweeps, whose terms enter the halves' first
 * backward chunk.  x may alias b. */
VTB_BAND_INLINE void band_solve_twist(const struct vtb_band *sp, const double *b, double *x,
                                      const int BW, const int BWB, const int CA, const int CB)
{
    struct band_sweep A, A2, B;
    sweep_start(&A, sp, 0, 0);
    sweep_start(&A2, sp, 1, 0);
    sweep_start(&B, sp, 3, 0);
    const int fwd_left = A.rows - A.i < A2.rows - A2.i ? A.rows - A.i : A2.rows - A2.i;
    for (int n = schedule_count(fwd_left, CA * BW, B.rows - B.i, CB * BWB); n > 0; --n) {
        VTB_BAND_SCHEDULE(forward_rows(&A, b, BW), forward_rows(&A2, b, BW),
                          forward_rows(&B, b, BWB));
    }
    for (int more = 1; more;)
        more = forward_chunk(&A, b, BW) | forward_chunk(&A2, b, BW) | forward_chunk(&B, b, BWB);
    forward_rest(&A, b, BW);
    forward_rest(&A2, b, BW);
    forward_rest(&B, b, BWB);
    separator_solve(sp, b, x, BW);
    sweep_start(&A, sp, 0, 1);
    sweep_start(&A2, sp, 1, 1);
    sweep_start(&B, sp, 3, 1);
    backward_rows_corr(&A, x, BW, sp->sep_corr + sp->block_start[0]);
    backward_rows_corr(&A2, x, BW, sp->sep_corr + sp->block_start[1]);
    const int bwd_left = A.i < A2.i ? A.i + 1 : A2.i + 1;
    for (int n = schedule_count(bwd_left, CA * BW, B.i + 1, CB * BWB); n > 0; --n) {
        VTB_BAND_SCHEDULE(backward_rows(&A, x, BW), backward_rows(&A2, x, BW),
                          backward_rows(&B, x, BWB));
    }
    for (int more = 1; more;)
        more = backward_chunk(&A, x, BW) | backward_chunk(&A2, x, BW) | backward_chunk(&B, x, BWB);
    backward_rest(&A, x, BW);
    backward_rest(&A2, x, BW);
    backward_rest(&B, x, BWB);
}

#if VTB_HAVE_PAIR
/* The halves' rows as pairs (struct vtb_band, twins): lane 0 of block 0,
 * lane 1 of block 1, each lane's arithmetic that of band_sweep's. */
typedef double band_twin __attribute__((vector_size(16)));

struct band_sweep2 {
    int rows, i;
    const int *perm; /* twin_perm: row i's lanes at 2 i, 2 i + 1 */
    const band_twin *f, *dinv;
    band_twin *w;
    band_twin r[VTB_BAND_MAX];
};

VTB_BAND_INLINE void sweep2_start(struct band_sweep2 *s, const struct vtb_band *sp, int backward)
{
    const int bw = sp->block_bw[0];
    s->rows = sp->block_start[1];
    s->perm = sp->twin_perm;
    s->dinv = (const band_twin *)(const void *)sp->twin_dinv;
    s->w = (band_twin *)(void *)sp->twin_work;
    s->i = backward ? s->rows - 1 : 0;
    s->f = (const band_twin *)(const void *)(backward ? sp->twin_bwd : sp->twin_fwd) +
           (backward ? (size_t)s->rows * bw : 0);
    for (int k = 0; k < VTB_BAND_MAX; ++k) s->r[k] = (band_twin){0.0, 0.0};
}

/* rows i of both halves (lane 1's at i + rows in the factor) */
#define VTB_TWIN_B_OF(s, b, i) ((band_twin){(b)[(s)->perm[2 * (i)]], (b)[(s)->perm[2 * (i) + 1]]})
#define VTB_TWIN_X_PUT(s, x, i, v)                                                             \
    ((x)[(s)->perm[2 * (i)]] = (v)[0], (x)[(s)->perm[2 * (i) + 1]] = (v)[1])
#define VTB_TWIN_CORR_OF(s, corr, i) ((band_twin){(corr)[i], (corr)[(s)->rows + (i)]})
VTB_BAND_SWEEPS(twin_, band_sweep2, band_twin, ((band_twin){0.0, 0.0}), VTB_TWIN_B_OF,
                VTB_TWIN_X_PUT, VTB_TWIN_CORR_OF)

/* band_solve_twist with the halves as twins: one sweep of pairs for both
 * (the same arithmetic lane by lane), with block 3 beside it; the
 * halves' last rows go to work for the separator. */
VTB_BAND_INLINE void band_solve_twins(const struct vtb_band *sp, const double *b, double *x,
                                      const int BW, const int BWB, const int CA, const int CB)
{
    struct band_sweep2 A;
    struct band_sweep B;
    sweep2_start(&A, sp, 0);
    sweep_start(&B, sp, 3, 0);
    for (int n = schedule_count(A.rows - A.i, CA * BW, B.rows - B.i, CB * BWB); n > 0; --n) {
        VTB_BAND_SCHEDULE(twin_forward_rows(&A, b, BW), (void)0, forward_rows(&B, b, BWB));
    }
    for (int more = 1; more;) more = twin_forward_chunk(&A, b, BW) | forward_chunk(&B, b, BWB);
    twin_forward_rest(&A, b, BW);
    forward_rest(&B, b, BWB);
    for (int i = A.rows - BW; i < A.rows; ++i) { /* at least BW rows */
        sp->work[i] = A.w[i][0];
        sp->work[A.rows + i] = A.w[i][1];
    }
    separator_solve(sp, b, x, BW);
    sweep2_start(&A, sp, 1);
    sweep_start(&B, sp, 3, 1);
    twin_backward_rows_corr(&A, x, BW, sp->sep_corr);
    for (int n = schedule_count(A.i + 1, CA * BW, B.i + 1, CB * BWB); n > 0; --n) {
        VTB_BAND_SCHEDULE(twin_backward_rows(&A, x, BW), (void)0,
                          backward_rows(&B, x, BWB));
    }
    for (int more = 1; more;) more = twin_backward_chunk(&A, x, BW) | backward_chunk(&B, x, BWB);
    twin_backward_rest(&A, x, BW);
    backward_rest(&B, x, BWB);
}
#endif

/* The twisted solve: with twins if the halves are kept so, else
 * band_solve_twist. */
VTB_BAND_INLINE void band_solve_twisted(const struct vtb_band *sp, const double *b, double *x,
                                        const int BW, const int BWB, const int CA, const int CB)
{
#if VTB_HAVE_PAIR
    if (sp->twins) {
        band_solve_twins(sp, b, x, BW, BWB, CA, CB);
        return;
    }
#endif
    band_solve_twist(sp, b, x, BW, BWB, CA, CB);
}

/* Define `static void NAME(const struct vtb_band *, const double *b,
 * double *x)`: the twisted factor (band_solve_twist) of halves of
 * half-bandwidth BW and a last block of BWB. */
#define VTB_BAND_TWIST_SOLVER(NAME, BW, BWB, CA, CB)                                           \
    _Static_assert((CA) >= 1 && (CA) <= 8 && (CB) >= 1 && (CB) <= 8,                         \
                   "VTB_BAND_SCHEDULE writes out 8 steps");                                    \
    static void NAME(const struct vtb_band *band, const double *b, double *x)                  \
    {                                                                                          \
        band_solve_twisted(band, b, x, BW, BWB, CA, CB);                                       \
    }

#endif
