/*
 * Private to the integrator's translation units: the integrator struct,
 * grouped by role, its sizes, and the small helpers the rooms share.
 *
 * Where each job lives (docs/MODEL.md sections 5 and 6 for the method),
 * top to bottom; each file calls only files below it (README.md, "Source
 * layout"; scripts/check-layers.sh checks it):
 *   integrator.c           lifecycle (create, free, reset), the brake torque
 *                          and callback setters, the stepping entry points
 *   integrator_init.c      composition checks, vehicle condensation, track
 *                          factoring, static equilibrium, initial state;
 *                          release of what it prepared
 *   integrator_step.c      one time step as a list of numbered phases
 *   integrator_query.c     getters of state and summaries
 *   integrator_brake.c     the brake keys and getters, and the hooks that
 *                          call the controllers (control/brake.h)
 *   integrator_energy.c    the energy account
 *   integrator_supports.c  support forces out, base motion in (bridges)
 *   integrator_wheels.c    the wheel solve: Hertz through the rail's
 *                          compliance, Newton, lock and release
 *   integrator_response.c  point compliance and stored point responses of
 *                          the track, the incremental rail update, the
 *                          wheel loads on the rail
 *   integrator_options.c   the option table, set/get/bounds
 *   integrator_common.c    what the rooms share: body chainage, grade
 *                          forces, the train's brake application, the
 *                          prepared check
 * The models below them: the coupler's law and state in models/coupler.c,
 * the contact laws in models/contact.c, the rail in models/rail_fe.c.
 */
#ifndef VTB_INTEGRATOR_IMPL_H
#define VTB_INTEGRATOR_IMPL_H

#include <stdint.h>

#include "brake.h"
#include "contact.h"
#include "coupler.h"
#include "dense.h"
#include "internal.h"
#include "keys.h"
#include "rail_law.h"
#include "sparse_solver.h"
#include "rail_fe.h"
#include "vehicle.h"

/* DOF counts of one vehicle: the 9 body DOFs (car body, two bogies; z,
 * theta, x each) come first, then 3 per wheel (z, phi, x). */
#define VTB_CAR_WHEELS VTB_NUM_WHEELS
#define NB 9                    /* body DOFs: 0..8 */
#define NW (3 * VTB_CAR_WHEELS) /* wheel DOFs: 9..20 */
#define ND VTB_NUM_DOF
#define VTBI_BODIES (ND / 3) /* car body, two bogies, the wheels: z, rotation, x each */
#define G_ACC 9.81

/* Iteration limits of the wheel solve. */
#define NEWTON_MAX 40          /* Newton iterations for one lock pattern */
#define NEWTON_ACCEPT 1e-10    /* m (spin as Rw phi): correction that ends Newton */
#define NEWTON_HALVINGS 40     /* backtracking halvings of one Newton step */
#define LOCK_PASSES 5          /* re-solves as wheels lock or release in a step */
#define HERTZ_NEWTON_MAX 60    /* Newton iterations of Hertz through the compliance */
/* Hertz through the compliance stops when its step is below this share of
 * the approach D (round-off), and a step past y = 0 lands on y = HERTZ_Y_MIN
 * (m) instead: the iteration takes a square root of y. */
#define HERTZ_STEP_REL 1e-15
#define HERTZ_Y_MIN 1e-300
/* Armijo's sufficient decrease of the backtracking: a trial step lambda is
 * taken once the residual norm is below (1 - ARMIJO_C lambda) times the
 * last. */
#define ARMIJO_C 1e-4

#define RING_INFLUENCE_LENGTH 20.0 /* m each side of the vehicle */
/* Half-widths, in support spans, of the stored response of the effective
 * track matrix to a point load (times the elements per span in nodes).
 * The response decays by ~1e-16 over 15 spans vertically and 30 axially
 * (measured for the default rail at dt 2e-4, and faster for stiffer
 * supports or smaller steps; a finer mesh does not change the physical
 * decay length), so beyond these windows it is below round-off. */
#define GREEN_WV 20
#define GREEN_WX 40
/* The contact-force predictor reads the rail under a wheel from the
 * track's right-hand side through the stored responses out to where
 * every response falls below this share of the loaded node's own (the
 * predictor's window, green_wp; 9 spans for the default rail): a
 * prediction needs to be good to well below the iteration's tolerance,
 * not to round-off. */
#define GREEN_PREDICT_REL 1e-9

enum { OPT_COUNT = 13 };

/* Newmark-beta constants of the incremental form (dt, beta, gamma). */
struct vtbi_newmark {
    double a0, a1, a2, a3, a4, a5;
};

/* Velocity and acceleration at the end of a step from the displacement
 * increment d and the velocity v and acceleration a at its start. */
static inline double vtbi_newmark_velocity(const struct vtbi_newmark *nm, double d, double v,
                                           double a)
{
    return nm->a1 * d - nm->a4 * v - nm->a5 * a;
}

static inline double vtbi_newmark_acceleration(const struct vtbi_newmark *nm, double d,
                                               double v, double a)
{
    return nm->a0 * d - nm->a2 * v - nm->a3 * a;
}

struct wheel_state {
    double P, F;         /* contact forces, N */
    double creepage, slip, mu;
    double torque;       /* brake torque acting (holding torque when locked) */
    double y;            /* Hertz compression, m */
    double rail_z, rail_x, rail_slope, irregularity, irregularity_slope;
    int locked;
    /* VTB_OPT_STAND_HOLD_AT_REST: the wheel has come to rest while the
     * train stands and is held from then on */
    int at_rest;
    /* the rail point under the wheel: in its car's pt_set (set by init,
     * then by each step's commit, which points it at the step's set) */
    const struct vtb_rail_point *point;
};

struct wheel_summary {
    double locked_time, max_creepage, max_P, max_F, frictional_work, first_lock_time;
    int lock_events, release_events;
    int lock_counted; /* the wheel's present lock began above VTBI_LOCK_COUNT_SPEED */
};

/* The car body speed above which a wheel's lock counts (lock events, locked
 * time, first lock time, release events), m/s: 5 km/h.  Below it a held
 * wheel is the wheel coming to rest with its car at the stop, not a slide
 * (a wheel slide protection is switched off there too: EN 15595's 5 km/h,
 * VTB_BRAKE_WSP_MIN_SPEED's default); the locked flag itself does not
 * change. */
#define VTBI_LOCK_COUNT_SPEED (5.0 / 3.6)

/* The wheel DOFs (0..11) that are not spins: each wheel's vertical and
 * longitudinal (S_split's block). */
static const int vtbi_zx_dof[8] = {0, 2, 3, 5, 6, 8, 9, 11};

/* What stays constant for a vehicle during a run. */
struct vtbi_vehicle_plan {
    double veh[VTB_VEHICLE_NKEYS]; /* copy of the vehicle's parameters */
    double M[ND * ND], C[ND * ND], K[ND * ND], Keff[ND * ND];
    struct vtb_sparse21 K_sparse, C_sparse; /* nonzeros of K and C */
    /* K and C side by side where they have the same nonzeros (KC_grouped),
     * for the history's two products in one pass, and C alone (C_grouped)
     * for the damping work, their rows grouped by length
     * (vtb_sparse21_group) */
    struct vtb_sparse21_grouped KC_group, C_group;
    int KC_grouped, C_grouped;
    double mass_diag[ND];
    double Lbb[NB * NB]; /* Cholesky factor of Keff body block */
    double Kbw[NB * NW]; /* Keff body-wheel block */
    /* its nonzeros row by row (row i: Kbw_row[i] .. Kbw_row[i + 1] - 1),
     * for the back-substitution */
    int Kbw_row[NB + 1];
    unsigned char Kbw_col[NB * NW];
    double Kbw_val[NB * NW];
    double S[NW * NW];   /* condensed wheel matrix */
    double St[NW * NW];  /* S transposed, for the residual's product (vtb_matvec_t) */
    int S_spin;          /* S has the spin structure (vtb_lu_spin_structure) */
    /* S's spin rows and columns are 0 off the diagonal (S_split): S dq is
     * the block of the other 8 rows and columns (Szx_t, transposed, in
     * the order of zx_dof) and the spin diagonal (S_spin_diag) */
    int S_split;
    double Szx_t[8 * 8];
    double S_spin_diag[VTB_CAR_WHEELS];
    double R[NW * NB];   /* Keff_wb Keff_bb^-1 */
    double Rt[NB * NW];  /* R transposed, for the history's wheel part */
    double wheel_offset[VTB_CAR_WHEELS];
};

/* A vehicle's state, its per-wheel records and its step scratch. */
struct vtbi_vehicle_state {
    double q[ND], qd[ND], qdd[ND];
    struct wheel_state w[VTB_CAR_WHEELS];
    double P_prev[VTB_CAR_WHEELS], F_prev[VTB_CAR_WHEELS]; /* contact forces one step back */
    struct wheel_summary ws[VTB_CAR_WHEELS];
    size_t hint_irr[VTB_CAR_WHEELS], hint_grad[ND]; /* profile segment caches */
    /* the gradient segment each body (car body, bogies, wheels: its x DOF
     * 3 b + 2) was last found on, [grade_lo, grade_hi), and its gradient
     * (vtbi_grade_forces_x); (0, 0), empty, at the start */
    double grade_lo[VTBI_BODIES], grade_hi[VTBI_BODIES], grade_permille[VTBI_BODIES];
    /* three sets of rail points under the wheels: the committed state's
     * (w[k].point), and the two a step's passes locate into in turn, the
     * last pass's and the one before it (vtbi_car_step pts, pts_loaded) */
    struct vtb_rail_point pt_set[3][VTB_CAR_WHEELS];
    /* step scratch: the Newmark history force and its condensed wheel part */
    double H[ND];
    double gw[NW];
};

/* What stays constant for the track during a run. */
struct vtbi_track_plan {
    vtb_track *track; /* copy of the track */
    int has_track;    /* 0: rigid ground */
    struct vtb_fe fe;
    vtb_spd *solver;
    double gz, gx; /* point compliance of the effective track matrix */
    /* Response of the effective track matrix to a unit load on the z (0)
     * or rotation (1) DOF of a node, at the z and rotation DOFs of the
     * nodes around it, and to a unit axial load at the axial DOFs: the
     * track repeats every support span, so one reference node for each
     * place of a node in its span (its phase, node % per_span) serves
     * every node far from the ends of a long track (all of the ring).
     * green_zt[((phase * 2 + d) * (2 wv + 1) + o) * 2 + (0 z, 1 rotation)],
     * green_x[phase * (2 wx + 1) + o], o the node offset + w (and after
 * those rows the same padded with zeros, integrator_response.c's
 * axial_padded). */
    int green_ok;
    int green_wv, green_wx; /* half-widths in nodes */
    int green_wp;           /* the contact-force predictor's (GREEN_PREDICT_REL) */
    double *green_zt;
    double *green_x;
    int *dof_node, *dof_type;
    int n_support;
    int *support_node; /* node of each support */
    int n_monitor;
    struct vtb_rail_point *monitor_point;
    double *monitor_position;
};

/* The track's state, the base motion and the step's track vectors. */
struct vtbi_track_state {
    double *u, *ud, *udd;
    /* scratch of a step: history right-hand side, right-hand side, the
     * iterate's rail solution, two work vectors */
    double *rhs_hist, *rhs, *u_new, *work1, *work2;
    /* rhs_hist is the history of the present u, ud, udd (the last step's
     * update computed it, track_newmark.c), and rhs holds it too; cleared
     * by whatever else writes the state */
    int hist_ready, rhs_is_hist;
    /* prescribed base motion as right-hand-side forces k b + c db per
     * free DOF (z and x rows), now and at the last step */
    double *base_force, *base_force_old;
    int base_active, base_active_old;
    int base_dirty; /* base motion changed since the last full track solve */
    /* DOFs lo..hi outside which base_force (and base_force_old) is zero,
     * so that a host moving a few supports of a long track costs the step
     * O(those supports), not O(track); empty: lo > hi */
    int base_lo, base_hi, base_lo_old, base_hi_old;
    /* the interface work (VTB_Q_ENERGY_INTERFACE_WORK): per support its
     * base displacement set for the coming step and the last step's
     * (z, x, z_old, x_old: base_disp, 4 a support) and the forces it passes
     * to its base at a step's start (z up, x forward: pad_force, 2 a
     * support: a step's end force is the next step's start force);
     * supports sup_lo..sup_hi are those that ever moved, the only ones a
     * step visits (empty: sup_lo > sup_hi), fresh_lo..fresh_hi those
     * added since the last step, whose start force is still to be read */
    double *base_disp, *pad_force;
    int sup_lo, sup_hi, fresh_lo, fresh_hi;
};

/* Base motion of the supports given before init, z, zd, x, xd of each
 * support: kept like an option (reset keeps it) until init puts the rail
 * on it (integrator_supports.c). */
struct vtbi_base_start {
    double *zx; /* 4 per support, allocated at the first such call */
    int n;      /* supports */
    int active;
};

/* One car of the train: its vehicle, its state, its brakes and where it
 * sits in the train. */
struct vtbi_car {
    struct vtbi_vehicle_plan vp;
    struct vtbi_vehicle_state vs;
    double target_torque[VTB_CAR_WHEELS];
    double brake_delay; /* s after VTB_OPT_BRAKE_TIME */
    double body_offset; /* body centre's chainage relative to car 1's, m (<= 0) */
    double x0;          /* start chainage of the body centre, m */
    double x_brake;     /* body DOF x at the train's brake application */
    double max_deceleration; /* of the car body, m/s^2 */
    /* running resistance (since 1.3): the force the last step used on the
     * car body, N, positive against forward motion, and its work, J */
    double resistance, resistance_work;
    int index;                       /* 0 for the leading car */
    int coupler_front, coupler_rear; /* indices, or -1 at the train's ends */
    struct vtbi_brake_car brake; /* speed holding, WSP, discs (brake.h) */
};

/* Where the run is: time, counters, brake application and stop. */
struct vtbi_run {
    double t;
    int64_t steps;
    int last_iterations;
    double total_iterations;
    int braking; /* brake applied: t >= brake time */
    double x_brake, v_brake, t_brake_actual;
    double braking_distance, braking_time;
    int stopped;
    /* VTB_OPT_STAND_TIME: the train stands (every wheel held) from
     * stand_start until it counts as stopped */
    int standing;
    double stand_start;
};

/* Work done and dissipated since the start, J (docs/MODEL.md section 7). */
struct vtbi_energy {
    double brake, suspension_damping, track_damping, creep, creep_on_rail, profile, base;
    double plastic, rail_load; /* section 11: supports' plastic work, rail loads' work */
    double resistance;         /* work against the running resistance (since 1.3) */
    double interface; /* the supports' work on the host's structure (not in the account) */
    double initial_total;   /* kinetic + potential + elastic at the start */
    double initial_kinetic;
};

struct vtb_integrator {
    /* components and controls */
    int law;
    double contact_p[VTB_CONTACT_NKEYS]; /* copy of the contact's parameters */
    double opt[OPT_COUNT];
    vtb_step_callback callback;
    void *callback_user;
    int in_callback;
    vtb_iteration_callback iteration_callback;
    void *iteration_user;
    int in_iteration;

    int prepared, failed;
    /* err points at err_buf: getters of a const handle report through it */
    char *err;
    char err_buf[VTB_ERRMSG_SIZE];
    char fail_msg[VTB_ERRMSG_SIZE];

    struct vtbi_newmark nm;
    int n_cars, n_couplers;
    struct vtbi_car *cars;         /* front to rear */
    struct vtbi_coupler *couplers; /* n_cars - 1 */
    struct vtbi_car_step *car_steps; /* step scratch, one per car */
    struct vtbi_track_plan tp;
    struct vtbi_track_state ts;
    struct vtbi_base_start bs;
    struct vtbi_run run;
    struct vtbi_energy en;
    struct vtbi_brake_params bp; /* brake control and heat (brake.h) */
    /* section 11 (rail_law.h): the rail loads (kept like options), and
     * the laws' state of a prepared run */
    struct vtbi_rail_load *loads;
    int n_loads, cap_loads;
    struct vtbi_rail rl;
};

/* ---- small inline helpers ---------------------------------------------- */

/* Sum of n[a] v[dof[a]] over a rail point's element DOFs (fixed ones < 0). */
static inline double vtbi_dot6(const int dof[6], const double n[6], const double *v)
{
    double s = 0.0;
    for (int a = 0; a < 6; ++a)
        if (dof[a] >= 0) s += n[a] * v[dof[a]];
    return s;
}

/* vtbi_dot6 of a rail point's vertical weights nz or dnz, which are 0 on
 * the axial DOFs 2 and 5 (vtb_fe_locate), and of its axial weights nx, 0
 * but on 2 and 5.  The same sums without the zero terms: those add +-0 to
 * a sum that starts at +0 and so is never -0, which leaves it as it is
 * (for finite v). */
static inline double vtbi_dot6_z(const int dof[6], const double n[6], const double *v)
{
    double s = 0.0;
    if (dof[0] >= 0) s += n[0] * v[dof[0]];
    if (dof[1] >= 0) s += n[1] * v[dof[1]];
    if (dof[3] >= 0) s += n[3] * v[dof[3]];
    if (dof[4] >= 0) s += n[4] * v[dof[4]];
    return s;
}

static inline double vtbi_dot6_x(const int dof[6], const double n[6], const double *v)
{
    double s = 0.0;
    if (dof[2] >= 0) s += n[2] * v[dof[2]];
    if (dof[5] >= 0) s += n[5] * v[dof[5]];
    return s;
}

/* vtbi_dot6_z of a rail point's two vertical weights nz and dnz in one
 * sweep: *z = vtbi_dot6_z(dof, nz, v), *slope = vtbi_dot6_z(dof, dnz, v),
 * the same sums. */
static inline void vtbi_dot6_z2(const int dof[6], const double nz[6], const double dnz[6],
                                const double *v, double *z, double *slope)
{
    double s = 0.0, t = 0.0;
#define VTBI_DOT6_Z2_TERM(a)                                                                       \
    if (dof[a] >= 0) {                                                                             \
        const double w = v[dof[a]];                                                                \
        s += nz[a] * w;                                                                            \
        t += dnz[a] * w;                                                                           \
    }
    VTBI_DOT6_Z2_TERM(0)
    VTBI_DOT6_Z2_TERM(1)
    VTBI_DOT6_Z2_TERM(3)
    VTBI_DOT6_Z2_TERM(4)
#undef VTBI_DOT6_Z2_TERM
    *z = s;
    *slope = t;
}

/* Brake ramp of a car at time t: 0 before its brake time (the train's
 * plus the car's delay), then linear to 1 over the rise time. */
static inline double vtbi_ramp(const vtb_integrator *it, const struct vtbi_car *car, double t)
{
    double tb = it->opt[VTB_OPT_BRAKE_TIME] + car->brake_delay,
           rise = it->opt[VTB_OPT_BRAKE_RISE];
    if (t < tb) return 0.0;
    if (rise <= 0.0 || t >= tb + rise) return 1.0;
    return (t - tb) / rise;
}

/* rigid contact: prescribed wheel acceleration at time t (<= 0) */
static inline double vtbi_rigid_acceleration(const vtb_integrator *it,
                                             const struct vtbi_car *car, double t)
{
    return -it->contact_p[VTB_CONTACT_RIGID_DECEL] * vtbi_ramp(it, car, t);
}

/* The couplers' pull (their forces `guess`) on car c's body: x and pitch. */
static inline void vtbi_car_coupler_pull(const vtb_integrator *it, int c, double *fx,
                                         double *fth)
{
    const struct vtbi_car *car = &it->cars[c];
    vtbi_coupler_pull(car->coupler_front >= 0 ? &it->couplers[car->coupler_front] : NULL,
                      car->coupler_rear >= 0 ? &it->couplers[car->coupler_rear] : NULL, fx, fth);
}

/* ---- shared by the rooms (integrator_common.c) ---- */
/* Chainage of a body's or wheel's longitudinal DOF. */
VTB_HIDDEN double vtbi_body_chainage(const struct vtbi_car *car, int dof);
/* Grade forces on the longitudinal DOFs at the current positions. */
VTB_HIDDEN void vtbi_grade_forces(const vtb_integrator *it, struct vtbi_car *car, double *f);
/* The same forces on the longitudinal DOFs only: fx[b] on DOF 3 b + 2
 * (vtbi_grade_forces' f[3 b + 2], bit for bit; the others are 0). */
VTB_HIDDEN void vtbi_grade_forces_x(const vtb_integrator *it, struct vtbi_car *car, double *fx);
/* The running resistance on a car body moving at v (docs/resistance.md):
 * half the car's Davis law with the tunnel factor and, for the leading
 * car, the lead term; positive against forward motion, 0 at rest, and at
 * most what stops the car body within a step of dt. */
VTB_HIDDEN double vtbi_running_resistance(const vtb_integrator *it, const struct vtbi_car *car,
                                          double v, double dt);
/* The train's brake application: distances count from here. */
VTB_HIDDEN void vtbi_apply_train_brake(vtb_integrator *it, double v, double t);
/* VTB_OK, or VTB_E_STATE with a message if init has not run. */
VTB_HIDDEN int vtbi_check_prepared(const vtb_integrator *it);

/* ---- options (integrator_options.c) ---- */
VTB_HIDDEN void vtbi_default_options(double *opt);

/* ---- init (integrator_init.c) ---- */
/* Effective track matrix K + a0 M + a1 (Cs + ar M + br K), or K alone,
 * factored. */
VTB_HIDDEN int vtbi_factor_track(vtb_integrator *it, int effective, vtb_spd **out);
/* Free everything init allocated and return to the unprepared state. */
VTB_HIDDEN void vtbi_release_prepared(vtb_integrator *it);

/* ---- supports (integrator_supports.c) ---- */
/* The base motion given before init into the track's base-force vectors
 * (after prepare_track), and its static part k b into a right-hand side. */
VTB_HIDDEN void vtbi_apply_start_base_motion(vtb_integrator *it);
VTB_HIDDEN void vtbi_add_start_base_statics(const vtb_integrator *it, double *rhs);
/* The interface work of a step, in its energy phase: begin while the rail
 * and the base forces are the last step's (the supports' forces at the
 * step's start), end once both are this step's (it adds the step's work
 * and makes this step's base displacement the last). */
VTB_HIDDEN void vtbi_interface_work_begin(vtb_integrator *it);
VTB_HIDDEN void vtbi_interface_work_end(vtb_integrator *it);

/* ---- point responses (integrator_response.c) ---- */
/* Put the loads of a car's wheels (P down, F forward on the rail) into f. */
VTB_HIDDEN void vtbi_add_wheel_loads(const struct vtb_rail_point *pt, const double *P,
                                     const double *F, double *f);
VTB_HIDDEN int vtbi_prepare_point_responses(vtb_integrator *it);
/* The nodal rail at point pt under the loads f, read through the stored
 * responses in the predictor's window (green_wp): *z = nz . K_eff^-1 f,
 * and the point's own compliance *g = nz' K_eff^-1 nz.  Returns 0, or -1
 * where no responses are stored or the window reaches a long track's
 * ends. */
VTB_HIDDEN int vtbi_rail_point_response(const vtb_integrator *it, const struct vtb_rail_point *pt,
                                        const double *f, double *z, double *g);
/* Whether every wheel load, as carried and as wanted now, can be moved
 * by the stored point responses. */
VTB_HIDDEN int vtbi_point_loads_local(const vtb_integrator *it);
/* Whether a unit axial load at node `node` can be added by its stored
 * response, and adding value times it to u. */
VTB_HIDDEN int vtbi_axial_load_local(const vtb_integrator *it, int node);
VTB_HIDDEN void vtbi_add_axial_load(vtb_integrator *it, int node, double value, double *u);
VTB_HIDDEN void vtbi_add_axial_element_load(vtb_integrator *it, int e, double a, double b,
                                            double *u);
/* The same for count loads in turn (element e[q], a[q] at its first node,
 * b[q] at its second): the sum in u that count calls in that order give,
 * bit for bit, with the windows of two loads in turn swept once where
 * they overlap (a bogie's wheels). */
VTB_HIDDEN void vtbi_add_axial_element_loads(vtb_integrator *it, int count, const int *e,
                                             const double *a, const double *b, double *u);
/* Move a car's wheel loads from what u_new carries to the iterate's. */
VTB_HIDDEN void vtbi_update_track_incrementally(vtb_integrator *it,
                                                const struct vtbi_car_step *cs);

/* ---- rail loads (rail_loads.c) ---- */
/* The ranges [lo, hi] (positions on the track) that rail loads with
 * qz > 0 mark as loaded at time t (ramp_off: at full value); at most
 * cap; returns the count. */
VTB_HIDDEN int vtbi_loaded_ranges(const vtb_integrator *it, double t, int ramp_off, double *lo,
                                  double *hi, int cap);

/* ---- the wheel solve (integrator_wheels.c) ---- */

/* What the vehicle sees of the rail in one vehicle/track iteration. */
struct rail_view {
    double z[VTB_CAR_WHEELS]; /* rail top under the guessed load position */
    double slope[VTB_CAR_WHEELS];
    double x_at[VTB_CAR_WHEELS]; /* chainage at which z, slope were read */
    double P_guess[VTB_CAR_WHEELS];
    /* the loaded element's own bending there (vtb_rail_point cz, dcz) */
    double cz[VTB_CAR_WHEELS], dcz[VTB_CAR_WHEELS];
};

/* One wheel's contact forces and their derivatives at a wheel iterate. */
struct wheel_eval {
    double P, dP_dz, dP_dx, y;
    double F, dF_dz, dF_dx, dF_dphi;
    double creepage, slip, mu, r, r_slope;
};

/* cs->locked[k]: 0 rolling, 1 the brake holds the spin, WHEEL_HELD the
 * train stands (VTB_OPT_STAND_TIME): spin and longitudinal motion held. */
#define WHEEL_HELD 2

/* VTB_OPT_STAND_HOLD_AT_REST: the rim and longitudinal speed, m/s, at or
 * below which a wheel counts as at rest (vtbrake.h) */
#define VTBI_REST_SPEED 1e-4

/* What the phases of one step share for one car. */
struct vtbi_car_step {
    double torque[VTB_CAR_WHEELS]; /* brake torque this step, N m */
    /* the vehicle/track iterate */
    struct rail_view rv;
    double F_guess[VTB_CAR_WHEELS];
    /* the rail points under the wheels (pts), and those of the loads the
     * rail solution u_new carries (pts_loaded): each points at one of the
     * car's pt_set, the same one once a pass has loaded the rail at pts; a
     * pass's locate takes a set that is neither that nor the committed
     * state's (load_track); NULL before the first */
    struct vtb_rail_point *pts, *pts_loaded;
    /* the loads u_new carries */
    double P_loaded[VTB_CAR_WHEELS], F_loaded[VTB_CAR_WHEELS];
    double dq[ND];
    struct wheel_eval e[VTB_CAR_WHEELS];
    int locked[VTB_CAR_WHEELS];
    /* the couplers' pull on the car body (x, pitch) in this pass, and the
     * history force with it: H (body rows) and gw (wheel rows) */
    double coupler_x, coupler_th;
    double H_body[NB], gw[NW];
    double resistance; /* running resistance on the car body this step, N */
    /* the new vehicle state */
    double qd_new[ND], qdd_new[ND];
    double tau_new[VTB_CAR_WHEELS];
};

/* Hertz through the rail's compliance for a car's wheels: the loads P
 * with P = kH y^1.5, y = D - gz P (integrator_wheels.c). */
VTB_HIDDEN void vtbi_hertz_with_compliance(double kH, const double *gz, const double *D,
                                           double *P);

/* Solve a car for one rail view (see integrator_wheels.c). */
VTB_HIDDEN int vtbi_solve_vehicle(vtb_integrator *it, struct vtbi_car *car,
                                  struct vtbi_car_step *cs, double t1, int warm);
/* vtbi_solve_vehicle of car0 and then of car1, their solves run side
 * by side: the same results, bit for bit, and the same status (car0's
 * failure, else car1's). */
VTB_HIDDEN int vtbi_solve_vehicle2(vtb_integrator *it, struct vtbi_car *car0,
                                   struct vtbi_car_step *cs0, struct vtbi_car *car1,
                                   struct vtbi_car_step *cs1, double t1, int warm);

/* ---- the step (integrator_step.c) ---- */

/* What the phases of one step share (Box2D's b2StepContext): inputs fixed
 * at the start, the iteration count; per car in it->car_steps, per
 * coupler in its step scratch.  Nothing is allocated in a step. */
struct vtbi_step {
    double dt, t1;
    double tol;
    int max_iter;
    int iter;
    /* the car steps' rail views (rv.z, rv.slope) are the rail's at the
     * points pts under u_new as the step ends: nothing moved its bending
     * DOFs after the last pass read them (the creep update moves only the
     * axial ones), so the wheels' commit takes them as they are */
    int rail_view_current;
};

/* track_newmark.c: the track's Newmark history right-hand side into
 * ts.rhs_hist (one mass product, and a stiffness product for
 * stiffness-proportional rail damping), and its update to u_new at a
 * step's end without Rayleigh damping, which returns the supports'
 * damping work and, where the mesh allows, leaves the next step's history
 * ready in rhs_hist and rhs (ts.hist_ready, ts.rhs_is_hist). */
VTB_HIDDEN void vtbi_track_history(vtb_integrator *it);
VTB_HIDDEN double vtbi_track_update(vtb_integrator *it);

VTB_HIDDEN int vtbi_step_once(vtb_integrator *it);

/* ---- the brakes (integrator_brake.c; the controllers in control/brake.h) ---- */
VTB_HIDDEN void vtbi_brake_defaults(struct vtbi_brake_params *bp);
/* The run's initial controller, WSP and disc states, and the initial
 * brake torque of a hold (or fade) from the start. */
VTB_HIDDEN void vtbi_brake_init(vtb_integrator *it);
/* This step's torques (the car steps' torque[]), after the host's callback. */
VTB_HIDDEN void vtbi_brake_begin(vtb_integrator *it, const struct vtbi_step *st);
/* Brake work, torque and heat of the step, before the step's state is
 * committed. */
VTB_HIDDEN void vtbi_brake_commit(vtb_integrator *it, const struct vtbi_step *st);

/* ---- energy (integrator_energy.c) ---- */
VTB_HIDDEN double vtbi_potential_energy(const vtb_integrator *it);
VTB_HIDDEN double vtbi_kinetic_energy(const vtb_integrator *it);
VTB_HIDDEN double vtbi_elastic_energy(const vtb_integrator *it);
/* Initial energy minus the current one, plus all work done: zero but for
 * round-off and the time integration's own error. */
VTB_HIDDEN double vtbi_energy_residual(const vtb_integrator *it);
/* Add the vehicle's works of a step (suspension damping, brake, creep,
 * profile) to the account, before the step is committed. */
VTB_HIDDEN void vtbi_accumulate_vehicle_energy(vtb_integrator *it, const struct vtbi_step *st);

#endif
