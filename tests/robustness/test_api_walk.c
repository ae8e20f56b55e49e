/*
 * test_api_walk (public API only): every VTB_API function of vtbrake.h is
 * called with NULL for each pointer argument and with each invalid value
 * class for its value arguments, in the right and the wrong state.  Each
 * such call must return its documented status, and where the function has
 * a handle, the handle's message must name the culprit (the parameter, the
 * array element, the key or index printed, the state).  Rejected setter
 * calls must leave the value as it was; accepted extreme values (tiny,
 * huge) must lead to an error status or to finite results, never to VTB_OK
 * with NaN or inf.
 *
 * tests/unit/test_validation covers the setters' message wording per key
 * with NaN, +-inf and one or two out-of-range values; this walk is generic
 * over value classes (the rule of each key is restated here from the
 * header, an independent oracle), and covers what test_validation does
 * not: getters, the support API, the irregularity functions, callbacks,
 * state errors, extreme accepted values and their consequences.
 *
 * The walk checks itself: argv[1] is the path of vtbrake.h, and every
 * function declared VTB_API there must have been called.
 *
 * Usage: test_api_walk path/to/vtbrake.h [--bug <id>]   (see vtb_check.h)
 */
#include <ctype.h>
#include <float.h>
#include <limits.h>
#include <stdint.h>

#include "key_api.h"
#include "rob.h"

/* ---- bookkeeping ------------------------------------------------------ */

static int n_invalid = 0; /* calls that must fail */
static int n_valid = 0;   /* boundary / extreme calls that must succeed */

#define MAX_FN 128
static struct {
    const char *name;
    int invalid, valid;
} fns[MAX_FN];
static int n_fns = 0;

static int *fn_slot(const char *name, int valid)
{
    for (int i = 0; i < n_fns; ++i)
        if (strcmp(fns[i].name, name) == 0) return valid ? &fns[i].valid : &fns[i].invalid;
    if (n_fns == MAX_FN) abort();
    fns[n_fns].name = name;
    return valid ? &fns[n_fns++].valid : &fns[n_fns++].invalid;
}

static void visit(const char *fn, int valid)
{
    ++*fn_slot(fn, valid);
    if (valid) ++n_valid;
    else ++n_invalid;
}

/* A call that must fail with `want`.  msg: the handle's message after the
 * call (NULL: the function has no handle, or the handle is NULL).  needle:
 * what the message must contain (a substring) to name the culprit.
 * bug: NULL, or the id of a known bug that breaks the message check. */
static void bad_(const char *fn, const char *what, int got, int want, const char *msg,
                 const char *needle, const char *bug, const char *file, int line)
{
    char name[512];
    visit(fn, 0);
    snprintf(name, sizeof name, "%s(%s) -> %d (%s)", fn, what, want, vtb_strerror(want));
    check_int_(name, got, want, 0, file, line);
    if (msg == NULL || needle == NULL) return;
    int ok = msg[0] != '\0' && strstr(msg, needle) != NULL;
    snprintf(name, sizeof name, "%s(%s): message \"%s\" names \"%s\"", fn, what, msg, needle);
    if (bug != NULL) known_bug_(bug, name, ok, file, line);
    else check_true_(name, ok, 0, file, line);
}
#define BAD(fn, what, call, want, msg, needle) \
    bad_((fn), (what), (call), (want), (msg), (needle), NULL, __FILE__, __LINE__)
/* the same, where a known bug leaves the message unset */
#define BAD_B(bug, fn, what, call, want, msg, needle) \
    bad_((fn), (what), (call), (want), (msg), (needle), (bug), __FILE__, __LINE__)

static void good_(const char *fn, const char *what, int got, const char *file, int line)
{
    char name[512];
    visit(fn, 1);
    snprintf(name, sizeof name, "%s(%s) -> VTB_OK", fn, what);
    check_int_(name, got, VTB_OK, 0, file, line);
}
#define GOOD(fn, what, call) good_((fn), (what), (call), __FILE__, __LINE__)

/* "a message is set" for the known bug of getters leaving it unset */
#define BUG_GETTER_MSG "getter-message"
/* huge or tiny but accepted parameters give VTB_OK and non-finite results */
#define BUG_NONFINITE "nonfinite-accepted"
/* vtb_irregularity_generate returns VTB_OK with NaN samples */
#define BUG_GENERATE_NAN "generate-nan"
/* set_support_motion(first = INT_MAX) overflows and is accepted */
#define BUG_SUPPORT_OVERFLOW "support-motion-overflow"
/* vtb_contact_polach_force returns VTB_OK with a NaN force */
#define BUG_POLACH_NAN "polach-nan"
/* vtb_hertz_coefficient returns inf for valid arguments */
#define BUG_HERTZ_INF "hertz-inf"

/* ---- value classes ---------------------------------------------------- */

static const double vclass[] = {NAN,     INFINITY, -INFINITY, 0.0,    -0.0,   -1.0,
                                1e-300,  5e-324,   1e300,     -1e300, DBL_MAX};
#define NVCLASS (int)(sizeof vclass / sizeof vclass[0])
static const int iclass[] = {-1, INT_MIN, INT_MAX, 1000, -1000};
#define NICLASS (int)(sizeof iclass / sizeof iclass[0])

enum rule { R_POS, R_NONNEG, R_BOOL, R_RANGE };

struct keyrule {
    int key;
    const char *name;
    enum rule rule;
    double lo, hi;
    int lo_open, integer;
    int nextra;
    double extra[4]; /* boundary values, valid and invalid */
};

static int rule_valid(const struct keyrule *r, double v)
{
    if (!isfinite(v)) return 0;
    switch (r->rule) {
    case R_POS: return v > 0.0;
    case R_NONNEG: return v >= 0.0;
    case R_BOOL: return v == 0.0 || v == 1.0;
    case R_RANGE:
        if (r->lo_open ? !(v > r->lo) : !(v >= r->lo)) return 0;
        if (!(v <= r->hi)) return 0;
        if (r->integer && v != floor(v)) return 0;
        return 1;
    }
    return 0;
}

#define EX(...) (int)(sizeof((double[]){__VA_ARGS__}) / sizeof(double)), {__VA_ARGS__}

static const struct keyrule vehicle_rules[] = {
    {VTB_VEHICLE_MC, "mc", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_JC, "Jc", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_MT, "mt", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_JT, "Jt", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_MW, "mw", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_JW, "Jw", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_KSZ, "ksz", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_CSZ, "csz", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_KSX, "ksx", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_CSX, "csx", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_KPZ, "kpz", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_CPZ, "cpz", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_KPX, "kpx", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_CPX, "cpx", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_LC, "lc", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_LT, "lt", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_RW, "Rw", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_H1, "h1", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_H2, "h2", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_H3, "h3", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_BRAKE_REACTION, "brake_reaction", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
    {VTB_VEHICLE_LENGTH, "length", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_DAVIS_A, "davis_a", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_DAVIS_B, "davis_b", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_VEHICLE_DAVIS_C, "davis_c", R_NONNEG, 0, 0, 0, 0, 0, {0}},
};
static const struct keyrule coupler_rules[] = {
    {VTB_COUPLER_STIFFNESS, "stiffness", R_RANGE, 0.0, 1e12, 1, 0, EX(1e12, 1.0000001e12)},
    {VTB_COUPLER_STIFFNESS_COMPRESSION, "stiffness_compression", R_RANGE, 0.0, 1e12, 1, 0,
     EX(1e12, 1.0000001e12)},
    {VTB_COUPLER_DAMPING, "damping", R_RANGE, 0.0, 1e12, 0, 0, EX(1e12, 1.0000001e12)},
    {VTB_COUPLER_SLACK, "slack", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_COUPLER_HEIGHT, "height", R_RANGE, 0.0, 5.0, 1, 0, EX(5.0, 5.0000001)},
};
static const struct keyrule track_rules[] = {
    {VTB_TRACK_E, "E", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_I, "I", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_A, "A", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_M1, "m1", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_SPACING, "spacing", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_KZ1, "kz1", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_CZ1, "cz1", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_KX1, "kx1", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_CX1, "cx1", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_AR, "ar", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_BR, "br", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_LENGTH, "length", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_ELEMENTS_PER_SPAN, "elements per span", R_RANGE, 1.0, 32.0, 0, 1,
     EX(1.0, 32.0, 33.0, 2.5)},
    {VTB_TRACK_ELEMENT_BENDING, "element bending", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
    {VTB_TRACK_ALPHA, "alpha", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_TRACK_RAIL_TEMPERATURE_CHANGE, "rail temperature change", R_RANGE, -200.0, 200.0, 0, 0,
     EX(-200.0, 200.0, 200.0001, -200.0001)},
    {VTB_TRACK_FREE_ENDS, "free ends", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
};
static const struct keyrule contact_rules[] = {
    {VTB_CONTACT_KH, "kH", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_MU0, "mu0", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_KA, "kA", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_KS, "kS", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_A, "A", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001, 0.5)},
    {VTB_CONTACT_B, "B", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_SEMI_A, "semi-axis a", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_SEMI_B, "semi-axis b", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_C11, "c11", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_G, "G", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_V_MIN, "v_min", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_CONTACT_RIGID_DECEL, "rigid deceleration", R_NONNEG, 0, 0, 0, 0, 0, {0}},
};
static const struct keyrule option_rules[] = {
    {VTB_OPT_DT, "dt", R_RANGE, 0.0, 1e-3, 1, 0, EX(1e-3, 1.0000001e-3)},
    {VTB_OPT_BETA, "beta", R_RANGE, 0.0, 0.5, 1, 0, EX(0.5, 0.5000001)},
    {VTB_OPT_GAMMA, "gamma", R_RANGE, 0.5, 1.0, 0, 0, EX(0.5, 0.4999999, 1.0, 1.0000001)},
    {VTB_OPT_TOLERANCE, "tolerance", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_OPT_MAX_ITERATIONS, "max_iterations", R_RANGE, 1.0, 10000.0, 0, 1,
     EX(1.0, 1.5, 10000.0, 10001.0)},
    {VTB_OPT_STOP_SPEED, "stop_speed", R_POS, 0, 0, 0, 0, 0, {0}},
    {VTB_OPT_SPEED, "speed", R_RANGE, 0.0, 200.0, 0, 0, EX(200.0, 200.0001)},
    {VTB_OPT_BRAKE_TIME, "brake_time", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_OPT_BRAKE_RISE, "brake_rise", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_OPT_START_CHAINAGE, "start_chainage", R_RANGE, -1e7, 1e7, 0, 0,
     EX(1e7, -1e7, 1.0000001e7, -1.0000001e7)},
    {VTB_OPT_STAND_TIME, "stand_time", R_RANGE, 0.0, 1e9, 0, 0, EX(0.0, 1e9, -1e-9, 1.0000001e9)},
    {VTB_OPT_DAVIS_LEAD_C, "davis_lead_c", R_NONNEG, 0, 0, 0, 0, 0, {0}},
    {VTB_OPT_STAND_HOLD_AT_REST, "stand_hold_at_rest", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
};
/* the brake system's keys (vtb_integrator_set_brake, since 1.1), restated
 * from vtbrake.h; the inner radius's open upper end 2 is its predecessor */
#define BELOW_2 1.9999999999999998
static const struct keyrule brake_rules[] = {
    {VTB_BRAKE_HOLD_SPEED, "hold_speed", R_RANGE, 0.0, 200.0, 0, 0, EX(200.0, 200.0001)},
    {VTB_BRAKE_HOLD_KP, "hold_kp", R_RANGE, 0.0, 1e9, 0, 0, EX(1e9, 1.0000001e9)},
    {VTB_BRAKE_HOLD_KI, "hold_ki", R_RANGE, 0.0, 1e9, 0, 0, EX(1e9, 1.0000001e9)},
    {VTB_BRAKE_HOLD_FEEDFORWARD, "hold_feedforward", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
    {VTB_BRAKE_HOLD_TORQUE_MAX, "hold_torque_max", R_RANGE, 0.0, 1e6, 1, 0,
     EX(1e6, 1.000001e6)},
    {VTB_BRAKE_HOLD_END_TIME, "hold_end_time", R_RANGE, 0.0, 1e9, 0, 0, EX(1e9, 1.0000001e9)},
    {VTB_BRAKE_HOLD_END_DISTANCE, "hold_end_distance", R_RANGE, 0.0, 1e9, 0, 0,
     EX(1e9, 1.0000001e9)},
    {VTB_BRAKE_HOLD_SETTLE_BAND, "hold_settle_band", R_RANGE, 0.0, 100.0, 1, 0,
     EX(100.0, 100.0001)},
    {VTB_BRAKE_HOLD_SETTLE_TIME, "hold_settle_time", R_RANGE, 0.0, 1e4, 0, 0,
     EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP, "wsp", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
    {VTB_BRAKE_WSP_SLIP_ABS, "wsp_slip_abs", R_RANGE, 0.0, 100.0, 0, 0, EX(100.0, 100.0001)},
    {VTB_BRAKE_WSP_SLIP_REL, "wsp_slip_rel", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_WSP_DECEL_SLIP, "wsp_decel_slip", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_WSP_DECEL, "wsp_decel", R_RANGE, 0.0, 1e4, 0, 0, EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP_REACCEL, "wsp_reaccel", R_RANGE, 0.0, 1e4, 0, 0, EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP_DUMP_RATE, "wsp_dump_rate", R_RANGE, 0.0, 1e4, 1, 0, EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP_REAPPLY_RATE, "wsp_reapply_rate", R_RANGE, 0.0, 1e4, 1, 0,
     EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP_WATCHDOG, "wsp_watchdog", R_RANGE, 0.0, 1e4, 1, 0, EX(1e4, 1.0001e4)},
    {VTB_BRAKE_WSP_MIN_SPEED, "wsp_min_speed", R_RANGE, 0.0, 200.0, 0, 0, EX(200.0, 200.0001)},
    {VTB_BRAKE_WSP_FILTER, "wsp_filter", R_RANGE, 0.0, 10.0, 0, 0, EX(10.0, 10.0001)},
    {VTB_BRAKE_HEAT, "heat", R_BOOL, 0, 0, 0, 0, EX(0.5, 1.0, 2.0)},
    {VTB_BRAKE_HEAT_DISCS, "heat_discs", R_RANGE, 1.0, 8.0, 0, 1, EX(1.0, 8.0, 2.5, 9.0)},
    {VTB_BRAKE_HEAT_OUTER_RADIUS, "heat_outer_radius", R_RANGE, 0.0, 2.0, 1, 0,
     EX(2.0, 2.0000001)},
    {VTB_BRAKE_HEAT_INNER_RADIUS, "heat_inner_radius", R_RANGE, 0.0, BELOW_2, 0, 0,
     EX(1.9, 2.0)},
    {VTB_BRAKE_HEAT_THICKNESS, "heat_thickness", R_RANGE, 0.0, 1.0, 1, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_HEAT_DENSITY, "heat_density", R_RANGE, 0.0, 1e5, 1, 0, EX(1e5, 1.00001e5)},
    {VTB_BRAKE_HEAT_SPECIFIC_HEAT, "heat_specific_heat", R_RANGE, 0.0, 1e5, 1, 0,
     EX(1e5, 1.00001e5)},
    {VTB_BRAKE_HEAT_SHARE, "heat_share", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_HEAT_AREA_FACTOR, "heat_area_factor", R_RANGE, 1.0, 100.0, 0, 0,
     EX(1.0, 0.9999999, 100.0, 100.0001)},
    {VTB_BRAKE_HEAT_AIR_CONDUCTIVITY, "heat_air_conductivity", R_RANGE, 0.0, 10.0, 1, 0,
     EX(10.0, 10.0001)},
    {VTB_BRAKE_HEAT_AIR_VISCOSITY, "heat_air_viscosity", R_RANGE, 0.0, 1.0, 1, 0,
     EX(1.0, 1.0000001)},
    {VTB_BRAKE_HEAT_H_MIN, "heat_h_min", R_RANGE, 0.0, 1e4, 0, 0, EX(1e4, 1.0001e4)},
    {VTB_BRAKE_HEAT_EMISSIVITY, "heat_emissivity", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_HEAT_AMBIENT, "heat_ambient", R_RANGE, 0.0, 2000.0, 1, 0, EX(2000.0, 2000.001)},
    {VTB_BRAKE_HEAT_INITIAL, "heat_initial", R_RANGE, 0.0, 2000.0, 0, 0, EX(2000.0, 2000.001)},
    {VTB_BRAKE_HEAT_FADE, "heat_fade", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
    {VTB_BRAKE_HEAT_FADE_ONSET, "heat_fade_onset", R_RANGE, 0.0, 2000.0, 1, 0,
     EX(2000.0, 2000.001)},
    {VTB_BRAKE_HEAT_FADE_MIN, "heat_fade_min", R_RANGE, 0.0, 1.0, 0, 0, EX(1.0, 1.0000001)},
};
#define COUNT(a) (int)(sizeof(a) / sizeof((a)[0]))

/* ---- the generic key walk --------------------------------------------- */

/* Accepted extreme values, to be tried in a run afterwards. */
struct extreme {
    int which; /* 0 vehicle, 1 track, 2 contact, 3 option, 4 coupler, 5 brake */
    int key;
    double value;
    const char *name;
};
static struct extreme extremes[512];
static int n_extremes = 0;

static void walk_keys(const struct key_api *a, const struct keyrule *rules, int nrules, int which)
{
    char what[160], val[64];
    CHECK_INT(a->what, nrules, a->nkeys); /* the rules cover every key */
    for (int i = 0; i < nrules; ++i) {
        const struct keyrule *r = &rules[i];
        double vals[NVCLASS + 4];
        int nv = 0;
        for (int j = 0; j < NVCLASS; ++j) vals[nv++] = vclass[j];
        for (int j = 0; j < r->nextra; ++j) vals[nv++] = r->extra[j];
        for (int j = 0; j < nv; ++j) {
            double v = vals[j], before = NAN, after = NAN;
            a->get(a->h, r->key, &before);
            int st = a->set(a->h, r->key, v);
            a->get(a->h, r->key, &after);
            snprintf(val, sizeof val, "%g", v);
            snprintf(what, sizeof what, "%s, %s", r->name, val);
            if (rule_valid(r, v)) {
                GOOD(a->set_name, what, st);
                CHECK_TRUE_Q("accepted value reads back", memcmp(&after, &v, sizeof v) == 0);
                CHECK_TRUE_Q("accepted value clears the message", a->msg(a->h)[0] == '\0');
                int extreme = fabs(v) >= 1e300 || (v != 0.0 && fabs(v) <= 1e-300);
                if (extreme && n_extremes < COUNT(extremes))
                    extremes[n_extremes++] = (struct extreme){which, r->key, v, r->name};
                a->set(a->h, r->key, before); /* restore */
            } else {
                const char *msg = a->msg(a->h);
                BAD(a->set_name, what, st, VTB_E_INVALID, msg, r->name);
                snprintf(what, sizeof what, "%s = %s: message \"%s\" prints the value", r->name,
                         val, msg);
                CHECK_TRUE_Q(what, has_word(msg, val));
                snprintf(what, sizeof what, "%s = %s rejected: value unchanged", r->name, val);
                CHECK_TRUE_Q(what, memcmp(&before, &after, sizeof before) == 0);
            }
        }
    }
    /* unknown keys, NULL out pointer, NULL handle */
    for (int j = 0; j < NICLASS + 2; ++j) {
        int key = j < NICLASS ? iclass[j] : a->nkeys + (j - NICLASS);
        double v = 12345.0;
        snprintf(val, sizeof val, "%d", key);
        snprintf(what, sizeof what, "key %d", key);
        BAD(a->set_name, what, a->set(a->h, key, 1.0), VTB_E_KEY, a->msg(a->h), val);
        BAD_B(BUG_GETTER_MSG, a->get_name, what, a->get(a->h, key, &v), VTB_E_KEY, a->msg(a->h),
              val);
        CHECK_TRUE_Q("failed get leaves *value alone", v == 12345.0);
    }
    BAD_B(BUG_GETTER_MSG, a->get_name, "value NULL", a->get(a->h, 0, NULL), VTB_E_NULL,
          a->msg(a->h), "value");
    double v;
    BAD(a->set_name, "handle NULL", a->set(NULL, 0, 1.0), VTB_E_NULL, NULL, NULL);
    BAD(a->get_name, "handle NULL", a->get(NULL, 0, &v), VTB_E_NULL, NULL, NULL);
    const char *m0 = a->msg(NULL);
    CHECK_TRUE_Q("errmsg(NULL) is a static non-empty string", m0 != NULL && m0[0] != '\0');
}

/* ---- extreme accepted values must not give VTB_OK with NaN ------------ */

static void run_extremes(void)
{
    int n_ok = 0, n_err = 0, n_bad = 0;
    for (int i = 0; i < n_extremes; ++i) {
        const struct extreme *e = &extremes[i];
        struct case_spec cs = rob_default_case();
        cs.monitor = 30.0;
        cs.speed = 20.0;
        cs.torque = 5000.0;
        struct case_parts p = case_parts(&cs);
        if (e->which == 0) MUST(vtb_vehicle_set(p.v, e->key, e->value));
        if (e->which == 1) MUST(vtb_track_set(p.t, e->key, e->value));
        if (e->which == 2) MUST(vtb_contact_set(p.k, e->key, e->value));
        vtb_integrator *it = NULL;
        if (e->which == 4) { /* a coupler value: a train of two on a ring that holds it */
            MUST(vtb_track_set(p.t, VTB_TRACK_LENGTH, 90.0));
            vtb_coupler *cp = NULL;
            MUST(vtb_coupler_create(&cp));
            MUST(vtb_coupler_set(cp, e->key, e->value));
            vtb_vehicle *cars[2] = {p.v, p.v};
            vtb_coupler *cps[1] = {cp};
            MUST(vtb_integrator_create_train(2, cars, cps, p.t, p.k, &it));
            vtb_coupler_free(cp);
            vtb_vehicle_free(p.v);
            vtb_track_free(p.t);
            vtb_contact_free(p.k);
            MUST(vtb_integrator_set_option(it, VTB_OPT_SPEED, cs.speed));
            MUST(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, cs.torque));
            MUST(vtb_integrator_set_car_brake_delay(it, 1, 0.001)); /* load the coupler */
        } else {
            it = case_integrator(&cs, p);
        }
        if (e->which == 3) MUST(vtb_integrator_set_option(it, e->key, e->value));
        if (e->which == 5) { /* a brake value, with every part of the brake system on */
            MUST(vtb_integrator_set_brake(it, e->key, e->value));
            if (e->key != VTB_BRAKE_HOLD_SPEED)
                MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_SPEED, cs.speed));
            MUST(vtb_integrator_set_brake(it, VTB_BRAKE_WSP, 1.0));
            MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT, 1.0));
        }
        int st = vtb_integrator_init(it);
        if (st == VTB_OK) st = vtb_integrator_step(it, 20);
        char msg[300]; /* the queries below may overwrite the handle's message */
        snprintf(msg, sizeof msg, "%s", vtb_integrator_errmsg(it));
        int nv = 0, bad = rob_nonfinite_outputs(it, &nv);
        char name[600];
        snprintf(name, sizeof name,
                 "%s %s = %g accepted; init + 20 steps -> %d (%s), %d values read, %d "
                 "non-finite",
                 e->which == 0   ? "vehicle"
                 : e->which == 1 ? "track"
                 : e->which == 2 ? "contact"
                 : e->which == 4 ? "coupler"
                 : e->which == 5 ? "brake"
                                 : "option",
                 e->name, e->value, st, st == VTB_OK ? "" : msg, nv, bad);
        if (st != VTB_OK) {
            ++n_err;
            CHECK_TRUE_Q("an error status comes with a message", msg[0] != '\0');
        } else {
            ++n_ok;
        }
        n_bad += bad > 0;
        /* every instance is one bug: init and step do not check that the
         * state and the energy account they produce are finite */
        KNOWN_BUG(BUG_NONFINITE, name, bad == 0);
        if (bad > 0 || st != VTB_OK) printf("  %s\n", name);
        vtb_integrator_free(it);
    }
    printf("extreme accepted values: %d runs, %d gave an error status, %d ran, %d with "
           "non-finite outputs\n",
           n_extremes, n_err, n_ok, n_bad);

    /* found by the fuzzer: wheel and bogie masses of 1e100 on a 180 m ring;
     * init and 14 steps return VTB_OK while the energy account overflows
     * (kinetic, elastic, residual NaN, track damping inf) */
    struct case_spec cs = rob_default_case();
    cs.track_length = 180.0;
    cs.speed = 20.0;
    cs.torque = 0.0;
    struct case_parts p = case_parts(&cs);
    MUST(vtb_vehicle_set(p.v, VTB_VEHICLE_MW, 1e100));
    MUST(vtb_vehicle_set(p.v, VTB_VEHICLE_MT, 1e100));
    vtb_integrator *it = case_integrator(&cs, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_MAX_ITERATIONS, 20.0));
    int worst = 0, st = VTB_OK, k;
    for (k = 0; k < 20 && st == VTB_OK; ++k) {
        st = vtb_integrator_step(it, 1);
        int bad = rob_nonfinite_outputs(it, NULL);
        if (st == VTB_OK && bad > worst) worst = bad;
    }
    char name[300];
    snprintf(name, sizeof name, "mw = mt = 1e100, 180 m ring: steps that return VTB_OK leave "
             "every query finite (%d non-finite after a successful step)", worst);
    KNOWN_BUG(BUG_NONFINITE, name, worst == 0);
    vtb_integrator_free(it);
}

/* ---- NULL for each pointer argument: one table ------------------------- */

/* The objects the table's calls use, in the states the calls need: a fresh
 * vehicle, track, contact and coupler, the default single car with one
 * monitor point and the default train of two cars, both prepared, valid
 * input arrays, room for every output, and the create calls' *out (new_*:
 * garbage before each call, so that a failed call must reset it). */
struct walk_objs {
    vtb_vehicle *veh;
    vtb_track *trk, *train_trk;
    vtb_contact *con;
    vtb_coupler *cp;
    vtb_integrator *it, *train;
    vtb_vehicle *cars[2];
    vtb_coupler *cps[1];
    double x[3], y[3], r[8], d[1], q[VTB_NUM_DOF], M[VTB_NUM_DOF * VTB_NUM_DOF], s[100];
    int i;
    int64_t taken;
    vtb_vehicle *new_veh;
    vtb_track *new_trk;
    vtb_contact *new_con;
    vtb_coupler *new_cp;
    vtb_integrator *new_it;
};

/* whose message a refused call must set */
enum walk_msg { WM_NONE, WM_VEHICLE, WM_TRACK, WM_CONTACT, WM_IT, WM_TRAIN };

/* The table: X(function without "vtb_", whose message, the known bug that
 * leaves the message unset or NULL, the arguments of a valid call, the
 * names of its pointer arguments in order).  Each name is walked: the call
 * with that argument NULL (P(k, ...): argument k) must give VTB_E_NULL and
 * the message must name the argument (no message for the handle argument
 * itself, nor for the functions without a handle); a failed create must
 * set *out = NULL.  A name in brackets, "[M]", is an optional argument:
 * NULL gives VTB_OK. */
#define P(k, ptr) ((nul >> (k)) & 1u ? NULL : (ptr))
#define IT P(0, o->it)
#define TRAIN P(0, o->train)
#define D1 P(1, o->d)
#define I1 P(1, &o->i)
#define Q3 P(1, o->q), P(2, o->q), P(3, o->q)
#define NEW_IT(k) P(k, &o->new_it)
#define G BUG_GETTER_MSG
#define NULL_CALLS(X)                                                                              \
    X(vehicle_create, WM_NONE, NULL, (P(0, &o->new_veh)), "out")                                   \
    X(track_create, WM_NONE, NULL, (VTB_TRACK_CIRCULAR, P(0, &o->new_trk)), "out")                 \
    X(contact_create, WM_NONE, NULL, (P(0, &o->new_con)), "out")                                   \
    X(coupler_create, WM_NONE, NULL, (P(0, &o->new_cp)), "out")                                    \
    X(integrator_create, WM_NONE, NULL, (P(0, o->veh), P(1, o->trk), P(2, o->con), NEW_IT(3)),     \
      "vehicle", "track", "contact", "out")                                                        \
    X(integrator_create_train, WM_NONE, NULL,                                                      \
      (2, P(0, o->cars), P(1, o->cps), P(2, o->train_trk), P(3, o->con), NEW_IT(4)),               \
      "cars", "[couplers]", "track", "contact", "out")                                             \
    X(vehicle_total_mass, WM_VEHICLE, G, (P(0, o->veh), D1), "handle", "mass")                     \
    X(vehicle_matrices, WM_VEHICLE, NULL, (P(0, o->veh), P(1, o->M), P(2, o->M), P(3, o->M)),      \
      "handle", "[M]", "[K]", "[C]")                                                               \
    X(track_kind, WM_TRACK, G, (P(0, o->trk), I1), "handle", "kind")                               \
    X(track_monitor_count, WM_TRACK, G, (P(0, o->trk), I1), "handle", "n")                         \
    X(track_set_gradient, WM_TRACK, NULL, (P(0, o->trk), 3, P(1, o->x), P(2, o->y)),               \
      "handle", "x_start", "permille")                                                             \
    X(track_set_irregularity, WM_TRACK, NULL, (P(0, o->trk), 3, P(1, o->x), P(2, o->r)),           \
      "handle", "x", "r")                                                                          \
    X(track_add_monitor, WM_TRACK, NULL, (P(0, o->trk), 10.0, I1), "handle", "[index]")            \
    X(contact_set_law, WM_CONTACT, NULL, (P(0, o->con), VTB_CONTACT_POLACH), "handle")             \
    X(contact_law, WM_CONTACT, G, (P(0, o->con), I1), "handle", "law")                             \
    X(contact_set_surface, WM_CONTACT, NULL, (P(0, o->con), 0), "handle")                          \
    X(contact_polach_force, WM_CONTACT, G, (P(0, o->con), 1e4, 0.01, 0.1, D1, P(2, o->d)),         \
      "handle", "force", "[mu]")                                                                   \
    X(integrator_set_brake_torque, WM_IT, NULL, (IT, 0, 1.0), "handle")                            \
    X(integrator_get_option, WM_IT, NULL, (IT, VTB_OPT_DT, D1), "handle", "value")                 \
    X(integrator_option_bounds, WM_IT, NULL, (IT, VTB_OPT_DT, D1, P(2, o->d)),                     \
      "handle", "[min]", "[max]")                                                                  \
    X(integrator_step, WM_IT, NULL, (IT, 1), "handle")                                             \
    X(integrator_advance, WM_IT, NULL, (IT, 1, P(1, &o->taken)), "handle", "[taken]")              \
    X(integrator_run_until_stop, WM_IT, NULL, (IT, 0.0), "handle")                                 \
    X(integrator_init, WM_IT, NULL, (IT), "handle")                                                \
    X(integrator_reset, WM_IT, NULL, (IT), "handle")                                               \
    X(integrator_set_callback, WM_IT, NULL, (IT, NULL, NULL), "handle")                            \
    X(integrator_set_iteration_callback, WM_IT, NULL, (IT, NULL, NULL), "handle")                  \
    X(integrator_get, WM_IT, G, (IT, VTB_Q_TIME, D1), "handle", "value")                           \
    X(integrator_get_wheel, WM_IT, G, (IT, 0, VTB_W_VERTICAL_FORCE, D1), "handle", "value")        \
    X(integrator_get_monitor, WM_IT, G, (IT, 0, VTB_M_CHAINAGE, D1), "handle", "value")            \
    X(integrator_get_rail_points, WM_IT, NULL,                                                     \
      (IT, 1, P(1, o->x), VTB_M_VERTICAL_DISPLACEMENT, P(2, o->d)), "handle", "x", "values")       \
    X(integrator_get_state, WM_IT, NULL, (IT, Q3), "handle", "[q]", "[qd]", "[qdd]")               \
    X(integrator_support_count, WM_IT, G, (IT, I1), "handle", "n")                                 \
    X(integrator_monitor_count, WM_IT, G, (IT, I1), "handle", "n")                                 \
    X(integrator_get_supports, WM_IT, NULL, (IT, 100, P(1, o->s), P(2, o->s), P(3, o->s)),         \
      "handle", "[chainage]", "[force_z]", "[force_x]")                                            \
    X(integrator_set_support_motion, WM_IT, NULL, (IT, 0, 0, NULL, NULL, NULL, NULL), "handle")    \
    X(integrator_set_car_brake_torque, WM_TRAIN, NULL, (TRAIN, 0, 1.0), "handle")                  \
    X(integrator_set_car_brake_delay, WM_TRAIN, NULL, (TRAIN, 0, 1.0), "handle")                   \
    X(integrator_car_count, WM_TRAIN, NULL, (TRAIN, I1), "handle", "n")                            \
    X(integrator_get_car, WM_TRAIN, NULL, (TRAIN, 0, VTB_C_SPEED, D1), "handle", "value")          \
    X(integrator_get_coupler, WM_TRAIN, NULL, (TRAIN, 0, VTB_CP_FORCE, D1), "handle", "value")     \
    X(integrator_get_car_state, WM_TRAIN, NULL, (TRAIN, 1, Q3), "handle", "[q]", "[qd]", "[qdd]")  \
    X(integrator_brake_bounds, WM_IT, NULL, (IT, 0, D1, P(2, o->d)), "handle", "[min]", "[max]")   \
    X(integrator_get_wheel_brake, WM_IT, NULL, (IT, 0, VTB_WB_DEMAND, D1), "handle", "value")      \
    X(integrator_get_car_brake, WM_IT, NULL, (IT, 0, VTB_CB_HOLD_ERROR, D1), "handle", "value")    \
    X(spectrum_psd, WM_NONE, NULL, (0, 1.0, P(0, o->d)), "S")                                      \
    X(spectrum_variance, WM_NONE, NULL, (0, 1.0, 10.0, P(0, o->d)), "variance")                    \
    X(irregularity_generate, WM_NONE, NULL, (0, 1.0, 80.0, 0.0, 0.1, 8, 1, P(0, o->r)), "r")

#define X(id, msg, bug, args, ...)                                                             \
    static int t_##id(struct walk_objs *o, unsigned nul) { return vtb_##id args; }
NULL_CALLS(X)
#undef X

static const struct null_row {
    const char *fn;
    int (*call)(struct walk_objs *o, unsigned nul);
    enum walk_msg msg;
    const char *bug;
    const char *args[6];
} null_rows[] = {
#define X(id, msg, bug, args, ...) {"vtb_" #id, t_##id, msg, bug, {__VA_ARGS__}},
    NULL_CALLS(X)
#undef X
};
#undef G
#undef NEW_IT
#undef Q3
#undef I1
#undef D1
#undef TRAIN
#undef IT
#undef P

static const char *walk_errmsg(const struct walk_objs *o, enum walk_msg m)
{
    switch (m) {
    case WM_NONE: return NULL;
    case WM_VEHICLE: return vtb_vehicle_errmsg(o->veh);
    case WM_TRACK: return vtb_track_errmsg(o->trk);
    case WM_CONTACT: return vtb_contact_errmsg(o->con);
    case WM_IT: return vtb_integrator_errmsg(o->it);
    case WM_TRAIN: return vtb_integrator_errmsg(o->train);
    }
    return NULL;
}

/* After a call: free what a create call made, set every *out to garbage
 * again; returns whether a create call reset its *out to NULL. */
static int walk_collect(struct walk_objs *o)
{
    void *garbage = o;
    int reset = 0;
#define COLLECT(h, free_h)                                                                     \
    if (o->h != garbage) {                                                                     \
        if (o->h == NULL) reset = 1;                                                           \
        else free_h(o->h);                                                                     \
    }                                                                                          \
    o->h = garbage
    COLLECT(new_veh, vtb_vehicle_free);
    COLLECT(new_trk, vtb_track_free);
    COLLECT(new_con, vtb_contact_free);
    COLLECT(new_cp, vtb_coupler_free);
    COLLECT(new_it, vtb_integrator_free);
#undef COLLECT
    return reset;
}

static void walk_null_args(struct walk_objs *o)
{
    char what[96];
    for (int r = 0; r < COUNT(null_rows); ++r) {
        const struct null_row *row = &null_rows[r];
        int creates = 0; /* a create function: it has an out argument */
        for (int k = 0; k < 6 && row->args[k] != NULL; ++k)
            creates |= strcmp(row->args[k], "out") == 0;
        for (int k = 0; k < 6 && row->args[k] != NULL; ++k) {
            const char *arg = row->args[k];
            int st = row->call(o, 1u << k);
            int reset = walk_collect(o);
            if (arg[0] == '[') {
                snprintf(what, sizeof what, "%.*s NULL (optional)", (int)strlen(arg) - 2, arg + 1);
                GOOD(row->fn, what, st);
                continue;
            }
            snprintf(what, sizeof what, "%s NULL", arg);
            const char *msg = k == 0 && row->msg != WM_NONE ? NULL : walk_errmsg(o, row->msg);
            bad_(row->fn, what, st, VTB_E_NULL, msg, msg ? arg : NULL, row->bug, __FILE__,
                 __LINE__);
            if (creates && strcmp(arg, "out") != 0)
                CHECK_TRUE_Q("a failed create sets *out = NULL", reset);
        }
    }
}

/* ---- the indices and keys of the indexed queries: one table ----------- */

/* The queries of one index (a wheel, a monitor point, a car, a coupler)
 * and one key: each value class of the index and of the key is refused
 * (VTB_E_RANGE, VTB_E_KEY) with a message that names it, and leaves the
 * output alone.  on: the single car (one monitor point) or the train of
 * two; n: its number of indices; nkeys: the number of keys; key: a valid
 * one. */
static const struct indexed_query {
    const char *fn;
    int (*get)(const vtb_integrator *integrator, int index, int key, double *value);
    enum walk_msg on;
    const char *index;
    int n, nkeys, key;
} indexed_queries[] = {
    {"vtb_integrator_get_wheel", vtb_integrator_get_wheel, WM_IT, "wheel", VTB_NUM_WHEELS,
     CASE_NW, VTB_W_VERTICAL_FORCE},
    {"vtb_integrator_get_monitor", vtb_integrator_get_monitor, WM_IT, "monitor", 1, CASE_NM,
     VTB_M_CHAINAGE},
    {"vtb_integrator_get_car", vtb_integrator_get_car, WM_TRAIN, "car", 2, CASE_NC, VTB_C_SPEED},
    {"vtb_integrator_get_coupler", vtb_integrator_get_coupler, WM_TRAIN, "coupler", 1, CASE_NCP,
     VTB_CP_FORCE},
    {"vtb_integrator_get_wheel_brake", vtb_integrator_get_wheel_brake, WM_IT, "wheel",
     VTB_NUM_WHEELS, VTB_WB_HEAT_CAPACITY + 1, VTB_WB_DEMAND},
    {"vtb_integrator_get_car_brake", vtb_integrator_get_car_brake, WM_IT, "car", 1,
     VTB_CB_GRADE_FORCE + 1, VTB_CB_HOLD_ERROR},
};

static void walk_indexed_queries(struct walk_objs *o)
{
    char what[64], val[32];
    for (int r = 0; r < COUNT(indexed_queries); ++r) {
        const struct indexed_query *q = &indexed_queries[r];
        const vtb_integrator *it = q->on == WM_TRAIN ? o->train : o->it;
        const char *msg = walk_errmsg(o, q->on);
        /* the classes, then the first two past the end (-1 is no "all" here) */
        for (int j = 0; j < NICLASS + 2; ++j) {
            int idx = j < NICLASS ? iclass[j] : q->n + (j - NICLASS);
            int key = j < NICLASS ? iclass[j] : q->nkeys + (j - NICLASS);
            double d = 12345.0;
            snprintf(val, sizeof val, "%d", idx);
            snprintf(what, sizeof what, "%s %d", q->index, idx);
            BAD(q->fn, what, q->get(it, idx, q->key, &d), VTB_E_RANGE, msg, val);
            snprintf(val, sizeof val, "%d", key);
            snprintf(what, sizeof what, "key %d", key);
            BAD(q->fn, what, q->get(it, 0, key, &d), VTB_E_KEY, msg, val);
            CHECK_TRUE_Q("failed queries leave *value alone", d == 12345.0);
        }
    }
}

/* The two tables above on their objects. */
static void walk_tables(void)
{
    struct walk_objs o = {.x = {0.0, 100.0, 200.0}, .y = {5.0, 5.0, 5.0}};
    MUST(vtb_vehicle_create(&o.veh));
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &o.trk));
    MUST(vtb_contact_create(&o.con));
    MUST(vtb_coupler_create(&o.cp));
    o.cars[0] = o.cars[1] = o.veh;
    o.cps[0] = o.cp;
    struct case_spec c = rob_default_case();
    c.monitor = 10.0;
    o.it = make_case(&c);
    c.monitor = NAN;
    c.track_length = 90.0; /* holds two cars */
    o.train = case_train(&c, 2, NULL);
    MUST(vtb_integrator_init(o.train));
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &o.train_trk));
    MUST(vtb_track_set(o.train_trk, VTB_TRACK_LENGTH, 90.0));
    walk_collect(&o);
    walk_null_args(&o);
    walk_indexed_queries(&o);
    vtb_integrator_free(o.train);
    vtb_integrator_free(o.it);
    vtb_track_free(o.train_trk);
    vtb_coupler_free(o.cp);
    vtb_contact_free(o.con);
    vtb_track_free(o.trk);
    vtb_vehicle_free(o.veh);
}

/* ---- calls refused in a state: tables of the same calls ---------------- */

/* A call of the table above, with its valid arguments, that a state
 * refuses: the status and what the message must name. */
struct state_row {
    const char *fn;
    int (*call)(struct walk_objs *o, unsigned nul);
    enum walk_msg msg;
    int want;
    const char *needle;
};
#define S(id, msg, want, needle) {"vtb_" #id, t_##id, msg, want, needle}

/* before init: the queries are refused with a message that says so */
static const struct state_row before_init[] = {
    S(integrator_get, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_wheel, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_monitor, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_rail_points, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_state, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_supports, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_wheel_brake, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_car_brake, WM_IT, VTB_E_STATE, "prepared"),
    S(integrator_get_car, WM_TRAIN, VTB_E_STATE, "prepared"),
    S(integrator_get_coupler, WM_TRAIN, VTB_E_STATE, "prepared"),
    S(integrator_get_car_state, WM_TRAIN, VTB_E_STATE, "prepared"),
};

/* after a failed step (walk_failed_state): the first refused step keeps
 * the cause in the message, the calls after it say the integrator failed */
static const struct state_row after_failure[] = {
    S(integrator_step, WM_IT, VTB_E_STATE, "irregularity"),
    S(integrator_run_until_stop, WM_IT, VTB_E_STATE, "failed"),
    S(integrator_init, WM_IT, VTB_E_STATE, "failed"),
    S(integrator_set_support_motion, WM_IT, VTB_E_STATE, "failed"),
};
#undef S

/* Each row's call on o, in the state `state`; a refused call must leave
 * its outputs alone. */
static void walk_state(const char *state, const struct state_row *rows, int n,
                       struct walk_objs *o)
{
    for (int r = 0; r < n; ++r) {
        o->d[0] = o->q[0] = o->s[0] = 12345.0;
        int st = rows[r].call(o, 0u);
        bad_(rows[r].fn, state, st, rows[r].want, walk_errmsg(o, rows[r].msg), rows[r].needle,
             NULL, __FILE__, __LINE__);
        CHECK_TRUE_Q("a refused call leaves its outputs alone",
                     o->d[0] == 12345.0 && o->q[0] == 12345.0 && o->s[0] == 12345.0);
    }
}

/* The single car (with a monitor point) and the train of two, unprepared. */
static void walk_unprepared(void)
{
    struct case_spec c = rob_default_case();
    c.monitor = 10.0;
    struct walk_objs o = {.it = build_case(&c)};
    c.monitor = NAN;
    c.track_length = 90.0; /* holds two cars */
    o.train = case_train(&c, 2, NULL);
    walk_state("before init", before_init, COUNT(before_init), &o);
    vtb_integrator_free(o.train);
    vtb_integrator_free(o.it);
}

/* ---- handle functions other than the key setters ---------------------- */

static void walk_handles(void)
{
    double d = 12345.0;
    char what[128], val[32];

    /* creation */
    vtb_vehicle *veh = NULL;
    MUST(vtb_vehicle_create(&veh));
    vtb_track *trk = NULL;
    for (int j = 0; j < NICLASS + 2; ++j) {
        int kind = j < NICLASS ? iclass[j] : 3 + (j - NICLASS);
        vtb_track *t2 = (vtb_track *)&d;
        snprintf(what, sizeof what, "kind %d", kind);
        BAD("vtb_track_create", what, vtb_track_create(kind, &t2), VTB_E_INVALID, NULL, NULL);
        CHECK_TRUE_Q("failed vtb_track_create sets *out = NULL", t2 == NULL);
    }
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &trk));
    vtb_contact *con = NULL;
    MUST(vtb_contact_create(&con));
    GOOD("vtb_vehicle_free", "NULL", (vtb_vehicle_free(NULL), VTB_OK));
    GOOD("vtb_track_free", "NULL", (vtb_track_free(NULL), VTB_OK));
    GOOD("vtb_contact_free", "NULL", (vtb_contact_free(NULL), VTB_OK));
    GOOD("vtb_integrator_free", "NULL", (vtb_integrator_free(NULL), VTB_OK));

    /* vehicle */
    GOOD("vtb_vehicle_matrices", "all NULL (skips)", vtb_vehicle_matrices(veh, NULL, NULL, NULL));
    GOOD("vtb_vehicle_errmsg", "NULL", vtb_vehicle_errmsg(NULL)[0] != '\0' ? VTB_OK : -99);

    /* track */
    GOOD("vtb_track_errmsg", "NULL", vtb_track_errmsg(NULL)[0] != '\0' ? VTB_OK : -99);

    /* gradient: NULLs, n, then each bad value class at each position */
    double gx[3] = {0.0, 100.0, 200.0}, gg[3] = {5.0, 5.0, 5.0};
    BAD("vtb_track_set_gradient", "n = 0", vtb_track_set_gradient(trk, 0, gx, gg), VTB_E_INVALID,
        vtb_track_errmsg(trk), "1");
    GOOD("vtb_track_set_gradient", "+-1000 per mille (boundary)",
         vtb_track_set_gradient(trk, 2, (double[]){0.0, 1.0}, (double[]){1000.0, -1000.0}));
    GOOD("vtb_track_set_gradient", "huge chainages",
         vtb_track_set_gradient(trk, 3, (double[]){-1e300, 0.0, 1e300}, gg));
    for (int pos = 0; pos < 3; ++pos)
        for (int j = 0; j < NVCLASS; ++j) {
            double x[3] = {0.0, 100.0, 200.0}, g[3] = {5.0, 5.0, 5.0};
            double v = vclass[j];
            /* the chainage: non-finite is invalid, others keep the order? */
            x[pos] = v;
            int x_ok = isfinite(v) && (pos == 0 ? v < 100.0 : pos == 1 ? v > x[0] && v < 200.0
                                                                        : v > 100.0);
            snprintf(val, sizeof val, "%g", v);
            snprintf(what, sizeof what, "x_start[%d] = %s", pos, val);
            int st = vtb_track_set_gradient(trk, 3, x, g);
            if (x_ok) GOOD("vtb_track_set_gradient", what, st);
            else {
                /* message names the chainage index */
                char needle[32];
                snprintf(needle, sizeof needle, "%d", pos);
                BAD("vtb_track_set_gradient", what, st, VTB_E_INVALID, vtb_track_errmsg(trk),
                    needle);
            }
            x[pos] = gx[pos];
            g[pos] = v;
            snprintf(what, sizeof what, "permille[%d] = %s", pos, val);
            st = vtb_track_set_gradient(trk, 3, x, g);
            if (isfinite(v) && fabs(v) <= 1000.0) GOOD("vtb_track_set_gradient", what, st);
            else BAD("vtb_track_set_gradient", what, st, VTB_E_INVALID, vtb_track_errmsg(trk), val);
        }
    BAD("vtb_track_set_gradient", "x_start not increasing",
        vtb_track_set_gradient(trk, 3, (double[]){0.0, 0.0, 1.0}, gg), VTB_E_INVALID,
        vtb_track_errmsg(trk), "increasing");

    /* irregularity */
    double ix[3] = {-100.0, 0.0, 500.0}, ir[3] = {1e-3, -1e-3, 0.0};
    BAD("vtb_track_set_irregularity", "n = 1", vtb_track_set_irregularity(trk, 1, ix, ir),
        VTB_E_INVALID, vtb_track_errmsg(trk), "1");
    GOOD("vtb_track_set_irregularity", "n = 0, NULL arrays (smooth rail)",
         vtb_track_set_irregularity(trk, 0, NULL, NULL));
    GOOD("vtb_track_set_irregularity", "+-0.1 m (boundary)",
         vtb_track_set_irregularity(trk, 2, (double[]){0.0, 1.0}, (double[]){0.1, -0.1}));
    for (int pos = 0; pos < 3; ++pos)
        for (int j = 0; j < NVCLASS; ++j) {
            double x[3] = {-100.0, 0.0, 500.0}, r[3] = {1e-3, -1e-3, 0.0};
            double v = vclass[j];
            x[pos] = v;
            int x_ok = isfinite(v) && (pos == 0 ? v < 0.0 : pos == 1 ? v > -100.0 && v < 500.0
                                                                     : v > 0.0);
            snprintf(val, sizeof val, "%g", v);
            snprintf(what, sizeof what, "x[%d] = %s", pos, val);
            int st = vtb_track_set_irregularity(trk, 3, x, r);
            char needle[32];
            snprintf(needle, sizeof needle, "%d", pos);
            if (x_ok) GOOD("vtb_track_set_irregularity", what, st);
            else BAD("vtb_track_set_irregularity", what, st, VTB_E_INVALID, vtb_track_errmsg(trk),
                     needle);
            x[pos] = ix[pos];
            r[pos] = v;
            snprintf(what, sizeof what, "r[%d] = %s", pos, val);
            st = vtb_track_set_irregularity(trk, 3, x, r);
            if (isfinite(v) && fabs(v) <= 0.1) GOOD("vtb_track_set_irregularity", what, st);
            else BAD("vtb_track_set_irregularity", what, st, VTB_E_INVALID, vtb_track_errmsg(trk),
                     val);
        }
    MUST(vtb_track_set_irregularity(trk, 0, NULL, NULL));

    /* monitors */
    for (int j = 0; j < NVCLASS; ++j) {
        double v = vclass[j];
        snprintf(val, sizeof val, "%g", v);
        snprintf(what, sizeof what, "x = %s", val);
        int idx = -7;
        int st = vtb_track_add_monitor(trk, v, &idx);
        if (isfinite(v)) GOOD("vtb_track_add_monitor", what, st);
        else {
            BAD("vtb_track_add_monitor", what, st, VTB_E_INVALID, vtb_track_errmsg(trk), "monitor");
            CHECK_TRUE_Q("rejected monitor: index not written", idx == -7);
        }
    }
    int nmon = -1;
    MUST(vtb_track_monitor_count(trk, &nmon));
    CHECK_INT("monitors: the finite chainages (including +-1e300, DBL_MAX) were added", nmon,
              NVCLASS - 3);
    GOOD("vtb_track_add_monitor", "index NULL", vtb_track_add_monitor(trk, 10.0, NULL));

    /* contact */
    for (int j = 0; j < NICLASS + 2; ++j) {
        int e = j < NICLASS ? iclass[j] : 2 + (j - NICLASS);
        snprintf(val, sizeof val, "%d", e);
        snprintf(what, sizeof what, "law %d", e);
        BAD("vtb_contact_set_law", what, vtb_contact_set_law(con, e), VTB_E_INVALID,
            vtb_contact_errmsg(con), val);
        snprintf(what, sizeof what, "surface %d", e);
        BAD("vtb_contact_set_surface", what, vtb_contact_set_surface(con, e), VTB_E_INVALID,
            vtb_contact_errmsg(con), val);
    }
    int law = -1;
    MUST(vtb_contact_law(con, &law));
    CHECK_INT("rejected laws left the Polach law", law, VTB_CONTACT_POLACH);
    GOOD("vtb_contact_errmsg", "NULL", vtb_contact_errmsg(NULL)[0] != '\0' ? VTB_OK : -99);

    /* Polach force: each argument through the value classes */
    double f = 0.0, mu = 0.0;
    GOOD("vtb_contact_polach_force", "mu NULL",
         vtb_contact_polach_force(con, 1e4, 0.01, 0.1, &f, NULL));
    static const char *pname[3] = {"load P", "creepage", "slip velocity"};
    for (int arg = 0; arg < 3; ++arg)
        for (int j = 0; j < NVCLASS + 2; ++j) {
            double a[3] = {1e4, 0.01, 0.1};
            /* the header: P in [0, 1e12] N, creepage and slip finite, >= 0 */
            double v = j < NVCLASS ? vclass[j] : j == NVCLASS ? 1e12 : 1.0000001e12;
            a[arg] = v;
            f = mu = 12345.0;
            snprintf(what, sizeof what, "%s = %g", pname[arg], v);
            int st = vtb_contact_polach_force(con, a[0], a[1], a[2], &f, &mu);
            int valid = isfinite(v) && v >= 0.0 && (arg != 0 || v <= 1e12);
            if (valid) {
                GOOD("vtb_contact_polach_force", what, st);
                char name[400];
                snprintf(name, sizeof name, "polach force(%s): force %g, mu %g finite", what, f,
                         mu);
                KNOWN_BUG(BUG_POLACH_NAN, name, isfinite(f) && isfinite(mu) && f >= 0.0);
            } else {
                BAD("vtb_contact_polach_force", what, st, VTB_E_INVALID, vtb_contact_errmsg(con),
                    pname[arg]);
                CHECK_TRUE_Q("rejected: force not written", f == 12345.0);
            }
        }

    /* found by the fuzzer: mu0 = 2 at the largest load, where mu P once
     * overflowed into NaN; any accepted combination gives a finite force or
     * VTB_E_NUMERIC */
    {
        vtb_contact *c2 = NULL;
        MUST(vtb_contact_create(&c2));
        MUST(vtb_contact_set(c2, VTB_CONTACT_MU0, 1e300));
        const double loads[] = {1e12, 1.0, 5e-324};
        for (int j = 0; j < 3; ++j) {
            f = mu = 12345.0;
            int st = vtb_contact_polach_force(c2, loads[j], 0.01, 0.0, &f, &mu);
            visit("vtb_contact_polach_force", 1);
            char name[300];
            snprintf(name, sizeof name, "polach force, mu0 1e300, P %g: -> %d, force %g: finite, "
                     "or VTB_E_NUMERIC with the force untouched", loads[j], st, f);
            KNOWN_BUG(BUG_POLACH_NAN, name,
                      (st == VTB_OK && isfinite(f) && isfinite(mu)) ||
                          (st == VTB_E_NUMERIC && f == 12345.0 && vtb_contact_errmsg(c2)[0] != '\0'));
        }
        vtb_contact_free(c2);
    }

    /* Hertz coefficient: NaN for invalid arguments, finite otherwise */
    {
        const double good[4] = {2.06e11, 0.3, 0.46, 0.3};
        const double badv[4][6] = {{NAN, INFINITY, -INFINITY, 0.0, -1.0, -1e300},
                                   {NAN, INFINITY, -0.1, 1.0, 1.5, -INFINITY},
                                   {NAN, INFINITY, -INFINITY, 0.0, -1.0, -1e300},
                                   {NAN, INFINITY, -INFINITY, 0.0, -1.0, -1e300}};
        int nan_ok = 0, ntry = 0;
        for (int arg = 0; arg < 4; ++arg)
            for (int j = 0; j < 6; ++j) {
                double a[4] = {good[0], good[1], good[2], good[3]};
                a[arg] = badv[arg][j];
                double k = vtb_hertz_coefficient(a[0], a[1], a[2], a[3]);
                visit("vtb_hertz_coefficient", 0);
                ++ntry;
                nan_ok += isnan(k);
            }
        CHECK_INT("vtb_hertz_coefficient: NaN for every invalid argument", nan_ok, ntry);
        const double ext[][4] = {{DBL_MAX, 0.3, 0.46, 0.3}, {2.06e11, 0.3, 1e300, 1e300},
                                 {1e-300, 0.3, 1e-300, 1e-300}, {2.06e11, 0.9999999999, 0.46, 0.3}};
        for (int j = 0; j < 4; ++j) {
            double k = vtb_hertz_coefficient(ext[j][0], ext[j][1], ext[j][2], ext[j][3]);
            visit("vtb_hertz_coefficient", 1);
            char name[400];
            snprintf(name, sizeof name, "vtb_hertz_coefficient(%g, %g, %g, %g) = %g: finite or NaN",
                     ext[j][0], ext[j][1], ext[j][2], ext[j][3], k);
            KNOWN_BUG(BUG_HERTZ_INF, name, !isinf(k));
        }
    }

    /* integrator creation */
    GOOD("vtb_integrator_errmsg", "NULL", vtb_integrator_errmsg(NULL)[0] != '\0' ? VTB_OK : -99);

    vtb_vehicle_free(veh);
    vtb_track_free(trk);
    vtb_contact_free(con);
}

/* The bounds call of a key API of the integrator (options, brake): bad
 * keys are refused; for each key, what it reports is what the setter
 * accepts and what the rule (written from vtbrake.h) says. */
static void walk_bounds(const struct key_api *a, const char *fn,
                        int (*bounds)(const vtb_integrator *, int, double *, double *),
                        const struct keyrule *rules)
{
    const vtb_integrator *it = a->h;
    char what[160], val[32];
    double d = 12345.0;
    for (int j = 0; j < NICLASS + 1; ++j) {
        int k = j < NICLASS ? iclass[j] : a->nkeys;
        if (k >= 0 && k < a->nkeys) continue;
        snprintf(val, sizeof val, "%d", k);
        snprintf(what, sizeof what, "key %d", k);
        BAD(fn, what, bounds(it, k, &d, NULL), VTB_E_KEY, a->msg(a->h), val);
    }
    for (int k = 0; k < a->nkeys; ++k) {
        double lo = NAN, hi = NAN, keep = NAN;
        snprintf(what, sizeof what, "bounds of %s", rules[k].name);
        GOOD(fn, what, bounds(it, k, &lo, &hi));
        GOOD(fn, "NULL min and max", bounds(it, k, NULL, NULL));
        a->get(a->h, k, &keep);
        const double probes[4] = {lo, hi, nextafter(lo, -INFINITY), nextafter(hi, INFINITY)};
        for (int q = 0; q < 4; ++q) {
            snprintf(what, sizeof what, "%s bound probe %.17g: setter agrees with the rule",
                     rules[k].name, probes[q]);
            CHECK_TRUE_Q(what, rule_valid(&rules[k], probes[q]) == (q < 2));
            int st = a->set(a->h, k, probes[q]);
            snprintf(what, sizeof what, "%s bound probe %.17g: setter agrees with the bounds",
                     rules[k].name, probes[q]);
            CHECK_TRUE_Q(what, (st == VTB_OK) == (q < 2));
        }
        MUST(a->set(a->h, k, keep));
    }
}

/* ---- the integrator: torques, state, queries, supports ----------------- */

static int cb_calls = 0, cb_ret = 0, cb_step_st = 0, cb_reset_st = 0, cb_run_st = 0;
static int cb_step(vtb_integrator *it, void *user)
{
    (void)user;
    ++cb_calls;
    cb_step_st = vtb_integrator_step(it, 1);
    cb_run_st = vtb_integrator_run_until_stop(it, 1.0);
    cb_reset_st = vtb_integrator_reset(it);
    return cb_ret;
}

static int it_calls = 0, it_mode = 0, it_st = 0, it_ret = 0;
static int cb_iter(vtb_integrator *it, int iteration, void *user)
{
    (void)user;
    (void)iteration;
    ++it_calls;
    int mode = it_mode;
    it_mode = 0; /* once */
    if (mode == 1) it_st = vtb_integrator_step(it, 1);
    if (mode == 2) it_st = vtb_integrator_reset(it);
    if (mode == 3) it_st = vtb_integrator_run_until_stop(it, 0.0);
    if (mode == 4) {
        int n = 0;
        it_st = vtb_integrator_support_count(it, &n);
        if (it_st == VTB_OK) it_st = vtb_integrator_get_supports(it, n, NULL, NULL, NULL);
    }
    return it_ret;
}

/* first .. first + n - 1 overflows int: the library's range check (and its
 * message) compute first + n in int, undefined behaviour that UBSan stops
 * on.  Run such a call only when that bug is being checked. */
static int support_overflows(int first, int n)
{
    long long a = (long long)first + n, b = a - 1;
    return a > INT_MAX || a < INT_MIN || b > INT_MAX || b < INT_MIN;
}

static void support_overflow_case(vtb_integrator *it, const char *what, int first, int n)
{
    visit("vtb_integrator_set_support_motion", 0);
    if (!bug_selected(BUG_SUPPORT_OVERFLOW)) {
        printf("KNOWN BUG %s: set_support_motion(%s) not run (signed overflow); --bug %s runs "
               "it\n",
               BUG_SUPPORT_OVERFLOW, what, BUG_SUPPORT_OVERFLOW);
        return;
    }
    double z1[3] = {1e-3, 1e-3, 1e-3};
    int st = vtb_integrator_set_support_motion(it, first, n, z1, NULL, NULL, NULL);
    char name[600], last[32];
    snprintf(name, sizeof name, "vtb_integrator_set_support_motion(%s) -> VTB_E_RANGE, got %d",
             what, st);
    KNOWN_BUG(BUG_SUPPORT_OVERFLOW, name, st == VTB_E_RANGE);
    /* the message names the range, first .. first + n - 1, without the int
     * overflow of computing it in int */
    snprintf(last, sizeof last, "%lld", (long long)first + n - 1);
    const char *msg = vtb_integrator_errmsg(it);
    snprintf(name, sizeof name, "set_support_motion(%s): message \"%s\" names the last support "
             "%s", what, msg, last);
    KNOWN_BUG(BUG_SUPPORT_OVERFLOW, name, has_word(msg, last));
}

/* The range calls of 1.2 on a prepared integrator with ns supports: the
 * ring wraps, the long track refuses a range past its end; bad ranges,
 * NULL outputs, a bad x_ref, advance's count of steps. */
static void walk_support_range(vtb_integrator *it, int ns, int ring)
{
    char what[160];
#define MSG vtb_integrator_errmsg(it)
    const struct {
        int first, n;
    } bad[] = {{-1, 1}, {INT_MIN, 1}, {ns, 1}, {INT_MAX, 1}, {0, -1}, {0, ns + 1},
               {0, INT_MAX}, {0, INT_MIN}, {5, INT_MAX}, {INT_MAX - 1, 3}};
    double ch[4], fv[4], fl[4], z[4] = {0};
    for (int j = 0; j < COUNT(bad); ++j) {
        snprintf(what, sizeof what, "%s, first %d, n %d", ring ? "ring" : "long", bad[j].first,
                 bad[j].n);
        BAD("vtb_integrator_get_support_range", what,
            vtb_integrator_get_support_range(it, bad[j].first, bad[j].n, NULL, NULL, NULL),
            VTB_E_RANGE, MSG, "outside");
        BAD("vtb_integrator_get_support_resultant", what,
            vtb_integrator_get_support_resultant(it, bad[j].first, bad[j].n, 0.0, NULL, NULL,
                                                 NULL),
            VTB_E_RANGE, MSG, "outside");
        BAD("vtb_integrator_update_support_motion", what,
            vtb_integrator_update_support_motion(it, bad[j].first, bad[j].n, NULL, NULL, NULL,
                                                 NULL),
            VTB_E_RANGE, MSG, "outside");
    }
    /* past the end: the ring wraps, the long track refuses */
    int st = vtb_integrator_get_support_range(it, ns - 2, 4, ch, fv, fl);
    snprintf(what, sizeof what, "%s, first ns-2, n 4", ring ? "ring wraps" : "long: past the end");
    if (ring) GOOD("vtb_integrator_get_support_range", what, st);
    else BAD("vtb_integrator_get_support_range", what, st, VTB_E_RANGE, MSG, "outside");
    st = vtb_integrator_update_support_motion(it, ns - 2, 4, z, z, z, z);
    if (ring) GOOD("vtb_integrator_update_support_motion", what, st);
    else BAD("vtb_integrator_update_support_motion", what, st, VTB_E_RANGE, MSG, "outside");
    GOOD("vtb_integrator_get_support_range", "n 0",
         vtb_integrator_get_support_range(it, 0, 0, NULL, NULL, NULL));
    GOOD("vtb_integrator_get_support_range", "all arrays NULL",
         vtb_integrator_get_support_range(it, 1, 3, NULL, NULL, NULL));
    GOOD("vtb_integrator_get_support_resultant", "all outputs NULL",
         vtb_integrator_get_support_resultant(it, 1, 3, 0.0, NULL, NULL, NULL));
    const double bad_x[] = {NAN, INFINITY, -INFINITY};
    for (int j = 0; j < 3; ++j) {
        snprintf(what, sizeof what, "x_ref %g", bad_x[j]);
        BAD("vtb_integrator_get_support_resultant", what,
            vtb_integrator_get_support_resultant(it, 0, 3, bad_x[j], fv, NULL, NULL),
            VTB_E_INVALID, MSG, "x_ref");
    }
    double huge[3] = {0.0, 2.0, 0.0};
    BAD("vtb_integrator_update_support_motion", "z[1] = 2",
        vtb_integrator_update_support_motion(it, 0, 3, huge, NULL, NULL, NULL), VTB_E_INVALID,
        MSG, "z[1]");
    GOOD("vtb_integrator_update_support_motion", "n 0 changes nothing",
         vtb_integrator_update_support_motion(it, 0, 0, NULL, NULL, NULL, NULL));
    int64_t taken = -1;
    GOOD("vtb_integrator_advance", "taken NULL", vtb_integrator_advance(it, 1, NULL));
    GOOD("vtb_integrator_advance", "2 steps", vtb_integrator_advance(it, 2, &taken));
    CHECK_TRUE_Q("advance: 2 steps taken", taken == 2);
    GOOD("vtb_integrator_advance", "0 steps", vtb_integrator_advance(it, 0, &taken));
    CHECK_TRUE_Q("advance: 0 steps taken", taken == 0);
    MUST(vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL));
#undef MSG
}

static void walk_integrator(void)
{
    char what[160], val[64];
    double d = 12345.0;
    struct case_spec c = rob_default_case();
    c.monitor = 10.0;
    vtb_integrator *it = build_case(&c);
#define MSG vtb_integrator_errmsg(it)

    /* before init (the queries it refuses: walk_unprepared) */
    int n = 12345;
    /* the supports are known from the track: count and chainages before
     * init (1.2), the forces only once prepared */
    GOOD("vtb_integrator_support_count", "before init", vtb_integrator_support_count(it, &n));
    CHECK_INT("before init: 60 m ring at 0.6 m, 100 supports", n, 100);
    {
        double ch[3] = {0}, fv[3] = {0};
        GOOD("vtb_integrator_get_support_range", "before init, chainages",
             vtb_integrator_get_support_range(it, 99, 3, ch, NULL, NULL));
        BAD("vtb_integrator_get_support_range", "before init, forces",
            vtb_integrator_get_support_range(it, 0, 3, ch, fv, NULL), VTB_E_STATE, MSG,
            "prepared");
        BAD("vtb_integrator_get_support_resultant", "before init",
            vtb_integrator_get_support_resultant(it, 0, 3, 0.0, fv, NULL, NULL), VTB_E_STATE,
            MSG, "prepared");
    }

    /* torques: wheel and value classes */
    for (int j = 0; j < NICLASS + 2; ++j) {
        int w = j < NICLASS ? iclass[j] : 4 + (j - NICLASS);
        if (w == VTB_ALL_WHEELS) w = -2;
        snprintf(val, sizeof val, "%d", w);
        snprintf(what, sizeof what, "wheel %d", w);
        BAD("vtb_integrator_set_brake_torque", what, vtb_integrator_set_brake_torque(it, w, 1.0),
            VTB_E_RANGE, MSG, val);
    }
    for (int j = 0; j < NVCLASS + 2; ++j) {
        double v = j < NVCLASS ? vclass[j] : j == NVCLASS ? 1e6 : 1.000001e6;
        snprintf(val, sizeof val, "%g", v);
        snprintf(what, sizeof what, "torque %s", val);
        int st = vtb_integrator_set_brake_torque(it, 2, v);
        if (isfinite(v) && v >= 0.0 && v <= 1e6) GOOD("vtb_integrator_set_brake_torque", what, st);
        else BAD("vtb_integrator_set_brake_torque", what, st, VTB_E_INVALID, MSG, val);
    }
    MUST(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, c.torque));

    /* option bounds: what they report is exactly what the setter accepts
     * (checked against the rules above, written from vtbrake.h) */
    struct key_api options = key_api_option(it);
    walk_bounds(&options, "vtb_integrator_option_bounds", vtb_integrator_option_bounds,
                option_rules);

    /* stepping arguments */
    const int64_t bad_steps[] = {-1, INT64_MIN, (int64_t)INT_MIN};
    for (int j = 0; j < 3; ++j) {
        snprintf(val, sizeof val, "%lld", (long long)bad_steps[j]);
        snprintf(what, sizeof what, "nsteps %s", val);
        BAD("vtb_integrator_step", what, vtb_integrator_step(it, bad_steps[j]), VTB_E_INVALID, MSG,
            val);
    }
    for (int j = 0; j < 3; ++j) {
        int64_t taken = 77;
        snprintf(val, sizeof val, "%lld", (long long)bad_steps[j]);
        snprintf(what, sizeof what, "nsteps %s", val);
        BAD("vtb_integrator_advance", what, vtb_integrator_advance(it, bad_steps[j], &taken),
            VTB_E_INVALID, MSG, val);
        CHECK_TRUE_Q("a refused advance reports 0 steps taken", taken == 0);
    }
    for (int j = 0; j < NVCLASS; ++j) {
        double v = vclass[j];
        if (isfinite(v) && v >= 0.0) continue; /* valid; huge ones would run long */
        snprintf(val, sizeof val, "%g", v);
        snprintf(what, sizeof what, "t_max %s", val);
        BAD("vtb_integrator_run_until_stop", what, vtb_integrator_run_until_stop(it, v),
            VTB_E_INVALID, MSG, val);
    }
    GOOD("vtb_integrator_step", "nsteps 0 (prepares)", vtb_integrator_step(it, 0));
    GOOD("vtb_integrator_run_until_stop", "t_max 0", vtb_integrator_run_until_stop(it, 0.0));
    GOOD("vtb_integrator_init", "again (no-op)", vtb_integrator_init(it));

    /* queries: keys, wheels, indices, NULL outputs */
    n = -1;
    GOOD("vtb_integrator_monitor_count", "prepared", vtb_integrator_monitor_count(it, &n));
    CHECK_INT("vtb_integrator_monitor_count: the one monitor", n, 1);
    GOOD("vtb_integrator_get_state", "all NULL (skips)",
         vtb_integrator_get_state(it, NULL, NULL, NULL));
    /* (the keys and indices of the per-wheel and per-monitor queries:
     * walk_indexed_queries) */
    for (int j = 0; j < NICLASS + 2; ++j) {
        int kq = j < NICLASS ? iclass[j] : CASE_NQ_ALL + (j - NICLASS);
        d = 12345.0;
        snprintf(val, sizeof val, "%d", kq);
        snprintf(what, sizeof what, "key %d", kq);
        BAD("vtb_integrator_get", what, vtb_integrator_get(it, kq, &d), VTB_E_KEY, MSG, val);
        CHECK_TRUE_Q("failed queries leave *value alone", d == 12345.0);
    }
    int nv = 0;
    CHECK_INT("prepared: every query is finite", rob_nonfinite_outputs(it, &nv), 0);

    /* options frozen by init, run-time options still checked */
    for (int k = 0; k < COUNT(option_rules); ++k) {
        int runtime = k == VTB_OPT_TOLERANCE || k == VTB_OPT_MAX_ITERATIONS ||
                      k == VTB_OPT_STOP_SPEED || k == VTB_OPT_DAVIS_LEAD_C;
        int docfrozen = k == VTB_OPT_DT || k == VTB_OPT_BETA || k == VTB_OPT_GAMMA ||
                        k == VTB_OPT_SPEED || k == VTB_OPT_START_CHAINAGE ||
                        k == VTB_OPT_STAND_TIME || k == VTB_OPT_STAND_HOLD_AT_REST;
        double cur = NAN;
        vtb_integrator_get_option(it, k, &cur);
        int st = vtb_integrator_set_option(it, k, cur);
        snprintf(what, sizeof what, "after init, %s = current value", option_rules[k].name);
        if (runtime) GOOD("vtb_integrator_set_option", what, st);
        else if (docfrozen)
            BAD("vtb_integrator_set_option", what, st, VTB_E_STATE, MSG, option_rules[k].name);
        else printf("NOTE %s -> %d (vtbrake.h does not list it as frozen)\n", what, st);
        snprintf(what, sizeof what, "after init, %s = NaN", option_rules[k].name);
        BAD("vtb_integrator_set_option", what, vtb_integrator_set_option(it, k, NAN),
            VTB_E_INVALID, MSG, option_rules[k].name);
    }

    /* supports on the ring: n, first, the value classes of the four arrays */
    int ns = 0;
    MUST(vtb_integrator_support_count(it, &ns));
    CHECK_INT("60 m ring at 0.6 m: 100 supports", ns, 100);
    const int bad_n[] = {-1, 0, ns - 1, ns + 1, INT_MAX, INT_MIN};
    for (int j = 0; j < 6; ++j) {
        snprintf(val, sizeof val, "%d", bad_n[j]);
        snprintf(what, sizeof what, "n %d", bad_n[j]);
        BAD("vtb_integrator_get_supports", what,
            vtb_integrator_get_supports(it, bad_n[j], NULL, NULL, NULL), VTB_E_RANGE, MSG, val);
    }
    GOOD("vtb_integrator_get_supports", "all arrays NULL",
         vtb_integrator_get_supports(it, ns, NULL, NULL, NULL));
    double *zb = calloc((size_t)ns, sizeof(double));
    const struct {
        int first, n;
        const char *needle;
    } bad_range[] = {{-1, 1, "-1"},        {INT_MIN, 1, "outside"}, {ns, 1, "outside"},
                     {INT_MAX, 1, "outside"}, {0, -1, "outside"},    {0, ns + 1, "outside"},
                     {0, INT_MAX, "outside"}, {0, INT_MIN, "outside"}, {5, INT_MAX, "outside"}};
    for (int j = 0; j < COUNT(bad_range); ++j) {
        snprintf(what, sizeof what, "ring, first %d, n %d", bad_range[j].first, bad_range[j].n);
        if (support_overflows(bad_range[j].first, bad_range[j].n)) {
            support_overflow_case(it, what, bad_range[j].first, bad_range[j].n);
            continue;
        }
        BAD("vtb_integrator_set_support_motion", what,
            vtb_integrator_set_support_motion(it, bad_range[j].first, bad_range[j].n, zb, NULL,
                                              NULL, NULL),
            VTB_E_RANGE, MSG, bad_range[j].needle);
    }
    walk_support_range(it, ns, 1);
    GOOD("vtb_integrator_set_support_motion", "ring wraps: first ns-1, n ns",
         vtb_integrator_set_support_motion(it, ns - 1, ns, zb, zb, zb, zb));
    GOOD("vtb_integrator_set_support_motion", "n 0 (all fixed), NULL arrays",
         vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL));
    printf("NOTE ring: set_support_motion(first = %d = count, n = 0) -> %d (the long track "
           "accepts first = count with n = 0)\n",
           ns, vtb_integrator_set_support_motion(it, ns, 0, NULL, NULL, NULL, NULL));
    static const char *arr_name[4] = {"z", "zd", "x", "xd"};
    for (int a = 0; a < 4; ++a) {
        double limit = a % 2 == 0 ? 1.0 : 100.0;
        const double vals[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, DBL_MAX,
                               limit * 1.0000001, -limit * 1.0000001};
        for (int j = 0; j < COUNT(vals); ++j)
            for (int pos = 0; pos < 3; pos += 2) { /* first and last of 3 */
                double arr[3] = {0.0, 0.0, 0.0};
                const double *p[4] = {NULL, NULL, NULL, NULL};
                arr[pos] = vals[j];
                p[a] = arr;
                snprintf(val, sizeof val, "%s[%d]", arr_name[a], pos);
                snprintf(what, sizeof what, "%s = %g", val, vals[j]);
                BAD("vtb_integrator_set_support_motion", what,
                    vtb_integrator_set_support_motion(it, 10, 3, p[0], p[1], p[2], p[3]),
                    VTB_E_INVALID, MSG, val);
            }
        double arr[3] = {limit, -limit, 0.0};
        const double *p[4] = {NULL, NULL, NULL, NULL};
        p[a] = arr;
        snprintf(what, sizeof what, "%s at +-%g (boundary)", arr_name[a], limit);
        GOOD("vtb_integrator_set_support_motion", what,
             vtb_integrator_set_support_motion(it, 10, 3, p[0], p[1], p[2], p[3]));
    }
    MUST(vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL));

    /* the step callback: removing it, re-entry refused, non-zero return */
    GOOD("vtb_integrator_set_callback", "install", vtb_integrator_set_callback(it, cb_step, NULL));
    cb_calls = 0;
    cb_ret = 0;
    double steps0 = get_nan(it, VTB_Q_STEPS);
    MUST(vtb_integrator_step(it, 1));
    CHECK_INT("the step callback ran once", cb_calls, 1);
    visit("vtb_integrator_step", 0);
    CHECK_INT("vtb_integrator_step from inside the step callback -> VTB_E_STATE", cb_step_st,
              VTB_E_STATE);
    visit("vtb_integrator_run_until_stop", 0);
    CHECK_INT("vtb_integrator_run_until_stop from inside the step callback -> VTB_E_STATE",
              cb_run_st, VTB_E_STATE);
    visit("vtb_integrator_reset", 0);
    CHECK_INT("vtb_integrator_reset from inside the step callback -> VTB_E_STATE", cb_reset_st,
              VTB_E_STATE);
    CHECK_NEAR("one step taken", get_nan(it, VTB_Q_STEPS), steps0 + 1, 0.0);
    cb_ret = 7;
    BAD("vtb_integrator_step", "step callback returns 7", vtb_integrator_step(it, 3),
        VTB_E_CALLBACK, MSG, "7");
    CHECK_NEAR("callback abort: no step taken", get_nan(it, VTB_Q_STEPS), steps0 + 1, 0.0);
    BAD("vtb_integrator_run_until_stop", "step callback returns 7",
        vtb_integrator_run_until_stop(it, 10.0), VTB_E_CALLBACK, MSG, "callback");
    GOOD("vtb_integrator_set_callback", "NULL removes it",
         vtb_integrator_set_callback(it, NULL, NULL));
    cb_calls = 0;
    GOOD("vtb_integrator_step", "after removing the callback", vtb_integrator_step(it, 2));
    CHECK_INT("removed callback is not called", cb_calls, 0);

    /* the iteration callback */
    GOOD("vtb_integrator_set_iteration_callback", "install",
         vtb_integrator_set_iteration_callback(it, cb_iter, NULL));
    it_ret = 0;
    it_mode = 4;
    it_calls = 0;
    GOOD("vtb_integrator_step", "iteration callback reads the supports", vtb_integrator_step(it, 1));
    CHECK_TRUE("iteration callback ran, support queries inside it OK",
               it_calls >= 1 && it_st == VTB_OK);
    it_mode = 3;
    GOOD("vtb_integrator_step", "iteration callback calls run_until_stop",
         vtb_integrator_step(it, 1));
    visit("vtb_integrator_run_until_stop", 0);
    CHECK_INT("vtb_integrator_run_until_stop from inside the iteration callback -> VTB_E_STATE",
              it_st, VTB_E_STATE);
    it_mode = 1;
    double s1 = get_nan(it, VTB_Q_STEPS);
    GOOD("vtb_integrator_step", "iteration callback calls step", vtb_integrator_step(it, 1));
    visit("vtb_integrator_step", 0);
    CHECK_INT("vtb_integrator_step from inside the iteration callback -> VTB_E_STATE", it_st,
              VTB_E_STATE);
    CHECK_NEAR("... and the outer step(1) advanced exactly one step", get_nan(it, VTB_Q_STEPS),
               s1 + 1, 0.0);
    /* reset from inside the iteration callback crashed (NULL dereference in
     * step_once) before 6693a1e; commit at iteration 1 so that the step
     * goes on straight after the callback */
    MUST(vtb_integrator_set_option(it, VTB_OPT_TOLERANCE, 1e12));
    it_mode = 2;
    s1 = get_nan(it, VTB_Q_STEPS);
    GOOD("vtb_integrator_step", "iteration callback calls reset", vtb_integrator_step(it, 1));
    visit("vtb_integrator_reset", 0);
    CHECK_INT("vtb_integrator_reset from inside the iteration callback -> VTB_E_STATE", it_st,
              VTB_E_STATE);
    CHECK_NEAR("... and the step completed", get_nan(it, VTB_Q_STEPS), s1 + 1, 0.0);
    MUST(vtb_integrator_set_option(it, VTB_OPT_TOLERANCE, 100.0));
    it_ret = -3;
    BAD("vtb_integrator_step", "iteration callback returns -3", vtb_integrator_step(it, 1),
        VTB_E_CALLBACK, MSG, "-3");
    it_ret = 0;
    GOOD("vtb_integrator_set_iteration_callback", "NULL removes it",
         vtb_integrator_set_iteration_callback(it, NULL, NULL));
    it_calls = 0;
    GOOD("vtb_integrator_step", "after removing the iteration callback", vtb_integrator_step(it, 1));
    CHECK_INT("removed iteration callback is not called", it_calls, 0);
    CHECK_INT("after the callbacks: every query is finite", rob_nonfinite_outputs(it, &nv), 0);
    vtb_integrator_free(it);

    /* supports on a long track (ends fixed) and on the rigid track */
    c = rob_default_case();
    c.track_kind = VTB_TRACK_LONG;
    c.track_length = 120.0;
    c.start = 60.0;
    it = build_case(&c);
    MUST(vtb_integrator_init(it));
    MUST(vtb_integrator_support_count(it, &ns));
    CHECK_INT("120 m long track: 199 supports (the ends are fixed)", ns, 199);
    const struct {
        int first, n;
    } lbad[] = {{ns - 1, 2}, {1, ns}, {ns, 1}, {INT_MAX, 1}, {INT_MAX - 1, 3}, {-5, 3}};
    for (int j = 0; j < COUNT(lbad); ++j) {
        snprintf(what, sizeof what, "long track, first %d, n %d", lbad[j].first, lbad[j].n);
        double z1[3] = {1e-3, 1e-3, 1e-3};
        if (support_overflows(lbad[j].first, lbad[j].n)) {
            support_overflow_case(it, what, lbad[j].first, lbad[j].n);
            continue;
        }
        int st = vtb_integrator_set_support_motion(it, lbad[j].first, lbad[j].n, z1, NULL, NULL,
                                                   NULL);
        BAD("vtb_integrator_set_support_motion", what, st, VTB_E_RANGE, MSG, "outside");
    }
    GOOD("vtb_integrator_set_support_motion", "long track, the last support",
         vtb_integrator_set_support_motion(it, ns - 1, 1, zb, NULL, NULL, NULL));
    walk_support_range(it, ns, 0);
    vtb_integrator_free(it);
    c.track_kind = VTB_TRACK_RIGID;
    it = build_case(&c);
    BAD("vtb_integrator_set_support_motion", "rigid track",
        vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL), VTB_E_STATE, MSG,
        "rigid");
    MUST(vtb_integrator_support_count(it, &ns));
    CHECK_INT("rigid track: 0 supports", ns, 0);
    /* the motion calls no longer prepare the integrator (1.2) */
    BAD("vtb_integrator_get_supports", "rigid, before init",
        vtb_integrator_get_supports(it, 0, NULL, NULL, NULL), VTB_E_STATE, MSG, "prepared");
    MUST(vtb_integrator_init(it));
    BAD("vtb_integrator_get_supports", "rigid, n 1",
        vtb_integrator_get_supports(it, 1, NULL, NULL, NULL), VTB_E_RANGE, MSG, "1");
    BAD("vtb_integrator_get_support_range", "rigid track",
        vtb_integrator_get_support_range(it, 0, 0, NULL, NULL, NULL), VTB_E_STATE, MSG, "rigid");
    BAD("vtb_integrator_get_support_resultant", "rigid track",
        vtb_integrator_get_support_resultant(it, 0, 0, 0.0, NULL, NULL, NULL), VTB_E_STATE, MSG,
        "rigid");
    BAD("vtb_integrator_update_support_motion", "rigid track",
        vtb_integrator_update_support_motion(it, 0, 0, NULL, NULL, NULL, NULL), VTB_E_STATE, MSG,
        "rigid");
    vtb_integrator_free(it);
    free(zb);
#undef MSG
}

/* ---- the failed state -------------------------------------------------- */

static void walk_failed_state(void)
{
    /* a wheel runs off the irregularity profile after ~1 m: VTB_E_RANGE,
     * then the integrator is in its failed state */
    vtb_vehicle *v = NULL;
    vtb_track *t = NULL;
    vtb_contact *c = NULL;
    vtb_integrator *it = NULL;
    MUST(vtb_vehicle_create(&v));
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &t));
    MUST(vtb_contact_create(&c));
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 60.0));
    MUST(vtb_track_set_irregularity(t, 2, (double[]){0.0, 51.0}, (double[]){0.0, 1e-4}));
    MUST(vtb_integrator_create(v, t, c, &it));
    MUST(vtb_integrator_set_option(it, VTB_OPT_SPEED, 30.0));
    MUST(vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, 40.0));
    int st = vtb_integrator_run_until_stop(it, 1.0);
    const char *msg = vtb_integrator_errmsg(it);
    BAD("vtb_integrator_run_until_stop", "wheel beyond the irregularity profile", st, VTB_E_RANGE,
        msg, "irregularity");
    double steps = get_nan(it, VTB_Q_STEPS), ch = get_nan(it, VTB_Q_CHAINAGE);
    printf("failed after %g steps at car body chainage %g m: \"%s\"\n", steps, ch, msg);
    int nv = 0;
    CHECK_INT("failed state: the last good step is readable and finite",
              rob_nonfinite_outputs(it, &nv), 0);
    struct walk_objs o = {.it = it};
    walk_state("after a failure", after_failure, COUNT(after_failure), &o);
    BAD("vtb_integrator_step", "after a failure, nsteps 0", vtb_integrator_step(it, 0),
        VTB_E_STATE, vtb_integrator_errmsg(it), "failed");
    BAD("vtb_integrator_update_support_motion", "after a failure",
        vtb_integrator_update_support_motion(it, 0, 0, NULL, NULL, NULL, NULL), VTB_E_STATE,
        vtb_integrator_errmsg(it), "failed");
    {
        int64_t taken = 77;
        BAD("vtb_integrator_advance", "after a failure", vtb_integrator_advance(it, 3, &taken),
            VTB_E_STATE, vtb_integrator_errmsg(it), "failed");
        CHECK_TRUE_Q("advance after a failure: taken 0", taken == 0);
    }
    CHECK_NEAR("the refused calls did not step", get_nan(it, VTB_Q_STEPS), steps, 0.0);
    CHECK_TRUE("failed state: queries still work",
               vtb_integrator_get(it, VTB_Q_TIME, &(double){0}) == VTB_OK);
    GOOD("vtb_integrator_reset", "clears the failed state", vtb_integrator_reset(it));
    GOOD("vtb_integrator_step", "after reset", vtb_integrator_step(it, 10));
    CHECK_NEAR("after reset: 10 steps from the start", get_nan(it, VTB_Q_STEPS), 10.0, 0.0);
    vtb_integrator_free(it);

    /* a composition error at init leaves it unprepared, not failed */
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 59.4));
    MUST(vtb_track_set_irregularity(t, 0, NULL, NULL));
    MUST(vtb_integrator_create(v, t, c, &it));
    BAD("vtb_integrator_init", "59.4 m ring (needs 60 m)", vtb_integrator_init(it), VTB_E_INVALID,
        vtb_integrator_errmsg(it), "ring");
    BAD("vtb_integrator_step", "59.4 m ring", vtb_integrator_step(it, 1), VTB_E_INVALID,
        vtb_integrator_errmsg(it), "ring");
    BAD("vtb_integrator_get", "59.4 m ring, unprepared", vtb_integrator_get(it, 0, &(double){0}),
        VTB_E_STATE, vtb_integrator_errmsg(it), "prepared");
    vtb_integrator_free(it);
    /* a ring that is not a whole number of spacings */
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 60.3));
    MUST(vtb_integrator_create(v, t, c, &it));
    BAD("vtb_integrator_init", "60.3 m ring at 0.6 m spacing", vtb_integrator_init(it),
        VTB_E_INVALID, vtb_integrator_errmsg(it), "whole number");
    vtb_integrator_free(it);
    /* a long track with a monitor point off it */
    vtb_track_free(t);
    MUST(vtb_track_create(VTB_TRACK_LONG, &t));
    MUST(vtb_track_set(t, VTB_TRACK_LENGTH, 120.0));
    MUST(vtb_track_add_monitor(t, 130.0, NULL));
    MUST(vtb_integrator_create(v, t, c, &it));
    MUST(vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, 60.0));
    BAD("vtb_integrator_init", "monitor off the long track", vtb_integrator_init(it), VTB_E_RANGE,
        vtb_integrator_errmsg(it), "monitor");
    vtb_integrator_free(it);
    /* the irregularity profile does not cover the start */
    vtb_track_free(t);
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &t));
    MUST(vtb_track_set_irregularity(t, 2, (double[]){45.0, 500.0}, (double[]){0.0, 0.0}));
    MUST(vtb_integrator_create(v, t, c, &it));
    BAD("vtb_integrator_init", "irregularity misses the rear wheels", vtb_integrator_init(it),
        VTB_E_RANGE, vtb_integrator_errmsg(it), "irregularity");
    vtb_integrator_free(it);
    /* Newmark beta < gamma / 2 */
    MUST(vtb_track_set_irregularity(t, 0, NULL, NULL));
    MUST(vtb_integrator_create(v, t, c, &it));
    MUST(vtb_integrator_set_option(it, VTB_OPT_BETA, 0.2));
    MUST(vtb_integrator_set_option(it, VTB_OPT_GAMMA, 0.6));
    BAD("vtb_integrator_init", "beta 0.2 < gamma/2 = 0.3", vtb_integrator_init(it), VTB_E_INVALID,
        vtb_integrator_errmsg(it), "beta");
    vtb_integrator_free(it);
    vtb_track_free(t);
    vtb_contact_free(c);
    vtb_vehicle_free(v);
}

/* ---- pure functions ---------------------------------------------------- */

static void walk_pure(void)
{
    char what[160];
    /* status strings: every int gives a non-empty string */
    const int codes[] = {INT_MIN, -1000, -11, -10, -1, 0, 1, 42, INT_MAX};
    for (int j = 0; j < COUNT(codes); ++j) {
        const char *s = vtb_strerror(codes[j]);
        snprintf(what, sizeof what, "%d", codes[j]);
        GOOD("vtb_strerror", what, s != NULL && s[0] != '\0' ? VTB_OK : -99);
    }
    GOOD("vtb_version_number", "", vtb_version_number() == VTB_VERSION_NUMBER ? VTB_OK : -99);
    GOOD("vtb_version_string", "", vtb_version_string() != NULL ? VTB_OK : -99);

    /* the key descriptions: no handle, so no message */
    int n = -7, k = -7, flags = -7;
    const char *kname = NULL;
    double dv = 0.0, lo = 0.0, hi = 0.0;
    BAD("vtb_key_count", "n NULL", vtb_key_count(VTB_KEYS_VEHICLE, NULL), VTB_E_NULL, NULL,
        NULL);
    BAD("vtb_key_find", "name NULL", vtb_key_find(VTB_KEYS_VEHICLE, NULL, &k), VTB_E_NULL, NULL,
        NULL);
    BAD("vtb_key_find", "k NULL", vtb_key_find(VTB_KEYS_VEHICLE, "mc", NULL), VTB_E_NULL, NULL,
        NULL);
    for (int j = 0; j < NICLASS + 2; ++j) {
        int set = j < NICLASS ? iclass[j] : VTB_KEY_SETS + (j - NICLASS);
        snprintf(what, sizeof what, "set %d", set);
        BAD("vtb_key_count", what, vtb_key_count(set, &n), VTB_E_KEY, NULL, NULL);
        CHECK_INT("vtb_key_count of an unknown set gives *n = 0", n, 0);
        BAD("vtb_key_describe", what, vtb_key_describe(set, 0, &kname, NULL, NULL, NULL, NULL, NULL),
            VTB_E_KEY, NULL, NULL);
        BAD("vtb_key_find", what, vtb_key_find(set, "mc", &k), VTB_E_KEY, NULL, NULL);
        CHECK_INT("vtb_key_find of an unknown set gives *k = -1", k, -1);
        GOOD("vtb_key_set_name", what, vtb_key_set_name(set) == NULL ? VTB_OK : -99);
    }
    for (int set = 0; set < VTB_KEY_SETS; ++set) {
        GOOD("vtb_key_set_name", "a set", vtb_key_set_name(set) != NULL ? VTB_OK : -99);
        GOOD("vtb_key_count", "a set", vtb_key_count(set, &n));
        for (int j = 0; j < NICLASS + 2; ++j) {
            int key = j < NICLASS ? iclass[j] : n + (j - NICLASS);
            snprintf(what, sizeof what, "set %d key %d", set, key);
            BAD("vtb_key_describe", what,
                vtb_key_describe(set, key, &kname, NULL, &dv, &lo, &hi, &flags), VTB_E_RANGE,
                NULL, NULL);
        }
        GOOD("vtb_key_describe", "every out NULL (optional)",
             vtb_key_describe(set, n - 1, NULL, NULL, NULL, NULL, NULL, NULL));
        const char *unknown[] = {"", "MC", "no such key", "dt ", "mc\n"};
        for (int j = 0; j < COUNT(unknown); ++j) {
            snprintf(what, sizeof what, "set %d name \"%s\"", set, unknown[j]);
            BAD("vtb_key_find", what, vtb_key_find(set, unknown[j], &k), VTB_E_KEY, NULL, NULL);
        }
        MUST(vtb_key_describe(set, 0, &kname, NULL, NULL, NULL, NULL, NULL));
        GOOD("vtb_key_find", "the first key's name", vtb_key_find(set, kname, &k));
    }

    double S = 12345.0;
    double r[8];
    for (int j = 0; j < NICLASS + 2; ++j) {
        int sp = j < NICLASS ? iclass[j] : 9 + (j - NICLASS);
        snprintf(what, sizeof what, "spectrum %d", sp);
        BAD("vtb_spectrum_psd", what, vtb_spectrum_psd(sp, 1.0, &S), VTB_E_KEY, NULL, NULL);
        BAD("vtb_spectrum_variance", what, vtb_spectrum_variance(sp, 1.0, 10.0, &S), VTB_E_KEY,
            NULL, NULL);
        BAD("vtb_irregularity_generate", what,
            vtb_irregularity_generate(sp, 1.0, 80.0, 0.0, 0.1, 8, 1, r), VTB_E_KEY, NULL, NULL);
    }
    /* NULL is checked before the spectrum (the documented order) */
    BAD("vtb_spectrum_psd", "S NULL and spectrum -1", vtb_spectrum_psd(-1, NAN, NULL), VTB_E_NULL,
        NULL, NULL);
    CHECK_TRUE_Q("failed spectrum calls leave *S alone", S == 12345.0);
    for (int sp = 0; sp <= VTB_SPECTRUM_SHORT_WAVE; ++sp)
        for (int j = 0; j < NVCLASS; ++j) {
            double W = vclass[j];
            S = 12345.0;
            int st = vtb_spectrum_psd(sp, W, &S);
            snprintf(what, sizeof what, "spectrum %d, W = %g", sp, W);
            if (!(isfinite(W) && W > 0.0)) {
                BAD("vtb_spectrum_psd", what, st, VTB_E_INVALID, NULL, NULL);
                CHECK_TRUE_Q("failed psd leaves *S alone", S == 12345.0);
            } else {
                /* tiny W may overflow: VTB_E_NUMERIC, never inf */
                visit("vtb_spectrum_psd", st == VTB_OK);
                snprintf(what, sizeof what, "psd(spectrum %d, W = %g) -> %d, S = %g: OK and "
                         "finite, or VTB_E_NUMERIC", sp, W, st, S);
                CHECK_TRUE_Q(what, (st == VTB_OK && isfinite(S) && S >= 0.0) ||
                                       (st == VTB_E_NUMERIC && S == 12345.0));
            }
        }
    /* variance windows: each bound through the value classes */
    for (int sp = 0; sp <= VTB_SPECTRUM_SHORT_WAVE; ++sp)
        for (int b = 0; b < 2; ++b)
            for (int j = 0; j < NVCLASS; ++j) {
                double lo = 1.0, hi = 80.0;
                if (b == 0) lo = vclass[j];
                else hi = vclass[j];
                int valid = isfinite(lo) && isfinite(hi) && lo > 0.0 && hi > lo;
                S = 12345.0;
                int st = vtb_spectrum_variance(sp, lo, hi, &S);
                snprintf(what, sizeof what, "spectrum %d, [%g, %g] m", sp, lo, hi);
                if (!valid) {
                    BAD("vtb_spectrum_variance", what, st, VTB_E_INVALID, NULL, NULL);
                } else {
                    visit("vtb_spectrum_variance", st == VTB_OK);
                    char name[400];
                    snprintf(name, sizeof name, "variance(%s) -> %d, %g: OK and finite, or an error",
                             what, st, S);
                    /* the window may be too wide to express (2 pi / 5e-324 = inf) */
                    CHECK_TRUE_Q(name, (st == VTB_OK && isfinite(S) && S >= 0.0) ||
                                           ((st == VTB_E_NUMERIC || st == VTB_E_INVALID) &&
                                            S == 12345.0));
                }
            }
    /* generate: every scalar argument */
    for (int arg = 0; arg < 5; ++arg)
        for (int j = 0; j < NVCLASS; ++j) {
            double a[5] = {1.0, 80.0, 0.0, 0.1, 0}; /* lo, hi, x0, dx */
            if (arg == 4) { /* x0 + (n-1) dx overflows */
                if (j > 0) break;
                a[2] = 1e308;
                a[3] = 1e308;
            } else {
                a[arg] = vclass[j];
            }
            if ((arg == 0 || arg == 1) && isfinite(vclass[j]) && vclass[j] > 0.0 &&
                (fabs(log10(vclass[j])) > 20))
                continue; /* a valid but absurd window: 1e5 harmonics, slow */
            /* the header: dx in (0, 1e9], x0 and the last chainage within
             * +-1e12 m */
            int valid = isfinite(a[0]) && isfinite(a[1]) && a[0] > 0.0 && a[1] > a[0] &&
                        a[3] > 0.0 && a[3] <= 1e9 && fabs(a[2]) <= 1e12 &&
                        fabs(a[2] + 7.0 * a[3]) <= 1e12;
            for (int k = 0; k < 8; ++k) r[k] = 12345.0;
            int st = vtb_irregularity_generate(VTB_SPECTRUM_GERMAN_LOW, a[0], a[1], a[2], a[3], 8,
                                               7, r);
            snprintf(what, sizeof what, "lo %g, hi %g, x0 %g, dx %g", a[0], a[1], a[2], a[3]);
            int untouched = 1, finite = 1;
            for (int k = 0; k < 8; ++k) {
                untouched &= r[k] == 12345.0;
                finite &= isfinite(r[k]);
            }
            if (!valid) {
                BAD("vtb_irregularity_generate", what, st, VTB_E_INVALID, NULL, NULL);
                CHECK_TRUE_Q("failed generate leaves r alone", untouched);
            } else {
                visit("vtb_irregularity_generate", 1);
                char name[400];
                snprintf(name, sizeof name, "generate(%s) -> %d: OK and finite, or an error "
                         "with r untouched", what, st);
                if (fabs(a[2]) > 1e307) /* the phase W x overflows */
                    KNOWN_BUG(BUG_GENERATE_NAN, name,
                              (st == VTB_OK && finite) || (st < 0 && untouched));
                else CHECK_TRUE_Q(name, (st == VTB_OK && finite) || (st < 0 && untouched));
            }
        }
    BAD("vtb_irregularity_generate", "n 0",
        vtb_irregularity_generate(0, 1.0, 80.0, 0.0, 0.1, 0, 1, r), VTB_E_INVALID, NULL, NULL);
    /* the limits: dx 1e9 and chainages 1e12 accepted, beyond rejected */
    {
        const double lim[][3] = {{0.0, 1e9, 1}, {0.0, 1.0000001e9, 0}, {1e12 - 2.0, 0.1, 1},
                                 {1e12, 0.1, 0}, {-1e12, 0.1, 1}, {-1.0000001e12, 0.1, 0}};
        for (int j = 0; j < 6; ++j) {
            for (int k = 0; k < 8; ++k) r[k] = 12345.0;
            int st = vtb_irregularity_generate(VTB_SPECTRUM_GERMAN_LOW, 1.0, 80.0, lim[j][0],
                                               lim[j][1], 8, 1, r);
            snprintf(what, sizeof what, "x0 %.10g, dx %.10g, n 8", lim[j][0], lim[j][1]);
            int finite = 1;
            for (int k = 0; k < 8; ++k) finite &= isfinite(r[k]);
            if (lim[j][2] != 0.0) {
                GOOD("vtb_irregularity_generate", what, st);
                CHECK_TRUE_Q("generate at the limits: finite samples", finite);
            } else {
                BAD("vtb_irregularity_generate", what, st, VTB_E_INVALID, NULL, NULL);
                CHECK_TRUE_Q("rejected: r untouched", r[0] == 12345.0);
            }
        }
    }
    /* a huge dx: W dx overflowed in the rotation of each harmonic (NaN
     * samples with VTB_OK before dx was limited to 1e9) */
    {
        for (int k = 0; k < 8; ++k) r[k] = 12345.0;
        int st = vtb_irregularity_generate(VTB_SPECTRUM_GERMAN_LOW, 1e-3, 80.0, 0.0, 1e307, 3, 1,
                                           r);
        visit("vtb_irregularity_generate", 0);
        int finite = isfinite(r[0]) && isfinite(r[1]) && isfinite(r[2]);
        char name[400];
        snprintf(name, sizeof name, "generate(lo 1e-3, dx 1e307, n 3) -> %d, r = %g %g %g: OK and "
                 "finite, or an error with r untouched", st, r[0], r[1], r[2]);
        KNOWN_BUG(BUG_GENERATE_NAN, name, (st == VTB_OK && finite) || (st < 0 && r[0] == 12345.0));
    }
}

/* ---- trains: the coupler handle, composition, per-car and per-coupler
 * calls ------------------------------------------------------------------ */

/* The 1.3 track-bridge calls (docs/track-bridge.md): handles, values,
 * ranges and states; the physics is tests/track_bridge. */
static void walk_track_bridge(void)
{
    double d = 0.0;
    int n = 0, law = 0;
    vtb_track *t = NULL;
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &t));
#define TMSG vtb_track_errmsg(t)
    BAD("vtb_track_set_resistance", "handle NULL", vtb_track_set_resistance(NULL, 1, 2e-3, 2e4, 6e4),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_get_resistance", "handle NULL", vtb_track_get_resistance(NULL, &law, &d, &d, &d),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_add_zone", "handle NULL", vtb_track_add_zone(NULL, 0, 1, 1, 2e-3, 2e4, 6e4, NULL),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_add_temperature_zone", "handle NULL",
        vtb_track_add_temperature_zone(NULL, 0, 1, 1.0, NULL), VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_zone_count", "handle NULL", vtb_track_zone_count(NULL, &n, &n), VTB_E_NULL,
        NULL, NULL);
    BAD("vtb_track_add_tunnel", "handle NULL", vtb_track_add_tunnel(NULL, 0, 1, 1.5, NULL),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_tunnel_count", "handle NULL", vtb_track_tunnel_count(NULL, &n), VTB_E_NULL,
        NULL, NULL);
    BAD("vtb_track_tunnel_count", "n NULL", vtb_track_tunnel_count(t, NULL), VTB_E_NULL,
        vtb_track_errmsg(t), "n");
    BAD("vtb_track_get_tunnel", "handle NULL", vtb_track_get_tunnel(NULL, 0, &d, &d, &d),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_track_get_tunnel", "index 0 of none", vtb_track_get_tunnel(t, 0, &d, &d, &d),
        VTB_E_RANGE, vtb_track_errmsg(t), "index");
    for (int j = 0; j < NVCLASS; ++j) {
        double v = vclass[j];
        char what[64];
        snprintf(what, sizeof what, "u0 %g", v);
        if (!(v > 0.0 && v <= 0.1))
            BAD("vtb_track_set_resistance", what, vtb_track_set_resistance(t, 1, v, 2e4, 6e4),
                VTB_E_INVALID, TMSG, "u0");
        snprintf(what, sizeof what, "unloaded %g", v);
        if (!(isfinite(v) && v > 0.0 && v <= 6e4))
            BAD("vtb_track_set_resistance", what, vtb_track_set_resistance(t, 1, 2e-3, v, 6e4),
                VTB_E_INVALID, TMSG, "unloaded");
        snprintf(what, sizeof what, "x_begin %g", v);
        if (!isfinite(v) || v >= 1.0)
            BAD("vtb_track_add_zone", what, vtb_track_add_zone(t, v, 1.0, 0, 2e-3, 2e4, 6e4, NULL),
                VTB_E_INVALID, TMSG, "x_begin");
        snprintf(what, sizeof what, "tunnel x_end %g", v);
        if (!isfinite(v) || v <= 0.0)
            BAD("vtb_track_add_tunnel", what, vtb_track_add_tunnel(t, 0.0, v, 1.5, NULL),
                VTB_E_INVALID, TMSG, "x_end");
        snprintf(what, sizeof what, "tunnel factor %g", v);
        if (!(v >= 1.0 && v <= 10.0))
            BAD("vtb_track_add_tunnel", what, vtb_track_add_tunnel(t, 0.0, 1.0, v, NULL),
                VTB_E_INVALID, TMSG, "factor");
        snprintf(what, sizeof what, "dT %g", v);
        if (!isfinite(v) || fabs(v) > 200.0)
            BAD("vtb_track_add_temperature_zone", what,
                vtb_track_add_temperature_zone(t, 0.0, 1.0, v, NULL), VTB_E_INVALID, TMSG, "dT");
    }
    BAD("vtb_track_set_resistance", "law 7", vtb_track_set_resistance(t, 7, 2e-3, 2e4, 6e4),
        VTB_E_INVALID, TMSG, "law");
    GOOD("vtb_track_set_resistance", "ballastless", vtb_track_set_resistance(t, 1, 5e-4, 4e4, 6e4));
    GOOD("vtb_track_get_resistance", "all NULL", vtb_track_get_resistance(t, NULL, NULL, NULL, NULL));
    GOOD("vtb_track_add_zone", "a ballasted zone", vtb_track_add_zone(t, 0, 30, 1, 2e-3, 2e4, 6e4, NULL));
    GOOD("vtb_track_add_temperature_zone", "a warm zone",
         vtb_track_add_temperature_zone(t, 10, 20, 35.0, NULL));
    GOOD("vtb_track_zone_count", "NULL outputs", vtb_track_zone_count(t, NULL, NULL));
    GOOD("vtb_track_add_tunnel", "a tunnel, factor 1", vtb_track_add_tunnel(t, 5, 25, 1.0, NULL));
    GOOD("vtb_track_add_tunnel", "a tunnel, factor 10", vtb_track_add_tunnel(t, 5, 25, 10.0, &n));
    CHECK_INT("vtb_track_add_tunnel: index of the second", n, 1);
    GOOD("vtb_track_tunnel_count", "two", vtb_track_tunnel_count(t, &n));
    CHECK_INT("vtb_track_tunnel_count: two", n, 2);
    GOOD("vtb_track_get_tunnel", "NULL outputs", vtb_track_get_tunnel(t, 1, NULL, NULL, NULL));
    BAD("vtb_track_get_tunnel", "index 2 of two", vtb_track_get_tunnel(t, 2, &d, &d, &d),
        VTB_E_RANGE, TMSG, "index");
    BAD("vtb_track_get_tunnel", "index -1", vtb_track_get_tunnel(t, -1, &d, &d, &d), VTB_E_RANGE,
        TMSG, "index");
#undef TMSG

    vtb_integrator *it = NULL;
    MUST(vtb_integrator_create_train(0, NULL, NULL, t, NULL, &it));
#define IMSG vtb_integrator_errmsg(it)
    double x[4] = {0}, N[4] = {0};
    int ld[4] = {0};
    BAD("vtb_integrator_add_rail_load", "handle NULL",
        vtb_integrator_add_rail_load(NULL, 0, 1, 1, 1, 0, 0, NULL), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_set_rail_load", "handle NULL",
        vtb_integrator_set_rail_load(NULL, 0, 0, 1, 1, 1, 0, 0), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_clear_rail_loads", "handle NULL", vtb_integrator_clear_rail_loads(NULL),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_rail_load_count", "handle NULL", vtb_integrator_rail_load_count(NULL, &n),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_rail_load_count", "n NULL", vtb_integrator_rail_load_count(it, NULL),
        VTB_E_NULL, IMSG, "n");
    BAD("vtb_integrator_solve_static", "handle NULL", vtb_integrator_solve_static(NULL),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_solve_static", "before init", vtb_integrator_solve_static(it), VTB_E_STATE,
        IMSG, "prepared");
    BAD("vtb_integrator_rail_node_count", "handle NULL", vtb_integrator_rail_node_count(NULL, &n),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_rail_node_count", "before init", vtb_integrator_rail_node_count(it, &n),
        VTB_E_STATE, IMSG, "prepared");
    BAD("vtb_integrator_get_rail_range", "handle NULL",
        vtb_integrator_get_rail_range(NULL, 0, 1, x, N, N), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_get_support_slip_range", "handle NULL",
        vtb_integrator_get_support_slip_range(NULL, 0, 1, x, x, ld), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_get_support_slipped_range", "handle NULL",
        vtb_integrator_get_support_slipped_range(NULL, 0, 1, ld, &n), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_get_support_slipped_range", "before init",
        vtb_integrator_get_support_slipped_range(it, 0, 1, ld, &n), VTB_E_STATE, IMSG,
        "prepared");
    BAD("vtb_integrator_get_rail_envelope", "handle NULL",
        vtb_integrator_get_rail_envelope(NULL, 0, 1, x, x), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_get_support_envelope", "handle NULL",
        vtb_integrator_get_support_envelope(NULL, 0, 1, x), VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_reset_envelope", "handle NULL", vtb_integrator_reset_envelope(NULL),
        VTB_E_NULL, NULL, NULL);
    BAD("vtb_integrator_reset_envelope", "before init", vtb_integrator_reset_envelope(it),
        VTB_E_STATE, IMSG, "prepared");
    for (int j = 0; j < NVCLASS; ++j) {
        double v = vclass[j];
        char what[64];
        snprintf(what, sizeof what, "qx %g", v);
        if (!(isfinite(v) && fabs(v) <= 1e12))
            BAD("vtb_integrator_add_rail_load", what,
                vtb_integrator_add_rail_load(it, 0, 1, v, 0, 0, 0, NULL), VTB_E_INVALID, IMSG, "qx");
        snprintf(what, sizeof what, "ramp %g", v);
        if (!(isfinite(v) && v >= 0.0))
            BAD("vtb_integrator_add_rail_load", what,
                vtb_integrator_add_rail_load(it, 0, 1, 1, 0, 0, v, NULL), VTB_E_INVALID, IMSG, "ramp");
    }
    BAD("vtb_integrator_add_rail_load", "moving without a train",
        vtb_integrator_add_rail_load(it, 0, 1, 1, 0, 1, 0, NULL), VTB_E_STATE, IMSG, "train");
    for (int j = 0; j < NICLASS; ++j)
        BAD("vtb_integrator_set_rail_load", "index class",
            vtb_integrator_set_rail_load(it, iclass[j], 0, 1, 1, 1, 0, 0), VTB_E_RANGE, IMSG,
            "rail load");
    GOOD("vtb_integrator_add_rail_load", "ramped", vtb_integrator_add_rail_load(it, 5, 25, 1e4, 4e4, 0, 0.1, NULL));
    GOOD("vtb_integrator_set_rail_load", "index 0", vtb_integrator_set_rail_load(it, 0, 5, 25, 2e4, 8e4, 0, 0.1));
    GOOD("vtb_integrator_rail_load_count", "one", vtb_integrator_rail_load_count(it, &n));
    CHECK_INT("one rail load", n, 1);
    MUST(vtb_integrator_init(it));
    GOOD("vtb_integrator_rail_node_count", "prepared", vtb_integrator_rail_node_count(it, &n));
    for (int j = 0; j < NICLASS; ++j) {
        BAD("vtb_integrator_get_rail_range", "first class",
            vtb_integrator_get_rail_range(it, iclass[j], 1, x, N, N), VTB_E_RANGE, IMSG, "nodes");
        BAD("vtb_integrator_get_rail_range", "n class",
            vtb_integrator_get_rail_range(it, 0, iclass[j], x, N, N), VTB_E_RANGE, IMSG, "nodes");
        BAD("vtb_integrator_get_support_slip_range", "first class",
            vtb_integrator_get_support_slip_range(it, iclass[j], 1, x, x, ld), VTB_E_RANGE, IMSG,
            "supports");
        BAD("vtb_integrator_get_support_slipped_range", "first class",
            vtb_integrator_get_support_slipped_range(it, iclass[j], 1, ld, &n), VTB_E_RANGE,
            IMSG, "supports");
        BAD("vtb_integrator_get_support_slipped_range", "n class",
            vtb_integrator_get_support_slipped_range(it, 0, iclass[j], ld, &n), VTB_E_RANGE,
            IMSG, "supports");
        BAD("vtb_integrator_get_rail_envelope", "first class",
            vtb_integrator_get_rail_envelope(it, iclass[j], 1, x, x), VTB_E_RANGE, IMSG, "nodes");
        BAD("vtb_integrator_get_support_envelope", "n class",
            vtb_integrator_get_support_envelope(it, 0, iclass[j], x), VTB_E_RANGE, IMSG,
            "supports");
    }
    GOOD("vtb_integrator_get_rail_range", "wrapping", vtb_integrator_get_rail_range(it, n - 2, 4, x, N, N));
    GOOD("vtb_integrator_get_support_slip_range", "all NULL",
         vtb_integrator_get_support_slip_range(it, 0, 4, NULL, NULL, NULL));
    GOOD("vtb_integrator_get_support_slipped_range", "all NULL",
         vtb_integrator_get_support_slipped_range(it, 0, 4, NULL, NULL));
    GOOD("vtb_integrator_step", "ramp", vtb_integrator_step(it, 100));
    n = -1;
    GOOD("vtb_integrator_get_support_slipped_range", "count",
         vtb_integrator_get_support_slipped_range(it, 0, 4, ld, &n));
    check(n >= 0 && n <= 4 && n == ld[0] + ld[1] + ld[2] + ld[3],
          "slipped supports: the count (%d) is the flags'", n);
    GOOD("vtb_integrator_get_rail_envelope", "4 nodes", vtb_integrator_get_rail_envelope(it, 0, 4, x, N));
    GOOD("vtb_integrator_get_support_envelope", "4", vtb_integrator_get_support_envelope(it, 0, 4, x));
    GOOD("vtb_integrator_solve_static", "prepared", vtb_integrator_solve_static(it));
    GOOD("vtb_integrator_reset_envelope", "prepared", vtb_integrator_reset_envelope(it));
    GOOD("vtb_integrator_clear_rail_loads", "prepared", vtb_integrator_clear_rail_loads(it));
    double res = 1.0;
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_RESIDUAL, &res));
    check(isfinite(res) && fabs(res) < 1e-3, "track-bridge walk: the energy residual closes (%g J)", res);
#undef IMSG
    vtb_integrator_free(it);
    vtb_track_free(t);
}

static void walk_train(void)
{
    double d = 12345.0, q[VTB_NUM_DOF];
    int i = 12345;
    char what[160], val[32];
    vtb_coupler *cp = NULL;
    MUST(vtb_coupler_create(&cp));
    GOOD("vtb_coupler_free", "NULL", (vtb_coupler_free(NULL), VTB_OK));
    GOOD("vtb_coupler_errmsg", "NULL", vtb_coupler_errmsg(NULL)[0] != '\0' ? VTB_OK : -99);
    struct case_spec cs = rob_default_case();
    cs.track_length = 90.0; /* holds two cars: 25 + 20 + 2 x 20 m */
    struct case_parts p = case_parts(&cs);
    vtb_vehicle *cars[3] = {p.v, p.v, p.v};
    vtb_coupler *cps[2] = {cp, cp};

    /* composition */
    vtb_integrator *it = (vtb_integrator *)&d;
    /* 0 is a track without a vehicle since 1.3 (walk_track_bridge) */
    const int bad_n[] = {-1, VTB_MAX_CARS + 1, INT_MIN, INT_MAX};
    for (int j = 0; j < 4; ++j) {
        snprintf(what, sizeof what, "n %d", bad_n[j]);
        it = (vtb_integrator *)&d;
        BAD("vtb_integrator_create_train", what,
            vtb_integrator_create_train(bad_n[j], cars, cps, p.t, p.k, &it), VTB_E_RANGE, NULL,
            NULL);
        CHECK_TRUE_Q("failed create_train sets *out = NULL", it == NULL);
    }
    vtb_vehicle *holes[2] = {p.v, NULL};
    BAD("vtb_integrator_create_train", "a car NULL",
        vtb_integrator_create_train(2, holes, cps, p.t, p.k, &it), VTB_E_NULL, NULL, NULL);
    vtb_coupler *no_cp[1] = {NULL};
    BAD("vtb_integrator_create_train", "a coupler NULL",
        vtb_integrator_create_train(2, cars, no_cp, p.t, p.k, &it), VTB_E_NULL, NULL, NULL);
    GOOD("vtb_integrator_create_train", "3 cars, default couplers (NULL)",
         vtb_integrator_create_train(3, cars, NULL, p.t, p.k, &it));
    /* three cars do not fit the 90 m ring: a clear error at init */
    int st = vtb_integrator_init(it);
    CHECK_INT("3 cars on a 90 m ring: init refuses", st, VTB_E_INVALID);
    CHECK_TRUE("3 cars on a 90 m ring: the message says the train needs more ring",
               has_word(vtb_integrator_errmsg(it), "train") &&
                   strstr(vtb_integrator_errmsg(it), "too short") != NULL);
    vtb_integrator_free(it);
    /* cars longer than their wheel span only */
    vtb_vehicle *shorty = NULL;
    MUST(vtb_vehicle_create(&shorty));
    MUST(vtb_vehicle_set(shorty, VTB_VEHICLE_LENGTH, 19.0));
    vtb_vehicle *overlap[2] = {shorty, shorty};
    MUST(vtb_integrator_create_train(2, overlap, cps, p.t, p.k, &it));
    st = vtb_integrator_init(it);
    CHECK_INT("cars 19 m over couplers with a 20 m wheel span: init refuses", st, VTB_E_INVALID);
    CHECK_TRUE("... the message names the overlap",
               strstr(vtb_integrator_errmsg(it), "overlap") != NULL);
    vtb_integrator_free(it);
    vtb_vehicle_free(shorty);

    GOOD("vtb_integrator_create_train", "2 cars", vtb_integrator_create_train(2, cars, cps, p.t,
                                                                            p.k, &it));
    /* per-car brakes before init */
    const int bad_car[] = {-2, 2, INT_MIN, INT_MAX};
    for (int j = 0; j < 4; ++j) {
        snprintf(val, sizeof val, "%d", bad_car[j]);
        snprintf(what, sizeof what, "car %d", bad_car[j]);
        BAD("vtb_integrator_set_car_brake_torque", what,
            vtb_integrator_set_car_brake_torque(it, bad_car[j], 1000.0), VTB_E_RANGE,
            vtb_integrator_errmsg(it), val);
        BAD("vtb_integrator_set_car_brake_delay", what,
            vtb_integrator_set_car_brake_delay(it, bad_car[j], 0.1), VTB_E_RANGE,
            vtb_integrator_errmsg(it), val);
    }
    for (int j = 0; j < NVCLASS; ++j) {
        double v = vclass[j];
        snprintf(val, sizeof val, "%g", v);
        snprintf(what, sizeof what, "torque %s", val);
        st = vtb_integrator_set_car_brake_torque(it, 1, v);
        if (isfinite(v) && v >= 0.0 && v <= 1e6)
            GOOD("vtb_integrator_set_car_brake_torque", what, st);
        else
            BAD("vtb_integrator_set_car_brake_torque", what, st, VTB_E_INVALID,
                vtb_integrator_errmsg(it), val);
        snprintf(what, sizeof what, "delay %s", val);
        st = vtb_integrator_set_car_brake_delay(it, VTB_ALL_CARS, v);
        if (isfinite(v) && v >= 0.0 && v <= 1e4)
            GOOD("vtb_integrator_set_car_brake_delay", what, st);
        else
            BAD("vtb_integrator_set_car_brake_delay", what, st, VTB_E_INVALID,
                vtb_integrator_errmsg(it), val);
    }
    MUST(vtb_integrator_set_car_brake_delay(it, VTB_ALL_CARS, 0.0));
    MUST(vtb_integrator_set_car_brake_delay(it, 1, 0.05));
    MUST(vtb_integrator_set_car_brake_torque(it, VTB_ALL_CARS, 5000.0));
    GOOD("vtb_integrator_set_brake_torque", "wheel 7 of a 2-car train",
         vtb_integrator_set_brake_torque(it, 7, 5000.0));
    BAD("vtb_integrator_set_brake_torque", "wheel 8 of a 2-car train",
        vtb_integrator_set_brake_torque(it, 8, 5000.0), VTB_E_RANGE, vtb_integrator_errmsg(it),
        "8");

    /* queries before init */
    GOOD("vtb_integrator_car_count", "2 cars", vtb_integrator_car_count(it, &i));
    CHECK_INT("car count", i, 2);
    MUST(vtb_integrator_step(it, 50));
    BAD("vtb_integrator_set_car_brake_delay", "after init",
        vtb_integrator_set_car_brake_delay(it, 0, 0.1), VTB_E_STATE, vtb_integrator_errmsg(it),
        "prepared");
    GOOD("vtb_integrator_set_car_brake_torque", "during the run",
         vtb_integrator_set_car_brake_torque(it, 0, 6000.0));

    /* the car index of the car state (the indices and keys of the per-car
     * and per-coupler queries: walk_indexed_queries) */
    for (int j = 0; j < NICLASS + 2; ++j) {
        int k = j < NICLASS ? iclass[j] : 2 + (j - NICLASS);
        snprintf(val, sizeof val, "%d", k);
        snprintf(what, sizeof what, "car %d", k);
        q[0] = 12345.0;
        BAD("vtb_integrator_get_car_state", what, vtb_integrator_get_car_state(it, k, q, q, q),
            VTB_E_RANGE, vtb_integrator_errmsg(it), val);
        CHECK_TRUE_Q("a failed car state leaves q alone", q[0] == 12345.0);
    }
    for (int c = 0; c < 2; ++c)
        for (int k = 0; k < CASE_NC; ++k) {
            snprintf(what, sizeof what, "car %d key %d", c, k);
            GOOD("vtb_integrator_get_car", what, vtb_integrator_get_car(it, c, k, &d));
        }
    for (int k = 0; k < CASE_NCP; ++k) {
        snprintf(what, sizeof what, "coupler 0 key %d", k);
        GOOD("vtb_integrator_get_coupler", what, vtb_integrator_get_coupler(it, 0, k, &d));
    }
    GOOD("vtb_integrator_get_car_state", "car 1, all NULL (skips)",
         vtb_integrator_get_car_state(it, 1, NULL, NULL, NULL));
    GOOD("vtb_integrator_get_wheel", "wheel 7 of a 2-car train",
         vtb_integrator_get_wheel(it, 7, VTB_W_VERTICAL_FORCE, &d));
    BAD("vtb_integrator_get_wheel", "wheel 8 of a 2-car train",
        vtb_integrator_get_wheel(it, 8, VTB_W_VERTICAL_FORCE, &d), VTB_E_RANGE,
        vtb_integrator_errmsg(it), "8");
    int nv = 0;
    CHECK_INT("a 2-car train: every query is finite", rob_nonfinite_outputs(it, &nv), 0);
    vtb_integrator_free(it);

    /* a train of one has no coupler */
    MUST(vtb_integrator_create_train(1, cars, NULL, p.t, p.k, &it));
    MUST(vtb_integrator_init(it));
    BAD("vtb_integrator_get_coupler", "train of one",
        vtb_integrator_get_coupler(it, 0, VTB_CP_FORCE, &d), VTB_E_RANGE,
        vtb_integrator_errmsg(it), "coupler");
    vtb_integrator_free(it);
    vtb_coupler_free(cp);
    vtb_vehicle_free(p.v);
    vtb_track_free(p.t);
    vtb_contact_free(p.k);
}

/* ---- the brake system: bounds, per-wheel and per-car queries (1.1) ----- */

static void walk_brake(void)
{
    char what[160];
    double d = 12345.0;
    struct case_spec c = rob_default_case();
    vtb_integrator *it = build_case(&c);
#define MSG vtb_integrator_errmsg(it)
    /* bounds: what they report is what the setter accepts */
    struct key_api brake = key_api_brake(it);
    walk_bounds(&brake, "vtb_integrator_brake_bounds", vtb_integrator_brake_bounds, brake_rules);

    /* the disc's radii must fit together: checked at init, with heat on */
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT, 1.0));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT_INNER_RADIUS, 0.5));
    int st = vtb_integrator_init(it);
    CHECK_INT("inner radius 0.5 m above the outer 0.32 m: init refuses", st, VTB_E_INVALID);
    CHECK_TRUE("... the message names both radii",
               strstr(MSG, "heat_inner_radius") != NULL && strstr(MSG, "0.5") != NULL &&
                   strstr(MSG, "heat_outer_radius") != NULL);
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HEAT_INNER_RADIUS, 0.19));
    /* hold, WSP and heat on, a short run */
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_SPEED, c.speed));
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_WSP, 1.0));
    MUST(vtb_integrator_step(it, 50));
    /* heat keys are frozen by init, hold and WSP keys are not */
    BAD("vtb_integrator_set_brake", "heat key after init",
        vtb_integrator_set_brake(it, VTB_BRAKE_HEAT_AMBIENT, 300.0), VTB_E_STATE, MSG,
        "prepared");
    BAD("vtb_integrator_set_brake", "heat on/off after init",
        vtb_integrator_set_brake(it, VTB_BRAKE_HEAT, 0.0), VTB_E_STATE, MSG, "heat");
    GOOD("vtb_integrator_set_brake", "hold speed during the run",
         vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_SPEED, c.speed - 1.0));
    GOOD("vtb_integrator_set_brake", "WSP off during the run",
         vtb_integrator_set_brake(it, VTB_BRAKE_WSP, 0.0));
    GOOD("vtb_integrator_set_brake", "WSP on again during the run",
         vtb_integrator_set_brake(it, VTB_BRAKE_WSP, 1.0));

    /* (the indices and keys of the queries: walk_indexed_queries) */
    int bad = 0;
    for (int w = 0; w < VTB_NUM_WHEELS; ++w)
        for (int k = 0; k <= VTB_WB_HEAT_CAPACITY; ++k) {
            snprintf(what, sizeof what, "wheel %d key %d", w, k);
            d = NAN;
            GOOD("vtb_integrator_get_wheel_brake", what,
                 vtb_integrator_get_wheel_brake(it, w, k, &d));
            bad += !isfinite(d);
        }
    for (int k = 0; k <= VTB_CB_GRADE_FORCE; ++k) {
        snprintf(what, sizeof what, "car 0 key %d", k);
        d = NAN;
        GOOD("vtb_integrator_get_car_brake", what, vtb_integrator_get_car_brake(it, 0, k, &d));
        bad += !isfinite(d);
    }
    CHECK_INT("brake queries with hold, WSP and heat on: all finite", bad, 0);
    vtb_integrator_free(it);

    /* without the heat model its quantities are refused, saying why */
    it = make_case(&c);
    BAD("vtb_integrator_get_wheel_brake", "disc temperature without heat",
        vtb_integrator_get_wheel_brake(it, 0, VTB_WB_DISC_TEMPERATURE, &d), VTB_E_STATE, MSG,
        "VTB_BRAKE_HEAT");
    GOOD("vtb_integrator_get_wheel_brake", "brake energy without heat",
         vtb_integrator_get_wheel_brake(it, 0, VTB_WB_BRAKE_ENERGY, &d));
    vtb_integrator_free(it);
#undef MSG
}

/* ---- every VTB_API function of the header was walked ------------------ */

static void check_header_coverage(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        CHECK_TRUE("vtbrake.h opened (pass its path as argv[1])", 0);
        return;
    }
    char line[512];
    int declared = 0, missing = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        const char *p = strstr(line, "VTB_API ");
        if (p == NULL || strstr(line, "#define") != NULL) continue;
        const char *paren = strchr(p, '(');
        if (paren == NULL) continue;
        const char *e = paren;
        while (e > p && (isalnum((unsigned char)e[-1]) || e[-1] == '_')) --e;
        char name[96];
        size_t n = (size_t)(paren - e);
        if (n == 0 || n >= sizeof name) continue;
        memcpy(name, e, n);
        name[n] = '\0';
        ++declared;
        int found = 0;
        for (int i = 0; i < n_fns; ++i)
            if (strcmp(fns[i].name, name) == 0) found = 1;
        if (!found) {
            ++missing;
            printf("FAIL %s is declared in vtbrake.h but the walk never calls it\n", name);
        }
    }
    fclose(f);
    printf("vtbrake.h declares %d VTB_API functions; the walk called %d distinct ones\n",
           declared, n_fns);
    CHECK_TRUE("vtbrake.h: at least 50 functions found", declared >= 50);
    CHECK_INT("every VTB_API function of vtbrake.h is walked", missing, 0);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    {
        vtb_vehicle *h = NULL;
        MUST(vtb_vehicle_create(&h));
        struct key_api a = key_api_vehicle(h);
        walk_keys(&a, vehicle_rules, COUNT(vehicle_rules), 0);
        vtb_vehicle_free(h);
    }
    {
        vtb_track *h = NULL;
        MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &h));
        struct key_api a = key_api_track(h);
        walk_keys(&a, track_rules, COUNT(track_rules), 1);
        vtb_track_free(h);
    }
    {
        vtb_contact *h = NULL;
        MUST(vtb_contact_create(&h));
        struct key_api a = key_api_contact(h);
        walk_keys(&a, contact_rules, COUNT(contact_rules), 2);
        vtb_contact_free(h);
    }
    {
        vtb_coupler *h = NULL;
        MUST(vtb_coupler_create(&h));
        struct key_api a = key_api_coupler(h);
        walk_keys(&a, coupler_rules, COUNT(coupler_rules), 4);
        vtb_coupler_free(h);
    }
    {
        struct case_spec c = rob_default_case();
        vtb_integrator *h = build_case(&c);
        struct key_api a = key_api_option(h);
        walk_keys(&a, option_rules, COUNT(option_rules), 3);
        vtb_integrator_free(h);
    }
    {
        struct case_spec c = rob_default_case();
        vtb_integrator *h = build_case(&c);
        struct key_api a = key_api_brake(h);
        walk_keys(&a, brake_rules, COUNT(brake_rules), 5);
        vtb_integrator_free(h);
    }
    walk_tables();
    walk_unprepared();
    walk_handles();
    walk_integrator();
    walk_train();
    walk_track_bridge();
    walk_brake();
    walk_failed_state();
    walk_pure();
    run_extremes();
    if (argc > 1 && argv[1][0] != '-') check_header_coverage(argv[1]);
    else CHECK_TRUE("argv[1] is the path of vtbrake.h", 0);

    printf("\nper function: invalid calls / valid boundary calls\n");
    for (int i = 0; i < n_fns; ++i)
        printf("  %-40s %4d / %d\n", fns[i].name, fns[i].invalid, fns[i].valid);
    printf("invalid calls made: %d (plus %d valid boundary and extreme calls) over %d functions\n",
           n_invalid, n_valid, n_fns);
    return check_summary("test_api_walk");
}
