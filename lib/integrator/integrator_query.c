/* The integrator's getters: state, summaries, energies, monitor points. */
#include <string.h>

#include "integrator_impl.h"

/* Outputs are finite or an error: an extreme but accepted parameter set
 * can overflow a derived quantity (an energy of a 1e100 kg wheel), and
 * the host gets VTB_E_NUMERIC, never a NaN or an infinity. */
static int finite_output(const vtb_integrator *it, double v, const char *what, int key,
                         double *value)
{
    if (!vtb_finite(v))
        return vtb_fail(it->err, VTB_E_NUMERIC, "%s %d is not finite (%g)", what, key, v);
    *value = v;
    return VTB_OK;
}

int vtb_integrator_get(const vtb_integrator *it, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get: value is NULL");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    const struct vtbi_car *lead = &it->cars[0];
    /* a track without a vehicle has no car body to report */
    if (it->n_cars == 0 &&
        (key == VTB_Q_CHAINAGE || key == VTB_Q_SPEED || key == VTB_Q_DECELERATION ||
         key == VTB_Q_DISTANCE || key == VTB_Q_BRAKING_DISTANCE || key == VTB_Q_BRAKING_TIME ||
         key == VTB_Q_MEAN_DECELERATION || key == VTB_Q_GRADIENT || key == VTB_Q_SPEED_AT_BRAKE))
        return vtb_fail(it->err, VTB_E_RANGE,
                        "quantity %d is a car body's: this integrator has no cars", key);
    double v;
    switch (key) {
    case VTB_Q_TIME: v = it->run.t; break;
    case VTB_Q_STEPS: v = (double)it->run.steps; break;
    case VTB_Q_ITERATIONS: v = it->run.last_iterations; break;
    case VTB_Q_CHAINAGE: v = vtbi_body_chainage(lead, DOF_XC); break;
    case VTB_Q_SPEED: v = lead->vs.qd[DOF_XC]; break;
    case VTB_Q_DECELERATION: v = -lead->vs.qdd[DOF_XC]; break;
    case VTB_Q_DISTANCE: v = it->run.braking ? lead->vs.q[DOF_XC] - it->run.x_brake : 0.0; break;
    case VTB_Q_STOPPED: v = it->run.stopped; break;
    case VTB_Q_BRAKING_DISTANCE: v = it->run.braking_distance; break;
    case VTB_Q_BRAKING_TIME: v = it->run.braking_time; break;
    case VTB_Q_MEAN_DECELERATION:
        v = it->run.stopped && it->run.braking_time > 0.0
                ? (it->run.v_brake - it->opt[VTB_OPT_STOP_SPEED]) / it->run.braking_time
                : 0.0;
        break;
    case VTB_Q_MEAN_ITERATIONS:
        v = it->run.steps > 0 ? it->run.total_iterations / (double)it->run.steps : 0.0;
        break;
    case VTB_Q_GRADIENT:
        v = vtb_gradient_at(it->tp.track, vtbi_body_chainage(lead, DOF_XC), NULL);
        break;
    case VTB_Q_ENERGY_KINETIC: v = vtbi_kinetic_energy(it); break;
    case VTB_Q_ENERGY_POTENTIAL: v = vtbi_potential_energy(it); break;
    case VTB_Q_ENERGY_ELASTIC: v = vtbi_elastic_energy(it); break;
    case VTB_Q_ENERGY_BRAKE_WORK: v = it->en.brake; break;
    case VTB_Q_ENERGY_SUSPENSION_DAMPING: v = it->en.suspension_damping; break;
    case VTB_Q_ENERGY_TRACK_DAMPING: v = it->en.track_damping; break;
    case VTB_Q_ENERGY_CREEP_DISSIPATION: v = it->en.creep; break;
    case VTB_Q_ENERGY_CREEP_WORK_ON_RAIL: v = it->en.creep_on_rail; break;
    case VTB_Q_ENERGY_PROFILE_WORK: v = it->en.profile; break;
    case VTB_Q_ENERGY_RESIDUAL:
        v = vtbi_energy_residual(it);
        break;
    case VTB_Q_ENERGY_BASE_WORK: v = it->en.base; break;
    case VTB_Q_ENERGY_INTERFACE_WORK: v = it->en.interface; break;
    case VTB_Q_ENERGY_INITIAL_KINETIC: v = it->en.initial_kinetic; break;
    case VTB_Q_SPEED_AT_BRAKE: v = it->run.braking ? it->run.v_brake : 0.0; break;
    case VTB_Q_ENERGY_COUPLER_DAMPING:
        v = vtbi_coupler_dissipation(it->couplers, it->n_couplers);
        break;
    case VTB_Q_CARS: v = it->n_cars; break;
    case VTB_Q_ENERGY_PLASTIC_WORK: v = it->en.plastic; break;
    case VTB_Q_ENERGY_RAIL_LOAD_WORK: v = it->en.rail_load; break;
    case VTB_Q_ENERGY_RESISTANCE_WORK: v = it->en.resistance; break;
    default:
        return vtb_fail(it->err, VTB_E_KEY, "unknown integrator quantity %d", key);
    }
    return finite_output(it, v, "quantity", key, value);
}

int vtb_integrator_get_wheel(const vtb_integrator *it, int wheel, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_wheel: value is NULL");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    const int n_wheels = VTB_CAR_WHEELS * it->n_cars;
    if (wheel < 0 || wheel >= n_wheels)
        return vtb_fail(it->err, VTB_E_RANGE, "wheel must be 0..%d, got %d", n_wheels - 1, wheel);
    const struct vtbi_car *car = &it->cars[wheel / VTB_CAR_WHEELS];
    const int k = wheel % VTB_CAR_WHEELS;
    const struct wheel_state *w = &car->vs.w[k];
    const struct wheel_summary *ws = &car->vs.ws[k];
    double v;
    switch (key) {
    case VTB_W_VERTICAL_FORCE: v = w->P; break;
    case VTB_W_CREEP_FORCE: v = w->F; break;
    case VTB_W_CREEPAGE: v = w->creepage; break;
    case VTB_W_SLIP_VELOCITY: v = w->slip; break;
    case VTB_W_SPIN_RATE: v = car->vs.qd[DOF_PHI(k)]; break;
    case VTB_W_LOCKED: v = w->locked; break;
    case VTB_W_TORQUE: v = w->torque; break;
    case VTB_W_CHAINAGE: v = vtbi_body_chainage(car, DOF_XW(k)); break;
    case VTB_W_SPEED: v = car->vs.qd[DOF_XW(k)]; break;
    case VTB_W_FRICTION: v = w->mu; break;
    case VTB_W_LOCKED_TIME: v = ws->locked_time; break;
    case VTB_W_LOCK_EVENTS: v = ws->lock_events; break;
    case VTB_W_RELEASE_EVENTS: v = ws->release_events; break;
    case VTB_W_MAX_CREEPAGE: v = ws->max_creepage; break;
    case VTB_W_MAX_VERTICAL_FORCE: v = ws->max_P; break;
    case VTB_W_MAX_CREEP_FORCE: v = ws->max_F; break;
    case VTB_W_FRICTIONAL_WORK: v = ws->frictional_work; break;
    case VTB_W_TARGET_TORQUE: v = car->target_torque[k]; break;
    case VTB_W_RAIL_VERTICAL: v = w->rail_z; break;
    case VTB_W_RAIL_LONGITUDINAL: v = w->rail_x; break;
    case VTB_W_IRREGULARITY: v = w->irregularity; break;
    case VTB_W_FIRST_LOCK_TIME: v = ws->first_lock_time; break;
    default: return vtb_fail(it->err, VTB_E_KEY, "unknown wheel quantity %d", key);
    }
    return finite_output(it, v, "wheel quantity", key, value);
}

/* A rail response (enum vtb_monitor_quantity, not the chainage) at a
 * located rail point, of the state of the last step. */
static double rail_response(const vtb_integrator *it, const struct vtb_rail_point *pt, int key)
{
    const double *vec = key < 2 ? it->ts.u : key < 4 ? it->ts.ud : it->ts.udd;
    double v = vtbi_dot6(pt->dof, key % 2 == 0 ? pt->nz : pt->nx, vec);
    /* the displacement adds the own bending of the element a wheel loads
     * (vtb_rail_point); its velocity and acceleration are not modelled
     * (the element interior carries no inertia) */
    if (key < 2 && it->tp.fe.element_bending)
        for (int c = 0; c < it->n_cars; ++c)
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                const struct wheel_state *w = &it->cars[c].vs.w[k];
                double gz, gx;
                vtb_fe_local_response(&it->tp.fe, w->point, pt, &gz, &gx);
                v += key == 0 ? -gz * w->P : gx * w->F;
            }
    return v;
}

int vtb_integrator_get_monitor(const vtb_integrator *it, int index, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_monitor: value is NULL");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (index < 0 || index >= it->tp.n_monitor)
        return it->tp.n_monitor == 0
                   ? vtb_fail(it->err, VTB_E_RANGE,
                              "the track has no monitor points (index %d)", index)
                   : vtb_fail(it->err, VTB_E_RANGE,
                              "monitor index must be 0..%d, got %d", it->tp.n_monitor - 1, index);
    if (key < VTB_M_VERTICAL_DISPLACEMENT || key > VTB_M_CHAINAGE)
        return vtb_fail(it->err, VTB_E_KEY, "unknown monitor quantity %d", key);
    if (key == VTB_M_CHAINAGE) {
        *value = it->tp.monitor_position[index];
        return VTB_OK;
    }
    if (!it->tp.has_track) {
        *value = 0.0;
        return VTB_OK;
    }
    return finite_output(it, rail_response(it, &it->tp.monitor_point[index], key),
                         "monitor quantity", key, value);
}

int vtb_integrator_get_rail_points(const vtb_integrator *it, int n, const double *x, int key,
                                   double *values)
{
    if (it == NULL) return VTB_E_NULL;
    if (n < 0) return vtb_fail(it->err, VTB_E_INVALID, "rail points: n must be >= 0, got %d", n);
    if (n > 0 && (x == NULL || values == NULL))
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_rail_points: %s is NULL",
                        x == NULL ? "x" : "values");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (key < VTB_M_VERTICAL_DISPLACEMENT || key > VTB_M_CHAINAGE)
        return vtb_fail(it->err, VTB_E_KEY, "unknown monitor quantity %d", key);
    for (int i = 0; i < n; ++i) {
        if (!vtb_finite(x[i]))
            return vtb_fail(it->err, VTB_E_INVALID, "rail point %d: chainage must be finite, got %g",
                            i, x[i]);
        struct vtb_rail_point pt;
        if (it->tp.has_track && vtb_fe_locate(&it->tp.fe, x[i], &pt) != 0)
            return vtb_fail(it->err, VTB_E_RANGE,
                            "rail point %d at chainage %g m is off the long track [0, %g] m", i,
                            x[i], it->tp.fe.length);
        double v = key == VTB_M_CHAINAGE ? x[i] : it->tp.has_track ? rail_response(it, &pt, key)
                                                                    : 0.0;
        s = finite_output(it, v, "rail point quantity", key, &values[i]);
        if (s != VTB_OK) return s;
    }
    return VTB_OK;
}

int vtb_integrator_monitor_count(const vtb_integrator *it, int *n)
{
    if (it == NULL) return VTB_E_NULL;
    if (n == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_monitor_count: n is NULL");
    *n = it->tp.track->n_monitor;
    return VTB_OK;
}

static int copy_car_state(const vtb_integrator *it, const struct vtbi_car *car, double *q,
                          double *qd, double *qdd)
{
    const struct vtbi_vehicle_state *vs = &car->vs;
    for (int i = 0; i < ND; ++i)
        if (!vtb_finite(vs->q[i]) || !vtb_finite(vs->qd[i]) || !vtb_finite(vs->qdd[i]))
            return vtb_fail(it->err, VTB_E_NUMERIC, "the state of DOF %d is not finite", i);
    if (q != NULL) memcpy(q, vs->q, sizeof vs->q);
    if (qd != NULL) memcpy(qd, vs->qd, sizeof vs->qd);
    if (qdd != NULL) memcpy(qdd, vs->qdd, sizeof vs->qdd);
    return VTB_OK;
}

int vtb_integrator_get_state(const vtb_integrator *it, double *q, double *qd, double *qdd)
{
    if (it == NULL) return VTB_E_NULL;
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (it->n_cars == 0)
        return vtb_fail(it->err, VTB_E_RANGE, "this integrator has no cars, so no vehicle state");
    return copy_car_state(it, &it->cars[0], q, qd, qdd);
}

int vtb_integrator_car_count(const vtb_integrator *it, int *n)
{
    if (it == NULL) return VTB_E_NULL;
    if (n == NULL) return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_car_count: n is NULL");
    *n = it->n_cars;
    return VTB_OK;
}

static int check_car_index(const vtb_integrator *it, int car)
{
    if (car < 0 || car >= it->n_cars)
        return vtb_fail(it->err, VTB_E_RANGE, "car must be 0..%d, got %d", it->n_cars - 1, car);
    return VTB_OK;
}

int vtb_integrator_get_car_state(const vtb_integrator *it, int car, double *q, double *qd,
                                 double *qdd)
{
    if (it == NULL) return VTB_E_NULL;
    int s = vtbi_check_prepared(it);
    if (s == VTB_OK) s = check_car_index(it, car);
    if (s != VTB_OK) return s;
    return copy_car_state(it, &it->cars[car], q, qd, qdd);
}

int vtb_integrator_get_car(const vtb_integrator *it, int car, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_car: value is NULL");
    int s = vtbi_check_prepared(it);
    if (s == VTB_OK) s = check_car_index(it, car);
    if (s != VTB_OK) return s;
    const struct vtbi_car *c = &it->cars[car];
    double v;
    switch (key) {
    case VTB_C_CHAINAGE: v = vtbi_body_chainage(c, DOF_XC); break;
    case VTB_C_SPEED: v = c->vs.qd[DOF_XC]; break;
    case VTB_C_DECELERATION: v = -c->vs.qdd[DOF_XC]; break;
    case VTB_C_PITCH: v = c->vs.q[DOF_THC]; break;
    case VTB_C_BOUNCE: v = c->vs.q[DOF_ZC]; break;
    case VTB_C_DISTANCE: v = it->run.braking ? c->vs.q[DOF_XC] - c->x_brake : 0.0; break;
    case VTB_C_BRAKE_DELAY: v = c->brake_delay; break;
    case VTB_C_FIRST_WHEEL: v = VTB_CAR_WHEELS * car; break;
    case VTB_C_MAX_DECELERATION: v = c->max_deceleration; break;
    case VTB_C_OFFSET: v = c->body_offset; break;
    case VTB_C_RESISTANCE_FORCE: v = c->resistance; break;
    case VTB_C_RESISTANCE_ENERGY: v = c->resistance_work; break;
    default: return vtb_fail(it->err, VTB_E_KEY, "unknown car quantity %d", key);
    }
    return finite_output(it, v, "car quantity", key, value);
}

int vtb_integrator_get_coupler(const vtb_integrator *it, int coupler, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_coupler: value is NULL");
    int s = vtbi_check_prepared(it);
    if (s != VTB_OK) return s;
    if (coupler < 0 || coupler >= it->n_couplers)
        return it->n_couplers == 0
                   ? vtb_fail(it->err, VTB_E_RANGE,
                              "a train of %s has no couplers (index %d)",
                              it->n_cars == 0 ? "no cars" : "one car", coupler)
                   : vtb_fail(it->err, VTB_E_RANGE, "coupler must be 0..%d, got %d",
                              it->n_couplers - 1, coupler);
    const struct vtbi_coupler *cp = &it->couplers[coupler];
    double v;
    switch (key) {
    case VTB_CP_FORCE: v = cp->force; break;
    case VTB_CP_ELONGATION: v = cp->d; break;
    case VTB_CP_ELONGATION_RATE: v = cp->dd; break;
    case VTB_CP_SPRING_FORCE: v = cp->spring; break;
    case VTB_CP_DAMPER_FORCE: v = cp->damper; break;
    case VTB_CP_MAX_TENSION: v = cp->max_tension; break;
    case VTB_CP_MAX_COMPRESSION: v = cp->max_compression; break;
    case VTB_CP_MAX_ELONGATION: v = cp->max_elongation; break;
    case VTB_CP_MIN_ELONGATION: v = cp->min_elongation; break;
    case VTB_CP_ELASTIC_ENERGY: v = vtbi_coupler_elastic_energy(cp, cp->d); break;
    case VTB_CP_DISSIPATED_ENERGY: v = cp->dissipated; break;
    default: return vtb_fail(it->err, VTB_E_KEY, "unknown coupler quantity %d", key);
    }
    return finite_output(it, v, "coupler quantity", key, value);
}
