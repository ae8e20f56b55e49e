/*
 * The track's Newmark sweeps over its DOFs (docs/MODEL.md section 5): the
 * history right-hand side a step starts from, and the update that ends it.
 *
 * The history of a step is a function of the track's state only (u, ud,
 * udd, with the run's constant Newmark constants, mass and support
 * damping).  The update of step n writes that state for step n + 1 and
 * holds it in registers, so, without Rayleigh damping and on a mesh of 3
 * free DOFs a node (no free ends), the same sweep computes step n + 1's
 * wm = a0 u + a2 ud + a3 udd + ar wc and c_sup wc (wc = a1 u + a4 ud +
 * a5 udd) per DOF, and one node-by-node pass then gives h = M wm +
 * c_sup wc into rhs_hist and into rhs, which the step's first right-hand
 * side then takes without a copy.  Every element is the same arithmetic
 * in the same order as vtbi_track_history's, so the results are bit for
 * bit the same.  ts.hist_ready says that rhs_hist is the history of the
 * present state and ts.rhs_is_hist that rhs holds it: whatever else
 * writes the state or rhs (init, reset, vtb_integrator_solve_static)
 * clears them, and a step whose history is not ready computes it from
 * the state (vtbi_track_history).
 */
#include <string.h>

#include "integrator_impl.h"
#include "pair.h"

void vtbi_track_history(vtb_integrator *it)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int n = fe->n_dof;
    const double ar = it->tp.track->p[VTB_TRACK_AR], br = it->tp.track->p[VTB_TRACK_BR];
    const double a0 = it->nm.a0, a1 = it->nm.a1, a2 = it->nm.a2, a3 = it->nm.a3,
                 a4 = it->nm.a4, a5 = it->nm.a5;
    const double *restrict u = it->ts.u, *restrict ud = it->ts.ud, *restrict udd = it->ts.udd;
    const double *restrict c_sup = fe->support_damping;
    double *restrict wm = it->ts.work1, *restrict wc = it->ts.work2, *restrict h = it->ts.rhs_hist;
    int i0 = 0;
#if VTB_HAVE_PAIR
    for (; i0 + 2 <= n; i0 += 2) {
        vtb_pair up = vtb_pair_load(u + i0), vp = vtb_pair_load(ud + i0),
                 ap = vtb_pair_load(udd + i0);
        vtb_pair c = a1 * up + a4 * vp + a5 * ap;
        vtb_pair_store(wc + i0, c);
        vtb_pair_store(wm + i0, a0 * up + a2 * vp + a3 * ap + ar * c);
    }
#endif
    for (int i = i0; i < n; ++i) {
        wc[i] = a1 * u[i] + a4 * ud[i] + a5 * udd[i];
        wm[i] = a0 * u[i] + a2 * ud[i] + a3 * udd[i] + ar * wc[i];
    }
    wm[n] = wc[n] = 0.0;
    vtb_fe_element_product(fe, 'm', wm, h);
    i0 = 0;
#if VTB_HAVE_PAIR
    for (; i0 + 2 <= n; i0 += 2)
        vtb_pair_store(h + i0, vtb_pair_load(h + i0) +
                                   vtb_pair_load(c_sup + i0) * vtb_pair_load(wc + i0));
#endif
    for (int i = i0; i < n; ++i) h[i] += c_sup[i] * wc[i];
    if (br != 0.0) { /* stiffness-proportional rail damping */
        double *restrict tmp = it->ts.rhs;
        vtb_fe_element_product(fe, 'k', wc, tmp);
        for (int i = 0; i < n; ++i) h[i] += br * tmp[i];
    }
    it->ts.hist_ready = 1;
}

/* What the update reads and writes, copied out of the integrator so that
 * its stores to the vectors are not taken to move the constants. */
struct sweep {
    struct vtbi_newmark nm;
    double ar;
    double *u, *ud, *udd, *wm, *cw;
    const double *un, *c_sup;
};

#if VTB_HAVE_PAIR
/* k x, or x itself when `unit` says that k is 1 (which the product gives
 * bit for bit: a3 and a4 of the default Newmark, beta 1/4, gamma 1/2).
 * `unit` also says that a5 is 0 (the default's too), and the pairs then
 * drop the terms a5 udd: y - 0 a and y + 0 a are y for every finite a
 * except the sign of an exact zero y (-0 - 0 a is +0 where a < 0, -0 +
 * 0 a is +0 where a >= 0); for a udd of inf or NaN they give NaN where y
 * stays as it is, but then udd_new (which takes - udd) is not finite
 * either. */
static inline vtb_pair scaled(double k, vtb_pair x, int unit) { return unit ? x : k * x; }

/* A running sum of the lanes of pairs, lane after lane: with SSE2 it
 * stays in the low lane of a register (addsd, unpckhpd, addsd a pair),
 * where GCC's own code for damp += x[0]; damp += x[1] copies it twice. */
#if defined(__SSE2__)
typedef __m128d lane_sum;
static inline lane_sum lane_sum_start(double s) { return _mm_set_sd(s); }
static inline lane_sum lane_sum_add(lane_sum acc, vtb_pair x)
{
    acc = _mm_add_sd(acc, (__m128d)x);
    return _mm_add_sd(acc, _mm_unpackhi_pd((__m128d)x, (__m128d)x));
}
static inline double lane_sum_value(lane_sum acc) { return _mm_cvtsd_f64(acc); }
#else
typedef double lane_sum;
static inline lane_sum lane_sum_start(double s) { return s; }
static inline lane_sum lane_sum_add(lane_sum acc, vtb_pair x) { return acc + x[0] + x[1]; }
static inline double lane_sum_value(lane_sum acc) { return acc; }
#endif

/* The Newmark update of DOFs i, i + 1 as a pair (update_sweep's), the
 * damping work added to sum. */
static inline lane_sum update_pair(const struct sweep *sw, int i, int history, int unit,
                                   lane_sum sum)
{
    const struct vtbi_newmark *nm = &sw->nm;
    double *restrict u = sw->u + i, *restrict ud = sw->ud + i, *restrict udd = sw->udd + i;
    const double *restrict un = sw->un + i, *restrict c_sup = sw->c_sup + i;
    vtb_pair x = vtb_pair_load(un), cs = vtb_pair_load(c_sup);
    vtb_pair d = x - vtb_pair_load(u);
    vtb_pair v = vtb_pair_load(ud), a = vtb_pair_load(udd);
    vtb_pair v_new = unit ? nm->a1 * d - v : nm->a1 * d - nm->a4 * v - nm->a5 * a;
    vtb_pair a_new = nm->a0 * d - nm->a2 * v - scaled(nm->a3, a, unit);
    vtb_pair work = cs * d * (0.5 * (v + v_new));
    sum = lane_sum_add(sum, work); /* in the scalar loop's order */
    vtb_pair_store(u, x);
    vtb_pair_store(ud, v_new);
    vtb_pair_store(udd, a_new);
    if (history) {
        vtb_pair c = unit ? nm->a1 * x + v_new : nm->a1 * x + nm->a4 * v_new + nm->a5 * a_new;
        vtb_pair_store(sw->wm + i,
                       nm->a0 * x + nm->a2 * v_new + scaled(nm->a3, a_new, unit) + sw->ar * c);
        vtb_pair_store(sw->cw + i, cs * c);
    }
    return sum;
}
#endif

/* The Newmark update of every DOF: u, ud, udd move on to u_new; returns
 * the supports' damping work c_sup d (ud + v_new) / 2 summed in DOF order.
 * With `history` the next step's wm and c_sup wc too, from the new state
 * held in registers, as vtbi_track_history computes them.  `unit`: a3 and
 * a4 are 1 and a5 is 0 (their products are skipped in the pairs). */
static inline double update_sweep(const struct sweep *sw, int n, int history, int unit)
{
    const struct vtbi_newmark *nm = &sw->nm;
    double *restrict u = sw->u, *restrict ud = sw->ud, *restrict udd = sw->udd;
    double *restrict wm = sw->wm, *restrict cw = sw->cw;
    const double *restrict un = sw->un, *restrict c_sup = sw->c_sup;
    const double ar = sw->ar;
    double damp = 0.0;
    int i0 = 0;
    (void)unit; /* the pairs' only */
#if VTB_HAVE_PAIR
    lane_sum sum = lane_sum_start(damp);
    for (; i0 + 4 <= n; i0 += 4) { /* two pairs a pass: half the loop's counting */
        sum = update_pair(sw, i0, history, unit, sum);
        sum = update_pair(sw, i0 + 2, history, unit, sum);
    }
    if (i0 + 2 <= n) {
        sum = update_pair(sw, i0, history, unit, sum);
        i0 += 2;
    }
    damp = lane_sum_value(sum);
#endif
    for (int i = i0; i < n; ++i) {
        double d = un[i] - u[i];
        double v_new = vtbi_newmark_velocity(nm, d, ud[i], udd[i]);
        udd[i] = vtbi_newmark_acceleration(nm, d, ud[i], udd[i]);
        damp += c_sup[i] * d * (0.5 * (ud[i] + v_new));
        u[i] = un[i];
        ud[i] = v_new;
        if (history) {
            double c = nm->a1 * u[i] + nm->a4 * ud[i] + nm->a5 * udd[i];
            wm[i] = nm->a0 * u[i] + nm->a2 * ud[i] + nm->a3 * udd[i] + ar * c;
            cw[i] = c_sup[i] * c;
        }
    }
    return damp;
}

double vtbi_track_update(vtb_integrator *it)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const struct sweep sw = {it->nm,       it->tp.track->p[VTB_TRACK_AR],
                             it->ts.u,     it->ts.ud,
                             it->ts.udd,   it->ts.work1,
                             it->ts.work2, it->ts.u_new,
                             fe->support_damping};
    if (fe->free_ends) { /* the mass product goes by CSR rows: as before */
        it->ts.hist_ready = it->ts.rhs_is_hist = 0;
        return update_sweep(&sw, fe->n_dof, 0, 0);
    }
    const int unit = sw.nm.a3 == 1.0 && sw.nm.a4 == 1.0 && sw.nm.a5 == 0.0;
    double damp = unit ? update_sweep(&sw, fe->n_dof, 1, 1) : update_sweep(&sw, fe->n_dof, 1, 0);
    vtb_fe_mass_product_add(fe, sw.wm, sw.cw, it->ts.rhs_hist, it->ts.rhs);
    it->ts.hist_ready = it->ts.rhs_is_hist = 1;
    return damp;
}
