/* The track handle: parameters, gradient and irregularity profiles and
 * monitor points.  The rail's finite elements are in rail_fe.c. */
#include "track.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "keys.h"

#define STR_(x) #x
#define STR(x) STR_(x)
static const struct vtbi_key_info track_keys[VTB_TRACK_NKEYS] = {
    [VTB_TRACK_E] = VTBI_POSITIVE("E", "e", 2.06e11, "Pa"),
    [VTB_TRACK_I] = VTBI_POSITIVE("I", "i", 3.217e-5, "m^4"),
    [VTB_TRACK_A] = VTBI_POSITIVE("A", "a", 7.745e-3, "m^2"),
    [VTB_TRACK_M1] = VTBI_POSITIVE("m1", NULL, 60.64, "kg/m"),
    [VTB_TRACK_SPACING] = VTBI_POSITIVE("support spacing", "spacing", 0.6, "m"),
    [VTB_TRACK_KZ1] = VTBI_POSITIVE("kz1", NULL, 3.43e7, "N/m"),
    [VTB_TRACK_CZ1] = VTBI_NONNEGATIVE("cz1", NULL, 3.0e4, "N s/m"),
    [VTB_TRACK_KX1] = VTBI_POSITIVE("kx1", NULL, 7.5e7, "N/m"),
    [VTB_TRACK_CX1] = VTBI_NONNEGATIVE("cx1", NULL, 6.0e4, "N s/m"),
    [VTB_TRACK_AR] = VTBI_NONNEGATIVE("ar", NULL, 0.0, "1/s"),
    [VTB_TRACK_BR] = VTBI_NONNEGATIVE("br", NULL, 0.0, "s"),
    /* the ring's; vtb_track_create() gives the long track 1200 m */
    [VTB_TRACK_LENGTH] = {"length", 120.0, 0.0, INFINITY, 1, 0, 0, 0, "finite and > 0", "m",
                          NULL, VTBI_KEY_NONFINITE | VTB_KEY_DEPENDS},
    [VTB_TRACK_ELEMENTS_PER_SPAN] = {"elements per span", 1.0, 1.0,
                                     VTB_TRACK_MAX_ELEMENTS_PER_SPAN, 0, 0, 1, 0,
                                     "a whole number in [1, " STR(
                                         VTB_TRACK_MAX_ELEMENTS_PER_SPAN) "]",
                                     "1", "elements_per_span", VTBI_KEY_NONFINITE},
    [VTB_TRACK_ELEMENT_BENDING] = VTBI_SWITCH("element bending", "element_bending", 1.0),
    [VTB_TRACK_ALPHA] = VTBI_NONNEGATIVE("alpha", NULL, 1.2e-5, "1/K"),
    [VTB_TRACK_RAIL_TEMPERATURE_CHANGE] = {"rail temperature change", 0.0, -200.0, 200.0, 0, 0,
                                           0, 0, "finite, |dT| <= 200 K", "K",
                                           "rail_temperature_change", VTBI_KEY_NONFINITE},
    [VTB_TRACK_FREE_ENDS] = VTBI_SWITCH("free ends", "free_ends", 0.0),
};

const struct vtbi_key_info *vtbi_track_keys(int *n)
{
    *n = VTB_TRACK_NKEYS;
    return track_keys;
}

int vtb_track_create(int kind, vtb_track **out)
{
    if (out == NULL) return VTB_E_NULL;
    *out = NULL;
    if (kind != VTB_TRACK_CIRCULAR && kind != VTB_TRACK_LONG && kind != VTB_TRACK_RIGID)
        return VTB_E_INVALID;
    vtb_track *t = calloc(1, sizeof *t);
    double *gx = malloc(sizeof(double)), *gi = malloc(sizeof(double));
    if (t == NULL || gx == NULL || gi == NULL) {
        free(t);
        free(gx);
        free(gi);
        return VTB_E_NOMEM;
    }
    t->err = t->err_buf;
    t->kind = kind;
    vtb_track_zones_default(&t->zones);
    for (int k = 0; k < VTB_TRACK_NKEYS; ++k) t->p[k] = track_keys[k].value;
    if (kind == VTB_TRACK_LONG) t->p[VTB_TRACK_LENGTH] = 1200.0; /* 2000 spacings */
    gx[0] = 0.0;
    gi[0] = 0.0;
    t->n_gradient = 1;
    t->gradient_x = gx;
    t->gradient_permille = gi;
    *out = t;
    return VTB_OK;
}

void vtb_track_free(vtb_track *t)
{
    if (t == NULL) return;
    free(t->gradient_x);
    free(t->gradient_permille);
    free(t->irregularity_x);
    free(t->irregularity_r);
    free(t->monitor_x);
    vtb_track_zones_free(&t->zones);
    free(t);
}

static double *copy_array(const double *src, size_t n)
{
    if (n == 0) return NULL;
    double *dst = malloc(n * sizeof(double));
    if (dst != NULL) memcpy(dst, src, n * sizeof(double));
    return dst;
}

vtb_track *vtb_track_clone(const vtb_track *t)
{
    vtb_track *c = malloc(sizeof *c);
    if (c == NULL) return NULL;
    *c = *t;
    c->err = c->err_buf;
    c->gradient_x = copy_array(t->gradient_x, t->n_gradient);
    c->gradient_permille = copy_array(t->gradient_permille, t->n_gradient);
    c->irregularity_x = copy_array(t->irregularity_x, t->n_irregularity);
    c->irregularity_r = copy_array(t->irregularity_r, t->n_irregularity);
    c->monitor_x = copy_array(t->monitor_x, (size_t)t->n_monitor);
    c->cap_monitor = t->n_monitor;
    int zones_failed = vtb_track_zones_copy(&c->zones, &t->zones);
    if (zones_failed ||c->gradient_x == NULL || c->gradient_permille == NULL ||
        (t->n_irregularity > 0 && (c->irregularity_x == NULL || c->irregularity_r == NULL)) ||
        (t->n_monitor > 0 && c->monitor_x == NULL)) {
        vtb_track_free(c);
        return NULL;
    }
    return c;
}

int vtb_track_kind(const vtb_track *t, int *kind)
{
    if (t == NULL) return VTB_E_NULL;
    if (kind == NULL)
        return vtb_fail(t->err, VTB_E_NULL, "vtb_track_kind: kind is NULL");
    *kind = t->kind;
    return VTB_OK;
}

int vtb_track_set(vtb_track *t, int key, double value)
{
    if (t == NULL) return VTB_E_NULL;
    if (key < 0 || key >= VTB_TRACK_NKEYS)
        return vtb_fail(t->err, VTB_E_KEY, "unknown track key %d", key);
    int s = vtbi_key_check(t->err, 0, &track_keys[key], "track", value);
    if (s != VTB_OK) return s;
    t->p[key] = value;
    t->err[0] = '\0';
    return VTB_OK;
}

int vtb_track_get(const vtb_track *t, int key, double *value)
{
    if (t == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(t->err, VTB_E_NULL, "vtb_track_get: value is NULL");
    if (key < 0 || key >= VTB_TRACK_NKEYS)
        return vtb_fail(t->err, VTB_E_KEY, "unknown track key %d", key);
    *value = t->p[key];
    return VTB_OK;
}

const char *vtb_track_errmsg(const vtb_track *t)
{
    return t == NULL ? VTB_NULL_HANDLE_MSG : t->err;
}

/* Check that x[0..n-1] is finite and strictly increasing. */
static int check_increasing(char *err, const char *what, size_t n, const double *x)
{
    for (size_t j = 0; j < n; ++j) {
        if (!vtb_finite(x[j]))
            return vtb_fail(err, VTB_E_INVALID, "%s chainage %zu is not finite (%g)", what, j,
                            x[j]);
        if (j > 0 && !(x[j] > x[j - 1]))
            return vtb_fail(err, VTB_E_INVALID,
                            "%s chainages must be strictly increasing: x[%zu] = %g after "
                            "x[%zu] = %g",
                            what, j, x[j], j - 1, x[j - 1]);
    }
    return VTB_OK;
}

int vtb_track_set_gradient(vtb_track *t, size_t n, const double *x_start,
                           const double *permille)
{
    if (t == NULL) return VTB_E_NULL;
    if (x_start == NULL || permille == NULL)
        return vtb_fail(t->err, VTB_E_NULL, "gradient profile: x_start and permille needed");
    if (n == 0)
        return vtb_fail(t->err, VTB_E_INVALID, "gradient profile needs at least 1 segment");
    int s = check_increasing(t->err, "gradient", n, x_start);
    if (s != VTB_OK) return s;
    for (size_t j = 0; j < n; ++j)
        if (!vtb_finite(permille[j]) || fabs(permille[j]) > 1000.0)
            return vtb_fail(t->err, VTB_E_INVALID,
                            "gradient %zu must be finite, within +-1000 per mille, got %g", j,
                            permille[j]);
    double *gx = copy_array(x_start, n), *gi = copy_array(permille, n);
    if (gx == NULL || gi == NULL) {
        free(gx);
        free(gi);
        return vtb_fail(t->err, VTB_E_NOMEM, "gradient profile: out of memory");
    }
    free(t->gradient_x);
    free(t->gradient_permille);
    t->gradient_x = gx;
    t->gradient_permille = gi;
    t->n_gradient = n;
    t->err[0] = '\0';
    return VTB_OK;
}

int vtb_track_set_irregularity(vtb_track *t, size_t n, const double *x, const double *r)
{
    if (t == NULL) return VTB_E_NULL;
    if (n == 0) {
        free(t->irregularity_x);
        free(t->irregularity_r);
        t->irregularity_x = t->irregularity_r = NULL;
        t->n_irregularity = 0;
        t->err[0] = '\0';
        return VTB_OK;
    }
    if (x == NULL || r == NULL)
        return vtb_fail(t->err, VTB_E_NULL, "irregularity: x and r arrays needed");
    if (n < 2)
        return vtb_fail(t->err, VTB_E_INVALID, "irregularity needs at least 2 samples, got %zu",
                        n);
    int s = check_increasing(t->err, "irregularity", n, x);
    if (s != VTB_OK) return s;
    for (size_t j = 0; j < n; ++j)
        if (!vtb_finite(r[j]) || fabs(r[j]) > 0.1)
            return vtb_fail(t->err, VTB_E_INVALID,
                            "irregularity sample %zu must be finite and within +-0.1 m, got %g",
                            j, r[j]);
    double *cx = copy_array(x, n), *cr = copy_array(r, n);
    if (cx == NULL || cr == NULL) {
        free(cx);
        free(cr);
        return vtb_fail(t->err, VTB_E_NOMEM, "irregularity: out of memory");
    }
    free(t->irregularity_x);
    free(t->irregularity_r);
    t->irregularity_x = cx;
    t->irregularity_r = cr;
    t->n_irregularity = n;
    t->err[0] = '\0';
    return VTB_OK;
}

int vtb_track_add_monitor(vtb_track *t, double x, int *index)
{
    if (t == NULL) return VTB_E_NULL;
    if (!vtb_finite(x))
        return vtb_fail(t->err, VTB_E_INVALID, "monitor chainage must be finite, got %g", x);
    if (t->n_monitor == t->cap_monitor) {
        int cap = t->cap_monitor == 0 ? 4 : 2 * t->cap_monitor;
        double *m = realloc(t->monitor_x, (size_t)cap * sizeof(double));
        if (m == NULL) return vtb_fail(t->err, VTB_E_NOMEM, "monitor points: out of memory");
        t->monitor_x = m;
        t->cap_monitor = cap;
    }
    t->monitor_x[t->n_monitor] = x;
    if (index != NULL) *index = t->n_monitor;
    t->n_monitor++;
    t->err[0] = '\0';
    return VTB_OK;
}

int vtb_track_monitor_count(const vtb_track *t, int *n)
{
    if (t == NULL) return VTB_E_NULL;
    if (n == NULL)
        return vtb_fail(t->err, VTB_E_NULL, "vtb_track_monitor_count: n is NULL");
    *n = t->n_monitor;
    return VTB_OK;
}

/* Index j of the last breakpoint with xs[j] <= x (0 if x < xs[0]). */
static size_t segment_of(const double *xs, size_t n, double x, size_t *hint)
{
    size_t j = hint != NULL && *hint < n ? *hint : 0;
    while (j + 1 < n && xs[j + 1] <= x) ++j;
    while (j > 0 && xs[j] > x) --j;
    if (hint != NULL) *hint = j;
    return j;
}

double vtb_gradient_at(const vtb_track *t, double x, size_t *hint)
{
    return t->gradient_permille[segment_of(t->gradient_x, t->n_gradient, x, hint)];
}

double vtb_gradient_segment(const vtb_track *t, double x, size_t *hint, double *lo, double *hi)
{
    const double *xs = t->gradient_x;
    const size_t n = t->n_gradient, j = segment_of(xs, n, x, hint);
    /* segment_of gives j for every x in [xs[j], xs[j + 1]), the first
     * segment below xs[1] and the last from xs[n - 1] on (the chainages
     * are finite and strictly increasing, vtb_track_set_gradient) */
    *lo = j == 0 ? -INFINITY : xs[j];
    *hi = j + 1 < n ? xs[j + 1] : INFINITY;
    return t->gradient_permille[j];
}

double vtb_gradient_integral(const vtb_track *t, double x)
{
    /* Integral from 0: sum the segments between 0 and x with signs. */
    const double *xs = t->gradient_x, *gi = t->gradient_permille;
    size_t n = t->n_gradient;
    double lo = x < 0.0 ? x : 0.0, hi = x < 0.0 ? 0.0 : x;
    double total = 0.0;
    for (size_t j = 0; j < n; ++j) {
        double a = j == 0 ? -INFINITY : xs[j];
        double b = j + 1 < n ? xs[j + 1] : INFINITY;
        double s = a > lo ? a : lo, e = b < hi ? b : hi;
        if (e > s) total += gi[j] * (e - s);
    }
    return x < 0.0 ? -total : total;
}

/* vtb_irregularity_at past its smooth rail (track.h) */
int vtb_irregularity_sampled_at(const vtb_track *t, double x, size_t *hint, double *r,
                                double *slope)
{
    size_t n = t->n_irregularity;
    *r = *slope = 0.0;
    if (n == 0) return 0;
    const double *xs = t->irregularity_x, *rs = t->irregularity_r;
    if (x < xs[0] || x > xs[n - 1]) return -1;
    size_t j = segment_of(xs, n, x, hint);
    if (j + 1 >= n) j = n - 2;
    double s = (rs[j + 1] - rs[j]) / (xs[j + 1] - xs[j]);
    *slope = s;
    *r = rs[j] + s * (x - xs[j]);
    return 0;
}
