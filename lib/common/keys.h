/* One row of a keyed parameter table (the integrator's options, the brake
 * keys) and its checks. */
#ifndef VTB_KEYS_H
#define VTB_KEYS_H

#include "internal.h"

/* A row: its default and the values it accepts, the finite values in
 * [min, max] (an open end excludes the bound), whole numbers only where
 * `whole`; `runtime`: it may change during a run.  `accepts` completes the
 * message "WHAT NAME must be ...". */
struct vtbi_key_info {
    const char *name;
    double value;
    double min, max;
    int min_open, max_open;
    int whole;
    int runtime;
    const char *accepts;
};

/* VTB_OK if value may be set now for row k (`prepared`: a run is
 * prepared, and only runtime rows may change), else the status with a
 * message in err that names `what` ("option", "brake key") and the value. */
VTB_HIDDEN int vtbi_key_check(char *err, int prepared, const struct vtbi_key_info *k,
                              const char *what, double value);
/* The closed range vtbi_key_check() accepts: an open end reports the
 * nearest accepted double, an infinite one +-DBL_MAX. */
VTB_HIDDEN void vtbi_key_bounds(const struct vtbi_key_info *k, double *min, double *max);

#endif
