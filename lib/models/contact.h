/* Wheel-rail contact laws: Hertz vertical, Polach and rigid longitudinal. */
#ifndef VTB_CONTACT_H
#define VTB_CONTACT_H

#include "internal.h"

#define VTB_CONTACT_NKEYS 12

struct vtb_contact {
    int law;
    double p[VTB_CONTACT_NKEYS];
    /* err points at err_buf: getters of a const handle report through it */
    char *err;
    char err_buf[VTB_ERRMSG_SIZE];
};

/* The Polach force magnitude and its partial derivatives. */
struct vtb_polach_result {
    double force;     /* N, >= 0 */
    double mu;        /* friction coefficient */
    double d_creep;   /* dF / d creepage */
    double d_slip;    /* dF / d slip velocity through mu(w), creepage fixed */
    double d_load;    /* dF / dP */
};

/* Evaluate the Polach law with constants p (indexed by vtb_contact_key) for
 * load P >= 0, creepage >= 0 and slip velocity w >= 0. */
VTB_HIDDEN void vtb_polach_eval(const double *p, double P, double creepage, double w,
                                struct vtb_polach_result *out);

/* The products of the constants that vtb_polach_eval forms in every call,
 * formed once (vtb_polach_prepare), in its order. */
struct vtb_polach_consts {
    double mu0, A, one_minus_A, B, kA, kS;
    double dmu;       /* -mu0 (1 - A) B */
    double stiffness; /* G pi a b c11 / 4 */
};

VTB_HIDDEN void vtb_polach_prepare(const double *p, struct vtb_polach_consts *c);
/* vtb_polach_eval from prepared constants, the same bits; without
 * derivatives (0) only force and mu are set. */
VTB_HIDDEN void vtb_polach_eval_prepared(const struct vtb_polach_consts *c, double P,
                                         double creepage, double w, int derivatives,
                                         struct vtb_polach_result *out);

/* vtb_polach_eval_prepared of four contacts (a car's wheels), P[j],
 * creepage[j], w[j] -> force[j], ..., the same bits: their arithmetic
 * two a pair where the compiler has vector types. */
struct vtb_polach4 {
    double force[4], mu[4], d_creep[4], d_slip[4], d_load[4];
};
VTB_HIDDEN void vtb_polach_eval4(const struct vtb_polach_consts *c, const double *P,
                                 const double *creepage, const double *w, int derivatives,
                                 struct vtb_polach4 *out);

#endif
