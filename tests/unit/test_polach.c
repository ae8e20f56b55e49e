/*
 * test_polach: the Polach creep law and the Hertz coefficient
 * (docs/MODEL.md section 4), with the dry and wet presets.
 *
 *   mu  = mu0 ((1 - A) exp(-B w) + A)
 *   eps = (G pi a b c11) / (4 P mu) * cr
 *   F   = (2 mu P / pi) (kA eps / (1 + (kA eps)^2) + atan(kS eps))
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vtb_check.h"
#include "contact.h"
#include "vtbrake.h"

static const double PI = 3.14159265358979323846;

static int contains(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

/* dF/dx by central differences of vtb_polach_eval in one argument */
enum { ARG_P, ARG_CREEP, ARG_SLIP };
static double force_at(const double *p, double P, double cr, double w)
{
    struct vtb_polach_result r;
    vtb_polach_eval(p, P, cr, w, &r);
    return r.force;
}
static double central_diff(const double *p, double P, double cr, double w, int arg)
{
    double x = arg == ARG_P ? P : arg == ARG_CREEP ? cr : w;
    double h = 1e-6 * fmax(fabs(x), arg == ARG_SLIP ? 1.0 : 1e-300);
    double fp, fm;
    switch (arg) {
    case ARG_P: fp = force_at(p, P + h, cr, w), fm = force_at(p, P - h, cr, w); break;
    case ARG_CREEP: fp = force_at(p, P, cr + h, w), fm = force_at(p, P, cr - h, w); break;
    default: fp = force_at(p, P, cr, w + h), fm = force_at(p, P, cr, w - h); break;
    }
    return (fp - fm) / (2.0 * h);
}

static void test_preset(int surface, const char *label)
{
    vtb_contact *c = NULL;
    vtb_contact_create(&c);
    char name[192];
    snprintf(name, sizeof name, "%s: vtb_contact_set_surface", label);
    CHECK_INT(name, vtb_contact_set_surface(c, surface), VTB_OK);
    const double *p = c->p;
    const double mu0 = p[VTB_CONTACT_MU0], A = p[VTB_CONTACT_A], B = p[VTB_CONTACT_B];
    const double kA = p[VTB_CONTACT_KA], kS = p[VTB_CONTACT_KS];
    const double stiff = p[VTB_CONTACT_G] * PI * p[VTB_CONTACT_SEMI_A] * p[VTB_CONTACT_SEMI_B] *
                         p[VTB_CONTACT_C11] / 4.0;
    printf("%s preset: kA %g kS %g A %g B %g mu0 %g; G pi a b c11 / 4 = %.6g N\n", label, kA,
           kS, A, B, mu0, stiff);

    /* the preset is the one vtbrake.h and MODEL.md document */
    static const double table[2][5] = {{1.00, 0.40, 0.40, 0.60, 0.50},  /* kA kS A B mu0 */
                                       {0.30, 0.10, 0.40, 0.20, 0.25}};
    const double *row = table[surface == VTB_SURFACE_WET];
    snprintf(name, sizeof name, "%s: preset (kA, kS, A, B, mu0) = (%g, %g, %g, %g, %g)", label,
             row[0], row[1], row[2], row[3], row[4]);
    CHECK_TRUE(name, kA == row[0] && kS == row[1] && A == row[2] && B == row[3] &&
                         mu0 == row[4]);

    /* the public getters read back the preset */
    double g = NAN;
    vtb_contact_get(c, VTB_CONTACT_KA, &g);
    snprintf(name, sizeof name, "%s: vtb_contact_get(KA) = p[KA]", label);
    CHECK_NEAR(name, g, kA, 0.0);

    struct vtb_polach_result r;
    /* F(0) = 0 */
    vtb_polach_eval(p, 60e3, 0.0, 0.0, &r);
    snprintf(name, sizeof name, "%s: F(creepage 0) = 0", label);
    CHECK_ABS(name, r.force, 0.0, 0.0);

    /* small-creep slope: F ~ (2 mu P/pi)(kA + kS) eps = (2/pi)(kA + kS) stiff cr,
     * independent of P and mu */
    const double slope0 = 2.0 / PI * (kA + kS) * stiff;
    const double loads[3] = {10e3, 60e3, 100e3}, slips[3] = {0.0, 1.0, 30.0};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            vtb_polach_eval(p, loads[i], 0.0, slips[j], &r);
            snprintf(name, sizeof name,
                     "%s: dF/dcr at 0 (P %g N, w %g m/s) = (2/pi)(kA+kS) G pi a b c11/4", label,
                     loads[i], slips[j]);
            if (i == 1 && j == 0) CHECK_NEAR(name, r.d_creep, slope0, 1e-12);
            else CHECK_NEAR_Q(name, r.d_creep, slope0, 1e-12);
            double h = 1e-9;
            vtb_polach_eval(p, loads[i], h, slips[j], &r);
            CHECK_NEAR_Q(name, r.force / h, slope0, 1e-5); /* secant from 0 */
        }

    /* saturation: kA term -> 0, atan -> pi/2, F -> mu P */
    for (int i = 0; i < 3; ++i) {
        double P = loads[i];
        vtb_polach_eval(p, P, 1e6, 2.0, &r);
        double mu = mu0 * ((1.0 - A) * exp(-B * 2.0) + A);
        snprintf(name, sizeof name, "%s: F(cr = 1e6)/(mu P) -> 1 at P = %g N", label, P);
        CHECK_NEAR(name, r.force / (mu * P), 1.0, 1e-6);
        /* leading correction (2 mu P/pi)(1/kA - 1/kS)/eps */
        double eps = stiff * 1e3 / (P * mu);
        vtb_polach_eval(p, P, 1e3, 2.0, &r);
        double approx = mu * P + 2.0 * mu * P / PI * (1.0 / kA - 1.0 / kS) / eps;
        snprintf(name, sizeof name, "%s: F(cr = 1e3) = mu P + (2 mu P/pi)(1/kA - 1/kS)/eps",
                 label);
        CHECK_NEAR(name, r.force, approx, 1e-6);
    }

    /* F <= mu P and mu(w) on a grid; derivatives against central
     * differences */
    int nviol = 0, nmu = 0;
    double worst[3] = {0, 0, 0};
    int npts = 0;
    for (int iP = 0; iP < 10; ++iP) {
        double P = 10e3 * (iP + 1); /* 10 .. 100 kN */
        for (int ic = 0; ic <= 15; ++ic) {
            double cr = pow(10.0, -5.0 + 5.0 * ic / 15.0); /* 1e-5 .. 1 */
            for (int iw = 0; iw <= 10; ++iw) {
                double w = 5.0 * iw; /* 0 .. 50 m/s */
                vtb_polach_eval(p, P, cr, w, &r);
                double mu = mu0 * ((1.0 - A) * exp(-B * w) + A);
                nmu += !(fabs(r.mu - mu) <= 1e-15 * mu);
                nviol += !(r.force <= r.mu * P * (1.0 + 1e-15)) || !(r.force > 0.0);
                const double an[3] = {r.d_load, r.d_creep, r.d_slip};
                /* a natural scale of each derivative, for derivatives that
                 * cross zero (dF/dcr at the Polach peak) */
                const double scale[3] = {r.force / P, r.force / cr, r.force * fmax(B, 1e-3)};
                for (int a = 0; a < 3; ++a) {
                    double fd = central_diff(p, P, cr, w, a);
                    double err = fabs(an[a] - fd) / fmax(fabs(fd), 1e-3 * scale[a]);
                    worst[a] = fmax(worst[a], err);
                    if (!(err <= 1e-5)) {
                        snprintf(name, sizeof name, "%s: %s at P %g cr %g w %g", label,
                                 a == 0 ? "d_load" : a == 1 ? "d_creep" : "d_slip", P, cr, w);
                        CHECK_NEAR(name, an[a], fd, 1e-5);
                    }
                }
                ++npts;
            }
        }
    }
    snprintf(name, sizeof name, "%s: mu(w) = mu0((1-A)exp(-B w)+A) on %d grid points", label,
             npts);
    CHECK_INT(name, nmu, 0);
    snprintf(name, sizeof name, "%s: 0 < F <= mu P on %d grid points", label, npts);
    CHECK_INT(name, nviol, 0);
    const char *dn[3] = {"d_load (dF/dP)", "d_creep (dF/dcr)", "d_slip (dF/dw)"};
    for (int a = 0; a < 3; ++a) {
        snprintf(name, sizeof name, "%s: %s vs central differences, worst rel err", label,
                 dn[a]);
        CHECK_ABS(name, worst[a], 0.0, 1e-5);
    }
    /* degenerate: P = 0, mu0 = 0 */
    vtb_polach_eval(p, 0.0, 0.01, 1.0, &r);
    snprintf(name, sizeof name, "%s: P = 0 gives F = 0, finite derivatives", label);
    CHECK_TRUE(name, r.force == 0.0 && isfinite(r.d_creep) && isfinite(r.d_slip) &&
                         isfinite(r.d_load) && isfinite(r.mu));
    double pz[VTB_CONTACT_NKEYS];
    memcpy(pz, p, sizeof pz);
    pz[VTB_CONTACT_MU0] = 0.0;
    vtb_polach_eval(pz, 60e3, 0.01, 1.0, &r);
    snprintf(name, sizeof name, "%s: mu0 = 0 gives F = 0, mu = 0, finite derivatives", label);
    CHECK_TRUE(name, r.force == 0.0 && r.mu == 0.0 && isfinite(r.d_creep) &&
                         isfinite(r.d_slip) && isfinite(r.d_load));
    vtb_polach_eval(pz, 0.0, 0.0, 0.0, &r);
    snprintf(name, sizeof name, "%s: P = 0, mu0 = 0, creepage 0: F = 0 without NaN", label);
    CHECK_TRUE(name, r.force == 0.0 && !isnan(r.d_creep) && !isnan(r.d_load));

    /* the public function gives the same numbers */
    int same = 0, total = 0;
    for (int iP = 0; iP < 4; ++iP)
        for (int ic = 0; ic < 5; ++ic) {
            double P = 15e3 + 25e3 * iP, cr = pow(10.0, -4.0 + ic), w = 3.0 * ic;
            double F = NAN, mu = NAN;
            int st = vtb_contact_polach_force(c, P, cr, w, &F, &mu);
            vtb_polach_eval(p, P, cr, w, &r);
            same += st == VTB_OK && F == r.force && mu == r.mu;
            ++total;
        }
    snprintf(name, sizeof name, "%s: vtb_contact_polach_force == vtb_polach_eval (of %d)",
             label, total);
    CHECK_INT(name, same, total);
    /* from prepared constants, with and without the derivatives: the same
     * bits (the vehicle's Newton prepares them once a solve) */
    {
        struct vtb_polach_consts pc;
        vtb_polach_prepare(p, &pc);
        same = total = 0;
        for (int iP = 0; iP < 5; ++iP)
            for (int ic = 0; ic < 7; ++ic) {
                double P = 25e3 * iP, cr = ic == 0 ? 0.0 : pow(10.0, -6.0 + ic), w = 2.5 * ic;
                struct vtb_polach_result r1, r2, r3;
                vtb_polach_eval(p, P, cr, w, &r1);
                vtb_polach_eval_prepared(&pc, P, cr, w, 1, &r2);
                vtb_polach_eval_prepared(&pc, P, cr, w, 0, &r3);
                same += memcmp(&r1, &r2, sizeof r1) == 0 && r3.force == r1.force &&
                        r3.mu == r1.mu;
                ++total;
            }
        snprintf(name, sizeof name, "%s: vtb_polach_eval_prepared == vtb_polach_eval (of %d)",
                 label, total);
        CHECK_INT(name, same, total);
        /* four at once (the vehicle's wheels), with and without the
         * derivatives: each contact's bits, also where one has no load,
         * no friction (mu0 = 0) or a saturated creepage (eps capped) */
        static const double loads[] = {60e3, 0.0, 15e3, 110e3, 5e-3};
        static const double creeps[] = {1e-3, 0.0, 0.05, 1e160, 1e-7, 2.0};
        int same4 = 0, total4 = 0;
        for (int zero_mu = 0; zero_mu < 2; ++zero_mu) {
            struct vtb_polach_consts q = pc;
            if (zero_mu) q.mu0 = 0.0;
            for (int t = 0; t < 300; ++t) {
                double P4[4], cr4[4], w4[4];
                for (int j = 0; j < 4; ++j) {
                    const int u = (t * 7 + j * 3 + t / 5 * j) % 30;
                    /* mostly loaded and unsaturated, as the Newton's wheels */
                    P4[j] = t % 4 == 0 ? loads[u % 5] : loads[(u % 2) * 2 + (u % 3 == 0) * 1];
                    if (t % 4 != 0 && P4[j] == 0.0) P4[j] = 45e3;
                    cr4[j] = t % 3 == 0 ? creeps[u % 6] : creeps[(u % 3) == 1 ? 2 : 0] * (1 + j);
                    w4[j] = 0.37 * u;
                }
                struct vtb_polach4 a, b;
                vtb_polach_eval4(&q, P4, cr4, w4, 1, &a);
                vtb_polach_eval4(&q, P4, cr4, w4, 0, &b);
                int ok = 1;
                for (int j = 0; j < 4; ++j) {
                    struct vtb_polach_result r;
                    vtb_polach_eval_prepared(&q, P4[j], cr4[j], w4[j], 1, &r);
                    const double got[5] = {a.force[j], a.mu[j], a.d_creep[j], a.d_slip[j],
                                           a.d_load[j]};
                    const double want[5] = {r.force, r.mu, r.d_creep, r.d_slip, r.d_load};
                    ok &= memcmp(got, want, sizeof got) == 0;
                    ok &= memcmp(&b.force[j], &r.force, sizeof r.force) == 0 &&
                          memcmp(&b.mu[j], &r.mu, sizeof r.mu) == 0;
                }
                same4 += ok;
                ++total4;
            }
        }
        snprintf(name, sizeof name, "%s: vtb_polach_eval4 == vtb_polach_eval_prepared (of %d)",
                 label, total4);
        CHECK_INT(name, same4, total4);
    }
    {
        double F = NAN;
        CHECK_INT("vtb_contact_polach_force with mu = NULL",
                  vtb_contact_polach_force(c, 60e3, 0.01, 0.5, &F, NULL), VTB_OK);
        CHECK_NEAR("... and the force", F, force_at(p, 60e3, 0.01, 0.5), 0.0);
    }
    vtb_contact_free(c);
}

static void test_public_rejects(void)
{
    vtb_contact *c = NULL;
    vtb_contact_create(&c);
    struct {
        double P, cr, w;
        const char *needle;
    } bad[] = {
        {-1.0, 0.01, 1.0, "P"},   {NAN, 0.01, 1.0, "P"},      {INFINITY, 0.01, 1.0, "P"},
        {6e4, -0.01, 1.0, "creepage"}, {6e4, NAN, 1.0, "creepage"}, {6e4, INFINITY, 1.0, "creepage"},
        {6e4, 0.01, -1.0, "slip"}, {6e4, 0.01, NAN, "slip"},  {6e4, 0.01, -INFINITY, "slip"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        double F = 12345.0, mu = 678.0;
        int st = vtb_contact_polach_force(c, bad[i].P, bad[i].cr, bad[i].w, &F, &mu);
        const char *msg = vtb_contact_errmsg(c);
        char name[256], val[32];
        double bv = bad[i].needle[0] == 'P' ? bad[i].P : bad[i].needle[0] == 'c' ? bad[i].cr
                                                                                 : bad[i].w;
        snprintf(val, sizeof val, "%g", bv);
        snprintf(name, sizeof name, "polach_force(P %g, cr %g, w %g) -> VTB_E_INVALID, \"%s\"",
                 bad[i].P, bad[i].cr, bad[i].w, msg);
        CHECK_INT(name, st, VTB_E_INVALID);
        CHECK_TRUE_Q("message names the argument", contains(msg, bad[i].needle));
        CHECK_TRUE_Q("message prints the value", contains(msg, val));
        CHECK_TRUE_Q("outputs untouched", F == 12345.0 && mu == 678.0);
    }
    /* documented exception to "a success clears the message": a successful
     * evaluation leaves it alone (concurrent evaluations do not write) */
    {
        double F = NAN;
        vtb_contact_polach_force(c, -5.0, 0.01, 1.0, &F, NULL);
        char before[VTB_ERRMSG_SIZE];
        snprintf(before, sizeof before, "%s", vtb_contact_errmsg(c));
        int st = vtb_contact_polach_force(c, 6e4, 0.01, 1.0, &F, NULL);
        CHECK_TRUE("a successful polach_force leaves the last failure message as it was",
                   st == VTB_OK && strcmp(before, vtb_contact_errmsg(c)) == 0 && before[0] != 0);
        CHECK_INT("vtb_contact_set(valid) clears it", vtb_contact_set(c, VTB_CONTACT_MU0, 0.5),
                  VTB_OK);
        CHECK_TRUE("... to \"\"", strcmp(vtb_contact_errmsg(c), "") == 0);
    }
    double F;
    CHECK_INT("polach_force(force NULL) -> VTB_E_NULL",
              vtb_contact_polach_force(c, 6e4, 0.01, 1.0, NULL, NULL), VTB_E_NULL);
    CHECK_INT("polach_force(contact NULL) -> VTB_E_NULL",
              vtb_contact_polach_force(NULL, 6e4, 0.01, 1.0, &F, NULL), VTB_E_NULL);
    vtb_contact_free(c);
}

static void test_hertz(void)
{
    const double E = 2.06e11, nu = 0.3, Rw = 0.46, Rr = 0.30;
    double kH = vtb_hertz_coefficient(E, nu, Rw, Rr);
    double want = sqrt(2.0 / 3.0) * E / (1.0 - nu * nu) * pow(Rw * Rr, 0.25);
    printf("kH = %.6g N/m^1.5\n", kH);
    CHECK_NEAR("vtb_hertz_coefficient = sqrt(2/3) E/(1-nu^2) (Rw Rr)^(1/4)", kH, want, 1e-14);
    CHECK_NEAR("kH about 1.13e11 N/m^1.5", kH, 1.13e11, 5e-3);
    /* it scales as stated: linear in E, (Rw Rr)^(1/4) */
    CHECK_NEAR("kH(2E) = 2 kH(E)", vtb_hertz_coefficient(2 * E, nu, Rw, Rr), 2 * kH, 1e-14);
    CHECK_NEAR("kH(16 Rw) = 2 kH", vtb_hertz_coefficient(E, nu, 16 * Rw, Rr), 2 * kH, 1e-14);
    CHECK_NEAR("kH(nu = 0) = sqrt(2/3) E (Rw Rr)^(1/4)", vtb_hertz_coefficient(E, 0.0, Rw, Rr),
               kH * (1.0 - nu * nu), 1e-14);
    vtb_contact *c = NULL;
    vtb_contact_create(&c);
    double kd = NAN;
    vtb_contact_get(c, VTB_CONTACT_KH, &kd);
    CHECK_NEAR("default contact kH = vtb_hertz_coefficient(2.06e11, 0.3, 0.46, 0.30)", kd, kH,
               0.0);
    double G = NAN;
    vtb_contact_get(c, VTB_CONTACT_G, &G);
    CHECK_NEAR("default G = E/(2(1+nu))", G, E / (2.0 * (1.0 + nu)), 1e-15);
    vtb_contact_free(c);
    const double bad[][4] = {
        {0.0, nu, Rw, Rr},  {-E, nu, Rw, Rr},  {NAN, nu, Rw, Rr},  {INFINITY, nu, Rw, Rr},
        {E, 1.0, Rw, Rr},   {E, -0.1, Rw, Rr}, {E, NAN, Rw, Rr},   {E, nu, 0.0, Rr},
        {E, nu, -Rw, Rr},   {E, nu, NAN, Rr},  {E, nu, INFINITY, Rr}, {E, nu, Rw, 0.0},
        {E, nu, Rw, -Rr},   {E, nu, Rw, NAN},  {E, nu, Rw, INFINITY},
    };
    int nan_count = 0, n = (int)(sizeof bad / sizeof bad[0]);
    for (int i = 0; i < n; ++i) {
        double v = vtb_hertz_coefficient(bad[i][0], bad[i][1], bad[i][2], bad[i][3]);
        if (isnan(v)) ++nan_count;
        else
            printf("FAIL? kH(%g, %g, %g, %g) = %g, not NaN\n", bad[i][0], bad[i][1], bad[i][2],
                   bad[i][3], v);
    }
    char name[96];
    snprintf(name, sizeof name, "vtb_hertz_coefficient NaN on invalid args (%d cases)", n);
    CHECK_INT(name, nan_count, n);
}

int main(void)
{
    test_preset(VTB_SURFACE_DRY, "dry");
    test_preset(VTB_SURFACE_WET, "wet");
    test_public_rejects();
    test_hertz();
    return check_summary("test_polach");
}
