/*
 * Distributed rail loads (docs/MODEL.md section 11, the codes' load
 * models): per metre of track, fixed or moving with the leading car body,
 * ramped in time, to the nodes by the linear shape functions (each
 * element's covered part: consistent for the axial bar; vertically the
 * same weights, without nodal moments).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"

static int check_load(vtb_integrator *it, double x_begin, double x_end, double qx, double qz,
                      int moving, double ramp)
{
    if (it->in_callback || it->in_iteration)
        return vtb_fail(it->err, VTB_E_STATE, "rail loads cannot change inside a callback");
    if (!vtb_finite(x_begin) || !vtb_finite(x_end) || !(x_begin < x_end))
        return vtb_fail(it->err, VTB_E_INVALID,
                        "rail load range [%g, %g] m must be finite with x_begin < x_end", x_begin,
                        x_end);
    const vtb_track *t = it->tp.track;
    if (t->kind == VTB_TRACK_CIRCULAR && x_end - x_begin > t->p[VTB_TRACK_LENGTH])
        return vtb_fail(it->err, VTB_E_INVALID,
                        "rail load range %g m is longer than the ring (%g m)", x_end - x_begin,
                        t->p[VTB_TRACK_LENGTH]);
    if (!vtb_finite(qx) || !vtb_finite(qz) || fabs(qx) > 1e12 || fabs(qz) > 1e12)
        return vtb_fail(it->err, VTB_E_INVALID,
                        "rail load qx %g, qz %g N/m must be finite and within +-1e12", qx, qz);
    if (!vtb_finite(ramp) || ramp < 0.0)
        return vtb_fail(it->err, VTB_E_INVALID, "rail load ramp must be finite and >= 0 s, got %g",
                        ramp);
    if (moving && it->n_cars == 0)
        return vtb_fail(it->err, VTB_E_STATE,
                        "a moving rail load needs a train to move with; this integrator has none");
    if (t->kind == VTB_TRACK_RIGID)
        return vtb_fail(it->err, VTB_E_STATE, "the rigid track carries no rail loads");
    return VTB_OK;
}

int vtb_integrator_add_rail_load(vtb_integrator *it, double x_begin, double x_end, double qx,
                                 double qz, int moving, double ramp, int *index)
{
    if (it == NULL) return VTB_E_NULL;
    int s = check_load(it, x_begin, x_end, qx, qz, moving, ramp);
    if (s != VTB_OK) return s;
    if (it->n_loads == it->cap_loads) {
        int cap = it->cap_loads > 0 ? 2 * it->cap_loads : 4;
        void *p = realloc(it->loads, (size_t)cap * sizeof *it->loads);
        if (p == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "rail load: out of memory");
        it->loads = p;
        it->cap_loads = cap;
    }
    it->loads[it->n_loads] = (struct vtbi_rail_load){x_begin, x_end, qx, qz, ramp, moving != 0};
    if (index != NULL) *index = it->n_loads;
    it->n_loads++;
    /* a prepared run that had no load had no rail-load state running */
    if (it->prepared) {
        if (!it->rl.envelope_on) it->rl.envelope_restart = 1; /* from the next step's state */
        it->rl.active = 1;
        it->rl.envelope_on = 1;
        vtbi_rail_loads_at(it, it->run.t, 0);
        it->ts.base_dirty = 1;
    }
    it->err[0] = '\0';
    return VTB_OK;
}

int vtb_integrator_set_rail_load(vtb_integrator *it, int index, double x_begin, double x_end,
                                 double qx, double qz, int moving, double ramp)
{
    if (it == NULL) return VTB_E_NULL;
    if (index < 0 || index >= it->n_loads)
        return vtb_fail(it->err, VTB_E_RANGE, "rail load %d is not one of the %d", index,
                        it->n_loads);
    int s = check_load(it, x_begin, x_end, qx, qz, moving, ramp);
    if (s != VTB_OK) return s;
    it->loads[index] = (struct vtbi_rail_load){x_begin, x_end, qx, qz, ramp, moving != 0};
    if (it->prepared) {
        vtbi_rail_loads_at(it, it->run.t, 0);
        it->ts.base_dirty = 1;
    }
    it->err[0] = '\0';
    return VTB_OK;
}

int vtb_integrator_clear_rail_loads(vtb_integrator *it)
{
    if (it == NULL) return VTB_E_NULL;
    if (it->in_callback || it->in_iteration)
        return vtb_fail(it->err, VTB_E_STATE, "rail loads cannot change inside a callback");
    it->n_loads = 0;
    if (it->prepared) {
        vtbi_rail_loads_at(it, it->run.t, 0);
        it->ts.base_dirty = 1;
    }
    it->err[0] = '\0';
    return VTB_OK;
}

int vtb_integrator_rail_load_count(const vtb_integrator *it, int *n)
{
    if (it == NULL) return VTB_E_NULL;
    if (n == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_rail_load_count: n is NULL");
    *n = it->n_loads;
    return VTB_OK;
}

/* The load's ramp factor at time t. */
static double ramp_factor(const struct vtbi_rail_load *L, double t, int ramp_off)
{
    if (ramp_off || L->ramp <= 0.0 || t >= L->ramp) return 1.0;
    return t > 0.0 ? t / L->ramp : 0.0;
}

/* The load's range now: shifted by the leading body's travel if moving. */
static void load_range(const vtb_integrator *it, const struct vtbi_rail_load *L, double *a,
                       double *b)
{
    double shift = L->moving && it->n_cars > 0 ? it->cars[0].vs.q[DOF_XC] : 0.0;
    *a = L->x0 + shift;
    *b = L->x1 + shift;
}

int vtbi_loaded_ranges(const vtb_integrator *it, double t, int ramp_off, double *lo, double *hi,
                       int cap)
{
    int n = 0;
    for (int k = 0; k < it->n_loads && n < cap; ++k) {
        const struct vtbi_rail_load *L = &it->loads[k];
        if (!(L->qz > 0.0) || ramp_factor(L, t, ramp_off) <= 0.0) continue;
        load_range(it, L, &lo[n], &hi[n]);
        n++;
    }
    return n;
}

/* The elements a load over the positions [a, b] (0 <= a < b <= length)
 * touches, e0..e1, those it covers wholly, f0..f1, and whether these go
 * by the fast path (the 3-DOFs-a-node layout, away from the long track's
 * fixed end nodes). */
struct cover {
    int e0, e1, f0, f1, fast;
};

static struct cover cover_of(const struct vtb_fe *fe, double a, double b)
{
    const double l = fe->l;
    struct cover c;
    c.e0 = (int)floor(a / l);
    c.e1 = (int)floor(b / l);
    if (c.e0 < 0) c.e0 = 0;
    if (c.e1 >= fe->n_elements) c.e1 = fe->n_elements - 1;
    c.f0 = (int)ceil(a / l);
    c.f1 = (int)floor(b / l) - 1;
    if (c.f0 < c.e0) c.f0 = c.e0;
    if (c.f1 > c.e1) c.f1 = c.e1;
    c.fast = !fe->free_ends && c.f0 <= c.f1 &&
             (fe->periodic || (c.f0 >= 1 && c.f1 <= fe->n_elements - 2));
    return c;
}

/* The elements of c the fast path leaves, the partly covered ones: q
 * times the shape functions' integrals over the covered part to their
 * nodes' DOFs (z, x). */
static void lump_partial(vtb_integrator *it, const struct cover *c, double a, double b, double qz,
                         double qx)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const double l = fe->l;
    for (int e = c->e0; e <= c->e1; ++e) {
        if (c->fast && e == c->f0) e = c->f1 + 1; /* the fast path's */
        if (e > c->e1) break;
        double p0 = fmax(a, e * l), p1 = fmin(b, (e + 1) * l);
        if (!(p1 > p0)) continue;
        /* the linear shape functions' integrals over the covered part */
        double s0 = p0 / l - e, s1 = p1 / l - e;
        double wb = 0.5 * l * (s1 * s1 - s0 * s0), wa = (p1 - p0) - wb;
        int nodes[2] = {e, (e + 1) % fe->n_nodes};
        for (int q = 0; q < 2; ++q) {
            int rz = fe->node_dof[3 * nodes[q]], rx = fe->node_dof[3 * nodes[q] + 2];
            double w = q == 0 ? wa : wb;
            if (rz >= 0 && qz != 0.0) {
                rl->rl_f[rz] -= w * qz;
                if (rz < rl->rl_lo) rl->rl_lo = rz;
                if (rz > rl->rl_hi) rl->rl_hi = rz;
            }
            if (rx >= 0 && qx != 0.0) {
                rl->rl_f[rx] += w * qx;
                if (rx < rl->rl_lo) rl->rl_lo = rx;
                if (rx > rl->rl_hi) rl->rl_hi = rx;
            }
        }
    }
}

/* Add q times the covered length of each element over the positions
 * [a, b] (0 <= a < b <= length) to the nodes' DOFs (z, x); the cover
 * into *cov. */
static void lump(vtb_integrator *it, double a, double b, double qz, double qx, struct cover *cov)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const double l = fe->l;
    const struct cover c = cover_of(fe, a, b);
    *cov = c;
    if (c.fast) {
        /* the elements wholly covered, on the 3-DOFs-a-node layout: half
         * the element's load to each end node, straight into the vector */
        const int first = fe->periodic ? 0 : 1, n = fe->n_dof;
        const double hz = -0.5 * l * qz, hx = 0.5 * l * qx;
        for (int e = c.f0; e <= c.f1; ++e) {
            int r0 = 3 * (e - first), r1 = r0 + 3;
            if (r1 >= n) r1 -= n; /* the ring's last element */
            rl->rl_f[r0] += hz;
            rl->rl_f[r0 + 2] += hx;
            rl->rl_f[r1] += hz;
            rl->rl_f[r1 + 2] += hx;
        }
        int lo = 3 * (c.f0 - first), hi = 3 * (c.f1 + 1 - first) + 2;
        if (hi >= n) { /* wrapped onto node 0 */
            lo = 0;
            hi = n - 1;
        }
        if (lo < rl->rl_lo) rl->rl_lo = lo;
        if (hi > rl->rl_hi) rl->rl_hi = hi;
    }
    lump_partial(it, &c, a, b, qz, qx);
}

/* One load over [a, b] on the long track where rl_f holds one load's
 * fast lumping with the same halves (rl->lumped) whose wholly covered
 * elements overlap the new ones: the entries where the two differ are
 * written, the rest kept, so that rl_f is what clearing it and lump()
 * give, bit for bit (an inner node of both holds 0 + h + h, its rotation
 * 0).  Returns 0 (nothing written) where this does not apply. */
static int relump(vtb_integrator *it, double a, double b, double qz, double qx)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    const struct vtbi_lumped *m = &rl->lumped;
    const double l = fe->l, hz = -0.5 * l * qz, hx = 0.5 * l * qx;
    if (!m->valid || fe->periodic || memcmp(&hz, &m->hz, sizeof hz) != 0 ||
        memcmp(&hx, &m->hx, sizeof hx) != 0)
        return 0;
    const struct cover c = cover_of(fe, a, b);
    /* the nodes inner to both (a node n is inner to f0..f1 if f0 < n <= f1) */
    const int i0 = (c.f0 > m->f0 ? c.f0 : m->f0) + 1, i1 = c.f1 < m->f1 ? c.f1 : m->f1;
    if (!c.fast || i0 > i1) return 0;
    /* node n's DOFs are 3 (n - 1) .. 3 (n - 1) + 2 (the long track's end
     * node 0 has none) */
    const int d0 = 3 * (i0 - 1), d1 = 3 * (i1 - 1) + 2;
    if (rl->rl_lo < d0) memset(rl->rl_f + rl->rl_lo, 0, (size_t)(d0 - rl->rl_lo) * sizeof(double));
    if (rl->rl_hi > d1) memset(rl->rl_f + d1 + 1, 0, (size_t)(rl->rl_hi - d1) * sizeof(double));
    /* inner nodes of the new cover only (zero now): 0 + h + h */
    for (int n = c.f0 + 1; n <= c.f1; ++n) {
        if (n == i0) n = i1 + 1;
        if (n > c.f1) break;
        double *f = rl->rl_f + 3 * (n - 1);
        f[0] = (0.0 + hz) + hz;
        f[2] = (0.0 + hx) + hx;
    }
    /* the cover's end nodes (zero now): the fast path's one half each */
    double *f = rl->rl_f + 3 * (c.f0 - 1);
    f[0] += hz;
    f[2] += hx;
    f = rl->rl_f + 3 * c.f1;
    f[0] += hz;
    f[2] += hx;
    rl->rl_lo = 3 * (c.f0 - 1);
    rl->rl_hi = 3 * c.f1 + 2;
    lump_partial(it, &c, a, b, qz, qx);
    rl->lumped.f0 = c.f0;
    rl->lumped.f1 = c.f1;
    return 1;
}

void vtbi_rail_loads_at(vtb_integrator *it, double t, int ramp_off)
{
    struct vtbi_rail *rl = &it->rl;
    const struct vtb_fe *fe = &it->tp.fe;
    if (rl->rl_f == NULL) return;
    int n_on = 0;
    for (int k = 0; k < it->n_loads; ++k) n_on += ramp_factor(&it->loads[k], t, ramp_off) != 0.0;
    if (n_on == 1 && !fe->periodic) {
        /* one load on the long track (the codes' braking load moving with
         * the train): mostly only its ends' nodes change */
        for (int k = 0; k < it->n_loads; ++k) {
            const struct vtbi_rail_load *L = &it->loads[k];
            double r = ramp_factor(L, t, ramp_off);
            if (r == 0.0) continue;
            double a, b;
            load_range(it, L, &a, &b);
            a = fmax(a, 0.0);
            b = fmin(b, fe->length);
            if (a < b && relump(it, a, b, 0.5 * L->qz * r, 0.5 * L->qx * r)) return;
        }
    }
    if (rl->rl_lo <= rl->rl_hi)
        memset(rl->rl_f + rl->rl_lo, 0, (size_t)(rl->rl_hi - rl->rl_lo + 1) * sizeof(double));
    rl->rl_lo = fe->n_dof;
    rl->rl_hi = -1;
    rl->lumped.valid = 0;
    for (int k = 0; k < it->n_loads; ++k) {
        const struct vtbi_rail_load *L = &it->loads[k];
        double r = ramp_factor(L, t, ramp_off);
        if (r == 0.0) continue;
        /* one rail: half the load per metre of track */
        double qz = 0.5 * L->qz * r, qx = 0.5 * L->qx * r;
        double a, b;
        struct cover c;
        load_range(it, L, &a, &b);
        if (!fe->periodic) {
            a = fmax(a, 0.0);
            b = fmin(b, fe->length);
            if (a < b) {
                lump(it, a, b, qz, qx, &c);
                /* what relump() can start from next time */
                rl->lumped = (struct vtbi_lumped){n_on == 1 && c.fast, c.f0, c.f1,
                                                  -0.5 * fe->l * qz, 0.5 * fe->l * qx};
            }
            continue;
        }
        double len = b - a, s = fmod(a, fe->length);
        if (s < 0.0) s += fe->length;
        if (s + len <= fe->length) {
            lump(it, s, s + len, qz, qx, &c);
        } else {
            lump(it, s, fe->length, qz, qx, &c);
            lump(it, 0.0, s + len - fe->length, qz, qx, &c);
        }
    }
}
