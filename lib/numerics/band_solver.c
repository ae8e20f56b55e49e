/* The banded solve (band_solver.h): the blocks' layout from an envelope,
 * and a sweep for each half-bandwidth 0..VTB_BAND_MAX. */
#include "band_solver.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

void vtb_band_free(struct vtb_band *s)
{
    free(s->block_start);
    free(s->block_bw);
    free(s->band_off);
    free(s->band_fwd);
    free(s->band_bwd);
    free(s->block_joined);
    free(s->sep_ptr);
    free(s->sep_mid);
    free(s->sep_col);
    free(s->sep_val);
    free(s->sep_corr);
    free(s->twin_mem);
    free(s->twin_perm);
    s->twin_mem = NULL;
    s->twin_perm = NULL;
    s->twin_fwd = s->twin_bwd = s->twin_dinv = s->twin_work = NULL;
    s->twins = 0;
    s->block_start = s->block_bw = NULL;
    s->band_off = NULL;
    s->band_fwd = s->band_bwd = NULL;
    s->block_joined = NULL;
    s->sep_ptr = s->sep_mid = s->sep_col = NULL;
    s->sep_val = s->sep_corr = NULL;
    s->n_blocks = 0;
    s->sep_block = -1;
}

/* The separator's rows a .. e - 1: the rows from the first whose envelope
 * is wider than VTB_BAND_MAX to the last, and after them those that
 * reach back (a block's first row never does).  0 if there is none or it
 * cannot be one: too many rows, a later row reaching back to it. */
static int find_separator(int n, const int *row_first, int *a, int *e)
{
    int lo = -1, hi = -1;
    for (int i = 0; i < n; ++i)
        if (i - row_first[i] > VTB_BAND_MAX) {
            if (lo < 0) lo = i;
            hi = i + 1;
        }
    if (lo < 0) return 0;
    while (hi < n && row_first[hi] < hi) ++hi;
    if (hi - lo > VTB_BAND_SEP_MAX) return 0;
    for (int i = hi; i < n; ++i)
        if (row_first[i] < hi) return 0;
    *a = lo;
    *e = hi;
    return 1;
}

/* Blocks of rows r0 .. r1 - 1 (none reaching back before r0) from nb on:
 * the new count, or -1 if one is wider than VTB_BAND_MAX. */
static int split_blocks(struct vtb_band *s, int r0, int r1, const int *row_first, int *reach,
                        int nb, size_t *total)
{
    int m = r1;
    for (int i = r1 - 1; i >= r0; --i) {
        if (row_first[i] < m) m = row_first[i];
        reach[i] = m;
    }
    for (int start = r0; start < r1;) {
        int end = start + 1;
        while (end < r1 && reach[end] < end) ++end;
        int bw = 0;
        for (int i = start; i < end; ++i)
            if (i - row_first[i] > bw) bw = i - row_first[i];
        if (bw > VTB_BAND_MAX) return -1; /* too wide: the envelope sweep serves */
        s->block_start[nb] = start;
        s->block_bw[nb] = bw;
        s->band_off[nb] = *total;
        *total += (size_t)(end - start) * (size_t)bw;
        ++nb;
        start = end;
    }
    return nb;
}

/* The separator's rows a .. e - 1 as block nb, kept sparsely: 0 if a
 * column is neither a separator row nor among the last rows of a block. */
static int build_separator(struct vtb_band *s, int nb, int a, int e, const int *row_first,
                           const size_t *row_start, const double *row_val)
{
    size_t count = 0;
    for (int i = a; i < e; ++i) {
        const double *l = row_val + row_start[i] - row_first[i];
        for (int j = row_first[i]; j < i; ++j) count += l[j] != 0.0;
    }
    s->sep_ptr = malloc((size_t)(e - a + 1) * sizeof(int));
    s->sep_mid = malloc((size_t)(e - a) * sizeof(int));
    s->sep_col = malloc((count + 1) * sizeof(int));
    s->sep_val = malloc((count + 1) * sizeof(double));
    s->sep_corr = calloc((size_t)a + 1, sizeof(double));
    s->block_joined = calloc((size_t)nb + 1, 1);
    if (s->sep_ptr == NULL || s->sep_mid == NULL || s->sep_col == NULL || s->sep_val == NULL || s->sep_corr == NULL ||
        s->block_joined == NULL)
        return VTB_E_NOMEM;
    int q = 0, blk = 0;
    for (int i = a; i < e; ++i) {
        s->sep_ptr[i - a] = s->sep_mid[i - a] = q;
        const double *l = row_val + row_start[i] - row_first[i];
        for (int j = row_first[i]; j < i; ++j) { /* by columns: the blocks' first */
            if (l[j] == 0.0) continue;
            if (j < a) {
                while (s->block_start[blk + 1] <= j) ++blk;
                while (s->block_start[blk] > j) --blk;
                const int tail = s->block_bw[blk] > 1 ? s->block_bw[blk] : 1;
                if (j < s->block_start[blk + 1] - tail) return 0;
                s->block_joined[blk] = 1;
                s->sep_mid[i - a] = q + 1;
            }
            s->sep_col[q] = j;
            s->sep_val[q] = l[j];
            ++q;
        }
    }
    s->sep_ptr[e - a] = q;
    return 1;
}

/* Halves 0 and 1 as twins (struct vtb_band), if they are two of the same
 * rows and width joined by the separator, block 2. */
static int build_twins(struct vtb_band *s)
{
    s->twins = 0;
    if (!VTB_HAVE_PAIR || s->n_blocks < 3 || s->sep_block != 2 || !s->block_joined[0] ||
        !s->block_joined[1])
        return VTB_OK;
    const int rows = s->block_start[1], bw = s->block_bw[0];
    if (s->block_start[2] - rows != rows || s->block_bw[1] != bw || bw < 1 || rows < bw)
        return VTB_OK;
    const size_t m = (size_t)rows * (size_t)bw;
    /* one block for the four, 16-byte aligned (each a whole number of pairs) */
    s->twin_mem = calloc(4 * m + 4 * (size_t)rows + 2, sizeof(double));
    s->twin_perm = malloc(2 * (size_t)rows * sizeof(int));
    if (s->twin_mem == NULL || s->twin_perm == NULL) return VTB_E_NOMEM;
    double *p = s->twin_mem + ((uintptr_t)s->twin_mem % 16 != 0);
    s->twin_fwd = p;
    s->twin_bwd = p + 2 * m;
    s->twin_dinv = p + 4 * m;
    s->twin_work = p + 4 * m + 2 * (size_t)rows;
    for (int h = 0; h < 2; ++h) {
        for (size_t q = 0; q < m; ++q) {
            s->twin_fwd[2 * q + (size_t)h] = s->band_fwd[s->band_off[h] + q];
            s->twin_bwd[2 * q + (size_t)h] = s->band_bwd[s->band_off[h] + q];
        }
        for (int i = 0; i < rows; ++i) {
            s->twin_dinv[2 * (size_t)i + (size_t)h] = s->dinv[s->block_start[h] + i];
            s->twin_perm[2 * (size_t)i + (size_t)h] = s->perm[s->block_start[h] + i];
        }
    }
    s->twins = 1;
    return VTB_OK;
}

/* Split the envelope into diagonal blocks (a row's envelope never reaches
 * back before its block) and a separator, if any, and copy each block into
 * a band of its own width. */
int vtb_band_build(struct vtb_band *s, int n, const int *row_first, const size_t *row_start,
                   const double *row_val)
{
    s->sep_block = -1;
    int *reach = malloc((size_t)n * sizeof(int)); /* min row_first over rows >= i */
    s->block_start = malloc(((size_t)n + 1) * sizeof(int));
    s->block_bw = malloc((size_t)n * sizeof(int));
    s->band_off = malloc(((size_t)n + 1) * sizeof(size_t));
    if (reach == NULL || s->block_start == NULL || s->block_bw == NULL || s->band_off == NULL) {
        free(reach);
        return VTB_E_NOMEM;
    }
    int a = n, e = n, nb = 0;
    size_t total = 0;
    const int has_sep = find_separator(n, row_first, &a, &e);
    if (!has_sep)
        for (int i = 0; i < n; ++i)
            if (i - row_first[i] > VTB_BAND_MAX) { /* wide rows, no separator */
                free(reach);
                s->n_blocks = 0;
                return VTB_OK;
            }
    nb = split_blocks(s, 0, a, row_first, reach, 0, &total);
    if (nb >= 0 && has_sep) {
        s->block_start[nb] = a;
        s->block_bw[nb] = -1;
        s->band_off[nb] = total;
        s->block_start[nb + 1] = e;
        s->sep_block = nb++;
        nb = split_blocks(s, e, n, row_first, reach, nb, &total);
    }
    free(reach);
    if (nb < 0) {
        s->n_blocks = 0;
        s->sep_block = -1;
        return VTB_OK;
    }
    s->block_start[nb] = n;
    s->band_off[nb] = total;
    if (has_sep) {
        const int ok = build_separator(s, nb, a, e, row_first, row_start, row_val);
        if (ok == VTB_E_NOMEM) return VTB_E_NOMEM;
        if (!ok) { /* not a separator after all: the envelope sweep serves */
            s->n_blocks = 0;
            s->sep_block = -1;
            return VTB_OK;
        }
    }
    s->band_fwd = calloc(total + 1, sizeof(double));
    s->band_bwd = calloc(total + 1, sizeof(double));
    if (s->band_fwd == NULL || s->band_bwd == NULL) return VTB_E_NOMEM;
    for (int b = 0; b < nb; ++b) {
        const int start = s->block_start[b], bw = s->block_bw[b];
        if (b == s->sep_block) continue;
        for (int i = start; i < s->block_start[b + 1]; ++i) {
            const double *l = row_val + row_start[i] - row_first[i];
            for (int j = row_first[i]; j < i; ++j) {
                const int k = i - j;
                s->band_fwd[s->band_off[b] + (size_t)(i - start) * bw + k - 1] = l[j];
                s->band_bwd[s->band_off[b] + (size_t)(j - start) * bw + k - 1] = l[j];
            }
        }
    }
    s->n_blocks = nb;
    return build_twins(s);
}

/* A block of the diagonal alone (half-bandwidth 0). */
static void diagonal_solve(const struct vtb_band *sp, int blk, const double *b, double *x)
{
    const int start = sp->block_start[blk], rows = sp->block_start[blk + 1] - start;
    const int *perm = sp->perm + start;
    for (int i = 0; i < rows; ++i) x[perm[i]] = b[perm[i]] * sp->dinv[start + i];
}

static void band_solve_one(const struct vtb_band *sp, int blk, const double *b, double *x)
{
    switch (sp->block_bw[blk]) {
    case 0: diagonal_solve(sp, blk, b, x); break;
    case 1: band_solve_pair(sp, blk, -1, b, x, 1, 1, 0, 0); break;
    case 2: band_solve_pair(sp, blk, -1, b, x, 2, 2, 0, 0); break;
    case 3: band_solve_pair(sp, blk, -1, b, x, 3, 3, 0, 0); break;
    case 4: band_solve_pair(sp, blk, -1, b, x, 4, 4, 0, 0); break;
    case 5: band_solve_pair(sp, blk, -1, b, x, 5, 5, 0, 0); break;
    case 6: band_solve_pair(sp, blk, -1, b, x, 6, 6, 0, 0); break;
    case 7: band_solve_pair(sp, blk, -1, b, x, 7, 7, 0, 0); break;
    default: band_solve_pair(sp, blk, -1, b, x, VTB_BAND_MAX, VTB_BAND_MAX, 0, 0); break;
    }
}

/* A block's sweeps read and write only its own rows of b and x (the
 * blocks do not couple), so x may alias b. */
int vtb_band_solve(const struct vtb_band *s, const struct vtb_band_pair *pair, const double *b,
                   double *x)
{
    if (pair != NULL && !pair->twisted && s->n_blocks == 2 && s->sep_block < 0 &&
        s->block_bw[0] == pair->bw[0] && s->block_bw[1] == pair->bw[1]) {
        pair->solve(s, b, x);
        return 1;
    }
    if (pair != NULL && pair->twisted && s->n_blocks == 4 && s->sep_block == 2 &&
        s->block_bw[0] == pair->bw[0] && s->block_bw[1] == pair->bw[0] &&
        s->block_bw[3] == pair->bw[1] && s->block_start[1] >= pair->bw[0] &&
        s->block_start[2] - s->block_start[1] >= pair->bw[0]) {
        pair->solve(s, b, x);
        return 1;
    }
    if (s->sep_block >= 0) return 0;
    for (int blk = 0; blk < s->n_blocks; ++blk) band_solve_one(s, blk, b, x);
    return 1;
}

/* A tridiagonal block's sweeps with the result added to x, over the rows
 * r0..last forward and last..first backward (first <= r0): rows of the
 * right-hand side outside r0..last are +0, and the backward sweep's
 * response below first is left out (vtb_band_solve_block_add_near).  The
 * whole block is r0 = first = 0, last = rows - 1. */
static void tridiagonal_add(const struct vtb_band *sp, int blk, const double *b, double *x,
                            int r0, int last, int first)
{
    const int start = sp->block_start[blk];
    const int *restrict perm = sp->perm + start;
    const double *restrict dinv = sp->dinv + start;
    const double *restrict fwd = sp->band_fwd + sp->band_off[blk],
                           *restrict bwd = sp->band_bwd + sp->band_off[blk];
    double *restrict wk = sp->work + start;
    /* rows before r0: y = +0 (b +0 there), so row r0 is b - fwd * 0 */
    double y = r0 > 0 ? b[perm[r0]] - fwd[r0] * 0.0 : b[perm[0]];
    wk[r0] = y;
    for (int i = r0 + 1; i <= last; ++i) {
        y = b[perm[i]] - fwd[i] * y;
        wk[i] = y;
    }
    double z = wk[last] * dinv[last];
    x[perm[last]] += z;
    for (int i = last - 1; i >= r0; --i) {
        z = wk[i] * dinv[i] - bwd[i] * z;
        x[perm[i]] += z;
    }
    for (int i = r0 - 1; i >= first; --i) { /* the forward sweep's +0 there */
        z = 0.0 * dinv[i] - bwd[i] * z;
        x[perm[i]] += z;
    }
}

/* The same sweeps as band_solve_pair's, term for term, with the result
 * added to x; the forward sweep's rows in work, b only read. */
void vtb_band_solve_block_add(const struct vtb_band *sp, int blk, const double *b, double *x)
{
    const int start = sp->block_start[blk], bw = sp->block_bw[blk];
    const int rows = sp->block_start[blk + 1] - start;
    const int *restrict perm = sp->perm + start;
    const double *restrict dinv = sp->dinv + start;
    const double *restrict fwd = sp->band_fwd + sp->band_off[blk],
                           *restrict bwd = sp->band_bwd + sp->band_off[blk];
    double *restrict w = sp->work + start;
    if (rows == 0) return;
    if (bw == 1) { /* tridiagonal: the axial band along a long track */
        tridiagonal_add(sp, blk, b, x, 0, rows - 1, 0);
        return;
    }
    for (int i = 0; i < rows; ++i) {
        double acc = b[perm[i]];
        const double *f = fwd + (size_t)i * bw;
        for (int k = bw - 1; k >= 0; --k)
            if (i - 1 - k >= 0) acc -= f[k] * w[i - 1 - k];
        w[i] = acc;
    }
    for (int i = rows - 1; i >= 0; --i) {
        double acc = w[i] * dinv[i];
        const double *f = bwd + (size_t)i * bw;
        for (int k = bw - 1; k >= 0; --k)
            if (i + 1 + k < rows) acc -= f[k] * w[i + 1 + k];
        w[i] = acc;
        x[perm[i]] += acc;
    }
}

double vtb_band_block_decay(const struct vtb_band *sp, int blk)
{
    const int rows = sp->block_start[blk + 1] - sp->block_start[blk];
    if (sp->block_bw[blk] != 1) return 1.0;
    const double *fwd = sp->band_fwd + sp->band_off[blk];
    double r = 0.0;
    for (int i = 1; i < rows; ++i) r = fmax(r, fabs(fwd[i]));
    return r;
}

void vtb_band_solve_block_add_near(const struct vtb_band *sp, int blk, const double *b, double *x,
                                   int r0, int r1, int w)
{
    const int start = sp->block_start[blk], rows = sp->block_start[blk + 1] - start;
    if (sp->block_bw[blk] != 1 || r0 < 0 || r1 < r0 || r1 >= rows) {
        vtb_band_solve_block_add(sp, blk, b, x);
        return;
    }
    const int last = r1 + w < rows - 1 ? r1 + w : rows - 1, first = r0 - w > 0 ? r0 - w : 0;
    tridiagonal_add(sp, blk, b, x, r0, last, first);
}
