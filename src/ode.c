/* ode.c: the CVODE set-up shared by the simulation, the slow flows and the shooting. */
#include "ode.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "log.h"

#define ODE_NMAX 24 /* the shooting's flow with its variational equations */

struct ode {
  int n;
  ode_rhs_fn f;
  ode_jac_fn jac;
  void *user;
  ode_opts o;
  SUNContext ctx;
  void *cv;
  N_Vector y;
  SUNMatrix A;           /* Newton: dense matrix and solver */
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS; /* fixed point */
  int stopped;           /* f returned < 0 */
};

void ode_opts_default(ode_opts *o) {
  memset(o, 0, sizeof *o);
  o->method = ODE_ADAMS;
  o->iter = ODE_FIXED_POINT;
  o->rtol = 1e-10;
  o->atol = 1e-12;
  o->max_steps = 500000;
  o->tname = "t";
}

void ode_errf(char *err, size_t errsz, const char *call, int flag, const char *tname, double t) {
  char *name = CVodeGetReturnFlagName((long)flag);
  cp_errf(err, errsz, "%s: %s at %s=%.6g", call, name ? name : "unknown flag", tname ? tname : "t", t);
  free(name);
}

static void cv_quiet(int code, const char *module, const char *function, char *msg, void *user) {
  (void)user;
  log_debug("cvode", "%s: %s (%d): %s", module, function, code, msg);
}

static int tr_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  ode *s = ud;
  const double *yy = N_VGetArrayPointer(y);
  for (int i = 0; i < s->n; i++)
    if (!isfinite(yy[i])) return 1; /* recoverable: CVODE retries with a smaller step */
  int rc = s->f(t, yy, N_VGetArrayPointer(ydot), s->user);
  if (rc < 0) s->stopped = 1;
  return rc;
}

static int tr_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1, N_Vector t2,
                  N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  ode *s = ud;
  double J[ODE_NMAX * ODE_NMAX];
  int rc = s->jac(t, N_VGetArrayPointer(y), J, s->user);
  if (rc != 0) return rc;
  for (sunindextype i = 0; i < s->n; i++)
    for (sunindextype j = 0; j < s->n; j++) SM_ELEMENT_D(Jm, i, j) = J[i * s->n + j];
  return 0;
}

/* a failing set-up call: its name and flag, e.g. "CVodeInit: CV_MEM_FAIL at t=0" */
#define CV_TRY(fn, ...)                                   \
  do {                                                    \
    int flag_ = fn(__VA_ARGS__);                          \
    if (flag_ < 0) {                                      \
      ode_errf(err, errsz, #fn, flag_, s->o.tname, t0);   \
      goto fail;                                          \
    }                                                     \
  } while (0)

int ode_create(int n, ode_rhs_fn f, ode_jac_fn jac, void *user, const ode_opts *o, double t0, const double *y0,
               ode **out, char *err, size_t errsz) {
  *out = NULL;
  if (n < 1 || n > ODE_NMAX || !f) {
    cp_errf(err, errsz, "ode_create: bad problem (n=%d)", n);
    return -1;
  }
  ode *s = calloc(1, sizeof *s);
  if (!s) {
    cp_errf(err, errsz, "ode_create: out of memory");
    return -1;
  }
  if (o)
    s->o = *o;
  else
    ode_opts_default(&s->o);
  if (!s->o.tname) s->o.tname = "t";
  s->n = n;
  s->f = f;
  s->jac = jac;
  s->user = user;
  int flag;
  if ((flag = SUNContext_Create(NULL, &s->ctx)) != 0) {
    cp_errf(err, errsz, "SUNContext_Create: flag %d", flag);
    goto fail;
  }
  s->y = N_VNew_Serial(n, s->ctx);
  if (!s->y) {
    cp_errf(err, errsz, "N_VNew_Serial: out of memory");
    goto fail;
  }
  memcpy(N_VGetArrayPointer(s->y), y0, sizeof(double) * (size_t)n);
  /* fused vector operations: a few calls per step instead of dozens (the
   * vectors are tiny, call overhead dominates); CVODE's clones inherit them */
  if (N_VEnableFusedOps_Serial(s->y, SUNTRUE) != 0) {
    cp_errf(err, errsz, "N_VEnableFusedOps_Serial: failed");
    goto fail;
  }
  s->cv = CVodeCreate(s->o.method == ODE_BDF ? CV_BDF : CV_ADAMS, s->ctx);
  if (!s->cv) {
    cp_errf(err, errsz, "CVodeCreate: failed");
    goto fail;
  }
  CV_TRY(CVodeSetErrHandlerFn, s->cv, cv_quiet, NULL);
  CV_TRY(CVodeInit, s->cv, tr_rhs, t0, s->y);
  CV_TRY(CVodeSetUserData, s->cv, s);
  CV_TRY(CVodeSStolerances, s->cv, s->o.rtol, s->o.atol);
  CV_TRY(CVodeSetMaxNumSteps, s->cv, s->o.max_steps);
  if (s->o.iter == ODE_NEWTON) {
    s->A = SUNDenseMatrix(n, n, s->ctx);
    s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
    if (!s->LS) {
      cp_errf(err, errsz, "SUNDenseMatrix/SUNLinSol_Dense: out of memory");
      goto fail;
    }
    CV_TRY(CVodeSetLinearSolver, s->cv, s->LS, s->A);
    if (jac) CV_TRY(CVodeSetJacFn, s->cv, tr_jac);
  } else {
    s->NLS = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx);
    if (!s->NLS) {
      cp_errf(err, errsz, "SUNNonlinSol_FixedPoint: out of memory");
      goto fail;
    }
    CV_TRY(CVodeSetNonlinearSolver, s->cv, s->NLS);
  }
  *out = s;
  return 0;
fail:
  ode_destroy(s);
  return -1;
}

void ode_destroy(ode *s) {
  if (!s) return;
  CVodeFree(&s->cv);
  SUNNonlinSolFree(s->NLS);
  SUNLinSolFree(s->LS);
  SUNMatDestroy(s->A);
  N_VDestroy(s->y);
  SUNContext_Free(&s->ctx);
  free(s);
}

int ode_restart(ode *s, double t0, const double *y0, char *err, size_t errsz) {
  memcpy(N_VGetArrayPointer(s->y), y0, sizeof(double) * (size_t)s->n);
  s->stopped = 0;
  CV_TRY(CVodeReInit, s->cv, t0, s->y);
  return 0;
fail:
  return -1;
}

int ode_stop_at(ode *s, double tstop, char *err, size_t errsz) {
  int flag = CVodeSetStopTime(s->cv, tstop);
  if (flag != CV_SUCCESS) {
    double t = 0.0;
    CVodeGetCurrentTime(s->cv, &t);
    ode_errf(err, errsz, "CVodeSetStopTime", flag, s->o.tname, t);
    return -1;
  }
  return 0;
}

int ode_advance(ode *s, double tout, double *y, double *t, char *err, size_t errsz) {
  double tr = tout;
  int flag = CVode(s->cv, tout, s->y, &tr, CV_NORMAL);
  if (flag < 0) {
    CVodeGetCurrentTime(s->cv, &tr); /* where it failed */
    if (t) *t = tr;
    ode_errf(err, errsz, "CVode", flag, s->o.tname, tr);
    return s->stopped ? -2 : -1;
  }
  if (t) *t = tr;
  const double *yy = N_VGetArrayPointer(s->y);
  for (int i = 0; i < s->n; i++) {
    if (!isfinite(yy[i])) {
      cp_errf(err, errsz, "CVode: non-finite state at %s=%.6g", s->o.tname, tr);
      return -1;
    }
    y[i] = yy[i];
  }
  return 0;
}

void ode_stats_get(const ode *s, ode_stats *st) {
  memset(st, 0, sizeof *st);
  long v;
  if (CVodeGetNumSteps(s->cv, &v) == CV_SUCCESS) st->nsteps = v;
  if (CVodeGetNumRhsEvals(s->cv, &v) == CV_SUCCESS) st->nrhs = v;
  if (CVodeGetNumErrTestFails(s->cv, &v) == CV_SUCCESS) st->netf = v;
  if (CVodeGetNumNonlinSolvConvFails(s->cv, &v) == CV_SUCCESS) st->nncf = v;
  if (s->LS) {
    if (CVodeGetNumJacEvals(s->cv, &v) == CV_SUCCESS) st->njac = v;
    if (CVodeGetNumLinRhsEvals(s->cv, &v) == CV_SUCCESS) st->nrhs += v;
  }
  double h;
  if (CVodeGetLastStep(s->cv, &h) == CV_SUCCESS) st->hlast = h;
}
