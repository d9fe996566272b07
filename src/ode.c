/* ode.c: the CVODES set-up shared by the simulation, the slow flows and the shooting. */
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

#define ODE_NMAX 16

struct ode {
  int n, nsens;
  ode_rhs_fn f;
  ode_jac_fn jac;
  ode_sens_fn sens;
  void *user;
  ode_opts o;
  SUNContext ctx;
  void *cv;
  N_Vector y;
  N_Vector *yS;          /* nsens sensitivity vectors */
  const double **Sp;     /* nsens: their data, for the sensitivity callback */
  double **dSp;
  SUNMatrix A;           /* Newton: dense matrix and solver */
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS; /* fixed point */
  int sens_on;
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

static int tr_sens(int Ns, sunrealtype t, N_Vector y, N_Vector ydot, N_Vector *yS, N_Vector *ySdot, void *ud,
                   N_Vector t1, N_Vector t2) {
  (void)t1, (void)t2;
  ode *s = ud;
  for (int k = 0; k < Ns; k++) {
    s->Sp[k] = N_VGetArrayPointer(yS[k]);
    s->dSp[k] = N_VGetArrayPointer(ySdot[k]);
  }
  return s->sens(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), Ns, s->Sp, s->dSp, s->user);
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
  if (n < 1 || n > ODE_NMAX || !f || (o && o->nsens > 0 && !o->sens)) {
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
  s->nsens = s->o.nsens > 0 ? s->o.nsens : 0;
  s->f = f;
  s->jac = jac;
  s->sens = s->o.sens;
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
  if (s->nsens > 0) {
    s->yS = N_VCloneVectorArray(s->nsens, s->y);
    s->Sp = calloc((size_t)s->nsens, sizeof *s->Sp);
    s->dSp = calloc((size_t)s->nsens, sizeof *s->dSp);
    double *atol = malloc(sizeof(double) * (size_t)s->nsens);
    if (!s->yS || !s->Sp || !s->dSp || !atol) {
      free(atol);
      cp_errf(err, errsz, "ode_create: out of memory (sensitivities)");
      goto fail;
    }
    for (int k = 0; k < s->nsens; k++) {
      N_VConst(0.0, s->yS[k]);
      atol[k] = s->o.atol;
    }
    flag = CVodeSensInit(s->cv, s->nsens, CV_SIMULTANEOUS, tr_sens, s->yS);
    if (flag == CV_SUCCESS) flag = CVodeSensSStolerances(s->cv, s->o.rtol, atol);
    free(atol);
    if (flag != CV_SUCCESS) {
      ode_errf(err, errsz, "CVodeSensInit/CVodeSensSStolerances", flag, s->o.tname, t0);
      goto fail;
    }
    CV_TRY(CVodeSetSensErrCon, s->cv, SUNTRUE);
    s->sens_on = 1;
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
  if (s->yS) N_VDestroyVectorArray(s->yS, s->nsens);
  free(s->Sp);
  free(s->dSp);
  N_VDestroy(s->y);
  SUNContext_Free(&s->ctx);
  free(s);
}

int ode_restart(ode *s, double t0, const double *y0, const double *S0, char *err, size_t errsz) {
  memcpy(N_VGetArrayPointer(s->y), y0, sizeof(double) * (size_t)s->n);
  s->stopped = 0;
  CV_TRY(CVodeReInit, s->cv, t0, s->y);
  if (S0 && s->nsens > 0) {
    for (int k = 0; k < s->nsens; k++)
      memcpy(N_VGetArrayPointer(s->yS[k]), S0 + (size_t)k * (size_t)s->n, sizeof(double) * (size_t)s->n);
    CV_TRY(CVodeSensReInit, s->cv, CV_SIMULTANEOUS, s->yS);
    s->sens_on = 1;
  } else if (s->sens_on) {
    CV_TRY(CVodeSensToggleOff, s->cv);
    s->sens_on = 0;
  }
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

int ode_sens_get(ode *s, double *S, char *err, size_t errsz) {
  double t = 0.0;
  int flag = s->sens_on ? CVodeGetSens(s->cv, &t, s->yS) : CV_ILL_INPUT;
  if (flag != CV_SUCCESS) {
    CVodeGetCurrentTime(s->cv, &t);
    ode_errf(err, errsz, "CVodeGetSens", flag, s->o.tname, t);
    return -1;
  }
  for (int k = 0; k < s->nsens; k++)
    memcpy(S + (size_t)k * (size_t)s->n, N_VGetArrayPointer(s->yS[k]), sizeof(double) * (size_t)s->n);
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
