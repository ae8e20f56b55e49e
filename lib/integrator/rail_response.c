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

int vtb_integrator_get_support_slipped_range(const vtb_integrator *it, int first, int n,
                                             int *slipped, int *count)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_rail_range(it, first, n, it->tp.n_support, "supports");
    if (s != VTB_OK) return s;
    const struct vtbi_rail *rl = &it->rl;
    int c = 0;
    for (int k = 0; k < n; ++k) {
        int l = rl->law_of_support[(first + k) % it->tp.n_support];
        int has = l >= 0 && rl->slipped[l];
        c += has;
        if (slipped != NULL) slipped[k] = has;
    }
    if (count != NULL) *count = c;
    return VTB_OK;
}

/* ---- the envelope (taken in rail_law.c) ------------------------------------ */

int vtb_integrator_reset_envelope(vtb_integrator *it)
{
    if (it == NULL) return VTB_E_NULL;
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (!it->tp.has_track) return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no rail");
    it->rl.envelope_on = 1;
    vtbi_rail_envelope_start(it);
    return VTB_OK;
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
    /* rhs is used here, and u, ud, udd change below: the next step's
     * history is to be computed again (track_newmark.c) */
    it->ts.hist_ready = it->ts.rhs_is_hist = 0;
    memset(rhs, 0, bytes);
    /* the wheels' present contact forces where they are */
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        struct vtb_rail_point pts[VTB_CAR_WHEELS];
        double P[VTB_CAR_WHEELS], F[VTB_CAR_WHEELS];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            pts[k] = *car->vs.w[k].point;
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
    vtbi_rail_take_falls(it); /* a fall of force in statics is only a new state */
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
    rl->lumped_old = rl->lumped;
    it->en.plastic += work;
    it->en.initial_total += vtbi_energy_residual(it) - before;
    it->ts.base_dirty = 1;
    vtbi_rail_envelope_update(it);
    it->err[0] = '\0';
    return VTB_OK;
}
