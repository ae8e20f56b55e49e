/*
 * Preparing a run (vtb_integrator_init): check that the components fit
 * together, condense the vehicle, build and factor the track, find the
 * static equilibrium and set the initial state.  Everything that stays
 * constant during the run is computed here, so that a step only executes.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dense.h"
#include "integrator_impl.h"

/* Chainage span of the train's wheels at the start: the leading car's
 * front wheel minus the last car's rear wheel. */
static double wheel_span(const vtb_integrator *it)
{
    const struct vtbi_car *first = &it->cars[0], *last = &it->cars[it->n_cars - 1];
    double front = first->body_offset + vtb_wheel_offset(first->vp.veh, 0);
    double rear = last->body_offset + vtb_wheel_offset(last->vp.veh, VTB_CAR_WHEELS - 1);
    return front - rear;
}

static int check_composition(vtb_integrator *it)
{
    const vtb_track *t = it->tp.track;
    double beta = it->opt[VTB_OPT_BETA], gamma = it->opt[VTB_OPT_GAMMA];
    if (beta < 0.5 * gamma - 1e-12)
        return vtb_fail(it->err, VTB_E_INVALID,
                        "Newmark beta %g < gamma/2 = %g is only conditionally stable", beta,
                        0.5 * gamma);
    if (it->n_cars > 1)
        for (int c = 0; c < it->n_cars; ++c) {
            const double *p = it->cars[c].vp.veh;
            double span = 2.0 * (p[VTB_VEHICLE_LC] + p[VTB_VEHICLE_LT]);
            if (!(p[VTB_VEHICLE_LENGTH] > span))
                return vtb_fail(it->err, VTB_E_INVALID,
                                "car %d is %g m long over couplers, not more than its wheel "
                                "span %g m: the cars of the train would overlap",
                                c, p[VTB_VEHICLE_LENGTH], span);
        }
    double span = it->n_cars > 0 ? wheel_span(it) : 0.0;
    if (t->kind == VTB_TRACK_CIRCULAR && it->n_cars > 0) {
        double need = span + 2.0 * RING_INFLUENCE_LENGTH;
        if (t->p[VTB_TRACK_LENGTH] < need) {
            if (it->n_cars == 1)
                return vtb_fail(it->err, VTB_E_INVALID,
                                "ring length %g m is too short for this vehicle: it needs the "
                                "wheel span %g m plus %g m of track each side, %g m in all",
                                t->p[VTB_TRACK_LENGTH], span, RING_INFLUENCE_LENGTH, need);
            return vtb_fail(it->err, VTB_E_INVALID,
                            "ring length %g m is too short for this train of %d cars: it needs "
                            "the wheel span %g m plus %g m of track each side, %g m in all",
                            t->p[VTB_TRACK_LENGTH], it->n_cars, span, RING_INFLUENCE_LENGTH,
                            need);
        }
    }
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            double x = car->x0 + car->vp.wheel_offset[k];
            int wheel = VTB_CAR_WHEELS * c + k;
            if (t->kind == VTB_TRACK_LONG && (x <= 0.0 || x >= t->p[VTB_TRACK_LENGTH]))
                return vtb_fail(it->err, VTB_E_RANGE,
                                "wheel %d starts at chainage %g m, off the long track [0, %g] m "
                                "(set VTB_OPT_START_CHAINAGE)",
                                wheel, x, t->p[VTB_TRACK_LENGTH]);
            double r, s;
            if (vtb_irregularity_at(t, x, NULL, &r, &s) != 0)
                return vtb_fail(it->err, VTB_E_RANGE,
                                "wheel %d starts at chainage %g m, outside the irregularity "
                                "profile [%g, %g] m",
                                wheel, x, t->irregularity_x[0],
                                t->irregularity_x[t->n_irregularity - 1]);
        }
    }
    return VTB_OK;
}

static int prepare_vehicle(vtb_integrator *it, struct vtbi_car *car)
{
    double *p = car->vp.veh;
    vtb_vehicle_assemble(p, car->vp.M, car->vp.C, car->vp.K);
    vtb_sparse21_build(car->vp.K, &car->vp.K_sparse);
    vtb_sparse21_build(car->vp.C, &car->vp.C_sparse);
    car->vp.KC_grouped =
        vtb_sparse21_group(&car->vp.K_sparse, &car->vp.C_sparse, &car->vp.KC_group);
    car->vp.C_grouped = vtb_sparse21_group(&car->vp.C_sparse, NULL, &car->vp.C_group);
    for (int i = 0; i < ND; ++i) car->vp.mass_diag[i] = car->vp.M[i * ND + i];
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) car->vp.wheel_offset[k] = vtb_wheel_offset(p, k);
    for (int i = 0; i < ND * ND; ++i)
        car->vp.Keff[i] = car->vp.K[i] + it->nm.a0 * car->vp.M[i] + it->nm.a1 * car->vp.C[i];
    /* condensation of the body DOFs */
    for (int i = 0; i < NB; ++i)
        for (int j = 0; j < NB; ++j) car->vp.Lbb[i * NB + j] = car->vp.Keff[i * ND + j];
    if (vtb_chol_factor(NB, car->vp.Lbb) != 0)
        return vtb_fail(it->err, VTB_E_SOLVER, "vehicle effective matrix is not positive definite");
    for (int i = 0; i < NB; ++i)
        for (int j = 0; j < NW; ++j) car->vp.Kbw[i * NW + j] = car->vp.Keff[i * ND + NB + j];
    for (int i = 0, n = 0; i < NB; ++i) {
        car->vp.Kbw_row[i] = n;
        for (int j = 0; j < NW; ++j)
            if (car->vp.Kbw[i * NW + j] != 0.0) {
                car->vp.Kbw_col[n] = (unsigned char)j;
                car->vp.Kbw_val[n++] = car->vp.Kbw[i * NW + j];
            }
        car->vp.Kbw_row[NB] = n;
    }
    /* R = K_wb K_bb^-1: row w of R solves K_bb r = K_bw[:, w] (symmetric) */
    for (int w = 0; w < NW; ++w) {
        double col[NB];
        for (int i = 0; i < NB; ++i) col[i] = car->vp.Kbw[i * NW + w];
        vtb_chol_solve(NB, car->vp.Lbb, col);
        for (int i = 0; i < NB; ++i) car->vp.R[w * NB + i] = col[i];
        for (int i = 0; i < NB; ++i) car->vp.Rt[i * NW + w] = col[i];
    }
    for (int a = 0; a < NW; ++a)
        for (int b = 0; b < NW; ++b) {
            double s = car->vp.Keff[(NB + a) * ND + NB + b];
            for (int i = 0; i < NB; ++i) s -= car->vp.R[a * NB + i] * car->vp.Kbw[i * NW + b];
            car->vp.S[a * NW + b] = s;
        }
    for (int a = 0; a < NW; ++a)
        for (int b = 0; b < NW; ++b) car->vp.St[b * NW + a] = car->vp.S[a * NW + b];
    car->vp.S_spin = vtb_lu_spin_structure(car->vp.S);
    car->vp.S_split = 1;
    for (int a = 0; a < NW; ++a)
        for (int b = 0; b < NW; ++b)
            if ((a % 3 == 1 || b % 3 == 1) && a != b && car->vp.S[a * NW + b] != 0.0)
                car->vp.S_split = 0;
    for (int jz = 0; jz < 8; ++jz)
        for (int rz = 0; rz < 8; ++rz)
            car->vp.Szx_t[jz * 8 + rz] = car->vp.S[vtbi_zx_dof[rz] * NW + vtbi_zx_dof[jz]];
    for (int k = 0; k < VTB_CAR_WHEELS; ++k)
        car->vp.S_spin_diag[k] = car->vp.S[(3 * k + 1) * NW + 3 * k + 1];
    return VTB_OK;
}

/* Effective track matrix K + a0 M + a1 (Cs + ar M + br K), or K alone. */
int vtbi_factor_track(vtb_integrator *it, int effective, vtb_spd **out)
{
    const struct vtb_fe *fe = &it->tp.fe;
    size_t nnz = (size_t)fe->row_ptr[fe->n_dof];
    int *rows = malloc(nnz * sizeof(int));
    double *vals = malloc(nnz * sizeof(double));
    int *perm = malloc((size_t)fe->n_dof * sizeof(int));
    if (rows == NULL || vals == NULL || perm == NULL) {
        free(rows);
        free(vals);
        free(perm);
        return vtb_fail(it->err, VTB_E_NOMEM, "track matrix: out of memory");
    }
    const double ar = it->tp.track->p[VTB_TRACK_AR], br = it->tp.track->p[VTB_TRACK_BR];
    for (int r = 0; r < fe->n_dof; ++r)
        for (int q = fe->row_ptr[r]; q < fe->row_ptr[r + 1]; ++q) {
            rows[q] = r;
            double v = fe->k[q];
            if (effective) {
                v += it->nm.a0 * fe->m[q] + it->nm.a1 * (ar * fe->m[q] + br * fe->k[q]);
                if (fe->col[q] == r) v += it->nm.a1 * fe->support_damping[r];
            }
            vals[q] = v;
        }
    /* bands (two bending halves, axial) and a separator: the solves sweep
     * them without indices, three chains at once; K alone has the pattern
     * and ordering of the effective matrix, whose analysis it reuses */
    int s;
    if (!effective && it->tp.solver != NULL) {
        s = vtb_spd_create_like(it->tp.solver, (size_t)fe->n_dof, nnz, rows, fe->col, vals, out,
                                it->err);
    } else {
        vtb_fe_twisted_ordering(fe, perm);
        s = vtb_spd_create_ordered((size_t)fe->n_dof, nnz, rows, fe->col, vals, perm, out,
                                   it->err);
    }
    if (s == VTB_OK) vtb_spd_set_band_pair(*out, vtb_fe_twisted_pair(fe));
    free(rows);
    free(vals);
    free(perm);
    return s;
}

/* The point compliance g_z, g_x the vehicle solve sees, and the stored
 * point responses of the incremental track update (see add_point_load). */
static int prepare_track(vtb_integrator *it)
{
    it->tp.has_track = it->tp.track->kind != VTB_TRACK_RIGID;
    it->tp.n_monitor = it->tp.track->n_monitor;
    size_t nm = it->tp.n_monitor > 0 ? (size_t)it->tp.n_monitor : 1;
    it->tp.monitor_point = calloc(nm, sizeof *it->tp.monitor_point);
    it->tp.monitor_position = calloc(nm, sizeof(double));
    if (it->tp.monitor_point == NULL || it->tp.monitor_position == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "monitor points: out of memory");
    if (!it->tp.has_track) {
        for (int m = 0; m < it->tp.n_monitor; ++m)
            it->tp.monitor_position[m] = it->tp.track->monitor_x[m];
        return VTB_OK;
    }
    int s = vtb_fe_build(it->tp.track, &it->tp.fe, it->err);
    if (s != VTB_OK) return s;
    size_t n = (size_t)it->tp.fe.n_dof;
    double **bufs[] = {&it->ts.u,     &it->ts.ud,    &it->ts.udd,   &it->ts.rhs_hist,   &it->ts.rhs,
                       &it->ts.u_new, &it->ts.work1, &it->ts.work2, &it->ts.base_force, &it->ts.base_force_old};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; ++i) {
        /* one extra zero slot stands for the fixed DOFs in element products */
        *bufs[i] = calloc(n + 1, sizeof(double));
        if (*bufs[i] == NULL) return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    }
    it->tp.support_node = malloc((size_t)it->tp.fe.n_nodes * sizeof(int));
    /* at most one support a node: room for the interface work's records */
    it->ts.base_disp = calloc(4 * (size_t)it->tp.fe.n_nodes, sizeof(double));
    it->ts.pad_force = calloc(2 * (size_t)it->tp.fe.n_nodes, sizeof(double));
    if (it->tp.support_node == NULL || it->ts.base_disp == NULL || it->ts.pad_force == NULL)
        return vtb_fail(it->err, VTB_E_NOMEM, "track: out of memory");
    /* the supports: free nodes on the span ends */
    for (int i = 0; i < it->tp.fe.n_nodes; i += it->tp.fe.per_span)
        if (it->tp.fe.node_dof[3 * i] >= 0) it->tp.support_node[it->tp.n_support++] = i;
    for (int m = 0; m < it->tp.n_monitor; ++m) {
        double x = it->tp.track->monitor_x[m];
        if (vtb_fe_locate(&it->tp.fe, x, &it->tp.monitor_point[m]) != 0)
            return vtb_fail(it->err, VTB_E_RANGE,
                            "monitor point %d at chainage %g m is off the long track [0, %g] m",
                            m, x, it->tp.fe.length);
        it->tp.monitor_position[m] = vtb_fe_track_position(&it->tp.fe, x);
    }
    s = vtbi_factor_track(it, 1, &it->tp.solver);
    if (s != VTB_OK) return s;
    int s2 = vtbi_prepare_point_responses(it);
    memset(it->ts.rhs, 0, n * sizeof(double));
    memset(it->ts.u_new, 0, n * sizeof(double));
    /* section 11's state: laws, temperature, loads (rail_law.c) */
    if (s2 == VTB_OK) s2 = vtbi_rail_prepare(it);
    return s2;
}

/* Static equilibrium under vertical gravity.  Wheel loads are statically
 * determinate; the rail deflects under them (all the train's wheels at
 * once); the wheels sit on the rail with the Hertz compression of their
 * load.  Two passes: the cars on an undeflected rail, then on the rail
 * deflected by the first pass's loads. */
static int static_equilibrium(vtb_integrator *it)
{
    /* unknown DOFs: all but wheel z, wheel spin and the car body x */
    int idx[ND], nu = 0;
    for (int i = 0; i < ND; ++i) {
        int wheel_z_or_spin = i >= DOF_W0 && (i - DOF_W0) % 3 != 2;
        if (!wheel_z_or_spin && i != DOF_XC) idx[nu++] = i;
    }
    for (int pass = 0; pass < 2; ++pass) {
        for (int c = 0; c < it->n_cars; ++c) {
            struct vtbi_car *car = &it->cars[c];
            double A[ND * ND];
            for (int a = 0; a < nu; ++a)
                for (int b = 0; b < nu; ++b) A[a * nu + b] = car->vp.K[idx[a] * ND + idx[b]];
            if (vtb_chol_factor(nu, A) != 0)
                return vtb_fail(it->err, VTB_E_SOLVER, "vehicle static stiffness is singular");
            /* the wheels' heights: 0 on the first pass, the rail's after it */
            double zw[VTB_CAR_WHEELS] = {0};
            if (pass > 0)
                for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                    const struct wheel_state *w = &car->vs.w[k];
                    zw[k] = w->rail_z + w->irregularity - w->y;
                }
            memset(car->vs.q, 0, sizeof car->vs.q);
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) car->vs.q[DOF_ZW(k)] = zw[k];
            double b[ND];
            for (int a = 0; a < nu; ++a) {
                int i = idx[a];
                double f = (i % 3 == 0) ? -car->vp.mass_diag[i] * G_ACC : 0.0; /* z DOFs: 0,3,6 */
                for (int k = 0; k < VTB_CAR_WHEELS; ++k) f -= car->vp.K[i * ND + DOF_ZW(k)] * zw[k];
                b[a] = f;
            }
            vtb_chol_solve(nu, A, b);
            for (int a = 0; a < nu; ++a) car->vs.q[idx[a]] = b[a];
            double Kq[ND];
            vtb_matvec(ND, car->vp.K, car->vs.q, Kq);
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                double P = Kq[DOF_ZW(k)] + car->vp.mass_diag[DOF_ZW(k)] * G_ACC;
                if (!(P > 0.0))
                    return vtb_fail(it->err, VTB_E_INVALID,
                                    "static load of wheel %d is %g N: the vehicle does not rest "
                                    "on its wheels",
                                    VTB_CAR_WHEELS * c + k, P);
                double x = car->x0 + car->vp.wheel_offset[k];
                struct wheel_state *w = &car->vs.w[k];
                w->P = P;
                w->F = 0.0;
                w->y = pow(P / it->contact_p[VTB_CONTACT_KH], 2.0 / 3.0);
                vtb_irregularity_at(it->tp.track, x, &car->vs.hint_irr[k], &w->irregularity,
                                    &w->irregularity_slope);
                /* the committed state's set (vtbi_vehicle_state pt_set) */
                struct vtb_rail_point *pt = &car->vs.pt_set[0][k];
                w->point = pt;
                if (it->tp.has_track) vtb_fe_locate(&it->tp.fe, x, pt);
            }
        }
        if (it->tp.has_track && pass == 0) {
            /* K alone, kept for vtb_integrator_solve_static */
            int s = vtbi_factor_track(it, 0, &it->rl.static_solver);
            if (s != VTB_OK) return s;
            memset(it->ts.rhs, 0, (size_t)it->tp.fe.n_dof * sizeof(double));
            for (int c = 0; c < it->n_cars; ++c) {
                const struct vtbi_car *car = &it->cars[c];
                struct vtb_rail_point pts[VTB_CAR_WHEELS];
                double P[VTB_CAR_WHEELS], F[VTB_CAR_WHEELS] = {0};
                for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                    pts[k] = *car->vs.w[k].point;
                    P[k] = car->vs.w[k].P;
                }
                vtbi_add_wheel_loads(pts, P, F, it->ts.rhs);
            }
            /* the rail on the bases as the host gave them before init */
            vtbi_add_start_base_statics(it, it->ts.rhs);
            /* its temperature and the rail loads at t = 0 (section 11) */
            vtbi_rail_add_thermal(it, it->ts.rhs);
            vtbi_rail_loads_at(it, 0.0, 0);
            vtbi_rail_add_loads(it, it->ts.rhs);
            s = vtb_spd_solve(it->rl.static_solver, it->ts.rhs, it->ts.u);
            if (s != VTB_OK) return vtb_fail(it->err, VTB_E_SOLVER, "static track solve failed");
            /* the axial DOFs under the supports' true laws, those under the
             * train and the vertical rail loads loaded */
            if (it->rl.n_law > 0) {
                vtbi_rail_start(it);
                s = vtbi_rail_static_axial(it, it->ts.rhs, it->ts.u, NULL);
            }
            if (s != VTB_OK) return s;
        }
        /* the rail under each wheel, with the loaded element's own bending
         * (vtb_rail_point; zero when off) */
        for (int c = 0; c < it->n_cars; ++c)
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                struct wheel_state *w = &it->cars[c].vs.w[k];
                w->rail_z = it->tp.has_track
                                ? vtbi_dot6(w->point->dof, w->point->nz, it->ts.u) - w->point->cz * w->P
                                : 0.0;
                w->rail_slope = it->tp.has_track ? vtbi_dot6(w->point->dof, w->point->dnz, it->ts.u) -
                                                       0.5 * w->point->dcz * w->P
                                                 : 0.0;
                w->rail_x = 0.0;
            }
    }
    return VTB_OK;
}

/* The velocities of a car at the start: everything at v0, wheels rolling. */
static void initial_car_velocity(const vtb_integrator *it, struct vtbi_car *car)
{
    double v0 = it->opt[VTB_OPT_SPEED], Rw = car->vp.veh[VTB_VEHICLE_RW];
    memset(car->vs.qd, 0, sizeof car->vs.qd);
    for (int i = 2; i < ND; i += 3) car->vs.qd[i] = v0;
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) car->vs.qd[DOF_PHI(k)] = v0 / Rw;
}

/* The rest of a car's state at the start: wheel records and consistent
 * accelerations, with the couplers' pull cf (x, pitch) if it has any. */
static void initial_car_state(vtb_integrator *it, struct vtbi_car *car, const double *cf)
{
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    car->max_deceleration = 0.0;
    memset(car->vs.ws, 0, sizeof car->vs.ws);
    double grade[ND];
    vtbi_grade_forces(it, car, grade);
    /* the running resistance at the start, in the first accelerations */
    car->resistance = vtbi_running_resistance(it, car, car->vs.qd[DOF_XC], it->opt[VTB_OPT_DT]);
    car->resistance_work = 0.0;
    if (car->resistance != 0.0) grade[DOF_XC] -= car->resistance;
    double T0 = vtbi_ramp(it, car, 0.0);
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        struct wheel_state *w = &car->vs.w[k];
        w->locked = 0;
        w->at_rest = 0;
        w->slip = 0.0;
        w->creepage = 0.0;
        w->mu = it->contact_p[VTB_CONTACT_MU0];
        w->torque = it->law == VTB_CONTACT_RIGID ? 0.0 : car->target_torque[k] * T0;
        car->vs.P_prev[k] = w->P;
        car->vs.F_prev[k] = 0.0;
        car->vs.ws[k].max_P = w->P;
        car->vs.ws[k].first_lock_time = -1.0;
    }
    /* consistent initial accelerations (M is diagonal) */
    double Kq[ND], Cqd[ND];
    vtb_matvec(ND, car->vp.K, car->vs.q, Kq);
    vtb_matvec(ND, car->vp.C, car->vs.qd, Cqd);
    for (int i = 0; i < ND; ++i) {
        double f = grade[i] - Kq[i] - Cqd[i];
        if (i % 3 == 0) f -= car->vp.mass_diag[i] * G_ACC;
        if (cf != NULL && i == DOF_XC) f += cf[0];
        if (cf != NULL && i == DOF_THC) f += cf[1];
        car->vs.qdd[i] = f / car->vp.mass_diag[i];
    }
    for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
        car->vs.qdd[DOF_ZW(k)] += car->vs.w[k].P / car->vp.mass_diag[DOF_ZW(k)];
        car->vs.qdd[DOF_PHI(k)] = -car->vs.w[k].torque / car->vp.mass_diag[DOF_PHI(k)];
        if (it->law == VTB_CONTACT_RIGID) {
            car->vs.qdd[DOF_XW(k)] = vtbi_rigid_acceleration(it, car, 0.0);
            car->vs.qdd[DOF_PHI(k)] = car->vs.qdd[DOF_XW(k)] / Rw;
        }
    }
}

/* The inverse of init: free what it allocated, back to the unprepared
 * state (reset, free and a failed init call it). */
void vtbi_release_prepared(vtb_integrator *it)
{
    vtb_spd_free(it->tp.solver);
    it->tp.solver = NULL;
    vtbi_rail_release(it);
    vtb_fe_free(&it->tp.fe);
    double **bufs[] = {&it->ts.u,          &it->ts.ud,       &it->ts.udd,       &it->ts.rhs_hist,
                       &it->ts.rhs,        &it->ts.u_new,    &it->ts.work1,     &it->ts.work2,
                       &it->tp.monitor_position, &it->ts.base_force, &it->ts.base_force_old,
                       &it->ts.base_disp,  &it->ts.pad_force};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; ++i) {
        free(*bufs[i]);
        *bufs[i] = NULL;
    }
    free(it->tp.monitor_point);
    it->tp.monitor_point = NULL;
    free(it->tp.support_node);
    it->tp.support_node = NULL;
    free(it->tp.dof_node);
    free(it->tp.dof_type);
    it->tp.dof_node = it->tp.dof_type = NULL;
    free(it->tp.green_zt);
    free(it->tp.green_x);
    it->tp.green_zt = it->tp.green_x = NULL;
    it->tp.green_ok = 0;
    it->tp.n_support = 0;
    it->ts.base_active = it->ts.base_active_old = 0;
    it->ts.hist_ready = it->ts.rhs_is_hist = 0;
    it->prepared = 0;
}

/* The couplers at the start: what the cars' static equilibria give (the
 * bodies move at one speed, so only a pitch difference can load one). */
static void initial_couplers(vtb_integrator *it)
{
    for (int k = 0; k < it->n_couplers; ++k) {
        const struct vtbi_car *front = &it->cars[k], *rear = &it->cars[k + 1];
        vtbi_coupler_start(&it->couplers[k], front->vs.q, front->vs.qd, rear->vs.q, rear->vs.qd);
    }
}

int vtb_integrator_init(vtb_integrator *it)
{
    if (it == NULL) return VTB_E_NULL;
    if (it->failed)
        return vtb_fail(it->err, VTB_E_STATE, "integrator failed earlier; reset it first");
    if (it->prepared) return VTB_OK;
    double dt = it->opt[VTB_OPT_DT], beta = it->opt[VTB_OPT_BETA],
           gamma = it->opt[VTB_OPT_GAMMA];
    it->nm.a0 = 1.0 / (beta * dt * dt);
    it->nm.a1 = gamma / (beta * dt);
    it->nm.a2 = 1.0 / (beta * dt);
    it->nm.a3 = 1.0 / (2.0 * beta) - 1.0;
    it->nm.a4 = gamma / beta - 1.0;
    it->nm.a5 = dt * (gamma / (2.0 * beta) - 1.0);
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        car->x0 = it->opt[VTB_OPT_START_CHAINAGE] + car->body_offset;
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            car->vp.wheel_offset[k] = vtb_wheel_offset(car->vp.veh, k);
    }

    int s = check_composition(it);
    if (s == VTB_OK) s = vtbi_brake_check(&it->bp, it->err);
    for (int c = 0; c < it->n_cars && s == VTB_OK; ++c)
        if (it->opt[VTB_OPT_STAND_TIME] > 0.0 &&
            it->cars[c].vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
            s = vtb_fail(it->err, VTB_E_INVALID,
                         "VTB_OPT_STAND_TIME with VTB_VEHICLE_BRAKE_REACTION = 1 (car %d) is not "
                         "modelled: the holding torque's reaction on the bogie",
                         c);
    for (int c = 0; c < it->n_cars && s == VTB_OK; ++c) s = prepare_vehicle(it, &it->cars[c]);
    if (s == VTB_OK) s = prepare_track(it);
    if (s == VTB_OK) vtbi_apply_start_base_motion(it);
    if (s == VTB_OK) s = static_equilibrium(it);
    if (s != VTB_OK) {
        vtbi_release_prepared(it);
        return s;
    }

    it->run.t = 0.0;
    it->run.steps = 0;
    it->run.last_iterations = 0;
    it->run.total_iterations = 0.0;
    memset(&it->en, 0, sizeof it->en);
    /* the couplers' initial forces need every car's static displacements
     * and initial velocities */
    for (int c = 0; c < it->n_cars; ++c) initial_car_velocity(it, &it->cars[c]);
    initial_couplers(it);
    for (int c = 0; c < it->n_cars; ++c) {
        double cf[2];
        if (it->n_couplers > 0) vtbi_car_coupler_pull(it, c, &cf[0], &cf[1]);
        initial_car_state(it, &it->cars[c], it->n_couplers > 0 ? cf : NULL);
    }
    if (it->tp.has_track) {
        it->ts.hist_ready = it->ts.rhs_is_hist = 0; /* a new state */
        memset(it->ts.ud, 0, (size_t)it->tp.fe.n_dof * sizeof(double));
        memset(it->ts.udd, 0, (size_t)it->tp.fe.n_dof * sizeof(double));
        /* section 11: the loads' and bases' start, the envelope */
        struct vtbi_rail *rl = &it->rl;
        memcpy(rl->rl_f_old, rl->rl_f, (size_t)it->tp.fe.n_dof * sizeof(double));
        rl->rl_lo_old = rl->rl_lo;
        rl->rl_hi_old = rl->rl_hi;
        rl->lumped_old = rl->lumped;
        memcpy(rl->base_x_old, rl->base_x, (size_t)it->tp.n_support * sizeof(double));
        vtbi_rail_envelope_start(it);
    }
    /* extreme parameter sets (a 1e-300 kg mass) can overflow right here */
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_vehicle_state *vs = &it->cars[c].vs;
        for (int i = 0; i < ND; ++i)
            if (!vtb_finite(vs->q[i]) || !vtb_finite(vs->qd[i]) || !vtb_finite(vs->qdd[i])) {
                vtbi_release_prepared(it);
                return vtb_fail(it->err, VTB_E_NUMERIC,
                                "the initial state is not finite (DOF %d): check the parameters",
                                i);
            }
    }
    double v0 = it->opt[VTB_OPT_SPEED];
    it->prepared = 1;
    it->run.stopped = 0;
    it->run.standing = 0;
    it->run.stand_start = 0.0;
    it->run.braking = 0;
    it->run.braking_distance = it->run.braking_time = 0.0;
    it->en.initial_kinetic = vtbi_kinetic_energy(it);
    it->en.initial_total =
        it->en.initial_kinetic + vtbi_potential_energy(it) + vtbi_elastic_energy(it);
    vtbi_brake_init(it);
    if (it->opt[VTB_OPT_BRAKE_TIME] <= 0.0) vtbi_apply_train_brake(it, v0, 0.0);
    if (v0 <= it->opt[VTB_OPT_STOP_SPEED] && it->opt[VTB_OPT_STAND_TIME] > 0.0) {
        /* it stands from the start once the brakes apply (at t = 0, or
         * when step_detect_brake_and_stop sees them apply) */
        it->run.standing = it->run.braking;
    } else if (v0 <= it->opt[VTB_OPT_STOP_SPEED] && it->n_cars > 0) {
        it->run.stopped = 1; /* nothing to stop: the run is over before it starts */
        double t_brake = it->run.t_brake_actual;
        vtbi_apply_train_brake(it, v0, t_brake);
    }
    it->err[0] = '\0';
    return VTB_OK;
}
