/* Temporary: the 1.3 integrator calls not implemented yet (issue 24). */
#include "integrator_impl.h"

#define NOT_YET(it) \
    ((it) == NULL ? VTB_E_NULL : vtb_fail((it)->err, VTB_E_STATE, "%s: not implemented yet", __func__))

int vtb_integrator_add_rail_load(vtb_integrator *it, double x_begin, double x_end, double qx,
                                 double qz, int moving, double ramp, int *index)
{
    (void)x_begin; (void)x_end; (void)qx; (void)qz; (void)moving; (void)ramp; (void)index;
    return NOT_YET(it);
}
int vtb_integrator_set_rail_load(vtb_integrator *it, int index, double x_begin, double x_end,
                                 double qx, double qz, int moving, double ramp)
{
    (void)index; (void)x_begin; (void)x_end; (void)qx; (void)qz; (void)moving; (void)ramp;
    return NOT_YET(it);
}
int vtb_integrator_clear_rail_loads(vtb_integrator *it) { return NOT_YET(it); }
int vtb_integrator_rail_load_count(const vtb_integrator *it, int *n) { (void)n; return NOT_YET(it); }
int vtb_integrator_solve_static(vtb_integrator *it) { return NOT_YET(it); }
int vtb_integrator_rail_node_count(const vtb_integrator *it, int *n) { (void)n; return NOT_YET(it); }
int vtb_integrator_get_rail_range(const vtb_integrator *it, int first, int n, double *x,
                                  double *N, double *stress)
{
    (void)first; (void)n; (void)x; (void)N; (void)stress;
    return NOT_YET(it);
}
int vtb_integrator_get_support_slip_range(const vtb_integrator *it, int first, int n,
                                          double *u_rel, double *u_plastic, int *loaded)
{
    (void)first; (void)n; (void)u_rel; (void)u_plastic; (void)loaded;
    return NOT_YET(it);
}
int vtb_integrator_get_rail_envelope(const vtb_integrator *it, int first, int n,
                                     double *stress_max, double *stress_min)
{
    (void)first; (void)n; (void)stress_max; (void)stress_min;
    return NOT_YET(it);
}
int vtb_integrator_get_support_envelope(const vtb_integrator *it, int first, int n,
                                        double *u_rel_max)
{
    (void)first; (void)n; (void)u_rel_max;
    return NOT_YET(it);
}
int vtb_integrator_reset_envelope(vtb_integrator *it) { return NOT_YET(it); }
