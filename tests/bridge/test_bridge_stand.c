/*
 * (h) Standstill (VTB_OPT_STAND_TIME, libvtbrake 1.2): the train stands,
 * every wheel held by its brakes, and the rest keeps being integrated.
 *
 * - A braked stop on the long track, then 3 s of standing: the wheel loads
 *   and the rail under the wheels settle to the static equilibrium of the
 *   same vehicle parked there (a fresh init), within 0.5 % of the load;
 *   without the option the run ends at the stop with the braking pitch
 *   still in the loads.  The two runs are the same until the stop (the
 *   braking distance and time agree bit for bit).
 * - Parked (speed 0) on a 20 per mille grade, one car and a 2-car train:
 *   the wheels do not move at all, and their longitudinal contact forces
 *   sum to the train's along-track weight m g i / 1000 (the model's
 *   sin(theta)), within 1e-3 once the car bodies have settled on their
 *   (heavily damped) longitudinal suspension; each within mu0 P.
 * - mu0 = 0.05 on a 100 per mille grade: holding would need more than
 *   mu0 P, so the wheels slide (Polach) and the vehicle runs downhill.
 * - Without the option, speed 0 at init is stopped and takes no step
 *   (libvtbrake 1.1's behaviour).
 */
#include "bridge_test.h"

static double total_creep(vtb_integrator *it, int n_wheels)
{
    double s = 0.0;
    for (int k = 0; k < n_wheels; ++k) s += wheel(it, k, VTB_W_CREEP_FORCE);
    return s;
}

static void braked_stop_then_stand(void)
{
    struct case_spec c = paper_case();
    c.track_kind = VTB_TRACK_LONG;
    c.track_length = 300.0;
    c.speed = 5.0;
    c.start = 100.0;
    c.tolerance = 1.0;
    vtb_integrator *plain = make_case(&c);
    vtb_integrator *stand = build_case(&c);
    MUST(vtb_integrator_set_option(stand, VTB_OPT_STAND_TIME, 3.0));
    run_to_stop(plain, 30.0);
    run_to_stop(stand, 30.0);
    double bd1 = get(plain, VTB_Q_BRAKING_DISTANCE), bd2 = get(stand, VTB_Q_BRAKING_DISTANCE);
    double bt1 = get(plain, VTB_Q_BRAKING_TIME), bt2 = get(stand, VTB_Q_BRAKING_TIME);
    check(memcmp(&bd1, &bd2, sizeof bd1) == 0 && memcmp(&bt1, &bt2, sizeof bt1) == 0,
          "the same stop with and without standing: %.6f m in %.4f s (bit for bit)", bd1, bt1);
    CHECK_NEAR("standing 3 s after the stop: the run ends 3 s later",
               get(stand, VTB_Q_TIME) - get(plain, VTB_Q_TIME), 3.0, 1e-3);

    /* the reference: the same vehicle parked where it stood */
    struct case_spec r = c;
    r.speed = 0.0;
    r.start = get(stand, VTB_Q_CHAINAGE);
    vtb_integrator *ref = build_case(&r);
    MUST(vtb_integrator_set_option(ref, VTB_OPT_STAND_TIME, 1.0));
    MUST(vtb_integrator_init(ref));
    double worst_stand = 0.0, worst_plain = 0.0, worst_rail = 0.0, rail_scale = 0.0;
    for (int k = 0; k < 4; ++k) {
        double P = wheel(ref, k, VTB_W_VERTICAL_FORCE);
        worst_stand = fmax(worst_stand, fabs(wheel(stand, k, VTB_W_VERTICAL_FORCE) / P - 1.0));
        worst_plain = fmax(worst_plain, fabs(wheel(plain, k, VTB_W_VERTICAL_FORCE) / P - 1.0));
        double z = wheel(ref, k, VTB_W_RAIL_VERTICAL);
        worst_rail = fmax(worst_rail, fabs(wheel(stand, k, VTB_W_RAIL_VERTICAL) - z));
        rail_scale = fmax(rail_scale, fabs(z));
    }
    check(worst_stand < 5e-3,
          "after standing 3 s the wheel loads are the static ones within %.3f %% (at the stop, "
          "without standing: %.1f %%)",
          100.0 * worst_stand, 100.0 * worst_plain);
    check(worst_plain > 5e-3, "without standing the run ends with the braking pitch in the loads");
    check(worst_rail < 5e-3 * rail_scale,
          "the rail under the wheels is the static deflection within %.3g mm (of %.3f mm)",
          1e3 * worst_rail, 1e3 * rail_scale);
    double resid = get(stand, VTB_Q_ENERGY_RESIDUAL), ke = get(stand, VTB_Q_ENERGY_INITIAL_KINETIC);
    CHECK_ABS("the energy account closes through the arrest and the standing (share of the "
              "initial kinetic energy)",
              resid / ke, 0.0, 1e-6);
    vtb_integrator_free(plain);
    vtb_integrator_free(stand);
    vtb_integrator_free(ref);
}

static void parked_on_grade(int n_cars)
{
    struct case_spec c = paper_case();
    c.track_length = 150.0;
    c.speed = 0.0;
    c.torque = 0.0;
    c.gradient = 20.0;
    c.tolerance = 1.0;
    c.start = 60.0;
    vtb_integrator *it = n_cars == 1 ? build_case(&c) : case_train(&c, n_cars, NULL);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, 8.0));
    MUST(vtb_integrator_init(it));
    int nw = 4 * n_cars;
    double x0[4 * 2], worst_dx = 0.0, worst_mu = 0.0;
    for (int k = 0; k < nw; ++k) x0[k] = wheel(it, k, VTB_W_CHAINAGE);
    int64_t taken = 0;
    MUST(vtb_integrator_advance(it, 100000000, &taken));
    for (int k = 0; k < nw; ++k) {
        worst_dx = fmax(worst_dx, fabs(wheel(it, k, VTB_W_CHAINAGE) - x0[k]));
        worst_mu = fmax(worst_mu, fabs(wheel(it, k, VTB_W_CREEP_FORCE)) /
                                      wheel(it, k, VTB_W_VERTICAL_FORCE));
    }
    vtb_vehicle *v = NULL;
    MUST(vtb_vehicle_create(&v));
    double m = 0.0;
    MUST(vtb_vehicle_total_mass(v, &m));
    vtb_vehicle_free(v);
    double want = n_cars * m * 9.81 * c.gradient / 1000.0;
    char name[200];
    check(get(it, VTB_Q_STOPPED) == 1.0 && taken > 0,
          "%d car(s), speed 0 at init on 20 per mille: stood %lld steps, then stopped", n_cars,
          (long long)taken);
    snprintf(name, sizeof name, "%d car(s) held on the grade: the wheels do not move (m)", n_cars);
    CHECK_ABS(name, worst_dx, 0.0, 0.0);
    snprintf(name, sizeof name, "%d car(s): the contact forces sum to m g i / 1000 (N)", n_cars);
    CHECK_NEAR(name, total_creep(it, nw), want, 1e-3);
    check(worst_mu < 0.5, "%d car(s): each wheel's force within mu0 P (largest F/P %.4f)", n_cars,
          worst_mu);
    vtb_integrator_free(it);
}

static void sliding(void)
{
    struct case_spec c = paper_case();
    c.speed = 0.0;
    c.torque = 0.0;
    c.gradient = 100.0;
    c.mu0 = 0.05;
    c.tolerance = 1.0;
    vtb_integrator *it = build_case(&c);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, 1.0));
    MUST(vtb_integrator_init(it));
    double x0 = get(it, VTB_Q_CHAINAGE);
    MUST(vtb_integrator_step(it, 5000));
    double moved = get(it, VTB_Q_CHAINAGE) - x0, worst = 0.0;
    for (int k = 0; k < 4; ++k)
        worst = fmax(worst, fabs(wheel(it, k, VTB_W_CREEP_FORCE)) /
                                (0.05 * wheel(it, k, VTB_W_VERTICAL_FORCE)));
    check(moved > 0.1 && worst <= 1.0 + 1e-9,
          "mu0 0.05 on 100 per mille: the held wheels slide, the vehicle runs %.2f m downhill in "
          "1 s, |F| <= mu0 P (largest %.4f of it)",
          moved, worst);
    vtb_integrator_free(it);
}

static void speed_zero_without_option(void)
{
    struct case_spec c = paper_case();
    c.speed = 0.0;
    vtb_integrator *it = make_case(&c);
    int64_t taken = -1;
    MUST(vtb_integrator_advance(it, 10, &taken));
    check(get(it, VTB_Q_STOPPED) == 1.0 && taken == 0,
          "without VTB_OPT_STAND_TIME speed 0 is stopped at init and takes no step (as in 1.1)");
    vtb_integrator_free(it);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    braked_stop_then_stand();
    parked_on_grade(1);
    parked_on_grade(2);
    sliding();
    speed_zero_without_option();
    return check_summary("test_bridge_stand");
}
