/*
 * test_track_history: the track's Newmark history that a step's update
 * leaves ready for the next step (lib/integrator/track_newmark.c) against
 * the one the step computes from the state when it is not ready.
 *
 * For rings and long tracks of an even and an odd number of free nodes,
 * a finer mesh, a Newmark other than the default (a3, a4 not 1), free
 * ends and Rayleigh damping (the last two keep the step's own history): after every step the ready history is bit for bit
 * the one vtbi_track_history computes from the state, and rhs holds it
 * when the integrator says so; a second integrator whose history is
 * forced to be computed at every step's start ends with the same state,
 * bit for bit, through host support motion, vtb_integrator_solve_static
 * (a host write of the state, which must drop the ready history) and a
 * reset.
 */
#include <stdio.h>
#include <string.h>

#include "integrator_impl.h"
#include "vtb_check.h"
#include "vtbrake.h"

struct setup {
    const char *name;
    int kind;
    double length, per_span, ar, free_ends;
    double beta; /* with gamma 0.55; 0: the default Newmark (1/4, 1/2) */
    int fused; /* whether the update is to leave the history ready */
};

static vtb_integrator *make(const struct setup *s, vtb_vehicle *v, vtb_contact *c)
{
    vtb_track *t = NULL;
    vtb_integrator *it = NULL;
    vtb_track_create(s->kind, &t);
    if (s->length > 0.0) vtb_track_set(t, VTB_TRACK_LENGTH, s->length);
    if (s->per_span > 0.0) vtb_track_set(t, VTB_TRACK_ELEMENTS_PER_SPAN, s->per_span);
    if (s->ar != 0.0) vtb_track_set(t, VTB_TRACK_AR, s->ar);
    if (s->free_ends != 0.0) vtb_track_set(t, VTB_TRACK_FREE_ENDS, s->free_ends);
    vtb_integrator_create(v, t, c, &it);
    vtb_track_free(t);
    if (s->beta > 0.0) /* a3, a4 not 1: the update's general form */
        CHECK_TRUE("beta and gamma set",
                   vtb_integrator_set_option(it, VTB_OPT_BETA, s->beta) == VTB_OK &&
                       vtb_integrator_set_option(it, VTB_OPT_GAMMA, 0.55) == VTB_OK);
    return it;
}

/* Bits of the track state that differ between two integrators. */
static int state_differs(const vtb_integrator *a, const vtb_integrator *b)
{
    const size_t bytes = (size_t)a->tp.fe.n_dof * sizeof(double);
    return memcmp(a->ts.u, b->ts.u, bytes) != 0 || memcmp(a->ts.ud, b->ts.ud, bytes) != 0 ||
           memcmp(a->ts.udd, b->ts.udd, bytes) != 0 ||
           memcmp(&a->en, &b->en, sizeof a->en) != 0;
}

/* The ready history against the one computed from the state. */
static void check_ready(const struct setup *s, vtb_integrator *it, double *keep, int step)
{
    const int n = it->tp.fe.n_dof;
    const size_t bytes = (size_t)n * sizeof(double);
    char name[160];
    snprintf(name, sizeof name, "%s step %d: history ready", s->name, step);
    CHECK_INT_Q(name, it->ts.hist_ready, s->fused);
    if (!it->ts.hist_ready) return;
    snprintf(name, sizeof name, "%s step %d: rhs holds the history", s->name, step);
    CHECK_TRUE_Q(name, it->ts.rhs_is_hist && memcmp(it->ts.rhs, it->ts.rhs_hist, bytes) == 0);
    memcpy(keep, it->ts.rhs_hist, bytes);
    vtbi_track_history(it);
    snprintf(name, sizeof name, "%s step %d: ready history = computed, bit for bit", s->name,
             step);
    CHECK_TRUE_Q(name, memcmp(keep, it->ts.rhs_hist, bytes) == 0);
}

static void run(const struct setup *s, vtb_vehicle *v, vtb_contact *c)
{
    vtb_integrator *a = make(s, v, c), *b = make(s, v, c);
    char name[160];
    snprintf(name, sizeof name, "%s: init", s->name);
    CHECK_TRUE(name, vtb_integrator_init(a) == VTB_OK && vtb_integrator_init(b) == VTB_OK);
    double keep[4096];
    CHECK_TRUE("the track fits the test's buffer", a->tp.fe.n_dof <= 4096);
    if (a->tp.fe.n_dof > 4096) return;
    const double z[2] = {1e-4, -2e-4}, zero[2] = {0.0, 0.0};
    int ok = 1;
    for (int pass = 0; pass < 2; ++pass) { /* the second after a reset */
        for (int k = 1; k <= 120; ++k) {
            if (k == 30) { /* the host moves two supports' bases */
                for (int w = 0; w < 2; ++w) {
                    vtb_integrator *it = w == 0 ? a : b;
                    ok &= vtb_integrator_update_support_motion(it, 5, 2, z, zero, zero, zero) ==
                          VTB_OK;
                }
            }
            if (k == 60) { /* the host writes the state */
                ok &= vtb_integrator_solve_static(a) == VTB_OK &&
                      vtb_integrator_solve_static(b) == VTB_OK;
                snprintf(name, sizeof name, "%s: solve_static drops the ready history", s->name);
                CHECK_INT(name, a->ts.hist_ready + a->ts.rhs_is_hist, 0);
            }
            b->ts.hist_ready = b->ts.rhs_is_hist = 0; /* b: the history at the step's start */
            ok &= vtb_integrator_step(a, 1) == VTB_OK && vtb_integrator_step(b, 1) == VTB_OK;
            check_ready(s, a, keep, k);
        }
        snprintf(name, sizeof name, "%s (pass %d): ready history = computed: same state", s->name,
                 pass);
        CHECK_TRUE(name, ok && !state_differs(a, b));
        vtb_integrator_reset(a);
        vtb_integrator_reset(b);
        snprintf(name, sizeof name, "%s: reset drops the ready history", s->name);
        CHECK_INT(name, a->ts.hist_ready + a->ts.rhs_is_hist, 0);
    }
    vtb_integrator_free(a);
    vtb_integrator_free(b);
}

int main(void)
{
    vtb_vehicle *v = NULL;
    vtb_contact *c = NULL;
    vtb_vehicle_create(&v);
    vtb_contact_create(&c);
    const struct setup setups[] = {
        {"ring, 200 nodes", VTB_TRACK_CIRCULAR, 0.0, 0.0, 0.0, 0.0, 0.0, 1},
        {"ring, 201 nodes", VTB_TRACK_CIRCULAR, 120.6, 0.0, 0.0, 0.0, 0.0, 1},
        {"ring, 2 elements a span", VTB_TRACK_CIRCULAR, 60.0, 2.0, 0.0, 0.0, 0.0, 1},
        {"ring, beta 0.3, gamma 0.55", VTB_TRACK_CIRCULAR, 0.0, 0.0, 0.0, 0.0, 0.3, 1},
        {"long, 199 free nodes", VTB_TRACK_LONG, 120.0, 0.0, 0.0, 0.0, 0.0, 1},
        {"long, 200 free nodes", VTB_TRACK_LONG, 120.6, 0.0, 0.0, 0.0, 0.0, 1},
        {"long, free ends", VTB_TRACK_LONG, 120.0, 0.0, 0.0, 1.0, 0.0, 0},
        {"ring, Rayleigh damping", VTB_TRACK_CIRCULAR, 0.0, 0.0, 2.0, 0.0, 0.0, 0},
    };
    for (size_t k = 0; k < sizeof setups / sizeof setups[0]; ++k) run(&setups[k], v, c);
    vtb_contact_free(c);
    vtb_vehicle_free(v);
    return check_summary("test_track_history");
}
