/*
 * uic_cases - the UIC 774-3 Appendix D test cases (E1-3, E4-6, G1-3, G4-6;
 * data as docs/MODEL.md section 11 reproduces them) run with libvtbrake's
 * track (zero cars, bilinear resistance, rail loads, solve_static) and a
 * libvtbstruct deck coupled strongly (vtbs_coupling_solve_static).
 *
 *   uic_cases CASE [--step M] [--no-restart]   CASE: E1-3 | E4-6 | G1-3 | G4-6
 *
 * --no-restart: the coupled iteration without vtbs_coupling_set_restart
 * (each iterate's track solve carries the plastic slip on: path-dependent).
 *
 * Three analyses, each printed as one line of key=value pairs:
 *   temperature  deck +35 K, rail +50 K, unloaded resistance everywhere;
 *   braking      from the unloaded state: braking 20 kN/m (forward in E1-3
 *                and G1-3, backward in E4-6 and G4-6) with 80 kN/m
 *                vertical over 300 m (the loaded resistance under it), the
 *                envelope over the train positions;
 *   staged       temperature first, then the train at each position from
 *                that state (the codes' staged analysis), the envelope.
 * Train positions: the head from the deck's first end to 90 m past its
 * far end (E1-3, G1-3; mirrored for the reversed cases), every --step m
 * (10 m by default).
 * Figures: the additional rail stress (the rail's stress less the
 * restrained -E alpha dT_rail), largest tension and compression, MPa; the
 * fixed bearing's force on the deck, whole structure, kN (largest |.|, with
 * its sign); the largest |rail - deck| over the deck's supports, mm; the
 * deck ends' largest |u| at the rail level, mm; coupled iterations.
 *
 * Assumed where MODEL.md's summary is silent (and stated in
 * docs/structures.md): E = 2.1e11 Pa for the rail and the deck; UIC 60
 * rail A = 7.67e-3 m^2 per rail; alpha 1.2e-5 (rail), 1.0e-5 (deck);
 * vertical bearing stiffness 1e11 N/m, rigid pier under the fixed bearing
 * (its 600 MN/m is the bearing-and-pier stiffness); share 0.5.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtbrake.h"
#include "vtbstruct.h"

#define E_STEEL 2.1e11
#define A_RAIL 7.67e-3
#define EMB 300.0

static void die(const char *what, const char *msg)
{
    fprintf(stderr, "uic_cases: %s: %s\n", what, msg);
    exit(1);
}
#define VMUST(it, call) \
    do { int st_ = (call); if (st_ != VTB_OK) die(#call, vtb_integrator_errmsg(it)); } while (0)
#define TMUST(call) \
    do { int st_ = (call); if (st_ != VTB_OK) die(#call, vtb_strerror(st_)); } while (0)
#define SMUST(c, call) \
    do { int st_ = (call); if (st_ != VTBS_OK) die(#call, vtbs_coupling_errmsg(c)); } while (0)

struct result {
    double s_max, s_min, bearing, rel, end;
    int iters;
};

struct model {
    double span;
    int reversed;
    vtb_track *track;
    vtb_integrator *it;
    vtbs_deck *deck;
    vtbs_coupling *c;
    int n_nodes;
    double *x, *N, *stress;
};

static void build(struct model *m, double rail_dT)
{
    TMUST(vtb_track_create(VTB_TRACK_LONG, &m->track));
    TMUST(vtb_track_set(m->track, VTB_TRACK_LENGTH, 2.0 * EMB + m->span));
    TMUST(vtb_track_set(m->track, VTB_TRACK_E, E_STEEL));
    TMUST(vtb_track_set(m->track, VTB_TRACK_A, A_RAIL));
    TMUST(vtb_track_set(m->track, VTB_TRACK_ALPHA, 1.2e-5));
    TMUST(vtb_track_set(m->track, VTB_TRACK_RAIL_TEMPERATURE_CHANGE, rail_dT));
    TMUST(vtb_track_set_resistance(m->track, VTB_RESISTANCE_BILINEAR, 2e-3, 2e4, 6e4));
    TMUST(vtb_integrator_create_train(0, NULL, NULL, m->track, NULL, &m->it));
    if (vtbs_deck_create(EMB, 1, &m->span, 1, &m->deck) != VTBS_OK) die("deck", "create");
    vtbs_deck_set(m->deck, VTBS_EA, E_STEEL * 0.74);
    vtbs_deck_set(m->deck, VTBS_EI, E_STEEL * 2.59);
    vtbs_deck_set(m->deck, VTBS_MASS, 2e4);
    vtbs_deck_set(m->deck, VTBS_RAIL_ABOVE_NA, 1.21);
    vtbs_deck_set(m->deck, VTBS_BEARINGS_BELOW_NA, 4.79);
    vtbs_deck_set(m->deck, VTBS_SHARE, 0.5);
    vtbs_deck_set(m->deck, VTBS_ALPHA, 1e-5);
    vtbs_deck_set(m->deck, VTBS_ELEMENT_LENGTH, 0.6);
    if (vtbs_deck_add_bearing(m->deck, 0, 0, VTBS_BEARING_FIXED, 6e8, 1e11, INFINITY, NULL) ||
        vtbs_deck_add_bearing(m->deck, 1, 0, VTBS_BEARING_SLIDING, 0.0, 1e11, INFINITY, NULL))
        die("deck", vtbs_deck_errmsg(m->deck));
    if (vtbs_coupling_create(m->it, m->track, 1, &m->deck, &m->c) != VTBS_OK) die("coupling", "create");
    VMUST(m->it, vtb_integrator_init(m->it));
    VMUST(m->it, vtb_integrator_rail_node_count(m->it, &m->n_nodes));
    m->x = malloc((size_t)m->n_nodes * sizeof(double));
    m->N = malloc((size_t)m->n_nodes * sizeof(double));
    m->stress = malloc((size_t)m->n_nodes * sizeof(double));
}

static void destroy(struct model *m)
{
    vtbs_coupling_free(m->c);
    vtbs_deck_free(m->deck);
    vtb_integrator_free(m->it);
    vtb_track_free(m->track);
    free(m->x), free(m->N), free(m->stress);
}

/* Fold the present state into r (the additional stress less s0). */
static void take(struct model *m, double s0, struct result *r, int first)
{
    VMUST(m->it, vtb_integrator_get_rail_range(m->it, 0, m->n_nodes, m->x, m->N, m->stress));
    double smax = -INFINITY, smin = INFINITY;
    for (int i = 0; i < m->n_nodes; ++i) {
        double s = m->stress[i] - s0;
        smax = fmax(smax, s);
        smin = fmin(smin, s);
    }
    double fx = 0.0, end = 0.0, rel = 0.0;
    vtbs_deck_bearing_force(m->deck, 0, &fx, NULL);
    /* this state's relative and end displacement (the coupling's envelope
     * runs since its creation) */
    vtbs_coupling_reset_envelope(m->c);
    int it = 0;
    (void)it;
    double u0, u1;
    vtbs_deck_displacement(m->deck, EMB, 1.21, &u0, NULL, NULL);
    vtbs_deck_displacement(m->deck, EMB + m->span, 1.21, &u1, NULL, NULL);
    end = fmax(fabs(u0), fabs(u1));
    int first_s, count;
    vtbs_coupling_support_range(m->c, 0, &first_s, &count);
    double *ur = malloc((size_t)count * sizeof(double));
    VMUST(m->it, vtb_integrator_get_support_slip_range(m->it, first_s, count, ur, NULL, NULL));
    for (int s = 0; s < count; ++s) rel = fmax(rel, fabs(ur[s]));
    free(ur);
    if (first) {
        r->s_max = smax, r->s_min = smin, r->bearing = fx, r->rel = rel, r->end = end;
        return;
    }
    r->s_max = fmax(r->s_max, smax);
    r->s_min = fmin(r->s_min, smin);
    if (fabs(fx) > fabs(r->bearing)) r->bearing = fx;
    r->rel = fmax(r->rel, rel);
    r->end = fmax(r->end, end);
}

/* The restart of every coupled iteration (vtbs_coupling_set_restart): the
 * integrator back to the state before this stage: reset, the previous
 * stage's base motion (if any) before init, init, this stage's load. */
struct restart {
    struct model *m;
    int first, count, use_b1, has_load;
    double *b1x, *b1z;
    double lb, le, qx, qz;
};

static int restart(void *user)
{
    struct restart *r = user;
    vtb_integrator *it = r->m->it;
    if (vtb_integrator_reset(it) != VTB_OK) return 1;
    if (vtb_integrator_clear_rail_loads(it) != VTB_OK) return 1;
    if (vtb_integrator_set_support_motion(it, 0, 0, NULL, NULL, NULL, NULL) != VTB_OK) return 1;
    if (r->use_b1 && vtb_integrator_update_support_motion(it, r->first, r->count, r->b1z, NULL,
                                                          r->b1x, NULL) != VTB_OK)
        return 1;
    if (vtb_integrator_init(it) != VTB_OK) return 1;
    if (r->has_load &&
        vtb_integrator_add_rail_load(it, r->lb, r->le, r->qx, r->qz, 0, 0.0, NULL) != VTB_OK)
        return 1;
    return 0;
}

static int coupled(struct model *m)
{
    int iters = 0;
    SMUST(m->c, vtbs_coupling_solve_static(m->c, 1e-9, 5000, &iters));
    return iters;
}

/* The train at every position (the envelope into r): staged != 0 from the
 * temperature state (stage 1), else from the unloaded state. */
static void passage(struct model *m, struct restart *rr, int staged, int restart_on, int n_pos,
                    double step, double s0, struct result *r)
{
    const double L = 300.0, x0 = EMB, x1 = EMB + m->span;
    r->iters = 0;
    rr->use_b1 = staged;
    rr->has_load = 1;
    for (int p = 0; p < n_pos; ++p) {
        double head = m->reversed ? x1 - p * step : x0 + p * step;
        rr->lb = m->reversed ? head : head - L, rr->le = m->reversed ? head + L : head;
        if (!restart_on) {
            if (p > 0) {
                VMUST(m->it, vtb_integrator_reset(m->it));
                SMUST(m->c, vtbs_coupling_reset(m->c));
                VMUST(m->it, vtb_integrator_clear_rail_loads(m->it));
                VMUST(m->it, vtb_integrator_init(m->it));
                if (staged) coupled(m);
            }
            VMUST(m->it, vtb_integrator_add_rail_load(m->it, rr->lb, rr->le, rr->qx, rr->qz, 0, 0.0, NULL));
        }
        int k = coupled(m);
        r->iters = k > r->iters ? k : r->iters;
        take(m, s0, r, p == 0);
    }
}

static void print(const char *name, const char *analysis, const struct result *r)
{
    printf("case=%s analysis=%s stress_max_MPa=%.4f stress_min_MPa=%.4f bearing_kN=%.3f "
           "relative_mm=%.4f deck_end_mm=%.4f iterations=%d\n",
           name, analysis, 1e-6 * r->s_max, 1e-6 * r->s_min, 1e-3 * r->bearing, 1e3 * r->rel,
           1e3 * r->end, r->iters);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: uic_cases E1-3|E4-6|G1-3|G4-6 [--step M]\n");
        return 2;
    }
    struct model m;
    memset(&m, 0, sizeof m);
    const char *name = argv[1];
    if (strcmp(name, "E1-3") == 0) m.span = 60.0, m.reversed = 0;
    else if (strcmp(name, "E4-6") == 0) m.span = 60.0, m.reversed = 1;
    else if (strcmp(name, "G1-3") == 0) m.span = 90.0, m.reversed = 0;
    else if (strcmp(name, "G4-6") == 0) m.span = 90.0, m.reversed = 1;
    else {
        fprintf(stderr, "uic_cases: unknown case %s\n", name);
        return 2;
    }
    double step = 10.0;
    int restart_on = 1;
    for (int a = 2; a < argc; ++a) {
        if (strcmp(argv[a], "--step") == 0 && a + 1 < argc) step = atof(argv[++a]);
        else if (strcmp(argv[a], "--no-restart") == 0) restart_on = 0;
    }
    const double rail_dT = getenv("UIC_RAIL_DT") ? atof(getenv("UIC_RAIL_DT")) : 50.0, s_rail = -E_STEEL * 1.2e-5 * rail_dT;
    const double qx = m.reversed ? -2e4 : 2e4, qz = 8e4;
    int n_pos = (int)floor((m.span + 90.0) / step + 1e-9) + 1;

    /* temperature alone (and the stage 1 of the staged analysis) */
    struct result rt, rb, rs;
    struct restart rr;
    memset(&rr, 0, sizeof rr);
    build(&m, rail_dT);
    rr.m = &m;
    rr.qx = qx, rr.qz = qz;
    vtbs_coupling_support_range(m.c, 0, &rr.first, &rr.count);
    rr.b1x = malloc((size_t)rr.count * sizeof(double));
    rr.b1z = malloc((size_t)rr.count * sizeof(double));
    if (restart_on) vtbs_coupling_set_restart(m.c, restart, &rr);
    vtbs_deck_set(m.deck, VTBS_TEMPERATURE_CHANGE, 35.0);
    rt.iters = coupled(&m);
    take(&m, s_rail, &rt, 1);
    print(name, "temperature", &rt);
    vtbs_coupling_get_motion(m.c, 0, rr.b1x, rr.b1z);
    const struct result r_temp = rt;
    (void)r_temp;
    /* staged: from the temperature state at every position */
    passage(&m, &rr, 1, restart_on, n_pos, step, s_rail, &rs);
    print(name, "staged", &rs);
    destroy(&m);

    /* braking alone: no temperature, every position from the unloaded state */
    build(&m, 0.0);
    rr.m = &m;
    rr.use_b1 = 0;
    if (restart_on) vtbs_coupling_set_restart(m.c, restart, &rr);
    passage(&m, &rr, 0, restart_on, n_pos, step, 0.0, &rb);
    print(name, "braking", &rb);
    destroy(&m);
    free(rr.b1x);
    free(rr.b1z);
    return 0;
}
