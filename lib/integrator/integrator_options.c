/*
 * The integrator's options: one table of defaults and limits drives
 * vtb_integrator_set_option() and vtb_integrator_option_bounds(), so the
 * limits a host asks for are the limits the setter applies.
 */
#include <float.h>
#include <math.h>

#include "integrator_impl.h"

static const struct vtbi_key_info option_table[OPT_COUNT] = {
    [VTB_OPT_DT] = {"dt", 2e-4, 0.0, 1e-3, 1, 0, 0, 0,
                    "in (0, 1e-3] s: larger steps cannot resolve the wheel-rail contact", "s"},
    /* beta <= 0.5 and gamma in [0.5, 1]: the range where Newmark is
     * unconditionally stable once beta >= gamma / 2 (init checks that) */
    [VTB_OPT_BETA] = {"beta", 0.25, 0.0, 0.5, 1, 0, 0, 0, "in (0, 0.5]", "1"},
    [VTB_OPT_GAMMA] = {"gamma", 0.5, 0.5, 1.0, 0, 0, 0, 0, "in [0.5, 1]", "1"},
    [VTB_OPT_TOLERANCE] = {"tolerance", 100.0, 0.0, INFINITY, 1, 0, 0, 1, "> 0 N", "N"},
    [VTB_OPT_MAX_ITERATIONS] = {"max_iterations", 50.0, 1.0, 10000.0, 0, 0, 1, 1,
                                "a whole number in [1, 10000]", "1"},
    [VTB_OPT_STOP_SPEED] = {"stop_speed", 0.01, 0.0, INFINITY, 1, 0, 0, 1, "> 0 m/s", "m/s"},
    /* 200 m/s = 720 km/h: beyond any railway vehicle */
    [VTB_OPT_SPEED] = {"speed", 185.0 / 3.6, 0.0, 200.0, 0, 0, 0, 0, "in [0, 200] m/s", "m/s"},
    [VTB_OPT_BRAKE_TIME] = {"brake_time", 0.0, 0.0, INFINITY, 0, 0, 0, 0, ">= 0 s", "s"},
    [VTB_OPT_BRAKE_RISE] = {"brake_rise", 0.0, 0.0, INFINITY, 0, 0, 0, 0, ">= 0 s", "s"},
    /* +-1e7 m keeps chainages far from where a double loses the mm */
    [VTB_OPT_START_CHAINAGE] = {"start_chainage", 50.0, -1e7, 1e7, 0, 0, 0, 0,
                                "within +-1e7 m", "m"},
    [VTB_OPT_STAND_TIME] = {"stand_time", 0.0, 0.0, 1e9, 0, 0, 0, 0, "in [0, 1e9] s", "s"},
    [VTB_OPT_DAVIS_LEAD_C] = {"davis_lead_c", 0.0, 0.0, INFINITY, 0, 0, 0, 1,
                              ">= 0 N s^2/m^2", "N s^2/m^2"},
    /* a switch: whole, 0 or 1, no unit (as VTBI_SWITCH, but a non-finite
     * value gets the options' "must be finite" in any state) */
    [VTB_OPT_STAND_HOLD_AT_REST] = {"stand_hold_at_rest", 0.0, 0.0, 1.0, 0, 0, 1, 0, "0 or 1", ""},
};

void vtbi_default_options(double *opt)
{
    for (int k = 0; k < OPT_COUNT; ++k) opt[k] = option_table[k].value;
}

int vtb_integrator_set_option(vtb_integrator *it, int key, double value)
{
    if (it == NULL) return VTB_E_NULL;
    if (key < 0 || key >= OPT_COUNT)
        return vtb_fail(it->err, VTB_E_KEY, "unknown integrator option %d", key);
    int s = vtbi_key_check(it->err, it->prepared, &option_table[key], "option", value);
    if (s != VTB_OK) return s;
    it->opt[key] = value;
    it->err[0] = '\0';
    return VTB_OK;
}

int vtb_integrator_get_option(const vtb_integrator *it, int key, double *value)
{
    if (it == NULL) return VTB_E_NULL;
    if (value == NULL)
        return vtb_fail(it->err, VTB_E_NULL, "vtb_integrator_get_option: value is NULL");
    if (key < 0 || key >= OPT_COUNT)
        return vtb_fail(it->err, VTB_E_KEY, "unknown integrator option %d", key);
    *value = it->opt[key];
    return VTB_OK;
}

int vtb_integrator_option_bounds(const vtb_integrator *it, int key, double *min, double *max)
{
    if (it == NULL) return VTB_E_NULL;
    if (key < 0 || key >= OPT_COUNT)
        return vtb_fail(it->err, VTB_E_KEY, "unknown integrator option %d", key);
    vtbi_key_bounds(&option_table[key], min, max);
    return VTB_OK;
}

const struct vtbi_key_info *vtbi_option_keys(int *n)
{
    *n = OPT_COUNT;
    return option_table;
}
