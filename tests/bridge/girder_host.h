/*
 * girder_host.h - a bridge host as an independent program would write it:
 * its own finite-element model of a continuous girder and its own Newmark
 * integration, coupled to libvtbrake's long track through the supports API
 * only (the pads' forces in, the pads' base motion out).
 *
 * The girder: spans of given lengths, continuous over the piers,
 * Euler-Bernoulli beam elements (Hermite cubics, consistent mass), pinned
 * vertically at every bearing; Rayleigh damping.  Longitudinally the deck
 * moves as a rigid body (its own axial compliance is negligible against
 * the pier's) on one fixed bearing (a spring to the pier top); the other
 * bearings slide.  Every rail pad whose chainage lies strictly inside the
 * deck stands on it: its load enters the beam as a point load (consistent
 * nodal loads through the element's shape functions) and its base follows
 * the beam's deflection there and the deck's translation.
 *
 * Also here: the three-moment (Clapeyron) solution of the same beam under
 * point loads, the independent check of the host's static solve.
 */
#ifndef VTB_GIRDER_HOST_H
#define VTB_GIRDER_HOST_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "vtbrake.h"

#define GH_MAX_SPANS 4
#define GH_BAND 3 /* half-bandwidth of the beam's matrices, 2 DOFs a node */
#define GH_PI 3.14159265358979323846

/* n doubles, zeroed; a failed allocation ends the test. */
static inline double *gh_zeros(int n)
{
    double *p = calloc(n > 0 ? (size_t)n : 1u, sizeof(double));
    if (p == NULL) {
        printf("FAIL girder host: out of memory\n");
        exit(1);
    }
    return p;
}

/* ---------------------------------------------------------------------- */
/* Symmetric banded matrices: a[i*(GH_BAND+1) + k] = A(i, i+k), k <= BAND. */
/* ---------------------------------------------------------------------- */

static inline double *gh_band_at(double *a, int i, int k) { return &a[i * (GH_BAND + 1) + k]; }

/* y = A x for the symmetric banded A of order n. */
static inline void gh_band_matvec(int n, const double *a, const double *x, double *y)
{
    for (int i = 0; i < n; ++i) y[i] = 0.0;
    for (int i = 0; i < n; ++i) {
        y[i] += a[i * (GH_BAND + 1)] * x[i];
        for (int k = 1; k <= GH_BAND && i + k < n; ++k) {
            double v = a[i * (GH_BAND + 1) + k];
            y[i] += v * x[i + k];
            y[i + k] += v * x[i];
        }
    }
}

/* In-place banded Cholesky: A = L L^T, L stored in the same layout
 * (transposed: a(i, k) holds L(i+k, i)).  Returns 0, or -1 if A is not
 * positive definite. */
static inline int gh_band_factor(int n, double *a)
{
    for (int j = 0; j < n; ++j) {
        double d = *gh_band_at(a, j, 0);
        for (int k = 1; k <= GH_BAND && j - k >= 0; ++k) {
            double l = *gh_band_at(a, j - k, k);
            d -= l * l;
        }
        if (!(d > 0.0)) return -1;
        d = sqrt(d);
        *gh_band_at(a, j, 0) = d;
        for (int r = 1; r <= GH_BAND && j + r < n; ++r) {
            /* L(j+r, j) = (A(j, j+r) - sum_k L(j+r, j-k) L(j, j-k)) / L(j,j) */
            double s = *gh_band_at(a, j, r);
            for (int k = 1; k + r <= GH_BAND && j - k >= 0; ++k)
                s -= *gh_band_at(a, j - k, k + r) * *gh_band_at(a, j - k, k);
            *gh_band_at(a, j, r) = s / d;
        }
    }
    return 0;
}

/* Solve L L^T x = b in place with the factor of gh_band_factor. */
static inline void gh_band_solve(int n, double *a, double *b)
{
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 1; k <= GH_BAND && i - k >= 0; ++k) s -= *gh_band_at(a, i - k, k) * b[i - k];
        b[i] = s / *gh_band_at(a, i, 0);
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int k = 1; k <= GH_BAND && i + k < n; ++k) s -= *gh_band_at(a, i, k) * b[i + k];
        b[i] = s / *gh_band_at(a, i, 0);
    }
}

/* ---------------------------------------------------------------------- */
/* The girder host                                                          */
/* ---------------------------------------------------------------------- */

struct gh_girder {
    /* data (SI) */
    int n_spans;
    double span[GH_MAX_SPANS];
    double x0;         /* chainage of the deck's first end, m */
    double EI, mass;   /* per length: N m^2, kg/m */
    double zeta;       /* Rayleigh damping ratio at f_a and f_b */
    double f_a, f_b;   /* Hz */
    double kb, zeta_b; /* fixed bearing (pier top) longitudinal spring N/m, damping ratio */
    double h;          /* element length, m; must divide every span */
    double host_tol;   /* strong coupling: N */

    /* model */
    int n_el, n_dof;
    double length;
    double *K, *M, *Keff, *Kstat; /* banded; Keff and Kstat factored */
    unsigned char *fixed;         /* constrained DOFs (vertical at the bearings) */
    double ray_a, ray_b;          /* C = ray_a M + ray_b K */
    double mx, cx;                /* deck mass (longitudinal), bearing dashpot */
    double f1;                    /* first vertical frequency of the host FE, Hz */

    /* Newmark */
    double dt, beta, gamma, a0, a1, a2, a3, a4, a5;
    double *q, *qd, *qdd;      /* committed state t_n */
    double *tq, *tqd, *tqdd;   /* trial state t_n+1 */
    double X, Xd, Xdd, tX, tXd, tXdd; /* longitudinal translation */
    double *rhs, *w1, *w2;     /* scratch */

    /* the pads on the deck: first .. first+count-1 */
    vtb_integrator *it;
    int n_support, first, count;
    double *chain;  /* chainage of each deck pad */
    int *el;        /* its element */
    double *N;      /* 4 shape functions each */
    double *fv, *fl, *fv_used, *fl_used; /* count each */
    double *z, *zd, *xb, *xbd;           /* base motion, count each */
    long solves;
};

/* The girder of tests/bridge/test_bridge_girder.c: 24 + 32 + 24 m, half of
 * the double-track box section of examples/bridge (docs/bridge.md
 * section 9 gives the data and their sources). */
static inline void gh_defaults(struct gh_girder *g)
{
    memset(g, 0, sizeof *g);
    g->n_spans = 3;
    g->span[0] = 24.0;
    g->span[1] = 32.0;
    g->span[2] = 24.0;
    g->x0 = 60.3;
    g->EI = 0.5 * 3.55e10 * 11.0;
    g->mass = 0.5 * 3.8e4;
    g->zeta = 0.02;
    g->f_a = 4.0;
    g->f_b = 30.0;
    g->kb = 5.0e8;
    g->zeta_b = 0.02;
    g->h = 1.0;
    g->host_tol = 1.0;
}

/* Chainage-free coordinate of bearing b (0 .. n_spans) from the deck's
 * first end. */
static inline double gh_bearing(const struct gh_girder *g, int b)
{
    double s = 0.0;
    for (int i = 0; i < b; ++i) s += g->span[i];
    return s;
}

/* Assemble K and M, constrain, find f1 (inverse iteration). */
static inline void gh_build(struct gh_girder *g)
{
    g->length = gh_bearing(g, g->n_spans);
    g->n_el = (int)lround(g->length / g->h);
    g->n_dof = 2 * (g->n_el + 1);
    int n = g->n_dof;
    size_t nb = (size_t)n * (GH_BAND + 1);
    g->K = gh_zeros((int)nb);
    g->M = gh_zeros((int)nb);
    g->Keff = gh_zeros((int)nb);
    g->Kstat = gh_zeros((int)nb);
    g->fixed = calloc((size_t)n, 1);
    double *vec[9];
    for (int i = 0; i < 9; ++i) vec[i] = gh_zeros(n);
    g->q = vec[0], g->qd = vec[1], g->qdd = vec[2];
    g->tq = vec[3], g->tqd = vec[4], g->tqdd = vec[5];
    g->rhs = vec[6], g->w1 = vec[7], g->w2 = vec[8];
    double h = g->h, k0 = g->EI / (h * h * h), m0 = g->mass * h / 420.0;
    const double ke[4][4] = {{12, 6 * h, -12, 6 * h},
                             {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                             {-12, -6 * h, 12, -6 * h},
                             {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
    const double me[4][4] = {{156, 22 * h, 54, -13 * h},
                             {22 * h, 4 * h * h, 13 * h, -3 * h * h},
                             {54, 13 * h, 156, -22 * h},
                             {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
    for (int e = 0; e < g->n_el; ++e)
        for (int a = 0; a < 4; ++a)
            for (int b = a; b < 4; ++b) {
                *gh_band_at(g->K, 2 * e + a, b - a) += k0 * ke[a][b];
                *gh_band_at(g->M, 2 * e + a, b - a) += m0 * me[a][b];
            }
    for (int b = 0; b <= g->n_spans; ++b) {
        int node = (int)lround(gh_bearing(g, b) / h);
        g->fixed[2 * node] = 1;
    }
    /* constraints: zero row and column, unit diagonal (K), zero (M) */
    for (int i = 0; i < n; ++i) {
        if (!g->fixed[i]) continue;
        for (int k = 0; k <= GH_BAND; ++k) {
            if (i + k < n) *gh_band_at(g->K, i, k) = *gh_band_at(g->M, i, k) = 0.0;
            if (i - k >= 0) *gh_band_at(g->K, i - k, k) = *gh_band_at(g->M, i - k, k) = 0.0;
        }
        *gh_band_at(g->K, i, 0) = 1.0;
    }
    memcpy(g->Kstat, g->K, nb * sizeof(double));
    if (gh_band_factor(n, g->Kstat) != 0) {
        printf("FAIL girder host: static stiffness not positive definite\n");
        exit(1);
    }
    /* first mode by inverse iteration: x <- K^-1 M x */
    for (int i = 0; i < n; ++i) g->w1[i] = g->fixed[i] ? 0.0 : sin(GH_PI * i / n) + 0.1;
    double lam = 0.0;
    for (int iter = 0; iter < 200; ++iter) {
        gh_band_matvec(n, g->M, g->w1, g->w2);
        gh_band_solve(n, g->Kstat, g->w2);
        for (int i = 0; i < n; ++i)
            if (g->fixed[i]) g->w2[i] = 0.0;
        gh_band_matvec(n, g->K, g->w2, g->rhs);
        double xkx = 0.0, xmx = 0.0;
        for (int i = 0; i < n; ++i) xkx += g->w2[i] * g->rhs[i];
        gh_band_matvec(n, g->M, g->w2, g->rhs);
        for (int i = 0; i < n; ++i) xmx += g->w2[i] * g->rhs[i];
        double nl = xkx / xmx, s = 1.0 / sqrt(xmx);
        for (int i = 0; i < n; ++i) g->w1[i] = g->w2[i] * s;
        if (iter > 5 && fabs(nl - lam) <= 1e-13 * nl) {
            lam = nl;
            break;
        }
        lam = nl;
    }
    g->f1 = sqrt(lam) / (2.0 * GH_PI);
    memset(g->rhs, 0, (size_t)n * sizeof(double));
    memset(g->w1, 0, (size_t)n * sizeof(double));
    memset(g->w2, 0, (size_t)n * sizeof(double));
    /* Rayleigh: zeta at f_a and f_b */
    double wa = 2.0 * GH_PI * g->f_a, wb = 2.0 * GH_PI * g->f_b;
    g->ray_a = 2.0 * g->zeta * wa * wb / (wa + wb);
    g->ray_b = 2.0 * g->zeta / (wa + wb);
    g->mx = g->mass * g->length;
    g->cx = 2.0 * g->zeta_b * sqrt(g->kb * g->mx);
}

/* Consistent nodal loads of a point load p (upward positive) at xi in
 * [0, length]: into f (n_dof). */
static inline void gh_shape(const struct gh_girder *g, double xi, int *e, double N[4])
{
    int el = (int)floor(xi / g->h);
    if (el < 0) el = 0;
    if (el >= g->n_el) el = g->n_el - 1;
    double h = g->h, s = (xi - el * h) / h;
    N[0] = 1.0 - 3.0 * s * s + 2.0 * s * s * s;
    N[1] = h * (s - 2.0 * s * s + s * s * s);
    N[2] = 3.0 * s * s - 2.0 * s * s * s;
    N[3] = h * (-s * s + s * s * s);
    *e = el;
}

/* Deflection (upward) of displacement vector u at xi. */
static inline double gh_deflection_at(const struct gh_girder *g, const double *u, double xi)
{
    int e;
    double N[4];
    gh_shape(g, xi, &e, N);
    double w = 0.0;
    for (int a = 0; a < 4; ++a) w += N[a] * u[2 * e + a];
    return w;
}

/* Attach to an integrator, prepared or not (support_count and the
 * chainages work before init since 1.2): Newmark constants from its
 * options, the deck's pads from the chainages of its supports. */
static inline void gh_attach(struct gh_girder *g, vtb_integrator *it)
{
    g->it = it;
    MUST(vtb_integrator_get_option(it, VTB_OPT_DT, &g->dt));
    MUST(vtb_integrator_get_option(it, VTB_OPT_BETA, &g->beta));
    MUST(vtb_integrator_get_option(it, VTB_OPT_GAMMA, &g->gamma));
    double dt = g->dt, beta = g->beta, gamma = g->gamma;
    g->a0 = 1.0 / (beta * dt * dt);
    g->a1 = gamma / (beta * dt);
    g->a2 = 1.0 / (beta * dt);
    g->a3 = 1.0 / (2.0 * beta) - 1.0;
    g->a4 = gamma / beta - 1.0;
    g->a5 = dt * (gamma / (2.0 * beta) - 1.0);
    int n = g->n_dof;
    size_t nb = (size_t)n * (GH_BAND + 1);
    for (size_t i = 0; i < nb; ++i)
        g->Keff[i] = g->K[i] + g->a0 * g->M[i] + g->a1 * (g->ray_a * g->M[i] + g->ray_b * g->K[i]);
    for (int i = 0; i < n; ++i)
        if (g->fixed[i]) *gh_band_at(g->Keff, i, 0) = 1.0;
    if (gh_band_factor(n, g->Keff) != 0) {
        printf("FAIL girder host: effective stiffness not positive definite\n");
        exit(1);
    }

    MUST(vtb_integrator_support_count(it, &g->n_support));
    int ns = g->n_support;
    double *x = gh_zeros(ns);
    MUST(vtb_integrator_get_support_range(it, 0, ns, x, NULL, NULL));
    g->first = -1;
    g->count = 0;
    for (int s = 0; s < ns; ++s) {
        double xi = x[s] - g->x0;
        if (xi > 0.0 && xi < g->length) { /* strictly inside: none sits on an end here */
            if (g->first < 0) g->first = s;
            g->count++;
        }
    }
    if (g->count == 0) {
        printf("FAIL girder host: no support on the deck\n");
        exit(1);
    }
    int c = g->count;
    g->chain = gh_zeros(c);
    g->el = calloc((size_t)c, sizeof(int));
    g->N = gh_zeros(4 * c);
    double *arr[8];
    for (int i = 0; i < 8; ++i) arr[i] = gh_zeros(c);
    g->fv = arr[0], g->fl = arr[1], g->fv_used = arr[2], g->fl_used = arr[3];
    g->z = arr[4], g->zd = arr[5], g->xb = arr[6], g->xbd = arr[7];
    for (int s = 0; s < g->count; ++s) {
        g->chain[s] = x[g->first + s];
        gh_shape(g, g->chain[s] - g->x0, &g->el[s], &g->N[4 * s]);
    }
    free(x);
}

static inline void gh_free(struct gh_girder *g)
{
    free(g->K), free(g->M), free(g->Keff), free(g->Kstat), free(g->fixed);
    free(g->q), free(g->qd), free(g->qdd), free(g->tq), free(g->tqd), free(g->tqdd);
    free(g->rhs), free(g->w1), free(g->w2);
    free(g->chain), free(g->el), free(g->N);
    free(g->fv), free(g->fl), free(g->fv_used), free(g->fl_used);
    free(g->z), free(g->zd), free(g->xb), free(g->xbd);
}

/* The deck pads' forces (current iterate inside the callback, else t_n)
 * into g->fv, g->fl. */
static inline void gh_read(struct gh_girder *g)
{
    MUST(vtb_integrator_get_support_range(g->it, g->first, g->count, NULL, g->fv, g->fl));
}

/* Nodal load vector of the deck pads' forces fv (positive down on the
 * deck) into f. */
static inline void gh_pad_loads(const struct gh_girder *g, const double *fv, double *f)
{
    memset(f, 0, (size_t)g->n_dof * sizeof(double));
    for (int s = 0; s < g->count; ++s) {
        const double *N = &g->N[4 * s];
        for (int a = 0; a < 4; ++a) f[2 * g->el[s] + a] -= N[a] * fv[s];
    }
    for (int i = 0; i < g->n_dof; ++i)
        if (g->fixed[i]) f[i] = 0.0;
}

/* Base motion of the deck pads from displacements u, velocities ud and the
 * translation X, Xd. */
static inline void gh_motion(struct gh_girder *g, const double *u, const double *ud, double X,
                             double Xd)
{
    for (int s = 0; s < g->count; ++s) {
        const double *N = &g->N[4 * s];
        const int d = 2 * g->el[s];
        double w = 0.0, wd = 0.0;
        for (int a = 0; a < 4; ++a) {
            w += N[a] * u[d + a];
            wd += N[a] * ud[d + a];
        }
        g->z[s] = w;
        g->zd[s] = wd;
        g->xb[s] = X;
        g->xbd[s] = Xd;
    }
}

/* The deck's pads only: any other structure's stay as they are. */
static inline void gh_set_motion(struct gh_girder *g)
{
    MUST(vtb_integrator_update_support_motion(g->it, g->first, g->count, g->z, g->zd, g->xb,
                                              g->xbd));
}

/* Static deflection under the pads' forces fv: into u (n_dof). */
static inline void gh_static(struct gh_girder *g, const double *fv, double *u)
{
    gh_pad_loads(g, fv, u);
    gh_band_solve(g->n_dof, g->Kstat, u);
}

/* Trial step t_n -> t_n+1 from the committed state under g->fv, g->fl;
 * the resulting motion handed to the integrator. */
static inline void gh_solve_and_set(struct gh_girder *g)
{
    int n = g->n_dof;
    gh_pad_loads(g, g->fv, g->rhs);
    /* + M (a0 q + a2 qd + a3 qdd) + C (a1 q + a4 qd + a5 qdd), C = ra M + rb K */
    for (int i = 0; i < n; ++i) g->w1[i] = g->a0 * g->q[i] + g->a2 * g->qd[i] + g->a3 * g->qdd[i];
    gh_band_matvec(n, g->M, g->w1, g->w2);
    for (int i = 0; i < n; ++i) g->rhs[i] += g->w2[i];
    for (int i = 0; i < n; ++i) g->w1[i] = g->a1 * g->q[i] + g->a4 * g->qd[i] + g->a5 * g->qdd[i];
    gh_band_matvec(n, g->M, g->w1, g->w2);
    for (int i = 0; i < n; ++i) g->rhs[i] += g->ray_a * g->w2[i];
    gh_band_matvec(n, g->K, g->w1, g->w2);
    for (int i = 0; i < n; ++i) g->rhs[i] += g->ray_b * g->w2[i];
    for (int i = 0; i < n; ++i)
        if (g->fixed[i]) g->rhs[i] = 0.0;
    gh_band_solve(n, g->Keff, g->rhs);
    for (int i = 0; i < n; ++i) {
        g->tq[i] = g->rhs[i];
        g->tqdd[i] = g->a0 * (g->tq[i] - g->q[i]) - g->a2 * g->qd[i] - g->a3 * g->qdd[i];
        g->tqd[i] = g->qd[i] + g->dt * ((1.0 - g->gamma) * g->qdd[i] + g->gamma * g->tqdd[i]);
    }
    /* the longitudinal translation */
    double Fx = 0.0;
    for (int s = 0; s < g->count; ++s) Fx += g->fl[s];
    double keff = g->kb + g->a0 * g->mx + g->a1 * g->cx;
    double r = Fx + g->mx * (g->a0 * g->X + g->a2 * g->Xd + g->a3 * g->Xdd) +
               g->cx * (g->a1 * g->X + g->a4 * g->Xd + g->a5 * g->Xdd);
    g->tX = r / keff;
    g->tXdd = g->a0 * (g->tX - g->X) - g->a2 * g->Xd - g->a3 * g->Xdd;
    g->tXd = g->Xd + g->dt * ((1.0 - g->gamma) * g->Xdd + g->gamma * g->tXdd);
    gh_motion(g, g->tq, g->tqd, g->tX, g->tXd);
    gh_set_motion(g);
    memcpy(g->fv_used, g->fv, (size_t)g->count * sizeof(double));
    memcpy(g->fl_used, g->fl, (size_t)g->count * sizeof(double));
    g->solves++;
}

static inline void gh_commit(struct gh_girder *g)
{
    size_t b = (size_t)g->n_dof * sizeof(double);
    memcpy(g->q, g->tq, b);
    memcpy(g->qd, g->tqd, b);
    memcpy(g->qdd, g->tqdd, b);
    g->X = g->tX;
    g->Xd = g->tXd;
    g->Xdd = g->tXdd;
}

/* Strong coupling: re-solve the host inside every vehicle/track iteration
 * until no deck pad force changes by more than host_tol. */
static inline int gh_strong_callback(vtb_integrator *it, int iteration, void *user)
{
    (void)it;
    (void)iteration;
    struct gh_girder *g = user;
    gh_read(g);
    double change = 0.0;
    for (int s = 0; s < g->count; ++s) {
        change = fmax(change, fabs(g->fv[s] - g->fv_used[s]));
        change = fmax(change, fabs(g->fl[s] - g->fl_used[s]));
    }
    if (change <= g->host_tol) return 0;
    gh_solve_and_set(g);
    return 1;
}

/* One coupled step (staggered; the predictor of the strong scheme).
 * Returns the number of steps the integrator took: 0 once the vehicle has
 * stopped, and then the deck does not advance either. */
static inline int gh_step(struct gh_girder *g)
{
    int64_t taken = 0;
    gh_read(g);
    gh_solve_and_set(g);
    MUST(vtb_integrator_advance(g->it, 1, &taken));
    if (taken == 1) gh_commit(g);
    return (int)taken;
}

/* Start the deck in its static equilibrium under the pads' forces of the
 * prepared integrator: q = K^-1 f, at rest.  Returns the largest change
 * of the deck's deflection at a pad from the motion given before init
 * (m).  The caller resets the integrator, gives the new motion
 * (gh_set_start_motion) and inits again until the change is small: the
 * pads' forces depend (a little) on the deck's deflection. */
static inline double gh_static_start(struct gh_girder *g)
{
    double *z_old = gh_zeros(g->count);
    memcpy(z_old, g->z, (size_t)g->count * sizeof(double));
    gh_read(g);
    gh_static(g, g->fv, g->q);
    memset(g->qd, 0, (size_t)g->n_dof * sizeof(double));
    memset(g->qdd, 0, (size_t)g->n_dof * sizeof(double));
    g->X = g->Xd = g->Xdd = 0.0;
    gh_motion(g, g->q, g->qd, 0.0, 0.0);
    double change = 0.0;
    for (int s = 0; s < g->count; ++s) change = fmax(change, fabs(g->z[s] - z_old[s]));
    free(z_old);
    return change;
}

/* Fixed bearing force on the deck's pier, N (positive: the deck pushes the
 * pier forward). */
static inline double gh_bearing_force(const struct gh_girder *g)
{
    return g->kb * g->X + g->cx * g->Xd;
}

/* ---------------------------------------------------------------------- */
/* The independent check: three-moment equation                             */
/* ---------------------------------------------------------------------- */

/* Deflection (downward, m) at xi (from the deck's first end) of the
 * continuous beam (spans of g, pinned at every bearing, EI) under point
 * loads P[j] (downward, N) at xp[j], by Clapeyron's three-moment equation
 * for the support moments and superposition on each simply supported span.
 * Up to GH_MAX_SPANS spans. */
static inline double gh_three_moment(const struct gh_girder *g, int np, const double *xp,
                                     const double *P, double xi)
{
    int ns = g->n_spans, nm = ns - 1; /* unknown interior moments M_1..M_{ns-1} */
    double A[GH_MAX_SPANS][GH_MAX_SPANS] = {{0}}, r[GH_MAX_SPANS] = {0};
    /* M_{i-1} L_i + 2 M_i (L_i + L_{i+1}) + M_{i+1} L_{i+1}
     *   = - sum_{span i} P a (L_i^2 - a^2) / L_i - sum_{span i+1} P b (L^2 - b^2) / L,
     * a from the left end of span i, b from the right end of span i+1;
     * M sagging positive, P downward. */
    for (int i = 1; i <= nm; ++i) {
        double Li = g->span[i - 1], Lr = g->span[i];
        A[i - 1][i - 1] = 2.0 * (Li + Lr);
        if (i > 1) A[i - 1][i - 2] = Li;
        if (i < nm) A[i - 1][i] = Lr;
        double left = gh_bearing(g, i - 1), mid = gh_bearing(g, i), right = gh_bearing(g, i + 1);
        for (int j = 0; j < np; ++j) {
            if (xp[j] > left && xp[j] < mid) {
                double a = xp[j] - left;
                r[i - 1] -= P[j] * a * (Li * Li - a * a) / Li;
            } else if (xp[j] > mid && xp[j] < right) {
                double b = right - xp[j];
                r[i - 1] -= P[j] * b * (Lr * Lr - b * b) / Lr;
            }
        }
    }
    /* Gaussian elimination (tridiagonal, tiny) */
    for (int k = 0; k < nm; ++k)
        for (int i = k + 1; i < nm; ++i) {
            double f = A[i][k] / A[k][k];
            for (int j = k; j < nm; ++j) A[i][j] -= f * A[k][j];
            r[i] -= f * r[k];
        }
    double Msup[GH_MAX_SPANS + 1] = {0};
    for (int i = nm - 1; i >= 0; --i) {
        double s = r[i];
        for (int j = i + 1; j < nm; ++j) s -= A[i][j] * Msup[j + 1];
        Msup[i + 1] = s / A[i][i];
    }
    /* the span holding xi */
    int sp = 0;
    while (sp < ns - 1 && xi > gh_bearing(g, sp + 1)) ++sp;
    double left = gh_bearing(g, sp), L = g->span[sp], x = xi - left;
    /* end moments: linear moment M(x) = Ma (1 - x/L) + Mb x/L; the
     * deflection (down) of a simple beam under it is
     * x (L - x) [Ma (2L - x) + Mb (L + x)] / (6 L EI) */
    double Ma = Msup[sp], Mb = Msup[sp + 1];
    double d = x * (L - x) * (Ma * (2.0 * L - x) + Mb * (L + x)) / (6.0 * L * g->EI);
    /* point loads on the span: simple beam, load at a (b = L - a), deflection
     * at x <= a: P b x (L^2 - b^2 - x^2) / (6 L EI), mirrored for x > a */
    for (int j = 0; j < np; ++j) {
        double a = xp[j] - left;
        if (!(a > 0.0 && a < L)) continue;
        double b = L - a, xx = x;
        if (xx > a) { /* mirror */
            xx = L - x;
            b = a;
        }
        d += P[j] * b * xx * (L * L - b * b - xx * xx) / (6.0 * L * g->EI);
    }
    return d;
}

#endif
