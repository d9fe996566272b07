/* sim.c: CVODE integration of the case's equations of motion. */
#include "sim.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "fs.h"
#include "log.h"

typedef struct {
  const cp_params *par;
  cp_model model;
  int singular;     /* set when the mass matrix turned singular */
} rhs_data;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  rhs_data *d = ud;
  const double *yy = N_VGetArrayPointer(y);
  double *dy = N_VGetArrayPointer(ydot);
  for (int i = 0; i < 4; i++)
    if (!isfinite(yy[i])) return 1; /* recoverable: CVODE retries with a smaller step */
  if (model_rhs(d->par, d->model, t, yy, dy) != 0) {
    d->singular = 1;
    return -1;
  }
  return 0;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1, N_Vector t2,
               N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  rhs_data *d = ud;
  double J[16];
  if (model_jac(d->par, d->model, t, N_VGetArrayPointer(y), J) != 0) return -1;
  for (sunindextype i = 0; i < 4; i++)
    for (sunindextype j = 0; j < 4; j++) SM_ELEMENT_D(Jm, i, j) = J[i * 4 + j];
  return 0;
}

static void cv_quiet(int code, const char *module, const char *function, char *msg, void *user) {
  (void)user;
  log_debug("cvode", "%s: %s (%d): %s", module, function, code, msg);
}

int sim_cvode_quiet(void *cvode_mem) { return CVodeSetErrHandlerFn(cvode_mem, cv_quiet, NULL); }

static const char *cv_flag(int flag) {
  char *name = CVodeGetReturnFlagName(flag);
  static _Thread_local char buf[64];
  snprintf(buf, sizeof buf, "%s", name ? name : "unknown");
  free(name);
  return buf;
}

int sim_run(const cp_case *c, const double *tau_out, size_t n, double *y_out, cp_sim_stats *st, char *err,
            size_t errsz) {
  double t_start = cp_now();
  SUNContext ctx = NULL;
  N_Vector y = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  SUNNonlinearSolver NLS = NULL;
  void *mem = NULL;
  int rc = -1, flag;
  rhs_data d = {&c->par, c->model, 0};

  if (st) memset(st, 0, sizeof *st);
  if (n == 0) return 0;
  if (tau_out[0] < c->tau0) {
    snprintf(err, errsz, "sim: output time %g precedes tau0 = %g", tau_out[0], c->tau0);
    return -1;
  }
  if (model_mass_det(&c->par, c->model, c->y0[2]) <= 1e-12) {
    snprintf(err, errsz, "sim: singular mass matrix at the initial state");
    return -1;
  }

#define CHECK_CV(call)                                                        \
  do {                                                                        \
    flag = (call);                                                            \
    if (flag < 0) {                                                           \
      snprintf(err, errsz, "%s: %s", #call, cv_flag(flag));                   \
      goto cleanup;                                                           \
    }                                                                         \
  } while (0)

  if (SUNContext_Create(NULL, &ctx) != 0) {
    snprintf(err, errsz, "SUNContext_Create failed");
    return -1;
  }
  y = N_VNew_Serial(4, ctx);
  if (!y) {
    snprintf(err, errsz, "N_VNew_Serial failed");
    goto cleanup;
  }
  memcpy(N_VGetArrayPointer(y), c->y0, sizeof c->y0);
  /* Adams for these lightly damped, non-stiff equations (fixed-point
   * iteration, no Jacobian); BDF with Newton and the analytic Jacobian. */
  mem = CVodeCreate(c->method == CP_METHOD_BDF ? CV_BDF : CV_ADAMS, ctx);
  if (!mem) {
    snprintf(err, errsz, "CVodeCreate failed");
    goto cleanup;
  }
  CHECK_CV(sim_cvode_quiet(mem));
  CHECK_CV(CVodeInit(mem, rhs, c->tau0, y));
  CHECK_CV(CVodeSetUserData(mem, &d));
  CHECK_CV(CVodeSStolerances(mem, c->rtol, c->atol));
  CHECK_CV(CVodeSetMaxNumSteps(mem, c->max_steps));
  CHECK_CV(CVodeSetStopTime(mem, tau_out[n - 1]));
  if (c->method == CP_METHOD_BDF) {
    A = SUNDenseMatrix(4, 4, ctx);
    LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
    if (!LS) {
      snprintf(err, errsz, "SUNLinSol_Dense failed");
      goto cleanup;
    }
    CHECK_CV(CVodeSetLinearSolver(mem, LS, A));
    CHECK_CV(CVodeSetJacFn(mem, jac));
  } else {
    NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
    if (!NLS) {
      snprintf(err, errsz, "SUNNonlinSol_FixedPoint failed");
      goto cleanup;
    }
    CHECK_CV(CVodeSetNonlinearSolver(mem, NLS));
  }

  for (size_t i = 0; i < n; i++) {
    double tout = tau_out[i], t = c->tau0;
    if (i > 0 && tout < tau_out[i - 1]) {
      snprintf(err, errsz, "sim: output times must increase (index %zu)", i);
      goto cleanup;
    }
    if (tout == c->tau0) {
      memcpy(y_out + 4 * i, c->y0, sizeof c->y0);
      continue;
    }
    /* CV_NORMAL returns y(tout) from CVODE's interpolant: dense output */
    flag = CVode(mem, tout, y, &t, CV_NORMAL);
    if (flag < 0) {
      double tc = t;
      CVodeGetCurrentTime(mem, &tc);
      if (d.singular)
        snprintf(err, errsz, "CVode: singular mass matrix at tau=%.6g", tc);
      else
        snprintf(err, errsz, "CVode: %s at tau=%.6g", cv_flag(flag), tc);
      goto cleanup;
    }
    const double *yy = N_VGetArrayPointer(y);
    for (int k = 0; k < 4; k++) {
      if (!isfinite(yy[k])) {
        snprintf(err, errsz, "CVode: non-finite state at tau=%.6g", t);
        goto cleanup;
      }
      y_out[4 * i + (size_t)k] = yy[k];
    }
  }
  rc = 0;
  if (st) {
    long v;
    if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) st->nsteps = v;
    if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) st->nrhs = v;
    if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) st->netf = v;
    if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) st->nncf = v;
    if (c->method == CP_METHOD_BDF) {
      if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) st->njac = v;
      if (CVodeGetNumLinRhsEvals(mem, &v) == CV_SUCCESS) st->nrhs += v;
    }
    double h;
    if (CVodeGetLastStep(mem, &h) == CV_SUCCESS) st->hlast = h;
  }

cleanup:
#undef CHECK_CV
  CVodeFree(&mem);
  SUNNonlinSolFree(NLS);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  if (st) st->seconds = cp_now() - t_start;
  return rc;
}

void traj_free(cp_traj *tr) {
  if (!tr) return;
  free(tr->tau);
  free(tr->y);
  memset(tr, 0, sizeof *tr);
}

int sim_trajectory(const cp_case *c, cp_traj *tr, cp_sim_stats *st, char *err, size_t errsz) {
  memset(tr, 0, sizeof *tr);
  double span = c->tau1 - c->tau0;
  size_t n = (size_t)floor(span / c->dtau + 1e-9) + 1;
  /* the last sample sits exactly at tau1 */
  if (c->tau0 + (double)(n - 1) * c->dtau < c->tau1 - 1e-9 * c->dtau) n++;
  tr->tau = malloc(n * sizeof(double));
  tr->y = malloc(4 * n * sizeof(double));
  if (!tr->tau || !tr->y) {
    traj_free(tr);
    snprintf(err, errsz, "sim: out of memory for %zu samples", n);
    return -1;
  }
  for (size_t i = 0; i < n; i++) tr->tau[i] = c->tau0 + (double)i * c->dtau;
  tr->tau[n - 1] = c->tau1;
  tr->n = n;
  if (sim_run(c, tr->tau, n, tr->y, st, err, errsz) != 0) {
    traj_free(tr);
    return -1;
  }
  return 0;
}

int sim_write_csv(const cp_case *c, const cp_traj *tr, const char *path, char *err, size_t errsz) {
  cp_ofile o;
  if (ofile_open(&o, path, err, errsz) != 0) return -1;
  fprintf(o.fp, "# cartpend trajectory: case %s, model %s\n", c->name,
          c->model == CP_MODEL_FULL ? "full eqs. (6)-(7)" : "small-angle eqs. (8)-(9)");
  fprintf(o.fp, "# mu=%.17g alpha=%.17g K=%.17g c1=%.17g c2=%.17g f=%.17g p=%.17g\n", c->par.mu, c->par.alpha,
          c->par.K, c->par.c1, c->par.c2, c->par.f, c->par.p);
  if (c->physical)
    fprintf(o.fp, "# physical: omega1=%.17g rad/s, l=%.17g m; t = tau/omega1 (s), X = l*xi (m)\n", c->phys.omega1,
            c->phys.l);
  fputs(c->physical ? "tau,xi,xi_dot,theta,theta_dot,t,X\n" : "tau,xi,xi_dot,theta,theta_dot\n", o.fp);
  for (size_t i = 0; i < tr->n; i++) {
    const double *y = tr->y + 4 * i;
    fprintf(o.fp, "%.10g,%.17g,%.17g,%.17g,%.17g", tr->tau[i], y[0], y[1], y[2], y[3]);
    if (c->physical) fprintf(o.fp, ",%.17g,%.17g", tr->tau[i] / c->phys.omega1, y[0] * c->phys.l);
    fputc('\n', o.fp);
  }
  return ofile_commit(&o, err, errsz);
}
