#include "dense.h"

#include <math.h>

#include "pair.h"

/* The vehicle's Newton factors and solves 12x12 systems a few times a
 * step: a body inlined with n a constant, its loops unrolled, costs about
 * half the generic loops (the same operations in the same order). */
#if defined(__GNUC__)
#define VTB_INLINE_BODY static inline __attribute__((always_inline))
#else
#define VTB_INLINE_BODY static inline
#endif
#if defined(__GNUC__) && !defined(__clang__)
#define VTB_UNROLL _Pragma("GCC unroll 12")
#else
#define VTB_UNROLL
#endif
#define VTB_FIXED_N 12

int vtb_chol_factor(int n, double *A)
{
    for (int j = 0; j < n; ++j) {
        double d = A[j * n + j];
        for (int k = 0; k < j; ++k) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0.0)) return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (int i = j + 1; i < n; ++i) {
            double s = A[i * n + j];
            for (int k = 0; k < j; ++k) s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / d;
        }
    }
    return 0;
}

VTB_INLINE_BODY void chol_solve_body(int n, const double *L, double *b)
{
    VTB_UNROLL
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        VTB_UNROLL
        for (int k = 0; k < i; ++k) s -= L[i * n + k] * b[k];
        b[i] = s / L[i * n + i];
    }
    VTB_UNROLL
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        VTB_UNROLL
        for (int k = i + 1; k < n; ++k) s -= L[k * n + i] * b[k];
        b[i] = s / L[i * n + i];
    }
}

/* n = 9: the vehicle's body DOFs, solved once per car and pass. */
void vtb_chol_solve(int n, const double *L, double *b)
{
    if (n == 9) chol_solve_body(9, L, b);
    else chol_solve_body(n, L, b);
}

/* y -= f x over m entries, entry by entry (the same roundings as the
 * scalar loop), two at a time where the compiler has vector types: the
 * vehicle's 12x12 LU spends most of its time here. */
#if VTB_HAVE_PAIR
VTB_INLINE_BODY void subtract_multiple(int m, double f, const double *x, double *y)
{
    int j = 0;
    VTB_UNROLL
    for (; j + 2 <= m; j += 2)
        vtb_pair_store(y + j, vtb_pair_load(y + j) - f * vtb_pair_load(x + j));
    if (j < m) y[j] -= f * x[j];
}
#else
VTB_INLINE_BODY void subtract_multiple(int m, double f, const double *x, double *y)
{
    for (int j = 0; j < m; ++j) y[j] -= f * x[j];
}
#endif


VTB_INLINE_BODY int lu_factor_body(int n, double *A, int *piv)
{
    VTB_UNROLL
    for (int k = 0; k < n; ++k) {
        int p = k;
        double best = fabs(A[k * n + k]);
        VTB_UNROLL
        for (int i = k + 1; i < n; ++i) {
            double v = fabs(A[i * n + k]);
            if (v > best) {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if (!(best > 0.0)) return -1;
        if (p != k) {
            for (int j = 0; j < n; ++j) {
                double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
        }
        double inv = 1.0 / A[k * n + k];
        VTB_UNROLL
        for (int i = k + 1; i < n; ++i) {
            double f = A[i * n + k] * inv;
            A[i * n + k] = f;
            if (f == 0.0) continue;
            subtract_multiple(n - k - 1, f, &A[k * n + k + 1], &A[i * n + k + 1]);
        }
    }
    return 0;
}

int vtb_lu_factor(int n, double *A, int *piv)
{
    return n == VTB_FIXED_N ? lu_factor_body(VTB_FIXED_N, A, piv) : lu_factor_body(n, A, piv);
}

/* The spin DOFs of the wheel matrices (vtb_lu_spin_structure), and the
 * entries of a factor of vtb_lu_factor_spin that are 0 by the structure:
 * L's in a spin column below the row after it and in a spin row left of
 * its wheel, U's in the spin columns right of the diagonal. */
#define SPIN(j) ((j) % 3 == 1)
#define SPIN_ZERO_L(i, k) ((SPIN(k) && (i) > (k) + 1) || (SPIN(i) && (k) < (i) - 1))
#define SPIN_ZERO_U(j) SPIN(j)

int vtb_lu_spin_structure(const double *A)
{
    for (int i = 0; i < VTB_FIXED_N; ++i)
        for (int j = 0; j < VTB_FIXED_N; ++j) {
            const double v = A[i * VTB_FIXED_N + j];
            if (v == 0.0 && signbit(v)) return 0;
            const int zero = (SPIN(j) && i != j && i != j + 1) || (SPIN(i) && j < i - 1);
            if (zero && v != 0.0) return 0;
        }
    return 1;
}

/* y -= f x over the columns after k that are not spin columns: the pairs
 * (2, 3), (5, 6), (8, 9) and 11, or of a pair its second column only. */
VTB_INLINE_BODY void subtract_multiple_nonspin(int k, double f, const double *x, double *y)
{
#if VTB_HAVE_PAIR
    VTB_UNROLL
    for (int b = 0; b < 3; ++b) {
        const int j = 3 * b + 2;
        if (j > k) vtb_pair_store(y + j, vtb_pair_load(y + j) - f * vtb_pair_load(x + j));
        else if (j == k) y[j + 1] -= f * x[j + 1];
    }
#else
    VTB_UNROLL
    for (int j = k + 1; j < VTB_FIXED_N - 1; ++j)
        if (!SPIN(j)) y[j] -= f * x[j];
#endif
    if (k < VTB_FIXED_N - 1) y[VTB_FIXED_N - 1] -= f * x[VTB_FIXED_N - 1];
}

/* lu_factor_body's operations without its pivot search, which would have
 * swapped no row if every multiplier is below 1/2 in size (a swap at step
 * k needs some |A[i][k]| > |A[k][k]|, a multiplier of at least 1 up to
 * its rounding); a multiplier that is not (or a NaN) makes it return 1. */
VTB_INLINE_BODY int lu_factor_unpivoted_body(int n, double *A, int *piv, int spin)
{
    int unsure = 0;
    VTB_UNROLL
    for (int k = 0; k < n; ++k) {
        piv[k] = k;
        double inv = 1.0 / A[k * n + k];
        VTB_UNROLL
        for (int i = k + 1; i < n; ++i) {
            double f = A[i * n + k] * inv;
            A[i * n + k] = f;
            if (spin && SPIN_ZERO_L(i, k)) continue;
            /* unsure |= !(|f| < 0.5); a 0 multiplier (below 1/2) needs no
             * row operation: one test of |f| for both where it is below
             * 1/2 (then not a NaN, and 0 where it is <= 0) */
            const double af = fabs(f);
            if (!(af < 0.5)) unsure = 1;
            else if (af <= 0.0) continue;
            if (spin) subtract_multiple_nonspin(k, f, &A[k * n], &A[i * n]);
            else subtract_multiple(n - k - 1, f, &A[k * n + k + 1], &A[i * n + k + 1]);
        }
    }
    /* the last pivot has no multiplier below it: lu_factor_body's test */
    unsure |= !(fabs(A[n * n - 1]) > 0.0);
    return unsure;
}

int vtb_lu_factor_unpivoted(int n, double *A, int *piv)
{
    return n == VTB_FIXED_N ? lu_factor_unpivoted_body(VTB_FIXED_N, A, piv, 0)
                            : lu_factor_unpivoted_body(n, A, piv, 0);
}

/* lu_factor_unpivoted_body's steps for n = 12, spin set.  Row k of the
 * factor is 0 in the spin columns after k (each is 0 above its diagonal,
 * and stays so: the rows subtracted from it are 0 there), so the row
 * operations skip them; a multiplier the structure makes 0 (SPIN_ZERO_L)
 * is stored (a signed 0) but needs neither the test nor the row
 * operation. */
int vtb_lu_factor_spin(double *A, int *piv)
{
    return lu_factor_unpivoted_body(VTB_FIXED_N, A, piv, 1);
}

/* vtb_lu_solve's sums without the terms of the structure's zeros: such a
 * term is 0 (b stays finite until an entry that is not finite, which
 * the full sums would give as well), and subtracting 0 changes at most the
 * sign of a zero sum, which a later nonzero term undoes: a row whose sum
 * is 0 is summed again over all its terms. */
void vtb_lu_solve_spin(const double *LU, double *b)
{
    enum { n = VTB_FIXED_N };
    VTB_UNROLL
    for (int i = 1; i < n; ++i) {
        double s = b[i];
        int skipped = 0;
        VTB_UNROLL
        for (int k = 0; k < i; ++k) {
            if (SPIN_ZERO_L(i, k)) skipped = 1;
            else s -= LU[i * n + k] * b[k];
        }
        if (skipped && s == 0.0) {
            s = b[i];
            for (int k = 0; k < i; ++k) s -= LU[i * n + k] * b[k];
        }
        b[i] = s;
    }
    VTB_UNROLL
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        int skipped = 0;
        VTB_UNROLL
        for (int j = i + 1; j < n; ++j) {
            if (SPIN_ZERO_U(j)) skipped = 1;
            else s -= LU[i * n + j] * b[j];
        }
        if (skipped && s == 0.0) {
            s = b[i];
            for (int j = i + 1; j < n; ++j) s -= LU[i * n + j] * b[j];
        }
        b[i] = s / LU[i * n + i];
    }
}

VTB_INLINE_BODY void lu_solve_body(int n, const double *LU, const int *piv, double *b)
{
    /* The factor swapped whole rows (LAPACK style): permute b first. */
    VTB_UNROLL
    for (int k = 0; k < n; ++k) {
        int p = piv[k];
        if (p != k) {
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
    }
    VTB_UNROLL
    for (int i = 1; i < n; ++i) {
        double s = b[i];
        VTB_UNROLL
        for (int k = 0; k < i; ++k) s -= LU[i * n + k] * b[k];
        b[i] = s;
    }
    VTB_UNROLL
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        VTB_UNROLL
        for (int j = i + 1; j < n; ++j) s -= LU[i * n + j] * b[j];
        b[i] = s / LU[i * n + i];
    }
}

void vtb_lu_solve(int n, const double *LU, const int *piv, double *b)
{
    if (n == VTB_FIXED_N) lu_solve_body(VTB_FIXED_N, LU, piv, b);
    else lu_solve_body(n, LU, piv, b);
}

VTB_INLINE_BODY void matvec_body(int n, const double *A, const double *x, double *y)
{
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int j = 0; j < n; ++j) s += A[i * n + j] * x[j];
        y[i] = s;
    }
}

/* The wheels' residual multiplies by the 12x12 condensed matrix in every
 * Newton evaluation. */
void vtb_matvec(int n, const double *A, const double *x, double *y)
{
    if (n == VTB_FIXED_N) matvec_body(VTB_FIXED_N, A, x, y);
    else matvec_body(n, A, x, y);
}

/* Rows i, i + 1 of A are the adjacent entries i, i + 1 of At's rows: a
 * pair each, summed over j in order (each x[j] read once for all rows). */
void vtb_matvec_t(int n, const double *At, const double *x, double *y)
{
#if VTB_HAVE_PAIR
    if (n == VTB_FIXED_N) {
        vtb_pair s[VTB_FIXED_N / 2];
        VTB_UNROLL
        for (int i = 0; i < VTB_FIXED_N / 2; ++i) s[i] = (vtb_pair){0.0, 0.0};
        VTB_UNROLL
        for (int j = 0; j < VTB_FIXED_N; ++j) {
            const double xj = x[j];
            VTB_UNROLL
            for (int i = 0; i < VTB_FIXED_N / 2; ++i)
                s[i] += vtb_pair_load(At + j * VTB_FIXED_N + 2 * i) * xj;
        }
        VTB_UNROLL
        for (int i = 0; i < VTB_FIXED_N / 2; ++i) vtb_pair_store(y + 2 * i, s[i]);
        return;
    }
#endif
    /* any n: column after column of A, each y[i] summed over j in order */
    for (int i = 0; i < n; ++i) y[i] = 0.0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) y[i] += At[j * n + i] * x[j];
}

void vtb_sparse21_build(const double *A, struct vtb_sparse21 *S)
{
    const int nd = VTB_NUM_DOF;
    S->n = 0;
    for (int i = 0; i < nd; ++i) {
        S->row_ptr[i] = S->n;
        for (int j = 0; j < nd; ++j)
            if (A[i * nd + j] != 0.0) {
                S->col[S->n] = (unsigned char)j;
                S->val[S->n] = A[i * nd + j];
                S->n++;
            }
    }
    S->row_ptr[nd] = S->n;
}

/* Row by row, each row's sum in a register from 0 in the order of its
 * columns: the roundings of the sums y[row] += ... entry by entry. */
void vtb_sparse21_product(const struct vtb_sparse21 *S, const double *x, double *y)
{
    for (int i = 0; i < VTB_NUM_DOF; ++i) {
        double s = 0.0;
        for (int q = S->row_ptr[i]; q < S->row_ptr[i + 1]; ++q) s += S->val[q] * x[S->col[q]];
        y[i] = s;
    }
}

int vtb_sparse21_group(const struct vtb_sparse21 *A, const struct vtb_sparse21 *B,
                       struct vtb_sparse21_grouped *G)
{
    const int nd = VTB_NUM_DOF;
    if (B != NULL) {
        if (A->n != B->n) return 0;
        for (int i = 0; i <= nd; ++i)
            if (A->row_ptr[i] != B->row_ptr[i]) return 0;
        for (int q = 0; q < A->n; ++q)
            if (A->col[q] != B->col[q]) return 0;
    }
    int r = 0, t = 0;
    for (int m = 0; m <= VTB_GROUP_MAX; ++m) {
        G->first[m] = r;
        for (int i = 0; i < nd; ++i) {
            const int q0 = A->row_ptr[i];
            if (A->row_ptr[i + 1] - q0 != m) continue;
            G->row[r++] = (unsigned char)i;
            for (int q = q0; q < q0 + m; ++q, ++t) {
                G->xcol[t] = (unsigned char)(B != NULL ? 2 * A->col[q] : A->col[q]);
                G->val[2 * t] = A->val[q];
                G->val[2 * t + 1] = B != NULL ? B->val[q] : 0.0;
            }
        }
    }
    G->first[VTB_GROUP_MAX + 1] = r;
    return r == nd; /* else some row is longer */
}

/* The rows of group m (m nonzeros each) from term t on; returns the term
 * after them.  Lane 0 only (one) or both. */
VTB_INLINE_BODY int group_rows(const struct vtb_sparse21_grouped *G, int m, int t, int both,
                               const double *x, double *y)
{
    for (int r = G->first[m]; r < G->first[m + 1]; ++r, t += m) {
        const unsigned char *c = G->xcol + t;
        const double *v = G->val + 2 * t;
        const int i = G->row[r];
#if VTB_HAVE_PAIR
        if (both) {
            vtb_pair s = {0.0, 0.0};
            VTB_UNROLL
            for (int k = 0; k < m; ++k) s += vtb_pair_load(v + 2 * k) * vtb_pair_load(x + c[k]);
            vtb_pair_store(y + 2 * i, s);
            continue;
        }
#else
        if (both) {
            double sa = 0.0, sb = 0.0;
            for (int k = 0; k < m; ++k) {
                sa += v[2 * k] * x[c[k]];
                sb += v[2 * k + 1] * x[c[k] + 1];
            }
            y[2 * i] = sa;
            y[2 * i + 1] = sb;
            continue;
        }
#endif
        double s = 0.0;
        VTB_UNROLL
        for (int k = 0; k < m; ++k) s += v[2 * k] * x[c[k]];
        y[i] = s;
    }
    return t;
}

VTB_INLINE_BODY void grouped_product(const struct vtb_sparse21_grouped *G, int both,
                                     const double *x, double *y)
{
    int t = 0;
    t = group_rows(G, 0, t, both, x, y);
    t = group_rows(G, 1, t, both, x, y);
    t = group_rows(G, 2, t, both, x, y);
    t = group_rows(G, 3, t, both, x, y);
    t = group_rows(G, 4, t, both, x, y);
    t = group_rows(G, 5, t, both, x, y);
    t = group_rows(G, 6, t, both, x, y);
    t = group_rows(G, 7, t, both, x, y);
    (void)group_rows(G, 8, t, both, x, y);
}

void vtb_sparse21_grouped_product(const struct vtb_sparse21_grouped *G, const double *x,
                                  double *y)
{
    grouped_product(G, 0, x, y);
}

void vtb_sparse21_grouped_pair_product(const struct vtb_sparse21_grouped *G, const double *x,
                                       double *y)
{
    grouped_product(G, 1, x, y);
}
