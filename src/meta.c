/* meta.c: a case and its solver statistics -> meta.json. */
#include "meta.h"

#include <math.h>
#include <stdio.h>

#include "fs.h"
#include "version.h"

void json_string(FILE *fp, const char *s) {
  fputc('"', fp);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(fp, "\\%c", *p);
    else if (*p < 0x20)
      fprintf(fp, "\\u%04x", *p);
    else
      fputc(*p, fp);
  }
  fputc('"', fp);
}

void json_number(FILE *fp, double v) {
  if (isfinite(v))
    fprintf(fp, "%.17g", v);
  else
    fputs("null", fp);
}

static void kv(FILE *fp, const char *k, double v, int last) {
  fprintf(fp, "    \"%s\": ", k);
  json_number(fp, v);
  fputs(last ? "\n" : ",\n", fp);
}

int meta_energy_drift(const cp_case *c, const cp_traj *tr, double *e0, double *max_rel, double *final_rel,
                      const char **why) {
  *e0 = *max_rel = *final_rel = NAN;
  if (!tr || tr->n == 0) return *why = "no trajectory", 0;
  /* the small-angle model keeps a cubic term without its potential
   * (docs/theory.md §1): its energy changes even without damping and forcing */
  if (c->model != CP_MODEL_FULL) return *why = "the small-angle model (8)-(9) does not conserve energy", 0;
  if (c->par.c1 != 0.0 || c->par.c2 != 0.0 || c->par.f != 0.0) return *why = "damped or forced: E is not conserved", 0;
  double E0 = model_energy(&c->par, c->model, tr->y);
  *e0 = E0;
  if (!(E0 > 0.0)) return *why = "at rest: E0 = 0", 0;
  double worst = 0.0, d = 0.0;
  for (size_t i = 0; i < tr->n; i++) {
    d = fabs(model_energy(&c->par, c->model, tr->y + 4 * i) - E0) / E0;
    worst = fmax(worst, d);
  }
  *max_rel = worst;
  *final_rel = d;
  *why = "";
  return 1;
}

int meta_write(const cp_case *c, const cp_sim_stats *st, const cp_traj *tr, const char *path, char *err, size_t errsz) {
  cp_ofile o;
  if (ofile_open(&o, path, err, errsz) != 0) return -1;
  FILE *fp = o.fp;
  cp_scalings s;
  case_scalings(c, &s);
  static const char *given[] = {"physical", "paper", "dimensionless"};
  fputs("{\n  \"cartpend_version\": ", fp);
  json_string(fp, CP_VERSION);
  fputs(",\n  \"git_commit\": ", fp);
  json_string(fp, CP_GIT_COMMIT);
  fputs(",\n  \"case\": ", fp);
  json_string(fp, c->name);
  fputs(",\n  \"group\": ", fp);
  json_string(fp, c->group);
  fputs(",\n  \"source\": ", fp);
  json_string(fp, c->source);
  fputs(",\n  \"model\": ", fp);
  json_string(fp, c->model == CP_MODEL_FULL ? "full" : "small-angle");
  fputs(",\n  \"given_as\": ", fp);
  json_string(fp, given[c->given]);
  fputs(",\n  \"dimensionless\": {\n", fp);
  kv(fp, "mu", c->par.mu, 0);
  kv(fp, "alpha", c->par.alpha, 0);
  kv(fp, "K", c->par.K, 0);
  kv(fp, "c1", c->par.c1, 0);
  kv(fp, "c2", c->par.c2, 0);
  kv(fp, "f", c->par.f, 0);
  kv(fp, "p", c->par.p, 0);
  kv(fp, "mu_alpha", c->par.mu * c->par.alpha, 1);
  fputs("  },\n", fp);
  if (c->physical) {
    const cp_physical *P = &c->phys;
    fputs("  \"physical_SI\": {\n", fp);
    kv(fp, "M_kg", P->M, 0);
    kv(fp, "m_kg", P->m, 0);
    kv(fp, "l_m", P->l, 0);
    kv(fp, "k_N_per_m", P->k, 0);
    kv(fp, "b1_N_s_per_m", P->b1, 0);
    kv(fp, "b2_N_m_s", P->b2, 0);
    kv(fp, "F_N", P->F, 0);
    kv(fp, "Omega_rad_per_s", P->Omega, 0);
    kv(fp, "g_m_per_s2", P->g, 0);
    kv(fp, "J_kg", P->J, 0);
    kv(fp, "I_kg_m2", P->Ilink, 0);
    kv(fp, "omega1_rad_per_s", P->omega1, 0);
    kv(fp, "omega2_rad_per_s", P->omega2, 1);
    fputs("  },\n", fp);
  }
  fputs("  \"scalings\": {\n", fp);
  kv(fp, "eps", s.eps, 0);
  kv(fp, "c1_hat", s.c1h, 0);
  kv(fp, "c2_hat", s.c2h, 0);
  kv(fp, "mu_hat", s.muh, 0);
  kv(fp, "f_hat", s.fh, 0);
  kv(fp, "coupling_mu_alpha", s.coupling, 0);
  kv(fp, "sigma2", c->analysis.sigma2, 0);
  kv(fp, "sigma2_mismatch_1_minus_K_minus_sigma2", s.sigma2_mismatch, 0);
  kv(fp, "linear_freq_1", s.w_lin[0], 0);
  kv(fp, "linear_freq_2", s.w_lin[1], 1);
  fputs("  },\n", fp);
  fputs("  \"initial\": [", fp);
  for (int i = 0; i < 4; i++) {
    json_number(fp, c->y0[i]);
    fputs(i < 3 ? ", " : "],\n", fp);
  }
  fprintf(fp, "  \"solver\": {\n    \"integrator\": \"SUNDIALS CVODES %s\",\n",
          c->method == CP_METHOD_BDF ? "BDF + Newton (dense, analytic Jacobian)" : "Adams-Moulton + fixed point");
  kv(fp, "rtol", c->rtol, 0);
  kv(fp, "atol", c->atol, 0);
  kv(fp, "tau_start", c->tau0, 0);
  kv(fp, "tau_end", c->tau1, 0);
  kv(fp, "dtau", c->dtau, 0);
  kv(fp, "steps", st ? (double)st->nsteps : NAN, 0);
  kv(fp, "rhs_evals", st ? (double)st->nrhs : NAN, 0);
  kv(fp, "rhs_evals_per_unit_tau", st ? (double)st->nrhs / (c->tau1 - c->tau0) : NAN, 0);
  kv(fp, "error_test_failures", st ? (double)st->netf : NAN, 0);
  kv(fp, "seconds", st ? st->seconds : NAN, 1);
  /* unforced, undamped: E of (6)-(7) is conserved, its drift measures the integration */
  double e0, dmax, dend;
  const char *why = "";
  int cons = meta_energy_drift(c, tr, &e0, &dmax, &dend, &why);
  fprintf(fp, "  },\n  \"energy\": {\n    \"conserved\": %s,\n", cons ? "true" : "false");
  if (cons) {
    fputs("    \"unit\": \"J l^2 omega1^2\",\n", fp);
    kv(fp, "E0", e0, 0);
    kv(fp, "max_rel_drift", dmax, 0);
    kv(fp, "final_rel_drift", dend, 1);
  } else {
    fputs("    \"why\": ", fp);
    json_string(fp, why);
    fputc('\n', fp);
  }
  fputs("  },\n  \"warnings\": [", fp);
  for (int i = 0; i < c->nwarn; i++) {
    json_string(fp, c->warn[i]);
    if (i + 1 < c->nwarn) fputs(", ", fp);
  }
  fputs("]\n}\n", fp);
  return ofile_commit(&o, err, errsz);
}
