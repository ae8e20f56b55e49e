/* Running resistance, the Davis law (issue 26; vtbrake.h VTB_VEHICLE_DAVIS_A
 * .. C, VTB_OPT_DAVIS_LEAD_C, vtb_track_add_tunnel; docs/resistance.md):
 *
 * 1. Coasting (no brake) on the flat from 200 km/h: the car body's speed
 *    follows the ODE M_eff dv/dt = -R(v) / 2 (the half vehicle's half of the
 *    car's R; M_eff = M + 4 Jw / Rw^2, the wheels' spin inertia counts) within
 *    0.2 %, on the rigid track and on the default ring.
 * 2. Holding 200 km/h on 20 per mille: the sum of the mean brake torques is
 *    (M g i - R(V) / 2) Rw within 1 % (an intermediate car: no lead term;
 *    one car with the whole train's nose and tail would need no brake).
 * 3. A tunnel multiplies the C v^2 term, only while the car body centre is
 *    inside it: the force each step is the formula to round-off.
 * 4. The energy account closes with resistance on (a braked stop), and the
 *    resistance work equals the integral of R v dt.
 * 5. A train of 3: each car's force and work, the lead car's extra term.
 * 6. Zero coefficients, a lead term of 0 and a tunnel leave a run bit for
 *    bit as without them.
 * 7. No creeping backwards: a large A brings the car to rest, not back. */
#include "case.h"

/* The ICE 3 fit of docs/resistance.md, per car, and the lead's extra C. */
#define DAVIS_A 924.5
#define DAVIS_B 6.487
#define DAVIS_C 0.6525
#define LEAD_C 3.479

static double half_R(double v, double A, double B, double C)
{
    double s = fabs(v);
    return 0.5 * (A + B * s + C * s * s);
}

static void set_davis(vtb_vehicle *v, double A, double B, double C)
{
    MUST(vtb_vehicle_set(v, VTB_VEHICLE_DAVIS_A, A));
    MUST(vtb_vehicle_set(v, VTB_VEHICLE_DAVIS_B, B));
    MUST(vtb_vehicle_set(v, VTB_VEHICLE_DAVIS_C, C));
}

/* Coasting at 200 km/h without brakes on a track of `kind`: the case in
 * *c and its parts, the vehicle with the Davis law of the top. */
static struct case_parts coasting_parts(struct case_spec *c, int kind)
{
    *c = paper_case();
    c->speed = 200.0 / 3.6;
    c->torque = 0.0;
    c->track_kind = kind;
    struct case_parts p = case_parts(c);
    set_davis(p.v, DAVIS_A, DAVIS_B, DAVIS_C);
    return p;
}

static double car_q(const vtb_integrator *it, int car, int key)
{
    double v = NAN;
    MUST(vtb_integrator_get_car(it, car, key, &v));
    return v;
}

/* RK4 of M_eff dv/dt = -R(v)/2 over dt_total in n steps. */
static double ode_speed(double v, double t, double M_eff, double A, double B, double C)
{
    const int n = 20000;
    const double h = t / n;
    for (int i = 0; i < n; ++i) {
        double k1 = -half_R(v, A, B, C) / M_eff;
        double k2 = -half_R(v + 0.5 * h * k1, A, B, C) / M_eff;
        double k3 = -half_R(v + 0.5 * h * k2, A, B, C) / M_eff;
        double k4 = -half_R(v + h * k3, A, B, C) / M_eff;
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return v;
}

static void coasting(int kind, const char *label)
{
    struct case_spec c;
    struct case_parts p = coasting_parts(&c, kind);
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_DAVIS_LEAD_C, LEAD_C));
    MUST(vtb_integrator_init(it));
    double M, Jw, Rw;
    vehicle_constants(&M, &Jw, &Rw);
    const double M_eff = M + 4.0 * Jw / (Rw * Rw), Ctot = DAVIS_C + LEAD_C;
    double worst = 0.0, dv_sim = 0.0, dv_ode = 0.0;
    for (int j = 1; j <= 6; ++j) {
        MUST(vtb_integrator_step(it, 25000)); /* 5 s */
        double t = get(it, VTB_Q_TIME), v = get(it, VTB_Q_SPEED);
        double ve = ode_speed(c.speed, t, M_eff, DAVIS_A, DAVIS_B, Ctot);
        worst = fmax(worst, fabs(v - ve) / ve);
        dv_sim = c.speed - v;
        dv_ode = c.speed - ve;
        if (j % 2 == 0)
            printf("     %s: t = %4.1f s: v = %.5f m/s, ODE %.5f m/s (%.2e)\n", label, t, v, ve,
                   (v - ve) / ve);
    }
    char name[200];
    snprintf(name, sizeof name, "coasting from 200 km/h, %s: v(t) = the ODE M_eff dv/dt = -R/2",
             label);
    CHECK_ABS(name, worst, 0.0, 2e-3);
    snprintf(name, sizeof name, "... %s: the speed lost in 30 s = the ODE's", label);
    CHECK_RATIO(name, dv_sim, dv_ode, 2e-2);
    snprintf(name, sizeof name, "... %s: energy residual / resistance work", label);
    CHECK_ABS(name, get(it, VTB_Q_ENERGY_RESIDUAL) / get(it, VTB_Q_ENERGY_RESISTANCE_WORK), 0.0,
              1e-4);
    vtb_integrator_free(it);
}

static void holding(void)
{
    const double V = 200.0 / 3.6;
    struct case_spec c = paper_case();
    c.speed = V;
    c.gradient = 20.0;
    c.torque = 0.0;
    struct case_parts p = case_parts(&c);
    set_davis(p.v, DAVIS_A, DAVIS_B, DAVIS_C);
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_brake(it, VTB_BRAKE_HOLD_SPEED, V));
    MUST(vtb_integrator_init(it));
    double x0 = get(it, VTB_Q_CHAINAGE);
    while (get(it, VTB_Q_CHAINAGE) - x0 < 3000.0) MUST(vtb_integrator_step(it, 1000));
    double M, Jw, Rw;
    vehicle_constants(&M, &Jw, &Rw);
    double sum_t = 0.0;
    for (int k = 0; k < 4; ++k) {
        double t;
        MUST(vtb_integrator_get_wheel_brake(it, k, VTB_WB_MEAN_TORQUE, &t));
        sum_t += t;
    }
    const double R = half_R(V, DAVIS_A, DAVIS_B, DAVIS_C);
    const double want = (M * 9.81 * 0.020 - R) * Rw;
    printf("     hold 200 km/h on 20 per mille, 3 km: sum of mean torques %.2f N m, "
           "(M g i - R) Rw = %.2f N m (M g i = %.1f N, R = %.1f N)\n",
           sum_t, want, M * 9.81 * 0.020, R);
    CHECK_RATIO("holding 200 km/h on 20 per mille: sum of mean torques = (M g i - R(V)) Rw",
                sum_t, want, 0.01);
    double ff;
    MUST(vtb_integrator_get_car_brake(it, 0, VTB_CB_HOLD_FEEDFORWARD, &ff));
    CHECK_RATIO("... the feed-forward is (M g i - R) Rw / 4 at the held speed", ff, want / 4.0,
                1e-3);
    CHECK_ABS("... the speed is held, km/h", 3.6 * (get(it, VTB_Q_SPEED) - V), 0.0, 0.1);
    vtb_integrator_free(it);
}

static void tunnel(void)
{
    struct case_spec c;
    struct case_parts p = coasting_parts(&c, VTB_TRACK_RIGID);
    const double xb = 150.0, xe = 400.0, f = 1.8;
    int idx = -1;
    MUST(vtb_track_add_tunnel(p.t, xb, xe, f, &idx));
    CHECK_INT("the first tunnel's index", idx, 0);
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_DAVIS_LEAD_C, LEAD_C));
    MUST(vtb_integrator_init(it));
    double worst_in = 0.0, worst_out = 0.0;
    int n_in = 0, n_out = 0;
    while (get(it, VTB_Q_CHAINAGE) < 600.0) {
        double v0 = get(it, VTB_Q_SPEED), x0 = get(it, VTB_Q_CHAINAGE);
        MUST(vtb_integrator_step(it, 1));
        int inside = x0 >= xb && x0 < xe;
        double want = half_R(v0, DAVIS_A, DAVIS_B, (DAVIS_C + LEAD_C) * (inside ? f : 1.0));
        double got = car_q(it, 0, VTB_C_RESISTANCE_FORCE);
        double e = fabs(got - want) / want;
        if (inside) {
            n_in++;
            worst_in = fmax(worst_in, e);
        } else {
            n_out++;
            worst_out = fmax(worst_out, e);
        }
    }
    printf("     tunnel [%g, %g) m, factor %g: %d steps inside, %d outside\n", xb, xe, f, n_in,
           n_out);
    CHECK_TRUE("the run passed through the tunnel and beyond", n_in > 1000 && n_out > 1000);
    CHECK_ABS("inside the tunnel: R = (A + B v + f C v^2)/2 each step", worst_in, 0.0, 1e-12);
    CHECK_ABS("outside: R = (A + B v + C v^2)/2 each step (factor 1)", worst_out, 0.0, 1e-12);
    vtb_integrator_free(it);
}

static void energy_of_a_stop(void)
{
    struct case_spec c = paper_case();
    struct case_parts p = case_parts(&c);
    set_davis(p.v, DAVIS_A, DAVIS_B, DAVIS_C);
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_DAVIS_LEAD_C, LEAD_C));
    MUST(vtb_integrator_init(it));
    double w = 0.0, v_old = get(it, VTB_Q_SPEED), x_old = get(it, VTB_Q_CHAINAGE);
    double R_old = half_R(v_old, DAVIS_A, DAVIS_B, DAVIS_C + LEAD_C);
    while (get(it, VTB_Q_STOPPED) == 0.0 && get(it, VTB_Q_TIME) < 40.0) {
        MUST(vtb_integrator_step(it, 1));
        double v = get(it, VTB_Q_SPEED), x = get(it, VTB_Q_CHAINAGE);
        double R = half_R(v, DAVIS_A, DAVIS_B, DAVIS_C + LEAD_C);
        w += 0.5 * (R_old + R) * (x - x_old);
        R_old = R;
        x_old = x;
    }
    const double wr = get(it, VTB_Q_ENERGY_RESISTANCE_WORK), wb = get(it, VTB_Q_ENERGY_BRAKE_WORK);
    const double res = get(it, VTB_Q_ENERGY_RESIDUAL), e0 = get(it, VTB_Q_ENERGY_INITIAL_KINETIC);
    printf("     paper stop with resistance: %.2f m, %.3f s; brake work %.6g J, resistance work "
           "%.6g J (%.2f %% of the initial kinetic energy, %.6g J), residual %.3g J\n",
           get(it, VTB_Q_BRAKING_DISTANCE), get(it, VTB_Q_BRAKING_TIME), wb, wr, 100.0 * wr / e0,
           e0, res);
    CHECK_TRUE("the paper's stop with resistance stops", get(it, VTB_Q_STOPPED) == 1.0);
    CHECK_ABS("... energy residual / initial kinetic energy", res / e0, 0.0, 1e-6);
    CHECK_RATIO("... resistance work = integral of R v dt (the test's own trapezoid)", wr, w,
                1e-4);
    CHECK_RATIO("... the car's VTB_C_RESISTANCE_ENERGY is the total", car_q(it, 0,
                VTB_C_RESISTANCE_ENERGY), wr, 1e-15);
    vtb_integrator_free(it);
}

static void train_of_three(void)
{
    struct case_spec c;
    struct case_parts p = coasting_parts(&c, VTB_TRACK_RIGID);
    vtb_integrator *it = case_train_parts(&c, 3, NULL, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_DAVIS_LEAD_C, LEAD_C));
    MUST(vtb_integrator_init(it));
    double v_before[3];
    for (int k = 0; k < 3; ++k) v_before[k] = car_q(it, k, VTB_C_SPEED);
    for (int s = 0; s < 25000; ++s) {
        for (int k = 0; k < 3; ++k) v_before[k] = car_q(it, k, VTB_C_SPEED);
        MUST(vtb_integrator_step(it, 1));
    }
    double sum = 0.0, worst = 0.0;
    for (int k = 0; k < 3; ++k) {
        double want = half_R(v_before[k], DAVIS_A, DAVIS_B, DAVIS_C + (k == 0 ? LEAD_C : 0.0));
        worst = fmax(worst, fabs(car_q(it, k, VTB_C_RESISTANCE_FORCE) - want) / want);
        sum += car_q(it, k, VTB_C_RESISTANCE_ENERGY);
        printf("     car %d: resistance %.2f N, its work %.6g J\n", k + 1,
               car_q(it, k, VTB_C_RESISTANCE_FORCE), car_q(it, k, VTB_C_RESISTANCE_ENERGY));
    }
    CHECK_ABS("3 cars coasting: each car's force is its own law (lead term on car 1 only)", worst,
              0.0, 1e-12);
    CHECK_RATIO("... the cars' works add up to VTB_Q_ENERGY_RESISTANCE_WORK", sum,
                get(it, VTB_Q_ENERGY_RESISTANCE_WORK), 1e-12);
    CHECK_TRUE("... the lead car's work exceeds the second's",
               car_q(it, 0, VTB_C_RESISTANCE_ENERGY) > 1.5 * car_q(it, 1, VTB_C_RESISTANCE_ENERGY));
    CHECK_ABS("... energy residual / resistance work",
              get(it, VTB_Q_ENERGY_RESIDUAL) / get(it, VTB_Q_ENERGY_RESISTANCE_WORK), 0.0, 1e-4);
    vtb_integrator_free(it);
}

static void off_is_bit_identical(void)
{
    struct case_spec c = paper_case();
    vtb_integrator *ref = make_case(&c);
    struct case_parts p = case_parts(&c);
    set_davis(p.v, 0.0, 0.0, 0.0);
    MUST(vtb_track_add_tunnel(p.t, 0.0, 1e6, 3.0, NULL));
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_DAVIS_LEAD_C, 0.0));
    MUST(vtb_integrator_init(it));
    int same = 1;
    for (int s = 0; s < 40 && same; ++s) {
        MUST(vtb_integrator_step(ref, 2500));
        MUST(vtb_integrator_step(it, 2500));
        for (int k = 0; k < CASE_NQ_ALL; ++k) {
            double a, b;
            int sa = vtb_integrator_get(ref, k, &a), sb = vtb_integrator_get(it, k, &b);
            if (sa != sb || (sa == VTB_OK && memcmp(&a, &b, sizeof a) != 0)) same = 0;
        }
    }
    CHECK_TRUE("zero coefficients, lead 0 and a tunnel: every quantity bit for bit", same);
    CHECK_ABS("... and no resistance work", get(it, VTB_Q_ENERGY_RESISTANCE_WORK), 0.0, 0.0);
    vtb_integrator_free(ref);
    vtb_integrator_free(it);
}

static void no_creeping_back(void)
{
    struct case_spec c = paper_case();
    c.speed = 2.0;
    c.torque = 0.0;
    c.track_kind = VTB_TRACK_RIGID;
    struct case_parts p = case_parts(&c);
    set_davis(p.v, 2e4, 0.0, 0.0); /* 10 kN on the half car: 0.38 m/s^2 */
    vtb_integrator *it = case_integrator(&c, p);
    MUST(vtb_integrator_set_option(it, VTB_OPT_STOP_SPEED, 1e-12));
    MUST(vtb_integrator_init(it));
    double vmin = INFINITY;
    for (int s = 0; s < 50000; ++s) { /* 10 s: at rest after about 5 */
        MUST(vtb_integrator_step(it, 1));
        vmin = fmin(vmin, get(it, VTB_Q_SPEED));
        if (get(it, VTB_Q_STOPPED) != 0.0) break;
    }
    printf("     2 m/s with A = 20 kN: lowest car body speed %.3g m/s, at rest at %.3f s\n", vmin,
           get(it, VTB_Q_TIME));
    CHECK_TRUE("a large A brings the car body to rest", get(it, VTB_Q_STOPPED) == 1.0);
    /* what is left is the car body's own swing on its suspension as it
     * comes to rest (micrometres a second), not a drift backwards */
    CHECK_TRUE("... without driving it backwards (speed >= -1e-5 m/s)", vmin >= -1e-5);
    vtb_integrator_free(it);
}

int main(int argc, char **argv)
{
    check_args(argc, argv);
    coasting(VTB_TRACK_RIGID, "rigid track");
    coasting(VTB_TRACK_CIRCULAR, "ring");
    holding();
    tunnel();
    energy_of_a_stop();
    train_of_three();
    off_is_bit_identical();
    no_creeping_back();
    return check_summary("test_resistance");
}
