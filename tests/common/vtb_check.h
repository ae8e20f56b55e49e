/*
 * vtb_check.h - the checks every C test makes (tests/common/vtb_check.c,
 * linked into every test program as vtb_test_dep).
 *
 * Every check is counted; check_summary() prints the tally and returns the
 * test's exit status (0: no check failed).
 *
 * - CHECK_NEAR, CHECK_ABS, CHECK_RATIO, CHECK_TRUE, CHECK_INT: a named check
 *   that prints one line, PASS or FAIL, with what it measured and what it
 *   expected.  The _Q variants print only when they fail (checks in loops).
 * - check(ok, fmt, ...): a check whose line is a printf format (the
 *   whole-run tests compute the criterion themselves).
 * - KNOWN_BUG(id, name, ok): a check of a library bug that is reported but
 *   not fixed yet.  By default it prints "KNOWN BUG <id>" and does not fail
 *   the test, so the test keeps guarding everything else; run with
 *   "--bug <id>" (check_args()) and the checks of that bug count (and only
 *   then are crashing scenarios of that bug run, see bug_selected()).
 *   tests/robustness/meson.build runs every "--bug <id>" variant as a
 *   should_fail test: when the bug is fixed, that test passes unexpectedly;
 *   then add the id to tests/robustness/fixed_bugs.txt, which makes its
 *   KNOWN_BUG checks plain checks, its tests ordinary ones, and the fuzz
 *   harness stop steering clear of it.  The ids are listed in
 *   docs/robustness.md.
 * - MUST(call): a set-up call that has to succeed, else the test exits 1.
 * - has_word(): a word in a message.
 */
#ifndef VTB_CHECK_H
#define VTB_CHECK_H

#include <stdio.h>

#include "vtbrake.h"

/* ---- checks ----------------------------------------------------------- */

/* |got - want| <= reltol * |want| (or <= reltol if want == 0); NaN fails. */
int check_near_(const char *name, double got, double want, double reltol, int verbose,
                const char *file, int line);
/* |got - want| <= abstol; NaN fails. */
int check_abs_(const char *name, double got, double want, double abstol, int verbose,
               const char *file, int line);
/* |got / want - 1| <= reltol; want == 0 and NaN fail. */
int check_ratio_(const char *name, double got, double want, double reltol, int verbose,
                 const char *file, int line);
int check_true_(const char *name, int cond, int verbose, const char *file, int line);
int check_int_(const char *name, long long got, long long want, int verbose, const char *file,
               int line);

#define CHECK_NEAR(name, got, want, reltol) \
    check_near_((name), (got), (want), (reltol), 1, __FILE__, __LINE__)
#define CHECK_NEAR_Q(name, got, want, reltol) \
    check_near_((name), (got), (want), (reltol), 0, __FILE__, __LINE__)
#define CHECK_ABS(name, got, want, abstol) \
    check_abs_((name), (got), (want), (abstol), 1, __FILE__, __LINE__)
#define CHECK_ABS_Q(name, got, want, abstol) \
    check_abs_((name), (got), (want), (abstol), 0, __FILE__, __LINE__)
#define CHECK_RATIO(name, got, want, reltol) \
    check_ratio_((name), (got), (want), (reltol), 1, __FILE__, __LINE__)
#define CHECK_TRUE(name, cond) check_true_((name), (cond) ? 1 : 0, 1, __FILE__, __LINE__)
#define CHECK_TRUE_Q(name, cond) check_true_((name), (cond) ? 1 : 0, 0, __FILE__, __LINE__)
#define CHECK_INT(name, got, want) \
    check_int_((name), (long long)(got), (long long)(want), 1, __FILE__, __LINE__)
#define CHECK_INT_Q(name, got, want) \
    check_int_((name), (long long)(got), (long long)(want), 0, __FILE__, __LINE__)

/* Report one check whose line is a printf format; returns 1 if it passed. */
int check(int ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Print the tally (and the known bugs still present); the return value is
 * the test's exit status. */
int check_summary(const char *test);

/* ---- known bugs ------------------------------------------------------- */

/* Parse "--bug <id>" and make stdout line-buffered; call first in main(). */
void check_args(int argc, char **argv);
/* 1 if bug `id` is listed in tests/robustness/fixed_bugs.txt */
int bug_fixed(const char *id);
/* 1 if the run was asked to check bug `id` (--bug id) */
int bug_requested(const char *id);
/* 1 if the run was asked to check bug `id`, or the bug is fixed: then its
 * checks count, and its scenarios that crash while it is open run. */
int bug_selected(const char *id);

int known_bug_(const char *id, const char *name, int ok, const char *file, int line);
#define KNOWN_BUG(id, name, ok) known_bug_((id), (name), (ok) ? 1 : 0, __FILE__, __LINE__)

/* ---- set-up calls ----------------------------------------------------- */

/* Print the failed call and exit(1). */
_Noreturn void must_failed_(const char *call, int status, const char *file, int line);
#define MUST(call)                                                    \
    do {                                                              \
        int s_ = (call);                                              \
        if (s_ != VTB_OK) must_failed_(#call, s_, __FILE__, __LINE__); \
    } while (0)

/* ---- random numbers --------------------------------------------------- */

/* A reproducible number uniform in [-1, 1): xorshift64 on *state (which
 * must not be zero), the same sequence on every machine. */
double uniform_pm1(unsigned long long *state);

/* ---- messages --------------------------------------------------------- */

/* `w` occurs in msg delimited by non-word characters (case-sensitive). */
int has_word(const char *msg, const char *w);

#endif
