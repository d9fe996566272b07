/* bench_hb.c: harmonic balance against shooting on one case, same run.
 *
 * For the case file (default cases/examples/hysteresis.yaml, first case):
 * the H chosen by the convergence test, the frequency response over the
 * case's sigma1 window by shooting (shoot_frc_trace) and by harmonic balance
 * (hb_frc_trace) with the same arclength steps, each the best of `reps` runs,
 * the speed-up, the events of both, and the largest amplitude difference
 * (every harmonic-balance point re-solved by shooting at its sigma1).
 * Two ratios: the traced curve alone, and the curve plus the convergence test
 * that chose its H (done once per curve).
 * Times are CPU seconds of the calling thread (the machine is shared: wall time would
 * count other jobs), wall time printed beside.
 * Usage: bench_hb [case.yaml] [reps] [H tolerance, default HB_H_TOL] */
#define _POSIX_C_SOURCE 200809L /* clock_gettime(CLOCK_THREAD_CPUTIME_ID) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "case.h"
#include "hb.h"
#include "log.h"
#include "shoot.h"

static void events(const char *what, const shoot_frc *fr) {
  for (int b = 0; b < fr->nbranch; b++)
    for (int e = 0; e < fr->br[b]->nev; e++)
      printf("  %-8s %-15s sigma1 = %.10f\n", what, cont_event_name(fr->br[b]->ev[e].kind), fr->br[b]->ev[e].lam);
}

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int points(const shoot_frc *fr) {
  int n = 0;
  for (int b = 0; b < fr->nbranch; b++) n += fr->br[b]->np;
  return n;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : CP_SOURCE_DIR "/cases/examples/hysteresis.yaml";
  int reps = argc > 2 ? atoi(argv[2]) : 3;
  double htol = argc > 3 ? atof(argv[3]) : HB_H_TOL;
  if (reps < 1) reps = 1;
  char err[512];
  cp_group g;
  if (case_load(path, &g, err, sizeof err) != 0) {
    fprintf(stderr, "bench_hb: %s\n", err);
    return 1;
  }
  const cp_case *c = &g.cases[0];
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = c->analysis.sigma1_min;
  fo.sigma1_max = c->analysis.sigma1_max;
  printf("case %s: sigma1 in [%g, %g]\n", c->name, fo.sigma1_min, fo.sigma1_max);

  int rc = 1;
  hb_hchoice hc;
  double tH = INFINITY;
  for (int k = 0; k < reps; k++) {
    double c0 = cpu_now();
    if (hb_choose_H(&c->par, c->model, NULL, &fo, 3, 41, htol, &hc, err, sizeof err) != 0) {
      fprintf(stderr, "bench_hb: hb_choose_H: %s\n", err);
      group_free(&g);
      return 1;
    }
    tH = fmin(tH, cpu_now() - c0);
  }
  printf("H chosen = %d (|amp(H) - amp(H+4)| = %.2e <= %.0e over %d probe orbits, largest th amplitude %.4g, "
         "|c_H|/|c_1| = %.2e), test %.2f ms CPU\n",
         hc.H, hc.err, htol, hc.nprobe, hc.amp_max, hc.tail, tH * 1e3);

  shooter *s = NULL;
  hb *h = NULL;
  shoot_frc fs = {0}, fh = {0};
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = hc.H;
  if (shoot_create(&c->par, c->model, NULL, &s, err, sizeof err) != 0 ||
      hb_create(&c->par, c->model, &ho, &h, err, sizeof err) != 0) {
    fprintf(stderr, "bench_hb: %s\n", err);
    goto done;
  }
  double ts = INFINITY, th = INFINITY, ws = INFINITY, wh = INFINITY;
  for (int k = 0; k < reps; k++) {
    shoot_frc_free(&fs);
    shoot_frc_free(&fh);
    double c0 = cpu_now();
    if (shoot_frc_trace(s, &fo, &fs, err, sizeof err) != 0) {
      fprintf(stderr, "bench_hb: %s\n", err);
      goto done;
    }
    double c1 = cpu_now();
    if (hb_frc_trace(h, &fo, &fh, err, sizeof err) != 0) {
      fprintf(stderr, "bench_hb: %s\n", err);
      goto done;
    }
    ts = fmin(ts, c1 - c0);
    th = fmin(th, cpu_now() - c1);
    ws = fmin(ws, fs.seconds);
    wh = fmin(wh, fh.seconds);
  }
  printf("shooting:          %d branch(es), %4d points, %8.2f ms CPU (%.2f ms wall)\n", fs.nbranch, points(&fs),
         ts * 1e3, ws * 1e3);
  printf("harmonic balance:  %d branch(es), %4d points, %8.2f ms CPU (%.2f ms wall; H = %d, %d unknowns)\n",
         fh.nbranch, points(&fh), th * 1e3, wh * 1e3, hc.H, hb_size(h));
  printf("speed-up per frequency-response curve: %.1fx traced curve, %.1fx with its H test (goal >= 50x)\n", ts / th,
         ts / (th + tH));
  events("shoot", &fs);
  events("hb", &fh);

  /* every harmonic-balance point re-solved by shooting from its own state */
  double da = 0.0, dy = 0.0;
  int nfail = 0, ncmp = 0;
  for (int b = 0; b < fh.nbranch; b++) {
    const cont_branch *br = fh.br[b];
    for (int i = 0; i < br->np; i++) {
      shoot_orbit ob, oh;
      double p = 1.0 + br->lam[i], y[4];
      const double *X = br->x + (size_t)i * (size_t)br->n;
      if (hb_describe(h, p, X, &oh, err, sizeof err) != 0) {
        nfail++;
        continue;
      }
      for (int q = 0; q < 4; q++) y[q] = oh.y0[q];
      if (shoot_orbit_solve(s, p, y, &ob, err, sizeof err) != 0) {
        nfail++;
        continue;
      }
      ncmp++;
      da = fmax(da, fmax(fabs(ob.amp_xi - oh.amp_xi), fabs(ob.amp_th - oh.amp_th)));
      for (int q = 0; q < 4; q++) dy = fmax(dy, fabs(ob.y0[q] - oh.y0[q]));
    }
  }
  printf("agreement over %d points (%d not re-solved): max |amp_hb - amp_shoot| = %.2e (goal <= 1e-6), "
         "max |y0_hb - y0_shoot| = %.2e (the higher harmonics' truncation)\n",
         ncmp, nfail, da, dy);
  rc = 0;
done:
  shoot_frc_free(&fs);
  shoot_frc_free(&fh);
  shoot_destroy(s);
  hb_destroy(h);
  group_free(&g);
  return rc;
}
