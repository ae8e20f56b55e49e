/*
 * The brake discs' lumped thermal model and the per-wheel brake records
 * (vtbrake.h, "Brake control and brake heat"; docs/downhill.md, section 3).
 *
 * The heat is a split of the brake work, not a new sink: the work each
 * wheel's brake does in a step is computed by the integrator
 * (integrator_brake.c) exactly as the energy account computes
 * VTB_Q_ENERGY_BRAKE_WORK (integrator_energy.c: mean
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

#include "brake.h"

#define STEFAN_BOLTZMANN 5.670374419e-8 /* W/(m^2 K^4), CODATA 2018 */
#define PI 3.14159265358979323846

void vtbi_heat_params(struct vtbi_brake_params *bp)
{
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
}

void vtbi_disc_start(const struct vtbi_brake_params *bp, struct vtbi_disc *d, double omega)
{
    d->T = d->T_max = bp->initial;
    d->h = vtbi_heat_convection(bp, omega);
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

void vtbi_disc_commit(const struct vtbi_brake_params *bp, struct vtbi_disc *d, double work,
                      double tbar, int friction, double omega, double dt)
{
    d->brake_work += work;
    d->torque_time += tbar * dt;
    if (bp->p[VTB_BRAKE_HEAT] != 0.0)
        vtbi_heat_step(bp, d, friction ? bp->p[VTB_BRAKE_HEAT_SHARE] * work : 0.0, omega, dt);
}

int vtbi_brake_check(const struct vtbi_brake_params *bp, char *err)
{
    const double *p = bp->p;
    if (p[VTB_BRAKE_HEAT] != 0.0 &&
        !(p[VTB_BRAKE_HEAT_INNER_RADIUS] < p[VTB_BRAKE_HEAT_OUTER_RADIUS]))
        return vtb_fail(err, VTB_E_INVALID,
                        "brake key heat_inner_radius %g m must be below heat_outer_radius %g m",
                        p[VTB_BRAKE_HEAT_INNER_RADIUS], p[VTB_BRAKE_HEAT_OUTER_RADIUS]);
    return VTB_OK;
}
