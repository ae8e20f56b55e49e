/*
 * The passage to standstill (issue 28 item 10, VTB_OPT_STAND_HOLD_AT_REST,
 * docs/bridge.md section 10): what the ground under the track carries,
 * the sum of the longitudinal support forces over the whole ring, every
 * step, for the paper's car braked at 7 kN m from 20 km/h on the ring,
 * dry rail, standing 0.5 s after the stop.
 *
 * - Without the option, at the default stop speed (0.01 m/s) the wheels,
 *   still turning, are held in one step: the force jumps more than 10 kN
 *   above the braking force (the artefact; 13.4 kN measured).
 * - With it, at the default stop speed, no step of the force rises above
 *   the braking force by more than 0.1 kN (0.2 % of it).
 * - The reference: the option off with the stop speed at 1e-4 m/s, where
 *   the wheels have stopped turning by themselves before they are held.
 *   The option at the default stop speed follows its force history within
 *   2 kN in every step (the reference's own hold of wheels still sliding
 *   at 1.7e-4 m/s puts a 1.5 kN step into it; the option off differs from
 *   it by more than 10 kN), and its rebound (-18.1 kN) within 0.1 kN.
 * - The braking distance, taken when standing begins, is the option off's
 *   bit for bit and the reference's within 0.05 mm; the car body comes to
 *   rest within 0.05 mm of where the reference's does.
 * - With the option the force history does not depend on the stop speed:
 *   at 1e-4 m/s it is the same bit for bit, as long as both runs last.
 * - The energy account closes through the passage (1e-6 of the initial
 *   kinetic energy), and at the end every wheel is held.
 * - On a 40 per mille grade the wheels come to rest and are held: they do
 *   not move over the last 2.5 s of 3 s standing, and their contact forces carry the
 *   car's along-track weight m g i / 1000 (1e-3).
 */
#include "bridge_test.h"

#define STAND 0.5 /* s */
#define MAX_STEPS 40000

struct stop_run {
    int n;         /* steps taken */
    double *fl;    /* sum of the support fl after each step, N */
    double *v;     /* car body speed after each step, m/s */
    double braking_fl, braking_distance, braking_time, chainage, residual, initial_kinetic;
    int held;      /* wheels at rest at the end */
};

static vtb_integrator *stop_case(double gradient, double stop_speed, int at_rest, double stand)
{
    struct case_spec c = paper_case();
    c.speed = 20.0 / 3.6;
    c.gradient = gradient;
    c.tolerance = gradient != 0.0 ? 1.0 : 0.0;
    vtb_integrator *it = build_case(&c);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, stand));
    MUST(vtb_integrator_set_option(it, VTB_OPT_STOP_SPEED, stop_speed));
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_HOLD_AT_REST, at_rest));
    MUST(vtb_integrator_init(it));
    return it;
}

static struct stop_run run_stop(double stop_speed, int at_rest)
{
    struct stop_run r;
    memset(&r, 0, sizeof r);
    r.fl = malloc(MAX_STEPS * sizeof *r.fl);
    r.v = malloc(MAX_STEPS * sizeof *r.v);
    if (r.fl == NULL || r.v == NULL) abort();
    vtb_integrator *it = stop_case(0.0, stop_speed, at_rest, STAND);
    int ns = 0;
    MUST(vtb_integrator_support_count(it, &ns));
    double sum = 0.0;
    int nsum = 0;
    while (get(it, VTB_Q_STOPPED) == 0.0 && r.n < MAX_STEPS) {
        MUST(vtb_integrator_step(it, 1));
        MUST(vtb_integrator_get_support_resultant(it, 0, ns, 0.0, NULL, &r.fl[r.n], NULL));
        r.v[r.n] = get(it, VTB_Q_SPEED);
        if (r.v[r.n] > 2.0 && r.v[r.n] < 4.0) { /* steady braking */
            sum += r.fl[r.n];
            nsum++;
        }
        r.n++;
    }
    r.braking_fl = sum / nsum;
    r.braking_distance = get(it, VTB_Q_BRAKING_DISTANCE);
    r.braking_time = get(it, VTB_Q_BRAKING_TIME);
    r.chainage = get(it, VTB_Q_CHAINAGE);
    r.residual = get(it, VTB_Q_ENERGY_RESIDUAL);
    r.initial_kinetic = get(it, VTB_Q_ENERGY_INITIAL_KINETIC);
    r.held = 1;
    for (int k = 0; k < 4; ++k)
        r.held &= wheel(it, k, VTB_W_SPEED) == 0.0 && wheel(it, k, VTB_W_SPIN_RATE) == 0.0;
    vtb_integrator_free(it);
    return r;
}

/* The first step after which the car body is below 0.5 m/s. */
static int slow_from(const struct stop_run *r)
{
    int i = 0;
    while (i < r->n && r->v[i] >= 0.5) ++i;
    return i;
}

static double max_from(const struct stop_run *r, int i0)
{
    double m = -INFINITY;
    for (int i = i0; i < r->n; ++i) m = fmax(m, r->fl[i]);
    return m;
}

static double min_from(const struct stop_run *r, int i0)
{
    double m = INFINITY;
    for (int i = i0; i < r->n; ++i) m = fmin(m, r->fl[i]);
    return m;
}

static double max_diff(const struct stop_run *a, const struct stop_run *b, int i0)
{
    int n = a->n < b->n ? a->n : b->n;
    double m = 0.0;
    for (int i = i0; i < n; ++i) m = fmax(m, fabs(a->fl[i] - b->fl[i]));
    return m;
}

static void free_run(struct stop_run *r)
{
    free(r->fl);
    free(r->v);
}

static void on_the_ring(void)
{
    struct stop_run off = run_stop(0.01, 0), on = run_stop(0.01, 1);
    struct stop_run ref = run_stop(1e-4, 0), on_slow = run_stop(1e-4, 1);
    int i0 = slow_from(&ref);
    check(i0 == slow_from(&on) && i0 == slow_from(&off) && i0 < ref.n,
          "every run passes 0.5 m/s in step %d (t = %.4f s)", i0, (i0 + 1) * 2e-4);
    CHECK_NEAR("braking: the ground carries the four creep forces (N)", on.braking_fl, 56.86e3,
               1e-3);
    double spike_off = max_from(&off, i0) - off.braking_fl;
    double spike_on = max_from(&on, i0) - on.braking_fl;
    check(spike_off > 10e3,
          "option off, stop speed 0.01 m/s: the held wheels' spike, %+.2f kN above braking",
          spike_off / 1e3);
    check(spike_on < 100.0,
          "option on, stop speed 0.01 m/s: no spike, the largest force after 0.5 m/s is %+.3f kN "
          "from braking (margin 0.1 kN)",
          spike_on / 1e3);
    double d_on = max_diff(&on, &ref, i0), d_off = max_diff(&off, &ref, i0);
    check(d_on < 2e3 && d_off > 10e3,
          "against the reference (off, stop speed 1e-4 m/s): option on within %.3f kN in every "
          "step (margin 2 kN), option off %.2f kN",
          d_on / 1e3, d_off / 1e3);
    double reb_on = min_from(&on, i0), reb_ref = min_from(&ref, i0);
    check(fabs(reb_on - reb_ref) < 100.0 && reb_ref < -15e3,
          "the rebound is unchanged: %.3f kN with the option, %.3f kN in the reference (margin "
          "0.1 kN)",
          reb_on / 1e3, reb_ref / 1e3);
    check(memcmp(&on.braking_distance, &off.braking_distance, sizeof(double)) == 0 &&
              memcmp(&on.braking_time, &off.braking_time, sizeof(double)) == 0,
          "the braking distance and time, taken when standing begins, are the option off's bit "
          "for bit: %.6f m, %.4f s",
          on.braking_distance, on.braking_time);
    CHECK_ABS("the braking distance against the reference's (m, margin 0.05 mm)",
              on.braking_distance, ref.braking_distance, 5e-5);
    CHECK_ABS("where the car body comes to rest against the reference (m, margin 0.05 mm)",
              on.chainage, ref.chainage, 5e-5);
    int n = on.n < on_slow.n ? on.n : on_slow.n;
    check(n > i0 && memcmp(on.fl, on_slow.fl, (size_t)n * sizeof(double)) == 0,
          "with the option the force history does not depend on the stop speed: 0.01 and 1e-4 "
          "m/s the same bit for bit over %d steps",
          n);
    CHECK_ABS("the energy account closes with the option (share of the initial kinetic energy)",
              on.residual / on.initial_kinetic, 0.0, 1e-6);
    check(on.held && off.held && ref.held, "at the end every wheel is held (speed and spin 0)");
    free_run(&off);
    free_run(&on);
    free_run(&ref);
    free_run(&on_slow);
}

static void on_a_grade(void)
{
    vtb_integrator *it = stop_case(40.0, 0.01, 1, 3.0);
    double x[4] = {0}, stand_from = -1.0;
    int recorded = 0;
    while (get(it, VTB_Q_STOPPED) == 0.0) {
        MUST(vtb_integrator_step(it, 1));
        double t = get(it, VTB_Q_TIME);
        if (stand_from < 0.0 && get(it, VTB_Q_BRAKING_DISTANCE) > 0.0) stand_from = t;
        if (stand_from >= 0.0 && !recorded && t >= stand_from + 0.5) {
            for (int k = 0; k < 4; ++k) x[k] = wheel(it, k, VTB_W_CHAINAGE);
            recorded = 1;
        }
    }
    double moved = 0.0, F = 0.0;
    int held = 1;
    for (int k = 0; k < 4; ++k) {
        moved = fmax(moved, fabs(wheel(it, k, VTB_W_CHAINAGE) - x[k]));
        F += wheel(it, k, VTB_W_CREEP_FORCE);
        held &= wheel(it, k, VTB_W_SPEED) == 0.0;
    }
    check(recorded && held && moved == 0.0,
          "40 per mille, option on: the wheels have come to rest and are held, they do not move "
          "over the last 2.5 s of 3 s standing (%.3g m)",
          moved);
    double m = 0.0, Jw, Rw;
    vehicle_constants(&m, &Jw, &Rw);
    CHECK_NEAR("40 per mille, option on: the held wheels carry m g i / 1000 (N)", F,
               m * 9.81 * 40.0 / 1000.0, 1e-3);
    vtb_integrator_free(it);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    on_the_ring();
    on_a_grade();
    return check_summary("test_bridge_stop_hold");
}
