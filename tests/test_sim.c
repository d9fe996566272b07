/* test_sim.c: the CVODE simulation against physics and independent data:
 * energy conservation (full) and energy balance (small-angle), linear
 * natural frequencies, small- vs large-amplitude model agreement, the
 * forced linear limit, the scipy reference trajectories, solver failures. */
#include <stdlib.h>

#include "case.h"
#include "check.h"
#include "sim.h"

static cp_case dimless(double mu, double alpha, double K, double c1, double c2, double f, double p) {
  cp_case c;
  case_defaults(&c);
  snprintf(c.name, sizeof c.name, "test");
  cp_params P = {mu, alpha, K, c1, c2, f, p};
  c.par = P;
  return c;
}

static double max_energy_drift(cp_case *c, double rtol) {
  c->rtol = rtol;
  c->atol = rtol * 1e-2;
  cp_traj tr;
  char err[512];
  if (sim_trajectory(c, &tr, NULL, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return 1e9;
  }
  double e0 = model_energy(&c->par, c->model, tr.y), drift = 0;
  for (size_t i = 0; i < tr.n; i++) {
    double d = fabs(model_energy(&c->par, c->model, tr.y + 4 * i) - e0) / e0;
    if (d > drift) drift = d;
  }
  traj_free(&tr);
  return drift;
}

/* Undamped, unforced full model: relative energy drift over [0,200] falls with rtol. */
static void test_energy(void) {
  cp_case c = dimless(0.1, 15, 0.9, 0, 0, 0, 1);
  c.y0[0] = 0.05, c.y0[2] = 1.0; /* large swing: nonlinear terms active */
  double d6 = max_energy_drift(&c, 1e-6), d8 = max_energy_drift(&c, 1e-8), d10 = max_energy_drift(&c, 1e-10);
  printf("energy drift: rtol 1e-6: %.3g, 1e-8: %.3g, 1e-10: %.3g\n", d6, d8, d10);
  CHECK(d6 < 1e-4);
  CHECK(d8 < d6 / 10);
  CHECK(d10 < d8 / 10);
  CHECK(d10 < 1e-8);
  /* the same with BDF */
  c.method = CP_METHOD_BDF;
  double b8 = max_energy_drift(&c, 1e-8), b10 = max_energy_drift(&c, 1e-10);
  printf("energy drift BDF: rtol 1e-8: %.3g, 1e-10: %.3g\n", b8, b10);
  CHECK(b10 < b8 && b10 < 1e-7);
}

/* Small-angle model: not conservative; E(tau) - E(0) = integral of
 * mu th th'^2 xi' (docs/theory.md §6), checked with Simpson's rule on dense output. */
static void test_energy_balance_small(void) {
  cp_case c = dimless(0.1, 15, 0.9, 0, 0, 0, 1);
  c.model = CP_MODEL_SMALL;
  c.y0[0] = 0.05, c.y0[2] = 0.8;
  c.tau1 = 50, c.dtau = 0.005;
  cp_traj tr;
  char err[512];
  CHECK_MSG(sim_trajectory(&c, &tr, NULL, err, sizeof err) == 0, "%s", err);
  double e0 = model_energy(&c.par, c.model, tr.y), integral = 0, worst = 0, raw = 0;
  for (size_t i = 0; i + 2 < tr.n; i += 2) {
    double p0 = model_power(&c.par, c.model, tr.tau[i], tr.y + 4 * i);
    double p1 = model_power(&c.par, c.model, tr.tau[i + 1], tr.y + 4 * (i + 1));
    double p2 = model_power(&c.par, c.model, tr.tau[i + 2], tr.y + 4 * (i + 2));
    integral += (tr.tau[i + 2] - tr.tau[i]) / 6 * (p0 + 4 * p1 + p2);
    double e = model_energy(&c.par, c.model, tr.y + 4 * (i + 2)) - e0;
    if (fabs(e - integral) > worst) worst = fabs(e - integral);
    if (fabs(e) > raw) raw = fabs(e);
  }
  printf("small-angle energy: max |E-E0| %.3g, max |E-E0-integral| %.3g\n", raw, worst);
  CHECK(raw > 1e-4);          /* the energy really changes ... */
  CHECK(worst < 1e-8);        /* ... exactly as the balance says */
  traj_free(&tr);
}

/* Frequency from interpolated upward zero crossings of xi. */
static double measured_freq(const cp_traj *tr) {
  double first = -1, last = -1;
  int n = 0;
  for (size_t i = 1; i < tr->n; i++) {
    double a = tr->y[4 * (i - 1)], b = tr->y[4 * i];
    if (a < 0 && b >= 0) {
      double t = tr->tau[i - 1] + (tr->tau[i] - tr->tau[i - 1]) * (-a) / (b - a);
      if (first < 0) first = t;
      last = t;
      n++;
    }
  }
  return n > 1 ? 2 * M_PI * (n - 1) / (last - first) : 0;
}

/* Start on each linear normal mode with a tiny amplitude: the measured
 * frequency is that mode's natural frequency. */
static void test_linear_freqs(void) {
  cp_case c = dimless(0.2, 7.5, 0.84, 0, 0, 0, 1);
  double w[2];
  CHECK(model_linear_freqs(&c.par, w) == 0);
  for (int m = 0; m < 2; m++) {
    /* (S - w^2 M0) v = 0: first row (1 - w^2) v0 - w^2 mu v1 = 0 */
    double w2 = w[m] * w[m];
    double v0 = w2 * c.par.mu, v1 = 1 - w2;
    double s = 1e-5 / sqrt(v0 * v0 + v1 * v1);
    c.y0[0] = v0 * s, c.y0[1] = 0, c.y0[2] = v1 * s, c.y0[3] = 0;
    c.tau1 = 300, c.dtau = 0.01;
    cp_traj tr;
    char err[512];
    CHECK_MSG(sim_trajectory(&c, &tr, NULL, err, sizeof err) == 0, "%s", err);
    double fm = measured_freq(&tr);
    printf("mode %d: linear %.10f measured %.10f\n", m, w[m], fm);
    CHECK_NEAR(fm, w[m], 1e-6);
    traj_free(&tr);
  }
  /* and they differ from 1 and K: the coupling mu*alpha = 3/2 is O(1) */
  CHECK(fabs(w[1] - 1.0) > 0.1);
}

static double max_diff_models(double th0) {
  cp_case c = dimless(0.1, 15, 0.9, 0.05, 0.04, 0, 1);
  c.y0[2] = th0;
  c.tau1 = 100;
  cp_traj a, b;
  char err[512];
  if (sim_trajectory(&c, &a, NULL, err, sizeof err) != 0) return -1;
  c.model = CP_MODEL_SMALL;
  if (sim_trajectory(&c, &b, NULL, err, sizeof err) != 0) return -1;
  double d = 0;
  for (size_t i = 0; i < a.n; i++) d = fmax(d, fabs(a.y[4 * i + 2] - b.y[4 * i + 2]));
  traj_free(&a);
  traj_free(&b);
  return d / th0;
}

static void test_models_agree(void) {
  double tiny = max_diff_models(1e-4), large = max_diff_models(0.8);
  printf("full vs small-angle relative theta difference: tiny %.3g, large %.3g\n", tiny, large);
  CHECK(tiny >= 0 && tiny < 1e-6);
  CHECK(large > 0.05);
}

/* mu -> 0: xi decouples to a linear oscillator; steady amplitude
 * f / sqrt((1-p^2)^2 + (c1 p)^2). */
static void test_forced_linear(void) {
  double ps[3] = {0.8, 1.0, 1.25};
  for (int k = 0; k < 3; k++) {
    cp_case c = dimless(1e-9, 1.0, 0.7, 0.1, 0.1, 0.01, ps[k]);
    c.tau1 = 500, c.dtau = 0.01;
    cp_traj tr;
    char err[512];
    CHECK_MSG(sim_trajectory(&c, &tr, NULL, err, sizeof err) == 0, "%s", err);
    double amp = 0;
    for (size_t i = 0; i < tr.n; i++)
      if (tr.tau[i] > 400) amp = fmax(amp, fabs(tr.y[4 * i]));
    double p = ps[k], want = 0.01 / sqrt((1 - p * p) * (1 - p * p) + (0.1 * p) * (0.1 * p));
    printf("p = %.2f: amplitude %.9f, linear theory %.9f\n", p, amp, want);
    CHECK_NEAR(amp, want, 2e-6 * want + 1e-9);
    traj_free(&tr);
  }
}

/* The scipy DOP853 reference trajectories (shared/reference, copied to tests/data). */
static void test_reference(const char *file, cp_model model) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", CP_TEST_DATA, file);
  FILE *fp = fopen(path, "r");
  CHECK_MSG(fp != NULL, "cannot open %s", path);
  if (!fp) return;
  size_t cap = 4096, n = 0;
  double *rows = malloc(cap * 5 * sizeof(double));
  char line[512];
  while (fgets(line, sizeof line, fp)) {
    if (line[0] == '#' || line[0] == 't') continue;
    double *r = rows + 5 * n;
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", r, r + 1, r + 2, r + 3, r + 4) == 5 && n + 1 < cap) n++;
  }
  fclose(fp);
  CHECK(n == 2001);
  cp_case c = dimless(0.1, 15, 0.9, 0.05, 0.04, 0.005, 0.95);
  c.model = model;
  c.y0[0] = 0.02, c.y0[2] = 0.3;
  double *tau = malloc(n * sizeof(double)), *y = malloc(4 * n * sizeof(double));
  for (size_t i = 0; i < n; i++) tau[i] = rows[5 * i];
  char err[512];
  CHECK_MSG(sim_run(&c, tau, n, y, NULL, err, sizeof err) == 0, "%s", err);
  double worst = 0;
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 4; k++) worst = fmax(worst, fabs(y[4 * i + (size_t)k] - rows[5 * i + 1 + (size_t)k]));
  printf("%s: max deviation from reference %.3g over tau in [0, %g]\n", file, worst, tau[n - 1]);
  CHECK(tau[n - 1] == 200.0);
  CHECK(worst <= 1e-8);
  free(rows);
  free(tau);
  free(y);
}

/* A failing integration names the CVODE flag and the time. */
static void test_failure(void) {
  cp_case c = dimless(0.1, 15, 0.9, 0.05, 0.04, 0.005, 0.95);
  c.max_steps = 50; /* per output interval: one interval of 100 needs ~1700 steps */
  c.dtau = 100;
  cp_traj tr;
  char err[512] = "";
  CHECK(sim_trajectory(&c, &tr, NULL, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "CVode: CV_TOO_MUCH_WORK at tau=");
  CHECK(tr.n == 0 && tr.y == NULL);
}

int main(void) {
  test_energy();
  test_energy_balance_small();
  test_linear_freqs();
  test_models_agree();
  test_forced_linear();
  test_reference("H_full.csv", CP_MODEL_FULL);
  test_reference("H_small-angle.csv", CP_MODEL_SMALL);
  test_failure();
  CHECK_DONE();
}
