/* Version, status codes and the error-message helper. */
#include <math.h>
#include <stdio.h>

#include "internal.h"

#define VTB_STR2(x) #x
#define VTB_STR(x) VTB_STR2(x)

int vtb_version_number(void) { return VTB_VERSION_NUMBER; }

const char *vtb_version_string(void)
{
    return VTB_STR(VTB_VERSION_MAJOR) "." VTB_STR(VTB_VERSION_MINOR) "." VTB_STR(
        VTB_VERSION_PATCH);
}

const char *vtb_strerror(int status)
{
    switch (status) {
    case VTB_OK: return "success";
    case VTB_E_NULL: return "a required pointer argument was NULL";
    case VTB_E_INVALID: return "an argument value is invalid";
    case VTB_E_KEY: return "unknown parameter or quantity key";
    case VTB_E_RANGE: return "an index or position is out of range";
    case VTB_E_NOMEM: return "out of memory";
    case VTB_E_STATE: return "call not allowed in the handle's current state";
    case VTB_E_SOLVER: return "a linear solver failed";
    case VTB_E_CONVERGENCE: return "an iteration did not converge";
    case VTB_E_NUMERIC: return "a non-finite number arose";
    case VTB_E_CALLBACK: return "a host callback returned non-zero";
    default: return "unknown status code";
    }
}

int vtb_fail(char *err, int status, const char *fmt, ...)
{
    if (err != NULL) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, VTB_ERRMSG_SIZE, fmt, ap);
        va_end(ap);
    }
    return status;
}

