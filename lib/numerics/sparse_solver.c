/* CHOLMOD behind the small factor-once / solve-many interface. */
#include "sparse_solver.h"

#include "band_solver.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

struct vtb_spd {
    cholmod_common common;
    cholmod_factor *L;
    /* CHOLMOD's symbolic analysis of the caller's ordering, before the
     * numeric factorization (vtb_spd_create_like factors with a copy) */
    cholmod_factor *symbolic;
    /* 1: CHOLMOD factored P A P', built here, in its natural ordering (the
     * caller's ordering is perm); 0: A, in its own or the given ordering */
    int natural;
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
    /* The same factor as diagonal blocks of narrow bands (band_solver.h),
     * and the caller's solve of its two blocks together (NULL: none). */
    struct vtb_band band;
    const struct vtb_band_pair *pair;
};

/* Entries of the unit lower factor below this are kept as zeros.  Round a
 * ring the factor's fill between the two sides of the zig-zag decays like
 * the rail's response, by ~1e-16 every 15 spans, and reaches the subnormal
 * range (slow arithmetic: a ring solve 4x slower) past ~300 spans; an
 * entry this small changes no sum of O(1) coefficients times the solution
 * by as much as its last bit. */
#define FACTOR_FLUSH 1e-200

void vtb_spd_free(vtb_spd *s)
{
    if (s == NULL) return;
    cholmod_free_factor(&s->L, &s->common);
    cholmod_free_factor(&s->symbolic, &s->common);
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
    vtb_band_free(&s->band);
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

/* The upper triangle of P A P' (perm[k]: the row of A that comes k-th;
 * NULL: A itself) as CSC directly, each column in increasing rows: the
 * sorted, packed matrix that CHOLMOD's cholmod_triplet_to_sparse, and for
 * an ordering the permuting transposes of its analysis and factorization,
 * make of it (an entry met once is copied), without those transposes.
 * Entries below A's diagonal are ignored.  NULL with *general = 1 when an
 * entry comes twice (duplicates are summed: the general path), NULL with
 * *general = 0 when out of memory. */
static cholmod_sparse *upper_csc_sorted(size_t n, size_t nnz, const int *rows, const int *cols,
                                        const double *vals, const int *perm, cholmod_common *c,
                                        int *general)
{
    *general = 0;
    size_t m = 0;
    for (size_t k = 0; k < nnz; ++k) m += rows[k] <= cols[k];
    int *pinv = malloc(n * sizeof(int)), *row_ptr = calloc(n + 1, sizeof(int));
    int *t_col = malloc((m > 0 ? m : 1) * sizeof(int));
    double *t_val = malloc((m > 0 ? m : 1) * sizeof(double));
    cholmod_sparse *A = NULL;
    if (pinv == NULL || row_ptr == NULL || t_col == NULL || t_val == NULL) goto done;
    for (size_t k = 0; k < n; ++k) pinv[perm != NULL ? perm[k] : (int)k] = (int)k;
    /* by rows of P A P' first, then by columns in that order: each
     * column's rows come increasing */
    for (size_t k = 0; k < nnz; ++k)
        if (rows[k] <= cols[k]) {
            int a = pinv[rows[k]], b = pinv[cols[k]];
            ++row_ptr[(a < b ? a : b) + 1];
        }
    for (size_t i = 0; i < n; ++i) row_ptr[i + 1] += row_ptr[i];
    for (size_t k = 0; k < nnz; ++k)
        if (rows[k] <= cols[k]) {
            int a = pinv[rows[k]], b = pinv[cols[k]];
            int q = row_ptr[a < b ? a : b]++;
            t_col[q] = a < b ? b : a;
            t_val[q] = vals[k];
        }
    /* row_ptr[i] is now row i + 1's start */
    A = cholmod_allocate_sparse(n, n, m, 1, 1, 1, CHOLMOD_REAL, c);
    if (A == NULL) goto done;
    int *ap = A->p, *ai = A->i;
    double *ax = A->x;
    memset(ap, 0, (n + 1) * sizeof(int));
    for (size_t q = 0; q < m; ++q) ++ap[t_col[q] + 1];
    for (size_t j = 0; j < n; ++j) ap[j + 1] += ap[j];
    /* ap[j] runs as column j's fill position, then is shifted back */
    for (size_t i = 0, q = 0; i < n; ++i)
        for (; q < (size_t)row_ptr[i]; ++q) {
            int at = ap[t_col[q]]++;
            ai[at] = (int)i;
            ax[at] = t_val[q];
        }
    for (size_t j = n; j > 0; --j) ap[j] = ap[j - 1];
    ap[0] = 0;
    for (size_t j = 0; j < n && A != NULL; ++j)
        for (int q = ap[j] + 1; q < ap[j + 1]; ++q)
            if (ai[q - 1] == ai[q]) {
                cholmod_free_sparse(&A, c);
                *general = 1;
                break;
            }
done:
    free(pinv);
    free(row_ptr);
    free(t_col);
    free(t_val);
    return A;
}

static cholmod_sparse *upper_triangle_csc(size_t n, size_t nnz, const int *rows,
                                          const int *cols, const double *vals,
                                          cholmod_common *c)
{
    int general;
    cholmod_sparse *S = upper_csc_sorted(n, nnz, rows, cols, vals, NULL, c, &general);
    if (!general) return S;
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

/* Copy the simplicial LDL' factor into the envelope layout; given: the
 * ordering of a factor of P A P' (NULL: CHOLMOD's, L->Perm). */
static int build_envelope(vtb_spd *s, const int *given)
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
        s->perm[i] = given != NULL ? given[i] : lp != NULL ? lp[i] : (int)i;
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
    s->band.perm = s->perm;
    s->band.dinv = s->dinv;
    s->band.work = s->work;
    return vtb_band_build(&s->band, (int)n, s->row_first, s->row_start, s->row_val);
}

static int spd_create(size_t n, size_t nnz, const int *rows, const int *cols,
                      const double *vals, const int *perm, const vtb_spd *like, vtb_spd **out,
                      char *err)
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

    /* With an ordering, P A P' itself (CHOLMOD's natural ordering: no
     * permuting transposes in its analysis and factorization, the same
     * matrix factored); duplicates: A with the ordering given. */
    cholmod_sparse *A = NULL;
    int general = 1;
    if (perm != NULL) {
        A = upper_csc_sorted(n, nnz, rows, cols, vals, perm, &s->common, &general);
        s->natural = A != NULL;
    }
    if (general) A = upper_triangle_csc(n, nnz, rows, cols, vals, &s->common);
    if (A == NULL) {
        vtb_spd_free(s);
        return vtb_fail(err, VTB_E_NOMEM, "sparse solver: cannot build the matrix");
    }
    if (perm != NULL) {
        /* exactly that ordering: no postordering of the etree */
        s->common.nmethods = 1;
        s->common.method[0].ordering = s->natural ? CHOLMOD_NATURAL : CHOLMOD_GIVEN;
        s->common.postorder = 0;
    }
    if (like != NULL && like->natural == s->natural)
        s->L = cholmod_copy_factor(like->symbolic, &s->common);
    else if (perm != NULL)
        s->L = cholmod_analyze_p(A, s->natural ? NULL : (int *)perm, NULL, 0, &s->common);
    else
        s->L = cholmod_analyze(A, &s->common);
    /* the ordered analysis kept for vtb_spd_create_like */
    if (perm != NULL && s->L != NULL) s->symbolic = cholmod_copy_factor(s->L, &s->common);
    int ok = s->L != NULL && (perm == NULL || s->symbolic != NULL) &&
             cholmod_factorize(A, s->L, &s->common);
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
        if (build_envelope(s, s->natural ? perm : NULL) != VTB_OK) {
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
    return spd_create(n, nnz, rows, cols, vals, NULL, NULL, out, err);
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
    return spd_create(n, nnz, rows, cols, vals, perm, NULL, out, err);
}

int vtb_spd_create_like(const vtb_spd *like, size_t n, size_t nnz, const int *rows,
                        const int *cols, const double *vals, vtb_spd **out, char *err)
{
    if (out == NULL) return VTB_E_NULL;
    *out = NULL;
    if (like == NULL || like->symbolic == NULL || like->n != n)
        return vtb_fail(err, VTB_E_INVALID,
                        "sparse solver: no ordered factor of %zu rows to factor like", n);
    return spd_create(n, nnz, rows, cols, vals, like->perm, like, out, err);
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
        if (s->band.n_blocks > 0 && vtb_band_solve(&s->band, s->pair, b, x)) return VTB_OK;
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

int vtb_spd_block_of(const vtb_spd *s, int row, int *rows)
{
    *rows = 0;
    if (s->perm == NULL || s->band.n_blocks == 0 || row < 0 || (size_t)row >= s->n) return -1;
    int k = 0;
    while (s->perm[k] != row) ++k; /* a permutation: it is there */
    int blk = 0;
    while (s->band.block_start[blk + 1] <= k) ++blk;
    /* the separator's rows and the blocks it joins couple with others */
    if (blk == s->band.sep_block || (s->band.block_joined != NULL && s->band.block_joined[blk]))
        return -1;
    *rows = s->band.block_start[blk + 1] - s->band.block_start[blk];
    return blk;
}

const int *vtb_spd_block_rows(const vtb_spd *s, int blk)
{
    return s->perm + s->band.block_start[blk];
}

void vtb_spd_solve_block_add(const vtb_spd *s, int blk, const double *b, double *x)
{
    vtb_band_solve_block_add(&s->band, blk, b, x);
}

double vtb_spd_block_decay(const vtb_spd *s, int blk)
{
    return vtb_band_block_decay(&s->band, blk);
}

void vtb_spd_solve_block_add_near(const vtb_spd *s, int blk, const double *b, double *x, int r0,
                                  int r1, int w)
{
    vtb_band_solve_block_add_near(&s->band, blk, b, x, r0, r1, w);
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

void vtb_spd_set_band_pair(vtb_spd *s, const struct vtb_band_pair *pair) { s->pair = pair; }
