/*
 * test_track_solve: the track's own solve (vtb_spd_create_ordered with the
 * two-band ordering of vtb_fe_band_ordering, the one the integrator uses)
 * against CHOLMOD's full solve (AMD ordering, cholmod_solve2) of the same
 * effective track matrix, on the ring, a finer ring and the long track;
 * the node-by-node mass and stiffness products against element-by-element
 * sums; the envelope sweep that serves orderings which are not narrow bands; and
 * the ordering's checks; a factor that reuses another's analysis
 * (vtb_spd_create_like), triplets out of order and duplicates, bit for
 * bit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "band_solver.h"
#include "sparse_solver.h"
#include "rail_fe.h"
#include "vtb_check.h"
#include "vtbrake.h"

static unsigned long long rng_state = 88172645463325252ULL;

/* The effective matrix K + a0 M + a1 (Cs) of the default step (dt 2e-4,
 * beta 1/4, gamma 1/2), as triplets of the CSR pattern. */
struct system {
    struct vtb_fe fe;
    int *rows;
    double *vals;
    size_t nnz;
};

static int build_system(int kind, double length, double per_span, struct system *sy)
{
    vtb_track *t = NULL;
    vtb_track_create(kind, &t);
    if (length > 0.0) vtb_track_set(t, VTB_TRACK_LENGTH, length);
    if (per_span > 0.0) vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, per_span);
    int st = vtb_fe_build(t, &sy->fe, NULL);
    vtb_track_free(t);
    if (st != VTB_OK) return st;
    const double dt = 2e-4, a0 = 1.0 / (0.25 * dt * dt), a1 = 0.5 / (0.25 * dt);
    const struct vtb_fe *fe = &sy->fe;
    sy->nnz = (size_t)fe->row_ptr[fe->n_dof];
    sy->rows = malloc(sy->nnz * sizeof(int));
    sy->vals = malloc(sy->nnz * sizeof(double));
    for (int r = 0; r < fe->n_dof; ++r)
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) {
            sy->rows[q] = r;
            sy->vals[q] = fe->k[q] + a0 * fe->m[q] +
                          (fe->col[q] == r ? a1 * fe->support_damping[r] : 0.0);
        }
    return VTB_OK;
}

static void free_system(struct system *sy)
{
    vtb_fe_free(&sy->fe);
    free(sy->rows);
    free(sy->vals);
}

/* max |A x - b| / (max |A| max |x|): round-off is ~1e-16 times a modest
 * factor for a well-conditioned system */
static double relative_residual(const struct system *sy, const double *x, const double *b)
{
    const struct vtb_fe *fe = &sy->fe;
    double rmax = 0.0, amax = 0.0, xmax = 0.0;
    for (int r = 0; r < fe->n_dof; ++r) {
        double s = -b[r];
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) {
            s += sy->vals[q] * x[fe->col[q]];
            amax = fmax(amax, fabs(sy->vals[q]));
        }
        rmax = fmax(rmax, fabs(s));
        xmax = fmax(xmax, fabs(x[r]));
    }
    return rmax / (amax * xmax);
}

/* Solve with the given ordering and with CHOLMOD's own; compare.
 * expect_band_envelope: 0 a wide envelope, 1 narrow bands, 2 the twisted
 * ordering's bands and separator (solved with vtb_fe_twisted_pair), 3 the
 * same with the two-band solve (vtb_fe_band_pair), which does not fit:
 * the envelope sweep solves. */
static void compare(const char *what, const struct system *sy, const int *perm,
                    int expect_band_envelope)
{
    const int n = sy->fe.n_dof;
    vtb_spd *ref = NULL, *ord = NULL;
    char err[VTB_ERRMSG_SIZE] = "";
    int st = vtb_spd_create((size_t)n, sy->nnz, sy->rows, sy->fe.col, sy->vals, &ref, err);
    CHECK_INT("reference factor (CHOLMOD, AMD)", st, VTB_OK);
    st = vtb_spd_create_ordered((size_t)n, sy->nnz, sy->rows, sy->fe.col, sy->vals, perm, &ord,
                                err);
    /* the rails' bands together (the twisted ones: the integrator's) */
    if (st == VTB_OK)
        vtb_spd_set_band_pair(ord, expect_band_envelope == 2 ? vtb_fe_twisted_pair(&sy->fe)
                                                             : vtb_fe_band_pair(&sy->fe));
    if (expect_band_envelope == 3) expect_band_envelope = 2;
    check(st == VTB_OK, "%s: ordered factor status %d (%s)", what, st, err);
    if (ref == NULL || ord == NULL) {
        vtb_spd_free(ref);
        vtb_spd_free(ord);
        return;
    }
    size_t env = vtb_spd_envelope_size(ord);
    printf("%s: %d DOFs, factor nnz %zu (AMD), envelope %zu (ordered)\n", what, n,
           vtb_spd_factor_nnz(ref), env);
    if (expect_band_envelope == 1)
        /* bending rows reach back at most 5 DOFs (two nodes of the
         * zig-zag), axial ones 2: at most 1 + 5 (2/3) + 2 (1/3) = 5 a DOF */
        check(env <= 5 * (size_t)n, "%s: envelope %zu <= 5 n = %d (two narrow bands)", what, env,
              5 * n);
    else if (expect_band_envelope == 2) {
        /* the same bands, and the separator's few rows reaching back
         * across the second half (at most n each) */
        check(env <= 5 * (size_t)n + VTB_BAND_SEP_MAX * (size_t)n,
              "%s: envelope %zu <= 5 n + %d n (bands and a separator)", what, env,
              VTB_BAND_SEP_MAX);
        /* the halves couple through the separator: no block of their own */
        int hrows = -1;
        check(vtb_spd_block_of(ord, perm[0], &hrows) == -1 && hrows == 0,
              "%s: the first half is joined to the separator (no block of its own)", what);
    } else
        check(env > 5 * (size_t)n, "%s: envelope %zu > 5 n = %d (a wide border)", what, env,
              5 * n);
    double *b = malloc((size_t)n * sizeof(double)), *x_ref = malloc((size_t)n * sizeof(double)),
           *x = malloc((size_t)n * sizeof(double));
    double worst_diff = 0.0, worst_res = 0.0, worst_res_ref = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        for (int i = 0; i < n; ++i)
            b[i] = trial == 0 ? (i == n / 2 ? 1e5 : 0.0) : uniform_pm1(&rng_state);
        vtb_spd_solve(ref, b, x_ref);
        st = vtb_spd_solve(ord, b, x);
        CHECK_INT_Q("ordered solve status", st, VTB_OK);
        double dmax = 0.0, xmax = 0.0;
        for (int i = 0; i < n; ++i) {
            dmax = fmax(dmax, fabs(x[i] - x_ref[i]));
            xmax = fmax(xmax, fabs(x_ref[i]));
        }
        worst_diff = fmax(worst_diff, dmax / xmax);
        worst_res = fmax(worst_res, relative_residual(sy, x, b));
        worst_res_ref = fmax(worst_res_ref, relative_residual(sy, x_ref, b));
    }
    check(worst_diff < 1e-12, "%s: max |x - x_cholmod| / max |x| = %.3g < 1e-12", what,
          worst_diff);
    check(worst_res < 1e-14, "%s: residual %.3g < 1e-14 (CHOLMOD's own: %.3g)", what, worst_res,
          worst_res_ref);
    /* a block's solve alone (the rail law's axial correction): the
     * block of the last row in the ordering gives the full solve's rows
     * there, whatever b holds elsewhere, and leaves the other rows */
    int rows = 0, blk = vtb_spd_block_of(ord, perm[n - 1], &rows);
    if (expect_band_envelope) {
        check(blk >= 0 && rows > 0 && rows < n, "%s: the last row's band block %d, %d rows",
              what, blk, rows);
        vtb_spd_solve(ord, b, x_ref);
        for (int i = 0; i < n; ++i) x[i] = -7.0;
        if (blk >= 0) vtb_spd_solve_block_add(ord, blk, b, x);
        const int *br = blk >= 0 ? vtb_spd_block_rows(ord, blk) : NULL;
        int same = blk >= 0, written = 0;
        for (int k = 0; k < rows && br != NULL; ++k)
            same &= x[br[k]] == -7.0 + x_ref[br[k]];
        for (int i = 0; i < n; ++i) written += x[i] != -7.0;
        check(same, "%s: the block's solve adds the full solve's rows, bit for bit", what);
        check(written == rows, "%s: the block's solve adds to its %d rows alone (%d)", what, rows,
              written);
        /* the same with b in a few rows only, the responses cut where
         * they have decayed below round-off (vtb_spd_solve_block_add_near):
         * the rows near b agree with the whole block's solve to round-off,
         * those beyond are left, and the whole solve's values there are
         * below round-off of its largest */
        const double decay = blk >= 0 ? vtb_spd_block_decay(ord, blk) : 1.0;
        if (blk >= 0 && decay < 0.99) {
            const int w = decay > 0.0 ? (int)ceil(log(1e-17) / log(decay)) : 1;
            const int r0 = rows / 3, r1 = r0 + 7;
            double *bb = calloc((size_t)n, sizeof(double)), *xw = malloc((size_t)n * sizeof(double));
            for (int k = r0; k <= r1; ++k) bb[br[k]] = uniform_pm1(&rng_state) * 1e4;
            for (int i = 0; i < n; ++i) x[i] = xw[i] = 0.0;
            vtb_spd_solve_block_add(ord, blk, bb, x);
            vtb_spd_solve_block_add_near(ord, blk, bb, xw, r0, r1, w);
            double xmax = 0.0, near_diff = 0.0, far_max = 0.0;
            int far_written = 0;
            for (int k = 0; k < rows; ++k) xmax = fmax(xmax, fabs(x[br[k]]));
            for (int k = 0; k < rows; ++k) {
                if (k >= r0 - w && k <= r1 + w) {
                    near_diff = fmax(near_diff, fabs(xw[br[k]] - x[br[k]]));
                } else {
                    far_max = fmax(far_max, fabs(x[br[k]]));
                    far_written += xw[br[k]] != 0.0;
                }
            }
            check(near_diff <= 1e-15 * xmax,
                  "%s: the block's solve near b (decay %.3g, %d rows each side) = the whole "
                  "block's to %.3g of its largest",
                  what, decay, w, near_diff / xmax);
            check(far_written == 0 && far_max <= 1e-16 * xmax,
                  "%s: beyond them x is left (%d written), the whole solve's values there %.3g "
                  "of its largest",
                  what, far_written, far_max / xmax);
            free(bb);
            free(xw);
        } else if (blk >= 0) {
            /* not a tridiagonal band: the whole block, bit for bit */
            double *xw = malloc((size_t)n * sizeof(double));
            for (int i = 0; i < n; ++i) x[i] = xw[i] = -7.0;
            vtb_spd_solve_block_add(ord, blk, b, x);
            vtb_spd_solve_block_add_near(ord, blk, b, xw, 0, rows - 1, 3);
            check(memcmp(x, xw, (size_t)n * sizeof(double)) == 0,
                  "%s: a block that is no tridiagonal band is solved whole (decay %g)", what,
                  decay);
            free(xw);
        }
    } else {
        check(blk < 0, "%s: no band blocks: vtb_spd_block_of gives -1 (%d)", what, blk);
    }
    /* x and b may alias */
    memcpy(x, b, (size_t)n * sizeof(double));
    vtb_spd_solve(ord, x, x);
    vtb_spd_solve(ord, b, x_ref);
    check(memcmp(x, x_ref, (size_t)n * sizeof(double)) == 0, "%s: in-place solve identical",
          what);
    free(b);
    free(x_ref);
    free(x);
    vtb_spd_free(ref);
    vtb_spd_free(ord);
}

/* The band ordering's bending rows cut as vtb_fe_twisted_ordering cuts
 * them, but a third of the way along: the first third of the nodes, the
 * rest from the last back, then the separator (2 nodes round the ring, 1
 * along a long track); the axial rows as they are. */
static void off_centre_twist(const struct vtb_fe *fe, const int *band, int *out)
{
    const int n = fe->n_dof, nb = 2 * n / 3 / 2; /* bending nodes, 2 rows each */
    const int n_sep = fe->periodic ? 2 : 1, h1 = nb / 3;
    int k = 0;
    for (int p = 0; p < h1; ++p, k += 2) {
        out[k] = band[2 * p];
        out[k + 1] = band[2 * p + 1];
    }
    for (int p = nb - 1; p >= h1 + n_sep; --p, k += 2) {
        out[k] = band[2 * p];
        out[k + 1] = band[2 * p + 1];
    }
    for (int p = h1; p < h1 + n_sep; ++p, k += 2) {
        out[k] = band[2 * p];
        out[k + 1] = band[2 * p + 1];
    }
    for (; k < n; ++k) out[k] = band[k];
}

static void track_case(const char *what, int kind, double length, double per_span)
{
    struct system sy;
    if (build_system(kind, length, per_span, &sy) != VTB_OK) {
        check(0, "%s: track builds", what);
        return;
    }
    const int n = sy.fe.n_dof;
    int *perm = malloc((size_t)n * sizeof(int));
    vtb_fe_band_ordering(&sy.fe, perm);
    char name[160];
    snprintf(name, sizeof name, "%s, band ordering", what);
    compare(name, &sy, perm, 1);
    /* the bending DOFs first, then the axial ones */
    int split = 1;
    for (int k = 0; k < n; ++k) {
        int axial = 0;
        for (int i = 0; i < 3 * sy.fe.n_nodes; ++i)
            if (sy.fe.node_dof[i] == perm[k]) axial = i % 3 == 2;
        split &= axial == (k >= 2 * n / 3);
    }
    check(split, "%s: the ordering puts bending (z, th) before axial (x)", what);
    /* the integrator's: the bending band cut in two halves and a separator */
    int *twisted = malloc((size_t)n * sizeof(int));
    vtb_fe_twisted_ordering(&sy.fe, twisted);
    snprintf(name, sizeof name, "%s, twisted ordering", what);
    compare(name, &sy, twisted, 2);
    snprintf(name, sizeof name, "%s, twisted ordering, two-band solve", what);
    compare(name, &sy, twisted, 3);
    /* cut elsewhere: halves of different rows, which the solve sweeps
     * each on its own (not as twins) */
    off_centre_twist(&sy.fe, perm, twisted);
    snprintf(name, sizeof name, "%s, twisted off centre", what);
    compare(name, &sy, twisted, 2);
    free(twisted);
    /* axial first, then bending: two bands in the other order, solved
     * one after the other rather than together */
    int *swapped = malloc((size_t)n * sizeof(int));
    for (int k = 0; k < n; ++k) swapped[k] = perm[(k + 2 * n / 3) % n];
    snprintf(name, sizeof name, "%s, axial band first", what);
    compare(name, &sy, swapped, 1);
    free(swapped);
    if (sy.fe.periodic) {
        /* natural order on the ring: the wrap-round fills a border, which
         * the envelope sweep (not the narrow bands) solves */
        for (int k = 0; k < n; ++k) perm[k] = k;
        snprintf(name, sizeof name, "%s, natural ordering", what);
        compare(name, &sy, perm, 0);
    }
    free(perm);
    free_system(&sy);
}

/* vtb_fe_element_product (node by node with the assembled rows) against
 * the element-by-element sum of the element matrices it replaced. */
static void products(const char *what, int kind, double length, double per_span)
{
    struct system sy;
    if (build_system(kind, length, per_span, &sy) != VTB_OK) return;
    const struct vtb_fe *fe = &sy.fe;
    const int n = fe->n_dof;
    double *w = calloc((size_t)n + 1, sizeof(double)), *got = calloc((size_t)n + 1, sizeof(double)),
           *want = calloc((size_t)n + 1, sizeof(double));
    for (int i = 0; i < n; ++i) w[i] = uniform_pm1(&rng_state);
    for (int which = 0; which < 2; ++which) {
        const double *A = which == 0 ? fe->me : fe->ke;
        memset(want, 0, ((size_t)n + 1) * sizeof(double));
        for (int e = 0; e < fe->n_elements; ++e) {
            const int *ed = fe->element_dof + 6 * e;
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 6; ++b) want[ed[a]] += A[a * 6 + b] * w[ed[b]];
        }
        vtb_fe_element_product(fe, which == 0 ? 'm' : 'k', w, got);
        double dmax = 0.0, ymax = 0.0;
        for (int i = 0; i < n; ++i) {
            dmax = fmax(dmax, fabs(got[i] - want[i]));
            ymax = fmax(ymax, fabs(want[i]));
        }
        check(dmax <= 1e-13 * ymax, "%s: %c w node by node = element by element (%.3g rel)",
              what, which == 0 ? 'M' : 'K', dmax / ymax);
    }
    free(w);
    free(got);
    free(want);
    free_system(&sy);
}

static void bad_orderings(void)
{
    struct system sy;
    if (build_system(VTB_TRACK_CIRCULAR, 0.0, 0.0, &sy) != VTB_OK) return;
    const int n = sy.fe.n_dof;
    int *perm = malloc((size_t)n * sizeof(int));
    for (int k = 0; k < n; ++k) perm[k] = k;
    perm[1] = 0; /* 0 twice, 1 never */
    vtb_spd *s = NULL;
    char err[VTB_ERRMSG_SIZE] = "";
    int st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, sy.vals, perm, &s, err);
    check(st == VTB_E_INVALID && s == NULL, "a repeated row is rejected: %d (\"%s\")", st, err);
    perm[1] = n;
    st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, sy.vals, perm, &s, err);
    check(st == VTB_E_INVALID && s == NULL, "a row out of range is rejected: %d (\"%s\")", st,
          err);
    st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, sy.vals, NULL, &s, err);
    check(st == VTB_E_INVALID && s == NULL, "a NULL ordering is rejected: %d", st);
    /* not positive definite: the ordered path checks the factor as well */
    for (int k = 0; k < n; ++k) perm[k] = k;
    for (size_t q = 0; q < sy.nnz; ++q)
        if (sy.rows[q] == sy.fe.col[q] && sy.rows[q] == n / 2) sy.vals[q] = -sy.vals[q];
    st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, sy.vals, perm, &s, err);
    check(st == VTB_E_SOLVER && s == NULL, "an indefinite matrix is rejected: %d (\"%s\")", st,
          err);
    free(perm);
    free_system(&sy);
}

/* Solve with s on the rhs b into x (the twisted pair's solve, as the
 * integrator's); the solver freed. */
static void solve_free(vtb_spd *s, const struct vtb_fe *fe, const double *b, double *x)
{
    vtb_spd_set_band_pair(s, vtb_fe_twisted_pair(fe));
    vtb_spd_solve(s, b, x);
    vtb_spd_free(s);
}

/* vtb_spd_create_like (the static K's factor with the effective matrix's
 * analysis), triplets out of order, and the general path (duplicates,
 * summed: CHOLMOD permutes A itself) give the factor of
 * vtb_spd_create_ordered: the same solves bit for bit. */
static void factor_like(void)
{
    struct system sy;
    if (build_system(VTB_TRACK_CIRCULAR, 0.0, 0.0, &sy) != VTB_OK) return;
    const int n = sy.fe.n_dof;
    int *perm = malloc((size_t)n * sizeof(int));
    double *kv = malloc(sy.nnz * sizeof(double));
    double *b = malloc((size_t)n * sizeof(double));
    double *x[4];
    for (int i = 0; i < 4; ++i) x[i] = calloc((size_t)n, sizeof(double));
    for (size_t q = 0; q < sy.nnz; ++q) kv[q] = sy.fe.k[q];
    for (int i = 0; i < n; ++i) {
        rng_state ^= rng_state << 13;
        rng_state ^= rng_state >> 7;
        rng_state ^= rng_state << 17;
        b[i] = (double)(rng_state >> 11) / 9007199254740992.0 - 0.5;
    }
    vtb_fe_twisted_ordering(&sy.fe, perm);
    char err[VTB_ERRMSG_SIZE] = "";
    vtb_spd *eff = NULL, *fresh = NULL, *like = NULL, *general = NULL, *dup = NULL;
    int st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, sy.vals, perm, &eff,
                                    err);
    check(st == VTB_OK, "effective matrix factored: %d (\"%s\")", st, err);
    st = vtb_spd_create_ordered((size_t)n, sy.nnz, sy.rows, sy.fe.col, kv, perm, &fresh, err);
    check(st == VTB_OK, "K factored with its own analysis: %d (\"%s\")", st, err);
    if (eff != NULL) {
        st = vtb_spd_create_like(eff, (size_t)n, sy.nnz, sy.rows, sy.fe.col, kv, &like, err);
        check(st == VTB_OK, "K factored with the effective matrix's analysis: %d (\"%s\")",
              st, err);
        vtb_spd *bad = NULL;
        st = vtb_spd_create_like(eff, (size_t)n - 1, sy.nnz, sy.rows, sy.fe.col, kv, &bad, err);
        check(st == VTB_E_INVALID && bad == NULL, "a size other than like's is rejected: %d", st);
        err[0] = '\0';
    }
    /* the triplets in reverse: columns come in decreasing rows */
    int *rr = malloc(sy.nnz * sizeof(int)), *rc = malloc(sy.nnz * sizeof(int));
    double *rv = malloc(sy.nnz * sizeof(double));
    for (size_t q = 0; q < sy.nnz; ++q) {
        rr[q] = sy.rows[sy.nnz - 1 - q];
        rc[q] = sy.fe.col[sy.nnz - 1 - q];
        rv[q] = kv[sy.nnz - 1 - q];
    }
    st = vtb_spd_create_ordered((size_t)n, sy.nnz, rr, rc, rv, perm, &general, err);
    check(st == VTB_OK, "K factored from reversed triplets: %d (\"%s\")", st, err);
    /* each diagonal entry as two halves (v/2 + v/2 = v exactly) */
    int *dr = malloc((sy.nnz + (size_t)n) * sizeof(int));
    int *dc = malloc((sy.nnz + (size_t)n) * sizeof(int));
    double *dv = malloc((sy.nnz + (size_t)n) * sizeof(double));
    size_t nd = 0;
    for (size_t q = 0; q < sy.nnz; ++q) {
        int diag = sy.rows[q] == sy.fe.col[q];
        dr[nd] = sy.rows[q];
        dc[nd] = sy.fe.col[q];
        dv[nd++] = diag ? 0.5 * kv[q] : kv[q];
        if (diag) {
            dr[nd] = dc[nd] = sy.rows[q];
            dv[nd++] = 0.5 * kv[q];
        }
    }
    st = vtb_spd_create_ordered((size_t)n, nd, dr, dc, dv, perm, &dup, err);
    check(st == VTB_OK, "K factored from duplicates (summed): %d (\"%s\")", st, err);
    vtb_spd *none = NULL;
    st = vtb_spd_create_like(NULL, (size_t)n, sy.nnz, sy.rows, sy.fe.col, kv, &none, err);
    check(st == VTB_E_INVALID && none == NULL, "a NULL like is rejected: %d", st);
    if (fresh != NULL && like != NULL && general != NULL && dup != NULL) {
        solve_free(fresh, &sy.fe, b, x[0]);
        solve_free(like, &sy.fe, b, x[1]);
        solve_free(general, &sy.fe, b, x[2]);
        solve_free(dup, &sy.fe, b, x[3]);
        check(memcmp(x[0], x[1], (size_t)n * sizeof(double)) == 0,
              "K's solve with the reused analysis = its own, bit for bit");
        check(memcmp(x[0], x[2], (size_t)n * sizeof(double)) == 0,
              "K's solve from reversed triplets = from rows in order, bit for bit");
        check(memcmp(x[0], x[3], (size_t)n * sizeof(double)) == 0,
              "K's solve from duplicates (the general path) = without, bit for bit");
    } else {
        vtb_spd_free(fresh);
        vtb_spd_free(like);
        vtb_spd_free(general);
        vtb_spd_free(dup);
    }
    vtb_spd_free(eff);
    for (int i = 0; i < 4; ++i) free(x[i]);
    free(dr);
    free(dc);
    free(dv);
    free(rr);
    free(rc);
    free(rv);
    free(b);
    free(kv);
    free(perm);
    free_system(&sy);
}

int main(void)
{
    track_case("default ring (120 m)", VTB_TRACK_CIRCULAR, 0.0, 0.0);
    track_case("ring of 4 elements a span", VTB_TRACK_CIRCULAR, 0.0, 4.0);
    /* 392 spans: the factor's fill round the ring decays to subnormals,
     * which the solve keeps as zeros */
    track_case("ring of 392 spans (235.2 m)", VTB_TRACK_CIRCULAR, 235.2, 0.0);
    track_case("long track (720 m)", VTB_TRACK_LONG, 720.0, 0.0);
    products("default ring", VTB_TRACK_CIRCULAR, 0.0, 0.0);
    products("ring of 4 elements a span", VTB_TRACK_CIRCULAR, 0.0, 4.0);
    products("ring of 3 spans", VTB_TRACK_CIRCULAR, 1.8, 0.0);
    products("long track", VTB_TRACK_LONG, 720.0, 0.0);
    bad_orderings();
    factor_like();
    return check_summary("test_track_solve");
}
