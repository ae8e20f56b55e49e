/*
 * vtbrake.h - public API of libvtbrake
 *
 * libvtbrake simulates a railway vehicle braking on a grade, coupled to a
 * flexible track: a 21-DOF half vehicle, the rail as a finite-element Euler
 * beam on discrete supports (a periodic "circular track", an ordinary long
 * track, or a rigid track), Hertz vertical contact and Polach or rigid
 * longitudinal contact, integrated by Newmark-beta with vehicle/track
 * iteration.  The physics is written out in docs/MODEL.md of the source tree.
 *
 * Conventions
 * -----------
 * - SI units everywhere (m, s, kg, N, N m, rad), except gradients, which are
 *   given in per mille (positive downhill) as the railway literature does.
 * - Every fallible function returns an int status: VTB_OK (0) on success, a
 *   negative VTB_E_* code on failure.  vtb_strerror() names the code; the
 *   handle's *_errmsg() function says in words what was wrong with the last
 *   failed call on that handle ("torque must be >= 0, got -3").  A setter
 *   or action that succeeds clears the message to ""; a getter that fails
 *   sets it (so even a getter on a const handle writes that buffer).
 * - Handles are opaque.  Every *_free() accepts NULL.
 * - Ownership: vtb_integrator_create() copies everything it needs from the
 *   vehicle, the track and the contact; afterwards they can be changed,
 *   reused or freed without touching the integrator.
 * - Parameters are set and read by key.  Keys are plain ints with pinned
 *   values; new keys are only ever appended.
 * - No global mutable state: distinct handles may be used from distinct
 *   threads at the same time.  One handle must not be used from two threads
 *   at once.
 * - Vehicle wheels are numbered 0..3 from front to rear (the paper's wheels
 *   1..4).  VTB_ALL_WHEELS (-1) addresses all four where documented.
 */
/*
 * Contents
 * --------
 * Each object comes with its lifecycle (create, free, errmsg), its keys,
 * and for the integrator its stepping, queries and embedding calls.
 *
 *   Version                      VTB_VERSION_*, vtb_version_number/string
 *   Status codes                 enum vtb_status, vtb_strerror
 *   Key descriptions             enum vtb_key_set, vtb_key_count/describe/
 *                                find/set_name: every handle's keys, their
 *                                names, units, defaults, bounds, flags
 *   Vehicle                      vtb_vehicle_*
 *   Coupler                      vtb_coupler_* (the link between two cars)
 *   Track                        vtb_track_* (with the resistance laws,
 *                                zones and rail temperature)
 *   Random track irregularity    vtb_spectrum_*, vtb_irregularity_generate
 *   Contact                      vtb_contact_*, vtb_hertz_coefficient
 *   Integrator                   vtb_integrator_*:
 *     lifecycle                  create, create_train, free, init, reset,
 *                                errmsg
 *     options                    enum vtb_option, set/get_option,
 *                                option_bounds
 *     brake torque               set_brake_torque, set_car_brake_torque,
 *                                set_car_brake_delay
 *     brake control, brake heat  enum vtb_brake_key, set/get_brake,
 *                                brake_bounds
 *     step callback              vtb_step_callback, set_callback
 *     stepping                   step, advance, run_until_stop
 *     queries                    get, get_state, get_wheel, get_wheel_brake,
 *                                get_monitor, get_rail_points, get_car,
 *                                get_car_state, get_car_brake, get_coupler
 *                                and the counts
 *     embedding (bridge hosts)   supports' forces and base motion,
 *                                vtb_iteration_callback
 *     track-bridge interaction   rail loads, solve_static, rail forces and
 *                                stress, supports' slip, envelopes
 *
 * What changed in which release is in the file NEWS of the source tree.
 */
#ifndef VTBRAKE_H
#define VTBRAKE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(VTB_BUILDING_LIBRARY)
#define VTB_API __declspec(dllexport)
#elif defined(__GNUC__) && defined(VTB_BUILDING_LIBRARY)
#define VTB_API __attribute__((visibility("default")))
#else
#define VTB_API
#endif

/* ------------------------------------------------------------------------ */
/* Version                                                                  */
/* ------------------------------------------------------------------------ */

#define VTB_VERSION_MAJOR 1
#define VTB_VERSION_MINOR 3
#define VTB_VERSION_PATCH 0
/** MAJOR*10000 + MINOR*100 + PATCH, e.g. 10000 for 1.0.0. */
#define VTB_VERSION_NUMBER \
    (VTB_VERSION_MAJOR * 10000 + VTB_VERSION_MINOR * 100 + VTB_VERSION_PATCH)

/** Version of the library actually loaded, as VTB_VERSION_NUMBER. */
VTB_API int vtb_version_number(void);
/** Version of the library actually loaded, as "MAJOR.MINOR.PATCH". */
VTB_API const char *vtb_version_string(void);

/* ------------------------------------------------------------------------ */
/* Status codes                                                             */
/* ------------------------------------------------------------------------ */

enum vtb_status {
    VTB_OK = 0,
    VTB_E_NULL = -1,        /**< a required pointer argument was NULL */
    VTB_E_INVALID = -2,     /**< an argument value is invalid */
    VTB_E_KEY = -3,         /**< unknown parameter or quantity key */
    VTB_E_RANGE = -4,       /**< an index or position is out of range */
    VTB_E_NOMEM = -5,       /**< out of memory */
    VTB_E_STATE = -6,       /**< call not allowed in the handle's state */
    VTB_E_SOLVER = -7,      /**< a linear solver failed (matrix not SPD) */
    VTB_E_CONVERGENCE = -8, /**< an iteration did not converge */
    VTB_E_NUMERIC = -9,     /**< a non-finite number arose */
    VTB_E_CALLBACK = -10    /**< a host callback returned non-zero */
};

/** A static English description of a status code; never NULL. */
VTB_API const char *vtb_strerror(int status);

/* ------------------------------------------------------------------------ */
/* Key descriptions (since 1.3)                                             */
/* ------------------------------------------------------------------------ */

/**
 * The keyed handles describe their keys, so a host (a case file, a binding,
 * a form) reads their names, units, defaults and limits from the library
 * instead of keeping its own list.  One table per set drives the set's
 * setter, getter and bounds and these descriptions, so they cannot differ.
 * A set's key k is the handle's enum value k (enum vtb_vehicle_key, ...).
 */
enum vtb_key_set {
    VTB_KEYS_VEHICLE = 0, /**< vtb_vehicle_set(), enum vtb_vehicle_key */
    VTB_KEYS_COUPLER = 1, /**< vtb_coupler_set(), enum vtb_coupler_key */
    VTB_KEYS_TRACK = 2,   /**< vtb_track_set(), enum vtb_track_key */
    VTB_KEYS_CONTACT = 3, /**< vtb_contact_set(), enum vtb_contact_key */
    VTB_KEYS_OPTION = 4,  /**< vtb_integrator_set_option(), enum vtb_option */
    VTB_KEYS_BRAKE = 5    /**< vtb_integrator_set_brake(), enum vtb_brake_key */
};
/** Number of key sets (the sets are 0 .. VTB_KEY_SETS - 1). */
#define VTB_KEY_SETS 6

/** Flags of a key (vtb_key_describe()). */
enum vtb_key_flag {
    /** The key may change during a run: the integrator's setter accepts it
     *  once the run is prepared.  Never set for the vehicle, coupler, track
     *  and contact keys: the integrator copies those handles when it is
     *  created, so a later change of the handle does not reach the run. */
    VTB_KEY_RUNTIME = 1,
    /** Only whole numbers in the bounds are accepted. */
    VTB_KEY_WHOLE = 2,
    /** A switch: 0 (off) or 1 (on), and nothing else. */
    VTB_KEY_SWITCH = 4,
    /** The default depends on something else (the track's length on its
     *  kind: 120 m for the ring, 1200 m for the long track):
     *  vtb_key_describe() gives NaN as the default. */
    VTB_KEY_DEPENDS = 8,
    /** A preset sets it: the contact's surface (vtb_contact_set_surface())
     *  sets mu0, kA, kS, A and B; the default is the dry preset's. */
    VTB_KEY_PRESET = 16
};

/** The name of a key set as the case file spells its block: "vehicle",
 *  "coupler", "track", "contact", "integrator", "brake"; NULL for an
 *  unknown set.  Static, never freed. */
VTB_API const char *vtb_key_set_name(int set);
/** Number of keys of a set (enum vtb_key_set) into *n: the keys are
 *  0 .. *n - 1.  VTB_E_NULL (n), VTB_E_KEY (unknown set). */
VTB_API int vtb_key_count(int set, int *n);
/**
 * Key k of a set:
 *  - name: as the case file spells it, lower case with underscores
 *    ("mc", "jc", "spacing", "semi_a", "dt", "hold_speed");
 *  - unit: SI, as "kg", "N/m", "N s/m", "kg m^2", "m/s", "1/K", "K";
 *    "1" for a ratio or a pure number, "" for a switch;
 *  - default_value: what a fresh handle holds (NaN with VTB_KEY_DEPENDS);
 *  - min, max: the finite values the setter accepts are [*min, *max], both
 *    bounds accepted (an open limit reports the nearest accepted double,
 *    none reports -DBL_MAX or DBL_MAX), as vtb_integrator_option_bounds();
 *    with VTB_KEY_WHOLE only whole numbers;
 *  - flags: enum vtb_key_flag, or-ed.
 * Any out pointer may be NULL.  Strings are static, never freed.
 * VTB_E_KEY for an unknown set, VTB_E_RANGE for k outside the set.
 */
VTB_API int vtb_key_describe(int set, int k, const char **name, const char **unit,
                             double *default_value, double *min, double *max, int *flags);
/** The key of a set with this name (exactly as vtb_key_describe() spells
 *  it) into *k.  VTB_E_NULL (name or k), VTB_E_KEY for an unknown set or
 *  name (*k is then -1). */
VTB_API int vtb_key_find(int set, const char *name, int *k);

/** Wheel index meaning "all four wheels" where a function accepts it. */
#define VTB_ALL_WHEELS (-1)
/** Number of wheels and of vehicle degrees of freedom. */
#define VTB_NUM_WHEELS 4
#define VTB_NUM_DOF 21

/* ------------------------------------------------------------------------ */
/* Vehicle                                                                  */
/* ------------------------------------------------------------------------ */

/**
 * The 21-DOF half vehicle: car body, two bogies, four wheels.
 *
 * Degrees of freedom, in this order (the order of every 21-vector and of
 * the matrices of vtb_vehicle_matrices()):
 *   0 z_c, 1 th_c, 2 x_c          car body: bounce, pitch, longitudinal
 *   3 z_t1, 4 th_t1, 5 x_t1       front bogie
 *   6 z_t2, 7 th_t2, 8 x_t2       rear bogie
 *   9+3k z_wk, 10+3k phi_k, 11+3k x_wk   wheel k = 0..3: bounce, spin, long.
 * z upward, pitch positive nose-up, x along the direction of travel; the
 * wheel spin phi is positive for forward rolling.  x is the displacement of
 * each body from its place in the vehicle frame, so a rigid translation of
 * the vehicle changes all x by the same amount.
 */
typedef struct vtb_vehicle vtb_vehicle;

enum vtb_vehicle_key {
    VTB_VEHICLE_MC = 0,  /**< car body mass, kg (1.94e4) */
    VTB_VEHICLE_JC = 1,  /**< car body pitch inertia, kg m^2 (9.5e5) */
    VTB_VEHICLE_MT = 2,  /**< bogie mass, kg (1100) */
    VTB_VEHICLE_JT = 3,  /**< bogie pitch inertia, kg m^2 (600) */
    VTB_VEHICLE_MW = 4,  /**< wheel (half wheelset) mass, kg (758) */
    VTB_VEHICLE_JW = 5,  /**< wheel spin inertia, kg m^2 (92) */
    VTB_VEHICLE_KSZ = 6, /**< secondary vertical stiffness, N/m (2.0e6) */
    VTB_VEHICLE_CSZ = 7, /**< secondary vertical damping, N s/m (1.2e5) */
    VTB_VEHICLE_KSX = 8, /**< secondary longitudinal stiffness, N/m (1.8e5) */
    VTB_VEHICLE_CSX = 9, /**< secondary longitudinal damping, N s/m (2.5e6) */
    VTB_VEHICLE_KPZ = 10, /**< primary vertical stiffness, N/m (2.08e6) */
    VTB_VEHICLE_CPZ = 11, /**< primary vertical damping, N s/m (1.0e5) */
    VTB_VEHICLE_KPX = 12, /**< primary longitudinal stiffness, N/m (1.0e7) */
    VTB_VEHICLE_CPX = 13, /**< primary longitudinal damping, N s/m (1.0e5) */
    VTB_VEHICLE_LC = 14, /**< half bogie-centre distance, m (8.75) */
    VTB_VEHICLE_LT = 15, /**< half wheelbase of a bogie, m (1.25) */
    VTB_VEHICLE_RW = 16, /**< wheel rolling radius, m (0.46) */
    VTB_VEHICLE_H1 = 17, /**< car body CoM above secondary long. spring, m (0.70) */
    VTB_VEHICLE_H2 = 18, /**< secondary long. spring above bogie CoM, m (0.40) */
    VTB_VEHICLE_H3 = 19, /**< bogie CoM above wheel centre, m (0.14) */
    /** 1: the brake torque reacts on the bogie frame; 0 (default, as in the
     *  paper): it acts on the wheel only. */
    VTB_VEHICLE_BRAKE_REACTION = 20,
    /** Length over couplers, m (25.0, a high-speed intermediate car such as
     *  the CRH380A's; its end cars are 26.5 m).  Sets where the next car
     *  of a train sits; must exceed the wheel span 2 (lc + lt). */
    VTB_VEHICLE_LENGTH = 21,
    /* Running resistance, the Davis law R = A + B v + C v^2 (since 1.3;
     * docs/resistance.md).  Values PER WHOLE CAR, as railways and papers
     * publish them: the half vehicle on one rail takes half of R.  The
     * force acts on the car body against its motion (zero at rest), C v^2
     * times the tunnel factor inside a tunnel (vtb_track_add_tunnel); the
     * leading car of a train adds VTB_OPT_DAVIS_LEAD_C (nose and tail).
     * All 0 by default: no resistance, every 1.2 result unchanged. */
    VTB_VEHICLE_DAVIS_A = 22, /**< constant term A, N per car, finite, >= 0 (0) */
    VTB_VEHICLE_DAVIS_B = 23, /**< linear term B, N s/m per car, finite, >= 0 (0) */
    /** Quadratic (aerodynamic) term C, N s^2/m^2 per car, finite, >= 0
     *  (0): the car's own share, skin friction and bogies; the front and
     *  rear of the train are VTB_OPT_DAVIS_LEAD_C. */
    VTB_VEHICLE_DAVIS_C = 24
};

/** Create a vehicle with the paper's parameters (see the key list).
 *  Returns VTB_OK, VTB_E_NULL (out is NULL) or VTB_E_NOMEM; *out is NULL
 *  on failure. */
VTB_API int vtb_vehicle_create(vtb_vehicle **out);
/** Free a vehicle; NULL is accepted. */
VTB_API void vtb_vehicle_free(vtb_vehicle *vehicle);
/** Set a parameter.  Masses, inertias, stiffnesses, lengths and Rw must be
 *  finite and > 0, dampings and h1..h3 finite and >= 0, BRAKE_REACTION 0 or
 *  1.  VTB_E_KEY for an unknown key, VTB_E_INVALID for a bad value. */
VTB_API int vtb_vehicle_set(vtb_vehicle *vehicle, int key, double value);
/** Read a parameter into *value. */
VTB_API int vtb_vehicle_get(const vtb_vehicle *vehicle, int key,
                            double *value);
/** Total mass of the half vehicle, kg, into *mass. */
VTB_API int vtb_vehicle_total_mass(const vtb_vehicle *vehicle, double *mass);
/**
 * Copy out the 21x21 mass, damping and stiffness matrices, row-major
 * (entry (i,j) at [21*i + j]), in the DOF order above.  Any of M, C, K may
 * be NULL to skip it.  K and C are assembled from the suspension elements
 * and are symmetric by construction.
 */
VTB_API int vtb_vehicle_matrices(const vtb_vehicle *vehicle, double *M,
                                 double *C, double *K);
/** Message of the last failed call on this vehicle ("" if none); never
 *  NULL, valid until the next call on the handle.  NULL handle: a static
 *  message. */
VTB_API const char *vtb_vehicle_errmsg(const vtb_vehicle *vehicle);

/* ------------------------------------------------------------------------ */
/* Coupler                                                                  */
/* ------------------------------------------------------------------------ */

/**
 * A coupler between two consecutive car bodies of a train
 * (docs/MODEL.md section 10): a longitudinal spring and damper between the
 * rear coupler point of car k and the front coupler point of car k + 1,
 * both at VTB_COUPLER_HEIGHT above the rail (so below the car bodies'
 * centres of mass, and braking pitches the bodies through it), with a
 * total free play (slack).  Elongation d is positive in tension; the
 * force is k g(d) + c dd/dt with g(d) = d - s/2 above s/2, d + s/2 below
 * -s/2, and no force at all (spring and damper) inside the free play.
 *
 * The model is a half vehicle on one rail, so a coupler here is the half
 * of the real coupler that one side carries: stiffness and damping are
 * half the real draft gear's, and a force is half the real coupler's
 * (compare 2 F with a coupler's rating).
 */
typedef struct vtb_coupler vtb_coupler;

enum vtb_coupler_key {
    /** Tension stiffness, N/m (5.0e6: half of an assumed 10 MN/m for a
     *  high-speed unit's semi-permanent coupler with its rubber draft gear,
     *  which reaches the Fuxing intermediate coupler's rated 1000 kN in
     *  about 0.1 m of travel; no published stiffness was found). */
    VTB_COUPLER_STIFFNESS = 0,
    /** Compression stiffness, N/m (5.0e6, as in tension). */
    VTB_COUPLER_STIFFNESS_COMPRESSION = 1,
    /** Damping, N s/m (5.0e4: about 10 % of critical for two cars of the
     *  default vehicle; assumed, for the draft gear's hysteresis). */
    VTB_COUPLER_DAMPING = 2,
    /** Total free play, m (0). */
    VTB_COUPLER_SLACK = 3,
    /** Height of the coupler line above the rail top, m (1.0, a typical
     *  high-speed EMU coupler height; the default car body centre is
     *  Rw + h3 + h2 + h1 = 1.70 m up, so the coupler acts 0.70 m below). */
    VTB_COUPLER_HEIGHT = 4
};

/** Create a coupler with the defaults above.  Returns VTB_OK, VTB_E_NULL
 *  or VTB_E_NOMEM; *out is NULL on failure. */
VTB_API int vtb_coupler_create(vtb_coupler **out);
/** Free a coupler; NULL is accepted. */
VTB_API void vtb_coupler_free(vtb_coupler *coupler);
/** Set a parameter: stiffnesses in (0, 1e12] N/m, damping in [0, 1e12]
 *  N s/m, slack in [0, 1] m, height in (0, 5] m.  VTB_E_KEY for an
 *  unknown key, VTB_E_INVALID for a bad value. */
VTB_API int vtb_coupler_set(vtb_coupler *coupler, int key, double value);
/** Read a parameter into *value. */
VTB_API int vtb_coupler_get(const vtb_coupler *coupler, int key, double *value);
VTB_API const char *vtb_coupler_errmsg(const vtb_coupler *coupler);

/* ------------------------------------------------------------------------ */
/* Track                                                                    */
/* ------------------------------------------------------------------------ */

/** Rail, supports, line profile and monitor points. */
typedef struct vtb_track vtb_track;

enum vtb_track_kind {
    /** A periodic ring of rail the vehicle runs round ("circular track"). */
    VTB_TRACK_CIRCULAR = 0,
    /** An ordinary track with fixed ends, from chainage 0 to its length. */
    VTB_TRACK_LONG = 1,
    /** Rigid ground: rail displacement identically zero. */
    VTB_TRACK_RIGID = 2
};

enum vtb_track_key {
    VTB_TRACK_E = 0,       /**< rail Young's modulus, Pa (2.06e11) */
    VTB_TRACK_I = 1,       /**< rail second moment of area, m^4 (3.217e-5) */
    VTB_TRACK_A = 2,       /**< rail cross-section area, m^2 (7.745e-3) */
    VTB_TRACK_M1 = 3,      /**< rail mass per length, kg/m (60.64) */
    VTB_TRACK_SPACING = 4, /**< support spacing (a span), m (0.6) */
    VTB_TRACK_KZ1 = 5,     /**< vertical support stiffness, N/m (3.43e7) */
    VTB_TRACK_CZ1 = 6,     /**< vertical support damping, N s/m (3.0e4) */
    VTB_TRACK_KX1 = 7,     /**< longitudinal support stiffness, N/m (7.5e7) */
    VTB_TRACK_CX1 = 8,     /**< longitudinal support damping, N s/m (6.0e4) */
    VTB_TRACK_AR = 9,      /**< Rayleigh mass coefficient of the rail, 1/s (0) */
    VTB_TRACK_BR = 10,     /**< Rayleigh stiffness coefficient, s (0) */
    /** Ring length 2L (circular, default 120 m) or track length (long,
     *  default 1200 m), m.  A whole number of support spacings. */
    VTB_TRACK_LENGTH = 11,
    /** Euler elements per support span, a whole number 1..32 (1).  The
     *  supports stay on the span ends (every n-th node): the support
     *  queries and the bridge API count supports, not nodes.  Costs about
     *  n times the track's share of a step.  For mesh-convergence studies
     *  and work at and above the sleeper-passing frequency
     *  (docs/rail-mesh.md). */
    VTB_TRACK_ELEMENTS_PER_SPAN = 12,
    /** 1 (default): the rail under each wheel adds the bending of the
     *  loaded element with its end DOFs held, P a^3 b^3 / (3 E I l^3)
     *  vertically and F a b / (E A l) axially (a, b the wheel's distances
     *  to the element ends, l the element length), so the static
     *  deflection under a wheel is exact anywhere in a span; 0: the rail
     *  under a wheel is the shape-function interpolation of the nodes
     *  alone (libvtbrake 1.0). */
    VTB_TRACK_ELEMENT_BENDING = 13,
    /** Rail thermal expansion coefficient alpha, 1/K (1.2e-5, finite,
     *  >= 0). */
    VTB_TRACK_ALPHA = 14,
    /** Uniform rail temperature change dT, K (0, finite, |dT| <= 200):
     *  the rail's axial force is N = EA (du/dx - alpha dT), tension
     *  positive (docs/MODEL.md section 11).  A zone may set another dT
     *  (vtb_track_add_temperature_zone). */
    VTB_TRACK_RAIL_TEMPERATURE_CHANGE = 15,
    /** The long track's ends, axially: 0 (default) fixed, as in 1.2 (the
     *  end nodes are held in every DOF: the rail continues, restrained,
     *  beyond the ends); 1 free (the rail ends there: a rail break or an
     *  expansion device; the end nodes stay held vertically).  Ignored by
     *  the ring and the rigid track. */
    VTB_TRACK_FREE_ENDS = 16
};

/** Create a track of the given kind (enum vtb_track_kind) with default
 *  rail and support data, a flat line and a smooth rail. */
VTB_API int vtb_track_create(int kind, vtb_track **out);
VTB_API void vtb_track_free(vtb_track *track);
/** Kind of the track (enum vtb_track_kind) into *kind. */
VTB_API int vtb_track_kind(const vtb_track *track, int *kind);
/** Set a parameter (all finite; E, I, A, M1, SPACING, KZ1, KX1, LENGTH
 *  > 0; dampings and Rayleigh coefficients >= 0; ELEMENTS_PER_SPAN a whole
 *  number 1..32; ELEMENT_BENDING 0 or 1). */
VTB_API int vtb_track_set(vtb_track *track, int key, double value);
VTB_API int vtb_track_get(const vtb_track *track, int key, double *value);
/**
 * Piecewise-constant gradient profile: gradient permille[j] (positive
 * downhill) applies from chainage x_start[j] to x_start[j+1]; permille[0]
 * also applies before x_start[0], permille[n-1] beyond x_start[n-1].
 * x_start must be strictly increasing; |permille| <= 1000.  n >= 1.
 * The profile is copied.  Default: one segment of 0.
 */
VTB_API int vtb_track_set_gradient(vtb_track *track, size_t n,
                                   const double *x_start,
                                   const double *permille);
/**
 * Vertical rail irregularity r(x) (m, positive raises the rail top) from
 * host samples at strictly increasing chainages x[0..n-1], interpolated
 * linearly.  n >= 2.  A wheel beyond the sampled range stops the run with
 * VTB_E_RANGE.  n == 0 (x, r may be NULL) restores the smooth rail.
 * The samples are copied.
 */
VTB_API int vtb_track_set_irregularity(vtb_track *track, size_t n,
                                       const double *x, const double *r);
/**
 * Add a monitor point at chainage x (m) where rail responses are recorded.
 * On the circular track the point is fixed on the ring at x mod 2L.  Its
 * index (0, 1, ...) is stored in *index if index is not NULL.
 */
VTB_API int vtb_track_add_monitor(vtb_track *track, double x, int *index);
/** Number of monitor points into *n. */
VTB_API int vtb_track_monitor_count(const vtb_track *track, int *n);

/**
 * The track's longitudinal resistance (docs/MODEL.md section 11,
 * docs/track-bridge.md).
 *
 * VTB_RESISTANCE_LINEAR: each support joins the rail to its base by
 * VTB_TRACK_KX1 with no limit (1.2's law, the default).
 * VTB_RESISTANCE_BILINEAR: elastic-perfectly plastic with memory: a
 * support of spacing l carries f = k_e (u - u_p), |f| <= f_max, of the
 * relative displacement u = x_rail - x_base, with f_max = k l / 2 (k per
 * metre of track, both rails: the one-rail model takes half) and
 * k_e = f_max / u0; the plastic slip u_p moves only while |f| = f_max.
 * k is `unloaded`, or `loaded` while the support is loaded (under the
 * train, or under a rail load with qz > 0: vtb_integrator_add_rail_load).
 * The damping VTB_TRACK_CX1 acts on the relative velocity as before.
 */
enum vtb_resistance_law {
    VTB_RESISTANCE_LINEAR = 0,  /**< VTB_TRACK_KX1 per support, no limit (default) */
    VTB_RESISTANCE_BILINEAR = 1 /**< elastic-perfectly plastic, MODEL.md section 11 */
};
/**
 * The law of the whole track (zones may override it).  u0 m (finite,
 * > 0, <= 0.1); unloaded, loaded N/m per metre of track, both rails
 * (finite, > 0, loaded >= unloaded).  LINEAR ignores the three numbers
 * (they are kept and read back).  Default LINEAR, 2e-3, 2e4, 6e4.
 * VTB_E_INVALID for a bad law or value.
 */
VTB_API int vtb_track_set_resistance(vtb_track *track, int law, double u0, double unloaded,
                                     double loaded);
/** The track's law as set; any output may be NULL. */
VTB_API int vtb_track_get_resistance(const vtb_track *track, int *law, double *u0,
                                     double *unloaded, double *loaded);
/**
 * A resistance zone: the supports at chainages x_begin <= x < x_end
 * (finite, x_begin < x_end; on the ring the support's chainage is its
 * position 0 <= x < 2L) carry this law (arguments as
 * vtb_track_set_resistance) instead of the track's; a later zone wins
 * where zones overlap.  Its index (0, 1, ...) into *index if not NULL.
 */
VTB_API int vtb_track_add_zone(vtb_track *track, double x_begin, double x_end, int law,
                               double u0, double unloaded, double loaded, int *index);
/**
 * A temperature zone: the rail elements whose middle lies in
 * x_begin <= x < x_end have the rail temperature change dT (K, finite,
 * |dT| <= 200) instead of the track's VTB_TRACK_RAIL_TEMPERATURE_CHANGE;
 * a later zone wins where zones overlap.
 */
VTB_API int vtb_track_add_temperature_zone(vtb_track *track, double x_begin, double x_end,
                                           double dT, int *index);
/** Numbers of resistance and of temperature zones; either may be NULL. */
VTB_API int vtb_track_zone_count(const vtb_track *track, int *n_resistance,
                                 int *n_temperature);
/**
 * A tunnel (since 1.3): a car whose body centre is at chainage
 * x_begin <= x < x_end (absolute chainage, as the gradient profile, on
 * the ring too; finite, x_begin < x_end) has the aerodynamic term of its
 * running resistance, (VTB_VEHICLE_DAVIS_C + the leading car's
 * VTB_OPT_DAVIS_LEAD_C) v^2, multiplied by factor (finite, in [1, 10]);
 * A and B v are unchanged.  A later tunnel wins where tunnels overlap.
 * Its index (0, 1, ...) into *index if not NULL.  Without running
 * resistance a tunnel changes nothing.
 */
VTB_API int vtb_track_add_tunnel(vtb_track *track, double x_begin, double x_end, double factor,
                                 int *index);
/** Number of tunnels into *n (since 1.3). */
VTB_API int vtb_track_tunnel_count(const vtb_track *track, int *n);
/** Tunnel `index` (0..count-1) as added; any output may be NULL;
 *  VTB_E_RANGE for a bad index (since 1.3). */
VTB_API int vtb_track_get_tunnel(const vtb_track *track, int index, double *x_begin,
                                 double *x_end, double *factor);
VTB_API const char *vtb_track_errmsg(const vtb_track *track);

/* ------------------------------------------------------------------------ */
/* Random track irregularity                                                */
/* ------------------------------------------------------------------------ */

/**
 * Spectra of the vertical rail profile (docs/irregularity.md gives the
 * sources and what is assumed).  Each is a one-sided power spectral density
 * S(W) in m^2/(rad/m) of the spatial angular frequency W = 2 pi / wavelength
 * in rad/m, normalised so that the variance of the profile (m^2) is the
 * integral of S over W from 0 to infinity -- no factor 2 or 2 pi elsewhere.
 *
 * German high-speed spectra (MODEL.md section 8):
 *   S(W) = Av Wc^2 / ((W^2 + Wr^2)(W^2 + Wc^2)),
 *   Wr = 0.0206 rad/m, Wc = 0.8246 rad/m, Av in m^2 rad/m ("m rad").
 * US FRA track classes 1..6, vertical profile (Hamid et al. 1983,
 * DOT/FRA/ORD-83/03; the table of Garg & Dukkipati 1984):
 *   S(W) = k Av Wc^2 / (W^2 (W^2 + Wc^2)),  k = 0.25,  Wc = 0.8245 rad/m,
 *   Av = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm^2 rad/m for
 *   classes 1..6, i.e. 1e-4 times that in m^2 rad/m.
 * Short wave, about 0.1-1 m (Sato 1977, as used in Chinese vehicle-track
 * dynamics):  S(W) = A / W^3,  A = 4.15e-8 (the lower, smooth end of the
 * quoted range 4.15e-8 .. 5.0e-7; quoted as "m rad", strictly rad^2).
 * A profile scales with the square root of the level: to use another Av or
 * A, multiply the generated profile by sqrt(level / default level).
 */
enum vtb_spectrum {
    /** German high speed, low interference: Av = 4.032e-7 m^2 rad/m */
    VTB_SPECTRUM_GERMAN_LOW = 0,
    /** German high speed, high interference: Av = 1.080e-6 m^2 rad/m */
    VTB_SPECTRUM_GERMAN_HIGH = 1,
    VTB_SPECTRUM_FRA_1 = 2, /**< FRA class 1: Av = 1.2107e-4 m^2 rad/m */
    VTB_SPECTRUM_FRA_2 = 3, /**< FRA class 2: Av = 1.0181e-4 m^2 rad/m */
    VTB_SPECTRUM_FRA_3 = 4, /**< FRA class 3: Av = 6.816e-5 m^2 rad/m */
    VTB_SPECTRUM_FRA_4 = 5, /**< FRA class 4: Av = 5.376e-5 m^2 rad/m */
    VTB_SPECTRUM_FRA_5 = 6, /**< FRA class 5: Av = 2.095e-5 m^2 rad/m */
    VTB_SPECTRUM_FRA_6 = 7, /**< FRA class 6: Av = 3.39e-6 m^2 rad/m */
    /** Short-wave irregularity (Sato): A = 4.15e-8 */
    VTB_SPECTRUM_SHORT_WAVE = 8
};

/*
 * The three functions below are pure: no handle, no state.  Their status
 * alone says what was wrong, the arguments being checked in this order:
 * VTB_E_NULL for the output pointer, VTB_E_KEY for an unknown spectrum,
 * VTB_E_INVALID for a bad value (the function's comment lists the rules),
 * VTB_E_NUMERIC if a result overflows.  On failure the output is not
 * written.  Safe to call from any number of threads at once.
 */

/** One-sided PSD *S, m^2/(rad/m), of a spectrum (enum vtb_spectrum) at the
 *  spatial angular frequency W, rad/m: W must be finite and > 0. */
VTB_API int vtb_spectrum_psd(int spectrum, double W, double *S);

/**
 * Exact variance *variance, m^2, of a spectrum over a wavelength window:
 * the integral of S(W) over W from 2 pi / wavelength_max to
 * 2 pi / wavelength_min, in closed form.  Its square root is the RMS of
 * vtb_irregularity_generate() over the same window.  The wavelengths (m)
 * must be finite with 0 < wavelength_min < wavelength_max.
 */
VTB_API int vtb_spectrum_variance(int spectrum, double wavelength_min,
                                  double wavelength_max, double *variance);

/**
 * Random vertical profile r[i] = r(x0 + i dx), m, i = 0..n-1, of a spectrum
 * over a wavelength window, by the random-phase harmonic series
 *   r(x) = sum_j sqrt(2 V_j) cos(W_j x + ph_j),
 * the textbook sum of sqrt(2 S(W_j) dW) cos(W_j x + ph_j) with S(W_j) dW
 * made the exact integral V_j of S over bin j.  The window is cut into
 * bins of equal width in log W, 128 per octave (at least 64 bins); W_j is
 * uniform in bin j and ph_j uniform in [0, 2 pi), both drawn from
 * xoshiro256** seeded by splitmix64(seed).  So the variances add up to
 * vtb_spectrum_variance() exactly, the frequencies are incommensurate (the
 * profile does not repeat), and:
 * - same arguments, same bits (on the same build); another seed, another
 *   profile;
 * - the profile is a function of x, not of the sample index: a later call
 *   with x0 + k dx continues an earlier one (to round-off, about 1e-14 of
 *   the RMS);
 * - spectra that differ only in level (GERMAN_LOW and GERMAN_HIGH, the FRA
 *   classes) give, for one seed and window, profiles proportional to each
 *   other.  Superposing two components (e.g. a long-wave spectrum and
 *   SHORT_WAVE)?  Give them different seeds.
 * The wavelengths follow vtb_spectrum_variance(); dx (m) must be in
 * (0, 1e9], x0 and the last chainage (m) within +-1e12, n >= 1.  Samples are exact
 * values of r(x) for any dx, but to interpolate them (as
 * vtb_track_set_irregularity() does, linearly) take dx <= wavelength_min/10.
 * Cost: linear in harmonics times samples (docs/irregularity.md section 4;
 * tests/irregularity/test_irr_rms prints the time).  Allocates a few
 * arrays the size of the harmonic count: VTB_E_NOMEM if that fails.
 */
VTB_API int vtb_irregularity_generate(int spectrum, double wavelength_min,
                                      double wavelength_max, double x0,
                                      double dx, size_t n, uint64_t seed,
                                      double *r);

/* ------------------------------------------------------------------------ */
/* Contact                                                                  */
/* ------------------------------------------------------------------------ */

/** Wheel-rail contact: Hertz vertical law plus a longitudinal law. */
typedef struct vtb_contact vtb_contact;

enum vtb_contact_law {
    /** Polach creep law: creep, large creep, lock and slide. */
    VTB_CONTACT_POLACH = 0,
    /** Rigid longitudinal contact: the wheels' longitudinal motion is
     *  prescribed (uniform deceleration), spin is not modelled, and the
     *  creep force follows from each wheel's longitudinal equilibrium. */
    VTB_CONTACT_RIGID = 1
};

enum vtb_surface {
    VTB_SURFACE_DRY = 0, /**< kA 1.00, kS 0.40, A 0.40, B 0.60, mu0 0.50 */
    VTB_SURFACE_WET = 1  /**< kA 0.30, kS 0.10, A 0.40, B 0.20, mu0 0.25 */
};

enum vtb_contact_key {
    /** Hertz coefficient kH, N/m^1.5: P = kH dz^1.5.  Default from
     *  vtb_hertz_coefficient(2.06e11, 0.3, 0.46, 0.30), about 1.13e11. */
    VTB_CONTACT_KH = 0,
    VTB_CONTACT_MU0 = 1,   /**< maximum friction coefficient mu0 */
    VTB_CONTACT_KA = 2,    /**< Polach reduction factor kA (adhesion area) */
    VTB_CONTACT_KS = 3,    /**< Polach reduction factor kS (slip area) */
    VTB_CONTACT_A = 4,     /**< ratio of limit friction to mu0 (Polach A) */
    VTB_CONTACT_B = 5,     /**< friction decay with slip velocity, s/m */
    VTB_CONTACT_SEMI_A = 6, /**< contact ellipse semi-axis a, m (6e-3) */
    VTB_CONTACT_SEMI_B = 7, /**< contact ellipse semi-axis b, m (6e-3) */
    VTB_CONTACT_C11 = 8,   /**< Kalker coefficient c11 (4.12) */
    VTB_CONTACT_G = 9,     /**< shear modulus, Pa (2.06e11 / 2.6) */
    /** Creepage regularisation speed, m/s (0.1): creepage = slip /
     *  max(v, V_MIN), so the law stays finite at standstill. */
    VTB_CONTACT_V_MIN = 10,
    /** Deceleration prescribed by the rigid law, m/s^2 (2.55). */
    VTB_CONTACT_RIGID_DECEL = 11
};

/** Create a contact: Polach law, dry preset, default kH. */
VTB_API int vtb_contact_create(vtb_contact **out);
VTB_API void vtb_contact_free(vtb_contact *contact);
/** Choose the longitudinal law (enum vtb_contact_law). */
VTB_API int vtb_contact_set_law(vtb_contact *contact, int law);
VTB_API int vtb_contact_law(const vtb_contact *contact, int *law);
/** Load the Polach constants kA, kS, A, B, mu0 of a surface preset (enum
 *  vtb_surface); other constants are left as they are. */
VTB_API int vtb_contact_set_surface(vtb_contact *contact, int surface);
/** Set a constant (all finite; KH, SEMI_A, SEMI_B, C11, G, V_MIN > 0;
 *  MU0, KA, KS, RIGID_DECEL >= 0; 0 <= A <= 1; B >= 0). */
VTB_API int vtb_contact_set(vtb_contact *contact, int key, double value);
VTB_API int vtb_contact_get(const vtb_contact *contact, int key,
                            double *value);
/**
 * Evaluate the Polach law of this contact: the longitudinal creep force
 * magnitude *force (N, >= 0) for wheel load P (N, in [0, 1e12]), creepage (>= 0,
 * slip velocity over speed) and slip velocity (m/s, >= 0), which sets the
 * friction coefficient mu = mu0 ((1 - A) exp(-B w) + A).  *mu, if not NULL,
 * receives that coefficient.  Pure: the contact is not changed, except that
 * a failure sets its message (a success leaves the message as it was).
 */
VTB_API int vtb_contact_polach_force(const vtb_contact *contact, double P,
                                     double creepage, double slip_velocity,
                                     double *force, double *mu);
VTB_API const char *vtb_contact_errmsg(const vtb_contact *contact);

/** Hertz coefficient kH = sqrt(2/3) E/(1-nu^2) (Rw Rr)^(1/4), N/m^1.5, for
 *  Young's modulus E, Poisson's ratio nu, wheel radius Rw and rail head
 *  radius Rr; NaN for arguments outside E > 0, 0 <= nu < 1, Rw, Rr > 0,
 *  and when the result overflows. */
VTB_API double vtb_hertz_coefficient(double E, double nu, double Rw,
                                     double Rr);

/* ------------------------------------------------------------------------ */
/* Integrator                                                               */
/* ------------------------------------------------------------------------ */

/** The coupled vehicle-track system and its Newmark-beta integrator. */
typedef struct vtb_integrator vtb_integrator;

/* Integrator lifecycle --------------------------------------------------- */

/**
 * Create an integrator from a vehicle, a track and a contact.  All three
 * are copied; they stay the caller's.  Options take their defaults; the
 * system is prepared (matrices assembled and factored, static equilibrium
 * found) by vtb_integrator_init() or implicitly by the first step.
 * Returns VTB_OK, VTB_E_NULL or VTB_E_NOMEM.
 */
VTB_API int vtb_integrator_create(const vtb_vehicle *vehicle,
                                  const vtb_track *track,
                                  const vtb_contact *contact,
                                  vtb_integrator **out);
/**
 * Create the integrator of a train: n cars (1..VTB_MAX_CARS, or 0 for a
 * track without a vehicle, see "Track-bridge interaction"), front to
 * rear, cars[0] leading, joined by n - 1 couplers (couplers[k] between
 * cars[k] and cars[k + 1]; couplers may be NULL for the defaults of
 * vtb_coupler_create()).  Car k + 1's body centre starts
 * (L_k + L_(k+1)) / 2 behind car k's, L the cars' VTB_VEHICLE_LENGTH;
 * VTB_OPT_START_CHAINAGE places the leading car.  Every wheel of the train
 * loads the one track; wheels are numbered through the train, 4 a car,
 * front to rear.  Everything is copied.  A train of one is exactly
 * vtb_integrator_create().  Returns VTB_OK, VTB_E_NULL, VTB_E_RANGE (n)
 * or VTB_E_NOMEM.
 */
VTB_API int vtb_integrator_create_train(int n, vtb_vehicle *const *cars,
                                        vtb_coupler *const *couplers,
                                        const vtb_track *track,
                                        const vtb_contact *contact,
                                        vtb_integrator **out);
/** Largest number of cars in a train. */
#define VTB_MAX_CARS 64
VTB_API void vtb_integrator_free(vtb_integrator *integrator);
/**
 * Validate the composition and prepare the run: check every option against
 * the components (a ring too short for the vehicle, a start position off
 * the track, a profile that misses the wheels), assemble and factor the
 * effective matrices, find the static equilibrium.  Called implicitly by
 * the first step; calling it again is a no-op.
 */
VTB_API int vtb_integrator_init(vtb_integrator *integrator);
/** Return to the unprepared initial state, keeping options, torques and
 *  the callbacks; clears a failed state.  Base motion of the supports:
 *  what was given BEFORE init (the deflected start, see
 *  vtb_integrator_set_support_motion) is kept like an option and enters
 *  the next init's static equilibrium again; what was given during the
 *  run is dropped. */
VTB_API int vtb_integrator_reset(vtb_integrator *integrator);
VTB_API const char *vtb_integrator_errmsg(const vtb_integrator *integrator);

/* Integrator options ----------------------------------------------------- */

enum vtb_option {
    VTB_OPT_DT = 0,        /**< time step, s (2e-4) */
    VTB_OPT_BETA = 1,      /**< Newmark beta (0.25) */
    VTB_OPT_GAMMA = 2,     /**< Newmark gamma (0.5) */
    /** Vehicle/track iteration tolerance, N (100): a step has converged
     *  when no contact force (vertical or creep) changed by more.  The
     *  rail then takes the creep forces of the accepted iterate exactly
     *  (since 1.3: the longitudinal support forces balance the creep
     *  forces and the rail's inertia whatever the tolerance); an
     *  iteration callback's last call saw the rail before that last
     *  change, below the tolerance. */
    VTB_OPT_TOLERANCE = 3,
    VTB_OPT_MAX_ITERATIONS = 4, /**< vehicle/track iterations a step (50) */
    VTB_OPT_STOP_SPEED = 5,     /**< car body speed that ends a stop, m/s (0.01) */
    VTB_OPT_SPEED = 6,          /**< initial speed v0, m/s (51.39, 185 km/h) */
    VTB_OPT_BRAKE_TIME = 7,     /**< time of brake application, s (0) */
    /** Brake rise time, s (0): torque (or rigid deceleration) grows
     *  linearly from 0 at BRAKE_TIME to its target at BRAKE_TIME + RISE. */
    VTB_OPT_BRAKE_RISE = 8,
    /** Initial chainage of the car body centre, m (50). */
    VTB_OPT_START_CHAINAGE = 9,
    /** Standstill, s, [0, 1e9] (0).  0: the run counts as stopped as soon
     *  as every car body is below VTB_OPT_STOP_SPEED once the brakes are
     *  applied, and a run starting at or below it is stopped at init and
     *  takes no step (libvtbrake 1.1).  > 0: at that moment the train
     *  starts to STAND, and the run counts as stopped (VTB_Q_STOPPED)
     *  only after it has stood for this long.  While it stands, every
     *  wheel is held (with VTB_OPT_STAND_HOLD_AT_REST = 1, each from
     *  the step it has come to rest): its spin and longitudinal motion
     *  are at rest (a
     *  parking or holding brake, whatever the brake torque), and the
     *  longitudinal contact force is the reaction that the wheel's
     *  equilibrium needs (on a grade, the car's share of m g sin(theta)),
     *  not the Polach law's, whose creepage slip / max(v, V_MIN) would
     *  otherwise let a held vehicle creep downhill.  A wheel whose
     *  reaction exceeds mu0 P slides: it is released to the Polach law
     *  for that step (VTB_W_LOCKED stays 1).  Everything else keeps being
     *  integrated, the vertical vehicle/track dynamics and the car bodies'
     *  motion on their suspension, so a host can settle a deck under a
     *  parked vehicle.  Speed 0 (or below the stop speed) at init stands
     *  from the first step when the brakes apply at t = 0.  The braking
     *  distance and time are those of the moment standing began.  Not
     *  with VTB_VEHICLE_BRAKE_REACTION = 1 (init refuses it: the holding
     *  torque's reaction on the bogie is not modelled). */
    VTB_OPT_STAND_TIME = 10,
    /** The leading car's extra aerodynamic term, N s^2/m^2 for the whole
     *  car (since 1.3), finite, >= 0 (0): the pressure drag of the train's
     *  nose and tail, which the published splits of the Davis C give
     *  apart from the per-car part (VTB_VEHICLE_DAVIS_C).  Added to the
     *  leading car's C (and multiplied by the tunnel factor with it); the
     *  half vehicle takes half.  Can change during a run. */
    VTB_OPT_DAVIS_LEAD_C = 11,
    /** How the wheels pass to held when the train starts to stand
     *  (VTB_OPT_STAND_TIME > 0), a switch (since 1.3), 0 or 1 (0).
     *  0: every wheel is held from the step the train starts to stand, as
     *  in 1.2, whatever it still does; at the default stop speed a wheel
     *  still turning is stopped in one step, which puts a spike of about a
     *  millisecond into the longitudinal contact and support forces
     *  (docs/bridge.md section 10).  1: each wheel stays on the Polach law,
     *  with the brake lock complementarity, until it has come to rest
     *  itself, and is held from then on while the train stands: at rest
     *  means that in the step its rim speed Rw omega is zero (the brake
     *  holds the spin) or at most 1e-4 m/s in magnitude, and its
     *  longitudinal speed changes sign or ends the step at most 1e-4 m/s
     *  in magnitude.  The step in which a wheel comes to rest is solved
     *  with it held.  The passage is then continuous: the force steps by
     *  what holding a wheel at 1e-4 m/s takes, not by a wheel's speed at
     *  the stop speed.  A wheel that never comes to rest (one that keeps
     *  sliding faster than 1e-4 m/s, e.g. on a grade steeper than its
     *  adhesion holds) stays on the Polach law while the train stands.
     *  The braking distance and time stay those of the
     *  moment standing began.  No effect without VTB_OPT_STAND_TIME or
     *  with the rigid contact law.  Only before the run is prepared. */
    VTB_OPT_STAND_HOLD_AT_REST = 12
};

/** Set an option (enum vtb_option).  Only TOLERANCE, MAX_ITERATIONS,
 *  STOP_SPEED and DAVIS_LEAD_C can change during a run; the others can only be set before
 *  the system is prepared (VTB_E_STATE afterwards; vtb_integrator_reset()
 *  returns there). */
VTB_API int vtb_integrator_set_option(vtb_integrator *integrator, int key,
                                      double value);
VTB_API int vtb_integrator_get_option(const vtb_integrator *integrator,
                                      int key, double *value);
/**
 * The values vtb_integrator_set_option() accepts for option key: every
 * finite value in [*min, *max] (both bounds accepted; an option with no
 * upper limit reports DBL_MAX), whole numbers only for
 * VTB_OPT_MAX_ITERATIONS.  Either pointer may be NULL.  Whether the value
 * can also be set during a run is said at vtb_integrator_set_option().
 */
VTB_API int vtb_integrator_option_bounds(const vtb_integrator *integrator,
                                         int key, double *min, double *max);

/* Brake torque ----------------------------------------------------------- */

/**
 * Target brake torque, N m (>= 0), of one wheel (0..3; in a train
 * 0..4n-1, numbered through the train) or of all (VTB_ALL_WHEELS).  Takes
 * effect from the next step, subject to the brake time and rise time (see
 * VTB_OPT_BRAKE_RISE).  Default 0.  Ignored by the rigid contact law,
 * which prescribes the deceleration instead.
 */
VTB_API int vtb_integrator_set_brake_torque(vtb_integrator *integrator,
                                            int wheel, double torque);
/** Target brake torque, N m, of each wheel of car `car` (0..n-1, or
 *  VTB_ALL_CARS).  As vtb_integrator_set_brake_torque(). */
VTB_API int vtb_integrator_set_car_brake_torque(vtb_integrator *integrator,
                                                int car, double torque);
/** Car index meaning "every car of the train". */
#define VTB_ALL_CARS (-1)
/**
 * Brake delay of car `car` (or VTB_ALL_CARS), s in [0, 1e4]: its brakes
 * apply at VTB_OPT_BRAKE_TIME + delay (and rise over VTB_OPT_BRAKE_RISE
 * from there), e.g. k times a propagation delay for car k.  Default 0.
 * Only before the run is prepared (VTB_E_STATE afterwards).  The train's
 * brake application, from which distances count, stays VTB_OPT_BRAKE_TIME.
 */
VTB_API int vtb_integrator_set_car_brake_delay(vtb_integrator *integrator,
                                               int car, double delay);

/* Brake control and brake heat ------------------------------------------- */

/*
 * Three optional parts of the brake system, each off by default (with all
 * three off every result is bit-identical to a library without them);
 * docs/downhill.md gives the models, the sources and the measured checks.
 *
 * Speed holding (drag braking on a long descent): a PI controller per car
 * sets the brake torque of each of the car's wheels (all alike) to hold
 * the car body at VTB_BRAKE_HOLD_SPEED, from the start of the run until
 * VTB_BRAKE_HOLD_END_TIME or VTB_BRAKE_HOLD_END_DISTANCE:
 *   T = clamp(T_ff + Kp e + Ki integral(e dt), 0, T_max),  e = v - V,
 * with T_ff = F_g Rw / 4, F_g the car's along-track gravity force on the
 * gradient under each of its bodies (the line's gradient profile, which a
 * train's brake control knows), and anti-windup by clamping: the integral
 * stops while the output is saturated in the direction of the error.
 * While it holds, it replaces the host's target torques of the car (and
 * their brake time, rise and delay); when the hold ends, they act again.
 *
 * Wheel slide protection (WSP), per wheel: in this half-vehicle model a
 * wheel stands for one axle, and modern high-speed WSP (UIC 541-05,
 * EN 15595) has one dump valve per axle, so "per wheel" is "per axle";
 * per bogie would brake the two axles of a bogie alike although braking
 * pitch loads the leading one more.  Before each step, for each wheel:
 * slip s = v_car - Rw omega against the car body's speed, and the wheel's
 * circumferential deceleration beyond the car body's, a (filtered over
 * VTB_BRAKE_WSP_FILTER).  With s_dump = SLIP_ABS + SLIP_REL v_car and
 * s_low = DECEL_SLIP s_dump:
 *   dump     (let through less, at DUMP_RATE)    if s > s_dump, or a > DECEL
 *            and s > s_low, unless the wheel already re-accelerates
 *            (a < -REACCEL);
 *   hold     (keep the torque)                    else while the wheel
 *            re-accelerates;
 *   reapply  (at REAPPLY_RATE up to the demand)   else.
 * The share of the demand let through (VTB_WB_WSP_FACTOR) scales the
 * demand.  A watchdog (EN 15595 5.1.4, the safety timer) locks a wheel's
 * WSP out for the rest of the run once it has kept the torque below the
 * demand, dumping or holding, for VTB_BRAKE_WSP_WATCHDOG without a
 * reapplication; below VTB_BRAKE_WSP_MIN_SPEED the WSP reapplies and
 * stays out, so the train comes to a braked standstill.  The reference
 * speed is the car body's true speed (a real device estimates it from the
 * axles and a radar).  The standards give no public thresholds; the
 * defaults are assumptions stated at each key.
 *
 * Order in a step: the host's step callback runs FIRST (it sets target
 * torques, or changes these keys); then, for each car, the demand is the
 * holding controller's torque while it holds, else target x brake ramp;
 * then the WSP scales it; then the brake fade (below) scales it; that is
 * the torque the step applies (VTB_W_TORQUE).  So a host's callback sees
 * the built-in controller and WSP of the last step and can override their
 * keys, and the built-in WSP protects whatever the host demands.  Under
 * the rigid contact law there are no brake torques, and neither the
 * controller nor the WSP acts.
 *
 * Brake heat: each wheel (a half wheelset) carries VTB_BRAKE_HEAT_DISCS
 * brake discs, lumped into one heat capacity C (all discs alike):
 *   C dT/dt = share P_brake - h(omega) A_c (T - T_amb)
 *             - emissivity sigma A_r (T^4 - T_amb^4),
 * P_brake the wheel's brake power (torque times spin rate), A_c the
 * convective area, A_r the friction faces, h from the rotating-disc
 * correlation of Cobb & Saunders (Proc. R. Soc. A 236, 1956):
 *   Nu = h r_o / k_air = max(0.36 Re^0.5, 0.015 Re^0.8), Re = omega r_o^2 / nu_air,
 * not below VTB_BRAKE_HEAT_H_MIN.  The heat is a split of the brake work,
 * not a new sink: VTB_WB_BRAKE_ENERGY of the wheels adds up to
 * VTB_Q_ENERGY_BRAKE_WORK; share of it enters the discs
 * (VTB_WB_HEAT_INPUT), the rest the pads (not modelled), and what enters
 * is stored, convected or radiated (STORED + CONVECTED + RADIATED = INPUT
 * to round-off: Crank-Nicolson on convection, radiation explicit).  The
 * mechanical energy account is untouched.  An optional fade lowers the
 * delivered torque: factor max(FADE_MIN, 1 - FADE (T - FADE_ONSET)) above
 * FADE_ONSET (off by default, FADE = 0).  Temperatures are in kelvin.
 *
 * Parameters by key: vtb_integrator_set_brake() and friends, as
 * vtb_integrator_set_option().  The VTB_BRAKE_HOLD_ and VTB_BRAKE_WSP_
 * keys can change at any time, also during a run and from the step
 * callback; the VTB_BRAKE_HEAT_ keys only before the run is prepared.
 */
enum vtb_brake_key {
    /** Speed to hold, m/s, in [0, 200] (0: no speed holding, the default).
     *  The car bodies start at VTB_OPT_SPEED; set it to the same value for
     *  a hold from the start. */
    VTB_BRAKE_HOLD_SPEED = 0,
    /** Proportional gain, N m per m/s per wheel, [0, 1e9] (3000).  With
     *  HOLD_KI: a critically damped loop of natural frequency 0.5 rad/s for
     *  the default car (4 Kp / Rw = 2 w M_eff, 4 Ki / Rw = w^2 M_eff,
     *  M_eff = M + 4 Jw / Rw^2 = 26 371 kg): slow beside the car body's
     *  longitudinal suspension (about 4 rad/s), so the loop does not excite
     *  it, and fast enough that a 20 per mille step of the gradient that
     *  the feed-forward did not see costs under 0.5 km/h. */
    VTB_BRAKE_HOLD_KP = 1,
    /** Integral gain, N m per m per wheel, [0, 1e9] (750; see HOLD_KP). */
    VTB_BRAKE_HOLD_KI = 2,
    /** 1 (default): add the grade's torque F_g Rw / 4 (feed-forward); 0:
     *  PI alone. */
    VTB_BRAKE_HOLD_FEEDFORWARD = 3,
    /** Largest torque the controller asks of a wheel, N m, (0, 1e6]
     *  (7000: the paper's reasonable torque on dry rail). */
    VTB_BRAKE_HOLD_TORQUE_MAX = 4,
    /** Simulated time at which the hold ends, s, [0, 1e9] (0: never). */
    VTB_BRAKE_HOLD_END_TIME = 5,
    /** Travel of the leading car body since the start at which the hold
     *  ends, m, [0, 1e9] (0: never). */
    VTB_BRAKE_HOLD_END_DISTANCE = 6,
    /** Settling: the controller of a car has settled at the start of the
     *  first interval of VTB_BRAKE_HOLD_SETTLE_TIME over which |v - V|
     *  stayed within this band, m/s, (0, 100] (0.5 km/h = 0.1389 m/s);
     *  VTB_CB_HOLD_ERROR_MAX is the largest |v - V| from then on. */
    VTB_BRAKE_HOLD_SETTLE_BAND = 7,
    /** Length of that interval, s, [0, 1e4] (5). */
    VTB_BRAKE_HOLD_SETTLE_TIME = 8,
    /** 1: wheel slide protection on; 0 (default): off.  Switching it on
     *  again clears the watchdog's lock-outs. */
    VTB_BRAKE_WSP = 9,
    /** Slip velocity that dumps at any speed, m/s, [0, 100] (1.5 km/h =
     *  0.4167 m/s, assumed). */
    VTB_BRAKE_WSP_SLIP_ABS = 10,
    /** Slip that dumps in proportion to the speed, [0, 1] (0.04, assumed:
     *  with SLIP_ABS, 2.5 m/s at 185 km/h, beyond the peak of the wet
     *  Polach curve there, about 2 m/s, and 1.2 m/s at 70 km/h). */
    VTB_BRAKE_WSP_SLIP_REL = 11,
    /** s_low / s_dump: the deceleration criterion dumps only above the
     *  slip s_low, [0, 1] (0.5, assumed: so the creep building up at a
     *  brake onset, a wheel deceleration of tens of m/s^2 for a few ms,
     *  does not dump). */
    VTB_BRAKE_WSP_DECEL_SLIP = 12,
    /** Wheel deceleration beyond the car body's that dumps once the slip
     *  exceeds s_low, m/s^2, [0, 1e4] (3.0, assumed: above the 1-3.6 m/s^2
     *  a car brakes at, far below the 10-20 m/s^2 of a wheel running away
     *  past the adhesion peak). */
    VTB_BRAKE_WSP_DECEL = 13,
    /** Wheel re-acceleration beyond the car body's that holds, m/s^2,
     *  [0, 1e4] (1.0, assumed). */
    VTB_BRAKE_WSP_REACCEL = 14,
    /** Dump rate, share of the demand per second, (0, 1e4] (4: full release
     *  in 0.25 s, assumed, the venting time of a brake cylinder through a
     *  WSP valve). */
    VTB_BRAKE_WSP_DUMP_RATE = 15,
    /** Reapplication rate, share of the demand per second, (0, 1e4] (1:
     *  full reapplication in 1 s, assumed; refilling is slower than
     *  venting). */
    VTB_BRAKE_WSP_REAPPLY_RATE = 16,
    /** Watchdog time, s, (0, 1e4] (3, assumed: several dump cycles, and a
     *  bound on how long a faulty valve can keep an axle unbraked). */
    VTB_BRAKE_WSP_WATCHDOG = 17,
    /** Car body speed below which the WSP stays out, m/s, [0, 200] (5 km/h
     *  = 1.389 m/s, assumed). */
    VTB_BRAKE_WSP_MIN_SPEED = 18,
    /** Time constant of the deceleration filter, s, [0, 10] (0.01, assumed:
     *  a speed sensor's pulse counting over about 10 ms). */
    VTB_BRAKE_WSP_FILTER = 19,
    /** 1: brake heat model on; 0 (default): off. */
    VTB_BRAKE_HEAT = 20,
    /** Brake discs per wheel (per half wheelset), a whole number in [1, 8]
     *  (2: four axle-mounted discs per axle, as on TGV and ICE trailer
     *  axles). */
    VTB_BRAKE_HEAT_DISCS = 21,
    /** Outer radius of a disc's friction ring, m, (0, 2] (0.32: the 640 mm
     *  discs of high-speed trailer axles). */
    VTB_BRAKE_HEAT_OUTER_RADIUS = 22,
    /** Inner radius of the friction ring, m, [0, 2), below the outer
     *  radius (0.19, assumed). */
    VTB_BRAKE_HEAT_INNER_RADIUS = 23,
    /** Thickness of solid metal over the ring, m, (0, 1] (0.07: with the
     *  radii, 115 kg of steel, the mass quoted for 640 x 110 mm ventilated
     *  discs; the vents take the rest of the 110 mm). */
    VTB_BRAKE_HEAT_THICKNESS = 24,
    /** Density of the disc, kg/m^3, (0, 1e5] (7850, steel). */
    VTB_BRAKE_HEAT_DENSITY = 25,
    /** Specific heat of the disc, J/(kg K), (0, 1e5] (462, steel). */
    VTB_BRAKE_HEAT_SPECIFIC_HEAT = 26,
    /** Share of the brake work that enters the disc, [0, 1] (0.9: the heat
     *  partition of a steel disc against sintered pads by the ratio of
     *  their thermal effusivities, about 0.9 (Limpert, Brake Design and
     *  Safety); the rest heats the pads). */
    VTB_BRAKE_HEAT_SHARE = 27,
    /** Convective area over the two friction faces, [1, 100] (2, assumed:
     *  a ventilated disc's vent channels about double the wetted area). */
    VTB_BRAKE_HEAT_AREA_FACTOR = 28,
    /** Thermal conductivity of air, W/(m K), (0, 10] (0.026, at 20 C). */
    VTB_BRAKE_HEAT_AIR_CONDUCTIVITY = 29,
    /** Kinematic viscosity of air, m^2/s, (0, 1] (1.6e-5, at 20 C). */
    VTB_BRAKE_HEAT_AIR_VISCOSITY = 30,
    /** Lowest convection coefficient (still air), W/(m^2 K), [0, 1e4] (5,
     *  free convection of a vertical plate, assumed). */
    VTB_BRAKE_HEAT_H_MIN = 31,
    /** Emissivity of the friction faces, [0, 1] (0.6, oxidised steel; 0
     *  turns radiation off). */
    VTB_BRAKE_HEAT_EMISSIVITY = 32,
    /** Ambient temperature, K, (0, 2000] (293.15, 20 C). */
    VTB_BRAKE_HEAT_AMBIENT = 33,
    /** Disc temperature at the start, K, [0, 2000] (0: the ambient). */
    VTB_BRAKE_HEAT_INITIAL = 34,
    /** Fade: loss of torque per kelvin above FADE_ONSET, 1/K, [0, 1] (0:
     *  no fade.  There is no public law for a given pad; a linear loss is
     *  the simplest that the pad makers' curves of the friction
     *  coefficient against temperature suggest, e.g. 1e-3 /K, 20 % at
     *  200 K above the onset, assumed). */
    VTB_BRAKE_HEAT_FADE = 35,
    /** Temperature where fade begins, K, (0, 2000] (673.15, 400 C, assumed). */
    VTB_BRAKE_HEAT_FADE_ONSET = 36,
    /** Smallest fade factor, [0, 1] (0.5, assumed). */
    VTB_BRAKE_HEAT_FADE_MIN = 37
};

/** Set a brake-system parameter (enum vtb_brake_key): VTB_E_KEY for an
 *  unknown key, VTB_E_INVALID for a value out of its range (the message
 *  says which), VTB_E_STATE for a VTB_BRAKE_HEAT_ key once the run is
 *  prepared. */
VTB_API int vtb_integrator_set_brake(vtb_integrator *integrator, int key, double value);
/** Read a brake-system parameter into *value. */
VTB_API int vtb_integrator_get_brake(const vtb_integrator *integrator, int key,
                                     double *value);
/** The values vtb_integrator_set_brake() accepts for key: every finite
 *  value in [*min, *max] (both accepted; no upper limit reports DBL_MAX),
 *  whole numbers only for the on/off keys (0 or 1) and
 *  VTB_BRAKE_HEAT_DISCS.  Either pointer may be NULL. */
VTB_API int vtb_integrator_brake_bounds(const vtb_integrator *integrator, int key,
                                        double *min, double *max);

/* Step callback ---------------------------------------------------------- */

/**
 * Called before every step.  The host may read the integrator and set brake
 * torques (vtb_integrator_set_brake_torque) from it, e.g. to run wheel slide
 * protection; stepping from inside the callback is refused.  A non-zero
 * return stops the step with VTB_E_CALLBACK, the state left at the last
 * completed step.  It runs before the built-in speed holding and wheel
 * slide protection of the step (see "Brake control").
 */
typedef int (*vtb_step_callback)(vtb_integrator *integrator, void *user);

/** Install (or with NULL remove) the per-step callback. */
VTB_API int vtb_integrator_set_callback(vtb_integrator *integrator,
                                        vtb_step_callback callback,
                                        void *user);

/* Stepping --------------------------------------------------------------- */

/**
 * Advance up to nsteps steps (nsteps >= 0).  Stepping ends early, with
 * VTB_OK, when the vehicle stops (VTB_Q_STOPPED becomes 1); a stopped
 * integrator does not advance further: step() on it returns VTB_OK and
 * takes no step (vtb_integrator_advance() says how many it took).  On a
 * solver or convergence failure the integrator enters a failed state: the
 * state of the last completed step stays readable, and further steps
 * return VTB_E_STATE until reset.
 */
VTB_API int vtb_integrator_step(vtb_integrator *integrator, int64_t nsteps);
/**
 * As vtb_integrator_step(), and *taken (if taken is not NULL) receives the
 * number of steps actually completed by this call: less than nsteps when
 * the vehicle stopped (VTB_OK) or a step failed (the error status); 0 on
 * an integrator that had already stopped, with VTB_OK.  So a host that
 * advances its own structure in step with the integrator can test
 * *taken == nsteps instead of VTB_Q_STOPPED.
 */
VTB_API int vtb_integrator_advance(vtb_integrator *integrator, int64_t nsteps,
                                   int64_t *taken);
/** Step until the vehicle stops or the simulated time reaches t_max (s).
 *  VTB_OK either way; VTB_Q_STOPPED tells which. */
VTB_API int vtb_integrator_run_until_stop(vtb_integrator *integrator,
                                          double t_max);

/* Queries ---------------------------------------------------------------- */

enum vtb_quantity {
    VTB_Q_TIME = 0,         /**< simulated time, s */
    VTB_Q_STEPS = 1,        /**< steps taken */
    VTB_Q_ITERATIONS = 2,   /**< vehicle/track iterations of the last step */
    VTB_Q_CHAINAGE = 3,     /**< car body chainage, m */
    VTB_Q_SPEED = 4,        /**< car body speed, m/s */
    VTB_Q_DECELERATION = 5, /**< car body deceleration (-acceleration), m/s^2 */
    VTB_Q_DISTANCE = 6,     /**< car body travel since brake application, m */
    VTB_Q_STOPPED = 7,      /**< 1 once the vehicle has stopped, else 0 */
    VTB_Q_BRAKING_DISTANCE = 8, /**< car body travel from brake application to the stop, m */
    VTB_Q_BRAKING_TIME = 9,     /**< time from brake application to the stop, s */
    /** (speed at brake application - stop speed) / braking time, m/s^2 */
    VTB_Q_MEAN_DECELERATION = 10,
    VTB_Q_MEAN_ITERATIONS = 11, /**< mean iterations per step */
    VTB_Q_GRADIENT = 12,        /**< gradient under the car body, per mille */
    /* Energy account, J, since the start.  All of it closes:
     * KINETIC + POTENTIAL + ELASTIC - (initial values)
     *   + BRAKE_WORK + SUSPENSION_DAMPING + TRACK_DAMPING + CREEP_DISSIPATION
     *   - CREEP_WORK_ON_RAIL - PROFILE_WORK = RESIDUAL (ideally 0), with
     *   the further terms the entries below name (COUPLER_DAMPING,
     *   BASE_WORK, PLASTIC_WORK, RAIL_LOAD_WORK, RESISTANCE_WORK). */
    VTB_Q_ENERGY_KINETIC = 13,   /**< vehicle (with spin) and rail kinetic */
    VTB_Q_ENERGY_POTENTIAL = 14, /**< gravity, vertical and along the grade */
    VTB_Q_ENERGY_ELASTIC = 15,   /**< suspension, track and Hertz springs */
    VTB_Q_ENERGY_BRAKE_WORK = 16, /**< energy taken by the brakes */
    VTB_Q_ENERGY_SUSPENSION_DAMPING = 17,
    VTB_Q_ENERGY_TRACK_DAMPING = 18, /**< supports and Rayleigh damping */
    /** Integral of creep force times slip velocity, all wheels. */
    VTB_Q_ENERGY_CREEP_DISSIPATION = 19,
    /** Work of the creep forces on the moving rail (the model's slip is
     *  measured against fixed ground, so this is not part of the
     *  dissipation). */
    VTB_Q_ENERGY_CREEP_WORK_ON_RAIL = 20,
    /** Work of the vertical contact forces through the wheels running over
     *  the slope of the rail profile (irregularity plus deflected rail), an
     *  exchange the 2-D vertical contact does not route into the
     *  longitudinal motion. */
    VTB_Q_ENERGY_PROFILE_WORK = 21,
    VTB_Q_ENERGY_RESIDUAL = 22,   /**< the balance above; should be ~0 */
    VTB_Q_ENERGY_INITIAL_KINETIC = 23, /**< kinetic energy at the start */
    VTB_Q_SPEED_AT_BRAKE = 24,   /**< car body speed at brake application */
    /** Work done ON THE RAIL by prescribed support-base motion
     *  (vtb_integrator_set_support_motion), J, positive when the moving
     *  bases feed energy into the track.  The model keeps each pad a
     *  spring and dashpot to fixed ground and moves its base through the
     *  right-hand-side force kz1 z + cz1 zd (kx1 x + cx1 xd) on the rail;
     *  this is the work of those forces on the rail's displacement, sum
     *  over the steps of du . (f_old + f_new) / 2.  An input to the
     *  account: the residual subtracts it like CREEP_WORK_ON_RAIL.  It is
     *  NOT the work the supports do on the host's structure (that is
     *  VTB_Q_ENERGY_INTERFACE_WORK), nor minus it: the two differ by the
     *  pads' own energy change relative to the moving bases.  The account
     *  keeps the pads' elastic energy kz1 u^2 / 2 relative to fixed ground,
     *  and this work pays for it: every base moved slowly by Z, up or down,
     *  the rail following, gives kz1 Z^2 / 2 (plus cz1 Z^2 / T for a ramp
     *  over T) a support, positive both ways, while the real pads are not
     *  strained and the interface work is ~0 (tests/bridge/test_base_work).
     *  examples/bridge prints both for its stop on a span (docs/bridge.md
     *  section 5, checked by scripts/check_docs.py). */
    VTB_Q_ENERGY_BASE_WORK = 25,
    /** Energy dissipated by the couplers' dampers, J (0 for one car); the
     *  couplers' springs are part of ELASTIC.  The residual counts it like
     *  SUSPENSION_DAMPING. */
    VTB_Q_ENERGY_COUPLER_DAMPING = 26,
    VTB_Q_CARS = 27, /**< number of cars */
    /** Work dissipated by the supports' plastic slip, J: the sum of
     *  f_max |du_p| over the slips, plus the elastic energy a support
     *  gives up when it changes between loaded and unloaded (its force
     *  kept, or falling to the unloaded limit).  The residual counts it
     *  like TRACK_DAMPING.  0 with the linear law. */
    VTB_Q_ENERGY_PLASTIC_WORK = 28,
    /** Work done on the rail by the distributed rail loads
     *  (vtb_integrator_add_rail_load), J; an input to the account like
     *  BASE_WORK. */
    VTB_Q_ENERGY_RAIL_LOAD_WORK = 29,
    /** The work the supports' forces have done ON THE HOST'S STRUCTURE
     *  through the base motion since init, J (since 1.3): the sum over the
     *  supports and the steps of the force a pad passes to its base (z up,
     *  x forward: -force_vertical and force_longitudinal of
     *  vtb_integrator_get_supports, at the step's start and end, averaged)
     *  times the base's displacement over the step (the z and x given to
     *  the motion calls).  Positive when the track puts energy into the
     *  structure (a deck deflecting under the vehicle).  A host closes its
     *  own energy with it: the structure's kinetic and strain energy plus
     *  what it dissipated equal this work, to the host's time
     *  discretisation (exactly for a strongly coupled host that integrates
     *  by the trapezoid, as Newmark's average acceleration does; a
     *  staggered host applies forces one step old and differs by that
     *  lag).  Not part of the residual (the track's account holds
     *  VTB_Q_ENERGY_BASE_WORK); 0 without base motion.  Costs a step
     *  O(the supports that moved). */
    VTB_Q_ENERGY_INTERFACE_WORK = 30,
    /** Work done against the running resistance (the Davis law,
     *  VTB_VEHICLE_DAVIS_A..C, VTB_OPT_DAVIS_LEAD_C, tunnels) since the
     *  start, J, >= 0 (since 1.3): mean force of the step times the car
     *  body's travel, all cars.  The residual counts it like BRAKE_WORK.
     *  0 without resistance. */
    VTB_Q_ENERGY_RESISTANCE_WORK = 31
};

/* In a train, the VTB_Q_ quantities that name "the car body" (CHAINAGE,
 * SPEED, DECELERATION, DISTANCE, BRAKING_DISTANCE, ..., GRADIENT) are the
 * leading car's; STOPPED is 1 once every car body is below the stop speed;
 * the energies are the whole train's. */

/** A scalar quantity (enum vtb_quantity) into *value.  The getters of the
 *  integrator never return a non-finite value: should one arise (only an
 *  extreme parameter set can overflow a derived quantity) they return
 *  VTB_E_NUMERIC instead. */
VTB_API int vtb_integrator_get(const vtb_integrator *integrator, int key,
                               double *value);
/** Copy the 21 vehicle displacements, velocities and accelerations (DOF
 *  order of vtb_vehicle; in a train, the leading car's); any pointer may
 *  be NULL to skip it.  Vertical displacements are measured from the
 *  unloaded touching position, longitudinal ones from the car's start. */
VTB_API int vtb_integrator_get_state(const vtb_integrator *integrator,
                                     double *q, double *qd, double *qdd);

enum vtb_wheel_quantity {
    VTB_W_VERTICAL_FORCE = 0,  /**< P, N, compressive >= 0 */
    VTB_W_CREEP_FORCE = 1,     /**< F, N, positive when it brakes the wheel */
    VTB_W_CREEPAGE = 2,        /**< slip / max(v, V_MIN) */
    VTB_W_SLIP_VELOCITY = 3,   /**< v - Rw omega, m/s */
    VTB_W_SPIN_RATE = 4,       /**< omega, rad/s */
    VTB_W_LOCKED = 5,          /**< 1 while the brake holds the wheel locked */
    VTB_W_TORQUE = 6,          /**< brake torque acting now, N m */
    VTB_W_CHAINAGE = 7,        /**< contact point chainage, m */
    VTB_W_SPEED = 8,           /**< wheel centre speed v, m/s */
    VTB_W_FRICTION = 9,        /**< Polach friction coefficient mu now */
    /* The lock counters (LOCKED_TIME, LOCK_EVENTS, RELEASE_EVENTS,
     * FIRST_LOCK_TIME) count while the car body moves faster than 5 km/h
     * (1.389 m/s; since 1.3): a wheel held as its car comes to rest, or
     * stands, is not a lock, nor is a lock that begins below that speed
     * (where a wheel slide protection is out too).  VTB_W_LOCKED itself is
     * the wheel's state at any speed. */
    VTB_W_LOCKED_TIME = 10,    /**< total time locked, s */
    VTB_W_LOCK_EVENTS = 11,    /**< number of times it locked */
    VTB_W_RELEASE_EVENTS = 12, /**< number of times a counted lock was released */
    VTB_W_MAX_CREEPAGE = 13,
    VTB_W_MAX_VERTICAL_FORCE = 14,     /**< N */
    VTB_W_MAX_CREEP_FORCE = 15,        /**< max |F|, N */
    VTB_W_FRICTIONAL_WORK = 16,        /**< integral of F * slip, J */
    VTB_W_TARGET_TORQUE = 17,          /**< commanded target torque, N m */
    VTB_W_RAIL_VERTICAL = 18,  /**< rail displacement under the wheel, m */
    VTB_W_RAIL_LONGITUDINAL = 19, /**< rail axial displacement there, m */
    VTB_W_IRREGULARITY = 20,   /**< irregularity under the wheel, m */
    VTB_W_FIRST_LOCK_TIME = 21 /**< time of the first lock, s; -1 if none */
};

/** A per-wheel quantity (enum vtb_wheel_quantity) of wheel 0..3 (in a
 *  train 0..4n-1, numbered through the train front to rear). */
VTB_API int vtb_integrator_get_wheel(const vtb_integrator *integrator,
                                     int wheel, int key, double *value);

/** Per-wheel brake quantities (vtb_integrator_get_wheel_brake). */
enum vtb_wheel_brake_quantity {
    /** Torque demanded of the wheel for the last step, before the WSP and
     *  fade: the controller's while it holds, else target x ramp, N m. */
    VTB_WB_DEMAND = 0,
    VTB_WB_WSP_FACTOR = 1, /**< share of the demand the WSP lets through, 0..1 */
    /** 0 idle, 1 dump, 2 hold, 3 reapply, 4 locked out by the watchdog. */
    VTB_WB_WSP_STATE = 2,
    VTB_WB_WSP_DUMPS = 3,     /**< number of dump phases begun */
    VTB_WB_WSP_DUMP_TIME = 4, /**< total time dumping, s */
    VTB_WB_WSP_LOCKED_OUT = 5, /**< 1 once the watchdog locked the WSP out */
    VTB_WB_FADE = 6,          /**< fade factor on the torque, 0..1 (1 without heat) */
    /* the ones below need VTB_BRAKE_HEAT (VTB_E_STATE without) */
    VTB_WB_DISC_TEMPERATURE = 7,     /**< K */
    VTB_WB_DISC_TEMPERATURE_MAX = 8, /**< highest so far, K */
    /* the two below are kept with or without heat */
    /** Work of the wheel's brake since the start, J; the wheels' sum is
     *  VTB_Q_ENERGY_BRAKE_WORK (to round-off). */
    VTB_WB_BRAKE_ENERGY = 9,
    /** Time average of the acting torque since the start, N m. */
    VTB_WB_MEAN_TORQUE = 10,
    VTB_WB_HEAT_INPUT = 11,     /**< heat into the discs, J (share x brake energy) */
    VTB_WB_HEAT_STORED = 12,    /**< C (T - T_start), J */
    VTB_WB_HEAT_CONVECTED = 13, /**< J */
    VTB_WB_HEAT_RADIATED = 14,  /**< J */
    VTB_WB_CONVECTION = 15,     /**< convection coefficient h now, W/(m^2 K) */
    VTB_WB_HEAT_CAPACITY = 16   /**< C of the wheel's discs, J/K */
};

/** A per-wheel brake quantity (enum vtb_wheel_brake_quantity) of wheel
 *  0..4n-1; the heat quantities give VTB_E_STATE without the heat model. */
VTB_API int vtb_integrator_get_wheel_brake(const vtb_integrator *integrator, int wheel,
                                           int key, double *value);

enum vtb_monitor_quantity {
    VTB_M_VERTICAL_DISPLACEMENT = 0,     /**< rail z, m */
    VTB_M_LONGITUDINAL_DISPLACEMENT = 1, /**< rail x, m */
    VTB_M_VERTICAL_VELOCITY = 2,         /**< m/s */
    VTB_M_LONGITUDINAL_VELOCITY = 3,     /**< m/s */
    VTB_M_VERTICAL_ACCELERATION = 4,     /**< m/s^2 */
    VTB_M_LONGITUDINAL_ACCELERATION = 5, /**< m/s^2 */
    VTB_M_CHAINAGE = 6 /**< track position of the point (ring coordinate on
                            the circular track), m */
};

/** Number of monitor points the integrator copied from its track. */
VTB_API int vtb_integrator_monitor_count(const vtb_integrator *integrator, int *n);
/** A rail response (enum vtb_monitor_quantity) at monitor point index. */
VTB_API int vtb_integrator_get_monitor(const vtb_integrator *integrator,
                                       int index, int key, double *value);
/**
 * A rail response (enum vtb_monitor_quantity) at n rail points at once,
 * anywhere on the track (since 1.3): values[i] is the quantity at chainage
 * x[i], m, as a monitor point there would report it (the same
 * interpolation, the loaded element's own bending included); on the
 * circular track a chainage is taken modulo the ring, on the long track one
 * outside [0, length] is VTB_E_RANGE.  VTB_M_CHAINAGE gives x[i] back.
 * After init; O(n) (one element search each); n == 0 reads nothing.  For
 * many points each step, e.g. a host's deck sampled at its own nodes.
 */
VTB_API int vtb_integrator_get_rail_points(const vtb_integrator *integrator, int n,
                                           const double *x, int key, double *values);

/** Per-car quantities (vtb_integrator_get_car). */
enum vtb_car_quantity {
    VTB_C_CHAINAGE = 0,     /**< car body chainage, m */
    VTB_C_SPEED = 1,        /**< car body speed, m/s */
    VTB_C_DECELERATION = 2, /**< car body deceleration, m/s^2 */
    VTB_C_PITCH = 3,        /**< car body pitch, rad, nose-up positive */
    VTB_C_BOUNCE = 4,       /**< car body vertical displacement, m */
    VTB_C_DISTANCE = 5,     /**< car body travel since the train's brake application, m */
    VTB_C_BRAKE_DELAY = 6,  /**< the car's brake delay, s */
    VTB_C_FIRST_WHEEL = 7,  /**< train-wide index of the car's first wheel */
    VTB_C_MAX_DECELERATION = 8, /**< largest car body deceleration so far, m/s^2 */
    VTB_C_OFFSET = 9,       /**< body centre's chainage minus the leading car's at the start, m (<= 0) */
    /** Running resistance on the car body (the half vehicle's half of the
     *  Davis law, tunnel and lead term included) as the last step used it,
     *  N, positive when it opposes forward motion (since 1.3). */
    VTB_C_RESISTANCE_FORCE = 10,
    /** Work done against the car's running resistance since the start, J
     *  (since 1.3); the cars' sum is VTB_Q_ENERGY_RESISTANCE_WORK. */
    VTB_C_RESISTANCE_ENERGY = 11
};

/** Number of cars of the train into *n (1 for vtb_integrator_create()). */
VTB_API int vtb_integrator_car_count(const vtb_integrator *integrator, int *n);
/** A per-car quantity (enum vtb_car_quantity) of car `car` (0-based). */
VTB_API int vtb_integrator_get_car(const vtb_integrator *integrator, int car,
                                   int key, double *value);
/** The 21 DOFs of car `car` as vtb_integrator_get_state() gives them for
 *  the leading car. */
VTB_API int vtb_integrator_get_car_state(const vtb_integrator *integrator,
                                         int car, double *q, double *qd,
                                         double *qdd);

/** Per-car quantities of the speed-holding controller
 *  (vtb_integrator_get_car_brake). */
enum vtb_car_brake_quantity {
    VTB_CB_HOLD_ACTIVE = 0,  /**< 1 while the car's controller holds */
    VTB_CB_HOLD_ERROR = 1,   /**< v - V of the car body, m/s (0 without hold) */
    VTB_CB_HOLD_SETTLED = 2, /**< 1 once settled (VTB_BRAKE_HOLD_SETTLE_BAND) */
    VTB_CB_HOLD_SETTLE_TIME = 3, /**< when it settled, s; -1 if not (yet) */
    VTB_CB_HOLD_ERROR_MAX = 4,   /**< largest |v - V| since settling, m/s */
    VTB_CB_HOLD_TORQUE = 5,      /**< the controller's torque per wheel, N m */
    /** its feed-forward part max(0, F_g - R) Rw / 4, N m (R: the car's
     *  running resistance, VTB_C_RESISTANCE_FORCE, 0 without; since 1.3) */
    VTB_CB_HOLD_FEEDFORWARD = 6,
    VTB_CB_HOLD_INTEGRAL = 7,    /**< its integral part Ki integral(e dt), N m */
    VTB_CB_GRADE_FORCE = 8       /**< the car's along-track gravity force F_g, N */
};

/** A per-car quantity of the speed-holding controller (enum
 *  vtb_car_brake_quantity) of car 0..n-1. */
VTB_API int vtb_integrator_get_car_brake(const vtb_integrator *integrator, int car, int key,
                                         double *value);

/** Per-coupler quantities (vtb_integrator_get_coupler).
 *  Coupler k joins car k and car k + 1 (0-based, front to rear). */
enum vtb_coupler_quantity {
    VTB_CP_FORCE = 0,           /**< force, N, positive in tension */
    VTB_CP_ELONGATION = 1,      /**< elongation d, m, positive in tension */
    VTB_CP_ELONGATION_RATE = 2, /**< dd/dt, m/s */
    VTB_CP_SPRING_FORCE = 3,    /**< the spring's part of FORCE, N */
    VTB_CP_DAMPER_FORCE = 4,    /**< the damper's part of FORCE, N */
    VTB_CP_MAX_TENSION = 5,     /**< largest force so far, N (>= 0) */
    VTB_CP_MAX_COMPRESSION = 6, /**< largest compressive force so far, N (>= 0) */
    VTB_CP_MAX_ELONGATION = 7,  /**< largest elongation so far, m */
    VTB_CP_MIN_ELONGATION = 8,  /**< smallest elongation so far, m */
    VTB_CP_ELASTIC_ENERGY = 9,  /**< 1/2 k g(d)^2, J */
    VTB_CP_DISSIPATED_ENERGY = 10 /**< damper work since the start, J */
};

/** A per-coupler quantity (enum vtb_coupler_quantity) of coupler
 *  `coupler` (0..n-2); VTB_E_RANGE for a train of one. */
VTB_API int vtb_integrator_get_coupler(const vtb_integrator *integrator,
                                       int coupler, int key, double *value);

/* Embedding in a structural model (bridge hosts) ------------------------- */

/*
 * Every rail node with a discrete support (a rail pad to the ground or to a
 * host structure) is a "support", numbered 0..n-1 along the track.  A host
 * that models the structure itself reads the forces the supports transmit
 * and may prescribe the motion of the support bases.  Order of calls:
 *
 *   create, options (SPEED, START_CHAINAGE, ...)
 *   vtb_integrator_support_count()               works before init
 *   vtb_integrator_get_support_range(chainage)   before init: chainages only
 *   vtb_integrator_update_support_motion()       optional: the deflected
 *                                                start (kept by init)
 *   vtb_integrator_init()                        static equilibrium on
 *                                                those bases
 *   each step:  vtb_integrator_get_support_range()     forces out
 *               (host advances its structure with them)
 *               vtb_integrator_update_support_motion() base motion in
 *               vtb_integrator_advance(it, 1, &taken)
 *
 * That staggered exchange lags the structure by one step.  For strong
 * coupling, an iteration callback (vtb_integrator_set_iteration_callback)
 * runs inside every vehicle/track iteration of a step: it reads the
 * supports' forces of the current iterate, solves the structure, sets the
 * base motion and asks for another iteration until its own test passes.
 * Base motion enters the track's right-hand side only; nothing is
 * refactored.  None of these calls prepares the integrator.
 *
 * The model is a half vehicle on ONE rail: its wheel loads are those of
 * half the vehicle, and the supports are that rail's pads.  Pair it with
 * the share of the structure that carries that rail (half of a deck whose
 * two rails load it alike, e.g. half its mass, stiffness and bearing
 * stiffness; docs/bridge.md section 5).
 *
 * Which supports belong to a structure: the library attaches none; the
 * host gives ranges by index.  The rule of docs/bridge.md: a structure
 * over chainages [x_begin, x_end] takes the supports with
 * x_begin <= x_s <= x_end (a pad right over a bearing rides on the deck's
 * end); where two structures meet at one chainage, the pad there belongs
 * to the structure behind it (lower chainage), and the one ahead takes
 * x_begin < x_s <= x_end.  Ranges given by update calls may overlap: the
 * last call wins for a support.
 */

/** Number of supports into *n (0 on the rigid track).  Works before init:
 *  the count follows from the track, n = length / spacing on the ring,
 *  length / spacing - 1 on the long track (its two end nodes are fixed);
 *  VTB_E_INVALID if the track's length is not a whole number of spacings
 *  (as init would say). */
VTB_API int vtb_integrator_support_count(const vtb_integrator *integrator, int *n);
/**
 * Copy out, for all n supports (n must equal vtb_integrator_support_count),
 * their chainage (m), the vertical force they transmit to what is below
 * (N, positive pushing down on the base: -(kz1 (z_rail - z_base) +
 * cz1 (dz_rail - dz_base))) and the longitudinal force (N, positive pushing
 * the base forward: kx1 (x_rail - x_base) + cx1 (dx_rail - dx_base)).  Any
 * array may be NULL.  On the circular track a support's chainage is the
 * absolute chainage of its ring node within half a ring of the middle of
 * the train (the car body for one car), so the ring's supports follow the
 * vehicle along the line.  Inside an iteration callback the forces are
 * those of the current iterate; otherwise those of the last completed
 * step, with the base motion that step used (a motion already set for the
 * next step does not count yet).  Copies every support: a host that needs
 * a few should use vtb_integrator_get_support_range().
 */
VTB_API int vtb_integrator_get_supports(const vtb_integrator *integrator, int n,
                                        double *chainage, double *force_vertical,
                                        double *force_longitudinal);
/**
 * As vtb_integrator_get_supports() for supports first .. first+n-1 only:
 * entry j of each array is support first + j.  Same meanings, signs and
 * state (inside the iteration callback, the current iterate); any array
 * may be NULL.  On the circular track the range wraps round the ring's end
 * (support (first + j) mod count), as for the motion calls; on the long
 * track a range past the end is VTB_E_RANGE.  0 <= first < count and
 * 0 <= n <= count; n == 0 reads nothing (VTB_OK).  Costs O(n), not
 * O(count): cheap enough for every strong-coupling iteration.  Before
 * init only the chainages can be read (the start's, for finding a
 * structure's supports); a force array then gives VTB_E_STATE.
 * VTB_E_STATE on the rigid track (no supports).
 */
VTB_API int vtb_integrator_get_support_range(const vtb_integrator *integrator, int first,
                                             int n, double *chainage,
                                             double *force_vertical,
                                             double *force_longitudinal);
/**
 * Resultant of the forces supports first .. first+n-1 transmit to what is
 * below (range rules of vtb_integrator_get_support_range(); state as
 * there): *force_vertical = sum fv_s (N, positive down on the base),
 * *force_longitudinal = sum fl_s (N, positive forward), and *moment =
 * sum fv_s (x_s - x_ref) (N m), the moment of the vertical forces about
 * the point at chainage x_ref (m) on the level of the pad bases: positive
 * when it turns the structure nose-down (the loads ahead of x_ref, in the
 * direction of travel, press down more), the opposite sense to the
 * vehicle's pitch.  The model is 2-D with the pads at rail-foot level, so
 * the longitudinal forces act on the level of the reference point and
 * have no lever arm in *moment: a host whose reference axis (a deck's
 * neutral axis) lies e below the pad bases adds e * *force_longitudinal
 * (same sense: a forward push above the axis turns it nose-down).  Any
 * output may be NULL.
 */
VTB_API int vtb_integrator_get_support_resultant(const vtb_integrator *integrator, int first,
                                                 int n, double x_ref,
                                                 double *force_vertical,
                                                 double *force_longitudinal,
                                                 double *moment);
/**
 * Prescribe the base motion of supports first .. first+n-1 (wrapping round
 * the ring on the circular track): vertical displacement z and velocity zd,
 * longitudinal displacement x and velocity xd (m, m/s; any array NULL means
 * zeros).  The values are those at the end of the next step.  Each call
 * replaces the whole base motion: every other support is fixed ground
 * (vtb_integrator_update_support_motion() changes a range only).  n == 0
 * fixes them all.  Values must be finite, |z|, |x| <= 1 m and
 * |zd|, |xd| <= 100 m/s.
 *
 * Before init: the motion is kept and init's static
 * equilibrium is found on it (the rail and the wheel loads sit on the
 * deflected bases: the displacements enter the static track solve as
 * kz1 z, kx1 x; the velocities act from the first step, the rail starting
 * at rest).  So a host that starts its structure in static equilibrium
 * under the vehicle gives that deflection here before init and sees no
 * transient.  This call does not run init.  vtb_integrator_reset() keeps a
 * motion given before init and drops one given during the run.
 * Inside the iteration callback it sets the motion of the current
 * iterate.  VTB_E_STATE on the rigid track.
 */
VTB_API int vtb_integrator_set_support_motion(vtb_integrator *integrator, int first, int n,
                                              const double *z, const double *zd,
                                              const double *x, const double *xd);
/**
 * As vtb_integrator_set_support_motion() for supports first .. first+n-1,
 * leaving every other support's base motion as it was (several structures
 * under one track: one call per structure).  Range rules of
 * vtb_integrator_get_support_range(); n == 0 changes nothing.  Before init
 * it sets the start's motion, as set_support_motion does.  Costs O(n).
 */
VTB_API int vtb_integrator_update_support_motion(vtb_integrator *integrator, int first,
                                                 int n, const double *z, const double *zd,
                                                 const double *x, const double *xd);
/**
 * Called after each vehicle/track iteration of a step with its number
 * (1, 2, ...).  Return 0 when the host is satisfied, 1 to ask for another
 * iteration (after changing the base motion), negative to abort the step
 * (VTB_E_CALLBACK, state left at the last completed step).  The step ends
 * when the contact forces have converged and the callback returned 0, or
 * fails with VTB_E_CONVERGENCE after VTB_OPT_MAX_ITERATIONS.
 */
typedef int (*vtb_iteration_callback)(vtb_integrator *integrator, int iteration, void *user);
/** Install (or with NULL remove) the iteration callback. */
VTB_API int vtb_integrator_set_iteration_callback(vtb_integrator *integrator,
                                                  vtb_iteration_callback callback, void *user);

/* Track-bridge interaction (docs/track-bridge.md) ------------------------ */

/*
 * Zero cars: vtb_integrator_create_train(0, NULL, NULL, track, contact,
 * &it) makes a track-only integrator (circular or long track; contact may
 * be NULL).  Its init finds the track's static equilibrium (loads,
 * temperature, base motion); car, wheel and coupler queries give
 * VTB_E_RANGE; it never stops: vtb_integrator_run_until_stop runs to
 * its t_max.
 */

/**
 * Add a distributed rail load over the chainages [x_begin, x_end]
 * (finite, x_begin < x_end; on the ring taken mod 2L, at most one ring
 * long): qx N/m forward (+x), qz N/m down, per metre of track (both
 * rails: the one-rail model takes half), finite.  moving != 0: the range
 * moves with the leading car body (x_begin, x_end are chainages at init,
 * shifted by the body's displacement since init; VTB_E_STATE with zero
 * cars).  ramp s (finite, >= 0): the load rises linearly from 0 at t = 0
 * to full at t = ramp (0: full at once).  A load with qz > 0 marks the
 * supports under it as loaded while its ramped value is not zero.  The
 * load enters the rail as nodal forces by the linear shape functions over
 * each element's covered part (consistent for the axial bar; vertically
 * the same weights, without nodal moments).  Before init or
 * between steps (not inside a callback).  Its index into *index if not
 * NULL.  On a long track the part beyond the ends is dropped.
 */
VTB_API int vtb_integrator_add_rail_load(vtb_integrator *integrator, double x_begin,
                                         double x_end, double qx, double qz, int moving,
                                         double ramp, int *index);
/** Replace load `index` (arguments as vtb_integrator_add_rail_load). */
VTB_API int vtb_integrator_set_rail_load(vtb_integrator *integrator, int index, double x_begin,
                                         double x_end, double qx, double qz, int moving,
                                         double ramp);
/** Remove every rail load. */
VTB_API int vtb_integrator_clear_rail_loads(vtb_integrator *integrator);
/** Number of rail loads into *n. */
VTB_API int vtb_integrator_rail_load_count(const vtb_integrator *integrator, int *n);

/**
 * Static equilibrium of the track now: the rail under its supports' laws
 * (the plastic state carried on from the present one, so that successive
 * calls are the codes' staged analysis), the rail loads at full value
 * (ramps ignored), the temperature, the host's base motion (the
 * displacements: the support forces read afterwards include the dampers'
 * share of any base velocity given, so a static analysis gives none) and
 * the wheels' present contact
 * forces held fixed.  The rail's velocities and accelerations are set to
 * zero; the time is unchanged; the envelope takes the new state.  After
 * init, between steps.  VTB_E_CONVERGENCE with a message if the plastic
 * iteration does not converge (the state is then the last iterate's and
 * the integrator fails: reset it).
 */
VTB_API int vtb_integrator_solve_static(vtb_integrator *integrator);

/**
 * Rail nodes: the finite-element mesh's nodes (the long track's two end
 * nodes included), node j at chainage j * (spacing / elements per span).
 * After init.
 */
VTB_API int vtb_integrator_rail_node_count(const vtb_integrator *integrator, int *n);
/**
 * Nodes first .. first+n-1 (O(n); the ring's range wraps, the long
 * track's past its end is VTB_E_RANGE): chainage x (m), the rail's axial
 * force N = EA (du/dx - alpha dT) (N, tension positive; at a node the
 * mean of its two elements, at the long track's end the end element's)
 * and stress N / A (Pa).  Any output may be NULL.  After init; inside the
 * iteration callback the current iterate's.
 */
VTB_API int vtb_integrator_get_rail_range(const vtb_integrator *integrator, int first, int n,
                                          double *x, double *N, double *stress);
/**
 * Supports first .. first+n-1 (the indexing and range rules of
 * vtb_integrator_get_support_range): the relative displacement
 * u_rel = x_rail - x_base (m), the plastic slip u_p (m, 0 with the linear
 * law) and the loaded flag (0/1, see vtb_resistance_law).  Any output
 * may be NULL.  After init.
 */
VTB_API int vtb_integrator_get_support_slip_range(const vtb_integrator *integrator, int first,
                                                  int n, double *u_rel, double *u_plastic,
                                                  int *loaded);
/**
 * Supports first .. first+n-1 (the indexing and range rules of
 * vtb_integrator_get_support_range): slipped[k] 1 if the support has
 * slipped since init, else 0, and *count the number of slipped supports
 * in the range.  A support has slipped when its law's return mapping went
 * plastic (the elastic trial force beyond f_max, so that u_p moved) in a
 * completed step or a static solve (init's included), or when its force
 * fell to the unloaded limit as it turned unloaded.  The move of u_p that
 * keeps a support's force through a loaded/unloaded switch is no slip;
 * the linear law never slips.  The flags last until reset (not
 * vtb_integrator_reset_envelope()); inside the iteration callback they
 * are the last completed step's.  Either output may be NULL.  After init.
 */
VTB_API int vtb_integrator_get_support_slipped_range(const vtb_integrator *integrator,
                                                     int first, int n, int *slipped,
                                                     int *count);
/**
 * The running envelope: largest and smallest stress per node (Pa), taken
 * after every step and every solve_static.  It is kept from init on a
 * track that uses any of the track-bridge features (a bilinear law or
 * zone, a rail temperature, a rail load, free ends, zero cars), else from
 * the first vtb_integrator_reset_envelope() (a 1.2 run does not pay for
 * it).  Range rules of vtb_integrator_get_rail_range; either output may be
 * NULL.
 */
VTB_API int vtb_integrator_get_rail_envelope(const vtb_integrator *integrator, int first, int n,
                                             double *stress_max, double *stress_min);
/** Largest |u_rel| per support (m), kept as the stress envelope is. */
VTB_API int vtb_integrator_get_support_envelope(const vtb_integrator *integrator, int first,
                                                int n, double *u_rel_max);
/** Restart the envelope from the present state (and keep it from now on
 *  whatever the track).  After init. */
VTB_API int vtb_integrator_reset_envelope(vtb_integrator *integrator);

#ifdef __cplusplus
}
#endif

#endif /* VTBRAKE_H */
