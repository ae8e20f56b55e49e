/*
 * test_sparse_solver: the CHOLMOD shell (vtb_spd_*) and the dense helpers
 * (vtb_chol_*, vtb_lu_*) against systems with a known solution.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vtb_check.h"
#include "dense.h"
#include "sparse_solver.h"

#define N 300

/* The periodic banded ring: 4 on the diagonal, -1 on the first and -0.5 on
 * the second neighbours, with wrap-around.  Diagonally dominant
 * (4 > 2 + 1), hence SPD. */
static double ring_entry(int i, int j, double diag)
{
    int d = abs(i - j);
    if (d > N / 2) d = N - d;
    if (d == 0) return diag;
    if (d == 1) return -1.0;
    if (d == 2) return -0.5;
    return 0.0;
}

static void ring_matvec(double diag, const double *x, double *y)
{
    for (int i = 0; i < N; ++i) {
        double s = 0.0;
        for (int off = -2; off <= 2; ++off) {
            int j = (i + off + N) % N;
            s += ring_entry(i, j, diag) * x[j];
        }
        y[i] = s;
    }
}

/* Full symmetric triplet list of the ring, with duplicates: every diagonal
 * entry as two halves, every upper first-neighbour entry as 0.75 + 0.25.
 * Lower-triangle entries get lower_value_scale times their true value (1 for
 * an honest symmetric list; anything else checks that they are ignored). */
static size_t ring_triplets(double diag, double lower_scale, int *r, int *c, double *v)
{
    size_t m = 0;
    for (int i = 0; i < N; ++i)
        for (int off = -2; off <= 2; ++off) {
            int j = (i + off + N) % N;
            double a = ring_entry(i, j, diag);
            if (i == j) {
                r[m] = i, c[m] = j, v[m++] = 0.5 * a;
                r[m] = i, c[m] = j, v[m++] = 0.5 * a;
            } else if (i < j && (off == 1 || off == -1)) {
                r[m] = i, c[m] = j, v[m++] = 0.75 * a;
                r[m] = i, c[m] = j, v[m++] = 0.25 * a;
            } else if (i < j) {
                r[m] = i, c[m] = j, v[m++] = a;
            } else {
                r[m] = i, c[m] = j, v[m++] = lower_scale * a;
            }
        }
    return m;
}

static double max_abs_diff(const double *a, const double *b, int n)
{
    double e = 0.0;
    for (int i = 0; i < n; ++i) e = fmax(e, fabs(a[i] - b[i]));
    return e;
}

static unsigned long long rng_state = 88172645463325252ULL;

static void test_spd(void)
{
    static int r[8 * N], c[8 * N];
    static double v[8 * N];
    char err[VTB_ERRMSG_SIZE] = "";
    size_t m = ring_triplets(4.0, 1.0, r, c, v);
    printf("ring n = %d, %zu triplets (full symmetric list with duplicates)\n", N, m);

    vtb_spd *s = NULL;
    int st = vtb_spd_create(N, m, r, c, v, &s, err);
    CHECK_INT("vtb_spd_create(SPD ring) status", st, VTB_OK);
    CHECK_TRUE("vtb_spd_create(SPD ring) gives a solver", s != NULL);
    if (s == NULL) return;

    size_t fnnz = vtb_spd_factor_nnz(s);
    printf("factor nnz = %zu (n = %d, dense lower triangle %d)\n", fnnz, N, N * (N + 1) / 2);
    CHECK_TRUE("factor nnz >= n", fnnz >= (size_t)N);
    CHECK_TRUE("factor nnz <= n(n+1)/2", fnnz <= (size_t)N * (N + 1) / 2);

    /* several right-hand sides on the same factor */
    double xs[N], b[N], x[N];
    for (int rhs = 0; rhs < 5; ++rhs) {
        for (int i = 0; i < N; ++i) {
            switch (rhs) {
            case 0: xs[i] = 1.0; break; /* constant: A 1 = (4 - 3) 1 */
            case 1: xs[i] = sin(0.1 * i) + 0.01 * i; break;
            case 2: xs[i] = (i % 2 == 0) ? 1.0 : -1.0; break; /* highest mode */
            case 3: xs[i] = uniform_pm1(&rng_state); break;
            default: xs[i] = 1e6 * cos(2.0 * 3.14159265358979 * i / N); break;
            }
        }
        ring_matvec(4.0, xs, b);
        st = vtb_spd_solve(s, b, x);
        char name[96];
        snprintf(name, sizeof name, "rhs %d: solve status", rhs);
        CHECK_INT(name, st, VTB_OK);
        double scale = 0.0;
        for (int i = 0; i < N; ++i) scale = fmax(scale, fabs(xs[i]));
        snprintf(name, sizeof name, "rhs %d: max |x - x*| / max |x*|", rhs);
        CHECK_ABS(name, max_abs_diff(x, xs, N) / scale, 0.0, 1e-10);
    }
    /* x and b aliased */
    for (int i = 0; i < N; ++i) xs[i] = 0.5 - 0.002 * i + 0.1 * sin(0.37 * i);
    ring_matvec(4.0, xs, x);
    st = vtb_spd_solve(s, x, x);
    CHECK_INT("aliased solve status", st, VTB_OK);
    CHECK_ABS("aliased solve: max |x - x*|", max_abs_diff(x, xs, N), 0.0, 1e-10);
    vtb_spd_free(s);
    s = NULL;

    /* lower-triangle entries are ignored: garbage below the diagonal */
    m = ring_triplets(4.0, 1000.0, r, c, v);
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    CHECK_INT("garbage lower triangle: status", st, VTB_OK);
    if (s != NULL) {
        for (int i = 0; i < N; ++i) xs[i] = cos(0.05 * i);
        ring_matvec(4.0, xs, b);
        vtb_spd_solve(s, b, x);
        CHECK_ABS("garbage lower triangle ignored: max |x - x*|", max_abs_diff(x, xs, N), 0.0,
                  1e-10);
        vtb_spd_free(s);
        s = NULL;
    }

    /* negative definite (diagonal -4) */
    m = ring_triplets(-4.0, 1.0, r, c, v);
    err[0] = '\0';
    s = (vtb_spd *)&st; /* must be reset to NULL on failure */
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    printf("negative definite: status %d, message \"%s\"\n", st, err);
    CHECK_INT("negative diagonal -> VTB_E_SOLVER", st, VTB_E_SOLVER);
    CHECK_TRUE("negative diagonal: *out = NULL", s == NULL);
    CHECK_TRUE("negative diagonal: message", strlen(err) > 0);
    if (s != (vtb_spd *)&st) vtb_spd_free(s);
    s = NULL;

    /* indefinite: one diagonal entry made negative in the middle */
    m = ring_triplets(4.0, 1.0, r, c, v);
    for (size_t k = 0; k < m; ++k)
        if (r[k] == N / 2 && c[k] == N / 2) v[k] = -2.0; /* two halves: -4 */
    err[0] = '\0';
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    printf("indefinite: status %d, message \"%s\"\n", st, err);
    CHECK_INT("one negative diagonal (indefinite) -> VTB_E_SOLVER", st, VTB_E_SOLVER);
    CHECK_TRUE("indefinite: message", strlen(err) > 0);
    vtb_spd_free(s);

    /* singular: the ring Laplacian (2, -1, -1) is positive semi-definite */
    {
        int rr[2 * N], cc[2 * N];
        double vv[2 * N];
        for (int i = 0; i < N; ++i) {
            rr[2 * i] = i, cc[2 * i] = i, vv[2 * i] = 2.0;
            int j = (i + 1) % N;
            rr[2 * i + 1] = i < j ? i : j, cc[2 * i + 1] = i < j ? j : i, vv[2 * i + 1] = -1.0;
        }
        err[0] = '\0';
        st = vtb_spd_create(N, 2 * N, rr, cc, vv, &s, err);
        /* Exactly singular, but in floating point the last LDL' pivot comes
         * out as a round-off residue (about 4e-16 against a diagonal of 2)
         * that passes the "D > 0" test.  Not asserted here: the known
         * case is covered by test_spd_singular. */
        printf("NOTE singular PSD ring Laplacian (2, -1, -1): status %d (%s)%s\n", st,
               st == VTB_OK ? "accepted as SPD" : "rejected",
               st == VTB_OK ? ": the zero pivot survives as round-off; see test_spd_singular" : "");
        vtb_spd_free(s);
        s = NULL;
    }

    /* bad indices and values */
    m = ring_triplets(4.0, 1.0, r, c, v);
    int save = r[7];
    r[7] = N;
    err[0] = '\0';
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    printf("row index n: status %d, message \"%s\"\n", st, err);
    CHECK_TRUE("row index n -> error", st < 0 && s == NULL && strlen(err) > 0);
    CHECK_INT("row index n -> VTB_E_RANGE", st, VTB_E_RANGE);
    r[7] = save;
    save = c[11];
    c[11] = -1;
    err[0] = '\0';
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    printf("column index -1: status %d, message \"%s\"\n", st, err);
    CHECK_INT("column index -1 -> VTB_E_RANGE", st, VTB_E_RANGE);
    CHECK_TRUE("column index -1: message", strlen(err) > 0);
    c[11] = save;
    double vs = v[3];
    v[3] = NAN;
    st = vtb_spd_create(N, m, r, c, v, &s, err);
    CHECK_INT("NaN entry -> VTB_E_NUMERIC", st, VTB_E_NUMERIC);
    v[3] = vs;
    st = vtb_spd_create(0, m, r, c, v, &s, err);
    CHECK_INT("n = 0 -> VTB_E_INVALID", st, VTB_E_INVALID);
    st = vtb_spd_create(N, m, NULL, c, v, &s, err);
    CHECK_INT("rows NULL -> VTB_E_INVALID", st, VTB_E_INVALID);
    st = vtb_spd_create(N, m, r, c, v, NULL, err);
    CHECK_INT("out NULL -> VTB_E_NULL", st, VTB_E_NULL);
    st = vtb_spd_create(N, m, r, c, v, &s, NULL); /* err may be NULL */
    CHECK_INT("err NULL accepted", st, VTB_OK);
    vtb_spd_free(s);
    vtb_spd_free(NULL);
}

/* ---- dense helpers ---------------------------------------------------- */

#define DN 12

static void matvec_n(int n, const double *A, const double *x, double *y)
{
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int j = 0; j < n; ++j) s += A[i * n + j] * x[j];
        y[i] = s;
    }
}

static void test_lu_case(const char *label, const double *A0, int expect_pivot_at_0)
{
    double A[DN * DN], xs[DN], b[DN];
    int piv[DN];
    memcpy(A, A0, sizeof A);
    for (int i = 0; i < DN; ++i) xs[i] = 1.0 + 0.5 * uniform_pm1(&rng_state);
    matvec_n(DN, A0, xs, b);
    int st = vtb_lu_factor(DN, A, piv);
    char name[128];
    snprintf(name, sizeof name, "%s: vtb_lu_factor status", label);
    CHECK_INT(name, st, 0);
    if (expect_pivot_at_0) {
        snprintf(name, sizeof name, "%s: first pivot row (A[0][0] = 0 needs a swap)", label);
        CHECK_TRUE(name, piv[0] != 0);
    }
    /* without the pivot search: the same bits where it would not swap,
     * else it says so */
    double U[DN * DN];
    int upiv[DN], swaps = 0;
    for (int k = 0; k < DN; ++k) swaps |= piv[k] != k;
    memcpy(U, A0, sizeof U);
    int unsure = vtb_lu_factor_unpivoted(DN, U, upiv);
    snprintf(name, sizeof name, "%s: vtb_lu_factor_unpivoted says %s", label,
             swaps ? "it may need a swap" : "no swap, the same factor");
    if (swaps) CHECK_INT(name, unsure, 1);
    else
        CHECK_TRUE(name, unsure == 0 && memcmp(U, A, sizeof U) == 0 &&
                             memcmp(upiv, piv, sizeof upiv) == 0);
    vtb_lu_solve(DN, A, piv, b);
    snprintf(name, sizeof name, "%s: max |x - x*|", label);
    CHECK_ABS(name, max_abs_diff(b, xs, DN), 0.0, 1e-12);
}

static void test_dense(void)
{
    double A[DN * DN], B[DN * DN], S[DN * DN], xs[DN], b[DN];

    /* nonsymmetric, well conditioned: random plus a dominant diagonal */
    for (int i = 0; i < DN; ++i)
        for (int j = 0; j < DN; ++j) A[i * DN + j] = uniform_pm1(&rng_state) + (i == j ? 8.0 : 0.0);
    test_lu_case("LU random 12x12", A, 0);

    /* pivoting required: rotate the rows so the big entries sit on the
     * sub-diagonal, and put an exact zero at (0, 0) */
    for (int i = 0; i < DN; ++i)
        memcpy(&B[i * DN], &A[((i + 1) % DN) * DN], DN * sizeof(double));
    B[0] = 0.0;
    test_lu_case("LU with zero leading diagonal", B, 1);

    /* singular: a zero column leaves no pivot */
    int piv[DN];
    memcpy(B, A, sizeof B);
    for (int i = 0; i < DN; ++i) B[i * DN + 4] = 0.0;
    CHECK_INT("LU with a zero column -> -1", vtb_lu_factor(DN, B, piv), -1);
    memcpy(B, A, sizeof B);
    for (int i = 0; i < DN; ++i) B[i * DN + 4] = 0.0;
    CHECK_INT("unpivoted LU with a zero column -> 1", vtb_lu_factor_unpivoted(DN, B, piv), 1);
    memcpy(B, A, sizeof B);
    for (int j = 0; j < DN; ++j) B[(DN - 1) * DN + j] = 0.0; /* the last pivot 0 */
    CHECK_INT("unpivoted LU with a zero last row -> 1", vtb_lu_factor_unpivoted(DN, B, piv), 1);

    /* y = A x from A transposed: the same bits as vtb_matvec (the
     * vehicle's residual relies on it), for the unrolled n = 12 and a
     * generic n */
    for (int n = 12; n >= 5; n -= 7) {
        double At[DN * DN], y1[DN], y2[DN];
        for (int i = 0; i < n; ++i) {
            xs[i] = uniform_pm1(&rng_state);
            for (int j = 0; j < n; ++j) At[j * n + i] = A[i * DN + j];
        }
        double An[DN * DN];
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) An[i * n + j] = A[i * DN + j];
        vtb_matvec(n, An, xs, y1);
        vtb_matvec_t(n, At, xs, y2);
        char name[64];
        snprintf(name, sizeof name, "vtb_matvec_t = vtb_matvec bit for bit (n = %d)", n);
        CHECK_TRUE(name, memcmp(y1, y2, (size_t)n * sizeof(double)) == 0);
    }

    /* Cholesky: S = A A' + I is SPD */
    for (int i = 0; i < DN; ++i)
        for (int j = 0; j < DN; ++j) {
            double s = i == j ? 1.0 : 0.0;
            for (int k = 0; k < DN; ++k) s += A[i * DN + k] * A[j * DN + k];
            S[i * DN + j] = s;
        }
    for (int i = 0; i < DN; ++i) xs[i] = uniform_pm1(&rng_state);
    matvec_n(DN, S, xs, b);
    memcpy(B, S, sizeof B);
    CHECK_INT("vtb_chol_factor(A A' + I) status", vtb_chol_factor(DN, B), 0);
    double LLt_err = 0.0; /* L L' reproduces S */
    for (int i = 0; i < DN; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = 0.0;
            for (int k = 0; k <= j; ++k) s += B[i * DN + k] * B[j * DN + k];
            LLt_err = fmax(LLt_err, fabs(s - S[i * DN + j]) / S[i * DN + i]);
        }
    CHECK_ABS("Cholesky: max |L L' - S| / S_ii", LLt_err, 0.0, 1e-13);
    vtb_chol_solve(DN, B, b);
    CHECK_ABS("Cholesky solve: max |x - x*|", max_abs_diff(b, xs, DN), 0.0, 1e-12);

    /* not positive definite */
    memcpy(B, S, sizeof B);
    B[7 * DN + 7] = -1.0;
    CHECK_INT("vtb_chol_factor(negative diagonal) -> -1", vtb_chol_factor(DN, B), -1);
    memcpy(B, S, sizeof B);
    for (int j = 0; j < DN; ++j) B[3 * DN + j] = B[j * DN + 3] = 0.0; /* singular */
    CHECK_INT("vtb_chol_factor(singular) -> -1", vtb_chol_factor(DN, B), -1);
    /* indefinite with a positive diagonal: [[1, 2], [2, 1]] block */
    double T[4] = {1.0, 2.0, 2.0, 1.0};
    CHECK_INT("vtb_chol_factor([[1,2],[2,1]]) -> -1", vtb_chol_factor(2, T), -1);
}

/* The wheel matrices' spin structure (vtb_lu_spin_structure): spin
 * column j (1, 4, 7, 10) nonzero only in rows j, j + 1, spin row i only
 * from column i - 1 on.  vtb_lu_factor_spin gives vtb_lu_factor_unpivoted's
 * bits on such matrices: dominant ones, ones with exact zeros where the
 * structure allows entries, and ones where a multiplier is too big. */
static void test_spin_lu(void)
{
    int same = 0, trials = 0, unsure = 0, agree = 0, solves = 0, solves_same = 0;
    for (int t = 0; t < 3000; ++t) {
        double A[DN * DN], U[DN * DN];
        int p1[DN], p2[DN];
        const double dominance = t % 3 == 2 ? 0.3 : 8.0; /* some not dominant */
        for (int i = 0; i < DN; ++i)
            for (int j = 0; j < DN; ++j) {
                const int zero = (j % 3 == 1 && i != j && i != j + 1) || (i % 3 == 1 && j < i - 1);
                double v = zero ? 0.0 : uniform_pm1(&rng_state) + (i == j ? dominance : 0.0);
                if (!zero && i != j && uniform_pm1(&rng_state) > 0.6) v = 0.0;
                A[i * DN + j] = v;
            }
        if (!vtb_lu_spin_structure(A)) continue;
        trials++;
        memcpy(U, A, sizeof U);
        int s1 = vtb_lu_factor_unpivoted(DN, A, p1);
        int s2 = vtb_lu_factor_spin(U, p2);
        agree += s1 == s2;
        unsure += s1 != 0;
        if (s1 == 0 && s2 == 0) {
            same += memcmp(A, U, sizeof U) == 0 && memcmp(p1, p2, sizeof p1) == 0;
            /* the solves: a random right-hand side, and sparse ones with
             * signed zeros, whose sums are often exactly 0 */
            for (int v = 0; v < 3; ++v) {
                double b1[DN], b2[DN];
                for (int i = 0; i < DN; ++i) {
                    double x = uniform_pm1(&rng_state);
                    b1[i] = v == 0 ? x : (i == t % DN ? x : (x > 0.0 ? 0.0 : -0.0));
                    if (v == 2 && i == (t + 5) % DN) b1[i] = -x;
                }
                memcpy(b2, b1, sizeof b2);
                vtb_lu_solve(DN, A, p1, b1);
                vtb_lu_solve_spin(U, b2);
                solves_same += memcmp(b1, b2, sizeof b1) == 0;
                solves++;
            }
        }
    }
    CHECK_INT("vtb_lu_solve_spin = vtb_lu_solve bit for bit", solves_same, solves);
    CHECK_TRUE("spin-structured matrices generated", trials == 3000);
    CHECK_INT("vtb_lu_factor_spin's status = vtb_lu_factor_unpivoted's", agree, trials);
    CHECK_TRUE("some of them unsure (a multiplier >= 1/2)", unsure > 0 && unsure < trials);
    CHECK_INT("vtb_lu_factor_spin = vtb_lu_factor_unpivoted bit for bit", same, trials - unsure);

    double A[DN * DN];
    for (int i = 0; i < DN * DN; ++i) A[i] = 0.0;
    for (int i = 0; i < DN; ++i) A[i * DN + i] = 1.0;
    CHECK_INT("the identity has the spin structure", vtb_lu_spin_structure(A), 1);
    A[3 * DN + 1] = 1e-300; /* spin column 1 below row 2 */
    CHECK_INT("an entry of a spin column beyond its next row: not", vtb_lu_spin_structure(A), 0);
    A[3 * DN + 1] = 0.0;
    A[4 * DN + 2] = 2.0; /* spin row 4 left of column 3 */
    CHECK_INT("an entry of a spin row left of its wheel: not", vtb_lu_spin_structure(A), 0);
    A[4 * DN + 2] = 0.0;
    A[0 * DN + 5] = -0.0;
    CHECK_INT("a -0 entry: not", vtb_lu_spin_structure(A), 0);
}

/* The vehicle's sparse products: rows grouped by length
 * (vtb_sparse21_grouped_*) give vtb_sparse21_product's bits, one matrix
 * and two with the same nonzeros; a row of more than VTB_GROUP_MAX
 * nonzeros is refused. */
static void test_sparse21(void)
{
    enum { NV = VTB_NUM_DOF };
    static double A[NV * NV], B[NV * NV];
    static struct vtb_sparse21 SA, SB;
    static struct vtb_sparse21_grouped G1, G2;
    int same1 = 0, same2 = 0, built = 0;
    for (int t = 0; t < 200; ++t) {
        for (int i = 0; i < NV; ++i) {
            int m = (int)((uniform_pm1(&rng_state) + 1.0) * 4.5); /* up to 8 a row */
            for (int j = 0; j < NV; ++j) A[i * NV + j] = B[i * NV + j] = 0.0;
            for (int k = 0; k < m; ++k) {
                int j = (int)((uniform_pm1(&rng_state) + 1.0) * 0.5 * NV) % NV;
                A[i * NV + j] = uniform_pm1(&rng_state) * 1e5;
                B[i * NV + j] = uniform_pm1(&rng_state) * 1e3 + 1.0;
            }
        }
        vtb_sparse21_build(A, &SA);
        vtb_sparse21_build(B, &SB);
        int ok1 = vtb_sparse21_group(&SA, NULL, &G1), ok2 = vtb_sparse21_group(&SA, &SB, &G2);
        built += ok1 && ok2;
        double xa[NV], xb[NV], x2[2 * NV], ya[NV], yb[NV], y1[NV], y2[2 * NV];
        for (int j = 0; j < NV; ++j) {
            xa[j] = uniform_pm1(&rng_state);
            xb[j] = j % 5 == 0 ? -0.0 : uniform_pm1(&rng_state) * 1e-3;
            x2[2 * j] = xa[j];
            x2[2 * j + 1] = xb[j];
        }
        vtb_sparse21_product(&SA, xa, ya);
        vtb_sparse21_product(&SB, xb, yb);
        vtb_sparse21_grouped_product(&G1, xa, y1);
        vtb_sparse21_grouped_pair_product(&G2, x2, y2);
        same1 += memcmp(ya, y1, sizeof ya) == 0;
        int s2 = 1;
        for (int i = 0; i < NV; ++i)
            s2 &= memcmp(&y2[2 * i], &ya[i], sizeof(double)) == 0 &&
                  memcmp(&y2[2 * i + 1], &yb[i], sizeof(double)) == 0;
        same2 += s2;
    }
    CHECK_INT("grouped rows built (200 random patterns)", built, 200);
    CHECK_INT("vtb_sparse21_grouped_product = vtb_sparse21_product bit for bit", same1, 200);
    CHECK_INT("vtb_sparse21_grouped_pair_product = two vtb_sparse21_product", same2, 200);
    for (int j = 0; j <= VTB_GROUP_MAX; ++j) A[3 * NV + j] = 1.0 + j;
    vtb_sparse21_build(A, &SA);
    CHECK_INT("a row of VTB_GROUP_MAX + 1 nonzeros: not grouped",
              vtb_sparse21_group(&SA, NULL, &G1), 0);
    B[0] = A[0] == 0.0 ? 1.0 : 0.0; /* B's nonzeros differ from A's */
    vtb_sparse21_build(B, &SB);
    A[3 * NV] = 0.0;
    vtb_sparse21_build(A, &SA);
    CHECK_INT("two matrices with other nonzeros: not grouped",
              vtb_sparse21_group(&SA, &SB, &G2), 0);
}

int main(void)
{
    test_spd();
    test_dense();
    test_spin_lu();
    test_sparse21();
    return check_summary("test_sparse_solver");
}
