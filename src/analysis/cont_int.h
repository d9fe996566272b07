/* cont_int.h: what cont.c (the corrector and the tracing) and cont_branch.c
 * (the traced branch: storage, test functions, events) share.  Not used
 * outside them. */
#ifndef CP_CONT_INT_H
#define CP_CONT_INT_H

#include "cont.h"

/* The workspace of one trace. */
typedef struct {
  const cont_problem *pb;
  const cont_opts *o;
  int n, N;          /* N = n + 1 */
  double w;          /* lam weight */
  double *J;         /* n x N Jacobian in x, lam (unscaled) */
  double *A;         /* N x N bordered matrix */
  double *r;         /* N right-hand side */
  double *F;         /* n residual */
  double *x;         /* n scratch state */
  double *zt;        /* N scratch */
  double *wr, *wi, *aux; /* test output */
  double *zo, *Fo;   /* chord corrector: previous iterate (N) and its residual (n) */
  long nres, njac, ntest;
} cont_ws;

/* cont.c: the unit tangent at the point whose Jacobian is in ws->J, oriented
 * by tprev; the corrector from the predicted zp with border t (0 converged). */
int cont_tangent(cont_ws *ws, const double *tprev, double *tn);
int cont_correct(cont_ws *ws, const double *zp, const double *t, double *z, int *iters);

/* cont_branch.c: an empty branch for pb; room for need points; an event at
 * point index; the point z (scaled) with tangent component tl appended (its
 * test run: 0, -1 memory, -2 test failure); the events between the last two
 * points (reached from zk with tangent tk and step h) located and recorded. */
cont_branch *cont_branch_new(const cont_problem *pb);
int cont_branch_reserve(cont_branch *b, int need);
int cont_branch_add_event(cont_branch *b, cont_event_kind kind, int index, const double *x, double lam, double omega,
                          int located);
int cont_branch_push(cont_ws *ws, cont_branch *b, const double *z, double tl);
int cont_detect_events(cont_ws *ws, cont_branch *b, const double *zk, const double *tk, const double *zk1, double h);

#endif
