/* Track: parameters, gradient and irregularity profiles, monitor points,
 * and the finite-element rail of docs/MODEL.md section 3. */
#include "track.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum value_rule { RULE_POSITIVE, RULE_NONNEGATIVE, RULE_PER_SPAN, RULE_FLAG, RULE_TEMPERATURE };

static const struct {
    const char *name;
    double value;
    enum value_rule rule;
} track_keys[VTB_TRACK_NKEYS] = {
    [VTB_TRACK_E] = {"E", 2.06e11, RULE_POSITIVE},
    [VTB_TRACK_I] = {"I", 3.217e-5, RULE_POSITIVE},
    [VTB_TRACK_A] = {"A", 7.745e-3, RULE_POSITIVE},
    [VTB_TRACK_M1] = {"m1", 60.64, RULE_POSITIVE},
    [VTB_TRACK_SPACING] = {"support spacing", 0.6, RULE_POSITIVE},
    [VTB_TRACK_KZ1] = {"kz1", 3.43e7, RULE_POSITIVE},
    [VTB_TRACK_CZ1] = {"cz1", 3.0e4, RULE_NONNEGATIVE},
    [VTB_TRACK_KX1] = {"kx1", 7.5e7, RULE_POSITIVE},
    [VTB_TRACK_CX1] = {"cx1", 6.0e4, RULE_NONNEGATIVE},
    [VTB_TRACK_AR] = {"ar", 0.0, RULE_NONNEGATIVE},
    [VTB_TRACK_BR] = {"br", 0.0, RULE_NONNEGATIVE},
    [VTB_TRACK_LENGTH] = {"length", 120.0, RULE_POSITIVE},
    [VTB_TRACK_ELEMENTS_PER_SPAN] = {"elements per span", 1.0, RULE_PER_SPAN},
    [VTB_TRACK_ELEMENT_BENDING] = {"element bending", 1.0, RULE_FLAG},
    [VTB_TRACK_ALPHA] = {"alpha", 1.2e-5, RULE_NONNEGATIVE},
    [VTB_TRACK_RAIL_TEMPERATURE_CHANGE] = {"rail temperature change", 0.0, RULE_TEMPERATURE},
    [VTB_TRACK_FREE_ENDS] = {"free ends", 0.0, RULE_FLAG},
};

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
    const char *name = track_keys[key].name;
    if (track_keys[key].rule == RULE_POSITIVE && (!vtb_finite(value) || value <= 0.0))
        return vtb_fail(t->err, VTB_E_INVALID, "track %s must be finite and > 0, got %g", name,
                        value);
    if (track_keys[key].rule == RULE_NONNEGATIVE && (!vtb_finite(value) || value < 0.0))
        return vtb_fail(t->err, VTB_E_INVALID, "track %s must be finite and >= 0, got %g",
                        name, value);
    if (track_keys[key].rule == RULE_PER_SPAN &&
        !(value >= 1.0 && value <= VTB_TRACK_MAX_ELEMENTS_PER_SPAN && value == floor(value)))
        return vtb_fail(t->err, VTB_E_INVALID, "track %s must be a whole number in [1, %d], got %g",
                        name, VTB_TRACK_MAX_ELEMENTS_PER_SPAN, value);
    if (track_keys[key].rule == RULE_TEMPERATURE && (!vtb_finite(value) || fabs(value) > 200.0))
        return vtb_fail(t->err, VTB_E_INVALID,
                        "track %s must be finite, |dT| <= 200 K, got %g", name, value);
    if (track_keys[key].rule == RULE_FLAG && !(value == 0.0 || value == 1.0))
        return vtb_fail(t->err, VTB_E_INVALID, "track %s must be 0 or 1, got %g", name, value);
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

int vtb_irregularity_at(const vtb_track *t, double x, size_t *hint, double *r, double *slope)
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

/* ---- finite elements --------------------------------------------------- */

void vtb_fe_free(struct vtb_fe *fe)
{
    free(fe->node_dof);
    free(fe->row_ptr);
    free(fe->col);
    free(fe->k);
    free(fe->m);
    free(fe->support_damping);
    free(fe->support_k);
    free(fe->element_dof);
    memset(fe, 0, sizeof *fe);
}

/* Element matrices in local order (z1, th1, x1, z2, th2, x2). */
static void element_matrices(const double *p, double l, double ke[36], double me[36])
{
    const double EI = p[VTB_TRACK_E] * p[VTB_TRACK_I], EA = p[VTB_TRACK_E] * p[VTB_TRACK_A];
    const double m1 = p[VTB_TRACK_M1];
    static const int bend[4] = {0, 1, 3, 4}, axial[2] = {2, 5};
    const double kb[16] = {12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l,
                           -12, -6 * l, 12, -6 * l, 6 * l, 2 * l * l, -6 * l, 4 * l * l};
    const double mb[16] = {156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l,
                           54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l};
    const double ka[4] = {1, -1, -1, 1}, ma[4] = {140, 70, 70, 140};
    memset(ke, 0, 36 * sizeof(double));
    memset(me, 0, 36 * sizeof(double));
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            ke[bend[a] * 6 + bend[b]] = EI / (l * l * l) * kb[a * 4 + b];
            me[bend[a] * 6 + bend[b]] = m1 * l / 420.0 * mb[a * 4 + b];
        }
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
            ke[axial[a] * 6 + axial[b]] = EA / l * ka[a * 2 + b];
            me[axial[a] * 6 + axial[b]] = m1 * l / 420.0 * ma[a * 2 + b];
        }
}

static void element_dofs(const struct vtb_fe *fe, int e, int dof[6])
{
    int n0 = e, n1 = (e + 1) % fe->n_nodes;
    for (int d = 0; d < 3; ++d) {
        dof[d] = fe->node_dof[3 * n0 + d];
        dof[3 + d] = fe->node_dof[3 * n1 + d];
    }
}

/* Build the mesh, the CSR pattern (a DOF couples with the DOFs of its own
 * and neighbouring nodes: at most 9 columns a row) and the matrices.  Each
 * support span holds ELEMENTS_PER_SPAN equal elements, the supports on the
 * span ends. */
int vtb_fe_build(const vtb_track *t, struct vtb_fe *fe, char *err)
{
    memset(fe, 0, sizeof *fe);
    const double spacing = t->p[VTB_TRACK_SPACING], length = t->p[VTB_TRACK_LENGTH];
    const int per_span = (int)t->p[VTB_TRACK_ELEMENTS_PER_SPAN];
    const double l = spacing / per_span;
    double ratio = length / spacing;
    long n_span = lround(ratio);
    if (n_span < 3 || fabs(ratio - (double)n_span) > 1e-6 * ratio)
        return vtb_fail(err, VTB_E_INVALID,
                        "track length %g m must be a whole number (>= 3) of support spacings "
                        "%g m (it is %.6g)",
                        length, spacing, ratio);
    long n_el = n_span * per_span;
    if (n_el > 10000000)
        return vtb_fail(err, VTB_E_INVALID, "track of %ld elements is too large", n_el);
    fe->periodic = t->kind == VTB_TRACK_CIRCULAR;
    fe->n_elements = (int)n_el;
    fe->n_nodes = fe->periodic ? (int)n_el : (int)n_el + 1;
    fe->per_span = per_span;
    fe->l = l;
    fe->spacing = spacing;
    fe->length = length;
    fe->element_bending = t->p[VTB_TRACK_ELEMENT_BENDING] != 0.0;
    fe->EI = t->p[VTB_TRACK_E] * t->p[VTB_TRACK_I];
    fe->EA = t->p[VTB_TRACK_E] * t->p[VTB_TRACK_A];
    fe->free_ends = !fe->periodic && t->p[VTB_TRACK_FREE_ENDS] != 0.0;
    fe->node_dof = malloc(3 * (size_t)fe->n_nodes * sizeof(int));
    if (fe->node_dof == NULL) goto nomem;
    int nd = 0;
    for (int i = 0; i < fe->n_nodes; ++i) {
        int fixed = !fe->periodic && (i == 0 || i == fe->n_nodes - 1);
        for (int d = 0; d < 3; ++d)
            fe->node_dof[3 * i + d] = fixed && !(d == 2 && fe->free_ends) ? -1 : nd++;
    }
    fe->n_dof = nd;

    /* Pattern: a DOF couples with the DOFs of its own and neighbouring
     * nodes (bending: z, th of both; axial: x of both).  Build row-wise
     * from the node structure: columns of node i-1, i, i+1. */
    const int width = 9;
    fe->row_ptr = calloc((size_t)nd + 1, sizeof(int));
    fe->col = malloc((size_t)nd * width * sizeof(int));
    fe->k = calloc((size_t)nd * width, sizeof(double));
    fe->m = calloc((size_t)nd * width, sizeof(double));
    fe->support_damping = calloc((size_t)nd, sizeof(double));
    fe->support_k = calloc((size_t)nd, sizeof(double));
    if (fe->row_ptr == NULL || fe->col == NULL || fe->k == NULL || fe->m == NULL ||
        fe->support_damping == NULL || fe->support_k == NULL)
        goto nomem;
    /* Every row gets exactly its candidate columns (free ones), sorted. */
    int pos = 0;
    for (int i = 0; i < fe->n_nodes; ++i) {
        for (int d = 0; d < 3; ++d) {
            int r = fe->node_dof[3 * i + d];
            if (r < 0) continue;
            fe->row_ptr[r] = pos;
            int cols[9], nc = 0;
            for (int off = -1; off <= 1; ++off) {
                int j = i + off;
                if (fe->periodic) j = (j + fe->n_nodes) % fe->n_nodes;
                else if (j < 0 || j >= fe->n_nodes) continue;
                int dd[2], ndd = 0;
                if (d == 2) dd[ndd++] = 2;
                else {
                    dd[ndd++] = 0;
                    dd[ndd++] = 1;
                }
                for (int q = 0; q < ndd; ++q) {
                    int c = fe->node_dof[3 * j + dd[q]];
                    if (c < 0) continue;
                    int dup = 0;
                    for (int z = 0; z < nc; ++z) dup |= cols[z] == c;
                    if (!dup) cols[nc++] = c;
                }
            }
            for (int a = 1; a < nc; ++a) /* insertion sort */
                for (int b = a; b > 0 && cols[b - 1] > cols[b]; --b) {
                    int tmp = cols[b];
                    cols[b] = cols[b - 1];
                    cols[b - 1] = tmp;
                }
            for (int a = 0; a < nc; ++a) fe->col[pos++] = cols[a];
        }
    }
    fe->row_ptr[nd] = pos;

    double *ke = fe->ke, *me = fe->me;
    element_matrices(t->p, l, ke, me);
    fe->element_dof = malloc(6 * (size_t)fe->n_elements * sizeof(int));
    if (fe->element_dof == NULL) goto nomem;
    for (int e = 0; e < fe->n_elements; ++e) {
        int dof[6];
        element_dofs(fe, e, dof);
        for (int a = 0; a < 6; ++a) fe->element_dof[6 * e + a] = dof[a] < 0 ? nd : dof[a];
        for (int a = 0; a < 6; ++a) {
            if (dof[a] < 0) continue;
            for (int b = 0; b < 6; ++b) {
                if (dof[b] < 0 || (ke[a * 6 + b] == 0.0 && me[a * 6 + b] == 0.0)) continue;
                int r = dof[a], c = dof[b], q;
                for (q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q)
                    if (fe->col[q] == c) break;
                fe->k[q] += ke[a * 6 + b];
                fe->m[q] += me[a * 6 + b];
            }
        }
    }
    /* a free node's rows: its left element sees it as local node 2 (DOFs
     * 3, 4, 5), its right one as local node 1 (DOFs 0, 1, 2) */
    for (int w = 0; w < 2; ++w) {
        const double *A = w == 0 ? me : ke;
        double *S = w == 0 ? fe->ms : fe->ks;
        for (int d = 0; d < 2; ++d) {
            const int lrow = 3 + d, rrow = d; /* the row in the left and right element */
            double *o = S + 6 * d;
            o[0] = A[lrow * 6 + 0];
            o[1] = A[lrow * 6 + 1];
            o[2] = A[lrow * 6 + 3] + A[rrow * 6 + 0];
            o[3] = A[lrow * 6 + 4] + A[rrow * 6 + 1];
            o[4] = A[rrow * 6 + 3];
            o[5] = A[rrow * 6 + 4];
        }
        S[12] = A[5 * 6 + 2];
        S[13] = A[5 * 6 + 5] + A[2 * 6 + 2];
        S[14] = A[2 * 6 + 5];
    }
    /* Discrete supports on the span ends: springs into K, dashpots aside;
     * every support's axial spring the factor's (rail_law.h); a free end
     * node is no support. */
    const double kx = vtb_track_factor_kx(t);
    for (int i = 0; i < fe->n_nodes; i += per_span) {
        int rz = fe->node_dof[3 * i], rx = fe->node_dof[3 * i + 2];
        if (rz < 0) continue;
        for (int s = 0; s < 2; ++s) {
            int r = s == 0 ? rz : rx;
            double k = s == 0 ? t->p[VTB_TRACK_KZ1] : kx;
            for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q)
                if (fe->col[q] == r) fe->k[q] += k;
            fe->support_k[r] = k;
            fe->support_damping[r] = s == 0 ? t->p[VTB_TRACK_CZ1] : t->p[VTB_TRACK_CX1];
        }
    }
    return VTB_OK;
nomem:
    vtb_fe_free(fe);
    return vtb_fail(err, VTB_E_NOMEM, "track finite elements: out of memory");
}

void vtb_fe_band_ordering(const struct vtb_fe *fe, int *perm)
{
    const int nn = fe->n_nodes;
    int k = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (int p = 0; p < nn; ++p) {
            /* the p-th node of the ordering */
            int i = !fe->periodic ? p : (p % 2 == 0 ? p / 2 : nn - 1 - p / 2);
            const int *nd = &fe->node_dof[3 * i];
            if (pass == 0) {
                if (nd[0] >= 0) perm[k++] = nd[0];
                if (nd[1] >= 0) perm[k++] = nd[1];
            } else if (nd[2] >= 0) {
                perm[k++] = nd[2];
            }
        }
}

/* One free node's three rows: l, c, r are (z, th, x) of the nodes before,
 * at and after it. */
static inline void node_rows(const double *restrict S, const double *l, const double *c,
                             const double *r, double *restrict o)
{
    o[0] = S[0] * l[0] + S[1] * l[1] + S[2] * c[0] + S[3] * c[1] + S[4] * r[0] + S[5] * r[1];
    o[1] = S[6] * l[0] + S[7] * l[1] + S[8] * c[0] + S[9] * c[1] + S[10] * r[0] + S[11] * r[1];
    o[2] = S[12] * l[2] + S[13] * c[2] + S[14] * r[2];
}

void vtb_fe_element_product(const struct vtb_fe *fe, char which, const double *restrict w,
                            double *restrict out)
{
    const double *S = which == 'm' ? fe->ms : fe->ks;
    static const double fixed[3] = {0.0, 0.0, 0.0};
    if (fe->free_ends) { /* not 3 free DOFs a node: by the assembled CSR rows */
        const double *A = which == 'm' ? fe->m : fe->k;
        for (int r = 0; r < fe->n_dof; ++r) {
            double s = which == 'm' ? 0.0 : -fe->support_k[r] * w[r];
            for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) s += A[q] * w[fe->col[q]];
            out[r] = s;
        }
        out[fe->n_dof] = 0.0;
        return;
    }
    const int nf = fe->n_dof / 3; /* free nodes, numbered 3 DOFs after 3 */
    out[fe->n_dof] = 0.0;
    if (nf == 1) {
        node_rows(S, fe->periodic ? w : fixed, w, fe->periodic ? w : fixed, out);
        return;
    }
    /* the first and last free nodes: their neighbour round the ring, or a
     * fixed end of the long track */
    const double *last = w + 3 * (nf - 1);
    node_rows(S, fe->periodic ? last : fixed, w, w + 3, out);
    for (int k = 1; k < nf - 1; ++k) {
        const double *c = w + 3 * k;
        node_rows(S, c - 3, c, c + 3, out + 3 * k);
    }
    node_rows(S, last - 3, last, fe->periodic ? w : fixed, out + 3 * (nf - 1));
}

double vtb_fe_track_position(const struct vtb_fe *fe, double x)
{
    if (!fe->periodic) return x;
    double s = fmod(x, fe->length);
    if (s < 0.0) s += fe->length;
    if (s >= fe->length) s = 0.0;
    return s;
}

void vtb_fe_local_response(const struct vtb_fe *fe, const struct vtb_rail_point *load,
                           const struct vtb_rail_point *at, double *gz, double *gx)
{
    *gz = *gx = 0.0;
    if (!fe->element_bending || load->element != at->element) return;
    /* s <= a: w(s) = b^2 s^2 (3 a l - s (3 a + b)) / (6 EI l^3), u(s) = s b / (EA l);
     * s >= a mirrored (a, b the load's distances to the ends) */
    const double l = fe->l;
    double a = load->xi * l, b = l - a, s = at->xi * l;
    if (s > a) {
        s = l - s;
        double tmp = a;
        a = b;
        b = tmp;
    }
    *gz = b * b * s * s * (3.0 * a * l - s * (3.0 * a + b)) / (6.0 * fe->EI * l * l * l);
    *gx = s * b / (fe->EA * l);
}

int vtb_fe_locate(const struct vtb_fe *fe, double x, struct vtb_rail_point *pt)
{
    double s = vtb_fe_track_position(fe, x);
    if (!fe->periodic && (s < 0.0 || s > fe->length)) return -1;
    int e = (int)floor(s / fe->l);
    if (e >= fe->n_elements) e = fe->n_elements - 1;
    if (e < 0) e = 0;
    double l = fe->l, xi = s / l - e;
    element_dofs(fe, e, pt->dof);
    pt->element = e;
    pt->xi = xi;
    double xi2 = xi * xi, xi3 = xi2 * xi;
    pt->nz[0] = 1.0 - 3.0 * xi2 + 2.0 * xi3;
    pt->nz[1] = l * (xi - 2.0 * xi2 + xi3);
    pt->nz[2] = 0.0;
    pt->nz[3] = 3.0 * xi2 - 2.0 * xi3;
    pt->nz[4] = l * (xi3 - xi2);
    pt->nz[5] = 0.0;
    pt->dnz[0] = (-6.0 * xi + 6.0 * xi2) / l;
    pt->dnz[1] = 1.0 - 4.0 * xi + 3.0 * xi2;
    pt->dnz[2] = 0.0;
    pt->dnz[3] = (6.0 * xi - 6.0 * xi2) / l;
    pt->dnz[4] = 3.0 * xi2 - 2.0 * xi;
    pt->dnz[5] = 0.0;
    for (int a = 0; a < 6; ++a) pt->nx[a] = 0.0;
    pt->nx[2] = 1.0 - xi;
    pt->nx[5] = xi;
    pt->cz = pt->dcz = pt->cx = 0.0;
    if (fe->element_bending) {
        /* the fixed-fixed beam and bar under a unit point load at a = xi l,
         * b = (1 - xi) l */
        const double a = xi, b = 1.0 - xi;
        pt->cz = l * l * l * a * a * a * b * b * b / (3.0 * fe->EI);
        pt->dcz = l * l * a * a * b * b * (b - a) / fe->EI;
        pt->cx = l * a * b / fe->EA;
    }
    return 0;
}
