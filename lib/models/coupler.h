/* The coupler (docs/MODEL.md section 10), one room: the handle and its
 * parameters (coupler.c's key table), and the coupler as a run holds it,
 * with its law, kinematics, pull on the cars, step and energy. */
#ifndef VTB_COUPLER_H
#define VTB_COUPLER_H

#include "internal.h"

#define VTB_COUPLER_NKEYS 5

struct vtb_coupler {
    double p[VTB_COUPLER_NKEYS];
    /* err points at err_buf: getters of a const handle report through it */
    char *err;
    char err_buf[VTB_ERRMSG_SIZE];
};

/* A coupler between car k (its rear end) and car k + 1 (its front end)
 * (docs/MODEL.md section 10). */
struct vtbi_coupler {
    double k_tension, k_compression, damping, slack, height;
    double e_front, e_rear; /* coupler point below the body CoM of car k, of car k+1 */
    /* state: elongation (tension positive), its rate, force and its parts */
    double d, dd, force, spring, damper;
    double force_prev; /* one step back, for the predictor */
    /* summary */
    double max_tension, max_compression, max_elongation, min_elongation;
    double dissipated;
    /* step scratch: the force the cars are solved with, and the force of
     * the coupler law at the cars' new iterate */
    double guess, d_new, dd_new, force_new, spring_new, damper_new;
};

/* A run's coupler from the handle's parameters p, its point below the body
 * CoM of the front and the rear car from the bodies' heights above the
 * rail top. */
VTB_HIDDEN void vtbi_coupler_setup(struct vtbi_coupler *cp, const double *p,
                                   double front_height, double rear_height);
/* Elongation d and its rate dd from the front and rear cars' body
 * displacements and velocities (the vehicle's DOF order). */
VTB_HIDDEN void vtbi_coupler_kinematics(const struct vtbi_coupler *cp, const double *q_front,
                                        const double *v_front, const double *q_rear,
                                        const double *v_rear, double *d, double *dd);
/* The coupler law: spring and damper force at elongation d, rate dd. */
VTB_HIDDEN void vtbi_coupler_law(const struct vtbi_coupler *cp, double d, double dd,
                                 double *spring, double *damper);
/* The pull (forces `guess`) on a car's body, x and pitch, of the coupler
 * ahead of it and the one behind it (NULL at the train's ends). */
VTB_HIDDEN void vtbi_coupler_pull(const struct vtbi_coupler *front,
                                  const struct vtbi_coupler *rear, double *fx, double *fth);
/* The state at the start from the cars' initial displacements and
 * velocities, the summary from there. */
VTB_HIDDEN void vtbi_coupler_start(struct vtbi_coupler *cp, const double *q_front,
                                   const double *v_front, const double *q_rear,
                                   const double *v_rear);
/* A step's first guess of the force: linear extrapolation. */
VTB_HIDDEN void vtbi_coupler_predict(struct vtbi_coupler *cp);
/* The law at the cars' new iterate; the new force becomes the next
 * pass's guess, and the change from the old guess is returned. */
VTB_HIDDEN double vtbi_coupler_iterate(struct vtbi_coupler *cp, const double *q_front,
                                       const double *v_front, const double *q_rear,
                                       const double *v_rear);
/* Commit the step: the damper's work, the new state, the summary. */
VTB_HIDDEN void vtbi_coupler_commit(struct vtbi_coupler *cp);
/* Elastic energy 1/2 k g(d)^2 at elongation d. */
VTB_HIDDEN double vtbi_coupler_elastic_energy(const struct vtbi_coupler *cp, double d);
/* Energy the dampers of n couplers dissipated since the start, J. */
VTB_HIDDEN double vtbi_coupler_dissipation(const struct vtbi_coupler *cps, int n);

#endif
