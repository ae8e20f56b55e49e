/*
 * (g) The deflected start: a base motion given before init enters init's
 * static equilibrium (libvtbrake 1.2).
 *
 * A deck under a parked vehicle (speed 0, VTB_OPT_STAND_TIME) is already
 * deflected by its static deflection, a half sine of 0.5 mm over a 32 m
 * span, which the host keeps giving every step.
 *   A: the deflection given before init.  The rail and the wheels start on
 *      the deflected deck, so nothing moves: the rail under the wheels
 *      stays at its start value (to 1e-3 of the deflection), and that
 *      value is the fixed-ground one plus the deck's deflection there.
 *   B: the same deflection given after init, before the first step (all a
 *      1.1 host could do): the rail starts on fixed ground and drops onto
 *      the deck, overshooting the settled value (the old overshoot).
 * Also: the energy account closes in A, reset() keeps a motion given
 * before init (the next init is the same start, bit for bit), and
 * set_support_motion(n = 0) before init clears it.
 */
#include "bridge_test.h"

#define DECK_X0 150.0
#define DECK_L 32.0
#define W0 5e-4
#define T_STAND 1.0

static int deck_first, deck_n;
static double deck_z[256];

static vtb_integrator *parked(void)
{
    struct case_spec c = paper_case();
    c.track_kind = VTB_TRACK_LONG;
    c.track_length = 300.0;
    c.speed = 0.0;
    c.torque = 0.0;
    c.start = DECK_X0 + 0.5 * DECK_L;
    /* at the default 100 N the iteration's own noise moves a parked
     * vehicle's wheel loads by ~100 N; 1 N leaves the physics */
    c.tolerance = 1.0;
    vtb_integrator *it = build_case(&c);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STAND_TIME, T_STAND));
    return it;
}

/* The deck's supports (bearing to bearing, docs/bridge.md's rule) and
 * their base deflection, from the chainages read before init. */
static void find_deck(vtb_integrator *it)
{
    int n = 0;
    MUST(vtb_integrator_support_count(it, &n));
    double *x = calloc((size_t)n, sizeof *x);
    MUST(vtb_integrator_get_support_range(it, 0, n, x, NULL, NULL));
    deck_first = -1;
    deck_n = 0;
    for (int s = 0; s < n; ++s)
        if (x[s] >= DECK_X0 - 1e-9 && x[s] <= DECK_X0 + DECK_L + 1e-9) {
            if (deck_first < 0) deck_first = s;
            deck_z[deck_n++] = -W0 * sin(BT_PI * (x[s] - DECK_X0) / DECK_L);
        }
    free(x);
}

static double deck_at(double x) { return -W0 * sin(BT_PI * (x - DECK_X0) / DECK_L); }

struct history {
    double z0, z_min, z_max, P0, dP_max, residual, base_work;
    long steps;
};

/* Stand for T_STAND, the host giving the deck's deflection every step. */
static struct history stand(vtb_integrator *it)
{
    struct history h = {0};
    h.z0 = wheel(it, 0, VTB_W_RAIL_VERTICAL);
    h.z_min = h.z_max = h.z0;
    h.P0 = wheel(it, 0, VTB_W_VERTICAL_FORCE);
    int64_t taken = 1;
    while (taken == 1) {
        MUST(vtb_integrator_update_support_motion(it, deck_first, deck_n, deck_z, NULL, NULL,
                                                  NULL));
        MUST(vtb_integrator_advance(it, 1, &taken));
        double z = wheel(it, 0, VTB_W_RAIL_VERTICAL);
        h.z_min = fmin(h.z_min, z);
        h.z_max = fmax(h.z_max, z);
        h.dP_max = fmax(h.dP_max, fabs(wheel(it, 0, VTB_W_VERTICAL_FORCE) - h.P0));
        h.steps += taken;
    }
    h.residual = get(it, VTB_Q_ENERGY_RESIDUAL);
    h.base_work = get(it, VTB_Q_ENERGY_BASE_WORK);
    return h;
}

int main(int argc, char **argv)
{
    check_args(argc, argv);

    /* fixed ground: the reference rail under the parked vehicle */
    vtb_integrator *ref = parked();
    MUST(vtb_integrator_init(ref));
    double z_ground = wheel(ref, 0, VTB_W_RAIL_VERTICAL), x_wheel = wheel(ref, 0, VTB_W_CHAINAGE);
    double P_ground = wheel(ref, 0, VTB_W_VERTICAL_FORCE);
    struct history hG = stand(ref);
    printf("fixed ground (no deck motion given): rail under wheel 1 within %.3g mm of its "
           "start, wheel load within %.3g N, energy residual %.3g J\n",
           1e3 * fmax(hG.z_max - hG.z0, hG.z0 - hG.z_min), hG.dP_max, hG.residual);

    /* A: the deflection before init */
    vtb_integrator *a = parked();
    find_deck(a);
    check(deck_n == 54, "deck 150..182 m: %d supports from chainage %d (before init)", deck_n,
          deck_first);
    MUST(vtb_integrator_update_support_motion(a, deck_first, deck_n, deck_z, NULL, NULL, NULL));
    double speed_opt = -1.0;
    MUST(vtb_integrator_set_option(a, VTB_OPT_SPEED, 0.0)); /* still settable: no init ran */
    MUST(vtb_integrator_get_option(a, VTB_OPT_SPEED, &speed_opt));
    MUST(vtb_integrator_init(a));
    double zA0 = wheel(a, 0, VTB_W_RAIL_VERTICAL);
    CHECK_NEAR("A: rail under wheel 1 at the start = fixed ground + deck deflection there",
               zA0 - z_ground, deck_at(x_wheel), 0.01);
    CHECK_NEAR("A: the wheel load at the start is the static one", wheel(a, 0, VTB_W_VERTICAL_FORCE),
               P_ground, 1e-6);
    struct history hA = stand(a);
    double devA = fmax(hA.z_max - hA.z0, hA.z0 - hA.z_min);
    printf("A: %ld steps standing, rail under wheel 1 from %.6f mm within [%.6f, %.6f] mm, wheel "
           "load within %.3g N\n",
           hA.steps, 1e3 * hA.z0, 1e3 * hA.z_min, 1e3 * hA.z_max, hA.dP_max);
    check(hA.steps > 0 && get(a, VTB_Q_STOPPED) == 1.0,
          "A: speed 0 at init takes steps (%ld), and counts as stopped after standing", hA.steps);
    CHECK_ABS("A: no transient: the rail under wheel 1 stays at its start (share of the "
              "deflection)",
              devA / W0, 0.0, 1e-3);
    /* scale: the train's weight times the deflection, 120 J.  Measured:
     * 1.7e-4 J, a one-off at the first step (the rear wheels' loads move
     * by ~1 N there on the sloped deck, against 0.02 N on flat ground). */
    CHECK_ABS("A: the energy account closes (residual, J)", hA.residual, 0.0,
              1e-5 * 4.0 * P_ground * W0);

    /* B: the same deflection after init */
    vtb_integrator *b = parked();
    MUST(vtb_integrator_init(b));
    struct history hB = stand(b);
    double jump = zA0 - hB.z0; /* < 0: the rail drops onto the deck */
    double overshoot = (hB.z_min - zA0) / jump; /* beyond the settled value, share of the jump */
    printf("B: rail under wheel 1 from %.6f mm (fixed ground) down to %.6f mm, settled value "
           "%.6f mm\n",
           1e3 * hB.z0, 1e3 * hB.z_min, 1e3 * zA0);
    check(overshoot > 0.2,
          "B: set after init, the rail overshoots the settled value by %.0f %% of its drop (the "
          "old transient)",
          100.0 * overshoot);

    /* reset keeps a motion given before init; n = 0 clears it */
    MUST(vtb_integrator_reset(a));
    MUST(vtb_integrator_init(a));
    double zA_again = wheel(a, 0, VTB_W_RAIL_VERTICAL);
    check(memcmp(&zA_again, &zA0, sizeof zA0) == 0,
          "reset keeps the motion given before init: the same start, bit for bit");
    MUST(vtb_integrator_reset(a));
    MUST(vtb_integrator_set_support_motion(a, 0, 0, NULL, NULL, NULL, NULL));
    MUST(vtb_integrator_init(a));
    double z_cleared = wheel(a, 0, VTB_W_RAIL_VERTICAL);
    check(memcmp(&z_cleared, &z_ground, sizeof z_ground) == 0,
          "set_support_motion(n = 0) before init: fixed ground again, bit for bit");

    vtb_integrator_free(ref);
    vtb_integrator_free(a);
    vtb_integrator_free(b);
    return check_summary("test_bridge_deflected_start");
}
