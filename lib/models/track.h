/* The track handle: its data and line profiles (the rail's finite
 * elements are in rail_fe.h). */
#ifndef VTB_TRACK_H
#define VTB_TRACK_H

#include <stddef.h>

#include "internal.h"
#include "track_resistance.h"

#define VTB_TRACK_NKEYS 17
#define VTB_TRACK_MAX_ELEMENTS_PER_SPAN 32

struct vtb_track {
    int kind;
    double p[VTB_TRACK_NKEYS];
    size_t n_gradient;
    double *gradient_x;
    double *gradient_permille;
    size_t n_irregularity;
    double *irregularity_x;
    double *irregularity_r;
    int n_monitor;
    int cap_monitor;
    double *monitor_x;
    /* resistance laws and temperature zones (track_resistance.c) */
    struct vtb_track_zones zones;
    /* err points at err_buf: getters of a const handle report through it */
    char *err;
    char err_buf[VTB_ERRMSG_SIZE];
};

/* Deep copy; NULL on out of memory. */
VTB_HIDDEN vtb_track *vtb_track_clone(const vtb_track *t);

/* Gradient (per mille) at chainage x; *hint caches the segment. */
VTB_HIDDEN double vtb_gradient_at(const vtb_track *t, double x, size_t *hint);
/* vtb_gradient_at, and the chainages [*lo, *hi) over which that gradient
 * holds (its segment; -INFINITY and INFINITY at the profile's ends): a
 * caller may keep the value for any x inside them. */
VTB_HIDDEN double vtb_gradient_segment(const vtb_track *t, double x, size_t *hint, double *lo,
                                       double *hi);
/* Integral of the gradient (per mille times m) from 0 to x, exact for the
 * piecewise-constant profile. */
VTB_HIDDEN double vtb_gradient_integral(const vtb_track *t, double x);
/* Irregularity r(x) and slope r'(x); returns 0, or -1 if x is outside the
 * sampled range (then r = r' = 0).  A smooth rail is 0 everywhere
 * (vtb_irregularity_at, inline; vtb_irregularity_sampled_at is the same
 * past that test). */
VTB_HIDDEN int vtb_irregularity_sampled_at(const vtb_track *t, double x, size_t *hint, double *r,
                                           double *slope);
static inline int vtb_irregularity_at(const vtb_track *t, double x, size_t *hint, double *r,
                                      double *slope)
{
    /* a smooth rail without a call (the step asks for every wheel in every
     * pass) */
    if (t->n_irregularity == 0) {
        *r = *slope = 0.0;
        return 0;
    }
    return vtb_irregularity_sampled_at(t, x, hint, r, slope);
}

#endif
