/*
 * test_rail_mesh: the rail under a wheel with n Euler elements per support
 * span (VTB_TRACK_ELEMENTS_PER_SPAN) and the loaded element's own bending
 * (VTB_TRACK_ELEMENT_BENDING), issue 17.
 *
 * The reference is a converged model of the same rail computed here: 24
 * Hermite elements per span, supports on every 24th node, ends clamped,
 * assembled and solved with a banded Cholesky of its own.  Its nodal
 * values are exact for the Euler beam on discrete supports, and every load
 * and every point read below sits on one of its nodes, so it is exact
 * there.  Checked:
 *  1. the keys: defaults, bounds, messages;
 *  2. one point load at 7 places across a span (the track's FE and the
 *     rail point's local compliance): within 0.2 % of the reference with
 *     the element bending, for 1, 2, 4, 8 elements a span; larger at
 *     mid-span than over a support; without it one element a span is
 *     1.6 % stiff at mid-span, the variation of the wrong sign;
 *  3. the vehicle standing (the integrator's static equilibrium) with
 *     wheel 1 at 7 places across a span: the rail under all four wheels
 *     against the reference under the four static wheel loads;
 *  4. a monitor in an element a wheel loads reads the rail there, the
 *     element's own bending included;
 *  5. supports, monitors and base motion with 4 elements a span, on the
 *     ring and the long track: one support per span end, support forces
 *     carry the wheel loads, a monitor reads the rail;
 *  6. on the ring, a chainage's track position and element are fmod's and
 *     floor's bit for bit (vtb_fe_locate skips both on the first laps).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "sparse_solver.h"
#include "rail_fe.h"

#define SPACING 0.6
#define LENGTH 120.0
#define REF_PER_SPAN 24
#define P_LOAD 60e3
#define N_POS 7 /* places across a span: x/l = 0, 1/6, ..., 1 */

static double par(const vtb_track *t, int key)
{
    double v = 0.0;
    vtb_track_get(t, key, &v);
    return v;
}

/* ---- the reference: a banded solve of the fine mesh ---------------------- */

struct reference {
    int nn, n;  /* nodes, unknowns (z, theta per node) */
    double h;   /* element length */
    double *L;  /* banded Cholesky factor, n rows of BW + 1 */
};
#define BW 3

static double *band(const struct reference *r, int i, int j) /* j <= i <= j + BW */
{
    return &r->L[(size_t)i * (BW + 1) + (size_t)(i - j)];
}

static void reference_build(struct reference *r, double EI, double kz1)
{
    r->h = SPACING / REF_PER_SPAN;
    const int nel = (int)lround(LENGTH / r->h);
    r->nn = nel + 1;
    r->n = 2 * r->nn;
    r->L = calloc((size_t)r->n * (BW + 1), sizeof(double));
    const double h = r->h, c = EI / (h * h * h);
    const double kb[16] = {12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h,
                           -12, -6 * h, 12, -6 * h, 6 * h, 2 * h * h, -6 * h, 4 * h * h};
    for (int e = 0; e < nel; ++e)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b <= a; ++b) *band(r, 2 * e + a, 2 * e + b) += c * kb[a * 4 + b];
    for (int i = 0; i < r->nn; i += REF_PER_SPAN) *band(r, 2 * i, 2 * i) += kz1;
    for (int d = 0; d < r->n; ++d) { /* clamp both ends */
        if (d >= 2 && d < r->n - 2) continue;
        for (int k = 0; k <= BW; ++k) {
            if (d - k >= 0) *band(r, d, d - k) = 0.0;
            if (d + k < r->n) *band(r, d + k, d) = 0.0;
        }
        *band(r, d, d) = 1.0;
    }
    for (int j = 0; j < r->n; ++j) { /* L L' */
        double dj = *band(r, j, j);
        for (int k = j - BW < 0 ? 0 : j - BW; k < j; ++k) dj -= *band(r, j, k) * *band(r, j, k);
        dj = sqrt(dj);
        *band(r, j, j) = dj;
        for (int i = j + 1; i <= j + BW && i < r->n; ++i) {
            double v = *band(r, i, j);
            for (int k = i - BW < 0 ? 0 : i - BW; k < j; ++k) v -= *band(r, i, k) * *band(r, j, k);
            *band(r, i, j) = v / dj;
        }
    }
}

/* The node of the fine mesh at chainage x (-1 if x is not one).  The
 * static equilibrium moves the wheels by 0.4 um along (the suspension's
 * longitudinal springs sit off the bodies' centres), where the deflection
 * under a wheel changes by ~1e-8 of itself: 1 um is near enough. */
static int reference_node(const struct reference *r, double x)
{
    int i = (int)lround(x / r->h);
    return fabs(x - i * r->h) < 1e-6 && i > 0 && i < r->nn - 1 ? i : -1;
}

/* Deflection (down positive) at the nodes at[0..m-1] under downward loads
 * P[k] at the nodes load[k]. */
static void reference_deflection(const struct reference *r, int nl, const int *load,
                                 const double *P, int m, const int *at, double *w)
{
    double *f = calloc((size_t)r->n, sizeof(double));
    for (int k = 0; k < nl; ++k) f[2 * load[k]] += -P[k];
    for (int i = 0; i < r->n; ++i) {
        double v = f[i];
        for (int k = i - BW < 0 ? 0 : i - BW; k < i; ++k) v -= *band(r, i, k) * f[k];
        f[i] = v / *band(r, i, i);
    }
    for (int i = r->n - 1; i >= 0; --i) {
        double v = f[i];
        for (int k = i + 1; k <= i + BW && k < r->n; ++k) v -= *band(r, k, i) * f[k];
        f[i] = v / *band(r, i, i);
    }
    for (int k = 0; k < m; ++k) w[k] = -f[2 * at[k]];
    free(f);
}

/* ---- 1. the keys ---------------------------------------------------------- */

static void test_keys(void)
{
    vtb_track *t;
    vtb_track_create(VTB_TRACK_CIRCULAR, &t);
    CHECK_NEAR("default elements per span", par(t, VTB_TRACK_ELEMENTS_PER_SPAN), 1.0, 0.0);
    CHECK_NEAR("default element bending", par(t, VTB_TRACK_ELEMENT_BENDING), 1.0, 0.0);
    const double bad_n[] = {0.0, -1.0, 1.5, 33.0, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_n / sizeof bad_n[0]; ++i) {
        int s = vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, bad_n[i]);
        printf("  elements per span = %g: status %d, \"%s\"\n", bad_n[i], s, vtb_track_errmsg(t));
        CHECK_INT("elements per span: a bad value is rejected", s, VTB_E_INVALID);
        CHECK_TRUE("  and the message names the key and the range",
                   strstr(vtb_track_errmsg(t), "elements per span") != NULL &&
                       strstr(vtb_track_errmsg(t), "[1, 32]") != NULL);
    }
    const double bad_b[] = {-1.0, 0.5, 2.0, NAN};
    for (size_t i = 0; i < sizeof bad_b / sizeof bad_b[0]; ++i) {
        int s = vtb_track_set(t, VTB_TRACK_ELEMENT_BENDING, bad_b[i]);
        printf("  element bending = %g: status %d, \"%s\"\n", bad_b[i], s, vtb_track_errmsg(t));
        CHECK_INT("element bending: a bad value is rejected", s, VTB_E_INVALID);
    }
    CHECK_NEAR("rejected values leave the defaults", par(t, VTB_TRACK_ELEMENTS_PER_SPAN) +
                                                         par(t, VTB_TRACK_ELEMENT_BENDING),
               2.0, 0.0);
    CHECK_INT("32 elements a span accepted", vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, 32),
              VTB_OK);
    CHECK_INT("element bending 0 accepted", vtb_track_set(t, VTB_TRACK_ELEMENT_BENDING, 0),
              VTB_OK);
    vtb_track *c = vtb_track_clone(t);
    CHECK_NEAR("the clone keeps elements per span", par(c, VTB_TRACK_ELEMENTS_PER_SPAN), 32, 0.0);
    vtb_track_free(c);
    vtb_track_free(t);
}

/* ---- 2. one point load: the track's FE and the rail point ----------------- */

static vtb_track *long_track(int per_span, int bending)
{
    vtb_track *t;
    vtb_track_create(VTB_TRACK_LONG, &t);
    vtb_track_set(t, VTB_TRACK_LENGTH, LENGTH);
    vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, per_span);
    vtb_track_set(t, VTB_TRACK_ELEMENT_BENDING, bending);
    return t;
}

/* Static deflection (down positive) under a point load P_LOAD at x: the
 * nodal solution interpolated, plus the loaded element's own bending. */
static int fe_deflection(const vtb_track *t, const double *x, int m, double *w)
{
    struct vtb_fe fe;
    char err[VTB_ERRMSG_SIZE] = "";
    if (vtb_fe_build(t, &fe, err) != VTB_OK) {
        printf("vtb_fe_build: %s\n", err);
        return -1;
    }
    size_t nnz = (size_t)fe.row_ptr[fe.n_dof], q = 0;
    int *rows = malloc(nnz * sizeof(int)), *cols = malloc(nnz * sizeof(int));
    double *vals = malloc(nnz * sizeof(double)), *u = malloc((size_t)fe.n_dof * sizeof(double));
    for (int r = 0; r < fe.n_dof; ++r)
        for (int k = fe.row_ptr[r]; k < fe.row_ptr[r + 1]; ++k)
            if (r <= fe.col[k]) rows[q] = r, cols[q] = fe.col[k], vals[q++] = fe.k[k];
    vtb_spd *K = NULL;
    int st = vtb_spd_create((size_t)fe.n_dof, q, rows, cols, vals, &K, err);
    for (int j = 0; j < m && st == VTB_OK; ++j) {
        struct vtb_rail_point pt;
        vtb_fe_locate(&fe, x[j], &pt);
        memset(u, 0, (size_t)fe.n_dof * sizeof(double));
        for (int a = 0; a < 6; ++a)
            if (pt.dof[a] >= 0) u[pt.dof[a]] = -P_LOAD * pt.nz[a];
        st = vtb_spd_solve(K, u, u);
        double z = 0.0;
        for (int a = 0; a < 6; ++a)
            if (pt.dof[a] >= 0) z += pt.nz[a] * u[pt.dof[a]];
        w[j] = -(z - pt.cz * P_LOAD);
    }
    vtb_spd_free(K);
    vtb_fe_free(&fe);
    free(rows);
    free(cols);
    free(vals);
    free(u);
    return st;
}

static void test_point_load(const struct reference *ref)
{
    double x[N_POS], w_ref[N_POS];
    for (int p = 0; p < N_POS; ++p) {
        x[p] = 60.0 + SPACING * p / (N_POS - 1);
        int node = reference_node(ref, x[p]);
        double P = P_LOAD;
        reference_deflection(ref, 1, &node, &P, 1, &node, &w_ref[p]);
    }
    printf("\none load of %g N at 60 m + x, long track of %g m; reference: %d elements a span\n",
           P_LOAD, LENGTH, REF_PER_SPAN);
    printf("  x/l    reference (mm)");
    const int ns[4] = {1, 2, 4, 8};
    for (int b = 1; b >= 0; --b)
        for (int i = 0; i < 4; ++i) printf("  n=%d%s", ns[i], b ? "+b" : "  ");
    printf("   (difference from the reference, %%)\n");
    double dev[2][4][N_POS];
    for (int b = 1; b >= 0; --b)
        for (int i = 0; i < 4; ++i) {
            vtb_track *t = long_track(ns[i], b);
            double w[N_POS];
            CHECK_INT_Q("FE solve", fe_deflection(t, x, N_POS, w), VTB_OK);
            for (int p = 0; p < N_POS; ++p) dev[b][i][p] = 100.0 * (w[p] - w_ref[p]) / w_ref[p];
            vtb_track_free(t);
        }
    for (int p = 0; p < N_POS; ++p) {
        printf("  %.3f  %.6f     ", (double)p / (N_POS - 1), 1e3 * w_ref[p]);
        for (int b = 1; b >= 0; --b)
            for (int i = 0; i < 4; ++i) printf(" %+7.3f", dev[b][i][p]);
        printf("\n");
    }
    char name[200];
    for (int i = 0; i < 4; ++i) {
        double worst = 0.0;
        for (int p = 0; p < N_POS; ++p) {
            snprintf(name, sizeof name,
                     "point load, %d element(s) a span + bending, x/l = %.3f: within 0.2 %%",
                     ns[i], (double)p / (N_POS - 1));
            CHECK_ABS_Q(name, dev[1][i][p], 0.0, 0.2);
            if (fabs(dev[1][i][p]) > fabs(worst)) worst = dev[1][i][p];
        }
        snprintf(name, sizeof name,
                 "point load, %d element(s) a span + bending: worst of %d places within 0.2 %% "
                 "of the reference (in %%; exact but for round-off)",
                 ns[i], N_POS);
        CHECK_ABS(name, worst, 0.0, 0.2);
    }
    CHECK_TRUE("point load: the reference is larger at mid-span than over a support",
               w_ref[N_POS / 2] > w_ref[0]);
    CHECK_NEAR("point load, 1 element, no element bending: over a support it is exact already",
               dev[0][0][0], 0.0, 1e-7);
    CHECK_TRUE("point load, 1 element, no element bending: mid-span more than 1 % stiff",
               dev[0][0][N_POS / 2] < -1.0);
    /* the missing bending at mid-span: P l^3 / (192 EI) */
    vtb_track *t = long_track(1, 1);
    const double EI = par(t, VTB_TRACK_E) * par(t, VTB_TRACK_I);
    vtb_track_free(t);
    CHECK_NEAR("  by the fixed-fixed beam's P l^3 / (192 EI) of the loaded element",
               -dev[0][0][N_POS / 2] / 100.0 * w_ref[N_POS / 2],
               P_LOAD * SPACING * SPACING * SPACING / (192.0 * EI), 1e-6);
}

/* ---- 3. the vehicle standing ---------------------------------------------- */

static vtb_integrator *standing(vtb_track *t, double start)
{
    vtb_vehicle *v;
    vtb_contact *c;
    vtb_integrator *it = NULL;
    vtb_vehicle_create(&v);
    vtb_contact_create(&c);
    vtb_integrator_create(v, t, c, &it);
    vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, start);
    int s = vtb_integrator_init(it);
    if (s != VTB_OK) printf("init: %s\n", vtb_integrator_errmsg(it));
    vtb_vehicle_free(v);
    vtb_contact_free(c);
    return s == VTB_OK ? it : (vtb_integrator_free(it), NULL);
}

static double wq(const vtb_integrator *it, int w, int key)
{
    double v = NAN;
    vtb_integrator_get_wheel(it, w, key, &v);
    return v;
}

static void test_standing(const struct reference *ref)
{
    printf("\nthe vehicle standing, wheel 1 at 60 m + x (long track of %g m): rail deflection "
           "under wheels 1..4 against the reference under the four static wheel loads\n",
           LENGTH);
    const struct {
        int n, bending;
    } meshes[] = {{1, 1}, {2, 1}, {4, 1}, {8, 1}, {1, 0}};
    double w1[5][N_POS], worst[5] = {0};
    char name[160];
    for (int mi = 0; mi < 5; ++mi)
        for (int p = 0; p < N_POS; ++p) {
            vtb_track *t = long_track(meshes[mi].n, meshes[mi].bending);
            /* wheel 1 is lc + lt = 10 m ahead of the car body */
            vtb_integrator *it = standing(t, 50.0 + SPACING * p / (N_POS - 1));
            vtb_track_free(t);
            if (!CHECK_TRUE_Q("standing vehicle prepared", it != NULL)) continue;
            int node[4];
            double P[4], w[4];
            for (int k = 0; k < 4; ++k) {
                P[k] = wq(it, k, VTB_W_VERTICAL_FORCE);
                node[k] = reference_node(ref, wq(it, k, VTB_W_CHAINAGE));
            }
            if (!CHECK_TRUE_Q("every wheel on a node of the reference mesh",
                              node[0] > 0 && node[1] > 0 && node[2] > 0 && node[3] > 0)) {
                vtb_integrator_free(it);
                continue;
            }
            reference_deflection(ref, 4, node, P, 4, node, w);
            for (int k = 0; k < 4; ++k) {
                double got = -wq(it, k, VTB_W_RAIL_VERTICAL);
                double d = 100.0 * (got - w[k]) / w[k];
                if (fabs(d) > fabs(worst[mi])) worst[mi] = d;
                if (meshes[mi].bending) {
                    snprintf(name, sizeof name,
                             "standing, %d element(s) a span + bending, wheel 1 at x/l %.3f: "
                             "wheel %d within 0.2 %%",
                             meshes[mi].n, (double)p / (N_POS - 1), k + 1);
                    CHECK_ABS_Q(name, d, 0.0, 0.2);
                }
                if (k == 0) w1[mi][p] = got;
            }
            vtb_integrator_free(it);
        }
    printf("  x/l    1+b (mm)   2+b (mm)   4+b (mm)   8+b (mm)   1, no bending (mm)\n");
    for (int p = 0; p < N_POS; ++p)
        printf("  %.3f  %.6f   %.6f   %.6f   %.6f   %.6f\n", (double)p / (N_POS - 1),
               1e3 * w1[0][p], 1e3 * w1[1][p], 1e3 * w1[2][p], 1e3 * w1[3][p], 1e3 * w1[4][p]);
    for (int mi = 0; mi < 4; ++mi) {
        snprintf(name, sizeof name,
                 "standing, %d element(s) a span + bending: worst of 28 wheel deflections within "
                 "0.2 %% of the reference (%+.2e %%)",
                 meshes[mi].n, worst[mi]);
        CHECK_ABS(name, worst[mi], 0.0, 0.2);
        snprintf(name, sizeof name,
                 "standing, %d element(s) a span + bending: wheel 1 deflects more at mid-span "
                 "(%.4f mm) than over a support (%.4f mm)",
                 meshes[mi].n, 1e3 * w1[mi][N_POS / 2], 1e3 * w1[mi][0]);
        CHECK_TRUE(name, w1[mi][N_POS / 2] > w1[mi][0] && w1[mi][N_POS / 2] > w1[mi][N_POS - 1]);
    }
    snprintf(name, sizeof name,
             "standing, 1 element, no bending: the old model, %.3f %% off, mid-span stiffer than "
             "over a support (%.4f < %.4f mm)",
             worst[4], 1e3 * w1[4][N_POS / 2], 1e3 * w1[4][0]);
    CHECK_TRUE(name, worst[4] < -1.0 && w1[4][N_POS / 2] < w1[4][0]);
}

/* The element's own deflection away from the load: equal to cz, cx at the
 * load, reciprocal (Maxwell), zero in another element. */
static void test_local_response(void)
{
    vtb_track *t = long_track(2, 1);
    struct vtb_fe fe;
    vtb_fe_build(t, &fe, NULL);
    vtb_track_free(t);
    struct vtb_rail_point p1, p2, p3;
    vtb_fe_locate(&fe, 60.05, &p1);
    vtb_fe_locate(&fe, 60.22, &p2);
    vtb_fe_locate(&fe, 60.40, &p3); /* the next element */
    double gz11, gx11, gz12, gx12, gz21, gx21, gz13, gx13;
    vtb_fe_local_response(&fe, &p1, &p1, &gz11, &gx11);
    vtb_fe_local_response(&fe, &p1, &p2, &gz12, &gx12);
    vtb_fe_local_response(&fe, &p2, &p1, &gz21, &gx21);
    vtb_fe_local_response(&fe, &p1, &p3, &gz13, &gx13);
    CHECK_NEAR("local response at the load = cz", gz11, p1.cz, 1e-14);
    CHECK_NEAR("local response at the load = cx", gx11, p1.cx, 1e-14);
    CHECK_NEAR("local response reciprocal, vertical", gz12, gz21, 1e-12);
    CHECK_NEAR("local response reciprocal, axial", gx12, gx21, 1e-12);
    CHECK_TRUE("local response 0 in another element", gz13 == 0.0 && gx13 == 0.0);
    vtb_fe_free(&fe);
}

/* A monitor in the element a wheel loads reads the rail there, the
 * element's own bending included. */
static void test_monitor_in_loaded_element(const struct reference *ref)
{
    printf("\nmonitor at 60.2 m, wheel 1 standing at 60.1 m (the same element)\n");
    char name[200];
    for (int n = 1; n <= 2; ++n)
        for (int b = 1; b >= 0; --b) {
            vtb_track *t = long_track(n, b);
            vtb_track_add_monitor(t, 60.2, NULL);
            vtb_integrator *it = standing(t, 50.1);
            vtb_track_free(t);
            if (!CHECK_TRUE_Q("prepared", it != NULL)) continue;
            int node[4], at = reference_node(ref, 60.2);
            double P[4], w, z = NAN;
            for (int k = 0; k < 4; ++k) {
                P[k] = wq(it, k, VTB_W_VERTICAL_FORCE);
                node[k] = reference_node(ref, wq(it, k, VTB_W_CHAINAGE));
            }
            reference_deflection(ref, 4, node, P, 1, &at, &w);
            vtb_integrator_get_monitor(it, 0, VTB_M_VERTICAL_DISPLACEMENT, &z);
            double d = 100.0 * (-z - w) / w;
            if (b) {
                snprintf(name, sizeof name,
                         "%d element(s) a span + bending: the monitor reads the reference "
                         "(%+.2e %%)",
                         n, d);
                CHECK_ABS(name, d, 0.0, 1e-6);
            } else {
                printf("     %d element(s) a span, no bending: the monitor is %+.3f %% off\n", n, d);
            }
            vtb_integrator_free(it);
        }
}

/* ---- 4. supports, monitors and base motion --------------------------------- */

static void test_supports(const struct reference *ref)
{
    printf("\nsupports, monitors, base motion with 4 elements a span\n");
    char name[200];
    for (int kind = 0; kind < 2; ++kind) {
        vtb_track *t;
        vtb_track_create(kind == 0 ? VTB_TRACK_CIRCULAR : VTB_TRACK_LONG, &t);
        vtb_track_set(t, VTB_TRACK_LENGTH, LENGTH);
        vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, 4);
        const double xm[2] = {60.0, 61.35}; /* a support; inside an unloaded element */
        vtb_track_add_monitor(t, xm[0], NULL);
        vtb_track_add_monitor(t, xm[1], NULL);
        vtb_integrator *it = standing(t, 50.0);
        vtb_track_free(t);
        const char *kn = kind == 0 ? "ring" : "long track";
        if (!CHECK_TRUE("prepared", it != NULL)) continue;
        int ns = -1;
        vtb_integrator_support_count(it, &ns);
        /* ring: a support at every span end; long track: the end nodes are fixed */
        snprintf(name, sizeof name, "%s: one support per span end, not per node", kn);
        CHECK_INT(name, ns, kind == 0 ? 200 : 199);
        double *x = malloc((size_t)ns * sizeof(double)), *fz = malloc((size_t)ns * sizeof(double));
        CHECK_INT("get_supports", vtb_integrator_get_supports(it, ns, x, fz, NULL), VTB_OK);
        int on_spans = 1;
        double sum = 0.0;
        for (int j = 0; j < ns; ++j) {
            double k = x[j] / SPACING;
            on_spans &= fabs(k - round(k)) < 1e-9 && (j == 0 || x[j] > x[j - 1] || kind == 0);
            sum += fz[j];
        }
        snprintf(name, sizeof name, "%s: the supports sit on the span ends", kn);
        CHECK_TRUE(name, on_spans);
        double load = 0.0;
        for (int k = 0; k < 4; ++k) load += wq(it, k, VTB_W_VERTICAL_FORCE);
        snprintf(name, sizeof name, "%s: the support forces carry the static wheel loads", kn);
        CHECK_NEAR(name, sum, load, 1e-9);
        /* monitors against the reference (the monitors' elements carry no
         * wheel, so the interpolation is the exact deflection there) */
        int node[4], at[2];
        double P[4], w[2];
        for (int k = 0; k < 4; ++k) {
            P[k] = wq(it, k, VTB_W_VERTICAL_FORCE);
            node[k] = reference_node(ref, wq(it, k, VTB_W_CHAINAGE));
        }
        at[0] = reference_node(ref, xm[0]);
        at[1] = reference_node(ref, xm[1]);
        reference_deflection(ref, 4, node, P, 2, at, w);
        for (int m = 0; m < 2; ++m) {
            double z = NAN;
            vtb_integrator_get_monitor(it, m, VTB_M_VERTICAL_DISPLACEMENT, &z);
            snprintf(name, sizeof name, "%s: monitor at %g m reads the rail", kn, xm[m]);
            CHECK_NEAR(name, -z, w[m], 1e-6);
        }
        double zero[300] = {0};
        snprintf(name, sizeof name, "%s: base motion of every support accepted", kn);
        CHECK_INT(name, vtb_integrator_set_support_motion(it, 0, ns, zero, zero, zero, zero),
                  VTB_OK);
        snprintf(name, sizeof name, "%s: base motion of one support more than there are refused", kn);
        CHECK_INT(name, vtb_integrator_set_support_motion(it, 0, ns + 1, zero, NULL, NULL, NULL),
                  VTB_E_RANGE);
        snprintf(name, sizeof name, "%s: 200 steps with 4 elements a span", kn);
        CHECK_INT(name, vtb_integrator_step(it, 200), VTB_OK);
        free(x);
        free(fz);
        vtb_integrator_free(it);
    }
}

/* ---- 6. the ring's track position: fmod's, bit for bit ------------------- */

static void test_ring_position(void)
{
    vtb_track *t;
    vtb_track_create(VTB_TRACK_CIRCULAR, &t);
    vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, 2);
    struct vtb_fe fe;
    CHECK_TRUE("ring mesh builds", vtb_fe_build(t, &fe, NULL) == 0);
    vtb_track_free(t);
    const double L = fe.length;
    const double edges[] = {0.0, -0.0, L, 2.0 * L, -L, -2.0 * L, 3.0 * L, 0.5 * fe.l};
    int bad_s = 0, bad_e = 0, n = 0;
    for (int q = 0; q < (int)(sizeof edges / sizeof edges[0]); ++q)
        for (int d = -3; d <= 3; ++d) {
            double x = edges[q];
            for (int k = 0; k < (d < 0 ? -d : d); ++k) x = nextafter(x, d < 0 ? -1e300 : 1e300);
            for (int lap = 0; lap < 2; ++lap, ++n) {
                /* the reference: fmod into [0, L), as before the fast paths */
                double r = fmod(x, L);
                if (r < 0.0) r += L;
                if (r >= L) r = 0.0;
                double s = vtb_fe_track_position(&fe, x);
                if (memcmp(&r, &s, sizeof r) != 0) ++bad_s;
                struct vtb_rail_point pt;
                vtb_fe_locate(&fe, x, &pt);
                int e = (int)floor(r / fe.l);
                if (e >= fe.n_elements) e = fe.n_elements - 1;
                if (pt.element != e || pt.xi != r / fe.l - e) ++bad_e;
                x += 0.37 * fe.l; /* and a point inside the element */
            }
        }
    for (int i = 0; i <= 3000; ++i, ++n) {
        double x = -1.5 * L + 4.5 * L * i / 3000.0, r = fmod(x, L);
        if (r < 0.0) r += L;
        if (r >= L) r = 0.0;
        double s = vtb_fe_track_position(&fe, x);
        if (memcmp(&r, &s, sizeof r) != 0) ++bad_s;
    }
    printf("  ring position: %d chainages checked\n", n);
    CHECK_TRUE("ring position is fmod's bit for bit", bad_s == 0);
    CHECK_TRUE("ring element and place are floor's", bad_e == 0);
    vtb_fe_free(&fe);
}

int main(void)
{
    test_keys();
    vtb_track *t = long_track(1, 1);
    struct reference ref;
    reference_build(&ref, par(t, VTB_TRACK_E) * par(t, VTB_TRACK_I), par(t, VTB_TRACK_KZ1));
    vtb_track_free(t);
    test_point_load(&ref);
    test_standing(&ref);
    test_local_response();
    test_monitor_in_loaded_element(&ref);
    test_supports(&ref);
    test_ring_position();
    free(ref.L);
    return check_summary("test_rail_mesh");
}
