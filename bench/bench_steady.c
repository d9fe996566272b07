/* bench_steady.c: time (34)'s quintic steady states on 201 sigma1 points
 * (goal < 10 ms), with and without stability, and the full branch diagram
 * (fold location by bisection, branch joining, events).  Prints median and
 * best of repeated runs. */
#include <stdio.h>
#include <stdlib.h>

#include "log.h"
#include "steady.h"

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(void) {
  /* a case with up to three states per sigma1 and two folds (as test_steady) */
  sf_params P = {0.05, 1.0, 1.05, 0.01, 0.03, 0.002, 0.0, 0.003};
  enum { REP = 31, NS = 201 };
  double t_states[REP], t_diag[REP];
  char err[256];
  int nstates = 0, nbranch = 0, nevent = 0;
  for (int r = 0; r < REP; r++) {
    double t0 = cp_now();
    nstates = 0;
    for (int k = 0; k < NS; k++) {
      sf_params Q = P;
      Q.sigma1 = -0.1 + 0.2 * k / (NS - 1);
      st_point pts[10];
      int n;
      if (st_paper34_states(&Q, pts, &n, err, sizeof err) != 0) {
        fprintf(stderr, "bench_steady: %s\n", err);
        return 1;
      }
      nstates += n;
    }
    t_states[r] = cp_now() - t0;
    st_diagram d;
    t0 = cp_now();
    if (st_diagram_paper34(&P, -0.1, 0.1, NS, &d, err, sizeof err) != 0) {
      fprintf(stderr, "bench_steady: %s\n", err);
      return 1;
    }
    t_diag[r] = cp_now() - t0;
    nbranch = d.nbranch;
    nevent = d.nevent;
    st_diagram_free(&d);
  }
  qsort(t_states, REP, sizeof(double), cmp);
  qsort(t_diag, REP, sizeof(double), cmp);
  printf("bench_steady: (34) quintic steady states + stability on %d sigma1 points: %d states, "
         "median %.3f ms, best %.3f ms (goal < 10 ms)\n",
         NS, nstates, 1e3 * t_states[REP / 2], 1e3 * t_states[0]);
  printf("bench_steady: full diagram (branches through folds, bisection, events): %d branches, %d events, "
         "median %.3f ms, best %.3f ms\n",
         nbranch, nevent, 1e3 * t_diag[REP / 2], 1e3 * t_diag[0]);
  return 0;
}
