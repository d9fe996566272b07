/* linalg.c: thin wrappers over LAPACK's dgeev and dgesv. */
#include "linalg.h"

#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"

/* Fortran LAPACK entry points (column-major), opened on first use: LAPACK
 * brings BLAS, libgfortran and libquadmath, a third of the start-up of
 * every command (check, simulate) that never solves anything. */
typedef void dgeev_fn(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
                      double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
                      double *work, const int *lwork, int *info);
typedef void dgesv_fn(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b,
                      const int *ldb, int *info);
static dgeev_fn *p_dgeev;
static dgesv_fn *p_dgesv;
static pthread_once_t lapack_once = PTHREAD_ONCE_INIT;

static void lapack_open(void) {
  static const char *const names[] = {"liblapack.so.3", "liblapack.so"};
  void *h = NULL;
  for (size_t i = 0; i < sizeof names / sizeof names[0] && !h; i++) h = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
  if (h) {
    /* POSIX: dlsym's object pointer holds the function's address */
    void *e = dlsym(h, "dgeev_"), *v = dlsym(h, "dgesv_");
    if (e && v) {
      memcpy(&p_dgeev, &e, sizeof e);
      memcpy(&p_dgesv, &v, sizeof v);
    }
  }
  if (!p_dgeev || !p_dgesv)
    log_error("linalg", "LAPACK not found (liblapack.so.3: %s); install liblapack3", dlerror());
}

/* 0 when LAPACK is there; -1 (said once) when not */
static int lapack(void) {
  pthread_once(&lapack_once, lapack_open);
  return p_dgeev && p_dgesv ? 0 : -1;
}

int la_eig(int n, const double *A, double *wr, double *wi) {
  if (n <= 0) return 0;
  if (lapack() != 0) return -1;
  size_t nn = (size_t)n * (size_t)n;
  int lwork = 8 * n + 16, info = 0, one = 1;
  double *a = malloc(sizeof(double) * (nn + (size_t)lwork));
  if (!a) return -1;
  double *work = a + nn;
  /* transpose: row-major in, column-major for LAPACK (eigenvalues of A^T = of A anyway) */
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) a[(size_t)j * (size_t)n + (size_t)i] = A[(size_t)i * (size_t)n + (size_t)j];
  double dummy = 0.0;
  p_dgeev("N", "N", &n, a, &n, wr, wi, &dummy, &one, &dummy, &one, work, &lwork, &info);
  free(a);
  return info;
}

int la_solve(int n, const double *A, double *b) {
  if (n <= 0) return 0;
  if (lapack() != 0) return -1;
  size_t nn = (size_t)n * (size_t)n;
  double *a = malloc(sizeof(double) * nn);
  int *ipiv = malloc(sizeof(int) * (size_t)n);
  int info = 0, one = 1;
  if (!a || !ipiv) {
    free(a);
    free(ipiv);
    return -1;
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) a[(size_t)j * (size_t)n + (size_t)i] = A[(size_t)i * (size_t)n + (size_t)j];
  p_dgesv(&n, &one, a, &n, ipiv, b, &n, &info);
  free(a);
  free(ipiv);
  return info;
}

int la_poly_roots(int deg, const double *c, double *re, double *im) {
  while (deg > 0 && c[deg] == 0.0) deg--;
  if (deg <= 0) return 0;
  /* companion matrix of the monic polynomial, row-major */
  size_t n = (size_t)deg;
  double *C = calloc(n * n, sizeof(double));
  if (!C) return -1;
  for (size_t j = 0; j < n; j++) C[j] = -c[deg - 1 - (int)j] / c[deg];
  for (size_t i = 1; i < n; i++) C[i * n + (i - 1)] = 1.0;
  int info = la_eig(deg, C, re, im);
  free(C);
  return info == 0 ? deg : -1;
}

int la_poly_real_roots(int deg, const double *c, double imtol, double *roots) {
  double re[64], im[64];
  if (deg > 64) return -1;
  int n = la_poly_roots(deg, c, re, im);
  if (n < 0) return -1;
  int k = 0;
  for (int i = 0; i < n; i++)
    if (fabs(im[i]) <= imtol * (1.0 + fabs(re[i]))) roots[k++] = re[i];
  return k;
}
