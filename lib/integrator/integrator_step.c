/*
 * One time step of the coupled vehicle-track system (docs/MODEL.md
 * sections 5 and 6), as a list of numbered phases (vtbi_step_once at the
 * end runs them in order).
 *
 * Plan/execute split: vtb_integrator_init() assembles and factors everything
 * that stays constant during a run (the vehicle's condensed effective
 * matrix, the track's effective matrix in CHOLMOD, the track's point
 * compliance); a step only executes, without allocating.
 *
 * A step (Newmark-beta, incremental form):
 *  1. begin: the host's step callback, this step's torques (the targets
 *     times the ramp), the vehicles' and the track's Newmark history (one
 *     sparse mass product; the last step's update leaves the track's
 *     ready, track_newmark.c), the brake controllers' torques
 *     (integrator_brake.c), and the extrapolation of the contact and
 *     coupler forces and of the wheel positions;
 *  2. couple: the vehicle/track iteration.  The contact loads of the
 *     current guess are put on the rail, the track is solved, and each
 *     vehicle is solved by Newton against that rail (integrator_wheels.c)
 *     and the couplers' guessed forces.  The vehicle solve sees the rail
 *     through a point compliance (the rail under a wheel yields by g_z per
 *     newton of extra load), and the first pass loads the rail with contact
 *     forces predicted through the rail's response (predict_contact_loads),
 *     so the fixed-point iteration between the two converges in one pass
 *     almost always; it stops when no contact or coupler force changes by
 *     more than the tolerance;
 *  3. check: the new vehicle velocities and accelerations, the acting
 *     torques, and a finite check before anything is overwritten;
 *  4. account: the vehicles' works of the step (integrator_energy.c) and
 *     the brakes' records and heat (integrator_brake.c);
 *  5. commit the track: its Newmark update, with its damping, creep and
 *     base-motion works;
 *  6. commit the wheels: lock and release events, records and summaries;
 *  7. commit the vehicles and couplers, and the run's clock;
 *  8. detect the brake application and the stop.
 * Phases 1-3 leave the last good step readable when they fail; 4-8
 * cannot fail.
 *
 * The vehicle Newton runs on the 12 wheel DOFs only: the 9 body DOFs enter
 * linearly and are condensed out once (S = K_ww - K_wb K_bb^-1 K_bw).
 */
#include <math.h>
#include <string.h>

#include "integrator_impl.h"
#include "pair.h"

/* Enter the failed state, keeping the reason for later calls. */
static int step_fail(vtb_integrator *it, int status)
{
    vtbi_rail_abandon(it); /* the loaded switches of the failed step's start */
    it->failed = 1;
    memcpy(it->fail_msg, it->err, sizeof it->fail_msg);
    return status;
}

/* A car's Newmark history force H and its condensed wheel part gw.  K q
 * and C (a4 qd + a5 qdd) take one pass over their common nonzeros where
 * they have the same (vtb_sparse21_grouped_pair_product: each sum as the
 * single product sums it), and
 * gw = H_w - R H_b two wheel rows at a time (each row's sum in the order
 * of the body DOFs): the same roundings as the products one by one.
 * grade_x: the applied longitudinal forces on DOFs 3 b + 2. */
static void vehicle_history(const vtb_integrator *it, struct vtbi_car *car,
                            const double *grade_x)
{
    const struct vtbi_newmark nm = it->nm;
    const double *q = car->vs.q, *qd = car->vs.qd, *qdd = car->vs.qdd;
    const double *m = car->vp.mass_diag;
    double *H = car->vs.H;
    /* the applied forces: weight on the z DOFs (0 - m g), the grade's on
     * the x DOFs, none on the rotations */
    double f[ND];
    for (int b = 0; b < VTBI_BODIES; ++b) {
        f[3 * b] = 0.0 - m[3 * b] * G_ACC;
        f[3 * b + 1] = 0.0;
        f[3 * b + 2] = grade_x[b];
    }
#if VTB_HAVE_PAIR
    if (car->vp.KC_grouped) {
        /* x = (q, a4 qd + a5 qdd) interleaved, y = (K q, C ...) likewise;
         * two DOFs a pair, each lane the scalar expression */
        const vtb_pair a2 = {nm.a2, nm.a2}, a3 = {nm.a3, nm.a3}, a4 = {nm.a4, nm.a4},
                       a5 = {nm.a5, nm.a5};
        double x[2 * ND], y[2 * ND];
        int i = 0;
        for (; i + 2 <= ND; i += 2) {
            const vtb_pair c = a4 * vtb_pair_load(qd + i) + a5 * vtb_pair_load(qdd + i);
            vtb_pair_store(x + 2 * i, (vtb_pair){q[i], c[0]});
            vtb_pair_store(x + 2 * i + 2, (vtb_pair){q[i + 1], c[1]});
        }
        for (; i < ND; ++i) {
            x[2 * i] = q[i];
            x[2 * i + 1] = nm.a4 * qd[i] + nm.a5 * qdd[i];
        }
        vtb_sparse21_grouped_pair_product(&car->vp.KC_group, x, y);
        for (i = 0; i + 2 <= ND; i += 2) {
            const vtb_pair y0 = vtb_pair_load(y + 2 * i), y1 = vtb_pair_load(y + 2 * i + 2);
            const vtb_pair Kq = {y0[0], y1[0]}, Cv = {y0[1], y1[1]};
            const vtb_pair tm = a2 * vtb_pair_load(qd + i) + a3 * vtb_pair_load(qdd + i);
            vtb_pair_store(H + i, vtb_pair_load(f + i) - Kq + vtb_pair_load(m + i) * tm + Cv);
        }
        for (; i < ND; ++i)
            H[i] = f[i] - y[2 * i] + m[i] * (nm.a2 * qd[i] + nm.a3 * qdd[i]) + y[2 * i + 1];
    } else
#endif
    {
        double tmp_c[ND], Kq[ND], Cv[ND];
        for (int i = 0; i < ND; ++i) tmp_c[i] = nm.a4 * qd[i] + nm.a5 * qdd[i];
        vtb_sparse21_product(&car->vp.K_sparse, q, Kq);
        vtb_sparse21_product(&car->vp.C_sparse, tmp_c, Cv);
        for (int i = 0; i < ND; ++i)
            H[i] = f[i] - Kq[i] + m[i] * (nm.a2 * qd[i] + nm.a3 * qdd[i]) + Cv[i];
    }
#if VTB_HAVE_PAIR
    vtb_pair g[NW / 2];
    for (int h = 0; h < NW / 2; ++h) g[h] = vtb_pair_load(H + NB + 2 * h);
    for (int i = 0; i < NB; ++i) {
        const double hi = H[i];
        for (int h = 0; h < NW / 2; ++h) g[h] -= vtb_pair_load(car->vp.Rt + i * NW + 2 * h) * hi;
    }
    for (int h = 0; h < NW / 2; ++h) vtb_pair_store(car->vs.gw + 2 * h, g[h]);
#else
    for (int a = 0; a < NW; ++a) {
        double s = H[NB + a];
        for (int i = 0; i < NB; ++i) s -= car->vp.Rt[i * NW + a] * H[i];
        car->vs.gw[a] = s;
    }
#endif
}

/* Chainage of wheel k of a car after a displacement increment dx of its
 * longitudinal DOF. */
static double wheel_chainage(const struct vtbi_car *car, int k, double dx)
{
    return car->x0 + car->vp.wheel_offset[k] + car->vs.q[DOF_XW(k)] + dx;
}

/* ---- phase 1: begin ----------------------------------------------------- */

/* The host's step callback, this step's torques, the history right-hand
 * sides, and the predictor of the contact and coupler forces and of the
 * wheel positions. */
static int step_begin(vtb_integrator *it, struct vtbi_step *st)
{
    if (it->callback != NULL) {
        it->in_callback = 1;
        int rc = it->callback(it, it->callback_user);
        it->in_callback = 0;
        /* not a failed state: the host may fix what it objected to */
        if (rc != 0)
            return vtb_fail(it->err, VTB_E_CALLBACK, "step callback returned %d at t = %g s", rc,
                            it->run.t);
    }
    st->dt = it->opt[VTB_OPT_DT];
    st->t1 = it->run.t + st->dt;
    st->tol = it->opt[VTB_OPT_TOLERANCE];
    st->max_iter = (int)it->opt[VTB_OPT_MAX_ITERATIONS];
    st->rail_view_current = 0;
    const double dt = st->dt;
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        double rmp = vtbi_ramp(it, car, st->t1);
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            cs->torque[k] = it->law == VTB_CONTACT_RIGID ? 0.0 : car->target_torque[k] * rmp;
        double grade_x[VTBI_BODIES]; /* on DOF 3 b + 2 */
        vtbi_grade_forces_x(it, car, grade_x);
        /* the running resistance, from the speed at the step's start (its
         * time constant is minutes: explicit is exact enough) */
        cs->resistance = vtbi_running_resistance(it, car, car->vs.qd[DOF_XC], dt);
        if (cs->resistance != 0.0) grade_x[DOF_XC / 3] -= cs->resistance;
        vehicle_history(it, car, grade_x);
    }
    /* the track's history, unless the last step's update left it ready
     * (track_newmark.c) */
    if (it->tp.has_track && !it->ts.hist_ready) vtbi_track_history(it);
    /* section 11: loaded supports, their switch, the rail loads at t1 */
    if (it->tp.has_track && it->rl.active) vtbi_rail_begin(it, st->t1);
    /* the built-in speed holding, slide protection and fade, after the
     * host's callback (integrator_brake.c, control/brake_control.c) */
    vtbi_brake_begin(it, st);

    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            /* Linear extrapolation: the rail's first load, which the
             * first pass's predictor (predict_contact_loads) corrects */
            double P = 2.0 * car->vs.w[k].P - car->vs.P_prev[k];
            cs->rv.P_guess[k] = P > 0.0 ? P : 0.0;
            cs->F_guess[k] = 2.0 * car->vs.w[k].F - car->vs.F_prev[k];
            int gx = DOF_XW(k);
            cs->rv.x_at[k] = car->x0 + car->vp.wheel_offset[k] + car->vs.q[gx] +
                             dt * car->vs.qd[gx] + 0.5 * dt * dt * car->vs.qdd[gx];
        }
    }
    for (int k = 0; k < it->n_couplers; ++k) vtbi_coupler_predict(&it->couplers[k]);
    return VTB_OK;
}

/* ---- phase 2: couple vehicles, couplers and track ----------------------- */

/* The track's right-hand side: the history, the wheel loads (as the
 * iterate wants them, or as u_new carries them: `carried`), the base
 * motion and section 11's forces (temperature, rail loads, the laws'
 * corrections). */
static void track_rhs(vtb_integrator *it, int carried)
{
    if (!it->ts.rhs_is_hist) /* the last step's update left it there */
        memcpy(it->ts.rhs, it->ts.rhs_hist, (size_t)it->tp.fe.n_dof * sizeof(double));
    it->ts.rhs_is_hist = 0;
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car_step *cs = &it->car_steps[c];
        if (carried)
            vtbi_add_wheel_loads(cs->pts_loaded, cs->P_loaded, cs->F_loaded, it->ts.rhs);
        else
            vtbi_add_wheel_loads(cs->pts, cs->rv.P_guess, cs->F_guess, it->ts.rhs);
    }
    if (it->ts.base_active) /* zero outside base_lo..base_hi */
        for (int i = it->ts.base_lo; i <= it->ts.base_hi; ++i)
            it->ts.rhs[i] += it->ts.base_force[i];
    if (it->rl.active) {
        vtbi_rail_add_thermal(it, it->ts.rhs);
        vtbi_rail_add_loads(it, it->ts.rhs);
        vtbi_rail_add_corrections(it, it->ts.rhs);
    }
}

/* The supports' laws on the iterate u_new (rail_law.h): sweeps of the
 * correction forces by the stored axial responses, a full solve where
 * those do not apply, until no correction changes. */
static int settle_track_laws(vtb_integrator *it, const struct vtbi_step *st)
{
    int all = 1; /* the vehicle's pass or a full solve moved the whole rail */
    for (int pass = 1;; ++pass) {
        int r = vtbi_rail_sweep(it, all);
        all = 0;
        if (r == 0) return VTB_OK;
        if (pass >= VTBI_LAW_MAX_PASSES)
            return step_fail(it, vtb_fail(it->err, VTB_E_CONVERGENCE,
                                          "the supports' plastic iteration did not converge to "
                                          "%g m in %d passes at t = %g s",
                                          VTBI_LAW_TOLERANCE, VTBI_LAW_MAX_PASSES, st->t1));
        if (r == 2) {
            all = 1;
            track_rhs(it, 1);
            if (vtb_spd_solve(it->tp.solver, it->ts.rhs, it->ts.u_new) != VTB_OK)
                return step_fail(it, vtb_fail(it->err, VTB_E_SOLVER,
                                              "track solve failed at t = %g s", st->t1));
        }
    }
}

/* The first pass's contact loads, predicted through the rail's
 * response.  The contact force rings by ~100 N at the wheel-rail
 * resonance (~1 kHz, a few steps a period), which no extrapolation from
 * past steps follows (a linear one misses by 100 N in about two steps in
 * three, a quadratic one does worse).  The ringing is the rail's: its
 * part under the wheel is light and its motion in a step is the track
 * solve's, not the past's.  So the rail under each wheel is read from the
 * right-hand side that the solve is about to take (the extrapolated loads
 * on it), through the stored responses: the nodal rail z and the point's
 * compliance g; with the wheel at its constant-acceleration prediction
 * and the irregularity there, Hertz through g + cz gives the load the
 * wheel takes against that rail, and the rail is loaded with it instead.
 * The wheels' own motion in a step is slow (their mass is heavy), so
 * this is within ~1 N of the pass's result, and the pass's test (no
 * contact force changed by more than the tolerance) is met in one pass
 * almost always.  The creep forces keep their extrapolation (they ring
 * little).  Wheels whose window reaches a long track's ends, or beyond
 * the irregularity profile, keep theirs too. */
static void predict_contact_loads(vtb_integrator *it, double dt)
{
    const double kH = it->contact_p[VTB_CONTACT_KH];
    const double zero[VTB_CAR_WHEELS] = {0.0};
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        double D[VTB_CAR_WHEELS], g[VTB_CAR_WHEELS], P[VTB_CAR_WHEELS], dP[VTB_CAR_WHEELS];
        int ok[VTB_CAR_WHEELS];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const struct vtb_rail_point *pt = &cs->pts[k];
            double zr, gn, r, rs;
            ok[k] = vtbi_rail_point_response(it, pt, it->ts.rhs, &zr, &gn) == 0 &&
                    vtb_irregularity_at(it->tp.track, cs->rv.x_at[k], &car->vs.hint_irr[k], &r,
                                        &rs) == 0;
            D[k] = 0.0;
            g[k] = 1.0;
            if (!ok[k]) continue;
            const int iz = DOF_ZW(k);
            const double zw = car->vs.q[iz] + dt * car->vs.qd[iz] + 0.5 * dt * dt * car->vs.qdd[iz];
            /* the rail top under load P: zr + gn (P_guess - P) - cz P */
            D[k] = zr + gn * cs->rv.P_guess[k] + r - zw;
            g[k] = gn + pt->cz;
        }
        vtbi_hertz_with_compliance(kH, g, D, P);
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            dP[k] = ok[k] ? P[k] - cs->rv.P_guess[k] : 0.0;
            cs->rv.P_guess[k] += dP[k];
        }
        vtbi_add_wheel_loads(cs->pts, dP, zero, it->ts.rhs);
    }
}

/* Load the rail with the iterate's contact forces and read the rail under
 * the wheels: a full solve on the first pass (and after a base-motion
 * change), else the change of load by stored point responses. */
static int load_track(vtb_integrator *it, struct vtbi_step *st, int iter)
{
    if (!it->tp.has_track) {
        for (int c = 0; c < it->n_cars; ++c) {
            struct rail_view *rv = &it->car_steps[c].rv;
            for (int k = 0; k < VTB_CAR_WHEELS; ++k)
                rv->z[k] = rv->slope[k] = rv->cz[k] = rv->dcz[k] = 0.0;
        }
        return VTB_OK;
    }
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        /* the sets the loads u_new carries and the committed state hold
         * keep their points */
        struct vtb_rail_point *set = car->vs.pt_set[0];
        for (int j = 0; j < 3; ++j) {
            set = car->vs.pt_set[j];
            if (set != cs->pts_loaded && set != car->vs.w[0].point) break;
        }
        cs->pts = set;
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            if (vtb_fe_locate(&it->tp.fe, cs->rv.x_at[k], &cs->pts[k]) != 0)
                return vtb_fail(it->err, VTB_E_RANGE,
                                "wheel %d reached chainage %g m, the end of the long track "
                                "[0, %g] m",
                                VTB_CAR_WHEELS * c + k, cs->rv.x_at[k], it->tp.fe.length);
    }
    if (iter == 1 || it->ts.base_dirty || !vtbi_point_loads_local(it)) {
        track_rhs(it, 0);
        if (iter == 1) predict_contact_loads(it, st->dt);
        if (vtb_spd_solve(it->tp.solver, it->ts.rhs, it->ts.u_new) != VTB_OK)
            return vtb_fail(it->err, VTB_E_SOLVER, "track solve failed at t = %g s", st->t1);
        it->ts.base_dirty = 0;
    } else {
        for (int c = 0; c < it->n_cars; ++c)
            vtbi_update_track_incrementally(it, &it->car_steps[c]);
    }
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car_step *cs = &it->car_steps[c];
        cs->pts_loaded = cs->pts; /* u_new carries the loads at pts now */
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            cs->P_loaded[k] = cs->rv.P_guess[k];
            cs->F_loaded[k] = cs->F_guess[k];
        }
    }
    /* a host iterating with the track sees the laws settled every pass
     * (the vehicle does not see the rail's axial motion: without a host
     * iteration the laws settle once, after the vehicle's iteration) */
    if (it->rl.n_law > 0 && it->iteration_callback != NULL) {
        int s = settle_track_laws(it, st);
        if (s != VTB_OK) return s;
    }
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            vtbi_dot6_z2(cs->pts[k].dof, cs->pts[k].nz, cs->pts[k].dnz, it->ts.u_new,
                         &cs->rv.z[k], &cs->rv.slope[k]);
            cs->rv.cz[k] = cs->pts[k].cz;
            cs->rv.dcz[k] = cs->pts[k].dcz;
        }
    }
    st->rail_view_current = 1;
    return VTB_OK;
}

/* The rail under the accepted pass's own creep forces.  A pass is
 * accepted when the forces the vehicles computed differ from those the
 * rail was solved with by less than the tolerance.  The first pass's
 * predictor predicts the vertical loads within ~1 N, not the creep forces:
 * those the rail takes are extrapolated from past steps and miss the
 * wheels' by ~20 N on an irregular track, so the rail's longitudinal
 * motion, light and quick, would follow the extrapolation (its low-passed
 * acceleration on study 6's irregular track 2.73 m/s^2 at 100 N against
 * 2.509 converged) and its support forces would miss the creep forces.
 * So the change to the wheels' creep forces goes onto the rail where it
 * was loaded, through the stored axial responses (the creep force loads
 * only the axial DOFs, which couple with no bending DOF in the factor),
 * or a full solve where those do not reach.  The vehicles are not solved
 * again: their forces rest on the rail they were solved against. */
static int load_track_with_accepted_creep(vtb_integrator *it, struct vtbi_step *st)
{
    const int nn = it->tp.fe.n_nodes;
    /* on the ring every node's response applies (vtbi_axial_load_local) */
    int local = it->tp.green_ok;
    for (int c = 0; c < it->n_cars && local && !it->tp.fe.periodic; ++c) {
        const struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const int e = cs->pts_loaded[k].element;
            if (!vtbi_axial_load_local(it, e) || !vtbi_axial_load_local(it, e + 1 == nn ? 0 : e + 1))
                local = 0;
        }
    }
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car_step *cs = &it->car_steps[c];
        /* the car's changed loads in the wheels' order (a bogie's two
         * windows overlap: swept once, the same sums) */
        int e[VTB_CAR_WHEELS], m = 0;
        double a[VTB_CAR_WHEELS], b[VTB_CAR_WHEELS];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const struct vtb_rail_point *pt = &cs->pts_loaded[k];
            const double dF = cs->F_guess[k] - cs->F_loaded[k];
            cs->F_loaded[k] = cs->F_guess[k];
            if (!local || dF == 0.0) continue;
            e[m] = pt->element;
            a[m] = dF * pt->nx[2];
            b[m] = dF * pt->nx[5];
            ++m;
        }
        if (m > 0) vtbi_add_axial_element_loads(it, m, e, a, b, it->ts.u_new);
    }
    if (!local) {
        st->rail_view_current = 0;
        track_rhs(it, 1);
        if (vtb_spd_solve(it->tp.solver, it->ts.rhs, it->ts.u_new) != VTB_OK)
            return vtb_fail(it->err, VTB_E_SOLVER, "track solve failed at t = %g s", st->t1);
    }
    return VTB_OK;
}

/* fmax(a, b) without the call: the larger, or the one that is not NaN
 * (both NaN: NaN); a and b are not -0 (moduli). */
static inline double fmax_inline(double a, double b) { return a >= b || b != b ? a : b; }

/* The couplers' law at the cars' new iterate; returns the largest change
 * of a coupler force from the one the cars were solved with, and makes
 * the new forces the next pass's. */
static double iterate_couplers(vtb_integrator *it)
{
    double change = 0.0;
    for (int k = 0; k < it->n_couplers; ++k) {
        struct vtbi_coupler *cp = &it->couplers[k];
        const struct vtbi_car *front = &it->cars[k], *rear = &it->cars[k + 1];
        const double *dqf = it->car_steps[k].dq, *dqr = it->car_steps[k + 1].dq;
        double qf[ND], vf[ND], qr[ND], vr[ND];
        for (int i = DOF_THC; i <= DOF_XC; ++i) {
            qf[i] = front->vs.q[i] + dqf[i];
            qr[i] = rear->vs.q[i] + dqr[i];
            vf[i] = vtbi_newmark_velocity(&it->nm, dqf[i], front->vs.qd[i], front->vs.qdd[i]);
            vr[i] = vtbi_newmark_velocity(&it->nm, dqr[i], rear->vs.qd[i], rear->vs.qdd[i]);
        }
        double d = vtbi_coupler_iterate(cp, qf, vf, qr, vr);
        if (d > change) change = d;
    }
    return change;
}

/* The vehicle/track iteration: rail under the guessed loads, each car
 * against that rail and the guessed coupler forces, until every contact
 * and coupler force has settled.  A failed pass marks the integrator
 * failed; a host's iteration callback that objects (< 0) does not. */
static int step_couple(vtb_integrator *it, struct vtbi_step *st)
{
    int iter, converged = 0;
    for (iter = 1; iter <= st->max_iter; ++iter) {
        int s = load_track(it, st, iter);
        /* two cars at a time, side by side (the same as in turn) */
        for (int c = 0; c < it->n_cars && s == VTB_OK; c += 2) {
            struct vtbi_car_step *cs = &it->car_steps[c];
            const int pair = c + 1 < it->n_cars;
            if (it->n_couplers > 0) {
                vtbi_car_coupler_pull(it, c, &cs->coupler_x, &cs->coupler_th);
                if (pair) vtbi_car_coupler_pull(it, c + 1, &cs[1].coupler_x, &cs[1].coupler_th);
            }
            s = pair ? vtbi_solve_vehicle2(it, &it->cars[c], cs, &it->cars[c + 1], cs + 1,
                                           st->t1, iter > 1)
                     : vtbi_solve_vehicle(it, &it->cars[c], cs, st->t1, iter > 1);
        }
        if (s != VTB_OK) return step_fail(it, s);
        /* every contact force the rail was loaded with must have settled,
         * the creep force too (it is the longitudinal load on the rail) */
        double change = 0.0;
        for (int c = 0; c < it->n_cars; ++c) {
            const struct vtbi_car_step *cs = &it->car_steps[c];
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                double d = fmax_inline(fabs(cs->e[k].P - cs->rv.P_guess[k]),
                                       fabs(cs->e[k].F - cs->F_guess[k]));
                if (d > change) change = d;
            }
        }
        /* the next pass loads the rail with this pass's forces, at this
         * pass's wheel positions */
        for (int c = 0; c < it->n_cars; ++c) {
            const struct vtbi_car *car = &it->cars[c];
            struct vtbi_car_step *cs = &it->car_steps[c];
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                cs->rv.P_guess[k] = cs->e[k].P;
                cs->F_guess[k] = cs->e[k].F;
                cs->rv.x_at[k] = wheel_chainage(car, k, cs->dq[DOF_XW(k)]);
            }
        }
        if (it->n_couplers > 0) change = fmax(change, iterate_couplers(it));
        int host_wants_more = 0;
        if (it->iteration_callback != NULL && it->tp.has_track) {
            it->in_iteration = 1;
            int rc = it->iteration_callback(it, iter, it->iteration_user);
            it->in_iteration = 0;
            if (rc < 0)
                return vtb_fail(it->err, VTB_E_CALLBACK,
                                "iteration callback returned %d at t = %g s", rc, st->t1);
            host_wants_more = rc > 0;
        }
        /* the rigid track needs no iteration with the rail, but couplers
         * still need theirs */
        int rail_done = !it->tp.has_track && it->n_couplers == 0;
        if ((change < st->tol && !host_wants_more) || rail_done) {
            converged = 1;
            break;
        }
    }
    if (!converged)
        return step_fail(it, vtb_fail(it->err, VTB_E_CONVERGENCE,
                                      "vehicle/track iteration did not converge to %g N in %d "
                                      "iterations at t = %g s",
                                      st->tol, st->max_iter, st->t1));
    st->iter = iter > st->max_iter ? st->max_iter : iter;
    /* a host's iteration or section 11's laws and loads may move the rail
     * after the last pass read it */
    if (it->iteration_callback != NULL || it->rl.active || it->rl.n_law > 0)
        st->rail_view_current = 0;
    if (it->tp.has_track) {
        int s = load_track_with_accepted_creep(it, st);
        if (s != VTB_OK) return step_fail(it, s);
    }
    /* without a host iteration the laws settle once, here; with one they
     * settled in every pass, and again here, after the creep update
     * moved the rail */
    if (it->rl.n_law > 0) return settle_track_laws(it, st);
    return VTB_OK;
}

/* ---- phase 3: check ----------------------------------------------------- */

/* 0 if the ND entries of a, b and c are finite, else NaN: the sum of
 * their products with 0 (inf 0 and NaN 0 are NaN), two at a time. */
static double zero_unless_nonfinite(const double *a, const double *b, const double *c)
{
    int i = 0;
    double z = 0.0;
#if VTB_HAVE_PAIR
    vtb_pair zp = {0.0, 0.0};
    for (; i + 2 <= ND; i += 2)
        zp += vtb_pair_load(a + i) * 0.0 + vtb_pair_load(b + i) * 0.0 +
              vtb_pair_load(c + i) * 0.0;
    z = zp[0] + zp[1];
#endif
    for (; i < ND; ++i) z += a[i] * 0.0 + b[i] * 0.0 + c[i] * 0.0;
    return z;
}

/* vtbi_newmark_velocity and vtbi_newmark_acceleration of a car's ND DOFs,
 * two a pair (each lane the scalar expression). */
static void newmark_end_state(const struct vtbi_newmark *nm, const double *dq, const double *qd,
                              const double *qdd, double *qd_new, double *qdd_new)
{
    int i = 0;
#if VTB_HAVE_PAIR
    const vtb_pair a0 = {nm->a0, nm->a0}, a1 = {nm->a1, nm->a1}, a2 = {nm->a2, nm->a2},
                   a3 = {nm->a3, nm->a3}, a4 = {nm->a4, nm->a4}, a5 = {nm->a5, nm->a5};
    for (; i + 2 <= ND; i += 2) {
        const vtb_pair d = vtb_pair_load(dq + i), v = vtb_pair_load(qd + i),
                       a = vtb_pair_load(qdd + i);
        vtb_pair_store(qdd_new + i, a0 * d - a2 * v - a3 * a);
        vtb_pair_store(qd_new + i, a1 * d - a4 * v - a5 * a);
    }
#endif
    for (; i < ND; ++i) {
        qdd_new[i] = vtbi_newmark_acceleration(nm, dq[i], qd[i], qdd[i]);
        qd_new[i] = vtbi_newmark_velocity(nm, dq[i], qd[i], qdd[i]);
    }
}

/* The new vehicle velocities and accelerations, the torques that act, and
 * a finite check before anything is overwritten. */
static int step_check(vtb_integrator *it, struct vtbi_step *st)
{
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        const double Rw = car->vp.veh[VTB_VEHICLE_RW];
        newmark_end_state(&it->nm, cs->dq, car->vs.qd, car->vs.qdd, cs->qd_new, cs->qdd_new);
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            cs->tau_new[k] = cs->torque[k];
            if (cs->locked[k]) {
                cs->qd_new[DOF_PHI(k)] = 0.0;
                cs->qdd_new[DOF_PHI(k)] = 0.0;    /* a locked wheel does not accelerate */
                cs->tau_new[k] = Rw * cs->e[k].F; /* the brake holds what the creep applies */
            }
            if (cs->locked[k] == WHEEL_HELD) { /* standing: the wheel does not move */
                cs->qd_new[DOF_XW(k)] = 0.0;
                cs->qdd_new[DOF_XW(k)] = 0.0;
            }
        }
        if (!vtb_finite(zero_unless_nonfinite(cs->dq, cs->qd_new, cs->qdd_new)))
            return step_fail(it, vtb_fail(it->err, VTB_E_NUMERIC,
                                          "non-finite vehicle state at t = %g s", st->t1));
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            if (!vtb_finite(cs->e[k].P) || !vtb_finite(cs->e[k].F))
                return step_fail(it, vtb_fail(it->err, VTB_E_NUMERIC,
                                              "non-finite contact force at t = %g s", st->t1));
    }
    for (int k = 0; k < it->n_couplers; ++k)
        if (!vtb_finite(it->couplers[k].force_new))
            return step_fail(it, vtb_fail(it->err, VTB_E_NUMERIC,
                                          "non-finite coupler force at t = %g s", st->t1));
    return VTB_OK;
}

/* ---- phase 4: account -------------------------------------------------- */

/* vtbi_accumulate_vehicle_energy (integrator_energy.c) and
 * vtbi_brake_commit (integrator_brake.c), called from vtbi_step_once. */

/* ---- phase 5: commit the track ------------------------------------------ */

/* Sum of n[a] (un - u)[dof[a]] for a rail point's axial weights nx:
 * vtbi_dot6_x of the step's increment, read before u is overwritten. */
static double dot6_x_increment(const int dof[6], const double n[6], const double *un,
                               const double *u)
{
    double s = 0.0;
    if (dof[2] >= 0) s += n[2] * (un[dof[2]] - u[dof[2]]);
    if (dof[5] >= 0) s += n[5] * (un[dof[5]] - u[dof[5]]);
    return s;
}

/* Newmark update of the rail.  Its damping work is summed in the same
 * sweep over the DOFs (a second sweep would cost as much as the update
 * itself); the increment and mean velocity are kept as vectors only where
 * mass- or stiffness-proportional damping or base motion wants them after
 * it; the creep work on the rail reads the increment at the wheels first.
 * Without Rayleigh damping the sweep is vtbi_track_update's, which also
 * prepares the next step's history. */
static void step_commit_track(vtb_integrator *it)
{
    if (!it->tp.has_track) return;
    /* section 11's works and memory, before u moves on */
    if (it->rl.active) vtbi_rail_commit(it);
    const int n = it->tp.fe.n_dof;
    const struct vtbi_newmark nm = it->nm;
    double *restrict u = it->ts.u, *restrict ud = it->ts.ud, *restrict udd = it->ts.udd;
    const double *restrict un = it->ts.u_new, *restrict c_sup = it->tp.fe.support_damping;
    double *restrict du = it->ts.work1, *restrict vb = it->ts.work2;
    /* the creep work on the rail, at the wheels' DOFs before u moves on
     * (summed in a local: the same additions in the same order) */
    const int bending = it->tp.fe.element_bending;
    double creep_on_rail = it->en.creep_on_rail;
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        const struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const struct vtb_rail_point *op = car->vs.w[k].point, *np = &cs->pts[k];
            double old_x = dot6_x_increment(op->dof, op->nx, un, u);
            double new_x = dot6_x_increment(np->dof, np->nx, un, u);
            creep_on_rail += 0.5 * (car->vs.w[k].F * old_x + cs->e[k].F * new_x);
            /* and on the loaded element's own stretching, which stores it
             * (1/2 cx F^2, in the elastic energy) */
            if (bending)
                creep_on_rail += 0.5 * (np->cx * cs->e[k].F * cs->e[k].F -
                                        op->cx * car->vs.w[k].F * car->vs.w[k].F);
        }
    }
    it->en.creep_on_rail = creep_on_rail;
    const double ar = it->tp.track->p[VTB_TRACK_AR], br = it->tp.track->p[VTB_TRACK_BR];
    const int base = it->ts.base_active || it->ts.base_active_old;
    const int rayleigh = ar != 0.0 || br != 0.0;
    /* the base work: both base-force vectors are zero outside the union of
     * their spans, so only the span's increments count.  Without Rayleigh
     * damping they are taken here, before the sweep moves u on, and the
     * sweep keeps its fast form over the whole track: the step costs what
     * the host moves, not the track's length (issue 28). */
    double wb = 0.0;
    int blo = 0, bhi = -1;
    vtbi_interface_work_begin(it); /* nothing to do if no support ever moved */
    if (base) {
        blo = it->ts.base_lo < it->ts.base_lo_old ? it->ts.base_lo : it->ts.base_lo_old;
        bhi = it->ts.base_hi > it->ts.base_hi_old ? it->ts.base_hi : it->ts.base_hi_old;
        if (!rayleigh)
            for (int i = blo; i <= bhi; ++i)
                wb += (un[i] - u[i]) * 0.5 * (it->ts.base_force_old[i] + it->ts.base_force[i]);
    }
    double damp = 0.0;
    if (rayleigh) {
        /* the increment and the mean velocity are wanted after the sweep */
        for (int i = 0; i < n; ++i) {
            double d = un[i] - u[i];
            double v_new = vtbi_newmark_velocity(&nm, d, ud[i], udd[i]);
            udd[i] = vtbi_newmark_acceleration(&nm, d, ud[i], udd[i]);
            du[i] = d;
            vb[i] = 0.5 * (ud[i] + v_new);
            damp += c_sup[i] * d * vb[i];
            u[i] = un[i];
            ud[i] = v_new;
        }
        it->ts.hist_ready = it->ts.rhs_is_hist = 0;
    } else {
        damp = vtbi_track_update(it); /* with the next step's history */
    }
    if (ar != 0.0) damp += ar * vtb_fe_quadratic(&it->tp.fe, it->tp.fe.m, du, vb);
    if (br != 0.0) damp += br * vtb_fe_quadratic(&it->tp.fe, it->tp.fe.k, du, vb);
    it->en.track_damping += damp;
    if (base) {
        if (rayleigh)
            for (int i = blo; i <= bhi; ++i)
                wb += du[i] * 0.5 * (it->ts.base_force_old[i] + it->ts.base_force[i]);
        it->en.base += wb;
        if (blo <= bhi)
            memcpy(it->ts.base_force_old + blo, it->ts.base_force + blo,
                   (size_t)(bhi - blo + 1) * sizeof(double));
        it->ts.base_lo_old = it->ts.base_lo;
        it->ts.base_hi_old = it->ts.base_hi;
        it->ts.base_active_old = it->ts.base_active;
    }
    vtbi_interface_work_end(it);
}

/* ---- phase 6: commit the wheels ----------------------------------------- */

/* Lock and release events, the wheel records and their summaries. */
static void step_commit_wheels(vtb_integrator *it, const struct vtbi_step *st)
{
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        const struct vtbi_car_step *cs = &it->car_steps[c];
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            struct wheel_state *w = &car->vs.w[k];
            struct wheel_summary *ws = &car->vs.ws[k];
            const struct wheel_eval *e = &cs->e[k];
            const int locked = cs->locked[k] != 0;
            /* a lock counts while the car moves (VTBI_LOCK_COUNT_SPEED) */
            const int moving = fabs(cs->qd_new[DOF_XC]) > VTBI_LOCK_COUNT_SPEED;
            if (locked && !w->locked && moving) {
                ws->lock_counted = 1;
                if (ws->lock_events++ == 0) ws->first_lock_time = st->t1;
            }
            if (!locked && w->locked && ws->lock_counted) ws->release_events++;
            if (!locked) ws->lock_counted = 0;
            car->vs.P_prev[k] = w->P;
            car->vs.F_prev[k] = w->F;
            w->P = e->P;
            w->F = e->F;
            w->y = e->y;
            w->creepage = e->creepage;
            w->slip = e->slip;
            w->mu = e->mu;
            w->torque = cs->tau_new[k];
            w->locked = locked;
            if (cs->locked[k] == WHEEL_HELD) w->at_rest = 1; /* VTB_OPT_STAND_HOLD_AT_REST */
            w->irregularity = e->r;
            w->irregularity_slope = e->r_slope;
            if (it->tp.has_track) {
                /* the rail under the wheel: nodal interpolation and the
                 * loaded element's own bending (0 when off); the slope is
                 * the bent rail's at the load point, half of d(cz P)/dx */
                const struct vtb_rail_point *pt = &cs->pts[k];
                w->point = pt; /* the next step's locate keeps this set */
                double z = cs->rv.z[k], slope = cs->rv.slope[k];
                if (!st->rail_view_current)
                    vtbi_dot6_z2(pt->dof, pt->nz, pt->dnz, it->ts.u, &z, &slope);
                w->rail_z = z - pt->cz * e->P;
                w->rail_x = vtbi_dot6_x(pt->dof, pt->nx, it->ts.u) + pt->cx * e->F;
                w->rail_slope = slope - 0.5 * pt->dcz * e->P;
            }
            if (locked && moving) ws->locked_time += st->dt;
            if (w->creepage > ws->max_creepage) ws->max_creepage = w->creepage;
            if (w->P > ws->max_P) ws->max_P = w->P;
            if (fabs(w->F) > ws->max_F) ws->max_F = fabs(w->F);
        }
    }
}

/* ---- phase 7: commit the vehicles and couplers -------------------------- */

static void step_commit_vehicles(vtb_integrator *it, const struct vtbi_step *st)
{
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        const struct vtbi_car_step *cs = &it->car_steps[c];
        int i = 0;
#if VTB_HAVE_PAIR
        for (; i + 2 <= ND; i += 2)
            vtb_pair_store(car->vs.q + i, vtb_pair_load(car->vs.q + i) + vtb_pair_load(cs->dq + i));
#endif
        for (; i < ND; ++i) car->vs.q[i] += cs->dq[i];
        memcpy(car->vs.qd, cs->qd_new, sizeof car->vs.qd);
        memcpy(car->vs.qdd, cs->qdd_new, sizeof car->vs.qdd);
        car->resistance = cs->resistance;
        if (-car->vs.qdd[DOF_XC] > car->max_deceleration)
            car->max_deceleration = -car->vs.qdd[DOF_XC];
    }
    for (int k = 0; k < it->n_couplers; ++k) vtbi_coupler_commit(&it->couplers[k]);
    it->run.t = st->t1;
    it->run.steps++;
    it->run.last_iterations = st->iter;
    it->run.total_iterations += st->iter;
}

/* ---- phase 8: detect brake application and stop ------------------------- */

/* The train has stopped when every car body is below the stop speed; its
 * braking distance and time are the leading car's. */
static void step_detect_brake_and_stop(vtb_integrator *it)
{
    struct vtbi_run *run = &it->run;
    const struct vtbi_car *lead = &it->cars[0];
    if (it->n_cars == 0) return; /* a track without a vehicle never stops */
    if (!run->braking && run->t >= it->opt[VTB_OPT_BRAKE_TIME])
        vtbi_apply_train_brake(it, lead->vs.qd[DOF_XC], run->t);
    if (!run->braking) return;
    const double stand_time = it->opt[VTB_OPT_STAND_TIME];
    if (!run->standing) {
        for (int c = 0; c < it->n_cars; ++c)
            if (!(it->cars[c].vs.qd[DOF_XC] < it->opt[VTB_OPT_STOP_SPEED])) return;
        run->braking_distance = lead->vs.q[DOF_XC] - run->x_brake;
        run->braking_time = run->t - run->t_brake_actual;
        if (stand_time > 0.0) { /* it stands from here on (VTB_OPT_STAND_TIME) */
            run->standing = 1;
            run->stand_start = run->t;
            return;
        }
        run->stopped = 1;
        return;
    }
    /* half a step of slack: t is a sum of steps */
    if (run->t - run->stand_start >= stand_time - 0.5 * it->opt[VTB_OPT_DT]) run->stopped = 1;
}

/* One time step.  Errors of the phases that run before anything is
 * overwritten leave the last good step readable; those that mark the
 * integrator failed do so in the phase (step_fail). */
int vtbi_step_once(vtb_integrator *it)
{
    struct vtbi_step st;
    int s = step_begin(it, &st);
    if (s == VTB_OK) s = step_couple(it, &st);
    if (s == VTB_OK) s = step_check(it, &st);
    if (s != VTB_OK) return s;
    /* phase 4: account */
    vtbi_accumulate_vehicle_energy(it, &st);
    vtbi_brake_commit(it, &st); /* brake records and heat (integrator_brake.c) */
    step_commit_track(it);
    vtbi_rail_envelope_update(it);
    step_commit_wheels(it, &st);
    step_commit_vehicles(it, &st);
    step_detect_brake_and_stop(it);
    return VTB_OK;
}
