/* bench_sim.c: simulation cost per case: wall time for tau in [0, 200] at
 * rtol 1e-10 and right-hand-side evaluations per unit tau, Adams vs BDF,
 * full vs small-angle.  Prints a table; not a test. */
#include <stdio.h>

#include "case.h"
#include "log.h"
#include "sim.h"

static void run(const char *label, cp_case *c, int reps) {
  cp_traj tr;
  cp_sim_stats st;
  char err[512];
  double best = 1e9;
  for (int r = 0; r < reps; r++) {
    double t0 = cp_now();
    if (sim_trajectory(c, &tr, &st, err, sizeof err) != 0) {
      printf("%-34s FAILED: %s\n", label, err);
      return;
    }
    double dt = cp_now() - t0;
    if (dt < best) best = dt;
    traj_free(&tr);
  }
  printf("%-34s %9.3f ms %8ld steps %9.1f rhs/unit tau\n", label, best * 1e3, st.nsteps,
         (double)st.nrhs / (c->tau1 - c->tau0));
}

int main(void) {
  cp_case c;
  case_defaults(&c);
  cp_params ref = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 0.95};
  /* the paper's Fig. 2 case (omega1 = 2.5, omega2 = 2.1, M = 1, m = 0.1) */
  cp_params fig2 = {0.1 / 2.2, 33.0, 2.1 / 2.5, 0.02, 0.03, 0.005, 1.0};
  c.tau0 = 0, c.tau1 = 200, c.dtau = 0.1, c.rtol = 1e-10, c.atol = 1e-12;
  printf("bench_sim: tau in [0, 200], rtol 1e-10, atol 1e-12, 2001 outputs, best of 20\n");
  struct { const char *label; cp_params P; cp_model m; cp_method meth; } R[] = {
      {"reference case, full, Adams", ref, CP_MODEL_FULL, CP_METHOD_ADAMS},
      {"reference case, full, BDF", ref, CP_MODEL_FULL, CP_METHOD_BDF},
      {"reference case, small-angle, Adams", ref, CP_MODEL_SMALL, CP_METHOD_ADAMS},
      {"paper fig2 case, full, Adams", fig2, CP_MODEL_FULL, CP_METHOD_ADAMS},
  };
  for (size_t i = 0; i < sizeof R / sizeof R[0]; i++) {
    c.par = R[i].P;
    c.model = R[i].m;
    c.method = R[i].meth;
    c.y0[0] = 0.02, c.y0[2] = 0.3;
    run(R[i].label, &c, 20);
  }
  return 0;
}
