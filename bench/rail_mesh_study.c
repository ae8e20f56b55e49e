/*
 * rail_mesh_study: the mesh-convergence study of docs/rail-mesh.md.
 * Measures; asserts nothing.  Prints markdown tables.
 *
 *   rail_mesh_study [static|smooth|irregular|longitudinal|fig14|all]...
 *                   [--tolerance N] [--dt s] [--speed-kmh v] [--elements 1,2,...]
 * (--speed-kmh: the coasting studies; --elements: only those meshes in the
 * dynamic studies)
 *
 * Meshes: n Euler elements per support span (VTB_TRACK_ELEMENTS_PER_SPAN)
 * with and without the loaded element's own bending under the wheel
 * (VTB_TRACK_ELEMENT_BENDING); the converged reference is 24 elements a
 * span.  The paper's vehicle, dry rail, Polach contact, the 120 m ring:
 *  static        rail deflection under wheel 1 standing at 13 places
 *                across a span (the other wheels where they fall);
 *  smooth        185 km/h, no brake, smooth rail: the wheel load's
 *                harmonics at the sleeper-passing frequency v / spacing,
 *                least-squares fitted over 0.5-1.5 s against the wheel's
 *                position in the span;
 *  irregular     the same on study 6's irregular line (German
 *                low-interference 1-80 m + short wave 0.1-1 m, seed 1),
 *                plus the band RMS around the sleeper-passing lines;
 *  longitudinal  study 6's smooth stop (5 per mille, 7 kN m), 0-8 s: peak
 *                rail longitudinal acceleration at monitor points 100 m
 *                (inside a span) and 99.6 m (a support), raw and low-passed
 *                at 500 Hz;
 *  fig14         study 7: the irregular stop, wheel 1's vertical force
 *                over 2-12 s, band RMS below 30, 30-50, above 50 Hz,
 *                flexible against rigid track.
 */
#define _POSIX_C_SOURCE 200809L
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dense_solve.h"
#include "vtbrake.h"

#define SPACING 0.6
#define V0 (185.0 / 3.6)
#define PI 3.14159265358979323846

struct mesh {
    int n, bending;
};

static const struct mesh meshes[] = {{1, 0}, {1, 1}, {2, 0}, {2, 1}, {4, 0},
                                     {4, 1}, {8, 0}, {8, 1}, {24, 0}};
#define N_MESH (int)(sizeof meshes / sizeof meshes[0])

static double tolerance = 0.0; /* N; 0: the library's default */
static double speed_kmh = 185.0;
static double time_step = 0.0; /* s; 0: the library's default */
static const char *only = NULL;  /* comma-separated list of n to run, NULL: all */

static int selected(int mi)
{
    if (only == NULL) return 1;
    const char *p = only;
    while (*p) {
        char *end;
        long n = strtol(p, &end, 10);
        if (end == p) return 0;
        if (n == meshes[mi].n) return 1;
        p = *end == ',' ? end + 1 : end;
    }
    return 0;
}

static void must(int s, const char *what)
{
    if (s != VTB_OK) {
        fprintf(stderr, "%s: %s\n", what, vtb_strerror(s));
        exit(1);
    }
}

static const char *mesh_name(struct mesh m)
{
    static char buf[8][32];
    static int k = 0;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%d%s", m.n, m.bending ? " + bending" : "");
    return buf[k];
}

/* study 6's irregular line: German low-interference over 1-80 m (seed 1)
 * plus short wave over 0.1-1 m (seed 2), 1 cm samples */
static void irregular_line(vtb_track *t)
{
    const double dx = 0.01, x0 = -40.0, length = 1200.0;
    size_t n = (size_t)ceil(length / dx) + 1;
    double *x = malloc(n * sizeof *x), *r = malloc(n * sizeof *r), *s = malloc(n * sizeof *s);
    must(vtb_irregularity_generate(VTB_SPECTRUM_GERMAN_LOW, 1.0, 80.0, x0, dx, n, 1, r), "irr");
    must(vtb_irregularity_generate(VTB_SPECTRUM_SHORT_WAVE, 0.1, 1.0, x0, dx, n, 2, s), "irr");
    for (size_t i = 0; i < n; ++i) {
        x[i] = x0 + dx * (double)i;
        r[i] += s[i];
    }
    must(vtb_track_set_irregularity(t, n, x, r), "set irregularity");
    free(x);
    free(r);
    free(s);
}

struct setup {
    struct mesh m;
    int rigid, irregular;
    double torque, gradient, speed, start;
    int n_monitor;
    double monitor[2];
};

static vtb_integrator *build(const struct setup *su)
{
    vtb_vehicle *v;
    vtb_track *t;
    vtb_contact *c;
    vtb_integrator *it;
    must(vtb_vehicle_create(&v), "vehicle");
    must(vtb_track_create(su->rigid ? VTB_TRACK_RIGID : VTB_TRACK_CIRCULAR, &t), "track");
    must(vtb_contact_create(&c), "contact");
    must(vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, su->m.n), "elements per span");
    must(vtb_track_set(t, VTB_TRACK_ELEMENT_BENDING, su->m.bending), "element bending");
    double x0 = 0.0;
    must(vtb_track_set_gradient(t, 1, &x0, &su->gradient), "gradient");
    if (su->irregular) irregular_line(t);
    for (int k = 0; k < su->n_monitor; ++k) must(vtb_track_add_monitor(t, su->monitor[k], NULL), "monitor");
    must(vtb_integrator_create(v, t, c, &it), "integrator");
    must(vtb_integrator_set_option(it, VTB_OPT_SPEED, su->speed), "speed");
    if (time_step > 0.0) must(vtb_integrator_set_option(it, VTB_OPT_DT, time_step), "dt");
    if (tolerance > 0.0) must(vtb_integrator_set_option(it, VTB_OPT_TOLERANCE, tolerance), "tol");
    must(vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, su->start), "start");
    must(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, su->torque), "torque");
    must(vtb_integrator_init(it), "init");
    vtb_vehicle_free(v);
    vtb_track_free(t);
    vtb_contact_free(c);
    return it;
}

static double wheel(const vtb_integrator *it, int w, int key)
{
    double v;
    must(vtb_integrator_get_wheel(it, w, key, &v), "wheel quantity");
    return v;
}

/* ---- signal processing -------------------------------------------------- */

static void fft(double complex *a, size_t n, int inverse)
{
    for (size_t i = 1, j = 0; i < n; ++i) {
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double complex t = a[i];
            a[i] = a[j];
            a[j] = t;
        }
    }
    for (size_t len = 2; len <= n; len <<= 1) {
        double ang = 2.0 * PI / (double)len * (inverse ? 1.0 : -1.0);
        double complex wl = cexp(I * ang);
        for (size_t i = 0; i < n; i += len) {
            double complex w = 1.0;
            for (size_t j = 0; j < len / 2; ++j) {
                double complex u = a[i + j], v = a[i + j + len / 2] * w;
                a[i + j] = u + v;
                a[i + j + len / 2] = u - v;
                w *= wl;
            }
        }
    }
    if (inverse)
        for (size_t i = 0; i < n; ++i) a[i] /= (double)n;
}

/* remove the least-squares line */
static void detrend(double *y, size_t n)
{
    double st = 0, sy = 0, stt = 0, sty = 0;
    for (size_t i = 0; i < n; ++i) {
        double t = (double)i;
        st += t, sy += y[i], stt += t * t, sty += t * y[i];
    }
    double b = (n * sty - st * sy) / (n * stt - st * st), a = (sy - b * st) / n;
    for (size_t i = 0; i < n; ++i) y[i] -= a + b * (double)i;
}

/* RMS of y's content in [lo, hi) Hz (Parseval on the zero-padded FFT's
 * bins, the window's own length as the record) */
static void band_rms(const double *y, size_t n, double dt, const double *edges, int nb,
                     double *rms)
{
    size_t m = 1;
    while (m < n) m <<= 1;
    double complex *a = calloc(m, sizeof *a);
    for (size_t i = 0; i < n; ++i) a[i] = y[i];
    fft(a, m, 0);
    for (int b = 0; b < nb; ++b) {
        double lo = edges[2 * b], hi = edges[2 * b + 1], s = 0.0;
        for (size_t k = 1; k < m / 2; ++k) {
            double f = (double)k / (m * dt);
            if (f >= lo && f < hi) s += 2.0 * creal(a[k] * conj(a[k]));
        }
        rms[b] = sqrt(s / ((double)m * (double)n));
    }
    free(a);
}

/* peak |y| after a zero-phase brick-wall low-pass at fc (fc <= 0: raw) */
static double peak_lowpassed(const double *y, size_t n, double dt, double fc)
{
    double peak = 0.0;
    if (fc <= 0.0) {
        for (size_t i = 0; i < n; ++i) peak = fmax(peak, fabs(y[i]));
        return peak;
    }
    size_t m = 1;
    while (m < 2 * n) m <<= 1;
    double complex *a = calloc(m, sizeof *a);
    for (size_t i = 0; i < n; ++i) a[i] = y[i];
    fft(a, m, 0);
    for (size_t k = 0; k < m; ++k) {
        size_t kk = k <= m / 2 ? k : m - k;
        if ((double)kk / (m * dt) > fc) a[k] = 0.0;
    }
    fft(a, m, 1);
    for (size_t i = 0; i < n; ++i) peak = fmax(peak, fabs(creal(a[i])));
    free(a);
    return peak;
}

/* Least-squares fit y = c0 + c1 t + sum_h (a_h cos(h th) + b_h sin(h th)),
 * th = 2 pi (position in span); amplitude and phase (deg, 0: the maximum
 * over a support, 180: at mid-span) of harmonics 1..3. */
#define NH 3
static void harmonics(const double *y, const double *t, const double *th, size_t n, double *amp,
                      double *phase)
{
    enum { NP = 2 + 2 * NH };
    double A[NP * NP] = {0}, b[NP] = {0};
    for (size_t i = 0; i < n; ++i) {
        double f[NP];
        f[0] = 1.0;
        f[1] = t[i] - t[0];
        for (int h = 1; h <= NH; ++h) {
            f[2 * h] = cos(h * th[i]);
            f[2 * h + 1] = sin(h * th[i]);
        }
        for (int p = 0; p < NP; ++p) {
            b[p] += f[p] * y[i];
            for (int q = 0; q < NP; ++q) A[p * NP + q] += f[p] * f[q];
        }
    }
    /* b becomes the fit's coefficients (NaNs if the fit is singular) */
    if (vtbt_dense_solve(NP, A, b) != 0)
        for (int p = 0; p < NP; ++p) b[p] = NAN;
    const double *x = b;
    for (int h = 1; h <= NH; ++h) {
        amp[h - 1] = hypot(x[2 * h], x[2 * h + 1]);
        double ph = atan2(x[2 * h + 1], x[2 * h]) * 180.0 / PI;
        phase[h - 1] = ph < 0 ? ph + 360.0 : ph;
    }
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- studies ------------------------------------------------------------ */

static void study_static(void)
{
    enum { NPOS = 13 };
    double w[N_MESH][NPOS];
    /* wheel 1 sits lc + lt = 10 m ahead of the body centre */
    const double span0 = 100 * SPACING;
    for (int mi = 0; mi < N_MESH; ++mi)
        for (int p = 0; p < NPOS; ++p) {
            struct setup su = {meshes[mi], 0, 0, 0.0, 0.0, V0, 0.0, 0, {0}};
            su.start = span0 + SPACING * p / (NPOS - 1) - 10.0;
            vtb_integrator *it = build(&su);
            w[mi][p] = -wheel(it, 0, VTB_W_RAIL_VERTICAL);
            vtb_integrator_free(it);
        }
    const int ref = N_MESH - 1;
    printf("\n### Static rail deflection under wheel 1 (mm), vehicle standing\n\n");
    printf("| wheel 1 in the span (x/l) |");
    for (int mi = 0; mi < N_MESH; ++mi) printf(" %s |", mesh_name(meshes[mi]));
    printf("\n|---|");
    for (int mi = 0; mi < N_MESH; ++mi) printf("---|");
    printf("\n");
    for (int p = 0; p < NPOS; ++p) {
        printf("| %.4f |", (double)p / (NPOS - 1));
        for (int mi = 0; mi < N_MESH; ++mi) printf(" %.5f |", 1e3 * w[mi][p]);
        printf("\n");
    }
    printf("| worst difference from 24 elements (%%) |");
    for (int mi = 0; mi < N_MESH; ++mi) {
        double worst = 0.0;
        for (int p = 0; p < NPOS; ++p) {
            double d = 100.0 * (w[mi][p] - w[ref][p]) / w[ref][p];
            if (fabs(d) > fabs(worst)) worst = d;
        }
        printf(" %+.3f |", worst);
    }
    printf("\n| mid-span minus over a support (mm) |");
    for (int mi = 0; mi < N_MESH; ++mi) printf(" %+.5f |", 1e3 * (w[mi][NPOS / 2] - w[mi][0]));
    printf("\n");
}

/* wheel 1's P over time, its position in the span and speed; a monitor's
 * longitudinal acceleration */
struct record {
    size_t n;
    double *t, *P, *th, *x, *acc[2];
    double mean_iterations;
};

static void record_free(struct record *r)
{
    free(r->t);
    free(r->P);
    free(r->th);
    free(r->x);
    free(r->acc[0]);
    free(r->acc[1]);
}

static double run(const struct setup *su, double t_end, struct record *r, double *step_us)
{
    vtb_integrator *it = build(su);
    double dt;
    must(vtb_integrator_get_option(it, VTB_OPT_DT, &dt), "dt");
    size_t n = (size_t)llround(t_end / dt);
    memset(r, 0, sizeof *r);
    r->t = malloc(n * sizeof(double));
    r->P = malloc(n * sizeof(double));
    r->th = malloc(n * sizeof(double));
    r->x = malloc(n * sizeof(double));
    for (int k = 0; k < su->n_monitor; ++k) r->acc[k] = malloc(n * sizeof(double));
    double t0 = now();
    size_t i;
    for (i = 0; i < n; ++i) {
        must(vtb_integrator_step(it, 1), "step");
        double st;
        vtb_integrator_get(it, VTB_Q_STOPPED, &st);
        if (st != 0.0) break;
        vtb_integrator_get(it, VTB_Q_TIME, &r->t[i]);
        r->P[i] = wheel(it, 0, VTB_W_VERTICAL_FORCE);
        double x = wheel(it, 0, VTB_W_CHAINAGE);
        r->x[i] = x;
        r->th[i] = 2.0 * PI * (x / SPACING - floor(x / SPACING));
        for (int k = 0; k < su->n_monitor; ++k)
            must(vtb_integrator_get_monitor(it, k, VTB_M_LONGITUDINAL_ACCELERATION, &r->acc[k][i]),
                 "monitor");
    }
    double el = now() - t0;
    r->n = i;
    if (step_us) *step_us = 1e6 * el / (double)i;
    double res, ke;
    vtb_integrator_get(it, VTB_Q_MEAN_ITERATIONS, &r->mean_iterations);
    vtb_integrator_get(it, VTB_Q_ENERGY_RESIDUAL, &res);
    vtb_integrator_get(it, VTB_Q_ENERGY_INITIAL_KINETIC, &ke);
    vtb_integrator_free(it);
    return res / ke;
}

static size_t index_at(const struct record *r, double t)
{
    size_t i = 0;
    while (i < r->n && r->t[i] < t) ++i;
    return i;
}

static void study_constant_speed(int irregular)
{
    const double v = speed_kmh / 3.6;
    printf("\n### Wheel 1's load at the sleeper-passing frequency, %.0f km/h, no brake, %s rail\n\n",
           speed_kmh, irregular ? "irregular (study 6's line)" : "smooth");
    printf("f = v / spacing = %.2f Hz; fit over 0.5-1.5 s; phase 0 = largest over a support, "
           "180 = at mid-span\n\n",
           v / SPACING);
    printf("| elements a span | 1st harmonic (N) | phase (deg) | 2nd (N) | phase | 3rd (N) | phase "
           "| band RMS %.0f-%.0f Hz (N) | max P (kN) | min P (kN) | mean iterations | step (us) |\n",
           0.95 * v / SPACING, 1.05 * v / SPACING);
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int mi = 0; mi < N_MESH; ++mi) {
        if (!selected(mi)) continue;
        struct setup su = {meshes[mi], 0, irregular, 0.0, 0.0, v, 0.0, 0, {0}};
        struct record r;
        double us;
        run(&su, 1.5, &r, &us);
        size_t i0 = index_at(&r, 0.5);
        double amp[NH], ph[NH];
        harmonics(r.P + i0, r.t + i0, r.th + i0, r.n - i0, amp, ph);
        double pmax = 0, pmin = 1e30;
        for (size_t i = i0; i < r.n; ++i) pmax = fmax(pmax, r.P[i]), pmin = fmin(pmin, r.P[i]);
        double *y = malloc((r.n - i0) * sizeof *y);
        memcpy(y, r.P + i0, (r.n - i0) * sizeof *y);
        detrend(y, r.n - i0);
        double edges[2] = {0.95 * v / SPACING, 1.05 * v / SPACING}, rms;
        band_rms(y, r.n - i0, r.t[1] - r.t[0], edges, 1, &rms);
        free(y);
        printf("| %s | %.1f | %.0f | %.1f | %.0f | %.1f | %.0f | %.1f | %.3f | %.3f | %.3f | %.1f |\n",
               mesh_name(meshes[mi]), amp[0], ph[0], amp[1], ph[1], amp[2], ph[2], rms, pmax / 1e3,
               pmin / 1e3, r.mean_iterations, us);
        record_free(&r);
    }
}

static void study_longitudinal(void)
{
    printf("\n### Rail longitudinal acceleration, smooth stop (5 per mille, 7 kN m), 0-8 s\n\n");
    printf("| elements a span | 100 m raw (m/s^2) | 100 m <= 500 Hz | 99.6 m (support) raw | 99.6 m "
           "<= 500 Hz | energy residual / initial KE (8 s) |\n");
    printf("|---|---|---|---|---|---|\n");
    for (int mi = 0; mi < N_MESH; ++mi) {
        if (!selected(mi)) continue;
        struct setup su = {meshes[mi], 0, 0, 7000.0, 5.0, V0, 0.0, 2, {100.0, 99.6}};
        struct record r;
        double res = run(&su, 8.0, &r, NULL);
        double dt = r.t[1] - r.t[0];
        printf("| %s | %.3f | %.3f | %.3f | %.3f | %.2e |\n", mesh_name(meshes[mi]),
               peak_lowpassed(r.acc[0], r.n, dt, 0.0), peak_lowpassed(r.acc[0], r.n, dt, 500.0),
               peak_lowpassed(r.acc[1], r.n, dt, 0.0), peak_lowpassed(r.acc[1], r.n, dt, 500.0),
               res);
        record_free(&r);
    }
}

static void study_fig14(void)
{
    printf("\n### Study 7 redone: wheel 1's vertical force on the irregular stop (5 per mille, 7 kN "
           "m), 2-12 s, band RMS (kN)\n\n");
    printf("| track | below 30 Hz | 30-50 Hz | above 50 Hz | 50-150 Hz | 150-500 Hz | above 500 Hz "
           "| ratio to rigid: <30 / 30-50 / >50 | max P (kN) |\n");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    const double edges[12] = {0.0, 30.0, 30.0, 50.0, 50.0, 1e9, 50.0, 150.0, 150.0, 500.0, 500.0, 1e9};
    double rigid[6] = {0};
    for (int mi = -1; mi < N_MESH; ++mi) {
        if (mi >= 0 && !selected(mi)) continue;
        struct setup su = {mi < 0 ? meshes[0] : meshes[mi], mi < 0, 1, 7000.0, 5.0, V0, 0.0, 0,
                           {0}};
        struct record r;
        run(&su, 12.0, &r, NULL);
        size_t i0 = index_at(&r, 2.0), m = r.n - i0;
        double *y = malloc(m * sizeof *y), pmax = 0.0;
        memcpy(y, r.P + i0, m * sizeof *y);
        for (size_t i = 0; i < m; ++i) pmax = fmax(pmax, y[i]);
        detrend(y, m);
        double rms[6];
        band_rms(y, m, r.t[1] - r.t[0], edges, 6, rms);
        if (mi < 0) memcpy(rigid, rms, sizeof rigid);
        printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f / %.2f / %.2f | %.1f |\n",
               mi < 0 ? "rigid" : mesh_name(meshes[mi]), rms[0] / 1e3, rms[1] / 1e3, rms[2] / 1e3,
               rms[3] / 1e3, rms[4] / 1e3, rms[5] / 1e3, rms[0] / rigid[0], rms[1] / rigid[1],
               rms[2] / rigid[2], pmax / 1e3);
        free(y);
        record_free(&r);
    }
}

int main(int argc, char **argv)
{
    int all = 1;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--tolerance") == 0 && i + 1 < argc) tolerance = atof(argv[++i]);
        else if (strcmp(argv[i], "--speed-kmh") == 0 && i + 1 < argc) speed_kmh = atof(argv[++i]);
        else if (strcmp(argv[i], "--dt") == 0 && i + 1 < argc) time_step = atof(argv[++i]);
        else if (strcmp(argv[i], "--elements") == 0 && i + 1 < argc) only = argv[++i];
        else all &= strcmp(argv[i], "all") == 0;
    }
    for (int k = 0; k < 5; ++k) {
        static const char *names[5] = {"static", "smooth", "irregular", "longitudinal", "fig14"};
        int want = all;
        for (int i = 1; i < argc; ++i) want |= strcmp(argv[i], names[k]) == 0;
        if (!want) continue;
        switch (k) {
        case 0: study_static(); break;
        case 1: study_constant_speed(0); break;
        case 2: study_constant_speed(1); break;
        case 3: study_longitudinal(); break;
        case 4: study_fig14(); break;
        }
        fflush(stdout);
    }
    return 0;
}
