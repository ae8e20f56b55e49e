/* The banded solve (band_solver.h): the blocks' layout from an envelope,
 * and a sweep for each half-bandwidth 0..VTB_BAND_MAX. */
#include "band_solver.h"

#include <math.h>
#include <stdlib.h>

void vtb_band_free(struct vtb_band *s)
{
    free(s->block_start);
    free(s->block_bw);
    free(s->band_off);
    free(s->band_fwd);
    free(s->band_bwd);
    s->block_start = s->block_bw = NULL;
    s->band_off = NULL;
    s->band_fwd = s->band_bwd = NULL;
    s->n_blocks = 0;
}

/* Split the envelope into diagonal blocks (a row's envelope never reaches
 * back before its block) and copy each into a band of its own width. */
int vtb_band_build(struct vtb_band *s, int n, const int *row_first, const size_t *row_start,
                   const double *row_val)
{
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
        if (row_first[i] < m) m = row_first[i];
        reach[i] = m;
    }
    int nb = 0;
    size_t total = 0;
    for (int start = 0; start < n;) {
        int end = start + 1;
        while (end < n && reach[end] < end) ++end;
        int bw = 0;
        for (int i = start; i < end; ++i)
            if (i - row_first[i] > bw) bw = i - row_first[i];
        s->block_start[nb] = start;
        s->block_bw[nb] = bw;
        s->band_off[nb] = total;
        total += (size_t)(end - start) * (size_t)bw;
        ++nb;
        if (bw > VTB_BAND_MAX) { /* too wide: the envelope sweep serves */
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
            const double *l = row_val + row_start[i] - row_first[i];
            for (int j = row_first[i]; j < i; ++j) {
                const int k = i - j;
                s->band_fwd[s->band_off[b] + (size_t)(i - start) * bw + k - 1] = l[j];
                s->band_bwd[s->band_off[b] + (size_t)(j - start) * bw + k - 1] = l[j];
            }
        }
    }
    s->n_blocks = nb;
    return VTB_OK;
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
void vtb_band_solve(const struct vtb_band *s, const struct vtb_band_pair *pair, const double *b,
                    double *x)
{
    if (pair != NULL && s->n_blocks == 2 && s->block_bw[0] == pair->bw[0] &&
        s->block_bw[1] == pair->bw[1]) {
        pair->solve(s, b, x);
        return;
    }
    for (int blk = 0; blk < s->n_blocks; ++blk) band_solve_one(s, blk, b, x);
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
