/*
 * vtbcase.c - the bindings' surface of the case library (vtbcase.h).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "case.h"
#include "vtbcase.h"

_Static_assert(VTBCS_E_OUTPUT == VTBC_E_OUTPUT, "vtbcase.h's output status is case.h's");

struct vtbcs_session {
    struct vtb_case given;    /* the defaults and the case file, then the flags */
    struct vtb_case resolved; /* after vtbcs_resolve() */
    int is_resolved;
    char name[1024]; /* the case file's name, "" for none */
    struct vtbc_flags flags;
    char *values[VTBC_MAX_FLAGS]; /* the flags' values, owned */
    struct vtbc_handles h;
    int built;
};

static int say(char *err, size_t n_err, int rc, const char *msg)
{
    if (err != NULL && n_err > 0) snprintf(err, n_err, "%s", msg);
    return rc;
}

int vtbcs_version(void)
{
    return 1;
}

vtbcs_session *vtbcs_create(char *err, size_t n_err)
{
    vtbcs_session *s = calloc(1, sizeof *s);
    if (s == NULL) {
        say(err, n_err, 1, "out of memory");
        return NULL;
    }
    if (vtbc_defaults(&s->given, err, n_err) != 0) {
        free(s);
        return NULL;
    }
    return s;
}

void vtbcs_free(vtbcs_session *s)
{
    if (s == NULL) return;
    if (s->built) vtbc_free_handles(&s->h);
    for (int k = 0; k < s->flags.n; ++k) free(s->values[k]);
    free(s);
}

int vtbcs_load_json(vtbcs_session *s, const char *text, size_t length, const char *name,
                    char *err, size_t n_err)
{
    if (s == NULL || text == NULL) return say(err, n_err, 1, "no session or no text");
    char msg[768];
    if (vtbc_from_json(&s->given, text, length, msg, sizeof msg) != 0) {
        if (name != NULL) snprintf(err, n_err, "%s: %s", name, msg);
        else say(err, n_err, 2, msg);
        return 2;
    }
    snprintf(s->name, sizeof s->name, "%s", name != NULL ? name : "");
    return 0;
}

int vtbcs_load_file(vtbcs_session *s, const char *path, char *err, size_t n_err)
{
    if (s == NULL || path == NULL) return say(err, n_err, 1, "no session or no path");
    if (vtbc_load_file(&s->given, path, err, n_err) != 0) return 2;
    snprintf(s->name, sizeof s->name, "%s", path);
    return 0;
}

int vtbcs_flag(vtbcs_session *s, const char *name, const char *value, char *err, size_t n_err)
{
    if (s == NULL || name == NULL || value == NULL)
        return say(err, n_err, 1, "no session, name or value");
    char *copy = strdup(value);
    if (copy == NULL) return say(err, n_err, 1, "out of memory");
    const int n = s->flags.n;
    int rc = vtbc_flag_add(&s->flags, name, copy, err, n_err);
    if (rc != 0) {
        free(copy);
        return rc;
    }
    s->values[n] = copy;
    return 0;
}

int vtbcs_flag_count(void)
{
    return vtbc_flag_count();
}

const char *vtbcs_flag_name(int k)
{
    if (k < 0 || k >= vtbc_flag_count()) return NULL;
    return vtbc_flag_name(VTBC_FLAG_FIRST + k);
}

/* The key path before the first ':' of a message. */
static void path_of(const char *msg, char *path, size_t n)
{
    const char *colon = strchr(msg, ':');
    snprintf(path, n, "%.*s", colon ? (int)(colon - msg) : 0, msg);
}

int vtbcs_resolve(vtbcs_session *s, char *err, size_t n_err)
{
    if (s == NULL) return say(err, n_err, 1, "no session");
    if (s->is_resolved) return say(err, n_err, 1, "the case is resolved already");
    int rc = vtbc_apply_flags(&s->flags, &s->given, err, n_err);
    if (rc != 0) return rc;
    s->resolved = s->given;
    char msg[1024], path[128];
    if (vtbc_resolve(&s->resolved, msg, sizeof msg) != 0) {
        path_of(msg, path, sizeof path);
        vtbc_flag_blame(&s->flags, s->name[0] ? s->name : NULL, path, msg, err, n_err);
        return 2;
    }
    s->is_resolved = 1;
    return 0;
}

char *vtbcs_print(const vtbcs_session *s, int form)
{
    if (s == NULL || (form == VTBC_PRINT_RESOLVED && !s->is_resolved)) return NULL;
    return form == VTBC_PRINT_RESOLVED ? vtbc_to_json(&s->resolved, VTBC_PRINT_RESOLVED)
                                       : vtbc_to_json(&s->given, VTBC_PRINT_EDIT);
}

void vtbcs_string_free(char *text)
{
    free(text);
}

int vtbcs_build(vtbcs_session *s, vtb_integrator **out, char *err, size_t n_err)
{
    if (out != NULL) *out = NULL;
    if (s == NULL || out == NULL) return say(err, n_err, 1, "no session or no out");
    if (!s->is_resolved) return say(err, n_err, 1, "the case is not resolved");
    if (s->resolved.structures.n > 0) /* issue 25: vtbrake.structures runs decks through vtbrake-run */
        return say(err, n_err, 1, "structures: a case with decks runs through vtbrake-run "
                                  "(vtbrake.structures), not a session");
    if (s->built) vtbc_free_handles(&s->h);
    s->built = 0;
    char msg[1024], path[128];
    int rc = vtbc_build(&s->resolved, &s->h, path, sizeof path, msg, sizeof msg);
    if (rc != 0) {
        vtbc_free_handles(&s->h);
        if (rc == 2) vtbc_flag_blame(&s->flags, s->name[0] ? s->name : NULL, path, msg, err,
                                     n_err);
        else say(err, n_err, 1, msg);
        return rc;
    }
    s->built = 1;
    *out = s->h.integrator;
    s->h.integrator = NULL; /* the caller's */
    return 0;
}

void *vtbcs_component(const vtbcs_session *s, int what, int k)
{
    if (s == NULL || !s->built) return NULL;
    switch (what) {
    case 0: return s->h.track;
    case 1: return s->h.contact;
    case 2: return k >= 0 && k < VTB_MAX_CARS ? (void *)s->h.vehicle[k] : NULL;
    default: return NULL;
    }
}

static double seconds_since(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

int vtbcs_run(const vtbcs_session *s, vtb_integrator *it, double *wall, char *err, size_t n_err)
{
    if (wall != NULL) *wall = 0.0;
    if (s == NULL || it == NULL || !s->is_resolved) {
        say(err, n_err, 1, "no session, no integrator or a case not resolved");
        return VTB_E_NULL;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const char *what = "run";
    int st = vtbc_run(&s->resolved, it, NULL, &what); /* no decks: vtbcs_build() */
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (wall != NULL) *wall = seconds_since(&t0, &t1);
    if (st == VTBC_E_OUTPUT)
        snprintf(err, n_err, "cannot write to %s: %s", what, strerror(errno));
    else if (st != VTB_OK)
        snprintf(err, n_err, "%s: %s (%s)", what, vtb_integrator_errmsg(it), vtb_strerror(st));
    return st;
}

char *vtbcs_summary(const vtbcs_session *s, const vtb_integrator *it, double wall)
{
    if (s == NULL || it == NULL || !s->is_resolved) return NULL;
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    if (f == NULL) return NULL;
    const char *what = "summary";
    int st = vtbc_summary(f, &s->resolved, it, NULL, wall, &what);
    if (fclose(f) != 0 || st != VTB_OK) {
        free(text);
        return NULL;
    }
    return text;
}

int vtbcs_train_layout(int n, const double *length, const double *lc, const double *lt,
                       double spacing, double *start, double *ring)
{
    if (n < 0 || n > VTB_MAX_CARS || length == NULL || lc == NULL || lt == NULL ||
        start == NULL || ring == NULL)
        return 1;
    vtbc_train_layout(n, length, lc, lt, spacing, NULL, start, ring);
    return 0;
}

int vtbcs_info(const vtbcs_session *s, int what)
{
    if (s == NULL) return -1;
    const struct vtb_case *c = s->is_resolved ? &s->resolved : &s->given;
    switch (what) {
    case 0: return vtbc_uses_rail(c);
    case 1: return c->static_mode;
    case 2: return c->n_cars;
    case 3: return vtbc_uses_resistance(c);
    case 4: return c->out[0] != '\0';
    default: return -1;
    }
}
