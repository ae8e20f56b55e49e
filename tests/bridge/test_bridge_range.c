/*
 * (f) The range calls of 1.2: reading and moving a few supports.
 *
 * - vtb_integrator_get_support_range() gives, bit for bit, the entries of
 *   vtb_integrator_get_supports() for its range, between steps and inside
 *   the iteration callback (the current iterate), on the ring (a range
 *   wrapping round its end) and on the long track, for a 2-car train;
 *   before init it gives the same chainages as after.
 * - vtb_integrator_get_support_resultant() sums what the range read gives
 *   (to round-off), and its physics: in the static equilibrium of init
 *   the supports carry the train exactly, so over every support the
 *   vertical resultant is the sum of the wheel loads and its moment about
 *   any point is the wheel loads' moment sum P_k (x_k - x_ref).
 * - vtb_integrator_update_support_motion() on two ranges, every step, is
 *   the same run, bit for bit, as set_support_motion() of the merged
 *   motion (the other supports keep theirs).
 * - vtb_integrator_advance() counts the steps it took: all of them while
 *   running, fewer at the stop, 0 on a stopped integrator (VTB_OK).
 */
#include "bridge_test.h"

#define STEPS 400
#define MAXS 4096

static double fv_all[MAXS], fl_all[MAXS], x_all[MAXS];
static int range_first, range_n, n_all, mismatches, callback_checks;

/* The range read against the full copy; counts mismatching bits. */
static void compare_range(vtb_integrator *it)
{
    double x[MAXS], fv[MAXS], fl[MAXS];
    MUST(vtb_integrator_get_supports(it, n_all, x_all, fv_all, fl_all));
    MUST(vtb_integrator_get_support_range(it, range_first, range_n, x, fv, fl));
    for (int i = 0; i < range_n; ++i) {
        int j = (range_first + i) % n_all;
        if (memcmp(&x[i], &x_all[j], sizeof(double)) != 0 ||
            memcmp(&fv[i], &fv_all[j], sizeof(double)) != 0 ||
            memcmp(&fl[i], &fl_all[j], sizeof(double)) != 0)
            mismatches++;
    }
}

static int on_iteration(vtb_integrator *it, int iteration, void *user)
{
    (void)iteration;
    (void)user;
    compare_range(it);
    callback_checks++;
    return 0;
}

static vtb_integrator *train_on(int kind)
{
    struct case_spec c = paper_case();
    c.track_kind = kind;
    if (kind == VTB_TRACK_LONG) {
        c.track_length = 300.0;
        c.start = 120.0;
    } else {
        c.track_length = 150.0; /* room for two 25 m cars and 20 m each side */
    }
    vtb_integrator *it = case_train(&c, 2, NULL);
    return it;
}

/* Wheel chainages and loads of every wheel of the train. */
static void wheel_loads(vtb_integrator *it, int n_wheels, double *x, double *P)
{
    for (int k = 0; k < n_wheels; ++k) {
        MUST(vtb_integrator_get_wheel(it, k, VTB_W_CHAINAGE, &x[k]));
        MUST(vtb_integrator_get_wheel(it, k, VTB_W_VERTICAL_FORCE, &P[k]));
    }
}

static void check_read(int kind)
{
    const char *name = kind == VTB_TRACK_LONG ? "long track" : "ring";
    vtb_integrator *it = train_on(kind);
    int n_before = -1;
    MUST(vtb_integrator_support_count(it, &n_before));
    n_all = n_before;
    if (n_all > MAXS) exit(2);
    /* a range over the train: on the ring one that wraps round the end */
    range_n = 90;
    range_first = kind == VTB_TRACK_LONG ? 130 : n_all - 40;
    double x_before[MAXS];
    MUST(vtb_integrator_get_support_range(it, range_first, range_n, x_before, NULL, NULL));
    MUST(vtb_integrator_init(it));
    int n_after = -1;
    MUST(vtb_integrator_support_count(it, &n_after));
    check(n_before == n_after, "%s: support count before init %d = after %d", name, n_before,
          n_after);
    double x_after[MAXS];
    MUST(vtb_integrator_get_support_range(it, range_first, range_n, x_after, NULL, NULL));
    check(memcmp(x_before, x_after, (size_t)range_n * sizeof(double)) == 0,
          "%s: chainages of supports %d.. before init = after, bit for bit", name, range_first);

    /* statics: the supports carry the train.  Init loads the rail at the
     * wheels' nominal places, and VTB_W_CHAINAGE adds their static
     * longitudinal displacements (under 1 um, from the suspension's
     * pitch coupling): so the moments agree to sum P x 1 um. */
    int n_wheels = 8;
    double xw[8], P[8], sumP = 0.0;
    wheel_loads(it, n_wheels, xw, P);
    double xc = 0.0;
    MUST(vtb_integrator_get(it, VTB_Q_CHAINAGE, &xc));
    double x_ref = xc - 12.5; /* between the cars */
    double mP = 0.0;
    for (int k = 0; k < n_wheels; ++k) {
        sumP += P[k];
        mP += P[k] * (xw[k] - x_ref);
    }
    double Rv, Rl, Rm;
    MUST(vtb_integrator_get_support_resultant(it, 0, n_all, x_ref, &Rv, &Rl, &Rm));
    CHECK_NEAR(kind == VTB_TRACK_LONG ? "long track, static: sum of support forces = sum P"
                                      : "ring, static: sum of support forces = sum P",
               Rv, sumP, 1e-9);
    CHECK_ABS(kind == VTB_TRACK_LONG ? "long track, static: moment about the train's middle"
                                     : "ring, static: moment about the train's middle",
              Rm, mP, 1e-6 * sumP);
    CHECK_ABS(kind == VTB_TRACK_LONG ? "long track, static: no longitudinal force"
                                     : "ring, static: no longitudinal force",
              Rl, 0.0, 1e-6);

    /* between steps and inside the iteration callback */
    MUST(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, 7000.0));
    MUST(vtb_integrator_set_iteration_callback(it, on_iteration, NULL));
    mismatches = callback_checks = 0;
    double worst_sum = 0.0, worst_moment = 0.0;
    for (int s = 0; s < STEPS; ++s) {
        compare_range(it);
        /* the resultant of the range against the sums of what it read */
        double sv = 0.0, sl = 0.0, sm = 0.0, xr = x_all[range_first] + 3.0;
        for (int i = 0; i < range_n; ++i) {
            int j = (range_first + i) % n_all;
            sv += fv_all[j];
            sl += fl_all[j];
            sm += fv_all[j] * (x_all[j] - xr);
        }
        MUST(vtb_integrator_get_support_resultant(it, range_first, range_n, xr, &Rv, &Rl, &Rm));
        double scale = 1.0 + fabs(sv) + fabs(sl);
        worst_sum = fmax(worst_sum, fmax(fabs(Rv - sv), fabs(Rl - sl)) / scale);
        worst_moment = fmax(worst_moment, fabs(Rm - sm) / (scale * 60.0));
        MUST(vtb_integrator_step(it, 1));
    }
    char line[200];
    snprintf(line, sizeof line, "%s: range read = full copy, bit for bit (%d steps, %d in the "
             "iteration callback)", name, STEPS, callback_checks);
    CHECK_INT(line, mismatches, 0);
    check(callback_checks >= STEPS, "%s: the callback compared %d iterates", name,
          callback_checks);
    check(worst_sum < 1e-14 && worst_moment < 1e-14,
          "%s: resultant = sums of the range read to round-off (%.1e, moment %.1e)", name,
          worst_sum, worst_moment);
    vtb_integrator_free(it);
}

/* Motion of support s at step n: two structures, each its own shape. */
static double motion_of(int s, int n, int structure)
{
    double t = 1e-3 * (n + 1);
    return structure == 0 ? 1e-4 * sin(0.3 * s) * sin(20.0 * t)
                          : -2e-4 * cos(0.1 * s) * (1.0 - cos(15.0 * t));
}

static void check_update(void)
{
    enum { A0 = 150, AN = 40, B0 = 200, BN = 30 };
    vtb_integrator *merged = train_on(VTB_TRACK_LONG), *ranges = train_on(VTB_TRACK_LONG);
    MUST(vtb_integrator_init(merged));
    MUST(vtb_integrator_init(ranges));
    MUST(vtb_integrator_set_brake_torque(merged, VTB_ALL_WHEELS, 7000.0));
    MUST(vtb_integrator_set_brake_torque(ranges, VTB_ALL_WHEELS, 7000.0));
    int differ = 0;
    double za[AN], xa[AN], zb[BN], xb[BN], z[B0 + BN - A0], x[B0 + BN - A0];
    for (int n = 0; n < STEPS; ++n) {
        memset(z, 0, sizeof z);
        memset(x, 0, sizeof x);
        for (int i = 0; i < AN; ++i) {
            za[i] = z[i] = motion_of(A0 + i, n, 0);
            xa[i] = x[i] = 0.1 * za[i];
        }
        for (int i = 0; i < BN; ++i) {
            zb[i] = z[B0 - A0 + i] = motion_of(B0 + i, n, 1);
            xb[i] = x[B0 - A0 + i] = -0.2 * zb[i];
        }
        MUST(vtb_integrator_set_support_motion(merged, A0, B0 + BN - A0, z, NULL, x, NULL));
        MUST(vtb_integrator_update_support_motion(ranges, A0, AN, za, NULL, xa, NULL));
        MUST(vtb_integrator_update_support_motion(ranges, B0, BN, zb, NULL, xb, NULL));
        MUST(vtb_integrator_step(merged, 1));
        MUST(vtb_integrator_step(ranges, 1));
        double q1[VTB_NUM_DOF], q2[VTB_NUM_DOF];
        MUST(vtb_integrator_get_state(merged, q1, NULL, NULL));
        MUST(vtb_integrator_get_state(ranges, q2, NULL, NULL));
        double f1[AN + BN], f2[AN + BN];
        MUST(vtb_integrator_get_support_range(merged, A0, AN + BN, NULL, f1, NULL));
        MUST(vtb_integrator_get_support_range(ranges, A0, AN + BN, NULL, f2, NULL));
        if (memcmp(q1, q2, sizeof q1) != 0 || memcmp(f1, f2, sizeof f1) != 0) differ++;
    }
    double work1 = 0.0, work2 = 0.0;
    MUST(vtb_integrator_get(merged, VTB_Q_ENERGY_BASE_WORK, &work1));
    MUST(vtb_integrator_get(ranges, VTB_Q_ENERGY_BASE_WORK, &work2));
    CHECK_INT("two update ranges a step = one merged set_support_motion, bit for bit "
              "(steps that differ)",
              differ, 0);
    check(work1 != 0.0 && memcmp(&work1, &work2, sizeof work1) == 0,
          "the base did work (%.4g J), the same in both runs", work1);
    /* an update leaves the other range alone: move range A only now; the
     * motion of B stays what the last update gave it */
    double zero[AN] = {0};
    MUST(vtb_integrator_update_support_motion(ranges, A0, AN, zero, NULL, zero, NULL));
    MUST(vtb_integrator_set_support_motion(merged, B0, BN, zb, NULL, xb, NULL));
    MUST(vtb_integrator_step(merged, 1));
    MUST(vtb_integrator_step(ranges, 1));
    double q1[VTB_NUM_DOF], q2[VTB_NUM_DOF];
    MUST(vtb_integrator_get_state(merged, q1, NULL, NULL));
    MUST(vtb_integrator_get_state(ranges, q2, NULL, NULL));
    check(memcmp(q1, q2, sizeof q1) == 0,
          "updating range A leaves range B's motion as it was (bit for bit)");
    vtb_integrator_free(merged);
    vtb_integrator_free(ranges);
}

static void check_advance(void)
{
    struct case_spec c = paper_case();
    c.speed = 2.0; /* stops in about 1 s at 7 kN m */
    vtb_integrator *it = make_case(&c);
    int64_t taken = -1;
    MUST(vtb_integrator_advance(it, 100, &taken));
    CHECK_INT("advance(100) while running takes 100 steps", taken, 100);
    MUST(vtb_integrator_advance(it, 100000, &taken));
    double steps = get(it, VTB_Q_STEPS);
    check(get(it, VTB_Q_STOPPED) == 1.0 && taken > 0 && taken < 100000 &&
              (double)taken + 100.0 == steps,
          "advance to the stop takes fewer: %lld, ending at step %.0f", (long long)taken, steps);
    int s = vtb_integrator_advance(it, 10, &taken);
    check(s == VTB_OK && taken == 0, "advance on a stopped integrator: VTB_OK (%d), 0 steps (%lld)",
          s, (long long)taken);
    vtb_integrator_free(it);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    check_read(VTB_TRACK_CIRCULAR);
    check_read(VTB_TRACK_LONG);
    check_update();
    check_advance();
    return check_summary("test_bridge_range");
}
