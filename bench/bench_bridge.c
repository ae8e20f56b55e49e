/*
 * Benchmark: what a bridge host costs the integrator on the long track
 * (docs/bridge.md section 4).  Measures; asserts nothing.
 *
 *   bench_bridge [--repeat N] [--steps N] [--modes plain,host,old,new,strong,strong-old]
 *
 * The default 1200 m long track (1999 supports), the paper's vehicle from
 * 80 km/h at 7 kN m, started 10 m before an 80 m deck (the 24 + 32 + 24 m
 * girder of issue 18: 134 supports from chainage 500 m) so that it brakes
 * on it.  The host is the same small modal deck in every mode (5 sine
 * modes over the 80 m, 2 % damping, and the deck's longitudinal
 * translation on a bearing spring; Newmark average acceleration); only
 * the library calls differ:
 *   plain       vtb_integrator_step(it, 1), no host
 *   host        plain plus the host's own solve each step (on zero forces,
 *               no library calls): what the host itself costs
 *   old         staggered, 1.1's calls: get_supports (all 1999) + host +
 *               set_support_motion (replace all) + step
 *   new         staggered, 1.2's calls: get_support_range (the deck's 134)
 *               + host + update_support_motion (the deck's) + advance
 *   strong      new, plus an iteration callback that re-reads the range,
 *               re-solves the host's trial step and updates the range until
 *               the deck's forces change by less than 1 N
 *   strong-old  strong with get_supports and set_support_motion
 * Each mode runs --steps steps (20000 = 4 s) --repeat times; the best
 * process CPU time per step is printed, with its ratio to plain, as one
 * JSON line per mode.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vtbrake.h"

#define NMODES 5
#define PI 3.14159265358979323846
#define DECK_X0 500.0
#define DECK_L 80.0

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum mode { PLAIN, HOST, OLD, NEW, STRONG, STRONG_OLD, N_MODES };
static const char *mode_name[N_MODES] = {"plain", "host", "old", "new", "strong", "strong-old"};

struct dof {
    double q, qd, qdd;
};

struct host {
    vtb_integrator *it;
    int n_all, first, n;
    int use_range;
    int no_library; /* the host alone: its solve, no library calls */
    double dt, a0, a1, a2, a3;
    double m[NMODES], c[NMODES], k[NMODES], mx, cx, kx;
    struct dof mode[NMODES], trial[NMODES], lon, lon_trial;
    double *phi; /* NMODES x n */
    double *x_all, *fv_all, *fl_all;
    double *fv, *fl, *fv_used, *z, *zd, *xb, *xbd, *motion; /* motion: n_all, for 'old' */
    double host_tol;
    long solves;
};

/* Newmark average acceleration of one DOF under load Q */
static struct dof newmark(const struct host *h, const struct dof *s, double m, double c, double k,
                          double Q)
{
    double keff = k + h->a0 * m + h->a1 * c;
    double rhs = Q + m * (h->a0 * s->q + h->a2 * s->qd + h->a3 * s->qdd) +
                 c * (h->a1 * s->q + s->qd);
    struct dof n;
    n.q = rhs / keff;
    n.qdd = h->a0 * (n.q - s->q) - h->a2 * s->qd - h->a3 * s->qdd;
    n.qd = s->qd + 0.5 * h->dt * (s->qdd + n.qdd);
    return n;
}

/* The deck's forces into fv, fl (n entries) */
static int read_forces(struct host *h)
{
    if (h->no_library) return VTB_OK;
    if (h->use_range)
        return vtb_integrator_get_support_range(h->it, h->first, h->n, NULL, h->fv, h->fl);
    int s = vtb_integrator_get_supports(h->it, h->n_all, NULL, h->fv_all, h->fl_all);
    memcpy(h->fv, h->fv_all + h->first, (size_t)h->n * sizeof(double));
    memcpy(h->fl, h->fl_all + h->first, (size_t)h->n * sizeof(double));
    return s;
}

/* A trial host step from the committed state with the forces fv, fl; the
 * base motion it gives, set in the integrator. */
static int host_trial(struct host *h)
{
    double fx = 0.0;
    for (int s = 0; s < h->n; ++s) fx += h->fl[s];
    h->lon_trial = newmark(h, &h->lon, h->mx, h->cx, h->kx, fx);
    for (int j = 0; j < NMODES; ++j) {
        double Q = 0.0;
        const double *p = h->phi + (size_t)j * h->n;
        for (int s = 0; s < h->n; ++s) Q -= h->fv[s] * p[s]; /* z up */
        h->trial[j] = newmark(h, &h->mode[j], h->m[j], h->c[j], h->k[j], Q);
    }
    for (int s = 0; s < h->n; ++s) {
        double z = 0.0, zd = 0.0;
        for (int j = 0; j < NMODES; ++j) {
            double p = h->phi[(size_t)j * h->n + s];
            z += p * h->trial[j].q;
            zd += p * h->trial[j].qd;
        }
        h->z[s] = z;
        h->zd[s] = zd;
        h->xb[s] = h->lon_trial.q;
        h->xbd[s] = h->lon_trial.qd;
    }
    memcpy(h->fv_used, h->fv, (size_t)h->n * sizeof(double));
    h->solves++;
    if (h->no_library) return VTB_OK;
    if (h->use_range)
        return vtb_integrator_update_support_motion(h->it, h->first, h->n, h->z, h->zd, h->xb,
                                                    h->xbd);
    return vtb_integrator_set_support_motion(h->it, h->first, h->n, h->z, h->zd, h->xb, h->xbd);
}

static void host_commit(struct host *h)
{
    memcpy(h->mode, h->trial, sizeof h->mode);
    h->lon = h->lon_trial;
}

static int on_iteration(vtb_integrator *it, int iteration, void *user)
{
    (void)it;
    (void)iteration;
    struct host *h = user;
    if (read_forces(h) != VTB_OK) return -1;
    double change = 0.0;
    for (int s = 0; s < h->n; ++s) change = fmax(change, fabs(h->fv[s] - h->fv_used[s]));
    if (change <= h->host_tol) return 0;
    return host_trial(h) == VTB_OK ? 1 : -1;
}

static void host_init(struct host *h, vtb_integrator *it, double dt)
{
    memset(h, 0, sizeof *h);
    h->it = it;
    h->dt = dt;
    h->a0 = 4.0 / (dt * dt);
    h->a1 = 2.0 / dt;
    h->a2 = 4.0 / dt;
    h->a3 = 1.0;
    h->host_tol = 1.0;
    /* half of a double-track concrete girder (one rail of one track) */
    const double mass = 1.9e4, EI = 0.5 * 3.55e10 * 11.0, zeta = 0.02, kb = 3.5e7;
    for (int j = 0; j < NMODES; ++j) {
        double w = pow((j + 1) * PI / DECK_L, 2) * sqrt(EI / mass);
        h->m[j] = 0.5 * mass * DECK_L;
        h->k[j] = h->m[j] * w * w;
        h->c[j] = 2.0 * zeta * h->m[j] * w;
    }
    h->mx = mass * DECK_L;
    h->kx = kb;
    h->cx = 2.0 * zeta * sqrt(kb * h->mx);
    vtb_integrator_support_count(it, &h->n_all);
    h->x_all = malloc((size_t)h->n_all * sizeof(double));
    h->fv_all = malloc((size_t)h->n_all * sizeof(double));
    h->fl_all = malloc((size_t)h->n_all * sizeof(double));
    vtb_integrator_get_support_range(it, 0, h->n_all, h->x_all, NULL, NULL);
    h->first = -1;
    for (int s = 0; s < h->n_all; ++s)
        if (h->x_all[s] >= DECK_X0 - 1e-9 && h->x_all[s] <= DECK_X0 + DECK_L + 1e-9) {
            if (h->first < 0) h->first = s;
            h->n++;
        }
    size_t n = (size_t)h->n;
    h->phi = malloc(NMODES * n * sizeof(double));
    for (int j = 0; j < NMODES; ++j)
        for (int s = 0; s < h->n; ++s)
            h->phi[(size_t)j * n + s] = sin((j + 1) * PI * (h->x_all[h->first + s] - DECK_X0) / DECK_L);
    double **bufs[] = {&h->fv, &h->fl, &h->fv_used, &h->z, &h->zd, &h->xb, &h->xbd};
    for (size_t b = 0; b < sizeof bufs / sizeof bufs[0]; ++b) *bufs[b] = calloc(n, sizeof(double));
}

static void host_free(struct host *h)
{
    double *bufs[] = {h->x_all, h->fv_all, h->fl_all, h->phi, h->fv, h->fl,
                      h->fv_used, h->z, h->zd, h->xb, h->xbd};
    for (size_t b = 0; b < sizeof bufs / sizeof bufs[0]; ++b) free(bufs[b]);
}

/* One run of a mode: CPU seconds per step, and the host's solves and the
 * vehicle/track iterations per step. */
static int run_mode(enum mode m, long steps, double *per_step, double *solves, double *iters,
                    int *n_deck, int *n_all)
{
    vtb_vehicle *v;
    vtb_track *t;
    vtb_contact *c;
    vtb_integrator *it = NULL;
    vtb_vehicle_create(&v);
    vtb_track_create(VTB_TRACK_LONG, &t);
    vtb_contact_create(&c);
    vtb_integrator_create(v, t, c, &it);
    vtb_vehicle_free(v);
    vtb_track_free(t);
    vtb_contact_free(c);
    if (it == NULL) return 1;
    vtb_integrator_set_option(it, VTB_OPT_SPEED, 80.0 / 3.6);
    vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, DECK_X0 - 10.0);
    vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, 7000.0);
    double dt = 0.0;
    vtb_integrator_get_option(it, VTB_OPT_DT, &dt);
    struct host h;
    host_init(&h, it, dt);
    h.use_range = m == NEW || m == STRONG;
    h.no_library = m == HOST;
    if (m == STRONG || m == STRONG_OLD) vtb_integrator_set_iteration_callback(it, on_iteration, &h);
    int rc = vtb_integrator_init(it) == VTB_OK ? 0 : 1;
    double c0 = cpu_now();
    for (long k = 0; k < steps && rc == 0; ++k) {
        if (m == PLAIN) {
            rc = vtb_integrator_step(it, 1) != VTB_OK;
            continue;
        }
        rc = read_forces(&h) != VTB_OK || host_trial(&h) != VTB_OK;
        int64_t taken = 0;
        if (rc == 0) {
            rc = h.use_range || m == HOST ? vtb_integrator_advance(it, 1, &taken) != VTB_OK
                             : vtb_integrator_step(it, 1) != VTB_OK;
            host_commit(&h);
        }
    }
    double el = cpu_now() - c0;
    if (rc != 0) fprintf(stderr, "%s: %s\n", mode_name[m], vtb_integrator_errmsg(it));
    double done = 0.0;
    vtb_integrator_get(it, VTB_Q_STEPS, &done);
    vtb_integrator_get(it, VTB_Q_MEAN_ITERATIONS, iters);
    *per_step = el / done;
    *solves = (double)h.solves / done;
    *n_deck = h.n;
    *n_all = h.n_all;
    host_free(&h);
    vtb_integrator_free(it);
    return rc;
}

int main(int argc, char **argv)
{
    int repeat = 5;
    long steps = 20000;
    int want[N_MODES] = {1, 1, 1, 1, 1, 1};
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = atoi(argv[++i]);
        else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) steps = atol(argv[++i]);
        else if (strcmp(argv[i], "--modes") == 0 && i + 1 < argc) {
            const char *list = argv[++i];
            for (int m = 0; m < N_MODES; ++m) {
                const char *p = strstr(list, mode_name[m]);
                size_t len = strlen(mode_name[m]);
                /* whole words of the comma list */
                want[m] = 0;
                while (p != NULL) {
                    int starts = p == list || p[-1] == ',';
                    int ends = p[len] == '\0' || p[len] == ',';
                    if (starts && ends) {
                        want[m] = 1;
                        break;
                    }
                    p = strstr(p + 1, mode_name[m]);
                }
            }
        } else {
            fprintf(stderr, "usage: bench_bridge [--repeat N] [--steps N] [--modes "
                            "plain,host,old,new,strong,strong-old]\n");
            return 2;
        }
    }
    if (repeat < 1 || steps < 1) return 2;
    double best[N_MODES], solves[N_MODES] = {0}, iters[N_MODES] = {0};
    int n_deck = 0, n_all = 0;
    for (int m = 0; m < N_MODES; ++m) best[m] = 1e30;
    /* interleave the modes so that a change of the machine's load hits all */
    for (int r = 0; r < repeat; ++r)
        for (int m = 0; m < N_MODES; ++m) {
            if (!want[m]) continue;
            double per = 0.0;
            if (run_mode((enum mode)m, steps, &per, &solves[m], &iters[m], &n_deck, &n_all) != 0)
                return 1;
            if (per < best[m]) best[m] = per;
        }
    for (int m = 0; m < N_MODES; ++m) {
        if (!want[m]) continue;
        printf("{\"mode\": \"%s\", \"supports\": %d, \"deck_supports\": %d, \"steps\": %ld, "
               "\"step_cpu_us\": %.3f, \"vs_plain\": %.4f, \"iterations_per_step\": %.4f, "
               "\"host_solves_per_step\": %.4f}\n",
               mode_name[m], n_all, n_deck, steps, 1e6 * best[m],
               want[PLAIN] ? best[m] / best[PLAIN] : NAN, iters[m], solves[m]);
    }
    return 0;
}
