/* linalg.h: small dense matrices -> eigenvalues, solves (LAPACK). */
#ifndef CP_LINALG_H
#define CP_LINALG_H

/* Eigenvalues of the n x n row-major matrix A (not modified) into
 * wr[n], wi[n] (LAPACK dgeev).  Returns 0, or the LAPACK info. */
int la_eig(int n, const double *A, double *wr, double *wi);

/* Solve A x = b in place (b -> x) for row-major n x n A (copied; dgesv).
 * Returns 0, or the LAPACK info (>0: singular). */
int la_solve(int n, const double *A, double *b);

/* Real roots of the polynomial c[0] + c[1] x + ... + c[deg] x^deg via the
 * companion matrix's eigenvalues; |Im| <= imtol*(1+|root|) counts as real.
 * Leading zero coefficients are dropped.  Writes up to deg roots, returns the
 * number of real roots found, or -1 on LAPACK failure. */
int la_poly_real_roots(int deg, const double *c, double imtol, double *roots);

/* All complex roots of the polynomial (as la_poly_real_roots); returns count or -1. */
int la_poly_roots(int deg, const double *c, double *re, double *im);

#endif
