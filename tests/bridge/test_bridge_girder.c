/*
 * A continuous three-span girder (24 + 32 + 24 m) as an independent host:
 * its own Euler-Bernoulli FE model and Newmark integration
 * (girder_host.h), coupled to the long track through the supports API of
 * 1.2 (range read, range update, resultant, advance, the deflected start,
 * the standstill).
 * docs/bridge.md section 9 gives the girder's data and their sources.
 *
 * (a) Static deflection under the pads' forces of a parked vehicle: the
 *     host's static solve against the three-moment equation of the same
 *     beam under the same point loads.  Hermite beam elements with
 *     consistent loads are nodally exact for an Euler-Bernoulli beam, so
 *     the two agree to rounding at the element nodes: asserted to 1e-9
 *     of the deflection (the matrix's condition number, ~1e8 for 80
 *     elements, times 1e-16).
 * (b) The pads' vertical forces, on the deck and off it (resultants over
 *     three ranges), sum to the half vehicle's weight: the static wheel
 *     loads are statically determinate and the rail has no other vertical
 *     support but its two fixed end nodes, over 60 m away (asserted to
 *     1e-9); their moment is that of the wheel loads.  With the vehicle
 *     straddling the deck end, the deck's share is the load of the wheels
 *     on it, to within what the rail spreads across the end (the rail's
 *     vertical characteristic length is 0.83 m, the nearest wheel is 5 m
 *     from the end: asserted to 1e-3 of the weight).  Standing on the
 *     deflected deck, the pads carry the weight at every step, to the
 *     vehicle/track tolerance.
 * (c) The fixed bearing's share of the braking force, quasi-static (time
 *     averages over the deck's longitudinal oscillation), against the
 *     rail-restraint estimate of docs/bridge.md section 5:
 *     kb / (kb + sqrt(EA kx1 / l)).
 * (d) Strong against staggered coupling: the staggered host lags one step,
 *     so the difference must be small and shrink in proportion to dt.
 * (e) The start under a parked vehicle: the deck started undeflected
 *     (motion only after init, as in 1.1) overshoots to 1.6-2 times its
 *     static deflection; started in static equilibrium (its deflection
 *     given before init, the library's static equilibrium found on it), it
 *     stays within 1 % of it.
 */
#include "girder_host.h"
#include "paper_case.h"

#define G_ACC 9.81 /* the library's (docs/trains.md) */
#define TRACK_LENGTH 210.0

/* The rail's data (the defaults of the long track). */
struct rail {
    double EA, kx1, l, EI, kz1;
};

static struct rail rail_data(void)
{
    vtb_track *t;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    double E, A, I, l, kx1, kz1;
    MUST(vtb_track_get(t, VTB_TRACK_E, &E));
    MUST(vtb_track_get(t, VTB_TRACK_A, &A));
    MUST(vtb_track_get(t, VTB_TRACK_I, &I));
    MUST(vtb_track_get(t, VTB_TRACK_SPACING, &l));
    MUST(vtb_track_get(t, VTB_TRACK_KX1, &kx1));
    MUST(vtb_track_get(t, VTB_TRACK_KZ1, &kz1));
    vtb_track_free(t);
    struct rail r = {E * A, kx1, l, E * I, kz1};
    return r;
}

static struct case_spec girder_case(double speed, double start)
{
    struct case_spec c = paper_case();
    c.track_kind = VTB_TRACK_LONG;
    c.track_length = TRACK_LENGTH;
    c.speed = speed;
    c.start = start;
    return c;
}

/* The pads' vertical resultants of a prepared integrator: on the deck, on
 * the whole track, and the whole track's moment about the deck's first end
 * against that of the wheel loads; the wheel loads on the deck. */
struct split {
    double deck, total, moment, wheel_moment, P_on;
    int n_on;
};

static struct split split_at(const struct gh_girder *g, vtb_integrator *it)
{
    struct split sp;
    memset(&sp, 0, sizeof sp);
    double before, after, m_before, m_deck, m_after;
    int end = g->first + g->count;
    MUST(vtb_integrator_get_support_resultant(it, 0, g->first, g->x0, &before, NULL, &m_before));
    MUST(vtb_integrator_get_support_resultant(it, g->first, g->count, g->x0, &sp.deck, NULL,
                                              &m_deck));
    MUST(vtb_integrator_get_support_resultant(it, end, g->n_support - end, g->x0, &after, NULL,
                                              &m_after));
    sp.total = before + sp.deck + after;
    sp.moment = m_before + m_deck + m_after;
    for (int k = 0; k < VTB_NUM_WHEELS; ++k) {
        double P = wheel(it, k, VTB_W_VERTICAL_FORCE), x = wheel(it, k, VTB_W_CHAINAGE);
        sp.wheel_moment += P * (x - g->x0);
        if (x > g->x0 && x < g->x0 + g->length) {
            sp.P_on += P;
            sp.n_on++;
        }
    }
    return sp;
}

/* ---------------------------------------------------------------------- */
/* (a), (b): statics                                                        */
/* ---------------------------------------------------------------------- */

static void test_statics(void)
{
    struct gh_girder g;
    gh_defaults(&g);
    gh_build(&g);
    printf("girder: spans %.0f + %.0f + %.0f m from chainage %.1f m, EI %.3g N m^2, %.3g kg/m, "
           "%d elements; first vertical frequency %.3f Hz\n",
           g.span[0], g.span[1], g.span[2], g.x0, g.EI, g.mass, g.n_el, g.f1);
    check(g.f1 > 3.0 && g.f1 < 8.0, "sanity: the girder's f1 %.2f Hz lies in the 3-8 Hz band of "
          "such girders", g.f1);

    /* (a) parked over midspan of the centre span */
    double mid2 = gh_bearing(&g, 1) + 0.5 * g.span[1];
    struct case_spec c = girder_case(0.0, g.x0 + mid2);
    vtb_integrator *it = make_case(&c);
    gh_attach(&g, it);
    printf("  %d pads on the deck (supports %d .. %d of %d)\n", g.count, g.first,
           g.first + g.count - 1, g.n_support);
    gh_read(&g);
    double *u = gh_zeros(g.n_dof);
    gh_static(&g, g.fv, u);
    double d_fe = -gh_deflection_at(&g, u, mid2);
    double *xp = gh_zeros(g.count);
    for (int s = 0; s < g.count; ++s) xp[s] = g.chain[s] - g.x0;
    double d_tm = gh_three_moment(&g, g.count, xp, g.fv, mid2);
    check(fabs(d_fe - d_tm) <= 1e-9 * fabs(d_tm),
          "(a) parked at midspan of the 32 m span: host FE static deflection %.6f mm, "
          "three-moment %.6f mm (difference %.2g of it, want <= 1e-9)",
          1e3 * d_fe, 1e3 * d_tm, fabs(d_fe - d_tm) / fabs(d_tm));
    /* the side spans lift (hogging over the piers): check a node there too */
    double mid1 = 0.5 * g.span[0];
    double s_fe = -gh_deflection_at(&g, u, mid1), s_tm = gh_three_moment(&g, g.count, xp, g.fv,
                                                                         mid1);
    check(s_fe < 0.0 && fabs(s_fe - s_tm) <= 1e-9 * fabs(d_tm),
          "(a) side span midpoint lifts: host %.6f mm, three-moment %.6f mm", 1e3 * s_fe,
          1e3 * s_tm);
    /* the four wheel loads alone on a simple 32 m span would give more */
    double P[VTB_NUM_WHEELS], xw[VTB_NUM_WHEELS], ss = 0.0;
    for (int k = 0; k < VTB_NUM_WHEELS; ++k) {
        P[k] = wheel(it, k, VTB_W_VERTICAL_FORCE);
        xw[k] = wheel(it, k, VTB_W_CHAINAGE) - g.x0;
        double b = fabs(xw[k] - mid2), L = g.span[1];
        ss += P[k] * (0.5 * L - b) * (3.0 * L * L - 4.0 * (0.5 * L - b) * (0.5 * L - b)) /
              (48.0 * g.EI);
    }
    double d_wheels = gh_three_moment(&g, VTB_NUM_WHEELS, xw, P, mid2);
    printf("  info: the four wheel loads as point loads on the continuous beam give %.6f mm "
           "(%.2g from the pads' spread loads); on a simple 32 m span %.4f mm\n",
           1e3 * d_wheels, fabs(d_wheels - d_tm) / d_tm, 1e3 * ss);
    check(fabs(d_wheels - d_tm) <= 1e-3 * d_tm,
          "(a) the pads spread each wheel load over a few metres only: deflection under the "
          "wheel loads within 1e-3 of that under the pad loads");

    /* (b) the pads carry the weight: resultants over the deck and the
     * stretches before and after it */
    double M, Jw, Rw;
    vehicle_constants(&M, &Jw, &Rw);
    double W = M * G_ACC;
    struct split sp = split_at(&g, it);
    check(fabs(sp.total - W) <= 1e-9 * W,
          "(b) parked on the deck: pad forces %.3f N (deck %.3f N, off it %.3g N), weight of the "
          "half vehicle M g = %.3f N (difference %.2g of it)",
          sp.total, sp.deck, sp.total - sp.deck, W, fabs(sp.total - W) / W);
    /* The rail's moment equilibrium puts the pads' centroid under that of
     * the wheel loads.  The wheels' reported chainages include their static
     * longitudinal displacement in the suspension (under a micrometre),
     * while init places the loads at the nominal positions: 1e-5 m. */
    check(fabs(sp.moment - sp.wheel_moment) <= 1e-5 * W,
          "(b) their moment about the deck's first end %.4f kN m, that of the wheel loads "
          "%.4f kN m: centroids %.2g m apart (want <= 1e-5 m)",
          1e-3 * sp.moment, 1e-3 * sp.wheel_moment, fabs(sp.moment - sp.wheel_moment) / W);
    vtb_integrator_free(it);

    /* (b) straddling the deck's first end: front bogie on, rear off */
    c = girder_case(0.0, g.x0 + 1.0);
    it = make_case(&c);
    sp = split_at(&g, it);
    check(sp.n_on == 2, "(b) straddling: two wheels on the deck (%d)", sp.n_on);
    check(fabs(sp.total - W) <= 1e-9 * W,
          "(b) straddling the deck end: deck %.3f N + off the deck %.3f N = %.3f N against "
          "M g = %.3f N",
          sp.deck, sp.total - sp.deck, sp.total, W);
    check(fabs(sp.deck - sp.P_on) <= 1e-3 * W,
          "(b) straddling: the deck carries the two front wheels' %.3f N within 1e-3 of the "
          "weight (%.3g)",
          sp.P_on, fabs(sp.deck - sp.P_on) / W);
    vtb_integrator_free(it);
    free(u);
    free(xp);
    gh_free(&g);
}

/* ---------------------------------------------------------------------- */
/* (c): the fixed bearing's share of the braking force                      */
/* ---------------------------------------------------------------------- */

static void test_bearing_share(void)
{
    struct rail r = rail_data();
    double Kr = sqrt(r.EA * r.kx1 / r.l);  /* restraint of the rail, both deck ends */
    double lambda = sqrt(r.EA * r.l / r.kx1);
    struct gh_girder g;
    gh_defaults(&g);
    gh_build(&g);
    /* brake from 8 m/s over a 1 s rise: the car body travels about 17 m,
     * from 31 m into the deck; every wheel stays over 20 m from its ends */
    struct case_spec c = girder_case(8.0, g.x0 + 31.0);
    vtb_integrator *it = build_case(&c);
    MUST(vtb_integrator_set_option(it, VTB_OPT_BRAKE_RISE, 1.0));
    MUST(vtb_integrator_init(it));
    gh_attach(&g, it);
    double t0 = 1.5; /* average from here: the rise is over, its transient damped */
    double sumFb = 0.0, sumPred = 0.0, sumF = 0.0, Fdeck = 0.0, tavg = 0.0, stopped = 0.0;
    double dmin = INFINITY;
    long n = 0;
    while (gh_step(&g) == 1) {
        MUST(vtb_integrator_get(it, VTB_Q_STOPPED, &stopped));
        double t = get(it, VTB_Q_TIME);
        if (t < t0 || stopped != 0.0) continue;
        double F = 0.0, leak = 0.0;
        for (int k = 0; k < VTB_NUM_WHEELS; ++k) {
            double Fk = wheel(it, k, VTB_W_CREEP_FORCE), x = wheel(it, k, VTB_W_CHAINAGE);
            double d1 = x - g.x0, d2 = g.x0 + g.length - x;
            dmin = fmin(dmin, fmin(d1, d2));
            /* a load on the rail at d from a deck end sends exp(-d/lambda)/2
             * of itself past that end into the ground (docs/bridge.md) */
            leak += Fk * 0.5 * (exp(-d1 / lambda) + exp(-d2 / lambda));
            F += Fk;
        }
        sumF += F;
        sumFb += gh_bearing_force(&g);
        sumPred += (F - leak) * g.kb / (g.kb + Kr);
        for (int s = 0; s < g.count; ++s) Fdeck += g.fl[s];
        tavg = t - t0;
        n++;
    }
    double share = sumFb / sumF, pred = sumPred / sumF;
    double pred2 = g.kb / (g.kb + 2.0 * Kr);
    printf("(c) braking on the deck: fixed bearing kb = %.3g N/m, rail restraint "
           "sqrt(EA kx1/l) = %.4g N/m (lambda = %.3f m); averages over %.2f s (%ld steps), "
           "wheels at least %.1f m from the deck ends\n",
           g.kb, Kr, lambda, tavg, n, dmin);
    printf("  mean creep force %.3f kN, mean bearing force %.3f kN, mean longitudinal pad load "
           "on the deck %.3f kN\n",
           1e-3 * sumF / n, 1e-3 * sumFb / n, 1e-3 * Fdeck / n);
    /* Tolerance: the discrete pads (0.6 m against lambda = 3.6 m) make the
     * restraint 0.35 % softer than the continuum's (docs/bridge.md), which
     * moves the share by share (1 - share) 0.35 % = 0.09 points; the
     * averaging window holds about 9 periods of the deck's 4 Hz
     * longitudinal mode, whose residual after the rise is a few % of the
     * static response, so at most ~0.1 point is left in the mean; the
     * dashpots carry no mean force.  0.5 points covers these; the factor-2
     * estimate is 17 points away. */
    check(fabs(share - pred) <= 0.005,
          "(c) fixed bearing's share of the braking force %.2f %%, estimate kb/(kb + "
          "sqrt(EA kx1/l)) %.2f %% (want within 0.5 points; the estimate with 2 sqrt(EA kx1/l) "
          "would be %.2f %%)",
          100.0 * share, 100.0 * pred, 100.0 * pred2);
    check(fabs(share - pred2) > 0.1, "(c) the factor-2 estimate is clearly rejected");
    vtb_integrator_free(it);
    gh_free(&g);
}

/* ---------------------------------------------------------------------- */
/* (d): strong against staggered                                            */
/* ---------------------------------------------------------------------- */

struct history {
    double *w;  /* side-span midpoint deflection each step, m (down) */
    long steps;
    double peak;
    double solves; /* host solves a step */
};

/* The vehicle runs onto the deck at 100 km/h, braking, for `seconds`. */
static struct history run_entry(int strong, double dt, double seconds)
{
    struct gh_girder g;
    gh_defaults(&g);
    gh_build(&g);
    g.host_tol = 0.01;
    struct case_spec c = girder_case(100.0 / 3.6, g.x0 - 12.0);
    c.dt = dt;
    c.tolerance = 1.0;
    vtb_integrator *it = make_case(&c);
    gh_attach(&g, it);
    if (strong) MUST(vtb_integrator_set_iteration_callback(it, gh_strong_callback, &g));
    struct history h;
    h.steps = lround(seconds / dt);
    h.w = gh_zeros((int)h.steps);
    h.peak = 0.0;
    double mid1 = 0.5 * g.span[0];
    for (long s = 0; s < h.steps; ++s) {
        gh_step(&g);
        h.w[s] = -gh_deflection_at(&g, g.q, mid1);
        h.peak = fmax(h.peak, fabs(h.w[s]));
    }
    h.solves = (double)g.solves / (double)h.steps;
    vtb_integrator_free(it);
    gh_free(&g);
    return h;
}

static double max_diff(const struct history *a, const struct history *b)
{
    double m = 0.0;
    for (long s = 0; s < a->steps; ++s) m = fmax(m, fabs(a->w[s] - b->w[s]));
    return m;
}

static void test_strong_staggered(void)
{
    const double dt = 2e-4, seconds = 0.5;
    struct history st1 = run_entry(0, dt, seconds), sg1 = run_entry(1, dt, seconds);
    struct history st2 = run_entry(0, 0.5 * dt, seconds), sg2 = run_entry(1, 0.5 * dt, seconds);
    double e1 = max_diff(&st1, &sg1), e2 = max_diff(&st2, &sg2);
    printf("(d) entering the deck at 100 km/h for %.2f s: peak side-span deflection %.4f mm\n",
           seconds, 1e3 * sg1.peak);
    check(sg1.solves > 1.0 && st1.solves == 1.0,
          "(d) the strong scheme re-solved the host inside the steps (%.3f solves a step, the "
          "staggered %.3f)",
          sg1.solves, st1.solves);
    check(e1 <= 1e-3 * sg1.peak,
          "(d) dt = %.1e s: staggered vs strong differ by at most %.3g mm = %.3g of the peak, "
          "want <= 1e-3",
          dt, 1e3 * e1, e1 / sg1.peak);
    /* the lag is one step: the difference is first order in dt */
    check(e2 / e1 > 0.35 && e2 / e1 < 0.65,
          "(d) dt = %.1e s: difference %.3g mm, %.3f of that at dt = %.1e s (first order: "
          "0.5; want 0.35-0.65)",
          0.5 * dt, 1e3 * e2, e2 / e1, dt);
    free(st1.w), free(sg1.w), free(st2.w), free(sg2.w);
}

/* ---------------------------------------------------------------------- */
/* (e): the start                                                           */
/* ---------------------------------------------------------------------- */

/* The vehicle parked over midspan of the centre span: speed 0, standing
 * (VTB_OPT_STAND_TIME longer than the run, the wheels held).  deflected:
 * the deck starts in static equilibrium under the vehicle, its deflection
 * given as base motion before init (the coupled equilibrium by fixed-point
 * iteration: init, the deck's static solve under the pads' forces, reset,
 * the new deflection, init again); otherwise the deck starts at rest and
 * undeflected under the full load, the old way.  The static midspan
 * deflection (m, down), the largest and smallest over the run. */
struct start_run {
    double stat, peak, low;
    int iterations;    /* fixed-point passes */
    double change;     /* last pass's change of the deck deflection, m */
    double stat_fixed; /* static deflection under the fixed-ground pad forces */
    double imbalance;  /* max |sum of all pad forces - M g| / M g over the run */
};

static struct start_run run_parked(int deflected, double seconds, double tolerance)
{
    struct start_run r;
    memset(&r, 0, sizeof r);
    struct gh_girder g;
    gh_defaults(&g);
    gh_build(&g);
    double mid2 = gh_bearing(&g, 1) + 0.5 * g.span[1];
    struct case_spec c = girder_case(0.0, g.x0 + mid2);
    c.tolerance = tolerance;
    vtb_integrator *it = build_case(&c);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, 2.0 * seconds));
    gh_attach(&g, it); /* before init: the deck's pads from their chainages */
    MUST(vtb_integrator_init(it));
    r.change = gh_static_start(&g); /* on fixed ground */
    r.stat_fixed = r.stat = -gh_deflection_at(&g, g.q, mid2);
    r.iterations = 1;
    if (deflected) {
        while (r.change > 1e-9 * r.stat && r.iterations < 10) {
            MUST(vtb_integrator_reset(it));
            gh_set_motion(&g);
            MUST(vtb_integrator_init(it));
            r.change = gh_static_start(&g);
            r.iterations++;
        }
        r.stat = -gh_deflection_at(&g, g.q, mid2);
    } else {
        memset(g.q, 0, (size_t)g.n_dof * sizeof(double));
    }
    r.peak = -INFINITY;
    r.low = INFINITY;
    double M, Jw, Rw;
    vehicle_constants(&M, &Jw, &Rw);
    for (long s = 0; s < lround(seconds / g.dt); ++s) {
        if (gh_step(&g) != 1) {
            printf("FAIL the standing vehicle counted as stopped at step %ld\n", s);
            exit(1);
        }
        double w = -gh_deflection_at(&g, g.q, mid2);
        r.peak = fmax(r.peak, w);
        r.low = fmin(r.low, w);
        double fz;
        MUST(vtb_integrator_get_support_resultant(it, 0, g.n_support, 0.0, &fz, NULL, NULL));
        r.imbalance = fmax(r.imbalance, fabs(fz - M * G_ACC) / (M * G_ACC));
    }
    vtb_integrator_free(it);
    gh_free(&g);
    return r;
}

static void test_start(void)
{
    const double seconds = 0.5; /* three periods of the first mode */
    struct start_run old = run_parked(0, seconds, 0.0), dfl = run_parked(1, seconds, 0.0);
    /* an undamped oscillator loaded suddenly peaks at twice its static
     * response; 2 % damping and the higher modes take some of it off */
    check(old.peak > 1.6 * old.stat && old.peak < 2.0 * old.stat,
          "(e) the old start (deck undeflected under a parked vehicle, motion after init): peak "
          "midspan deflection %.4f mm = %.3f x the static %.4f mm (want 1.6-2.0)",
          1e3 * old.peak, old.peak / old.stat, 1e3 * old.stat);
    printf("  info: after the old start the deck's and the vehicle's oscillation make the pad "
           "forces depart from M g by up to %.3g %%\n",
           100.0 * old.imbalance);
    printf("  deflected start: coupled static equilibrium after %d passes (last change %.2g mm); "
           "midspan %.6f mm, %.6f mm under the fixed-ground pad forces\n",
           dfl.iterations, 1e3 * dfl.change, 1e3 * dfl.stat, 1e3 * dfl.stat_fixed);
    check(dfl.change <= 1e-9 * dfl.stat,
          "(e) the deflected start's fixed point converged (%d passes)", dfl.iterations);
    /* What is left is the vehicle/track iteration's: a step converges when
     * no contact force changes by more than the tolerance, so the wheel
     * loads may be off by up to 4 x 100 N = 1.7e-3 of M g at the default;
     * suddenly applied, that moves the deck by up to twice as much. */
    double dev = fmax(dfl.peak - dfl.stat, dfl.stat - dfl.low);
    check(dev <= 0.01 * dfl.stat,
          "(e) the deflected start (motion before init): midspan deflection %.4f .. %.4f mm "
          "against the static %.4f mm, largest departure %.3g %% (want <= 1 %%)",
          1e3 * dfl.low, 1e3 * dfl.peak, 1e3 * dfl.stat, 100.0 * dev / dfl.stat);
    check(dfl.imbalance <= 1.7e-3,
          "(b) deflected start: all pad forces against M g at every step, worst %.2g (want "
          "<= 1.7e-3, the default tolerance's)",
          dfl.imbalance);
    /* at 1 N the same bounds are 1.7e-5 and 3.4e-5 */
    struct start_run tight = run_parked(1, seconds, 1.0);
    double dev1 = fmax(tight.peak - tight.stat, tight.stat - tight.low);
    check(dev1 <= 3.4e-5 * tight.stat && tight.imbalance <= 1.7e-5,
          "(e) the deflected start at a 1 N tolerance: largest departure %.2g of the static "
          "deflection (want <= 3.4e-5), pad forces against M g %.2g (want <= 1.7e-5)",
          dev1 / tight.stat, tight.imbalance);
}

int main(void)
{
    test_statics();
    test_bearing_share();
    test_strong_staggered();
    test_start();
    return check_summary("test_bridge_girder");
}
