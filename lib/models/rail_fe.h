/* The rail's finite-element model (docs/MODEL.md section 3), built from a
 * track handle. */
#ifndef VTB_RAIL_FE_H
#define VTB_RAIL_FE_H

#include "track.h"

/* Finite-element model of the rail: 3 DOF a node (z, th, x).  A support
 * span holds per_span elements; the supports sit on the span ends, the
 * nodes i with i % per_span == 0. */
struct vtb_fe {
    int periodic;
    int n_nodes;
    int n_elements;
    int per_span;  /* elements per support span */
    double l;      /* element length: spacing / per_span */
    double spacing; /* support spacing */
    double length; /* ring length 2L or track length */
    /* the loaded element's own bending under a point load (see
     * vtb_rail_point): 0 off, else EI and EA of the rail */
    int element_bending;
    double EI, EA;
    int n_dof;     /* free DOFs */
    /* the long track's ends free axially (VTB_TRACK_FREE_ENDS): the free
     * DOFs are then not 3 a node, and the element products go by CSR */
    int free_ends;
    double *support_k; /* the supports' stiffness per free DOF (in k) */
    int *node_dof; /* 3 per node: global free index or -1 (fixed) */
    /* Stiffness and consistent mass on one pattern, CSR, both triangles. */
    int *row_ptr;
    int *col;
    double *k;
    double *m;
    double *support_damping; /* diagonal support damping per free DOF */
    /* For fast element-by-element products on the uniform mesh: each
     * element's 6 DOFs, a fixed DOF mapped to the scratch slot n_dof. */
    int *element_dof;
    double me[36], ke[36]; /* the (identical) element matrices */
    /* The rows of the assembled M and K (without supports) at a node, the
     * same at every free node of the uniform mesh: z and th rows on (z, th)
     * of the nodes before, at and after it (6 each), the x row on their x
     * (3): ms[0..5] z, ms[6..11] th, ms[12..14] x. */
    double ms[15], ks[15];
};

/* out = A w over free DOFs, A the mass (which = 'm') or the bending and
 * axial stiffness without supports (which = 'k'), node by node with the
 * assembled rows (ms, ks): the free DOFs are numbered node after node, 3
 * a node.  w and out have n_dof + 1 entries; w[n_dof] must be 0, out[n_dof]
 * is scratch. */
VTB_HIDDEN void vtb_fe_element_product(const struct vtb_fe *fe, char which,
                                       const double *restrict w, double *restrict out);

/* out = M w + add, as vtb_fe_element_product(fe, 'm', w, out) and then
 * out[i] += add[i] (the same arithmetic), written to out2 too (n_dof
 * entries; out[n_dof] is scratch); only without free ends (3 free DOFs a
 * node). */
VTB_HIDDEN void vtb_fe_mass_product_add(const struct vtb_fe *fe, const double *restrict w,
                                        const double *restrict add, double *restrict out,
                                        double *restrict out2);

/* x' A y for A one of the CSR value arrays (fe->k or fe->m). */
VTB_HIDDEN double vtb_fe_quadratic(const struct vtb_fe *fe, const double *vals, const double *x,
                                   const double *y);

/* An ordering of the free DOFs (perm[k] = the DOF k-th in the factor,
 * n_dof entries) that makes the track matrix two bands: the bending DOFs
 * (z, th) first, then the axial ones (x), which do not couple with them;
 * in each, the nodes in order along a long track, and alternately from
 * both sides of node 0 round the ring (0, n-1, 1, n-2, ...), which turns
 * the wrap-round into a band twice as wide instead of a dense border. */
VTB_HIDDEN void vtb_fe_band_ordering(const struct vtb_fe *fe, int *perm);

/* The two bands of that ordering and their solve together, for
 * vtb_spd_set_band_pair(): half-bandwidths 5 (bending: two nodes of two
 * DOFs back, the zig-zag's wrap-round doubling it) and 2 round the ring,
 * 3 and 1 along a long track. */
struct vtb_band_pair;
VTB_HIDDEN const struct vtb_band_pair *vtb_fe_band_pair(const struct vtb_fe *fe);

/* The band ordering with its bending band cut in two ("burnt at both
 * ends", the integrator's): the bending DOFs of its first half of nodes in
 * order, those of the second half, as many nodes, from the last node
 * back, then the separator between them (1 or 2 nodes along a long track;
 * round the ring 2 or 3, on both sides, that cut it in two arcs), then the
 * axial DOFs as before.  The factor is two bands of the same width and
 * rows, which sweep independently (as a pair of doubles where the
 * compiler has them), and the separator's few rows reaching into both
 * halves' ends (band_solver.h).  A bending band of fewer than 4 nodes and
 * the separator is not cut (vtb_fe_band_ordering). */
VTB_HIDDEN void vtb_fe_twisted_ordering(const struct vtb_fe *fe, int *perm);

/* Its solve (struct vtb_band_pair, twisted): the two halves and the axial
 * band together. */
VTB_HIDDEN const struct vtb_band_pair *vtb_fe_twisted_pair(const struct vtb_fe *fe);

VTB_HIDDEN int vtb_fe_build(const vtb_track *t, struct vtb_fe *fe, char *err);
VTB_HIDDEN void vtb_fe_free(struct vtb_fe *fe);

/* A point on the rail: the 6 DOFs of its element (free index or -1) and the
 * shape functions that carry a vertical load (nz), an axial load (nx) and
 * give the rail slope (dnz).
 *
 * A point load inside an element deflects the rail under it by the
 * interpolated nodal motion plus the element's own bending with its end
 * DOFs held (the Hermite and linear shape functions are nodally exact in
 * statics, and the rest is the fixed-fixed beam's and bar's response):
 * cz = a^3 b^3 / (3 EI l^3) per newton down, cx = a b / (EA l) per newton
 * along, a and b the distances to the element's ends.  dcz is d(cz)/dx.
 * All three are 0 at the nodes and when fe->element_bending is off.  The
 * element interior's inertia is neglected: its first fixed-fixed mode is
 * 22.37 sqrt(EI / m1) / l^2 = 2.05e4 rad/s (3.27 kHz) for the default rail
 * and one element a span, but the rail mass carried along by the moving
 * local deflection still lowers the sleeper-passing force at speed by ~11 %
 * at 185 km/h with one element a span (docs/rail-mesh.md). */
struct vtb_rail_point {
    int dof[6];
    double nz[6];
    double nx[6];
    double dnz[6];
    double cz, dcz, cx;
    int element; /* the element, and the place in it (0..1) */
    double xi;
};

/* Locate chainage x on the mesh.  Returns 0, or -1 if x is off a long
 * track. */
VTB_HIDDEN int vtb_fe_locate(const struct vtb_fe *fe, double x, struct vtb_rail_point *pt);

/* The loaded element's own deflection at point `at` per unit load at point
 * `load` (the fixed-fixed beam's and bar's Green's functions): *gz per
 * newton down, *gx per newton along; 0 unless both lie in one element and
 * fe->element_bending is on.  At the load point itself they are cz, cx. */
VTB_HIDDEN void vtb_fe_local_response(const struct vtb_fe *fe, const struct vtb_rail_point *load,
                                      const struct vtb_rail_point *at, double *gz, double *gx);

/* Position on the track of chainage x: x mod 2L on the ring, x otherwise. */
VTB_HIDDEN double vtb_fe_track_position(const struct vtb_fe *fe, double x);

#endif
