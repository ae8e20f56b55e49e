/* The finite-element rail of docs/MODEL.md section 3: the mesh of a
 * track's rail, its matrices, products with them, the band ordering and
 * the points on it. */
#include "rail_fe.h"

#include "band_solver.h"
#include "pair.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    int n0 = e, n1 = e + 1 == fe->n_nodes ? 0 : e + 1; /* e < n_elements <= n_nodes */
    /* all read before any is written: no overlap of dof and node_dof to test */
    const int *p0 = fe->node_dof + 3 * n0, *p1 = fe->node_dof + 3 * n1;
    const int d0 = p0[0], d1 = p0[1], d2 = p0[2], d3 = p1[0], d4 = p1[1], d5 = p1[2];
    dof[0] = d0;
    dof[1] = d1;
    dof[2] = d2;
    dof[3] = d3;
    dof[4] = d4;
    dof[5] = d5;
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

double vtb_fe_quadratic(const struct vtb_fe *fe, const double *vals, const double *x,
                        const double *y)
{
    double s = 0.0;
    for (int r = 0; r < fe->n_dof; ++r) {
        double row = 0.0;
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) row += vals[q] * y[fe->col[q]];
        s += x[r] * row;
    }
    return s;
}

/* The node p-th in the band ordering: in order along a long track,
 * alternately from both sides of node 0 round the ring. */
static int band_node(const struct vtb_fe *fe, int p)
{
    const int nn = fe->n_nodes;
    return !fe->periodic ? p : (p % 2 == 0 ? p / 2 : nn - 1 - p / 2);
}

/* Node i's bending DOFs (z, th), or its axial one, at perm + *k on. */
static void put_node(const struct vtb_fe *fe, int i, int axial, int *perm, int *k)
{
    const int *nd = &fe->node_dof[3 * i];
    if (!axial) {
        if (nd[0] >= 0) perm[(*k)++] = nd[0];
        if (nd[1] >= 0) perm[(*k)++] = nd[1];
    } else if (nd[2] >= 0) {
        perm[(*k)++] = nd[2];
    }
}

void vtb_fe_band_ordering(const struct vtb_fe *fe, int *perm)
{
    int k = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (int p = 0; p < fe->n_nodes; ++p) put_node(fe, band_node(fe, p), pass, perm, &k);
}

void vtb_fe_twisted_ordering(const struct vtb_fe *fe, int *perm)
{
    const int nn = fe->n_nodes;
    /* the band ordering's positions of nodes with bending DOFs: p0 .. p1 */
    int p0 = 0, p1 = nn - 1;
    while (p0 < nn && fe->node_dof[3 * band_node(fe, p0)] < 0) ++p0;
    while (p1 >= 0 && fe->node_dof[3 * band_node(fe, p1)] < 0) --p1;
    /* halves of as many nodes (the solve sweeps them as twins): a
     * separator of 1 or 2 nodes along a long track, 2 or 3 round the ring */
    const int nb = p1 - p0 + 1;
    const int n_sep = (fe->periodic ? 2 : 1) + (nb - (fe->periodic ? 2 : 1)) % 2;
    const int half = (nb - n_sep) / 2;
    if (nb < 4 + n_sep) { /* too short to cut */
        vtb_fe_band_ordering(fe, perm);
        return;
    }
    int k = 0;
    for (int p = p0; p < p0 + half; ++p) put_node(fe, band_node(fe, p), 0, perm, &k);
    for (int p = p1; p >= p0 + half + n_sep; --p) put_node(fe, band_node(fe, p), 0, perm, &k);
    for (int p = p0 + half; p < p0 + half + n_sep; ++p) put_node(fe, band_node(fe, p), 0, perm, &k);
    for (int p = 0; p < nn; ++p) put_node(fe, band_node(fe, p), 1, perm, &k);
}

/* The band solves of the two orderings, their widths a constant each; the
 * bending band has twice the axial band's rows: 4 chunks of 5 rows with 5
 * of 2 round the ring, 2 of 3 with 3 of 1 along a long track.  Twisted,
 * each half of the bending band has as many rows as the axial band. */
VTB_BAND_PAIR_SOLVER(ring_bands_solve, 5, 2, 4, 5)
VTB_BAND_PAIR_SOLVER(long_bands_solve, 3, 1, 2, 3)
VTB_BAND_TWIST_SOLVER(ring_twisted_solve, 5, 2, 2, 5)
VTB_BAND_TWIST_SOLVER(long_twisted_solve, 3, 1, 1, 3)

const struct vtb_band_pair *vtb_fe_band_pair(const struct vtb_fe *fe)
{
    static const struct vtb_band_pair ring = {.bw = {5, 2}, .solve = ring_bands_solve},
                                      along = {.bw = {3, 1}, .solve = long_bands_solve};
    return fe->periodic ? &ring : &along;
}

const struct vtb_band_pair *vtb_fe_twisted_pair(const struct vtb_fe *fe)
{
    static const struct vtb_band_pair ring = {.bw = {5, 2}, .twisted = 1,
                                              .solve = ring_twisted_solve},
                                      along = {.bw = {3, 1}, .twisted = 1,
                                               .solve = long_twisted_solve};
    return fe->periodic ? &ring : &along;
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

/* The rows of node DOFs i..i+2 of S w into out; with `add`, plus add's,
 * into out and out2 (which are not touched without it). */
static inline void node_out(const double *restrict S, const double *l, const double *c,
                            const double *r, int with_add, const double *restrict add,
                            double *restrict out, double *restrict out2, int i)
{
    if (!with_add) {
        node_rows(S, l, c, r, out + i);
        return;
    }
    double o[3];
    node_rows(S, l, c, r, o);
    for (int d = 0; d < 3; ++d) out[i + d] = out2[i + d] = o[d] + add[i + d];
}

#if VTB_HAVE_PAIR
static inline vtb_pair both(double x) { return (vtb_pair){x, x}; }

/* (*lo, *hi) as a pair (with SSE2 movsd, movhpd) */
static inline vtb_pair load_lanes(const double *lo, const double *hi)
{
#if defined(__SSE2__)
    return (vtb_pair)_mm_loadh_pd(_mm_load_sd(lo), hi);
#else
    return (vtb_pair){*lo, *hi};
#endif
}

/* (x[0], y[0]) and (x[1], y[1]) (unpcklpd, shufpd) */
static inline vtb_pair low_low(vtb_pair x, vtb_pair y)
{
#if defined(__SSE2__)
    return (vtb_pair)_mm_unpacklo_pd((__m128d)x, (__m128d)y);
#else
    return (vtb_pair){x[0], y[0]};
#endif
}

static inline vtb_pair high_high(vtb_pair x, vtb_pair y)
{
#if defined(__SSE2__)
    return (vtb_pair)_mm_unpackhi_pd((__m128d)x, (__m128d)y);
#else
    return (vtb_pair){x[1], y[1]};
#endif
}

/* vtb_pair_store, as movupd with SSE2 (GCC merges the memcpy of three
 * adjacent pairs into a copy through the stack) */
static inline void store_pair(double *p, vtb_pair x)
{
#if defined(__SSE2__)
    _mm_storeu_pd(p, (__m128d)x);
#else
    vtb_pair_store(p, x);
#endif
}

/* (x[1], y[0]) */
static inline vtb_pair high_low(vtb_pair x, vtb_pair y)
{
#if defined(__SSE2__)
    return (vtb_pair)_mm_shuffle_pd((__m128d)x, (__m128d)y, 1);
#else
    return (vtb_pair){x[1], y[0]};
#endif
}

/* node_pairs' constants: the z and th rows of S (ms or ks) as pairs of
 * lanes, the x row's entries in both lanes. */
struct node_pair_rows {
    vtb_pair S0, S1, S2, S3, S4, S5, S12, S13, S14; /* z/th rows' lanes, x rows' */
};

/* What node_pairs carries from a pair of nodes to the next: z and th of
 * the nodes before (p) and at (a) the pair's first, both lanes, their x. */
struct node_pair_carry {
    vtb_pair zp, tp, za, ta, xpa;
};

/* One pair of node_pairs, its first DOF i. */
static inline void node_pair(const struct node_pair_rows *R, struct node_pair_carry *c,
                             const double *restrict w, int with_add,
                             const double *restrict add, double *restrict out,
                             double *restrict out2, int i)
{
    const double *wb = w + i + 3;
    vtb_pair zb = both(wb[0]), tb = both(wb[1]), zn = both(wb[3]), tn = both(wb[4]);
    vtb_pair xbn = load_lanes(wb + 2, wb + 5);
    vtb_pair oa = R->S0 * c->zp + R->S1 * c->tp + R->S2 * c->za + R->S3 * c->ta + R->S4 * zb +
                  R->S5 * tb;
    vtb_pair ob = R->S0 * c->za + R->S1 * c->ta + R->S2 * zb + R->S3 * tb + R->S4 * zn +
                  R->S5 * tn;
    vtb_pair ox = R->S12 * c->xpa + R->S13 * high_low(c->xpa, xbn) + R->S14 * xbn;
    /* the rows in DOF order: (z, th) of a, (x of a, z of b), (th, x) of b */
    vtb_pair o1 = low_low(ox, ob), o2 = high_high(ob, ox);
    if (with_add) {
        oa += vtb_pair_load(add + i);
        o1 += vtb_pair_load(add + i + 2);
        o2 += vtb_pair_load(add + i + 4);
    }
    store_pair(out + i, oa);
    store_pair(out + i + 2, o1);
    store_pair(out + i + 4, o2);
    if (with_add) {
        store_pair(out2 + i, oa);
        store_pair(out2 + i + 2, o1);
        store_pair(out2 + i + 4, o2);
    }
    c->zp = zb;
    c->tp = tb;
    c->za = zn;
    c->ta = tn;
    c->xpa = xbn;
}

/* node_out over the free nodes k0 .. k0 + 2 m - 1, two at a time in pairs
 * of doubles: a node's z and th rows (node_rows' o[0], o[1]) in the two
 * lanes of one pair, the x rows of the two nodes in another; the same
 * arithmetic as node_rows (an element's products and sums in its order). */
static inline void node_pairs(const double *restrict S, const double *restrict w, int with_add,
                              const double *restrict add, double *restrict out,
                              double *restrict out2, int k0, int m)
{
    const struct node_pair_rows R = {{S[0], S[6]},  {S[1], S[7]},  {S[2], S[8]},
                                     {S[3], S[9]},  {S[4], S[10]}, {S[5], S[11]},
                                     both(S[12]),   both(S[13]),   both(S[14])};
    const double *wp = w + 3 * (k0 - 1);
    struct node_pair_carry c = {both(wp[0]), both(wp[1]), both(wp[3]), both(wp[4]),
                                load_lanes(wp + 2, wp + 5)};
    int i = 3 * k0;
    const int i_end = 3 * (k0 + 2 * m);
    for (; i + 6 < i_end; i += 12) { /* two pairs a pass: no copies of the carry */
        node_pair(&R, &c, w, with_add, add, out, out2, i);
        node_pair(&R, &c, w, with_add, add, out, out2, i + 6);
    }
    if (i < i_end) node_pair(&R, &c, w, with_add, add, out, out2, i);
}
#endif

/* out = S w (with_add: out, out2 = S w + add) node by node, the free DOFs
 * numbered 3 a node. */
static inline void node_product(const struct vtb_fe *fe, const double *restrict S,
                                const double *restrict w, int with_add, const double *restrict add,
                                double *restrict out, double *restrict out2)
{
    static const double fixed[3] = {0.0, 0.0, 0.0};
    const int nf = fe->n_dof / 3; /* free nodes, numbered 3 DOFs after 3 */
    out[fe->n_dof] = 0.0;
    if (nf == 1) {
        node_out(S, fe->periodic ? w : fixed, w, fe->periodic ? w : fixed, with_add, add, out,
                 out2, 0);
        return;
    }
    /* the first and last free nodes: their neighbour round the ring, or a
     * fixed end of the long track */
    const double *last = w + 3 * (nf - 1);
    node_out(S, fe->periodic ? last : fixed, w, w + 3, with_add, add, out, out2, 0);
    int k = 1;
#if VTB_HAVE_PAIR
    const int m = (nf - 2) / 2; /* pairs of the nodes 1 .. nf - 2 */
    node_pairs(S, w, with_add, add, out, out2, 1, m);
    k += 2 * m;
#endif
    for (; k < nf - 1; ++k) {
        const double *c = w + 3 * k;
        node_out(S, c - 3, c, c + 3, with_add, add, out, out2, 3 * k);
    }
    node_out(S, last - 3, last, fe->periodic ? w : fixed, with_add, add, out, out2, 3 * (nf - 1));
}

void vtb_fe_element_product(const struct vtb_fe *fe, char which, const double *restrict w,
                            double *restrict out)
{
    const double *S = which == 'm' ? fe->ms : fe->ks;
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
    node_product(fe, S, w, 0, NULL, out, NULL);
}

void vtb_fe_mass_product_add(const struct vtb_fe *fe, const double *restrict w,
                             const double *restrict add, double *restrict out,
                             double *restrict out2)
{
    node_product(fe, fe->ms, w, 1, add, out, out2);
}

double vtb_fe_track_position(const struct vtb_fe *fe, double x)
{
    if (!fe->periodic) return x;
    /* fmod's result is exact: x itself on the first lap and x - L on the
     * second (exact there, L/2 <= x <= 2L), so those skip the call */
    const double L = fe->length;
    if (x >= 0.0 && x < L) return x;
    if (x >= L && x < 2.0 * L) return x - L;
    double s = fmod(x, L);
    if (s < 0.0) s += L;
    if (s >= L) s = 0.0;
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
    /* s >= 0 here (or NaN): truncation is floor, without the call */
    int e = (int)(s / fe->l);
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
