/* test_sweep.c: up- and down-sweeps in time against the exact FRC.
 *
 * Reference parameters over sigma1 in [-0.1, 0.1] (one stable branch):
 * every sweep point converges, lies on a stable periodic orbit (largest
 * multiplier < 1), equals the periodic orbit Newton finds from it, and its
 * first-harmonic amplitude matches the continued branch interpolated at
 * that sigma1; up and down sweeps agree (no hysteresis without folds). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "sweep.h"

/* amplitude of branch b at sigma1 by linear interpolation (branch monotone in sigma1) */
static double branch_amp(const cont_branch *b, double s) {
  for (int i = 0; i + 1 < b->np; i++) {
    double l0 = b->lam[i], l1 = b->lam[i + 1];
    if ((l0 <= s && s <= l1) || (l1 <= s && s <= l0)) {
      double t = (l1 != l0) ? (s - l0) / (l1 - l0) : 0.0;
      double a0 = b->aux[i * b->naux + SHOOT_AUX_AMP_XI], a1 = b->aux[(i + 1) * b->naux + SHOOT_AUX_AMP_XI];
      return a0 + t * (a1 - a0);
    }
  }
  return NAN;
}

int main(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 1.0};
  shooter *s = NULL;
  char err[256];
  CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
  if (!s) CHECK_DONE();
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.ds_max = 4e-3; /* finer branch: interpolation error below the 2e-3 tolerance */
  fo.turn = 0.0;    /* (fixed small steps) */
  shoot_frc frc;
  CHECK_MSG(shoot_frc_trace(s, &fo, &frc, err, sizeof err) == 0, "%s", err);
  CHECK(frc.nbranch == 1);

  sweep_opts so;
  sweep_opts_default(&so);
  so.npoints = 21;
  sweep_result *up = NULL, *down = NULL;
  CHECK_MSG(sweep_run(s, &so, +1, NULL, &up, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(sweep_run(s, &so, -1, NULL, &down, err, sizeof err) == 0, "%s", err);
  if (up && down && frc.nbranch == 1) {
    CHECK(up->n == 21 && down->n == 21);
    CHECK_NEAR(up->sigma1[0], -0.1, 1e-15);
    CHECK_NEAR(down->sigma1[0], 0.1, 1e-15);
    int idx[4];
    CHECK(sweep_jumps(up, 0.2, idx, 4) == 0);
    CHECK(sweep_jumps(down, 0.2, idx, 4) == 0);
    for (int i = 0; i < up->n; i++) {
      CHECK(up->converged[i]);
      CHECK(up->max_mult[i] < 1.0);
      double sa = branch_amp(frc.br[0], up->sigma1[i]);
      CHECK_MSG(fabs(up->amp_xi[i] - sa) <= 2e-3 * sa, "sweep %.6g vs branch %.6g at sigma1=%.3f", up->amp_xi[i], sa,
                up->sigma1[i]);
      /* the same sigma1 in the down sweep: identical orbit */
      int j = up->n - 1 - i;
      CHECK_NEAR(down->sigma1[j], up->sigma1[i], 1e-14);
      CHECK_NEAR(down->amp_xi[j], up->amp_xi[i], 1e-6 * up->amp_xi[i]);
      /* the periodic orbit through the sweep's end state */
      if (i % 5 == 0) {
        double y[4] = {up->y[i * 4], up->y[i * 4 + 1], up->y[i * 4 + 2], up->y[i * 4 + 3]};
        shoot_orbit orb;
        CHECK_MSG(shoot_orbit_solve(s, 1.0 + up->sigma1[i], y, &orb, err, sizeof err) == 0, "%s", err);
        for (int k = 0; k < 4; k++) CHECK_NEAR(y[k], up->y[i * 4 + k], 1e-6);
        CHECK_NEAR(orb.amp_xi, up->amp_xi[i], 1e-6 * orb.amp_xi);
      }
    }
  }
  /* the certified shortcut (sweep_opts.certify) against iterating until the
   * section steps are 1e-3 small: the same orbits, in fewer periods.  Both
   * are periodic to the Newton tolerance 1e-9 (the iterated ones' Newton
   * stops at ~5e-10, the shortcut's quasi-Newton at ~1e-13), so the
   * amplitudes differ by up to |(M - I)^-1| 1e-9 ~ 1e-8 relative */
  so.certify = 0;
  sweep_result *slow = NULL;
  CHECK_MSG(sweep_run(s, &so, +1, NULL, &slow, err, sizeof err) == 0, "%s", err);
  if (up && slow) {
    long pf = 0, ps = 0;
    for (int i = 0; i < up->n; i++) {
      CHECK(slow->converged[i] == up->converged[i]);
      CHECK_MSG(fabs(slow->amp_xi[i] - up->amp_xi[i]) <= 3e-8 * up->amp_xi[i], "sigma1 %.3f: %.12g vs %.12g",
                up->sigma1[i], slow->amp_xi[i], up->amp_xi[i]);
      CHECK_MSG(fabs(slow->amp_th[i] - up->amp_th[i]) <= 3e-8 * up->amp_th[i], "sigma1 %.3f: th %.12g vs %.12g",
                up->sigma1[i], slow->amp_th[i], up->amp_th[i]);
      CHECK(fabs(slow->max_mult[i] - up->max_mult[i]) <= 1e-8);
      /* both are periodic to the Newton tolerance (1e-9); the certified one's residual */
      double yT[4], fres = 0.0;
      CHECK_MSG(shoot_flow(s, 1.0 + up->sigma1[i], up->y + 4 * i, yT, NULL, NULL, NULL, err, sizeof err) == 0, "%s", err);
      for (int k = 0; k < 4; k++) fres = fmax(fres, fabs(yT[k] - up->y[4 * i + k]));
      CHECK_MSG(fres <= 1e-9, "sigma1 %.3f: |y(2 pi) - y0| = %.3g", up->sigma1[i], fres);
      pf += up->periods[i];
      ps += slow->periods[i];
    }
    printf("sweep periods: certified %ld, iterated %ld\n", pf, ps);
    CHECK(2 * pf < ps);
  }
  sweep_destroy(slow);
  sweep_destroy(up);
  sweep_destroy(down);
  sweep_destroy(NULL);
  shoot_frc_free(&frc);
  shoot_destroy(s);
  CHECK_DONE();
}
