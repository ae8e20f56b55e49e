/*
 * Private to the integrator: the track-bridge interaction state of a
 * prepared run (docs/MODEL.md section 11, docs/track-bridge.md): each
 * support's resistance law and its memory, the rail temperature, the
 * distributed rail loads, the rail responses and their envelope, and the
 * static solve.
 *
 * The solve.  The factored track matrix keeps one axial support stiffness
 * k_fac for every support (VTB_TRACK_KX1 for the linear track, the
 * unloaded elastic stiffness k_e of the track's law for a bilinear one),
 * so the track stays periodic and the stored point responses stay valid.
 * A support whose true law differs (it slips, it is loaded, it lies in a
 * zone of another law) adds the correction force
 *     g = k_fac (u - b) - f(u - b)
 * to the right-hand side on its axial DOF, f its law's elastic force with
 * the plastic slip of the start of the step (return mapping: elastic
 * trial, clipped to +-f_max).  g is iterated on the axial DOFs alone (they
 * do not couple with bending) by the stored axial point responses where
 * a sweep's changes are few and away from a free end, else by a solve of
 * the factor's axial band alone over the rows their responses reach above
 * round-off (a full solve if it has none), a fixed
 * point whose contraction is about |k - k_fac| g_x (g_x the axial
 * point compliance, ~1.6e-10 m/N at dt 2e-4: ~1e-2), until no support's g
 * changes by more than k_fac * VTBI_LAW_TOLERANCE.
 */
#ifndef VTB_RAIL_LAW_H
#define VTB_RAIL_LAW_H

#include "internal.h"
#include "sparse_solver.h"

/* m: the law iteration ends when no support's correction force changes
 * by more than k_fac times this, i.e. its plastic slip by about this. */
#define VTBI_LAW_TOLERANCE 1e-9
/* passes of the law iteration in a step before VTB_E_CONVERGENCE */
#define VTBI_LAW_MAX_PASSES 60
/* m: the static axial Newton ends when its correction is below this */
#define VTBI_STATIC_TOLERANCE 1e-11
#define VTBI_STATIC_MAX_ITERATIONS 400

struct vtbi_rail_load {
    double x0, x1, qx, qz, ramp;
    int moving;
};

/* What a vector of rail loads holds when it is one load's lumping by the
 * wholly covered elements' fast path on the long track (rail_loads.c):
 * those elements f0..f1 and the halves hz, hx each gives its end nodes
 * (valid 0: anything else). */
struct vtbi_lumped {
    int valid, f0, f1;
    double hz, hx;
};

struct vtbi_rail {
    int active;      /* anything of section 11 in use: the envelope runs */
    int envelope_on; /* the envelope is kept (active, or the host reset it) */
    int envelope_restart; /* the next update starts it afresh */
    double k_fac;    /* the factor's axial stiffness of every support */
    double EA, A;
    /* the law supports: those whose law is not the linear k_fac */
    int n_law;
    int *law_of_support; /* n_support: index into the law arrays, or -1 */
    int *law_support;    /* n_law: support index */
    int *law_dof;        /* axial free DOF */
    /* > 0: every support is a law support, law l is support l and its
     * axial DOF is law_dof[0] + l * law_stride (the sweeps' fast path) */
    int law_stride;
    int *sup_dof;        /* n_support: the axial DOF of every support */
    int sup_stride;      /* > 0: sup_dof[j] = sup_dof[0] + j * sup_stride */
    int *law_local;      /* 1: the stored axial response applies there */
    double *ke_u, *ke_l, *fm_u, *fm_l; /* elastic stiffness and limit, unloaded and loaded */
    double *kc, *fmc, *ikc;            /* stiffness, limit, 1 / stiffness as loaded now */
    double *up;                        /* committed plastic slip */
    /* the support has slipped since init: its return mapping went
     * plastic in a completed step or a static solve, or its force fell
     * to the unloaded limit (not the move of u_p that keeps the force
     * through a loaded/unloaded switch) */
    unsigned char *slipped;
    unsigned char *slip;               /* the iterate slips (the last sweep that saw it) */
    /* supports whose force fell to the limit at this step's start, and by
     * how much: the step integrates the support's force from before the
     * fall (Newmark's equation at t_n holds with it) */
    int n_jump;
    int *jump_law;
    double *jump_df;
    /* this step's switches, undone if the step fails (the state of the
     * last completed step stays what a host reads): the support, its slip
     * and committed correction before; the plastic work at the step's
     * start */
    int n_undo;
    int *undo_law;
    double *undo_up, *undo_g;
    double plastic_at_begin;
    double *g, *g_old;                 /* correction forces u_new and u carry */
    double *g_older;                   /* and the step before (the predictor) */
    double *dg;                        /* sweep scratch: the changes found */
    int *changed;                      /* sweep scratch: the supports changed */
    double *b_old;                     /* base x the committed state used */
    unsigned char *loaded;             /* loaded now (this step's) */
    int any_loaded_law;                /* some law has loaded != unloaded */
    /* support positions on the track (n_support) */
    double *support_x;
    /* base displacements of every support: the iterate's and the
     * committed state's */
    double *base_x, *base_z, *base_x_old;
    /* temperature: dT per element, the equivalent nodal forces
     * EA alpha dT (constant, a sparse list) and the constant of the
     * thermal strain energy */
    double *dT;
    double *th_el; /* EA alpha dT per element */
    double *Ne;    /* scratch: element forces */
    int n_th;
    int *th_dof;
    double *th_f;
    double th_energy;
    int uniform_dT; /* every element has the same dT */
    /* rail loads' nodal forces per free DOF now and at the last step,
     * zero outside lo..hi */
    double *rl_f, *rl_f_old;
    int rl_lo, rl_hi, rl_lo_old, rl_hi_old;
    struct vtbi_lumped lumped, lumped_old; /* what rl_f and rl_f_old hold */
    /* the supports (indices, unwrapped on the ring) the last sweep changed */
    int sweep_lo, sweep_hi;
    /* the loaded ranges of the last step (flags kept by their edges) */
    int n_ranges_prev, flags_valid;
    double range_lo_prev[65], range_hi_prev[65];
    /* envelope */
    double *smax, *smin, *urel_max;
    /* statics: K factored lazily, the axial Newton's scratch */
    vtb_spd *static_solver;
    int n_ax;     /* axial free DOFs in node order */
    int *ax_dof;  /* n_ax */
    int ax_cyclic;
    double *ax_work; /* 12 n_ax */
    /* the track factor's block that holds every axial DOF and nothing
     * else (the axial band: it couples with no bending DOF), or -1; and
     * the law iteration's scratch (n_dof + 1, zero between its uses): the
     * corrections' changes */
    int ax_block;
    double *ax_d;
    /* the rows of ax_block beyond which a response has decayed below
     * round-off (the band's decay^ax_reach <= 1e-17), or -1: the whole
     * band; and each law support's row in it */
    int ax_reach;
    int *law_row;
    int static_iterations; /* Newton iterations of the last static solve */
};

typedef struct vtb_integrator vtb_integrator;
struct vtbi_step;

/* init: build the state after the track is prepared (the support nodes
 * known, before the static equilibrium); free it with the rest */
VTB_HIDDEN int vtbi_rail_prepare(vtb_integrator *it);
VTB_HIDDEN void vtbi_rail_release(vtb_integrator *it);
/* Init's start of the envelope (the static state). */
VTB_HIDDEN void vtbi_rail_envelope_start(vtb_integrator *it);

/* Static right-hand side additions of section 11: temperature and the
 * rail loads at time t (ramped; ramp_off: full value). */
VTB_HIDDEN void vtbi_rail_add_thermal(const vtb_integrator *it, double *rhs);
VTB_HIDDEN void vtbi_rail_loads_at(vtb_integrator *it, double t, int ramp_off);
VTB_HIDDEN void vtbi_rail_add_loads(const vtb_integrator *it, double *rhs);
VTB_HIDDEN void vtbi_rail_add_corrections(const vtb_integrator *it, double *rhs);

/* Statics on the track's K: u holds K^-1 rhs on entry; the axial DOFs
 * are replaced by the equilibrium under the supports' true laws (rhs's
 * axial part the loads), and the law state takes it in (plastic work
 * f_max |du_p| into *work if not NULL). */
VTB_HIDDEN int vtbi_rail_static_axial(vtb_integrator *it, const double *rhs, double *u,
                                      double *work);

/* The step: loaded flags and transitions, rail loads at t1 (begin); the
 * law iteration on u_new (sweep: 0 settled, 1 changed locally, 2 a full
 * solve is wanted; all: check every support, else those the last sweep's
 * changes reached); commit (energy, memory); envelope. */
VTB_HIDDEN void vtbi_rail_begin(vtb_integrator *it, double t1);
/* The loaded flags at time t1 (ramp_off: every rail load at full value)
 * and the switch of the supports whose flag changes. */
VTB_HIDDEN void vtbi_rail_update_loaded(vtb_integrator *it, double t1, int ramp_off);
/* Init's start of the law state (after the linear static solve, before
 * the static axial one): the rail loads at t = 0 and the supports loaded
 * then, which take the loaded law with no slip (the rail has no history:
 * no force is kept). */
VTB_HIDDEN void vtbi_rail_start(vtb_integrator *it);
VTB_HIDDEN int vtbi_rail_sweep(vtb_integrator *it, int all);
VTB_HIDDEN void vtbi_rail_commit(vtb_integrator *it);
/* The supports whose force fell to the limit at the step's start (or in
 * a static solve's switch) have slipped; the list is emptied. */
VTB_HIDDEN void vtbi_rail_take_falls(vtb_integrator *it);
/* A step failed after its begin: undo its loaded/unloaded switches, so
 * the committed state is the last completed step's again. */
VTB_HIDDEN void vtbi_rail_abandon(vtb_integrator *it);
VTB_HIDDEN void vtbi_rail_envelope_update(vtb_integrator *it);

/* Energy: the correction of the elastic energy (law supports' springs,
 * thermal strain) to add to 1/2 u' K u. */
VTB_HIDDEN double vtbi_rail_elastic_correction(const vtb_integrator *it);

/* The longitudinal force support j (law index l) carries of the state
 * read: k_fac u + c v - bf - g. */
VTB_HIDDEN double vtbi_rail_support_correction(const vtb_integrator *it, int j);

/* Zero the supports' base displacements over the free DOFs lo..hi (the
 * base-force span), and the supports lo..hi of a DOF span (both ends
 * support DOFs) into *j0, *j1. */
VTB_HIDDEN void vtbi_rail_clear_base(vtb_integrator *it, int lo, int hi);
VTB_HIDDEN void vtbi_rail_support_span(const vtb_integrator *it, int lo, int hi, int *j0, int *j1);

/* The support index of free DOF r's node, or -1. */
VTB_HIDDEN int vtbi_support_of_dof(const vtb_integrator *it, int r);

#endif
