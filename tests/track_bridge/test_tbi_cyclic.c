/*
 * A cyclic base motion (MODEL.md section 11): a 40 m zone of supports
 * (a deck) moved back and forth by b(t) = B sin(2 pi t / T), B = 6 mm, three
 * times u0, on a 240 m ballasted track (2 mm, 20 kN/m, no train).  Over a
 * closed cycle the elastic energy returns, so the work the moving bases do,
 * -(loop integral of the zone's support force over b), is what the
 * supports dissipate: the plastic work of the account.
 *  - statics: the cycle as 400 static solves (solve_static carries the
 *    plastic state on): loop area = plastic work of the cycle, to the
 *    trapezoid rule's error (checked to 0.5 %);
 *  - dynamics: T = 20 s stepped at dt = 2e-4 s, the bases' velocity given
 *    too; the support dampers (cx1) take a small share besides (the
 *    relative velocity is ~B 2 pi / T): loop area = plastic + what the
 *    dampers took, checked to 3 %, and the energy residual closes.
 * The second cycle is measured (the first starts from the virgin state).
 */
#include <stdio.h>

#include "tbi_test.h"

#define B 6e-3
#define PI 3.14159265358979323846

struct zone {
    int j0, n;
    double *x, *v;
};

static void move(vtb_integrator *it, struct zone *z, double b, double bd)
{
    for (int i = 0; i < z->n; ++i) {
        z->x[i] = b;
        z->v[i] = bd;
    }
    MUST(vtb_integrator_update_support_motion(it, z->j0, z->n, NULL, NULL, z->x, z->v));
}

static double zone_force(vtb_integrator *it, const struct zone *z)
{
    double f = 0.0;
    MUST(vtb_integrator_get_support_resultant(it, z->j0, z->n, 0.0, NULL, &f, NULL));
    return f;
}

static void cycle(int dynamic)
{
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 240.0));
    MUST(vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 2e4));
    vtb_integrator *it = track_only(t);
    MUST(vtb_integrator_init(it));
    int ns = 0;
    MUST(vtb_integrator_support_count(it, &ns));
    double *x = malloc((size_t)ns * sizeof(double));
    MUST(vtb_integrator_get_support_range(it, 0, ns, x, NULL, NULL));
    struct zone z = {-1, 0, NULL, NULL};
    for (int j = 0; j < ns; ++j)
        if (x[j] >= 100.0 && x[j] < 140.0) {
            if (z.j0 < 0) z.j0 = j;
            z.n++;
        }
    z.x = malloc((size_t)z.n * sizeof(double));
    z.v = malloc((size_t)z.n * sizeof(double));
    const double T = dynamic ? 20.0 : 1.0, dt = 2e-4, w = 2.0 * PI / T;
    const int per_cycle = dynamic ? (int)lround(T / dt) : 400;
    double area = 0.0, wp0 = 0.0, wp1 = 0.0, dmp0 = 0.0, dmp1 = 0.0, b_prev = 0.0,
           f_prev = zone_force(it, &z);
    for (int k = 1; k <= 2 * per_cycle; ++k) {
        double tk = T * k / per_cycle, b = B * sin(w * tk), bd = B * w * cos(w * tk);
        move(it, &z, b, dynamic ? bd : 0.0); /* statics: no velocities */
        if (dynamic) MUST(vtb_integrator_step(it, 1));
        else MUST(vtb_integrator_solve_static(it));
        double f = zone_force(it, &z);
        if (k > per_cycle) area += 0.5 * (f + f_prev) * (b - b_prev);
        if (k == per_cycle) {
            MUST(vtb_integrator_get(it, VTB_Q_ENERGY_PLASTIC_WORK, &wp0));
            MUST(vtb_integrator_get(it, VTB_Q_ENERGY_TRACK_DAMPING, &dmp0));
        }
        b_prev = b;
        f_prev = f;
    }
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_PLASTIC_WORK, &wp1));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_TRACK_DAMPING, &dmp1));
    double wp = wp1 - wp0, dmp = dmp1 - dmp0;
    if (dynamic) {
        double res = 0.0;
        MUST(vtb_integrator_get(it, VTB_Q_ENERGY_RESIDUAL, &res));
        printf("dynamic cycle: loop area %.6g J, plastic %.6g J, dampers %.6g J\n", -area, wp,
               dmp);
        CHECK_NEAR("dynamic: loop area = plastic work + dampers' share (J)", -area, wp + dmp,
                   0.03);
        CHECK_NEAR("dynamic: the dampers' share is small (J)", -area, wp, 0.10);
        CHECK_ABS("dynamic: energy residual (J)", res, 0.0, 1e-6 * wp1);
    } else {
        CHECK_NEAR("static: loop area = plastic work of the cycle (J)", -area, wp, 0.005);
    }
    check(wp > 1.0, "%s: the cycle slips (plastic work %g J)", dynamic ? "dynamic" : "static",
          wp);
    free(x);
    free(z.x);
    free(z.v);
    vtb_integrator_free(it);
    vtb_track_free(t);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    cycle(0);
    cycle(1);
    return check_summary("test_tbi_cyclic");
}
