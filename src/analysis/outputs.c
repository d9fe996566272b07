/* outputs.c: the analysis stage's files a user builds on beyond each
 * method's own: exact periodic orbits at chosen sigma1 (exact_at.csv,
 * exact_at_orbits.csv) and every method's bifurcation events in one file
 * (events.csv).  Numbers at full precision (csv.h).  docs/theory.md §11. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "buf.h"
#include "csv.h"
#include "hb.h"
#include "log.h"

FILE *analysis_csv_open(analysis_file *f, const char *dir, const char *name, const char *header, char *err,
                        size_t errsz, const char *fmt, ...) {
  if (analysis_file_open(f, dir, name, err, errsz) != 0) return NULL;
  va_list ap;
  va_start(ap, fmt);
  fputs("# ", f->fp);
  vfprintf(f->fp, fmt, ap);
  va_end(ap);
  fprintf(f->fp, "\n%s\n", header);
  return f->fp;
}

/* ------------------------------------------------------------ exact_at */

/* One orbit found at a requested sigma1. */
typedef struct {
  shoot_orbit o;
  double resid;      /* |y(T) - y0|_inf of the converged orbit */
  const char *from;  /* "branch N" of the exact response, or "linear guess" */
  int branch;        /* 1-based; 0: Newton from the linear response */
} at_orbit;

/* Newton at p from guess y (in place) -> orbit; 0, or -1 when it does not converge */
static int solve_at(shooter *s, double p, double y[4], at_orbit *out) {
  char e2[256] = "";
  if (shoot_orbit_solve(s, p, y, &out->o, e2, sizeof e2) != 0) return -1;
  double yT[4];
  if (shoot_flow(s, p, out->o.y0, yT, NULL, NULL, NULL, e2, sizeof e2) != 0) return -1;
  out->resid = 0.0;
  for (int i = 0; i < 4; i++) out->resid = fmax(out->resid, fabs(yT[i] - out->o.y0[i]));
  return 0;
}

/* same orbit: initial states within 1e-6 (relative to the state's size) */
static int same_orbit(const shoot_orbit *a, const shoot_orbit *b) {
  double d = 0.0, n = 0.0;
  for (int i = 0; i < 4; i++) d = fmax(d, fabs(a->y0[i] - b->y0[i])), n = fmax(n, fabs(a->y0[i]));
  return d <= 1e-6 * (1.0 + n);
}

/* every orbit at sigma1: where a branch of fr crosses it, Newton from the
 * interpolated state; without fr (or no crossing) from the linear response */
static int orbits_at(shooter *s, const cp_case *c, const shoot_frc *fr, double sigma1, at_orbit **out, int *n,
                     size_t *cap) {
  double p = 1.0 + sigma1;
  *n = 0;
  for (int i = 0; fr && i < fr->nbranch; i++) {
    const cont_branch *b = fr->br[i];
    for (int j = 0; j + 1 < b->np; j++) {
      double l0 = b->lam[j], l1 = b->lam[j + 1];
      /* a crossing between points j and j+1 (the next segment's start counts once) */
      if (!((l0 <= sigma1 && sigma1 < l1) || (l1 < sigma1 && sigma1 <= l0) ||
            (j + 2 == b->np && sigma1 == l1)))
        continue;
      double t = l1 != l0 ? (sigma1 - l0) / (l1 - l0) : 0.0, y[4];
      for (int k = 0; k < 4; k++) y[k] = b->x[j * 4 + k] + t * (b->x[(j + 1) * 4 + k] - b->x[j * 4 + k]);
      at_orbit o = {.branch = i + 1};
      if (solve_at(s, p, y, &o) != 0) continue;
      int dup = 0;
      for (int k = 0; k < *n; k++) dup |= same_orbit(&(*out)[k].o, &o.o);
      if (dup) continue;
      if (buf_grow((void **)out, cap, (size_t)*n + 1, sizeof **out) != 0) return -1;
      (*out)[(*n)++] = o;
    }
  }
  if (*n == 0) {
    double y[4];
    shoot_linear_guess(&c->par, p, y);
    at_orbit o = {.branch = 0};
    if (solve_at(s, p, y, &o) == 0) {
      if (buf_grow((void **)out, cap, 1, sizeof **out) != 0) return -1;
      (*out)[(*n)++] = o;
    }
  }
  return 0;
}

static int write_orbit_samples(analysis_file *f, shooter *s, const cp_case *c, double sigma1, int k,
                               const at_orbit *o, double *samp, char *err, size_t errsz) {
  double p = 1.0 + sigma1, yT[4], T = 2.0 * M_PI / p;
  int ns = c->analysis.shoot_samples;
  if (shoot_flow(s, p, o->o.y0, yT, NULL, NULL, samp, err, errsz) != 0) return -1;
  for (int j = 0; j <= ns; j++) {
    fprintf(f->fp, "%d", k);
    /* the last row closes the period: the end state of the integration */
    csv_nums(f->fp, (double[]){sigma1, T * j / ns}, 2);
    csv_nums(f->fp, j < ns ? samp + 4 * j : yT, 4);
    fputc('\n', f->fp);
  }
  return 0;
}

int analysis_exact_at_write(analysis_ctx *x, shooter *s, const shoot_frc *fr, char *err, size_t errsz) {
  const cp_case *c = x->c;
  const cp_analysis_opts *a = &c->analysis;
  x->res->out[ANALYSIS_EXACT_AT].done = 1;
  if (!x->outdir) return 0;
  analysis_file f, g;
  int rc = -1, have_g = 0, n = 0, k = 0;
  at_orbit *orb = NULL;
  size_t cap = 0;
  double *samp = NULL;
  if (a->exact_at_orbits) {
    if (!(samp = malloc(sizeof(double) * 4 * (size_t)a->shoot_samples))) {
      cp_errf(err, errsz, "analysis: exact_at: out of memory");
      return -1;
    }
    if (!analysis_csv_open(&g, x->outdir, "exact_at_orbits.csv", "orbit,sigma1,tau,xi,xi_dot,theta,theta_dot", err,
                           errsz, "the orbits of exact_at.csv (by its column orbit) over one period from forcing phase "
                           "0, %d samples and the end state; %s equations", a->shoot_samples, analysis_model_name(c))) {
      free(samp);
      return -1;
    }
    have_g = 1;
  }
  if (!analysis_csv_open(
          &f, x->outdir, "exact_at.csv",
          "orbit,sigma1,found_by,period_tau,xi0,xi_dot0,theta0,theta_dot0,amp_xi,amp_theta,phase_xi,phase_theta,ptp_xi,"
          "ptp_theta,mean_theta,stable,max_abs_multiplier,mult1_re,mult1_im,mult2_re,mult2_im,mult3_re,mult3_im,"
          "mult4_re,mult4_im,residual",
          err, errsz,
          "exact periodic orbits of the %s equations at the sigma1 of analysis.exact_at, by shooting (CVODE rtol %g, "
          "atol %g; Newton to %g; %d samples per period)%s; found_by: the exact response's branch whose crossing "
          "started Newton, or the linear response; xi0..theta_dot0: state at forcing phase 0; residual: |y(period) - "
          "y0| (max norm); amplitudes: first harmonic, x ~ amp cos(p tau - phase)",
          analysis_model_name(c), a->shoot_rtol, a->shoot_atol, a->shoot_tol, a->shoot_samples,
          fr ? "; every orbit on the exact response's branches there" : "; one orbit each (analysis.exact off)")) {
    if (have_g) ofile_abort(&g.o);
    free(samp);
    return -1;
  }
  for (int q = 0; q < a->n_exact_at; q++) {
    double sg = a->exact_at[q];
    if (orbits_at(s, c, fr, sg, &orb, &n, &cap) != 0) goto nomem;
    if (n == 0) analysis_warn(x->res, "exact_at: no periodic orbit found at sigma1 = %g", sg);
    for (int i = 0; i < n; i++) {
      const shoot_orbit *o = &orb[i].o;
      double mm = 0.0, m[8];
      for (int j = 0; j < 4; j++) mm = fmax(mm, hypot(o->mult_re[j], o->mult_im[j])), m[2 * j] = o->mult_re[j],
                                  m[2 * j + 1] = o->mult_im[j];
      fprintf(f.fp, "%d", ++k);
      csv_nums(f.fp, &sg, 1);
      if (orb[i].branch) fprintf(f.fp, ",branch %d", orb[i].branch);
      else fputs(",linear guess", f.fp);
      csv_nums(f.fp, (double[]){2.0 * M_PI / (1.0 + sg), o->y0[0], o->y0[1], o->y0[2], o->y0[3], o->amp_xi, o->amp_th,
                                o->phase_xi, o->phase_th, o->ptp_xi, o->ptp_th, o->mean_th}, 12);
      fprintf(f.fp, ",%d", o->stable);
      csv_nums(f.fp, &mm, 1);
      csv_nums(f.fp, m, 8);
      csv_nums(f.fp, &orb[i].resid, 1);
      fputc('\n', f.fp);
      if (have_g && write_orbit_samples(&g, s, c, sg, k, &orb[i], samp, err, errsz) != 0) goto fail;
    }
  }
  if (have_g && analysis_file_commit(&g, err, errsz) != 0) {
    have_g = 0;
    goto fail;
  }
  have_g = 0;
  rc = analysis_file_commit(&f, err, errsz);
  goto done;
nomem:
  cp_errf(err, errsz, "analysis: exact_at: out of memory");
fail:
  if (have_g) ofile_abort(&g.o);
  ofile_abort(&f.o);
done:
  free(orb);
  free(samp);
  return rc;
}

/* exact_at without the exact response (analysis.exact off, or it failed):
 * Newton from the linear response at each sigma1 */
int analysis_run_exact_at(analysis_ctx *x, char *err, size_t errsz) {
  if (x->res->out[ANALYSIS_EXACT_AT].done) return 0; /* written by the exact row from its branches */
  shoot_opts so;
  analysis_shoot_opts(x->c, &so);
  shooter *s = NULL;
  char e2[256] = "";
  if (shoot_create(&x->c->par, x->c->model, &so, &s, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "exact_at skipped: %s", e2);
    return 0;
  }
  int rc = analysis_exact_at_write(x, s, NULL, err, errsz);
  shoot_destroy(s);
  return rc;
}

/* ------------------------------------------------------------ events.csv */

int analysis_events_describe(analysis_out *m, const shoot_frc *fr,
                             int (*describe)(void *, double p, const double *x, shoot_orbit *orb), void *user) {
  if (m->nevent == 0) return 0;
  free(m->evorb);
  if (!(m->evorb = calloc((size_t)m->nevent, sizeof *m->evorb))) return -1;
  int k = 0;
  /* analysis_out_from_orbits keeps the branches' event order */
  for (int i = 0; i < fr->nbranch; i++)
    for (int e = 0; e < fr->br[i]->nev && k < m->nevent; e++, k++) {
      const cont_event *ev = &fr->br[i]->ev[e];
      shoot_orbit orb;
      if (describe(user, 1.0 + ev->lam, ev->x, &orb) != 0) continue;
      analysis_event_orbit *v = &m->evorb[k];
      m->ev[k].a = orb.amp_xi;
      m->ev[k].b = orb.amp_th;
      v->ok = 1;
      memcpy(v->y0, orb.y0, sizeof v->y0);
      memcpy(v->mult_re, orb.mult_re, sizeof v->mult_re);
      memcpy(v->mult_im, orb.mult_im, sizeof v->mult_im);
    }
  return 0;
}

/* harmonic balance's orbit at an event: its monodromy along the Fourier-series orbit (hb.h) */
static int hb_event_orbit(void *user, double p, const double *x, shoot_orbit *orb) {
  char e2[256];
  return hb_describe(user, p, x, orb, e2, sizeof e2);
}

int analysis_hb_events_describe(analysis_out *m, const shoot_frc *fr, hb *h) {
  return analysis_events_describe(m, fr, hb_event_orbit, h);
}

static void event_row(FILE *fp, const char *source, const analysis_event *v, const analysis_event_orbit *eo,
                      const char *qname, double q) {
  fprintf(fp, "%s,%s,%d", source, v->kind, v->branch + 1);
  csv_nums(fp, (double[]){v->sigma1, v->a, v->b}, 3);
  fprintf(fp, ",%s", qname);
  csv_nums(fp, &q, 1);
  int ok = eo && eo->ok;
  double m[8], y[4], crit = NAN, ang = NAN;
  for (int i = 0; i < 4; i++) {
    m[2 * i] = ok ? eo->mult_re[i] : NAN;
    m[2 * i + 1] = ok ? eo->mult_im[i] : NAN;
    y[i] = ok ? eo->y0[i] : NAN;
  }
  /* the critical multiplier: the one nearest the unit circle (+1 at a fold,
   * a complex pair at Neimark-Sacker) */
  for (int i = 0; ok && i < 4; i++) {
    double r = hypot(eo->mult_re[i], eo->mult_im[i]);
    if (!(fabs(r - 1.0) >= fabs(crit - 1.0))) crit = r, ang = fabs(atan2(eo->mult_im[i], eo->mult_re[i]));
  }
  csv_nums(fp, y, 4);
  csv_nums(fp, m, 8);
  csv_nums(fp, (double[]){crit, ang}, 2);
  fputc('\n', fp);
}

int analysis_run_events(analysis_ctx *x, char *err, size_t errsz) {
  const analysis_result *r = x->res;
  x->res->out[ANALYSIS_EVENTS].done = 1;
  if (!x->outdir) return 0;
  analysis_file f;
  FILE *fp = analysis_csv_open(
      &f, x->outdir, "events.csv",
      "source,kind,branch,sigma1,amp_xi,amp_theta,q_name,q,xi0,xi_dot0,theta0,theta_dot0,mult1_re,mult1_im,mult2_re,"
      "mult2_im,mult3_re,mult3_im,mult4_re,mult4_im,crit_abs,crit_angle",
      err, errsz,
      "bifurcation events of every method that ran (source: the analysis registry's key; exact and hb: periodic "
      "orbits of the %s equations, the others: steady states of their slow flows), and the cusps of the "
      "two-parameter fold curves (source fold2p; q: the second parameter); amp_xi, amp_theta: the state's amplitudes "
      "there; exact and hb rows: the orbit at the located event (exact: one shooting period with the variational "
      "equations from the located state; hb: the monodromy along the Fourier-series orbit), its state at forcing phase "
      "0 and Floquet multipliers, crit_abs and crit_angle the modulus and argument of the multiplier nearest the unit "
      "circle (a fold: 1 and 0; Neimark-Sacker: 1 and the modulation angle); nan where a method does not record them",
      analysis_model_name(x->c));
  if (!fp) return -1;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++) {
    const analysis_out *o = &r->out[m];
    if (!o->done) continue;
    for (int e = 0; e < o->nevent; e++)
      event_row(fp, analysis_methods[m].key, &o->ev[e], o->evorb ? &o->evorb[e] : NULL, "", NAN);
  }
  const f2p_result *c2 = &r->fold2p;
  for (int u = 0; u < c2->ncusp; u++) {
    const f2p_cusp *cu = &c2->cusp[u];
    analysis_event v = {"cusp", cu->curve, cu->sigma1, cu->amp_xi, cu->amp_th, ANALYSIS_UNKNOWN, ANALYSIS_UNKNOWN};
    event_row(fp, "fold2p", &v, NULL, f2p_param_name(c2->param), cu->q);
  }
  return analysis_file_commit(&f, err, errsz);
}
