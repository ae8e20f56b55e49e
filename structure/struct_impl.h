/*
 * struct_impl.h - libvtbstruct's internals (not installed).
 */
#ifndef VTBS_STRUCT_IMPL_H
#define VTBS_STRUCT_IMPL_H

#include "vtbstruct.h"

#define VTBS_ERR_LEN 512
#define VTBS_BW 5   /* half-bandwidth: two nodes of 3 DOFs an element */
#define VTBS_NVEC 14

struct vtbs_bearing {
    int pier, side, span, kind, node;
    double kx, kz, kp, kx_eff; /* whole structure */
};

struct vtbs_load {
    double x, fx, fz, level;
};

/* A point of the deck at a chainage and a level: its 6 DOFs from dof0 and
 * the coefficients of the longitudinal motion at the level (cx), of the
 * deflection (cz) and of the rotation (ct). */
struct vtbs_probe {
    int dof0;
    double cx[6], cz[6], ct[6];
};

struct vtbs_deck {
    /* data */
    double x_begin, length;
    int n_spans, continuous;
    double span[VTBS_MAX_SPANS], pier[VTBS_MAX_SPANS + 1];
    double ea, ei, mass, zeta, f_1, f_2, h, e, share, dT, alpha, el_len;
    int n_bearings;
    struct vtbs_bearing b[VTBS_MAX_BEARINGS];
    int n_loads, cap_loads;
    struct vtbs_load *loads;
    /* model */
    int prepared, coupled;
    int n_el, n_nodes, n_dof;
    int span_first[VTBS_MAX_SPANS], span_last[VTBS_MAX_SPANS];
    int span_el[VTBS_MAX_SPANS], span_nel[VTBS_MAX_SPANS];
    double *node_x; /* from the deck's first end */
    int *el_node;   /* first node of each element */
    double *K, *M, *Kst, *Keff;
    double ray_a, ray_b;
    /* Newmark */
    double dt, gamma, a0, a1, a2, a3, a4, a5;
    double *vec;
    double *q, *qd, *qdd, *tq, *tqd, *tqdd, *f_ext, *rhs, *w1, *w2;
    /* energy: the loads of the last committed step (all, supports only)
     * and of the trial; the account since its reset */
    double *F_prev, *S_prev, *F_now, *S_now;
    double e_start, e_damp, e_work, e_support;
    char err[VTBS_ERR_LEN];
};

int vtbs_fail(char *err, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void vtbs_band_matvec(int n, const double *a, const double *x, double *y);
int vtbs_band_factor(int n, double *a);
void vtbs_band_solve(int n, const double *a, double *b);
void vtbs_band_add(double *a, int i, int j, double v);

int vtbs_deck_prepare(vtbs_deck *d);
int vtbs_deck_probe(const vtbs_deck *d, double x, double level, struct vtbs_probe *p);
double vtbs_probe_dot(const struct vtbs_probe *p, const double *c, const double *u);
void vtbs_probe_load(const struct vtbs_probe *p, double fx, double fz_up, double *f);
void vtbs_deck_external(vtbs_deck *d);
int vtbs_deck_newmark_setup(vtbs_deck *d, double dt, double beta, double gamma);
void vtbs_deck_trial(vtbs_deck *d);
void vtbs_deck_commit(vtbs_deck *d);
void vtbs_deck_energy_reset(vtbs_deck *d);

#endif
