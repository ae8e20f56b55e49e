/*
 * The brake discs' lumped thermal model and the per-wheel brake records
 * (vtbrake.h, "Brake control and brake heat"; docs/downhill.md, section 3).
 *
 * The heat is a split of the brake work, not a new sink: the work each
 * wheel's brake does in a step is computed here exactly as the energy
 * account computes VTB_Q_ENERGY_BRAKE_WORK (integrator_energy.c: mean
 * torque times the increment of the spin angle, plus the bogie's pitch
 * when the brake reacts on the bogie), so the wheels' records add up to
 * it; the disc takes VTB_BRAKE_HEAT_SHARE of it and stores, convects or
 * radiates it, step by step, with
 *   C (T1 - T0) = Q_in - h A_c dt ((T0 + T1)/2 - T_amb)
 *                      - eps sigma A_r dt (T0^4 - T_amb^4)
 * (Crank-Nicolson on the convection, radiation explicit: the step is
 * some 1e-6 of the discs' thermal time constant of minutes), and each of
 * the three terms is summed as computed, so that stored + convected +
 * radiated = input to round-off over any run.
 */
#include <math.h>

#include "integrator_impl.h"

#define STEFAN_BOLTZMANN 5.670374419e-8 /* W/(m^2 K^4), CODATA 2018 */
#define PI 3.14159265358979323846

void vtbi_heat_init(vtb_integrator *it)
{
    struct vtbi_brake_params *bp = &it->bp;
    const double *p = bp->p;
    double ro = p[VTB_BRAKE_HEAT_OUTER_RADIUS], ri = p[VTB_BRAKE_HEAT_INNER_RADIUS];
    double n = p[VTB_BRAKE_HEAT_DISCS];
    double faces = 2.0 * PI * (ro * ro - ri * ri); /* both faces of one ring */
    bp->heat_capacity = n * p[VTB_BRAKE_HEAT_DENSITY] * p[VTB_BRAKE_HEAT_SPECIFIC_HEAT] * 0.5 *
                        faces * p[VTB_BRAKE_HEAT_THICKNESS];
    bp->area_convection = n * p[VTB_BRAKE_HEAT_AREA_FACTOR] * faces;
    bp->area_radiation = n * faces;
    bp->ambient = p[VTB_BRAKE_HEAT_AMBIENT];
    bp->initial = p[VTB_BRAKE_HEAT_INITIAL] > 0.0 ? p[VTB_BRAKE_HEAT_INITIAL] : bp->ambient;
    for (int c = 0; c < it->n_cars; ++c)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            struct vtbi_disc *d = &it->cars[c].brake.disc[k];
            d->T = d->T_max = bp->initial;
            d->h = vtbi_heat_convection(bp, it->cars[c].vs.qd[DOF_PHI(k)]);
        }
}

/* Cobb & Saunders (1956), a disc rotating in still air: mean Nusselt
 * number 0.36 Re^0.5 (laminar) and 0.015 Re^0.8 (turbulent), of which the
 * larger (the curves cross at Re = 3.9e4), not below H_MIN. */
double vtbi_heat_convection(const struct vtbi_brake_params *bp, double omega)
{
    const double *p = bp->p;
    double ro = p[VTB_BRAKE_HEAT_OUTER_RADIUS];
    double re = fabs(omega) * ro * ro / p[VTB_BRAKE_HEAT_AIR_VISCOSITY];
    double nu = fmax(0.36 * sqrt(re), 0.015 * pow(re, 0.8));
    return fmax(p[VTB_BRAKE_HEAT_H_MIN], nu * p[VTB_BRAKE_HEAT_AIR_CONDUCTIVITY] / ro);
}

double vtbi_heat_fade(const struct vtbi_brake_params *bp, double T)
{
    const double *p = bp->p;
    double over = T - p[VTB_BRAKE_HEAT_FADE_ONSET];
    if (over <= 0.0) return 1.0;
    return fmax(p[VTB_BRAKE_HEAT_FADE_MIN], 1.0 - p[VTB_BRAKE_HEAT_FADE] * over);
}

void vtbi_heat_step(const struct vtbi_brake_params *bp, struct vtbi_disc *d, double q_in,
                    double omega, double dt)
{
    const double C = bp->heat_capacity, Ta = bp->ambient, T0 = d->T;
    d->h = vtbi_heat_convection(bp, omega);
    const double hA = d->h * bp->area_convection;
    const double q_rad = bp->p[VTB_BRAKE_HEAT_EMISSIVITY] * STEFAN_BOLTZMANN *
                         bp->area_radiation * (T0 * T0 * T0 * T0 - Ta * Ta * Ta * Ta) * dt;
    const double T1 = (C * T0 + q_in - hA * dt * (0.5 * T0 - Ta) - q_rad) / (C + 0.5 * hA * dt);
    d->T = T1;
    if (T1 > d->T_max) d->T_max = T1;
    d->heat_in += q_in;
    d->convected += hA * dt * (0.5 * (T0 + T1) - Ta);
    d->radiated += q_rad;
}

void vtbi_brake_commit(vtb_integrator *it, const struct vtbi_step *st)
{
    const int heat = it->bp.p[VTB_BRAKE_HEAT] != 0.0;
    const double share = it->bp.p[VTB_BRAKE_HEAT_SHARE];
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        const struct vtbi_car_step *cs = &it->car_steps[c];
        struct vtbi_brake_car *bc = &it->cars[c].brake;
        const double *dq = cs->dq;
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const struct wheel_state *w = &car->vs.w[k];
            struct vtbi_disc *d = &bc->disc[k];
            const int gp = DOF_PHI(k);
            double work, tbar;
            if (it->law == VTB_CONTACT_RIGID) {
                /* as the energy account: the prescribed motion's work, no
                 * friction brake and no heat */
                const int gx = DOF_XW(k);
                double Fbar = 0.5 * (w->F + cs->e[k].F);
                double Qn = car->vp.mass_diag[gp] * car->vs.qdd[gp],
                       Q1 = car->vp.mass_diag[gp] * cs->qdd_new[gp];
                work = Fbar * dq[gx] - 0.5 * (Qn + Q1) * dq[gp];
                tbar = 0.0;
            } else {
                tbar = 0.5 * (w->torque + cs->tau_new[k]);
                double rot = dq[gp];
                if (car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0)
                    rot += dq[DOF_THT(BOGIE_OF_WHEEL(k))];
                work = tbar * rot;
            }
            d->brake_work += work;
            d->torque_time += tbar * st->dt;
            if (heat) {
                double omega = 0.5 * (car->vs.qd[gp] + cs->qd_new[gp]);
                vtbi_heat_step(&it->bp, d, it->law == VTB_CONTACT_RIGID ? 0.0 : share * work,
                               omega, st->dt);
            }
        }
    }
}

int vtbi_brake_check(vtb_integrator *it)
{
    const double *p = it->bp.p;
    if (p[VTB_BRAKE_HEAT] != 0.0 &&
        !(p[VTB_BRAKE_HEAT_INNER_RADIUS] < p[VTB_BRAKE_HEAT_OUTER_RADIUS]))
        return vtb_fail(it->err, VTB_E_INVALID,
                        "brake key heat_inner_radius %g m must be below heat_outer_radius %g m",
                        p[VTB_BRAKE_HEAT_INNER_RADIUS], p[VTB_BRAKE_HEAT_OUTER_RADIUS]);
    return VTB_OK;
}
