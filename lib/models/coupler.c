/* The coupler handle: parameters by key, validated at the setter. */
#include <stdlib.h>

#include "coupler.h"

enum coupler_rule { RULE_STIFFNESS, RULE_DAMPING, RULE_SLACK, RULE_HEIGHT };

static const struct {
    const char *name;
    double value;
    enum coupler_rule rule;
} coupler_keys[VTB_COUPLER_NKEYS] = {
    [VTB_COUPLER_STIFFNESS] = {"stiffness", 5.0e6, RULE_STIFFNESS},
    [VTB_COUPLER_STIFFNESS_COMPRESSION] = {"stiffness_compression", 5.0e6, RULE_STIFFNESS},
    [VTB_COUPLER_DAMPING] = {"damping", 5.0e4, RULE_DAMPING},
    [VTB_COUPLER_SLACK] = {"slack", 0.0, RULE_SLACK},
    [VTB_COUPLER_HEIGHT] = {"height", 1.0, RULE_HEIGHT},
};

int vtb_coupler_create(vtb_coupler **out)
{
    if (out == NULL) return VTB_E_NULL;
    vtb_coupler *c = calloc(1, sizeof *c);
    *out = c;
    if (c == NULL) return VTB_E_NOMEM;
    c->err = c->err_buf;
    for (int k = 0; k < VTB_COUPLER_NKEYS; ++k) c->p[k] = coupler_keys[k].value;
    return VTB_OK;
}

void vtb_coupler_free(vtb_coupler *coupler) { free(coupler); }

int vtb_coupler_set(vtb_coupler *c, int key, double value)
{
    if (c == NULL) return VTB_E_NULL;
    if (key < 0 || key >= VTB_COUPLER_NKEYS)
        return vtb_fail(c->err, VTB_E_KEY, "unknown coupler key %d", key);
    const char *name = coupler_keys[key].name;
    int ok = vtb_finite(value);
    const char *want = "";
    switch (coupler_keys[key].rule) {
    case RULE_STIFFNESS:
        ok = ok && value > 0.0 && value <= 1e12;
        want = "finite and in (0, 1e12] N/m";
        break;
    case RULE_DAMPING:
        ok = ok && value >= 0.0 && value <= 1e12;
        want = "finite and in [0, 1e12] N s/m";
        break;
    case RULE_SLACK:
        ok = ok && value >= 0.0 && value <= 1.0;
        want = "finite and in [0, 1] m";
        break;
    case RULE_HEIGHT:
        ok = ok && value > 0.0 && value <= 5.0;
        want = "finite and in (0, 5] m";
        break;
    }
    if (!ok)
        return vtb_fail(c->err, VTB_E_INVALID, "coupler %s must be %s, got %g", name, want,
                        value);
    c->p[key] = value;
    c->err[0] = '\0';
    return VTB_OK;
}

int vtb_coupler_get(const vtb_coupler *c, int key, double *value)
{
    if (c == NULL) return VTB_E_NULL;
    if (value == NULL) return vtb_fail(c->err, VTB_E_NULL, "vtb_coupler_get: value is NULL");
    if (key < 0 || key >= VTB_COUPLER_NKEYS)
        return vtb_fail(c->err, VTB_E_KEY, "unknown coupler key %d", key);
    *value = c->p[key];
    return VTB_OK;
}

const char *vtb_coupler_errmsg(const vtb_coupler *c)
{
    return c == NULL ? VTB_NULL_HANDLE_MSG : c->err;
}
