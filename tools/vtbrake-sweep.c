/*
 * vtbrake-sweep: run a grid of braking cases (torques x gradients) in
 * parallel threads and print one table.  Each thread owns its integrators:
 * the library has no global state, so the cases do not interfere.
 *
 *   vtbrake-sweep --torques 3:13:1 --gradients 5 --surface dry --format md
 *   vtbrake-sweep --case wet.json --torques 5:9:1
 *
 * The base case is vtbrake-run's defaults with 120 s of simulated time, or
 * a --case file (tools/case.h, docs/cases.md); each grid point sets the
 * torque of every car and a constant gradient on it.
 *
 * Exit status: 0 success, 2 invalid input (nothing is run), 1 a case failed.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "case.h"
#include "vtbrake.h"

#ifndef VTBRAKE_TOOLS_VERSION
#define VTBRAKE_TOOLS_VERSION "unknown"
#endif

#define MAX_VALUES 256

/* The figures of a wheel (wheels numbered through the train). */
struct wheel_result {
    double first_lock, locked_time, max_creepage, frictional_work;
    int lock_events, release_events;
};

struct result {
    double torque, gradient;
    int status;
    char error[256];
    double distance, time, deceleration;
    double run_time, travelled; /* the run's end: VTB_Q_TIME, VTB_Q_DISTANCE */
    double resistance_work;     /* VTB_Q_ENERGY_RESISTANCE_WORK, J (the whole train's) */
    int stopped;
    struct wheel_result *wheel; /* 4 a car, n_cars cars */
};

struct sweep {
    const struct vtb_case *base;
    int n_wheels; /* 4 a car of the base case */
    int wet;
    int resistance; /* the base case has a running resistance (vtbc_uses_resistance()) */
    int n_cases;
    struct result *results;
    pthread_mutex_t lock;
    int next, done;
    int progress;
    struct timespec start, last;
};

static void usage(FILE *f)
{
    fputs("usage: vtbrake-sweep [options]\n"
          "Run braking cases over torques and gradients in parallel; print a table.\n\n"
          "  --case FILE         the base case, a JSON case file (docs/cases.md); its\n"
          "                      run.t_max, else 120 s, bounds each run\n"
          "  --torques LIST      kN m per wheel: a,b,c or from:to:step (the case's: 7)\n"
          "  --gradients LIST    per mille, positive downhill: a,b,c or from:to:step\n"
          "                      (the case's first gradient segment: 0)\n"
          "  --surface dry|wet   Polach preset (the case's: dry)\n"
          "  --speed-kmh V       initial speed, km/h (the case's: 185)\n"
          "  --threads N         worker threads, 1..256 (the number of online CPUs)\n"
          "  --format md|csv     output format (md)\n"
          "  --progress, --no-progress\n"
          "                      cases done / total on stderr (default: when stderr is a\n"
          "                      terminal)\n"
          "  --version           the program's and the loaded library's version\n"
          "  --help              this text\n"
          "\nEach case runs as vtbrake-run runs it: to the stop, run.t_max or\n"
          "run.distance_max.  The table shows every wheel of every car (md: \"car c\n"
          "wheel w\" for a train; csv: w1..w4N numbered through the train); a case\n"
          "with a running resistance (Davis keys) adds its work, J (md: \"resistance\n"
          "work (J)\"; csv: resistance_work_J, last).\n"
          "Exit status: 0 success; 2 invalid input (an unknown flag, a missing or bad\n"
          "value, a bad case file: nothing is run); 1 a case that failed (its row says\n"
          "why).\n",
          f);
}

static int parse_list(const char *s, double *out, int *n)
{
    double a, b, step;
    char *end;
    *n = 0;
    if (strchr(s, ':') != NULL) {
        if (sscanf(s, "%lf:%lf:%lf", &a, &b, &step) != 3 || !(step > 0) || b < a) return -1;
        for (double v = a; v <= b + 1e-9 * step && *n < MAX_VALUES; v += step) out[(*n)++] = v;
        return 0;
    }
    const char *p = s;
    while (*p != '\0' && *n < MAX_VALUES) {
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v)) return -1;
        out[(*n)++] = v;
        p = end;
        if (*p == ',') ++p;
        else if (*p != '\0') return -1;
    }
    return *n > 0 ? 0 : -1;
}

static double seconds_since(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

/* The base case with the grid point's torque (every car) and gradient. */
static void point_case(const struct vtb_case *base, double torque, double gradient,
                       struct vtb_case *c)
{
    *c = *base;
    for (int k = 0; k < c->n_cars; ++k) c->car[k].torque = 1e3 * torque;
    c->n_segments = 1;
    c->segment_x[0] = 0.0;
    c->segment_permille[0] = gradient;
    c->out[0] = '\0'; /* no CSV histories: the grid's runs would write over each other */
}

/* One grid point, run as vtbrake-run runs its case (tools/caserun.c):
 * to the stop, run.t_max or run.distance_max. */
static void run_case(const struct sweep *sw, struct result *r)
{
    struct vtb_case *c = malloc(sizeof *c);
    struct vtbc_handles h;
    memset(&h, 0, sizeof h);
    if (c == NULL) {
        r->status = VTB_E_NOMEM;
        snprintf(r->error, sizeof r->error, "%s", vtb_strerror(VTB_E_NOMEM));
        return;
    }
    point_case(sw->base, r->torque, r->gradient, c);
    int s = vtbc_build(c, &h, NULL, 0, r->error, sizeof r->error) == 0 ? VTB_OK : VTB_E_INVALID;
    vtb_integrator *it = h.integrator;
    if (s == VTB_OK) {
        const char *what;
        s = vtbc_run(c, it, NULL, &what); /* no decks: refused above */
        if (s != VTB_OK) snprintf(r->error, sizeof r->error, "%s", vtb_integrator_errmsg(it));
    }
    r->status = s;
    if (s == VTB_OK) {
        double stopped;
        vtb_integrator_get(it, VTB_Q_BRAKING_DISTANCE, &r->distance);
        vtb_integrator_get(it, VTB_Q_BRAKING_TIME, &r->time);
        vtb_integrator_get(it, VTB_Q_MEAN_DECELERATION, &r->deceleration);
        vtb_integrator_get(it, VTB_Q_STOPPED, &stopped);
        vtb_integrator_get(it, VTB_Q_TIME, &r->run_time);
        vtb_integrator_get(it, VTB_Q_DISTANCE, &r->travelled);
        vtb_integrator_get(it, VTB_Q_ENERGY_RESISTANCE_WORK, &r->resistance_work);
        r->stopped = stopped != 0.0;
        for (int k = 0; k < sw->n_wheels; ++k) {
            struct wheel_result *w = &r->wheel[k];
            double e, rel;
            vtb_integrator_get_wheel(it, k, VTB_W_FIRST_LOCK_TIME, &w->first_lock);
            vtb_integrator_get_wheel(it, k, VTB_W_LOCKED_TIME, &w->locked_time);
            vtb_integrator_get_wheel(it, k, VTB_W_MAX_CREEPAGE, &w->max_creepage);
            vtb_integrator_get_wheel(it, k, VTB_W_FRICTIONAL_WORK, &w->frictional_work);
            vtb_integrator_get_wheel(it, k, VTB_W_LOCK_EVENTS, &e);
            vtb_integrator_get_wheel(it, k, VTB_W_RELEASE_EVENTS, &rel);
            w->lock_events = (int)e;
            w->release_events = (int)rel;
        }
    }
    vtbc_free_handles(&h);
    free(c);
}

/* Cases done / total on stderr, at most four times a second (and at the
 * end); called with the lock held. */
static void report(struct sweep *sw)
{
    if (!sw->progress) return;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (sw->done < sw->n_cases && seconds_since(&sw->last, &now) < 0.25) return;
    sw->last = now;
    double wall = seconds_since(&sw->start, &now);
    char eta[32] = "?";
    if (sw->done > 0)
        snprintf(eta, sizeof eta, "%.0f s", wall * (sw->n_cases - sw->done) / sw->done);
    fprintf(stderr, "\r%d/%d cases done, %.0f s, ETA %s   %s", sw->done, sw->n_cases, wall, eta,
            sw->done == sw->n_cases ? "\n" : "");
    fflush(stderr);
}

static void *worker(void *arg)
{
    struct sweep *sw = arg;
    for (;;) {
        pthread_mutex_lock(&sw->lock);
        int i = sw->next++;
        pthread_mutex_unlock(&sw->lock);
        if (i >= sw->n_cases) return NULL;
        run_case(sw, &sw->results[i]);
        pthread_mutex_lock(&sw->lock);
        sw->done++;
        report(sw);
        pthread_mutex_unlock(&sw->lock);
    }
}

static void print_md(const struct sweep *sw)
{
    const int train = sw->n_wheels > VTB_NUM_WHEELS;
    printf("| T (kN m) | grade (per mille) | distance (m) | time (s) | mean decel (m/s^2) |");
    if (sw->resistance) printf(" resistance work (J) |"); /* issue 26: only with it on */
    for (int k = 0; k < sw->n_wheels; ++k) {
        if (train) printf(" car %d wheel %d |", k / VTB_NUM_WHEELS + 1, k % VTB_NUM_WHEELS + 1);
        else printf(" wheel %d |", k + 1);
    }
    printf("\n|---:|---:|---:|---:|---:|");
    if (sw->resistance) printf("---:|");
    for (int k = 0; k < sw->n_wheels; ++k) printf("---|");
    printf("\n");
    for (int i = 0; i < sw->n_cases; ++i) {
        const struct result *r = &sw->results[i];
        if (r->status != VTB_OK) {
            printf("| %g | %g | error: %s |||%s", r->torque, r->gradient, r->error,
                   sw->resistance ? "|" : "");
            for (int k = 0; k < sw->n_wheels; ++k) printf("|");
            printf("\n");
            continue;
        }
        if (r->stopped)
            printf("| %g | %g | %.1f | %.2f | %.3f |", r->torque, r->gradient, r->distance,
                   r->time, r->deceleration);
        else /* no braking distance nor time (vtbrake-run's null) */
            printf("| %g | %g | no stop (%.1f m in %.2f s) | - | %.3f |", r->torque, r->gradient,
                   r->travelled, r->run_time, r->deceleration);
        if (sw->resistance) printf(" %.1f |", r->resistance_work);
        for (int k = 0; k < sw->n_wheels; ++k) {
            const struct wheel_result *w = &r->wheel[k];
            if (w->lock_events == 0) printf(" rolls |");
            else
                printf(" locks at %.2f s, %.1f s locked, %d/%d lock/release |", w->first_lock,
                       w->locked_time, w->lock_events, w->release_events);
        }
        printf("\n");
    }
}

/* wheels numbered through the train (w5 is the second car's first wheel),
 * as vtbrake-run's wheels.csv */
static void print_csv(const struct sweep *sw)
{
    printf("torque_kNm,gradient_permille,surface,status,stopped,braking_distance_m,"
           "braking_time_s,mean_deceleration_ms2");
    for (int k = 1; k <= sw->n_wheels; ++k)
        printf(",w%d_first_lock_s,w%d_locked_time_s,w%d_lock_events,w%d_release_events,"
               "w%d_max_creepage,w%d_frictional_work_J",
               k, k, k, k, k, k);
    printf(",time_s,distance_m%s\n", sw->resistance ? ",resistance_work_J" : "");
    for (int i = 0; i < sw->n_cases; ++i) {
        const struct result *r = &sw->results[i];
        printf("%g,%g,%s,%d,%d,", r->torque, r->gradient, sw->wet ? "wet" : "dry", r->status,
               r->stopped);
        /* empty braking distance and time for a run that did not stop */
        if (r->status == VTB_OK && r->stopped) printf("%.4f,%.5f", r->distance, r->time);
        else printf(",");
        printf(",%.6f", r->deceleration);
        for (int k = 0; k < sw->n_wheels; ++k) {
            const struct wheel_result *w = &r->wheel[k];
            printf(",%.5f,%.5f,%d,%d,%.6g,%.6g", w->first_lock, w->locked_time, w->lock_events,
                   w->release_events, w->max_creepage, w->frictional_work);
        }
        printf(",%.4f,%.3f", r->run_time, r->travelled);
        if (sw->resistance) /* as vtbrake-run's resistance_energy_J */
            printf(",%.1f", r->resistance_work);
        printf("\n");
    }
}

enum flag { F_CASE = 256, F_TORQUES, F_GRADIENTS, F_SURFACE, F_SPEED, F_THREADS, F_FORMAT,
            F_PROGRESS, F_NO_PROGRESS, F_VERSION, F_HELP };

static const struct option long_options[] = {
    {"case", required_argument, NULL, F_CASE},
    {"torques", required_argument, NULL, F_TORQUES},
    {"gradients", required_argument, NULL, F_GRADIENTS},
    {"surface", required_argument, NULL, F_SURFACE},
    {"speed-kmh", required_argument, NULL, F_SPEED},
    {"threads", required_argument, NULL, F_THREADS},
    {"format", required_argument, NULL, F_FORMAT},
    {"progress", no_argument, NULL, F_PROGRESS},
    {"no-progress", no_argument, NULL, F_NO_PROGRESS},
    {"version", no_argument, NULL, F_VERSION},
    {"help", no_argument, NULL, F_HELP},
    {NULL, 0, NULL, 0}};

static int bad_value(const char *flag, const char *value, const char *why)
{
    fprintf(stderr, "vtbrake-sweep: --%s %s: %s\n", flag, value, why);
    return 2;
}

/* The base case and each grid value, checked by the library before
 * anything runs: a value it refuses is bad input.  Returns 0 or 2. */
static int check_grid(const struct vtb_case *base, const double *torques, int n_torques,
                      const double *gradients, int n_gradients, const char *case_file)
{
    struct vtb_case *c = malloc(sizeof *c);
    if (c == NULL) return 1;
    char err[512], path[128];
    struct vtbc_handles h;
    point_case(base, torques[0], gradients[0], c);
    int rc = vtbc_build(c, &h, path, sizeof path, err, sizeof err);
    free(c);
    if (rc != 0) {
        if (strncmp(path, "cars", 4) == 0 && strstr(path, "torque") != NULL)
            fprintf(stderr, "vtbrake-sweep: --torques: %s\n", err);
        else if (strcmp(path, "track.gradient") == 0)
            fprintf(stderr, "vtbrake-sweep: --gradients: %s\n", err);
        else fprintf(stderr, "vtbrake-sweep: %s%s%s\n", case_file ? case_file : "",
                     case_file ? ": " : "", err);
        vtbc_free_handles(&h);
        return rc;
    }
    for (int k = 0; k < n_torques && rc == 0; ++k)
        if (vtb_integrator_set_brake_torque(h.integrator, VTB_ALL_WHEELS, 1e3 * torques[k]) !=
            VTB_OK) {
            fprintf(stderr, "vtbrake-sweep: --torques: %g kN m: %s\n", torques[k],
                    vtb_integrator_errmsg(h.integrator));
            rc = 2;
        }
    vtb_track *t = NULL;
    if (rc == 0 && vtb_track_create(base->track_kind, &t) != VTB_OK) rc = 1;
    double x0 = 0.0;
    for (int k = 0; k < n_gradients && rc == 0; ++k)
        if (vtb_track_set_gradient(t, 1, &x0, &gradients[k]) != VTB_OK) {
            fprintf(stderr, "vtbrake-sweep: --gradients: %g per mille: %s\n", gradients[k],
                    vtb_track_errmsg(t));
            rc = 2;
        }
    vtb_track_free(t);
    vtbc_free_handles(&h);
    return rc;
}

int main(int argc, char **argv)
{
    double torques[MAX_VALUES], gradients[MAX_VALUES];
    int n_torques = 0, n_gradients = 0, threads = (int)sysconf(_SC_NPROCESSORS_ONLN), csv = 0;
    int progress = -1, surface = -1;
    double speed_kmh = NAN;
    const char *case_file = NULL;
    struct sweep sw;
    memset(&sw, 0, sizeof sw);
    opterr = 0;
    int c, index;
    while ((c = getopt_long(argc, argv, ":", long_options, &index)) != -1) {
        const char *v = optarg;
        char *end;
        switch (c) {
        case '?':
        case ':': return vtbc_option_error("vtbrake-sweep", c, argv);
        case F_HELP: usage(stdout); return 0;
        case F_VERSION: vtbc_print_version("vtbrake-sweep", VTBRAKE_TOOLS_VERSION); return 0;
        case F_CASE: case_file = v; break;
        case F_TORQUES:
            if (parse_list(v, torques, &n_torques) != 0)
                return bad_value("torques", v, "wants a,b,c or from:to:step (kN m)");
            break;
        case F_GRADIENTS:
            if (parse_list(v, gradients, &n_gradients) != 0)
                return bad_value("gradients", v, "wants a,b,c or from:to:step (per mille)");
            break;
        case F_SURFACE:
            if (strcmp(v, "dry") != 0 && strcmp(v, "wet") != 0)
                return bad_value("surface", v, "must be dry or wet");
            surface = strcmp(v, "wet") == 0 ? VTB_SURFACE_WET : VTB_SURFACE_DRY;
            break;
        case F_SPEED:
            errno = 0;
            speed_kmh = strtod(v, &end);
            if (end == v || *end != '\0' || errno != 0 || !isfinite(speed_kmh))
                return bad_value("speed-kmh", v, "not a number");
            if (!(speed_kmh >= 0)) return bad_value("speed-kmh", v, "must be >= 0 km/h");
            break;
        case F_THREADS: {
            errno = 0;
            long n = strtol(v, &end, 10);
            if (end == v || *end != '\0' || errno != 0 || n < 1 || n > 256)
                return bad_value("threads", v, "must be a whole number in 1..256");
            threads = (int)n;
            break;
        }
        case F_FORMAT:
            if (strcmp(v, "md") != 0 && strcmp(v, "csv") != 0)
                return bad_value("format", v, "must be md or csv");
            csv = strcmp(v, "csv") == 0;
            break;
        case F_PROGRESS: progress = 1; break;
        case F_NO_PROGRESS: progress = 0; break;
        default: return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "vtbrake-sweep: unexpected argument: %s (see --help)\n", argv[optind]);
        return 2;
    }
    static struct vtb_case base;
    char err[1024];
    if (vtbc_defaults(&base, err, sizeof err) != 0) {
        fprintf(stderr, "vtbrake-sweep: %s\n", err);
        return 1;
    }
    base.t_max = 120.0; /* the sweep's own default: every case runs to its stop */
    if (case_file != NULL && vtbc_load_file(&base, case_file, err, sizeof err) != 0) {
        fprintf(stderr, "vtbrake-sweep: %s\n", err);
        return 2;
    }
    if (surface >= 0) vtbc_set_surface(&base, surface);
    if (!isnan(speed_kmh)) base.option[VTB_OPT_SPEED] = speed_kmh / 3.6;
    if (vtbc_resolve(&base, err, sizeof err) != 0) {
        fprintf(stderr, "vtbrake-sweep: %s%s%s\n", case_file ? case_file : "",
                case_file ? ": " : "", err);
        return 2;
    }
    if (base.n_cars == 0 || base.static_mode) { /* a sweep of braking runs needs both */
        fprintf(stderr, "vtbrake-sweep: %s%s%s: a sweep brakes a vehicle: run it with vtbrake-run\n",
                case_file ? case_file : "", case_file ? ": " : "",
                base.n_cars == 0 ? "cars: no vehicle (cars: [])" : "run.mode: static");
        return 2;
    }
    if (base.structures.n > 0) { /* issue 25: the coupled decks run in vtbrake-run only */
        fprintf(stderr, "vtbrake-sweep: %s%sstructures: decks are not swept: run the case with "
                "vtbrake-run\n", case_file ? case_file : "", case_file ? ": " : "");
        return 2;
    }
    if (n_torques == 0) torques[n_torques++] = base.car[0].torque / 1e3;
    if (n_gradients == 0) gradients[n_gradients++] = base.segment_permille[0];
    int rc = check_grid(&base, torques, n_torques, gradients, n_gradients, case_file);
    if (rc != 0) return rc;
    sw.base = &base;
    sw.wet = base.surface == VTB_SURFACE_WET;
    sw.resistance = vtbc_uses_resistance(&base);
    sw.progress = progress >= 0 ? progress : isatty(STDERR_FILENO);
    clock_gettime(CLOCK_MONOTONIC, &sw.start);
    sw.last = sw.start;
    if (threads < 1) threads = 1;
    sw.n_cases = n_torques * n_gradients;
    sw.n_wheels = VTB_NUM_WHEELS * base.n_cars;
    sw.results = calloc((size_t)sw.n_cases, sizeof *sw.results);
    struct wheel_result *wheels =
        calloc((size_t)sw.n_cases * (size_t)sw.n_wheels, sizeof *wheels);
    if (sw.results == NULL || wheels == NULL) {
        free(sw.results);
        free(wheels);
        fprintf(stderr, "vtbrake-sweep: %s\n", vtb_strerror(VTB_E_NOMEM));
        return 1;
    }
    for (int i = 0; i < sw.n_cases; ++i) sw.results[i].wheel = wheels + (size_t)i * sw.n_wheels;
    for (int g = 0; g < n_gradients; ++g)
        for (int t = 0; t < n_torques; ++t) {
            sw.results[g * n_torques + t].torque = torques[t];
            sw.results[g * n_torques + t].gradient = gradients[g];
        }
    pthread_mutex_init(&sw.lock, NULL);
    pthread_t tid[256];
    if (threads > sw.n_cases) threads = sw.n_cases;
    for (int i = 0; i < threads; ++i) pthread_create(&tid[i], NULL, worker, &sw);
    for (int i = 0; i < threads; ++i) pthread_join(tid[i], NULL);
    pthread_mutex_destroy(&sw.lock);
    if (csv) print_csv(&sw);
    else print_md(&sw);
    int failed = 0;
    for (int i = 0; i < sw.n_cases; ++i) failed |= sw.results[i].status != VTB_OK;
    free(wheels);
    free(sw.results);
    return failed ? 1 : 0;
}
