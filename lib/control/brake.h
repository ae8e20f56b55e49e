/*
 * Private to the brake system's translation units (docs/downhill.md):
 *   brake_keys.c     the key table of vtb_integrator_set_brake(), its
 *                    set/get/bounds, the per-wheel and per-car getters
 *   brake_control.c  the speed-holding controller and the wheel slide
 *                    protection: the torque of each wheel for a step
 *   brake_heat.c     the brake discs' lumped thermal model and the
 *                    per-wheel records of brake work and torque
 *
 * The integrator reaches them through four hooks: defaults at create,
 * the initial state at init, the torques at the start of a step
 * (step_begin, after the host's callback) and the records at the commit.
 * Everything lives in fixed-size members of the integrator and its cars:
 * nothing is allocated, and with every feature off the hooks leave the
 * torques exactly as the host set them.
 */
#ifndef VTB_BRAKE_H
#define VTB_BRAKE_H

#include <stddef.h>

#include "internal.h"

#define VTB_BRAKE_NKEYS (VTB_BRAKE_HEAT_FADE_MIN + 1)
#define VTB_BRAKE_WHEELS VTB_NUM_WHEELS

/* States of a wheel's slide protection (VTB_WB_WSP_STATE). */
enum { WSP_IDLE = 0, WSP_DUMP = 1, WSP_HOLD = 2, WSP_REAPPLY = 3, WSP_LOCKED_OUT = 4 };

/* The parameters, and what follows from them for a run. */
struct vtbi_brake_params {
    double p[VTB_BRAKE_NKEYS];
    /* derived at init: per wheel (all its discs) */
    double heat_capacity, area_convection, area_radiation, ambient, initial;
    int hold_ended; /* run state: the hold has ended for this run */
};

/* One wheel's slide protection. */
struct vtbi_wsp_wheel {
    int state;
    double factor;     /* share of the demand let through, 0..1 */
    double decel_filt; /* filtered wheel deceleration beyond the car's, m/s^2 */
    double spin_prev;  /* spin rate one step back, rad/s */
    double not_applied; /* time continuously in dump or hold, s */
    double dump_time;
    int dumps, locked_out;
};

/* One wheel's brake disc(s) and its brake records. */
struct vtbi_disc {
    double T, T_max;                   /* K */
    double h;                          /* convection coefficient now, W/(m^2 K) */
    double heat_in, convected, radiated; /* J since the start */
    double brake_work, torque_time;    /* J, N m s since the start */
    double fade;                       /* factor on the torque, 0..1 */
    double demand;                     /* torque demanded this step, N m */
};

/* A car's controller and its wheels' protection and discs. */
struct vtbi_brake_car {
    /* speed holding */
    int hold_active, settled;
    double integral;        /* the integral part, Ki integral(e dt), N m */
    double error, torque, feedforward, grade_force;
    double window_start, window_max; /* the settling window */
    double settle_time, error_max;
    size_t hint_grad[VTB_NUM_DOF];
    struct vtbi_wsp_wheel wsp[VTB_BRAKE_WHEELS];
    struct vtbi_disc disc[VTB_BRAKE_WHEELS];
};

struct vtb_integrator;
struct vtbi_step;

/* brake_keys.c */
VTB_HIDDEN void vtbi_brake_defaults(struct vtbi_brake_params *bp);
/* brake_control.c: the run's initial controller, WSP and disc states, and
 * the initial brake torque of a hold (or fade) from the start */
VTB_HIDDEN void vtbi_brake_init(struct vtb_integrator *it);
/* brake_control.c: this step's torques (the car steps' torque[]) */
VTB_HIDDEN void vtbi_brake_begin(struct vtb_integrator *it, const struct vtbi_step *st);
/* brake_heat.c: brake work, torque and heat of the step, before the
 * step's state is committed */
VTB_HIDDEN void vtbi_brake_commit(struct vtb_integrator *it, const struct vtbi_step *st);
/* brake_heat.c: VTB_OK, or VTB_E_INVALID with a message if the heat
 * parameters do not fit together (checked at init) */
VTB_HIDDEN int vtbi_brake_check(struct vtb_integrator *it);
/* brake_heat.c: the discs' state at init and their convection law */
VTB_HIDDEN void vtbi_heat_init(struct vtb_integrator *it);
VTB_HIDDEN double vtbi_heat_convection(const struct vtbi_brake_params *bp, double omega);
/* brake_heat.c: one step of a disc's heat balance with heat input q_in (J)
 * over dt at spin rate omega */
VTB_HIDDEN void vtbi_heat_step(const struct vtbi_brake_params *bp, struct vtbi_disc *d,
                               double q_in, double omega, double dt);
VTB_HIDDEN double vtbi_heat_fade(const struct vtbi_brake_params *bp, double T);

#endif
