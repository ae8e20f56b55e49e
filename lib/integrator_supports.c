/*
 * Bridge embedding (docs/bridge.md): the force each rail support transmits
 * to what is below, and the motion of the support bases a host prescribes,
 * which enters the track's right-hand side without refactoring.
 *
 * The supports are known from the track alone, so their count and
 * chainages can be read before init, and a base motion given before init
 * is kept (it->bs) until init's static equilibrium puts the rail on it.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"

/* How the track lays its supports out: count, spacing, ring or not. */
struct support_layout {
    int n;
    int periodic;
    double spacing, length;
};

static int support_layout(const vtb_integrator *it, struct support_layout *L)
{
    const vtb_track *t = it->tp.track;
    L->n = 0;
    L->periodic = t->kind == VTB_TRACK_CIRCULAR;
    L->spacing = t->p[VTB_TRACK_SPACING];
    L->length = t->p[VTB_TRACK_LENGTH];
    if (it->prepared) {
        L->n = it->tp.n_support;
        return VTB_OK;
    }
    if (t->kind == VTB_TRACK_RIGID) {
        L->n = 0;
        return VTB_OK;
    }
    /* as vtb_fe_build() lays the track out (it checks the same) */
    double ratio = L->length / L->spacing;
    long n_span = lround(ratio);
    if (n_span < 3 || fabs(ratio - (double)n_span) > 1e-6 * ratio || n_span > 10000000)
        return vtb_fail(it->err, VTB_E_INVALID,
                        "track length %g m must be a whole number (>= 3) of support spacings "
                        "%g m (it is %.6g)",
                        L->length, L->spacing, ratio);
    L->n = (int)(L->periodic ? n_span : n_span - 1);
    return VTB_OK;
}

/* VTB_OK if supports first .. first+n-1 exist (wrapping on the ring). */
static int check_range(const vtb_integrator *it, const struct support_layout *L, int first,
                       int n)
{
    if (L->n == 0) return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no supports");
    if (n < 0 || n > L->n || first < 0 || first >= L->n ||
        (!L->periodic && (long long)first + n > L->n))
        return vtb_fail(it->err, VTB_E_RANGE, "supports %d..%lld are outside 0..%d", first,
                        (long long)first + n - 1, L->n - 1);
    return VTB_OK;
}

/* The middle of the train: the car body's chainage for one car (before
 * init, where the options put it). */
static double train_middle(const vtb_integrator *it)
{
    if (it->n_cars == 0) return 0.5 * it->tp.track->p[VTB_TRACK_LENGTH]; /* 0..2L on the ring */
    const struct vtbi_car *lead = &it->cars[0], *last = &it->cars[it->n_cars - 1];
    if (it->prepared)
        return 0.5 * (vtbi_body_chainage(lead, DOF_XC) + vtbi_body_chainage(last, DOF_XC));
    double x = it->opt[VTB_OPT_START_CHAINAGE];
    return 0.5 * ((x + lead->body_offset) + (x + last->body_offset));
}

/* Chainage of support j: the long track's support j is node j+1 (its end
 * nodes are fixed), the ring's is node j, imaged within half a ring of the
 * train's middle xc. */
static double support_chainage(const struct support_layout *L, int j, double xc)
{
    double x = (L->periodic ? j : j + 1) * L->spacing;
    if (L->periodic) x += L->length * floor((xc - x) / L->length + 0.5);
    return x;
}

/* The forces support j transmits to its base (prepared integrator). */
static int support_force(const vtb_integrator *it, int j, double *fv, double *fl)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const double *p = it->tp.track->p;
    /* inside an iteration the forces are those of the current iterate */
    const double *u = it->in_iteration ? it->ts.u_new : it->ts.u;
    int node = it->tp.support_node[j];
    int rz = fe->node_dof[3 * node], rx = fe->node_dof[3 * node + 2];
    double vz = it->ts.ud[rz], vx = it->ts.ud[rx];
    if (it->in_iteration) {
        vz = vtbi_newmark_velocity(&it->nm, u[rz] - it->ts.u[rz], it->ts.ud[rz], it->ts.udd[rz]);
        vx = vtbi_newmark_velocity(&it->nm, u[rx] - it->ts.u[rx], it->ts.ud[rx], it->ts.udd[rx]);
    }
    /* base force vector = k b + c db: the spring and dashpot act on
     * rail minus base */
    /* the base motion of the state read: the one being iterated on
     * inside a step, else the one the last completed step used (a
     * motion set for the next step does not apply yet) */
    const double *bf = it->in_iteration ? it->ts.base_force : it->ts.base_force_old;
    double fz = p[VTB_TRACK_KZ1] * u[rz] + p[VTB_TRACK_CZ1] * vz - bf[rz];
    /* the factor's axial spring, less the law's correction (rail_law.h) */
    double fx = it->rl.k_fac * u[rx] + p[VTB_TRACK_CX1] * vx - bf[rx] -
                vtbi_rail_support_correction(it, j);
    if (!vtb_finite(fz) || !vtb_finite(fx))
        return vtb_fail(it->err, VTB_E_NUMERIC, "support %d force is not finite", j);
    *fv = -fz;
    *fl = fx;
    return VTB_OK;
}

/* Supports first .. first+n-1 (checked) into the arrays, any NULL. */
static int read_range(const vtb_integrator *it, const struct support_layout *L, int first,
                      int n, double *chainage, double *force_vertical,
                      double *force_longitudinal)
{
    double xc = chainage != NULL ? train_middle(it) : 0.0;
    int want_forces = force_vertical != NULL || force_longitudinal != NULL;
    for (int i = 0; i < n; ++i) {
        int j = first + i;
        if (j >= L->n) j -= L->n; /* the ring's range wraps */
        if (chainage != NULL) chainage[i] = support_chainage(L, j, xc);
        if (want_forces) {
            double fv = 0.0, fl = 0.0;
            int s = support_force(it, j, &fv, &fl);
            if (s != VTB_OK) return s;
            if (force_vertical != NULL) force_vertical[i] = fv;
            if (force_longitudinal != NULL) force_longitudinal[i] = fl;
        }
    }
    return VTB_OK;
}

int vtb_integrator_support_count(const vtb_integrator *it, int *n)
{
    if (it == NULL) return VTB_E_NULL;
    if (n == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_support_count: n is NULL");
    struct support_layout L;
    int s = support_layout(it, &L);
    if (s != VTB_OK) return s;
    *n = L.n;
    return VTB_OK;
}

int vtb_integrator_get_supports(const vtb_integrator *it, int n, double *chainage,
                                double *force_vertical, double *force_longitudinal)
{
    if (it == NULL) return VTB_E_NULL;
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (n != it->tp.n_support)
        return vtb_fail(it->err, VTB_E_RANGE,
                        "support arrays must hold all %d supports, got n = %d", it->tp.n_support,
                        n);
    if (n == 0) return VTB_OK;
    struct support_layout L;
    support_layout(it, &L);
    return read_range(it, &L, 0, n, chainage, force_vertical, force_longitudinal);
}

/* The range read's checks: layout, range, and forces only once prepared. */
static int check_read(const vtb_integrator *it, struct support_layout *L, int first, int n,
                      int wants_forces)
{
    int s = support_layout(it, L);
    if (s == VTB_OK) s = check_range(it, L, first, n);
    if (s == VTB_OK && wants_forces && !it->prepared)
        s = vtb_fail(it->err, VTB_E_STATE,
                     "support forces need a prepared integrator (vtb_integrator_init); before "
                     "init only the chainages can be read");
    return s;
}

int vtb_integrator_get_support_range(const vtb_integrator *it, int first, int n,
                                     double *chainage, double *force_vertical,
                                     double *force_longitudinal)
{
    if (it == NULL) return VTB_E_NULL;
    struct support_layout L;
    int s = check_read(it, &L, first, n, force_vertical != NULL || force_longitudinal != NULL);
    if (s != VTB_OK) return s;
    return read_range(it, &L, first, n, chainage, force_vertical, force_longitudinal);
}

int vtb_integrator_get_support_resultant(const vtb_integrator *it, int first, int n,
                                         double x_ref, double *force_vertical,
                                         double *force_longitudinal, double *moment)
{
    if (it == NULL) return VTB_E_NULL;
    if (!vtb_finite(x_ref))
        return vtb_fail(it->err, VTB_E_INVALID, "x_ref must be finite, got %g", x_ref);
    struct support_layout L;
    int s = check_read(it, &L, first, n, 1);
    if (s != VTB_OK) return s;
    double xc = train_middle(it);
    double sv = 0.0, sl = 0.0, sm = 0.0;
    for (int i = 0; i < n; ++i) {
        int j = first + i;
        if (j >= L.n) j -= L.n;
        double fv = 0.0, fl = 0.0;
        s = support_force(it, j, &fv, &fl);
        if (s != VTB_OK) return s;
        sv += fv;
        sl += fl;
        sm += fv * (support_chainage(&L, j, xc) - x_ref);
    }
    if (!vtb_finite(sm))
        return vtb_fail(it->err, VTB_E_NUMERIC, "support moment is not finite (%g)", sm);
    if (force_vertical != NULL) *force_vertical = sv;
    if (force_longitudinal != NULL) *force_longitudinal = sl;
    if (moment != NULL) *moment = sm;
    return VTB_OK;
}

/* ---- base motion in ------------------------------------------------------ */

/* The checks of a motion call: the range and the values. */
static int check_motion(vtb_integrator *it, struct support_layout *L, int first, int n,
                        const double *const arr[4])
{
    if (it->failed)
        return vtb_fail(it->err, VTB_E_STATE, "integrator failed earlier; reset it first");
    int s = support_layout(it, L);
    if (s != VTB_OK) return s;
    if (L->n == 0) return vtb_fail(it->err, VTB_E_STATE, "the rigid track has no supports to move");
    s = check_range(it, L, first, n);
    if (s != VTB_OK) return s;
    static const char *names[4] = {"z", "zd", "x", "xd"};
    for (int a = 0; a < 4; ++a)
        if (arr[a] != NULL)
            for (int j = 0; j < n; ++j) {
                double v = arr[a][j];
                double limit = a % 2 == 0 ? 1.0 : 100.0;
                if (!vtb_finite(v) || fabs(v) > limit)
                    return vtb_fail(it->err, VTB_E_INVALID,
                                    "support motion %s[%d] must be finite and within +-%g, got %g",
                                    names[a], j, limit, v);
            }
    return VTB_OK;
}

/* Widen the span of DOFs that may carry a base force. */
static void widen_base_span(vtb_integrator *it, int rz, int rx)
{
    int lo = rz < rx ? rz : rx, hi = rz > rx ? rz : rx;
    if (lo < it->ts.base_lo) it->ts.base_lo = lo;
    if (hi > it->ts.base_hi) it->ts.base_hi = hi;
}

/* Write supports first .. first+n-1 of the base motion: the track's
 * base-force vector once prepared, else the start's motion it->bs. */
static int write_motion(vtb_integrator *it, const struct support_layout *L, int first, int n,
                        const double *const arr[4])
{
    if (!it->prepared) {
        if (it->bs.zx == NULL) {
            it->bs.zx = calloc(4 * (size_t)L->n, sizeof(double));
            if (it->bs.zx == NULL)
                return vtb_fail(it->err, VTB_E_NOMEM, "support motion: out of memory");
            it->bs.n = L->n;
        }
        for (int i = 0; i < n; ++i) {
            int j = (first + i) % L->n;
            for (int a = 0; a < 4; ++a) it->bs.zx[4 * j + a] = arr[a] ? arr[a][i] : 0.0;
        }
        if (n > 0) it->bs.active = 1;
        return VTB_OK;
    }
    const double *p = it->tp.track->p;
    const double *z = arr[0], *zd = arr[1], *x = arr[2], *xd = arr[3];
    for (int j = 0; j < n; ++j) {
        int sj = (first + j) % it->tp.n_support;
        int node = it->tp.support_node[sj];
        int rz = it->tp.fe.node_dof[3 * node], rx = it->tp.fe.node_dof[3 * node + 2];
        widen_base_span(it, rz, rx);
        double bz = z ? z[j] : 0.0, bzd = zd ? zd[j] : 0.0, bx = x ? x[j] : 0.0,
               bxd = xd ? xd[j] : 0.0;
        it->ts.base_force[rz] = p[VTB_TRACK_KZ1] * bz + p[VTB_TRACK_CZ1] * bzd;
        it->ts.base_force[rx] = it->rl.k_fac * bx + p[VTB_TRACK_CX1] * bxd;
        it->rl.base_x[sj] = bx; /* the laws' relative displacement, statics */
        it->rl.base_z[sj] = bz;
    }
    if (n > 0) {
        it->ts.base_active = 1;
        it->ts.base_dirty = 1;
    }
    return VTB_OK;
}

/* Every support fixed ground again: the base forces are zero outside their
 * span, so only the span is cleared. */
static void clear_motion(vtb_integrator *it)
{
    if (it->prepared) {
        if (it->ts.base_lo <= it->ts.base_hi) {
            memset(it->ts.base_force + it->ts.base_lo, 0,
                   (size_t)(it->ts.base_hi - it->ts.base_lo + 1) * sizeof(double));
            vtbi_rail_clear_base(it, it->ts.base_lo, it->ts.base_hi);
        }
        it->ts.base_lo = INT_MAX;
        it->ts.base_hi = -1;
        it->ts.base_active = 0;
        it->ts.base_dirty = 1;
    } else {
        if (it->bs.zx != NULL) memset(it->bs.zx, 0, 4 * (size_t)it->bs.n * sizeof(double));
        it->bs.active = 0;
    }
}

/* set_support_motion (replace_all: the supports outside the range become
 * fixed ground) and update_support_motion (they keep their motion): the
 * range is checked first, and nothing changes if the check fails. */
static int write_checked_motion(vtb_integrator *it, int first, int n, const double *z,
                                const double *zd, const double *x, const double *xd,
                                int replace_all)
{
    if (it == NULL) return VTB_E_NULL;
    const double *const arr[4] = {z, zd, x, xd};
    struct support_layout L;
    int s = check_motion(it, &L, first, n, arr);
    if (s != VTB_OK) return s;
    if (replace_all) clear_motion(it);
    s = write_motion(it, &L, first, n, arr);
    if (s != VTB_OK) return s;
    it->err[0] = '\0';
    return VTB_OK;
}

int vtb_integrator_set_support_motion(vtb_integrator *it, int first, int n, const double *z,
                                      const double *zd, const double *x, const double *xd)
{
    return write_checked_motion(it, first, n, z, zd, x, xd, 1);
}

int vtb_integrator_update_support_motion(vtb_integrator *it, int first, int n, const double *z,
                                         const double *zd, const double *x, const double *xd)
{
    return write_checked_motion(it, first, n, z, zd, x, xd, 0);
}

/* ---- the start's base motion (init) --------------------------------------- */

void vtbi_apply_start_base_motion(vtb_integrator *it)
{
    it->ts.base_lo = it->ts.base_lo_old = INT_MAX; /* no base force yet */
    it->ts.base_hi = it->ts.base_hi_old = -1;
    if (!it->bs.active || !it->tp.has_track) return;
    const double *p = it->tp.track->p;
    for (int j = 0; j < it->tp.n_support && j < it->bs.n; ++j) {
        const double *b = &it->bs.zx[4 * j];
        int node = it->tp.support_node[j];
        int rz = it->tp.fe.node_dof[3 * node], rx = it->tp.fe.node_dof[3 * node + 2];
        it->ts.base_force[rz] = p[VTB_TRACK_KZ1] * b[0] + p[VTB_TRACK_CZ1] * b[1];
        it->ts.base_force[rx] = it->rl.k_fac * b[2] + p[VTB_TRACK_CX1] * b[3];
        it->rl.base_z[j] = b[0];
        it->rl.base_x[j] = b[2];
        widen_base_span(it, rz, rx);
    }
    it->ts.base_lo_old = it->ts.base_lo;
    it->ts.base_hi_old = it->ts.base_hi;
    size_t bytes = (size_t)(it->tp.fe.n_dof + 1) * sizeof(double);
    memcpy(it->ts.base_force_old, it->ts.base_force, bytes);
    it->ts.base_active = it->ts.base_active_old = 1;
    it->ts.base_dirty = 1;
}

void vtbi_add_start_base_statics(const vtb_integrator *it, double *rhs)
{
    if (!it->bs.active || !it->tp.has_track) return;
    const double *p = it->tp.track->p;
    for (int j = 0; j < it->tp.n_support && j < it->bs.n; ++j) {
        const double *b = &it->bs.zx[4 * j];
        int node = it->tp.support_node[j];
        int rz = it->tp.fe.node_dof[3 * node], rx = it->tp.fe.node_dof[3 * node + 2];
        rhs[rz] += p[VTB_TRACK_KZ1] * b[0];
        rhs[rx] += it->rl.k_fac * b[2];
    }
}
