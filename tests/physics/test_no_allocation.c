/* A step allocates nothing: malloc, calloc and realloc are interposed and
 * counted while an integrator steps (Polach, irregular ring, locking
 * torque, monitor point, support forces read, callbacks on), which must
 * see zero calls; and a train holding speed, then braking, with the WSP
 * and the brake heat on; the track-bridge interaction's laws, loads and
 * reads.  Skipped (77) under sanitizers, which own malloc. */
#define _GNU_SOURCE
#include <stddef.h>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define VTB_SANITIZED 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define VTB_SANITIZED 1
#endif
#endif

#ifndef VTB_SANITIZED
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
static long allocations = 0;
void *malloc(size_t n)
{
    allocations++;
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t m)
{
    allocations++;
    return __libc_calloc(n, m);
}
void *realloc(void *p, size_t n)
{
    allocations++;
    return __libc_realloc(p, n);
}
#endif

#include "case.h"

#ifndef VTB_SANITIZED
static int on_step(vtb_integrator *it, void *user)
{
    (void)user;
    double v;
    return vtb_integrator_get(it, VTB_Q_SPEED, &v);
}

static int on_iteration(vtb_integrator *it, int iteration, void *user)
{
    (void)iteration;
    int n;
    if (vtb_integrator_support_count(it, &n) != VTB_OK || n > 1000) return -1;
    double *fz = user;
    return vtb_integrator_get_supports(it, n, NULL, fz, NULL) == VTB_OK ? 0 : -1;
}
#endif

int main(void)
{
#ifdef VTB_SANITIZED
    printf("skipped: sanitizers replace malloc\n");
    return 77;
#else
    const size_t n = 4001;
    double *x = malloc(n * sizeof *x), *r = malloc(n * sizeof *r);
    random_profile(0.0, 0.1, n, 1e-3, 2.0, 40.0, 7, x, r);
    struct case_spec c = paper_case();
    c.torque = 12000.0;
    c.n_irregularity = n;
    c.irr_x = x;
    c.irr_r = r;
    c.monitor = 75.0;
    vtb_integrator *it = make_case(&c);
    double *fz = malloc(1000 * sizeof *fz);
    MUST(vtb_integrator_set_callback(it, on_step, NULL));
    MUST(vtb_integrator_set_iteration_callback(it, on_iteration, fz));
    MUST(vtb_integrator_step(it, 10)); /* anything lazy happens here */
    long before = allocations;
    MUST(vtb_integrator_step(it, 20000));
    long during = allocations - before;
    int locked = 0;
    for (int k = 0; k < 4; ++k) locked += wheel(it, k, VTB_W_LOCK_EVENTS) > 0;
    check(during == 0, "20000 steps (%d wheels locked on the way) made %ld allocations", locked,
          during);
    check(before > 0, "the interposer sees the library's allocations at set-up (%ld)", before);
    vtb_integrator_free(it);

    /* the brake system (since 1.1): a 2-car train holding speed with the
     * WSP and the heat model on, on a wet rail, then an emergency stop
     * under WSP once the hold ends */
    c = paper_case();
    c.wet = 1;
    c.gradient = 20.0;
    c.track_length = 90.0;
    it = case_train(&c, 2, NULL);
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_SPEED, c.speed));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_END_TIME, 1.0));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_WSP, 1.0));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT, 1.0));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT_FADE, 1e-3));
    MUST(vtb_integrator_step(it, 10));
    before = allocations;
    MUST(vtb_integrator_step(it, 20000));
    during = allocations - before;
    double dumps = 0.0, d;
    for (int k = 0; k < 8; ++k) {
        MUST(vtb_integrator_get_wheel_brake(it, k, VTB_WB_WSP_DUMPS, &d));
        dumps += d;
    }
    check(during == 0 && dumps > 0.0,
          "a train holding speed, then braking under WSP (%.0f dumps), with brake heat: 20000 "
          "steps made %ld allocations",
          dumps, during);
    vtb_integrator_free(it);

    /* a bridge host's 1.2 calls each step (the range read, the resultant,
     * the range update, advance), a deflected start given before init, and
     * the vehicle braking to a stop and then standing (VTB_OPT_STAND_TIME),
     * its wheels held at once or each once at rest (VTB_OPT_STAND_HOLD_AT_REST) */
    for (int at_rest = 0; at_rest <= 1; ++at_rest) {
        c = paper_case();
        c.speed = 2.0;
        it = build_case(&c);
        MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, 1.0));
        MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_HOLD_AT_REST, at_rest));
        double zb[40], fv[40], fl[40], rv, rl, rm;
        for (int j = 0; j < 40; ++j) zb[j] = -1e-4 * (double)(j % 7);
        MUST(vtb_integrator_update_support_motion(it, 60, 40, zb, NULL, NULL, NULL));
        MUST(vtb_integrator_init(it));
        MUST(vtb_integrator_step(it, 10));
        before = allocations;
        int64_t taken = 1, total = 0;
        while (taken == 1) {
            MUST(vtb_integrator_get_support_range(it, 60, 40, NULL, fv, fl));
            MUST(vtb_integrator_get_support_resultant(it, 60, 40, 40.0, &rv, &rl, &rm));
            MUST(vtb_integrator_update_support_motion(it, 60, 40, zb, NULL, NULL, NULL));
            MUST(vtb_integrator_advance(it, 1, &taken));
            total += taken;
        }
        during = allocations - before;
        check(during == 0 && total > 5000,
              "a host's range calls through a stop and 1 s of standing (stand_hold_at_rest %d): "
              "%lld steps made %ld allocations",
              at_rest, (long long)total, during);
        vtb_integrator_free(it);
    }

    /* track-bridge interaction (1.3): a bilinear track with a ballastless
     * zone and a warm zone, the codes' braking load moving with a braking
     * car, the host reading the rail's stress, the supports' slip and the
     * envelopes each step and the support forces in every iteration; then
     * a track without a vehicle whose free ends slip as it cools under a
     * ramped load */
    {
        vtb_vehicle *veh = NULL;
        vtb_track *tr = NULL;
        vtb_contact *ct = NULL;
        MUST(vtb_vehicle_create(&veh));
        MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &tr));
        MUST(vtb_contact_create(&ct));
        MUST(vtb_track_set_resistance(tr, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4));
        MUST(vtb_track_add_zone(tr, 30.0, 60.0, VTB_RESISTANCE_BILINEAR, 5e-4, 4e4, 6e4, NULL));
        MUST(vtb_track_add_temperature_zone(tr, 40.0, 50.0, 30.0, NULL));
        MUST(vtb_integrator_create(veh, tr, ct, &it));
        MUST(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, 9000.0));
        MUST(vtb_integrator_add_rail_load(it, -60.0, 0.0, 4e4, 8e4, 1, 0.05, NULL));
        MUST(vtb_integrator_set_iteration_callback(it, on_iteration, fz));
        MUST(vtb_integrator_init(it));
        MUST(vtb_integrator_step(it, 10));
        double sg[200], ur[200], up[200], smax[200], smin[200], um[200], pw = 0.0;
        int ld[200];
        before = allocations;
        for (int k = 0; k < 5000; ++k) {
            MUST(vtb_integrator_step(it, 1));
            MUST(vtb_integrator_get_rail_range(it, 150, 100, NULL, NULL, sg));
            MUST(vtb_integrator_get_support_slip_range(it, 150, 100, ur, up, ld));
            MUST(vtb_integrator_get_rail_envelope(it, 150, 100, smax, smin));
            MUST(vtb_integrator_get_support_envelope(it, 150, 100, um));
        }
        MUST(vtb_integrator_get(it, VTB_Q_ENERGY_PLASTIC_WORK, &pw));
        during = allocations - before;
        check(during == 0 && pw > 0.0,
              "bilinear track under a moving braking load (plastic work %g J), host reads: 5000 "
              "steps made %ld allocations",
              pw, during);
        vtb_integrator_free(it);
        vtb_track_free(tr);
        MUST(vtb_track_create(VTB_TRACK_LONG, &tr));
        MUST(vtb_track_set(tr, VTB_TRACK_LENGTH, 300.0));
        MUST(vtb_track_set(tr, VTB_TRACK_FREE_ENDS, 1.0));
        MUST(vtb_track_set(tr, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, -40.0));
        MUST(vtb_track_set_resistance(tr, VTB_RESISTANCE_BILINEAR, 5e-4, 4e4, 6e4));
        MUST(vtb_integrator_create_train(0, NULL, NULL, tr, NULL, &it));
        MUST(vtb_integrator_add_rail_load(it, 0.0, 20.0, -3e5, 0.0, 0, 0.2, NULL));
        MUST(vtb_integrator_init(it));
        MUST(vtb_integrator_step(it, 10));
        before = allocations;
        MUST(vtb_integrator_step(it, 2000));
        MUST(vtb_integrator_get(it, VTB_Q_ENERGY_PLASTIC_WORK, &pw));
        during = allocations - before;
        check(during == 0 && pw > 0.0,
              "no vehicle, free ends slipping under a ramped load (plastic work %g J): 2000 "
              "steps made %ld allocations",
              pw, during);
        vtb_integrator_free(it);
        vtb_vehicle_free(veh);
        vtb_track_free(tr);
        vtb_contact_free(ct);
    }
    free(fz);
    free(x);
    free(r);
    return check_summary("test_no_allocation");
#endif
}
