/* test_sweep_jump.c: hysteresis in the full equations (cases/examples/
 * hysteresis.yaml): the exact response folds near sigma1 = -0.2441, and a
 * slow up-sweep in time follows the stable lower branch up to that fold and
 * jumps off it at the first step past it (onto motion that no longer settles:
 * the upper branch is unstable there, past a Neimark-Sacker point). */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "shoot.h"
#include "sweep.h"

int main(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  shoot_opts so;
  shoot_opts_default(&so);
  shooter *s = NULL;
  char err[512];
  CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, &so, &s, err, sizeof err) == 0, "%s", err);
  if (!s) CHECK_DONE();

  /* the exact branch and its upper fold */
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = -0.27, fo.sigma1_max = -0.235;
  shoot_frc fr;
  CHECK_MSG(shoot_frc_trace(s, &fo, &fr, err, sizeof err) == 0, "%s", err);
  double fold = NAN;
  const cont_branch *b = fr.nbranch > 0 ? fr.br[0] : NULL;
  for (int e = 0; b && e < b->nev; e++)
    if (b->ev[e].kind == CONT_EV_FOLD) fold = b->ev[e].lam;
  printf("exact: %d branch(es), fold at sigma1 = %.6f\n", fr.nbranch, fold);
  CHECK(fr.nbranch >= 1); /* the range cuts the fold's middle branch: one or two pieces */
  CHECK(fold > -0.246 && fold < -0.242);

  /* the up-sweep: on the lower branch before the fold, off it after */
  sweep_opts wo;
  sweep_opts_default(&wo);
  wo.sigma1_min = -0.27, wo.sigma1_max = -0.235, wo.npoints = 15, wo.max_periods = 600;
  sweep_result *sw = NULL;
  CHECK_MSG(sweep_run(s, &wo, 1, NULL, &sw, err, sizeof err) == 0, "%s", err);
  if (sw && b) {
    /* the first sweep point past the fold leaves the lower branch: the link's
     * amplitude jumps (and the motion past it no longer settles to a period) */
    int first_past = -1;
    for (int i = 0; i < sw->n; i++)
      if (sw->sigma1[i] > fold) {
        first_past = i;
        break;
      }
    CHECK(first_past > 0);
    if (first_past > 0) {
      double ratio = sw->amp_th[first_past] / sw->amp_th[first_past - 1];
      printf("theta amplitude %.4f -> %.4f across the fold (x%.2f); settled past it: %d\n",
             sw->amp_th[first_past - 1], sw->amp_th[first_past], ratio, sw->converged[first_past]);
      CHECK(ratio > 1.3);
      /* before the fold: every point settled on the exact stable branch */
      for (int i = 0; i < first_past; i++) {
        /* the exact amplitude there: linear between the two stable branch
         * points around sigma1 (the adaptive steps sample it sparsely) */
        double amp = NAN, sg = sw->sigma1[i];
        for (int j = 0; j + 1 < b->np && isnan(amp); j++) {
          double l0 = b->lam[j], l1 = b->lam[j + 1];
          if (b->stable[j] != 1 || b->stable[j + 1] != 1 || !((l0 <= sg && sg <= l1) || (l1 <= sg && sg <= l0)))
            continue;
          double a0 = b->aux[(size_t)j * (size_t)b->naux + SHOOT_AUX_AMP_XI];
          double a1 = b->aux[(size_t)(j + 1) * (size_t)b->naux + SHOOT_AUX_AMP_XI];
          amp = l1 != l0 ? a0 + (sg - l0) / (l1 - l0) * (a1 - a0) : a0;
        }
        CHECK(sw->converged[i] == 1);
        CHECK_MSG(fabs(sw->amp_xi[i] - amp) <= 0.02 * amp, "sigma1 %g: sweep %g, exact %g", sg, sw->amp_xi[i], amp);
      }
    }
  }
  /* the certified shortcut (sweep_opts.certify) against iterating until the
   * section steps are 1e-3 small: the same points settle, on the same orbits;
   * those that do not settle run as many periods to the same envelope */
  wo.certify = 0;
  sweep_result *slow = NULL;
  CHECK_MSG(sweep_run(s, &wo, 1, NULL, &slow, err, sizeof err) == 0, "%s", err);
  if (sw && slow) {
    int nc = 0;
    for (int i = 0; i < sw->n; i++) {
      CHECK(slow->converged[i] == sw->converged[i]);
      if (!sw->converged[i]) {
        nc++;
        /* from a start that differs by the Newton tolerance of the settled points before */
        CHECK(slow->periods[i] == sw->periods[i]);
        CHECK_MSG(fabs(slow->amp_xi[i] - sw->amp_xi[i]) <= 1e-7 * sw->amp_xi[i], "sigma1 %.4f: %.12g vs %.12g",
                  sw->sigma1[i], slow->amp_xi[i], sw->amp_xi[i]);
        CHECK(fabs(slow->amp_th[i] - sw->amp_th[i]) <= 1e-7 * sw->amp_th[i]);
      } else {
        CHECK_MSG(fabs(slow->amp_xi[i] - sw->amp_xi[i]) <= 1e-8 * sw->amp_xi[i], "sigma1 %.4f: %.12g vs %.12g",
                  sw->sigma1[i], slow->amp_xi[i], sw->amp_xi[i]);
        CHECK(fabs(slow->amp_th[i] - sw->amp_th[i]) <= 1e-8 * sw->amp_th[i]);
        CHECK(sw->periods[i] <= slow->periods[i]);
      }
    }
    CHECK(nc > 0); /* past the fold: motion that does not settle */
  }
  sweep_destroy(slow);
  sweep_destroy(sw);
  shoot_frc_free(&fr);
  shoot_destroy(s);
  CHECK_DONE();
}
