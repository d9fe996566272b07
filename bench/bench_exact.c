/* bench_exact.c: timings of the corrected flow's branches (goal < 100 ms)
 * and of the exact FRC by shooting + continuation over sigma1 in
 * [-0.1, 0.1] (goal < 1 s), reference parameters mu = 0.1, alpha = 15,
 * K = 0.9, c1 = 0.05, c2 = 0.04, f = 0.005, sigma2 = 1 - K.  Each timing is
 * the best of `reps` runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "frc.h"
#include "log.h"
#include "shoot.h"

static void report_branches(const char *what, int nb, cont_branch *const *br, int aux_amp) {
  for (int k = 0; k < nb; k++) {
    const cont_branch *b = br[k];
    double amax = 0.0, smax = 0.0;
    int nst = 0;
    for (int i = 0; i < b->np; i++) {
      double a = b->aux[(size_t)i * (size_t)b->naux + (size_t)aux_amp];
      if (a > amax) {
        amax = a;
        smax = b->lam[i];
      }
      nst += (b->stable[i] == 1);
    }
    printf("  %s branch %d: %d points, sigma1 %.4g..%.4g, peak amplitude %.6g at sigma1=%.5g, %d stable points\n",
           what, k, b->np, b->lam[0], b->lam[b->np - 1], amax, smax, nst);
    for (int e = 0; e < b->nev; e++)
      printf("    %s at sigma1=%.8f\n", cont_event_name(b->ev[e].kind), b->ev[e].lam);
  }
}

int main(int argc, char **argv) {
  int reps = argc > 1 ? atoi(argv[1]) : 5;
  if (reps < 1) reps = 1;
  char err[256];

  /* corrected slow flow */
  double fs[2] = {0.005, 0.01}, range[2] = {0.1, 0.5};
  for (int c = 0; c < 2; c++) {
    sf_params P = {0.1, 15.0, 0.9, 0.05, 0.04, fs[c], 0.0, 0.1};
    frc_opts o;
    frc_opts_default(&o);
    o.sigma1_min = -range[c];
    o.sigma1_max = range[c];
    double best = INFINITY;
    frc_result r = {0};
    for (int k = 0; k < reps; k++) {
      frc_free(&r);
      if (frc_trace(&P, &o, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_exact: frc_trace: %s\n", err);
        return 1;
      }
      best = fmin(best, r.seconds);
    }
    printf("corrected slow flow, f=%g, sigma1 in [%g, %g]: %d branches, <= %d equilibria per sigma1, %d seeds: %.2f ms (goal < 100 ms)\n",
           fs[c], -range[c], range[c], r.nbranch, r.max_count, r.nseeds, best * 1e3);
    report_branches("slow-flow", r.nbranch, r.br, FRC_AUX_A);
    frc_free(&r);
  }

  /* exact FRC */
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 1.0};
  shooter *s = NULL;
  if (shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) != 0) {
    fprintf(stderr, "bench_exact: %s\n", err);
    return 1;
  }
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  double best = INFINITY;
  shoot_frc fr = {0};
  for (int k = 0; k < reps; k++) {
    shoot_frc_free(&fr);
    if (shoot_frc_trace(s, &fo, &fr, err, sizeof err) != 0) {
      fprintf(stderr, "bench_exact: shoot_frc_trace: %s\n", err);
      shoot_destroy(s);
      return 1;
    }
    best = fmin(best, fr.seconds);
  }
  printf("exact FRC (shooting + continuation), sigma1 in [-0.1, 0.1]: %d branch(es), %ld periods integrated: %.1f ms (goal < 1 s)\n",
         fr.nbranch, fr.nperiods, best * 1e3);
  report_branches("exact", fr.nbranch, fr.br, SHOOT_AUX_AMP_XI);
  shoot_frc_free(&fr);
  shoot_destroy(s);
  return 0;
}
