/*
 * case_structures.c - the case file's bridge decks (case_structures.h,
 * docs/cases.md "Bridge decks", issue 25 item 2): parsing `structures` and
 * `staged`, the libvtbstruct decks and coupling on a built case, the
 * coupled static (staged) and dynamic runs, the JSON block, the code check
 * and the --out files.
 */
#define _POSIX_C_SOURCE 200809L
#include "case_structures.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "case.h"

/* The deck keys of the case file, in enum vtbs_deck_key order. */
static const char *const deck_value_keys[VTBC_N_DECK_KEYS] = {
    "ea", "ei", "mass", "damping_ratio", "damping_f1", "damping_f2",
    "rail_above_neutral_axis", "bearings_below_neutral_axis", "share",
    "temperature_change", "alpha", "element_length"};
#define N_DECK_EXTRA 5
static const char *const deck_extra_keys[N_DECK_EXTRA] = {"kind", "x_begin", "spans",
                                                          "continuous", "bearings"};
static const char *const bearing_keys[] = {"at", "kind", "kx", "kz", "pier_kx", "side"};
static const char *const bearing_kind_names[] = {"fixed", "sliding"};
static const char *const staged_keys[] = {"load_shifts", "tolerance", "max_iterations"};
static const char *const shift_keys[] = {"from", "to", "step"};

/* The code's limits (docs/cases.md says where each comes from). */
#define LIMIT_TENSION_MPA 92.0
#define LIMIT_COMPRESSION_MPA 72.0
#define LIMIT_RELATIVE_MM 4.0
#define LIMIT_DECK_MM 5.0
#define SOURCE_STRESS "UIC 774-3 (2001) 1.7.4.1, EN 1991-2:2003 6.5.4.5.1(2): UIC 60 rail, ballasted track, R >= 1500 m"
#define SOURCE_RELATIVE "UIC 774-3 (2001) 1.7.4.2: rail-deck relative displacement under braking and traction"
#define SOURCE_DECK "EN 1991-2:2003 6.5.4.5.2(1), UIC 774-3 (2001) 1.7.4.2: deck end under braking and traction, CWR without expansion devices"

/* ---- the case file ---------------------------------------------------------- */

void vtbc_structures_defaults(struct vtbc_structures *s)
{
    memset(s, 0, sizeof *s);
    s->tolerance = 1e-9;
    s->max_iterations = 5000;
}

/* A fresh deck's values (the library's defaults) into v. */
static void deck_defaults(double *v)
{
    const double span = 1.0;
    vtbs_deck *d = NULL;
    for (int k = 0; k < VTBC_N_DECK_KEYS; ++k) v[k] = NAN;
    if (vtbs_deck_create(0.0, 1, &span, 1, &d) != VTBS_OK) return;
    for (int k = 0; k < VTBC_N_DECK_KEYS; ++k) vtbs_deck_get(d, k, &v[k]);
    vtbs_deck_free(d);
}

/* The deck's readers are the case file's (case.c, case.h: vtbc_read_*),
 * so that a bad value or an unknown key reads as one in any other block. */

/* A whole number in lo..hi into *out. */
static int integer(struct vtbc_reader *r, const char *path, const json_t *v, int lo, int hi,
                   int *out)
{
    double x;
    if (vtbc_read_number(r, path, v, &x) != 0) return -1;
    if (x != floor(x) || x < lo || x > hi)
        return vtbc_fail(r, path, "must be a whole number in %d..%d, got %.17g", lo, hi, x);
    *out = (int)x;
    return 0;
}

static int read_bearing(struct vtbc_reader *r, const char *path, const json_t *o, int n_spans,
                        struct vtbc_bearing *b)
{
    if (vtbc_read_object(r, path, o, bearing_keys, 6) != 0) return -1;
    char p[192];
    const json_t *v;
    b->side = 0;
    b->kx = b->kz = NAN;
    b->pier_kx = INFINITY;
    snprintf(p, sizeof p, "%s.at", path);
    if ((v = json_object_get(o, "at")) == NULL)
        return vtbc_fail(r, path, "needs at (pier index 0..%d)", n_spans);
    if (integer(r, p, v, 0, n_spans, &b->pier) != 0) return -1;
    snprintf(p, sizeof p, "%s.kind", path);
    if ((v = json_object_get(o, "kind")) == NULL)
        return vtbc_fail(r, path, "needs kind (fixed or sliding)");
    if (vtbc_read_choice(r, p, v, bearing_kind_names, 2, &b->kind) != 0) return -1;
    snprintf(p, sizeof p, "%s.kx", path);
    if ((v = json_object_get(o, "kx")) != NULL && vtbc_read_number(r, p, v, &b->kx) != 0)
        return -1;
    if (b->kind == VTBS_BEARING_FIXED && v == NULL)
        return vtbc_fail(r, path, "a fixed bearing needs kx (N/m)");
    if (b->kind == VTBS_BEARING_SLIDING && v == NULL) b->kx = 0.0;
    snprintf(p, sizeof p, "%s.kz", path);
    if ((v = json_object_get(o, "kz")) == NULL) return vtbc_fail(r, path, "needs kz (N/m)");
    if (vtbc_read_number(r, p, v, &b->kz) != 0) return -1;
    snprintf(p, sizeof p, "%s.pier_kx", path);
    if ((v = json_object_get(o, "pier_kx")) != NULL && !json_is_null(v) &&
        vtbc_read_number(r, p, v, &b->pier_kx) != 0)
        return -1;
    snprintf(p, sizeof p, "%s.side", path);
    if ((v = json_object_get(o, "side")) != NULL && integer(r, p, v, -1, 1, &b->side) != 0) return -1;
    return 0;
}

static int read_deck(struct vtbc_reader *r, const char *path, const json_t *o, struct vtbc_deck *d)
{
    const char *keys[VTBC_N_DECK_KEYS + N_DECK_EXTRA];
    for (int k = 0; k < VTBC_N_DECK_KEYS; ++k) keys[k] = deck_value_keys[k];
    for (int k = 0; k < N_DECK_EXTRA; ++k) keys[VTBC_N_DECK_KEYS + k] = deck_extra_keys[k];
    if (vtbc_read_object(r, path, o, keys, VTBC_N_DECK_KEYS + N_DECK_EXTRA) != 0) return -1;
    static const char *const kinds[] = {"deck"};
    char p[128];
    const json_t *v;
    int kind;
    size_t n;
    snprintf(p, sizeof p, "%s.kind", path);
    if ((v = json_object_get(o, "kind")) == NULL) return vtbc_fail(r, path, "needs kind: \"deck\"");
    if (vtbc_read_choice(r, p, v, kinds, 1, &kind) != 0) return -1;
    snprintf(p, sizeof p, "%s.x_begin", path);
    if ((v = json_object_get(o, "x_begin")) == NULL) return vtbc_fail(r, path, "needs x_begin (m)");
    if (vtbc_read_number(r, p, v, &d->x_begin) != 0) return -1;
    snprintf(p, sizeof p, "%s.spans", path);
    if ((v = json_object_get(o, "spans")) == NULL)
        return vtbc_fail(r, path, "needs spans (m, an array)");
    if (vtbc_read_array(r, p, v, 1, VTBS_MAX_SPANS, "span lengths (m)", &n) != 0) return -1;
    d->n_spans = (int)n;
    for (int k = 0; k < d->n_spans; ++k) {
        char q[160];
        snprintf(q, sizeof q, "%s[%d]", p, k);
        if (vtbc_read_number(r, q, json_array_get(v, (size_t)k), &d->span[k]) != 0) return -1;
        if (!(d->span[k] > 0.0)) return vtbc_fail(r, q, "must be > 0 m");
    }
    d->continuous = 1;
    snprintf(p, sizeof p, "%s.continuous", path);
    if ((v = json_object_get(o, "continuous")) != NULL &&
        vtbc_read_bool(r, p, v, &d->continuous) != 0)
        return -1;
    deck_defaults(d->value);
    for (int k = 0; k < VTBC_N_DECK_KEYS; ++k) {
        snprintf(p, sizeof p, "%s.%s", path, deck_value_keys[k]);
        if ((v = json_object_get(o, deck_value_keys[k])) != NULL &&
            vtbc_read_number(r, p, v, &d->value[k]) != 0)
            return -1;
    }
    snprintf(p, sizeof p, "%s.bearings", path);
    if ((v = json_object_get(o, "bearings")) == NULL)
        return vtbc_fail(r, path, "needs bearings ([{\"at\", \"kind\", \"kx\", \"kz\"}, ...])");
    if (vtbc_read_array(r, p, v, 1, VTBS_MAX_BEARINGS, "bearings", &n) != 0) return -1;
    d->n_bearings = (int)n;
    for (int k = 0; k < d->n_bearings; ++k) {
        char q[160];
        snprintf(q, sizeof q, "%s[%d]", p, k);
        if (read_bearing(r, q, json_array_get(v, (size_t)k), d->n_spans, &d->bearing[k]) != 0)
            return -1;
    }
    return 0;
}

static int read_staged(struct vtbc_reader *r, struct vtbc_structures *s, const json_t *o)
{
    if (vtbc_read_object(r, "staged", o, staged_keys, 3) != 0) return -1;
    s->staged = 1;
    s->n_shifts = 1;
    s->shift[0] = 0.0;
    const json_t *v;
    if ((v = json_object_get(o, "tolerance")) != NULL) {
        if (vtbc_read_number(r, "staged.tolerance", v, &s->tolerance) != 0) return -1;
        if (!(s->tolerance > 0.0)) return vtbc_fail(r, "staged.tolerance", "must be > 0 m");
    }
    if ((v = json_object_get(o, "max_iterations")) != NULL &&
        integer(r, "staged.max_iterations", v, 1, 1000000, &s->max_iterations) != 0)
        return -1;
    if ((v = json_object_get(o, "load_shifts")) == NULL) return 0;
    if (json_is_array(v)) {
        size_t n;
        if (vtbc_read_array(r, "staged.load_shifts", v, 1, VTBC_MAX_SHIFTS, "shifts (m)", &n) != 0)
            return -1;
        for (size_t k = 0; k < n; ++k) {
            char q[64];
            snprintf(q, sizeof q, "staged.load_shifts[%zu]", k);
            if (vtbc_read_number(r, q, json_array_get(v, k), &s->shift[k]) != 0) return -1;
        }
        s->n_shifts = (int)n;
        return 0;
    }
    if (!json_is_object(v))
        return vtbc_fail(r, "staged.load_shifts",
                         "must be an array of shifts (m) or {\"from\", \"to\", \"step\"}");
    if (vtbc_read_object(r, "staged.load_shifts", v, shift_keys, 3) != 0) return -1;
    double x[3];
    for (int k = 0; k < 3; ++k) {
        char q[64];
        snprintf(q, sizeof q, "staged.load_shifts.%s", shift_keys[k]);
        const json_t *e = json_object_get(v, shift_keys[k]);
        if (e == NULL) return vtbc_fail(r, "staged.load_shifts", "needs from, to and step (m)");
        if (vtbc_read_number(r, q, e, &x[k]) != 0) return -1;
    }
    if (!(x[2] > 0.0)) return vtbc_fail(r, "staged.load_shifts.step", "must be > 0 m");
    if (x[1] < x[0]) return vtbc_fail(r, "staged.load_shifts.to", "must be >= from");
    double n = floor((x[1] - x[0]) / x[2] + 1e-9) + 1.0;
    if (n > VTBC_MAX_SHIFTS)
        return vtbc_fail(r, "staged.load_shifts", "%.0f shifts, at most %d", n, VTBC_MAX_SHIFTS);
    s->n_shifts = (int)n;
    for (int k = 0; k < s->n_shifts; ++k) s->shift[k] = x[0] + k * x[2];
    return 0;
}

int vtbc_structures_from_json(struct vtbc_structures *s, const void *structures,
                              const void *staged, char *err, size_t n_err)
{
    struct vtbc_reader r = {err, n_err};
    const json_t *a = structures;
    if (a != NULL) {
        size_t n;
        if (vtbc_read_array(&r, "structures", a, 0, VTBC_MAX_DECKS, "decks", &n) != 0) return -1;
        s->n = (int)n;
        for (int k = 0; k < s->n; ++k) {
            char p[64];
            snprintf(p, sizeof p, "structures[%d]", k);
            memset(&s->deck[k], 0, sizeof s->deck[k]);
            if (read_deck(&r, p, json_array_get(a, (size_t)k), &s->deck[k]) != 0) return -1;
        }
    }
    if (staged != NULL && read_staged(&r, s, staged) != 0) return -1;
    return 0;
}

void vtbc_structures_to_json(const struct vtbc_structures *s, void *root_)
{
    json_t *root = root_;
    if (s->n > 0) {
        json_t *a = json_array();
        for (int i = 0; i < s->n; ++i) {
            const struct vtbc_deck *d = &s->deck[i];
            json_t *o = json_pack("{s:s, s:f}", "kind", "deck", "x_begin", d->x_begin);
            json_t *spans = json_array();
            for (int k = 0; k < d->n_spans; ++k) json_array_append_new(spans, json_real(d->span[k]));
            json_object_set_new(o, "spans", spans);
            json_object_set_new(o, "continuous", json_boolean(d->continuous));
            for (int k = 0; k < VTBC_N_DECK_KEYS; ++k)
                json_object_set_new(o, deck_value_keys[k], json_real(d->value[k]));
            json_t *b = json_array();
            for (int k = 0; k < d->n_bearings; ++k) {
                const struct vtbc_bearing *e = &d->bearing[k];
                json_t *q = json_pack("{s:i, s:s, s:f, s:f}", "at", e->pier, "kind",
                                      bearing_kind_names[e->kind], "kx", e->kx, "kz", e->kz);
                json_object_set_new(q, "pier_kx", isfinite(e->pier_kx) ? json_real(e->pier_kx) : json_null());
                if (e->side != 0) json_object_set_new(q, "side", json_integer(e->side));
                json_array_append_new(b, q);
            }
            json_object_set_new(o, "bearings", b);
            json_array_append_new(a, o);
        }
        json_object_set_new(root, "structures", a);
    }
    if (s->staged) {
        json_t *shifts = json_array();
        for (int k = 0; k < s->n_shifts; ++k) json_array_append_new(shifts, json_real(s->shift[k]));
        json_object_set_new(root, "staged",
                            json_pack("{s:o, s:f, s:i}", "load_shifts", shifts, "tolerance",
                                      s->tolerance, "max_iterations", s->max_iterations));
    }
}

/* ---- the run ------------------------------------------------------------------ */

struct sdeck {
    int first, count;
    double x0, x1, h;
    double end_ref[2];       /* the deck ends' u at the rail level in the reference state */
    double traffic_rel_max;  /* the largest |u_rel - u_rel,ref| over its supports, m */
    double traffic_end_max;  /* the largest |u_end - u_end,ref|, m */
    double temp_fx[VTBS_MAX_BEARINGS]; /* staged: the bearings' force after the temperature */
};

struct vtbc_structures_run {
    const struct vtb_case *c;
    vtb_integrator *it;
    int n;
    vtbs_deck *deck[VTBC_MAX_DECKS];
    struct sdeck sd[VTBC_MAX_DECKS];
    vtbs_coupling *coupling;
    int n_nodes, n_supports;
    double *x, *stress, *s0, *smax, *smin; /* per node: chainage, now, restrained, envelope */
    double *urel, *urel_ref, *bx, *bz;     /* per support */
    int envelope_empty, dynamic;
    /* the restart of the coupled iteration */
    int use_start_motion, loads_on, start_vertical_only;
    double shift;
    int iterations_max, positions;
    FILE *bearings;
    char err[768];
};

const char *vtbc_structures_errmsg(const vtbc_structures_run *r) { return r ? r->err : ""; }

void vtbc_structures_set_errmsg(vtbc_structures_run *r, const char *msg)
{
    if (r != NULL) vtbc_say(r->err, sizeof r->err, "%s", msg);
}

void vtbc_structures_free(vtbc_structures_run *r)
{
    if (r == NULL) return;
    if (r->bearings) fclose(r->bearings);
    vtbs_coupling_free(r->coupling);
    for (int i = 0; i < r->n; ++i) vtbs_deck_free(r->deck[i]);
    free(r->x);
    free(r->urel);
    free(r);
}

/* The rail's restrained thermal stress at chainage x: -E alpha dT(x), the
 * track's rail temperature change or a zone's (the last zone that holds x). */
static double restrained(const struct vtb_case *c, double x)
{
    double dT = c->track[VTB_TRACK_RAIL_TEMPERATURE_CHANGE];
    for (int k = 0; k < c->n_zones; ++k)
        if (c->zone[k].has_temperature && x >= c->zone[k].x_begin && x < c->zone[k].x_end)
            dT = c->zone[k].rail_temperature_change;
    return -c->track[VTB_TRACK_E] * c->track[VTB_TRACK_ALPHA] * dT;
}

static int add_loads(vtbc_structures_run *r)
{
    for (int k = 0; k < r->c->n_loads; ++k) {
        const struct vtbc_load *l = &r->c->load[k];
        int s = vtb_integrator_add_rail_load(r->it, l->x_begin + r->shift, l->x_end + r->shift, l->qx,
                                             l->qz, l->moving, l->ramp, NULL);
        if (s != VTB_OK) return s;
    }
    return VTB_OK;
}

/* The integrator back to the start of the analysis stage: reset, the
 * previous stage's base motion before init (use_start_motion), init, this
 * stage's loads (loads_on, shifted). */
static int restart(void *user)
{
    vtbc_structures_run *r = user;
    vtb_integrator *it = r->it;
    if (vtb_integrator_reset(it) != VTB_OK || vtb_integrator_clear_rail_loads(it) != VTB_OK ||
        vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL) != VTB_OK)
        return 1;
    for (int i = 0; r->use_start_motion && i < r->n; ++i) {
        const struct sdeck *d = &r->sd[i];
        if (d->count > 0 &&
            vtb_integrator_update_support_motion(it, d->first, d->count, r->bz + d->first, NULL,
                                                 r->start_vertical_only ? NULL : r->bx + d->first,
                                                 NULL) != VTB_OK)
            return 1;
    }
    if (vtb_integrator_init(it) != VTB_OK) return 1;
    if (r->loads_on && add_loads(r) != VTB_OK) return 1;
    return 0;
}

#define REFUSE(st, ...)                                                                           \
    do {                                                                                          \
        vtbc_say(path, n_path, __VA_ARGS__);                                                           \
        vtbc_say(err, n_err, "%s: %s", path, msg);                                                     \
        vtbc_structures_free(r);                                                                  \
        return (st) == VTBS_E_INVALID || (st) == VTBS_E_RANGE || (st) == VTBS_E_SINGULAR ? 2 : 1; \
    } while (0)

int vtbc_structures_build(const struct vtb_case *c, struct vtbc_handles *h,
                          vtbc_structures_run **out, char *path, size_t n_path, char *err,
                          size_t n_err)
{
    const struct vtbc_structures *s = &c->structures;
    char dummy[128];
    if (path == NULL) path = dummy, n_path = sizeof dummy;
    *out = NULL;
    vtbc_structures_run *r = NULL;
    const char *msg;
    if (s->n == 0) {
        if (!s->staged) return 0;
        msg = "needs decks (`structures`)";
        REFUSE(VTBS_E_INVALID, "staged");
    }
    if (c->track_kind != VTB_TRACK_LONG) {
        msg = "decks need a long track (track.kind \"long\")";
        REFUSE(VTBS_E_INVALID, "structures");
    }
    if (s->staged && !c->static_mode) {
        msg = "the staged analysis is a static run: give run.mode \"static\"";
        REFUSE(VTBS_E_INVALID, "staged");
    }
    r = calloc(1, sizeof *r);
    if (r == NULL) {
        vtbc_say(err, n_err, "structures: out of memory");
        return 1;
    }
    r->c = c;
    r->it = h->integrator;
    r->envelope_empty = 1;
    char where[96];
    for (int i = 0; i < s->n; ++i) {
        const struct vtbc_deck *d = &s->deck[i];
        int st = vtbs_deck_create(d->x_begin, d->n_spans, d->span, d->continuous, &r->deck[i]);
        if (st != VTBS_OK) {
            msg = vtbs_strerror(st);
            REFUSE(st, "structures[%d]", i);
        }
        r->n = i + 1;
        vtbs_deck *k = r->deck[i];
        for (int j = 0; j < VTBC_N_DECK_KEYS; ++j)
            if ((st = vtbs_deck_set(k, j, d->value[j])) != VTBS_OK) {
                msg = vtbs_deck_errmsg(k);
                REFUSE(st, "structures[%d].%s", i, deck_value_keys[j]);
            }
        for (int j = 0; j < d->n_bearings; ++j) {
            const struct vtbc_bearing *b = &d->bearing[j];
            if ((st = vtbs_deck_add_bearing(k, b->pier, b->side, b->kind, b->kx, b->kz, b->pier_kx,
                                            NULL)) != VTBS_OK) {
                msg = vtbs_deck_errmsg(k);
                REFUSE(st, "structures[%d].bearings[%d]", i, j);
            }
        }
        vtbs_deck_extent(k, &r->sd[i].x0, &r->sd[i].x1);
        r->sd[i].h = d->value[VTBS_RAIL_ABOVE_NA];
    }
    int st = vtbs_coupling_create(h->integrator, h->track, r->n, r->deck, &r->coupling);
    if (st != VTBS_OK) {
        /* the deck's own message says why (a bearing missing: not restrained) */
        snprintf(where, sizeof where, "%s", vtbs_strerror(st));
        msg = where;
        for (int i = 0; i < r->n; ++i)
            if (vtbs_deck_errmsg(r->deck[i])[0] != '\0') msg = vtbs_deck_errmsg(r->deck[i]);
        REFUSE(st, "structures");
    }
    vtbs_coupling_set_restart(r->coupling, restart, r);
    for (int i = 0; i < r->n; ++i)
        vtbs_coupling_support_range(r->coupling, i, &r->sd[i].first, &r->sd[i].count);
    vtb_integrator_rail_node_count(r->it, &r->n_nodes);
    vtb_integrator_support_count(r->it, &r->n_supports);
    const size_t nn = (size_t)r->n_nodes + 1, ns = (size_t)r->n_supports + 1;
    r->x = malloc(5 * nn * sizeof(double));
    r->urel = malloc(4 * ns * sizeof(double));
    if (r->x == NULL || r->urel == NULL) {
        msg = "out of memory";
        REFUSE(VTBS_E_NOMEM, "structures");
    }
    r->stress = r->x + nn;
    r->s0 = r->stress + nn;
    r->smax = r->s0 + nn;
    r->smin = r->smax + nn;
    r->urel_ref = r->urel + ns;
    r->bx = r->urel_ref + ns;
    r->bz = r->bx + ns;
    memset(r->urel_ref, 0, ns * sizeof(double));
    memset(r->bx, 0, 2 * ns * sizeof(double));
    vtb_integrator_get_rail_range(r->it, 0, r->n_nodes, r->x, NULL, NULL);
    for (int j = 0; j < r->n_nodes; ++j) r->s0[j] = restrained(c, r->x[j]);
    *out = r;
    return 0;
}

/* The decks' supports' base motion now into bx, bz. */
static void take_motion(vtbc_structures_run *r)
{
    for (int i = 0; i < r->n; ++i)
        if (r->sd[i].count > 0)
            vtbs_coupling_get_motion(r->coupling, i, r->bx + r->sd[i].first, r->bz + r->sd[i].first);
}

static double end_u(const vtbc_structures_run *r, int i, int which)
{
    double u = 0.0;
    vtbs_deck_displacement(r->deck[i], which ? r->sd[i].x1 : r->sd[i].x0, r->sd[i].h, &u, NULL, NULL);
    return u;
}

/* The present state becomes the reference of the traffic's part. */
static int take_reference(vtbc_structures_run *r)
{
    for (int i = 0; i < r->n; ++i) {
        struct sdeck *d = &r->sd[i];
        d->end_ref[0] = end_u(r, i, 0);
        d->end_ref[1] = end_u(r, i, 1);
        d->traffic_rel_max = d->traffic_end_max = 0.0;
        if (d->count > 0 &&
            vtb_integrator_get_support_slip_range(r->it, d->first, d->count, r->urel_ref + d->first,
                                                  NULL, NULL) != VTB_OK)
            return -1;
    }
    return 0;
}

/* The traffic's part of the present state folded in. */
static int fold_traffic(vtbc_structures_run *r)
{
    for (int i = 0; i < r->n; ++i) {
        struct sdeck *d = &r->sd[i];
        double e = fmax(fabs(end_u(r, i, 0) - d->end_ref[0]), fabs(end_u(r, i, 1) - d->end_ref[1]));
        d->traffic_end_max = fmax(d->traffic_end_max, e);
        if (d->count == 0) continue;
        if (vtb_integrator_get_support_slip_range(r->it, d->first, d->count, r->urel + d->first, NULL,
                                                  NULL) != VTB_OK)
            return -1;
        for (int s = d->first; s < d->first + d->count; ++s)
            d->traffic_rel_max = fmax(d->traffic_rel_max, fabs(r->urel[s] - r->urel_ref[s]));
    }
    return 0;
}

/* A static state's rail stress folded into the envelope. */
static int fold_rail(vtbc_structures_run *r)
{
    if (vtb_integrator_get_rail_range(r->it, 0, r->n_nodes, NULL, NULL, r->stress) != VTB_OK) return -1;
    for (int j = 0; j < r->n_nodes; ++j) {
        if (r->envelope_empty || r->stress[j] > r->smax[j]) r->smax[j] = r->stress[j];
        if (r->envelope_empty || r->stress[j] < r->smin[j]) r->smin[j] = r->stress[j];
    }
    r->envelope_empty = 0;
    return 0;
}

static int solve(vtbc_structures_run *r, char *err, size_t n_err, const char *what)
{
    int iters = 0;
    int st = vtbs_coupling_solve_static(r->coupling, r->c->structures.tolerance,
                                        r->c->structures.max_iterations, &iters);
    if (iters > r->iterations_max) r->iterations_max = iters;
    if (st != VTBS_OK) {
        vtbc_say(err, n_err, "structures: %s: %s", what, vtbs_coupling_errmsg(r->coupling));
        return -1;
    }
    return 0;
}

static void write_bearings_row(vtbc_structures_run *r, double key)
{
    if (r->bearings == NULL) return;
    fprintf(r->bearings, "%.4f", key);
    for (int i = 0; i < r->n; ++i) {
        int nb = 0;
        vtbs_deck_bearing_count(r->deck[i], &nb);
        for (int b = 0; b < nb; ++b) {
            double fx = 0.0;
            vtbs_deck_bearing_force(r->deck[i], b, &fx, NULL);
            fprintf(r->bearings, ",%.6f", 1e-3 * fx);
        }
    }
    fputc('\n', r->bearings);
}

int vtbc_structures_static(vtbc_structures_run *r, char *err, size_t n_err)
{
    const struct vtbc_structures *s = &r->c->structures;
    r->shift = 0.0;
    if (!s->staged) { /* everything at once, from the unloaded state */
        r->loads_on = 1;
        r->use_start_motion = 0;
        if (solve(r, err, n_err, "static solve") != 0) return -1;
        r->positions = 1;
        if (fold_rail(r) != 0 || fold_traffic(r) != 0) goto lib;
        write_bearings_row(r, 0.0);
        return 0;
    }
    /* stage 1: the temperatures, the unloaded law */
    r->loads_on = 0;
    r->use_start_motion = 0;
    if (solve(r, err, n_err, "temperature stage") != 0) return -1;
    for (int i = 0; i < r->n; ++i) {
        int nb = 0;
        vtbs_deck_bearing_count(r->deck[i], &nb);
        for (int b = 0; b < nb; ++b) vtbs_deck_bearing_force(r->deck[i], b, &r->sd[i].temp_fx[b], NULL);
    }
    if (take_reference(r) != 0) goto lib;
    take_motion(r);
    if (r->c->n_loads == 0) { /* the temperature alone */
        r->positions = 0;
        if (fold_rail(r) != 0) goto lib;
        return 0;
    }
    vtbs_coupling_reset_envelope(r->coupling);
    /* stage 2: the loads at each shift, from the temperature's state */
    r->loads_on = 1;
    r->use_start_motion = 1;
    for (int p = 0; p < s->n_shifts; ++p) {
        r->shift = s->shift[p];
        char what[64];
        snprintf(what, sizeof what, "load shift %g m", r->shift);
        if (solve(r, err, n_err, what) != 0) return -1;
        if (fold_rail(r) != 0 || fold_traffic(r) != 0) goto lib;
        write_bearings_row(r, r->shift);
        r->positions = p + 1;
    }
    return 0;
lib:
    vtbc_say(err, n_err, "structures: %s", vtb_integrator_errmsg(r->it));
    return -1;
}

int vtbc_structures_start(vtbc_structures_run *r, char *err, size_t n_err)
{
    r->dynamic = 1;
    r->shift = 0.0;
    r->loads_on = 0;
    r->use_start_motion = 0;
    if (solve(r, err, n_err, "the start's static equilibrium") != 0) return -1;
    /* The train's start on the decks' deflection: the vertical base motion
     * before init, so that init's equilibrium puts the wheels on the
     * deflected rail (no contact transient); the longitudinal one after
     * init and a track solve, as every iterate of the coupled solve had it
     * (init on a longitudinal base motion is not the plastic solve's state:
     * measured 16.8 of 18 kN on a support).  Then the loads (their ramps
     * from t = 0) and the envelopes from this state. */
    take_motion(r);
    vtbs_coupling_set_restart(r->coupling, NULL, NULL);
    r->use_start_motion = 1;
    r->start_vertical_only = 1;
    int bad_start = restart(r);
    r->start_vertical_only = 0;
    for (int i = 0; bad_start == 0 && i < r->n; ++i) {
        const struct sdeck *d = &r->sd[i];
        if (d->count > 0)
            bad_start = vtb_integrator_update_support_motion(r->it, d->first, d->count,
                                                             r->bz + d->first, NULL,
                                                             r->bx + d->first, NULL) != VTB_OK;
    }
    if (bad_start || vtb_integrator_solve_static(r->it) != VTB_OK || add_loads(r) != VTB_OK ||
        vtb_integrator_reset_envelope(r->it) != VTB_OK || take_reference(r) != 0) {
        vtbc_say(err, n_err, "structures: the dynamic start: %s", vtb_integrator_errmsg(r->it));
        return -1;
    }
    return 0;
}

int vtbc_structures_step(vtbc_structures_run *r, int64_t n)
{
    for (int64_t k = 0; k < n; ++k) {
        int64_t taken = 0;
        int st = vtbs_coupling_step(r->coupling, &taken);
        if (st != VTBS_OK) {
            vtbc_say(r->err, sizeof r->err, "%s", vtbs_coupling_errmsg(r->coupling));
            return VTB_E_STATE;
        }
        if (taken == 0) break;
        if (fold_traffic(r) != 0) return VTB_E_STATE;
    }
    return VTB_OK;
}

/* ---- output --------------------------------------------------------------------- */

int vtbc_structures_open_out(vtbc_structures_run *r, const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) return -1;
    char p[4096];
    snprintf(p, sizeof p, "%s/bearings.csv", dir);
    r->bearings = fopen(p, "w");
    if (r->bearings == NULL) return -1;
    fputs(r->c->static_mode ? "load_shift_m" : "time_s", r->bearings);
    for (int i = 0; i < r->n; ++i) {
        int nb = 0;
        vtbs_deck_bearing_count(r->deck[i], &nb);
        for (int b = 0; b < nb; ++b)
            fprintf(r->bearings, ",deck%d_pier%d_%s_kN", i + 1, r->c->structures.deck[i].bearing[b].pier,
                    bearing_kind_names[r->c->structures.deck[i].bearing[b].kind]);
    }
    fputc('\n', r->bearings);
    return 0;
}

void vtbc_structures_write_history(vtbc_structures_run *r)
{
    double t = 0.0;
    vtb_integrator_get(r->it, VTB_Q_TIME, &t);
    write_bearings_row(r, t);
}

/* The rail's stress envelope: a dynamic run's from the library. */
static void rail_envelope(vtbc_structures_run *r)
{
    if (!r->dynamic) return;
    vtb_integrator_get_rail_envelope(r->it, 0, r->n_nodes, r->smax, r->smin);
}

struct extremes {
    double add_max, add_min, at_max, at_min;
};

static struct extremes additional(vtbc_structures_run *r)
{
    rail_envelope(r);
    struct extremes e = {-INFINITY, INFINITY, 0.0, 0.0};
    for (int j = 0; j < r->n_nodes; ++j) {
        double a = r->smax[j] - r->s0[j], b = r->smin[j] - r->s0[j];
        if (a > e.add_max) e.add_max = a, e.at_max = r->x[j];
        if (b < e.add_min) e.add_min = b, e.at_min = r->x[j];
    }
    if (r->n_nodes == 0) e.add_max = e.add_min = 0.0;
    return e;
}

/* The traffic's part over every deck: the largest relative and deck end
 * displacement, m. */
static void traffic(const vtbc_structures_run *r, double *rel, double *end)
{
    *rel = *end = 0.0;
    for (int i = 0; i < r->n; ++i) {
        *rel = fmax(*rel, r->sd[i].traffic_rel_max);
        *end = fmax(*end, r->sd[i].traffic_end_max);
    }
}

struct check {
    const char *name, *unit, *source;
    double value, limit;
};

static int checks(vtbc_structures_run *r, struct check *c)
{
    struct extremes e = additional(r);
    double rel, end;
    traffic(r, &rel, &end);
    c[0] = (struct check){"additional rail stress, tension", "MPa", SOURCE_STRESS,
                          fmax(0.0, 1e-6 * e.add_max), LIMIT_TENSION_MPA};
    c[1] = (struct check){"additional rail stress, compression", "MPa", SOURCE_STRESS,
                          fmax(0.0, -1e-6 * e.add_min), LIMIT_COMPRESSION_MPA};
    c[2] = (struct check){"rail-deck relative displacement, traffic", "mm", SOURCE_RELATIVE,
                          1e3 * rel, LIMIT_RELATIVE_MM};
    c[3] = (struct check){"deck end displacement, traffic", "mm", SOURCE_DECK, 1e3 * end,
                          LIMIT_DECK_MM};
    return 4;
}

void vtbc_structures_print_json(vtbc_structures_run *r, FILE *f)
{
    fprintf(f, "  \"structures\": [\n");
    for (int i = 0; i < r->n; ++i) {
        const struct vtbc_deck *cd = &r->c->structures.deck[i];
        const struct sdeck *d = &r->sd[i];
        fprintf(f, "    {\"kind\": \"deck\", \"x_begin_m\": %.3f, \"x_end_m\": %.3f, \"bearings\": [", d->x0,
                d->x1);
        for (int b = 0; b < cd->n_bearings; ++b) {
            double hi = 0.0, lo = 0.0;
            vtbs_coupling_bearing_envelope(r->coupling, i, b, &hi, &lo);
            fprintf(f, "%s{\"at\": %d, \"kind\": \"%s\", \"force_max_kN\": %.3f, \"force_min_kN\": %.3f",
                    b ? ", " : "", cd->bearing[b].pier, bearing_kind_names[cd->bearing[b].kind],
                    1e-3 * hi, 1e-3 * lo);
            if (r->c->structures.staged)
                fprintf(f, ", \"temperature_force_kN\": %.3f", 1e-3 * d->temp_fx[b]);
            fputc('}', f);
        }
        double end = 0.0, rel = 0.0;
        vtbs_coupling_deck_envelope(r->coupling, i, &end, &rel);
        fprintf(f, "], \"deck_end_displacement_max_mm\": %.4f, "
                   "\"rail_deck_relative_displacement_max_mm\": %.4f, "
                   "\"traffic\": {\"deck_end_displacement_max_mm\": %.4f, "
                   "\"rail_deck_relative_displacement_max_mm\": %.4f}}%s\n",
                1e3 * end, 1e3 * rel, 1e3 * d->traffic_end_max, 1e3 * d->traffic_rel_max,
                i + 1 < r->n ? "," : "");
    }
    fprintf(f, "  ],\n");
    struct extremes e = additional(r);
    fprintf(f, "  \"structures_analysis\": {\"%s\": true, \"positions\": %d, \"iterations_max\": %d, "
               "\"additional_rail_stress_max_MPa\": %.4f, \"additional_rail_stress_max_at_m\": %.3f, "
               "\"additional_rail_stress_min_MPa\": %.4f, \"additional_rail_stress_min_at_m\": %.3f},\n",
            r->dynamic ? "dynamic" : (r->c->structures.staged ? "staged" : "static"),
            r->dynamic ? 0 : r->positions, r->iterations_max, 1e-6 * e.add_max, e.at_max,
            1e-6 * e.add_min, e.at_min);
    if (r->dynamic) { /* the coupled energy account (docs/cases.md) */
        double e = 0.0, d = 0.0, w = 0.0, sw = 0.0, res = 0.0, iw = 0.0;
        for (int i = 0; i < r->n; ++i) {
            double ei, di, wi, swi, ri;
            vtbs_deck_energy(r->deck[i], &ei, &di, &wi, &swi, &ri);
            e += ei, d += di, w += wi, sw += swi, res += ri;
        }
        vtb_integrator_get(r->it, VTB_Q_ENERGY_INTERFACE_WORK, &iw);
        /* the change since the start: energy - E0 = work + residual - dissipated */
        fprintf(f, "  \"structures_energy\": {\"decks_energy_change_J\": %.6e, \"decks_dissipated_J\": %.6e, "
                   "\"decks_work_J\": %.6e, \"decks_support_work_J\": %.6e, \"decks_residual_J\": %.3e, "
                   "\"interface_work_J\": %.6e},\n",
                w + res - d, d, w, sw, res, iw);
        (void)e;
    }
    struct check c[4];
    int n = checks(r, c);
    fprintf(f, "  \"code_check\": [\n");
    for (int k = 0; k < n; ++k)
        fprintf(f, "    {\"check\": \"%s\", \"value\": %.4f, \"limit\": %.1f, \"unit\": \"%s\", "
                   "\"pass\": %s, \"source\": \"%s\"}%s\n",
                c[k].name, c[k].value, c[k].limit, c[k].unit, c[k].value <= c[k].limit ? "true" : "false",
                c[k].source, k + 1 < n ? "," : "");
    fprintf(f, "  ],\n");
}

int vtbc_structures_close_out(vtbc_structures_run *r, const char *dir)
{
    int bad_io = 0;
    if (r->bearings) {
        bad_io |= ferror(r->bearings) != 0;
        bad_io |= fclose(r->bearings) != 0;
        r->bearings = NULL;
    }
    char p[4096];
    snprintf(p, sizeof p, "%s/structures_rail.csv", dir);
    FILE *f = fopen(p, "w");
    if (f == NULL) return -1;
    rail_envelope(r);
    fputs("x_m,stress_max_MPa,stress_min_MPa,additional_max_MPa,additional_min_MPa\n", f);
    for (int j = 0; j < r->n_nodes; ++j)
        fprintf(f, "%.4f,%.6f,%.6f,%.6f,%.6f\n", r->x[j], 1e-6 * r->smax[j], 1e-6 * r->smin[j],
                1e-6 * (r->smax[j] - r->s0[j]), 1e-6 * (r->smin[j] - r->s0[j]));
    bad_io |= ferror(f) != 0;
    bad_io |= fclose(f) != 0;
    snprintf(p, sizeof p, "%s/code_check.txt", dir);
    f = fopen(p, "w");
    if (f == NULL) return -1;
    struct check c[4];
    int n = checks(r, c);
    fprintf(f, "Code check (%s analysis; docs/cases.md \"Bridge decks\")\n",
            r->dynamic ? "dynamic" : (r->c->structures.staged ? "staged static" : "static"));
    for (int k = 0; k < n; ++k)
        fprintf(f, "%-44s %9.3f %-3s limit %5.1f %-3s %s   [%s]\n", c[k].name, c[k].value, c[k].unit,
                c[k].limit, c[k].unit, c[k].value <= c[k].limit ? "pass" : "FAIL", c[k].source);
    bad_io |= ferror(f) != 0;
    bad_io |= fclose(f) != 0;
    return bad_io ? -1 : 0;
}
