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
/* The same factor without the pivot search, for matrices on which it does
 * not swap (strongly diagonally dominant ones): returns 0 with exactly
 * vtb_lu_factor's A and piv where every multiplier is below 1/2 in size,
 * else 1 and A overwritten (factor the matrix again with vtb_lu_factor). */
VTB_HIDDEN int vtb_lu_factor_unpivoted(int n, double *A, int *piv);

/* The vehicle's 12x12 wheel matrices: a spin DOF (1, 4, 7, 10: every
 * third) couples only to its own wheel's vertical and longitudinal DOFs,
 * the one before it and the one after.  A matrix has the spin structure if
 * each spin column j is zero outside rows j and j + 1, each spin row i is
 * zero left of column i - 1, and no entry is -0: returns 1 if A has it,
 * else 0.  Adding to a matrix that has it, at entries the structure leaves
 * free, keeps it (x + t and x - t are -0 only if x is). */
VTB_HIDDEN int vtb_lu_spin_structure(const double *A);
/* vtb_lu_factor_unpivoted for n = 12 and an A with the spin structure:
 * the same operations but those on the structure's zeros, which would
 * change nothing (the eliminated rows' spin entries stay 0 above the
 * diagonal, and x - f 0 = x for x not -0), so the same return value and,
 * where it is 0, the same A and piv. */
VTB_HIDDEN int vtb_lu_factor_spin(double *A, int *piv);
/* vtb_lu_solve for a factor of vtb_lu_factor_spin that returned 0: the
 * same bits, without the terms of the structure's zeros. */
VTB_HIDDEN void vtb_lu_solve_spin(const double *LU, double *b);

/* y = A x. */
VTB_HIDDEN void vtb_matvec(int n, const double *A, const double *x, double *y);
/* y = A x from At, A transposed (row-major): two rows of A at a time, each
 * entry of y summed in vtb_matvec's order (the same roundings). */
VTB_HIDDEN void vtb_matvec_t(int n, const double *At, const double *x, double *y);

/* The nonzeros of a VTB_NUM_DOF x VTB_NUM_DOF matrix (the vehicle's K and
 * C are mostly zeros), and products over them. */
struct vtb_sparse21 {
    int n;
    int row_ptr[VTB_NUM_DOF + 1]; /* row i's nonzeros: row_ptr[i] .. row_ptr[i + 1] - 1 */
    unsigned char col[VTB_NUM_DOF * VTB_NUM_DOF];
    double val[VTB_NUM_DOF * VTB_NUM_DOF];
};

/* The nonzeros of A (row-major VTB_NUM_DOF x VTB_NUM_DOF), row by row. */
VTB_HIDDEN void vtb_sparse21_build(const double *A, struct vtb_sparse21 *S);
/* y = S x */
VTB_HIDDEN void vtb_sparse21_product(const struct vtb_sparse21 *S, const double *x, double *y);

/* A pattern's rows grouped by their number of nonzeros (up to
 * VTB_GROUP_MAX), so that each group's products have a fixed length, with
 * no loop over a row's nonzeros: the vehicle's rows have 0 to 8.  One
 * matrix (lane 0) or two with the same nonzeros (lanes 0 and 1). */
#define VTB_GROUP_MAX 8
struct vtb_sparse21_grouped {
    int first[VTB_GROUP_MAX + 2];       /* group m: rows first[m] .. first[m + 1] - 1 of row */
    unsigned char row[VTB_NUM_DOF];     /* the rows, group after group */
    /* their columns in that order, as indices of x: twice the column for
     * two matrices (x interleaved), the column for one */
    unsigned char xcol[VTB_NUM_DOF * VTB_NUM_DOF];
    double val[2 * VTB_NUM_DOF * VTB_NUM_DOF];     /* lane 0 at 2 q, lane 1 at 2 q + 1 */
};

/* G from A (lane 0) and B (lane 1, or NULL): returns 1, or 0 (G unusable)
 * if B's nonzeros are not A's or a row has more than VTB_GROUP_MAX. */
VTB_HIDDEN int vtb_sparse21_group(const struct vtb_sparse21 *A, const struct vtb_sparse21 *B,
                                  struct vtb_sparse21_grouped *G);
/* y = A x, each entry as vtb_sparse21_product sums it (the same bits); G
 * of A alone. */
VTB_HIDDEN void vtb_sparse21_grouped_product(const struct vtb_sparse21_grouped *G,
                                             const double *x, double *y);
/* Both at once, G of A and B: y[2 i] = (A xa)[i] and y[2 i + 1] =
 * (B xb)[i], x holding xa[j] at 2 j and xb[j] at 2 j + 1, each entry as
 * vtb_sparse21_product sums it (the same bits). */
VTB_HIDDEN void vtb_sparse21_grouped_pair_product(const struct vtb_sparse21_grouped *G,
                                                  const double *x, double *y);

#endif
