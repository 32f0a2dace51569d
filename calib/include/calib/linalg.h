/*
 * linalg.h — small fixed-size float32 linear algebra for the on-site calibration.
 *
 * Everything works on caller-owned arrays of at most LINALG_MAX_N columns, row-major,
 * no heap, no state. Sizes are tiny (n <= 12), so the O(n^3) routines cost a few
 * thousand flops.
 *
 * Upper-triangular matrices are stored packed by rows: element (i, j), j >= i, lives at
 * linalg_tri_index(n, i, j); an n-column triangle takes n(n+1)/2 floats.
 */
#ifndef CALIB_LINALG_H
#define CALIB_LINALG_H

#define LINALG_MAX_N 12

/* Packed index of (i, j), 0 <= i <= j < n, in an upper triangle stored by rows. */
static inline int linalg_tri_index(int n, int i, int j)
{
    return i * n - (i * (i - 1)) / 2 + (j - i);
}

/* out = R·v for a packed upper triangle R of n columns (n >= 0). Row by row through the
 * packed layout; each out[i] sums R(i, j)·v[j] for j = i..n−1 in that order, so out may be
 * v itself (row i reads no v[j] below i). O(n²). */
void linalg_tri_mul(const float *r_packed, int n, const float *v, float *out);

/* Fold one row of a design matrix into its packed R factor by Givens rotations, so that
 * R^T R grows by row^T row without ever forming the squared (normal-equation) matrix.
 * r_packed: n(n+1)/2 floats, start from all zeros. row: n floats, destroyed.
 * O(n^2) flops, no memory. Precondition: n >= 1 (in place: no limit on n). */
void linalg_qr_add_row(float *r_packed, int n, float *row);

/* Right singular vectors of a square n x n matrix by one-sided (Hestenes) Jacobi.
 * a: n*n row-major, overwritten by A·V (its column norms are the singular values).
 * v: n*n row-major output, orthonormal columns. sigma: n outputs, unsorted.
 * Works on A directly, so the small singular values keep their relative accuracy
 * (an eigen-solve of A^T A would square the condition number).
 * O(sweeps · n^3), sweeps <= 30; no memory. Returns the number of sweeps used, or -1
 * when it did not converge or met a non-finite value. */
int linalg_svd_jacobi(float *a, float *v, float *sigma, int n);

/* The least-squares null vector of a packed upper-triangular R factor (n columns): the right
 * singular vector of its smallest singular value, i.e. the unit v minimising ‖R v‖, and the
 * ratio of that singular value to the next smallest (< 1; near 1 = v not unique, 1 when the
 * next one is 0 too). v: n outputs. O(sweeps · n^3), stack ~n^2 floats ×2.
 * Returns 0, or -1 when the SVD did not converge or met a non-finite value. */
int linalg_tri_null_vector(const float *r_packed, int n, float *v, float *sigma_ratio);

/* Eigen-decomposition of a symmetric n x n matrix by cyclic Jacobi rotations.
 * a: n*n row-major, destroyed (its diagonal ends up holding the eigenvalues).
 * vec: n*n output, column k is the unit eigenvector of eig[k]. eig: n outputs, ascending.
 * O(sweeps · n^3), sweeps <= 30; no memory. Returns 0, or -1 when it did not converge or
 * met a non-finite value. */
int linalg_sym_eigen(float *a, float *vec, float *eig, int n);

/* Solve the symmetric positive-definite system A x = b by Cholesky (A = L L^T).
 * a: n*n row-major, overwritten by L in its lower triangle. b: n, overwritten by x.
 * O(n^3/6), no memory. Returns 0, or -1 when a pivot is not positive (A not positive
 * definite to working precision) or non-finite. */
int linalg_cholesky_solve(float *a, float *b, int n);

#endif /* CALIB_LINALG_H */
