/*
 * The supports' longitudinal resistance laws in a run (docs/MODEL.md
 * section 11, rail_law.h for the method): each support's memory, the
 * loaded/unloaded switch, the law iteration of a step, its commit and
 * energy, the rail temperature's forces, and the static axial
 * equilibrium under the true laws.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"
#include "pair.h"

/* ---- preparing ------------------------------------------------------------ */

static void *zalloc(size_t n, size_t size) { return calloc(n > 0 ? n : 1, size); }

/* The support index of a node, or -1. */
static int support_of_node(const vtb_integrator *it, int node)
{
    const struct vtb_fe *fe = &it->tp.fe;
    if (node % fe->per_span != 0) return -1;
    int j = node / fe->per_span - (fe->periodic ? 0 : 1);
    if (j < 0 || j >= it->tp.n_support || it->tp.support_node[j] != node) return -1;
    return j;
}

int vtbi_support_of_dof(const vtb_integrator *it, int r)
{
    return support_of_node(it, it->tp.dof_node[r]);
}

void vtbi_rail_support_span(const vtb_integrator *it, int lo, int hi, int *j0, int *j1)
{
    *j0 = vtbi_support_of_dof(it, lo);
    *j1 = vtbi_support_of_dof(it, hi);
    if (*j0 < 0 || *j1 < 0 || *j0 > *j1) { /* not expected: all of them */
        *j0 = 0;
        *j1 = it->tp.n_support - 1;
    }
}

void vtbi_rail_clear_base(vtb_integrator *it, int lo, int hi)
{
    int j0, j1;
    vtbi_rail_support_span(it, lo, hi, &j0, &j1);
    size_t bytes = (size_t)(j1 - j0 + 1) * sizeof(double);
    memset(it->rl.base_x + j0, 0, bytes);
    memset(it->rl.base_z + j0, 0, bytes);
}

/* The thermal forces EA alpha dT at the element ends as a sparse list. */
static int prepare_thermal(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const vtb_track *t = it->tp.track;
    const double alpha = t->p[VTB_TRACK_ALPHA], dT0 = t->p[VTB_TRACK_RAIL_TEMPERATURE_CHANGE];
    rl->dT = zalloc((size_t)fe->n_elements, sizeof(double));
    rl->th_el = zalloc((size_t)fe->n_elements, sizeof(double));
    rl->Ne = zalloc((size_t)fe->n_elements, sizeof(double));
    double *f = zalloc((size_t)fe->n_dof + 1, sizeof(double));
    if (rl->dT == NULL || rl->th_el == NULL || rl->Ne == NULL || f == NULL) {
        free(f);
        return vtb_fail(it->err, VTB_E_NOMEM, "rail temperature: out of memory");
    }
    rl->uniform_dT = 1;
    rl->th_energy = 0.0;
    for (int e = 0; e < fe->n_elements; ++e) {
        double dT = vtb_track_dT_at(&t->zones, dT0, (e + 0.5) * fe->l);
        rl->dT[e] = dT;
        if (dT != rl->dT[0]) rl->uniform_dT = 0;
        double F = fe->EA * alpha * dT;
        rl->th_el[e] = F;
        rl->th_energy += 0.5 * F * alpha * dT * fe->l;
        int a = fe->node_dof[3 * e + 2], b = fe->node_dof[3 * ((e + 1) % fe->n_nodes) + 2];
        if (a >= 0) f[a] -= F;
        if (b >= 0) f[b] += F;
    }
    int n = 0;
    for (int r = 0; r < fe->n_dof; ++r) n += f[r] != 0.0;
    rl->th_dof = zalloc((size_t)n, sizeof(int));
    rl->th_f = zalloc((size_t)n, sizeof(double));
    if (rl->th_dof == NULL || rl->th_f == NULL) {
        free(f);
        return vtb_fail(it->err, VTB_E_NOMEM, "rail temperature: out of memory");
    }
    rl->n_th = 0;
    for (int r = 0; r < fe->n_dof; ++r)
        if (f[r] != 0.0) {
            rl->th_dof[rl->n_th] = r;
            rl->th_f[rl->n_th++] = f[r];
        }
    free(f);
    return VTB_OK;
}

/* The axial DOFs in node order, for the static Newton. */
static int prepare_axial(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    rl->ax_dof = zalloc((size_t)fe->n_nodes, sizeof(int));
    if (rl->ax_dof == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    rl->n_ax = 0;
    for (int i = 0; i < fe->n_nodes; ++i)
        if (fe->node_dof[3 * i + 2] >= 0) rl->ax_dof[rl->n_ax++] = fe->node_dof[3 * i + 2];
    rl->ax_cyclic = fe->periodic;
    rl->ax_work = zalloc(12 * (size_t)rl->n_ax, sizeof(double));
    rl->ax_d = zalloc((size_t)fe->n_dof + 1, sizeof(double));
    if (rl->ax_work == NULL || rl->ax_d == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    /* the axial band: one block of the factor holding the axial DOFs and
     * nothing else (the track matrix couples them with no bending DOF) */
    int rows = 0;
    rl->ax_block = rl->n_ax > 0 ? vtb_spd_block_of(it->tp.solver, rl->ax_dof[0], &rows) : -1;
    if (rows != rl->n_ax) rl->ax_block = -1;
    if (rl->ax_block >= 0) {
        const int *br = vtb_spd_block_rows(it->tp.solver, rl->ax_block);
        for (int i = 0; i < rows; ++i)
            if (it->tp.dof_type[br[i]] != 2) rl->ax_block = -1;
    }
    rl->ax_reach = -1;
    if (rl->ax_block >= 0) {
        /* each law support's row in the band, and how far a response
         * reaches there: its sweeps shrink it by the decay each row */
        const int *br = vtb_spd_block_rows(it->tp.solver, rl->ax_block);
        int *row_of = zalloc((size_t)fe->n_dof, sizeof(int));
        if (row_of == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
        for (int i = 0; i < rows; ++i) row_of[br[i]] = i;
        for (int l = 0; l < rl->n_law; ++l) rl->law_row[l] = row_of[rl->law_dof[l]];
        free(row_of);
        const double decay = vtb_spd_block_decay(it->tp.solver, rl->ax_block);
        if (decay < 0.99) rl->ax_reach = decay > 0.0 ? (int)ceil(log(1e-17) / log(decay)) : 1;
    }
    return VTB_OK;
}

int vtbi_rail_prepare(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    const vtb_track *t = it->tp.track;
    const struct vtb_fe *fe = &it->tp.fe;
    const int ns = it->tp.n_support;
    rl->k_fac = vtb_track_factor_kx(t);
    rl->EA = fe->EA;
    rl->A = t->p[VTB_TRACK_A];
    rl->support_x = zalloc((size_t)ns, sizeof(double));
    rl->base_x = zalloc((size_t)ns, sizeof(double));
    rl->base_z = zalloc((size_t)ns, sizeof(double));
    rl->base_x_old = zalloc((size_t)ns, sizeof(double));
    rl->law_of_support = zalloc((size_t)ns, sizeof(int));
    if (rl->support_x == NULL || rl->base_x == NULL || rl->base_z == NULL ||
        rl->base_x_old == NULL || rl->law_of_support == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    /* which supports carry a law other than the factor's */
    int n_law = 0;
    for (int j = 0; j < ns; ++j) {
        rl->support_x[j] = it->tp.support_node[j] * fe->l;
        const struct vtb_resistance *r = vtb_track_law_at(&t->zones, rl->support_x[j]);
        int differs = r->law == VTB_RESISTANCE_BILINEAR || t->p[VTB_TRACK_KX1] != rl->k_fac;
        rl->law_of_support[j] = differs ? n_law++ : -1;
    }
    rl->n_law = n_law;
    size_t nl = (size_t)n_law;
    rl->law_support = zalloc(nl, sizeof(int));
    rl->law_dof = zalloc(nl, sizeof(int));
    rl->law_local = zalloc(nl, sizeof(int));
    rl->law_row = zalloc(nl, sizeof(int));
    double **arrs[] = {&rl->ke_u, &rl->ke_l, &rl->fm_u,  &rl->fm_l,  &rl->up, &rl->kc,
                       &rl->fmc,  &rl->ikc,  &rl->g,     &rl->g_old, &rl->b_old,
                       &rl->g_older, &rl->dg};
    for (size_t a = 0; a < sizeof arrs / sizeof arrs[0]; ++a) {
        *arrs[a] = zalloc(nl, sizeof(double));
        if (*arrs[a] == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    }
    rl->loaded = zalloc(nl, 1);
    rl->slip = zalloc(nl, 1);
    rl->slipped = zalloc(nl, 1);
    rl->changed = zalloc(nl, sizeof(int));
    rl->jump_law = zalloc(nl, sizeof(int));
    rl->jump_df = zalloc(nl, sizeof(double));
    rl->undo_law = zalloc(nl, sizeof(int));
    rl->undo_up = zalloc(nl, sizeof(double));
    rl->undo_g = zalloc(nl, sizeof(double));
    if (rl->law_support == NULL || rl->law_dof == NULL || rl->law_local == NULL ||
        rl->law_row == NULL ||
        rl->loaded == NULL || rl->slip == NULL || rl->slipped == NULL || rl->jump_law == NULL ||
        rl->jump_df == NULL || rl->changed == NULL || rl->undo_law == NULL ||
        rl->undo_up == NULL || rl->undo_g == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    rl->any_loaded_law = 0;
    const double spacing = t->p[VTB_TRACK_SPACING];
    for (int j = 0; j < ns; ++j) {
        int l = rl->law_of_support[j];
        if (l < 0) continue;
        const struct vtb_resistance *r = vtb_track_law_at(&t->zones, rl->support_x[j]);
        int node = it->tp.support_node[j];
        rl->law_support[l] = j;
        rl->law_dof[l] = fe->node_dof[3 * node + 2];
        rl->law_local[l] = vtbi_axial_load_local(it, node);
        if (r->law == VTB_RESISTANCE_BILINEAR) {
            rl->fm_u[l] = 0.5 * r->unloaded * spacing;
            rl->fm_l[l] = 0.5 * r->loaded * spacing;
            rl->ke_u[l] = rl->fm_u[l] / r->u0;
            rl->ke_l[l] = rl->fm_l[l] / r->u0;
            if (r->loaded != r->unloaded) rl->any_loaded_law = 1;
        } else {
            rl->ke_u[l] = rl->ke_l[l] = t->p[VTB_TRACK_KX1];
            rl->fm_u[l] = rl->fm_l[l] = DBL_MAX;
        }
        rl->kc[l] = rl->ke_u[l];
        rl->fmc[l] = rl->fm_u[l];
        rl->ikc[l] = 1.0 / rl->kc[l];
    }
    rl->sup_dof = zalloc((size_t)ns, sizeof(int));
    if (rl->sup_dof == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    for (int j = 0; j < ns; ++j) rl->sup_dof[j] = fe->node_dof[3 * it->tp.support_node[j] + 2];
    rl->sup_stride = 0;
    if (ns > 1) {
        int stride = rl->sup_dof[1] - rl->sup_dof[0], uniform = stride > 0;
        for (int j = 0; j < ns && uniform; ++j)
            uniform = rl->sup_dof[j] == rl->sup_dof[0] + j * stride;
        if (uniform) rl->sup_stride = stride;
    }
    rl->law_stride = 0;
    if (n_law == ns && ns > 1) {
        int stride = rl->law_dof[1] - rl->law_dof[0], uniform = stride > 0;
        for (int l = 0; l < n_law && uniform; ++l)
            uniform = rl->law_support[l] == l && rl->law_dof[l] == rl->law_dof[0] + l * stride;
        if (uniform) rl->law_stride = stride;
    }
    int s = prepare_thermal(it);
    if (s == VTB_OK) s = prepare_axial(it);
    if (s != VTB_OK) return s;
    rl->rl_f = zalloc((size_t)fe->n_dof + 1, sizeof(double));
    rl->rl_f_old = zalloc((size_t)fe->n_dof + 1, sizeof(double));
    rl->smax = zalloc((size_t)fe->n_nodes, sizeof(double));
    rl->smin = zalloc((size_t)fe->n_nodes, sizeof(double));
    rl->urel_max = zalloc((size_t)ns, sizeof(double));
    if (rl->rl_f == NULL || rl->rl_f_old == NULL || rl->smax == NULL || rl->smin == NULL ||
        rl->urel_max == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    rl->rl_lo = rl->rl_lo_old = fe->n_dof;
    rl->rl_hi = rl->rl_hi_old = -1;
    rl->active = n_law > 0 || rl->n_th > 0 || t->p[VTB_TRACK_RAIL_TEMPERATURE_CHANGE] != 0.0 ||
                 vtb_track_zones_in_use(&t->zones, t->p[VTB_TRACK_RAIL_TEMPERATURE_CHANGE]) ||
                 it->n_loads > 0 || it->n_cars == 0 || t->p[VTB_TRACK_FREE_ENDS] != 0.0;
    rl->envelope_on = rl->active;
    return VTB_OK;
}

void vtbi_rail_release(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    void *ptrs[] = {rl->support_x, rl->base_x,  rl->base_z, rl->base_x_old, rl->law_of_support,
                    rl->law_support, rl->law_dof, rl->law_local, rl->ke_u,    rl->ke_l, rl->th_el, rl->Ne,
                    rl->fm_u,      rl->fm_l,    rl->up,     rl->kc,         rl->g,
                    rl->fmc,       rl->ikc,     rl->slip,   rl->slipped,    rl->jump_law,
                    rl->jump_df,
                    rl->g_old,     rl->b_old,   rl->loaded, rl->dT,         rl->th_dof,
                    rl->g_older,   rl->dg,      rl->changed, rl->sup_dof,
                    rl->th_f,      rl->rl_f,    rl->rl_f_old, rl->smax,     rl->smin,
                    rl->urel_max,  rl->ax_dof,  rl->ax_work, rl->ax_d, rl->law_row, rl->undo_law, rl->undo_up,
                    rl->undo_g};
    for (size_t a = 0; a < sizeof ptrs / sizeof ptrs[0]; ++a) free(ptrs[a]);
    vtb_spd_free(rl->static_solver);
    memset(rl, 0, sizeof *rl);
}

/* ---- right-hand sides --------------------------------------------------- */

void vtbi_rail_add_thermal(const vtb_integrator *it, double *rhs)
{
    const struct vtbi_rail *rl = &it->rl;
    for (int k = 0; k < rl->n_th; ++k) rhs[rl->th_dof[k]] += rl->th_f[k];
}

void vtbi_rail_add_loads(const vtb_integrator *it, double *rhs)
{
    const struct vtbi_rail *rl = &it->rl;
    for (int r = rl->rl_lo; r <= rl->rl_hi; ++r) rhs[r] += rl->rl_f[r];
}

void vtbi_rail_add_corrections(const vtb_integrator *it, double *rhs)
{
    const struct vtbi_rail *rl = &it->rl;
    const double *restrict g = rl->g;
    if (rl->law_stride > 0) {
        double *restrict r = rhs + rl->law_dof[0];
        const size_t st = (size_t)rl->law_stride;
        int l = 0;
#if VTB_HAVE_PAIR
        for (; l + 1 < rl->n_law; l += 2) { /* two at a time, each the same sum */
            double *p = r + (size_t)l * st;
            vtb_pair s = (vtb_pair){p[0], p[st]} + vtb_pair_load(g + l);
            p[0] = s[0];
            p[st] = s[1];
        }
#endif
        for (; l < rl->n_law; ++l) r[l * st] += g[l];
        return;
    }
    for (int l = 0; l < rl->n_law; ++l) rhs[rl->law_dof[l]] += g[l];
}

/* ---- the law -------------------------------------------------------------- */

static inline double clip(double f, double fm)
{
    return f > fm ? fm : (f < -fm ? -fm : f);
}

/* Stiffness and limit of law support l as it is now. */
static inline void law_now(const struct vtbi_rail *rl, int l, double *k, double *fm)
{
    *k = rl->kc[l];
    *fm = rl->fmc[l];
}

/* The elastic force of law support l in the committed state: the plastic
 * slip is kept so that this is the law's force (clip only guards
 * round-off). */
static inline double committed_force(const vtb_integrator *it, int l)
{
    const struct vtbi_rail *rl = &it->rl;
    return clip(rl->kc[l] * (it->ts.u[rl->law_dof[l]] - rl->b_old[l] - rl->up[l]), rl->fmc[l]);
}

/* The return mapping of law support l at the relative displacement urel
 * from its committed slip, as loaded now: the law's force into *f and the
 * slip into *up.  The slip moves only where the elastic trial lies beyond
 * the limit (returns 1: the support slips); an elastic support keeps its
 * slip exactly. */
static inline int return_map(const struct vtbi_rail *rl, int l, double urel, double *f,
                             double *up)
{
    const double fm = rl->fmc[l], ft = rl->kc[l] * (urel - rl->up[l]);
    if (ft > fm || ft < -fm) {
        *f = ft > fm ? fm : -fm;
        *up = urel - *f * rl->ikc[l];
        return 1;
    }
    *f = ft;
    *up = rl->up[l];
    return 0;
}

/* Whether position s lies in [a, b] (on the ring, in an image of it). */
static int in_range(const struct vtb_fe *fe, double s, double a, double b)
{
    if (!fe->periodic) return s >= a && s <= b;
    if (b - a >= fe->length) return 1;
    double d = fmod(s - a, fe->length);
    if (d < 0.0) d += fe->length;
    return d <= b - a;
}

/* Law support l's stiffness and limit for its loaded flag. */
static void set_law(struct vtbi_rail *rl, int l)
{
    const int now = rl->loaded[l];
    rl->kc[l] = now ? rl->ke_l[l] : rl->ke_u[l];
    rl->fmc[l] = now ? rl->fm_l[l] : rl->fm_u[l];
    rl->ikc[l] = 1.0 / rl->kc[l];
}

/* Law support l's loaded flag for the ranges, and the switch when it
 * changes: the force stays, or falls to the new limit (the support
 * slips); the elastic energy the switch releases counts as plastic work.
 * fresh (init): the rail has no history, the support takes the law as
 * loaded now with its slip (0) as it is. */
static void update_loaded(vtb_integrator *it, int l, int n_ranges, const double *lo,
                          const double *hi, int fresh)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    double s = rl->support_x[rl->law_support[l]];
    int now = 0;
    for (int q = 0; q < n_ranges && !now; ++q) now = in_range(fe, s, lo[q], hi[q]);
    if (now == rl->loaded[l]) return;
    if (fresh) {
        rl->loaded[l] = (unsigned char)now;
        set_law(rl, l);
        return;
    }
    if (rl->n_undo < rl->n_law) {
        rl->undo_law[rl->n_undo] = l;
        rl->undo_up[rl->n_undo] = rl->up[l];
        rl->undo_g[rl->n_undo++] = rl->g_old[l];
    }
    double f = committed_force(it, l);
    double e_before = 0.5 * f * f * rl->ikc[l];
    rl->loaded[l] = (unsigned char)now;
    set_law(rl, l);
    const double k_new = rl->kc[l];
    double f_pre = f;
    f = clip(f, rl->fmc[l]);
    if (f != f_pre && rl->n_jump < rl->n_law) {
        rl->jump_law[rl->n_jump] = l;
        rl->jump_df[rl->n_jump++] = f_pre - f;
    }
    double urel = it->ts.u[rl->law_dof[l]] - rl->b_old[l];
    rl->up[l] = urel - f / k_new;
    it->en.plastic += e_before - 0.5 * f * f / k_new;
    rl->g_old[l] = rl->k_fac * urel - f;
    rl->g[l] = rl->g_older[l] = rl->g_old[l]; /* no history across the switch */
}

void vtbi_rail_abandon(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    if (rl->n_undo == 0) return;
    for (int q = rl->n_undo - 1; q >= 0; --q) {
        const int l = rl->undo_law[q];
        rl->loaded[l] = (unsigned char)!rl->loaded[l];
        set_law(rl, l);
        rl->up[l] = rl->undo_up[q];
        rl->g_old[l] = rl->g_older[l] = rl->undo_g[q];
    }
    it->en.plastic = rl->plastic_at_begin;
    rl->n_undo = 0;
    rl->n_jump = 0;
    rl->flags_valid = 0; /* the next look at the flags looks at every support */
}

void vtbi_rail_take_falls(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    for (int q = 0; q < rl->n_jump; ++q) rl->slipped[rl->jump_law[q]] = 1;
    rl->n_jump = 0;
}

/* The supports whose position lies within [a, b] (a <= b, less than a
 * ring long), as support indices j0..j1 (unwrapped on the ring). */
static void supports_between(const vtb_integrator *it, double a, double b, int *j0, int *j1)
{
    const double sp = it->tp.track->p[VTB_TRACK_SPACING];
    const int off = it->tp.fe.periodic ? 0 : 1; /* the long track's support j is at (j+1) sp */
    *j0 = (int)floor(a / sp) - off - 1;
    *j1 = (int)ceil(b / sp) - off + 1;
}

void vtbi_rail_begin(vtb_integrator *it, double t1)
{
    struct vtbi_rail *rl = &it->rl;
    rl->n_undo = 0;
    rl->plastic_at_begin = it->en.plastic;
    if (it->n_loads > 0) vtbi_rail_loads_at(it, t1, 0);
    /* the corrections the first solve carries: extrapolated from the last
     * two steps (they follow the rail's smooth motion), so that the sweeps
     * after it find little to change */
    double *restrict g = rl->g;
    const double *restrict g0 = rl->g_old, *restrict g1 = rl->g_older;
    for (int l = 0; l < rl->n_law; ++l) g[l] = 2.0 * g0[l] - g1[l];
    vtbi_rail_update_loaded(it, t1, 0);
}

static void loaded_flags(vtb_integrator *it, double t1, int ramp_off, int fresh);

void vtbi_rail_update_loaded(vtb_integrator *it, double t1, int ramp_off)
{
    loaded_flags(it, t1, ramp_off, 0);
}

void vtbi_rail_start(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    if (it->n_loads > 0) vtbi_rail_loads_at(it, 0.0, 0);
    loaded_flags(it, 0.0, 0, 1);
    rl->n_jump = 0;
}

static void loaded_flags(vtb_integrator *it, double t1, int ramp_off, int fresh)
{
    struct vtbi_rail *rl = &it->rl;
    if (rl->n_law == 0 || !rl->any_loaded_law) return;
    /* the loaded ranges: the rail loads with qz > 0, the train's span,
     * rearmost to foremost wheel */
    double lo[65], hi[65];
    int n = vtbi_loaded_ranges(it, t1, ramp_off, lo, hi, 64);
    if (it->n_cars > 0) {
        double front = -DBL_MAX, rear = DBL_MAX;
        for (int c = 0; c < it->n_cars; ++c) {
            const struct vtbi_car *car = &it->cars[c];
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                double x = car->x0 + car->vp.wheel_offset[k] + car->vs.q[DOF_XW(k)];
                front = fmax(front, x);
                rear = fmin(rear, x);
            }
        }
        lo[n] = rear;
        hi[n++] = front;
    }
    /* the flags change only between a range's old and new edges: there
     * alone they are looked at again, unless the ranges jumped */
    const int ns = it->tp.n_support;
    const double sp = it->tp.track->p[VTB_TRACK_SPACING];
    int incremental = rl->flags_valid && n == rl->n_ranges_prev;
    for (int q = 0; q < n && incremental; ++q)
        incremental = fabs(lo[q] - rl->range_lo_prev[q]) < 4.0 * sp &&
                      fabs(hi[q] - rl->range_hi_prev[q]) < 4.0 * sp;
    if (!incremental) {
        for (int l = 0; l < rl->n_law; ++l) update_loaded(it, l, n, lo, hi, fresh);
    } else {
        for (int q = 0; q < n; ++q)
            for (int e = 0; e < 2; ++e) {
                double a = e == 0 ? lo[q] : hi[q], b = e == 0 ? rl->range_lo_prev[q]
                                                              : rl->range_hi_prev[q];
                if (a == b) continue;
                if (it->tp.fe.periodic) { /* to the ring's positions */
                    double L = it->tp.fe.length, m = fmin(a, b);
                    double shift = L * floor(m / L);
                    a -= shift;
                    b -= shift;
                }
                int j0, j1;
                supports_between(it, fmin(a, b), fmax(a, b), &j0, &j1);
                for (int jj = j0; jj <= j1; ++jj) {
                    int j = jj;
                    if (it->tp.fe.periodic) j = ((jj % ns) + ns) % ns;
                    else if (j < 0 || j >= ns) continue;
                    int l = rl->law_of_support[j];
                    if (l >= 0) update_loaded(it, l, n, lo, hi, fresh);
                }
            }
    }
    rl->n_ranges_prev = n;
    for (int q = 0; q < n; ++q) {
        rl->range_lo_prev[q] = lo[q];
        rl->range_hi_prev[q] = hi[q];
    }
    rl->flags_valid = 1;
}

/* One law support's check: its correction at u_new; a change beyond the
 * tolerance is kept in g and listed (returns 1). */
static inline int sweep_one(vtb_integrator *it, int l, double tol, int *n_changed)
{
    struct vtbi_rail *rl = &it->rl;
    const double *un = it->ts.u_new;
    const double k = rl->kc[l], fm = rl->fmc[l];
    double urel = un[rl->law_dof[l]] - rl->base_x[rl->law_support[l]];
    double ft = k * (urel - rl->up[l]);
    rl->slip[l] = fabs(ft) > fm;
    double gn = rl->k_fac * urel - clip(ft, fm);
    double dg = gn - rl->g[l];
    if (fabs(dg) <= tol) return 0;
    rl->g[l] = gn;
    rl->dg[*n_changed] = dg;
    rl->changed[(*n_changed)++] = l;
    return 1;
}

#if VTB_HAVE_PAIR
/* clip() lane by lane: the same comparisons, so the same results (NaN
 * and signed zeros included) for a limit fm >= 0.  SSE2's min and max
 * return their second operand unless the first compares less (greater):
 * min(fm, f) is f > fm ? fm : f, max(-fm, x) is x < -fm ? -fm : x. */
static inline vtb_pair pair_clip(vtb_pair f, vtb_pair fm)
{
#if defined(__SSE2__)
    return (vtb_pair)_mm_max_pd((__m128d)-fm, _mm_min_pd((__m128d)fm, (__m128d)f));
#else
    return vtb_pair_select(f > fm, fm, vtb_pair_select(f < -fm, -fm, f));
#endif
}

/* The lanes set in a mask as bits 0 and 1. */
static inline int pair_bits(vtb_mask m)
{
#if defined(__SSE2__)
    return _mm_movemask_pd((__m128d)m);
#else
    return (m[0] != 0) | (m[1] != 0) << 1;
#endif
}

/* The lanes where !(a <= b) (NaN included) as bits 0 and 1. */
static inline int pair_bits_not_le(vtb_pair a, vtb_pair b)
{
#if defined(__SSE2__)
    return _mm_movemask_pd(_mm_cmpnle_pd((__m128d)a, (__m128d)b));
#else
    return 3 & ~pair_bits(a <= b);
#endif
}

/* Bits 0 and 1 as two flag bytes. */
static const unsigned char flag_bytes[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
#endif

/* sweep_one over the law supports l0..l1 where every support is one, at
 * the fixed stride of their axial DOFs: the loop the compiler can keep
 * tight, two supports at a time where pairs exist (the same arithmetic
 * lane by lane, the changes listed in the same order). */
static void sweep_stride(vtb_integrator *it, int l0, int l1, double tol, int *n_changed)
{
    struct vtbi_rail *rl = &it->rl;
    const size_t st = (size_t)rl->law_stride;
    const double kf = rl->k_fac;
    const double *restrict ux = it->ts.u_new + rl->law_dof[0], *restrict bx = rl->base_x,
                           *restrict kc = rl->kc, *restrict fmc = rl->fmc, *restrict up = rl->up;
    double *restrict g = rl->g, *restrict dg = rl->dg;
    unsigned char *restrict slip = rl->slip;
    int *restrict changed = rl->changed;
    int nc = *n_changed;
    int l = l0;
#if VTB_HAVE_PAIR
    const vtb_pair kf2 = {kf, kf}, tol2 = {tol, tol};
    const vtb_mask no_sign = {INT64_MAX, INT64_MAX};
    for (; l < l1; l += 2) {
        const double *p = ux + (size_t)l * st;
        vtb_pair urel = (vtb_pair){p[0], p[st]} - vtb_pair_load(bx + l);
        vtb_pair ft = vtb_pair_load(kc + l) * (urel - vtb_pair_load(up + l));
        vtb_pair fc = pair_clip(ft, vtb_pair_load(fmc + l));
        memcpy(slip + l, flag_bytes[pair_bits(ft != fc)], 2);
        vtb_pair gn = kf2 * urel - fc, d = gn - vtb_pair_load(g + l);
        /* !(fabs(d) <= tol): the lanes that changed */
        int c = pair_bits_not_le((vtb_pair)((vtb_mask)d & no_sign), tol2);
        if (c == 0) continue;
        for (int k = 0; k < 2; ++k)
            if (c >> k & 1) {
                g[l + k] = gn[k];
                dg[nc] = d[k];
                changed[nc++] = l + k;
            }
    }
#endif
    for (; l <= l1; ++l) {
        double urel = ux[(size_t)l * st] - bx[l];
        double ft = kc[l] * (urel - up[l]), fm = fmc[l];
        double fc = ft > fm ? fm : (ft < -fm ? -fm : ft);
        slip[l] = ft != fc;
        double gn = kf * urel - fc, d = gn - g[l];
        if (!(fabs(d) <= tol)) {
            g[l] = gn;
            dg[nc] = d;
            changed[nc++] = l;
        }
    }
    *n_changed = nc;
}

int vtbi_rail_sweep(vtb_integrator *it, int all)
{
    struct vtbi_rail *rl = &it->rl;
    const double tol = rl->k_fac * VTBI_LAW_TOLERANCE;
    const int ns = it->tp.n_support;
    /* the supports a local change of the last sweep reached */
    const int reach = it->tp.green_wx / it->tp.fe.per_span + 1;
    int j0 = rl->sweep_lo - reach, j1 = rl->sweep_hi + reach;
    if (!it->tp.fe.periodic) {
        if (j0 < 0) j0 = 0;
        if (j1 > ns - 1) j1 = ns - 1;
    }
    if (all || j1 - j0 + 1 >= ns) {
        j0 = 0;
        j1 = ns - 1;
        all = 1;
    }
    int nc = 0, lo = ns, hi = -1;
    if (rl->law_stride > 0) {
        /* every support a law support at a fixed stride: the tight loop
         * over the range's pieces, in order (on the ring the range may
         * begin before support 0 or end past the last: jj = l - shift) */
        for (int shift = ns; shift >= -ns; shift -= ns) {
            const int a = j0 + shift > 0 ? j0 + shift : 0;
            const int b = j1 + shift < ns - 1 ? j1 + shift : ns - 1;
            if (a > b) continue;
            const int n0 = nc;
            sweep_stride(it, a, b, tol, &nc);
            if (nc > n0) {
                if (rl->changed[n0] - shift < lo) lo = rl->changed[n0] - shift;
                hi = rl->changed[nc - 1] - shift;
            }
        }
    } else if (all && rl->n_law == ns) {
        for (int l = 0; l < rl->n_law; ++l) sweep_one(it, l, tol, &nc);
        if (nc > 0) {
            lo = rl->changed[0];
            hi = rl->changed[nc - 1];
        }
    } else {
        for (int jj = j0; jj <= j1; ++jj) {
            int j = jj < 0 ? jj + ns : (jj >= ns ? jj - ns : jj);
            int l = rl->law_of_support[j];
            if (l < 0 || !sweep_one(it, l, tol, &nc)) continue;
            if (jj < lo) lo = jj;
            if (jj > hi) hi = jj;
        }
    }
    rl->sweep_lo = lo;
    rl->sweep_hi = hi;
    if (nc == 0) return 0;
    /* the changes through the stored responses where they all reach and
     * cost less than the axial band's solve (measured: ~6 instructions a
     * node of a response, 2 green_wx + 1 nodes; ~22 an axial DOF), else
     * by that solve */
    int stored = nc * 10 <= it->tp.fe.n_dof &&
                 (rl->ax_block < 0 || nc * 6 * (2 * it->tp.green_wx + 1) <= 22 * rl->n_ax);
    for (int q = 0; q < nc && stored; ++q) stored = rl->law_local[rl->changed[q]];
    if (!stored && rl->ax_block >= 0) {
        /* the changes' response on the axial band alone: the bending DOFs
         * do not move */
        double *restrict d = rl->ax_d;
        int r0 = rl->n_ax, r1 = -1;
        for (int q = 0; q < nc; ++q) {
            const int l = rl->changed[q], r = rl->law_row[l];
            d[rl->law_dof[l]] = rl->dg[q];
            r0 = r < r0 ? r : r0;
            r1 = r > r1 ? r : r1;
        }
        /* over the rows the changes' responses reach above round-off */
        if (rl->ax_reach >= 0)
            vtb_spd_solve_block_add_near(it->tp.solver, rl->ax_block, d, it->ts.u_new, r0, r1,
                                         rl->ax_reach);
        else
            vtb_spd_solve_block_add(it->tp.solver, rl->ax_block, d, it->ts.u_new);
        for (int q = 0; q < nc; ++q) d[rl->law_dof[rl->changed[q]]] = 0.0;
        return 1;
    }
    /* many changes: one solve costs less than their stored responses (81
     * nodes each; measured, a solve costs what about n_dof / 10 of them) */
    if (!stored) return 2;
    for (int q = 0; q < nc; ++q) {
        int l = rl->changed[q];
        vtbi_add_axial_load(it, it->tp.support_node[rl->law_support[l]], rl->dg[q],
                            it->ts.u_new);
    }
    return 1;
}

void vtbi_rail_commit(vtb_integrator *it)
{
    struct vtbi_rail *rl = &it->rl;
    const double *u = it->ts.u, *un = it->ts.u_new;
    const double kf = rl->k_fac;
    double wp = 0.0, wb = 0.0;
    if (it->ts.base_active || it->ts.base_active_old) {
        /* moving bases: every law support's base work */
        for (int l = 0; l < rl->n_law; ++l) {
            const int r = rl->law_dof[l], j = rl->law_support[l];
            double f_old = committed_force(it, l);
            double b = rl->base_x[j], f, up;
            rl->slipped[l] |= (unsigned char)return_map(rl, l, un[r] - b, &f, &up);
            double fbar = 0.5 * (f_old + f);
            wp += fbar * (up - rl->up[l]);
            wb += -(un[r] - u[r]) * kf * 0.5 * (rl->b_old[l] + b) - fbar * (b - rl->b_old[l]);
            rl->up[l] = up;
            rl->b_old[l] = b;
        }
    } else {
        /* fixed bases: only the slipping supports' slip moves */
        const unsigned char *restrict slip = rl->slip; /* (kept from the stores) */
        const int nl = rl->n_law;
        for (int l0 = 0; l0 < nl; l0 += 8) {
            /* eight flags at a time: mostly none is set */
            const int l1 = l0 + 8 < nl ? l0 + 8 : nl;
            uint64_t w8 = 1;
            if (l1 - l0 == 8) memcpy(&w8, slip + l0, sizeof w8);
            if (w8 == 0) continue;
            for (int l = l0; l < l1; ++l) {
                if (!slip[l]) continue;
                double f_old = committed_force(it, l), f, up;
                if (!return_map(rl, l, un[rl->law_dof[l]] - rl->b_old[l], &f, &up)) continue;
                rl->slipped[l] = 1;
                wp += 0.5 * (f_old + f) * (up - rl->up[l]);
                rl->up[l] = up;
            }
        }
    }
    /* a force that fell at the step's start: the step's trapezoid on the
     * rail has the force from before the fall, the spring's from after */
    for (int q = 0; q < rl->n_jump; ++q) {
        int r = rl->law_dof[rl->jump_law[q]];
        wp += 0.5 * rl->jump_df[q] * (un[r] - u[r]);
    }
    vtbi_rail_take_falls(it);
    /* g becomes the committed state's, the old one the step before's; the
     * next step's begin predicts g anew */
    double *older = rl->g_older;
    rl->g_older = rl->g_old;
    rl->g_old = rl->g;
    rl->g = older; /* filled by the next begin's predictor */
    it->en.plastic += wp;
    it->en.base += wb;
    if (it->n_loads > 0) {
        int lo = rl->rl_lo < rl->rl_lo_old ? rl->rl_lo : rl->rl_lo_old;
        int hi = rl->rl_hi > rl->rl_hi_old ? rl->rl_hi : rl->rl_hi_old;
        double w = 0.0;
        for (int i = lo; i <= hi; ++i) w += (un[i] - u[i]) * 0.5 * (rl->rl_f_old[i] + rl->rl_f[i]);
        it->en.rail_load += w;
        /* the step's loads become the committed ones: the two vectors
         * change places (each zero outside its range), and the next
         * vtbi_rail_loads_at clears the older one's range before it lumps */
        double *older = rl->rl_f_old;
        rl->rl_f_old = rl->rl_f;
        rl->rl_f = older;
        int lo_older = rl->rl_lo_old, hi_older = rl->rl_hi_old;
        rl->rl_lo_old = rl->rl_lo;
        rl->rl_hi_old = rl->rl_hi;
        rl->rl_lo = lo_older;
        rl->rl_hi = hi_older;
        struct vtbi_lumped lumped_older = rl->lumped_old;
        rl->lumped_old = rl->lumped;
        rl->lumped = lumped_older;
    }
    if (it->ts.base_active || it->ts.base_active_old) {
        int lo = it->ts.base_lo < it->ts.base_lo_old ? it->ts.base_lo : it->ts.base_lo_old;
        int hi = it->ts.base_hi > it->ts.base_hi_old ? it->ts.base_hi : it->ts.base_hi_old;
        if (lo <= hi) {
            int j0, j1;
            vtbi_rail_support_span(it, lo, hi, &j0, &j1);
            memcpy(rl->base_x_old + j0, rl->base_x + j0, (size_t)(j1 - j0 + 1) * sizeof(double));
        }
    }
}

double vtbi_rail_elastic_correction(const vtb_integrator *it)
{
    const struct vtbi_rail *rl = &it->rl;
    const double *u = it->ts.u;
    double e = 0.0;
    for (int l = 0; l < rl->n_law; ++l) {
        double f = committed_force(it, l), ur = u[rl->law_dof[l]];
        e += 0.5 * f * f * rl->ikc[l] - 0.5 * rl->k_fac * ur * ur;
    }
    double th = 0.0;
    for (int q = 0; q < rl->n_th; ++q) th += rl->th_f[q] * u[rl->th_dof[q]];
    return e - th + rl->th_energy;
}

double vtbi_rail_support_correction(const vtb_integrator *it, int j)
{
    const struct vtbi_rail *rl = &it->rl;
    if (rl->law_of_support == NULL) return 0.0;
    int l = rl->law_of_support[j];
    if (l < 0) return 0.0;
    return it->in_iteration ? rl->g[l] : rl->g_old[l];
}

/* ---- the envelope ------------------------------------------------------------ */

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
    const int ns = it->tp.n_support;
    if (restart) {
        for (int j = 0; j < ns; ++j) um[j] = fabs(u[sd[j]] - bx[j]);
    } else if (rl->sup_stride > 0) { /* the supports' axial DOFs at a fixed stride */
        const double *restrict ux = u + sd[0];
        const size_t st = (size_t)rl->sup_stride;
        for (int j = 0; j < ns; ++j) {
            double a = fabs(ux[(size_t)j * st] - bx[j]);
            um[j] = a > um[j] ? a : um[j];
        }
    } else {
        for (int j = 0; j < ns; ++j) {
            double a = fabs(u[sd[j]] - bx[j]);
            um[j] = a > um[j] ? a : um[j];
        }
    }
}

void vtbi_rail_envelope_update(vtb_integrator *it)
{
    if (!it->rl.envelope_on || !it->tp.has_track) return;
    envelope_take(it, it->rl.envelope_restart);
    it->rl.envelope_restart = 0;
}

void vtbi_rail_envelope_start(vtb_integrator *it)
{
    if (it->tp.has_track) envelope_take(it, 1);
    it->rl.envelope_restart = 0;
}

/* ---- statics: the axial equilibrium under the true laws ------------------ */

/* The tridiagonal (cyclic on the ring) system of the axial DOFs: d the
 * diagonal, o[i] the coupling of i and i+1 (o[n-1] of n-1 and 0 on the
 * ring); solves in place into x (b the right-hand side); w scratch 3n. */
static void tridiag_solve(int n, int cyclic, const double *d, const double *o, const double *b,
                          double *x, double *w)
{
    double *cp = w, *dp = w + n, *z = w + 2 * n; /* cyclic: 4 n more */
    if (!cyclic) {
        double m = d[0];
        cp[0] = o[0] / m;
        x[0] = b[0] / m;
        for (int i = 1; i < n; ++i) {
            m = d[i] - o[i - 1] * cp[i - 1];
            cp[i] = i < n - 1 ? o[i] / m : 0.0;
            x[i] = (b[i] - o[i - 1] * x[i - 1]) / m;
        }
        for (int i = n - 2; i >= 0; --i) x[i] -= cp[i] * x[i + 1];
        return;
    }
    /* Sherman-Morrison: the corner o[n-1] as a rank-one update */
    const double alpha = o[n - 1], gamma = -d[0];
    for (int i = 0; i < n; ++i) dp[i] = d[i];
    dp[0] -= gamma;
    dp[n - 1] -= alpha * alpha / gamma;
    tridiag_solve(n, 0, dp, o, b, x, w + 3 * n);
    for (int i = 0; i < n; ++i) z[i] = 0.0;
    z[0] = gamma;
    z[n - 1] = alpha;
    tridiag_solve(n, 0, dp, o, z, z, w + 3 * n);
    double fact = (x[0] + alpha * x[n - 1] / gamma) / (1.0 + z[0] + alpha * z[n - 1] / gamma);
    for (int i = 0; i < n; ++i) x[i] -= fact * z[i];
}

/* The elastic-plastic potential of a law support and its derivative. */
static double law_potential(double k, double fm, double d)
{
    double f = k * d;
    if (fabs(f) <= fm) return 0.5 * f * d;
    return fm * fabs(d) - 0.5 * fm * fm / k;
}

int vtbi_rail_static_axial(vtb_integrator *it, const double *rhs, double *u, double *work)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const int n = rl->n_ax, nn = fe->n_nodes;
    if (n == 0) return VTB_OK;
    double *x = rl->ax_work, *F = x + n, *d = F + n, *o = d + n, *dx = o + n, *R = dx + n,
           *di = R + n, *w = di + n; /* w: 3 n */
    const double ke = rl->EA / fe->l, kf = rl->k_fac;
    /* axial entry i is node i + first_node (the long track's fixed end
     * node 0 has none) */
    const int first_node = fe->node_dof[2] >= 0 ? 0 : 1;
    for (int i = 0; i < n; ++i) {
        x[i] = u[rl->ax_dof[i]];
        F[i] = rhs[rl->ax_dof[i]];
        di[i] = 0.0;
        o[i] = 0.0;
    }
    /* the rail's own axial stiffness: each element on its free ends */
    for (int e = 0; e < fe->n_elements; ++e) {
        int a = e, b = (e + 1) % nn;
        int ia = fe->node_dof[3 * a + 2] >= 0 ? a - first_node : -1;
        int ib = fe->node_dof[3 * b + 2] >= 0 ? b - first_node : -1;
        if (ia >= 0) di[ia] += ke;
        if (ib >= 0) di[ib] += ke;
        if (ia >= 0 && ib >= 0) o[ia] = -ke; /* ib == ia + 1, or the ring's corner */
    }
    double energy_prev = 0.0;
    int iter, evaluations = 0;
    for (iter = 0; iter < VTBI_STATIC_MAX_ITERATIONS; ++iter) {
        /* residual, tangent and energy at x */
        double energy = 0.0;
        for (int i = 0; i < n; ++i) {
            double left = i > 0 ? o[i - 1] * x[i - 1] : (fe->periodic ? o[n - 1] * x[n - 1] : 0.0);
            double right = i < n - 1 ? o[i] * x[i + 1] : (fe->periodic ? o[n - 1] * x[0] : 0.0);
            double Ki = di[i] * x[i] + left + right;
            double Ri = Ki, kt = 0.0, es = 0.0;
            int j = support_of_node(it, i + first_node);
            if (j >= 0) {
                int l = rl->law_of_support[j];
                if (l < 0) {
                    Ri += kf * x[i];
                    kt = kf;
                    es = 0.5 * kf * x[i] * x[i];
                } else {
                    double k, fm, b = rl->base_x[j];
                    law_now(rl, l, &k, &fm);
                    double dd = x[i] - b - rl->up[l];
                    Ri += kf * b + clip(k * dd, fm);
                    kt = fabs(k * dd) < fm ? k : 1e-9 * k;
                    es = law_potential(k, fm, dd) + kf * b * x[i];
                }
            }
            R[i] = Ri - F[i];
            d[i] = di[i] + kt;
            energy += 0.5 * Ki * x[i] + es - F[i] * x[i];
        }
        ++evaluations;
        if (iter > 0 && energy > energy_prev + 1e-12 * fabs(energy_prev)) {
            /* the full step went uphill: go back half of it and look again */
            double left_step = 0.0;
            for (int i = 0; i < n; ++i) {
                dx[i] *= 0.5;
                x[i] -= dx[i];
                left_step = fmax(left_step, fabs(dx[i]));
            }
            if (left_step < VTBI_STATIC_TOLERANCE) break;
            continue;
        }
        energy_prev = energy;
        for (int i = 0; i < n; ++i) R[i] = -R[i];
        tridiag_solve(n, rl->ax_cyclic, d, o, R, dx, w);
        double step = 0.0;
        for (int i = 0; i < n; ++i) {
            x[i] += dx[i];
            step = fmax(step, fabs(dx[i]));
        }
        if (!vtb_finite(step))
            return vtb_fail(it->err, VTB_E_NUMERIC, "static axial solve: not finite");
        if (step < VTBI_STATIC_TOLERANCE) break;
    }
    (void)evaluations;
    if (iter >= VTBI_STATIC_MAX_ITERATIONS)
        return vtb_fail(it->err, VTB_E_CONVERGENCE,
                        "static solve: the supports' plastic iteration did not converge to %g m "
                        "in %d Newton iterations (do the loads exceed what the supports can "
                        "carry?)",
                        VTBI_STATIC_TOLERANCE, VTBI_STATIC_MAX_ITERATIONS);
    it->rl.static_iterations = iter + 1;
    for (int i = 0; i < n; ++i) u[rl->ax_dof[i]] = x[i];
    /* the law state takes the equilibrium in */
    double wp = 0.0;
    for (int l = 0; l < rl->n_law; ++l) {
        const int r = rl->law_dof[l], j = rl->law_support[l];
        double urel = u[r] - rl->base_x[j], f, up;
        if (return_map(rl, l, urel, &f, &up)) {
            rl->slipped[l] = 1;
            wp += rl->fmc[l] * fabs(up - rl->up[l]);
        }
        rl->up[l] = up;
        rl->b_old[l] = rl->base_x[j];
        rl->g[l] = rl->g_old[l] = rl->g_older[l] = kf * urel - f;
    }
    if (work != NULL) *work = wp;
    return VTB_OK;
}
