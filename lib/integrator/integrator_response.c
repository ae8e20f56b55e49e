/*
 * How loads reach the track: wheel loads into a right-hand side, the
 * track's point compliance, and the stored point responses that let the
 * second and later vehicle/track passes of a step update the rail without
 * a solve (exact to round-off on a uniform track), and that let the first
 * pass's contact-force predictor read the rail under a wheel from the
 * right-hand side before the solve.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"
#include "pair.h"

/* Phase p's axial response row padded with lx zeros either side (of sign
 * -0 if neg, else +0), at its offset 0: after the ps plain rows of
 * green_x, ps rows of 3 lx for +0 and ps for -0. */
static double *axial_padded(const vtb_integrator *it, int p, int neg)
{
    const int ps = it->tp.fe.per_span, lx = 2 * it->tp.green_wx + 1;
    return it->tp.green_x + (size_t)ps * lx + ((size_t)neg * ps + p) * 3 * lx + lx;
}

/* The point compliance g_z, g_x the vehicle solve sees, and the stored
 * point responses of the incremental track update (see add_point_load).
 * The track repeats every support span: one reference node for each place
 * of a node in its span, the first a support near the middle. */
int vtbi_prepare_point_responses(vtb_integrator *it)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int n = fe->n_dof, nn = fe->n_nodes, ps = fe->per_span;
    it->tp.dof_node = malloc((size_t)n * sizeof(int));
    it->tp.dof_type = malloc((size_t)n * sizeof(int));
    if (it->tp.dof_node == NULL || it->tp.dof_type == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    for (int i = 0; i < nn; ++i)
        for (int d = 0; d < 3; ++d) {
            int r = fe->node_dof[3 * i + d];
            if (r < 0) continue;
            it->tp.dof_node[r] = i;
            it->tp.dof_type[r] = d;
        }
    /* the windows span the same physical length whatever the mesh */
    const int wv = GREEN_WV * ps, wx = GREEN_WX * ps;
    it->tp.green_wv = wv;
    it->tp.green_wx = wx;
    const int ref0 = ps * ((nn / ps) / 2);
    /* a long track needs free nodes for a whole window round every
     * reference node */
    it->tp.green_ok = fe->periodic ? nn >= 2 * wx + 1
                                   : ref0 - wx >= 1 && ref0 + ps - 1 + wx <= nn - 2;
    if (it->tp.green_ok) {
        it->tp.green_zt = malloc((size_t)ps * 2 * (2 * wv + 1) * 2 * sizeof(double));
        /* and after the rows, each padded with lx zeros either side, once
         * with +0 and once with -0 (axial_padded) */
        it->tp.green_x = malloc((size_t)ps * (2 * wx + 1) * 7 * sizeof(double));
        if (it->tp.green_zt == NULL || it->tp.green_x == NULL)
            return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    }
    for (int p = 0; p < (it->tp.green_ok ? ps : 1); ++p) {
        const int ref = ref0 + p;
        for (int d = 0; d < 3; ++d) {
            memset(it->ts.rhs, 0, (size_t)n * sizeof(double));
            it->ts.rhs[fe->node_dof[3 * ref + d]] = 1.0;
            if (vtb_spd_solve(it->tp.solver, it->ts.rhs, it->ts.u_new) != VTB_OK)
                return vtb_fail(it->err, VTB_E_SOLVER, "track solve failed");
            if (p == 0 && d == 0) it->tp.gz = it->ts.u_new[fe->node_dof[3 * ref]];
            if (p == 0 && d == 2) it->tp.gx = it->ts.u_new[fe->node_dof[3 * ref + 2]];
            if (!it->tp.green_ok) continue;
            int w = d < 2 ? wv : wx;
            double *gzt = it->tp.green_zt + (size_t)(p * 2 + (d < 2 ? d : 0)) * (2 * wv + 1) * 2;
            double *gx = it->tp.green_x + (size_t)p * (2 * wx + 1);
            for (int o = -w; o <= w; ++o) {
                int j = (ref + o + nn) % nn;
                if (d < 2) {
                    gzt[2 * (o + w)] = it->ts.u_new[fe->node_dof[3 * j]];
                    gzt[2 * (o + w) + 1] = it->ts.u_new[fe->node_dof[3 * j + 1]];
                } else {
                    gx[o + w] = it->ts.u_new[fe->node_dof[3 * j + 2]];
                }
            }
        }
    }
    if (it->tp.green_ok) {
        const int lx = 2 * wx + 1;
        for (int sg = 0; sg < 2; ++sg)
            for (int p = 0; p < ps; ++p) {
                double *row = axial_padded(it, p, sg) - lx;
                for (int o = 0; o < 3 * lx; ++o)
                    row[o] = o >= lx && o < 2 * lx ? it->tp.green_x[(size_t)p * lx + o - lx]
                                                   : (sg ? -0.0 : 0.0);
            }
    }
    /* the predictor's window: out to the last offset where a response of
     * any phase and load reaches GREEN_PREDICT_REL of the node's own */
    it->tp.green_wp = 0;
    if (it->tp.green_ok) {
        const int lv = 2 * wv + 1;
        for (int p = 0; p < ps; ++p)
            for (int d = 0; d < 2; ++d) {
                const double *g = it->tp.green_zt + (size_t)((p * 2 + d) * lv) * 2;
                const double own = fabs(g[2 * wv + d]);
                for (int o = -wv; o <= wv; ++o) {
                    int a = o < 0 ? -o : o;
                    if (a > it->tp.green_wp && (fabs(g[2 * (o + wv)]) > GREEN_PREDICT_REL * own ||
                                                fabs(g[2 * (o + wv) + 1]) > GREEN_PREDICT_REL * own))
                        it->tp.green_wp = a;
                }
            }
        /* each node's sweep reaches one node beyond its window */
        if (it->tp.green_wp > wv - 1) it->tp.green_wp = wv - 1;
    }
    return VTB_OK;
}

/* Node i's place in its support span (its responses' phase): no division
 * for one element a span, the default mesh. */
static inline int phase(int i, int ps)
{
    return ps == 1 ? 0 : i % ps;
}

#if VTB_HAVE_PAIR
/* Node i's products with f, each load's lanes added to its sum. */
static inline void window_node(const double *restrict f, const double *const tt[4], int i,
                               vtb_pair sum[4])
{
    const vtb_pair fi = vtb_pair_load(f + 3 * i);
    for (int q = 0; q < 4; ++q) sum[q] += vtb_pair_load(tt[q] + 2 * i) * fi;
}
#endif

/* acc[k][d] += the lanes of t[k][d][o2 + 2 i + l] f[3 i + l] over m nodes
 * i (l the node's z and rotation), summed in the run first; or, if set,
 * acc[k][d] = those sums (as += onto +0: a sum that starts at +0 is never
 * -0, and +0 + x = x for every other x). */
static inline void window_run(const double *restrict f, const double *t[2][2], int o2,
                              int m, double acc[2][2][2], int set)
{
#if VTB_HAVE_PAIR
    const double *tt[4] = {t[0][0] + o2, t[0][1] + o2, t[1][0] + o2, t[1][1] + o2};
    vtb_pair sum[4] = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    int i = 0;
    for (; i + 4 <= m; i += 4) /* four nodes a pass, each added in turn (the same sums) */
        for (int k = 0; k < 4; ++k) window_node(f, tt, i + k, sum);
    for (; i < m; ++i) window_node(f, tt, i, sum);
    for (int q = 0; q < 4; ++q) {
        double *aq = acc[q >> 1][q & 1];
        vtb_pair_store(aq, set ? sum[q] : vtb_pair_load(aq) + sum[q]);
    }
#else
    for (int k = 0; k < 2; ++k)
        for (int d = 0; d < 2; ++d)
            for (int l = 0; l < 2; ++l) {
                double sum = 0.0;
                for (int i = 0; i < m; ++i) sum += t[k][d][o2 + 2 * i + l] * f[3 * i + l];
                acc[k][d][l] = set ? sum : acc[k][d][l] + sum;
            }
#endif
}

int vtbi_rail_point_response(const vtb_integrator *it, const struct vtb_rail_point *pt,
                             const double *f, double *z, double *g)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, ps = fe->per_span, wv = it->tp.green_wv, lv = 2 * wv + 1;
    const int w = it->tp.green_wp;
    if (!it->tp.green_ok) return -1;
    const int n0 = pt->element, n1 = n0 + 1 == nn ? 0 : n0 + 1;
    if (!fe->periodic && (n0 - w < 1 || n1 + w > nn - 2)) return -1;
    /* responses to a unit z (t[i][0]) and rotation (t[i][1]) load at the
     * element's node i, centred; K_eff is symmetric, so they are also the
     * rows of its inverse: the nodal solution there is their product with
     * f over the window.  One sweep over the nodes n0 - w .. n1 + w, each
     * node's z and rotation loads summed in their own lanes (acc[node][load],
     * a pair where there are pairs, the same roundings either way); each
     * node's window takes the other's end node too (green_wp < green_wv),
     * in runs of DOFs that do not wrap round the ring. */
    const double *t[2][2];
    t[0][0] = it->tp.green_zt + (size_t)((phase(n0, ps) * 2) * lv + wv) * 2;
    t[0][1] = t[0][0] + (size_t)lv * 2;
    t[1][0] = it->tp.green_zt + (size_t)((phase(n1, ps) * 2) * lv + wv) * 2 - 2;
    t[1][1] = t[1][0] + (size_t)lv * 2;
    const int n = fe->n_dof;
    int j = n0 - w;
    if (j < 0) j += nn;
    int r = fe->node_dof[3 * j];
    double acc[2][2][2];
    if (r + 3 * (2 * w + 1) < n) { /* one run */
        window_run(f + r, t, -2 * w, 2 * w + 2, acc, 1);
    } else {
        memset(acc, 0, sizeof acc);
        for (int o = -w; o <= w + 1;) {
            int m = (n - r + 2) / 3; /* nodes from r before the wrap */
            if (m > w + 2 - o) m = w + 2 - o;
            window_run(f + r, t, 2 * o, m, acc, 0);
            o += m;
            r += 3 * m;
            if (r >= n) r -= n;
        }
    }
    /* the point's nodal weights on the z and rotation DOFs of n0, n1 */
    const double wt[2][2] = {{pt->nz[0], pt->nz[1]}, {pt->nz[3], pt->nz[4]}};
    double zs = 0.0, gs = 0.0;
    for (int i = 0; i < 2; ++i) {
        zs += wt[i][0] * (acc[i][0][0] + acc[i][0][1]) + wt[i][1] * (acc[i][1][0] + acc[i][1][1]);
        /* node k of the element sits at offset k - i from node i (t[1]
         * is held one node back) */
        for (int k = 0; k < 2; ++k) {
            const int o = 2 * (k - i) + 2 * i;
            gs += wt[i][0] * (t[i][0][o] * wt[k][0] + t[i][0][o + 1] * wt[k][1]) +
                  wt[i][1] * (t[i][1][o] * wt[k][0] + t[i][1][o + 1] * wt[k][1]);
        }
    }
    *z = zs;
    *g = gs;
    return 0;
}

/* Whether a point load on free DOF r can be added by its stored response:
 * on the ring always, on a long track if its window stays off the ends. */
static int point_load_local(const vtb_integrator *it, int r)
{
    if (!it->tp.green_ok) return 0;
    if (it->tp.fe.periodic) return 1;
    int j = it->tp.dof_node[r], w = it->tp.dof_type[r] < 2 ? it->tp.green_wv : it->tp.green_wx;
    return j - w >= 1 && j + w <= it->tp.fe.n_nodes - 2;
}

/* Put the wheel loads (P down, F forward on the rail) into f. */
void vtbi_add_wheel_loads(const struct vtb_rail_point *pt, const double *P, const double *F,
                          double *f)
{
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
#if VTB_HAVE_PAIR
        /* the element's six DOFs free and in a row (the free DOFs are
         * numbered in node and DOF order, so six that span five numbers
         * are all free and consecutive): two a pair, each lane the
         * scalar expression below */
        const int d0 = pt[k].dof[0];
        if (d0 >= 0 && pt[k].dof[5] == d0 + 5) {
            const vtb_pair mP = {-P[k], -P[k]}, Fk = {F[k], F[k]};
            double *fr = f + d0;
            for (int a = 0; a < 6; a += 2)
                vtb_pair_store(fr + a, vtb_pair_load(fr + a) +
                                           (mP * vtb_pair_load(pt[k].nz + a) +
                                            Fk * vtb_pair_load(pt[k].nx + a)));
            continue;
        }
#endif
        for (int a = 0; a < 6; ++a) {
            int d = pt[k].dof[a];
            if (d < 0) continue;
            f[d] += -P[k] * pt[k].nz[a] + F[k] * pt[k].nx[a];
        }
    }
}

/* Second and later vehicle/track passes change only the wheel loads: the
 * change can be added to the rail solution by the stored point responses
 * instead of solving again, where every load, as carried and as wanted
 * now, sits where the responses apply. */
int vtbi_point_loads_local(const vtb_integrator *it)
{
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            for (int a = 0; a < 6; ++a) {
                int old_r = cs->pts_loaded[k].dof[a], new_r = cs->pts[k].dof[a];
                if (old_r >= 0 && !point_load_local(it, old_r)) return 0;
                if (new_r >= 0 && !point_load_local(it, new_r)) return 0;
            }
    }
    return 1;
}

/* u += K_eff^-1 of the loads v[a] on the 6 DOFs of element e (local
 * order z1, th1, x1, z2, th2, x2; 0 where a DOF is fixed): one sweep over
 * the nodes the stored responses of its two nodes reach, instead of one a
 * DOF.  The free DOFs are numbered node after node, 3 a node. */
static void add_element_loads(vtb_integrator *it, int e, const double v[6], double *u)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, ps = fe->per_span;
    const int n0 = e, n1 = e + 1 == nn ? 0 : e + 1;
    const int wv = it->tp.green_wv, lv = 2 * wv + 1;
    /* responses to z and th at either node (to x:
     * vtbi_add_axial_element_load) */
    const double *z0 = it->tp.green_zt + (size_t)(phase(n0, ps) * 2) * lv * 2,
                 *t0 = z0 + (size_t)lv * 2,
                 *z1 = it->tp.green_zt + (size_t)(phase(n1, ps) * 2) * lv * 2,
                 *t1 = z1 + (size_t)lv * 2;
    /* node n0 - w + o sees node 0's response at o, node 1's at o - 1; its
     * first free DOF is r, 3 a node, wrapping round the ring (a long
     * track's windows stay off its ends: vtbi_point_loads_local) */
    const int n = fe->n_dof;
    int j = n0 - wv;
    if (j < 0) j += nn;
    int r = fe->node_dof[3 * j];
    if (v[0] != 0.0 || v[1] != 0.0 || v[3] != 0.0 || v[4] != 0.0) {
        const double v0 = v[0], v1 = v[1], v3 = v[3], v4 = v[4];
        u[r] += v0 * z0[0] + v1 * t0[0];
        u[r + 1] += v0 * z0[1] + v1 * t0[1];
        /* the inner nodes in runs that do not wrap round the ring, the
         * node's z and th as a pair (each entry summed as the scalar
         * expression, so the same roundings) */
        for (int o = 1; o < lv;) {
            r += 3;
            if (r == n) r = 0;
            int m = (n - r + 2) / 3; /* nodes from r before the wrap */
            if (m > lv - o) m = lv - o;
            double *restrict ur = u + r;
            const double *restrict zq = z0 + 2 * o, *restrict tq = t0 + 2 * o,
                                   *restrict zp = z1 + 2 * o - 2, *restrict tp = t1 + 2 * o - 2;
#if VTB_HAVE_PAIR
            for (int i = 0; i < m; ++i)
                vtb_pair_store(ur + 3 * i, vtb_pair_load(ur + 3 * i) +
                                               (v0 * vtb_pair_load(zq + 2 * i) +
                                                v1 * vtb_pair_load(tq + 2 * i) +
                                                v3 * vtb_pair_load(zp + 2 * i) +
                                                v4 * vtb_pair_load(tp + 2 * i)));
#else
            for (int i = 0; i < m; ++i) {
                ur[3 * i] += v0 * zq[2 * i] + v1 * tq[2 * i] + v3 * zp[2 * i] + v4 * tp[2 * i];
                ur[3 * i + 1] += v0 * zq[2 * i + 1] + v1 * tq[2 * i + 1] + v3 * zp[2 * i + 1] +
                                 v4 * tp[2 * i + 1];
            }
#endif
            o += m;
            r += 3 * (m - 1);
        }
        r += 3;
        if (r == n) r = 0;
        u[r] += v3 * z1[2 * lv - 2] + v4 * t1[2 * lv - 2];
        u[r + 1] += v3 * z1[2 * lv - 1] + v4 * t1[2 * lv - 1];
    }
    if (v[2] != 0.0 || v[5] != 0.0) vtbi_add_axial_element_load(it, e, v[2], v[5], u);
}

void vtbi_update_track_incrementally(vtb_integrator *it, const struct vtbi_car_step *cs)
{
    /* each wheel's change of load, element by element: the load as
     * carried off, the load as wanted on (mostly the same element) */
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        const struct vtb_rail_point *old_pt = &cs->pts_loaded[k], *new_pt = &cs->pts[k];
        double v_old[6], v_new[6];
        for (int a = 0; a < 6; ++a) {
            v_old[a] = old_pt->dof[a] < 0 ? 0.0
                                          : -(-cs->P_loaded[k] * old_pt->nz[a] +
                                              cs->F_loaded[k] * old_pt->nx[a]);
            v_new[a] = new_pt->dof[a] < 0 ? 0.0
                                          : -cs->rv.P_guess[k] * new_pt->nz[a] +
                                                cs->F_guess[k] * new_pt->nx[a];
        }
        if (old_pt->element == new_pt->element) {
            for (int a = 0; a < 6; ++a) v_new[a] += v_old[a];
            add_element_loads(it, new_pt->element, v_new, it->ts.u_new);
        } else {
            add_element_loads(it, old_pt->element, v_old, it->ts.u_new);
            add_element_loads(it, new_pt->element, v_new, it->ts.u_new);
        }
    }
}

/* ---- the axial responses: u += a G(node) + b G(node + 1) over windows --- */

/* u[3 i] += a p0[i] + b p1[i] for i < m, and then c q0[i] + d q1[i] (q
 * NULL: not), two nodes a pair (each lane the scalar expression, the same
 * roundings). */
static inline void axial_run(double *restrict u, int m, double a, double b,
                             const double *restrict p0, const double *restrict p1, double c,
                             double d, const double *restrict q0, const double *restrict q1)
{
    int i = 0;
    if (q0 == NULL) {
#if VTB_HAVE_PAIR
        for (; i + 2 <= m; i += 2) {
            vtb_pair t = a * vtb_pair_load(p0 + i) + b * vtb_pair_load(p1 + i);
            vtb_pair v = (vtb_pair){u[3 * i], u[3 * i + 3]} + t;
            u[3 * i] = v[0];
            u[3 * i + 3] = v[1];
        }
#endif
        for (; i < m; ++i) u[3 * i] += a * p0[i] + b * p1[i];
        return;
    }
#if VTB_HAVE_PAIR
    for (; i + 4 <= m; i += 4) { /* two pairs a pass */
        vtb_pair t = a * vtb_pair_load(p0 + i) + b * vtb_pair_load(p1 + i);
        vtb_pair w = c * vtb_pair_load(q0 + i) + d * vtb_pair_load(q1 + i);
        vtb_pair v = (vtb_pair){u[3 * i], u[3 * i + 3]} + t + w;
        vtb_pair t2 = a * vtb_pair_load(p0 + i + 2) + b * vtb_pair_load(p1 + i + 2);
        vtb_pair w2 = c * vtb_pair_load(q0 + i + 2) + d * vtb_pair_load(q1 + i + 2);
        vtb_pair v2 = (vtb_pair){u[3 * i + 6], u[3 * i + 9]} + t2 + w2;
        u[3 * i] = v[0];
        u[3 * i + 3] = v[1];
        u[3 * i + 6] = v2[0];
        u[3 * i + 9] = v2[1];
    }
    for (; i + 2 <= m; i += 2) {
        vtb_pair t = a * vtb_pair_load(p0 + i) + b * vtb_pair_load(p1 + i);
        vtb_pair w = c * vtb_pair_load(q0 + i) + d * vtb_pair_load(q1 + i);
        vtb_pair v = (vtb_pair){u[3 * i], u[3 * i + 3]} + t + w;
        u[3 * i] = v[0];
        u[3 * i + 3] = v[1];
    }
#endif
    for (; i < m; ++i) u[3 * i] = u[3 * i] + (a * p0[i] + b * p1[i]) + (c * q0[i] + d * q1[i]);
}

/* u += the stored responses to axial loads a at element e's first node
 * and b at its second, in one sweep over the window (the second node's
 * response is the first's window shifted by one node; both nodes must
 * satisfy vtbi_axial_load_local). */
void vtbi_add_axial_element_load(vtb_integrator *it, int e, double a, double b, double *u)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, n = fe->n_dof, ps = fe->per_span, wx = it->tp.green_wx,
              lx = 2 * wx + 1;
    const int n1 = e + 1 == nn ? 0 : e + 1;
    const double *g0 = it->tp.green_x + (size_t)phase(e, ps) * lx,
                 *g1 = it->tp.green_x + (size_t)phase(n1, ps) * lx;
    int j = e - wx;
    if (j < 0) j += nn;
    int r = fe->node_dof[3 * j] + 2;
    u[r] += a * g0[0];
    /* the inner nodes in runs that do not wrap round the ring */
    for (int o = 1; o < lx;) {
        r += 3;
        if (r >= n) r -= n;
        int m = (n - r + 2) / 3; /* nodes from r before the wrap */
        if (m > lx - o) m = lx - o;
        axial_run(u + r, m, a, b, g0 + o, g1 + o - 1, 0.0, 0.0, NULL, NULL);
        o += m;
        r += 3 * (m - 1);
    }
    r += 3;
    if (r >= n) r -= n;
    u[r] += b * g1[lx - 1];
}

/* One load of the creep update through the padded rows: the window's
 * first node s, its axial DOF r, the rows of the element's two nodes. */
struct axial_load {
    double a, b;
    const double *g0, *g1; /* padded: g0[o] the first node's response at o, g1[o] the
                            * second's (its row shifted by one node) */
    int s, r;
};

/* Whether the load a, b can take the padded rows: of one sign (the creep
 * force's, a = dF (1 - xi), b = dF xi), finite.  Then a zero of the
 * padding, of the other sign, makes a 0 + b 0 = -0, which leaves every
 * entry of u as it is (x + -0 = x, even for x = +0 or -0), and a window's
 * end nodes a g0[0] + b 0 = a g0[0] and a 0 + b g1[lx - 1] = b g1[lx - 1]
 * exactly: the padded sweep over any stretch round the window adds what
 * the window's sweep adds, bit for bit. */
static inline int axial_load_padded(const vtb_integrator *it, int e, double a, double b,
                                    struct axial_load *w)
{
    if (!vtb_finite(a) || !vtb_finite(b) || !signbit(a) != !signbit(b)) return 0;
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, ps = fe->per_span, wx = it->tp.green_wx;
    const int neg = signbit(a) == 0; /* the zero's sign */
    w->a = a;
    w->b = b;
    if (ps == 1) { /* one element a span: both nodes' rows are phase 0's */
        w->g0 = axial_padded(it, 0, neg);
        w->g1 = w->g0 - 1;
    } else {
        const int n1 = e + 1 == nn ? 0 : e + 1;
        w->g0 = axial_padded(it, e % ps, neg);
        w->g1 = axial_padded(it, n1 % ps, neg) - 1;
    }
    w->s = e - wx < 0 ? e - wx + nn : e - wx;
    w->r = fe->node_dof[3 * w->s] + 2;
    return 1;
}

/* Nodes o0 .. o0 + count - 1 of w's window (offsets within the padding,
 * -lx < o0, o0 + count <= 2 lx), and v's at the same nodes (its offsets
 * dv further; v NULL: w alone), in runs that do not wrap round the ring. */
static void axial_padded_sweep(double *u, int n, const struct axial_load *w, int o0, int count,
                               const struct axial_load *v, int dv)
{
    int r = w->r + 3 * o0;
    if (r < 0) r += n;
    if (r >= n) r -= n;
    for (int o = o0; o < o0 + count;) {
        int m = o0 + count - o;
        if (r + 3 * (m - 1) >= n) m = (n - r + 2) / 3; /* nodes from r before the wrap */
        if (v == NULL)
            axial_run(u + r, m, w->a, w->b, w->g0 + o, w->g1 + o, 0.0, 0.0, NULL, NULL);
        else
            axial_run(u + r, m, w->a, w->b, w->g0 + o, w->g1 + o, v->a, v->b, v->g0 + o + dv,
                      v->g1 + o + dv);
        o += m;
        r += 3 * m;
        if (r >= n) r -= n;
    }
}

void vtbi_add_axial_element_loads(vtb_integrator *it, int count, const int *e, const double *a,
                                  const double *b, double *u)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, n = fe->n_dof, lx = 2 * it->tp.green_wx + 1;
    for (int q = 0; q < count;) {
        struct axial_load w, v;
        if (!axial_load_padded(it, e[q], a[q], b[q], &w)) {
            vtbi_add_axial_element_load(it, e[q], a[q], b[q], u);
            ++q;
            continue;
        }
        if (q + 1 < count && axial_load_padded(it, e[q + 1], a[q + 1], b[q + 1], &v)) {
            int dv = v.s - w.s; /* v's window from w's, the short way round a ring */
            if (fe->periodic) {
                if (dv > nn / 2) dv -= nn;
                if (dv < -nn / 2) dv += nn;
            }
            const int D = dv > 0 ? dv : -dv;
            if (D <= lx - 1 && D + lx + 1 <= nn) {
                /* one sweep over the two windows' union, from w's offset */
                const int o0 = dv > 0 ? 0 : dv;
                axial_padded_sweep(u, n, &w, o0, D + lx + 1, &v, -dv);
                q += 2;
                continue;
            }
        }
        if (lx + 1 <= nn)
            axial_padded_sweep(u, n, &w, 0, lx + 1, NULL, 0);
        else /* the window meets itself round a short ring */
            vtbi_add_axial_element_load(it, e[q], a[q], b[q], u);
        ++q;
    }
}

int vtbi_axial_load_local(const vtb_integrator *it, int node)
{
    if (!it->tp.green_ok) return 0;
    if (it->tp.fe.periodic) return 1;
    return node - it->tp.green_wx >= 1 && node + it->tp.green_wx <= it->tp.fe.n_nodes - 2;
}

/* u += value times the stored response to a unit axial load at node
 * (vtbi_axial_load_local must hold): the axial part of add_element_loads. */
void vtbi_add_axial_load(vtb_integrator *it, int node, double value, double *u)
{
    const struct vtb_fe *fe = &it->tp.fe;
    const int nn = fe->n_nodes, n = fe->n_dof, wx = it->tp.green_wx, lx = 2 * wx + 1;
    const double *gx = it->tp.green_x + (size_t)(node % fe->per_span) * lx;
    int j = node - wx;
    if (j < 0) j += nn;
    int r = fe->node_dof[3 * j] + 2;
    if (r + 3 * (lx - 1) < n) { /* no wrap round the ring */
        double *restrict ur = u + r;
        for (int o = 0; o < lx; ++o) ur[3 * o] += value * gx[o];
        return;
    }
    for (int o = 0; o < lx; ++o) {
        u[r] += value * gx[o];
        r += 3;
        if (r >= n) r -= n;
    }
}
