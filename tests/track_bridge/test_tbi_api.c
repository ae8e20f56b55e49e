/*
 * The 1.3 calls' behaviour at their edges: a track without a vehicle
 * (zero cars) and what it refuses; bad values refused with a message that
 * names them; ranges; the state rules (before init, rigid track).
 */
#include <stdio.h>
#include <string.h>

#include "tbi_test.h"

#define REFUSE(name, call, status, word)                                              \
    do {                                                                              \
        int s_ = (call);                                                              \
        CHECK_INT(name, s_, status);                                                  \
        check(has_word(msg_(), word), "%s: message \"%s\" names %s", name, msg_(), word); \
    } while (0)

static vtb_integrator *g_it;
static vtb_track *g_t;
static const char *msg_(void) { return g_it != NULL ? vtb_integrator_errmsg(g_it) : vtb_track_errmsg(g_t); }

static void track_calls(void)
{
    MUST(vtb_track_create(VTB_TRACK_LONG, &g_t));
    g_it = NULL;
    int law = -1;
    double u0 = 0, ku = 0, kl = 0;
    MUST(vtb_track_get_resistance(g_t, &law, &u0, &ku, &kl));
    CHECK_INT("default law linear", law, VTB_RESISTANCE_LINEAR);
    REFUSE("law 2", vtb_track_set_resistance(g_t, 2, 2e-3, 2e4, 6e4), VTB_E_INVALID, "law");
    REFUSE("u0 0", vtb_track_set_resistance(g_t, 1, 0.0, 2e4, 6e4), VTB_E_INVALID, "u0");
    REFUSE("unloaded NaN", vtb_track_set_resistance(g_t, 1, 2e-3, NAN, 6e4), VTB_E_INVALID,
           "unloaded");
    REFUSE("loaded below unloaded", vtb_track_set_resistance(g_t, 1, 2e-3, 2e4, 1e4),
           VTB_E_INVALID, "loaded");
    REFUSE("zone x_end <= x_begin", vtb_track_add_zone(g_t, 5.0, 5.0, 1, 2e-3, 2e4, 6e4, NULL),
           VTB_E_INVALID, "x_begin");
    REFUSE("temperature zone 300 K", vtb_track_add_temperature_zone(g_t, 0, 10, 300.0, NULL),
           VTB_E_INVALID, "temperature");
    REFUSE("rail temperature 201 K", vtb_track_set(g_t, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, 201.0),
           VTB_E_INVALID, "temperature");
    int idx = -1, nr = -1, nt = -1;
    MUST(vtb_track_add_zone(g_t, 0, 10, 1, 5e-4, 4e4, 6e4, &idx));
    MUST(vtb_track_add_temperature_zone(g_t, 0, 10, 30.0, NULL));
    MUST(vtb_track_zone_count(g_t, &nr, &nt));
    CHECK_INT("zone index", idx, 0);
    CHECK_INT("zone counts", nr * 10 + nt, 11);
    vtb_track_free(g_t);
    g_t = NULL;
}

static void zero_cars(void)
{
    vtb_track *rigid = NULL;
    vtb_integrator *it = NULL;
    MUST(vtb_track_create(VTB_TRACK_RIGID, &rigid));
    CHECK_INT("zero cars on the rigid track", vtb_integrator_create_train(0, NULL, NULL, rigid, NULL, &it),
              VTB_E_INVALID);
    CHECK_TRUE("no integrator made", it == NULL);
    vtb_track_free(rigid);
    CHECK_INT("-1 cars", vtb_integrator_create_train(-1, NULL, NULL, rigid, NULL, &it), VTB_E_RANGE);

    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &g_t));
    MUST(vtb_integrator_create_train(0, NULL, NULL, g_t, NULL, &g_it));
    vtb_integrator *zi = g_it;
    REFUSE("rail range before init", vtb_integrator_get_rail_range(zi, 0, 1, NULL, NULL, NULL),
           VTB_E_STATE, "prepared");
    REFUSE("solve_static before init", vtb_integrator_solve_static(zi), VTB_E_STATE, "prepared");
    REFUSE("moving load without a train", vtb_integrator_add_rail_load(zi, 0, 10, 1e3, 0, 1, 0, NULL),
           VTB_E_STATE, "train");
    REFUSE("load x_end < x_begin", vtb_integrator_add_rail_load(zi, 10, 0, 1e3, 0, 0, 0, NULL),
           VTB_E_INVALID, "x_begin");
    REFUSE("load longer than the ring", vtb_integrator_add_rail_load(zi, 0, 500, 1e3, 0, 0, 0, NULL),
           VTB_E_INVALID, "ring");
    REFUSE("load ramp -1", vtb_integrator_add_rail_load(zi, 0, 10, 1e3, 0, 0, -1.0, NULL),
           VTB_E_INVALID, "ramp");
    REFUSE("load qx NaN", vtb_integrator_add_rail_load(zi, 0, 10, NAN, 0, 0, 0, NULL),
           VTB_E_INVALID, "qx");
    REFUSE("set load 3 of 0", vtb_integrator_set_rail_load(zi, 3, 0, 10, 1e3, 0, 0, 0),
           VTB_E_RANGE, "3");
    int n = -1;
    MUST(vtb_integrator_add_rail_load(zi, 100, 130, 1e3, 2e3, 0, 0, NULL)); /* wraps */
    MUST(vtb_integrator_rail_load_count(zi, &n));
    CHECK_INT("one load", n, 1);
    MUST(vtb_integrator_init(zi));
    double v = -1.0;
    MUST(vtb_integrator_get(zi, VTB_Q_CARS, &v));
    CHECK_INT("VTB_Q_CARS = 0", (int)v, 0);
    REFUSE("car body speed", vtb_integrator_get(zi, VTB_Q_SPEED, &v), VTB_E_RANGE, "cars");
    REFUSE("wheel 0", vtb_integrator_get_wheel(zi, 0, VTB_W_CHAINAGE, &v), VTB_E_RANGE, "wheel");
    REFUSE("car 0", vtb_integrator_get_car(zi, 0, VTB_C_SPEED, &v), VTB_E_RANGE, "car");
    REFUSE("coupler 0", vtb_integrator_get_coupler(zi, 0, VTB_CP_FORCE, &v), VTB_E_RANGE, "couplers");
    double q[VTB_NUM_DOF];
    REFUSE("vehicle state", vtb_integrator_get_state(zi, q, NULL, NULL), VTB_E_RANGE, "cars");
    int nn = 0, ns = 0;
    MUST(vtb_integrator_rail_node_count(zi, &nn));
    MUST(vtb_integrator_support_count(zi, &ns));
    CHECK_INT("ring: 200 nodes", nn, 200);
    double x[3], N[3], fl = 0.0, fv = 0.0;
    MUST(vtb_integrator_get_rail_range(zi, nn - 1, 3, x, N, NULL)); /* wraps */
    CHECK_NEAR("ring range wraps: third node at 0.6 m", x[2], 0.6, 1e-12);
    REFUSE("rail range too long", vtb_integrator_get_rail_range(zi, 0, nn + 1, x, NULL, NULL),
           VTB_E_RANGE, "nodes");
    MUST(vtb_integrator_get_support_resultant(zi, 0, ns, 0.0, &fv, &fl, NULL));
    CHECK_NEAR("wrapping load: all of it on the supports, longitudinal (N)", fl, 0.5 * 1e3 * 30, 1e-9);
    CHECK_NEAR("wrapping load: vertical (N)", fv, 0.5 * 2e3 * 30, 1e-9);
    MUST(vtb_integrator_run_until_stop(zi, 0.01));
    MUST(vtb_integrator_get(zi, VTB_Q_STOPPED, &v));
    CHECK_INT("a track without a vehicle does not stop", (int)v, 0);
    MUST(vtb_integrator_reset_envelope(zi));
    MUST(vtb_integrator_clear_rail_loads(zi));
    MUST(vtb_integrator_rail_load_count(zi, &n));
    CHECK_INT("loads cleared", n, 0);
    vtb_integrator_free(zi);
    vtb_track_free(g_t);
    g_it = NULL;

    /* no equilibrium: a ring loaded beyond what its supports carry */
    MUST(vtb_track_create(VTB_TRACK_CIRCULAR, &g_t));
    MUST(vtb_track_set_resistance(g_t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 2e4));
    MUST(vtb_integrator_create_train(0, NULL, NULL, g_t, NULL, &g_it));
    MUST(vtb_integrator_add_rail_load(g_it, 0, 120, 3e4, 0, 0, 0, NULL));
    REFUSE("init: 30 kN/m on a ring that carries 20", vtb_integrator_init(g_it), VTB_E_CONVERGENCE,
           "converge");
    vtb_integrator_free(g_it);
    vtb_track_free(g_t);
    g_it = NULL;

    /* the long track past its end */
    MUST(vtb_track_create(VTB_TRACK_LONG, &g_t));
    MUST(vtb_integrator_create_train(0, NULL, NULL, g_t, NULL, &g_it));
    MUST(vtb_integrator_init(g_it));
    MUST(vtb_integrator_rail_node_count(g_it, &nn));
    CHECK_INT("long track: 2001 nodes, the ends included", nn, 2001);
    REFUSE("long rail range past the end", vtb_integrator_get_rail_range(g_it, nn - 1, 2, x, NULL, NULL),
           VTB_E_RANGE, "nodes");
    REFUSE("support slip past the end",
           vtb_integrator_get_support_slip_range(g_it, 1998, 2, NULL, NULL, NULL), VTB_E_RANGE,
           "supports");
    vtb_integrator_free(g_it);
    vtb_track_free(g_t);
    g_it = NULL;
    g_t = NULL;
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    track_calls();
    zero_cars();
    return check_summary("test_tbi_api");
}
