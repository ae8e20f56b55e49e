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
 * the widths come from the caller, never from a table in here.
 */
#ifndef VTB_BAND_SOLVER_H
#define VTB_BAND_SOLVER_H

#include <stddef.h>

#include "internal.h"

/* The widest band kept; a wider block leaves the solve to the envelope. */
#define VTB_BAND_MAX 8

/* The factor as diagonal blocks of narrow bands: block b is rows
 * block_start[b] .. block_start[b + 1] - 1 with half-bandwidth
 * block_bw[b]; row i of it keeps L[i][i - k] at
 * band_fwd[band_off[b] + (i - start) bw + k - 1] and L[i + k][i] at
 * band_bwd[...] likewise, zeros outside the block.  perm, dinv and work
 * are the owner's (the factor's ordering, 1 / D, n doubles of scratch). */
struct vtb_band {
    int n_blocks; /* 0: some block is wider than VTB_BAND_MAX */
    int *block_start, *block_bw;
    size_t *band_off;
    double *band_fwd, *band_bwd;
    const int *perm;
    const double *dinv;
    double *work;
};

/* A solve of blocks 0 and 1 together, for the half-bandwidths bw[0] and
 * bw[1] (VTB_BAND_PAIR_SOLVER makes one). */
struct vtb_band_pair {
    int bw[2];
    void (*solve)(const struct vtb_band *band, const double *b, double *x);
};

/* Split the envelope of an n x n unit lower factor (row i holds columns
 * row_first[i] .. i - 1 from row_val + row_start[i]) into diagonal blocks
 * (a row's envelope never reaches back before its block) and copy each
 * into a band of its own width.  VTB_OK (n_blocks 0 if a block is too
 * wide) or VTB_E_NOMEM. */
VTB_HIDDEN int vtb_band_build(struct vtb_band *band, int n, const int *row_first,
                              const size_t *row_start, const double *row_val);
VTB_HIDDEN void vtb_band_free(struct vtb_band *band);

/* x = A^-1 b, x and b may alias: with pair's solve when the blocks are
 * exactly its two (pair may be NULL), else block by block. */
VTB_HIDDEN void vtb_band_solve(const struct vtb_band *band, const struct vtb_band_pair *pair,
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

/* Forward (L y = P b): BW rows, which the block has left (forward_chunk:
 * if it has them).  The chain from one row to the next is one multiply
 * and one subtract, the newest term coming last. */
VTB_BAND_INLINE void forward_rows(struct band_sweep *s, const double *b, const int BW)
{
    VTB_UNROLL
    for (int c = 0; c < BW; ++c, s->f += BW) {
        double acc = b[s->perm[s->i + c]];
        VTB_UNROLL
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW];
        s->r[c] = acc;
        s->w[s->i + c] = acc;
    }
    s->i += BW;
}

VTB_BAND_INLINE int forward_chunk(struct band_sweep *s, const double *b, const int BW)
{
    if (s->i + BW > s->rows) return 0;
    forward_rows(s, b, BW);
    return 1;
}

/* The last rows of the forward sweep, fewer than BW. */
VTB_BAND_INLINE void forward_rest(struct band_sweep *s, const double *b, const int BW)
{
    for (; s->i < s->rows; ++s->i, s->f += BW) {
        const int i = s->i;
        double acc = b[s->perm[i]];
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * (i - 1 - k >= 0 ? s->w[i - 1 - k] : 0.0);
        s->w[i] = acc;
    }
}

/* Backward (D L' z = y, x = P' z): BW rows from the end, which are left
 * (backward_chunk: if they are). */
VTB_BAND_INLINE void backward_rows(struct band_sweep *s, double *x, const int BW)
{
    VTB_UNROLL
    for (int c = 0; c < BW; ++c) {
        s->f -= BW;
        const int i = s->i - c;
        double acc = s->w[i] * s->dinv[i];
        VTB_UNROLL
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW];
        s->r[c] = acc;
        x[s->perm[i]] = acc;
    }
    s->i -= BW;
}

VTB_BAND_INLINE int backward_chunk(struct band_sweep *s, double *x, const int BW)
{
    if (s->i - BW + 1 < 0) return 0;
    backward_rows(s, x, BW);
    return 1;
}

/* The first rows, fewer than BW; the chunks' last rows, which they kept
 * in r alone, go to w first (none if there was no chunk). */
VTB_BAND_INLINE void backward_rest(struct band_sweep *s, double *x, const int BW)
{
    for (int c = 0; c < BW; ++c)
        if (s->i + BW - c < s->rows) s->w[s->i + BW - c] = s->r[c];
    for (; s->i >= 0; --s->i) {
        const int i = s->i;
        s->f -= BW;
        double acc = s->w[i] * s->dinv[i];
        for (int k = BW - 1; k >= 0; --k)
            acc -= s->f[k] * (i + 1 + k < s->rows ? s->w[i + 1 + k] : 0.0);
        s->w[i] = acc;
        x[s->perm[i]] = acc;
    }
}

/* Whether block B is behind block A in proportion to their rows (done:
 * the rows each has swept). */
VTB_BAND_INLINE int lagging(const struct band_sweep *A, int a_done, const struct band_sweep *B,
                        int b_done)
{
    return (long long)b_done * A->rows <= (long long)a_done * B->rows;
}

/* band_solve_pair's fixed schedule: chunk c of a (if c < CA), then chunk
 * c of b (if c < CB), for c = 0 .. 7, written out (a loop over c, even
 * with VTB_UNROLL, stays a loop with tests in it). */
#define VTB_PAIR_STEP(c, STEP_A, STEP_B)                                                       \
    do {                                                                                       \
        if ((c) < CA) STEP_A;                                                                  \
        if ((c) < CB) STEP_B;                                                                  \
    } while (0)
#define VTB_PAIR_SCHEDULE(STEP_A, STEP_B)                                                      \
    do {                                                                                       \
        VTB_PAIR_STEP(0, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(1, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(2, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(3, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(4, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(5, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(6, STEP_A, STEP_B);                                                      \
        VTB_PAIR_STEP(7, STEP_A, STEP_B);                                                      \
    } while (0)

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
        while (A.i + CA * BWA <= A.rows && B.i + CB * BWB <= B.rows) {
            VTB_PAIR_SCHEDULE(forward_rows(&A, b, BWA), forward_rows(&B, b, BWB));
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
        while (A.i - CA * BWA + 1 >= 0 && B.i - CB * BWB + 1 >= 0) {
            VTB_PAIR_SCHEDULE(backward_rows(&A, x, BWA), backward_rows(&B, x, BWB));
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
                   "VTB_PAIR_SCHEDULE writes out 8 steps");                                    \
    static void NAME(const struct vtb_band *band, const double *b, double *x)                  \
    {                                                                                          \
        band_solve_pair(band, 0, 1, b, x, BWA, BWB, CA, CB);                                   \
    }

#endif
