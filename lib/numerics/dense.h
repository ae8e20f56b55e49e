/* Small dense linear algebra for the vehicle (row-major n x n). */
#ifndef VTB_DENSE_H
#define VTB_DENSE_H

#include "internal.h"

/* In-place Cholesky A = L L' (lower triangle of A overwritten by L).
 * Returns 0, or -1 if A is not positive definite. */
VTB_HIDDEN int vtb_chol_factor(int n, double *A);
/* Solve L L' x = b in place, L from vtb_chol_factor. */
VTB_HIDDEN void vtb_chol_solve(int n, const double *L, double *b);

/* In-place LU with partial pivoting.  Returns 0, or -1 if singular. */
VTB_HIDDEN int vtb_lu_factor(int n, double *A, int *piv);
VTB_HIDDEN void vtb_lu_solve(int n, const double *LU, const int *piv, double *b);

#endif
