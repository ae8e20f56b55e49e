/*
 * test_track_fe: the finite-element rail (docs/MODEL.md section 3): the
 * assembled K and M of the circular and the long track, their symmetry,
 * rigid-body and bending fields, the element matrices, and the shape
 * functions of vtb_fe_locate.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "sparse_solver.h"
#include "rail_fe.h"

static double par(const vtb_track *t, int key)
{
    double v = NAN;
    vtb_track_get(t, key, &v);
    return v;
}

/* entry (i, j) of a CSR matrix on the fe pattern; NAN if not stored */
static double csr_at(const struct vtb_fe *fe, const double *vals, int i, int j)
{
    for (int q = fe->row_ptr[i]; q < fe->row_ptr[i + 1]; ++q)
        if (fe->col[q] == j) return vals[q];
    return NAN;
}

static void csr_matvec(const struct vtb_fe *fe, const double *vals, const double *x, double *y)
{
    for (int r = 0; r < fe->n_dof; ++r) {
        double s = 0.0;
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) s += vals[q] * x[fe->col[q]];
        y[r] = s;
    }
}

static double dot6(const struct vtb_rail_point *pt, const double *n, const double *u)
{
    double s = 0.0;
    for (int a = 0; a < 6; ++a)
        if (pt->dof[a] >= 0) s += n[a] * u[pt->dof[a]];
    return s;
}

static void check_symmetry(const char *label, const struct vtb_fe *fe)
{
    int asym_k = 0, asym_m = 0, missing = 0, unsorted = 0;
    for (int i = 0; i < fe->n_dof; ++i)
        for (int q = fe->row_ptr[i]; q < fe->row_ptr[i + 1]; ++q) {
            int j = fe->col[q];
            if (q > fe->row_ptr[i] && fe->col[q - 1] >= j) ++unsorted;
            double kt = csr_at(fe, fe->k, j, i), mt = csr_at(fe, fe->m, j, i);
            if (isnan(kt)) ++missing;
            else {
                asym_k += fe->k[q] != kt;
                asym_m += fe->m[q] != mt;
            }
        }
    char name[128];
    snprintf(name, sizeof name, "%s: pattern symmetric ((j,i) stored for every (i,j))", label);
    CHECK_INT(name, missing, 0);
    snprintf(name, sizeof name, "%s: CSR columns sorted and unique", label);
    CHECK_INT(name, unsorted, 0);
    snprintf(name, sizeof name, "%s: K(i,j) == K(j,i) exactly, %d stored entries", label,
             fe->row_ptr[fe->n_dof]);
    CHECK_INT(name, asym_k, 0);
    snprintf(name, sizeof name, "%s: M(i,j) == M(j,i) exactly", label);
    CHECK_INT(name, asym_m, 0);
}

/* u' A u for u = 1 on the DOFs of one kind (d = 0 z, 1 th, 2 x), else 0 */
static double quad_ones(const struct vtb_fe *fe, const double *vals, int d)
{
    double *u = calloc((size_t)fe->n_dof, sizeof(double)), *y = calloc((size_t)fe->n_dof, sizeof(double));
    for (int i = 0; i < fe->n_nodes; ++i)
        if (fe->node_dof[3 * i + d] >= 0) u[fe->node_dof[3 * i + d]] = 1.0;
    csr_matvec(fe, vals, u, y);
    double s = 0.0;
    for (int r = 0; r < fe->n_dof; ++r) s += u[r] * y[r];
    free(u);
    free(y);
    return s;
}

/* factor a CSR matrix through vtb_spd (upper triangle) to test definiteness */
static int spd_status(const struct vtb_fe *fe, const double *vals)
{
    int nnz = fe->row_ptr[fe->n_dof];
    int *rows = malloc((size_t)nnz * sizeof(int));
    for (int r = 0; r < fe->n_dof; ++r)
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) rows[q] = r;
    vtb_spd *s = NULL;
    int st = vtb_spd_create((size_t)fe->n_dof, (size_t)nnz, rows, fe->col, vals, &s, NULL);
    vtb_spd_free(s);
    free(rows);
    return st;
}

static void test_ring(void)
{
    vtb_track *t = NULL;
    vtb_track_create(VTB_TRACK_CIRCULAR, &t);
    const double E = par(t, VTB_TRACK_E), I = par(t, VTB_TRACK_I), A = par(t, VTB_TRACK_A);
    const double m1 = par(t, VTB_TRACK_M1), l = par(t, VTB_TRACK_SPACING);
    const double kz1 = par(t, VTB_TRACK_KZ1), kx1 = par(t, VTB_TRACK_KX1);
    const double cz1 = par(t, VTB_TRACK_CZ1), cx1 = par(t, VTB_TRACK_CX1);
    const double L = par(t, VTB_TRACK_LENGTH);
    const double EI = E * I, EA = E * A;
    struct vtb_fe fe;
    char err[VTB_ERRMSG_SIZE] = "";
    int st = vtb_fe_build(t, &fe, err);
    CHECK_INT("ring: vtb_fe_build", st, VTB_OK);
    if (st != VTB_OK) return;
    const int nel = (int)lround(L / l);
    printf("ring: length %g m, spacing %g m: %d elements, %d nodes, %d DOFs\n", L, l,
           fe.n_elements, fe.n_nodes, fe.n_dof);
    CHECK_INT("ring: periodic", fe.periodic, 1);
    CHECK_INT("ring: elements = length/spacing", fe.n_elements, nel);
    CHECK_INT("ring: nodes = elements (last joins the first)", fe.n_nodes, nel);
    CHECK_INT("ring: DOFs = 3 per node, none fixed", fe.n_dof, 3 * nel);
    check_symmetry("ring", &fe);

    /* mass of the rail */
    CHECK_NEAR("ring: 1' M 1 over axial DOFs = m1 * length", quad_ones(&fe, fe.m, 2), m1 * L,
               1e-12);
    CHECK_NEAR("ring: u' M u, u = 1 on z, 0 on th = m1 * length", quad_ones(&fe, fe.m, 0),
               m1 * L, 1e-12);

    /* rigid translations: only the supports resist */
    double *u = calloc((size_t)fe.n_dof, sizeof(double)), *y = calloc((size_t)fe.n_dof, sizeof(double));
    for (int i = 0; i < fe.n_nodes; ++i) u[fe.node_dof[3 * i]] = 1.0;
    csr_matvec(&fe, fe.k, u, y);
    double ez = 0.0, eth = 0.0, ex = 0.0;
    for (int i = 0; i < fe.n_nodes; ++i) {
        ez = fmax(ez, fabs(y[fe.node_dof[3 * i]] - kz1));
        eth = fmax(eth, fabs(y[fe.node_dof[3 * i + 1]]));
        ex = fmax(ex, fabs(y[fe.node_dof[3 * i + 2]]));
    }
    const double kb = 12.0 * EI / (l * l * l); /* scale of the bending entries */
    printf("ring: K (z = 1, th = 0): z rows max |Ku - kz1| = %.3g N/m, th rows max |Ku| = %.3g\n",
           ez, eth);
    CHECK_ABS("ring: K * vertical translation = kz1 at every z DOF (rel. to kz1)", ez / kz1, 0.0,
              1e-12);
    CHECK_ABS("ring: K * vertical translation = 0 at th DOFs (rel. to 12EI/l^3 l)",
              eth / (kb * l), 0.0, 1e-12);
    CHECK_ABS("ring: K * vertical translation = 0 at x DOFs", ex, 0.0, 0.0);
    memset(u, 0, (size_t)fe.n_dof * sizeof(double));
    for (int i = 0; i < fe.n_nodes; ++i) u[fe.node_dof[3 * i + 2]] = 1.0;
    csr_matvec(&fe, fe.k, u, y);
    ez = eth = ex = 0.0;
    for (int i = 0; i < fe.n_nodes; ++i) {
        ez = fmax(ez, fabs(y[fe.node_dof[3 * i]]) + fabs(y[fe.node_dof[3 * i + 1]]));
        ex = fmax(ex, fabs(y[fe.node_dof[3 * i + 2]] - kx1));
    }
    CHECK_ABS("ring: K * axial translation = kx1 at every x DOF (rel. to kx1)", ex / kx1, 0.0,
              1e-12);
    CHECK_ABS("ring: K * axial translation = 0 at z, th DOFs", ez, 0.0, 0.0);

    /* one element's matrices: nodes i, i+1 are coupled by one element only,
     * so the off-diagonal blocks are the element's (Hermite beam, MODEL.md) */
    const double c3 = EI / (l * l * l), cm = m1 * l / 420.0;
    int worst_node = -1;
    double worst = 0.0;
    for (int i = 0; i < fe.n_nodes; ++i) {
        int j = (i + 1) % fe.n_nodes; /* i = n-1: the joint element */
        const int *a = &fe.node_dof[3 * i], *b = &fe.node_dof[3 * j];
        const double got[] = {
            csr_at(&fe, fe.k, a[0], b[0]), csr_at(&fe, fe.k, a[0], b[1]),
            csr_at(&fe, fe.k, a[1], b[0]), csr_at(&fe, fe.k, a[1], b[1]),
            csr_at(&fe, fe.k, a[2], b[2]), csr_at(&fe, fe.k, a[0], a[0]),
            csr_at(&fe, fe.k, a[1], a[1]), csr_at(&fe, fe.k, a[0], a[1]),
            csr_at(&fe, fe.k, a[2], a[2]), csr_at(&fe, fe.m, a[0], b[0]),
            csr_at(&fe, fe.m, a[0], b[1]), csr_at(&fe, fe.m, a[1], b[0]),
            csr_at(&fe, fe.m, a[1], b[1]), csr_at(&fe, fe.m, a[2], b[2]),
            csr_at(&fe, fe.m, a[0], a[0]), csr_at(&fe, fe.m, a[1], a[1]),
            csr_at(&fe, fe.m, a[2], a[2]), csr_at(&fe, fe.m, a[0], a[1]),
        };
        const double want[] = {
            -12.0 * c3,           6.0 * l * c3,        -6.0 * l * c3,
            2.0 * l * l * c3,     -EA / l,             24.0 * c3 + kz1,
            8.0 * l * l * c3,     0.0,                 2.0 * EA / l + kx1,
            54.0 * cm,            -13.0 * l * cm,      13.0 * l * cm,
            -3.0 * l * l * cm,    70.0 * cm,           312.0 * cm,
            8.0 * l * l * cm,     280.0 * cm,          0.0,
        };
        const double scale[] = {kb, kb, kb, kb * l, EA / l, kb, kb * l * l, kb, EA / l,
                                156 * cm, 156 * cm, 156 * cm, 156 * cm * l * l, 156 * cm,
                                156 * cm, 156 * cm * l * l, 156 * cm, 156 * cm};
        for (size_t e = 0; e < sizeof want / sizeof want[0]; ++e) {
            double d = fabs(got[e] - want[e]) / scale[e];
            if (!(d <= worst) || isnan(got[e])) {
                worst = isnan(got[e]) ? INFINITY : d;
                worst_node = i;
            }
        }
    }
    printf("ring: element entries K(z_i,z_i+1) = %.6g (want -12EI/l^3 = %.6g), "
           "K(th_i,th_i+1) = %.6g (want 2EI/l = %.6g)\n",
           csr_at(&fe, fe.k, 0, 3), -12.0 * c3, csr_at(&fe, fe.k, 1, 4), 2.0 * EI / l);
    char name[160];
    snprintf(name, sizeof name,
             "ring: assembled K, M entries = EI/l^3 Hermite, EA/l, m1 l/420 blocks + supports "
             "at every node incl. the joint (worst at node %d)",
             worst_node);
    CHECK_ABS(name, worst, 0.0, 1e-13);
    /* nodes two apart are not coupled */
    CHECK_TRUE("ring: no coupling between nodes two apart", isnan(csr_at(&fe, fe.k, 0, 6)));

    /* support dashpots aside */
    int damp_bad = 0;
    for (int i = 0; i < fe.n_nodes; ++i) {
        damp_bad += fe.support_damping[fe.node_dof[3 * i]] != cz1;
        damp_bad += fe.support_damping[fe.node_dof[3 * i + 1]] != 0.0;
        damp_bad += fe.support_damping[fe.node_dof[3 * i + 2]] != cx1;
    }
    CHECK_INT("ring: support damping cz1 on z, 0 on th, cx1 on x", damp_bad, 0);
    CHECK_INT("ring: K positive definite (factors)", spd_status(&fe, fe.k), VTB_OK);
    CHECK_INT("ring: M positive definite (factors)", spd_status(&fe, fe.m), VTB_OK);

    /* ---- shape functions ---- */
    for (int r = 0; r < fe.n_dof; ++r) u[r] = sin(0.7 * r) + 0.1 * r;
    struct vtb_rail_point pt, p2;
    double node_err = 0.0, pu = 0.0, pux = 0.0, pud = 0.0, zero_err = 0.0;
    for (int i = 0; i < fe.n_nodes; ++i) {
        vtb_fe_locate(&fe, i * l, &pt);
        node_err = fmax(node_err, fabs(dot6(&pt, pt.nz, u) - u[fe.node_dof[3 * i]]));
        node_err = fmax(node_err, fabs(dot6(&pt, pt.nx, u) - u[fe.node_dof[3 * i + 2]]));
        node_err = fmax(node_err, fabs(dot6(&pt, pt.dnz, u) - u[fe.node_dof[3 * i + 1]]));
    }
    double umax = 0.0;
    for (int r = 0; r < fe.n_dof; ++r) umax = fmax(umax, fabs(u[r]));
    CHECK_ABS("shape functions at a node reproduce the nodal z, x and th (err / max|u|)",
              node_err / umax, 0.0, 1e-12);
    for (int s = 0; s < 1000; ++s) {
        double x = L * s / 1000.0 + 0.0123;
        vtb_fe_locate(&fe, x, &pt);
        pu = fmax(pu, fabs(pt.nz[0] + pt.nz[3] - 1.0));
        pux = fmax(pux, fabs(pt.nx[2] + pt.nx[5] - 1.0));
        pud = fmax(pud, fabs(pt.dnz[0] + pt.dnz[3]));
        zero_err = fmax(zero_err, fabs(pt.nz[2]) + fabs(pt.nz[5]) + fabs(pt.dnz[2]) +
                                      fabs(pt.dnz[5]) + fabs(pt.nx[0]) + fabs(pt.nx[1]) +
                                      fabs(pt.nx[3]) + fabs(pt.nx[4]));
    }
    CHECK_ABS("nz[0] + nz[3] = 1 (1000 points)", pu, 0.0, 1e-14);
    CHECK_ABS("nx[2] + nx[5] = 1", pux, 0.0, 1e-14);
    CHECK_ABS("dnz[0] + dnz[3] = 0 (a vertical translation has no slope)", pud, 0.0, 1e-12);
    CHECK_ABS("vertical shape functions vanish on x, axial ones on z, th", zero_err, 0.0, 0.0);

    /* cubic exactness: z(x) = x^3 - 2x^2 on the element [3l, 4l] */
    {
        const int e = 3;
        memset(u, 0, (size_t)fe.n_dof * sizeof(double));
        for (int n = e; n <= e + 1; ++n) {
            double x = n * l;
            u[fe.node_dof[3 * n]] = x * x * x - 2.0 * x * x;
            u[fe.node_dof[3 * n + 1]] = 3.0 * x * x - 4.0 * x;
            u[fe.node_dof[3 * n + 2]] = 5.0 + 2.0 * x; /* linear axial field */
        }
        double ez3 = 0.0, ed3 = 0.0, ex1 = 0.0;
        for (int s = 1; s < 10; ++s) {
            double x = (e + 0.1 * s) * l;
            vtb_fe_locate(&fe, x, &pt);
            ez3 = fmax(ez3, fabs(dot6(&pt, pt.nz, u) - (x * x * x - 2.0 * x * x)));
            ed3 = fmax(ed3, fabs(dot6(&pt, pt.dnz, u) - (3.0 * x * x - 4.0 * x)));
            ex1 = fmax(ex1, fabs(dot6(&pt, pt.nx, u) - (5.0 + 2.0 * x)));
        }
        CHECK_ABS("cubic z = x^3 - 2x^2 interpolated exactly: max |N u - z(x)|", ez3, 0.0, 1e-13);
        CHECK_ABS("... and its slope: max |dN u - z'(x)|", ed3, 0.0, 1e-12);
        CHECK_ABS("linear axial field interpolated exactly", ex1, 0.0, 1e-13);
    }

    /* wrap-around */
    const double xs[] = {0.0, 0.25, 0.61, 37.31, 119.7, L - 1e-9};
    double wrap = 0.0;
    int dof_mismatch = 0;
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
        vtb_fe_locate(&fe, xs[i], &pt);
        const double shifts[] = {L, -L, 3.0 * L, -5.0 * L, 1000.0 * L};
        for (size_t k = 0; k < sizeof shifts / sizeof shifts[0]; ++k) {
            vtb_fe_locate(&fe, xs[i] + shifts[k], &p2);
            double pos = vtb_fe_track_position(&fe, xs[i] + shifts[k]);
            double want_pos = xs[i];
            double dpos = fabs(pos - want_pos);
            if (dpos > 0.5 * L) dpos = L - dpos; /* L - 1e-9 may round to 0 */
            wrap = fmax(wrap, dpos);
            int same = 1;
            for (int a = 0; a < 6; ++a) same &= pt.dof[a] == p2.dof[a];
            if (!same && dpos < 1e-6 && xs[i] > 1e-6 && xs[i] < L - 1e-6) ++dof_mismatch;
            if (same)
                for (int a = 0; a < 6; ++a)
                    wrap = fmax(wrap, fabs(pt.nz[a] - p2.nz[a]) / (a % 3 == 1 ? l : 1.0));
        }
    }
    CHECK_ABS("ring: x and x + k*2L (k = 1, -1, 3, -5, 1000) locate to the same point", wrap,
              0.0, 1e-9);
    CHECK_INT("ring: ... on the same element", dof_mismatch, 0);
    CHECK_NEAR("ring: position of chainage -0.25 = 2L - 0.25", vtb_fe_track_position(&fe, -0.25),
               L - 0.25, 1e-14);
    CHECK_ABS("ring: position of chainage 2L = 0", vtb_fe_track_position(&fe, L), 0.0, 0.0);
    vtb_fe_locate(&fe, -0.25, &pt);
    CHECK_INT("ring: chainage -0.25 lies on the joint element (node n-1 ...",
              pt.dof[0], fe.node_dof[3 * (fe.n_nodes - 1)]);
    CHECK_INT("ring: ... to node 0)", pt.dof[3], fe.node_dof[0]);
    CHECK_NEAR("ring: chainage -0.25 at xi = (l - 0.25)/l: nx[5]", pt.nx[5], (l - 0.25) / l,
               1e-12);

    free(u);
    free(y);
    vtb_fe_free(&fe);
    vtb_track_free(t);
}

static void test_long(void)
{
    vtb_track *t = NULL;
    vtb_track_create(VTB_TRACK_LONG, &t);
    const double Lt = 60.0;
    vtb_track_set(t, VTB_TRACK_LENGTH, Lt);
    const double E = par(t, VTB_TRACK_E), I = par(t, VTB_TRACK_I);
    const double m1 = par(t, VTB_TRACK_M1), l = par(t, VTB_TRACK_SPACING);
    const double kz1 = par(t, VTB_TRACK_KZ1);
    const double EI = E * I;
    struct vtb_fe fe;
    char err[VTB_ERRMSG_SIZE] = "";
    int st = vtb_fe_build(t, &fe, err);
    CHECK_INT("long: vtb_fe_build", st, VTB_OK);
    if (st != VTB_OK) return;
    const int nel = (int)lround(Lt / l);
    printf("long: length %g m: %d elements, %d nodes, %d DOFs\n", Lt, fe.n_elements, fe.n_nodes,
           fe.n_dof);
    CHECK_INT("long: not periodic", fe.periodic, 0);
    CHECK_INT("long: nodes = elements + 1", fe.n_nodes, nel + 1);
    CHECK_INT("long: DOFs = 3 (nodes - 2), the ends fixed", fe.n_dof, 3 * (nel - 1));
    int ends_fixed = 1;
    for (int d = 0; d < 3; ++d)
        ends_fixed &= fe.node_dof[d] == -1 && fe.node_dof[3 * nel + d] == -1;
    CHECK_TRUE("long: node 0 and node n fixed (-1)", ends_fixed);
    check_symmetry("long", &fe);
    /* mass over the free DOFs: the fixed end nodes take their share */
    CHECK_NEAR("long: 1' M 1 over free axial DOFs = m1 L - 2 m1 l (140+70+70)/420",
               quad_ones(&fe, fe.m, 2), m1 * Lt - 2.0 * m1 * l * 280.0 / 420.0, 1e-12);
    CHECK_NEAR("long: u' M u over free z DOFs = m1 L - 2 m1 l (156+54+54)/420",
               quad_ones(&fe, fe.m, 0), m1 * Lt - 2.0 * m1 * l * 264.0 / 420.0, 1e-12);

    /* bending of polynomial fields, at interior nodes (whose neighbours are
     * free): Hermite elements are nodally exact, so K u = consistent load of
     * EI z'''' plus the support spring kz1 z */
    double *u = calloc((size_t)fe.n_dof, sizeof(double)), *y = calloc((size_t)fe.n_dof, sizeof(double));
    const double xm = 0.5 * Lt;
    struct {
        const char *what;
        int deg;
    } fields[] = {{"rigid rotation z = x - xm", 1},
                  {"constant curvature z = (x - xm)^2 / 2", 2},
                  {"cubic z = (x - xm)^3 - 2 (x - xm)^2 (constant shear)", 3},
                  {"quartic z = (x - xm)^4: EI z'''' = 24 EI, nodal load 24 EI l", 4}};
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; ++f) {
        for (int i = 1; i < nel; ++i) {
            double s = i * l - xm, z, th;
            switch (fields[f].deg) {
            case 1: z = s, th = 1.0; break;
            case 2: z = 0.5 * s * s, th = s; break;
            case 3: z = s * s * s - 2.0 * s * s, th = 3.0 * s * s - 4.0 * s; break;
            default: z = s * s * s * s, th = 4.0 * s * s * s; break;
            }
            u[fe.node_dof[3 * i]] = z;
            u[fe.node_dof[3 * i + 1]] = th;
            u[fe.node_dof[3 * i + 2]] = 0.0;
        }
        csr_matvec(&fe, fe.k, u, y);
        double load = fields[f].deg == 4 ? 24.0 * EI * l : 0.0;
        double ez = 0.0, eth = 0.0, scale = 0.0;
        for (int i = 2; i <= nel - 2; ++i) {
            double z = u[fe.node_dof[3 * i]];
            ez = fmax(ez, fabs(y[fe.node_dof[3 * i]] - kz1 * z - load));
            eth = fmax(eth, fabs(y[fe.node_dof[3 * i + 1]]));
            scale = fmax(scale, fabs(kz1 * z) + 12.0 * EI / (l * l * l) * fabs(z));
        }
        char name[192];
        snprintf(name, sizeof name, "long: %s: max |(K u)_z - kz1 z - load| / scale", fields[f].what);
        CHECK_ABS(name, ez / scale, 0.0, 1e-12);
        snprintf(name, sizeof name, "long: %s: max |(K u)_th| / (scale l)", fields[f].what);
        CHECK_ABS(name, eth / (scale * l), 0.0, 1e-12);
        if (fields[f].deg == 4) {
            int i = nel / 2 + 3;
            double z = u[fe.node_dof[3 * i]];
            printf("long: quartic at node %d: (K u)_z - kz1 z = %.9g N, 24 EI l = %.9g N\n", i,
                   y[fe.node_dof[3 * i]] - kz1 * z, load);
        }
    }
    free(u);
    free(y);

    /* locate on the long track */
    struct vtb_rail_point pt;
    CHECK_INT("long: chainage -0.1 rejected", vtb_fe_locate(&fe, -0.1, &pt), -1);
    CHECK_INT("long: chainage L + 0.1 rejected", vtb_fe_locate(&fe, Lt + 0.1, &pt), -1);
    CHECK_INT("long: chainage -1e-12 rejected", vtb_fe_locate(&fe, -1e-12, &pt), -1);
    CHECK_INT("long: chainage 0 accepted", vtb_fe_locate(&fe, 0.0, &pt), 0);
    CHECK_TRUE("long: ... its element starts at the fixed node",
               pt.dof[0] == -1 && pt.dof[1] == -1 && pt.dof[2] == -1 && pt.dof[3] >= 0);
    CHECK_INT("long: chainage L accepted", vtb_fe_locate(&fe, Lt, &pt), 0);
    CHECK_TRUE("long: ... its element ends at the fixed node",
               pt.dof[3] == -1 && pt.dof[4] == -1 && pt.dof[5] == -1 && pt.dof[0] >= 0);
    CHECK_NEAR("long: ... at xi = 1 (nz[3] = 1)", pt.nz[3], 1.0, 1e-12);
    CHECK_NEAR("long: position is the chainage itself", vtb_fe_track_position(&fe, 37.5), 37.5,
               0.0);
    vtb_fe_free(&fe);

    /* lengths that are not a whole number (>= 3) of spacings */
    vtb_track_set(t, VTB_TRACK_LENGTH, 100.1);
    err[0] = '\0';
    st = vtb_fe_build(t, &fe, err);
    printf("length 100.1 m, spacing 0.6 m: status %d \"%s\"\n", st, err);
    CHECK_INT("long: length 100.1 m (166.83 spacings) -> VTB_E_INVALID", st, VTB_E_INVALID);
    CHECK_TRUE("long: ... with a message", strlen(err) > 0);
    vtb_fe_free(&fe);
    vtb_track_set(t, VTB_TRACK_LENGTH, 1.2);
    st = vtb_fe_build(t, &fe, err);
    CHECK_INT("long: 2 elements -> VTB_E_INVALID", st, VTB_E_INVALID);
    vtb_fe_free(&fe);
    vtb_track_free(t);
}

/* line profiles: piecewise-constant gradient and its exact integral,
 * linearly interpolated irregularity and its slope */
static void test_profiles(void)
{
    vtb_track *t = NULL;
    vtb_track_create(VTB_TRACK_LONG, &t);
    const double xs[3] = {100.0, 250.0, 400.0}, gi[3] = {0.0, 40.0, -5.0};
    CHECK_INT("gradient profile set", vtb_track_set_gradient(t, 3, xs, gi), VTB_OK);
    size_t hint = 0;
    const struct {
        double x, g;
    } at[] = {{-50.0, 0.0}, {99.999, 0.0}, {100.0, 0.0}, {249.999, 0.0}, {250.0, 40.0},
              {399.999, 40.0}, {400.0, -5.0}, {1e6, -5.0}, {300.0, 40.0}, {10.0, 0.0}};
    int bad = 0;
    for (size_t i = 0; i < sizeof at / sizeof at[0]; ++i) { /* the hint jumps about */
        double g = vtb_gradient_at(t, at[i].x, &hint);
        double g2 = vtb_gradient_at(t, at[i].x, NULL);
        if (g != at[i].g || g2 != at[i].g) {
            ++bad;
            printf("  gradient at %g: %g (hint), %g (no hint), want %g\n", at[i].x, g, g2,
                   at[i].g);
        }
    }
    CHECK_INT("gradient at chainages (segment j from x_start[j], first and last extended)", bad,
              0);
    /* the segment around a chainage (the grade forces keep its gradient
     * while a body stays inside): x inside, the same gradient up to its
     * ends, the neighbours' (distinct here) past them */
    bad = 0;
    for (size_t i = 0; i < sizeof at / sizeof at[0]; ++i) {
        double lo, hi, x = at[i].x;
        double g = vtb_gradient_segment(t, x, &hint, &lo, &hi);
        int ok = g == at[i].g && lo <= x && x < hi;
        if (lo != -INFINITY)
            ok = ok && vtb_gradient_at(t, lo, NULL) == g &&
                 vtb_gradient_at(t, nextafter(lo, -INFINITY), NULL) != g;
        if (hi != INFINITY)
            ok = ok && vtb_gradient_at(t, nextafter(hi, -INFINITY), NULL) == g &&
                 vtb_gradient_at(t, hi, NULL) != g;
        if (!ok) {
            ++bad;
            printf("  gradient segment at %g: %g on [%g, %g), want %g\n", x, g, lo, hi, at[i].g);
        }
    }
    CHECK_INT("gradient segment: [x_start[j], x_start[j + 1]), the ends open", bad, 0);
    /* integral from 0, piecewise by hand */
    const struct {
        double x, want;
    } in[] = {{0.0, 0.0},
              {50.0, 0.0},
              {100.0, 0.0},
              {175.0, 0.0},
              {300.0, 40.0 * 50.0},
              {400.0, 40.0 * 150.0},
              {500.0, 40.0 * 150.0 - 5.0 * 100.0},
              {-30.0, 0.0}};
    double worst = 0.0;
    for (size_t i = 0; i < sizeof in / sizeof in[0]; ++i)
        worst = fmax(worst, fabs(vtb_gradient_integral(t, in[i].x) - in[i].want));
    CHECK_ABS("gradient integral from 0 (per mille m), exact piecewise", worst, 0.0, 1e-9);
    const double xn[2] = {-100.0, 0.0}, gn[2] = {10.0, 0.0};
    vtb_track_set_gradient(t, 2, xn, gn);
    CHECK_NEAR("gradient integral to a negative chainage: -(10 * 60)",
               vtb_gradient_integral(t, -60.0), -600.0, 1e-14);
    CHECK_NEAR("... and through the first (extended) segment: -(10*100 + 10*50)",
               vtb_gradient_integral(t, -150.0), -1500.0, 1e-14);

    const double ix[4] = {0.0, 1.0, 3.0, 3.5}, ir[4] = {0.0, 2e-3, -2e-3, 0.0};
    CHECK_INT("irregularity set", vtb_track_set_irregularity(t, 4, ix, ir), VTB_OK);
    const struct {
        double x, r, slope;
    } ri[] = {{0.0, 0.0, 2e-3},    {0.5, 1e-3, 2e-3},   {1.0, 2e-3, -2e-3}, {2.0, 0.0, -2e-3},
              {3.25, -1e-3, 4e-3}, {3.5, 0.0, 4e-3}};
    double er = 0.0, es = 0.0;
    size_t h2 = 3;
    for (size_t i = 0; i < sizeof ri / sizeof ri[0]; ++i) {
        double r, sl;
        int st = vtb_irregularity_at(t, ri[i].x, &h2, &r, &sl);
        er = fmax(er, st == 0 ? fabs(r - ri[i].r) : INFINITY);
        es = fmax(es, fabs(sl - ri[i].slope));
    }
    CHECK_ABS("irregularity: linear interpolation of the samples (m)", er, 0.0, 1e-17);
    CHECK_ABS("irregularity: slope of the segment", es, 0.0, 1e-15);
    double r = 1.0, sl = 1.0;
    CHECK_INT("irregularity beyond the samples -> -1", vtb_irregularity_at(t, 3.6, NULL, &r, &sl),
              -1);
    CHECK_TRUE("... with r = r' = 0", r == 0.0 && sl == 0.0);
    CHECK_INT("irregularity before the samples -> -1",
              vtb_irregularity_at(t, -0.1, NULL, &r, &sl), -1);
    vtb_track_set_irregularity(t, 0, NULL, NULL);
    r = sl = 1.0;
    CHECK_TRUE("smooth rail: r = r' = 0 everywhere",
               vtb_irregularity_at(t, -1e5, NULL, &r, &sl) == 0 && r == 0.0 && sl == 0.0);

    /* the clone used by the integrator is deep */
    vtb_track_add_monitor(t, 12.5, NULL);
    vtb_track *c = vtb_track_clone(t);
    CHECK_TRUE("vtb_track_clone copies", c != NULL && c->n_gradient == 2 &&
                                             c->gradient_x != t->gradient_x &&
                                             c->gradient_permille[0] == 10.0 &&
                                             c->n_monitor == 1 && c->monitor_x[0] == 12.5);
    vtb_track_free(t);
    CHECK_NEAR("the clone outlives its original", vtb_gradient_at(c, -500.0, NULL), 10.0, 0.0);
    vtb_track_free(c);
}

int main(void)
{
    test_ring();
    test_long();
    test_profiles();
    return check_summary("test_track_fe");
}
