/*
 * vtbrake-run: run one braking case and print one JSON object on stdout.
 *
 *   vtbrake-run --speed-kmh 185 --torque-knm 7 --surface dry
 *   vtbrake-run --print-case > my.json; vtbrake-run --case my.json --tmax 5
 *
 * The case (every parameter, tools/case.h) starts from the defaults, takes
 * a --case file over them and then the flags over that.  Convenience units
 * (km/h, kN m, per mille, degrees C) live in the flags, not in the library
 * nor in the case file (the library's units).  --cars N runs a train of N
 * cars joined by N - 1 couplers (docs/MODEL.md section 10).
 *
 * Exit status: 0 success, 2 invalid input (a flag, a value, a case file:
 * nothing is run), 1 a run that failed (solver, convergence, output file).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "case.h"
#include "vtbrake.h"

#define STR_(x) #x
#define STR(x) STR_(x)
#ifndef VTBRAKE_TOOLS_VERSION
#define VTBRAKE_TOOLS_VERSION "unknown"
#endif

static void usage(FILE *f)
{
    fputs("usage: vtbrake-run [options]\n"
          "Simulate a railway vehicle braking on a grade; print one JSON object.\n\n"
          "  --case FILE           read the case from a JSON case file (docs/cases.md);\n"
          "                        the flags override its values wherever they stand\n"
          "  --print-case          print the case as JSON to edit and exit (run nothing):\n"
          "                        presets by name, values only where they differ from\n"
          "                        their default or preset\n"
          "  --print-case=resolved every value as it runs (not for editing) and exit\n"
          "  --progress, --no-progress\n"
          "                        a progress line on stderr (default: when stderr is a\n"
          "                        terminal); stdout stays one JSON object\n"
          "  --speed-kmh V         initial speed, km/h (185)\n"
          "  --torque-knm T        brake torque per wheel, kN m (7)\n"
          "  --gradient-permille I gradient, per mille, positive downhill (0)\n"
          "  --surface dry|wet     Polach preset (dry); resets the case's mu0, ka, ks, a, b\n"
          "  --contact polach|rigid  longitudinal contact law (polach)\n"
          "  --decel A             deceleration of the rigid law, m/s^2 (2.55)\n"
          "  --track circular|long|rigid  track model (circular)\n"
          "  --ring-length L       ring length, m (120)\n"
          "  --track-length L      long track length, m (1200)\n"
          "  --dt DT               time step, s (2e-4)\n"
          "  --tmax T              maximum simulated time, s (60)\n"
          "  --tolerance N         vehicle/track iteration tolerance, N (100)\n"
          "  --brake-rise T        brake torque rise time, s (0)\n"
          "  --monitor X           chainage of a rail monitor point, m (replaces the case's)\n"
          "  --irregularity none|german-low|german-high|fra-1..fra-6\n"
          "                        random vertical rail profile, wavelengths 1-80 m (none)\n"
          "  --short-wave on|off   superpose short-wave irregularity, 0.1-1 m (off)\n"
          "  --seed N              seed of the random profile (1)\n"
          "  --profile-length L    length of line the profile covers, m (3000)\n"
          "  --gradient-profile \"x0:i0,x1:i1,...\"\n"
          "                        piecewise-constant gradient: i_j per mille from\n"
          "                        chainage x_j (overrides --gradient-permille)\n"
          "  --mode dynamic|static dynamic: the braking run (default); static: the track's\n"
          "                        static equilibrium under the case's loads and\n"
          "                        temperatures after init, no time step\n"
          "  --rail-temperature-change K\n"
          "                        uniform rail temperature change, K (0); the JSON adds\n"
          "                        \"rail\" (docs/cases.md)\n"
          "  --out DIR             write CSV time histories to DIR\n"
          "  --sample-rate HZ      sampling rate of the CSV histories, Hz (1000)\n",
          f);
    fputs("\nTrains (N cars, 25 m over couplers, joined by N-1 couplers):\n"
          "  --cars N              number of cars, 1.." STR(VTB_MAX_CARS) " (1); new cars copy\n"
          "                        the case's last car\n"
          "  --car-torques-knm T1,T2,...\n"
          "                        brake torque per wheel of each car, front to rear,\n"
          "                        kN m: exactly N values (overrides --torque-knm)\n"
          "  --coupler-stiffness K coupler stiffness, N/m, tension and compression\n"
          "                        (library default 5e6, half a real coupler: the\n"
          "                        model is a half vehicle)\n"
          "  --coupler-damping C   coupler damping, N s/m (library default 5e4)\n"
          "  --coupler-slack S     coupler total free play, m (0)\n"
          "  --brake-delay S       car k (0 = leading) brakes k*S seconds after the\n"
          "                        brake time, s (0)\n"
          "  With N > 1 and no --ring-length the ring is the shortest whole number of\n"
          "  support spacings holding the train's wheel span plus 20 m each side, and\n"
          "  the leading car starts (N-1)*25 m ahead of 50 m so that the last car\n"
          "  starts where one car does (on every track kind).  The JSON adds \"cars\",\n"
          "  each wheel's \"car\", \"couplers\" and \"car_summary\"; --out adds\n"
          "  couplers.csv and wheels.csv covers all 4N wheels.  The coupler flags have\n"
          "  no effect on one car.\n",
          f);
    fputs("brake control and heat (off unless asked for):\n"
          "  --hold-speed-kmh V    hold V km/h with the built-in controller from the start\n"
          "                        (the initial speed is V unless --speed-kmh is given)\n"
          "  --distance-max M      end the run after M metres (then --tmax defaults to 1e6 s)\n"
          "  --wsp on|off          built-in wheel slide protection (off)\n"
          "  --heat on|off         brake disc heat model (off; the flags below turn it on)\n"
          "  --ambient-c C         ambient temperature, C (20)\n"
          "  --disc-initial-c C    disc temperature at the start, C (the ambient)\n"
          "  --discs-per-wheel N   brake discs per wheel, i.e. per half wheelset (2)\n"
          "  --emissivity E        emissivity of the discs' faces (0.6)\n"
          "  --fade-per-k F        torque lost per kelvin above 400 C (0: no fade)\n"
          "\nRunning resistance (docs/resistance.md; off by default):\n"
          "  --davis A,B,C         Davis law R = A + B v + C v^2 of every car, per whole car\n"
          "                        (N, N s/m, N s^2/m^2; the half vehicle takes half)\n"
          "  --davis-lead-c C      the leading car's extra air term (nose and tail),\n"
          "                        N s^2/m^2 (0); tunnels: track.tunnels in a case file\n"
          "  --version             the program's and the loaded library's version\n"
          "  --help                this text\n"
          "\nExit status: 0 success; 2 invalid input (an unknown flag, a missing or bad\n"
          "value, a bad case file: nothing is run); 1 a run that failed (solver,\n"
          "convergence, an output file that cannot be written).\n",
          f);
}

/* ---- flags ---------------------------------------------------------------- */

/* vtbrake-run's own flags; the case flags are the case library's
 * (tools/caseflags.c), ids from VTBC_FLAG_FIRST. */
enum flag { F_CASE = 256, F_PRINT_CASE, F_PROGRESS, F_NO_PROGRESS, F_VERSION, F_HELP };

static const struct option own_options[] = {
    {"case", required_argument, NULL, F_CASE},
    {"print-case", optional_argument, NULL, F_PRINT_CASE},
    {"progress", no_argument, NULL, F_PROGRESS},
    {"no-progress", no_argument, NULL, F_NO_PROGRESS},
    {"version", no_argument, NULL, F_VERSION},
    {"help", no_argument, NULL, F_HELP}};
#define N_OWN ((int)(sizeof own_options / sizeof own_options[0]))

struct run_args {
    const char *case_file;
    int print_case; /* 0 no, 1 the case to edit, 2 resolved */
    int progress;   /* -1 when stderr is a terminal */
    struct vtbc_flags flags;
};

/* A bad input found in the case as a whole: said against the flag that set
 * it, else against the case file; returns 2. */
static int bad_case(const struct run_args *a, const char *path, const char *msg)
{
    char line[1536];
    vtbc_flag_blame(&a->flags, a->case_file, path, msg, line, sizeof line);
    fprintf(stderr, "vtbrake-run: %s\n", line);
    return 2;
}

/* The first pass: the flags into `a` (checked by getopt_long), nothing
 * applied yet.  Returns -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, struct run_args *a)
{
    memset(a, 0, sizeof *a);
    a->progress = -1;
    struct option options[N_OWN + 128];
    const int n_case = vtbc_flag_count();
    if (N_OWN + n_case + 1 > (int)(sizeof options / sizeof options[0])) {
        fprintf(stderr, "vtbrake-run: too many case flags\n");
        return 1;
    }
    memcpy(options, own_options, sizeof own_options);
    for (int k = 0; k < n_case; ++k)
        options[N_OWN + k] = (struct option){vtbc_flag_name(VTBC_FLAG_FIRST + k),
                                             required_argument, NULL, VTBC_FLAG_FIRST + k};
    options[N_OWN + n_case] = (struct option){NULL, 0, NULL, 0};
    opterr = 0;
    int c, index;
    while ((c = getopt_long(argc, argv, ":", options, &index)) != -1) {
        switch (c) {
        case '?':
        case ':': return vtbc_option_error("vtbrake-run", c, argv);
        case F_HELP: usage(stdout); return 0;
        case F_VERSION: vtbc_print_version("vtbrake-run", VTBRAKE_TOOLS_VERSION); return 0;
        case F_CASE:
            if (a->case_file != NULL) {
                fprintf(stderr, "vtbrake-run: --case given twice\n");
                return 2;
            }
            a->case_file = optarg;
            break;
        case F_PRINT_CASE:
            if (optarg != NULL && strcmp(optarg, "resolved") != 0) {
                fprintf(stderr, "vtbrake-run: --print-case=%s: must be --print-case or "
                        "--print-case=resolved\n", optarg);
                return 2;
            }
            a->print_case = optarg != NULL ? 2 : 1;
            break;
        case F_PROGRESS: a->progress = 1; break;
        case F_NO_PROGRESS: a->progress = 0; break;
        default: {
            char err[256];
            if (vtbc_flag_add(&a->flags, vtbc_flag_name(c), optarg, err, sizeof err) != 0) {
                fprintf(stderr, "vtbrake-run: %s\n", err);
                return 2;
            }
        }
        }
    }
    if (optind < argc) {
        fprintf(stderr, "vtbrake-run: unexpected argument: %s (see --help)\n", argv[optind]);
        return 2;
    }
    return -1;
}

static int lib_error(const char *what, int status, const char *msg)
{
    fprintf(stderr, "vtbrake-run: %s: %s (%s)\n", what, msg, vtb_strerror(status));
    return 1;
}

/* ---- progress --------------------------------------------------------------- */

struct progress {
    int on;
    double t_max, distance_max, speed0;
    struct timespec start, last;
    long calls;
    int printed;
};

static double seconds_since(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

/* The step callback: a line on stderr about four times a second.  It only
 * reads the integrator, so the results are those of a run without it. */
static int progress_step(vtb_integrator *it, void *user)
{
    struct progress *p = user;
    if (++p->calls % 64 != 0) return 0;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (seconds_since(&p->last, &now) < 0.25) return 0;
    p->last = now;
    double t = 0.0, v = 0.0, d = 0.0, steps = 0.0;
    vtb_integrator_get(it, VTB_Q_TIME, &t);
    vtb_integrator_get(it, VTB_Q_SPEED, &v);
    vtb_integrator_get(it, VTB_Q_DISTANCE, &d);
    vtb_integrator_get(it, VTB_Q_STEPS, &steps);
    double wall = seconds_since(&p->start, &now);
    /* the time left: the simulated time left to the nearest end the run
     * can see (run.t_max; the stop at the mean deceleration so far), at
     * the wall time a simulated second has taken so far.  Absent ("?")
     * while neither is known (no deceleration yet, no time limit). */
    double left = HUGE_VAL;
    if (p->t_max < 1e5) left = p->t_max - t;
    const double decel = t > 0.0 ? (p->speed0 - v) / t : 0.0;
    if (decel > 1e-3 && v > 0.0) left = fmin(left, v / decel);
    if (p->distance_max > 0.0 && v > 0.0) { /* D = v tau - decel tau^2 / 2 */
        const double D = fmax(p->distance_max - d, 0.0), a = fmax(decel, 0.0);
        const double disc = v * v - 2.0 * a * D;
        if (a <= 1e-3) left = fmin(left, D / v);
        else if (disc >= 0.0) left = fmin(left, (v - sqrt(disc)) / a);
    }
    char eta[32] = "?";
    if (t > 0.0 && wall > 0.0 && isfinite(left) && left >= 0.0) {
        const double w = left * wall / t;
        snprintf(eta, sizeof eta, w < 10.0 ? "%.1f s" : "%.0f s", w);
    }
    fprintf(stderr, "\rt %.2f s  v %.1f km/h  %.1f m  %.0f steps/s  ETA %s   ", t, 3.6 * v, d,
            wall > 0.0 ? steps / wall : 0.0, eta);
    fflush(stderr);
    p->printed = 1;
    return 0;
}

static void progress_end(struct progress *p)
{
    if (p->printed) fputc('\n', stderr);
}

int main(int argc, char **argv)
{
    struct run_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    static struct vtb_case c; /* large: not on the stack */
    char err[1024];
    if (vtbc_defaults(&c, err, sizeof err) != 0) {
        fprintf(stderr, "vtbrake-run: %s\n", err);
        return 1;
    }
    if (a.case_file != NULL && vtbc_load_file(&c, a.case_file, err, sizeof err) != 0) {
        fprintf(stderr, "vtbrake-run: %s\n", err);
        return 2;
    }
    if ((rc = vtbc_apply_flags(&a.flags, &c, err, sizeof err)) != 0) {
        fprintf(stderr, "vtbrake-run: %s\n", err);
        return rc;
    }
    /* before resolution: what --print-case shows (a 100 kB copy, made only
     * for it) */
    static struct vtb_case given;
    if (a.print_case == 1) given = c;
    if (vtbc_resolve(&c, err, sizeof err) != 0) {
        const char *colon = strchr(err, ':');
        char path[128];
        snprintf(path, sizeof path, "%.*s", colon ? (int)(colon - err) : 0, err);
        return bad_case(&a, path, err);
    }
    if (a.print_case) {
        char *text = a.print_case == 2 ? vtbc_to_json(&c, VTBC_PRINT_RESOLVED)
                                       : vtbc_to_json(&given, VTBC_PRINT_EDIT);
        if (text == NULL) {
            fprintf(stderr, "vtbrake-run: cannot write the case as JSON\n");
            return 1;
        }
        printf("%s\n", text);
        free(text);
        return 0;
    }

    struct vtbc_handles h;
    char path[128];
    rc = vtbc_build(&c, &h, path, sizeof path, err, sizeof err);
    if (rc == 2) {
        vtbc_free_handles(&h);
        return bad_case(&a, path, err);
    }
    if (rc != 0) {
        fprintf(stderr, "vtbrake-run: %s\n", err);
        vtbc_free_handles(&h);
        return 1;
    }
    vtb_integrator *it = h.integrator;
    struct progress prog = {0};
    prog.on = a.progress >= 0 ? a.progress : isatty(STDERR_FILENO);
    prog.t_max = c.t_max;
    prog.distance_max = c.distance_max;
    prog.speed0 = c.option[VTB_OPT_SPEED];
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    prog.start = prog.last = t0;
    if (prog.on) vtb_integrator_set_callback(it, progress_step, &prog);
    const char *what = "run";
    int s = vtbc_run(&c, it, h.structures, &what);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    progress_end(&prog);
    if (s == VTB_OK) s = vtbc_summary(stdout, &c, it, h.structures, seconds_since(&t0, &t1), &what);
    if (s == VTBC_E_OUTPUT) {
        fprintf(stderr, "vtbrake-run: cannot write to %s: %s\n", what, strerror(errno));
        rc = 1;
    } else if (s != VTB_OK) {
        const char *msg = h.structures != NULL && vtbc_structures_errmsg(h.structures)[0]
                              ? vtbc_structures_errmsg(h.structures) /* issue 25: the decks' */
                              : vtb_integrator_errmsg(it);
        rc = lib_error(what, s, msg);
    } else {
        rc = 0;
    }
    vtbc_free_handles(&h);
    return rc;
}
