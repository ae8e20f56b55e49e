/* The checks of every C test: see vtb_check.h. */
#include "vtb_check.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
static int total = 0;

/* Count one check. */
static int count(int ok)
{
    ++total;
    if (!ok) ++failures;
    return ok;
}

/* End a check's line: the source location of a failure. */
static void where(int ok, int verbose, const char *file, int line)
{
    if (ok && !verbose) return;
    if (ok) printf("\n");
    else printf("  at %s:%d\n", file, line);
}

int check_near_(const char *name, double got, double want, double reltol, int verbose,
                const char *file, int line)
{
    double err = fabs(got - want);
    double tol = want != 0.0 ? reltol * fabs(want) : reltol;
    int ok = count(isfinite(got) && isfinite(want) && err <= tol);
    if (verbose || !ok)
        printf("%s %s: got %.12g, want %.12g (rel err %.3g, tol %.3g)", ok ? "PASS" : "FAIL",
               name, got, want, want != 0.0 ? err / fabs(want) : err, reltol);
    where(ok, verbose, file, line);
    return ok;
}

int check_abs_(const char *name, double got, double want, double abstol, int verbose,
               const char *file, int line)
{
    double err = fabs(got - want);
    int ok = count(isfinite(got) && isfinite(want) && err <= abstol);
    if (verbose || !ok)
        printf("%s %s: got %.12g, want %.12g (abs err %.3g, tol %.3g)", ok ? "PASS" : "FAIL",
               name, got, want, err, abstol);
    where(ok, verbose, file, line);
    return ok;
}

int check_ratio_(const char *name, double got, double want, double reltol, int verbose,
                 const char *file, int line)
{
    double rel = fabs(got / want - 1.0);
    int ok = count(isfinite(got) && isfinite(want) && want != 0.0 && rel <= reltol);
    if (verbose || !ok)
        printf("%s %s: got %.12g, want %.12g (ratio %.6f, tol %.3g)", ok ? "PASS" : "FAIL",
               name, got, want, got / want, reltol);
    where(ok, verbose, file, line);
    return ok;
}

int check_true_(const char *name, int cond, int verbose, const char *file, int line)
{
    int ok = count(cond);
    if (verbose || !ok) printf("%s %s", ok ? "PASS" : "FAIL", name);
    where(ok, verbose, file, line);
    return ok;
}

int check_int_(const char *name, long long got, long long want, int verbose, const char *file,
               int line)
{
    int ok = count(got == want);
    if (verbose || !ok)
        printf("%s %s: got %lld, want %lld", ok ? "PASS" : "FAIL", name, got, want);
    where(ok, verbose, file, line);
    return ok;
}

int check(int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s ", count(ok) ? "PASS" : "FAIL");
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    return ok;
}

/* ---- known bugs ------------------------------------------------------- */

static const char *requested = NULL; /* --bug <id> */
static int known_present = 0;

/* The bugs fixed since they were found (tests/robustness/fixed_bugs.txt,
 * passed by meson as a space-separated list): their checks are plain
 * checks again. */
#ifndef VTB_FIXED_BUGS
#define VTB_FIXED_BUGS ""
#endif

int bug_fixed(const char *id)
{
    const char *list = VTB_FIXED_BUGS;
    size_t n = strlen(id);
    for (const char *p = strstr(list, id); p != NULL; p = strstr(p + 1, id))
        if ((p == list || p[-1] == ' ') && (p[n] == '\0' || p[n] == ' ')) return 1;
    return 0;
}

void check_args(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    for (int i = 1; i + 1 < argc; ++i)
        if (strcmp(argv[i], "--bug") == 0) requested = argv[i + 1];
    if (requested != NULL) printf("checking known bug %s only as a failure\n", requested);
}

int bug_requested(const char *id) { return requested != NULL && strcmp(requested, id) == 0; }

int bug_selected(const char *id) { return bug_requested(id) || bug_fixed(id); }

int known_bug_(const char *id, const char *name, int ok, const char *file, int line)
{
    if (bug_selected(id)) return check_true_(name, ok, !ok, file, line);
    if (!ok) {
        ++known_present;
        printf("KNOWN BUG %s (not counted; --bug %s counts it): %s  at %s:%d\n", id, id, name,
               file, line);
    }
    return ok;
}

int check_summary(const char *test)
{
    if (known_present > 0)
        printf("%s: %d checks of known bugs still fail (not counted)\n", test, known_present);
    printf("%s: %d checks, %d failed\n", test, total, failures);
    return failures == 0 ? 0 : 1;
}

/* ---- set-up calls ----------------------------------------------------- */

void must_failed_(const char *call, int status, const char *file, int line)
{
    printf("FAIL %s -> %d (%s)  at %s:%d\n", call, status, vtb_strerror(status), file, line);
    exit(1);
}

/* ---- messages --------------------------------------------------------- */

int has_word(const char *msg, const char *w)
{
    if (msg == NULL) return 0;
    size_t n = strlen(w);
    if (n == 0) return 1;
    for (const char *p = strstr(msg, w); p != NULL; p = strstr(p + 1, w)) {
        int before = p == msg || !(isalnum((unsigned char)p[-1]) || p[-1] == '_');
        int after = !(isalnum((unsigned char)p[n]) || p[n] == '_');
        if (before && after) return 1;
    }
    return 0;
}

double uniform_pm1(unsigned long long *state)
{
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    return (double)(*state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}
