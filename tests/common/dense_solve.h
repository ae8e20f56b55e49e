/*
 * dense_solve.h - one small dense solve for the tests and the bench:
 * Gaussian elimination with partial pivoting, independent of the library
 * (its own dense kernels are what some of the callers check).
 *
 * Header-only (static inline), so that bench/, which does not link the
 * tests' harness, includes the same code as the tests do.
 */
#ifndef VTB_TESTS_DENSE_SOLVE_H
#define VTB_TESTS_DENSE_SOLVE_H

#include <math.h>

/* Solve A x = b for the row-major n x n matrix A, in place: A is reduced to
 * upper-triangular form and b is overwritten with x.  Returns 0, or -1 (with
 * A and b part-way reduced) when a pivot is exactly zero. */
static inline int vtbt_dense_solve(int n, double *A, double *b)
{
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
        if (A[p * n + k] == 0.0) return -1;
        if (p != k) {
            for (int j = 0; j < n; ++j) {
                double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        for (int i = k + 1; i < n; ++i) {
            double f = A[i * n + k] / A[k * n + k];
            for (int j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int j = i + 1; j < n; ++j) s -= A[i * n + j] * b[j];
        b[i] = s / A[i * n + i];
    }
    return 0;
}

#endif
