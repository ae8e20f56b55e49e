/*
 * libvtbstruct coupled to libvtbrake's track (issue 25, docs/structures.md):
 *  (f) a 60 m deck at +35 K on one fixed bearing under a track with (next
 *      to) no longitudinal resistance: the free end moves alpha dT L, the
 *      bearing carries (next to) nothing;
 *  (g) statics: the bearings' forces equal what the rail hands to the deck
 *      (longitudinal and vertical), under the codes' braking load with its
 *      vertical load on the UIC 774-3 E1-3 deck, and under +35 K;
 *  (h) dynamics, staggered: the same braking load ramped (2 s on a linear
 *      track, 6 s on the bilinear one) reaches the strongly coupled static
 *      answer: the mean over 1 s of hold against the static solve, 2 %.
 *      TSC_TRACE=1 prints the history every 0.1 s;
 *  (i) strong coupling (vtbs_coupling_set_strong) against staggered: the
 *      fixed bearing's force history under a 0.5 s ramp; the staggered
 *      lag is first order, the difference halves with dt;
 *  (k) in (h): the deck's energy account closes (Newmark's average
 *      acceleration: round-off), and libvtbrake's with the deck's motion
 *      as base motion.  Not checked: the coupled system's sum, because
 *      libvtbrake's BASE_WORK is the work of the base's force terms
 *      (k b + c db) on the rail's absolute displacement, with the pads'
 *      energy measured from fixed ground (1/2 k u^2), so BASE_WORK plus the
 *      supports' work on the deck is not the interface's error
 *      (docs/structures.md);
 *  (j) the supports' assignment to decks meeting at a joint, and the
 *      refusals.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "vtbstruct.h"

#define SMUST(c, call)                                                                      \
    do {                                                                                    \
        int st_ = (call);                                                                   \
        if (st_ != VTBS_OK) {                                                               \
            printf("FAIL %s:%d: %s -> %s: %s\n", __FILE__, __LINE__, #call, vtbs_strerror(st_), \
                   (c) ? vtbs_coupling_errmsg(c) : "");                                    \
            exit(1);                                                                        \
        }                                                                                   \
    } while (0)

struct sys {
    vtb_track *t;
    vtb_integrator *it;
    vtbs_deck *d;
    vtbs_coupling *c;
    int first, count;
    /* restart: reset, init, the load */
    int has_load;
    double lb, le, qx, qz;
};

static void make(struct sys *s, int bilinear, double kx1, double dT_deck, double dt)
{
    memset(s, 0, sizeof *s);
    MUST(vtb_track_create(VTB_TRACK_LONG, &s->t));
    MUST(vtb_track_set(s->t, VTB_TRACK_LENGTH, 660.0));
    MUST(vtb_track_set(s->t, VTB_TRACK_E, 2.1e11));
    MUST(vtb_track_set(s->t, VTB_TRACK_A, 7.67e-3));
    if (kx1 > 0.0) MUST(vtb_track_set(s->t, VTB_TRACK_KX1, kx1));
    if (bilinear) MUST(vtb_track_set_resistance(s->t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4));
    MUST(vtb_integrator_create_train(0, NULL, NULL, s->t, NULL, &s->it));
    if (dt > 0.0) MUST(vtb_integrator_set_option(s->it, VTB_OPT_DT, dt));
    const double span = 60.0;
    SMUST(NULL, vtbs_deck_create(300.0, 1, &span, 1, &s->d));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_EA, 2.1e11 * 0.74));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_EI, 2.1e11 * 2.59));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_MASS, 2e4));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_RAIL_ABOVE_NA, 1.21));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_BEARINGS_BELOW_NA, 4.79));
    SMUST(NULL, vtbs_deck_set(s->d, VTBS_TEMPERATURE_CHANGE, dT_deck));
    SMUST(NULL, vtbs_deck_add_bearing(s->d, 0, 0, VTBS_BEARING_FIXED, 6e8, 1e11, INFINITY, NULL));
    SMUST(NULL, vtbs_deck_add_bearing(s->d, 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e11, INFINITY, NULL));
    SMUST(NULL, vtbs_coupling_create(s->it, s->t, 1, &s->d, &s->c));
    SMUST(s->c, vtbs_coupling_support_range(s->c, 0, &s->first, &s->count));
}

static void unmake(struct sys *s)
{
    vtbs_coupling_free(s->c);
    vtbs_deck_free(s->d);
    vtb_integrator_free(s->it);
    vtb_track_free(s->t);
}

static int restart(void *user)
{
    struct sys *s = user;
    if (vtb_integrator_reset(s->it) != VTB_OK) return 1;
    if (vtb_integrator_clear_rail_loads(s->it) != VTB_OK) return 1;
    if (vtb_integrator_set_support_motion(s->it, 0, 0, NULL, NULL, NULL, NULL) != VTB_OK) return 1;
    if (vtb_integrator_init(s->it) != VTB_OK) return 1;
    if (s->has_load && vtb_integrator_add_rail_load(s->it, s->lb, s->le, s->qx, s->qz, 0, 0.0, NULL) != VTB_OK)
        return 1;
    return 0;
}

/* the deck's share of the rail's hand-over: sum fl, sum fv over its supports */
static void handed(struct sys *s, double *fl, double *fv)
{
    MUST(vtb_integrator_get_support_resultant(s->it, s->first, s->count, 0.0, fv, fl, NULL));
}

static void no_resistance(void)
{
    struct sys s;
    make(&s, 0, 1.0, 35.0, 0.0); /* linear law, 1 N/m a support */
    MUST(vtb_integrator_init(s.it));
    int iters = 0;
    SMUST(s.c, vtbs_coupling_solve_static(s.c, 1e-10, 100, &iters));
    double u1, fx;
    SMUST(s.c, vtbs_deck_displacement(s.d, 360.0, 1.21, &u1, NULL, NULL));
    SMUST(s.c, vtbs_deck_bearing_force(s.d, 0, &fx, NULL));
    printf("     (f) %d coupled iterations\n", iters);
    CHECK_NEAR("(f) +35 K, track without resistance: free end moves alpha dT L (m)", u1,
               1e-5 * 35.0 * 60.0, 1e-6);
    /* 101 supports x 1 N/m x at most 21 mm, twice (whole structure) */
    CHECK_ABS("(f) fixed bearing force (N)", fx, 0.0, 5.0);
    unmake(&s);
}

static void hand_over(void)
{
    for (int k = 0; k < 2; ++k) {
        struct sys s;
        make(&s, 1, 0.0, k == 0 ? 0.0 : 35.0, 0.0);
        s.has_load = k == 0;
        s.lb = 60.0, s.le = 360.0, s.qx = 2e4, s.qz = 8e4;
        SMUST(s.c, vtbs_coupling_set_restart(s.c, restart, &s));
        MUST(vtb_integrator_init(s.it));
        int iters = 0;
        SMUST(s.c, vtbs_coupling_solve_static(s.c, 1e-10, 5000, &iters));
        double fx0, fx1, fz0, fz1, fl, fv;
        SMUST(s.c, vtbs_deck_bearing_force(s.d, 0, &fx0, &fz0));
        SMUST(s.c, vtbs_deck_bearing_force(s.d, 1, &fx1, &fz1));
        handed(&s, &fl, &fv);
        const char *what = k == 0 ? "braking 20 kN/m + 80 kN/m over 60..360 m" : "deck +35 K";
        printf("     (g) %s: %d iterations; bearing %.3f kN, rail on the deck %.3f kN (one rail)\n",
               what, iters, 1e-3 * fx0, 1e-3 * fl);
        char name[200];
        snprintf(name, sizeof name, "(g) %s: share x bearing force = -(what the rail hands the deck) (N)", what);
        CHECK_NEAR(name, 0.5 * (fx0 + fx1), -fl, 1e-5);
        CHECK_ABS("(g) sliding bearing: no longitudinal force (N)", fx1, 0.0, 1e-9);
        snprintf(name, sizeof name, "(g) %s: share x vertical reactions = the pads' vertical forces (N)", what);
        if (k == 0)
            CHECK_NEAR(name, 0.5 * (fz0 + fz1), fv, 1e-5);
        else
            CHECK_ABS(name, 0.5 * (fz0 + fz1) - fv, 0.0, 1.0);
        unmake(&s);
    }
}

static void ramp(int bilinear, double t_ramp)
{
    const double dt = 1e-3, t_end = t_ramp + 1.0;
    /* the static answer */
    struct sys s;
    make(&s, bilinear, 0.0, 0.0, dt);
    s.has_load = 1;
    s.lb = 60.0, s.le = 360.0, s.qx = 2e4, s.qz = 8e4;
    SMUST(s.c, vtbs_coupling_set_restart(s.c, restart, &s));
    MUST(vtb_integrator_init(s.it));
    SMUST(s.c, vtbs_coupling_solve_static(s.c, 1e-10, 5000, NULL));
    double fx_static, u_static;
    SMUST(s.c, vtbs_deck_bearing_force(s.d, 0, &fx_static, NULL));
    SMUST(s.c, vtbs_deck_displacement(s.d, 360.0, 1.21, &u_static, NULL, NULL));
    unmake(&s);
    /* dynamic, staggered */
    make(&s, bilinear, 0.0, 0.0, dt);
    MUST(vtb_integrator_add_rail_load(s.it, 60.0, 360.0, 2e4, 8e4, 0, t_ramp, NULL));
    MUST(vtb_integrator_init(s.it));
    double sum_fx = 0.0, sum_u = 0.0;
    int n = 0, steps = (int)lround(t_end / dt);
    for (int i = 1; i <= steps; ++i) {
        int64_t taken = 0;
        SMUST(s.c, vtbs_coupling_step(s.c, &taken));
        if (taken != 1) {
            printf("FAIL (h) the integrator stopped at step %d\n", i);
            exit(1);
        }
        if (getenv("TSC_TRACE") && i % 100 == 0) {
            double fx, u, w;
            vtbs_deck_bearing_force(s.d, 0, &fx, NULL);
            vtbs_deck_displacement(s.d, 360.0, 1.21, &u, NULL, NULL);
            vtbs_deck_displacement(s.d, 330.0, 0.0, NULL, &w, NULL);
            printf("     t %.2f bearing %.3f kN end %.4f mm mid w %.4f mm\n", i * dt, 1e-3 * fx, 1e3 * u, 1e3 * w);
        }
        if (i * dt > t_end - 1.0) {
            double fx, u;
            vtbs_deck_bearing_force(s.d, 0, &fx, NULL);
            vtbs_deck_displacement(s.d, 360.0, 1.21, &u, NULL, NULL);
            sum_fx += fx, sum_u += u, ++n;
        }
    }
    printf("     (h) %s, ramp %.1f s\n", bilinear ? "bilinear 20/60 kN/m" : "linear kx1", t_ramp);
    printf("     (h) static: bearing %.3f kN, deck end %.4f mm\n", 1e-3 * fx_static, 1e3 * u_static);
    CHECK_NEAR("(h) ramped braking, staggered: mean bearing force over the hold = static (N)",
               sum_fx / n, fx_static, 0.02);
    CHECK_NEAR("(h) ramped braking, staggered: mean deck end displacement = static (m)", sum_u / n,
               u_static, 0.02);
    /* (k) the energy of the coupled system */
    double e_deck, d_deck, w_deck, ws, r_deck, r_lib, w_base, w_load;
    SMUST(s.c, vtbs_deck_energy(s.d, &e_deck, &d_deck, &w_deck, &ws, &r_deck));
    MUST(vtb_integrator_get(s.it, VTB_Q_ENERGY_RESIDUAL, &r_lib));
    MUST(vtb_integrator_get(s.it, VTB_Q_ENERGY_BASE_WORK, &w_base));
    MUST(vtb_integrator_get(s.it, VTB_Q_ENERGY_RAIL_LOAD_WORK, &w_load));
    printf("     (k) deck: energy %.6g J, damping %.6g J, work %.6g J (supports %.6g J), residual %.3g J\n",
           e_deck, d_deck, w_deck, ws, r_deck);
    printf("     (k) track: rail load work %.6g J, base work %.6g J, residual %.3g J; interface "
           "base + support work %.3g J\n", w_load, w_base, r_lib, w_base + ws);
    CHECK_ABS("(k) the deck's account closes (residual / its support work)", r_deck / ws, 0.0, 1e-8);
    CHECK_ABS("(k) libvtbrake's account closes with the base motion (residual / rail load work)",
              r_lib / w_load, 0.0, 1e-6);
    double e_max, r_max;
    SMUST(s.c, vtbs_coupling_deck_envelope(s.c, 0, &e_max, &r_max));
    printf("     (h) dynamic envelope: deck end %.4f mm, rail-deck %.4f mm\n", 1e3 * e_max, 1e3 * r_max);
    unmake(&s);
}

/* (i) strong against staggered: the linear case of (h) under a 0.5 s
 * ramp, the fixed bearing's force at every step.  The staggered scheme
 * lags one step, a first-order error: the largest difference from the
 * strong history must halve with dt (0.35-0.65, as docs/bridge.md test
 * (d) asks of the girder). */
static double strong_difference(double dt, long iters[2], double *peak_out)
{
    const double t_end = 1.0;
    const int steps = (int)lround(t_end / dt);
    double *h[2];
    for (int k = 0; k < 2; ++k) {
        struct sys s;
        make(&s, 0, 0.0, 0.0, dt);
        MUST(vtb_integrator_add_rail_load(s.it, 60.0, 360.0, 2e4, 8e4, 0, 0.5, NULL));
        MUST(vtb_integrator_init(s.it));
        if (k == 1) SMUST(s.c, vtbs_coupling_set_strong(s.c, 1, 0.01));
        h[k] = malloc((size_t)steps * sizeof(double));
        iters[k] = 0;
        for (int i = 0; i < steps; ++i) {
            int64_t taken = 0;
            SMUST(s.c, vtbs_coupling_step(s.c, &taken));
            vtbs_deck_bearing_force(s.d, 0, &h[k][i], NULL);
            double n_it = 0.0;
            MUST(vtb_integrator_get(s.it, VTB_Q_ITERATIONS, &n_it));
            iters[k] += (long)n_it;
        }
        unmake(&s);
    }
    double diff = 0.0, peak = 0.0;
    for (int i = 0; i < steps; ++i) {
        diff = fmax(diff, fabs(h[1][i] - h[0][i]));
        peak = fmax(peak, fabs(h[0][i]));
    }
    free(h[0]);
    free(h[1]);
    *peak_out = peak;
    return diff / peak;
}

static void strong(void)
{
    long it1[2], it2[2];
    double p1, p2;
    double d1 = strong_difference(1e-3, it1, &p1), d2 = strong_difference(5e-4, it2, &p2);
    printf("     (i) dt 1e-3 s: difference %.3e of the %.1f kN peak (iterations staggered %ld, strong %ld)\n",
           d1, 1e-3 * p1, it1[0], it1[1]);
    printf("     (i) dt 5e-4 s: difference %.3e of the %.1f kN peak (iterations staggered %ld, strong %ld)\n",
           d2, 1e-3 * p2, it2[0], it2[1]);
    CHECK_TRUE("(i) strong against staggered: the difference halves with dt (ratio 0.35-0.65)",
               d2 / d1 >= 0.35 && d2 / d1 <= 0.65);
    printf("     (i) ratio %.3f\n", d2 / d1);
}

/* (j) the supports' assignment and the refusals: two decks meeting at a
 * joint at 330 m split the supports of 300..360 m, the pad on the joint
 * going to the deck behind; overlapping decks, a ring, a deck without a
 * fixed bearing and bad values are refused with their codes. */
static void api(void)
{
    vtb_track *t = NULL;
    vtb_integrator *it = NULL;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 660.0));
    MUST(vtb_integrator_create_train(0, NULL, NULL, t, NULL, &it));
    const double span = 30.0;
    vtbs_deck *d[3] = {NULL, NULL, NULL};
    SMUST(NULL, vtbs_deck_create(300.0, 1, &span, 1, &d[0]));
    SMUST(NULL, vtbs_deck_create(330.0, 1, &span, 1, &d[1]));
    SMUST(NULL, vtbs_deck_create(320.0, 1, &span, 1, &d[2]));
    for (int i = 0; i < 3; ++i) {
        SMUST(NULL, vtbs_deck_add_bearing(d[i], 0, 0, VTBS_BEARING_FIXED, 1e9, 1e10, INFINITY, NULL));
        SMUST(NULL, vtbs_deck_add_bearing(d[i], 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e10, INFINITY, NULL));
    }
    vtbs_coupling *c = NULL;
    SMUST(NULL, vtbs_coupling_create(it, t, 2, d, &c));
    int f0, n0, f1, n1;
    SMUST(c, vtbs_coupling_support_range(c, 0, &f0, &n0));
    SMUST(c, vtbs_coupling_support_range(c, 1, &f1, &n1));
    /* supports at (j + 1) 0.6 m: 300 m is j = 499, 330 m j = 549, 360 m j = 599 */
    CHECK_INT("(j) deck 1 (300..330 m): first support 499 (on its first end)", f0, 499);
    CHECK_INT("(j) deck 1: 51 supports, the joint's pad included", n0, 51);
    CHECK_INT("(j) deck 2 (330..360 m): first support 550, after the joint", f1, 550);
    CHECK_INT("(j) deck 2: 50 supports", n1, 50);
    CHECK_INT("(j) a deck in a second coupling: VTBS_E_STATE",
              vtbs_coupling_create(it, t, 1, &d[0], &(vtbs_coupling *){NULL}), VTBS_E_STATE);
    vtbs_coupling_free(c);
    vtbs_coupling *c2 = NULL;
    vtbs_deck *ov[2] = {d[0], d[2]};
    CHECK_INT("(j) overlapping decks: VTBS_E_INVALID", vtbs_coupling_create(it, t, 2, ov, &c2), VTBS_E_INVALID);
    CHECK_TRUE("(j) a refused coupling is NULL", c2 == NULL);
    vtb_track *ring = NULL;
    vtb_integrator *rit = NULL;
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &ring));
    MUST(vtb_integrator_create_train(0, NULL, NULL, ring, NULL, &rit));
    CHECK_INT("(j) a ring: VTBS_E_INVALID", vtbs_coupling_create(rit, ring, 1, &d[0], &c2), VTBS_E_INVALID);
    vtb_integrator_free(rit);
    vtb_track_free(ring);
    vtbs_deck *loose = NULL;
    SMUST(NULL, vtbs_deck_create(0.0, 1, &span, 1, &loose));
    SMUST(NULL, vtbs_deck_add_bearing(loose, 0, 0, VTBS_BEARING_SLIDING, 0.0, 1e10, INFINITY, NULL));
    SMUST(NULL, vtbs_deck_add_bearing(loose, 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e10, INFINITY, NULL));
    CHECK_INT("(j) no fixed bearing: VTBS_E_SINGULAR", vtbs_deck_solve_static(loose), VTBS_E_SINGULAR);
    printf("     (j) message: %s\n", vtbs_deck_errmsg(loose));
    CHECK_INT("(j) share 0: VTBS_E_INVALID", vtbs_deck_set(loose, VTBS_SHARE, 0.0), VTBS_E_INVALID);
    CHECK_INT("(j) bearing at pier 2 of 1 span: VTBS_E_RANGE",
              vtbs_deck_add_bearing(loose, 2, 0, VTBS_BEARING_FIXED, 1e9, 1e9, INFINITY, NULL), VTBS_E_RANGE);
    CHECK_INT("(j) load off the deck: VTBS_E_RANGE", vtbs_deck_add_load(loose, 31.0, 0, 1, 0), VTBS_E_RANGE);
    const double two[2] = {20.0, 20.0};
    vtbs_deck *joints = NULL;
    SMUST(NULL, vtbs_deck_create(0.0, 2, two, 0, &joints));
    CHECK_INT("(j) interior pier of a deck with joints needs a side: VTBS_E_INVALID",
              vtbs_deck_add_bearing(joints, 1, 0, VTBS_BEARING_FIXED, 1e9, 1e9, INFINITY, NULL), VTBS_E_INVALID);
    vtbs_deck_free(joints);
    vtbs_deck_free(loose);
    for (int i = 0; i < 3; ++i) vtbs_deck_free(d[i]);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    api();
    no_resistance();
    hand_over();
    ramp(0, 2.0);
    ramp(1, 6.0);
    /* a 2 s ramp on the bilinear law: the deck's vertical oscillation
     * (2.3 Hz, +-1 mm at midspan) cycles the supports on the deck, which
     * slip, and the bearing force settles 8 % below the static answer
     * (docs/structures.md); printed on request, not a check */
    if (getenv("TSC_BILINEAR_2S")) ramp(1, 2.0);
    strong();
    return check_summary("test_struct_coupled");
}
