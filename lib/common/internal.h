/* Private helpers shared by the library's translation units. */
#ifndef VTB_INTERNAL_H
#define VTB_INTERNAL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>

#include "vtbrake.h"

#define VTB_ERRMSG_SIZE 256

#if defined(__GNUC__)
#define VTB_PRINTF(a, b) __attribute__((format(printf, a, b)))
#define VTB_HIDDEN __attribute__((visibility("hidden")))
#else
#define VTB_PRINTF(a, b)
#define VTB_HIDDEN
#endif

/* Format a message into a handle's buffer and return status, so that a
 * failing setter reads: return vtb_fail(h->err, VTB_E_INVALID, "...", v). */
VTB_HIDDEN int vtb_fail(char *err, int status, const char *fmt, ...)
    VTB_PRINTF(3, 4);

/* 1 if v is finite.  Inline: the vehicles' Newton tests every correction
 * with it, a dozen calls an iteration. */
static inline int vtb_finite(double v) { return isfinite(v) ? 1 : 0; }

/* Static message for a NULL handle passed to an *_errmsg() function. */
#define VTB_NULL_HANDLE_MSG "the handle is NULL"

#endif
