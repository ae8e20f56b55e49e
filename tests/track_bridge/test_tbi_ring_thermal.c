/*
 * A ring at +50 K (MODEL.md section 11): the rail is restrained all
 * round, so the stress is -E alpha dT at every node and nothing moves,
 * with the linear and the bilinear law, at init (its static solve), after
 * solve_static and after dynamic steps; the thermal strain energy is in
 * the account and the residual stays at round-off.
 */
#include <stdio.h>

#include "tbi_test.h"

static void ring(int law)
{
    const double dT = 50.0, alpha = 1.2e-5, want = -RAIL_E * alpha * dT;
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &t));
    MUST(vtb_track_set(t, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, dT));
    if (law) MUST(vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 5e-4, 4e4, 6e4));
    vtb_integrator *it = track_only(t);
    MUST(vtb_integrator_init(it));
    int nn = 0, ns = 0;
    MUST(vtb_integrator_rail_node_count(it, &nn));
    MUST(vtb_integrator_support_count(it, &ns));
    double *sg = malloc((size_t)nn * sizeof(double)), *ur = malloc((size_t)ns * sizeof(double));
    const char *what = law ? "bilinear" : "linear";
    char name[200];
    for (int stage = 0; stage < 3; ++stage) {
        if (stage == 1) MUST(vtb_integrator_solve_static(it));
        if (stage == 2) MUST(vtb_integrator_step(it, 500));
        MUST(vtb_integrator_get_rail_range(it, 0, nn, NULL, NULL, sg));
        MUST(vtb_integrator_get_support_slip_range(it, 0, ns, ur, NULL, NULL));
        double worst = 0.0, moved = 0.0;
        for (int i = 0; i < nn; ++i) worst = fmax(worst, fabs(sg[i] - want));
        for (int j = 0; j < ns; ++j) moved = fmax(moved, fabs(ur[j]));
        static const char *stages[] = {"init", "solve_static", "500 steps"};
        snprintf(name, sizeof name, "%s, %s: stress -E alpha dT at every node (largest error, Pa)",
                 what, stages[stage]);
        CHECK_ABS(name, worst, 0.0, 1e-9 * fabs(want));
        snprintf(name, sizeof name, "%s, %s: no support moves (largest |u_rel|, m)", what,
                 stages[stage]);
        CHECK_ABS(name, moved, 0.0, 1e-15);
    }
    double smax = 0.0, smin = 0.0, res = 1.0, el = 0.0;
    MUST(vtb_integrator_get_rail_envelope(it, nn / 3, 1, &smax, &smin));
    snprintf(name, sizeof name, "%s: envelope holds the one stress (Pa)", what);
    CHECK_NEAR(name, smax - smin, 0.0, 1e-6);
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_ELASTIC, &el));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_RESIDUAL, &res));
    /* the thermal strain energy 1/2 EA (alpha dT)^2 per metre, 120 m */
    snprintf(name, sizeof name, "%s: elastic energy = the thermal strain energy (J)", what);
    CHECK_NEAR(name, el, 0.5 * RAIL_EA * alpha * dT * alpha * dT * 120.0, 1e-9);
    snprintf(name, sizeof name, "%s: energy residual (J)", what);
    CHECK_ABS(name, res, 0.0, 1e-9 * el);
    free(sg);
    free(ur);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    ring(0);
    ring(1);
    return check_summary("test_tbi_ring_thermal");
}
