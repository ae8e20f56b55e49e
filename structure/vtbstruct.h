/*
 * vtbstruct.h - libvtbstruct, the reference structure model that ships with
 * libvtbrake's tools (issue 25).  It is NOT part of libvtbrake: the library
 * stays vehicle + track, and this small second library is a host, written
 * on libvtbrake's public support calls only (docs/bridge.md), that any
 * program (C, or Python through ctypes) can use instead of writing its own.
 *
 * The model (docs/structures.md):
 * - A deck: spans of given lengths from chainage x_begin, continuous over
 *   its piers or simply supported span by span (a joint at each pier).
 *   Euler-Bernoulli beam elements with axial and bending DOFs (u, w up,
 *   theta = dw/dx at each node; linear axial and Hermite cubic bending
 *   shape functions, consistent mass), EA, EI, mass per metre, Rayleigh
 *   damping (the damping ratio at two frequencies).
 * - Bearings at piers 0..n_spans: fixed (longitudinal spring kx in series
 *   with its pier's stiffness) or sliding (no longitudinal force), each
 *   with a vertical spring kz.  Bearings sit e below the neutral axis: a
 *   bearing sees u + e theta.
 * - A uniform deck temperature change dT with alpha (strain alpha dT).
 * - The rail's supports lie h above the neutral axis: their base moves by
 *   u - h theta longitudinally and w vertically, and a support force enters
 *   the beam at that level.
 * - share: the part of the structure that one rail's supports load
 *   (libvtbrake models one rail; 0.5 for a single-track deck).  Every datum
 *   is given for the WHOLE structure (EA, EI, mass, bearings, piers, point
 *   loads); the model is that share of it, so displacements are those of
 *   the whole structure and every force reported (bearing forces) is for
 *   the whole structure.
 *
 * Units SI.  Chainage x increases forward (+x, libvtbrake's direction of
 * travel); w and vertical forces up unless said otherwise.  Every fallible
 * function returns VTBS_OK (0) or a negative VTBS_E_* code, and a message
 * (vtbs_deck_errmsg, vtbs_coupling_errmsg).  Handles are not thread-safe;
 * distinct handles may be used from distinct threads.
 */
#ifndef VTBSTRUCT_H
#define VTBSTRUCT_H

#include <stdint.h>

#include "vtbrake.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(VTBS_BUILDING_LIBRARY)
#define VTBS_API __declspec(dllexport)
#elif defined(__GNUC__) && defined(VTBS_BUILDING_LIBRARY)
#define VTBS_API __attribute__((visibility("default")))
#else
#define VTBS_API
#endif

#define VTBS_VERSION_MAJOR 0
#define VTBS_VERSION_MINOR 1

/** Most spans of one deck; most bearings of one deck. */
#define VTBS_MAX_SPANS 32
#define VTBS_MAX_BEARINGS 66

enum vtbs_status {
    VTBS_OK = 0,
    VTBS_E_NULL = -1,        /**< a required pointer was NULL */
    VTBS_E_INVALID = -2,     /**< an argument value is invalid */
    VTBS_E_KEY = -3,         /**< unknown key */
    VTBS_E_RANGE = -4,       /**< index or chainage out of range */
    VTBS_E_NOMEM = -5,       /**< out of memory */
    VTBS_E_STATE = -6,       /**< not allowed in the handle's state */
    VTBS_E_SINGULAR = -7,    /**< the structure is not restrained (matrix not SPD) */
    VTBS_E_CONVERGENCE = -8, /**< the coupled static iteration did not converge */
    VTBS_E_LIBRARY = -9      /**< a libvtbrake call failed (its message is quoted) */
};

/** The name of a status code (static string). */
VTBS_API const char *vtbs_strerror(int status);

/* ------------------------------------------------------------------------ */
/* Deck                                                                     */
/* ------------------------------------------------------------------------ */

typedef struct vtbs_deck vtbs_deck;

enum vtbs_deck_key {
    VTBS_EA = 0,                 /**< axial stiffness, N (whole structure) */
    VTBS_EI = 1,                 /**< bending stiffness, N m^2 (whole structure) */
    VTBS_MASS = 2,               /**< mass per metre, kg/m (whole structure) */
    VTBS_DAMPING_RATIO = 3,      /**< Rayleigh damping ratio (0.02) */
    VTBS_DAMPING_F1 = 4,         /**< first frequency of the ratio, Hz (2) */
    VTBS_DAMPING_F2 = 5,         /**< second frequency of the ratio, Hz (30) */
    VTBS_RAIL_ABOVE_NA = 6,      /**< h: rail support level above the neutral axis, m (0) */
    VTBS_BEARINGS_BELOW_NA = 7,  /**< e: bearing level below the neutral axis, m (0) */
    VTBS_SHARE = 8,              /**< the share one rail loads, (0, 1] (0.5) */
    VTBS_TEMPERATURE_CHANGE = 9, /**< uniform deck temperature change, K (0) */
    VTBS_ALPHA = 10,             /**< deck thermal expansion, 1/K (1e-5) */
    VTBS_ELEMENT_LENGTH = 11     /**< largest beam element, m (0.6); each span is cut into equal ones */
};

enum vtbs_bearing_kind {
    VTBS_BEARING_FIXED = 0,  /**< longitudinal spring kx in series with the pier */
    VTBS_BEARING_SLIDING = 1 /**< no longitudinal force */
};

/**
 * A deck of n_spans spans (1..VTBS_MAX_SPANS, each > 0 m) from chainage
 * x_begin; continuous != 0: one beam over every pier, 0: each span its own
 * beam (a joint at every interior pier).  Defaults: EA 3.5e11 N, EI 1e12
 * N m^2, mass 2e4 kg/m (set them), the rest as enum vtbs_deck_key says; no
 * bearing.  *out is NULL on failure.
 */
VTBS_API int vtbs_deck_create(double x_begin, int n_spans, const double *spans, int continuous,
                              vtbs_deck **out);
/** Free a deck (NULL is a no-op).  Free its couplings first. */
VTBS_API void vtbs_deck_free(vtbs_deck *deck);
/** Set a datum (enum vtbs_deck_key): finite; EA, EI, mass, element length
 *  > 0; damping ratio in [0, 1); frequencies > 0; share in (0, 1]; h, e
 *  >= 0; alpha >= 0.  The temperature may change at any time (it acts at
 *  the next solve or step); the others before the deck is coupled or
 *  solved (VTBS_E_STATE after). */
VTBS_API int vtbs_deck_set(vtbs_deck *deck, int key, double value);
VTBS_API int vtbs_deck_get(const vtbs_deck *deck, int key, double *value);
/**
 * A bearing at pier `pier` (0 .. n_spans: 0 the deck's first end).  side:
 * on a deck with joints, which span's end it carries at an interior pier,
 * -1 the span behind (ending there), +1 the span ahead; 0 where there is
 * only one (the deck's ends, every pier of a continuous deck).  kind
 * (enum vtbs_bearing_kind).  kx > 0 N/m (fixed; ignored when sliding), kz
 * > 0 N/m, pier_kx > 0 N/m or INFINITY (a rigid pier): the pier top's
 * longitudinal stiffness, in series with kx.  All for the whole structure.
 * Its index into *index if not NULL.  Before the deck is coupled or solved.
 * Each beam needs a fixed bearing and two vertical ones (VTBS_E_SINGULAR
 * at the first solve otherwise).
 */
VTBS_API int vtbs_deck_add_bearing(vtbs_deck *deck, int pier, int side, int kind, double kx,
                                   double kz, double pier_kx, int *index);
VTBS_API int vtbs_deck_bearing_count(const vtbs_deck *deck, int *n);
/** The deck's chainages: first end, last end. */
VTBS_API int vtbs_deck_extent(const vtbs_deck *deck, double *x_begin, double *x_end);

/** A point load on the deck for its own statics and dynamics (whole
 *  structure): fx N forward at `level` m above the neutral axis, fz N
 *  DOWN, at chainage x on the deck (a joint's chainage: the span behind).
 *  Constant in time. */
VTBS_API int vtbs_deck_add_load(vtbs_deck *deck, double x, double fx, double fz, double level);
VTBS_API int vtbs_deck_clear_loads(vtbs_deck *deck);

/** The deck alone: static equilibrium under its point loads and
 *  temperature (no track).  The state becomes that equilibrium, at rest. */
VTBS_API int vtbs_deck_solve_static(vtbs_deck *deck);

/** Displacement at chainage x on the deck and `level` m above the neutral
 *  axis (h for the rail's support level, -e for the bearings'): u forward,
 *  w up, theta = dw/dx.  Any output may be NULL. */
VTBS_API int vtbs_deck_displacement(const vtbs_deck *deck, double x, double level, double *u,
                                    double *w, double *theta);
/** Axial force N (tension positive, N = EA (du/dx - alpha dT)) and bending
 *  moment M (sagging positive), whole structure, at chainage x. */
VTBS_API int vtbs_deck_section_force(const vtbs_deck *deck, double x, double *N, double *M);
/** The force of bearing `index` on the deck, whole structure: fx N
 *  (positive forward, +x), fz N (positive up).  Any output may be NULL. */
VTBS_API int vtbs_deck_bearing_force(const vtbs_deck *deck, int index, double *fx, double *fz);
/** The lowest natural frequency of the deck on its bearings, Hz, by
 *  inverse iteration from a vertical half sine (prepares the deck): the
 *  first vertical bending frequency, unless the deck's longitudinal mode on
 *  its fixed bearings is lower (sqrt(kx / total mass) / 2 pi). */
VTBS_API int vtbs_deck_first_frequency(vtbs_deck *deck, double *f1);
/**
 * The deck's energy account in a coupled run, J, of the MODEL (the share:
 * one rail's part, as libvtbrake's energies are): energy = 1/2 v'Mv +
 * 1/2 q'Kq now (bearings included); dissipated by its Rayleigh damping;
 * work of every load on it (supports, point loads, temperature) and of the
 * supports' forces alone; residual = energy - energy at the start +
 * dissipated - work, which Newmark's average acceleration keeps at
 * round-off.  The account starts at vtbs_coupling_create,
 * vtbs_coupling_solve_static and vtbs_coupling_reset (the state then taken
 * as in equilibrium).  Any output may be NULL.  The coupled system's
 * balance is not this residual plus libvtbrake's: libvtbrake counts the
 * pads' energy from fixed ground (1/2 k u^2) and VTB_Q_ENERGY_BASE_WORK as
 * the base's force terms' work on the rail's absolute displacement, so the
 * two accounts meet only with the pads' k u b terms (docs/structures.md).
 */
VTBS_API int vtbs_deck_energy(vtbs_deck *deck, double *energy, double *dissipated, double *work,
                              double *support_work, double *residual);
/** The last error's message (empty if none). */
VTBS_API const char *vtbs_deck_errmsg(const vtbs_deck *deck);

/* ------------------------------------------------------------------------ */
/* Coupling to a libvtbrake integrator                                      */
/* ------------------------------------------------------------------------ */

typedef struct vtbs_coupling vtbs_coupling;

/**
 * Couple n decks (1..64, not overlapping) to a LONG-track integrator, by
 * its public support calls only.  Before or after init.  A deck takes every
 * support with x_begin <= x_s <= x_end (tolerance 1e-9 m); a support at a
 * chainage two decks share goes to the one behind (docs/bridge.md's rule).
 * The supports' base motion of each deck is set from the deck's state at
 * once (update_support_motion), so a coupling made before init is init's
 * deflected start.  The decks and the integrator must outlive the coupling;
 * a deck belongs to at most one coupling.  *out NULL on failure.
 *
 * The static iteration's stiffness shift (vtbs_coupling_solve_static) is
 * the track's largest elastic support stiffness: VTB_TRACK_KX1 for the
 * linear law, else max(unloaded, loaded) * spacing / 2 / u0 of the track's
 * law (one rail), and VTB_TRACK_KZ1 vertically; `track` is the track the
 * integrator was made from (read once).
 */
VTBS_API int vtbs_coupling_create(vtb_integrator *integrator, const vtb_track *track, int n,
                                  vtbs_deck *const *decks, vtbs_coupling **out);
/** Free (NULL is a no-op); removes its iteration callback if it set one. */
VTBS_API void vtbs_coupling_free(vtbs_coupling *coupling);
/** Every deck back to rest, undeflected (the state of a new deck), its
 *  supports' base motion handed over: with vtb_integrator_reset before
 *  it, the next init starts the coupled system afresh (a staged analysis
 *  at another train position).  The envelope is kept. */
VTBS_API int vtbs_coupling_reset(vtbs_coupling *coupling);
/** Override the static iteration's shifts (N/m per support; > 0): use the
 *  largest elastic stiffness of any zone's law. */
VTBS_API int vtbs_coupling_set_shift(vtbs_coupling *coupling, double kx, double kz);

/**
 * Strongly coupled static equilibrium of track and decks now (after init):
 * the decks under their point loads, temperature and the supports' forces;
 * the track by vtb_integrator_solve_static (its laws' plastic state carried
 * on, its loads, its temperature) on the decks' motion.  Iterates
 *     (K + B' S B) q_new = F + B' (f(b) + S b),  b = B q
 * (B the supports' base motion from the deck's DOFs, f the supports' forces
 * from the track solve on b, S the shift) until no support's base moves by
 * more than tol m (> 0; 1e-9 is a good value) between iterations, at most
 * max_iter (>= 1) times.  The shift at least the supports' tangent makes
 * the iterates approach monotonically, so the track's plastic state (which
 * each solve_static carries on) follows a monotone path.  Iterations taken
 * into *iterations (may be NULL).  The decks end at rest in the
 * equilibrium; the envelope takes it in.  VTBS_E_CONVERGENCE if tol is not
 * reached (the state is then the last iterate).
 */
VTBS_API int vtbs_coupling_solve_static(vtbs_coupling *coupling, double tol, int max_iter,
                                        int *iterations);

/**
 * The track's plastic state and the iteration.  vtb_integrator_solve_static
 * carries the supports' plastic slip on from the present state, so each
 * iteration of vtbs_coupling_solve_static commits slip at an intermediate
 * base motion, and the result depends on the iteration's path (measured:
 * the fixed bearing's force under the deck's +35 K of UIC 774-3 E1-3 20 %
 * above a single-step Newton solution of the same system,
 * docs/structures.md).  A restart callback removes that: when set, the
 * coupling calls restart(user) before every track solve of the iteration,
 * and the callback must bring the integrator back to the state before this
 * analysis stage (e.g. vtb_integrator_reset, the previous stage's base
 * motion (vtbs_coupling_get_motion) given before vtb_integrator_init, the
 * stage's rail loads added); the coupling then gives the iterate's motion
 * and solves, so every iterate is one step from the same state, as a
 * single Newton solve of the coupled system would be.  NULL: none (the
 * default).  The callback returns 0, or non-zero to stop the solve
 * (VTBS_E_LIBRARY).
 */
VTBS_API int vtbs_coupling_set_restart(vtbs_coupling *coupling, int (*restart)(void *user),
                                       void *user);
/** Deck d's supports' present base motion (what the coupling last gave),
 *  longitudinal x and vertical z (up), count entries each
 *  (vtbs_coupling_support_range); either may be NULL. */
VTBS_API int vtbs_coupling_get_motion(const vtbs_coupling *coupling, int deck, double *x,
                                      double *z);

/**
 * Strong dynamic coupling (on != 0): installs an iteration callback on the
 * integrator that re-solves the decks' step inside every vehicle/track
 * iteration until no support force changes by more than tol N (> 0).  Off
 * (the default): staggered, the decks take the forces at t_n as their load
 * at t_n+1 (docs/structures.md says why that is enough for decks).
 */
VTBS_API int vtbs_coupling_set_strong(vtbs_coupling *coupling, int on, double tol);
/**
 * One coupled step (after init): the decks' Newmark step (the integrator's
 * dt, beta, gamma) under the supports' forces, their motion handed to the
 * integrator, vtb_integrator_advance by one step; the decks commit their
 * step only if the integrator took it.  Steps taken (0 or 1) into *taken.
 * No allocation.
 */
VTBS_API int vtbs_coupling_step(vtbs_coupling *coupling, int64_t *taken);

/** Envelope since the coupling's creation or the last reset (static solves
 *  and steps): deck d's bearing b force on the deck (whole structure, N,
 *  largest and smallest); the deck ends' largest |u| at the rail level (m);
 *  the largest |rail - deck| over the deck's supports (m). */
VTBS_API int vtbs_coupling_bearing_envelope(const vtbs_coupling *coupling, int deck, int bearing,
                                            double *fx_max, double *fx_min);
VTBS_API int vtbs_coupling_deck_envelope(const vtbs_coupling *coupling, int deck,
                                         double *end_displacement_max,
                                         double *relative_displacement_max);
VTBS_API int vtbs_coupling_reset_envelope(vtbs_coupling *coupling);
/** Deck d's supports: the first index and the count (count 0: none). */
VTBS_API int vtbs_coupling_support_range(const vtbs_coupling *coupling, int deck, int *first,
                                         int *count);
VTBS_API const char *vtbs_coupling_errmsg(const vtbs_coupling *coupling);

#ifdef __cplusplus
}
#endif

#endif
