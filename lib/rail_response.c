/*
 * What a host reads of the rail (docs/track-bridge.md): the axial force
 * and stress at the nodes, the supports' relative displacement, plastic
 * slip and loaded flag, their running envelope, and the static solve of
 * the track.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"

/* ---- reading ---------------------------------------------------------------- */

/* The state read: the iterate inside the iteration callback, else the
 * last completed step. */
static const double *state_u(const vtb_integrator *it)
{
    return it->in_iteration ? it->ts.u_new : it->ts.u;
}

/* Axial force of element e of displacement u. */
static double element_force(const vtb_integrator *it, const double *u, int e)
{
    const struct vtb_fe *fe = &it->tp.fe;
    int a = fe->node_dof[3 * e + 2], b = fe->node_dof[3 * ((e + 1) % fe->n_nodes) + 2];
    double ua = a >= 0 ? u[a] : 0.0, ub = b >= 0 ? u[b] : 0.0;
    return fe->EA * ((ub - ua) / fe->l - it->tp.track->p[VTB_TRACK_ALPHA] * it->rl.dT[e]);
}

/* Axial force at node i: the mean of its elements'. */
static double node_force(const vtb_integrator *it, const double *u, int i)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int ne = fe->n_elements;
    if (!fe->periodic && i == 0) return element_force(it, u, 0);
    if (!fe->periodic && i == fe->n_nodes - 1) return element_force(it, u, ne - 1);
    int left = i == 0 ? ne - 1 : i - 1;
    return 0.5 * (element_force(it, u, left) + element_force(it, u, i));
}

/* Prepared, a flexible track, and nodes (or supports) first..first+n-1. */
static int check_rail_range(const vtb_integrator *it, int first, int n, int count,
                            const char *what)
{
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (!it->tp.has_track)
        return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no rail %s", what);
    if (n < 0 || n > count || first < 0 || first >= count ||
        (!it->tp.fe.periodic && (long long)first + n > count))
        return vtb_fail(it->err, VTB_E_RANGE, "rail %s %d..%lld are outside 0..%d", what, first,
                        (long long)first + n - 1, count - 1);
    return VTB_OK;
}

int vtb_integrator_rail_node_count(const vtb_integrator *it, int *n)
{
    if (it == NULL) return VTB_E_NULL;
    if (n == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_rail_node_count: n is NULL");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    *n = it->tp.has_track ? it->tp.fe.n_nodes : 0;
    return VTB_OK;
}

int vtb_integrator_get_rail_range(const vtb_integrator *it, int first, int n, double *x,
                                  double *N, double *stress)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_rail_range(it, first, n, it->tp.has_track ? it->tp.fe.n_nodes : 0, "nodes");
    if (s != VTB_OK) return s;
    const struct vtb_fe *fe = &it->tp.fe;
    const double *u = state_u(it);
    for (int k = 0; k < n; ++k) {
        int i = (first + k) % fe->n_nodes;
        if (x != NULL) x[k] = i * fe->l;
        if (N != NULL || stress != NULL) {
            double f = node_force(it, u, i);
            if (!vtb_finite(f))
                return vtb_fail(it->err, VTB_E_NUMERIC, "rail force at node %d is not finite", i);
            if (N != NULL) N[k] = f;
            if (stress != NULL) stress[k] = f / it->rl.A;
        }
    }
    return VTB_OK;
}

/* Relative displacement of support j in the state read. */
static double support_urel(const vtb_integrator *it, const double *u, int j)
{
    int rx = it->tp.fe.node_dof[3 * it->tp.support_node[j] + 2];
    return u[rx] - (it->in_iteration ? it->rl.base_x[j] : it->rl.base_x_old[j]);
}

int vtb_integrator_get_support_slip_range(const vtb_integrator *it, int first, int n,
                                          double *u_rel, double *u_plastic, int *loaded)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_rail_range(it, first, n, it->tp.n_support, "supports");
    if (s != VTB_OK) return s;
    const double *u = state_u(it);
    const struct vtbi_rail *rl = &it->rl;
    for (int k = 0; k < n; ++k) {
        int j = (first + k) % it->tp.n_support;
        int l = rl->law_of_support[j];
        if (u_rel != NULL) u_rel[k] = support_urel(it, u, j);
        if (u_plastic != NULL) {
            /* inside an iteration: the slip the iterate's force implies */
            double up = 0.0;
            if (l >= 0) {
                up = rl->up[l];
                if (it->in_iteration) {
                    double k_now = rl->loaded[l] ? rl->ke_l[l] : rl->ke_u[l];
                    double urel = support_urel(it, u, j);
                    double f = rl->k_fac * urel - rl->g[l];
                    up = urel - f / k_now;
                }
            }
            u_plastic[k] = up;
        }
        if (loaded != NULL) loaded[k] = l >= 0 ? rl->loaded[l] : 0;
    }
    return VTB_OK;
}

/* ---- the envelope ----------------------------------------------------------- */

static void envelope_take(vtb_integrator *it, int restart)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const double *restrict u = it->ts.u; /* u[n_dof] is the fixed DOFs' 0 */
    const int *restrict ed = fe->element_dof;
    const double *restrict th = rl->th_el;
    double *restrict Ne = rl->Ne, *restrict smax = rl->smax, *restrict smin = rl->smin;
    const double c = fe->EA / fe->l, half_inv_a = 0.5 / rl->A;
    const int ne = fe->n_elements, nn = fe->n_nodes;
    if (fe->free_ends) {
        for (int e = 0; e < ne; ++e) Ne[e] = c * (u[ed[6 * e + 5]] - u[ed[6 * e + 2]]) - th[e];
    } else {
        /* 3 free DOFs a node: node i's axial DOF is 3 (i - first) + 2, the
         * long track's end nodes fixed */
        const int first = fe->periodic ? 0 : 1, e0 = first, e1 = fe->periodic ? ne - 1 : ne - 2;
        const double *restrict ux = u + 2 - 3 * first;
        for (int e = e0; e < e1; ++e) Ne[e] = c * (ux[3 * e + 3] - ux[3 * e]) - th[e];
        for (int e = 0; e < e0; ++e) Ne[e] = c * (u[ed[6 * e + 5]] - u[ed[6 * e + 2]]) - th[e];
        for (int e = e1; e < ne; ++e) Ne[e] = c * (u[ed[6 * e + 5]] - u[ed[6 * e + 2]]) - th[e];
    }
    /* node i between elements i - 1 and i (the long track's ends: one) */
    const double first_left = fe->periodic ? Ne[ne - 1] : Ne[0];
    const double s0 = (first_left + Ne[0]) * half_inv_a,
                 s_last = (Ne[ne - 1] + (fe->periodic ? Ne[0] : Ne[ne - 1])) * half_inv_a;
    if (restart) {
        smax[0] = smin[0] = s0;
        for (int i = 1; i < ne; ++i) smax[i] = smin[i] = (Ne[i - 1] + Ne[i]) * half_inv_a;
        if (!fe->periodic) smax[nn - 1] = smin[nn - 1] = s_last;
    } else {
        smax[0] = fmax(smax[0], s0);
        smin[0] = fmin(smin[0], s0);
        for (int i = 1; i < ne; ++i) {
            double sg = (Ne[i - 1] + Ne[i]) * half_inv_a;
            smax[i] = sg > smax[i] ? sg : smax[i];
            smin[i] = sg < smin[i] ? sg : smin[i];
        }
        if (!fe->periodic) {
            smax[nn - 1] = fmax(smax[nn - 1], s_last);
            smin[nn - 1] = fmin(smin[nn - 1], s_last);
        }
    }
    const int *restrict sd = rl->sup_dof;
    const double *restrict bx = rl->base_x_old;
    double *restrict um = rl->urel_max;
    for (int j = 0; j < it->tp.n_support; ++j) {
        double a = fabs(u[sd[j]] - bx[j]);
        um[j] = restart || a > um[j] ? a : um[j];
    }
}

void vtbi_rail_envelope_update(vtb_integrator *it)
{
    if (it->rl.envelope_on && it->tp.has_track) envelope_take(it, 0);
}

int vtb_integrator_reset_envelope(vtb_integrator *it)
{
    if (it == NULL) return VTB_E_NULL;
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (!it->tp.has_track) return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no rail");
    it->rl.envelope_on = 1;
    envelope_take(it, 1);
    return VTB_OK;
}

/* Init's start of the envelope. */
void vtbi_rail_envelope_start(vtb_integrator *it)
{
    if (it->tp.has_track) envelope_take(it, 1);
}

int vtb_integrator_get_rail_envelope(const vtb_integrator *it, int first, int n,
                                     double *stress_max, double *stress_min)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_rail_range(it, first, n, it->tp.has_track ? it->tp.fe.n_nodes : 0, "nodes");
    if (s != VTB_OK) return s;
    for (int k = 0; k < n; ++k) {
        int i = (first + k) % it->tp.fe.n_nodes;
        if (stress_max != NULL) stress_max[k] = it->rl.smax[i];
        if (stress_min != NULL) stress_min[k] = it->rl.smin[i];
    }
    return VTB_OK;
}

int vtb_integrator_get_support_envelope(const vtb_integrator *it, int first, int n,
                                        double *u_rel_max)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_rail_range(it, first, n, it->tp.n_support, "supports");
    if (s != VTB_OK) return s;
    if (u_rel_max != NULL)
        for (int k = 0; k < n; ++k) u_rel_max[k] = it->rl.urel_max[(first + k) % it->tp.n_support];
    return VTB_OK;
}

/* ---- the static solve ---------------------------------------------------------- */

int vtb_integrator_solve_static(vtb_integrator *it)
{
    if (it == NULL) return VTB_E_NULL;
    if (it->in_callback || it->in_iteration)
        return vtb_fail(it->err, VTB_E_STATE, "solve_static is not allowed inside a callback");
    if (it->failed)
        return vtb_fail(it->err, VTB_E_STATE, "the integrator failed earlier (%.180s); reset it",
                        it->fail_msg);
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (!it->tp.has_track) return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no rail");
    struct vtbi_rail *rl = &it->rl;
    if (rl->static_solver == NULL) {
        s = vtbi_factor_track(it, 0, &rl->static_solver);
        if (s != VTB_OK) return s;
    }
    const struct vtb_fe *fe = &it->tp.fe;
    const size_t bytes = (size_t)fe->n_dof * sizeof(double);
    double *rhs = it->ts.rhs, *un = it->ts.u_new;
    memset(rhs, 0, bytes);
    /* the wheels' present contact forces where they are */
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        struct vtb_rail_point pts[VTB_CAR_WHEELS];
        double P[VTB_CAR_WHEELS], F[VTB_CAR_WHEELS];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            pts[k] = car->vs.w[k].point;
            P[k] = car->vs.w[k].P;
            F[k] = car->vs.w[k].F;
        }
        vtbi_add_wheel_loads(pts, P, F, rhs);
    }
    /* the bases where the host put them */
    const double kz = it->tp.track->p[VTB_TRACK_KZ1];
    for (int j = 0; j < it->tp.n_support; ++j) {
        int node = it->tp.support_node[j];
        rhs[fe->node_dof[3 * node]] += kz * rl->base_z[j];
        rhs[fe->node_dof[3 * node + 2]] += rl->k_fac * rl->base_x[j];
    }
    vtbi_rail_add_thermal(it, rhs);
    vtbi_rail_loads_at(it, it->run.t, 1); /* full value */
    vtbi_rail_update_loaded(it, it->run.t, 1);
    vtbi_rail_add_loads(it, rhs);
    s = vtb_spd_solve(rl->static_solver, rhs, un);
    if (s != VTB_OK) return vtb_fail(it->err, VTB_E_SOLVER, "static track solve failed");
    double before = vtbi_energy_residual(it), work = 0.0;
    if (rl->n_law > 0) {
        s = vtbi_rail_static_axial(it, rhs, un, &work);
        if (s != VTB_OK) {
            it->failed = 1;
            memcpy(it->fail_msg, it->err, sizeof it->fail_msg);
            return s;
        }
    }
    rl->n_jump = 0; /* a fall of force in statics is only a new state */
    memcpy(it->ts.u, un, bytes);
    memset(it->ts.ud, 0, bytes);
    memset(it->ts.udd, 0, bytes);
    /* the state now uses the bases as they are */
    memcpy(it->ts.base_force_old, it->ts.base_force, bytes);
    it->ts.base_lo_old = it->ts.base_lo;
    it->ts.base_hi_old = it->ts.base_hi;
    it->ts.base_active_old = it->ts.base_active;
    memcpy(rl->base_x_old, rl->base_x, (size_t)it->tp.n_support * sizeof(double));
    /* the loads' work of the jump is not integrated: the account starts
     * again from here, with the slip's dissipation counted */
    memcpy(rl->rl_f_old, rl->rl_f, bytes);
    rl->rl_lo_old = rl->rl_lo;
    rl->rl_hi_old = rl->rl_hi;
    it->en.plastic += work;
    it->en.initial_total += vtbi_energy_residual(it) - before;
    it->ts.base_dirty = 1;
    vtbi_rail_envelope_update(it);
    it->err[0] = '\0';
    return VTB_OK;
}
