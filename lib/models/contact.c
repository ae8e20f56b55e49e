/* Hertz and Polach contact (docs/MODEL.md section 4). */
#include "contact.h"

#include <math.h>
#include <stdlib.h>

#include "keys.h"
#include "pair.h"

static const double PI = 3.14159265358979323846;

double vtb_hertz_coefficient(double E, double nu, double Rw, double Rr)
{
    if (!(E > 0.0) || !(nu >= 0.0 && nu < 1.0) || !(Rw > 0.0) || !(Rr > 0.0) ||
        !vtb_finite(E) || !vtb_finite(Rw) || !vtb_finite(Rr))
        return NAN;
    double kH = sqrt(2.0 / 3.0) * E / (1.0 - nu * nu) * pow(Rw * Rr, 0.25);
    return vtb_finite(kH) ? kH : NAN; /* overflow, e.g. nu -> 1 */
}

#define PRESET (VTBI_KEY_NONFINITE | VTB_KEY_PRESET)
static const struct vtbi_key_info contact_keys[VTB_CONTACT_NKEYS] = {
    /* vtb_hertz_coefficient(2.06e11, 0.3, 0.46, 0.30), bit for bit (test_keys
     * checks): steel wheel and rail, the wheel's and the rail head's radii */
    [VTB_CONTACT_KH] = VTBI_POSITIVE("kH", "kh", 0x1.a3ac0e54db7aap+36, "N/m^1.5"),
    /* the dry preset (load_surface) */
    [VTB_CONTACT_MU0] = {"mu0", 0.50, 0.0, INFINITY, 0, 0, 0, 0, "finite and >= 0", "1", NULL,
                         PRESET},
    [VTB_CONTACT_KA] = {"kA", 1.00, 0.0, INFINITY, 0, 0, 0, 0, "finite and >= 0", "1", "ka",
                        PRESET},
    [VTB_CONTACT_KS] = {"kS", 0.40, 0.0, INFINITY, 0, 0, 0, 0, "finite and >= 0", "1", "ks",
                        PRESET},
    [VTB_CONTACT_A] = {"A", 0.40, 0.0, 1.0, 0, 0, 0, 0, "in [0, 1]", "1", "a", PRESET},
    [VTB_CONTACT_B] = {"B", 0.60, 0.0, INFINITY, 0, 0, 0, 0, "finite and >= 0", "s/m", "b",
                       PRESET},
    [VTB_CONTACT_SEMI_A] = VTBI_POSITIVE("semi-axis a", "semi_a", 6e-3, "m"),
    [VTB_CONTACT_SEMI_B] = VTBI_POSITIVE("semi-axis b", "semi_b", 6e-3, "m"),
    [VTB_CONTACT_C11] = VTBI_POSITIVE("c11", NULL, 4.12, "1"),
    [VTB_CONTACT_G] = VTBI_POSITIVE("G", "g", 2.06e11 / (2.0 * (1.0 + 0.3)), "Pa"),
    [VTB_CONTACT_V_MIN] = VTBI_POSITIVE("v_min", NULL, 0.1, "m/s"),
    [VTB_CONTACT_RIGID_DECEL] = VTBI_NONNEGATIVE("rigid deceleration", "rigid_decel", 2.55,
                                                 "m/s^2"),
};
#undef PRESET

const struct vtbi_key_info *vtbi_contact_keys(int *n)
{
    *n = VTB_CONTACT_NKEYS;
    return contact_keys;
}

/* The Polach constants of a surface preset (docs/MODEL.md section 4): the
 * dry one is the table's defaults. */
static void load_surface(double *p, int surface)
{
    static const struct {
        int key;
        double wet;
    } preset[] = {{VTB_CONTACT_KA, 0.30}, {VTB_CONTACT_KS, 0.10}, {VTB_CONTACT_A, 0.40},
                  {VTB_CONTACT_B, 0.20},  {VTB_CONTACT_MU0, 0.25}};
    for (size_t j = 0; j < sizeof preset / sizeof preset[0]; ++j)
        p[preset[j].key] =
            surface == VTB_SURFACE_WET ? preset[j].wet : contact_keys[preset[j].key].value;
}

int vtb_contact_create(vtb_contact **out)
{
    if (out == NULL) return VTB_E_NULL;
    vtb_contact *c = calloc(1, sizeof *c);
    *out = c;
    if (c == NULL) return VTB_E_NOMEM;
    c->err = c->err_buf;
    c->law = VTB_CONTACT_POLACH;
    for (int k = 0; k < VTB_CONTACT_NKEYS; ++k) c->p[k] = contact_keys[k].value;
    return VTB_OK;
}

void vtb_contact_free(vtb_contact *contact) { free(contact); }

int vtb_contact_set_law(vtb_contact *c, int law)
{
    if (c == NULL) return VTB_E_NULL;
    if (law != VTB_CONTACT_POLACH && law != VTB_CONTACT_RIGID)
        return vtb_fail(c->err, VTB_E_INVALID,
                        "contact law must be VTB_CONTACT_POLACH (0) or VTB_CONTACT_RIGID "
                        "(1), got %d",
                        law);
    c->law = law;
    c->err[0] = '\0';
    return VTB_OK;
}

int vtb_contact_law(const vtb_contact *c, int *law)
{
    if (c == NULL) return VTB_E_NULL;
    if (law == NULL)
        return vtb_fail(c->err, VTB_E_NULL, "vtb_contact_law: law is NULL");
    *law = c->law;
    return VTB_OK;
}

int vtb_contact_set_surface(vtb_contact *c, int surface)
{
    if (c == NULL) return VTB_E_NULL;
    if (surface != VTB_SURFACE_DRY && surface != VTB_SURFACE_WET)
        return vtb_fail(c->err, VTB_E_INVALID,
                        "surface must be VTB_SURFACE_DRY (0) or VTB_SURFACE_WET (1), got %d",
                        surface);
    load_surface(c->p, surface);
    c->err[0] = '\0';
    return VTB_OK;
}

int vtb_contact_set(vtb_contact *c, int key, double value)
{
    if (c == NULL) return VTB_E_NULL;
    if (key < 0 || key >= VTB_CONTACT_NKEYS)
        return vtb_fail(c->err, VTB_E_KEY, "unknown contact key %d", key);
    int s = vtbi_key_check(c->err, 0, &contact_keys[key], "contact", value);
    if (s != VTB_OK) return s;
    c->p[key] = value;
    c->err[0] = '\0';
    return VTB_OK;
}

int vtb_contact_get(const vtb_contact *c, int key, double *value)
{
    if (c == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(c->err, VTB_E_NULL, "vtb_contact_get: value is NULL");
    if (key < 0 || key >= VTB_CONTACT_NKEYS)
        return vtb_fail(c->err, VTB_E_KEY, "unknown contact key %d", key);
    *value = c->p[key];
    return VTB_OK;
}

const char *vtb_contact_errmsg(const vtb_contact *c)
{
    return c == NULL ? VTB_NULL_HANDLE_MSG : c->err;
}

void vtb_polach_prepare(const double *p, struct vtb_polach_consts *c)
{
    c->mu0 = p[VTB_CONTACT_MU0];
    c->A = p[VTB_CONTACT_A];
    c->one_minus_A = 1.0 - c->A;
    c->B = p[VTB_CONTACT_B];
    c->kA = p[VTB_CONTACT_KA];
    c->kS = p[VTB_CONTACT_KS];
    c->dmu = -c->mu0 * c->one_minus_A * c->B;
    /* gradient of tangential stress per unit creepage, times creepage */
    c->stiffness = p[VTB_CONTACT_G] * PI * p[VTB_CONTACT_SEMI_A] * p[VTB_CONTACT_SEMI_B] *
                   p[VTB_CONTACT_C11] / 4.0;
}

static inline void polach_body(const struct vtb_polach_consts *c, double P, double creepage,
                               double w, int derivatives, struct vtb_polach_result *out)
{
    const double kA = c->kA, kS = c->kS, stiffness = c->stiffness;
    double decay = exp(-c->B * w);
    double mu = c->mu0 * (c->one_minus_A * decay + c->A);
    out->mu = mu;
    if (!(P > 0.0) || !(mu > 0.0)) {
        out->force = 0.0;
        if (derivatives) out->d_creep = out->d_slip = out->d_load = 0.0;
        return;
    }
    double eps = stiffness * creepage / (P * mu);
    /* beyond 1e150 the force is saturated to round-off, and (k eps)^2
     * would overflow into NaN */
    if (!(eps < 1e150)) eps = 1e150;
    double ae = kA * eps, se = kS * eps;
    double phi = ae / (1.0 + ae * ae) + atan(se);
    double scale = 2.0 / PI;
    out->force = scale * mu * P * phi;
    if (!derivatives) return;
    double dmu_dw = c->dmu * decay;
    double dphi = kA * (1.0 - ae * ae) / ((1.0 + ae * ae) * (1.0 + ae * ae)) +
                  kS / (1.0 + se * se);
    out->d_creep = scale * dphi * stiffness;
    /* eps ~ 1/mu and ~ 1/P: d(mu P phi)/dmu = P (phi - eps phi') */
    double d_mu = scale * P * (phi - eps * dphi);
    out->d_slip = d_mu * dmu_dw;
    out->d_load = scale * mu * (phi - eps * dphi);
}

void vtb_polach_eval_prepared(const struct vtb_polach_consts *c, double P, double creepage,
                              double w, int derivatives, struct vtb_polach_result *out)
{
    if (derivatives) polach_body(c, P, creepage, w, 1, out);
    else polach_body(c, P, creepage, w, 0, out);
}

/* polach_body of contact j of four, into out's j-th entries */
static inline void polach_one(const struct vtb_polach_consts *c, const double *P,
                              const double *creepage, const double *w, int derivatives, int j,
                              struct vtb_polach4 *out)
{
    struct vtb_polach_result r;
    polach_body(c, P[j], creepage[j], w[j], derivatives, &r);
    out->force[j] = r.force;
    out->mu[j] = r.mu;
    if (derivatives) {
        out->d_creep[j] = r.d_creep;
        out->d_slip[j] = r.d_slip;
        out->d_load[j] = r.d_load;
    }
}

#if VTB_HAVE_PAIR
/* Whether a < b in both lanes (not where either is a NaN) */
static inline int both_below(vtb_pair a, vtb_pair b)
{
#if defined(__SSE2__)
    return _mm_movemask_pd(_mm_cmplt_pd((__m128d)a, (__m128d)b)) == 3;
#else
    return a[0] < b[0] && a[1] < b[1];
#endif
}

/* polach_body's operations on two contacts at once, lane by lane, where
 * every contact has load and friction and no creepage saturates (eps <
 * 1e150): polach_body's branches taken the same way in every lane.  Else
 * contact by contact.  exp and atan lane by lane, in phases, so that
 * little is live across their calls. */
static void polach_pairs(const struct vtb_polach_consts *c, const double *P_in,
                         const double *creepage, const double *w_in, int derivatives,
                         struct vtb_polach4 *out)
{
    enum { NP = 2 };
    const double scale = 2.0 / PI; /* polach_body's */
    const vtb_pair zero = {0.0, 0.0}, cap = {1e150, 1e150};
    double decay_a[4], se_a[4], atan_a[4];
    for (int j = 0; j < 4; ++j) decay_a[j] = exp(-c->B * w_in[j]);
    vtb_pair mu[NP], P[NP], eps[NP], ae[NP];
    int plain = 1;
    for (int h = 0; h < NP; ++h) {
        const vtb_pair decay = vtb_pair_load(decay_a + 2 * h);
        mu[h] = c->mu0 * (c->one_minus_A * decay + c->A);
        P[h] = vtb_pair_load(P_in + 2 * h);
        plain &= both_below(zero, P[h]) & both_below(zero, mu[h]);
    }
    if (!plain) {
        for (int j = 0; j < 4; ++j) polach_one(c, P_in, creepage, w_in, derivatives, j, out);
        return;
    }
    for (int h = 0; h < NP; ++h) {
        eps[h] = c->stiffness * vtb_pair_load(creepage + 2 * h) / (P[h] * mu[h]);
        /* beyond 1e150 the force is saturated to round-off, and (k eps)^2
         * would overflow into NaN: polach_body caps it */
        plain &= both_below(eps[h], cap);
        ae[h] = c->kA * eps[h];
        vtb_pair_store(se_a + 2 * h, c->kS * eps[h]);
    }
    if (!plain) {
        for (int j = 0; j < 4; ++j) polach_one(c, P_in, creepage, w_in, derivatives, j, out);
        return;
    }
    for (int j = 0; j < 4; ++j) atan_a[j] = atan(se_a[j]);
    for (int h = 0; h < NP; ++h) {
        vtb_pair_store(out->mu + 2 * h, mu[h]);
        const vtb_pair se = vtb_pair_load(se_a + 2 * h);
        const vtb_pair phi = ae[h] / (1.0 + ae[h] * ae[h]) + vtb_pair_load(atan_a + 2 * h);
        vtb_pair_store(out->force + 2 * h, scale * mu[h] * P[h] * phi);
        if (!derivatives) continue;
        const vtb_pair dmu_dw = c->dmu * vtb_pair_load(decay_a + 2 * h);
        const vtb_pair dphi = c->kA * (1.0 - ae[h] * ae[h]) /
                                  ((1.0 + ae[h] * ae[h]) * (1.0 + ae[h] * ae[h])) +
                              c->kS / (1.0 + se * se);
        vtb_pair_store(out->d_creep + 2 * h, scale * dphi * c->stiffness);
        /* eps ~ 1/mu and ~ 1/P: d(mu P phi)/dmu = P (phi - eps phi') */
        const vtb_pair d_mu = scale * P[h] * (phi - eps[h] * dphi);
        vtb_pair_store(out->d_slip + 2 * h, d_mu * dmu_dw);
        vtb_pair_store(out->d_load + 2 * h, scale * mu[h] * (phi - eps[h] * dphi));
    }
}
#endif

void vtb_polach_eval4(const struct vtb_polach_consts *c, const double *P, const double *creepage,
                      const double *w, int derivatives, struct vtb_polach4 *out)
{
#if VTB_HAVE_PAIR
    if (derivatives) polach_pairs(c, P, creepage, w, 1, out);
    else polach_pairs(c, P, creepage, w, 0, out);
#else
    for (int j = 0; j < 4; ++j) polach_one(c, P, creepage, w, derivatives, j, out);
#endif
}

void vtb_polach_eval(const double *p, double P, double creepage, double w,
                     struct vtb_polach_result *out)
{
    struct vtb_polach_consts c;
    vtb_polach_prepare(p, &c);
    polach_body(&c, P, creepage, w, 1, out);
}

int vtb_contact_polach_force(const vtb_contact *c, double P, double creepage,
                             double slip_velocity, double *force, double *mu)
{
    if (c == NULL) return VTB_E_NULL;
    if (force == NULL)
        return vtb_fail(c->err, VTB_E_NULL, "vtb_contact_polach_force: force is NULL");
    /* Only a failure writes the message buffer, so concurrent evaluations
     * of valid inputs on one contact do not race. */
    vtb_contact *cm = (vtb_contact *)c;
    if (!vtb_finite(P) || P < 0.0 || P > 1e12)
        return vtb_fail(cm->err, VTB_E_INVALID, "load P must be in [0, 1e12] N, got %g", P);
    if (!vtb_finite(creepage) || creepage < 0.0)
        return vtb_fail(cm->err, VTB_E_INVALID, "creepage must be finite and >= 0, got %g",
                        creepage);
    if (!vtb_finite(slip_velocity) || slip_velocity < 0.0)
        return vtb_fail(cm->err, VTB_E_INVALID,
                        "slip velocity must be finite and >= 0, got %g", slip_velocity);
    struct vtb_polach_result r;
    vtb_polach_eval(c->p, P, creepage, slip_velocity, &r);
    if (!vtb_finite(r.force) || !vtb_finite(r.mu))
        return vtb_fail(cm->err, VTB_E_NUMERIC,
                        "Polach force overflows for P %g, mu0 %g (got %g)", P,
                        c->p[VTB_CONTACT_MU0], r.force);
    *force = r.force;
    if (mu != NULL) *mu = r.mu;
    return VTB_OK;
}
