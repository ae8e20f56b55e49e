/*
 * test_validation (public API only): every setter rejects invalid values
 * with a message naming the parameter and printing the value, leaves the
 * value as it was, and a valid value clears the message; NULL handles and
 * NULL out-pointers are rejected, not crashed on; status strings; a ring
 * too short for the vehicle; options frozen by vtb_integrator_init().
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "key_api.h"
#include "vtb_check.h"
#include "vtbrake.h"

static int invalid_calls = 0; /* calls made that must fail */

/* The library's number of keys of a set (vtb_key_count), -1 if it fails. */
static int library_key_count(int key_set)
{
    int n = 0;
    return vtb_key_count(key_set, &n) == VTB_OK ? n : -1;
}

/* A call that must return `want`; counts it if want is a failure. */
#define EXPECT(name, call, want)                                 \
    do {                                                         \
        int st_ = (call);                                        \
        if ((want) != VTB_OK) ++invalid_calls;                   \
        CHECK_INT_Q((name), st_, (want));                        \
    } while (0)

/* ---- one generic setter test over the key tables ----------------------- */

struct keyspec {
    int key;
    const char *name; /* as in the key table of the library source */
    int nbad;
    double bad[4]; /* finite values outside the documented range */
    double valid;  /* a value inside the range (a boundary where there is one) */
};

static void test_keys(const struct key_api *a, const struct keyspec *ks, int nks)
{
    char name[256], val[64];
    int nrejected = 0, nmsg_ok = 0, nunchanged = 0, ntried = 0;
    CHECK_INT(a->what, nks, a->nkeys); /* the spec covers every key */
    for (int i = 0; i < nks; ++i) {
        const struct keyspec *k = &ks[i];
        double bad[7] = {NAN, INFINITY, -INFINITY};
        int nb = 3;
        for (int j = 0; j < k->nbad; ++j) bad[nb++] = k->bad[j];
        for (int j = 0; j < nb; ++j) {
            double before = NAN, after = NAN;
            a->get(a->h, k->key, &before);
            int st = a->set(a->h, k->key, bad[j]);
            ++invalid_calls;
            ++ntried;
            a->get(a->h, k->key, &after);
            const char *msg = a->msg(a->h);
            snprintf(val, sizeof val, "%g", bad[j]);
            int ok_st = st == VTB_E_INVALID;
            int ok_msg = msg != NULL && msg[0] != '\0' && has_word(msg, k->name) &&
                         has_word(msg, val);
            int ok_same = memcmp(&before, &after, sizeof before) == 0;
            nrejected += ok_st;
            nmsg_ok += ok_msg;
            nunchanged += ok_same;
            snprintf(name, sizeof name, "%s %s = %s -> VTB_E_INVALID", a->what, k->name, val);
            CHECK_INT_Q(name, st, VTB_E_INVALID);
            snprintf(name, sizeof name, "%s %s = %s: message \"%s\" names \"%s\" and \"%s\"",
                     a->what, k->name, val, msg ? msg : "(null)", k->name, val);
            CHECK_TRUE_Q(name, ok_msg);
            snprintf(name, sizeof name, "%s %s = %s: value unchanged (%g)", a->what, k->name, val,
                     before);
            CHECK_TRUE_Q(name, ok_same);
            if (j == 3) /* one example per key */
                printf("  %s %s = %s: status %d, \"%s\"\n", a->what, k->name, val, st, msg);
        }
        /* a valid value succeeds and clears the message */
        double got = NAN;
        int st = a->set(a->h, k->key, k->valid);
        a->get(a->h, k->key, &got);
        snprintf(name, sizeof name, "%s %s = %g (valid) -> VTB_OK, message cleared, read back",
                 a->what, k->name, k->valid);
        CHECK_TRUE_Q(name, st == VTB_OK && strcmp(a->msg(a->h), "") == 0 && got == k->valid);
    }
    snprintf(name, sizeof name, "%s: %d invalid values (NaN, +-inf, out of range) rejected",
             a->what, ntried);
    CHECK_INT(name, nrejected, ntried);
    snprintf(name, sizeof name, "%s: messages name the parameter and print the value", a->what);
    CHECK_INT(name, nmsg_ok, ntried);
    snprintf(name, sizeof name, "%s: values unchanged by the rejected calls", a->what);
    CHECK_INT(name, nunchanged, ntried);

    /* unknown keys */
    const int unknown[] = {-1, a->nkeys, a->nkeys + 1, 1000, INT_MIN};
    for (size_t j = 0; j < sizeof unknown / sizeof unknown[0]; ++j) {
        double v;
        snprintf(name, sizeof name, "%s: set unknown key %d -> VTB_E_KEY", a->what, unknown[j]);
        EXPECT(name, a->set(a->h, unknown[j], 1.0), VTB_E_KEY);
        snprintf(val, sizeof val, "%d", unknown[j]);
        snprintf(name, sizeof name, "%s: unknown key %d: message \"%s\" prints it", a->what,
                 unknown[j], a->msg(a->h));
        CHECK_TRUE_Q(name, has_word(a->msg(a->h), val));
        snprintf(name, sizeof name, "%s: get unknown key %d -> VTB_E_KEY", a->what, unknown[j]);
        EXPECT(name, a->get(a->h, unknown[j], &v), VTB_E_KEY);
    }
    snprintf(name, sizeof name, "%s: get with NULL out -> VTB_E_NULL", a->what);
    EXPECT(name, a->get(a->h, 0, NULL), VTB_E_NULL);
    snprintf(name, sizeof name, "%s: set on a NULL handle -> VTB_E_NULL", a->what);
    EXPECT(name, a->set(NULL, 0, 1.0), VTB_E_NULL);
    double v;
    snprintf(name, sizeof name, "%s: get on a NULL handle -> VTB_E_NULL", a->what);
    EXPECT(name, a->get(NULL, 0, &v), VTB_E_NULL);
    const char *nm = a->msg(NULL);
    snprintf(name, sizeof name, "%s: errmsg(NULL) is a non-empty static string", a->what);
    CHECK_TRUE(name, nm != NULL && nm[0] != '\0' && nm == a->msg(NULL));
}

#define NB(...) (int)(sizeof((double[]){__VA_ARGS__}) / sizeof(double)), {__VA_ARGS__}

static const struct keyspec vehicle_keys[] = {
    {VTB_VEHICLE_MC, "mc", NB(0.0, -1.0), 2e4},
    {VTB_VEHICLE_JC, "Jc", NB(0.0, -1.0), 1e6},
    {VTB_VEHICLE_MT, "mt", NB(0.0, -1.0), 1200.0},
    {VTB_VEHICLE_JT, "Jt", NB(0.0, -1.0), 700.0},
    {VTB_VEHICLE_MW, "mw", NB(0.0, -1.0), 800.0},
    {VTB_VEHICLE_JW, "Jw", NB(0.0, -1.0), 100.0},
    {VTB_VEHICLE_KSZ, "ksz", NB(0.0, -1.0), 2.1e6},
    {VTB_VEHICLE_CSZ, "csz", NB(-1.0), 0.0},
    {VTB_VEHICLE_KSX, "ksx", NB(0.0, -1.0), 2e5},
    {VTB_VEHICLE_CSX, "csx", NB(-1e-3), 0.0},
    {VTB_VEHICLE_KPZ, "kpz", NB(0.0, -1.0), 2e6},
    {VTB_VEHICLE_CPZ, "cpz", NB(-1.0), 0.0},
    {VTB_VEHICLE_KPX, "kpx", NB(0.0, -1.0), 1.1e7},
    {VTB_VEHICLE_CPX, "cpx", NB(-1.0), 0.0},
    {VTB_VEHICLE_LC, "lc", NB(0.0, -8.75), 9.0},
    {VTB_VEHICLE_LT, "lt", NB(0.0, -1.0), 1.3},
    {VTB_VEHICLE_RW, "Rw", NB(0.0, -0.46), 0.43},
    {VTB_VEHICLE_H1, "h1", NB(-0.7), 0.0},
    {VTB_VEHICLE_H2, "h2", NB(-0.4), 0.0},
    {VTB_VEHICLE_H3, "h3", NB(-0.14), 0.0},
    {VTB_VEHICLE_BRAKE_REACTION, "brake_reaction", NB(0.5, 2.0, -1.0), 1.0},
    {VTB_VEHICLE_LENGTH, "length", NB(0.0, -25.0), 26.5},
    {VTB_VEHICLE_DAVIS_A, "davis_a", NB(-1.0, -1e3), 1500.0},
    {VTB_VEHICLE_DAVIS_B, "davis_b", NB(-1.0, -1e-3), 15.0},
    {VTB_VEHICLE_DAVIS_C, "davis_c", NB(-1.0, -1e-3), 1.2},
};

static const struct keyspec coupler_keys[] = {
    {VTB_COUPLER_STIFFNESS, "stiffness", NB(0.0, -5e6, 2e12), 1e7},
    {VTB_COUPLER_STIFFNESS_COMPRESSION, "stiffness_compression", NB(0.0, -5e6, 2e12), 2e7},
    {VTB_COUPLER_DAMPING, "damping", NB(-1.0, 2e12), 0.0},
    {VTB_COUPLER_SLACK, "slack", NB(-0.01, 1.5), 0.05},
    {VTB_COUPLER_HEIGHT, "height", NB(0.0, -1.0, 5.5), 1.06},
};

static const struct keyspec track_keys[] = {
    {VTB_TRACK_E, "E", NB(0.0, -2.06e11), 2.1e11},
    {VTB_TRACK_I, "I", NB(0.0, -1.0), 3e-5},
    {VTB_TRACK_A, "A", NB(0.0, -1.0), 7e-3},
    {VTB_TRACK_M1, "m1", NB(0.0, -60.64), 60.0},
    {VTB_TRACK_SPACING, "support spacing", NB(0.0, -0.6), 0.5},
    {VTB_TRACK_KZ1, "kz1", NB(0.0, -1.0), 3e7},
    {VTB_TRACK_CZ1, "cz1", NB(-1.0), 0.0},
    {VTB_TRACK_KX1, "kx1", NB(0.0, -1.0), 7e7},
    {VTB_TRACK_CX1, "cx1", NB(-1.0), 0.0},
    {VTB_TRACK_AR, "ar", NB(-1.0), 0.0},
    {VTB_TRACK_BR, "br", NB(-1e-5), 0.0},
    {VTB_TRACK_LENGTH, "length", NB(0.0, -120.0), 150.0},
    {VTB_TRACK_ELEMENTS_PER_SPAN, "elements per span", NB(0.0, 1.5, 33.0, -1.0), 4.0},
    {VTB_TRACK_ELEMENT_BENDING, "element bending", NB(0.5, 2.0, -1.0), 0.0},
    {VTB_TRACK_ALPHA, "alpha", NB(-1e-5), 1e-5},
    {VTB_TRACK_RAIL_TEMPERATURE_CHANGE, "rail temperature change", NB(201.0, -201.0), -20.0},
    {VTB_TRACK_FREE_ENDS, "free ends", NB(0.5, 2.0, -1.0), 1.0},
};

static const struct keyspec contact_keys[] = {
    {VTB_CONTACT_KH, "kH", NB(0.0, -1.0), 1e11},
    {VTB_CONTACT_MU0, "mu0", NB(-0.1), 0.0},
    {VTB_CONTACT_KA, "kA", NB(-0.1), 0.0},
    {VTB_CONTACT_KS, "kS", NB(-0.1), 0.0},
    {VTB_CONTACT_A, "A", NB(-0.01, 1.01, 2.0), 1.0},
    {VTB_CONTACT_B, "B", NB(-0.6), 0.0},
    {VTB_CONTACT_SEMI_A, "semi-axis a", NB(0.0, -6e-3), 5e-3},
    {VTB_CONTACT_SEMI_B, "semi-axis b", NB(0.0, -6e-3), 5e-3},
    {VTB_CONTACT_C11, "c11", NB(0.0, -4.12), 4.0},
    {VTB_CONTACT_G, "G", NB(0.0, -1.0), 8e10},
    {VTB_CONTACT_V_MIN, "v_min", NB(0.0, -0.1), 0.2},
    {VTB_CONTACT_RIGID_DECEL, "rigid deceleration", NB(-2.55), 0.0},
};

static const struct keyspec option_keys[] = {
    {VTB_OPT_DT, "dt", NB(0.0, -2e-4, 1.5e-3), 1e-3},
    {VTB_OPT_BETA, "beta", NB(0.0, -0.25, 0.51), 0.5},
    {VTB_OPT_GAMMA, "gamma", NB(0.49, 1.01, -0.5), 1.0},
    {VTB_OPT_TOLERANCE, "tolerance", NB(0.0, -100.0), 1.0},
    {VTB_OPT_MAX_ITERATIONS, "max_iterations", NB(0.0, 2.5, 10001.0, -5.0), 10000.0},
    {VTB_OPT_STOP_SPEED, "stop_speed", NB(0.0, -0.01), 0.05},
    {VTB_OPT_SPEED, "speed", NB(-1.0, 200.5, 1e9), 200.0},
    {VTB_OPT_BRAKE_TIME, "brake_time", NB(-0.1), 0.0},
    {VTB_OPT_BRAKE_RISE, "brake_rise", NB(-0.1), 0.05},
    {VTB_OPT_START_CHAINAGE, "start_chainage", NB(1.1e7, -1.1e7), -100.0},
    {VTB_OPT_STAND_TIME, "stand_time", NB(-1.0, 1.1e9), 5.0},
    {VTB_OPT_DAVIS_LEAD_C, "davis_lead_c", NB(-1.0, -1e-3), 4.0},
    {VTB_OPT_STAND_HOLD_AT_REST, "stand_hold_at_rest", NB(0.5, 2.0, -1.0), 1.0},
};

/* the brake system's keys (vtb_integrator_set_brake, since 1.1) */
static const struct keyspec brake_keys[] = {
    {VTB_BRAKE_HOLD_SPEED, "hold_speed", NB(-1.0, 200.5), 200.0},
    {VTB_BRAKE_HOLD_KP, "hold_kp", NB(-1.0, 2e9), 0.0},
    {VTB_BRAKE_HOLD_KI, "hold_ki", NB(-1.0, 2e9), 0.0},
    {VTB_BRAKE_HOLD_FEEDFORWARD, "hold_feedforward", NB(0.5, 2.0, -1.0), 0.0},
    {VTB_BRAKE_HOLD_TORQUE_MAX, "hold_torque_max", NB(0.0, -1.0, 1.5e6), 1e6},
    {VTB_BRAKE_HOLD_END_TIME, "hold_end_time", NB(-1.0, 2e9), 1e9},
    {VTB_BRAKE_HOLD_END_DISTANCE, "hold_end_distance", NB(-1.0, 2e9), 1e9},
    {VTB_BRAKE_HOLD_SETTLE_BAND, "hold_settle_band", NB(0.0, -0.1, 101.0), 100.0},
    {VTB_BRAKE_HOLD_SETTLE_TIME, "hold_settle_time", NB(-1.0, 2e4), 0.0},
    {VTB_BRAKE_WSP, "wsp", NB(0.5, 2.0, -1.0), 1.0},
    {VTB_BRAKE_WSP_SLIP_ABS, "wsp_slip_abs", NB(-0.1, 101.0), 0.0},
    {VTB_BRAKE_WSP_SLIP_REL, "wsp_slip_rel", NB(-0.1, 1.5), 1.0},
    {VTB_BRAKE_WSP_DECEL_SLIP, "wsp_decel_slip", NB(-0.1, 1.5), 1.0},
    {VTB_BRAKE_WSP_DECEL, "wsp_decel", NB(-1.0, 2e4), 0.0},
    {VTB_BRAKE_WSP_REACCEL, "wsp_reaccel", NB(-1.0, 2e4), 0.0},
    {VTB_BRAKE_WSP_DUMP_RATE, "wsp_dump_rate", NB(0.0, -1.0, 2e4), 1e4},
    {VTB_BRAKE_WSP_REAPPLY_RATE, "wsp_reapply_rate", NB(0.0, -1.0, 2e4), 1e4},
    {VTB_BRAKE_WSP_WATCHDOG, "wsp_watchdog", NB(0.0, -1.0, 2e4), 1e4},
    {VTB_BRAKE_WSP_MIN_SPEED, "wsp_min_speed", NB(-1.0, 201.0), 0.0},
    {VTB_BRAKE_WSP_FILTER, "wsp_filter", NB(-0.01, 11.0), 0.0},
    {VTB_BRAKE_HEAT, "heat", NB(0.5, 2.0, -1.0), 1.0},
    {VTB_BRAKE_HEAT_DISCS, "heat_discs", NB(0.0, 2.5, 9.0), 8.0},
    {VTB_BRAKE_HEAT_OUTER_RADIUS, "heat_outer_radius", NB(0.0, -0.32, 2.5), 2.0},
    {VTB_BRAKE_HEAT_INNER_RADIUS, "heat_inner_radius", NB(-0.1, 2.0), 0.0},
    {VTB_BRAKE_HEAT_THICKNESS, "heat_thickness", NB(0.0, -0.07, 1.5), 1.0},
    {VTB_BRAKE_HEAT_DENSITY, "heat_density", NB(0.0, -7850.0, 2e5), 1e5},
    {VTB_BRAKE_HEAT_SPECIFIC_HEAT, "heat_specific_heat", NB(0.0, -462.0, 2e5), 1e5},
    {VTB_BRAKE_HEAT_SHARE, "heat_share", NB(-0.1, 1.1), 1.0},
    {VTB_BRAKE_HEAT_AREA_FACTOR, "heat_area_factor", NB(0.5, 101.0), 1.0},
    {VTB_BRAKE_HEAT_AIR_CONDUCTIVITY, "heat_air_conductivity", NB(0.0, -0.026, 11.0), 10.0},
    {VTB_BRAKE_HEAT_AIR_VISCOSITY, "heat_air_viscosity", NB(0.0, -1.6e-5, 2.0), 1.0},
    {VTB_BRAKE_HEAT_H_MIN, "heat_h_min", NB(-1.0, 2e4), 0.0},
    {VTB_BRAKE_HEAT_EMISSIVITY, "heat_emissivity", NB(-0.1, 1.1), 0.0},
    {VTB_BRAKE_HEAT_AMBIENT, "heat_ambient", NB(0.0, -20.0, 2001.0), 2000.0},
    {VTB_BRAKE_HEAT_INITIAL, "heat_initial", NB(-1.0, 2001.0), 0.0},
    {VTB_BRAKE_HEAT_FADE, "heat_fade", NB(-1e-3, 1.5), 1.0},
    {VTB_BRAKE_HEAT_FADE_ONSET, "heat_fade_onset", NB(0.0, -400.0, 2001.0), 2000.0},
    {VTB_BRAKE_HEAT_FADE_MIN, "heat_fade_min", NB(-0.1, 1.1), 0.0},
};

#define COUNT(a) (int)(sizeof(a) / sizeof((a)[0]))

/* ---- NULL handles ------------------------------------------------------ */

static int dummy_callback(vtb_integrator *it, void *user)
{
    (void)it;
    (void)user;
    return 0;
}

static void test_null(vtb_vehicle *veh, vtb_track *trk, vtb_contact *con, vtb_integrator *it)
{
    double d, q[VTB_NUM_DOF];
    int i;
    vtb_vehicle_free(NULL);
    vtb_track_free(NULL);
    vtb_contact_free(NULL);
    vtb_integrator_free(NULL);
    CHECK_TRUE("*_free(NULL) does nothing", 1); /* reaching here is the check */

    EXPECT("vtb_vehicle_create(NULL)", vtb_vehicle_create(NULL), VTB_E_NULL);
    EXPECT("vtb_vehicle_total_mass(NULL, &m)", vtb_vehicle_total_mass(NULL, &d), VTB_E_NULL);
    EXPECT("vtb_vehicle_total_mass(v, NULL)", vtb_vehicle_total_mass(veh, NULL), VTB_E_NULL);
    EXPECT("vtb_vehicle_matrices(NULL, ...)", vtb_vehicle_matrices(NULL, q, q, q), VTB_E_NULL);
    CHECK_INT("vtb_vehicle_matrices(v, NULL, NULL, NULL) skips all",
              vtb_vehicle_matrices(veh, NULL, NULL, NULL), VTB_OK);

    vtb_track *t2 = (vtb_track *)con; /* must be reset to NULL */
    EXPECT("vtb_track_create(kind, NULL)", vtb_track_create(VTB_TRACK_RIGID, NULL), VTB_E_NULL);
    EXPECT("vtb_track_create(kind 3)", vtb_track_create(3, &t2), VTB_E_INVALID);
    CHECK_TRUE("vtb_track_create(kind 3): *out = NULL", t2 == NULL);
    EXPECT("vtb_track_create(kind -1)", vtb_track_create(-1, &t2), VTB_E_INVALID);
    EXPECT("vtb_track_kind(NULL, &k)", vtb_track_kind(NULL, &i), VTB_E_NULL);
    EXPECT("vtb_track_kind(t, NULL)", vtb_track_kind(trk, NULL), VTB_E_NULL);
    const double x2[2] = {0.0, 1.0}, r2[2] = {0.0, 0.0};
    EXPECT("vtb_track_set_gradient(NULL, ...)", vtb_track_set_gradient(NULL, 1, x2, r2),
           VTB_E_NULL);
    EXPECT("vtb_track_set_gradient(t, 1, NULL, g)", vtb_track_set_gradient(trk, 1, NULL, r2),
           VTB_E_NULL);
    EXPECT("vtb_track_set_gradient(t, 1, x, NULL)", vtb_track_set_gradient(trk, 1, x2, NULL),
           VTB_E_NULL);
    EXPECT("vtb_track_set_irregularity(NULL, ...)", vtb_track_set_irregularity(NULL, 2, x2, r2),
           VTB_E_NULL);
    EXPECT("vtb_track_set_irregularity(t, 2, NULL, r)",
           vtb_track_set_irregularity(trk, 2, NULL, r2), VTB_E_NULL);
    EXPECT("vtb_track_set_irregularity(t, 2, x, NULL)",
           vtb_track_set_irregularity(trk, 2, x2, NULL), VTB_E_NULL);
    EXPECT("vtb_track_add_monitor(NULL, ...)", vtb_track_add_monitor(NULL, 1.0, &i), VTB_E_NULL);
    EXPECT("vtb_track_monitor_count(NULL, &n)", vtb_track_monitor_count(NULL, &i), VTB_E_NULL);
    EXPECT("vtb_track_monitor_count(t, NULL)", vtb_track_monitor_count(trk, NULL), VTB_E_NULL);

    EXPECT("vtb_contact_create(NULL)", vtb_contact_create(NULL), VTB_E_NULL);
    EXPECT("vtb_contact_set_law(NULL, 0)", vtb_contact_set_law(NULL, 0), VTB_E_NULL);
    EXPECT("vtb_contact_law(NULL, &l)", vtb_contact_law(NULL, &i), VTB_E_NULL);
    EXPECT("vtb_contact_law(c, NULL)", vtb_contact_law(con, NULL), VTB_E_NULL);
    EXPECT("vtb_contact_set_surface(NULL, 0)", vtb_contact_set_surface(NULL, 0), VTB_E_NULL);
    EXPECT("vtb_contact_polach_force(NULL, ...)",
           vtb_contact_polach_force(NULL, 1e4, 0.01, 0.1, &d, NULL), VTB_E_NULL);
    EXPECT("vtb_contact_polach_force(c, ..., NULL, NULL)",
           vtb_contact_polach_force(con, 1e4, 0.01, 0.1, NULL, NULL), VTB_E_NULL);

    vtb_integrator *i2 = (vtb_integrator *)con; /* must be reset to NULL */
    EXPECT("vtb_integrator_create(NULL vehicle)", vtb_integrator_create(NULL, trk, con, &i2),
           VTB_E_NULL);
    CHECK_TRUE("vtb_integrator_create(NULL vehicle): *out = NULL", i2 == NULL);
    EXPECT("vtb_integrator_create(NULL track)", vtb_integrator_create(veh, NULL, con, &i2),
           VTB_E_NULL);
    EXPECT("vtb_integrator_create(NULL contact)", vtb_integrator_create(veh, trk, NULL, &i2),
           VTB_E_NULL);
    EXPECT("vtb_integrator_create(NULL out)", vtb_integrator_create(veh, trk, con, NULL),
           VTB_E_NULL);
    EXPECT("vtb_integrator_set_brake_torque(NULL)",
           vtb_integrator_set_brake_torque(NULL, 0, 1.0), VTB_E_NULL);
    EXPECT("vtb_integrator_set_callback(NULL)",
           vtb_integrator_set_callback(NULL, dummy_callback, NULL), VTB_E_NULL);
    EXPECT("vtb_integrator_init(NULL)", vtb_integrator_init(NULL), VTB_E_NULL);
    EXPECT("vtb_integrator_reset(NULL)", vtb_integrator_reset(NULL), VTB_E_NULL);
    EXPECT("vtb_integrator_step(NULL, 1)", vtb_integrator_step(NULL, 1), VTB_E_NULL);
    EXPECT("vtb_integrator_run_until_stop(NULL, 1)", vtb_integrator_run_until_stop(NULL, 1.0),
           VTB_E_NULL);
    EXPECT("vtb_integrator_get(NULL, ...)", vtb_integrator_get(NULL, VTB_Q_TIME, &d),
           VTB_E_NULL);
    EXPECT("vtb_integrator_get(it, key, NULL)", vtb_integrator_get(it, VTB_Q_TIME, NULL),
           VTB_E_NULL);
    EXPECT("vtb_integrator_get_wheel(NULL, ...)",
           vtb_integrator_get_wheel(NULL, 0, VTB_W_VERTICAL_FORCE, &d), VTB_E_NULL);
    EXPECT("vtb_integrator_get_wheel(it, 0, key, NULL)",
           vtb_integrator_get_wheel(it, 0, VTB_W_VERTICAL_FORCE, NULL), VTB_E_NULL);
    EXPECT("vtb_integrator_get_monitor(NULL, ...)",
           vtb_integrator_get_monitor(NULL, 0, VTB_M_CHAINAGE, &d), VTB_E_NULL);
    EXPECT("vtb_integrator_get_monitor(it, 0, key, NULL)",
           vtb_integrator_get_monitor(it, 0, VTB_M_CHAINAGE, NULL), VTB_E_NULL);
    EXPECT("vtb_integrator_get_state(NULL, ...)", vtb_integrator_get_state(NULL, q, q, q),
           VTB_E_NULL);
    const char *m[4] = {vtb_vehicle_errmsg(NULL), vtb_track_errmsg(NULL),
                        vtb_contact_errmsg(NULL), vtb_integrator_errmsg(NULL)};
    int ok = 1;
    for (int k = 0; k < 4; ++k) ok &= m[k] != NULL && m[k][0] != '\0';
    printf("errmsg(NULL): \"%s\"\n", m[0]);
    CHECK_TRUE("every *_errmsg(NULL) returns a non-empty static string", ok);
}

/* ---- status strings ------------------------------------------------------ */

static void test_strerror(void)
{
    const char *s[11];
    int ok = 1;
    for (int c = 0; c >= -10; --c) {
        s[-c] = vtb_strerror(c);
        ok &= s[-c] != NULL && s[-c][0] != '\0';
        printf("  vtb_strerror(%d) = \"%s\"\n", c, s[-c] ? s[-c] : "(null)");
    }
    CHECK_TRUE("vtb_strerror(0..-10): non-empty", ok);
    int distinct = 1;
    for (int a = 0; a <= 10; ++a)
        for (int b = a + 1; b <= 10; ++b) distinct &= strcmp(s[a], s[b]) != 0;
    CHECK_TRUE("vtb_strerror(0..-10): all distinct", distinct);
    const int unknown[] = {1, -11, 42, -1000, INT_MIN, INT_MAX};
    int ok_u = 1;
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; ++i) {
        const char *u = vtb_strerror(unknown[i]);
        ok_u &= u != NULL && u[0] != '\0';
        for (int a = 0; a <= 10 && u != NULL; ++a) ok_u &= strcmp(u, s[a]) != 0;
    }
    printf("  vtb_strerror(-11) = \"%s\"\n", vtb_strerror(-11));
    CHECK_TRUE("vtb_strerror(unknown codes): a non-empty string of its own", ok_u);
    CHECK_INT("vtb_version_number() = VTB_VERSION_NUMBER", vtb_version_number(),
              VTB_VERSION_NUMBER);
    char ver[32];
    snprintf(ver, sizeof ver, "%d.%d.%d", VTB_VERSION_MAJOR, VTB_VERSION_MINOR,
             VTB_VERSION_PATCH);
    CHECK_TRUE("vtb_version_string() = MAJOR.MINOR.PATCH", strcmp(vtb_version_string(), ver) == 0);
}

/* ---- profiles, laws, torques ------------------------------------------- */

static void test_profiles(vtb_vehicle *veh, vtb_contact *con)
{
    vtb_track *t = NULL;
    vtb_track_create(VTB_TRACK_RIGID, &t);
    /* valid profiles first, then every invalid one must leave them alone */
    const double gx[2] = {0.0, 1000.0}, gi[2] = {5.0, 5.0};
    CHECK_INT("gradient 5 per mille everywhere", vtb_track_set_gradient(t, 2, gx, gi), VTB_OK);
    double ix[3] = {-100.0, 0.0, 500.0}, ir[3] = {1e-3, 1e-3, 1e-3};
    CHECK_INT("irregularity 1 mm from -100 to 500 m", vtb_track_set_irregularity(t, 3, ix, ir),
              VTB_OK);
    struct {
        const char *what;
        size_t n;
        double x[3], g[3];
        const char *needle;
    } badg[] = {
        {"breakpoints equal", 3, {0.0, 100.0, 100.0}, {0, 5, 10}, "increasing"},
        {"breakpoints decreasing", 3, {0.0, 100.0, 50.0}, {0, 5, 10}, "increasing"},
        {"NaN breakpoint", 2, {0.0, NAN}, {0, 5}, "nan"},
        {"NaN gradient", 2, {0.0, 100.0}, {0, NAN}, "nan"},
        {"infinite gradient", 2, {0.0, 100.0}, {INFINITY, 0}, "inf"},
        {"gradient 1001 per mille", 2, {0.0, 100.0}, {0, 1001.0}, "1001"},
        {"gradient -1000.5 per mille", 1, {0.0}, {-1000.5}, "-1000.5"},
        {"no segment", 0, {0.0}, {0.0}, "1"},
    };
    for (size_t i = 0; i < sizeof badg / sizeof badg[0]; ++i) {
        int st = vtb_track_set_gradient(t, badg[i].n, badg[i].x, badg[i].g);
        ++invalid_calls;
        const char *msg = vtb_track_errmsg(t);
        char name[256];
        snprintf(name, sizeof name, "gradient, %s -> VTB_E_INVALID: \"%s\"", badg[i].what, msg);
        CHECK_INT(name, st, VTB_E_INVALID);
        CHECK_TRUE_Q("gradient message names the problem", strstr(msg, badg[i].needle) != NULL);
    }
    struct {
        const char *what;
        size_t n;
        double x[3], r[3];
        const char *needle;
    } badi[] = {
        {"n = 1", 1, {0.0}, {0.0}, "1"},
        {"unsorted x", 3, {0.0, 2.0, 1.0}, {0, 0, 0}, "increasing"},
        {"repeated x", 3, {0.0, 1.0, 1.0}, {0, 0, 0}, "increasing"},
        {"NaN x", 2, {NAN, 1.0}, {0, 0}, "nan"},
        {"NaN r", 2, {0.0, 1.0}, {0, NAN}, "nan"},
        {"r = 0.2 m", 2, {0.0, 1.0}, {0, 0.2}, "0.2"},
    };
    for (size_t i = 0; i < sizeof badi / sizeof badi[0]; ++i) {
        int st = vtb_track_set_irregularity(t, badi[i].n, badi[i].x, badi[i].r);
        ++invalid_calls;
        const char *msg = vtb_track_errmsg(t);
        char name[256];
        snprintf(name, sizeof name, "irregularity, %s -> VTB_E_INVALID: \"%s\"", badi[i].what,
                 msg);
        CHECK_INT(name, st, VTB_E_INVALID);
        CHECK_TRUE_Q("irregularity message names the problem",
                     strstr(msg, badi[i].needle) != NULL);
    }
    int nmon = -1;
    EXPECT("monitor at NaN chainage", vtb_track_add_monitor(t, NAN, NULL), VTB_E_INVALID);
    EXPECT("monitor at +inf chainage", vtb_track_add_monitor(t, INFINITY, NULL), VTB_E_INVALID);
    vtb_track_monitor_count(t, &nmon);
    CHECK_INT("rejected monitors are not added", nmon, 0);

    /* the rejected calls left the valid profiles in force */
    vtb_integrator *it = NULL;
    vtb_integrator_create(veh, t, con, &it);
    int st = vtb_integrator_init(it);
    CHECK_INT("rigid-track integrator with the profiles: init", st, VTB_OK);
    double g = NAN, r = NAN;
    vtb_integrator_get(it, VTB_Q_GRADIENT, &g);
    CHECK_NEAR("gradient still 5 per mille after the rejected calls", g, 5.0, 0.0);
    for (int k = 0; k < 4; ++k) {
        vtb_integrator_get_wheel(it, k, VTB_W_IRREGULARITY, &r);
        CHECK_NEAR_Q("irregularity still 1 mm under every wheel", r, 1e-3, 1e-12);
    }
    CHECK_NEAR("irregularity still 1 mm (wheel 4)", r, 1e-3, 1e-12);
    vtb_integrator_free(it);
    CHECK_INT("n = 0 restores the smooth rail", vtb_track_set_irregularity(t, 0, NULL, NULL),
              VTB_OK);
    CHECK_TRUE("... and clears the message", strcmp(vtb_track_errmsg(t), "") == 0);
    vtb_track_free(t);

    /* laws and surfaces */
    vtb_contact *c = NULL;
    vtb_contact_create(&c);
    int law = -1;
    EXPECT("contact law 2", vtb_contact_set_law(c, 2), VTB_E_INVALID);
    CHECK_TRUE("contact law 2: message prints 2", has_word(vtb_contact_errmsg(c), "2"));
    EXPECT("contact law -1", vtb_contact_set_law(c, -1), VTB_E_INVALID);
    vtb_contact_law(c, &law);
    CHECK_INT("contact law unchanged (Polach)", law, VTB_CONTACT_POLACH);
    double mu0 = NAN;
    EXPECT("surface 7", vtb_contact_set_surface(c, 7), VTB_E_INVALID);
    CHECK_TRUE("surface 7: message prints 7", has_word(vtb_contact_errmsg(c), "7"));
    vtb_contact_get(c, VTB_CONTACT_MU0, &mu0);
    CHECK_NEAR("surface unchanged (dry mu0 0.5)", mu0, 0.5, 0.0);
    CHECK_INT("surface wet", vtb_contact_set_surface(c, VTB_SURFACE_WET), VTB_OK);
    CHECK_TRUE("... clears the message", strcmp(vtb_contact_errmsg(c), "") == 0);
    vtb_contact_free(c);
}

static void test_integrator_state(vtb_vehicle *veh, vtb_contact *con)
{
    vtb_track *rigid = NULL, *ring = NULL;
    vtb_track_create(VTB_TRACK_RIGID, &rigid);
    vtb_track_create(VTB_TRACK_CIRCULAR, &ring);
    vtb_integrator *it = NULL;
    char name[256];

    /* brake torques */
    vtb_integrator_create(veh, rigid, con, &it);
    CHECK_INT("torque 7000 N m on wheel 1", vtb_integrator_set_brake_torque(it, 1, 7000.0),
              VTB_OK);
    int st = vtb_integrator_set_brake_torque(it, 1, -3.0);
    ++invalid_calls;
    snprintf(name, sizeof name, "torque -3 -> VTB_E_INVALID: \"%s\"", vtb_integrator_errmsg(it));
    CHECK_INT(name, st, VTB_E_INVALID);
    CHECK_TRUE("torque -3: message contains \"-3\"", has_word(vtb_integrator_errmsg(it), "-3"));
    st = vtb_integrator_set_brake_torque(it, 7, 1000.0);
    ++invalid_calls;
    snprintf(name, sizeof name, "wheel 7 -> VTB_E_RANGE: \"%s\"", vtb_integrator_errmsg(it));
    CHECK_INT(name, st, VTB_E_RANGE);
    CHECK_TRUE("wheel 7: message contains 7", has_word(vtb_integrator_errmsg(it), "7"));
    EXPECT("wheel -2 -> VTB_E_RANGE", vtb_integrator_set_brake_torque(it, -2, 1.0), VTB_E_RANGE);
    EXPECT("wheel 4 -> VTB_E_RANGE", vtb_integrator_set_brake_torque(it, 4, 1.0), VTB_E_RANGE);
    EXPECT("torque NaN", vtb_integrator_set_brake_torque(it, 1, NAN), VTB_E_INVALID);
    EXPECT("torque +inf", vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, INFINITY),
           VTB_E_INVALID);
    EXPECT("torque 2e6 (> 1e6)", vtb_integrator_set_brake_torque(it, 1, 2e6), VTB_E_INVALID);
    CHECK_INT("torque 0 on wheel 0 (boundary)", vtb_integrator_set_brake_torque(it, 0, 0.0),
              VTB_OK);
    CHECK_TRUE("... clears the message", strcmp(vtb_integrator_errmsg(it), "") == 0);
    EXPECT("step(-1)", vtb_integrator_step(it, -1), VTB_E_INVALID);
    CHECK_TRUE("step(-1): message prints -1", has_word(vtb_integrator_errmsg(it), "-1"));
    EXPECT("run_until_stop(NaN)", vtb_integrator_run_until_stop(it, NAN), VTB_E_INVALID);
    EXPECT("run_until_stop(-1)", vtb_integrator_run_until_stop(it, -1.0), VTB_E_INVALID);
    /* the callback setters are setters: success clears the message */
    CHECK_INT("set_callback", vtb_integrator_set_callback(it, NULL, NULL), VTB_OK);
    CHECK_TRUE("... clears the message", strcmp(vtb_integrator_errmsg(it), "") == 0);
    EXPECT("step(-1) again", vtb_integrator_step(it, -1), VTB_E_INVALID);
    CHECK_INT("set_iteration_callback",
              vtb_integrator_set_iteration_callback(it, NULL, NULL), VTB_OK);
    CHECK_TRUE("... clears the message", strcmp(vtb_integrator_errmsg(it), "") == 0);
    double v = NAN;
    EXPECT("get before init -> VTB_E_STATE", vtb_integrator_get(it, VTB_Q_TIME, &v),
           VTB_E_STATE);
    EXPECT("get_wheel before init -> VTB_E_STATE",
           vtb_integrator_get_wheel(it, 0, VTB_W_VERTICAL_FORCE, &v), VTB_E_STATE);
    EXPECT("get_state before init -> VTB_E_STATE",
           vtb_integrator_get_state(it, NULL, NULL, NULL), VTB_E_STATE);

    CHECK_INT("init on the rigid track", vtb_integrator_init(it), VTB_OK);
    CHECK_INT("init again is a no-op", vtb_integrator_init(it), VTB_OK);
    double tq[4];
    for (int k = 0; k < 4; ++k) vtb_integrator_get_wheel(it, k, VTB_W_TARGET_TORQUE, &tq[k]);
    CHECK_TRUE("target torques survived the rejected calls: 0, 7000, 0, 0",
               tq[0] == 0.0 && tq[1] == 7000.0 && tq[2] == 0.0 && tq[3] == 0.0);
    EXPECT("get unknown quantity 999", vtb_integrator_get(it, 999, &v), VTB_E_KEY);
    EXPECT("get_wheel(4)", vtb_integrator_get_wheel(it, 4, VTB_W_VERTICAL_FORCE, &v),
           VTB_E_RANGE);
    EXPECT("get_wheel(-1)", vtb_integrator_get_wheel(it, -1, VTB_W_VERTICAL_FORCE, &v),
           VTB_E_RANGE);
    EXPECT("get_wheel unknown quantity", vtb_integrator_get_wheel(it, 0, 999, &v), VTB_E_KEY);
    EXPECT("get_monitor(0) without monitors", vtb_integrator_get_monitor(it, 0, VTB_M_CHAINAGE, &v),
           VTB_E_RANGE);

    /* options frozen by init */
    const int frozen[] = {VTB_OPT_DT, VTB_OPT_BETA, VTB_OPT_GAMMA, VTB_OPT_SPEED,
                          VTB_OPT_START_CHAINAGE};
    const char *fname[] = {"dt", "beta", "gamma", "speed", "start_chainage"};
    const double fval[] = {1e-4, 0.3, 0.55, 30.0, 60.0};
    for (int i = 0; i < 5; ++i) {
        double before = NAN, after = NAN;
        vtb_integrator_get_option(it, frozen[i], &before);
        st = vtb_integrator_set_option(it, frozen[i], fval[i]);
        ++invalid_calls;
        vtb_integrator_get_option(it, frozen[i], &after);
        const char *msg = vtb_integrator_errmsg(it);
        snprintf(name, sizeof name, "after init: %s = %g -> VTB_E_STATE: \"%s\"", fname[i],
                 fval[i], msg);
        CHECK_INT(name, st, VTB_E_STATE);
        CHECK_TRUE_Q("message names the option", has_word(msg, fname[i]));
        CHECK_TRUE_Q("value unchanged", before == after);
    }
    const int runtime[] = {VTB_OPT_TOLERANCE, VTB_OPT_MAX_ITERATIONS, VTB_OPT_STOP_SPEED};
    const double rval[] = {10.0, 20.0, 0.02};
    for (int i = 0; i < 3; ++i) {
        double after = NAN;
        st = vtb_integrator_set_option(it, runtime[i], rval[i]);
        vtb_integrator_get_option(it, runtime[i], &after);
        snprintf(name, sizeof name, "after init: run-time option %d = %g accepted", runtime[i],
                 rval[i]);
        CHECK_TRUE(name, st == VTB_OK && after == rval[i]);
    }
    EXPECT("after init: tolerance 0 -> VTB_E_INVALID (not STATE)",
           vtb_integrator_set_option(it, VTB_OPT_TOLERANCE, 0.0), VTB_E_INVALID);
    /* BRAKE_TIME and BRAKE_RISE: vtbrake.h lists only DT, BETA, GAMMA, SPEED
     * and START_CHAINAGE as frozen; report what the library does */
    for (int key = VTB_OPT_BRAKE_TIME; key <= VTB_OPT_BRAKE_RISE; ++key) {
        st = vtb_integrator_set_option(it, key, 0.1);
        printf("NOTE after init: option %s = 0.1 -> %d (%s)%s\n",
               key == VTB_OPT_BRAKE_TIME ? "brake_time" : "brake_rise", st, vtb_strerror(st),
               st == VTB_E_STATE ? ": stricter than vtbrake.h documents, see the report" : "");
    }
    CHECK_INT("reset", vtb_integrator_reset(it), VTB_OK);
    CHECK_TRUE("reset clears the message", strcmp(vtb_integrator_errmsg(it), "") == 0);
    EXPECT("after reset: get -> VTB_E_STATE (unprepared)", vtb_integrator_get(it, VTB_Q_TIME, &v),
           VTB_E_STATE);
    for (int i = 0; i < 5; ++i) {
        double after = NAN;
        st = vtb_integrator_set_option(it, frozen[i], fval[i]);
        vtb_integrator_get_option(it, frozen[i], &after);
        snprintf(name, sizeof name, "after reset: %s = %g accepted, message cleared", fname[i],
                 fval[i]);
        CHECK_TRUE(name, st == VTB_OK && after == fval[i] &&
                             strcmp(vtb_integrator_errmsg(it), "") == 0);
    }
    CHECK_INT("init again after reset", vtb_integrator_init(it), VTB_OK);
    double sp = NAN;
    vtb_integrator_get(it, VTB_Q_SPEED, &sp);
    CHECK_NEAR("the new speed option is in force", sp, 30.0, 0.0);
    vtb_integrator_free(it);
    it = NULL;

    /* a ring too short for the vehicle */
    vtb_track_set(ring, VTB_TRACK_LENGTH, 30.0);
    vtb_integrator_create(veh, ring, con, &it);
    st = vtb_integrator_init(it);
    ++invalid_calls;
    const char *msg = vtb_integrator_errmsg(it);
    snprintf(name, sizeof name, "30 m ring -> VTB_E_INVALID: \"%s\"", msg);
    CHECK_INT(name, st, VTB_E_INVALID);
    CHECK_TRUE("30 m ring: message mentions \"ring\"", strstr(msg, "ring") != NULL);
    EXPECT("30 m ring: integrator stays unprepared", vtb_integrator_get(it, VTB_Q_TIME, &v),
           VTB_E_STATE);
    EXPECT("30 m ring: stepping fails too", vtb_integrator_step(it, 1), VTB_E_INVALID);
    vtb_integrator_free(it);
    it = NULL;

    /* the start position off a long track */
    vtb_track *lng = NULL;
    vtb_track_create(VTB_TRACK_LONG, &lng);
    vtb_track_set(lng, VTB_TRACK_LENGTH, 60.0);
    vtb_integrator_create(veh, lng, con, &it);
    vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, 5.0);
    st = vtb_integrator_init(it);
    ++invalid_calls;
    snprintf(name, sizeof name, "wheels off the long track -> error: \"%s\"",
             vtb_integrator_errmsg(it));
    CHECK_TRUE(name, st < 0 && strlen(vtb_integrator_errmsg(it)) > 0);
    vtb_integrator_free(it);
    vtb_track_free(lng);
    vtb_track_free(rigid);
    vtb_track_free(ring);
}

/* ---- documented defaults (the values in the key comments of vtbrake.h) -- */

static void test_defaults(vtb_vehicle *veh, vtb_contact *con, vtb_integrator *it)
{
    static const double vdef[] = {1.94e4, 9.5e5, 1100, 600, 758, 92, 2.0e6, 1.2e5, 1.8e5, 2.5e6,
                                  2.08e6, 1.0e5, 1.0e7, 1.0e5, 8.75, 1.25, 0.46, 0.70, 0.40,
                                  0.14, 0};
    int bad = 0;
    for (int k = 0; k < COUNT(vdef); ++k) {
        double v = NAN;
        vtb_vehicle_get(veh, k, &v);
        if (v != vdef[k]) ++bad, printf("  vehicle key %d: %g, documented %g\n", k, v, vdef[k]);
    }
    CHECK_INT("vehicle defaults as documented (21 keys)", bad, 0);
    static const double tdef[] = {2.06e11, 3.217e-5, 7.745e-3, 60.64, 0.6, 3.43e7,
                                  3.0e4,   7.5e7,    6.0e4,    0,     0,   120};
    bad = 0;
    for (int kind = VTB_TRACK_CIRCULAR; kind <= VTB_TRACK_RIGID; ++kind) {
        vtb_track *t = NULL;
        vtb_track_create(kind, &t);
        int kk = -1;
        vtb_track_kind(t, &kk);
        bad += kk != kind;
        for (int k = 0; k < COUNT(tdef); ++k) {
            double v = NAN, want = tdef[k];
            vtb_track_get(t, k, &v);
            /* long: "default 1200 m" (a whole number of 0.6 m spacings) */
            if (k == VTB_TRACK_LENGTH && kind == VTB_TRACK_LONG) want = 1200.0;
            if (v != want && !(k == VTB_TRACK_LENGTH && kind == VTB_TRACK_RIGID))
                ++bad, printf("  track kind %d key %d: %g, documented %g\n", kind, k, v, want);
        }
        vtb_track_free(t);
    }
    CHECK_INT("track defaults as documented (ring 120 m, long 1200 m)", bad, 0);
    double kH = NAN, v = NAN;
    bad = 0;
    vtb_contact_get(con, VTB_CONTACT_KH, &kH);
    bad += kH != vtb_hertz_coefficient(2.06e11, 0.3, 0.46, 0.30);
    static const double cdef[] = {NAN, 0.50, 1.00, 0.40, 0.40, 0.60, 6e-3,
                                  6e-3, 4.12, 2.06e11 / 2.6, 0.1, 2.55};
    for (int k = 1; k < COUNT(cdef); ++k) {
        vtb_contact_get(con, k, &v);
        if (!(fabs(v - cdef[k]) <= 1e-15 * cdef[k]))
            ++bad, printf("  contact key %d: %.17g, documented %.17g\n", k, v, cdef[k]);
    }
    int law = -1;
    vtb_contact_law(con, &law);
    bad += law != VTB_CONTACT_POLACH;
    CHECK_INT("contact defaults as documented (Polach, dry, kH from the Hertz formula)", bad, 0);
    static const double odef[] = {2e-4, 0.25, 0.5, 100, 50, 0.01, 185.0 / 3.6, 0, 0, 50};
    bad = 0;
    for (int k = 0; k < COUNT(odef); ++k) {
        vtb_integrator_get_option(it, k, &v);
        if (!(fabs(v - odef[k]) <= 1e-12 * fabs(odef[k]))) ++bad;
    }
    vtb_integrator_get_option(it, VTB_OPT_SPEED, &v);
    printf("default speed %.6g m/s (documented 51.39, 185 km/h)\n", v);
    CHECK_INT("integrator option defaults as documented", bad, 0);
    /* the brake system (since 1.1): every part off */
    static const double bdef[] = {0,    3000, 750,  1,     7000,  0,      0,   0.5 / 3.6,
                                  5,    0,    1.5 / 3.6,   0.04,  0.5,    3.0, 1.0,
                                  4.0,  1.0,  3.0,  5.0 / 3.6, 0.01, 0,   2,   0.32,
                                  0.19, 0.07, 7850, 462,   0.9,   2.0,    0.026, 1.6e-5,
                                  5.0,  0.6,  293.15, 0,   0,     673.15, 0.5};
    bad = 0;
    for (int k = 0; k < COUNT(bdef); ++k) {
        vtb_integrator_get_brake(it, k, &v);
        if (!(fabs(v - bdef[k]) <= 1e-12 * fabs(bdef[k])))
            ++bad, printf("  brake key %d: %.17g, documented %.17g\n", k, v, bdef[k]);
    }
    CHECK_INT("brake defaults as documented (38 keys, hold, WSP and heat off)",
              bad + (COUNT(bdef) != library_key_count(VTB_KEYS_BRAKE)), 0);
}

int main(void)
{
    vtb_vehicle *veh = NULL;
    vtb_track *trk = NULL;
    vtb_contact *con = NULL;
    vtb_integrator *it = NULL;
    vtb_vehicle_create(&veh);
    vtb_track_create(VTB_TRACK_RIGID, &trk);
    vtb_contact_create(&con);
    vtb_integrator_create(veh, trk, con, &it);
    if (veh == NULL || trk == NULL || con == NULL || it == NULL) return 1;

    test_defaults(veh, con, it);
    test_strerror();
    test_null(veh, trk, con, it);

    /* the setters, each on a fresh handle */
    {
        vtb_vehicle *h = NULL;
        vtb_vehicle_create(&h);
        struct key_api a = key_api_vehicle(h);
        test_keys(&a, vehicle_keys, COUNT(vehicle_keys));
        vtb_vehicle_free(h);
    }
    {
        vtb_track *h = NULL;
        vtb_track_create(VTB_TRACK_CIRCULAR, &h);
        struct key_api a = key_api_track(h);
        test_keys(&a, track_keys, COUNT(track_keys));
        vtb_track_free(h);
    }
    {
        vtb_contact *h = NULL;
        vtb_contact_create(&h);
        struct key_api a = key_api_contact(h);
        test_keys(&a, contact_keys, COUNT(contact_keys));
        vtb_contact_free(h);
    }
    {
        vtb_coupler *h = NULL;
        vtb_coupler_create(&h);
        struct key_api a = key_api_coupler(h);
        test_keys(&a, coupler_keys, COUNT(coupler_keys));
        vtb_coupler_free(h);
    }
    {
        vtb_integrator *h = NULL;
        vtb_integrator_create(veh, trk, con, &h);
        struct key_api a = key_api_option(h);
        test_keys(&a, option_keys, COUNT(option_keys));
        vtb_integrator_free(h);
    }
    {
        vtb_integrator *h = NULL;
        vtb_integrator_create(veh, trk, con, &h);
        struct key_api a = key_api_brake(h);
        test_keys(&a, brake_keys, COUNT(brake_keys));
        vtb_integrator_free(h);
    }
    test_profiles(veh, con);
    test_integrator_state(veh, con);

    printf("invalid calls made: %d\n", invalid_calls);
    vtb_integrator_free(it);
    vtb_contact_free(con);
    vtb_track_free(trk);
    vtb_vehicle_free(veh);
    return check_summary("test_validation");
}
