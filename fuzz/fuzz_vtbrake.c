/*
 * fuzz_vtbrake.c - libFuzzer harness of the whole public API of libvtbrake.
 *
 * The input bytes are a little program: each operation byte picks an API
 * call, the following bytes its arguments.  Values come from a table of
 * hostile classes (NaN, +-inf, 0, -0, negative, 1e300, DBL_MAX, denormal)
 * or scale a typical value by a power of two, or are 8 raw bytes; indices,
 * keys and enums are in range or just outside or INT_MIN/INT_MAX.  So an
 * input sets parameters, profiles and monitors, creates integrators,
 * installs callbacks, steps, moves supports, queries everything and frees.
 *
 * The harness aborts (a finding) when the library breaks its contract:
 * - a status outside VTB_OK .. VTB_E_CALLBACK;
 * - a query that returns VTB_OK with a NaN or inf value;
 * - a failed create that leaves *out non-NULL;
 * - a failed call on a handle that leaves its message empty, or a message
 *   that is not a terminated string of fewer than 256 characters;
 * - a step after a solver/convergence/numeric/range failure that is not
 *   refused with VTB_E_STATE, a stopped integrator that still advances;
 * - stepping or resetting from inside a callback that is not refused;
 * and, with the sanitizers, on any memory error, leak or undefined
 * behaviour.
 *
 * Work is bounded so that an input runs in milliseconds: at most 300 time
 * steps, tracks of at most 400 elements, at most 20 vehicle/track
 * iterations a step, small profiles and sample counts.
 *
 * VTB_FUZZ_TOLERATE_KNOWN (set by fuzz/run.sh, and by the replay test of
 * fuzz/corpus) steers clear of the open bugs listed in docs/robustness.md
 * so that a fuzzing run keeps looking for new ones: parameter values are
 * kept within 1e-30 .. 1e30 in magnitude (bug nonfinite-accepted), the
 * Polach force and the Hertz coefficient are not checked at absurd inputs
 * (polach-nan: P below 1e-250 or above 1e250, creepage above 1e250;
 * hertz-inf), generate() is not called at chainages beyond
 * 1e300 m (generate-nan) and set_support_motion() not with a range whose
 * end overflows int (support-motion-overflow).  Without it the harness is
 * strict: fuzz/regressions/ holds an input for each of those bugs, which
 * the strict replay tests expect to fail until the bug is fixed.  A bug
 * listed in tests/robustness/fixed_bugs.txt (ROB_FIXED_BUGS) is no longer
 * tolerated.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtbrake.h"

#ifdef VTB_FUZZ_TOLERATE_KNOWN
#define TOLERATE 1
#else
#define TOLERATE 0
#endif

/* ROB_FIXED_BUGS: the ids of tests/robustness/fixed_bugs.txt, which are no
 * longer tolerated */
#ifndef ROB_FIXED_BUGS
#define ROB_FIXED_BUGS ""
#endif

static int bug_fixed(const char *id)
{
    const char *list = ROB_FIXED_BUGS;
    size_t n = strlen(id);
    for (const char *p = strstr(list, id); p != NULL; p = strstr(p + 1, id))
        if ((p == list || p[-1] == ' ') && (p[n] == '\0' || p[n] == ' ')) return 1;
    return 0;
}

/* steer clear of open bug `id` */
#define TOLERATE_BUG(id) (TOLERATE && !bug_fixed(id))

#define MAX_STEPS 300
#define MAX_ELEMENTS 400
#define MAX_ITER_CAP 20
#define MAX_OPS 96

/* ---- findings ---------------------------------------------------------- */

/* VTB_FUZZ_TRACE=1 in the environment: print each operation, its
 * arguments and status (to read what a corpus or crash input does) */
static int trace_on(void)
{
    static int on = -1;
    if (on < 0) on = getenv("VTB_FUZZ_TRACE") != NULL;
    return on;
}

#define TRACE(...)                                \
    do {                                          \
        if (trace_on()) fprintf(stderr, __VA_ARGS__); \
    } while (0)

static void finding(const char *what, int line)
{
    fprintf(stderr, "FUZZ FINDING (fuzz_vtbrake.c:%d): %s\n", line, what);
    fflush(stderr);
    abort();
}
#define FIND(what) finding((what), __LINE__)
#define ASSERT(cond, what)                  \
    do {                                    \
        if (!(cond)) finding((what), __LINE__); \
    } while (0)

static void check_status(int st, int line)
{
    if (st > 0 || st < VTB_E_CALLBACK) finding("status outside the documented codes", line);
}

static void check_msg(const char *msg, int line)
{
    if (msg == NULL) finding("errmsg returned NULL", line);
    if (memchr(msg, '\0', 256) == NULL) finding("message not terminated within 256 bytes", line);
}

/* a failed call on a (non-NULL) handle must say why */
static void after_call(int st, const char *msg, int line)
{
    check_status(st, line);
    check_msg(msg, line);
    if (st != VTB_OK && msg[0] == '\0') finding("a failed call left the message empty", line);
}

static void check_value(int st, double v, int line)
{
    check_status(st, line);
    if (st == VTB_OK && !isfinite(v)) TRACE("  non-finite value %g (line %d)\n", v, line);
    if (st == VTB_OK && !isfinite(v)) finding("a query returned VTB_OK with a non-finite value", line);
}

/* ---- reading the input ------------------------------------------------- */

struct in {
    const uint8_t *p;
    size_t n;
};

static unsigned rd_u8(struct in *in)
{
    if (in->n == 0) return 0;
    in->n--;
    return *in->p++;
}

static uint64_t rd_u64(struct in *in)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = v << 8 | rd_u8(in);
    return v;
}

/* a hostile or a typical double */
static double rd_f64(struct in *in, double typical)
{
    unsigned sel = rd_u8(in) % 16;
    switch (sel) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 0.0;
    case 4: return -0.0;
    case 5: return -typical;
    case 6: return 1e300;
    case 7: return -1e300;
    case 8: return DBL_MAX;
    case 9: return 5e-324;
    case 10: return 1e-300;
    case 11:
    case 12:
    case 13: return typical * ldexp(1.0, (int)(int8_t)rd_u8(in) / 8);
    case 14: return typical;
    default: {
        uint64_t b = rd_u64(in);
        double v;
        memcpy(&v, &b, sizeof v);
        return v;
    }
    }
}

/* a parameter value: with TOLERATE, finite non-zero magnitudes are kept in
 * 1e-30 .. 1e30 (beyond, the known bug nonfinite-accepted: wheel and bogie
 * masses of 1e100 already overflow the energy account) */
static double rd_param(struct in *in, double typical)
{
    double v = rd_f64(in, typical);
    if (TOLERATE_BUG("nonfinite-accepted") && isfinite(v) && v != 0.0) {
        double a = fabs(v);
        if (a > 1e30) a = 1e30;
        if (a < 1e-30) a = 1e-30;
        v = copysign(a, v);
    }
    return v;
}

/* an int in [lo, hi] mostly, else just outside or extreme */
static int rd_int(struct in *in, int lo, int hi)
{
    unsigned sel = rd_u8(in) % 8;
    unsigned r = rd_u8(in);
    switch (sel) {
    case 5: return lo - 1;
    case 6: return hi + 1;
    case 7: return r & 1 ? INT_MIN : INT_MAX;
    default: return lo + (int)(r % (unsigned)(hi - lo + 1));
    }
}

/* ---- the state of one input -------------------------------------------- */

struct fz {
    vtb_vehicle *veh;
    vtb_track *trk;
    vtb_contact *con;
    vtb_integrator *it;
    int it_small;   /* its track is small enough to prepare */
    int it_kind;    /* the kind of its track */
    int it_failed;  /* a step failed: further steps must be refused */
    int steps_left; /* budget of time steps */
    /* callbacks */
    int cb_mode, cb_calls, cb_limit;
    int ic_mode, ic_calls, ic_more;
    struct in *in;
};

static int track_small(const vtb_track *t)
{
    int kind = -1;
    double len = NAN, sp = NAN;
    if (vtb_track_kind(t, &kind) != VTB_OK) FIND("vtb_track_kind failed on a valid track");
    if (kind == VTB_TRACK_RIGID) return 1;
    vtb_track_get(t, VTB_TRACK_LENGTH, &len);
    vtb_track_get(t, VTB_TRACK_SPACING, &sp);
    double r = len / sp;
    return isfinite(r) && r <= MAX_ELEMENTS;
}

static void query_all(struct fz *z);

static int step_callback(vtb_integrator *it, void *user)
{
    struct fz *z = user;
    ++z->cb_calls;
    double v = 0.0; /* read only after VTB_OK, but memcheck sees speculative reads */
    int st = vtb_integrator_get(it, VTB_Q_SPEED, &v);
    check_value(st, v, __LINE__);
    ASSERT(st == VTB_OK, "vtb_integrator_get inside the step callback failed");
    if (z->cb_mode & 1) {
        st = vtb_integrator_step(it, 1);
        ASSERT(st == VTB_E_STATE, "vtb_integrator_step inside the step callback not refused");
    }
    if (z->cb_mode & 2) {
        st = vtb_integrator_reset(it);
        ASSERT(st == VTB_E_STATE, "vtb_integrator_reset inside the step callback not refused");
    }
    if (z->cb_mode & 4) {
        st = vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, (double)(z->cb_calls % 9) * 1500.0);
        ASSERT(st == VTB_OK, "set_brake_torque inside the step callback failed");
    }
    if (z->cb_mode & 8) query_all(z);
    return z->cb_limit > 0 && z->cb_calls >= z->cb_limit ? z->cb_mode + 1 : 0;
}

static int iteration_callback(vtb_integrator *it, int iteration, void *user)
{
    struct fz *z = user;
    ++z->ic_calls;
    ASSERT(iteration >= 1, "iteration number < 1");
    int n = 0;
    int st = vtb_integrator_support_count(it, &n);
    ASSERT(st == VTB_OK && n >= 0, "support_count inside the iteration callback failed");
    if (n > 0 && (z->ic_mode & 1)) {
        double *f = malloc(3 * (size_t)n * sizeof *f);
        if (f == NULL) abort();
        st = vtb_integrator_get_supports(it, n, f, f + n, f + 2 * n);
        ASSERT(st == VTB_OK, "get_supports inside the iteration callback failed");
        for (int j = 0; j < 3 * n; ++j) check_value(st, f[j], __LINE__);
        /* a small base motion under the first few supports */
        int m = n < 4 ? n : 4;
        for (int j = 0; j < m; ++j) f[j] = 1e-5 * (double)(iteration + j);
        st = vtb_integrator_set_support_motion(it, 0, m, f, NULL, NULL, NULL);
        after_call(st, vtb_integrator_errmsg(it), __LINE__);
        free(f);
    }
    if (z->ic_mode & 2) {
        ASSERT(vtb_integrator_reset(it) == VTB_E_STATE,
               "vtb_integrator_reset inside the iteration callback not refused");
        ASSERT(vtb_integrator_step(it, 1) == VTB_E_STATE,
               "vtb_integrator_step inside the iteration callback not refused");
    }
    if (z->ic_mode & 4) return -1 - (z->ic_mode >> 3);
    return iteration <= z->ic_more ? 1 : 0;
}

/* Every query of the integrator: VTB_OK and finite, or an error. */
static void query_all(struct fz *z)
{
    vtb_integrator *it = z->it;
    if (it == NULL) return;
    double v = 0.0; /* read only after VTB_OK, but memcheck sees speculative reads */
    for (int k = -1; k <= VTB_Q_ENERGY_BASE_WORK + 1; ++k) {
        int st_ = vtb_integrator_get(it, k, &v);
        if (st_ == VTB_OK && !isfinite(v)) TRACE("  quantity %d\n", k);
        check_value(st_, v, __LINE__);
    }
    for (int w = -1; w <= VTB_NUM_WHEELS; ++w)
        for (int k = -1; k <= VTB_W_FIRST_LOCK_TIME + 1; ++k) {
            int st_ = vtb_integrator_get_wheel(it, w, k, &v);
            if (st_ == VTB_OK && !isfinite(v)) TRACE("  wheel %d quantity %d\n", w, k);
            check_value(st_, v, __LINE__);
        }
    int nm = -1;
    int st = vtb_integrator_monitor_count(it, &nm);
    ASSERT(st == VTB_OK && nm >= 0, "vtb_integrator_monitor_count failed");
    for (int m = -1; m <= nm; ++m)
        for (int k = -1; k <= VTB_M_CHAINAGE + 1; ++k)
            check_value(vtb_integrator_get_monitor(it, m, k, &v), v, __LINE__);
    double q[VTB_NUM_DOF], qd[VTB_NUM_DOF], qdd[VTB_NUM_DOF];
    st = vtb_integrator_get_state(it, q, qd, qdd);
    check_status(st, __LINE__);
    if (st == VTB_OK)
        for (int i = 0; i < VTB_NUM_DOF; ++i)
            ASSERT(isfinite(q[i]) && isfinite(qd[i]) && isfinite(qdd[i]),
                   "get_state returned a non-finite state");
    int ns = -1;
    st = vtb_integrator_support_count(it, &ns);
    check_status(st, __LINE__);
    /* the support count is known before init (1.2); the forces only once
     * prepared, which a quantity read tells */
    int prepared = vtb_integrator_get(it, VTB_Q_TIME, &v) == VTB_OK;
    if (st == VTB_OK && ns > 0) {
        double *f = malloc(3 * (size_t)ns * sizeof *f);
        if (f == NULL) abort();
        st = vtb_integrator_get_support_range(it, 0, ns, f, NULL, NULL);
        ASSERT(st == VTB_OK, "get_support_range of the chainages failed");
        for (int j = 0; j < ns; ++j) check_value(st, f[j], __LINE__);
        st = vtb_integrator_get_supports(it, ns, f, f + ns, f + 2 * ns);
        if (prepared) {
            ASSERT(st == VTB_OK, "get_supports with the right n failed");
            for (int j = 0; j < 3 * ns; ++j) check_value(st, f[j], __LINE__);
        } else {
            ASSERT(st == VTB_E_STATE, "get_supports before init did not say VTB_E_STATE");
        }
        free(f);
    }
    check_msg(vtb_integrator_errmsg(it), __LINE__);
}

static void new_integrator(struct fz *z)
{
    vtb_integrator_free(z->it);
    z->it = NULL;
    vtb_integrator *it = (vtb_integrator *)z; /* must come back NULL on failure */
    int st = vtb_integrator_create(z->veh, z->trk, z->con, &it);
    check_status(st, __LINE__);
    if (st != VTB_OK) {
        ASSERT(it == NULL, "failed vtb_integrator_create left *out set");
        return;
    }
    z->it = it;
    z->it_small = track_small(z->trk);
    z->it_kind = -1;
    vtb_track_kind(z->trk, &z->it_kind);
    z->it_failed = 0;
    /* a fast default: low speed, a brake */
    st = vtb_integrator_set_option(it, VTB_OPT_SPEED, 20.0);
    ASSERT(st == VTB_OK, "set_option(speed 20) failed on a fresh integrator");
    st = vtb_integrator_set_option(it, VTB_OPT_MAX_ITERATIONS, MAX_ITER_CAP);
    ASSERT(st == VTB_OK, "set_option(max_iterations) failed on a fresh integrator");
}

/* after stepping: the failed-state and stop invariants */
static void after_step(struct fz *z, int st, int64_t steps_before, int args_valid)
{
    vtb_integrator *it = z->it;
    after_call(st, vtb_integrator_errmsg(it), __LINE__);
    if (z->it_failed && args_valid)
        ASSERT(st == VTB_E_STATE, "a failed integrator stepped again");
    if (st == VTB_E_RANGE || st == VTB_E_SOLVER || st == VTB_E_CONVERGENCE ||
        st == VTB_E_NUMERIC) {
        double t;
        /* prepared: a step failure, not an init failure */
        if (vtb_integrator_get(it, VTB_Q_TIME, &t) == VTB_OK && steps_before >= 0) {
            z->it_failed = 1;
            int s2 = vtb_integrator_step(it, 1);
            ASSERT(s2 == VTB_E_STATE, "a step after a step failure was not refused");
        }
    }
    double stopped = 0.0, steps = 0.0;
    if (st == VTB_OK && vtb_integrator_get(it, VTB_Q_STOPPED, &stopped) == VTB_OK &&
        stopped == 1.0) {
        vtb_integrator_get(it, VTB_Q_STEPS, &steps);
        int s2 = vtb_integrator_step(it, 5);
        after_call(s2, vtb_integrator_errmsg(it), __LINE__);
        double steps2 = -1.0;
        vtb_integrator_get(it, VTB_Q_STEPS, &steps2);
        ASSERT(s2 != VTB_OK || steps2 == steps, "a stopped integrator advanced");
    }
    query_all(z);
}

static int64_t steps_now(const vtb_integrator *it)
{
    double s;
    return vtb_integrator_get(it, VTB_Q_STEPS, &s) == VTB_OK ? (int64_t)s : -1;
}


static const char *const op_names[26] = {
    "vehicle_set", "track_set", "contact_set", "contact_set_law", "contact_set_surface",
    "track_set_gradient", "track_set_irregularity", "track_add_monitor", "new integrator",
    "set_option", "set_brake_torque", "init", "step", "run_until_stop", "reset",
    "set_callback", "set_iteration_callback", "set_support_motion", "query all",
    "get_supports (wrong n)", "polach_force", "hertz_coefficient", "spectra, generate",
    "component getters", "get_option", "replace a component"};

static void op(struct fz *z, unsigned code)
{
    struct in *in = z->in;
    int st, i;
    double v = 0.0, d[8] = {0};
    if (trace_on()) {
        double steps = -1.0;
        if (z->it != NULL) vtb_integrator_get(z->it, VTB_Q_STEPS, &steps);
        fprintf(stderr, "op %-24s (integrator at step %g) %s\n", op_names[code % 26], steps,
                z->it != NULL ? vtb_integrator_errmsg(z->it) : "");
    }
    switch (code % 26) {
    case 0: { /* vehicle_set */
        int key = rd_int(in, 0, VTB_VEHICLE_BRAKE_REACTION);
        double cur = 1.0;
        vtb_vehicle_get(z->veh, key, &cur);
        if (key == VTB_VEHICLE_BRAKE_REACTION) cur = 1.0;
        v = rd_param(in, cur);
        st = vtb_vehicle_set(z->veh, key, v);
        TRACE("  vehicle key %d = %g -> %d\n", key, v, st);
        after_call(st, vtb_vehicle_errmsg(z->veh), __LINE__);
        st = vtb_vehicle_get(z->veh, key, &v);
        check_value(st, v, __LINE__);
        break;
    }
    case 1: { /* track_set */
        int key = rd_int(in, 0, VTB_TRACK_LENGTH);
        double cur = 1.0;
        vtb_track_get(z->trk, key, &cur);
        v = rd_param(in, cur);
        st = vtb_track_set(z->trk, key, v);
        TRACE("  track key %d = %g -> %d\n", key, v, st);
        after_call(st, vtb_track_errmsg(z->trk), __LINE__);
        st = vtb_track_get(z->trk, key, &v);
        check_value(st, v, __LINE__);
        break;
    }
    case 2: { /* contact_set */
        int key = rd_int(in, 0, VTB_CONTACT_RIGID_DECEL);
        double cur = 1.0;
        vtb_contact_get(z->con, key, &cur);
        v = rd_param(in, cur);
        st = vtb_contact_set(z->con, key, v);
        TRACE("  contact key %d = %g -> %d\n", key, v, st);
        after_call(st, vtb_contact_errmsg(z->con), __LINE__);
        st = vtb_contact_get(z->con, key, &v);
        check_value(st, v, __LINE__);
        break;
    }
    case 3:
        st = vtb_contact_set_law(z->con, rd_int(in, 0, 1));
        after_call(st, vtb_contact_errmsg(z->con), __LINE__);
        break;
    case 4:
        st = vtb_contact_set_surface(z->con, rd_int(in, 0, 1));
        after_call(st, vtb_contact_errmsg(z->con), __LINE__);
        break;
    case 5: { /* gradient profile */
        size_t n = rd_u8(in) % 5;
        double x = rd_f64(in, 50.0);
        for (size_t j = 0; j < n; ++j) {
            d[j] = x;
            x += rd_f64(in, 100.0);
        }
        double g[4];
        for (size_t j = 0; j < n; ++j) g[j] = rd_f64(in, 20.0);
        st = vtb_track_set_gradient(z->trk, n, d, g);
        after_call(st, vtb_track_errmsg(z->trk), __LINE__);
        break;
    }
    case 6: { /* irregularity profile */
        size_t n = rd_u8(in) % 9;
        double x0 = rd_f64(in, 20.0), dx = rd_f64(in, 100.0);
        double r[8];
        for (size_t j = 0; j < n; ++j) {
            d[j] = x0 + (double)j * dx;
            r[j] = rd_f64(in, 1e-3);
        }
        if (n > 0 && (rd_u8(in) & 7) == 0) d[n - 1] = rd_f64(in, 1.0); /* disorder */
        st = vtb_track_set_irregularity(z->trk, n, n ? d : NULL, n ? r : NULL);
        after_call(st, vtb_track_errmsg(z->trk), __LINE__);
        break;
    }
    case 7: {
        int idx = -5, n0 = -1, n1 = -1;
        vtb_track_monitor_count(z->trk, &n0);
        if (n0 >= 16) break; /* bound the work of queries */
        st = vtb_track_add_monitor(z->trk, rd_f64(in, 30.0), &idx);
        after_call(st, vtb_track_errmsg(z->trk), __LINE__);
        vtb_track_monitor_count(z->trk, &n1);
        ASSERT(st == VTB_OK ? idx == n0 && n1 == n0 + 1 : idx == -5 && n1 == n0,
               "add_monitor: index or count wrong");
        break;
    }
    case 8: new_integrator(z); break;
    case 9: { /* set_option */
        if (z->it == NULL) break;
        int key = rd_int(in, 0, VTB_OPT_START_CHAINAGE);
        double cur = 1.0;
        vtb_integrator_get_option(z->it, key, &cur);
        v = rd_param(in, cur);
        st = vtb_integrator_set_option(z->it, key, v);
        TRACE("  option %d = %g -> %d\n", key, v, st);
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        if (st == VTB_OK) {
            double back = NAN;
            vtb_integrator_get_option(z->it, key, &back);
            ASSERT(memcmp(&back, &v, sizeof v) == 0, "an accepted option does not read back");
            if (key == VTB_OPT_MAX_ITERATIONS && v > MAX_ITER_CAP)
                vtb_integrator_set_option(z->it, key, MAX_ITER_CAP); /* bound the work */
        }
        break;
    }
    case 10: {
        if (z->it == NULL) break;
        int w = rd_int(in, -1, 3);
        v = rd_f64(in, 5000.0);
        st = vtb_integrator_set_brake_torque(z->it, w, v);
        TRACE("  wheel %d torque %g -> %d\n", w, v, st);
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        break;
    }
    case 11:
        if (z->it == NULL || !z->it_small) break;
        st = vtb_integrator_init(z->it);
        TRACE("  init -> %d %s\n", st, vtb_integrator_errmsg(z->it));
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        if (z->it_failed) ASSERT(st == VTB_E_STATE, "init of a failed integrator not refused");
        query_all(z);
        break;
    case 12: { /* step */
        if (z->it == NULL || !z->it_small) break;
        int64_t n = (int64_t)(rd_u8(in) % 64);
        if (rd_u8(in) % 16 == 0) n = -1 - (int64_t)rd_u8(in);
        if (n > z->steps_left) n = z->steps_left;
        int64_t before = steps_now(z->it);
        st = vtb_integrator_step(z->it, n);
        TRACE("  step(%lld) -> %d %s\n", (long long)n, st, vtb_integrator_errmsg(z->it));
        if (n > 0) z->steps_left -= (int)n;
        if (n < 0) ASSERT(st == VTB_E_INVALID, "negative nsteps not rejected");
        after_step(z, st, before, n >= 0);
        break;
    }
    case 13: { /* run_until_stop within the budget */
        if (z->it == NULL || !z->it_small) break;
        double tmax = rd_f64(in, 0.01), t = 0.0, dt = 2e-4;
        vtb_integrator_get_option(z->it, VTB_OPT_DT, &dt);
        if (vtb_integrator_init(z->it) != VTB_OK) break;
        vtb_integrator_get(z->it, VTB_Q_TIME, &t);
        double cap = t + dt * (double)z->steps_left;
        if (isfinite(tmax) && tmax > cap) tmax = cap;
        int64_t before = steps_now(z->it);
        st = vtb_integrator_run_until_stop(z->it, tmax);
        int64_t after = steps_now(z->it);
        if (after > before && before >= 0) z->steps_left -= (int)(after - before);
        if (z->steps_left < 0) z->steps_left = 0;
        after_step(z, st, before, isfinite(tmax) && tmax >= 0.0);
        break;
    }
    case 14:
        if (z->it == NULL) break;
        st = vtb_integrator_reset(z->it);
        ASSERT(st == VTB_OK, "vtb_integrator_reset failed outside a callback");
        z->it_failed = 0;
        break;
    case 15: {
        if (z->it == NULL) break;
        unsigned m = rd_u8(in);
        z->cb_mode = (int)(m & 15);
        z->cb_calls = 0;
        z->cb_limit = (int)(m >> 4);
        st = vtb_integrator_set_callback(z->it, (m & 0x80) && m != 0xff ? NULL : step_callback, z);
        ASSERT(st == VTB_OK, "set_callback failed");
        break;
    }
    case 16: {
        if (z->it == NULL) break;
        unsigned m = rd_u8(in);
        z->ic_mode = (int)(m & 0x3f);
        z->ic_more = (int)(rd_u8(in) % 4);
        z->ic_calls = 0;
        st = vtb_integrator_set_iteration_callback(z->it, (m & 0xc0) == 0xc0 ? NULL
                                                                           : iteration_callback,
                                                   z);
        ASSERT(st == VTB_OK, "set_iteration_callback failed");
        break;
    }
    case 17: { /* set_support_motion */
        if (z->it == NULL || !z->it_small) break;
        int ns = 0;
        if (vtb_integrator_init(z->it) != VTB_OK) break;
        vtb_integrator_support_count(z->it, &ns);
        int first = rd_int(in, 0, ns > 0 ? ns - 1 : 0), n = rd_int(in, 0, ns < 6 ? ns : 6);
        if (TOLERATE_BUG("support-motion-overflow")) {
            long long a = (long long)first + n;
            if (a > INT_MAX || a - 1 < INT_MIN) break; /* known bug support-motion-overflow */
        }
        size_t cap = n >= 0 && n <= ns ? (size_t)n + 1 : 4;
        double *a[4];
        for (int k = 0; k < 4; ++k) {
            a[k] = calloc(cap, sizeof(double));
            if (a[k] == NULL) abort();
        }
        unsigned which = rd_u8(in);
        for (size_t j = 0; j < cap && j < 6; ++j)
            for (int k = 0; k < 4; ++k) a[k][j] = rd_f64(in, k % 2 == 0 ? 1e-4 : 1e-2);
        st = vtb_integrator_set_support_motion(z->it, first, n, which & 1 ? a[0] : NULL,
                                               which & 2 ? a[1] : NULL, which & 4 ? a[2] : NULL,
                                               which & 8 ? a[3] : NULL);
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        if (st == VTB_E_RANGE) { /* the message names the range's last support */
            char last[32];
            snprintf(last, sizeof last, "%lld", (long long)first + n - 1);
            ASSERT(strstr(vtb_integrator_errmsg(z->it), last) != NULL,
                   "set_support_motion: the message does not name the last support");
        }
        if (st == VTB_OK) { /* only a documented range is accepted */
            long long end = (long long)first + n;
            ASSERT(first >= 0 && n >= 0 && n <= ns &&
                       (z->it_kind == VTB_TRACK_CIRCULAR ? first < ns : end <= ns),
                   "set_support_motion accepted supports outside 0..count-1");
        }
        for (int k = 0; k < 4; ++k) free(a[k]);
        break;
    }
    case 18: query_all(z); break;
    case 19: { /* get_supports with a wrong n */
        if (z->it == NULL) break;
        int ns = 0;
        if (vtb_integrator_support_count(z->it, &ns) != VTB_OK) break;
        int n = rd_int(in, ns - 1, ns + 1);
        if (n == ns) break;
        double buf[4];
        double t = 0.0; /* before init (the count is known then, 1.2) the state says no */
        int want = vtb_integrator_get(z->it, VTB_Q_TIME, &t) == VTB_OK ? VTB_E_RANGE : VTB_E_STATE;
        st = vtb_integrator_get_supports(z->it, n, buf, buf, buf);
        ASSERT(st == want, "get_supports with a wrong n not rejected");
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        break;
    }
    case 20: { /* Polach force */
        double P = rd_f64(in, 1e5), cr = rd_f64(in, 0.01), w = rd_f64(in, 0.5), f = NAN, mu = NAN;
        st = vtb_contact_polach_force(z->con, P, cr, w, &f, &mu);
        TRACE("  polach(P %g, creepage %g, slip %g) -> %d, force %g, mu %g\n", P, cr, w, st, f, mu);
        after_call(st, vtb_contact_errmsg(z->con), __LINE__);
        int absurd = P < 1e-250 || P > 1e250 || cr > 1e250; /* known bug polach-nan */
        if (st == VTB_OK && !(TOLERATE_BUG("polach-nan") && absurd))
            ASSERT(isfinite(f) && isfinite(mu) && f >= 0.0, "Polach force not finite");
        break;
    }
    case 21: {
        for (i = 0; i < 4; ++i) d[i] = rd_f64(in, i == 0 ? 2e11 : i == 1 ? 0.3 : 0.4);
        v = vtb_hertz_coefficient(d[0], d[1], d[2], d[3]);
        if (!TOLERATE_BUG("hertz-inf")) ASSERT(!isinf(v), "vtb_hertz_coefficient returned inf");
        break;
    }
    case 22: { /* spectra and random profiles */
        int sp = rd_int(in, 0, VTB_SPECTRUM_SHORT_WAVE);
        double S = 7.0;
        v = rd_f64(in, 0.5);
        st = vtb_spectrum_psd(sp, v, &S);
        check_value(st, S, __LINE__);
        double lo = rd_f64(in, 1.0), hi = rd_f64(in, 80.0);
        st = vtb_spectrum_variance(sp, lo, hi, &S);
        check_value(st, S, __LINE__);
        if (st == VTB_OK && !(hi / lo < 1e12)) break; /* bound the harmonic count */
        double x0 = rd_f64(in, 10.0), dx = rd_f64(in, 0.1);
        size_t n = rd_u8(in) % 9;
        if (TOLERATE_BUG("generate-nan") && !(fabs(x0) < 1e300 && fabs(x0 + 8.0 * dx) < 1e300))
            break;
        double r[8];
        for (size_t j = 0; j < 8; ++j) r[j] = 12345.0;
        st = vtb_irregularity_generate(sp, lo, hi, x0, dx, n, rd_u64(in), r);
        check_status(st, __LINE__);
        for (size_t j = 0; j < 8; ++j) {
            if (st == VTB_OK && j < n) ASSERT(isfinite(r[j]), "generate: non-finite sample");
            if (st != VTB_OK || j >= n) ASSERT(r[j] == 12345.0, "generate wrote outside r[0..n-1]");
        }
        break;
    }
    case 23: { /* component getters */
        double M[VTB_NUM_DOF * VTB_NUM_DOF];
        int k = -1;
        st = vtb_vehicle_matrices(z->veh, M, NULL, rd_u8(in) & 1 ? M : NULL);
        ASSERT(st == VTB_OK, "vtb_vehicle_matrices failed");
        st = vtb_vehicle_total_mass(z->veh, &v);
        ASSERT(st == VTB_OK, "vtb_vehicle_total_mass failed");
        st = vtb_track_kind(z->trk, &k);
        ASSERT(st == VTB_OK && k >= 0 && k <= 2, "vtb_track_kind failed");
        st = vtb_contact_law(z->con, &k);
        ASSERT(st == VTB_OK && (k == 0 || k == 1), "vtb_contact_law failed");
        st = vtb_track_monitor_count(z->trk, &k);
        ASSERT(st == VTB_OK && k >= 0, "vtb_track_monitor_count failed");
        k = rd_int(in, 0, 21);
        st = vtb_vehicle_get(z->veh, k, &v);
        check_value(st, v, __LINE__);
        after_call(st, vtb_vehicle_errmsg(z->veh), __LINE__);
        break;
    }
    case 24:
        if (z->it == NULL) break;
        st = vtb_integrator_get_option(z->it, rd_int(in, 0, VTB_OPT_START_CHAINAGE), &v);
        check_value(st, v, __LINE__);
        after_call(st, vtb_integrator_errmsg(z->it), __LINE__);
        break;
    case 25: { /* replace a component: the integrator keeps its copies */
        unsigned which = rd_u8(in) % 3;
        if (which == 0) {
            vtb_vehicle_free(z->veh);
            z->veh = NULL;
            st = vtb_vehicle_create(&z->veh);
        } else if (which == 1) {
            int kind = rd_int(in, 0, 2);
            vtb_track *t = (vtb_track *)z;
            st = vtb_track_create(kind, &t);
            check_status(st, __LINE__);
            if (st != VTB_OK) {
                ASSERT(t == NULL, "failed vtb_track_create left *out set");
                break;
            }
            vtb_track_free(z->trk);
            z->trk = t;
            if (kind != VTB_TRACK_RIGID) vtb_track_set(t, VTB_TRACK_LENGTH, 60.0 * (1 + (rd_u8(in) % 3)));
        } else {
            vtb_contact_free(z->con);
            z->con = NULL;
            st = vtb_contact_create(&z->con);
        }
        if (z->veh == NULL || z->trk == NULL || z->con == NULL) abort(); /* out of memory */
        break;
    }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct in in = {data, size};
    struct fz z;
    memset(&z, 0, sizeof z);
    z.in = &in;
    z.steps_left = MAX_STEPS;
    if (vtb_vehicle_create(&z.veh) != VTB_OK || vtb_contact_create(&z.con) != VTB_OK) abort();
    int kind = (int)(rd_u8(&in) % 4); /* 3 is invalid: then a ring */
    vtb_track *t = (vtb_track *)&z;
    int st = vtb_track_create(kind, &t);
    if (kind == 3) {
        ASSERT(st == VTB_E_INVALID && t == NULL, "vtb_track_create(3) not rejected");
        kind = VTB_TRACK_CIRCULAR;
        st = vtb_track_create(kind, &t);
    }
    if (st != VTB_OK) abort();
    z.trk = t;
    /* small tracks: a 60..180 m ring, a 60..180 m long track */
    if (kind != VTB_TRACK_RIGID)
        vtb_track_set(z.trk, VTB_TRACK_LENGTH, 60.0 * (1 + (rd_u8(&in) % 3)));
    if (kind == VTB_TRACK_LONG) vtb_track_set_gradient(z.trk, 1, (double[]){0.0}, (double[]){0.0});
    new_integrator(&z);
    if (z.it != NULL && kind == VTB_TRACK_LONG)
        vtb_integrator_set_option(z.it, VTB_OPT_START_CHAINAGE, 30.0);
    for (int nop = 0; nop < MAX_OPS && in.n > 0; ++nop) op(&z, rd_u8(&in));
    query_all(&z);
    if (trace_on())
        fprintf(stderr, "end: %d of %d steps used\n", MAX_STEPS - z.steps_left, MAX_STEPS);
    vtb_integrator_free(z.it);
    vtb_track_free(z.trk);
    vtb_contact_free(z.con);
    vtb_vehicle_free(z.veh);
    return 0;
}
