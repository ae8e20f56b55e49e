/* Coupler parameters (docs/MODEL.md section 10). */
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

#endif
