/*
 * libvtbstruct's deck alone (issue 25 item 1, docs/structures.md): its
 * statics against closed forms.
 *  (a) a simply supported span under a point load: deflections and bearing
 *      reactions against the beam formulas (plus the bearings' own
 *      settlement R/kz, a rigid-body line);
 *  (b) the deck-top motion from bending: a vertical load on a span whose
 *      fixed bearing lies e below the neutral axis moves the first end's
 *      rail level by (e + h) theta(0), theta(0) = -P a b (L + b) / (6 EI L);
 *  (c) a 24 + 32 + 24 m continuous deck under point loads against the
 *      three-moment (Clapeyron) solution of tests/bridge/girder_host.h;
 *  (d) +35 K on one fixed bearing, no load: the free end moves alpha dT L,
 *      the bearings carry nothing, the deck has no axial force;
 *  (e) the bearings' forces balance the loads: longitudinal loads at
 *      several levels and vertical loads, sum and moment; a deck with
 *      joints (two simply supported spans) does so span by span.
 *  (f) the first bending frequency of a simply supported span.
 * Every datum is for the whole structure, and the share (0.5) must not
 * change any displacement or reported force: each case runs at share 0.5
 * and 1.
 */
#include <math.h>
#include <stdio.h>

#include "girder_host.h"
#include "vtb_check.h"
#include "vtbstruct.h"

#define SMUST(call)                                                                  \
    do {                                                                             \
        int st_ = (call);                                                            \
        if (st_ != VTBS_OK) {                                                        \
            printf("FAIL %s:%d: %s -> %s\n", __FILE__, __LINE__, #call, vtbs_strerror(st_)); \
            return;                                                                  \
        }                                                                            \
    } while (0)

static const double EI = 2.0e11, EA = 3.0e11, MASS = 2.0e4;

static vtbs_deck *make(int n, const double *spans, int continuous, double share)
{
    vtbs_deck *d = NULL;
    if (vtbs_deck_create(100.0, n, spans, continuous, &d) != VTBS_OK) return NULL;
    vtbs_deck_set(d, VTBS_EA, EA);
    vtbs_deck_set(d, VTBS_EI, EI);
    vtbs_deck_set(d, VTBS_MASS, MASS);
    vtbs_deck_set(d, VTBS_SHARE, share);
    vtbs_deck_set(d, VTBS_ELEMENT_LENGTH, 0.5);
    return d;
}

/* (a), (b) */
static void point_load(double share)
{
    const double L = 30.0, a = 10.0, b = L - a, P = 2.0e5, kz = 5e10, e = 2.0, h = 1.5;
    vtbs_deck *d = make(1, &L, 1, share);
    SMUST(vtbs_deck_set(d, VTBS_BEARINGS_BELOW_NA, e));
    SMUST(vtbs_deck_set(d, VTBS_RAIL_ABOVE_NA, h));
    SMUST(vtbs_deck_add_bearing(d, 0, 0, VTBS_BEARING_FIXED, 1e9, kz, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, 0, VTBS_BEARING_SLIDING, 0.0, kz, INFINITY, NULL));
    SMUST(vtbs_deck_add_load(d, 100.0 + a, 0.0, P, 0.0));
    SMUST(vtbs_deck_solve_static(d));
    double R0 = P * b / L, R1 = P * a / L, f0, f1, z0, z1, fx0;
    SMUST(vtbs_deck_bearing_force(d, 0, &fx0, &f0));
    SMUST(vtbs_deck_bearing_force(d, 1, NULL, &f1));
    char name[160];
    snprintf(name, sizeof name, "(a) share %.1f: reactions P b/L, P a/L (N)", share);
    CHECK_NEAR(name, f0 + f1, P, 1e-9);
    CHECK_NEAR(name, f0, R0, 1e-9);
    CHECK_NEAR(name, f1, R1, 1e-9);
    z0 = -R0 / kz;
    z1 = -R1 / kz; /* the bearings' settlement: a rigid-body line */
    double worst = 0.0;
    for (double x = 0.0; x <= L + 1e-9; x += 2.5) {
        double w;
        SMUST(vtbs_deck_displacement(d, 100.0 + x, 0.0, NULL, &w, NULL));
        double bx = x <= a ? b * x * (L * L - b * b - x * x) : a * (L - x) * (L * L - a * a - (L - x) * (L - x));
        double want = -P * bx / (6.0 * L * EI) + z0 + (z1 - z0) * x / L;
        worst = fmax(worst, fabs(w - want));
    }
    double wa;
    SMUST(vtbs_deck_displacement(d, 100.0 + a, 0.0, NULL, &wa, NULL));
    double want_a = -P * a * a * b * b / (3.0 * EI * L) + z0 + (z1 - z0) * a / L;
    snprintf(name, sizeof name, "(a) share %.1f: deflection under the load P a^2 b^2/(3 EI L) (m)", share);
    CHECK_NEAR(name, wa, want_a, 1e-9);
    snprintf(name, sizeof name, "(a) share %.1f: deflection line, worst |w - formula| (m)", share);
    CHECK_ABS(name, worst, 0.0, 1e-9 * fabs(want_a));
    /* (b): no longitudinal force, so the fixed bearing point stays: u + e theta = 0 */
    double th0 = -P * a * b * (L + b) / (6.0 * EI * L) + (z1 - z0) / L, u_rail, u_bear;
    SMUST(vtbs_deck_displacement(d, 100.0, h, &u_rail, NULL, NULL));
    SMUST(vtbs_deck_displacement(d, 100.0, -e, &u_bear, NULL, NULL));
    snprintf(name, sizeof name, "(b) share %.1f: fixed bearing carries no longitudinal force (N)", share);
    CHECK_ABS(name, fx0, 0.0, 1e-6);
    snprintf(name, sizeof name, "(b) share %.1f: rail level at the first end moves -(e + h) theta(0) (m)", share);
    CHECK_NEAR(name, u_rail, -(e + h) * th0, 1e-9);
    CHECK_ABS("(b) the bearing level stays (m)", u_bear, 0.0, 1e-12);
    vtbs_deck_free(d);
}

/* (c) */
static void continuous(double share)
{
    const double spans[3] = {24.0, 32.0, 24.0};
    vtbs_deck *d = make(3, spans, 1, share);
    const double kz = 1e18; /* practically rigid: the three-moment solution has none */
    SMUST(vtbs_deck_add_bearing(d, 0, 0, VTBS_BEARING_SLIDING, 0.0, kz, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, 0, VTBS_BEARING_FIXED, 1e9, kz, 2e9, NULL));
    SMUST(vtbs_deck_add_bearing(d, 2, 0, VTBS_BEARING_SLIDING, 0.0, kz, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 3, 0, VTBS_BEARING_SLIDING, 0.0, kz, INFINITY, NULL));
    const double xp[5] = {7.3, 30.0, 41.15, 47.0, 70.2}, P[5] = {1e5, 2e5, 1.5e5, 1.5e5, 8e4};
    for (int j = 0; j < 5; ++j) SMUST(vtbs_deck_add_load(d, 100.0 + xp[j], 0.0, P[j], 0.0));
    SMUST(vtbs_deck_solve_static(d));
    struct gh_girder g;
    gh_defaults(&g);
    g.EI = EI;
    double worst = 0.0, peak = 0.0;
    for (double x = 0.0; x <= 80.0 + 1e-9; x += 0.5) {
        double w;
        SMUST(vtbs_deck_displacement(d, 100.0 + x, 0.0, NULL, &w, NULL));
        double want = -gh_three_moment(&g, 5, xp, P, x);
        worst = fmax(worst, fabs(w - want));
        peak = fmax(peak, fabs(want));
    }
    char name[160];
    snprintf(name, sizeof name, "(c) share %.1f: 24+32+24 m continuous, worst |w - three-moment| / peak",
             share);
    CHECK_ABS(name, worst / peak, 0.0, 1e-7);
    double sum = 0.0, fz;
    for (int b = 0; b < 4; ++b) {
        SMUST(vtbs_deck_bearing_force(d, b, NULL, &fz));
        sum += fz;
    }
    CHECK_NEAR("(c) vertical reactions sum to the loads (N)", sum, 6.8e5, 1e-9);
    printf("     (c) peak deflection %.6f mm\n", 1e3 * peak);
    vtbs_deck_free(d);
}

/* (d) */
static void temperature(double share)
{
    const double L = 60.0, dT = 35.0, alpha = 1e-5;
    vtbs_deck *d = make(1, &L, 1, share);
    SMUST(vtbs_deck_set(d, VTBS_ALPHA, alpha));
    SMUST(vtbs_deck_set(d, VTBS_TEMPERATURE_CHANGE, dT));
    SMUST(vtbs_deck_set(d, VTBS_RAIL_ABOVE_NA, 1.21));
    SMUST(vtbs_deck_set(d, VTBS_BEARINGS_BELOW_NA, 4.79));
    SMUST(vtbs_deck_add_bearing(d, 0, 0, VTBS_BEARING_FIXED, 6e8, 1e10, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e10, INFINITY, NULL));
    SMUST(vtbs_deck_solve_static(d));
    double u0, u1, fx, N, M;
    SMUST(vtbs_deck_displacement(d, 100.0, 1.21, &u0, NULL, NULL));
    SMUST(vtbs_deck_displacement(d, 160.0, 1.21, &u1, NULL, NULL));
    SMUST(vtbs_deck_bearing_force(d, 0, &fx, NULL));
    SMUST(vtbs_deck_section_force(d, 130.0, &N, &M));
    char name[160];
    snprintf(name, sizeof name, "(d) share %.1f: +35 K, free end moves alpha dT L (m)", share);
    CHECK_NEAR(name, u1, alpha * dT * L, 1e-9);
    CHECK_ABS("(d) fixed end stays (m)", u0, 0.0, 1e-12);
    /* round-off against EA alpha dT = 1.05e8 N of restrained force */
    CHECK_ABS("(d) fixed bearing force (N)", fx, 0.0, 1e-3);
    CHECK_ABS("(d) no axial force, no moment (N, N m)", fabs(N) + fabs(M), 0.0, 1e-3);
    vtbs_deck_free(d);
}

/* (e) */
static void balance(double share)
{
    const double spans[2] = {20.0, 25.0};
    vtbs_deck *d = make(2, spans, 0, share); /* a joint at pier 1 */
    SMUST(vtbs_deck_set(d, VTBS_BEARINGS_BELOW_NA, 1.8));
    SMUST(vtbs_deck_set(d, VTBS_RAIL_ABOVE_NA, 0.9));
    SMUST(vtbs_deck_add_bearing(d, 0, 0, VTBS_BEARING_FIXED, 8e8, 2e10, 3e8, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, -1, VTBS_BEARING_SLIDING, 0.0, 2e10, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, +1, VTBS_BEARING_FIXED, 6e8, 2e10, 4e8, NULL));
    SMUST(vtbs_deck_add_bearing(d, 2, 0, VTBS_BEARING_SLIDING, 0.0, 2e10, INFINITY, NULL));
    /* span 1: 100..120, span 2: 120..145; a load at 120.0 is on span 1 */
    SMUST(vtbs_deck_add_load(d, 105.0, 3e4, 1e5, 0.9));
    SMUST(vtbs_deck_add_load(d, 120.0, -1e4, 5e4, 0.0));
    SMUST(vtbs_deck_add_load(d, 131.0, 7e4, 2e5, 0.9));
    SMUST(vtbs_deck_add_load(d, 140.0, 2e4, 0.0, -1.8));
    SMUST(vtbs_deck_solve_static(d));
    double fx[4], fz[4];
    for (int b = 0; b < 4; ++b) SMUST(vtbs_deck_bearing_force(d, b, &fx[b], &fz[b]));
    char name[160];
    snprintf(name, sizeof name, "(e) share %.1f: span 1, fixed bearing = -(its longitudinal loads) (N)", share);
    CHECK_NEAR(name, fx[0], -(3e4 - 1e4), 1e-9);
    snprintf(name, sizeof name, "(e) share %.1f: span 2, fixed bearing = -(its longitudinal loads) (N)", share);
    CHECK_NEAR(name, fx[2], -(7e4 + 2e4), 1e-9);
    CHECK_ABS("(e) sliding bearings carry nothing longitudinally (N)", fabs(fx[1]) + fabs(fx[3]), 0.0, 1e-9);
    CHECK_NEAR("(e) span 1 vertical reactions = its loads (N)", fz[0] + fz[1], 1.5e5, 1e-9);
    CHECK_NEAR("(e) span 2 vertical reactions = its loads (N)", fz[2] + fz[3], 2e5, 1e-9);
    /* span 2 moment about pier 1 at the neutral axis: the bearings e below,
     * the loads at their levels (counterclockwise positive, z up) */
    double m = 25.0 * fz[3] + 1.8 * fx[2] + (-(11.0) * 2e5) - 0.9 * 7e4 + 1.8 * 2e4;
    CHECK_ABS("(e) span 2 moment about pier 1 closes (N m)", m, 0.0, 1e-6 * 25.0 * 2e5);
    vtbs_deck_free(d);
}

/* (f) the first bending frequency of a simply supported span,
 * pi / (2 L^2) sqrt(EI / m), with stiff bearings (its longitudinal mode on
 * the fixed bearing is higher: sqrt(1e10 / 6e5) / 2 pi = 20.5 Hz) */
static void frequency(double share)
{
    const double L = 30.0;
    vtbs_deck *d = make(1, &L, 1, share);
    SMUST(vtbs_deck_add_bearing(d, 0, 0, VTBS_BEARING_FIXED, 1e10, 1e15, INFINITY, NULL));
    SMUST(vtbs_deck_add_bearing(d, 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e15, INFINITY, NULL));
    double f1 = 0.0;
    SMUST(vtbs_deck_first_frequency(d, &f1));
    char name[160];
    snprintf(name, sizeof name, "(f) share %.1f: first bending frequency pi/(2 L^2) sqrt(EI/m) (Hz)", share);
    CHECK_NEAR(name, f1, 3.14159265358979 / (2.0 * L * L) * sqrt(EI / MASS), 1e-6);
    vtbs_deck_free(d);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    for (int i = 0; i < 2; ++i) {
        double share = i == 0 ? 0.5 : 1.0;
        point_load(share);
        continuous(share);
        temperature(share);
        balance(share);
        frequency(share);
    }
    return check_summary("test_struct_statics");
}
