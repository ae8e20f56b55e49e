/*
 * test_sleeper_passing: the wheel load's oscillation at the sleeper-passing
 * frequency v / spacing on a smooth rail, against the rail mesh (issue 17,
 * docs/rail-mesh.md).
 *
 * The paper's vehicle coasts at 185 km/h (no brake, 86 Hz sleeper
 * passing) on the smooth 120 m ring; wheel 1's vertical force is fitted by
 * least squares over 0.5-1.5 s with a line plus three harmonics of the
 * wheel's position in the span (phase 0: largest over a support).  The
 * vehicle/track tolerance is 1 N, so that the iteration does not blur a
 * 300 N oscillation.  The reference is 24 Euler elements a span.
 *  - mesh convergence: with n = 1, 2, 4, 8 elements a span (no element
 *    bending) the first two harmonics converge on the reference;
 *  - one element a span without the element bending has the variation of
 *    the rail's compliance across a span with the wrong sign: the
 *    oscillation is in antiphase;
 *  - one element with it has the reference's phase and is within 15 %:
 *    what remains is the inertia of the rail carried by the loaded
 *    element's own deflection, which is not modelled; with a tenth of the
 *    rail's mass it falls below 2 %;
 *  - the energy account still closes over a whole stop with 4 elements a
 *    span and the element bending.
 */
#include <math.h>
#include <stdio.h>

#include "dense_solve.h"
#include "paper_case.h"

#define PI 3.14159265358979323846
#define SPACING 0.6
#define NH 3

struct fit {
    double re[NH], im[NH]; /* P = mean + sum re cos(h th) + im sin(h th) */
    double residual;       /* energy residual / initial kinetic energy */
};

static double amp(const struct fit *f, int h) { return hypot(f->re[h], f->im[h]); }

static double phase(const struct fit *f, int h)
{
    double p = atan2(f->im[h], f->re[h]) * 180.0 / PI;
    return p < 0.0 ? p + 360.0 : p;
}

/* |phasor difference| of harmonic h */
static double diff(const struct fit *a, const struct fit *b, int h)
{
    return hypot(a->re[h] - b->re[h], a->im[h] - b->im[h]);
}

static vtb_integrator *coasting(int per_span, int bending, double m1_scale, double torque)
{
    struct case_spec c = paper_case();
    c.torque = torque;
    struct case_parts p = case_parts(&c);
    MUST(vtb_track_set(p.t, VTB_TRACK_ELEMENTS_PER_SPAN, per_span));
    MUST(vtb_track_set(p.t, VTB_TRACK_ELEMENT_BENDING, bending));
    double m1;
    MUST(vtb_track_get(p.t, VTB_TRACK_M1, &m1));
    MUST(vtb_track_set(p.t, VTB_TRACK_M1, m1 * m1_scale));
    return case_integrator(&c, p);
}

static struct fit sleeper_passing(int per_span, int bending, double m1_scale)
{
    vtb_integrator *it = coasting(per_span, bending, m1_scale, 0.0);
    MUST(vtb_integrator_set_option(it, VTB_OPT_TOLERANCE, 1.0));
    MUST(vtb_integrator_init(it));
    enum { NP = 2 + 2 * NH };
    double A[NP * NP] = {0}, b[NP] = {0};
    const double dt = 2e-4;
    for (int i = 1; i <= 7500; ++i) {
        MUST(vtb_integrator_step(it, 1));
        if (i * dt < 0.5) continue;
        double P = wheel(it, 0, VTB_W_VERTICAL_FORCE), xw = wheel(it, 0, VTB_W_CHAINAGE);
        double th = 2.0 * PI * (xw / SPACING - floor(xw / SPACING)), f[NP];
        f[0] = 1.0;
        f[1] = i * dt - 1.0;
        for (int h = 1; h <= NH; ++h) {
            f[2 * h] = cos(h * th);
            f[2 * h + 1] = sin(h * th);
        }
        for (int p = 0; p < NP; ++p) {
            b[p] += f[p] * P;
            for (int q = 0; q < NP; ++q) A[p * NP + q] += f[p] * f[q];
        }
    }
    /* b becomes the fit's coefficients; a singular fit gives NaNs, which fail the checks */
    if (vtbt_dense_solve(NP, A, b) != 0)
        for (int p = 0; p < NP; ++p) b[p] = NAN;
    const double *x = b;
    struct fit r;
    for (int h = 0; h < NH; ++h) {
        r.re[h] = x[2 + 2 * h];
        r.im[h] = x[3 + 2 * h];
    }
    r.residual = get(it, VTB_Q_ENERGY_RESIDUAL) / get(it, VTB_Q_ENERGY_INITIAL_KINETIC);
    printf("     %2d element(s) a span%s%s: harmonics %7.2f N at %3.0f deg, %6.2f N at %3.0f deg, "
           "%5.2f N at %3.0f deg; energy residual %.1e\n",
           per_span, bending ? " + bending" : "          ",
           m1_scale != 1.0 ? ", rail mass x 0.1" : "", amp(&r, 0), phase(&r, 0), amp(&r, 1),
           phase(&r, 1), amp(&r, 2), phase(&r, 2), r.residual);
    vtb_integrator_free(it);
    return r;
}

int main(void)
{
    printf("wheel 1's load at the sleeper-passing frequency, 185 km/h coasting, smooth ring\n");
    const struct fit ref = sleeper_passing(24, 0, 1.0);
    const double A0 = amp(&ref, 0);
    struct fit plain[4], bent[4];
    const int ns[4] = {1, 2, 4, 8};
    for (int i = 0; i < 4; ++i) plain[i] = sleeper_passing(ns[i], 0, 1.0);
    for (int i = 0; i < 4; ++i) bent[i] = sleeper_passing(ns[i], 1, 1.0);

    /* mesh convergence (the second harmonic from 2 elements a span on: two
     * elements without the element bending miss the bending of the half
     * spans, whose own period is half a span) */
    for (int h = 0; h < 2; ++h)
        for (int i = 1 + h; i < 4; ++i) {
            double e0 = diff(&plain[i - 1], &ref, h), e1 = diff(&plain[i], &ref, h);
            check(e1 < e0 || e1 < 0.002 * A0,
                  "harmonic %d: %d elements a span %.3f N from the reference, %d elements %.3f N: "
                  "converging (or within 0.2 %% of the first harmonic)",
                  h + 1, ns[i - 1], e0, ns[i], e1);
        }
    check(diff(&plain[2], &ref, 0) < 0.005 * A0 && diff(&plain[3], &ref, 0) < 0.005 * A0,
          "first harmonic: 4 and 8 elements a span within 0.5 %% of the reference (%.2f, %.2f N of "
          "%.1f N)",
          diff(&plain[2], &ref, 0), diff(&plain[3], &ref, 0), A0);
    check(diff(&plain[1], &ref, 1) > 3.0 * diff(&plain[2], &ref, 1),
          "second harmonic: 2 elements a span without the element bending still miss it (%.1f "
          "N off, 4 elements %.2f N): the bending of the half spans",
          diff(&plain[1], &ref, 1), diff(&plain[2], &ref, 1));

    /* one element a span: without and with the element bending */
    double dphi_plain = fabs(phase(&plain[0], 0) - phase(&ref, 0));
    if (dphi_plain > 180.0) dphi_plain = 360.0 - dphi_plain;
    check(dphi_plain > 150.0,
          "1 element, no element bending: the oscillation is in antiphase (%.0f deg off), "
          "%.1f N against %.1f N",
          dphi_plain, amp(&plain[0], 0), A0);
    double dphi = fabs(phase(&bent[0], 0) - phase(&ref, 0));
    if (dphi > 180.0) dphi = 360.0 - dphi;
    check(dphi < 5.0, "1 element + bending: in phase with the reference (%.1f deg off)", dphi);
    double e_bent = diff(&bent[0], &ref, 0) / A0, e_plain = diff(&plain[0], &ref, 0) / A0;
    check(e_bent < 0.15 && e_bent < 0.1 * e_plain,
          "1 element + bending: first harmonic %.1f %% from the reference (amplitude %+.1f %%), "
          "without the bending %.0f %% (want < 15 %% and < a tenth)",
          100.0 * e_bent, 100.0 * (amp(&bent[0], 0) / A0 - 1.0), 100.0 * e_plain);
    for (int i = 1; i < 4; ++i)
        check(diff(&bent[i], &ref, 0) < 0.005 * A0,
              "%d elements + bending: first harmonic within 0.5 %% of the reference (%.2f N)",
              ns[i], diff(&bent[i], &ref, 0));
    /* what remains at one element a span scales with the rail's mass */
    const struct fit light_ref = sleeper_passing(8, 1, 0.1);
    const struct fit light = sleeper_passing(1, 1, 0.1);
    double e_light = diff(&light, &light_ref, 0) / amp(&light_ref, 0);
    check(e_light < 0.02,
          "1 element + bending, a tenth of the rail's mass: %.2f %% from 8 elements (the "
          "remainder is the element interior's inertia)",
          100.0 * e_light);

    /* the energy account over a whole stop with 4 elements a span */
    vtb_integrator *it = coasting(4, 1, 1.0, 7000.0);
    MUST(vtb_integrator_init(it));
    run_to_stop(it, 60.0);
    double res = get(it, VTB_Q_ENERGY_RESIDUAL) / get(it, VTB_Q_ENERGY_INITIAL_KINETIC);
    check(get(it, VTB_Q_STOPPED) == 1.0 && fabs(res) < 1e-7,
          "4 elements a span + bending, 7 kN m stop: %.2f m, energy residual %.2e of the initial "
          "kinetic energy (want < 1e-7)",
          get(it, VTB_Q_BRAKING_DISTANCE), res);
    vtb_integrator_free(it);
    return check_summary("test_sleeper_passing");
}
