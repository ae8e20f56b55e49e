/*
 * A rail break in a cooled continuously welded rail (MODEL.md section 11):
 * the rail cooled by dT carries the tension F = EA alpha |dT|; at a break
 * each side is the semi-infinite rail pulled at its end by F, so the gap
 * is twice the closed form's end displacement.  The break is modelled as
 * the long track's free ends (VTB_TRACK_FREE_ENDS): a 1200 m rail with
 * both ends free retracts at each end as either face of a break does, and
 * the gap of a break is the sum of the two ends' retractions.
 *
 * Tolerances as test_tbi_pull (1 % on the displacement; the discrete
 * supports against the continuous foundation).  The discrete foundation
 * begins half a spacing in from the free end (support j stands for the
 * foundation over [x_j - l/2, x_j + l/2], the first at x = l): the rail's
 * free half spacing only stretches, by F (l/2) / EA (1.7 % of u_end
 * ballasted, 4.9 % ballastless at 5 K), so the closed form's end is the
 * point l/2 in, the mean of the end node and the first support.  Far from the ends the
 * rail is restrained: N = EA alpha |dT| and no displacement.
 */
#include <stdio.h>

#include "tbi_test.h"

static void rail_break(const char *what, double u0, double k, double dT)
{
    const double alpha = 1.2e-5, F = RAIL_EA * alpha * fabs(dT), l = 0.6;
    double u_cf, a_cf;
    closed_form_pull(k, u0, F, &u_cf, &a_cf);
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set(t, VTB_TRACK_FREE_ENDS, 1.0));
    MUST(vtb_track_set(t, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, dT));
    MUST(vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, u0, k, k));
    vtb_integrator *it = track_only(t);
    MUST(vtb_integrator_init(it));
    int nn = 0, ns = 0;
    MUST(vtb_integrator_rail_node_count(it, &nn));
    MUST(vtb_integrator_support_count(it, &ns));
    /* the end nodes' displacement: the first support's and the end
     * element's strain N / EA + alpha dT */
    double N0[2], Nn[2], ur0 = 0.0, urn = 0.0;
    MUST(vtb_integrator_get_rail_range(it, 0, 2, NULL, N0, NULL));
    MUST(vtb_integrator_get_rail_range(it, nn - 2, 2, NULL, Nn, NULL));
    MUST(vtb_integrator_get_support_slip_range(it, 0, 1, &ur0, NULL, NULL));
    MUST(vtb_integrator_get_support_slip_range(it, ns - 1, 1, &urn, NULL, NULL));
    double u_left = ur0 - 0.5 * l * (N0[0] / RAIL_EA + alpha * dT);
    double u_right = urn + 0.5 * l * (Nn[1] / RAIL_EA + alpha * dT);
    char name[200];
    snprintf(name, sizeof name, "%s, dT = %g K (F = %.3g F_e): left end (l/2 in) moves in by u_end (m)",
             what, dT, F / elastic_limit(k, u0));
    CHECK_NEAR(name, u_left, u_cf, 0.01);
    snprintf(name, sizeof name, "%s, dT = %g K: gap of a break = both ends (m)", what, dT);
    CHECK_NEAR(name, u_left - u_right, 2.0 * u_cf, 0.01);
    snprintf(name, sizeof name, "%s, dT = %g K: free end carries no force (N)", what, dT);
    CHECK_ABS(name, N0[0], 0.0, 0.01 * F + 2.0 * 0.5 * k * l);
    double Nmid = 0.0, umid = 1.0;
    MUST(vtb_integrator_get_rail_range(it, nn / 2, 1, NULL, &Nmid, NULL));
    MUST(vtb_integrator_get_support_slip_range(it, ns / 2, 1, &umid, NULL, NULL));
    snprintf(name, sizeof name, "%s, dT = %g K: restrained middle N = -EA alpha dT (N)", what,
             dT);
    CHECK_NEAR(name, Nmid, F, 1e-9);
    snprintf(name, sizeof name, "%s, dT = %g K: restrained middle does not move (m)", what, dT);
    CHECK_ABS(name, umid, 0.0, 1e-12);
    int n_slip = slipped_supports(it, ns, 1e-12);
    snprintf(name, sizeof name, "%s, dT = %g K: slipped length at each end (m), %d supports",
             what, dT, n_slip);
    CHECK_ABS(name, 0.5 * n_slip * l, a_cf, l + 0.01 * a_cf);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    rail_break("ballasted", 2e-3, 2e4, -5.0);  /* elastic: F = 0.54 F_e */
    rail_break("ballasted", 2e-3, 2e4, -40.0); /* slips: F = 4.3 F_e */
    rail_break("ballastless", 5e-4, 4e4, -5.0);
    rail_break("ballastless", 5e-4, 4e4, -40.0);
    return check_summary("test_tbi_break");
}
