/*
 * case.h - one braking case as vtbrake-run runs it: the effective values of
 * every parameter (vehicle and cars, couplers, track, contact, integrator
 * options, brake control and heat, run controls), read from and written to
 * the JSON case file format of docs/cases.md, and applied to library handles.
 *
 * Shared by vtbrake-run, vtbrake-sweep and the case-parser fuzz harness
 * (fuzz/fuzz_case.c).  Uses jansson; libvtbrake itself does not.
 *
 * Values are in the library's units (SI, kelvin), named after its keys in
 * lower case.  A value equal to what a fresh handle holds is not set on the
 * handle, so the defaults run exactly as a program that sets nothing.
 */
#ifndef VTB_TOOLS_CASE_H
#define VTB_TOOLS_CASE_H

#include <stddef.h>
#include <stdio.h>

#include "vtbrake.h"
#include "case_structures.h" /* issue 25: structures, staged */

/* The keys of the library's key sets (enum vtb_key_set) and their names
 * as the case file spells them are the library's: vtb_key_count() and
 * vtb_key_describe(), read at run time, so that no list of them is kept
 * here.  The arrays below hold up to VTBC_MAX_KEYS keys of a set
 * (vtbc_defaults() fails if the library has more). */
#define VTBC_MAX_KEYS 64
/* The number of keys of a set (at most VTBC_MAX_KEYS), 0 for an unknown one. */
int vtbc_key_count(int set);
/* Key k's name as the case file spells it, "" for an unknown one. */
const char *vtbc_key_name(int set, int k);
#define VTBC_N_VEHICLE vtbc_key_count(VTB_KEYS_VEHICLE)
#define VTBC_N_COUPLER vtbc_key_count(VTB_KEYS_COUPLER)
#define VTBC_N_TRACK vtbc_key_count(VTB_KEYS_TRACK)
#define VTBC_N_CONTACT vtbc_key_count(VTB_KEYS_CONTACT)
#define VTBC_N_OPTION vtbc_key_count(VTB_KEYS_OPTION)
#define VTBC_N_BRAKE vtbc_key_count(VTB_KEYS_BRAKE)
#define VTBC_MAX_SEGMENTS 64
#define VTBC_MAX_MONITORS 16
#define VTBC_MAX_ZONES 64
#define VTBC_MAX_LOADS 64
#define VTBC_MAX_TUNNELS 64
/* Where the body centre of one car, and of a train's last car, starts, m
 * (the library's default VTB_OPT_START_CHAINAGE). */
#define VTBC_START_CHAINAGE 50.0

struct vtbc_car {
    double vehicle[VTBC_MAX_KEYS];
    double torque;      /* brake torque per wheel, N m */
    double brake_delay; /* s */
};

/* A longitudinal resistance law of the track (docs/MODEL.md section 11):
 * per metre of track (both rails), as the codes give it. */
struct vtbc_resistance {
    int law;         /* enum vtb_resistance_law */
    double u0;       /* m, elastic limit of the relative displacement */
    double unloaded; /* N/m per metre of track, the slip resistance off the train */
    double loaded;   /* N/m per metre of track, under the train or a vertical load */
};

/* track.zones[k]: another law, another rail temperature, or both, for the
 * supports with x_begin <= x < x_end. */
struct vtbc_zone {
    double x_begin, x_end; /* m, chainage */
    int has_resistance, has_temperature;
    struct vtbc_resistance resistance;
    double rail_temperature_change; /* K */
};

/* loads[k]: a distributed rail load, per metre of track. */
struct vtbc_load {
    double x_begin, x_end; /* m, chainage (at init for a moving load) */
    double qx, qz;         /* N/m, forward and down */
    int moving;            /* moves with the leading car body */
    double ramp;           /* s, rise time from 0 (0: at once) */
};

/* track.tunnels[k]: the running resistance's aerodynamic term times factor
 * for a car body centre in x_begin <= x < x_end (vtb_track_add_tunnel). */
struct vtbc_tunnel {
    double x_begin, x_end; /* m, chainage */
    double factor;         /* 1..10 */
};

struct vtb_case {
    int n_cars; /* 0: the track alone (cars: []) */
    struct vtbc_car car[VTB_MAX_CARS];
    double coupler[VTB_MAX_CARS][VTBC_MAX_KEYS]; /* n_cars - 1 of them */
    int track_kind;                               /* enum vtb_track_kind */
    double track[VTBC_MAX_KEYS]; /* [VTB_TRACK_LENGTH] NaN: the default for the kind and train */
    int n_segments;
    double segment_x[VTBC_MAX_SEGMENTS], segment_permille[VTBC_MAX_SEGMENTS];
    int spectrum;   /* enum vtb_spectrum, or -1: smooth rail */
    int short_wave; /* superpose the short-wave spectrum, 0.1-1 m */
    double seed, profile_length;
    int n_monitors;
    double monitor[VTBC_MAX_MONITORS];
    struct vtbc_resistance resistance; /* track.resistance */
    int n_zones;
    struct vtbc_zone zone[VTBC_MAX_ZONES];
    int n_loads;
    struct vtbc_load load[VTBC_MAX_LOADS];
    int n_tunnels;
    struct vtbc_tunnel tunnel[VTBC_MAX_TUNNELS];
    int law, surface; /* enum vtb_contact_law, enum vtb_surface */
    double contact[VTBC_MAX_KEYS];
    double option[VTBC_MAX_KEYS]; /* [VTB_OPT_START_CHAINAGE] NaN: the default for the train */
    double brake[VTBC_MAX_KEYS];
    double t_max, distance_max, sample_rate;
    int static_mode; /* run.mode: 0 "dynamic", 1 "static" */
    char out[1024]; /* CSV histories directory, "" for none */
    struct vtbc_structures structures; /* issue 25: the keys structures, staged (case_structures.c) */
};

/* The handles a case is applied to; vtbc_free_handles() frees them. */
struct vtbc_handles {
    vtb_vehicle *vehicle[VTB_MAX_CARS];
    vtb_coupler *coupler[VTB_MAX_CARS];
    vtb_track *track;
    vtb_contact *contact;
    vtb_integrator *integrator;
    int n_cars;
    vtbc_structures_run *structures; /* issue 25: the case's decks coupled (NULL: none) */
};

/* vtbrake-run's defaults: the library's values, a torque of 7 kN m, 185
 * km/h, 60 s.  Returns 0, or -1 with a message in err. */
int vtbc_defaults(struct vtb_case *c, char *err, size_t n_err);

/* Overlay a JSON case file's text onto c.  Returns 0, or -1 with one line
 * in err (line and column of a syntax error, the key path of a bad key). */
int vtbc_from_json(struct vtb_case *c, const char *text, size_t length, char *err, size_t n_err);
/* vtbc_from_json() of a file's content; err names the file's problem. */
int vtbc_load_file(struct vtb_case *c, const char *path, char *err, size_t n_err);

/* Fill in the values left to the train (track length, start chainage).
 * Returns 0, or -1 with a message in err. */
int vtbc_resolve(struct vtb_case *c, char *err, size_t n_err);
/* The layout vtbc_resolve() gives a train of n cars (car k: body length
 * length[k], lc[k], lt[k] as the vehicle keys; n 0, the track alone: car
 * 0's values stand for it) on support spacing `spacing`: *offset the
 * leading car's body centre minus the last car's, m; *start the leading
 * car's start chainage, VTBC_START_CHAINAGE + offset (the last car's body
 * centre at 50 m); *ring the shortest ring of whole spacings holding the
 * wheels with the library's 20 m margin each side (n > 1; NaN for fewer).
 * Any output may be NULL.  Python's Train() takes its defaults from here. */
void vtbc_train_layout(int n, const double *length, const double *lc, const double *lt,
                       double spacing, double *offset, double *start, double *ring);
/* The case file's "format"; a resolved case (VTBC_PRINT_RESOLVED) says
 * in it that it is not for editing.  Both read back. */
#define VTBC_FORMAT "vtbrake-case 1"
#define VTBC_FORMAT_RESOLVED "vtbrake-case 1, resolved: every value pinned, not for editing"
enum vtbc_print_form {
    /* the case as given, to edit: the choices (surface, kind, ...) by name
     * and a value only where it differs from its default or its preset;
     * what is left to the train (ring length, start chainage) stays so.
     * Give it the case before vtbc_resolve(). */
    VTBC_PRINT_EDIT = 0,
    /* every value, the train's ring and start filled in (after
     * vtbc_resolve()): to read what runs, not to edit */
    VTBC_PRINT_RESOLVED = 1
};
/* The case as JSON text in the given form (malloc'd, the caller frees), or
 * NULL.  Numbers in their shortest form that reads back the same, the
 * on/off keys as booleans. */
char *vtbc_to_json(const struct vtb_case *c, int form);

/* Reset the contact's parameters to the preset of `surface`. */
int vtbc_set_surface(struct vtb_case *c, int surface);
/* Change the number of cars: new cars and couplers copy the last ones. */
void vtbc_set_cars(struct vtb_case *c, int n);

/* Create and prepare (vtb_integrator_init) the handles of a resolved case.
 * Returns 0; 2 for a value the library refuses (err: "key.path: library
 * message", *path the key path); 1 for another failure. */
int vtbc_build(const struct vtb_case *c, struct vtbc_handles *h, char *path, size_t n_path,
               char *err, size_t n_err);
void vtbc_free_handles(struct vtbc_handles *h);

/* Whether the case uses anything of the track-bridge interaction (a
 * bilinear law, a zone, a rail temperature, a load, no vehicle, a static
 * run) on a track that is not rigid: then vtbrake-run prints its "rail"
 * block and writes rail_envelope.csv.  A 1.2 case does not, so its output
 * stays as it was. */
int vtbc_uses_rail(const struct vtb_case *c);
/* Whether a case has a running resistance (a Davis term of a car, the
 * leading car's extra air term): then the summary has its work. */
int vtbc_uses_resistance(const struct vtb_case *c);

/* vtbc_run() and vtbc_summary(): an output file that cannot be written
 * (errno says why, *what names the directory). */
#define VTBC_E_OUTPUT (-100)

/* Run a built case (vtbc_build()) as vtbrake-run runs it: run.mode
 * "static" solves the static equilibrium; else steps until the stop,
 * run.t_max or run.distance_max (the leading car body's travel), writing
 * the CSV histories into run.out when it is set.  Returns VTB_OK, a
 * library status (*what: "run" or "static solve"; the integrator's
 * message says why, or vtbc_structures_errmsg(sr) when it is set) or
 * VTBC_E_OUTPUT.  sr: the case's decks (vtbc_handles.structures; NULL:
 * none): then a static run is their coupled (staged) solve and a dynamic
 * one steps them with the track (issue 25). */
int vtbc_run(const struct vtb_case *c, vtb_integrator *it, vtbc_structures_run *sr,
             const char **what);
/* The summary of a case run by vtbc_run(): vtbrake-run's JSON object on f
 * (docs/cases.md; wall: the run's wall time, s), with rail_envelope.csv in
 * run.out for a case of the rail block.  Returns VTB_OK, a library status
 * (*what "rail") or VTBC_E_OUTPUT; nothing is printed on failure. */
int vtbc_summary(FILE *f, const struct vtb_case *c, const vtb_integrator *it,
                 vtbc_structures_run *sr, double wall, const char **what);

/* Case-file messages (case.c, case_structures.c): the message into
 * err[0..n-1], on one line (a control character, which a key may hold,
 * becomes '?'); err NULL or n 0: nothing. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void vtbc_say(char *err, size_t n, const char *fmt, ...);
/* The index of key in keys[0..n-1], or -1. */
int vtbc_key_index(const char *key, const char *const *keys, int n);

/* The case file's readers (case.c), shared by case_structures.c so that a
 * bad value reads alike in every block: each takes the value's key path
 * ("structures[0].bearings[1].kx") and a jansson json_t (as const void *:
 * this header does not need jansson), and returns 0, or -1 with
 * "path: why" in r->err. */
struct vtbc_reader {
    char *err;
    size_t n_err;
};
/* "path: message" into r->err; returns -1. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
int vtbc_fail(struct vtbc_reader *r, const char *path, const char *fmt, ...);
/* A number ("must be a number, got a string"); true/false read as 1/0. */
int vtbc_read_number(struct vtbc_reader *r, const char *path, const void *v, double *out);
/* true or false into *out (1/0). */
int vtbc_read_bool(struct vtbc_reader *r, const char *path, const void *v, int *out);
/* A string, one of names[0..n-1]: its index into *out. */
int vtbc_read_choice(struct vtbc_reader *r, const char *path, const void *v,
                     const char *const *names, int n, int *out);
/* An object whose every key is one of keys[0..n-1] ("path.key: unknown
 * key (known here: ...)"); the caller reads the values. */
int vtbc_read_object(struct vtbc_reader *r, const char *path, const void *o,
                     const char *const *keys, int n);
/* An array of lo..hi elements (`what`: "bearings", for the messages); its
 * size into *n. */
int vtbc_read_array(struct vtbc_reader *r, const char *path, const void *a, size_t lo,
                    size_t hi, const char *what, size_t *n);

/* The names of the spectra as the case file and the CLI spell them. */
const char *vtbc_spectrum_name(int spectrum);
int vtbc_spectrum_parse(const char *name); /* -1 none, -2 unknown */

/* The command-line conventions both tools share.  getopt_long's '?' (an
 * unknown option) or ':' (a missing value) as one line on stderr: returns
 * the exit status for bad input, 2. */
int vtbc_option_error(const char *program, int c, char **argv);
/* --version: the program's and the loaded library's version on stdout. */
void vtbc_print_version(const char *program, const char *program_version);

/* ---- the case flags (tools/caseflags.c): vtbrake-run's --speed-kmh,
 * --surface, ... onto a case, one table for vtbrake-run and the bindings.
 * A flag's id is >= VTBC_FLAG_FIRST (room below for a program's own). */
#define VTBC_FLAG_FIRST 300
#define VTBC_MAX_FLAGS 256
/* The number of case flags; flag ids run VTBC_FLAG_FIRST .. + count - 1. */
int vtbc_flag_count(void);
/* A flag's long name without "--" ("speed-kmh"), NULL for an unknown id. */
const char *vtbc_flag_name(int flag);
/* A long name's id, -1 for a name that is not a case flag. */
int vtbc_flag_find(const char *name);

/* Flags as given, in order (the values are not copied: they must outlive
 * the struct). */
struct vtbc_given {
    int flag;
    const char *value;
};
struct vtbc_flags {
    struct vtbc_given given[VTBC_MAX_FLAGS];
    int n;
};
/* Append one flag (its long name, its value).  Returns 0, or 2 with a line
 * in err (an unknown name, too many flags). */
int vtbc_flag_add(struct vtbc_flags *a, const char *name, const char *value, char *err,
                  size_t n_err);
/* Apply the flags onto c as vtbrake-run does: in order, the ones that
 * depend on others (the number of cars, the track kind) after.  Returns 0;
 * 2 for a bad value (err: "--flag value: why"); 1 for another failure. */
int vtbc_apply_flags(const struct vtbc_flags *a, struct vtb_case *c, char *err, size_t n_err);
/* The last flag given that sets `path` (a key path; indices are dropped),
 * or NULL. */
const struct vtbc_given *vtbc_flag_of(const struct vtbc_flags *a, const char *path);
/* The one line for a bad input found at key path `path` of the case as a
 * whole: "--flag value: msg" against the flag that set it, else
 * "case_name: msg" (case_name NULL: "msg"). */
void vtbc_flag_blame(const struct vtbc_flags *a, const char *case_name, const char *path,
                     const char *msg, char *err, size_t n_err);

#endif
