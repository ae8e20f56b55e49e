/*
 * coupling.c - libvtbstruct's decks coupled to a libvtbrake integrator
 * through its public support calls: the strongly coupled static solve and
 * the staggered (or strong) Newmark step (vtbstruct.h, docs/structures.md).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "struct_impl.h"

#define MAX_DECKS 64
#define CHAINAGE_TOL 1e-9

struct cdeck {
    vtbs_deck *d;
    int first, count;
    struct vtbs_probe *pr;      /* each support at the rail level */
    struct vtbs_probe ends[2];  /* the deck's ends at the rail level */
    double *fv, *fl, *fv_used, *fl_used, *bx, *bz, *bxd, *bzd, *urel;
    double *rx, *rz, *rx_old, *rz_old; /* the static iteration's residuals */
    double *Kc; /* K + B' S B, factored */
    double fx_max[VTBS_MAX_BEARINGS], fx_min[VTBS_MAX_BEARINGS];
    double end_max, rel_max;
    int dynamic_ready;
};

struct vtbs_coupling {
    vtb_integrator *it;
    int n;
    struct cdeck cd[MAX_DECKS];
    double sx, sz;
    int strong;
    double strong_tol;
    int envelope_empty;
    int (*restart)(void *);
    void *restart_user;
    char err[VTBS_ERR_LEN];
};

static int lib_fail(vtbs_coupling *c, int st, const char *what)
{
    return vtbs_fail(c->err, VTBS_E_LIBRARY, "%s: %s (%s)", what, vtb_strerror(st),
                     vtb_integrator_errmsg(c->it));
}

const char *vtbs_coupling_errmsg(const vtbs_coupling *c) { return c == NULL ? "NULL coupling" : c->err; }

static void free_cdeck(struct cdeck *k)
{
    free(k->pr);
    free(k->fv);
    free(k->Kc);
    if (k->d != NULL) k->d->coupled = 0;
}

void vtbs_coupling_free(vtbs_coupling *c)
{
    if (c == NULL) return;
    if (c->strong) vtb_integrator_set_iteration_callback(c->it, NULL, NULL);
    for (int i = 0; i < c->n; ++i) free_cdeck(&c->cd[i]);
    free(c);
}

/* The supports' base motion of deck k from the state u, ud (NULL: rest). */
static void deck_motion(struct cdeck *k, const double *u, const double *ud)
{
    for (int i = 0; i < k->count; ++i) {
        const struct vtbs_probe *p = &k->pr[i];
        k->bx[i] = vtbs_probe_dot(p, p->cx, u);
        k->bz[i] = vtbs_probe_dot(p, p->cz, u);
        k->bxd[i] = ud ? vtbs_probe_dot(p, p->cx, ud) : 0.0;
        k->bzd[i] = ud ? vtbs_probe_dot(p, p->cz, ud) : 0.0;
    }
}

static int hand_motion(vtbs_coupling *c, struct cdeck *k)
{
    if (k->count == 0) return VTBS_OK;
    int st = vtb_integrator_update_support_motion(c->it, k->first, k->count, k->bz, k->bzd, k->bx,
                                                  k->bxd);
    return st == VTB_OK ? VTBS_OK : lib_fail(c, st, "update_support_motion");
}

static int read_forces(vtbs_coupling *c, struct cdeck *k)
{
    if (k->count == 0) return VTBS_OK;
    int st = vtb_integrator_get_support_range(c->it, k->first, k->count, NULL, k->fv, k->fl);
    return st == VTB_OK ? VTBS_OK : lib_fail(c, st, "get_support_range");
}

/* Deck i's static stiffness with the shifts on its supports, factored:
 * K + B' S B. */
static int shifted_stiffness(vtbs_coupling *c, int i)
{
    struct cdeck *k = &c->cd[i];
    const vtbs_deck *d = k->d;
    memcpy(k->Kc, d->K, (size_t)d->n_dof * (VTBS_BW + 1) * sizeof(double));
    for (int s = 0; s < k->count; ++s) {
        const struct vtbs_probe *p = &k->pr[s];
        for (int a = 0; a < 6; ++a)
            for (int b = a; b < 6; ++b)
                vtbs_band_add(k->Kc, p->dof0 + a, p->dof0 + b,
                              c->sx * p->cx[a] * p->cx[b] + c->sz * p->cz[a] * p->cz[b]);
    }
    if (vtbs_band_factor(d->n_dof, k->Kc) != 0)
        return vtbs_fail(c->err, VTBS_E_SINGULAR, "deck %d: shifted stiffness not positive definite", i);
    return VTBS_OK;
}

int vtbs_coupling_create(vtb_integrator *it, const vtb_track *track, int n,
                         vtbs_deck *const *decks, vtbs_coupling **out)
{
    if (out == NULL) return VTBS_E_NULL;
    *out = NULL;
    if (it == NULL || track == NULL || decks == NULL) return VTBS_E_NULL;
    if (n < 1 || n > MAX_DECKS) return VTBS_E_INVALID;
    int kind = -1;
    if (vtb_track_kind(track, &kind) != VTB_OK || kind != VTB_TRACK_LONG) return VTBS_E_INVALID;
    for (int i = 0; i < n; ++i) {
        if (decks[i] == NULL) return VTBS_E_NULL;
        if (decks[i]->coupled) return VTBS_E_STATE;
        for (int j = 0; j < i; ++j)
            if (decks[j] == decks[i]) return VTBS_E_INVALID;
    }
    vtbs_coupling *c = calloc(1, sizeof *c);
    if (c == NULL) return VTBS_E_NOMEM;
    c->it = it;
    c->envelope_empty = 1;
    /* the shifts: the track's largest elastic support stiffness */
    int law = 0;
    double u0 = 0, unl = 0, ld = 0, spacing = 0, kx1 = 0, kz1 = 0;
    if (vtb_track_get_resistance(track, &law, &u0, &unl, &ld) != VTB_OK ||
        vtb_track_get(track, VTB_TRACK_SPACING, &spacing) != VTB_OK ||
        vtb_track_get(track, VTB_TRACK_KX1, &kx1) != VTB_OK ||
        vtb_track_get(track, VTB_TRACK_KZ1, &kz1) != VTB_OK) {
        free(c);
        return VTBS_E_INVALID;
    }
    c->sx = law == VTB_RESISTANCE_LINEAR ? kx1 : fmax(unl, ld) * 0.5 * spacing / u0;
    c->sz = kz1;
    /* the supports' chainages */
    int ns = 0, st = vtb_integrator_support_count(it, &ns);
    double *xs = st == VTB_OK ? malloc((size_t)(ns > 0 ? ns : 1) * sizeof(double)) : NULL;
    if (st != VTB_OK || xs == NULL ||
        (ns > 0 && vtb_integrator_get_support_range(it, 0, ns, xs, NULL, NULL) != VTB_OK)) {
        free(xs);
        free(c);
        return st != VTB_OK ? VTBS_E_LIBRARY : VTBS_E_NOMEM;
    }
    double dt = 0, beta = 0, gamma = 0;
    vtb_integrator_get_option(it, VTB_OPT_DT, &dt);
    vtb_integrator_get_option(it, VTB_OPT_BETA, &beta);
    vtb_integrator_get_option(it, VTB_OPT_GAMMA, &gamma);
    int rc = VTBS_OK;
    c->n = n;
    for (int i = 0; i < n && rc == VTBS_OK; ++i) {
        struct cdeck *k = &c->cd[i];
        vtbs_deck *d = decks[i];
        k->d = d;
        rc = vtbs_deck_prepare(d);
        if (rc != VTBS_OK) {
            vtbs_fail(c->err, rc, "deck %d: %s", i, d->err);
            k->d = NULL;
            break;
        }
        d->coupled = 1;
        double x0 = d->x_begin, x1 = d->x_begin + d->length;
        /* another deck ending where this one begins keeps the joint's pad;
         * overlapping decks are refused */
        int behind = 0;
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            double y0 = decks[j]->x_begin, y1 = y0 + decks[j]->length;
            if (y0 < x1 - CHAINAGE_TOL && x0 < y1 - CHAINAGE_TOL) {
                rc = vtbs_fail(c->err, VTBS_E_INVALID, "decks %d and %d overlap", i, j);
                break;
            }
            if (fabs(y1 - x0) <= CHAINAGE_TOL) behind = 1;
        }
        if (rc != VTBS_OK) break;
        k->first = -1;
        for (int s = 0; s < ns; ++s) {
            int in = xs[s] <= x1 + CHAINAGE_TOL &&
                     (behind ? xs[s] > x0 + CHAINAGE_TOL : xs[s] >= x0 - CHAINAGE_TOL);
            if (in) {
                if (k->first < 0) k->first = s;
                k->count++;
            }
        }
        if (k->first < 0) k->first = 0;
        int m = k->count > 0 ? k->count : 1;
        k->pr = malloc((size_t)m * sizeof *k->pr);
        k->fv = calloc((size_t)m * 13, sizeof(double));
        k->Kc = malloc((size_t)d->n_dof * (VTBS_BW + 1) * sizeof(double));
        if (k->pr == NULL || k->fv == NULL || k->Kc == NULL) {
            rc = vtbs_fail(c->err, VTBS_E_NOMEM, "out of memory");
            break;
        }
        k->fl = k->fv + m;
        k->fv_used = k->fl + m;
        k->fl_used = k->fv_used + m;
        k->bx = k->fl_used + m;
        k->bz = k->bx + m;
        k->bxd = k->bz + m;
        k->bzd = k->bxd + m;
        k->urel = k->bzd + m;
        k->rx = k->urel + m;
        k->rz = k->rx + m;
        k->rx_old = k->rz + m;
        k->rz_old = k->rx_old + m;
        for (int s = 0; s < k->count; ++s) {
            double x = xs[k->first + s];
            if (x < x0) x = x0;
            if (x > x1) x = x1;
            vtbs_deck_probe(d, x, d->h, &k->pr[s]);
        }
        vtbs_deck_probe(d, x0, d->h, &k->ends[0]);
        vtbs_deck_probe(d, x1, d->h, &k->ends[1]);
        rc = shifted_stiffness(c, i);
        if (rc != VTBS_OK) break;
        rc = vtbs_deck_newmark_setup(d, dt, beta, gamma);
        if (rc != VTBS_OK) {
            vtbs_fail(c->err, rc, "deck %d: %s", i, d->err);
            break;
        }
        deck_motion(k, d->q, d->qd);
        vtbs_deck_external(d);
        vtbs_deck_energy_reset(d);
        rc = hand_motion(c, k);
    }
    free(xs);
    if (rc != VTBS_OK) {
        vtbs_coupling_free(c);
        return rc;
    }
    *out = c;
    return VTBS_OK;
}

int vtbs_coupling_reset(vtbs_coupling *c)
{
    if (c == NULL) return VTBS_E_NULL;
    for (int i = 0; i < c->n; ++i) {
        struct cdeck *k = &c->cd[i];
        vtbs_deck *d = k->d;
        const size_t b = (size_t)d->n_dof * sizeof(double);
        memset(d->q, 0, b);
        memset(d->qd, 0, b);
        memset(d->qdd, 0, b);
        vtbs_deck_energy_reset(d);
        deck_motion(k, d->q, d->qd);
        int rc = hand_motion(c, k);
        if (rc != VTBS_OK) return rc;
    }
    return VTBS_OK;
}

int vtbs_coupling_set_restart(vtbs_coupling *c, int (*restart)(void *), void *user)
{
    if (c == NULL) return VTBS_E_NULL;
    c->restart = restart;
    c->restart_user = user;
    return VTBS_OK;
}

static const struct cdeck *deck_of(const vtbs_coupling *c, int deck, int *status);

int vtbs_coupling_get_motion(const vtbs_coupling *c, int deck, double *x, double *z)
{
    int st;
    const struct cdeck *k = deck_of(c, deck, &st);
    if (k == NULL) return st;
    if (x) memcpy(x, k->bx, (size_t)k->count * sizeof(double));
    if (z) memcpy(z, k->bz, (size_t)k->count * sizeof(double));
    return VTBS_OK;
}

/* The track's static solve on the motion in bx, bz (restarted first if
 * the caller asked). */
static int track_solve(vtbs_coupling *c)
{
    if (c->restart != NULL) {
        if (c->restart(c->restart_user) != 0)
            return vtbs_fail(c->err, VTBS_E_LIBRARY, "solve_static: the restart callback failed");
        for (int i = 0; i < c->n; ++i) {
            int rc = hand_motion(c, &c->cd[i]);
            if (rc != VTBS_OK) return rc;
        }
    }
    int st = vtb_integrator_solve_static(c->it);
    return st == VTB_OK ? VTBS_OK : lib_fail(c, st, "solve_static");
}

int vtbs_coupling_set_shift(vtbs_coupling *c, double kx, double kz)
{
    if (c == NULL) return VTBS_E_NULL;
    if (!(kx > 0.0) || !(kz > 0.0) || !isfinite(kx) || !isfinite(kz))
        return vtbs_fail(c->err, VTBS_E_INVALID, "shift: kx %g, kz %g (> 0, finite)", kx, kz);
    c->sx = kx;
    c->sz = kz;
    for (int i = 0; i < c->n; ++i) {
        int rc = shifted_stiffness(c, i);
        if (rc != VTBS_OK) return rc;
    }
    return VTBS_OK;
}

/* The envelope takes the present state in. */
static int envelope_update(vtbs_coupling *c)
{
    for (int i = 0; i < c->n; ++i) {
        struct cdeck *k = &c->cd[i];
        vtbs_deck *d = k->d;
        for (int b = 0; b < d->n_bearings; ++b) {
            double fx = 0.0;
            vtbs_deck_bearing_force(d, b, &fx, NULL);
            if (c->envelope_empty || fx > k->fx_max[b]) k->fx_max[b] = fx;
            if (c->envelope_empty || fx < k->fx_min[b]) k->fx_min[b] = fx;
        }
        double e0 = fabs(vtbs_probe_dot(&k->ends[0], k->ends[0].cx, d->q));
        double e1 = fabs(vtbs_probe_dot(&k->ends[1], k->ends[1].cx, d->q));
        double rel = 0.0;
        if (k->count > 0) {
            int st = vtb_integrator_get_support_slip_range(c->it, k->first, k->count, k->urel, NULL, NULL);
            if (st != VTB_OK) return lib_fail(c, st, "get_support_slip_range");
            for (int s = 0; s < k->count; ++s) rel = fmax(rel, fabs(k->urel[s]));
        }
        if (c->envelope_empty) k->end_max = k->rel_max = 0.0;
        k->end_max = fmax(k->end_max, fmax(e0, e1));
        k->rel_max = fmax(k->rel_max, rel);
    }
    c->envelope_empty = 0;
    return VTBS_OK;
}

int vtbs_coupling_reset_envelope(vtbs_coupling *c)
{
    if (c == NULL) return VTBS_E_NULL;
    c->envelope_empty = 1;
    for (int i = 0; i < c->n; ++i) {
        struct cdeck *k = &c->cd[i];
        memset(k->fx_max, 0, sizeof k->fx_max);
        memset(k->fx_min, 0, sizeof k->fx_min);
        k->end_max = k->rel_max = 0.0;
    }
    return VTBS_OK;
}

int vtbs_coupling_solve_static(vtbs_coupling *c, double tol, int max_iter, int *iterations)
{
    if (c == NULL) return VTBS_E_NULL;
    if (!(tol > 0.0) || !isfinite(tol) || max_iter < 1)
        return vtbs_fail(c->err, VTBS_E_INVALID, "solve_static: tol %g (> 0), max_iter %d (>= 1)", tol,
                         max_iter);
    if (iterations) *iterations = 0;
    for (int i = 0; i < c->n; ++i) {
        vtbs_deck *d = c->cd[i].d;
        vtbs_deck_external(d);
        memset(d->qd, 0, (size_t)d->n_dof * sizeof(double));
        memset(d->qdd, 0, (size_t)d->n_dof * sizeof(double));
        deck_motion(&c->cd[i], d->q, NULL);
        int rc = hand_motion(c, &c->cd[i]);
        if (rc != VTBS_OK) return rc;
    }
    int rc0 = track_solve(c);
    if (rc0 != VTBS_OK) return rc0;
    double delta = INFINITY, omega = 1.0;
    int iter;
    for (iter = 1; iter <= max_iter; ++iter) {
        /* the fixed-point map: the decks' shifted solve under the forces
         * of the last track solve, into rhs; its residual r = B q_new - b */
        delta = 0.0;
        double rr = 0.0, rd = 0.0; /* r_old . (r - r_old), |r - r_old|^2 */
        for (int i = 0; i < c->n; ++i) {
            struct cdeck *k = &c->cd[i];
            vtbs_deck *d = k->d;
            int rc = read_forces(c, k);
            if (rc != VTBS_OK) return rc;
            memcpy(d->rhs, d->f_ext, (size_t)d->n_dof * sizeof(double));
            for (int s = 0; s < k->count; ++s)
                vtbs_probe_load(&k->pr[s], k->fl[s] + c->sx * k->bx[s], -k->fv[s] + c->sz * k->bz[s],
                                d->rhs);
            vtbs_band_solve(d->n_dof, k->Kc, d->rhs);
            for (int s = 0; s < k->count; ++s) {
                const struct vtbs_probe *p = &k->pr[s];
                k->rx[s] = vtbs_probe_dot(p, p->cx, d->rhs) - k->bx[s];
                k->rz[s] = vtbs_probe_dot(p, p->cz, d->rhs) - k->bz[s];
                delta = fmax(delta, fmax(fabs(k->rx[s]), fabs(k->rz[s])));
                double ex = k->rx[s] - k->rx_old[s], ez = k->rz[s] - k->rz_old[s];
                rr += k->rx_old[s] * ex + k->rz_old[s] * ez;
                rd += ex * ex + ez * ez;
            }
        }
        /* With a restart every iterate is one track solve from the same
         * state, so the iteration's path does not matter and Irons-Tuck
         * (Aitken) relaxation may speed it up; without one the plain
         * monotone iteration (omega = 1) keeps the plastic path monotone. */
        if (c->restart != NULL && iter > 1 && rd > 0.0) {
            omega = -omega * rr / rd;
            omega = fmin(fmax(omega, 0.1), 10.0);
        } else {
            omega = 1.0;
        }
        for (int i = 0; i < c->n; ++i) {
            struct cdeck *k = &c->cd[i];
            vtbs_deck *d = k->d;
            for (int j = 0; j < d->n_dof; ++j) d->q[j] += omega * (d->rhs[j] - d->q[j]);
            for (int s = 0; s < k->count; ++s) {
                const struct vtbs_probe *p = &k->pr[s];
                k->bx[s] = vtbs_probe_dot(p, p->cx, d->q);
                k->bz[s] = vtbs_probe_dot(p, p->cz, d->q);
                k->bxd[s] = k->bzd[s] = 0.0;
                k->rx_old[s] = k->rx[s];
                k->rz_old[s] = k->rz[s];
            }
            int rc = hand_motion(c, k);
            if (rc != VTBS_OK) return rc;
        }
        rc0 = track_solve(c);
        if (rc0 != VTBS_OK) return rc0;
        if (!isfinite(delta))
            return vtbs_fail(c->err, VTBS_E_CONVERGENCE, "solve_static: the iteration diverged");
        if (delta <= tol) break;
    }
    if (iterations) *iterations = iter > max_iter ? max_iter : iter;
    for (int i = 0; i < c->n; ++i) vtbs_deck_energy_reset(c->cd[i].d);
    int rc = envelope_update(c);
    if (rc != VTBS_OK) return rc;
    if (iter > max_iter)
        return vtbs_fail(c->err, VTBS_E_CONVERGENCE,
                         "solve_static: the supports' base motion still moved by %g m (tol %g m) "
                         "after %d iterations",
                         delta, tol, max_iter);
    return VTBS_OK;
}

/* Trial steps of every deck under the forces in fv, fl; their motion
 * handed over. */
static int trial_all(vtbs_coupling *c)
{
    for (int i = 0; i < c->n; ++i) {
        struct cdeck *k = &c->cd[i];
        vtbs_deck *d = k->d;
        memset(d->rhs, 0, (size_t)d->n_dof * sizeof(double));
        for (int s = 0; s < k->count; ++s) vtbs_probe_load(&k->pr[s], k->fl[s], -k->fv[s], d->rhs);
        vtbs_deck_trial(d);
        deck_motion(k, d->tq, d->tqd);
        int rc = hand_motion(c, k);
        if (rc != VTBS_OK) return rc;
        memcpy(k->fv_used, k->fv, (size_t)k->count * sizeof(double));
        memcpy(k->fl_used, k->fl, (size_t)k->count * sizeof(double));
    }
    return VTBS_OK;
}

static int strong_callback(vtb_integrator *it, int iteration, void *user)
{
    (void)it;
    (void)iteration;
    vtbs_coupling *c = user;
    double change = 0.0;
    for (int i = 0; i < c->n; ++i) {
        struct cdeck *k = &c->cd[i];
        if (read_forces(c, k) != VTBS_OK) return -1;
        for (int s = 0; s < k->count; ++s)
            change = fmax(change, fmax(fabs(k->fv[s] - k->fv_used[s]), fabs(k->fl[s] - k->fl_used[s])));
    }
    if (change <= c->strong_tol) return 0;
    return trial_all(c) == VTBS_OK ? 1 : -1;
}

int vtbs_coupling_set_strong(vtbs_coupling *c, int on, double tol)
{
    if (c == NULL) return VTBS_E_NULL;
    if (on && (!(tol > 0.0) || !isfinite(tol)))
        return vtbs_fail(c->err, VTBS_E_INVALID, "set_strong: tol %g (> 0)", tol);
    int st = vtb_integrator_set_iteration_callback(c->it, on ? strong_callback : NULL, on ? c : NULL);
    if (st != VTB_OK) return lib_fail(c, st, "set_iteration_callback");
    c->strong = on != 0;
    c->strong_tol = tol;
    return VTBS_OK;
}

int vtbs_coupling_step(vtbs_coupling *c, int64_t *taken)
{
    if (c == NULL) return VTBS_E_NULL;
    if (taken) *taken = 0;
    for (int i = 0; i < c->n; ++i) {
        vtbs_deck_external(c->cd[i].d);
        int rc = read_forces(c, &c->cd[i]);
        if (rc != VTBS_OK) return rc;
    }
    int rc = trial_all(c);
    if (rc != VTBS_OK) return rc;
    int64_t n = 0;
    int st = vtb_integrator_advance(c->it, 1, &n);
    if (st != VTB_OK) return lib_fail(c, st, "advance");
    if (n == 1) {
        for (int i = 0; i < c->n; ++i) vtbs_deck_commit(c->cd[i].d);
        rc = envelope_update(c);
        if (rc != VTBS_OK) return rc;
    }
    if (taken) *taken = n;
    return VTBS_OK;
}

/* Deck `deck` of c, or NULL with *status set. */
static const struct cdeck *deck_of(const vtbs_coupling *c, int deck, int *status)
{
    *status = c == NULL ? VTBS_E_NULL : (deck < 0 || deck >= c->n ? VTBS_E_RANGE : VTBS_OK);
    return *status == VTBS_OK ? &c->cd[deck] : NULL;
}

int vtbs_coupling_bearing_envelope(const vtbs_coupling *c, int deck, int bearing, double *fx_max,
                                   double *fx_min)
{
    int st;
    const struct cdeck *k = deck_of(c, deck, &st);
    if (k == NULL) return st;
    if (bearing < 0 || bearing >= k->d->n_bearings) return VTBS_E_RANGE;
    if (fx_max) *fx_max = k->fx_max[bearing];
    if (fx_min) *fx_min = k->fx_min[bearing];
    return VTBS_OK;
}

int vtbs_coupling_deck_envelope(const vtbs_coupling *c, int deck, double *end_max, double *rel_max)
{
    int st;
    const struct cdeck *k = deck_of(c, deck, &st);
    if (k == NULL) return st;
    if (end_max) *end_max = k->end_max;
    if (rel_max) *rel_max = k->rel_max;
    return VTBS_OK;
}

int vtbs_coupling_support_range(const vtbs_coupling *c, int deck, int *first, int *count)
{
    int st;
    const struct cdeck *k = deck_of(c, deck, &st);
    if (k == NULL) return st;
    if (first) *first = k->first;
    if (count) *count = k->count;
    return VTBS_OK;
}
