/*
 * Benchmark: cost of a step of the coupled simulation against the cost of
 * one bare CHOLMOD solve of the same track's effective matrix.
 *
 * Runs the paper's case (185 km/h, 7 kN m, flat, dry, default 120 m ring)
 * to standstill and prints one JSON object.  Measures; asserts nothing.
 *   bench_step [--track circular|long] [--repeat N] [--cars N] [--steps N]
 *              [--elements N] [--bending 0|1] [--solves N]
 *   bench_step --train-sweep [--track circular|long] [--repeat N] [--steps N]
 *
 * What is compared with what (all CPU times, the best of the repeats):
 *   step_cpu_us          a step of the integrator;
 *   bare_solve_us        one cholmod_solve2 of the same track's effective
 *                        matrix, factored as CHOLMOD chooses (AMD, simplicial
 *                        LDL', the whole matrix): the reference issue 12
 *                        measured against, and step_over_solve's denominator;
 *   library_solve_us     the solve the integrator uses now (the same matrix in
 *                        the two-band ordering, vtb_spd_create_ordered), and
 *                        step_over_library_solve;
 *   breakdown_cpu_us     the library's kernels timed on the run's last state,
 *                        times the calls a step makes: the full track solve,
 *                        the history's mass product (as the step makes it:
 *                        with the support damping's term, vtb_fe_mass_product_add),
 *                        the incremental rail updates of the later passes,
 *                        and the rest (vehicle Newton and contact, the
 *                        Newmark update sweep that prepares the history).
 * --cars N brakes a train of N default cars (all at 7 kN m); on the ring,
 * for N > 1, the shortest ring of whole support spacings that holds the
 * train's wheel span plus 20 m each side (as vtbrake-run chooses it); on the
 * long track (720 m) the last car starts at 50 m.  --steps N times N steps
 * instead of a whole stop (the time a step does not depend on the speed
 * much).  --train-sweep measures 1, 2, 4, 8 and 16 cars, 20000 steps each
 * unless --steps says otherwise, one JSON line each.  --elements and
 * --bending set VTB_TRACK_ELEMENTS_PER_SPAN and VTB_TRACK_ELEMENT_BENDING
 * (library defaults otherwise).  --solves N times N bare solves (200000;
 * fewer under callgrind) and N/10 calls of each kernel of the breakdown.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "integrator_impl.h"
#include "sparse_solver.h"
#include "rail_fe.h"
#include "vtbrake.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the process: on a shared machine less disturbed by other
 * jobs than the wall clock */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Factor the effective matrix K + a0 M + a1 C exactly as the integrator
 * does (defaults: dt 2e-4, beta 1/4, gamma 1/2) and time bare solves. */
static double bare_solve_seconds(const vtb_track *t, int n_solves, int ordered, int *n_dof,
                                 size_t *nnz_l)
{
    struct vtb_fe fe;
    if (vtb_fe_build(t, &fe, NULL) != VTB_OK) return -1.0;
    const double dt = 2e-4, beta = 0.25, gamma = 0.5;
    const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt);
    size_t nnz = (size_t)fe.row_ptr[fe.n_dof];
    int *rows = malloc(nnz * sizeof(int));
    double *vals = malloc(nnz * sizeof(double));
    double *b = calloc((size_t)fe.n_dof, sizeof(double));
    double *x = calloc((size_t)fe.n_dof, sizeof(double));
    for (int r = 0; r < fe.n_dof; ++r)
        for (int q = fe.row_ptr[r]; q < fe.row_ptr[r + 1]; ++q) {
            rows[q] = r;
            vals[q] = fe.k[q] + a0 * fe.m[q] + (fe.col[q] == r ? a1 * fe.support_damping[r] : 0.0);
        }
    vtb_spd *s = NULL;
    double per = -1.0;
    int *perm = malloc((size_t)fe.n_dof * sizeof(int));
    vtb_fe_twisted_ordering(&fe, perm);
    int made = ordered ? vtb_spd_create_ordered((size_t)fe.n_dof, nnz, rows, fe.col, vals, perm,
                                                &s, NULL)
                       : vtb_spd_create((size_t)fe.n_dof, nnz, rows, fe.col, vals, &s, NULL);
    if (made == VTB_OK && ordered) vtb_spd_set_band_pair(s, vtb_fe_twisted_pair(&fe));
    free(perm);
    if (made == VTB_OK) {
        for (int i = 0; i < fe.n_dof; ++i) b[i] = (double)(i % 7) - 3.0;
        vtb_spd_solve(s, b, x); /* warm */
        for (int rep = 0; rep < 3; ++rep) { /* the best of three */
            double t0 = cpu_now();
            for (int k = 0; k < n_solves; ++k) {
                b[k % fe.n_dof] += 1e-3;
                vtb_spd_solve(s, b, x);
            }
            double t = (cpu_now() - t0) / n_solves;
            if (per < 0.0 || t < per) per = t;
        }
        *n_dof = fe.n_dof;
        *nnz_l = ordered ? vtb_spd_envelope_size(s) : vtb_spd_factor_nnz(s);
    }
    vtb_spd_free(s);
    free(rows);
    free(vals);
    free(b);
    free(x);
    vtb_fe_free(&fe);
    return per;
}

/* Where a step's time goes: the library's own kernels timed on the state
 * a run left (its track solve, the history's mass product, one
 * incremental rail update of the second and later passes), each times the
 * number of calls a step makes; the rest (the vehicles' Newton, contact
 * laws, the Newmark update sweep, bookkeeping) is the step's time
 * less these. */
struct breakdown {
    double solve, product, incremental;
};

static struct breakdown time_kernels(vtb_integrator *it, int n_calls)
{
    struct breakdown b = {0.0, 0.0, 0.0};
    if (!it->tp.has_track) return b;
    const int n = it->tp.fe.n_dof;
    double *x = calloc((size_t)n + 1, sizeof(double)), *y = calloc((size_t)n + 1, sizeof(double));
    double *add = calloc((size_t)n + 1, sizeof(double)), *y2 = calloc((size_t)n + 1, sizeof(double));
    if (x == NULL || y == NULL || add == NULL || y2 == NULL) {
        free(x);
        free(y);
        free(add);
        free(y2);
        return b;
    }
    for (int i = 0; i < n; ++i) x[i] = it->ts.rhs_hist[i];
    double t0 = cpu_now();
    for (int k = 0; k < n_calls; ++k) {
        x[k % n] += 1e-3;
        vtb_spd_solve(it->tp.solver, x, y);
    }
    b.solve = (cpu_now() - t0) / n_calls;
    /* the history's mass product as the step makes it: with the support
     * damping's term added and written twice (track_newmark.c), but for
     * free ends, which keep the CSR product */
    for (int i = 0; i < n; ++i) {
        x[i] = it->ts.u[i];
        add[i] = it->tp.fe.support_damping[i] * it->ts.ud[i];
    }
    const int fused = !it->tp.fe.free_ends;
    t0 = cpu_now();
    for (int k = 0; k < n_calls; ++k) {
        x[k % n] += 1e-9;
        if (fused) vtb_fe_mass_product_add(&it->tp.fe, x, add, y, y2);
        else vtb_fe_element_product(&it->tp.fe, 'm', x, y);
    }
    b.product = (cpu_now() - t0) / n_calls;
    /* the loads moved by the last step: a fair sample of what a pass moves */
    if (vtbi_point_loads_local(it)) {
        t0 = cpu_now();
        for (int k = 0; k < n_calls; ++k)
            for (int c = 0; c < it->n_cars; ++c)
                vtbi_update_track_incrementally(it, &it->car_steps[c]);
        b.incremental = (cpu_now() - t0) / n_calls;
    }
    free(x);
    free(y);
    free(add);
    free(y2);
    return b;
}

/* The shortest ring of whole support spacings holding a wheel span plus
 * 20 m of track each side (the library's check, docs/MODEL.md section 10). */
static double ring_for_train(double span, double spacing)
{
    double need = span + 40.0;
    double n = ceil(need / spacing);
    if ((n - 1.0) * spacing >= need) n -= 1.0;
    while (n * spacing < need) n += 1.0;
    return n * spacing;
}

/* Time `repeat` runs of a train of n_cars default cars at 7 kN m (a whole
 * stop if steps is 0, else `steps` steps), keep the best, and print one
 * JSON line with the bare track solve of the same track.  Returns 0 or 1. */
/* Track-bridge interaction (issue 24): the resistance law (0 linear,
 * 1 ballasted 2 mm 20/60 kN/m, 2 ballastless 0.5 mm 40/60 kN/m), the long
 * track's length (0: 720 m), and the codes' braking load moving with the
 * train (20 kN/m forward and 80 kN/m down over the 300 m behind the
 * leading car, ramped over 0.2 s). */
static int g_resistance = 0, g_braking_load = 0;
static double g_length = 0.0;
/* a rail temperature change (K) with the long track's ends free: cooled,
 * the supports near the ends slip at init and stay at their limits */
static double g_free_ends_dT = 0.0;

static int bench_case(int kind, int n_cars, int64_t steps_wanted, int repeat, double elements,
                      double bending, int n_solves)
{
    vtb_vehicle *v;
    vtb_track *t;
    vtb_contact *c;
    vtb_vehicle_create(&v);
    vtb_track_create(kind, &t);
    vtb_contact_create(&c);
    double lc, lt, car_length, spacing;
    vtb_vehicle_get(v, VTB_VEHICLE_LC, &lc);
    vtb_vehicle_get(v, VTB_VEHICLE_LT, &lt);
    vtb_vehicle_get(v, VTB_VEHICLE_LENGTH, &car_length);
    vtb_track_get(t, VTB_TRACK_SPACING, &spacing);
    const double train = (double)(n_cars - 1) * car_length;
    if (kind == VTB_TRACK_LONG) vtb_track_set(t, VTB_TRACK_LENGTH, g_length > 0.0 ? g_length : 720.0);
    if (g_resistance == 1) vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4);
    if (g_resistance == 2) vtb_track_set_resistance(t, VTB_RESISTANCE_BILINEAR, 5e-4, 4e4, 6e4);
    if (g_free_ends_dT != 0.0) {
        vtb_track_set(t, VTB_TRACK_FREE_ENDS, 1.0);
        vtb_track_set(t, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, g_free_ends_dT);
    }
    else if (n_cars > 1)
        vtb_track_set(t, VTB_TRACK_LENGTH, ring_for_train(2.0 * (lc + lt) + train, spacing));
    if ((elements > 0.0 && vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, elements) != VTB_OK) ||
        (bending >= 0.0 && vtb_track_set(t, VTB_TRACK_ELEMENT_BENDING, bending) != VTB_OK)) {
        fprintf(stderr, "track: %s\n", vtb_track_errmsg(t));
        vtb_vehicle_free(v);
        vtb_track_free(t);
        vtb_contact_free(c);
        return 1;
    }
    double per_span = 0.0, bend = 0.0, length = 0.0;
    vtb_track_get(t, VTB_TRACK_ELEMENTS_PER_SPAN, &per_span);
    vtb_track_get(t, VTB_TRACK_ELEMENT_BENDING, &bend);
    vtb_track_get(t, VTB_TRACK_LENGTH, &length);
    vtb_vehicle *cars[VTB_MAX_CARS];
    for (int k = 0; k < n_cars; ++k) cars[k] = v;

    double best = 1e30, best_cpu = 1e30, steps = 0, iters = 0, br = 0.0;
    struct breakdown kern = {0.0, 0.0, 0.0};
    int rc = 0;
    for (int r = 0; r < repeat && rc == 0; ++r) {
        vtb_integrator *it = NULL;
        if (n_cars == 1) vtb_integrator_create(v, t, c, &it);
        else vtb_integrator_create_train(n_cars, cars, NULL, t, c, &it);
        if (it == NULL) {
            fprintf(stderr, "cannot create the integrator\n");
            rc = 1;
            break;
        }
        if (n_cars > 1) vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, 50.0 + train);
        if (g_braking_load) {
            double x0 = kind == VTB_TRACK_LONG ? 350.0 + train : 50.0 + train;
            vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, x0);
            vtb_integrator_add_rail_load(it, x0 - 300.0, x0, 2e4, 8e4, 1, 0.2, NULL);
        }
        vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, 7000.0);
        if (vtb_integrator_init(it) != VTB_OK) {
            fprintf(stderr, "init: %s\n", vtb_integrator_errmsg(it));
            rc = 1;
        } else {
            double t0 = now(), c0 = cpu_now();
            int s = steps_wanted > 0 ? vtb_integrator_step(it, steps_wanted)
                                     : vtb_integrator_run_until_stop(it, 60.0);
            double el = now() - t0, el_cpu = cpu_now() - c0;
            if (s != VTB_OK) {
                fprintf(stderr, "run: %s\n", vtb_integrator_errmsg(it));
                rc = 1;
            }
            vtb_integrator_get(it, VTB_Q_STEPS, &steps);
            vtb_integrator_get(it, VTB_Q_MEAN_ITERATIONS, &iters);
            if (el < best) best = el;
            if (el_cpu < best_cpu) best_cpu = el_cpu;
            struct breakdown b = time_kernels(it, n_solves / 10 > 0 ? n_solves / 10 : 1);
            if (r == 0 || b.solve < kern.solve) kern.solve = b.solve;
            if (r == 0 || b.product < kern.product) kern.product = b.product;
            if (r == 0 || b.incremental < kern.incremental) kern.incremental = b.incremental;
            br = it->tp.has_track ? it->tp.track->p[VTB_TRACK_BR] : 0.0;
        }
        vtb_integrator_free(it);
    }
    if (rc == 0) {
        int n_dof = 0;
        size_t nnz_l = 0;
        double solve = bare_solve_seconds(t, n_solves, 0, &n_dof, &nnz_l);
        size_t envelope = 0;
        int n_dof2 = 0;
        double lib_solve = bare_solve_seconds(t, n_solves, 1, &n_dof2, &envelope);
        double per_step = best / steps;
        /* a step: one full track solve, the mass product (and a stiffness
         * one for stiffness-proportional rail damping), an incremental
         * update for each pass after the first (all of them on the ring;
         * near the ends of a long track a pass may solve again instead) */
        const double per_cpu = best_cpu / steps;
        const double b_solve = kern.solve, b_product = kern.product * (br != 0.0 ? 2.0 : 1.0),
                     b_inc = kern.incremental * (iters - 1.0);
        printf("{\"track\": \"%s\", \"cars\": %d, \"track_length_m\": %g, "
               "\"elements_per_span\": %.0f, \"element_bending\": %.0f, \"track_dof\": %d, "
               "\"factor_nnz\": %zu, \"envelope\": %zu, \"steps\": %.0f, "
               "\"mean_iterations\": %.4f, \"wall_s\": %.4f, \"steps_per_s\": %.0f, "
               "\"step_us\": %.3f, \"step_cpu_us\": %.3f, "
               "\"bare_solve_us\": %.3f, \"step_over_solve\": %.3f, "
               "\"library_solve_us\": %.3f, \"step_over_library_solve\": %.3f, "
               "\"breakdown_cpu_us\": {\"track_solve\": %.3f, \"history_product\": %.3f, "
               "\"incremental_updates\": %.3f, \"rest\": %.3f}}\n",
               kind == VTB_TRACK_LONG ? "long" : "circular", n_cars, length, per_span, bend,
               n_dof, nnz_l, envelope, steps, iters, best, steps / best, 1e6 * per_step,
               1e6 * per_cpu, 1e6 * solve, per_cpu / solve, 1e6 * lib_solve,
               per_cpu / lib_solve, 1e6 * b_solve, 1e6 * b_product, 1e6 * b_inc,
               1e6 * (per_cpu - b_solve - b_product - b_inc));
        fflush(stdout);
    }
    vtb_vehicle_free(v);
    vtb_track_free(t);
    vtb_contact_free(c);
    return rc;
}

static int usage(void)
{
    fprintf(stderr, "usage: bench_step [--track circular|long] [--repeat N] [--cars N] "
                    "[--steps N] [--elements N] [--bending 0|1] [--solves N] [--train-sweep]\n"
                    "       [--resistance linear|ballast|ballastless] [--length L] "
                    "[--braking-load] [--free-ends-dT K]\n");
    return 2;
}

int main(int argc, char **argv)
{
    int kind = VTB_TRACK_CIRCULAR, repeat = 3, n_cars = 1, sweep = 0, n_solves = 200000;
    long long steps = -1; /* -1: a whole stop, or 20000 in the sweep */
    double elements = 0.0, bending = -1.0; /* unset: the library's defaults */
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--track") == 0 && i + 1 < argc) {
            ++i;
            kind = strcmp(argv[i], "long") == 0 ? VTB_TRACK_LONG : VTB_TRACK_CIRCULAR;
        } else if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
            repeat = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--cars") == 0 && i + 1 < argc) {
            n_cars = atoi(argv[++i]);
            if (n_cars < 1 || n_cars > VTB_MAX_CARS) return usage();
        } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            steps = atoll(argv[++i]);
            if (steps < 1) return usage();
        } else if (strcmp(argv[i], "--elements") == 0 && i + 1 < argc) {
            elements = atof(argv[++i]);
        } else if (strcmp(argv[i], "--bending") == 0 && i + 1 < argc) {
            bending = atof(argv[++i]);
        } else if (strcmp(argv[i], "--solves") == 0 && i + 1 < argc) {
            n_solves = atoi(argv[++i]);
            if (n_solves < 1) return usage();
        } else if (strcmp(argv[i], "--resistance") == 0 && i + 1 < argc) {
            ++i;
            g_resistance = strcmp(argv[i], "ballast") == 0       ? 1
                           : strcmp(argv[i], "ballastless") == 0 ? 2
                                                                 : 0;
        } else if (strcmp(argv[i], "--length") == 0 && i + 1 < argc) {
            g_length = atof(argv[++i]);
        } else if (strcmp(argv[i], "--free-ends-dT") == 0 && i + 1 < argc) {
            g_free_ends_dT = atof(argv[++i]);
        } else if (strcmp(argv[i], "--braking-load") == 0) {
            g_braking_load = 1;
        } else if (strcmp(argv[i], "--train-sweep") == 0) {
            sweep = 1;
        } else {
            return usage();
        }
    }
    if (repeat < 1) return usage();
    if (!sweep) return bench_case(kind, n_cars, steps > 0 ? steps : 0, repeat, elements, bending, n_solves);
    static const int sizes[] = {1, 2, 4, 8, 16};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k)
        if (bench_case(kind, sizes[k], steps > 0 ? steps : 20000, repeat, elements, bending,
                       n_solves) != 0)
            return 1;
    return 0;
}
