/*
 * test_hetenyi: static deflection of the rail on the long track under one
 * wheel load against Hetenyi's beam on an elastic (Winkler) foundation, the
 * discrete supports smeared to k = kz1 / spacing:
 *
 *   w(x) = w0 exp(-beta |x|) (cos beta|x| + sin beta|x|),
 *   w0 = P beta / (2 k),  beta = (k / (4 EI))^(1/4).
 *
 * The load sits once over a support (a node) and once at mid-span between
 * two supports.  The discrete model must agree within 3 % of w0; the
 * difference must be the discreteness of the supports, so it shrinks
 * (as (beta l)^4) when the spacing is refined at constant k, and the
 * smeared value lies between the over-support and mid-span values once the
 * bending of the loaded element itself, which the cubic interpolation of
 * one element per span cannot show, is added (see below).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "sparse_solver.h"
#include "rail_fe.h"

#define P_LOAD 60e3
#define LENGTH 120.0

struct problem {
    vtb_track *t;
    struct vtb_fe fe;
    vtb_spd *K;
    double EI, k, beta, w0, l, kz1;
};

static int setup(struct problem *pb, double spacing, double k_smeared)
{
    memset(pb, 0, sizeof *pb);
    if (vtb_track_create(VTB_TRACK_LONG, &pb->t) != VTB_OK) return -1;
    vtb_track_set(pb->t, VTB_TRACK_LENGTH, LENGTH);
    vtb_track_set(pb->t, VTB_TRACK_SPACING, spacing);
    if (k_smeared > 0.0) vtb_track_set(pb->t, VTB_TRACK_KZ1, k_smeared * spacing);
    double E, I;
    vtb_track_get(pb->t, VTB_TRACK_E, &E);
    vtb_track_get(pb->t, VTB_TRACK_I, &I);
    vtb_track_get(pb->t, VTB_TRACK_KZ1, &pb->kz1);
    pb->l = spacing;
    pb->EI = E * I;
    pb->k = pb->kz1 / spacing;
    pb->beta = pow(pb->k / (4.0 * pb->EI), 0.25);
    pb->w0 = P_LOAD * pb->beta / (2.0 * pb->k);
    char err[VTB_ERRMSG_SIZE] = "";
    int st = vtb_fe_build(pb->t, &pb->fe, err);
    if (st != VTB_OK) {
        printf("vtb_fe_build: %s\n", err);
        return st;
    }
    /* static stiffness as upper-triangle triplets from the CSR */
    const struct vtb_fe *fe = &pb->fe;
    size_t nnz = (size_t)fe->row_ptr[fe->n_dof], m = 0;
    int *rows = malloc(nnz * sizeof(int)), *cols = malloc(nnz * sizeof(int));
    double *vals = malloc(nnz * sizeof(double));
    for (int r = 0; r < fe->n_dof; ++r)
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q)
            if (r <= fe->col[q]) rows[m] = r, cols[m] = fe->col[q], vals[m++] = fe->k[q];
    st = vtb_spd_create((size_t)fe->n_dof, m, rows, cols, vals, &pb->K, err);
    if (st != VTB_OK) printf("vtb_spd_create: %s\n", err);
    free(rows);
    free(cols);
    free(vals);
    return st;
}

static void teardown(struct problem *pb)
{
    vtb_spd_free(pb->K);
    vtb_fe_free(&pb->fe);
    vtb_track_free(pb->t);
}

static double rail_z(const struct vtb_fe *fe, const double *u, double x)
{
    struct vtb_rail_point pt;
    if (vtb_fe_locate(fe, x, &pt) != 0) return NAN;
    double s = 0.0;
    for (int a = 0; a < 6; ++a)
        if (pt.dof[a] >= 0) s += pt.nz[a] * u[pt.dof[a]];
    return s;
}

/* Solve K u = f for the load P down at chainage x0; u must hold n_dof. */
static int solve_load(struct problem *pb, double x0, double *u)
{
    const struct vtb_fe *fe = &pb->fe;
    struct vtb_rail_point pt;
    memset(u, 0, (size_t)fe->n_dof * sizeof(double));
    if (vtb_fe_locate(fe, x0, &pt) != 0) return -1;
    for (int a = 0; a < 6; ++a)
        if (pt.dof[a] >= 0) u[pt.dof[a]] += -P_LOAD * pt.nz[a];
    return vtb_spd_solve(pb->K, u, u);
}

/* An independent reference for the discretely supported rail: the same
 * beam meshed with r Hermite elements per support span (supports only at
 * every r-th node, ends clamped), assembled and solved here with a banded
 * Cholesky.  Its nodal values are exact for the discrete-support beam, so
 * at a load position that is a node of the fine mesh it gives the exact
 * deflection under the load. */
static double refined_deflection(double EI, double kz1, double l, int r, double x0)
{
    const double h = l / r;
    const int nel = (int)lround(LENGTH / h), nn = nel + 1, n = 2 * nn, bw = 3;
    double *A = calloc((size_t)n * (size_t)n, sizeof(double));
    double *f = calloc((size_t)n, sizeof(double));
    const double c = EI / (h * h * h);
    const double kb[16] = {12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h,
                           -12, -6 * h, 12, -6 * h, 6 * h, 2 * h * h, -6 * h, 4 * h * h};
    for (int e = 0; e < nel; ++e)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) A[(2 * e + a) * n + 2 * e + b] += c * kb[a * 4 + b];
    for (int i = 0; i < nn; i += r) A[2 * i * n + 2 * i] += kz1;
    int node = (int)lround(x0 / h);
    f[2 * node] = -P_LOAD; /* x0 must be a node of the fine mesh */
    for (int d = 0; d < n; ++d) { /* clamp both ends */
        int end = d < 2 || d >= n - 2;
        if (!end) continue;
        for (int j = 0; j < n; ++j) A[d * n + j] = A[j * n + d] = 0.0;
        A[d * n + d] = 1.0;
        f[d] = 0.0;
    }
    for (int j = 0; j < n; ++j) { /* banded Cholesky, lower triangle */
        int j0 = j - bw < 0 ? 0 : j - bw;
        double dj = A[j * n + j];
        for (int k = j0; k < j; ++k) dj -= A[j * n + k] * A[j * n + k];
        dj = sqrt(dj);
        A[j * n + j] = dj;
        for (int i = j + 1; i <= j + bw && i < n; ++i) {
            double v = A[i * n + j];
            int k0 = i - bw < 0 ? 0 : i - bw;
            for (int k = k0 > j0 ? k0 : j0; k < j; ++k) v -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = v / dj;
        }
    }
    for (int i = 0; i < n; ++i) {
        double v = f[i];
        for (int k = i - bw < 0 ? 0 : i - bw; k < i; ++k) v -= A[i * n + k] * f[k];
        f[i] = v / A[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double v = f[i];
        for (int k = i + 1; k <= i + bw && k < n; ++k) v -= A[k * n + i] * f[k];
        f[i] = v / A[i * n + i];
    }
    double w = -f[2 * node];
    free(A);
    free(f);
    return w;
}

static double hetenyi(const struct problem *pb, double x)
{
    double bx = pb->beta * fabs(x);
    return pb->w0 * exp(-bx) * (cos(bx) + sin(bx));
}

int main(void)
{
    struct problem pb;
    int st = setup(&pb, 0.6, 0.0);
    CHECK_INT("long track 120 m, spacing 0.6 m: built and factored", st, VTB_OK);
    if (st != VTB_OK) return 1;
    const double k = pb.k;
    printf("EI = %.6g N m^2, k = kz1/spacing = %.6g N/m^2, beta = %.6g 1/m, beta l = %.4f\n",
           pb.EI, pb.k, pb.beta, pb.beta * pb.l);
    printf("Hetenyi w0 = P beta / (2k) = %.6g m for P = %g N\n", pb.w0, P_LOAD);

    double *u = malloc((size_t)pb.fe.n_dof * sizeof(double));
    const double x_node = 0.5 * LENGTH, x_mid = 0.5 * LENGTH + 0.5 * pb.l;
    const char *label[2] = {"over a support (node)", "at mid-span"};
    const double x_load[2] = {x_node, x_mid};
    double w_under[2];
    for (int c = 0; c < 2; ++c) {
        double x0 = x_load[c];
        CHECK_INT("solve", solve_load(&pb, x0, u), VTB_OK);
        double w = -rail_z(&pb.fe, u, x0); /* deflection, positive down */
        w_under[c] = w;
        char name[160];
        printf("load %s at x = %g m: w under the load %.6g m, Hetenyi w0 %.6g m, "
               "difference %+.3f %%\n",
               label[c], x0, w, pb.w0, 100.0 * (w - pb.w0) / pb.w0);
        snprintf(name, sizeof name, "deflection under the load %s vs Hetenyi w0 (3 %%)", label[c]);
        CHECK_NEAR(name, w, pb.w0, 0.03);

        /* equilibrium: the support springs carry the whole load */
        double R = 0.0;
        for (int i = 0; i < pb.fe.n_nodes; ++i) {
            int d = pb.fe.node_dof[3 * i];
            if (d >= 0) R += -pb.kz1 * u[d];
        }
        snprintf(name, sizeof name, "load %s: sum of support reactions = P", label[c]);
        CHECK_NEAR(name, R, P_LOAD, 1e-9);

        /* the deflection line */
        const double dist[] = {0.3, 0.6, 0.9, 1.2, 1.8, 2.4, 3.0, 4.0, 5.0, 6.0, 8.0};
        double worst = 0.0;
        printf("   x (m)   w_fe (mm)   w_Hetenyi (mm)   diff/w0\n");
        for (size_t i = 0; i < sizeof dist / sizeof dist[0]; ++i)
            for (int side = -1; side <= 1; side += 2) {
                double x = dist[i] * side;
                double wf = -rail_z(&pb.fe, u, x0 + x), wh = hetenyi(&pb, x);
                double e = fabs(wf - wh) / pb.w0;
                worst = fmax(worst, e);
                if (side == 1)
                    printf("  %6.2f   %9.5f   %9.5f        %+.4f\n", x, 1e3 * wf, 1e3 * wh,
                           (wf - wh) / pb.w0);
                snprintf(name, sizeof name, "load %s: w(%+g m) vs Hetenyi, |diff|/w0", label[c], x);
                CHECK_ABS_Q(name, e, 0.0, 0.03);
            }
        snprintf(name, sizeof name,
                 "load %s: deflection line at 0.3..8 m both sides, worst |diff|/w0", label[c]);
        CHECK_ABS(name, worst, 0.0, 0.03);
        /* the line lifts beyond the first zero crossing 3 pi / (4 beta) */
        double x_up = 3.0 * 3.14159265358979 / (4.0 * pb.beta) + 0.5;
        snprintf(name, sizeof name, "load %s: rail lifts beyond 3 pi/(4 beta) = %.3f m", label[c],
                 x_up - 0.5);
        CHECK_TRUE(name, rail_z(&pb.fe, u, x0 + x_up) > 0.0);
        /* symmetric about a load at a node or at mid-span */
        double asym = 0.0;
        for (int i = 1; i <= 20; ++i)
            asym = fmax(asym, fabs(rail_z(&pb.fe, u, x0 + 0.17 * i) -
                                   rail_z(&pb.fe, u, x0 - 0.17 * i)));
        snprintf(name, sizeof name, "load %s: deflection symmetric, max |w(x) - w(-x)|/w0",
                 label[c]);
        CHECK_ABS(name, asym / pb.w0, 0.0, 1e-9);
        /* a point far from the load is at rest (the fixed ends do not matter) */
        snprintf(name, sizeof name, "load %s: w(40 m)/w0 ~ 0", label[c]);
        CHECK_ABS(name, rail_z(&pb.fe, u, x0 + 40.0) / pb.w0, 0.0, 1e-9);
    }
    /* Explaining the difference.  The supports sit at the nodes, so between
     * two nodes the rail is a free beam: its nodal values and rotations are
     * exact (Hermite elements, consistent load), but under a load inside an
     * element the cubic interpolation misses the element's own bending, the
     * clamped-clamped beam deflection under a central load, P l^3/(192 EI).
     * With it added, the smeared (Hetenyi) value lies between the load over
     * a support (locally stiffer) and the load at mid-span (softer). */
    const double local = P_LOAD * pb.l * pb.l * pb.l / (192.0 * pb.EI);
    const double w_mid_exact = w_under[1] + local;
    printf("mid-span: FE interpolation %.6g m + element bending P l^3/(192 EI) %.6g m = "
           "%.6g m (%+.3f %% from w0); the interpolation alone is %.3f %% of w0 short, "
           "= (beta l)^3 / 24 = %.3f %%\n",
           w_under[1], local, w_mid_exact, 100.0 * (w_mid_exact - pb.w0) / pb.w0,
           100.0 * local / pb.w0, 100.0 * pow(pb.beta * pb.l, 3.0) / 24.0);
    CHECK_NEAR("P l^3/(192 EI) / w0 = (beta l)^3 / 24", local / pb.w0,
               pow(pb.beta * pb.l, 3.0) / 24.0, 1e-12);
    CHECK_TRUE("w(over support) < w0 (Hetenyi) < w(mid-span, with the element bending)",
               w_under[0] < pb.w0 && pb.w0 < w_mid_exact);

    /* the explanation checked against an independent fine mesh (4 elements
     * per span): the library's deflection under a load at xi in an element
     * plus the clamped-beam term P l^3 xi^3 (1-xi)^3 / (3 EI) is the exact
     * deflection of the discretely supported rail; at a node it is exact
     * as it stands */
    {
        const double xis[4] = {0.0, 0.25, 0.5, 0.75};
        for (int c = 0; c < 4; ++c) {
            double xi = xis[c], x0 = 0.5 * LENGTH + xi * pb.l;
            solve_load(&pb, x0, u);
            double w_lib = -rail_z(&pb.fe, u, x0);
            double w_loc = P_LOAD * pow(pb.l, 3.0) * pow(xi * (1.0 - xi), 3.0) / (3.0 * pb.EI);
            double w_ref = refined_deflection(pb.EI, pb.kz1, pb.l, 4, x0);
            char name[192];
            printf("load at xi = %.2f: library FE %.7g m + clamped-beam term %.4g m = %.7g m; "
                   "fine mesh %.7g m\n",
                   xi, w_lib, w_loc, w_lib + w_loc, w_ref);
            snprintf(name, sizeof name,
                     "load at xi = %.2f: FE + P l^3 xi^3(1-xi)^3/(3EI) = fine-mesh deflection",
                     xi);
            CHECK_NEAR(name, w_lib + w_loc, w_ref, 1e-9);
        }
    }
    free(u);
    teardown(&pb);

    /* Refine the spacing at constant smeared stiffness k: the discrete model
     * tends to Hetenyi.  The discreteness parameter of a beam on discrete
     * supports is k l^4 / EI = 4 (beta l)^4, so the support error falls by
     * about 16 per halving; the interpolation shortfall at mid-span,
     * (beta l)^3 / 24, by 8. */
    const double spacing[3] = {0.6, 0.3, 0.15};
    double err_node[3], err_mid[3], short_mid[3];
    for (int s = 0; s < 3; ++s) {
        struct problem q;
        st = setup(&q, spacing[s], k);
        CHECK_INT("refined track built", st, VTB_OK);
        if (st != VTB_OK) return 1;
        double *v = malloc((size_t)q.fe.n_dof * sizeof(double));
        solve_load(&q, 0.5 * LENGTH, v);
        double wn = -rail_z(&q.fe, v, 0.5 * LENGTH);
        solve_load(&q, 0.5 * LENGTH + 0.5 * spacing[s], v);
        double wm = -rail_z(&q.fe, v, 0.5 * LENGTH + 0.5 * spacing[s]);
        double wl = P_LOAD * pow(spacing[s], 3.0) / (192.0 * q.EI);
        err_node[s] = (wn - q.w0) / q.w0;
        err_mid[s] = (wm + wl - q.w0) / q.w0;
        short_mid[s] = (wm - q.w0) / q.w0;
        printf("spacing %.3f m (beta l = %.4f, kz1 = %.5g N/m): over support %+.5f %%, "
               "mid-span %+.5f %% (FE interpolation %+.5f %%)\n",
               spacing[s], q.beta * spacing[s], q.kz1, 100.0 * err_node[s], 100.0 * err_mid[s],
               100.0 * short_mid[s]);
        CHECK_TRUE("over support < Hetenyi < mid-span at this spacing",
                   err_node[s] < 0.0 && err_mid[s] > 0.0);
        free(v);
        teardown(&q);
    }
    for (int s = 0; s < 2; ++s) {
        char name[160];
        snprintf(name, sizeof name,
                 "spacing %.2f -> %.2f m: support error over a support falls by > 10 (4th "
                 "order: 16), ratio %.2f",
                 spacing[s], spacing[s + 1], err_node[s] / err_node[s + 1]);
        CHECK_TRUE(name, fabs(err_node[s]) > 10.0 * fabs(err_node[s + 1]));
        snprintf(name, sizeof name,
                 "spacing %.2f -> %.2f m: support error at mid-span falls by > 10, ratio %.2f",
                 spacing[s], spacing[s + 1], err_mid[s] / err_mid[s + 1]);
        CHECK_TRUE(name, fabs(err_mid[s]) > 10.0 * fabs(err_mid[s + 1]));
    }
    return check_summary("test_hetenyi");
}
