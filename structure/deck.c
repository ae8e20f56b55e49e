/*
 * deck.c - libvtbstruct's deck: Euler-Bernoulli beam elements with axial
 * and bending DOFs on bearings, its statics and its Newmark step
 * (vtbstruct.h, docs/structures.md).
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "struct_impl.h"

#define PI 3.14159265358979323846

const char *vtbs_strerror(int status)
{
    switch (status) {
    case VTBS_OK: return "ok";
    case VTBS_E_NULL: return "NULL argument";
    case VTBS_E_INVALID: return "invalid argument";
    case VTBS_E_KEY: return "unknown key";
    case VTBS_E_RANGE: return "out of range";
    case VTBS_E_NOMEM: return "out of memory";
    case VTBS_E_STATE: return "not allowed in this state";
    case VTBS_E_SINGULAR: return "structure not restrained";
    case VTBS_E_CONVERGENCE: return "no convergence";
    case VTBS_E_LIBRARY: return "libvtbrake call failed";
    default: return "unknown status";
    }
}

int vtbs_fail(char *err, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, VTBS_ERR_LEN, fmt, ap);
    va_end(ap);
    return status;
}

/* ---- symmetric band matrices: a[i * (BW + 1) + k] = A(i, i + k) ---------- */

void vtbs_band_matvec(int n, const double *a, const double *x, double *y)
{
    for (int i = 0; i < n; ++i) y[i] = 0.0;
    for (int i = 0; i < n; ++i) {
        const double *r = &a[i * (VTBS_BW + 1)];
        y[i] += r[0] * x[i];
        for (int k = 1; k <= VTBS_BW && i + k < n; ++k) {
            y[i] += r[k] * x[i + k];
            y[i + k] += r[k] * x[i];
        }
    }
}

/* In-place banded Cholesky, A = U'U; -1 if A is not (numerically)
 * positive definite. */
int vtbs_band_factor(int n, double *a)
{
    for (int j = 0; j < n; ++j) {
        const double a_jj = a[j * (VTBS_BW + 1)];
        double d = a_jj;
        for (int k = 1; k <= VTBS_BW && j - k >= 0; ++k) {
            double l = a[(j - k) * (VTBS_BW + 1) + k];
            d -= l * l;
        }
        /* a pivot lost to round-off against its own diagonal is a free
         * mode (a beam without a fixed bearing slides), not a stiffness */
        if (!(d > 1e-10 * a_jj) || !isfinite(d)) return -1;
        d = sqrt(d);
        a[j * (VTBS_BW + 1)] = d;
        for (int r = 1; r <= VTBS_BW && j + r < n; ++r) {
            double s = a[j * (VTBS_BW + 1) + r];
            for (int k = 1; k + r <= VTBS_BW && j - k >= 0; ++k)
                s -= a[(j - k) * (VTBS_BW + 1) + k + r] * a[(j - k) * (VTBS_BW + 1) + k];
            a[j * (VTBS_BW + 1) + r] = s / d;
        }
    }
    return 0;
}

void vtbs_band_solve(int n, const double *a, double *b)
{
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 1; k <= VTBS_BW && i - k >= 0; ++k) s -= a[(i - k) * (VTBS_BW + 1) + k] * b[i - k];
        b[i] = s / a[i * (VTBS_BW + 1)];
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int k = 1; k <= VTBS_BW && i + k < n; ++k) s -= a[i * (VTBS_BW + 1) + k] * b[i + k];
        b[i] = s / a[i * (VTBS_BW + 1)];
    }
}

/* A(i, j) += v for the symmetric band (either triangle given). */
void vtbs_band_add(double *a, int i, int j, double v)
{
    if (j < i) {
        int t = i;
        i = j;
        j = t;
    }
    a[i * (VTBS_BW + 1) + (j - i)] += v;
}

/* ---- create, data ------------------------------------------------------ */

int vtbs_deck_create(double x_begin, int n_spans, const double *spans, int continuous,
                     vtbs_deck **out)
{
    if (out == NULL || spans == NULL) return VTBS_E_NULL;
    *out = NULL;
    if (!isfinite(x_begin) || n_spans < 1 || n_spans > VTBS_MAX_SPANS) return VTBS_E_INVALID;
    for (int i = 0; i < n_spans; ++i)
        if (!(spans[i] > 0.0) || !isfinite(spans[i])) return VTBS_E_INVALID;
    vtbs_deck *d = calloc(1, sizeof *d);
    if (d == NULL) return VTBS_E_NOMEM;
    d->x_begin = x_begin;
    d->n_spans = n_spans;
    d->continuous = continuous != 0;
    d->pier[0] = 0.0;
    for (int i = 0; i < n_spans; ++i) {
        d->span[i] = spans[i];
        d->pier[i + 1] = d->pier[i] + spans[i];
    }
    d->length = d->pier[n_spans];
    d->ea = 3.5e11;
    d->ei = 1e12;
    d->mass = 2e4;
    d->zeta = 0.02;
    d->f_1 = 2.0;
    d->f_2 = 30.0;
    d->h = 0.0;
    d->e = 0.0;
    d->share = 0.5;
    d->dT = 0.0;
    d->alpha = 1e-5;
    d->el_len = 0.6;
    *out = d;
    return VTBS_OK;
}

void vtbs_deck_free(vtbs_deck *d)
{
    if (d == NULL) return;
    free(d->node_x);
    free(d->el_node);
    free(d->K);
    free(d->M);
    free(d->Kst);
    free(d->Keff);
    free(d->vec);
    free(d->loads);
    free(d);
}

int vtbs_deck_set(vtbs_deck *d, int key, double v)
{
    if (d == NULL) return VTBS_E_NULL;
    if (!isfinite(v)) return vtbs_fail(d->err, VTBS_E_INVALID, "deck: value not finite");
    if (key == VTBS_TEMPERATURE_CHANGE) {
        d->dT = v;
        return VTBS_OK;
    }
    if (key < VTBS_EA || key > VTBS_ELEMENT_LENGTH)
        return vtbs_fail(d->err, VTBS_E_KEY, "deck: unknown key %d", key);
    if (d->prepared)
        return vtbs_fail(d->err, VTBS_E_STATE, "deck: data set after the deck was solved or coupled");
    int ok = 1;
    switch (key) {
    case VTBS_EA: ok = v > 0.0; d->ea = v; break;
    case VTBS_EI: ok = v > 0.0; d->ei = v; break;
    case VTBS_MASS: ok = v > 0.0; d->mass = v; break;
    case VTBS_DAMPING_RATIO: ok = v >= 0.0 && v < 1.0; d->zeta = v; break;
    case VTBS_DAMPING_F1: ok = v > 0.0; d->f_1 = v; break;
    case VTBS_DAMPING_F2: ok = v > 0.0; d->f_2 = v; break;
    case VTBS_RAIL_ABOVE_NA: ok = v >= 0.0; d->h = v; break;
    case VTBS_BEARINGS_BELOW_NA: ok = v >= 0.0; d->e = v; break;
    case VTBS_SHARE: ok = v > 0.0 && v <= 1.0; d->share = v; break;
    case VTBS_ALPHA: ok = v >= 0.0; d->alpha = v; break;
    case VTBS_ELEMENT_LENGTH: ok = v > 0.0; d->el_len = v; break;
    default: break;
    }
    if (!ok) return vtbs_fail(d->err, VTBS_E_INVALID, "deck: key %d: bad value %g", key, v);
    return VTBS_OK;
}

int vtbs_deck_get(const vtbs_deck *d, int key, double *v)
{
    if (d == NULL || v == NULL) return VTBS_E_NULL;
    switch (key) {
    case VTBS_EA: *v = d->ea; break;
    case VTBS_EI: *v = d->ei; break;
    case VTBS_MASS: *v = d->mass; break;
    case VTBS_DAMPING_RATIO: *v = d->zeta; break;
    case VTBS_DAMPING_F1: *v = d->f_1; break;
    case VTBS_DAMPING_F2: *v = d->f_2; break;
    case VTBS_RAIL_ABOVE_NA: *v = d->h; break;
    case VTBS_BEARINGS_BELOW_NA: *v = d->e; break;
    case VTBS_SHARE: *v = d->share; break;
    case VTBS_TEMPERATURE_CHANGE: *v = d->dT; break;
    case VTBS_ALPHA: *v = d->alpha; break;
    case VTBS_ELEMENT_LENGTH: *v = d->el_len; break;
    default: return VTBS_E_KEY;
    }
    return VTBS_OK;
}

int vtbs_deck_add_bearing(vtbs_deck *d, int pier, int side, int kind, double kx, double kz,
                          double pier_kx, int *index)
{
    if (d == NULL) return VTBS_E_NULL;
    if (d->prepared)
        return vtbs_fail(d->err, VTBS_E_STATE, "deck: bearing added after the deck was solved or coupled");
    if (d->n_bearings >= VTBS_MAX_BEARINGS)
        return vtbs_fail(d->err, VTBS_E_RANGE, "deck: more than %d bearings", VTBS_MAX_BEARINGS);
    if (pier < 0 || pier > d->n_spans)
        return vtbs_fail(d->err, VTBS_E_RANGE, "deck: bearing at pier %d of 0..%d", pier, d->n_spans);
    if (kind != VTBS_BEARING_FIXED && kind != VTBS_BEARING_SLIDING)
        return vtbs_fail(d->err, VTBS_E_INVALID, "deck: bearing kind %d", kind);
    if (kind == VTBS_BEARING_FIXED && (!(kx > 0.0) || !isfinite(kx)))
        return vtbs_fail(d->err, VTBS_E_INVALID, "deck: fixed bearing kx %g (> 0, finite)", kx);
    if (!(kz > 0.0) || !isfinite(kz))
        return vtbs_fail(d->err, VTBS_E_INVALID, "deck: bearing kz %g (> 0, finite)", kz);
    if (!(pier_kx > 0.0) || isnan(pier_kx))
        return vtbs_fail(d->err, VTBS_E_INVALID, "deck: pier stiffness %g (> 0 or INFINITY)", pier_kx);
    /* which beam end: span behind (-1) or ahead (+1) */
    int span;
    if (d->continuous || pier == 0 || pier == d->n_spans) {
        if (side != 0 && !d->continuous) {
            int want = pier == 0 ? 1 : -1;
            if (side != want)
                return vtbs_fail(d->err, VTBS_E_INVALID, "deck: no span on side %d of pier %d", side, pier);
        }
        span = pier == d->n_spans ? pier - 1 : pier;
        side = pier == d->n_spans ? -1 : 1;
    } else {
        if (side != -1 && side != 1)
            return vtbs_fail(d->err, VTBS_E_INVALID,
                             "deck: a bearing at interior pier %d of a deck with joints needs side -1 or +1",
                             pier);
        span = side < 0 ? pier - 1 : pier;
    }
    struct vtbs_bearing *b = &d->b[d->n_bearings];
    b->pier = pier;
    b->side = side;
    b->span = span;
    b->kind = kind;
    b->kx = kx;
    b->kz = kz;
    b->kp = pier_kx;
    b->kx_eff = kind == VTBS_BEARING_SLIDING ? 0.0 : (isinf(pier_kx) ? kx : 1.0 / (1.0 / kx + 1.0 / pier_kx));
    if (index != NULL) *index = d->n_bearings;
    d->n_bearings++;
    return VTBS_OK;
}

int vtbs_deck_bearing_count(const vtbs_deck *d, int *n)
{
    if (d == NULL || n == NULL) return VTBS_E_NULL;
    *n = d->n_bearings;
    return VTBS_OK;
}

int vtbs_deck_extent(const vtbs_deck *d, double *x0, double *x1)
{
    if (d == NULL) return VTBS_E_NULL;
    if (x0 != NULL) *x0 = d->x_begin;
    if (x1 != NULL) *x1 = d->x_begin + d->length;
    return VTBS_OK;
}

const char *vtbs_deck_errmsg(const vtbs_deck *d) { return d == NULL ? "NULL deck" : d->err; }

/* ---- the model ---------------------------------------------------------- */

/* Element stiffness and mass (local DOFs u1 w1 t1 u2 w2 t2) of length l,
 * the deck's share. */
static void element_matrices(const vtbs_deck *d, double l, double k[6][6], double m[6][6])
{
    const double ea = d->share * d->ea / l, ei = d->share * d->ei / (l * l * l);
    const double mb = d->share * d->mass * l / 420.0, ma = d->share * d->mass * l / 6.0;
    memset(k, 0, 36 * sizeof(double));
    memset(m, 0, 36 * sizeof(double));
    k[0][0] = k[3][3] = ea;
    k[0][3] = k[3][0] = -ea;
    m[0][0] = m[3][3] = 2.0 * ma;
    m[0][3] = m[3][0] = ma;
    const int bd[4] = {1, 2, 4, 5};
    const double kb[4][4] = {{12, 6 * l, -12, 6 * l},
                             {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                             {-12, -6 * l, 12, -6 * l},
                             {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
    const double mbm[4][4] = {{156, 22 * l, 54, -13 * l},
                              {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                              {54, 13 * l, 156, -22 * l},
                              {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            k[bd[a]][bd[b]] = ei * kb[a][b];
            m[bd[a]][bd[b]] = mb * mbm[a][b];
        }
}

/* The node of bearing b. */
static int bearing_node(const vtbs_deck *d, const struct vtbs_bearing *b)
{
    /* span s's nodes: span_node[s] .. span_node[s+1] (continuous: shared
     * pier nodes; with joints each span has its own end nodes) */
    return b->side < 0 ? d->span_last[b->span] : d->span_first[b->span];
}

int vtbs_deck_prepare(vtbs_deck *d)
{
    if (d->prepared) return VTBS_OK;
    /* mesh: each span into ceil(L / el_len) equal elements */
    int n_el = 0, n_nodes = 0;
    int per[VTBS_MAX_SPANS];
    for (int s = 0; s < d->n_spans; ++s) {
        per[s] = (int)ceil(d->span[s] / d->el_len - 1e-9);
        if (per[s] < 1) per[s] = 1;
        n_el += per[s];
    }
    n_nodes = d->continuous ? n_el + 1 : n_el + d->n_spans;
    d->n_el = n_el;
    d->n_nodes = n_nodes;
    d->n_dof = 3 * n_nodes;
    const int n = d->n_dof;
    const size_t nb = (size_t)n * (VTBS_BW + 1);
    d->node_x = calloc((size_t)n_nodes, sizeof(double));
    d->el_node = calloc((size_t)n_el, sizeof(int));
    d->K = calloc(nb, sizeof(double));
    d->M = calloc(nb, sizeof(double));
    d->Kst = calloc(nb, sizeof(double));
    d->Keff = calloc(nb, sizeof(double));
    d->vec = calloc((size_t)n * VTBS_NVEC, sizeof(double));
    if (!d->node_x || !d->el_node || !d->K || !d->M || !d->Kst || !d->Keff || !d->vec)
        return vtbs_fail(d->err, VTBS_E_NOMEM, "deck: out of memory");
    double *v = d->vec;
    d->q = v, v += n;
    d->qd = v, v += n;
    d->qdd = v, v += n;
    d->tq = v, v += n;
    d->tqd = v, v += n;
    d->tqdd = v, v += n;
    d->f_ext = v, v += n;
    d->rhs = v, v += n;
    d->w1 = v, v += n;
    d->w2 = v, v += n;
    d->F_prev = v, v += n;
    d->S_prev = v, v += n;
    d->F_now = v, v += n;
    d->S_now = v, v += n;
    int node = 0, e = 0;
    for (int s = 0; s < d->n_spans; ++s) {
        if (s == 0 || !d->continuous) {
            d->node_x[node] = d->pier[s];
            d->span_first[s] = node;
            node++;
        } else {
            d->span_first[s] = node - 1;
        }
        double l = d->span[s] / per[s];
        for (int i = 0; i < per[s]; ++i) {
            d->el_node[e++] = node - 1;
            d->node_x[node] = i + 1 == per[s] ? d->pier[s + 1] : d->pier[s] + (i + 1) * l;
            node++;
        }
        d->span_last[s] = node - 1;
        d->span_el[s] = e - per[s];
        d->span_nel[s] = per[s];
    }
    /* assemble */
    for (e = 0; e < n_el; ++e) {
        int a = d->el_node[e];
        double l = d->node_x[a + 1] - d->node_x[a];
        double k[6][6], m[6][6];
        element_matrices(d, l, k, m);
        for (int i = 0; i < 6; ++i)
            for (int j = i; j < 6; ++j) {
                vtbs_band_add(d->K, 3 * a + i, 3 * a + j, k[i][j]);
                vtbs_band_add(d->M, 3 * a + i, 3 * a + j, m[i][j]);
            }
    }
    for (int i = 0; i < d->n_bearings; ++i) {
        struct vtbs_bearing *b = &d->b[i];
        b->node = bearing_node(d, b);
        int r = 3 * b->node;
        double kx = d->share * b->kx_eff, kz = d->share * b->kz;
        /* u_b = u + e theta */
        vtbs_band_add(d->K, r, r, kx);
        vtbs_band_add(d->K, r, r + 2, kx * d->e);
        vtbs_band_add(d->K, r + 2, r + 2, kx * d->e * d->e);
        vtbs_band_add(d->K, r + 1, r + 1, kz);
    }
    memcpy(d->Kst, d->K, nb * sizeof(double));
    if (vtbs_band_factor(n, d->Kst) != 0) {
        free(d->node_x), free(d->el_node), free(d->K), free(d->M), free(d->Kst), free(d->Keff), free(d->vec);
        d->node_x = NULL, d->el_node = NULL, d->K = d->M = d->Kst = d->Keff = d->vec = NULL;
        return vtbs_fail(d->err, VTBS_E_SINGULAR,
                         "deck: its stiffness is singular: every beam (each span of a deck with "
                         "joints) needs a fixed bearing and two vertical supports");
    }
    double wa = 2.0 * PI * d->f_1, wb = 2.0 * PI * d->f_2;
    d->ray_a = 2.0 * d->zeta * wa * wb / (wa + wb);
    d->ray_b = 2.0 * d->zeta / (wa + wb);
    d->prepared = 1;
    return VTBS_OK;
}

/* The element holding chainage x (a joint: the span behind) and its local
 * coordinate; VTBS_E_RANGE off the deck. */
static int locate(const vtbs_deck *d, double x, int *el, double *s, double *l)
{
    double xi = x - d->x_begin;
    const double tol = 1e-9;
    if (xi < -tol || xi > d->length + tol) return VTBS_E_RANGE;
    int sp = 0;
    while (sp < d->n_spans - 1 && xi > d->pier[sp + 1] + tol) ++sp;
    int e0 = d->span_el[sp], ne = d->span_nel[sp];
    int e = e0;
    while (e < e0 + ne - 1 && xi > d->node_x[d->el_node[e] + 1]) ++e;
    int a = d->el_node[e];
    *el = e;
    *l = d->node_x[a + 1] - d->node_x[a];
    double t = (xi - d->node_x[a]) / *l;
    *s = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return VTBS_OK;
}

int vtbs_deck_probe(const vtbs_deck *d, double x, double level, struct vtbs_probe *p)
{
    int e;
    double s, l;
    int st = locate(d, x, &e, &s, &l);
    if (st != VTBS_OK) return st;
    p->dof0 = 3 * d->el_node[e];
    double H[4] = {1.0 - 3.0 * s * s + 2.0 * s * s * s, l * (s - 2.0 * s * s + s * s * s),
                   3.0 * s * s - 2.0 * s * s * s, l * (-s * s + s * s * s)};
    double Hp[4] = {(-6.0 * s + 6.0 * s * s) / l, 1.0 - 4.0 * s + 3.0 * s * s,
                    (6.0 * s - 6.0 * s * s) / l, -2.0 * s + 3.0 * s * s};
    const int bd[4] = {1, 2, 4, 5};
    memset(p->cx, 0, sizeof p->cx);
    memset(p->cz, 0, sizeof p->cz);
    memset(p->ct, 0, sizeof p->ct);
    p->cx[0] = 1.0 - s;
    p->cx[3] = s;
    for (int a = 0; a < 4; ++a) {
        p->cz[bd[a]] = H[a];
        p->ct[bd[a]] = Hp[a];
        p->cx[bd[a]] = -level * Hp[a];
    }
    return VTBS_OK;
}

double vtbs_probe_dot(const struct vtbs_probe *p, const double *c, const double *u)
{
    double v = 0.0;
    for (int i = 0; i < 6; ++i) v += c[i] * u[p->dof0 + i];
    return v;
}

void vtbs_probe_load(const struct vtbs_probe *p, double fx, double fz_up, double *f)
{
    for (int i = 0; i < 6; ++i) f[p->dof0 + i] += fx * p->cx[i] + fz_up * p->cz[i];
}

int vtbs_deck_add_load(vtbs_deck *d, double x, double fx, double fz, double level)
{
    if (d == NULL) return VTBS_E_NULL;
    if (!isfinite(x) || !isfinite(fx) || !isfinite(fz) || !isfinite(level))
        return vtbs_fail(d->err, VTBS_E_INVALID, "deck: load: not finite");
    double xi = x - d->x_begin;
    if (xi < -1e-9 || xi > d->length + 1e-9)
        return vtbs_fail(d->err, VTBS_E_RANGE, "deck: load at %g m, off the deck", x);
    if (d->n_loads == d->cap_loads) {
        int cap = d->cap_loads ? 2 * d->cap_loads : 8;
        struct vtbs_load *p = realloc(d->loads, (size_t)cap * sizeof *p);
        if (p == NULL) return vtbs_fail(d->err, VTBS_E_NOMEM, "deck: out of memory");
        d->loads = p;
        d->cap_loads = cap;
    }
    d->loads[d->n_loads++] = (struct vtbs_load){x, fx, fz, level};
    return VTBS_OK;
}

int vtbs_deck_clear_loads(vtbs_deck *d)
{
    if (d == NULL) return VTBS_E_NULL;
    d->n_loads = 0;
    return VTBS_OK;
}

/* The deck's own load vector (point loads and temperature) into f_ext. */
void vtbs_deck_external(vtbs_deck *d)
{
    const int n = d->n_dof;
    double *f = d->f_ext;
    memset(f, 0, (size_t)n * sizeof(double));
    for (int i = 0; i < d->n_loads; ++i) {
        struct vtbs_probe p;
        const struct vtbs_load *L = &d->loads[i];
        if (vtbs_deck_probe(d, L->x, L->level, &p) != VTBS_OK) continue; /* checked when added */
        vtbs_probe_load(&p, d->share * L->fx, -d->share * L->fz, f);
    }
    /* temperature: each element pushes its ends apart by EA alpha dT */
    const double nt = d->share * d->ea * d->alpha * d->dT;
    for (int e = 0; e < d->n_el; ++e) {
        int a = d->el_node[e];
        f[3 * a] -= nt;
        f[3 * (a + 1)] += nt;
    }
}

int vtbs_deck_solve_static(vtbs_deck *d)
{
    if (d == NULL) return VTBS_E_NULL;
    if (d->coupled)
        return vtbs_fail(d->err, VTBS_E_STATE, "deck: coupled: use vtbs_coupling_solve_static");
    int st = vtbs_deck_prepare(d);
    if (st != VTBS_OK) return st;
    vtbs_deck_external(d);
    const int n = d->n_dof;
    memcpy(d->q, d->f_ext, (size_t)n * sizeof(double));
    vtbs_band_solve(n, d->Kst, d->q);
    memset(d->qd, 0, (size_t)n * sizeof(double));
    memset(d->qdd, 0, (size_t)n * sizeof(double));
    return VTBS_OK;
}

int vtbs_deck_displacement(const vtbs_deck *d, double x, double level, double *u, double *w,
                           double *theta)
{
    if (d == NULL) return VTBS_E_NULL;
    if (!d->prepared) {
        if (u) *u = 0.0;
        if (w) *w = 0.0;
        if (theta) *theta = 0.0;
        return VTBS_OK;
    }
    struct vtbs_probe p;
    if (vtbs_deck_probe(d, x, level, &p) != VTBS_OK) return VTBS_E_RANGE;
    if (u) *u = vtbs_probe_dot(&p, p.cx, d->q);
    if (w) *w = vtbs_probe_dot(&p, p.cz, d->q);
    if (theta) *theta = vtbs_probe_dot(&p, p.ct, d->q);
    return VTBS_OK;
}

int vtbs_deck_section_force(const vtbs_deck *d, double x, double *N, double *M)
{
    if (d == NULL) return VTBS_E_NULL;
    int e;
    double s, l;
    if (locate(d, x, &e, &s, &l) != VTBS_OK) return VTBS_E_RANGE;
    const double *q = d->prepared ? d->q + 3 * d->el_node[e] : NULL;
    if (q == NULL) { /* never solved: no state, no force */
        if (N) *N = 0.0;
        if (M) *M = 0.0;
        return VTBS_OK;
    }
    if (N) *N = d->ea * ((q[3] - q[0]) / l - d->alpha * d->dT);
    /* M = EI w'' (sagging positive with w up) */
    double B[4] = {(-6.0 + 12.0 * s) / (l * l), (-4.0 + 6.0 * s) / l, (6.0 - 12.0 * s) / (l * l),
                   (-2.0 + 6.0 * s) / l};
    double c = B[0] * q[1] + B[1] * q[2] + B[2] * q[4] + B[3] * q[5];
    if (M) *M = d->ei * c;
    return VTBS_OK;
}

int vtbs_deck_bearing_force(const vtbs_deck *d, int index, double *fx, double *fz)
{
    if (d == NULL) return VTBS_E_NULL;
    if (index < 0 || index >= d->n_bearings)
        return VTBS_E_RANGE;
    const struct vtbs_bearing *b = &d->b[index];
    double X = 0.0, Xd = 0.0, W = 0.0, Wd = 0.0;
    if (d->prepared) {
        int r = 3 * b->node;
        X = d->q[r] + d->e * d->q[r + 2];
        Xd = d->qd[r] + d->e * d->qd[r + 2];
        W = d->q[r + 1];
        Wd = d->qd[r + 1];
    }
    /* the spring and its Rayleigh stiffness-proportional dashpot, whole structure */
    if (fx) *fx = -b->kx_eff * (X + d->ray_b * Xd);
    if (fz) *fz = -b->kz * (W + d->ray_b * Wd);
    return VTBS_OK;
}

int vtbs_deck_first_frequency(vtbs_deck *d, double *f1)
{
    if (d == NULL || f1 == NULL) return VTBS_E_NULL;
    int st = vtbs_deck_prepare(d);
    if (st != VTBS_OK) return st;
    const int n = d->n_dof;
    double *x = d->w1, *y = d->w2, *t = d->rhs;
    /* start from a vertical half sine per span */
    for (int i = 0; i < d->n_nodes; ++i) {
        x[3 * i] = 0.0;
        x[3 * i + 1] = sin(PI * d->node_x[i] / d->length) + 0.1;
        x[3 * i + 2] = 0.0;
    }
    double lam = 0.0;
    for (int it = 0; it < 500; ++it) {
        vtbs_band_matvec(n, d->M, x, y);
        vtbs_band_solve(n, d->Kst, y);
        vtbs_band_matvec(n, d->K, y, t);
        double xkx = 0.0, xmx = 0.0;
        for (int i = 0; i < n; ++i) xkx += y[i] * t[i];
        vtbs_band_matvec(n, d->M, y, t);
        for (int i = 0; i < n; ++i) xmx += y[i] * t[i];
        double nl = xkx / xmx, sc = 1.0 / sqrt(xmx);
        for (int i = 0; i < n; ++i) x[i] = y[i] * sc;
        if (it > 5 && fabs(nl - lam) <= 1e-12 * nl) {
            lam = nl;
            break;
        }
        lam = nl;
    }
    *f1 = sqrt(lam) / (2.0 * PI);
    return VTBS_OK;
}

/* ---- Newmark ------------------------------------------------------------ */

int vtbs_deck_newmark_setup(vtbs_deck *d, double dt, double beta, double gamma)
{
    const int n = d->n_dof;
    const size_t nb = (size_t)n * (VTBS_BW + 1);
    d->dt = dt;
    d->gamma = gamma;
    d->a0 = 1.0 / (beta * dt * dt);
    d->a1 = gamma / (beta * dt);
    d->a2 = 1.0 / (beta * dt);
    d->a3 = 1.0 / (2.0 * beta) - 1.0;
    d->a4 = gamma / beta - 1.0;
    d->a5 = dt * (gamma / (2.0 * beta) - 1.0);
    for (size_t i = 0; i < nb; ++i)
        d->Keff[i] = d->K[i] + d->a0 * d->M[i] + d->a1 * (d->ray_a * d->M[i] + d->ray_b * d->K[i]);
    if (vtbs_band_factor(n, d->Keff) != 0)
        return vtbs_fail(d->err, VTBS_E_SINGULAR, "deck: effective stiffness not positive definite");
    return VTBS_OK;
}

/* Trial step t_n -> t_n+1 from the committed state under f_ext + the load
 * already in rhs (the caller fills rhs with the supports' loads).  Result
 * in tq, tqd, tqdd. */
void vtbs_deck_trial(vtbs_deck *d)
{
    const int n = d->n_dof;
    double *r = d->rhs, *w1 = d->w1, *w2 = d->w2;
    memcpy(d->S_now, r, (size_t)n * sizeof(double));
    for (int i = 0; i < n; ++i) r[i] += d->f_ext[i];
    memcpy(d->F_now, r, (size_t)n * sizeof(double));
    for (int i = 0; i < n; ++i) w1[i] = d->a0 * d->q[i] + d->a2 * d->qd[i] + d->a3 * d->qdd[i];
    vtbs_band_matvec(n, d->M, w1, w2);
    for (int i = 0; i < n; ++i) r[i] += w2[i];
    for (int i = 0; i < n; ++i) w1[i] = d->a1 * d->q[i] + d->a4 * d->qd[i] + d->a5 * d->qdd[i];
    vtbs_band_matvec(n, d->M, w1, w2);
    for (int i = 0; i < n; ++i) r[i] += d->ray_a * w2[i];
    vtbs_band_matvec(n, d->K, w1, w2);
    for (int i = 0; i < n; ++i) r[i] += d->ray_b * w2[i];
    vtbs_band_solve(n, d->Keff, r);
    for (int i = 0; i < n; ++i) {
        d->tq[i] = r[i];
        d->tqdd[i] = d->a0 * (r[i] - d->q[i]) - d->a2 * d->qd[i] - d->a3 * d->qdd[i];
        d->tqd[i] = d->qd[i] + d->dt * ((1.0 - d->gamma) * d->qdd[i] + d->gamma * d->tqdd[i]);
    }
}

/* 1/2 v'Mv + 1/2 q'Kq of the state (q, v); w1, w2 scratch. */
static double deck_energy(vtbs_deck *d, const double *q, const double *v)
{
    const int n = d->n_dof;
    double e = 0.0;
    vtbs_band_matvec(n, d->M, v, d->w1);
    for (int i = 0; i < n; ++i) e += 0.5 * v[i] * d->w1[i];
    vtbs_band_matvec(n, d->K, q, d->w1);
    for (int i = 0; i < n; ++i) e += 0.5 * q[i] * d->w1[i];
    return e;
}

/* The account starts now, the state taken as in equilibrium with the
 * load K q (a static solve's, or rest). */
void vtbs_deck_energy_reset(vtbs_deck *d)
{
    const int n = d->n_dof;
    vtbs_band_matvec(n, d->K, d->q, d->F_prev);
    for (int i = 0; i < n; ++i) d->S_prev[i] = d->F_prev[i] - d->f_ext[i];
    d->e_start = deck_energy(d, d->q, d->qd);
    d->e_damp = d->e_work = d->e_support = 0.0;
}

int vtbs_deck_energy(vtbs_deck *d, double *energy, double *dissipated, double *work,
                     double *support_work, double *residual)
{
    if (d == NULL) return VTBS_E_NULL;
    double e = d->prepared ? deck_energy(d, d->q, d->qd) : 0.0;
    if (energy) *energy = e;
    if (dissipated) *dissipated = d->e_damp;
    if (work) *work = d->e_work;
    if (support_work) *support_work = d->e_support;
    if (residual) *residual = e - d->e_start + d->e_damp - d->e_work;
    return VTBS_OK;
}

void vtbs_deck_commit(vtbs_deck *d)
{
    /* Newmark's average acceleration closes the account exactly:
     * dE + dt v_m' C v_m = dq' (F_n + F_n+1) / 2, v_m the mean velocity */
    const int n = d->n_dof;
    double dw = 0.0, ds = 0.0;
    for (int i = 0; i < n; ++i) {
        double dq = d->tq[i] - d->q[i];
        dw += 0.5 * dq * (d->F_prev[i] + d->F_now[i]);
        ds += 0.5 * dq * (d->S_prev[i] + d->S_now[i]);
        d->w2[i] = 0.5 * (d->qd[i] + d->tqd[i]);
    }
    vtbs_band_matvec(n, d->M, d->w2, d->w1);
    double dd = 0.0;
    for (int i = 0; i < n; ++i) dd += d->ray_a * d->w2[i] * d->w1[i];
    vtbs_band_matvec(n, d->K, d->w2, d->w1);
    for (int i = 0; i < n; ++i) dd += d->ray_b * d->w2[i] * d->w1[i];
    d->e_damp += d->dt * dd;
    d->e_work += dw;
    d->e_support += ds;
    memcpy(d->F_prev, d->F_now, (size_t)n * sizeof(double));
    memcpy(d->S_prev, d->S_now, (size_t)n * sizeof(double));
    const size_t b = (size_t)d->n_dof * sizeof(double);
    memcpy(d->q, d->tq, b);
    memcpy(d->qd, d->tqd, b);
    memcpy(d->qdd, d->tqdd, b);
}
