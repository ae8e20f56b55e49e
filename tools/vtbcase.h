/*
 * vtbcase.h - libvtbcase, the case library of vtbrake-run (tools/case.h)
 * behind a small C surface for bindings: the Python package reaches it by
 * ctypes, so that the case model, the flags and the run loop exist once.
 *
 * PRIVATE: libvtbcase.so is not part of libvtbrake's ABI nor of its API.
 * It has no soname version and no symbol versions; it is installed beside
 * the Python package (vtbrake/libvtbcase.so) for that package only and may
 * change with every release.  Programs should link libvtbrake.
 *
 * A session holds one case: the defaults, then a case file (JSON), then
 * flags, as vtbrake-run takes them; vtbcs_resolve() applies the flags and
 * fills in what is left to the train; then it prints, builds and runs.
 * Every function returning int returns 0, 2 for bad input (one line in err,
 * the CLI's line without its "vtbrake-run: ") or 1 for another failure.
 */
#ifndef VTB_TOOLS_VTBCASE_H
#define VTB_TOOLS_VTBCASE_H

#include <stddef.h>

#include "vtbrake.h"

#if defined(__GNUC__)
#define VTBCS_API __attribute__((visibility("default")))
#else
#define VTBCS_API
#endif

typedef struct vtbcs_session vtbcs_session;

/* The surface's version: bindings check it (1). */
VTBCS_API int vtbcs_version(void);
/* A session with vtbrake-run's defaults, or NULL (err says why). */
VTBCS_API vtbcs_session *vtbcs_create(char *err, size_t n_err);
/* Free a session (NULL: nothing). */
VTBCS_API void vtbcs_free(vtbcs_session *s);
/* A case file's JSON text over the case (name: how messages call it, e.g.
 * the file's path; NULL for none). */
VTBCS_API int vtbcs_load_json(vtbcs_session *s, const char *text, size_t length,
                              const char *name, char *err, size_t n_err);
/* vtbcs_load_json() of a file, as vtbrake-run --case reads it. */
VTBCS_API int vtbcs_load_file(vtbcs_session *s, const char *path, char *err, size_t n_err);
/* One case flag by its long name without "--" ("speed-kmh") and its value
 * as on the command line (copied); applied by vtbcs_resolve(). */
VTBCS_API int vtbcs_flag(vtbcs_session *s, const char *name, const char *value, char *err,
                         size_t n_err);
/* The number of case flags and the long name of flag k (0-based), NULL
 * out of range. */
VTBCS_API int vtbcs_flag_count(void);
VTBCS_API const char *vtbcs_flag_name(int k);
/* Apply the flags, then resolve the case (vtbc_resolve()).  Once. */
VTBCS_API int vtbcs_resolve(vtbcs_session *s, char *err, size_t n_err);
/* The case as JSON text: form 0 to edit (as given, before resolution),
 * 1 resolved (after vtbcs_resolve()).  Malloc'd (vtbcs_string_free()),
 * NULL on failure. */
VTBCS_API char *vtbcs_print(const vtbcs_session *s, int form);
VTBCS_API void vtbcs_string_free(char *text);
/* Build and prepare the resolved case's integrator (vtbc_build()): *out
 * is the caller's (vtb_integrator_free()).  A value the library refuses is
 * 2 with the CLI's line ("--flag value: key.path: message", "name:
 * key.path: message"). */
VTBCS_API int vtbcs_build(vtbcs_session *s, vtb_integrator **out, char *err, size_t n_err);
/* The built case's components, borrowed (valid until the next build or
 * vtbcs_free()): what: 0 the track, 1 the contact, 2 vehicle k. */
VTBCS_API void *vtbcs_component(const vtbcs_session *s, int what, int k);
/* Run a built integrator as vtbrake-run runs it (vtbc_run(): static solve,
 * or steps to the stop, run.t_max or run.distance_max; run.out histories).
 * Returns VTB_OK or the failure's status (err: "what: message"), or
 * VTBCS_E_OUTPUT for a run.out that cannot be written (err: vtbrake-run's
 * "cannot write to DIR: why"); *wall: the run's wall time, s. */
#define VTBCS_E_OUTPUT (-100) /* case.h's VTBC_E_OUTPUT */
VTBCS_API int vtbcs_run(const vtbcs_session *s, vtb_integrator *it, double *wall, char *err,
                        size_t n_err);
/* vtbrake-run's JSON summary of a run (vtbc_summary()) as malloc'd text
 * (vtbcs_string_free()), NULL on failure (errno says why for a file of
 * run.out that cannot be written: the "rail" block's rail_envelope.csv). */
VTBCS_API char *vtbcs_summary(const vtbcs_session *s, const vtb_integrator *it, double wall);
/* Facts of the resolved case: 0 whether the summary has the "rail" block
 * (vtbc_uses_rail()), 1 whether run.mode is static, 2 the number of cars,
 * 3 whether it has a running resistance (the summary's
 * resistance_energy_J), 4 whether run.out is set (then vtbcs_run() writes
 * the CSV histories and vtbcs_summary() rail_envelope.csv there). */
VTBCS_API int vtbcs_info(const vtbcs_session *s, int what);
/* The layout the case model gives a train of n cars, 0..VTB_MAX_CARS (car
 * k: length[k], lc[k], lt[k], the vehicle keys), on support spacing
 * `spacing` when neither is given (vtbc_train_layout(), case.h): *start the
 * leading car's start chainage, *ring the circular track's length (NaN for
 * fewer than 2 cars: the library's 120 m).  Python's Train() defaults.
 * Returns 0, or 1 for a bad n or a NULL pointer. */
VTBCS_API int vtbcs_train_layout(int n, const double *length, const double *lc,
                                 const double *lt, double spacing, double *start, double *ring);

#endif
