/*
 * The wheel solve: the vehicle against one view of the rail.  Newton on the
 * 12 wheel DOFs (the 9 body DOFs enter linearly and are condensed out once,
 * S = K_ww - K_wb K_bb^-1 K_bw), Hertz through the rail's point compliance,
 * Polach creep, and the brake's lock/release complementarity.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dense.h"
#include "integrator_impl.h"
#include "pair.h"

/* The wheels' evaluation: its body inlined twice in one function, with
 * and without the derivatives, each its own code. */
#if defined(__GNUC__)
#define WHEELS_INLINE static inline __attribute__((always_inline))
#define WHEELS_NOINLINE static __attribute__((noinline))
#else
#define WHEELS_INLINE static inline
#define WHEELS_NOINLINE static
#endif

/* Hertz against the rail seen through its compliance gz, for the car's
 * wheels at once: P = kH y^1.5 with y = D - gz P.  Each wheel runs its own
 * Newton iteration with its own stopping test, exactly as one wheel alone
 * would; they are advanced side by side because each iteration is a chain
 * of a square root and a division, and four independent chains overlap
 * where one waits. */
#if VTB_HAVE_PAIR
/* The lanes of x > 0 (a NaN's not), as a mask.  Where SSE2 is, by its
 * comparison: GCC keeps a mask of the vector comparison x > 0.0 that is
 * combined with another or kept across a loop as a vector of booleans,
 * which it moves lane by lane through integer registers. */
static inline vtb_mask pair_positive(vtb_pair x)
{
#if defined(__SSE2__)
    return (vtb_mask)_mm_cmpgt_pd((__m128d)x, _mm_setzero_pd());
#else
    return x > 0.0;
#endif
}
#endif

WHEELS_INLINE void hertz_with_compliance_n(int n, double kH, const double *gz, const double *D,
                                           double *P, double *dP_dD, double *y_out,
                                           int derivatives)
{
#if VTB_HAVE_PAIR
    /* Two wheels a pair, both pairs side by side: each lane does the scalar
     * iteration's operations in its order, and a lane that has stopped
     * keeps its y (the same roundings, the same iterations).  A lane that
     * never iterates holds 1 meanwhile (a root to take) and gets D back;
     * a lane with D <= 0 takes the root of 1 at the end and gets 0. */
    enum { NPMAX = VTB_CAR_WHEELS };
    const int NP = n / 2;
    vtb_pair yp[NPMAX], Dp[NPMAX], g2[NPMAX], a[NPMAX], b[NPMAX], tol[NPMAX];
    vtb_mask on[NPMAX], iterating[NPMAX], any = {0, 0};
    const vtb_mask sign = {(long long)0x8000000000000000ULL, (long long)0x8000000000000000ULL};
    const vtb_pair ymin = {HERTZ_Y_MIN, HERTZ_Y_MIN}, one = {1.0, 1.0}, zero = {0.0, 0.0};
    for (int h = 0; h < NP; ++h) {
        g2[h] = vtb_pair_load(gz + 2 * h);
        Dp[h] = vtb_pair_load(D + 2 * h);
        /* g(y) = y + gz kH y^1.5 - D is increasing and convex: Newton from
         * y = D decreases monotonically to the root. */
        iterating[h] = on[h] = pair_positive(Dp[h]) & pair_positive(g2[h]);
        any |= on[h];
        yp[h] = vtb_pair_select(on[h], Dp[h], one);
        a[h] = g2[h] * kH;       /* gz kH, as gz[k] * kH * y * sy groups it */
        b[h] = 1.5 * g2[h] * kH; /* as 1.5 * gz[k] * kH * sy */
        tol[h] = HERTZ_STEP_REL * Dp[h];
    }
    for (int i = 0; i < HERTZ_NEWTON_MAX && (any[0] | any[1]) != 0; ++i) {
        vtb_mask still = {0, 0};
        for (int h = 0; h < NP; ++h) {
            vtb_pair sy = vtb_pair_sqrt(yp[h]);
            vtb_pair g = yp[h] + a[h] * yp[h] * sy - Dp[h];
            vtb_pair dg = 1.0 + b[h] * sy;
            vtb_pair step = g / dg;
            /* a stopped lane steps by +0, which keeps its y (> 0, and
             * its finite step unused) */
            vtb_pair yn = yp[h] - (vtb_pair)((vtb_mask)step & on[h]);
            yp[h] = vtb_pair_select(yn <= 0.0, ymin, yn);
            vtb_pair astep = (vtb_pair)((vtb_mask)step & ~sign);
            on[h] &= ~(astep <= tol[h]);
            still |= on[h];
        }
        any = still;
    }
    /* the scalar form's end, lane by lane: P = kH y sqrt(y) and
     * dP/dD = kc / (1 + gz kc), kc = 1.5 kH sqrt(y), or 0 where D <= 0 */
    for (int h = 0; h < NP; ++h) {
        const vtb_mask pos = pair_positive(Dp[h]);
        const vtb_pair y = vtb_pair_select(iterating[h], yp[h], Dp[h]);
        const vtb_pair yr = vtb_pair_select(pos, y, one);
        const vtb_pair sy = vtb_pair_sqrt(yr);
        vtb_pair_store(P + 2 * h, vtb_pair_select(pos, kH * yr * sy, zero));
        vtb_pair_store(y_out + 2 * h, vtb_pair_select(pos, y, zero));
        if (derivatives) {
            const vtb_pair kc = 1.5 * kH * sy;
            vtb_pair_store(dP_dD + 2 * h, vtb_pair_select(pos, kc / (1.0 + g2[h] * kc), zero));
        }
    }
#else
    double y[2 * VTB_CAR_WHEELS];
    int iterating[2 * VTB_CAR_WHEELS], any = 0;
    for (int k = 0; k < n; ++k) {
        y[k] = D[k];
        /* g(y) = y + gz kH y^1.5 - D is increasing and convex: Newton from
         * y = D decreases monotonically to the root. */
        iterating[k] = D[k] > 0.0 && gz[k] > 0.0;
        any |= iterating[k];
    }
    for (int i = 0; i < HERTZ_NEWTON_MAX && any; ++i) {
        any = 0;
        for (int k = 0; k < n; ++k) {
            if (!iterating[k]) continue;
            double sy = sqrt(y[k]);
            double g = y[k] + gz[k] * kH * y[k] * sy - D[k];
            double dg = 1.0 + 1.5 * gz[k] * kH * sy;
            double step = g / dg;
            y[k] -= step;
            if (y[k] <= 0.0) y[k] = HERTZ_Y_MIN;
            if (fabs(step) <= HERTZ_STEP_REL * D[k]) iterating[k] = 0;
            any |= iterating[k];
        }
    }
    for (int k = 0; k < n; ++k) {
        if (!(D[k] > 0.0)) {
            P[k] = 0.0;
            if (derivatives) dP_dD[k] = 0.0;
            y_out[k] = 0.0;
            continue;
        }
        double sy = sqrt(y[k]);
        P[k] = kH * y[k] * sy;
        if (derivatives) {
            double kc = 1.5 * kH * sy;
            dP_dD[k] = kc / (1.0 + gz[k] * kc);
        }
        y_out[k] = y[k];
    }
#endif
}

/* The wheels of one car (n = 4) or of two side by side (8: each car's
 * wheels' iterations exactly as alone, their chains overlapping). */
WHEELS_INLINE void hertz_with_compliance(double kH, const double *gz, const double *D, double *P,
                                         double *dP_dD, double *y_out, int derivatives)
{
    hertz_with_compliance_n(VTB_CAR_WHEELS, kH, gz, D, P, dP_dD, y_out, derivatives);
}

/* What the wheels' evaluations in one Newton solve share, formed once: the
 * parts of their sums and products that depend on the step's start and
 * the rail view only, each formed as the full expression forms it (the
 * same operations in the same order on the same operands). */
struct wheel_fixed {
    double x[VTB_CAR_WHEELS];     /* x0 + wheel offset + q_x */
    double slope[VTB_CAR_WHEELS]; /* rail top's slope: slope - dcz P_guess */
    double gzP[VTB_CAR_WHEELS];   /* gz P_guess */
    double gz_load[VTB_CAR_WHEELS];
    /* Newmark's velocity a1 d - a4 v - a5 a: a4 v and a5 a, of the wheel's
     * longitudinal (x) and spin (phi) DOFs */
    double a4v_x[VTB_CAR_WHEELS], a5a_x[VTB_CAR_WHEELS];
    double a4v_phi[VTB_CAR_WHEELS], a5a_phi[VTB_CAR_WHEELS];
};

WHEELS_INLINE void fix_wheels(const vtb_integrator *it, const struct vtbi_car *car,
                       const struct rail_view *rv, struct wheel_fixed *wf)
{
    const double gz = it->tp.has_track ? it->tp.gz : 0.0;
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        const int gxi = DOF_XW(k), gpi = DOF_PHI(k);
        wf->x[k] = car->x0 + car->vp.wheel_offset[k] + car->vs.q[gxi];
        wf->slope[k] = rv->slope[k] - rv->dcz[k] * rv->P_guess[k];
        wf->gzP[k] = gz * rv->P_guess[k];
        wf->gz_load[k] = gz + rv->cz[k];
        wf->a4v_x[k] = it->nm.a4 * car->vs.qd[gxi];
        wf->a5a_x[k] = it->nm.a5 * car->vs.qdd[gxi];
        wf->a4v_phi[k] = it->nm.a4 * car->vs.qd[gpi];
        wf->a5a_phi[k] = it->nm.a5 * car->vs.qdd[gpi];
    }
}

/* Wheel k's Hertz compression D (before the rail yields under the actual
 * load), the compliance gz that load sees and the rail top's slope along
 * the track; e receives the irregularity under the wheel. */
WHEELS_INLINE int wheel_geometry(vtb_integrator *it, struct vtbi_car *car, int k, const struct rail_view *rv,
                          const struct wheel_fixed *wf, const double *dq, struct wheel_eval *e,
                          double *D)
{
    const int iz = DOF_ZW(k) - NB, ix = DOF_XW(k) - NB;
    const int gzi = DOF_ZW(k);
    double z = car->vs.q[gzi] + dq[iz];
    double x = wf->x[k] + dq[ix];
    double r, rs;
    if (vtb_irregularity_at(it->tp.track, x, &car->vs.hint_irr[k], &r, &rs) != 0)
        return vtb_fail(it->err, VTB_E_RANGE,
                        "wheel %d at chainage %g m ran beyond the irregularity profile [%g, %g] m",
                        VTB_CAR_WHEELS * car->index + k, x, it->tp.track->irregularity_x[0],
                        it->tp.track->irregularity_x[it->tp.track->n_irregularity - 1]);
    e->r = r;
    e->r_slope = rs;
    /* The rail top under the wheel: the nodal solution for the guessed
     * load, yielding by gz per newton more (the track's point compliance)
     * and by cz per newton of the actual load (the loaded element's own
     * bending, 0 when off): z_top = z + gz (P_guess - P) - cz P.  So the
     * Hertz compression is y = D - (gz + cz) P (gz + cz: wf->gz_load).
     * Along the rail the top moves with the nodal slope and, the load
     * moving with the wheel, with -dcz P_guess (wf->slope). */
    double zr = rv->z[k] + wf->slope[k] * (x - rv->x_at[k]);
    *D = zr + wf->gzP[k] + r - z;
    return VTB_OK;
}

/* A wheel's creep: its longitudinal and slip velocities, the slip's size
 * and sign, the creepage and the speed it is relative to. */
struct wheel_creep {
    double v, slip, w, sgn, vv, cr;
};

/* Wheel k's creep at dq, as the Polach law is evaluated with it */
static inline void wheel_creep(const vtb_integrator *it, const struct vtbi_car *car, int k,
                               const struct wheel_fixed *wf, const double *dq,
                               struct wheel_creep *c)
{
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const int iphi = DOF_PHI(k) - NB, ix = DOF_XW(k) - NB;
    const double a1 = it->nm.a1;
    /* vtbi_newmark_velocity of the wheel's x and phi */
    const double v = a1 * dq[ix] - wf->a4v_x[k] - wf->a5a_x[k];
    const double om = a1 * dq[iphi] - wf->a4v_phi[k] - wf->a5a_phi[k];
    const double vmin = it->contact_p[VTB_CONTACT_V_MIN];
    c->v = v;
    c->slip = v - Rw * om;
    c->w = fabs(c->slip);
    c->sgn = c->slip >= 0.0 ? 1.0 : -1.0;
    c->vv = fabs(v) > vmin ? fabs(v) : vmin;
    c->cr = c->w / c->vv;
}

/* Wheel k's forces and, with derivatives, their derivatives, given its
 * Hertz load e->P and dP/dD from hertz_with_compliance, its creep c and
 * the Polach law's values pr there (Polach contact; else c and pr NULL). */
static inline void wheel_forces(const vtb_integrator *it, const struct vtbi_car *car, int k,
                                const struct wheel_fixed *wf, double dP_dD,
                                const struct wheel_creep *c, const struct vtb_polach4 *pr,
                                int derivatives, struct wheel_eval *e)
{
    if (derivatives) {
        e->dP_dz = -dP_dD;
        e->dP_dx = dP_dD * (wf->slope[k] + e->r_slope);
        e->dF_dz = e->dF_dx = e->dF_dphi = 0.0;
    }
    if (c == NULL) {
        e->F = 0.0;
        e->creepage = e->slip = 0.0;
        e->mu = it->contact_p[VTB_CONTACT_MU0];
        return;
    }
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const double a1 = it->nm.a1;
    const double v = c->v, w = c->w, sgn = c->sgn, vv = c->vv;
    const double vmin = it->contact_p[VTB_CONTACT_V_MIN];
    e->F = sgn * pr->force[k];
    e->creepage = c->cr;
    e->slip = c->slip;
    e->mu = pr->mu[k];
    if (!derivatives) return;
    const double d_creep = pr->d_creep[k];
    double dF_dslip = d_creep / vv + pr->d_slip[k];
    double dF_dv = fabs(v) > vmin ? sgn * d_creep * (-w / (vv * vv)) * (v >= 0 ? 1.0 : -1.0)
                                  : 0.0;
    double dF_dP = sgn * pr->d_load[k];
    e->dF_dx = (dF_dslip + dF_dv) * a1 + dF_dP * e->dP_dx;
    e->dF_dphi = -dF_dslip * Rw * a1;
    e->dF_dz = dF_dP * e->dP_dz;
}

#if VTB_HAVE_PAIR && defined(__SSE2__)
/* Lane 0 of a, lane 0 of b */
static inline vtb_pair pair_of(double a, double b) { return (vtb_pair){a, b}; }

/* wheel_creep, the Polach law and wheel_forces (Polach contact) for the
 * car's four wheels, two a pair: each lane does the scalar forms'
 * operations in their order; their choices (the slip's and the speed's
 * sign, the speed floor v_min) by SSE2's comparisons, NaN lanes as the
 * scalar tests take them (maxpd(|v|, v_min) is |v| > v_min ? |v| :
 * v_min). */
static inline void creep_forces_pairs(const vtb_integrator *it, const struct vtbi_car *car,
                                      const struct vtb_polach_consts *pc,
                                      const struct wheel_fixed *wf, const double *dq,
                                      const double *P, const double *dP_dD, int derivatives,
                                      struct wheel_eval *e)
{
    enum { NP = VTB_CAR_WHEELS / 2 };
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const double a1 = it->nm.a1;
    const double vmin = it->contact_p[VTB_CONTACT_V_MIN];
    const __m128d zero = _mm_setzero_pd(), vmin2 = _mm_set1_pd(vmin);
    const vtb_pair one = {1.0, 1.0}, minus_one = {-1.0, -1.0};
    const vtb_mask sign = {(long long)0x8000000000000000ULL, (long long)0x8000000000000000ULL};
    double cr[VTB_CAR_WHEELS], w[VTB_CAR_WHEELS];
    vtb_pair v[NP], slip[NP], wp[NP], sgn[NP], vv[NP], crp[NP];
    for (int h = 0; h < NP; ++h) {
        const int k0 = 2 * h, k1 = 2 * h + 1;
        /* vtbi_newmark_velocity of the wheels' x and phi */
        const vtb_pair dx = pair_of(dq[DOF_XW(k0) - NB], dq[DOF_XW(k1) - NB]);
        const vtb_pair dphi = pair_of(dq[DOF_PHI(k0) - NB], dq[DOF_PHI(k1) - NB]);
        v[h] = a1 * dx - vtb_pair_load(wf->a4v_x + k0) - vtb_pair_load(wf->a5a_x + k0);
        const vtb_pair om =
            a1 * dphi - vtb_pair_load(wf->a4v_phi + k0) - vtb_pair_load(wf->a5a_phi + k0);
        slip[h] = v[h] - Rw * om;
        wp[h] = (vtb_pair)((vtb_mask)slip[h] & ~sign);
        sgn[h] = vtb_pair_select((vtb_mask)_mm_cmpge_pd((__m128d)slip[h], zero), one, minus_one);
        const vtb_pair av = (vtb_pair)((vtb_mask)v[h] & ~sign);
        vv[h] = (vtb_pair)_mm_max_pd((__m128d)av, vmin2);
        crp[h] = wp[h] / vv[h];
        vtb_pair_store(cr + k0, crp[h]);
        vtb_pair_store(w + k0, wp[h]);
    }
    struct vtb_polach4 pr;
    vtb_polach_eval4(pc, P, cr, w, derivatives, &pr);
    for (int h = 0; h < NP; ++h) {
        const int k0 = 2 * h, k1 = 2 * h + 1;
        const vtb_pair F = sgn[h] * vtb_pair_load(pr.force + k0);
        e[k0].F = F[0];
        e[k1].F = F[1];
        e[k0].creepage = crp[h][0];
        e[k1].creepage = crp[h][1];
        e[k0].slip = slip[h][0];
        e[k1].slip = slip[h][1];
        e[k0].mu = pr.mu[k0];
        e[k1].mu = pr.mu[k1];
        if (!derivatives) continue;
        const vtb_pair dPD = vtb_pair_load(dP_dD + k0);
        const vtb_pair dP_dz = -dPD;
        const vtb_pair dP_dx = dPD * (vtb_pair_load(wf->slope + k0) +
                                      pair_of(e[k0].r_slope, e[k1].r_slope));
        const vtb_pair d_creep = vtb_pair_load(pr.d_creep + k0);
        const vtb_pair dF_dslip = d_creep / vv[h] + vtb_pair_load(pr.d_slip + k0);
        const vtb_pair av = (vtb_pair)((vtb_mask)v[h] & ~sign);
        const vtb_pair sv =
            vtb_pair_select((vtb_mask)_mm_cmpge_pd((__m128d)v[h], zero), one, minus_one);
        const vtb_pair dv = sgn[h] * d_creep * (-wp[h] / (vv[h] * vv[h])) * sv;
        const vtb_pair dF_dv = (vtb_pair)_mm_and_pd(_mm_cmpgt_pd((__m128d)av, vmin2), (__m128d)dv);
        const vtb_pair dF_dP = sgn[h] * vtb_pair_load(pr.d_load + k0);
        const vtb_pair dF_dx = (dF_dslip + dF_dv) * a1 + dF_dP * dP_dx;
        const vtb_pair dF_dphi = -dF_dslip * Rw * a1;
        const vtb_pair dF_dz = dF_dP * dP_dz;
        e[k0].dP_dz = dP_dz[0];
        e[k1].dP_dz = dP_dz[1];
        e[k0].dP_dx = dP_dx[0];
        e[k1].dP_dx = dP_dx[1];
        e[k0].dF_dx = dF_dx[0];
        e[k1].dF_dx = dF_dx[1];
        e[k0].dF_dphi = dF_dphi[0];
        e[k1].dF_dphi = dF_dphi[1];
        e[k0].dF_dz = dF_dz[0];
        e[k1].dF_dz = dF_dz[1];
    }
}
#endif

/* The car's wheels at dq: geometry, Hertz, creep; the forces'
 * derivatives (for the Jacobian) only with derivatives, else e's are left
 * as they were.  The Polach law for the four wheels at once
 * (vtb_polach_eval4), pc its constants. */
WHEELS_INLINE int wheels_geometry(vtb_integrator *it, struct vtbi_car *car,
                                  const struct rail_view *rv, const struct wheel_fixed *wf,
                                  const double *dq, struct wheel_eval *e, double *D)
{
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        int s = wheel_geometry(it, car, k, rv, wf, dq, &e[k], &D[k]);
        if (s != VTB_OK) return s;
    }
    return VTB_OK;
}

/* The car's wheels' forces given their Hertz loads P (dP_dD, y) */
WHEELS_INLINE void wheels_forces(const vtb_integrator *it, const struct vtbi_car *car,
                                 const struct vtb_polach_consts *pc, const struct wheel_fixed *wf,
                                 const double *dq, const double *P, const double *dP_dD,
                                 const double *y, int derivatives, struct wheel_eval *e)
{
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        e[k].P = P[k];
        e[k].y = y[k];
    }
    if (it->law != VTB_CONTACT_POLACH) {
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            wheel_forces(it, car, k, wf, dP_dD[k], NULL, NULL, derivatives, &e[k]);
        return;
    }
#if VTB_HAVE_PAIR && defined(__SSE2__)
    creep_forces_pairs(it, car, pc, wf, dq, P, dP_dD, derivatives, e);
#else
    struct wheel_creep c[VTB_CAR_WHEELS];
    double cr[VTB_CAR_WHEELS], w[VTB_CAR_WHEELS];
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        wheel_creep(it, car, k, wf, dq, &c[k]);
        cr[k] = c[k].cr;
        w[k] = c[k].w;
    }
    struct vtb_polach4 pr;
    vtb_polach_eval4(pc, P, cr, w, derivatives, &pr);
    for (int k = 0; k < VTB_CAR_WHEELS; ++k)
        wheel_forces(it, car, k, wf, dP_dD[k], &c[k], &pr, derivatives, &e[k]);
#endif
}

WHEELS_INLINE int evaluate_wheels_body(vtb_integrator *it, struct vtbi_car *car,
                                  const struct rail_view *rv, const struct vtb_polach_consts *pc,
                                  const struct wheel_fixed *wf, const double *dq,
                                  int derivatives, struct wheel_eval *e)
{
    double D[VTB_CAR_WHEELS];
    double P[VTB_CAR_WHEELS], dP_dD[VTB_CAR_WHEELS], y[VTB_CAR_WHEELS];
    int s = wheels_geometry(it, car, rv, wf, dq, e, D);
    if (s != VTB_OK) return s;
    hertz_with_compliance(it->contact_p[VTB_CONTACT_KH], wf->gz_load, D, P, dP_dD, y,
                          derivatives);
    wheels_forces(it, car, pc, wf, dq, P, dP_dD, y, derivatives, e);
    return VTB_OK;
}

/* wheels_forces for each case, its own code */
WHEELS_NOINLINE void wheels_forces_either(const vtb_integrator *it, const struct vtbi_car *car,
                                          const struct vtb_polach_consts *pc,
                                          const struct wheel_fixed *wf, const double *dq,
                                          const double *P, const double *dP_dD, const double *y,
                                          int derivatives, struct wheel_eval *e)
{
    if (derivatives) wheels_forces(it, car, pc, wf, dq, P, dP_dD, y, 1, e);
    else wheels_forces(it, car, pc, wf, dq, P, dP_dD, y, 0, e);
}

/* evaluate_wheels_body for each case, its own code */
WHEELS_NOINLINE int evaluate_wheels(vtb_integrator *it, struct vtbi_car *car,
                                    const struct rail_view *rv, const struct vtb_polach_consts *pc,
                                    const struct wheel_fixed *wf, const double *dq,
                                    int derivatives, struct wheel_eval *e)
{
    if (derivatives) return evaluate_wheels_body(it, car, rv, pc, wf, dq, 1, e);
    return evaluate_wheels_body(it, car, rv, pc, wf, dq, 0, e);
}

/* Kinematic constraints on wheel DOFs: returns 1 and the target increment
 * if local wheel DOF a (0..11) is prescribed. */
static int wheel_constraint(const vtb_integrator *it, const struct vtbi_car *car,
                            const int *locked, double t1, int a,
                            double *target)
{
    int k = a / 3, c = a % 3;
    int gi = NB + a;
    if (it->law == VTB_CONTACT_RIGID) {
        if (c == 0) return 0;
        /* prescribed acceleration, Newmark-integrated: no ringing at the
         * brake onset, exact for piecewise-linear acceleration */
        int gx = DOF_XW(k);
        double acc = vtbi_rigid_acceleration(it, car, t1);
        double dt = it->opt[VTB_OPT_DT], beta = it->opt[VTB_OPT_BETA],
               gamma = it->opt[VTB_OPT_GAMMA];
        double v_new = car->vs.qd[gx] + dt * ((1.0 - gamma) * car->vs.qdd[gx] + gamma * acc);
        if (v_new < 0.0) { /* halted: come to rest within this step */
            acc = -(car->vs.qd[gx] + dt * (1.0 - gamma) * car->vs.qdd[gx]) / (gamma * dt);
        }
        double dx = dt * car->vs.qd[gx] + dt * dt * ((0.5 - beta) * car->vs.qdd[gx] + beta * acc);
        *target = c == 2 ? dx : dx / car->vp.veh[VTB_VEHICLE_RW];
        return 1;
    }
    if ((c == 1 && locked[k]) || (c == 2 && locked[k] == WHEEL_HELD)) {
        /* spin rate (and, held, the longitudinal speed) exactly zero at
         * the end of the step */
        *target = (it->nm.a4 * car->vs.qd[gi] + it->nm.a5 * car->vs.qdd[gi]) / it->nm.a1;
        return 1;
    }
    return 0;
}

/* The prescribed wheel DOFs of one Newton solve and their targets: they
 * depend only on the lock pattern and the step's start, so they are found
 * once per solve, not in every residual, Jacobian and norm. */
struct wheel_constraints {
    int prescribed[NW];
    double target[NW];
    int any; /* some DOF prescribed (a locked or held wheel, rigid contact) */
};

WHEELS_INLINE void find_constraints(const vtb_integrator *it, const struct vtbi_car *car,
                             const int *locked, double t1, struct wheel_constraints *wc)
{
    wc->any = 0;
    int any_locked = 0;
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) any_locked |= locked[k];
    if (it->law != VTB_CONTACT_RIGID && !any_locked) { /* every wheel rolls free */
        for (int a = 0; a < NW; ++a) {
            wc->target[a] = 0.0;
            wc->prescribed[a] = 0;
        }
        return;
    }
    for (int a = 0; a < NW; ++a) {
        wc->target[a] = 0.0;
        wc->prescribed[a] = wheel_constraint(it, car, locked, t1, a, &wc->target[a]);
        wc->any |= wc->prescribed[a];
    }
}

/* r = S dq.  Where S's spin rows and columns are 0 off the diagonal
 * (S_split), a row's sum over the other columns only: its sum starts
 * from +0, which adding a 0 product (dq is finite) leaves as it was, and
 * never becomes -0; a spin row's is 0 + S_pp dq_p.  Two rows at a time,
 * each summed over the columns in order, as vtb_matvec_t sums it. */
static void condensed_product(const struct vtbi_vehicle_plan *vp, const double *dq, double *r)
{
#if VTB_HAVE_PAIR
    if (vp->S_split) {
        vtb_pair s[4] = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
        for (int jz = 0; jz < 8; ++jz) {
            const double x = dq[vtbi_zx_dof[jz]];
            for (int h = 0; h < 4; ++h) s[h] += vtb_pair_load(vp->Szx_t + 8 * jz + 2 * h) * x;
        }
        for (int h = 0; h < 4; ++h) {
            r[vtbi_zx_dof[2 * h]] = s[h][0];
            r[vtbi_zx_dof[2 * h + 1]] = s[h][1];
        }
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            r[3 * k + 1] = 0.0 + vp->S_spin_diag[k] * dq[3 * k + 1];
        return;
    }
#endif
    vtb_matvec_t(NW, vp->St, dq, r);
}

static void residual_of(const struct vtbi_car *car, const double *gw, const int *locked,
                        const double *torque, const struct wheel_constraints *wc,
                        const double *dq, const struct wheel_eval *e, double *r);

/* Wheel forces e at dq and the residual r = S dq - gw - f_w + R f_b of the
 * condensed wheel equations (constraint rows: dq - target). */
static int wheel_residual(vtb_integrator *it, struct vtbi_car *car, const double *gw,
                          const struct rail_view *rv, const struct vtb_polach_consts *pc,
                          const struct wheel_fixed *wf, const int *locked,
                          const double *torque, const struct wheel_constraints *wc,
                          const double *dq, struct wheel_eval *e, double *r)
{
    int s = evaluate_wheels(it, car, rv, pc, wf, dq, 1, e);
    if (s != VTB_OK) return s;
    residual_of(car, gw, locked, torque, wc, dq, e, r);
    return VTB_OK;
}

/* wheel_residual's r given the wheel forces e at dq */
static void residual_of(const struct vtbi_car *car, const double *gw, const int *locked,
                        const double *torque, const struct wheel_constraints *wc,
                        const double *dq, const struct wheel_eval *e, double *r)
{
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    condensed_product(&car->vp, dq, r);
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        r[3 * k] -= gw[3 * k] + e[k].P;
        r[3 * k + 1] -= gw[3 * k + 1] + Rw * e[k].F - torque[k];
        r[3 * k + 2] -= gw[3 * k + 2] - e[k].F;
    }
    if (car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
        /* the caliper's reaction on the bogie, in the spin sense: the
         * brake torque, or the holding torque Rw F of a locked wheel */
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            double tau = locked[k] ? Rw * e[k].F : torque[k];
            for (int a = 0; a < NW; ++a) r[a] -= car->vp.R[a * NB + DOF_THT(BOGIE_OF_WHEEL(k))] * tau;
        }
    if (wc->any)
        for (int a = 0; a < NW; ++a)
            if (wc->prescribed[a]) r[a] = dq[a] - wc->target[a];
}

/* The Jacobian of wheel_residual at the point where e was evaluated:
 * J = S - df_w + R df_b.  The wheel forces touch only each wheel's own
 * 3x3 block. */
static void wheel_jacobian(const struct vtbi_car *car, const int *locked,
                           const struct wheel_constraints *wc, const struct wheel_eval *e,
                           double *J)
{
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    memcpy(J, car->vp.S, NW * NW * sizeof(double));
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        int iz = 3 * k, ip = 3 * k + 1, ix = 3 * k + 2;
        const double dF[3] = {e[k].dF_dz, e[k].dF_dphi, e[k].dF_dx};
        J[iz * NW + iz] -= e[k].dP_dz;
        J[iz * NW + ix] -= e[k].dP_dx;
        for (int c = 0; c < 3; ++c) {
            J[ip * NW + iz + c] -= Rw * dF[c];
            J[ix * NW + iz + c] += dF[c];
        }
    }
    if (car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            if (!locked[k]) continue;
            const double dF[3] = {e[k].dF_dz, e[k].dF_dphi, e[k].dF_dx};
            for (int a = 0; a < NW; ++a) {
                double Rp = car->vp.R[a * NB + DOF_THT(BOGIE_OF_WHEEL(k))];
                for (int c = 0; c < 3; ++c) J[a * NW + 3 * k + c] -= Rp * Rw * dF[c];
            }
        }
    if (wc->any)
        for (int a = 0; a < NW; ++a)
            if (wc->prescribed[a])
                for (int b = 0; b < NW; ++b) J[a * NW + b] = a == b ? 1.0 : 0.0;
}

/* Size of a residual in newtons: spin rows (N m) over Rw, constraint rows
 * (m) times their effective stiffness. */
static double residual_norm(const struct vtbi_car *car, const struct wheel_constraints *wc,
                            const double *r)
{
    double sum = 0.0;
    if (!wc->any) { /* the same sum without the constraint rows' test */
        const double Rw = car->vp.veh[VTB_VEHICLE_RW];
        for (int a = 0; a < NW; ++a) {
            double v = a % 3 == 1 ? r[a] / Rw : r[a];
            sum += v * v;
        }
        return sqrt(sum);
    }
    for (int a = 0; a < NW; ++a) {
        double v = r[a];
        if (wc->prescribed[a]) v *= car->vp.S[a * NW + a];
        else if (a % 3 == 1) v /= car->vp.veh[VTB_VEHICLE_RW];
        sum += v * v;
    }
    return sqrt(sum);
}

/* The largest correction of a Newton step in metres, the spin DOFs' as
 * Rw phi; not finite (NaN or an infinity) if any is not.  Two DOFs a
 * pair where the compiler has vector types: a DOF's correction is
 * delta times 1 (itself, exactly) or Rw, and the largest of values >= 0
 * is the same in any order. */
static double largest_correction(double Rw, const double *delta)
{
#if VTB_HAVE_PAIR
    const vtb_pair scale[3] = {{1.0, Rw}, {1.0, 1.0}, {Rw, 1.0}};
    const vtb_mask sign = {(long long)0x8000000000000000ULL, (long long)0x8000000000000000ULL};
    const vtb_pair huge = {DBL_MAX, DBL_MAX};
    vtb_pair big = {0.0, 0.0};
    vtb_mask finite = {-1, -1};
    for (int h = 0; h < NW / 2; ++h) {
        const vtb_pair c = (vtb_pair)((vtb_mask)(vtb_pair_load(delta + 2 * h) * scale[h % 3]) &
                                      ~sign);
        finite &= c <= huge; /* false for NaN and the infinities */
        big = vtb_pair_select(c > big, c, big);
    }
    if ((finite[0] & finite[1]) == 0) return NAN;
    return big[1] > big[0] ? big[1] : big[0];
#else
    double biggest = 0.0;
    for (int a = 0; a < NW; ++a) {
        double corr = a % 3 == 1 ? Rw * delta[a] : delta[a];
        if (!vtb_finite(corr)) return corr;
        if (fabs(corr) > biggest) biggest = fabs(corr);
    }
    return biggest;
#endif
}

/* Newton on the 12 wheel DOFs for the given lock pattern.  dq (12) holds
 * the initial guess and receives the solution; e[VTB_CAR_WHEELS] the wheel forces.
 * The creep force saturates (an arctan-like curve), on which plain Newton
 * can cycle when the first guess is far, as when a brake is applied at low
 * speed: a step that does not reduce the residual is halved until it
 * does (backtracking).  A full step that reduces it costs nothing extra:
 * its evaluation is the next iteration's.
 *
 * One car's solve is a struct newton_car run in steps (an evaluation of
 * the wheels, then a Newton correction where one is due), so that two
 * cars' solves run side by side (newton_run): each car's steps are
 * exactly its own, in its order, with its own tests and iteration counts;
 * the two cars' evaluations run together, their Hertz iterations in one
 * loop (eight wheels, four pairs), whose chains of dependent roots and
 * divisions then overlap; then one car's correction, then the other's.
 * (Interleaving the two cars' 12x12 factors step by step measured
 * slower, 8 cars 13.9 -> 14.3 us a step, and the two cars' Polach laws
 * in one set of phases slower still.) */
enum { NEWTON_FIRST, NEWTON_TRIAL, NEWTON_FINAL, NEWTON_DONE };

struct newton_car {
    vtb_integrator *it;
    struct vtbi_car *car;
    const double *gw, *torque;
    const struct rail_view *rv;
    const int *locked;
    double t1;
    double *dq;
    struct wheel_eval *e;
    struct wheel_constraints wc;
    struct vtb_polach_consts pc;
    struct wheel_fixed wf;
    double J[NW * NW], r[NW], delta[NW], trial[NW], r_trial[NW];
    struct wheel_eval e_trial[VTB_CAR_WHEELS];
    int piv[NW];
    /* J keeps S's spin structure; its factor has it (vtb_lu_factor_spin) */
    int spin, spin_factor;
    int iter, halving;
    double norm, lambda;
    int stage;  /* the evaluation due next (NEWTON_DONE: none, status set) */
    int status; /* VTB_OK, or the solve's failure */
};

WHEELS_INLINE void newton_begin(struct newton_car *nc, vtb_integrator *it, struct vtbi_car *car,
                         const double *gw, const struct rail_view *rv, const int *locked,
                         const double *torque, double t1, double *dq, struct wheel_eval *e)
{
    nc->it = it;
    nc->car = car;
    nc->gw = gw;
    nc->rv = rv;
    nc->locked = locked;
    nc->torque = torque;
    nc->t1 = t1;
    nc->dq = dq;
    nc->e = e;
    vtb_polach_prepare(it->contact_p, &nc->pc);
    fix_wheels(it, car, rv, &nc->wf);
    find_constraints(it, car, locked, t1, &nc->wc);
    /* J keeps S's spin structure unless a locked wheel's caliper reaction
     * couples its spin to the bogie's other rows */
    int spin = car->vp.S_spin;
    if (car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) spin &= !locked[k];
    nc->spin = spin;
    nc->spin_factor = 0;
    nc->iter = nc->halving = 0;
    /* the first residual's size is wanted only by a first correction
     * that is not accepted (the backtracking's test) */
    nc->norm = 0.0;
    nc->lambda = 1.0;
    nc->stage = NEWTON_FIRST;
    nc->status = VTB_OK;
}

static int newton_fail(struct newton_car *nc, int status)
{
    nc->stage = NEWTON_DONE;
    nc->status = status;
    return 0;
}

/* The point of the evaluation due, where its forces and residual go and
 * whether it wants their derivatives (the final one wants neither) */
static const double *newton_point(struct newton_car *nc, struct wheel_eval **e, double **r)
{
    if (nc->stage == NEWTON_TRIAL) {
        *e = nc->e_trial;
        *r = nc->r_trial;
        return nc->trial;
    }
    *e = nc->e;
    *r = nc->stage == NEWTON_FIRST ? nc->r : NULL;
    return nc->dq;
}

/* The evaluation due, for one car */
static void newton_evaluate(struct newton_car *nc)
{
    struct wheel_eval *e;
    double *r;
    const double *x = newton_point(nc, &e, &r);
    int s = r != NULL ? wheel_residual(nc->it, nc->car, nc->gw, nc->rv, &nc->pc, &nc->wf,
                                       nc->locked, nc->torque, &nc->wc, x, e, r)
                      : evaluate_wheels(nc->it, nc->car, nc->rv, &nc->pc, &nc->wf, x, 0, e);
    if (s != VTB_OK) newton_fail(nc, s);
}

/* The evaluations due, for two cars, their Hertz iterations side by side;
 * where a wheel leaves the irregularity profile, one car after the other
 * (the first car's failure ends the pair, as it would end the cars' turns) */
WHEELS_NOINLINE void newton_evaluate2(struct newton_car *nc)
{
    enum { N2 = 2 * VTB_CAR_WHEELS };
    struct wheel_eval *e[2];
    double *r[2];
    const double *x[2];
    double D[N2], gz[N2], P[N2], dP_dD[N2], y[N2];
    for (int c = 0; c < 2; ++c) x[c] = newton_point(&nc[c], &e[c], &r[c]);
    if (wheels_geometry(nc[0].it, nc[0].car, nc[0].rv, &nc[0].wf, x[0], e[0], D) != VTB_OK ||
        wheels_geometry(nc[1].it, nc[1].car, nc[1].rv, &nc[1].wf, x[1], e[1],
                        D + VTB_CAR_WHEELS) != VTB_OK) {
        newton_evaluate(&nc[0]);
        if (nc[0].status == VTB_OK) newton_evaluate(&nc[1]);
        return;
    }
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        gz[k] = nc[0].wf.gz_load[k];
        gz[VTB_CAR_WHEELS + k] = nc[1].wf.gz_load[k];
    }
    const vtb_integrator *it = nc[0].it;
    hertz_with_compliance_n(N2, it->contact_p[VTB_CONTACT_KH], gz, D, P, dP_dD, y, 1);
    for (int c = 0; c < 2; ++c) {
        const int o = c * VTB_CAR_WHEELS;
        wheels_forces_either(it, nc[c].car, &nc[c].pc, &nc[c].wf, x[c], P + o, dP_dD + o,
                             y + o, r[c] != NULL, e[c]);
        if (r[c] != NULL)
            residual_of(nc[c].car, nc[c].gw, nc[c].locked, nc[c].torque, &nc[c].wc, x[c], e[c],
                        r[c]);
    }
}

/* After the evaluation: whether a Newton correction is due (else the next
 * evaluation is, or the solve has ended) */
static int newton_evaluated(struct newton_car *nc)
{
    if (nc->stage == NEWTON_FIRST) return 1;
    if (nc->stage == NEWTON_FINAL) {
        nc->stage = NEWTON_DONE;
        return 0;
    }
    const double norm_trial = residual_norm(nc->car, &nc->wc, nc->r_trial);
    if (!(norm_trial <= (1.0 - ARMIJO_C * nc->lambda) * nc->norm) &&
        ++nc->halving < NEWTON_HALVINGS) {
        nc->lambda *= 0.5;
        for (int a = 0; a < NW; ++a) nc->trial[a] = nc->dq[a] - nc->lambda * nc->delta[a];
        return 0;
    }
    memcpy(nc->dq, nc->trial, sizeof nc->trial);
    memcpy(nc->e, nc->e_trial, sizeof nc->e_trial);
    memcpy(nc->r, nc->r_trial, sizeof nc->r_trial);
    nc->norm = norm_trial;
    if (++nc->iter == NEWTON_MAX)
        return newton_fail(
            nc, vtb_fail(nc->it->err, VTB_E_CONVERGENCE,
                         "vehicle Newton iteration did not converge in %d iterations at t = %g s",
                         NEWTON_MAX, nc->t1));
    return 1;
}

static void newton_jacobian(struct newton_car *nc)
{
    wheel_jacobian(nc->car, nc->locked, &nc->wc, nc->e, nc->J);
    memcpy(nc->delta, nc->r, sizeof nc->delta);
}

/* J is strongly diagonally dominant (the paper's case: by columns, at
 * least 13 to 1), where the pivot search never swaps: the factor without
 * it (vtb_lu_factor_spin's, unsure its result, where spin), and with it
 * only if a multiplier says it might have.  Whether it was factored. */
static int newton_factored(struct newton_car *nc, int unsure)
{
    nc->spin_factor = nc->spin && unsure == 0;
    if (!nc->spin_factor && (nc->spin || vtb_lu_factor_unpivoted(NW, nc->J, nc->piv) != 0)) {
        wheel_jacobian(nc->car, nc->locked, &nc->wc, nc->e, nc->J);
        if (vtb_lu_factor(NW, nc->J, nc->piv) != 0)
            return newton_fail(nc, vtb_fail(nc->it->err, VTB_E_SOLVER,
                                            "vehicle Newton matrix is singular at t = %g s",
                                            nc->t1));
    }
    return 1;
}

/* After the correction delta is solved: accept it, or try it */
static void newton_solved(struct newton_car *nc)
{
    const double biggest = largest_correction(nc->car->vp.veh[VTB_VEHICLE_RW], nc->delta);
    if (!vtb_finite(biggest)) {
        newton_fail(nc, vtb_fail(nc->it->err, VTB_E_NUMERIC,
                                 "vehicle Newton diverged at t = %g s", nc->t1));
        return;
    }
    /* Newton converges quadratically: after a correction below
     * NEWTON_ACCEPT the remaining error is far below round-off, so the
     * corrected point is accepted without a confirming iteration: the
     * wheel forces there (neither its residual nor the forces'
     * derivatives are wanted) */
    if (biggest <= NEWTON_ACCEPT) {
        for (int a = 0; a < NW; ++a) nc->dq[a] -= nc->delta[a];
        nc->stage = NEWTON_FINAL;
        return;
    }
    if (nc->iter == 0) nc->norm = residual_norm(nc->car, &nc->wc, nc->r);
    nc->lambda = 1.0;
    nc->halving = 0;
    for (int a = 0; a < NW; ++a) nc->trial[a] = nc->dq[a] - nc->lambda * nc->delta[a];
    nc->stage = NEWTON_TRIAL;
}

/* Whether the pair's first car has failed: sequentially, the second car
 * would not have been solved (nor its failure reported) */
static int first_failed(const struct newton_car *nc) { return nc[0].status != VTB_OK; }

/* Run the solves of n = 1 or 2 cars to their ends, side by side */
WHEELS_INLINE void newton_run(struct newton_car *nc, int n)
{
    for (;;) {
        int live[2] = {0, 0}, want[2] = {0, 0}, unsure[2] = {0, 0};
        for (int c = 0; c < n; ++c) live[c] = nc[c].stage != NEWTON_DONE;
        if (!(live[0] | live[1])) return;
        if (live[0] && live[1]) newton_evaluate2(nc);
        else newton_evaluate(&nc[live[0] ? 0 : 1]);
        for (int c = 0; c < n && !first_failed(nc); ++c)
            want[c] = nc[c].stage != NEWTON_DONE && newton_evaluated(&nc[c]);
        if (first_failed(nc)) return;
        for (int c = 0; c < n; ++c)
            if (want[c]) newton_jacobian(&nc[c]);
        for (int c = 0; c < n; ++c)
            if (want[c] && nc[c].spin) unsure[c] = vtb_lu_factor_spin(nc[c].J, nc[c].piv);
        for (int c = 0; c < n && !first_failed(nc); ++c)
            if (want[c]) want[c] = newton_factored(&nc[c], unsure[c]);
        if (first_failed(nc)) return;
        for (int c = 0; c < n; ++c) {
            if (!want[c]) continue;
            if (nc[c].spin_factor) vtb_lu_solve_spin(nc[c].J, nc[c].delta);
            else vtb_lu_solve(NW, nc[c].J, nc[c].piv, nc[c].delta);
        }
        for (int c = 0; c < n && !first_failed(nc); ++c)
            if (want[c]) newton_solved(&nc[c]);
        if (first_failed(nc)) return;
    }
}

/* Back-substitute the body DOFs of a car from its wheel increments dqw:
 * K_bb dq_b = H_b + f_b - K_bw dq_w; dq_full receives all 21.  Each row
 * of K_bw dq_w over its nonzeros only: subtracting a 0 product (dqw is
 * finite) changes at most the sign of a zero sum, and a later nonzero
 * term undoes even that, so a row is summed over all its entries again
 * only where its sum is 0. */
static void back_substitute(const struct vtbi_car *car, const double *H, const double *dqw,
                            const int *locked, const struct wheel_eval *e, const double *torque,
                            double *dq_full)
{
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const struct vtbi_vehicle_plan *vp = &car->vp;
    double b[NB];
    for (int i = 0; i < NB; ++i) {
        double s = H[i];
        for (int q = vp->Kbw_row[i]; q < vp->Kbw_row[i + 1]; ++q)
            s -= vp->Kbw_val[q] * dqw[vp->Kbw_col[q]];
        if (s == 0.0) { /* the sign of a zero, as the full row gives it */
            s = H[i];
            for (int a = 0; a < NW; ++a) s -= vp->Kbw[i * NW + a] * dqw[a];
        }
        b[i] = s;
    }
    if (car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            b[DOF_THT(BOGIE_OF_WHEEL(k))] -= locked[k] ? Rw * e[k].F : torque[k];
    vtb_chol_solve(NB, car->vp.Lbb, b);
    for (int i = 0; i < NB; ++i) dq_full[i] = b[i];
    for (int a = 0; a < NW; ++a) dq_full[NB + a] = dqw[a];
}

/* The longitudinal contact force that holds wheel k to its increment:
 * its longitudinal equilibrium (the wheel rows of H carry no coupler
 * force), F positive braking the wheel. */
static double holding_force(const struct vtbi_car *car, int k, const double *dq_full)
{
    int gx = DOF_XW(k);
    double f = car->vs.H[gx];
    for (int j = 0; j < ND; ++j) f -= car->vp.Keff[gx * ND + j] * dq_full[j];
    return f;
}

/* Static friction while the train stands: a held wheel whose holding
 * force exceeds mu0 P slides (locked, the Polach law) for this step.
 * Back-substitutes the body DOFs into dq_full first; marks each wheel it
 * releases in slid unless NULL; returns whether any was. */
static int release_sliding(const vtb_integrator *it, const struct vtbi_car *car, const double *H,
                           const double *dqw, const double *torque, int *locked,
                           const struct wheel_eval *e, double *dq_full, int *slid)
{
    int changed = 0;
    back_substitute(car, H, dqw, locked, e, torque, dq_full);
    for (int k = 0; k < VTB_CAR_WHEELS; ++k)
        if (locked[k] == WHEEL_HELD &&
            fabs(holding_force(car, k, dq_full)) > it->contact_p[VTB_CONTACT_MU0] * e[k].P) {
            locked[k] = 1;
            changed = 1;
            if (slid != NULL) slid[k] = 1;
        }
    return changed;
}

/* VTB_OPT_STAND_HOLD_AT_REST: whether wheel k, not held, has come to rest
 * in the step solved by dqw: its spin held by the brake or its rim speed
 * at most VTBI_REST_SPEED, and its longitudinal speed changing sign or
 * ending at most VTBI_REST_SPEED. */
static int wheel_at_rest(const vtb_integrator *it, const struct vtbi_car *car, const int *locked,
                         int k, const double *dqw)
{
    int gp = DOF_PHI(k), gx = DOF_XW(k);
    double om = vtbi_newmark_velocity(&it->nm, dqw[3 * k + 1], car->vs.qd[gp], car->vs.qdd[gp]);
    double v = vtbi_newmark_velocity(&it->nm, dqw[3 * k + 2], car->vs.qd[gx], car->vs.qdd[gx]);
    int spin = locked[k] || fabs(car->vp.veh[VTB_VEHICLE_RW] * om) <= VTBI_REST_SPEED;
    return spin && (fabs(v) <= VTBI_REST_SPEED || v * car->vs.qd[gx] <= 0.0);
}

/* One car's solve for one rail view (vtbi_solve_vehicle), its lock
 * passes run beside another car's (solve_cars) */
struct solve_car {
    struct vtbi_car *car;
    struct vtbi_car_step *cs;
    const double *H, *gw; /* the history force, with the couplers' pull */
    double dqw[NW];
    int flipped[VTB_CAR_WHEELS];
    int rested[VTB_CAR_WHEELS]; /* at_rest: held or slid once in this solve */
};

/* What the lock passes of every car in a solve share */
struct solve_mode {
    int hold, at_rest;
};

WHEELS_INLINE void solve_begin(const vtb_integrator *it, const struct solve_mode *m,
                        struct vtbi_car *car, struct vtbi_car_step *cs, struct solve_car *sc)
{
    sc->car = car;
    sc->cs = cs;
    /* the history force, with the couplers' pull where the car has any */
    sc->H = car->vs.H;
    sc->gw = car->vs.gw;
    if (it->n_couplers > 0) {
        for (int i = 0; i < NB; ++i) cs->H_body[i] = sc->H[i];
        cs->H_body[DOF_XC] += cs->coupler_x;
        cs->H_body[DOF_THC] += cs->coupler_th;
        const double *rx = car->vp.Rt + DOF_XC * NW, *rth = car->vp.Rt + DOF_THC * NW;
        for (int a = 0; a < NW; ++a)
            cs->gw[a] = sc->gw[a] - rx[a] * cs->coupler_x - rth[a] * cs->coupler_th;
        sc->H = cs->H_body;
        sc->gw = cs->gw;
    }
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        cs->locked[k] = m->hold || (m->at_rest && car->vs.w[k].at_rest) ? WHEEL_HELD
                                                                       : car->vs.w[k].locked;
        sc->flipped[k] = sc->rested[k] = 0;
    }
}

/* The pass's first guess: from the last vehicle/track pass if there is
 * one, else from the constant-acceleration predictor; a wheel's vertical
 * DOF from Newmark's own increment (average acceleration), its
 * acceleration at the step's end changed by the change of its contact
 * load from the last step's to the one the rail is loaded with: the wheel
 * rings with the rail, so the constant-acceleration guess is ~3e-10 m
 * off, and the Newton then takes a second Jacobian */
WHEELS_INLINE void solve_guess(const vtb_integrator *it, struct solve_car *sc, int warm)
{
    const struct vtbi_car *car = sc->car;
    const struct rail_view *rv = &sc->cs->rv;
    const double dt = it->opt[VTB_OPT_DT];
    for (int a = 0; a < NW; ++a) {
        int g = NB + a;
        sc->dqw[a] = warm ? sc->cs->dq[g] : dt * car->vs.qd[g] + 0.5 * dt * dt * car->vs.qdd[g];
    }
    if (!warm)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const int g = DOF_ZW(k);
            const double a1 =
                car->vs.qdd[g] + (rv->P_guess[k] - car->vs.w[k].P) / car->vp.mass_diag[g];
            sc->dqw[g - NB] = dt * car->vs.qd[g] + 0.25 * dt * dt * (car->vs.qdd[g] + a1);
        }
}

/* After the pass's Newton: whether the lock pattern changed (another
 * pass is due) */
static int solve_pass_end(const vtb_integrator *it, const struct solve_mode *m,
                          struct solve_car *sc, int pass)
{
    const struct vtbi_car *car = sc->car;
    struct vtbi_car_step *cs = sc->cs;
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const double *torque = cs->torque, *dqw = sc->dqw;
    int *locked = cs->locked;
    const struct wheel_eval *e = cs->e;
    if (it->law != VTB_CONTACT_POLACH) return 0;
    if (m->hold) return release_sliding(it, car, sc->H, dqw, torque, locked, e, cs->dq, NULL);
    int changed = 0;
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        if (sc->flipped[k] || locked[k] == WHEEL_HELD) continue;
        int gp = DOF_PHI(k);
        double om =
            vtbi_newmark_velocity(&it->nm, dqw[3 * k + 1], car->vs.qd[gp], car->vs.qdd[gp]);
        if (!locked[k] && om < 0.0) {
            locked[k] = 1;
            sc->flipped[k] = changed = 1;
        } else if (locked[k] && Rw * e[k].F > torque[k]) {
            locked[k] = 0;
            sc->flipped[k] = changed = 1;
        }
    }
    /* the lock pattern holds: who came to rest, and whether a held wheel
     * slides (not on the last pass, whose solution is the step's) */
    const int settle = m->at_rest && !changed && pass < LOCK_PASSES - 1;
    if (settle)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            if (!sc->rested[k] && locked[k] != WHEEL_HELD &&
                wheel_at_rest(it, car, locked, k, dqw)) {
                locked[k] = WHEEL_HELD;
                sc->rested[k] = changed = 1;
            }
    if (settle && !changed) {
        /* a slid wheel stays sliding for the rest of this solve */
        changed = release_sliding(it, car, sc->H, dqw, torque, locked, e, cs->dq, sc->rested);
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            sc->flipped[k] |= sc->rested[k] && locked[k] == 1;
    }
    return changed;
}

/* The solve's end: the body DOFs; rigid contact, and a held wheel: the
 * creep force is what holds the wheel to its prescribed motion */
WHEELS_INLINE void solve_end(const vtb_integrator *it, struct solve_car *sc)
{
    struct vtbi_car_step *cs = sc->cs;
    back_substitute(sc->car, sc->H, sc->dqw, cs->locked, cs->e, cs->torque, cs->dq);
    for (int k = 0; k < VTB_CAR_WHEELS; ++k)
        if (it->law == VTB_CONTACT_RIGID || cs->locked[k] == WHEEL_HELD)
            cs->e[k].F = holding_force(sc->car, k, cs->dq);
}

/* Solve n = 1 or 2 cars for their rail views, their lock passes side by
 * side; the status as solving them in turn would give it (the first
 * car's failure ends the solve, the second's is reported if the first
 * solves) */
WHEELS_INLINE int solve_cars(vtb_integrator *it, int n, struct vtbi_car **car,
                      struct vtbi_car_step **cs, double t1, int warm)
{
    const int standing = it->run.standing && it->law == VTB_CONTACT_POLACH;
    struct solve_mode m;
    m.at_rest = standing && it->opt[VTB_OPT_STAND_HOLD_AT_REST] != 0.0;
    m.hold = standing && !m.at_rest;
    struct solve_car sc[2];
    int active[2] = {0, 0}, status[2] = {VTB_OK, VTB_OK};
    for (int c = 0; c < n; ++c) {
        solve_begin(it, &m, car[c], cs[c], &sc[c]);
        active[c] = 1;
    }
    for (int pass = 0; pass < LOCK_PASSES && (active[0] | active[1]); ++pass) {
        struct newton_car nc[2];
        int which[2], na = 0;
        for (int c = 0; c < n; ++c) {
            if (!active[c]) continue;
            solve_guess(it, &sc[c], warm && pass == 0);
            newton_begin(&nc[na], it, car[c], sc[c].gw, &cs[c]->rv, cs[c]->locked,
                         cs[c]->torque, t1, sc[c].dqw, cs[c]->e);
            which[na++] = c;
        }
        if (na == 2) newton_run(nc, 2);
        else if (na == 1) newton_run(nc, 1);
        for (int j = 0; j < na; ++j) {
            const int c = which[j];
            if (nc[j].status != VTB_OK) {
                if (c == 0) return nc[j].status;
                status[c] = nc[j].status;
                active[c] = 0;
            }
        }
        for (int c = 0; c < n; ++c)
            if (active[c]) active[c] = solve_pass_end(it, &m, &sc[c], pass);
    }
    for (int c = 0; c < n; ++c)
        if (status[c] == VTB_OK) solve_end(it, &sc[c]);
    return n == 2 ? status[1] : VTB_OK;
}

/* Solve a car for one rail view, with brake lock complementarity: a
 * rolling wheel whose spin would reverse locks; a locked wheel whose creep
 * torque exceeds the brake torque is released.  While the train stands
 * (VTB_OPT_STAND_TIME) every wheel is held instead (WHEEL_HELD: spin and
 * longitudinal speed zero) and its creep force is the holding force,
 * unless that exceeds mu0 P: then the wheel slides (spin locked, the
 * Polach law) for this step.  With VTB_OPT_STAND_HOLD_AT_REST a wheel is
 * held only from the step it has come to rest (wheel_at_rest; its
 * at_rest flag after that step), and until then solved as while braking.
 * Reads the iterate's rail view, torques and coupler pull from cs; writes
 * dq, e and locked there. */
int vtbi_solve_vehicle(vtb_integrator *it, struct vtbi_car *car, struct vtbi_car_step *cs,
                       double t1, int warm)
{
    return solve_cars(it, 1, &car, &cs, t1, warm);
}

int vtbi_solve_vehicle2(vtb_integrator *it, struct vtbi_car *car0, struct vtbi_car_step *cs0,
                        struct vtbi_car *car1, struct vtbi_car_step *cs1, double t1, int warm)
{
    struct vtbi_car *car[2] = {car0, car1};
    struct vtbi_car_step *cs[2] = {cs0, cs1};
    return solve_cars(it, 2, car, cs, t1, warm);
}

void vtbi_hertz_with_compliance(double kH, const double *gz, const double *D, double *P)
{
    double dP_dD[VTB_CAR_WHEELS], y[VTB_CAR_WHEELS];
    hertz_with_compliance(kH, gz, D, P, dP_dD, y, 0);
}
