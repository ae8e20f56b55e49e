/*
 * Sparse symmetric positive definite solver: factor once, solve many times.
 * The CHOLMOD shell: CHOLMOD factors (simplicial LDL'); each solver owns
 * its own cholmod_common, so solvers in different threads never share
 * state, and after the first solve vtb_spd_solve() allocates nothing.
 *
 * What solves, and who uses it:
 *  - vtb_spd_create_ordered(): the caller's ordering, solved over the
 *    factor as diagonal blocks of narrow bands (band_solver.c), with the
 *    caller's solve of a pair of blocks if it gave one
 *    (vtb_spd_set_band_pair).  This is the library's track solve: the
 *    rail's twisted ordering (rail_fe.c) gives blocks well within
 *    VTB_BAND_MAX and a separator of a few rows.  An ordering with a wider block is solved over the
 *    factor's envelope instead; the library's track never needs that,
 *    and it stays as the general case that keeps "any permutation solves
 *    correctly" true (tests/unit/test_track_solve.c checks it).
 *  - vtb_spd_create(): CHOLMOD's own ordering (AMD) and cholmod_solve2.
 *    The library does not call it: the tests and bench/ solve with it as
 *    the reference the track's solve is compared with.  It stays here, not
 *    in tests/, because it is the same factorisation with the same checks
 *    (positive definiteness, the inputs) as the ordered path, and a second
 *    CHOLMOD shell would repeat them.
 */
#ifndef VTB_SPARSE_SOLVER_H
#define VTB_SPARSE_SOLVER_H

#include <stddef.h>

#include "internal.h"

typedef struct vtb_spd vtb_spd;
struct vtb_band_pair;

/*
 * Build and factor the n x n symmetric matrix given by nnz triplets
 * (rows[k], cols[k], vals[k]).  Only the upper triangle (row <= col) is
 * read; entries below the diagonal are ignored, so a full symmetric list
 * may be passed.  Duplicates are summed.  On failure returns a negative
 * status, *out = NULL and a message in err (VTB_ERRMSG_SIZE bytes, may be
 * NULL): VTB_E_SOLVER if the matrix is not positive definite.
 */
VTB_HIDDEN int vtb_spd_create(size_t n, size_t nnz, const int *rows,
                              const int *cols, const double *vals,
                              vtb_spd **out, char *err);

/*
 * As vtb_spd_create(), with the ordering given: perm[k] is the row of A
 * that comes k-th in the factor (a permutation of 0..n-1).  CHOLMOD still
 * factors (simplicial LDL', no fill-reducing ordering of its own: P A P'
 * is built here and factored in CHOLMOD's natural ordering, or, if the
 * triplets repeat an entry, A with the ordering given); the
 * solves then run over the factor's envelope, copied out as contiguous
 * rows (forward) and columns (backward) with the permutation applied once:
 * no index per nonzero.  An ordering that makes A a band (or blocks of
 * bands) is what this is for; any permutation solves correctly, at the
 * cost of its envelope.
 */
VTB_HIDDEN int vtb_spd_create_ordered(size_t n, size_t nnz, const int *rows, const int *cols,
                                      const double *vals, const int *perm, vtb_spd **out,
                                      char *err);

/*
 * As vtb_spd_create_ordered(), for a matrix with the nonzero pattern that
 * like's was given with (the same rows and cols; other values): like's
 * ordering and CHOLMOD's symbolic analysis of it are reused, so that only
 * the numeric factorization runs.  The factor is the one that
 * vtb_spd_create_ordered() would make of the same input with like's
 * ordering.  like must come from vtb_spd_create_ordered() (VTB_E_INVALID
 * otherwise); n must be like's.
 */
VTB_HIDDEN int vtb_spd_create_like(const vtb_spd *like, size_t n, size_t nnz, const int *rows,
                                   const int *cols, const double *vals, vtb_spd **out,
                                   char *err);

/* The caller's solve of the band factor's blocks together, used when
 * they are pair's (band_solver.h: two blocks of half-bandwidths pair->bw,
 * or the twisted layout); NULL: block by block (a factor with a separator:
 * over the envelope).  pair must outlive s (a static one does). */
VTB_HIDDEN void vtb_spd_set_band_pair(vtb_spd *s, const struct vtb_band_pair *pair);

/* Solve A x = b; x and b may alias.  0 on success, VTB_E_SOLVER on a
 * CHOLMOD failure. */
VTB_HIDDEN int vtb_spd_solve(vtb_spd *s, const double *b, double *x);

/* The band factor's diagonal block that holds row `row` of A, and its
 * number of rows into *rows; -1 (and 0 rows) if the solves do not run
 * over bands, or the row is a separator's or in a block that it joins
 * (band_solver.h): the blocks returned couple with no other rows, so a
 * block's solve is a solve of A's rows and columns it holds. */
VTB_HIDDEN int vtb_spd_block_of(const vtb_spd *s, int row, int *rows);

/* The rows of A that block blk holds (as many as vtb_spd_block_of gave). */
VTB_HIDDEN const int *vtb_spd_block_rows(const vtb_spd *s, int blk);

/* x += A_blk^-1 b on block blk's rows of A alone (vtb_spd_block_of), the
 * other rows of x untouched; b is only read, x must not alias it. */
VTB_HIDDEN void vtb_spd_solve_block_add(const vtb_spd *s, int blk, const double *b, double *x);

/* Block blk's decay (vtb_band_block_decay; 1 if the solves do not run
 * over bands). */
VTB_HIDDEN double vtb_spd_block_decay(const vtb_spd *s, int blk);

/* vtb_spd_solve_block_add with b +0 outside the block's rows r0..r1 (its
 * order, vtb_spd_block_rows) and the responses cut w rows beyond them
 * (vtb_band_solve_block_add_near: a tridiagonal block's). */
VTB_HIDDEN void vtb_spd_solve_block_add_near(const vtb_spd *s, int blk, const double *b, double *x,
                                             int r0, int r1, int w);

/* Number of nonzeros in the factor L (diagonal included). */
VTB_HIDDEN size_t vtb_spd_factor_nnz(const vtb_spd *s);

/* Entries of the envelope the solves sweep (diagonal included): the
 * factor's nonzeros and the zeros between them; 0 for a solver of
 * vtb_spd_create(), which solves with cholmod_solve2. */
VTB_HIDDEN size_t vtb_spd_envelope_size(const vtb_spd *s);

VTB_HIDDEN void vtb_spd_free(vtb_spd *s);

#endif
