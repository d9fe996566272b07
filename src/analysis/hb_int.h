/* hb_int.h: the harmonic-balance workspace shared by hb.c (AFT residual,
 * Jacobians, the condensed problem), hb_orbit.c (the orbit, its monodromy)
 * and hb_frc.c (continuation, the H test).  Not for other callers. */
#ifndef CP_HB_INT_H
#define CP_HB_INT_H

#include <complex.h> /* before fftw3.h: fftw_complex is then double complex */

#include <fftw3.h>

#include "hb.h"

#define TWO_PI 6.283185307179586476925286766559

/* the condensed problem is used when every xi block |D_k| / (1 + k^2 p^2) stays
 * above this (c1 = 0 with p = 1/k in the window: not): round-off in xi grows as its inverse */
#define HB_CONDENSE_MIN 1e-3

/* time samples of the unknowns: value, first and second s-derivative */
enum { X0 = 0, X1, X2, T0, T1, T2, NU };
/* linearised coefficient functions: eq e (R1, R2) x var v (xi, th) x order d (A, B, C) */
#define NCF 12
#define CF(e, v, d) (((e) * 2 + (v)) * 3 + (d))

struct hb {
  cp_params P;          /* P.p set per call */
  cp_model model;
  hb_opts o;
  int H, m, n, N;       /* highest harmonic, unknowns per variable, unknowns, AFT samples */
  int nk, has0;         /* harmonics kept (hk[0..nk)), whether 0 is one of them */
  int *hk;              /* 0..H, or the odd ones 1, 3, .., H (symmetric) */
  int Ns;               /* RK4 steps per period (monodromy) */
  fftw_plan c2r, r2c;   /* size N */
  fftw_plan c2r_fine;   /* size 2 Ns (orbit at the RK4 nodes) */
  double complex *cin;  /* N/2+1 scratch spectrum (c2r destroys its input) */
  double complex *spec; /* N/2+1 r2c output */
  double complex *cf_spec; /* NCF x (N/2+1) spectra of the coefficient functions / N */
  double *u;            /* NU x N time samples */
  double *rt;           /* 2 x N residual samples */
  double *cf;           /* NCF x N coefficient function samples */
  double *cs;           /* N: cos s_j */
  double complex *cfine; /* Ns+1 */
  double *yfine;        /* 4 x 2Ns */
  double *cs_fine;      /* 2Ns: cos s at the fine nodes s = pi j / Ns */
  double *col;          /* m scratch */
  double *xf, *Rf, *Jf; /* condensed problem: full X (n), R (n), J (n x (n+1)) */
  char err[256];        /* last failure, for the continuation callbacks */
};

/* position of the sine coefficient of hk[i] (> 0) in a variable's block */
int hb_spos(const hb *h, int i);
/* spectrum (zero for harmonics not kept) of the d-th s-derivative of the variable with coefficients c */
void hb_to_spec(const hb *h, const double *c, int d, double complex *spec, size_t nc);
/* time samples of xi, th and two derivatives into h->u */
void hb_samples(hb *h, const double *X);
int hb_finite_all(int n, const double *v);
/* the full X (into h->xf) whose xi solves R1 = 0 for theta's coefficients T at p */
void hb_expand_xi(hb *h, double p, const double *T);

#endif
