/*
 * Statics (MODEL.md section 11): the support forces sum to the loads on
 * the rail.  The codes' load model on a track without a vehicle: braking
 * 20 kN/m forward with 80 kN/m down over 300 m (per metre of track; one
 * rail takes half), on a ballasted bilinear track (its loaded resistance
 * under the vertical load); and a deck as a moved zone: a 60 m zone of
 * ballastless track whose bases move by a deck's expansion
 * alpha_d dT_d (x - x_fixed), the rail at +20 K.  Longitudinal and
 * vertical resultants against the loads, every support within its limit,
 * and the static solve repeated changes nothing.
 */
#include <stdio.h>

#include "tbi_test.h"

static void braking_load(void)
{
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4));
    vtb_integrator *it = track_only(t);
    const double qx = 2e4, qz = 8e4, x0 = 450.0, x1 = 750.0;
    MUST(vtb_integrator_add_rail_load(it, x0, x1, qx, qz, 0, 0.0, NULL));
    MUST(vtb_integrator_init(it));
    int ns = 0;
    MUST(vtb_integrator_support_count(it, &ns));
    double fv = 0.0, fl = 0.0;
    MUST(vtb_integrator_get_support_resultant(it, 0, ns, 0.0, &fv, &fl, NULL));
    CHECK_NEAR("braking load: longitudinal support forces = qx/2 * 300 m (N)", fl,
               0.5 * qx * (x1 - x0), 1e-9);
    CHECK_NEAR("braking load: vertical support forces = qz/2 * 300 m (N)", fv,
               0.5 * qz * (x1 - x0), 1e-9);
    /* each support within its limit: loaded (18 kN) under the load */
    double *x = malloc((size_t)ns * sizeof(double)), *f = malloc((size_t)ns * sizeof(double));
    int *loaded = malloc((size_t)ns * sizeof(int));
    MUST(vtb_integrator_get_support_range(it, 0, ns, x, NULL, f));
    MUST(vtb_integrator_get_support_slip_range(it, 0, ns, NULL, NULL, loaded));
    double worst = 0.0, peak = 0.0;
    int wrong_flag = 0;
    for (int j = 0; j < ns; ++j) {
        double lim = (loaded[j] ? 6e4 : 2e4) * 0.3;
        worst = fmax(worst, fabs(f[j]) - lim);
        peak = fmax(peak, fabs(f[j]));
        wrong_flag += loaded[j] != (x[j] >= x0 && x[j] <= x1);
    }
    CHECK_TRUE("braking load: every support within its limit", worst <= 1e-6);
    CHECK_INT("braking load: loaded exactly under the vertical load", wrong_flag, 0);
    /* under the load each support takes its share q l / 2 = 6 kN, below
     * the loaded limit 18 kN; beyond the ends the unloaded ones (6 kN) */
    CHECK_NEAR("braking load: largest support force = the share q/2 * l (N)", peak, 6e3, 1e-3);
    double f2 = 0.0;
    MUST(vtb_integrator_solve_static(it));
    MUST(vtb_integrator_get_support_resultant(it, 0, ns, 0.0, NULL, &f2, NULL));
    CHECK_NEAR("braking load: solve_static again, same resultant (N)", f2, fl, 1e-12);
    free(x);
    free(f);
    free(loaded);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

static void deck_zone(void)
{
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4));
    MUST(vtb_track_add_zone(t, 570.0, 630.0, VTB_RESISTANCE_BILINEAR, 5e-4, 4e4, 6e4, NULL));
    MUST(vtb_track_set(t, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, 20.0));
    vtb_integrator *it = track_only(t);
    MUST(vtb_integrator_init(it));
    int ns = 0;
    MUST(vtb_integrator_support_count(it, &ns));
    double *x = malloc((size_t)ns * sizeof(double)), *bx = calloc((size_t)ns, sizeof(double));
    MUST(vtb_integrator_get_support_range(it, 0, ns, x, NULL, NULL));
    int j0 = -1, j1 = -1;
    for (int j = 0; j < ns; ++j)
        if (x[j] >= 570.0 && x[j] < 630.0) {
            if (j0 < 0) j0 = j;
            j1 = j;
            bx[j] = 1e-5 * 35.0 * (x[j] - 570.0); /* a deck at +35 K, fixed at 570 m */
        }
    MUST(vtb_integrator_update_support_motion(it, j0, j1 - j0 + 1, NULL, NULL, bx + j0, NULL));
    MUST(vtb_integrator_solve_static(it));
    double fl = 1.0, fdeck = 0.0, fv = 1.0;
    MUST(vtb_integrator_get_support_resultant(it, 0, ns, 0.0, &fv, &fl, NULL));
    MUST(vtb_integrator_get_support_resultant(it, j0, j1 - j0 + 1, 0.0, NULL, &fdeck, NULL));
    check(fabs(fl) < 1e-6 * fabs(fdeck) + 1e-6,
          "deck zone: no load on the rail, the support forces sum to 0 (%g N, the deck's %g N)",
          fl, fdeck);
    /* the deck pushes the rail: what it hands over, the embankment takes */
    check(fabs(fdeck) > 1e4, "deck zone: the moved deck carries a force (%g N)", fdeck);
    free(x);
    free(bx);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    braking_load();
    deck_zone();
    return check_summary("test_tbi_statics");
}
