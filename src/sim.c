/* sim.c: CVODE integration of the case's equations of motion (through ode.h). */
#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "fs.h"
#include "log.h"
#include "ode.h"

typedef struct {
  const cp_params *par;
  cp_model model;
  int singular;     /* set when the mass matrix turned singular */
} rhs_data;

static int rhs(double t, const double *y, double *dy, void *ud) {
  rhs_data *d = ud;
  if (model_rhs(d->par, d->model, t, y, dy) != 0) {
    d->singular = 1;
    return -1;
  }
  return 0;
}

static int jac(double t, const double *y, double *J, void *ud) {
  rhs_data *d = ud;
  return model_jac(d->par, d->model, t, y, J) != 0 ? -1 : 0;
}

int sim_run(const cp_case *c, const double *tau_out, size_t n, double *y_out, cp_sim_stats *st, char *err,
            size_t errsz) {
  double t_start = cp_now();
  ode *s = NULL;
  int rc = -1;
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
  /* Adams for these lightly damped, non-stiff equations (fixed-point
   * iteration, no Jacobian); BDF with Newton and the analytic Jacobian. */
  ode_opts o;
  ode_opts_default(&o);
  int bdf = c->method == CP_METHOD_BDF;
  o.method = bdf ? ODE_BDF : ODE_ADAMS;
  o.iter = bdf ? ODE_NEWTON : ODE_FIXED_POINT;
  o.rtol = c->rtol;
  o.atol = c->atol;
  o.max_steps = c->max_steps;
  o.tname = "tau";
  if (ode_create(4, rhs, bdf ? jac : NULL, &d, &o, c->tau0, c->y0, &s, err, errsz) != 0) return -1;
  if (ode_stop_at(s, tau_out[n - 1], err, errsz) != 0) goto cleanup;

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
    /* dense output: y(tout) from CVODE's interpolant */
    int r = ode_advance(s, tout, y_out + 4 * i, &t, err, errsz);
    if (r != 0) {
      if (r == -2 && d.singular) snprintf(err, errsz, "CVode: singular mass matrix at tau=%.6g", t);
      goto cleanup;
    }
  }
  rc = 0;
  if (st) {
    ode_stats os;
    ode_stats_get(s, &os);
    st->nsteps = os.nsteps;
    st->nrhs = os.nrhs;
    st->njac = os.njac;
    st->netf = os.netf;
    st->nncf = os.nncf;
    st->hlast = os.hlast;
  }

cleanup:
  ode_destroy(s);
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
    csv_num(o.fp, tr->tau[i]); /* shortest round trip: 0.05, not 0.050000000000000003 */
    csv_nums17(o.fp, y, 4); /* %.17g's text without printf */
    if (c->physical) csv_nums17(o.fp, (double[]){tr->tau[i] / c->phys.omega1, y[0] * c->phys.l}, 2);
    fputc('\n', o.fp);
  }
  return ofile_commit(&o, err, errsz);
}
