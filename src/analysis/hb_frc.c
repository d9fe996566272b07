/* hb_frc.c: harmonic-balance orbits -> frequency-response branches by
 * continuation (the condensed problem where it is well conditioned), Newton
 * at one frequency, the convergence test for H, events re-located by shooting. */
#include "hb_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "log.h"

/* ---- continuation ------------------------------------------------------ */

/* residual / Jacobian of the full (red 0) or condensed (red 1) problem */
static int res_of(hb *h, int red, const double *x, double lam, double *F) {
  if ((red ? hb_residual_red(h, 1.0 + lam, x, F) : hb_residual(h, 1.0 + lam, x, F)) != 0) {
    cp_errf(h->err, sizeof h->err, "harmonic balance residual not finite at sigma1=%g", lam);
    return -1;
  }
  return 0;
}

static int jac_of(hb *h, int red, const double *x, double lam, double *J, double *F, int *fw) {
  if ((red ? hb_jacobian_red(h, 1.0 + lam, x, J, F) : hb_jacobian(h, 1.0 + lam, x, J, F)) != 0) {
    cp_errf(h->err, sizeof h->err, "harmonic balance Jacobian not finite at sigma1=%g", lam);
    return -1;
  }
  *fw = 1; /* d/dsigma1 = d/dp */
  return 0;
}

static int cb_res(void *user, const double *x, double lam, double *F) { return res_of(user, 0, x, lam, F); }

static int cb_jac(void *user, const double *x, double lam, double *J, double *F, int *fw) {
  return jac_of(user, 0, x, lam, J, F, fw);
}

/* multipliers and the aux layout of shooting branches of the full X, so callers read both alike */
static int test_full(hb *h, const double *X, double lam, double *wr, double *wi, double *aux) {
  shoot_orbit orb;
  if (hb_describe(h, 1.0 + lam, X, &orb, h->err, sizeof h->err) != 0) return -1;
  memcpy(wr, orb.mult_re, sizeof orb.mult_re);
  memcpy(wi, orb.mult_im, sizeof orb.mult_im);
  const double v[SHOOT_NAUX] = {[SHOOT_AUX_AMP_XI] = orb.amp_xi,     [SHOOT_AUX_AMP_TH] = orb.amp_th,
                                [SHOOT_AUX_PTP_XI] = orb.ptp_xi,     [SHOOT_AUX_PTP_TH] = orb.ptp_th,
                                [SHOOT_AUX_PHASE_XI] = orb.phase_xi, [SHOOT_AUX_PHASE_TH] = orb.phase_th,
                                [SHOOT_AUX_MEAN_TH] = orb.mean_th};
  memcpy(aux, v, sizeof v);
  return 0;
}

static int cb_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  return test_full(user, x, lam, wr, wi, aux);
}

/* the condensed problem: x = theta's coefficients */
static int cb_res_red(void *user, const double *x, double lam, double *F) { return res_of(user, 1, x, lam, F); }

static int cb_jac_red(void *user, const double *x, double lam, double *J, double *F, int *fw) {
  return jac_of(user, 1, x, lam, J, F, fw);
}

static int cb_test_red(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  hb *h = user;
  hb_expand_xi(h, 1.0 + lam, x);
  return test_full(h, h->xf, lam, wr, wi, aux);
}

void hb_problem(hb *h, cont_problem *pb) {
  *pb = (cont_problem){.n = h->n, .res = cb_res, .jac = cb_jac, .test = cb_test, .spectrum = CONT_SPEC_FLOQUET,
                       .neig = 4, .naux = SHOOT_NAUX, .user = h};
}

void hb_problem_red(hb *h, cont_problem *pb) {
  hb_problem(h, pb);
  pb->n = h->m;
  pb->res = cb_res_red;
  pb->jac = cb_jac_red;
  pb->test = cb_test_red;
}

int hb_condensable(const hb *h, double p_lo, double p_hi) {
  /* the smallest |D_k| over the window: at its ends and where 1 - k^2 p^2 = 0 */
  double w = fmin(hb_condense_margin(h, p_lo), hb_condense_margin(h, p_hi));
  for (int i = 0; i < h->nk; i++) {
    double pk = h->hk[i] > 0 ? 1.0 / h->hk[i] : -1.0;
    if (pk >= p_lo && pk <= p_hi) w = fmin(w, hb_condense_margin(h, pk));
  }
  return w >= HB_CONDENSE_MIN;
}

/* a condensed branch's states (theta coefficients) and events' states -> full X */
static int branch_expand(hb *h, cont_branch *b) {
  size_t n = (size_t)h->n;
  double *x = malloc(sizeof(double) * n * (size_t)(b->np > 0 ? b->np : 1));
  if (!x) return -1;
  for (int i = 0; i < b->np; i++) hb_expand(h, 1.0 + b->lam[i], b->x + (size_t)i * (size_t)h->m, x + (size_t)i * n);
  for (int e = 0; e < b->nev; e++) {
    double *xe = malloc(sizeof(double) * n);
    if (!xe) {
      free(x);
      return -1;
    }
    hb_expand(h, 1.0 + b->ev[e].lam, b->ev[e].x, xe);
    free(b->ev[e].x);
    b->ev[e].x = xe;
  }
  free(b->x);
  b->x = x;
  b->n = h->n;
  return 0;
}

void hb_cont_opts(const hb *h, cont_opts *co) {
  cont_opts_default(co);
  co->tol = h->o.newton_tol;
  co->stab_tol = 1e-7; /* multipliers carry the RK4 error of the monodromy */
  co->locate_tol = 1e-8;
}

/* Newton at fixed p; when it fails from X, ramp the forcing up from a tenth
 * (the response is then nearly linear) in ten steps, each starting from the
 * last.  X updated; 0 or -1 + err. */
static int newton_ramped(hb *h, const cont_problem *pb, const cont_opts *co, double p, double *X, char *err,
                         size_t errsz) {
  int it, n = pb->n; /* X: the problem's unknowns (condensed: theta's block) */
  double *Xs = malloc(sizeof(double) * (size_t)n);
  if (!Xs) {
    cp_errf(err, errsz, "hb: out of memory");
    return -1;
  }
  memcpy(Xs, X, sizeof(double) * (size_t)n);
  if (cont_newton(pb, co, X, p - 1.0, &it, err, errsz) == 0) {
    free(Xs);
    return 0;
  }
  double f = h->P.f;
  int rc = 0;
  memcpy(X, Xs, sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) X[i] *= 0.1;
  for (int k = 1; k <= 10 && rc == 0; k++) {
    h->P.f = f * k / 10.0;
    rc = cont_newton(pb, co, X, p - 1.0, &it, err, errsz);
  }
  h->P.f = f;
  free(Xs);
  return rc;
}

int hb_orbit_solve(hb *h, double p, double *X, shoot_orbit *orb, char *err, size_t errsz) {
  cont_problem pb;
  cont_opts co;
  hb_problem(h, &pb);
  hb_cont_opts(h, &co);
  co.newton_max = 30;
  if (newton_ramped(h, &pb, &co, p, X, err, errsz) != 0) return -1;
  return hb_describe(h, p, X, orb, err, errsz);
}

static int frc_push(shoot_frc *out, size_t *cap, cont_branch *b) {
  if (buf_grow((void **)&out->br, cap, (size_t)out->nbranch + 1, sizeof *out->br) != 0) return -1;
  out->br[out->nbranch++] = b;
  return 0;
}

/* hb_frc_trace; with_test 0: no multipliers or aux (a pilot for the H test) */
static int frc_trace(hb *h, const shoot_frc_opts *o, int with_test, shoot_frc *out, char *err, size_t errsz) {
  memset(out, 0, sizeof *out);
  double t0 = cp_now();
  cont_problem pb;
  cont_opts co, cn;
  /* xi eliminated (half the unknowns) unless some D_k is nearly singular in the window */
  int red = hb_condensable(h, 1.0 + o->sigma1_min, 1.0 + o->sigma1_max);
  if (red)
    hb_problem_red(h, &pb);
  else
    hb_problem(h, &pb);
  if (!with_test) pb.test = NULL, pb.neig = pb.naux = 0, pb.spectrum = CONT_SPEC_NONE;
  hb_cont_opts(h, &co);
  /* the window and steps of shoot_frc_trace, so both trace comparable branches */
  co.lam_min = o->sigma1_min, co.lam_max = o->sigma1_max;
  co.ds0 = o->ds0, co.ds_max = o->ds_max, co.max_points = o->max_points;
  co.detect_loop = 0;
  /* Jacobians only where F stops contracting and at accepted points, and the
   * second-order predictor (measured: 338 Jacobians -> 105 on the hysteresis
   * example, a third less time) */
  co.chord = 1, co.newton_max = 10, co.newton_fast = 4;
  if (o->turn > 0.0) co.turn_target = o->turn, co.ds_max = o->ds_max_turn; /* steps by the branch's curvature */
  cn = co;
  cn.newton_max = 30;
  int n = pb.n, nf = h->n, rc = -1, th0 = red ? 0 : h->m; /* theta's mean in x */
  size_t cap = 0;
  double *xlo = malloc(sizeof(double) * 2 * (size_t)nf), *xhi = xlo ? xlo + nf : NULL;
  if (!xlo) {
    cp_errf(err, errsz, "hb_frc_trace: out of memory");
    return -1;
  }
  /* the small-amplitude orbit at either end, from the linear response */
  char e_lo[256] = "", e_hi[256] = "";
  hb_linear_guess(h, 1.0 + o->sigma1_min, xlo);
  hb_linear_guess(h, 1.0 + o->sigma1_max, xhi);
  if (red) { /* theta's blocks */
    xlo += h->m;
    xhi += h->m;
  }
  int ok_lo = newton_ramped(h, &pb, &cn, 1.0 + o->sigma1_min, xlo, e_lo, sizeof e_lo) == 0;
  int ok_hi = newton_ramped(h, &pb, &cn, 1.0 + o->sigma1_max, xhi, e_hi, sizeof e_hi) == 0;
  if (!ok_lo && !ok_hi) {
    cp_errf(err, errsz, "hb_frc_trace: no orbit at either end of the range: %s; %s", e_lo, e_hi);
    goto done;
  }
  int reached = 0;
  if (ok_lo) {
    cont_branch *b = NULL;
    co.dir = 1;
    if (cont_trace(&pb, &co, xlo, o->sigma1_min, &b, err, errsz) != 0 || frc_push(out, &cap, b) != 0) {
      if (b) cp_errf(err, errsz, "hb_frc_trace: out of memory");
      else if (h->err[0]) cp_errf(err, errsz, "hb_frc_trace: %s", h->err);
      cont_branch_destroy(b);
      goto done;
    }
    /* the same small-amplitude orbit at the upper end (th mean modulo 2 pi)? */
    const double *xe = b->x + (size_t)(b->np - 1) * (size_t)n;
    double d = 0.0, sc = 0.0;
    for (int i = 0; i < n; i++) {
      double di = (h->has0 && i == th0) ? remainder(xe[i] - xhi[i], TWO_PI) : xe[i] - xhi[i];
      d = fmax(d, fabs(di));
      sc = fmax(sc, fabs(xhi[i]));
    }
    reached = fabs(b->lam[b->np - 1] - o->sigma1_max) < 1e-9 && (!ok_hi || d <= 1e-5 * (1.0 + sc));
    if (!reached && b->stop[0] == CONT_STOP_FAIL)
      log_warn("analysis", "harmonic balance FRC: branch from sigma1=%g stopped at %g (%s)", o->sigma1_min,
               b->lam[b->np - 1], h->err);
  }
  if (!reached && ok_hi) {
    cont_branch *b2 = NULL;
    co.dir = -1;
    if (cont_trace(&pb, &co, xhi, o->sigma1_max, &b2, err, errsz) != 0 || frc_push(out, &cap, b2) != 0) {
      cont_branch_destroy(b2);
      goto done;
    }
  }
  for (int i = 0; i < out->nbranch; i++) {
    out->nperiods += out->br[i]->ntest;
    if (red && branch_expand(h, out->br[i]) != 0) {
      cp_errf(err, errsz, "hb_frc_trace: out of memory");
      goto done;
    }
  }
  rc = 0;
done:
  if (rc != 0) shoot_frc_free(out);
  out->seconds = cp_now() - t0;
  free(red ? xlo - h->m : xlo);
  return rc;
}

int hb_frc_trace(hb *h, const shoot_frc_opts *o, shoot_frc *out, char *err, size_t errsz) {
  return frc_trace(h, o, 1, out, err, errsz);
}

/* ---- convergence in H -------------------------------------------------- */

/* Newton at fixed p from X (full layout, updated), on the condensed problem
 * where it is well conditioned.  0 or -1 */
static int newton_at(hb *h, double p, double *X) {
  int red = hb_condense_margin(h, p) >= HB_CONDENSE_MIN, it;
  cont_problem pb;
  cont_opts co;
  if (red)
    hb_problem_red(h, &pb);
  else
    hb_problem(h, &pb);
  hb_cont_opts(h, &co);
  co.newton_max = 30;
  char e[256];
  double *x = red ? X + h->m : X;
  if (cont_newton(&pb, &co, x, p - 1.0, &it, e, sizeof e) != 0) return -1;
  if (red) hb_expand(h, p, x, X);
  return 0;
}

/* first-harmonic amplitudes of X */
static void amps_of(const hb *h, const double *X, double amp[2]) {
  for (int v = 0; v < 2; v++) {
    double a, b;
    hb_coef(h, X, v, 1, &a, &b);
    amp[v] = hypot(a, b);
  }
}

/* a probe orbit: p, its latest solution X (at workspace H), and the amplitudes per H */
enum { NPROBE = 9, HB_HCAP = 255 };
typedef struct {
  double p;
  int H;            /* harmonics of X */
  double *X;        /* hb_size of a workspace at H (grown as needed) */
  size_t cap;
} probe;

/* the probe re-solved with the workspace h (its H): amplitudes into amp, X kept */
static int probe_at(probe *pr, hb *from, hb *h, double amp[2]) {
  double *Xn = malloc(sizeof(double) * (size_t)hb_size(h));
  if (!Xn) return -1;
  hb_resize(from, pr->X, h, Xn);
  if (newton_at(h, pr->p, Xn) != 0) {
    free(Xn);
    return -1;
  }
  amps_of(h, Xn, amp);
  free(pr->X);
  pr->X = Xn;
  pr->H = hb_harmonics(h);
  return 0;
}

/* a workspace per H, created on first use */
typedef struct {
  const cp_params *P;
  cp_model model;
  hb_opts o;
  hb *w[HB_HCAP / 2 + 1];
} hb_ladder;

static hb *ladder_at(hb_ladder *L, int H) {
  int i = H / 2;
  if (H < 1 || H > HB_HCAP) return NULL;
  if (!L->w[i]) {
    hb_opts o = L->o;
    o.H = H;
    char e[256];
    if (hb_create(L->P, L->model, &o, &L->w[i], e, sizeof e) != 0) return NULL;
  }
  return L->w[i];
}

/* |amp(H) - amp(H + 4)| at one probe, the probe left at H + 4; INFINITY when a Newton fails */
static double probe_diff(hb_ladder *L, probe *pr, int H, double *tail) {
  hb *a = ladder_at(L, H), *b = ladder_at(L, H + 4), *from = ladder_at(L, pr->H);
  double x[2], y[2];
  if (!a || !b || !from || probe_at(pr, from, a, x) != 0) return INFINITY;
  if (tail) {
    double c1 = fmax(x[0], x[1]), cH = 0.0;
    for (int v = 0; v < 2; v++) {
      double ca, cb;
      hb_coef(a, pr->X, v, hb_harmonics(a), &ca, &cb);
      cH = fmax(cH, hypot(ca, cb));
    }
    *tail = c1 > 0.0 ? cH / c1 : 0.0;
  }
  if (probe_at(pr, a, b, y) != 0) return INFINITY;
  return fmax(fabs(x[0] - y[0]), fabs(x[1] - y[1]));
}

int hb_choose_H(const cp_params *P, cp_model model, const hb_opts *base, const shoot_frc_opts *o, int Hmin,
                int Hmax, double tol, hb_hchoice *res, char *err, size_t errsz) {
  memset(res, 0, sizeof *res);
  if (Hmin < 1 || Hmax < Hmin + 4 || Hmax > HB_HCAP) {
    cp_errf(err, errsz, "hb_choose_H: need 1 <= Hmin, Hmin + 4 <= Hmax <= %d (got %d, %d)", HB_HCAP, Hmin, Hmax);
    return -1;
  }
  hb_ladder L = {.P = P, .model = model};
  if (base)
    L.o = *base;
  else
    hb_opts_default(&L.o);
  int step = L.o.symmetric ? 2 : 1, H0 = L.o.symmetric ? (Hmin | 1) : Hmin, rc = -1;
  probe pr[NPROBE] = {{0}};
  int np = 0;
  /* a pilot response without multipliers at a modest H (more where it fails):
   * its orbits are the probes, spread along it, the largest theta amplitude first */
  shoot_frc fr = {0};
  hb *hp = NULL;
  /* the pilot only has to reach every swing: twice the steps (and turning) of o */
  shoot_frc_opts po = *o;
  po.ds0 *= 2.0, po.ds_max *= 2.0, po.ds_max_turn *= 2.0, po.turn *= 2.0;
  for (int Hp = H0 > 7 ? H0 : (L.o.symmetric ? 7 : 6); Hp <= Hmax; Hp += 4 * step) {
    hp = ladder_at(&L, Hp);
    if (!hp) {
      cp_errf(err, errsz, "hb_choose_H: no workspace for H = %d", Hp);
      goto done;
    }
    if (frc_trace(hp, &po, 0, &fr, err, errsz) == 0) break;
    hp = NULL;
  }
  if (!hp) goto done;
  int total = 0;
  for (int b = 0; b < fr.nbranch; b++) total += fr.br[b]->np;
  double best = -1.0;
  const double *pick[NPROBE];
  double plam[NPROBE];
  for (int b = 0, g = 0; b < fr.nbranch; b++) {
    const cont_branch *br = fr.br[b];
    for (int i = 0; i < br->np; i++, g++) {
      const double *X = br->x + (size_t)i * (size_t)br->n;
      double a[2];
      amps_of(hp, X, a);
      if (a[1] > best) best = a[1], pick[0] = X, plam[0] = br->lam[i];
      if (np < NPROBE - 1 && total > 1 && g == (np * (total - 1)) / (NPROBE - 2))
        pick[np + 1] = X, plam[np + 1] = br->lam[i], np++;
    }
  }
  np = total > 0 ? np + 1 : 0;
  for (int k = 0; k < np; k++) {
    pr[k].p = 1.0 + plam[k];
    pr[k].H = hb_harmonics(hp);
    pr[k].X = malloc(sizeof(double) * (size_t)hb_size(hp));
    if (!pr[k].X) {
      cp_errf(err, errsz, "hb_choose_H: out of memory");
      goto done;
    }
    memcpy(pr[k].X, pick[k], sizeof(double) * (size_t)hb_size(hp));
  }
  res->nprobe = np;
  res->amp_max = best;
  res->H = L.o.symmetric ? ((Hmax - 4) | 1) : Hmax - 4;
  if (res->H + 4 > Hmax) res->H -= 2;
  res->err = INFINITY;
  /* the smallest H whose amplitudes match those at H + 4: first at the largest
   * swing (probe 0, the hardest), then at every probe */
  double a0[HB_HCAP + 1][2];
  int have0[HB_HCAP + 1] = {0};
  for (int H = H0; H + 4 <= Hmax; H += step) {
    /* probe 0's amplitudes per H, each solved once (from its latest solution) */
    double e0 = 0.0;
    for (int q = 0; q <= 4 && np > 0; q += 4) {
      hb *a = ladder_at(&L, H + q), *from = ladder_at(&L, pr[0].H);
      if (!have0[H + q]) have0[H + q] = a && from && probe_at(&pr[0], from, a, a0[H + q]) == 0 ? 1 : -1;
    }
    if (np > 0) e0 = have0[H] == 1 && have0[H + 4] == 1 ? fmax(fabs(a0[H][0] - a0[H + 4][0]), fabs(a0[H][1] - a0[H + 4][1])) : INFINITY;
    if (!(e0 <= tol)) continue;
    double e = e0, tail = 0.0;
    if (np > 0) { /* probe 0 is at H + 4: its harmonic H */
      hb *w = ladder_at(&L, pr[0].H);
      double c1 = 0.0, cH = 0.0, ca, cb;
      for (int v = 0; w && v < 2; v++) {
        hb_coef(w, pr[0].X, v, 1, &ca, &cb);
        c1 = fmax(c1, hypot(ca, cb));
        hb_coef(w, pr[0].X, v, H, &ca, &cb);
        cH = fmax(cH, hypot(ca, cb));
      }
      tail = c1 > 0.0 ? cH / c1 : 0.0;
    }
    /* a probe whose Newton fails (one near a fold, where the pilot's orbit is
     * too far from this H's) is left out; probe 0 always counts */
    int used = np > 0;
    for (int k = 1; k < np && e <= tol; k++) {
      double t = 0.0, ek = probe_diff(&L, &pr[k], H, &t);
      if (isinf(ek)) continue;
      e = fmax(e, ek);
      tail = fmax(tail, t);
      used++;
    }
    res->nprobe = used;
    if (e <= tol) {
      res->H = H;
      res->err = e;
      res->tail = tail;
      break;
    }
  }
  rc = 0;
done:
  for (int k = 0; k < NPROBE; k++) free(pr[k].X);
  shoot_frc_free(&fr);
  for (size_t i = 0; i < sizeof L.w / sizeof L.w[0]; i++) hb_destroy(L.w[i]);
  return rc;
}

/* ---- cross-check by shooting ------------------------------------------- */

double hb_event_shoot(shooter *s, hb *h, const cont_branch *br, const cont_event *ev) {
  int i0 = ev->index; /* the branch point just before the event */
  shoot_orbit o;
  char err[256];
  if (hb_describe(h, 1.0 + br->lam[i0], br->x + (size_t)i0 * (size_t)br->n, &o, err, sizeof err) != 0) return NAN;
  double y[4];
  memcpy(y, o.y0, sizeof y);
  shoot_orbit so;
  if (shoot_orbit_solve(s, 1.0 + br->lam[i0], y, &so, err, sizeof err) != 0) return NAN;
  cont_problem pb;
  cont_opts co;
  shoot_problem(s, &pb);
  cont_opts_default(&co);
  co.tol = 1e-9;
  co.stab_tol = 1e-7;
  co.locate_tol = 1e-8;
  co.ds0 = 2e-3;
  co.ds_max = 1e-2;
  co.max_points = 40; /* the event lies within one step of the branch (<= its ds_max) */
  co.detect_loop = 0;
  /* along the branch's own direction at i0 */
  co.dir = br->tlam[i0] >= 0.0 ? 1 : -1;
  cont_branch *b = NULL;
  double lam = NAN;
  if (cont_trace(&pb, &co, y, br->lam[i0], &b, err, sizeof err) == 0) {
    for (int e = 0; e < b->nev; e++)
      if (b->ev[e].kind == ev->kind && isnan(lam)) lam = b->ev[e].lam;
  }
  cont_branch_destroy(b);
  return lam;
}
