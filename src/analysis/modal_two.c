/* modal_two.c: both modes' averaged equations (md_E2) -> steady-state branches
 * by pseudo-arclength continuation (cont.h) through folds, with the slaved
 * reduction's roots as starting points and completeness certificate
 * (docs/theory.md §8, "Both modes"). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "cont.h"
#include "log.h"
#include "modal.h"

/* x = (Re w, Im w, Re v, Im v), lam = sigma1 */
static int cb_res(void *u, const double *x, double lam, double *F) {
  double complex E[2];
  md_E2(u, 1.0 + lam, x[0] + I * x[1], x[2] + I * x[3], E, NULL);
  F[0] = creal(E[0]), F[1] = cimag(E[0]), F[2] = creal(E[1]), F[3] = cimag(E[1]);
  return isfinite(F[0] + F[1] + F[2] + F[3]) ? 0 : -1;
}

static int cb_jac(void *u, const double *x, double lam, double *J, double *F, int *fw) {
  double J4[16], Fp[4], Fm[4], h = 1e-7 * (1.0 + fabs(lam));
  double complex w = x[0] + I * x[1], v = x[2] + I * x[3];
  md_E2_jac(u, 1.0 + lam, w, v, J4);
  if (cb_res(u, x, lam + h, Fp) != 0 || cb_res(u, x, lam - h, Fm) != 0) return -1;
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) J[i * 5 + j] = J4[i * 4 + j];
    J[i * 5 + 4] = (Fp[i] - Fm[i]) / (2.0 * h); /* E2 is quadratic in p: exact up to rounding */
  }
  (void)F;
  *fw = 0;
  return 0;
}

static md_state state_at(const md_system *s, const double *x, double lam) {
  md_state st;
  memset(&st, 0, sizeof st);
  st.sigma1 = lam;
  st.w = x[0] + I * x[1];
  st.ws = x[2] + I * x[3];
  st.two_mode = 1;
  st.amp_mode = cabs(st.w);
  md_describe(s, &st);
  return st;
}

/* the slow flow's eigenvalues (w, with v following quasi-statically) */
static int cb_test(void *u, const double *x, double lam, double *wr, double *wi, double *aux) {
  md_state st = state_at(u, x, lam);
  (void)aux;
  for (int k = 0; k < 2; k++) wr[k] = st.eig_re[k], wi[k] = st.eig_im[k];
  return 0;
}

/* does a traced branch pass through the state (w, v) at sigma1?  Newton at fixed
 * sigma1 from the branch's interpolated point must land on it */
static int on_branch(const md_system *s, const cont_branch *b, double sg, double complex w, double complex v) {
  for (int i = 0; i + 1 < b->np; i++) {
    double l0 = b->lam[i], l1 = b->lam[i + 1];
    if ((sg - l0) * (sg - l1) > 0.0) continue;
    double t = l1 != l0 ? (sg - l0) / (l1 - l0) : 0.0;
    const double *x0 = b->x + (size_t)i * 4, *x1 = x0 + 4;
    double complex bw = x0[0] + t * (x1[0] - x0[0]) + I * (x0[1] + t * (x1[1] - x0[1]));
    double complex bv = x0[2] + t * (x1[2] - x0[2]) + I * (x0[3] + t * (x1[3] - x0[3]));
    if (md_polish2(s, 1.0 + sg, &bw, &bv, NULL) != 0) continue;
    if (cabs(bw - w) + cabs(bv - v) <= 1e-7 * (1e-6 + cabs(w) + cabs(v))) return 1;
  }
  return 0;
}

static int push_state(md_branch *B, const md_state *st) {
  if (buf_grow((void **)&B->pt, &B->cap, B->n + 1, sizeof *B->pt) != 0) return -1;
  B->pt[B->n++] = *st;
  return 0;
}

/* a continuation branch as an md_branch, its located events inserted as points */
static int convert(const md_system *s, const cont_branch *b, md_diagram *d) {
  if (buf_grow((void **)&d->br, &d->capb, d->nbranch + 1, sizeof *d->br) != 0) return -1;
  md_branch *B = &d->br[d->nbranch];
  memset(B, 0, sizeof *B);
  int bi = (int)d->nbranch++, e = 0;
  for (int i = 0; i < b->np; i++) {
    md_state st = state_at(s, b->x + (size_t)i * 4, b->lam[i]);
    if (push_state(B, &st) != 0) return -1;
    for (; e < b->nev && b->ev[e].index == i; e++) {
      const cont_event *ev = &b->ev[e];
      if (ev->kind != CONT_EV_FOLD && ev->kind != CONT_EV_HOPF) continue;
      md_state es = state_at(s, ev->x, ev->lam);
      es.fold = ev->kind == CONT_EV_FOLD;
      if (push_state(B, &es) != 0) return -1;
      if (buf_grow((void **)&d->ev, &d->cape, d->nevent + 1, sizeof *d->ev) != 0) return -1;
      d->ev[d->nevent++] = (md_event){ev->kind == CONT_EV_FOLD ? MD_EV_FOLD : MD_EV_HOPF, bi, (int)B->n - 1, ev->lam, es};
    }
  }
  return 0;
}

enum { MAX_BRANCHES = 24 };

int md_diagram_trace2(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err,
                      size_t errsz) {
  memset(d, 0, sizeof *d);
  d->sys = *s;
  d->sys.two_mode = 1;
  d->smin = smin;
  d->smax = smax;
  if (npts < 2 || !(smax > smin)) {
    cp_errf(err, errsz, "modal: need at least 2 points on an increasing sigma1 range");
    return -1;
  }
  cont_problem pb = {.n = 4, .res = cb_res, .jac = cb_jac, .test = cb_test, .spectrum = CONT_SPEC_EIGEN,
                     .neig = 2, .naux = 0, .user = &d->sys};
  cont_opts co;
  cont_opts_default(&co);
  /* the arclength norm: sigma1 weighted so that the window counts like the amplitudes */
  md_state S[MD_MAX_STATES];
  int n, rc = -1;
  double amax = 0.0, fs = fabs(s->par.f) * (fabs(s->modes.g[0]) + fabs(s->modes.g[1]));
  for (int k = 0; k < npts; k++) {
    if (md_states(&d->sys, 1.0 + smin + (smax - smin) * k / (npts - 1), S, &n, err, errsz) != 0) return -1;
    for (int j = 0; j < n; j++) amax = fmax(amax, cabs(S[j].w) + cabs(S[j].ws));
    if (n > d->max_count) d->max_count = n;
  }
  if (!(amax > 0.0)) amax = 1.0;
  co.lam_weight = amax / (smax - smin);
  co.lam_min = smin, co.lam_max = smax;
  co.ds_max = 2.0 * amax / (npts - 1);
  co.ds0 = 0.2 * co.ds_max;
  co.ds_min = 1e-9 * co.ds_max;
  co.max_points = 40 * npts;
  co.tol = 1e-12 * (fs > 0.0 ? fs : amax);
  co.stab_tol = 1e-12;
  co.locate_tol = 1e-12 * amax;
  co.detect_loop = 1;
  co.dir = 0;
  cont_branch *br[MAX_BRANCHES];
  int nb = 0;
  /* every state at every grid value must lie on a traced branch, else one is started from it */
  for (int k = 0; k < npts; k++) {
    double sg = smin + (smax - smin) * k / (npts - 1);
    if (md_states(&d->sys, 1.0 + sg, S, &n, err, errsz) != 0) goto done;
    for (int j = 0; j < n; j++) {
      if (!S[j].two_mode) continue;
      int found = 0;
      for (int b = 0; b < nb && !found; b++) found = on_branch(&d->sys, br[b], sg, S[j].w, S[j].ws);
      if (found) continue;
      if (nb == MAX_BRANCHES) {
        log_warn("analysis", "modal (both modes): more than %d branches, the rest left out", MAX_BRANCHES);
        k = npts;
        break;
      }
      double x0[4] = {creal(S[j].w), cimag(S[j].w), creal(S[j].ws), cimag(S[j].ws)};
      if (cont_trace(&pb, &co, x0, sg, &br[nb], err, errsz) != 0) goto done;
      nb++;
    }
  }
  for (int b = 0; b < nb; b++)
    if (convert(&d->sys, br[b], d) != 0) {
      cp_errf(err, errsz, "modal: out of memory");
      goto done;
    }
  rc = 0;
done:
  for (int b = 0; b < nb; b++) cont_branch_destroy(br[b]);
  if (rc != 0) md_diagram_free(d);
  return rc;
}

int md_trace(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err, size_t errsz) {
  return s->two_mode ? md_diagram_trace2(s, smin, smax, npts, d, err, errsz)
                     : md_diagram_trace(s, smin, smax, npts, d, err, errsz);
}
