/*
 * case.c - the case model of case.h: defaults from the library's getters,
 * the JSON case file (jansson) both ways, and set-up of the handles.
 */
#define _POSIX_C_SOURCE 200809L
#include "case.h"

#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The library's key names (vtb_key_describe), in key order: names_of(set).k
 * lives to the end of the full expression that calls it. */
struct key_names {
    const char *k[VTBC_MAX_KEYS];
};
static struct key_names names_of(int set)
{
    struct key_names n = {{NULL}};
    for (int k = 0; k < vtbc_key_count(set); ++k) n.k[k] = vtbc_key_name(set, k);
    return n;
}
/* A set's names and count, the arguments of read_numbers() and numbers(). */
#define KEYS(set) names_of(set).k, vtbc_key_count(set)
static const char *const spectrum_names[] = {"german-low", "german-high", "fra-1", "fra-2",
                                             "fra-3",      "fra-4",       "fra-5", "fra-6"};
static const char *const kind_names[] = {"circular", "long", "rigid"};
static const char *const law_names[] = {"polach", "rigid"};
static const char *const surface_names[] = {"dry", "wet"};
static const char *const resistance_law_names[] = {"linear", "bilinear"};
static const char *const mode_names[] = {"dynamic", "static"};

void vtbc_say(char *err, size_t n, const char *fmt, ...)
{
    if (err == NULL || n == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
    /* one line: a key may hold any character (fuzz/corpus-case/key-newline.json) */
    for (char *p = err; *p != '\0'; ++p)
        if ((unsigned char)*p < 0x20) *p = '?';
}

const char *vtbc_spectrum_name(int spectrum)
{
    return spectrum >= 0 && spectrum < 8 ? spectrum_names[spectrum] : "none";
}

int vtbc_spectrum_parse(const char *name)
{
    if (strcmp(name, "none") == 0) return -1;
    for (int k = 0; k < 8; ++k)
        if (strcmp(name, spectrum_names[k]) == 0) return VTB_SPECTRUM_GERMAN_LOW + k;
    return -2;
}

int vtbc_key_count(int set)
{
    int n = 0;
    if (vtb_key_count(set, &n) != VTB_OK) return 0;
    return n < VTBC_MAX_KEYS ? n : VTBC_MAX_KEYS;
}

const char *vtbc_key_name(int set, int k)
{
    const char *name = NULL;
    return vtb_key_describe(set, k, &name, NULL, NULL, NULL, NULL, NULL) == VTB_OK ? name : "";
}

/* ---- defaults ------------------------------------------------------------ */

int vtbc_set_surface(struct vtb_case *c, int surface)
{
    vtb_contact *con = NULL;
    if (vtb_contact_create(&con) != VTB_OK) return -1;
    int s = vtb_contact_set_surface(con, surface);
    /* the preset's keys only: the others keep the case's values */
    static const int preset[] = {VTB_CONTACT_MU0, VTB_CONTACT_KA, VTB_CONTACT_KS, VTB_CONTACT_A,
                                 VTB_CONTACT_B};
    for (size_t k = 0; s == VTB_OK && k < sizeof preset / sizeof preset[0]; ++k)
        s = vtb_contact_get(con, preset[k], &c->contact[preset[k]]);
    vtb_contact_free(con);
    if (s != VTB_OK) return -1;
    c->surface = surface;
    return 0;
}

int vtbc_defaults(struct vtb_case *c, char *err, size_t n_err)
{
    memset(c, 0, sizeof *c);
    for (int set = 0; set < VTB_KEY_SETS; ++set) {
        int n = 0;
        if (vtb_key_count(set, &n) != VTB_OK || n > VTBC_MAX_KEYS) {
            vtbc_say(err, n_err, "the library has %d %s keys, more than this program holds (%d)", n,
                vtb_key_set_name(set), VTBC_MAX_KEYS);
            return -1;
        }
    }
    vtb_vehicle *veh = NULL;
    vtb_coupler *cpl = NULL;
    vtb_track *trk = NULL;
    vtb_contact *con = NULL;
    vtb_integrator *it = NULL;
    int s = vtb_vehicle_create(&veh);
    if (s == VTB_OK) s = vtb_coupler_create(&cpl);
    if (s == VTB_OK) s = vtb_track_create(VTB_TRACK_CIRCULAR, &trk);
    if (s == VTB_OK) s = vtb_contact_create(&con);
    if (s == VTB_OK) s = vtb_integrator_create(veh, trk, con, &it);
    for (int k = 0; s == VTB_OK && k < VTBC_N_VEHICLE; ++k)
        s = vtb_vehicle_get(veh, k, &c->car[0].vehicle[k]);
    for (int k = 0; s == VTB_OK && k < VTBC_N_COUPLER; ++k)
        s = vtb_coupler_get(cpl, k, &c->coupler[0][k]);
    for (int k = 0; s == VTB_OK && k < VTBC_N_TRACK; ++k) s = vtb_track_get(trk, k, &c->track[k]);
    if (s == VTB_OK)
        s = vtb_track_get_resistance(trk, &c->resistance.law, &c->resistance.u0,
                                     &c->resistance.unloaded, &c->resistance.loaded);
    for (int k = 0; s == VTB_OK && k < VTBC_N_CONTACT; ++k)
        s = vtb_contact_get(con, k, &c->contact[k]);
    for (int k = 0; s == VTB_OK && k < VTBC_N_OPTION; ++k)
        s = vtb_integrator_get_option(it, k, &c->option[k]);
    for (int k = 0; s == VTB_OK && k < VTBC_N_BRAKE; ++k)
        s = vtb_integrator_get_brake(it, k, &c->brake[k]);
    vtb_integrator_free(it);
    vtb_contact_free(con);
    vtb_track_free(trk);
    vtb_coupler_free(cpl);
    vtb_vehicle_free(veh);
    if (s != VTB_OK) {
        vtbc_say(err, n_err, "cannot read the library's defaults: %s", vtb_strerror(s));
        return -1;
    }
    /* every coupler a fresh one, every car the first (for a file's cars) */
    for (int k = 1; k < VTB_MAX_CARS; ++k) {
        memcpy(c->coupler[k], c->coupler[0], sizeof c->coupler[0]);
        memcpy(c->car[k].vehicle, c->car[0].vehicle, sizeof c->car[0].vehicle);
        c->car[k].torque = 7e3;
    }
    /* vtbrake-run's own defaults */
    c->n_cars = 1;
    c->car[0].torque = 7e3;
    c->car[0].brake_delay = 0.0;
    c->track_kind = VTB_TRACK_CIRCULAR;
    c->track[VTB_TRACK_LENGTH] = NAN;
    c->n_segments = 1;
    c->segment_x[0] = 0.0;
    c->segment_permille[0] = 0.0;
    c->spectrum = -1;
    c->seed = 1.0;
    c->profile_length = 3000.0;
    c->law = VTB_CONTACT_POLACH;
    c->surface = VTB_SURFACE_DRY;
    c->option[VTB_OPT_SPEED] = 185.0 / 3.6;
    c->option[VTB_OPT_START_CHAINAGE] = NAN;
    c->t_max = 60.0;
    c->distance_max = 0.0;
    c->sample_rate = 1000.0;
    vtbc_structures_defaults(&c->structures);
    return 0;
}

void vtbc_set_cars(struct vtb_case *c, int n)
{
    /* from no car: car[0] still holds the case's vehicle and torque */
    for (int k = c->n_cars > 0 ? c->n_cars : 1; k < n; ++k) {
        c->car[k] = c->car[k - 1];
        if (k >= 2) memcpy(c->coupler[k - 1], c->coupler[k - 2], sizeof c->coupler[0]);
    }
    c->n_cars = n;
}

/* ---- JSON in ------------------------------------------------------------ */

int vtbc_fail(struct vtbc_reader *r, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    vtbc_say(r->err, r->n_err, "%s: %s", path, msg);
    return -1;
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER:
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    default: return "null";
    }
}

static int want(struct vtbc_reader *r, const char *path, const json_t *v, json_type t,
                const char *what)
{
    int ok = json_typeof(v) == t || (t == JSON_REAL && json_is_number(v));
    if (!ok) return vtbc_fail(r, path, "must be %s, got %s", what, type_name(v));
    return 0;
}

static int number(struct vtbc_reader *r, const char *path, const json_t *v, double *out)
{
    if (json_is_boolean(v)) { /* the on/off keys (wsp, heat, ...) */
        *out = json_is_true(v) ? 1.0 : 0.0;
        return 0;
    }
    if (want(r, path, v, JSON_REAL, "a number") != 0) return -1;
    *out = json_number_value(v);
    return 0;
}

static int choice(struct vtbc_reader *r, const char *path, const json_t *v,
                  const char *const *names, int n, int *out)
{
    if (want(r, path, v, JSON_STRING, "a string") != 0) return -1;
    const char *s = json_string_value(v);
    for (int k = 0; k < n; ++k)
        if (strcmp(s, names[k]) == 0) {
            *out = k;
            return 0;
        }
    char list[256] = "";
    for (int k = 0; k < n; ++k)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "", names[k]);
    return vtbc_fail(r, path, "must be one of %s, got \"%s\"", list, s);
}

static int unknown(struct vtbc_reader *r, const char *path, const char *const *keys, int n)
{
    char list[1024] = "";
    for (int k = 0; k < n; ++k)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "", keys[k]);
    return vtbc_fail(r, path, "unknown key (known here: %s)", list);
}

int vtbc_key_index(const char *key, const char *const *keys, int n)
{
    for (int k = 0; k < n; ++k)
        if (strcmp(key, keys[k]) == 0) return k;
    return -1;
}

/* The keys of object o at `path`, each one of keys[0..n-1] (else an
 * "unknown key"), handed to fn(r, its path, its index, its value, dst)
 * (fn NULL: only checked). */
typedef int (*key_reader)(struct vtbc_reader *r, const char *path, int j, const json_t *v,
                          void *dst);
static int read_keys(struct vtbc_reader *r, const char *path, const json_t *o,
                     const char *const *keys, int n, key_reader fn, void *dst)
{
    if (want(r, path, o, JSON_OBJECT, "an object") != 0) return -1;
    const char *key;
    json_t *v;
    json_object_foreach((json_t *)o, key, v)
    {
        char p[256];
        snprintf(p, sizeof p, "%s.%s", path, key);
        int j = vtbc_key_index(key, keys, n);
        if (j < 0) return unknown(r, p, keys, n);
        if (fn != NULL && fn(r, p, j, v, dst) != 0) return -1;
    }
    return 0;
}

int vtbc_read_number(struct vtbc_reader *r, const char *path, const void *v, double *out)
{
    return number(r, path, v, out);
}

int vtbc_read_bool(struct vtbc_reader *r, const char *path, const void *v, int *out)
{
    if (!json_is_boolean((const json_t *)v))
        return vtbc_fail(r, path, "must be true or false, got %s", type_name(v));
    *out = json_is_true((const json_t *)v);
    return 0;
}

int vtbc_read_choice(struct vtbc_reader *r, const char *path, const void *v,
                     const char *const *names, int n, int *out)
{
    return choice(r, path, v, names, n, out);
}

int vtbc_read_object(struct vtbc_reader *r, const char *path, const void *o,
                     const char *const *keys, int n)
{
    return read_keys(r, path, o, keys, n, NULL, NULL);
}

struct numbers_dst {
    double *values;
    int n, nullable_key;
};

static int number_key(struct vtbc_reader *r, const char *path, int j, const json_t *v, void *dst)
{
    struct numbers_dst *d = dst;
    if (j >= d->n) return 0; /* an extra key: the caller reads it */
    if (j == d->nullable_key && json_is_null(v)) {
        d->values[j] = NAN;
        return 0;
    }
    return number(r, path, v, &d->values[j]);
}

/* An object of numeric keys into values[]; `extra` keys are skipped here
 * (the caller reads them). */
static int read_numbers(struct vtbc_reader *r, const char *path, const json_t *obj,
                        const char *const *keys, int n, double *values, const char *const *extra,
                        int n_extra, int nullable_key)
{
    const char *all[VTBC_MAX_KEYS + 8];
    int m = 0;
    for (int j = 0; j < n; ++j) all[m++] = keys[j];
    for (int j = 0; j < n_extra; ++j) all[m++] = extra[j];
    struct numbers_dst d = {values, n, nullable_key};
    return read_keys(r, path, obj, all, m, number_key, &d);
}

static int read_vehicle(struct vtbc_reader *r, const char *path, const json_t *obj, double *values)
{
    return read_numbers(r, path, obj, KEYS(VTB_KEYS_VEHICLE), values, NULL, 0, -1);
}

static int read_cars(struct vtbc_reader *r, struct vtb_case *c, const json_t *cars,
                     const double *base)
{
    if (want(r, "cars", cars, JSON_ARRAY, "an array of cars") != 0) return -1;
    size_t n = json_array_size(cars);
    if (n > VTB_MAX_CARS)
        return vtbc_fail(r, "cars", "must hold 0..%d cars, got %zu", VTB_MAX_CARS, n);
    struct vtbc_car first = c->car[0];
    for (size_t k = 0; k < n; ++k) {
        char p[64];
        snprintf(p, sizeof p, "cars[%zu]", k);
        const json_t *o = json_array_get(cars, k);
        if (want(r, p, o, JSON_OBJECT, "an object") != 0) return -1;
        struct vtbc_car *car = &c->car[k];
        if (k >= (size_t)c->n_cars) *car = first;
        memcpy(car->vehicle, base, sizeof car->vehicle);
        static const char *const keys[] = {"vehicle", "torque", "brake_delay"};
        const char *key;
        json_t *v;
        json_object_foreach((json_t *)o, key, v)
        {
            char q[128];
            snprintf(q, sizeof q, "%s.%s", p, key);
            int j = vtbc_key_index(key, keys, 3);
            if (j < 0) return unknown(r, q, keys, 3);
            if (j == 0 && read_vehicle(r, q, v, car->vehicle) != 0) return -1;
            if (j == 1 && number(r, q, v, &car->torque) != 0) return -1;
            if (j == 2 && number(r, q, v, &car->brake_delay) != 0) return -1;
        }
    }
    /* no car: car[0] keeps the file's vehicle (printed as "vehicle") */
    if (n == 0) memcpy(c->car[0].vehicle, base, sizeof c->car[0].vehicle);
    c->n_cars = (int)n;
    return 0;
}

static int read_couplers(struct vtbc_reader *r, struct vtb_case *c, const json_t *a)
{
    if (want(r, "couplers", a, JSON_ARRAY, "an array of couplers") != 0) return -1;
    size_t n = json_array_size(a);
    size_t need = c->n_cars > 0 ? (size_t)c->n_cars - 1 : 0;
    if (n != need && n != 1)
        return vtbc_fail(r, "couplers", "%zu coupler%s for %d car%s: give %zu (or 1 for all)", n,
                    n == 1 ? "" : "s", c->n_cars, c->n_cars == 1 ? "" : "s", need);
    double one[VTBC_MAX_KEYS], proto[VTBC_MAX_KEYS]; /* proto: what a coupler starts from */
    memcpy(proto, c->coupler[0], sizeof proto);
    memcpy(one, proto, sizeof one);
    for (size_t k = 0; k < n; ++k) {
        char p[64];
        snprintf(p, sizeof p, "couplers[%zu]", k);
        double *dst = k == 0 ? one : c->coupler[k];
        if (k > 0) memcpy(dst, proto, sizeof proto);
        if (read_numbers(r, p, json_array_get(a, k), KEYS(VTB_KEYS_COUPLER), dst, NULL, 0,
                         -1) != 0)
            return -1;
    }
    size_t m = n == 1 ? (need > 0 ? need : 1) : n;
    if (n == 1)
        for (size_t k = 0; k < m; ++k) memcpy(c->coupler[k], one, sizeof one);
    else memcpy(c->coupler[0], one, sizeof one);
    return 0;
}

int vtbc_read_array(struct vtbc_reader *r, const char *path, const void *a, size_t lo,
                    size_t hi, const char *what, size_t *n)
{
    char type[64];
    snprintf(type, sizeof type, "an array of %s", what);
    if (want(r, path, a, JSON_ARRAY, type) != 0) return -1;
    *n = json_array_size(a);
    if (lo == 0 && *n > hi) return vtbc_fail(r, path, "at most %zu %s, got %zu", hi, what, *n);
    if (*n < lo || *n > hi)
        return vtbc_fail(r, path, "must hold %zu..%zu %s, got %zu", lo, hi, what, *n);
    return 0;
}

static const char *const resistance_keys[] = {"law", "u0", "unloaded", "loaded"};

static int resistance_key(struct vtbc_reader *r, const char *path, int j, const json_t *v,
                          void *dst)
{
    struct vtbc_resistance *res = dst;
    if (j == 0) return choice(r, path, v, resistance_law_names, 2, &res->law);
    double *x[] = {NULL, &res->u0, &res->unloaded, &res->loaded};
    return number(r, path, v, x[j]);
}

/* A resistance object over *res: the keys given replace its values. */
static int read_resistance(struct vtbc_reader *r, const char *path, const json_t *o,
                           struct vtbc_resistance *res)
{
    return read_keys(r, path, o, resistance_keys, 4, resistance_key, res);
}

/* What a zone or a load object gave: x_begin and x_end, both required. */
struct ranged {
    void *item;
    int have_begin, have_end;
};

static const char *const zone_keys[] = {"x_begin", "x_end", "resistance",
                                        "rail_temperature_change"};

static int zone_key(struct vtbc_reader *r, const char *path, int j, const json_t *v, void *dst)
{
    struct ranged *g = dst;
    struct vtbc_zone *z = g->item;
    if (j == 0) g->have_begin = 1;
    if (j == 1) g->have_end = 1;
    if (j == 2) {
        z->has_resistance = 1;
        return read_resistance(r, path, v, &z->resistance);
    }
    z->has_temperature |= j == 3;
    double *x[] = {&z->x_begin, &z->x_end, NULL, &z->rail_temperature_change};
    return number(r, path, v, x[j]);
}

static const char *const load_keys[] = {"x_begin", "x_end", "qx", "qz", "moving", "ramp"};

static int load_key(struct vtbc_reader *r, const char *path, int j, const json_t *v, void *dst)
{
    struct ranged *g = dst;
    struct vtbc_load *l = g->item;
    if (j == 0) g->have_begin = 1;
    if (j == 1) g->have_end = 1;
    if (j == 4) {
        double moving = 0.0;
        if (!json_is_boolean(v) && !json_is_number(v))
            return vtbc_fail(r, path, "must be true or false, got %s", type_name(v));
        if (number(r, path, v, &moving) != 0) return -1;
        if (moving != 0.0 && moving != 1.0)
            return vtbc_fail(r, path, "must be true or false (or 1/0), got %.17g", moving);
        l->moving = moving != 0.0;
        return 0;
    }
    double *x[] = {&l->x_begin, &l->x_end, &l->qx, &l->qz, NULL, &l->ramp};
    return number(r, path, v, x[j]);
}

/* An array of zones or loads: element k of `size` bytes at items + k size,
 * cleared (then `proto` copied over it if not NULL) and read by fn. */
static int read_ranged(struct vtbc_reader *r, const char *path, const json_t *a, size_t max,
                       const char *what, const char *const *keys, int n_keys, key_reader fn,
                       void *items, size_t size, const void *proto, size_t *n)
{
    if (vtbc_read_array(r, path, a, 0, max, what, n) != 0) return -1;
    for (size_t k = 0; k < *n; ++k) {
        char p[64];
        snprintf(p, sizeof p, "%s[%zu]", path, k);
        struct ranged g = {(char *)items + k * size, 0, 0};
        memset(g.item, 0, size);
        if (proto != NULL) memcpy(g.item, proto, size);
        if (read_keys(r, p, json_array_get(a, k), keys, n_keys, fn, &g) != 0) return -1;
        if (!g.have_begin || !g.have_end) return vtbc_fail(r, p, "needs x_begin and x_end (m)");
    }
    return 0;
}

/* track.tunnels (running resistance): x_begin and x_end required, factor
 * 1 unless given. */
static const char *const tunnel_keys[] = {"x_begin", "x_end", "factor"};

static int tunnel_key(struct vtbc_reader *r, const char *path, int j, const json_t *v, void *dst)
{
    struct ranged *g = dst;
    struct vtbc_tunnel *t = g->item;
    if (j == 0) g->have_begin = 1;
    if (j == 1) g->have_end = 1;
    double *x[] = {&t->x_begin, &t->x_end, &t->factor};
    return number(r, path, v, x[j]);
}

static int read_tunnels(struct vtbc_reader *r, struct vtb_case *c, const json_t *a)
{
    const struct vtbc_tunnel proto = {0.0, 0.0, 1.0};
    size_t n;
    if (read_ranged(r, "track.tunnels", a, VTBC_MAX_TUNNELS, "tunnels", tunnel_keys, 3,
                    tunnel_key, c->tunnel, sizeof c->tunnel[0], &proto, &n) != 0)
        return -1;
    c->n_tunnels = (int)n;
    return 0;
}

/* track.zones: each zone's resistance starts from the track's. */
static int read_zones(struct vtbc_reader *r, struct vtb_case *c, const json_t *a)
{
    struct vtbc_zone proto;
    memset(&proto, 0, sizeof proto);
    proto.resistance = c->resistance;
    size_t n;
    if (read_ranged(r, "track.zones", a, VTBC_MAX_ZONES, "zones", zone_keys, 4, zone_key,
                    c->zone, sizeof c->zone[0], &proto, &n) != 0)
        return -1;
    for (size_t k = 0; k < n; ++k)
        if (!c->zone[k].has_resistance && !c->zone[k].has_temperature) {
            char p[64];
            snprintf(p, sizeof p, "track.zones[%zu]", k);
            return vtbc_fail(r, p, "give resistance, rail_temperature_change or both");
        }
    c->n_zones = (int)n;
    return 0;
}

/* loads: x_begin and x_end required, qx, qz 0, moving false, ramp 0. */
static int read_loads(struct vtbc_reader *r, struct vtb_case *c, const json_t *a)
{
    size_t n;
    if (read_ranged(r, "loads", a, VTBC_MAX_LOADS, "loads", load_keys, 6, load_key, c->load,
                    sizeof c->load[0], NULL, &n) != 0)
        return -1;
    c->n_loads = (int)n;
    return 0;
}

static int read_track(struct vtbc_reader *r, struct vtb_case *c, const json_t *o)
{
    static const char *const extra[] = {"kind",       "gradient", "irregularity", "monitors",
                                        "resistance", "zones",    "tunnels"};
    if (want(r, "track", o, JSON_OBJECT, "an object") != 0) return -1;
    const json_t *v;
    if ((v = json_object_get(o, "kind")) != NULL &&
        choice(r, "track.kind", v, kind_names, 3, &c->track_kind) != 0)
        return -1;
    if (read_numbers(r, "track", o, KEYS(VTB_KEYS_TRACK), c->track, extra, 7,
                     VTB_TRACK_LENGTH) != 0)
        return -1;
    /* the track's law before the zones, which start from it */
    if ((v = json_object_get(o, "resistance")) != NULL &&
        read_resistance(r, "track.resistance", v, &c->resistance) != 0)
        return -1;
    if ((v = json_object_get(o, "zones")) != NULL && read_zones(r, c, v) != 0) return -1;
    if ((v = json_object_get(o, "tunnels")) != NULL && read_tunnels(r, c, v) != 0) return -1;
    if ((v = json_object_get(o, "gradient")) != NULL) {
        if (json_is_number(v)) {
            c->n_segments = 1;
            c->segment_x[0] = 0.0;
            c->segment_permille[0] = json_number_value(v);
        } else {
            if (want(r, "track.gradient", v, JSON_ARRAY,
                     "a number (per mille) or an array of [chainage, per mille]") != 0)
                return -1;
            size_t n = json_array_size(v);
            if (n < 1 || n > VTBC_MAX_SEGMENTS)
                return vtbc_fail(r, "track.gradient", "must hold 1..%d segments, got %zu",
                            VTBC_MAX_SEGMENTS, n);
            for (size_t k = 0; k < n; ++k) {
                char p[64];
                snprintf(p, sizeof p, "track.gradient[%zu]", k);
                const json_t *s = json_array_get(v, k);
                if (!json_is_array(s) || json_array_size(s) != 2)
                    return vtbc_fail(r, p, "must be [chainage m, gradient per mille], got %s",
                                type_name(s));
                if (number(r, p, json_array_get(s, 0), &c->segment_x[k]) != 0 ||
                    number(r, p, json_array_get(s, 1), &c->segment_permille[k]) != 0)
                    return -1;
            }
            c->n_segments = (int)n;
        }
    }
    if ((v = json_object_get(o, "irregularity")) != NULL) {
        static const char *const keys[] = {"spectrum", "short_wave", "seed", "profile_length"};
        if (want(r, "track.irregularity", v, JSON_OBJECT, "an object") != 0) return -1;
        const char *key;
        json_t *x;
        json_object_foreach((json_t *)v, key, x)
        {
            char p[128];
            snprintf(p, sizeof p, "track.irregularity.%s", key);
            int j = vtbc_key_index(key, keys, 4);
            if (j < 0) return unknown(r, p, keys, 4);
            if (j == 0) {
                if (want(r, p, x, JSON_STRING, "a string") != 0) return -1;
                int sp = vtbc_spectrum_parse(json_string_value(x));
                if (sp == -2)
                    return vtbc_fail(r, p,
                                "must be none, german-low, german-high or fra-1..fra-6, got "
                                "\"%s\"",
                                json_string_value(x));
                c->spectrum = sp;
            } else if (j == 1) {
                if (vtbc_read_bool(r, p, x, &c->short_wave) != 0) return -1;
            } else if (j == 2) {
                if (number(r, p, x, &c->seed) != 0) return -1;
                if (!(c->seed >= 0 && c->seed == floor(c->seed) && c->seed <= 9e15))
                    return vtbc_fail(r, p, "must be a whole number >= 0, got %.17g", c->seed);
            } else {
                if (number(r, p, x, &c->profile_length) != 0) return -1;
                if (!(c->profile_length > 0.0) || c->profile_length > 1e6)
                    return vtbc_fail(r, p, "must be in (0, 1e6] m, got %.17g", c->profile_length);
            }
        }
    }
    if ((v = json_object_get(o, "monitors")) != NULL) {
        if (want(r, "track.monitors", v, JSON_ARRAY, "an array of chainages") != 0) return -1;
        size_t n = json_array_size(v);
        if (n > VTBC_MAX_MONITORS)
            return vtbc_fail(r, "track.monitors", "at most %d monitors, got %zu", VTBC_MAX_MONITORS,
                             n);
        for (size_t k = 0; k < n; ++k) {
            char p[64];
            snprintf(p, sizeof p, "track.monitors[%zu]", k);
            if (number(r, p, json_array_get(v, k), &c->monitor[k]) != 0) return -1;
        }
        c->n_monitors = (int)n;
    }
    return 0;
}

static int read_contact(struct vtbc_reader *r, struct vtb_case *c, const json_t *o)
{
    static const char *const extra[] = {"law", "surface"};
    if (want(r, "contact", o, JSON_OBJECT, "an object") != 0) return -1;
    const json_t *v;
    if ((v = json_object_get(o, "surface")) != NULL) { /* the preset first, keys over it */
        int surface;
        if (choice(r, "contact.surface", v, surface_names, 2, &surface) != 0) return -1;
        if (vtbc_set_surface(c, surface) != 0) return vtbc_fail(r, "contact.surface", "refused");
    }
    if ((v = json_object_get(o, "law")) != NULL &&
        choice(r, "contact.law", v, law_names, 2, &c->law) != 0)
        return -1;
    return read_numbers(r, "contact", o, KEYS(VTB_KEYS_CONTACT), c->contact, extra, 2, -1);
}

static int read_run(struct vtbc_reader *r, struct vtb_case *c, const json_t *o)
{
    static const char *const keys[] = {"t_max", "distance_max", "sample_rate", "out", "mode"};
    if (want(r, "run", o, JSON_OBJECT, "an object") != 0) return -1;
    const char *key;
    json_t *v;
    json_object_foreach((json_t *)o, key, v)
    {
        char p[128];
        snprintf(p, sizeof p, "run.%s", key);
        int j = vtbc_key_index(key, keys, 5);
        if (j < 0) return unknown(r, p, keys, 5);
        double *dst[] = {&c->t_max, &c->distance_max, &c->sample_rate};
        if (j < 3) {
            if (number(r, p, v, dst[j]) != 0) return -1;
        } else if (j == 4) {
            if (choice(r, p, v, mode_names, 2, &c->static_mode) != 0) return -1;
        } else if (json_is_null(v)) {
            c->out[0] = '\0';
        } else {
            if (want(r, p, v, JSON_STRING, "a directory name or null") != 0) return -1;
            if (json_string_length(v) >= sizeof c->out || json_string_length(v) == 0)
                return vtbc_fail(r, p, "must be 1..%zu characters", sizeof c->out - 1);
            snprintf(c->out, sizeof c->out, "%s", json_string_value(v));
        }
    }
    if (!(c->sample_rate > 0.0)) return vtbc_fail(r, "run.sample_rate", "must be > 0 Hz");
    if (!(c->t_max >= 0.0)) return vtbc_fail(r, "run.t_max", "must be >= 0 s");
    if (!(c->distance_max >= 0.0)) return vtbc_fail(r, "run.distance_max", "must be >= 0 m");
    return 0;
}

int vtbc_from_json(struct vtb_case *c, const char *text, size_t length, char *err, size_t n_err)
{
    struct vtbc_reader r = {err, n_err};
    json_error_t je;
    json_t *root = json_loadb(text, length, JSON_REJECT_DUPLICATES | JSON_DECODE_INT_AS_REAL, &je);
    if (root == NULL) {
        vtbc_say(err, n_err, "line %d column %d: %s", je.line, je.column, je.text);
        return -1;
    }
    int rc = 0;
    if (!json_is_object(root)) {
        rc = vtbc_fail(&r, "(top level)", "must be an object, got %s", type_name(root));
        goto done;
    }
    static const char *const top[] = {"vehicle", "cars",  "couplers", "track", "contact",
                                      "integrator", "brake", "run", "loads", "format",
                                      "structures", "staged"};
    const char *key;
    json_t *v;
    json_object_foreach(root, key, v)
    {
        if (vtbc_key_index(key, top, 12) < 0) {
            rc = unknown(&r, key, top, 12);
            goto done;
        }
    }
    if ((v = json_object_get(root, "format")) != NULL &&
        (!json_is_string(v) || (strcmp(json_string_value(v), VTBC_FORMAT) != 0 &&
                              strcmp(json_string_value(v), VTBC_FORMAT_RESOLVED) != 0))) {
        rc = vtbc_fail(&r, "format", "must be \"%s\"", VTBC_FORMAT);
        goto done;
    }
    double base[VTBC_MAX_KEYS];
    memcpy(base, c->car[0].vehicle, sizeof base);
    if ((v = json_object_get(root, "vehicle")) != NULL &&
        (rc = read_vehicle(&r, "vehicle", v, base)) != 0)
        goto done;
    if ((v = json_object_get(root, "cars")) != NULL) {
        if ((rc = read_cars(&r, c, v, base)) != 0) goto done;
    } else {
        for (int k = 0; k < c->n_cars; ++k) memcpy(c->car[k].vehicle, base, sizeof base);
    }
    if ((v = json_object_get(root, "couplers")) != NULL && (rc = read_couplers(&r, c, v)) != 0)
        goto done;
    if ((v = json_object_get(root, "track")) != NULL && (rc = read_track(&r, c, v)) != 0)
        goto done;
    if ((v = json_object_get(root, "contact")) != NULL && (rc = read_contact(&r, c, v)) != 0)
        goto done;
    if ((v = json_object_get(root, "integrator")) != NULL &&
        (rc = read_numbers(&r, "integrator", v, KEYS(VTB_KEYS_OPTION), c->option, NULL, 0,
                           VTB_OPT_START_CHAINAGE)) != 0)
        goto done;
    if ((v = json_object_get(root, "brake")) != NULL &&
        (rc = read_numbers(&r, "brake", v, KEYS(VTB_KEYS_BRAKE), c->brake, NULL, 0, -1)) != 0)
        goto done;
    if ((v = json_object_get(root, "run")) != NULL && (rc = read_run(&r, c, v)) != 0) goto done;
    if ((v = json_object_get(root, "loads")) != NULL && (rc = read_loads(&r, c, v)) != 0) goto done;
    rc = vtbc_structures_from_json(&c->structures, json_object_get(root, "structures"),
                                   json_object_get(root, "staged"), err, n_err);
done:
    json_decref(root);
    return rc;
}

int vtbc_load_file(struct vtb_case *c, const char *path, char *err, size_t n_err)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        vtbc_say(err, n_err, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (buf == NULL) break;
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap || cap >= ((size_t)1 << 26)) break;
        char *more = realloc(buf, cap * 2);
        if (more == NULL) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = more;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (buf == NULL || bad) {
        free(buf);
        vtbc_say(err, n_err, "cannot read %s", path);
        return -1;
    }
    char msg[768];
    int rc = vtbc_from_json(c, buf, n, msg, sizeof msg);
    free(buf);
    if (rc != 0) vtbc_say(err, n_err, "%s: %s", path, msg);
    return rc;
}

/* ---- resolution --------------------------------------------------------- */

/* Leading car's body centre minus the last car's at the start, m. */
static double train_offset(int n, const double *length)
{
    if (n < 2) return 0.0; /* one car, or the track alone */
    int same = 1;
    for (int k = 1; k < n; ++k) same &= length[k] == length[0];
    if (same) return (double)(n - 1) * length[0];
    double d = 0.0;
    for (int k = 1; k < n; ++k) d += 0.5 * (length[k - 1] + length[k]);
    return d;
}

/* The library's margin of track on each side of a train's wheels on the
 * ring (docs/MODEL.md section 10), m. */
#define RING_MARGIN 20.0

/* The shortest ring of whole support spacings holding a wheel span plus the
 * margin each side: the library rejects a ring shorter than that. */
static double ring_for_train(double span, double spacing)
{
    double need = span + 2.0 * RING_MARGIN;
    double n = ceil(need / spacing);
    /* past 2^52 spacings n + 1 rounds to n: no whole count to find, and the
     * library refuses a ring that long anyway */
    if (!(n < 0x1p52)) return n * spacing;
    if ((n - 1.0) * spacing >= need) n -= 1.0; /* need / spacing rounded up past a whole */
    while (n * spacing < need) n += 1.0;
    return n * spacing;
}

void vtbc_train_layout(int n, const double *length, const double *lc, const double *lt,
                       double spacing, double *offset, double *start, double *ring)
{
    const int last = n > 0 ? n - 1 : 0; /* no car: car 0 stands for the train it lacks */
    const double train = train_offset(n, length);
    const double span = lc[0] + lt[0] + lc[last] + lt[last] + train;
    if (offset != NULL) *offset = train;
    if (start != NULL) *start = VTBC_START_CHAINAGE + train;
    if (ring != NULL) *ring = n > 1 ? ring_for_train(span, spacing) : NAN;
}

/* vtbc_train_layout() of a case's cars. */
static void case_layout(const struct vtb_case *c, double *offset, double *start, double *ring)
{
    double length[VTB_MAX_CARS], lc[VTB_MAX_CARS], lt[VTB_MAX_CARS];
    for (int k = 0; k < (c->n_cars > 0 ? c->n_cars : 1); ++k) {
        length[k] = c->car[k].vehicle[VTB_VEHICLE_LENGTH];
        lc[k] = c->car[k].vehicle[VTB_VEHICLE_LC];
        lt[k] = c->car[k].vehicle[VTB_VEHICLE_LT];
    }
    vtbc_train_layout(c->n_cars, length, lc, lt, c->track[VTB_TRACK_SPACING], offset, start,
                      ring);
}

int vtbc_resolve(struct vtb_case *c, char *err, size_t n_err)
{
    /* no car: car[0] (the case's vehicle) stands for the train it lacks */
    const struct vtbc_car *front = &c->car[0];
    double train, start_default, ring;
    case_layout(c, &train, &start_default, &ring);
    if (isnan(c->track[VTB_TRACK_LENGTH])) {
        double length_default = c->track_kind == VTB_TRACK_LONG ? 1200.0 : 120.0;
        if (c->track_kind == VTB_TRACK_CIRCULAR && c->n_cars > 1) length_default = ring;
        c->track[VTB_TRACK_LENGTH] = length_default;
    }
    if (isnan(c->option[VTB_OPT_START_CHAINAGE])) c->option[VTB_OPT_START_CHAINAGE] = start_default;
    if (c->n_cars == 0 && c->track_kind == VTB_TRACK_RIGID) {
        vtbc_say(err, n_err, "cars: no vehicle (cars: []) needs a circular or long track, not rigid");
        return -1;
    }
    if (c->static_mode && c->track_kind == VTB_TRACK_RIGID) {
        vtbc_say(err, n_err, "run.mode: a static run solves the track: give a circular or long track");
        return -1;
    }
    if (c->n_cars == 0 && c->distance_max > 0.0) {
        vtbc_say(err, n_err, "run.distance_max: there is no vehicle to travel (cars: []): use run.t_max");
        return -1;
    }
    for (int k = 0; c->n_cars == 0 && k < c->n_loads; ++k)
        if (c->load[k].moving) {
            vtbc_say(err, n_err, "loads[%d].moving: a moving load moves with the leading car, and "
                "there is none (cars: [])", k);
            return -1;
        }
    const double start = c->option[VTB_OPT_START_CHAINAGE];
    const double length = c->track[VTB_TRACK_LENGTH];
    if (c->track_kind == VTB_TRACK_LONG && c->n_cars > 1 &&
        !(start + front->vehicle[VTB_VEHICLE_LC] + front->vehicle[VTB_VEHICLE_LT] < length)) {
        vtbc_say(err, n_err,
            "track.length: a train of %d cars starts with its front wheel at %g m (its last "
            "car's body centre at %g m), beyond the %g m long track: give a longer track",
            c->n_cars, start + front->vehicle[VTB_VEHICLE_LC] + front->vehicle[VTB_VEHICLE_LT],
            start - train, length);
        return -1;
    }
    return 0;
}

/* ---- JSON out ----------------------------------------------------------- */

/* Whether key k of a set is a switch (VTB_KEY_SWITCH): printed as
 * true/false (read as booleans or 1/0). */
static int is_switch(int set, int k)
{
    int flags = 0;
    return vtb_key_describe(set, k, NULL, NULL, NULL, NULL, NULL, &flags) == VTB_OK &&
           (flags & VTB_KEY_SWITCH) != 0;
}

/* Key k of a set's value v: a boolean for a switch that holds 0 or 1, null
 * for NaN, else a number. */
static json_t *value_json(int set, int k, double v)
{
    if (is_switch(set, k) && (v == 0.0 || v == 1.0)) return json_boolean(v == 1.0);
    return isnan(v) ? json_null() : json_real(v);
}

/* The keys of a set (the library's names) into o: every key (ref NULL),
 * or where v[k] differs from ref[k]. */
static json_t *add_numbers(json_t *o, int set, const double *v, const double *ref)
{
    for (int k = 0; k < vtbc_key_count(set); ++k)
        if (ref == NULL || memcmp(&v[k], &ref[k], sizeof v[k]) != 0)
            json_object_set_new(o, vtbc_key_name(set, k), value_json(set, k, v[k]));
    return o;
}

static json_t *numbers(int set, const double *v, const double *ref)
{
    return add_numbers(json_object(), set, v, ref);
}

/* o[key] = v, or drops v where it is an empty object and `edit` is set. */
static void set_block(json_t *o, const char *key, json_t *v, int edit)
{
    if (edit && json_is_object(v) && json_object_size(v) == 0) json_decref(v);
    else json_object_set_new(o, key, v);
}

static int same(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* A resistance object: every key, or (ref) where it differs from ref. */
static json_t *resistance_json(const struct vtbc_resistance *r, const struct vtbc_resistance *ref)
{
    json_t *o = json_object();
    if (ref == NULL || r->law != ref->law)
        json_object_set_new(o, "law", json_string(resistance_law_names[r->law]));
    const double v[] = {r->u0, r->unloaded, r->loaded};
    const double w[] = {ref ? ref->u0 : 0, ref ? ref->unloaded : 0, ref ? ref->loaded : 0};
    for (int k = 0; k < 3; ++k)
        if (ref == NULL || !same(v[k], w[k]))
            json_object_set_new(o, resistance_keys[k + 1], json_real(v[k]));
    return o;
}

/* The shortest of %.15g, %.16g, %.17g that reads back as v, with ".0" on a
 * whole number (so that it reads as one in any language). */
static void shortest(char *buf, size_t n, double v)
{
    for (int p = 15; p <= 17; ++p) {
        snprintf(buf, n, "%.*g", p, v);
        if (strtod(buf, NULL) == v) break;
    }
    if (strpbrk(buf, ".eEni") == NULL && strlen(buf) + 2 < n) strcat(buf, ".0");
}

/* v as JSON text at the given depth: objects one key a line, indented two
 * spaces a level; arrays of numbers, strings and booleans on one line. */
static int emit(FILE *f, const json_t *v, int depth)
{
    if (json_is_object(v) || json_is_array(v)) {
        const int object = json_is_object(v);
        const size_t n = object ? json_object_size(v) : json_array_size(v);
        /* flat: an array of scalars, or an object of scalars in an array */
        int flat = !object || depth >= 2;
        const char *key;
        json_t *x;
        if (object) {
            json_object_foreach((json_t *)v, key, x) flat &= !json_is_object(x) && !json_is_array(x);
        } else {
            for (size_t k = 0; flat && k < n; ++k) {
                x = json_array_get(v, k);
                flat = !json_is_object(x) && !json_is_array(x);
            }
        }
        if (n == 0) return fputs(object ? "{}" : "[]", f) < 0 ? -1 : 0;
        fputc(object ? '{' : '[', f);
        size_t k = 0;
        if (object) {
            json_object_foreach((json_t *)v, key, x)
            {
                json_t *js = json_string(key);
                char *name = js != NULL ? json_dumps(js, JSON_ENCODE_ANY) : NULL;
                json_decref(js);
                if (flat) fprintf(f, "%s%s: ", k++ ? ", " : "", name ? name : "\"\"");
                else fprintf(f, "%s\n%*s%s: ", k++ ? "," : "", 2 * depth + 2, "",
                             name ? name : "\"\"");
                free(name);
                if (emit(f, x, depth + 1) != 0) return -1;
            }
        } else {
            for (k = 0; k < n; ++k) {
                if (flat) fputs(k ? ", " : "", f);
                else fprintf(f, "%s\n%*s", k ? "," : "", 2 * depth + 2, "");
                if (emit(f, json_array_get(v, k), depth + 1) != 0) return -1;
            }
        }
        if (!flat) fprintf(f, "\n%*s", 2 * depth, "");
        return fputc(object ? '}' : ']', f) == EOF ? -1 : 0;
    }
    if (json_is_integer(v))
        return fprintf(f, "%" JSON_INTEGER_FORMAT, json_integer_value(v)) < 0 ? -1 : 0;
    if (json_is_real(v)) {
        char buf[64];
        const double x = json_number_value(v);
        if (!isfinite(x)) return fputs("null", f) < 0 ? -1 : 0;
        shortest(buf, sizeof buf, x);
        return fputs(buf, f) < 0 ? -1 : 0;
    }
    char *text = json_dumps(v, JSON_ENCODE_ANY);
    if (text == NULL) return -1;
    int rc = fputs(text, f) < 0 ? -1 : 0;
    free(text);
    return rc;
}

/* The case as a jansson tree: every value (resolved), or (edit) the
 * choices by name and each value only where it differs from `ref`, the
 * defaults with the case's surface preset.  A new top-level block plugs in
 * here and in vtbc_from_json(). */
static json_t *case_tree(const struct vtb_case *c, const struct vtb_case *ref, int edit)
{
    json_t *root = json_object();
    json_object_set_new(root, "format", json_string(edit ? VTBC_FORMAT : VTBC_FORMAT_RESOLVED));
    const double *ref_vehicle = edit ? ref->car[0].vehicle : NULL;
    set_block(root, "vehicle",
              numbers(VTB_KEYS_VEHICLE, c->car[0].vehicle, ref_vehicle),
              edit);
    json_t *cars = json_array();
    for (int k = 0; k < c->n_cars; ++k) {
        json_t *o = json_object();
        if (!edit || !same(c->car[k].torque, ref->car[0].torque))
            json_object_set_new(o, "torque", json_real(c->car[k].torque));
        if (!edit || !same(c->car[k].brake_delay, ref->car[0].brake_delay))
            json_object_set_new(o, "brake_delay", json_real(c->car[k].brake_delay));
        json_t *diff = numbers(VTB_KEYS_VEHICLE, c->car[k].vehicle, c->car[0].vehicle);
        if (json_object_size(diff) > 0) json_object_set_new(o, "vehicle", diff);
        else json_decref(diff);
        json_array_append_new(cars, o);
    }
    json_object_set_new(root, "cars", cars);
    json_t *couplers = json_array();
    if (!edit) {
        for (int k = 0; k + 1 < c->n_cars; ++k)
            json_array_append_new(couplers, numbers(VTB_KEYS_COUPLER, c->coupler[k], NULL));
    } else {
        /* one for all where they are the same (any number of cars takes
         * it), else each; a coupler only where it differs from a fresh one */
        int all_same = 1, n = c->n_cars > 1 ? c->n_cars - 1 : 1;
        for (int k = 1; k < n; ++k)
            all_same &= memcmp(c->coupler[k], c->coupler[0], sizeof c->coupler[0]) == 0;
        for (int k = 0; k < (all_same ? 1 : n); ++k)
            json_array_append_new(couplers, numbers(VTB_KEYS_COUPLER, c->coupler[k], ref->coupler[0]));
        if (all_same && json_object_size(json_array_get(couplers, 0)) == 0)
            json_array_clear(couplers);
    }
    if (edit && json_array_size(couplers) == 0) json_decref(couplers);
    else json_object_set_new(root, "couplers", couplers);

    json_t *track = json_object();
    if (!edit || c->track_kind != ref->track_kind)
        json_object_set_new(track, "kind", json_string(kind_names[c->track_kind]));
    add_numbers(track, VTB_KEYS_TRACK, c->track, edit ? ref->track : NULL);
    if (edit && isnan(c->track[VTB_TRACK_LENGTH])) json_object_del(track, "length");
    json_t *grad;
    /* same(), not ==: a -0.0 the reader kept must print (the resolved case shows it) */
    if (edit && c->n_segments == 1 && same(c->segment_x[0], 0.0)) {
        grad = !same(c->segment_permille[0], 0.0) ? json_real(c->segment_permille[0]) : NULL;
    } else {
        grad = json_array();
        for (int k = 0; k < c->n_segments; ++k)
            json_array_append_new(grad,
                                  json_pack("[f, f]", c->segment_x[k], c->segment_permille[k]));
    }
    if (grad != NULL) json_object_set_new(track, "gradient", grad);
    json_t *irr = json_object();
    if (!edit || c->spectrum != ref->spectrum)
        json_object_set_new(irr, "spectrum", json_string(vtbc_spectrum_name(c->spectrum)));
    if (!edit || c->short_wave != ref->short_wave)
        json_object_set_new(irr, "short_wave", json_boolean(c->short_wave));
    if (!edit || !same(c->seed, ref->seed))
        json_object_set_new(irr, "seed", json_integer((json_int_t)c->seed));
    if (!edit || !same(c->profile_length, ref->profile_length))
        json_object_set_new(irr, "profile_length", json_real(c->profile_length));
    set_block(track, "irregularity", irr, edit);
    json_t *mon = json_array();
    for (int k = 0; k < c->n_monitors; ++k) json_array_append_new(mon, json_real(c->monitor[k]));
    if (edit && c->n_monitors == 0) json_decref(mon);
    else json_object_set_new(track, "monitors", mon);
    set_block(track, "resistance", resistance_json(&c->resistance, edit ? &ref->resistance : NULL),
              edit);
    json_t *zones = json_array();
    for (int k = 0; k < c->n_zones; ++k) {
        const struct vtbc_zone *z = &c->zone[k];
        json_t *o = json_pack("{s:f, s:f}", "x_begin", z->x_begin, "x_end", z->x_end);
        /* a zone's law starts from the track's */
        if (z->has_resistance)
            json_object_set_new(o, "resistance",
                                resistance_json(&z->resistance, edit ? &c->resistance : NULL));
        if (z->has_temperature)
            json_object_set_new(o, "rail_temperature_change", json_real(z->rail_temperature_change));
        json_array_append_new(zones, o);
    }
    if (edit && c->n_zones == 0) json_decref(zones);
    else json_object_set_new(track, "zones", zones);
    json_t *tunnels = json_array();
    for (int k = 0; k < c->n_tunnels; ++k)
        json_array_append_new(tunnels, json_pack("{s:f, s:f, s:f}", "x_begin", c->tunnel[k].x_begin,
                                                 "x_end", c->tunnel[k].x_end, "factor",
                                                 c->tunnel[k].factor));
    if (edit && c->n_tunnels == 0) json_decref(tunnels);
    else json_object_set_new(track, "tunnels", tunnels);
    set_block(root, "track", track, edit);

    json_t *loads = json_array();
    for (int k = 0; k < c->n_loads; ++k) {
        const struct vtbc_load *l = &c->load[k];
        json_t *o = json_pack("{s:f, s:f}", "x_begin", l->x_begin, "x_end", l->x_end);
        const double v[] = {l->qx, l->qz};
        for (int j = 0; j < 2; ++j)
            if (!edit || !same(v[j], 0.0)) json_object_set_new(o, load_keys[j + 2], json_real(v[j]));
        if (!edit || l->moving) json_object_set_new(o, "moving", json_boolean(l->moving));
        if (!edit || !same(l->ramp, 0.0)) json_object_set_new(o, "ramp", json_real(l->ramp));
        json_array_append_new(loads, o);
    }
    if (edit && c->n_loads == 0) json_decref(loads);
    else json_object_set_new(root, "loads", loads);
    vtbc_structures_to_json(&c->structures, root);
    json_t *contact = json_object();
    if (!edit || c->law != ref->law)
        json_object_set_new(contact, "law", json_string(law_names[c->law]));
    /* the preset by name, always: the keys below are what differs from it */
    json_object_set_new(contact, "surface", json_string(surface_names[c->surface]));
    add_numbers(contact, VTB_KEYS_CONTACT, c->contact, edit ? ref->contact : NULL);
    json_object_set_new(root, "contact", contact);
    json_t *options = numbers(VTB_KEYS_OPTION, c->option, edit ? ref->option : NULL);
    if (edit && isnan(c->option[VTB_OPT_START_CHAINAGE]))
        json_object_del(options, "start_chainage");
    set_block(root, "integrator", options, edit);
    set_block(root, "brake",
              numbers(VTB_KEYS_BRAKE, c->brake, edit ? ref->brake : NULL),
              edit);
    json_t *run = json_object();
    static const char *const run_keys[] = {"t_max", "distance_max", "sample_rate"};
    const double rv[] = {c->t_max, c->distance_max, c->sample_rate};
    const double rr[] = {ref->t_max, ref->distance_max, ref->sample_rate};
    for (int k = 0; k < 3; ++k)
        if (!edit || !same(rv[k], rr[k])) json_object_set_new(run, run_keys[k], json_real(rv[k]));
    if (!edit || c->out[0] != '\0')
        json_object_set_new(run, "out", c->out[0] ? json_string(c->out) : json_null());
    if (!edit || c->static_mode != ref->static_mode)
        json_object_set_new(run, "mode", json_string(mode_names[c->static_mode]));
    set_block(root, "run", run, edit);
    return root;
}

char *vtbc_to_json(const struct vtb_case *c, int form)
{
    static const struct vtb_case zero;
    struct vtb_case *ref = malloc(sizeof *ref); /* large: not on the stack */
    if (ref == NULL) return NULL;
    *ref = zero;
    const int edit = form == VTBC_PRINT_EDIT;
    if (edit && (vtbc_defaults(ref, NULL, 0) != 0 || vtbc_set_surface(ref, c->surface) != 0)) {
        free(ref);
        return NULL;
    }
    json_t *root = case_tree(c, ref, edit);
    free(ref);
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    int rc = f != NULL ? emit(f, root, 0) : -1;
    json_decref(root);
    if (f != NULL && fclose(f) != 0) rc = -1;
    if (rc != 0) {
        free(text);
        return NULL;
    }
    return text;
}

/* ---- set-up ------------------------------------------------------------- */

/* The random rail profile: a medium-long-wave spectrum over 1-80 m,
 * optionally plus short wave over 0.1-1 m (seed + 1), sampled over the
 * line the run can cover: from 40 m behind the start of the last car's
 * body centre (`start`) to 40 m beyond the profile length ahead of it plus
 * the train's length (`train`).  Returns a library status. */
static int make_profile(const struct vtb_case *c, double start, double train, size_t *n,
                        double **x, double **r)
{
    double dx = c->short_wave ? 0.01 : 0.1;
    double x0 = start - 40.0, length = c->profile_length + 80.0 + train;
    if (!(length > 0.0) || length / dx > 1e8) return VTB_E_INVALID;
    *n = (size_t)ceil(length / dx) + 1;
    *x = malloc(*n * sizeof(double));
    *r = malloc(*n * sizeof(double));
    double *tmp = c->short_wave ? malloc(*n * sizeof(double)) : NULL;
    if (*x == NULL || *r == NULL || (c->short_wave && tmp == NULL)) {
        free(tmp);
        return VTB_E_NOMEM;
    }
    uint64_t seed = (uint64_t)c->seed;
    int s = VTB_OK;
    if (c->spectrum >= 0)
        s = vtb_irregularity_generate(c->spectrum, 1.0, 80.0, x0, dx, *n, seed, *r);
    else memset(*r, 0, *n * sizeof(double));
    if (s == VTB_OK && c->short_wave)
        s = vtb_irregularity_generate(VTB_SPECTRUM_SHORT_WAVE, 0.1, 1.0, x0, dx, *n, seed + 1,
                                      tmp);
    for (size_t i = 0; i < *n; ++i) {
        (*x)[i] = x0 + dx * (double)i;
        if (tmp != NULL) (*r)[i] += tmp[i];
    }
    free(tmp);
    return s;
}

/* A status of the set-up: 2 (bad input) for a refused value, 1 else. */
static int input_status(int s)
{
    return s == VTB_E_INVALID || s == VTB_E_RANGE || s == VTB_E_KEY ? 2 : 1;
}

static int differs(double a, double b)
{
    return memcmp(&a, &b, sizeof a) != 0;
}

void vtbc_free_handles(struct vtbc_handles *h)
{
    vtbc_structures_free(h->structures); /* before the integrator it is coupled to */
    vtb_integrator_free(h->integrator);
    vtb_contact_free(h->contact);
    vtb_track_free(h->track);
    for (int k = 0; k < VTB_MAX_CARS; ++k) {
        vtb_vehicle_free(h->vehicle[k]);
        vtb_coupler_free(h->coupler[k]);
    }
    memset(h, 0, sizeof *h);
}

#define REFUSE(s, ...)                                                                            \
    do {                                                                                          \
        vtbc_say(path, n_path, __VA_ARGS__);                                                           \
        vtbc_say(err, n_err, "%s: %s", path, msg);                                                     \
        return input_status(s);                                                                   \
    } while (0)

int vtbc_build(const struct vtb_case *c, struct vtbc_handles *h, char *path, size_t n_path,
               char *err, size_t n_err)
{
    memset(h, 0, sizeof *h);
    char dummy[128];
    if (path == NULL) {
        path = dummy;
        n_path = sizeof dummy;
    }
    const char *msg;
    int s;
    h->n_cars = c->n_cars;
    for (int k = 0; k < c->n_cars; ++k) {
        if ((s = vtb_vehicle_create(&h->vehicle[k])) != VTB_OK) {
            msg = vtb_strerror(s);
            REFUSE(s, "cars[%d]", k);
        }
        for (int j = 0; j < VTBC_N_VEHICLE; ++j) {
            double now = 0.0;
            vtb_vehicle_get(h->vehicle[k], j, &now);
            if (differs(now, c->car[k].vehicle[j]) &&
                (s = vtb_vehicle_set(h->vehicle[k], j, c->car[k].vehicle[j])) != VTB_OK) {
                msg = vtb_vehicle_errmsg(h->vehicle[k]);
                if (k == 0) REFUSE(s, "vehicle.%s", vtbc_key_name(VTB_KEYS_VEHICLE, j));
                REFUSE(s, "cars[%d].vehicle.%s", k, vtbc_key_name(VTB_KEYS_VEHICLE, j));
            }
        }
    }
    for (int k = 0; k + 1 < c->n_cars; ++k) {
        if ((s = vtb_coupler_create(&h->coupler[k])) != VTB_OK) {
            msg = vtb_strerror(s);
            REFUSE(s, "couplers[%d]", k);
        }
        for (int j = 0; j < VTBC_N_COUPLER; ++j) {
            double now = 0.0;
            vtb_coupler_get(h->coupler[k], j, &now);
            if (differs(now, c->coupler[k][j]) &&
                (s = vtb_coupler_set(h->coupler[k], j, c->coupler[k][j])) != VTB_OK) {
                msg = vtb_coupler_errmsg(h->coupler[k]);
                REFUSE(s, "couplers[%d].%s", k, vtbc_key_name(VTB_KEYS_COUPLER, j));
            }
        }
    }
    if ((s = vtb_track_create(c->track_kind, &h->track)) != VTB_OK) {
        msg = vtb_strerror(s);
        REFUSE(s, "track.kind");
    }
    for (int j = 0; j < VTBC_N_TRACK; ++j) {
        double now = 0.0;
        vtb_track_get(h->track, j, &now);
        if (differs(now, c->track[j]) && (s = vtb_track_set(h->track, j, c->track[j])) != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.%s", vtbc_key_name(VTB_KEYS_TRACK, j));
        }
    }
    struct vtbc_resistance fresh;
    if ((s = vtb_track_get_resistance(h->track, &fresh.law, &fresh.u0, &fresh.unloaded,
                                      &fresh.loaded)) != VTB_OK) {
        msg = vtb_track_errmsg(h->track);
        REFUSE(s, "track.resistance");
    }
    if ((fresh.law != c->resistance.law || differs(fresh.u0, c->resistance.u0) ||
         differs(fresh.unloaded, c->resistance.unloaded) ||
         differs(fresh.loaded, c->resistance.loaded)) &&
        (s = vtb_track_set_resistance(h->track, c->resistance.law, c->resistance.u0,
                                      c->resistance.unloaded, c->resistance.loaded)) != VTB_OK) {
        msg = vtb_track_errmsg(h->track);
        REFUSE(s, "track.resistance");
    }
    for (int k = 0; k < c->n_zones; ++k) {
        const struct vtbc_zone *z = &c->zone[k];
        const struct vtbc_resistance *zr = &z->resistance;
        if (z->has_resistance &&
            (s = vtb_track_add_zone(h->track, z->x_begin, z->x_end, zr->law, zr->u0,
                                    zr->unloaded, zr->loaded, NULL)) != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.zones[%d].resistance", k);
        }
        if (z->has_temperature &&
            (s = vtb_track_add_temperature_zone(h->track, z->x_begin, z->x_end,
                                                z->rail_temperature_change, NULL)) != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.zones[%d].rail_temperature_change", k);
        }
    }
    for (int k = 0; k < c->n_tunnels; ++k) {
        const struct vtbc_tunnel *t = &c->tunnel[k];
        if ((s = vtb_track_add_tunnel(h->track, t->x_begin, t->x_end, t->factor, NULL)) != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.tunnels[%d]", k);
        }
    }
    if ((s = vtb_track_set_gradient(h->track, (size_t)c->n_segments, c->segment_x,
                                    c->segment_permille)) != VTB_OK) {
        msg = vtb_track_errmsg(h->track);
        REFUSE(s, "track.gradient");
    }
    double train;
    case_layout(c, &train, NULL, NULL);
    if (c->spectrum >= 0 || c->short_wave) {
        size_t n = 0;
        double *px = NULL, *pr = NULL;
        s = make_profile(c, c->option[VTB_OPT_START_CHAINAGE] - train, train, &n, &px, &pr);
        if (s == VTB_OK) s = vtb_track_set_irregularity(h->track, n, px, pr);
        free(px);
        free(pr);
        if (s != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.irregularity");
        }
    }
    for (int k = 0; k < c->n_monitors; ++k)
        if ((s = vtb_track_add_monitor(h->track, c->monitor[k], NULL)) != VTB_OK) {
            msg = vtb_track_errmsg(h->track);
            REFUSE(s, "track.monitors[%d]", k);
        }
    if ((s = vtb_contact_create(&h->contact)) != VTB_OK) {
        msg = vtb_strerror(s);
        REFUSE(s, "contact");
    }
    if ((s = vtb_contact_set_surface(h->contact, c->surface)) != VTB_OK) {
        msg = vtb_contact_errmsg(h->contact);
        REFUSE(s, "contact.surface");
    }
    if ((s = vtb_contact_set_law(h->contact, c->law)) != VTB_OK) {
        msg = vtb_contact_errmsg(h->contact);
        REFUSE(s, "contact.law");
    }
    for (int j = 0; j < VTBC_N_CONTACT; ++j) {
        double now = 0.0;
        vtb_contact_get(h->contact, j, &now);
        if (differs(now, c->contact[j]) &&
            (s = vtb_contact_set(h->contact, j, c->contact[j])) != VTB_OK) {
            msg = vtb_contact_errmsg(h->contact);
            REFUSE(s, "contact.%s", vtbc_key_name(VTB_KEYS_CONTACT, j));
        }
    }
    if (c->n_cars == 1) {
        s = vtb_integrator_create(h->vehicle[0], h->track, h->contact, &h->integrator);
    } else if (c->n_cars == 0) { /* the track alone */
        s = vtb_integrator_create_train(0, NULL, NULL, h->track, h->contact, &h->integrator);
    } else {
        vtb_vehicle *cars[VTB_MAX_CARS];
        vtb_coupler *couplers[VTB_MAX_CARS];
        for (int k = 0; k < c->n_cars; ++k) cars[k] = h->vehicle[k];
        for (int k = 0; k + 1 < c->n_cars; ++k) couplers[k] = h->coupler[k];
        s = vtb_integrator_create_train(c->n_cars, cars, couplers, h->track, h->contact,
                                        &h->integrator);
    }
    if (s != VTB_OK) {
        msg = vtb_strerror(s);
        REFUSE(s, "%s", c->n_cars == 1 ? "track" : "cars");
    }
    vtb_integrator *it = h->integrator;
    for (int j = 0; j < VTBC_N_OPTION; ++j) {
        double now = 0.0;
        vtb_integrator_get_option(it, j, &now);
        if (differs(now, c->option[j]) &&
            (s = vtb_integrator_set_option(it, j, c->option[j])) != VTB_OK) {
            msg = vtb_integrator_errmsg(it);
            REFUSE(s, "integrator.%s", vtbc_key_name(VTB_KEYS_OPTION, j));
        }
    }
    int same = 1;
    for (int k = 1; k < c->n_cars; ++k) same &= !differs(c->car[k].torque, c->car[0].torque);
    if (c->n_cars == 0) {
        /* no wheel to brake */
    } else if (same) {
        if ((s = vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, c->car[0].torque)) != VTB_OK) {
            msg = vtb_integrator_errmsg(it);
            REFUSE(s, "cars[0].torque");
        }
    } else {
        for (int k = 0; k < c->n_cars; ++k)
            if ((s = vtb_integrator_set_car_brake_torque(it, k, c->car[k].torque)) != VTB_OK) {
                msg = vtb_integrator_errmsg(it);
                REFUSE(s, "cars[%d].torque", k);
            }
    }
    for (int k = 0; k < c->n_cars; ++k)
        if (c->car[k].brake_delay != 0.0 &&
            (s = vtb_integrator_set_car_brake_delay(it, k, c->car[k].brake_delay)) != VTB_OK) {
            msg = vtb_integrator_errmsg(it);
            REFUSE(s, "cars[%d].brake_delay", k);
        }
    for (int j = 0; j < VTBC_N_BRAKE; ++j) {
        double now = 0.0;
        vtb_integrator_get_brake(it, j, &now);
        if (differs(now, c->brake[j]) &&
            (s = vtb_integrator_set_brake(it, j, c->brake[j])) != VTB_OK) {
            msg = vtb_integrator_errmsg(it);
            REFUSE(s, "brake.%s", vtbc_key_name(VTB_KEYS_BRAKE, j));
        }
    }
    for (int k = 0; k < c->n_loads; ++k) {
        const struct vtbc_load *l = &c->load[k];
        if ((s = vtb_integrator_add_rail_load(it, l->x_begin, l->x_end, l->qx, l->qz, l->moving,
                                              l->ramp, NULL)) != VTB_OK) {
            msg = vtb_integrator_errmsg(it);
            REFUSE(s, "loads[%d]", k);
        }
    }
    if ((s = vtb_integrator_init(it)) != VTB_OK) {
        vtbc_say(path, n_path, "init");
        vtbc_say(err, n_err, "init: %s (%s)", vtb_integrator_errmsg(it), vtb_strerror(s));
        return input_status(s);
    }
    /* issue 25: the case's decks coupled to the built track */
    return vtbc_structures_build(c, h, &h->structures, path, n_path, err, n_err);
}

int vtbc_uses_rail(const struct vtb_case *c)
{
    if (c->track_kind == VTB_TRACK_RIGID) return 0;
    return c->resistance.law != VTB_RESISTANCE_LINEAR || c->n_zones > 0 ||
           c->track[VTB_TRACK_RAIL_TEMPERATURE_CHANGE] != 0.0 ||
           c->track[VTB_TRACK_FREE_ENDS] != 0.0 || c->n_loads > 0 ||
           c->n_cars == 0 || c->static_mode || c->structures.n > 0;
}

int vtbc_option_error(const char *program, int c, char **argv)
{
    if (c == ':')
        fprintf(stderr, "%s: missing value for %s\n", program, argv[optind - 1]);
    else if (optopt != 0)
        fprintf(stderr, "%s: unknown option: -%c (see --help)\n", program, optopt);
    else
        fprintf(stderr, "%s: unknown option: %s (see --help)\n", program, argv[optind - 1]);
    return 2;
}

void vtbc_print_version(const char *program, const char *program_version)
{
    printf("%s %s, libvtbrake %s (built against %d.%d.%d)\n", program, program_version,
           vtb_version_string(), VTB_VERSION_MAJOR, VTB_VERSION_MINOR, VTB_VERSION_PATCH);
}
