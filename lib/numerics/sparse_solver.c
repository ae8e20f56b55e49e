/* CHOLMOD behind the small factor-once / solve-many interface. */
#include "sparse_solver.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

struct vtb_spd {
    cholmod_common common;
    cholmod_factor *L;
    cholmod_dense *B;
    cholmod_dense *X; /* reused by cholmod_solve2 */
    cholmod_dense *Y; /* workspace of cholmod_solve2 */
    cholmod_dense *E; /* workspace of cholmod_solve2 */
    size_t n;
    size_t y_rows; /* rows of Y as cholmod_solve2 allocated it */
    /* The envelope solve of vtb_spd_create_ordered (NULL otherwise): the
     * strictly lower factor by rows (row i holds columns row_first[i] ..
     * i-1 from row_val + row_start[i]) for the forward sweep and by columns
     * (column j holds rows j+1 .. col_last[j] from col_val + col_start[j])
     * for the backward one, so that both are contiguous dot products. */
    int *perm; /* factor position k holds row perm[k] of A */
    int *row_first, *col_last;
    size_t *row_start, *col_start;
    double *row_val, *col_val, *dinv, *work;
    size_t envelope;
    /* The same factor as diagonal blocks of narrow bands (0 blocks if some
     * block is wider than BAND_MAX): block b is rows block_start[b] ..
     * block_start[b + 1] - 1 with half-bandwidth block_bw[b]; row i of it
     * keeps L[i][i - k] at band_fwd[band_off[b] + (i - start) bw + k - 1]
     * and L[i + k][i] at band_bwd[...] likewise, zeros outside the block. */
    int n_blocks;
    int *block_start, *block_bw;
    size_t *band_off;
    double *band_fwd, *band_bwd;
};

#define BAND_MAX 8

/* Entries of the unit lower factor below this are kept as zeros.  Round a
 * ring the factor's fill between the two sides of the zig-zag decays like
 * the rail's response, by ~1e-16 every 15 spans, and reaches the subnormal
 * range (slow arithmetic: a ring solve 4x slower) past ~300 spans; an
 * entry this small changes no sum of O(1) coefficients times the solution
 * by as much as its last bit. */
#define FACTOR_FLUSH 1e-200

/* Full unrolling of the band sweeps' short loops of constant length. */
#if defined(__GNUC__) && !defined(__clang__)
#define VTB_UNROLL _Pragma("GCC unroll 8")
#else
#define VTB_UNROLL
#endif

void vtb_spd_free(vtb_spd *s)
{
    if (s == NULL) return;
    cholmod_free_factor(&s->L, &s->common);
    cholmod_free_dense(&s->B, &s->common);
    cholmod_free_dense(&s->X, &s->common);
    cholmod_free_dense(&s->Y, &s->common);
    cholmod_free_dense(&s->E, &s->common);
    cholmod_finish(&s->common);
    free(s->perm);
    free(s->row_first);
    free(s->col_last);
    free(s->row_start);
    free(s->col_start);
    free(s->row_val);
    free(s->col_val);
    free(s->dinv);
    free(s->work);
    free(s->block_start);
    free(s->block_bw);
    free(s->band_off);
    free(s->band_fwd);
    free(s->band_bwd);
    free(s);
}

/* A simplicial LDL' factor is positive definite iff every D entry is; a D
 * entry at round-off level against the largest means the matrix is
 * singular in floating point, and solves would amplify round-off ~1e16. */
static int factor_is_positive_definite(const cholmod_factor *L)
{
    const int *colp = L->p;
    const double *val = L->x;
    double dmax = 0.0;
    for (size_t j = 0; j < L->n; ++j) {
        double d = val[colp[j]];
        if (!(d > 0.0)) return 0;
        if (d > dmax) dmax = d;
    }
    const double floor_d = (double)L->n * DBL_EPSILON * dmax;
    for (size_t j = 0; j < L->n; ++j)
        if (!(val[colp[j]] > floor_d)) return 0;
    return 1;
}

static cholmod_sparse *upper_triangle_csc(size_t n, size_t nnz, const int *rows,
                                          const int *cols, const double *vals,
                                          cholmod_common *c)
{
    cholmod_triplet *T = cholmod_allocate_triplet(n, n, nnz, 1, CHOLMOD_REAL, c);
    if (T == NULL) return NULL;
    int *ti = T->i, *tj = T->j;
    double *tx = T->x;
    size_t m = 0;
    for (size_t k = 0; k < nnz; ++k) {
        if (rows[k] > cols[k]) continue;
        ti[m] = rows[k];
        tj[m] = cols[k];
        tx[m] = vals[k];
        ++m;
    }
    T->nnz = m;
    cholmod_sparse *A = cholmod_triplet_to_sparse(T, m, c);
    cholmod_free_triplet(&T, c);
    return A;
}

/* Split the envelope into diagonal blocks (a row's envelope never reaches
 * back before its block) and copy each into a band of its own width. */
static int build_bands(vtb_spd *s)
{
    const int n = (int)s->n;
    int *reach = malloc((size_t)n * sizeof(int)); /* min row_first over rows >= i */
    s->block_start = malloc(((size_t)n + 1) * sizeof(int));
    s->block_bw = malloc((size_t)n * sizeof(int));
    s->band_off = malloc(((size_t)n + 1) * sizeof(size_t));
    if (reach == NULL || s->block_start == NULL || s->block_bw == NULL || s->band_off == NULL) {
        free(reach);
        return VTB_E_NOMEM;
    }
    int m = n;
    for (int i = n - 1; i >= 0; --i) {
        if (s->row_first[i] < m) m = s->row_first[i];
        reach[i] = m;
    }
    int nb = 0;
    size_t total = 0;
    for (int start = 0; start < n;) {
        int end = start + 1;
        while (end < n && reach[end] < end) ++end;
        int bw = 0;
        for (int i = start; i < end; ++i)
            if (i - s->row_first[i] > bw) bw = i - s->row_first[i];
        s->block_start[nb] = start;
        s->block_bw[nb] = bw;
        s->band_off[nb] = total;
        total += (size_t)(end - start) * (size_t)bw;
        ++nb;
        if (bw > BAND_MAX) { /* too wide: the envelope sweep serves */
            free(reach);
            s->n_blocks = 0;
            return VTB_OK;
        }
        start = end;
    }
    free(reach);
    s->block_start[nb] = n;
    s->band_off[nb] = total;
    s->band_fwd = calloc(total + 1, sizeof(double));
    s->band_bwd = calloc(total + 1, sizeof(double));
    if (s->band_fwd == NULL || s->band_bwd == NULL) return VTB_E_NOMEM;
    for (int b = 0; b < nb; ++b) {
        const int start = s->block_start[b], bw = s->block_bw[b];
        for (int i = start; i < s->block_start[b + 1]; ++i) {
            const double *l = s->row_val + s->row_start[i] - s->row_first[i];
            for (int j = s->row_first[i]; j < i; ++j) {
                const int k = i - j;
                s->band_fwd[s->band_off[b] + (size_t)(i - start) * bw + k - 1] = l[j];
                s->band_bwd[s->band_off[b] + (size_t)(j - start) * bw + k - 1] = l[j];
            }
        }
    }
    s->n_blocks = nb;
    return VTB_OK;
}

/* Copy the simplicial LDL' factor into the envelope layout. */
static int build_envelope(vtb_spd *s)
{
    const cholmod_factor *L = s->L;
    const size_t n = s->n;
    const int *colp = L->p, *count = L->nz, *ri = L->i, *lp = L->Perm;
    const double *lx = L->x;
    s->perm = malloc(n * sizeof(int));
    s->row_first = malloc(n * sizeof(int));
    s->col_last = malloc(n * sizeof(int));
    s->row_start = malloc((n + 1) * sizeof(size_t));
    s->col_start = malloc((n + 1) * sizeof(size_t));
    s->dinv = malloc(n * sizeof(double));
    s->work = malloc(n * sizeof(double));
    if (s->perm == NULL || s->row_first == NULL || s->col_last == NULL ||
        s->row_start == NULL || s->col_start == NULL || s->dinv == NULL || s->work == NULL)
        return VTB_E_NOMEM;
    for (size_t i = 0; i < n; ++i) {
        s->perm[i] = lp != NULL ? lp[i] : (int)i;
        s->row_first[i] = (int)i;
        s->col_last[i] = (int)i;
    }
    for (size_t j = 0; j < n; ++j) {
        s->dinv[j] = 1.0 / lx[colp[j]];
        for (int q = colp[j] + 1; q < colp[j] + count[j]; ++q) {
            int i = ri[q];
            if (s->row_first[i] > (int)j) s->row_first[i] = (int)j;
            if (s->col_last[j] < i) s->col_last[j] = i;
        }
    }
    s->row_start[0] = s->col_start[0] = 0;
    for (size_t i = 0; i < n; ++i) {
        s->row_start[i + 1] = s->row_start[i] + (i - (size_t)s->row_first[i]);
        s->col_start[i + 1] = s->col_start[i] + ((size_t)s->col_last[i] - i);
    }
    s->row_val = calloc(s->row_start[n] + 1, sizeof(double));
    s->col_val = calloc(s->col_start[n] + 1, sizeof(double));
    if (s->row_val == NULL || s->col_val == NULL) return VTB_E_NOMEM;
    for (size_t j = 0; j < n; ++j)
        for (int q = colp[j] + 1; q < colp[j] + count[j]; ++q) {
            size_t i = (size_t)ri[q];
            const double v = fabs(lx[q]) < FACTOR_FLUSH ? 0.0 : lx[q];
            s->row_val[s->row_start[i] + (j - (size_t)s->row_first[i])] = v;
            s->col_val[s->col_start[j] + (i - j - 1)] = v;
        }
    s->envelope = n + s->row_start[n];
    return build_bands(s);
}

static int spd_create(size_t n, size_t nnz, const int *rows, const int *cols,
                      const double *vals, const int *perm, vtb_spd **out, char *err)
{
    if (out == NULL) return VTB_E_NULL;
    *out = NULL;
    if (n == 0 || rows == NULL || cols == NULL || vals == NULL)
        return vtb_fail(err, VTB_E_INVALID, "sparse matrix: empty or NULL input");
    for (size_t k = 0; k < nnz; ++k) {
        if (rows[k] < 0 || cols[k] < 0 || (size_t)rows[k] >= n || (size_t)cols[k] >= n)
            return vtb_fail(err, VTB_E_RANGE,
                            "sparse matrix: entry %zu at (%d, %d) outside %zu x %zu", k,
                            rows[k], cols[k], n, n);
        if (!vtb_finite(vals[k]))
            return vtb_fail(err, VTB_E_NUMERIC, "sparse matrix: entry %zu is not finite", k);
    }

    vtb_spd *s = calloc(1, sizeof *s);
    if (s == NULL) return vtb_fail(err, VTB_E_NOMEM, "sparse solver: out of memory");
    s->n = n;
    cholmod_start(&s->common);
    s->common.print = 0;
    s->common.supernodal = CHOLMOD_SIMPLICIAL; /* banded and small: LDL' is fastest */
    s->common.final_ll = 0;

    if (perm != NULL) {
        /* exactly the caller's ordering: no postordering of the etree */
        s->common.nmethods = 1;
        s->common.method[0].ordering = CHOLMOD_GIVEN;
        s->common.postorder = 0;
    }

    cholmod_sparse *A = upper_triangle_csc(n, nnz, rows, cols, vals, &s->common);
    if (A == NULL) {
        vtb_spd_free(s);
        return vtb_fail(err, VTB_E_NOMEM, "sparse solver: cannot build the matrix");
    }
    s->L = perm != NULL ? cholmod_analyze_p(A, (int *)perm, NULL, 0, &s->common)
                        : cholmod_analyze(A, &s->common);
    int ok = s->L != NULL && cholmod_factorize(A, s->L, &s->common);
    cholmod_free_sparse(&A, &s->common);
    if (!ok || s->common.status == CHOLMOD_OUT_OF_MEMORY) {
        int status = s->common.status == CHOLMOD_OUT_OF_MEMORY ? VTB_E_NOMEM : VTB_E_SOLVER;
        vtb_spd_free(s);
        return vtb_fail(err, status, "sparse solver: factorization failed (%s)",
                        status == VTB_E_NOMEM ? "out of memory" : "CHOLMOD error");
    }
    if (s->common.status == CHOLMOD_NOT_POSDEF || s->L->is_super ||
        !factor_is_positive_definite(s->L)) {
        vtb_spd_free(s);
        return vtb_fail(err, VTB_E_SOLVER,
                        "sparse solver: the %zu x %zu matrix is not positive definite", n,
                        n);
    }
    if (perm != NULL) {
        if (build_envelope(s) != VTB_OK) {
            vtb_spd_free(s);
            return vtb_fail(err, VTB_E_NOMEM, "sparse solver: out of memory");
        }
        *out = s;
        return VTB_OK;
    }
    s->B = cholmod_zeros(n, 1, CHOLMOD_REAL, &s->common);
    if (s->B == NULL) {
        vtb_spd_free(s);
        return vtb_fail(err, VTB_E_NOMEM, "sparse solver: out of memory");
    }
    /* One solve now so that X, Y and E exist before any time loop. */
    if (!cholmod_solve2(CHOLMOD_A, s->L, s->B, NULL, &s->X, NULL, &s->Y, &s->E,
                        &s->common)) {
        int status = s->common.status == CHOLMOD_OUT_OF_MEMORY ? VTB_E_NOMEM : VTB_E_SOLVER;
        vtb_spd_free(s);
        return vtb_fail(err, status, "sparse solver: first solve failed (%s)",
                        status == VTB_E_NOMEM ? "out of memory" : "CHOLMOD error");
    }
    s->y_rows = s->Y != NULL ? s->Y->nzmax / n : 0;
    *out = s;
    return VTB_OK;
}

int vtb_spd_create(size_t n, size_t nnz, const int *rows, const int *cols,
                   const double *vals, vtb_spd **out, char *err)
{
    return spd_create(n, nnz, rows, cols, vals, NULL, out, err);
}

int vtb_spd_create_ordered(size_t n, size_t nnz, const int *rows, const int *cols,
                           const double *vals, const int *perm, vtb_spd **out, char *err)
{
    if (out == NULL) return VTB_E_NULL;
    *out = NULL;
    if (perm == NULL)
        return vtb_fail(err, VTB_E_INVALID, "sparse solver: NULL ordering");
    /* a permutation: every row exactly once */
    unsigned char *seen = calloc(n > 0 ? n : 1, 1);
    if (seen == NULL) return vtb_fail(err, VTB_E_NOMEM, "sparse solver: out of memory");
    for (size_t k = 0; k < n; ++k) {
        if (perm[k] < 0 || (size_t)perm[k] >= n || seen[perm[k]]) {
            free(seen);
            return vtb_fail(err, VTB_E_INVALID,
                            "sparse solver: the ordering is not a permutation of 0..%zu "
                            "(entry %zu)",
                            n - 1, k);
        }
        seen[perm[k]] = 1;
    }
    free(seen);
    return spd_create(n, nnz, rows, cols, vals, perm, out, err);
}

/* L D L' w = w in place, over the envelope. */
static void envelope_solve(const vtb_spd *s, double *restrict w)
{
    const int n = (int)s->n;
    const int *restrict first = s->row_first, *restrict last = s->col_last;
    const size_t *restrict row_st = s->row_start, *restrict col_st = s->col_start;
    const double *restrict rv = s->row_val, *restrict cv = s->col_val, *restrict dinv = s->dinv;
    for (int i = 0; i < n; ++i) {
        const double *restrict l = rv + row_st[i] - first[i];
        double acc = w[i];
        for (int j = first[i]; j < i; ++j) acc -= l[j] * w[j];
        w[i] = acc;
    }
    for (int j = n - 1; j >= 0; --j) {
        const double *restrict l = cv + col_st[j] - (j + 1);
        double acc = w[j] * dinv[j];
        for (int i = j + 1; i <= last[j]; ++i) acc -= l[i] * w[i];
        w[j] = acc;
    }
}

/* One block's sweep in progress: the next row i, its coefficients f, and
 * the last values in r, row j's in slot j % BW (forward) or
 * (rows - 1 - j) % BW (backward).  Kept in the caller's registers: every
 * use is inlined with BW a constant. */
struct band_sweep {
    int rows, i;
    const int *perm;
    const double *f, *dinv;
    double *w;
    double r[BAND_MAX];
};

#define BAND_INLINE static inline __attribute__((always_inline))

BAND_INLINE void sweep_start(struct band_sweep *s, const vtb_spd *sp, int blk, int backward)
{
    const int start = sp->block_start[blk], bw = sp->block_bw[blk];
    s->rows = sp->block_start[blk + 1] - start;
    s->perm = sp->perm + start;
    s->dinv = sp->dinv + start;
    s->w = sp->work + start;
    s->i = backward ? s->rows - 1 : 0;
    s->f = backward ? sp->band_bwd + sp->band_off[blk] + (size_t)s->rows * bw
                    : sp->band_fwd + sp->band_off[blk];
    for (int k = 0; k < BAND_MAX; ++k) s->r[k] = 0.0;
}

/* Forward (L y = P b): BW rows, if the block has them left.  The chain
 * from one row to the next is one multiply and one subtract, the newest
 * term coming last. */
BAND_INLINE int forward_chunk(struct band_sweep *s, const double *b, const int BW)
{
    if (s->i + BW > s->rows) return 0;
    VTB_UNROLL
    for (int c = 0; c < BW; ++c, s->f += BW) {
        double acc = b[s->perm[s->i + c]];
        VTB_UNROLL
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW];
        s->r[c] = acc;
        s->w[s->i + c] = acc;
    }
    s->i += BW;
    return 1;
}

/* The last rows of the forward sweep, fewer than BW. */
BAND_INLINE void forward_rest(struct band_sweep *s, const double *b, const int BW)
{
    for (; s->i < s->rows; ++s->i, s->f += BW) {
        const int i = s->i;
        double acc = b[s->perm[i]];
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * (i - 1 - k >= 0 ? s->w[i - 1 - k] : 0.0);
        s->w[i] = acc;
    }
}

/* Backward (D L' z = y, x = P' z): BW rows from the end, if left. */
BAND_INLINE int backward_chunk(struct band_sweep *s, double *x, const int BW)
{
    if (s->i - BW + 1 < 0) return 0;
    VTB_UNROLL
    for (int c = 0; c < BW; ++c) {
        s->f -= BW;
        const int i = s->i - c;
        double acc = s->w[i] * s->dinv[i];
        VTB_UNROLL
        for (int k = BW - 1; k >= 0; --k) acc -= s->f[k] * s->r[(c - 1 - k + 2 * BW) % BW];
        s->r[c] = acc;
        s->w[i] = acc;
        x[s->perm[i]] = acc;
    }
    s->i -= BW;
    return 1;
}

BAND_INLINE void backward_rest(struct band_sweep *s, double *x, const int BW)
{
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
BAND_INLINE int lagging(const struct band_sweep *A, int a_done, const struct band_sweep *B,
                        int b_done)
{
    return (long long)b_done * A->rows <= (long long)a_done * B->rows;
}

/* Solve blocks a and b (half-bandwidths BWA, BWB) together: the two
 * sweeps' chains are independent, so interleaving their rows keeps the
 * processor busy while each row waits for the one before.  b < 0: block a
 * alone.  Every forward sweep ends before a backward one starts, so x may
 * alias b. */
BAND_INLINE void band_solve_pair(const vtb_spd *sp, int a, int b_blk, const double *b, double *x,
                                 const int BWA, const int BWB)
{
    struct band_sweep A, B;
    sweep_start(&A, sp, a, 0);
    if (b_blk >= 0) sweep_start(&B, sp, b_blk, 0);
    else B.rows = B.i = 0;
    while (forward_chunk(&A, b, BWA))
        while (lagging(&A, A.i, &B, B.i) && forward_chunk(&B, b, BWB)) continue;
    forward_rest(&A, b, BWA);
    if (b_blk >= 0) {
        while (forward_chunk(&B, b, BWB)) continue;
        forward_rest(&B, b, BWB);
    }
    sweep_start(&A, sp, a, 1);
    if (b_blk >= 0) sweep_start(&B, sp, b_blk, 1);
    else B.rows = 0, B.i = -1;
    while (backward_chunk(&A, x, BWA))
        while (lagging(&A, A.rows - 1 - A.i, &B, B.rows - 1 - B.i) && backward_chunk(&B, x, BWB))
            continue;
    backward_rest(&A, x, BWA);
    if (b_blk >= 0) {
        while (backward_chunk(&B, x, BWB)) continue;
        backward_rest(&B, x, BWB);
    }
}

/* A block of the diagonal alone (half-bandwidth 0). */
static void diagonal_solve(const vtb_spd *sp, int blk, const double *b, double *x)
{
    const int start = sp->block_start[blk], rows = sp->block_start[blk + 1] - start;
    const int *perm = sp->perm + start;
    for (int i = 0; i < rows; ++i) x[perm[i]] = b[perm[i]] * sp->dinv[start + i];
}

static void band_solve_one(const vtb_spd *sp, int blk, const double *b, double *x)
{
    switch (sp->block_bw[blk]) {
    case 0: diagonal_solve(sp, blk, b, x); break;
    case 1: band_solve_pair(sp, blk, -1, b, x, 1, 1); break;
    case 2: band_solve_pair(sp, blk, -1, b, x, 2, 2); break;
    case 3: band_solve_pair(sp, blk, -1, b, x, 3, 3); break;
    case 4: band_solve_pair(sp, blk, -1, b, x, 4, 4); break;
    case 5: band_solve_pair(sp, blk, -1, b, x, 5, 5); break;
    case 6: band_solve_pair(sp, blk, -1, b, x, 6, 6); break;
    case 7: band_solve_pair(sp, blk, -1, b, x, 7, 7); break;
    default: band_solve_pair(sp, blk, -1, b, x, BAND_MAX, BAND_MAX); break;
    }
}

/* x = A^-1 b block by block; the track's two bands (bending 5 and axial 2
 * round the ring, 3 and 1 along a long track: vtb_fe_band_ordering)
 * together.  A block's sweeps read and write only
 * its own rows of b and x (the blocks do not couple), so x may alias b. */
static void band_solve_all(const vtb_spd *s, const double *b, double *x)
{
    if (s->n_blocks == 2 && s->block_bw[0] == 5 && s->block_bw[1] == 2) { /* ring */
        band_solve_pair(s, 0, 1, b, x, 5, 2);
        return;
    }
    if (s->n_blocks == 2 && s->block_bw[0] == 3 && s->block_bw[1] == 1) { /* long track */
        band_solve_pair(s, 0, 1, b, x, 3, 1);
        return;
    }
    for (int blk = 0; blk < s->n_blocks; ++blk) band_solve_one(s, blk, b, x);
}

/* cholmod_solve2 (CHOLMOD 3) allocates its simplicial workspace Y as
 * y_rows x n, then leaves Y->nrow and Y->d at the width of the last block of
 * right-hand sides it solved; the next call finds Y "the wrong size" and
 * reallocates it, once a solve.  Giving Y back the shape it was allocated
 * with lets the reuse work.  Should a CHOLMOD lay Y out otherwise, the
 * shapes simply don't match and CHOLMOD reallocates, as before. */
static void restore_workspace_shape(vtb_spd *s)
{
    if (s->Y != NULL && s->y_rows > 0 && s->Y->nzmax >= s->y_rows * s->n) {
        s->Y->nrow = s->y_rows;
        s->Y->d = s->y_rows;
        s->Y->ncol = s->n;
    }
}

int vtb_spd_solve(vtb_spd *s, const double *b, double *x)
{
    if (s->perm != NULL) {
        if (s->n_blocks > 0) {
            band_solve_all(s, b, x);
            return VTB_OK;
        }
        const size_t n = s->n;
        const int *restrict perm = s->perm;
        double *restrict w = s->work;
        for (size_t k = 0; k < n; ++k) w[k] = b[perm[k]];
        envelope_solve(s, w);
        for (size_t k = 0; k < n; ++k) x[perm[k]] = w[k];
        return VTB_OK;
    }
    memcpy(s->B->x, b, s->n * sizeof(double));
    restore_workspace_shape(s);
    if (!cholmod_solve2(CHOLMOD_A, s->L, s->B, NULL, &s->X, NULL, &s->Y, &s->E,
                        &s->common))
        return VTB_E_SOLVER;
    memcpy(x, s->X->x, s->n * sizeof(double));
    return VTB_OK;
}

size_t vtb_spd_factor_nnz(const vtb_spd *s)
{
    const int *count = s->L->nz;
    size_t total = 0;
    for (size_t j = 0; j < s->L->n; ++j) total += (size_t)count[j];
    return total;
}

size_t vtb_spd_envelope_size(const vtb_spd *s)
{
    return s->perm != NULL ? s->envelope : 0;
}
