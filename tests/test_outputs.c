/* test_outputs.c: the files a user builds on, read back and checked against
 * independent computations.
 *
 * - csv.h: every double reads back exactly, and no longer than needed;
 * - exact_frc.csv (hysteresis example): every number is the in-memory
 *   double exactly; from each sampled row's initial state the simulation's
 *   own integrator (sim_run, not the shooter) returns after period_tau to it
 *   within the shooting tolerance; a DFT of that period gives the row's
 *   first-harmonic amplitudes and phases;
 * - events.csv: one row per event of every method and per cusp, numbers
 *   exactly the stage's; at the exact and the harmonic-balance folds a
 *   Floquet multiplier is +1 and at the Neimark-Sacker points a complex pair
 *   lies on the unit circle; harmonic balance's events agree with
 *   shooting's (sigma1 to 1e-6, the orbits' initial states);
 * - exact_at.csv: three coexisting orbits inside the hysteresis interval,
 *   one outside, each periodic under sim_run, their amplitudes on the exact
 *   response; exact_at_orbits.csv samples them (sim_run at the same tau);
 *   with analysis.exact off, Newton from the linear response finds the
 *   same orbit outside the interval;
 * - sweep_*.csv: the stage's doubles; settled points lie on the exact response;
 * - steady_paper34.csv: rows with off_grid = 0 lie exactly on the case's
 *   sigma1 grid, the others within one grid step of a located fold;
 * - the keys: shoot_samples, shoot_rtol and slowflow_rtol reach the
 *   computation (label lines, sample counts, a looser slow flow differs by
 *   about its tolerance), out-of-range values are refused at file:line:col;
 * - meta.json's energy drift: for an unforced undamped full case it is
 *   small and shrinks with rtol; for a damped one it is absent. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis.h"
#include "case.h"
#include "check.h"
#include "csv.h"
#include "fs.h"
#include "log.h"
#include "meta.h"
#include "sim.h"

/* ---- a small CSV reader --------------------------------------------------- */

typedef struct {
  int ncol, nrow;
  char **head;   /* ncol */
  char ***cell;  /* nrow x ncol */
  char *label;   /* the '#' line */
} table;

static char *slurp(const char *dir, const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, fp) != (size_t)n) n = 0;
  if (s) s[n] = '\0';
  fclose(fp);
  return s;
}

static int split(char *line, char ***out) {
  int n = 1;
  for (char *p = line; *p; p++) n += *p == ',';
  *out = malloc(sizeof(char *) * (size_t)n);
  int k = 0;
  (*out)[k++] = line;
  for (char *p = line; *p; p++)
    if (*p == ',') *p = '\0', (*out)[k++] = p + 1;
  return n;
}

/* label line, header, rows of equal width */
static int table_read(const char *dir, const char *name, table *t) {
  memset(t, 0, sizeof *t);
  char *s = slurp(dir, name);
  if (!s) return -1;
  t->label = s;
  char *nl = strchr(s, '\n');
  if (s[0] != '#' || !nl) return -1;
  *nl = '\0';
  char *line = nl + 1;
  int ok = 1;
  while (*line) {
    char *e = strchr(line, '\n');
    if (!e) return -1;
    *e = '\0';
    char **f;
    int n = split(line, &f);
    if (!t->head) {
      t->head = f, t->ncol = n;
    } else {
      t->cell = realloc(t->cell, sizeof(char **) * (size_t)(t->nrow + 1));
      t->cell[t->nrow++] = f;
      ok &= n == t->ncol;
    }
    line = e + 1;
  }
  return ok && t->head ? 0 : -1;
}

static void table_free(table *t) {
  for (int i = 0; i < t->nrow; i++) free(t->cell[i]);
  free(t->cell);
  free(t->head);
  free(t->label);
  memset(t, 0, sizeof *t);
}

static int col(const table *t, const char *name) {
  for (int j = 0; j < t->ncol; j++)
    if (!strcmp(t->head[j], name)) return j;
  fprintf(stderr, "no column %s\n", name);
  return -1;
}

static double num(const table *t, int i, const char *name) {
  int j = col(t, name);
  return j < 0 ? NAN : strtod(t->cell[i][j], NULL);
}

/* ---- csv.h ---------------------------------------------------------------- */

static void test_csv_fmt(void) {
  char b[40];
  CHECK(!strcmp(csv_fmt(b, sizeof b, 0.1), "0.1"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, -0.3625), "-0.3625"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, 0.7 - 1.0), "-0.30000000000000004"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, NAN), "nan") && !strcmp(csv_fmt(b, sizeof b, -INFINITY), "-inf"));
  unsigned long long x = 88172645463325252ULL;
  int bad = 0;
  for (int i = 0; i < 20000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v = ldexp((double)(x >> 11), -53) * pow(10.0, (double)((int)(x % 40) - 20)) * ((x & 1) ? -1 : 1);
    csv_fmt(b, sizeof b, v);
    bad += strtod(b, NULL) != v;
    /* shortest: one digit fewer does not read back */
    char c[512];
    int digits = 0, lead = 1;
    for (const char *p = b; *p && *p != 'e'; p++) {
      if (*p < '0' || *p > '9') continue;
      lead &= *p == '0';
      digits += !lead; /* significant digits: after the leading zeros */
    }
    if (digits > 15) {
      snprintf(c, sizeof c, "%.*g", digits - 1, v);
      bad += strtod(c, NULL) == v;
    }
  }
  CHECK_MSG(bad == 0, "%d doubles not round-tripped or not shortest", bad);
  /* csv_fmt's one-conversion path = the reference loop, byte for byte: random bit patterns (every
   * exponent, subnormals), decimals of every size, halfway-looking and carrying digit strings */
  int differ = 0;
  char r[40];
  for (int i = 0; i < 300000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    switch (i % 6) {
      case 0: {
        unsigned long long bits = x;
        memcpy(&v, &bits, sizeof v);
        break;
      }
      case 1: v = (double)(long long)(x % 2000001) * 0.05 - 5e4; break;
      case 2: v = ldexp((double)(x >> 11), -53) * pow(10.0, (double)((int)(x % 60) - 30)); break;
      case 3: v = (double)(x % 100000) / pow(10.0, (double)(x % 23)); break;
      case 4: v = 1.0 - ldexp(1.0, -(int)(x % 60)) * (double)((x >> 8) % 7 + 1); break;
      default: v = nextafter((double)(x % 1000) * 0.1, (x & 2) ? INFINITY : -INFINITY); break;
    }
    if (!isfinite(v)) continue;
    if (strcmp(csv_fmt(b, sizeof b, v), csv_fmt_ref(r, sizeof r, v)) != 0 && differ++ < 5)
      fprintf(stderr, "csv_fmt(%a) = %s, reference %s\n", v, b, r);
  }
  CHECK_MSG(differ == 0, "%d values formatted unlike the reference loop", differ);
}

/* ---- the hysteresis example ----------------------------------------------- */

static const char *CASE_TEXT =
    "name: hyst\n"
    "model: full\n"
    "parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: 0.01, p: 0.7}\n"
    "initial: {xi: 0.01, theta: 0.01}\n"
    "time: {tau_end: 20, dtau: 0.05}\n"
    "analysis: {exact: true, sigma1_min: -0.45, sigma1_max: -0.2, sigma1_points: 51, sigma2: 0.1, hb: true,\n"
    "           fold2p: f, fold2p_range: [0.003, 0.012], exact_at: [-0.3, -0.42, -0.45, -0.325, -0.2], exact_at_orbits: true,\n"
    "           shoot_samples: 64, sweeps: true, sweep_points: 3}\n";

static int load(const char *text, cp_group *g, char *err, size_t errsz) {
  return case_load_buffer("t.yaml", text, strlen(text), g, err, errsz);
}

/* one period from y0 at p by the simulation's integrator; the states at the n
 * times tau[] into y (n x 4) */
static int period_sim(const cp_case *c0, double p, const double y0[4], const double *tau, size_t n, double *y) {
  cp_case c = *c0;
  c.par.p = p;
  memcpy(c.y0, y0, sizeof c.y0);
  c.tau0 = 0.0;
  c.tau1 = tau[n - 1];
  c.rtol = 1e-12;
  c.atol = 1e-14;
  c.method = CP_METHOD_BDF;
  char err[256];
  cp_sim_stats st;
  int rc = sim_run(&c, tau, n, y, &st, err, sizeof err);
  if (rc != 0) fprintf(stderr, "sim_run: %s\n", err);
  return rc;
}

/* |y(T) - y0|_inf by sim_run, and the DFT first harmonic of xi, theta */
static double return_error(const cp_case *c, double sigma1, const double y0[4], double amp[2], double phase[2]) {
  enum { N = 256 };
  double p = 1.0 + sigma1, T = 2.0 * M_PI / p, tau[N + 1], y[4 * (N + 1)];
  for (int k = 0; k <= N; k++) tau[k] = T * k / N;
  if (period_sim(c, p, y0, tau, N + 1, y) != 0) return INFINITY;
  double d = 0.0;
  for (int i = 0; i < 4; i++) d = fmax(d, fabs(y[4 * N + i] - y0[i]));
  for (int v = 0; v < 2; v++) {
    double complex s = 0;
    for (int k = 0; k < N; k++) s += y[4 * k + 2 * v] * cexp(-I * 2.0 * M_PI * k / N);
    s *= 2.0 / N; /* x ~ amp cos(p tau - phase) = Re(amp e^{-i phase} e^{i p tau}) */
    amp[v] = cabs(s);
    phase[v] = -carg(s);
  }
  return d;
}

static void check_exact_frc(const cp_case *c, const analysis_result *r, const char *dir) {
  table t;
  CHECK(table_read(dir, "exact_frc.csv", &t) == 0);
  const analysis_out *ex = &r->out[ANALYSIS_EXACT];
  /* exactly the stage's doubles, row by row */
  int i = 0, same = 1;
  for (int b = 0; b < ex->nbranch; b++)
    for (int j = 0; j < ex->br[b].n; j++, i++)
      same &= i < t.nrow && num(&t, i, "sigma1") == ex->br[b].sigma1[j] && num(&t, i, "amp_xi") == ex->br[b].a[j] &&
              num(&t, i, "amp_theta") == ex->br[b].b[j];
  CHECK_MSG(same && i == t.nrow, "exact_frc.csv: %d rows, the stage has %d points, all equal: %d", t.nrow, i, same);
  double worst = 0.0, worst_amp = 0.0, worst_ph = 0.0;
  int checked = 0;
  for (int k = 0; k < t.nrow; k += t.nrow / 12 + 1, checked++) {
    double sg = num(&t, k, "sigma1"), y0[4] = {num(&t, k, "xi0"), num(&t, k, "xi_dot0"), num(&t, k, "theta0"),
                                               num(&t, k, "theta_dot0")};
    CHECK_NEAR(num(&t, k, "period_tau"), 2.0 * M_PI / (1.0 + sg), 1e-15);
    double amp[2], ph[2];
    worst = fmax(worst, return_error(c, sg, y0, amp, ph));
    worst_amp = fmax(worst_amp, fmax(fabs(amp[0] - num(&t, k, "amp_xi")), fabs(amp[1] - num(&t, k, "amp_theta"))));
    worst_ph = fmax(worst_ph, fmax(fabs(remainder(ph[0] - num(&t, k, "phase_xi"), 2 * M_PI)),
                                   fabs(remainder(ph[1] - num(&t, k, "phase_theta"), 2 * M_PI))));
  }
  printf("exact_frc.csv: %d rows; %d integrated one period by sim_run: return %.2g, amplitudes %.2g, phases %.2g\n",
         t.nrow, checked, worst, worst_amp, worst_ph);
  /* shooting's tolerance 1e-9 plus both integrations' errors */
  CHECK(worst < 1e-7);
  CHECK(worst_amp < 1e-7 && worst_ph < 1e-6);
  table_free(&t);
}

static void check_events(const analysis_result *r, const char *dir) {
  table t;
  CHECK(table_read(dir, "events.csv", &t) == 0);
  int want = r->fold2p.ncusp, row = 0, same = 1;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++)
    if (r->out[m].done) want += r->out[m].nevent;
  CHECK_MSG(t.nrow == want && want > 0, "events.csv: %d rows, %d events", t.nrow, want);
  for (int m = 0; m < ANALYSIS_NMETHOD; m++)
    for (int e = 0; r->out[m].done && e < r->out[m].nevent && row < t.nrow; e++, row++)
      same &= !strcmp(t.cell[row][col(&t, "source")], analysis_methods[m].key) &&
              !strcmp(t.cell[row][col(&t, "kind")], r->out[m].ev[e].kind) &&
              num(&t, row, "sigma1") == r->out[m].ev[e].sigma1;
  for (int u = 0; u < r->fold2p.ncusp && row < t.nrow; u++, row++)
    same &= !strcmp(t.cell[row][col(&t, "kind")], "cusp") && num(&t, row, "q") == r->fold2p.cusp[u].q &&
            !strcmp(t.cell[row][col(&t, "q_name")], "f");
  CHECK_MSG(same, "events.csv rows differ from the stage's events");
  int nfold = 0, nns = 0, ncusp = 0, nhb = 0;
  double worst_hb = 0.0;
  for (int i = 0; i < t.nrow; i++) {
    const char *src = t.cell[i][col(&t, "source")], *kind = t.cell[i][col(&t, "kind")];
    ncusp += !strcmp(kind, "cusp");
    int is_hb = !strcmp(src, "hb");
    if (strcmp(src, "exact") && !is_hb) continue;
    /* the critical multiplier, recomputed here from the four */
    double best = INFINITY, ang = NAN;
    for (int k = 1; k <= 4; k++) {
      char re[16], im[16];
      snprintf(re, sizeof re, "mult%d_re", k);
      snprintf(im, sizeof im, "mult%d_im", k);
      double a = num(&t, i, re), b = num(&t, i, im);
      if (fabs(hypot(a, b) - 1.0) < fabs(best - 1.0)) best = hypot(a, b), ang = fabs(atan2(b, a));
    }
    CHECK(best == num(&t, i, "crit_abs"));
    /* hb: the monodromy by RK4 along the Fourier series (512 steps a period) */
    CHECK_NEAR(best, 1.0, is_hb ? 1e-5 : 1e-6);
    CHECK(isfinite(num(&t, i, "amp_xi")) && isfinite(num(&t, i, "xi0")));
    if (is_hb) {
      /* the same orbit as shooting's event of that kind: initial states agree */
      double d = INFINITY;
      for (int k = 0; k < t.nrow; k++) {
        if (strcmp(t.cell[k][col(&t, "source")], "exact") || strcmp(t.cell[k][col(&t, "kind")], kind)) continue;
        double dk = 0.0;
        const char *yc[] = {"xi0", "xi_dot0", "theta0", "theta_dot0"};
        for (int q = 0; q < 4; q++) dk = fmax(dk, fabs(num(&t, k, yc[q]) - num(&t, i, yc[q])));
        d = fmin(d, dk);
      }
      nhb++;
      worst_hb = fmax(worst_hb, d);
      continue;
    }
    if (!strcmp(kind, "fold")) {
      nfold++;
      CHECK(ang < 1e-6);
    }
    if (!strcmp(kind, "Neimark-Sacker")) {
      nns++;
      CHECK(ang > 0.1 && ang < M_PI - 0.1);
    }
  }
  printf("events.csv: %d rows; exact: %d folds, %d Neimark-Sacker with multipliers on the unit circle; %d cusp(s)\n",
         t.nrow, nfold, nns, ncusp);
  CHECK(nfold == 2 && nns == 2 && ncusp >= 1);
  /* a state on the orbit moves by ~1e-4 per 1e-8 of sigma1 near a fold (the branch is vertical there) */
  printf("events.csv: hb: %d events, their initial states within %.2g of shooting's\n", nhb, worst_hb);
  CHECK(nhb == 4 && worst_hb < 1e-3);
  /* harmonic balance's events against shooting's */
  for (int i = 0; i < t.nrow; i++) {
    if (strcmp(t.cell[i][col(&t, "source")], "hb")) continue;
    double best = INFINITY;
    for (int k = 0; k < t.nrow; k++)
      if (!strcmp(t.cell[k][col(&t, "source")], "exact") && !strcmp(t.cell[k][col(&t, "kind")], t.cell[i][col(&t, "kind")]))
        best = fmin(best, fabs(num(&t, k, "sigma1") - num(&t, i, "sigma1")));
    CHECK(best < 1e-6);
  }
  table_free(&t);
}

/* the exact response's amplitude of xi on every branch segment crossing sigma1 */
static int crossings(const analysis_out *ex, double sg, double *amp, int max) {
  int n = 0;
  for (int b = 0; b < ex->nbranch; b++)
    for (int j = 0; j + 1 < ex->br[b].n && n < max; j++) {
      double l0 = ex->br[b].sigma1[j], l1 = ex->br[b].sigma1[j + 1];
      if ((l0 - sg) * (l1 - sg) > 0 || l0 == l1) continue;
      amp[n++] = ex->br[b].a[j] + (sg - l0) / (l1 - l0) * (ex->br[b].a[j + 1] - ex->br[b].a[j]);
    }
  return n;
}

static void check_exact_at(const cp_case *c, const analysis_result *r, const char *dir) {
  table t, o;
  CHECK(table_read(dir, "exact_at.csv", &t) == 0);
  CHECK(table_read(dir, "exact_at_orbits.csv", &o) == 0);
  int n3 = 0, n42 = 0;
  for (int i = 0; i < t.nrow; i++) {
    double sg = num(&t, i, "sigma1"), y0[4] = {num(&t, i, "xi0"), num(&t, i, "xi_dot0"), num(&t, i, "theta0"),
                                               num(&t, i, "theta_dot0")};
    n3 += sg == -0.3;
    n42 += sg == -0.42;
    double amp[2], ph[2], d = return_error(c, sg, y0, amp, ph);
    CHECK_MSG(d < 1e-7, "exact_at orbit %d at sigma1 = %g returns to %.3g", i + 1, sg, d);
    CHECK(fabs(amp[0] - num(&t, i, "amp_xi")) < 1e-7);
    CHECK(num(&t, i, "residual") <= c->analysis.shoot_tol);
    CHECK((num(&t, i, "max_abs_multiplier") < 1.0) == (num(&t, i, "stable") == 1));
    /* on the exact response: some branch crossing has its amplitude */
    double a[8];
    int n = crossings(&r->out[ANALYSIS_EXACT], sg, a, 8), hit = 0;
    for (int k = 0; k < n; k++) hit |= fabs(a[k] - num(&t, i, "amp_xi")) < 2e-3 * (1 + a[k]);
    CHECK_MSG(hit, "exact_at orbit at %g (amp %g) is not on the exact response", sg, num(&t, i, "amp_xi"));
  }
  printf("exact_at.csv: %d orbits at sigma1 = -0.3 (inside the hysteresis interval), %d at -0.42; %d in all\n", n3,
         n42, t.nrow);
  CHECK(n3 == 3 && n42 == 1 && t.nrow == 3 + 1 + 1 + 3 + 1);
  /* the sampled orbits: 65 rows each (64 samples and the closing state), as sim_run gives them */
  CHECK(o.nrow == 65 * t.nrow);
  double worst = 0.0;
  for (int i = 0; i + 64 < o.nrow; i += 65) {
    double sg = num(&o, i, "sigma1"), y0[4] = {num(&o, i, "xi"), num(&o, i, "xi_dot"), num(&o, i, "theta"),
                                               num(&o, i, "theta_dot")};
    double tau[65], y[4 * 65];
    for (int k = 0; k < 65; k++) tau[k] = num(&o, i + k, "tau");
    CHECK(tau[0] == 0.0);
    CHECK_NEAR(tau[64], 2 * M_PI / (1 + sg), 1e-14);
    if (period_sim(c, 1 + sg, y0, tau, 65, y) != 0) continue;
    for (int k = 0; k < 65; k++) worst = fmax(worst, fabs(y[4 * k + 2] - num(&o, i + k, "theta")));
  }
  CHECK_MSG(worst < 1e-7, "exact_at_orbits.csv against sim_run: %.3g", worst);
  table_free(&t);
  table_free(&o);
}

/* sweep_up.csv, sweep_down.csv: the stage's doubles; where a sweep settled,
 * the orbit it settled on is one of the exact orbits at that sigma1
 * (exact_at.csv: time integration against shooting) */
static void check_sweeps(const analysis_result *r, const char *dir) {
  const analysis_out *sw = &r->out[ANALYSIS_SWEEPS];
  CHECK(sw->done && sw->nbranch == 2);
  table at;
  CHECK(table_read(dir, "exact_at.csv", &at) == 0);
  int settled = 0;
  double worst = 0.0;
  for (int d = 0; d < 2 && sw->nbranch == 2; d++) {
    table t;
    CHECK(table_read(dir, d ? "sweep_down.csv" : "sweep_up.csv", &t) == 0);
    CHECK(t.nrow == sw->br[d].n);
    for (int i = 0; i < t.nrow && i < sw->br[d].n; i++) {
      CHECK(num(&t, i, "sigma1") == sw->br[d].sigma1[i] && num(&t, i, "amp_xi") == sw->br[d].a[i] &&
            num(&t, i, "amp_theta") == sw->br[d].b[i]);
      if (num(&t, i, "converged") != 1) continue;
      double best = INFINITY;
      for (int k = 0; k < at.nrow; k++)
        if (num(&at, k, "sigma1") == sw->br[d].sigma1[i])
          best = fmin(best, fabs(num(&at, k, "amp_xi") - sw->br[d].a[i]) / num(&at, k, "amp_xi"));
      worst = fmax(worst, best);
      settled++;
    }
    table_free(&t);
  }
  printf("sweep_*.csv: %d settled points, on exact orbits to %.2g (relative, amp_xi)\n", settled, worst);
  CHECK(settled >= 2 && worst < 1e-6);
  table_free(&at);
}

static double grid_value(const cp_analysis_opts *a, int k) {
  return a->sigma1_min + (a->sigma1_max - a->sigma1_min) * k / (a->sigma1_points - 1);
}

/* 1 when row i's sigma1 is exactly one of the grid values, by the grid's formula */
static int on_grid(const cp_analysis_opts *a, const table *t, int i) {
  double s = num(t, i, "sigma1");
  int is_grid = 0;
  for (int k = 0; k < a->sigma1_points; k++) is_grid |= grid_value(a, k) == s;
  return is_grid;
}

static void check_off_grid(const cp_case *c, const analysis_result *r, const char *dir) {
  table t;
  CHECK(table_read(dir, "steady_paper34.csv", &t) == 0);
  const cp_analysis_opts *a = &c->analysis;
  double h = (a->sigma1_max - a->sigma1_min) / (a->sigma1_points - 1);
  int on = 0, off = 0, bad = 0;
  for (int i = 0; i < t.nrow; i++) {
    double s = num(&t, i, "sigma1");
    int is_grid = on_grid(a, &t, i);
    int flag = (int)num(&t, i, "off_grid");
    bad += flag == is_grid;
    if (flag) {
      off++;
      double dmin = INFINITY;
      const analysis_out *m = &r->out[ANALYSIS_PAPER34];
      for (int e = 0; e < m->nevent; e++) dmin = fmin(dmin, fabs(m->ev[e].sigma1 - s));
      bad += !(dmin < h);
    } else {
      on++;
    }
  }
  printf("steady_paper34.csv: %d grid rows, %d off-grid rows (near folds)\n", on, off);
  CHECK_MSG(bad == 0, "%d rows flagged wrongly", bad);
  CHECK(on > 0 && off > 0);
  table_free(&t);
  /* the modal branches: the flag says exactly whether sigma1 is a grid value */
  CHECK(table_read(dir, "steady_modal.csv", &t) == 0);
  on = off = bad = 0;
  for (int i = 0; i < t.nrow; i++) {
    int is_grid = on_grid(a, &t, i), flag = (int)num(&t, i, "off_grid");
    bad += flag == is_grid;
    on += !flag, off += flag;
  }
  printf("steady_modal.csv: %d grid rows, %d off-grid rows\n", on, off);
  CHECK_MSG(bad == 0, "%d modal rows flagged wrongly", bad);
  CHECK(t.nrow > 0);
  table_free(&t);
}

static void test_hysteresis(void) {
  char dir[] = "/tmp/test_outputs.XXXXXX", err[512];
  CHECK(mkdtemp(dir) != NULL);
  cp_group g;
  CHECK_MSG(load(CASE_TEXT, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase != 1) return;
  const cp_case *c = &g.cases[0];
  analysis_result r;
  CHECK_MSG(analysis_run(c, NULL, dir, &r, err, sizeof err) == 0, "%s", err);
  CHECK(r.out[ANALYSIS_EXACT].done && r.out[ANALYSIS_HB].done && r.out[ANALYSIS_EVENTS].done);
  check_exact_frc(c, &r, dir);
  check_events(&r, dir);
  check_exact_at(c, &r, dir);
  check_off_grid(c, &r, dir);
  check_sweeps(&r, dir);
  table t;
  CHECK(table_read(dir, "exact_frc.csv", &t) == 0);
  CHECK_STR_CONTAINS(t.label, "64 samples per period");
  table_free(&t);

  /* exact off: Newton from the linear response, the same orbit outside the hysteresis interval */
  double amp42 = NAN;
  CHECK(table_read(dir, "exact_at.csv", &t) == 0);
  for (int i = 0; i < t.nrow; i++)
    if (num(&t, i, "sigma1") == -0.42) amp42 = num(&t, i, "amp_xi");
  table_free(&t);
  analysis_result_free(&r);
  cp_case c2 = *c;
  c2.analysis.exact = 0;
  c2.analysis.hb = 0;
  c2.analysis.fold2p[0] = '\0';
  c2.analysis.exact_at_orbits = 0;
  CHECK_MSG(analysis_run(&c2, NULL, dir, &r, err, sizeof err) == 0, "%s", err);
  CHECK(table_read(dir, "exact_at.csv", &t) == 0);
  CHECK_STR_CONTAINS(t.label, "one orbit each");
  int n42 = 0;
  for (int i = 0; i < t.nrow; i++)
    if (num(&t, i, "sigma1") == -0.42) {
      n42++;
      CHECK_NEAR(num(&t, i, "amp_xi"), amp42, 1e-8);
      CHECK(!strcmp(t.cell[i][col(&t, "found_by")], "linear guess"));
    }
  CHECK(n42 == 1);
  table_free(&t);
  analysis_result_free(&r);
  group_free(&g);
  fs_remove_tree(dir);
}

/* ---- the keys ------------------------------------------------------------- */

static void test_keys(void) {
  char err[512];
  cp_group g;
  const char *bad[][2] = {
      {"analysis: {shoot_samples: 4}\n", "t.yaml:2:"},
      {"analysis: {shoot_rtol: 0}\n", "shoot_rtol"},
      {"analysis: {slowflow_rtol: 0.5}\n", "slowflow_rtol"},
      {"analysis: {exact_at: [0.1, -2]}\n", "exact_at"},
      {"analysis: {exact_at: 0.1}\n", "exact_at"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char text[256];
    snprintf(text, sizeof text, "parameters: {mu: 0.1, alpha: 15, K: 0.9}\n%s", bad[i][0]);
    int rc = load(text, &g, err, sizeof err);
    CHECK_MSG(rc != 0, "accepted: %s", bad[i][0]);
    if (rc == 0) group_free(&g);
    else CHECK_STR_CONTAINS(err, bad[i][1]);
  }
  /* defaults: the shooter's and the slow flow's former constants; exact_at empty */
  CHECK(load("parameters: {mu: 0.1, alpha: 15, K: 0.9}\n", &g, err, sizeof err) == 0);
  const cp_analysis_opts *a = &g.cases[0].analysis;
  CHECK(a->shoot_rtol == 1e-10 && a->shoot_atol == 1e-12 && a->shoot_tol == 1e-9 && a->shoot_samples == 128);
  CHECK(a->slowflow_rtol == 1e-10 && a->slowflow_atol == 1e-12 && a->n_exact_at == 0);
  group_free(&g);

  /* slowflow_rtol reaches the integration: a loose one moves the history by about its size */
  char dir[] = "/tmp/test_outputs_sf.XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  const char *base = "parameters: {omega1: 2.5, omega2: 2.1, c1: 0.02, c2: 0.03, M: 1, m: 0.1, f: 0.002, p: 0.98}\n"
                     "initial: {xi: 0.05, theta: 0.1}\ntime: {tau_end: 200, dtau: 1}\n"
                     "analysis: {exact: false, sigma1_points: 11, slowflow_rtol: [1.0e-10, 1.0e-5]}\n";
  CHECK_MSG(load(base, &g, err, sizeof err) == 0, "%s", err);
  double d = 0.0, amax = 0.0;
  if (g.ncase == 2) {
    analysis_result r[2];
    for (int k = 0; k < 2; k++)
      CHECK_MSG(analysis_run(&g.cases[k], NULL, k ? dir : NULL, &r[k], err, sizeof err) == 0, "%s", err);
    const analysis_history *h0 = &r[0].hist[SF_CORRECTED], *h1 = &r[1].hist[SF_CORRECTED];
    CHECK(h0->ok && h1->ok && h0->n == h1->n);
    for (size_t i = 0; i < h0->n && i < h1->n; i++)
      d = fmax(d, fabs(h0->u[4 * i] - h1->u[4 * i])), amax = fmax(amax, fabs(h0->u[4 * i]));
    printf("slow flow a(tau): rtol 1e-5 against 1e-10: %.3g (a up to %.3g)\n", d, amax);
    CHECK(d > 1e-9 * amax && d < 1e-2 * amax);
    char *s = slurp(dir, "slowflow_corrected.csv");
    CHECK_STR_CONTAINS(s, "rtol 1e-05");
    free(s);
    for (int k = 0; k < 2; k++) analysis_result_free(&r[k]);
  }
  group_free(&g);
  fs_remove_tree(dir);
}

/* ---- energy drift in meta.json ------------------------------------------- */

static double drift_at(const char *extra, double rtol, int *conserved, char *json, size_t jsz) {
  char text[512], err[512];
  snprintf(text, sizeof text,
           "parameters: {mu: 0.1, alpha: 15, K: 0.9%s}\ninitial: {xi: 0.1, theta: 1.0}\n"
           "time: {tau_end: 200, dtau: 0.1}\nsolver: {rtol: %g, atol: %g}\n",
           extra, rtol, rtol * 1e-2);
  cp_group g;
  if (load(text, &g, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return NAN;
  }
  cp_traj tr;
  cp_sim_stats st;
  double e0 = NAN, dmax = NAN, dend;
  const char *why;
  if (sim_trajectory(&g.cases[0], &tr, &st, err, sizeof err) == 0) {
    *conserved = meta_energy_drift(&g.cases[0], &tr, &e0, &dmax, &dend, &why);
    if (json) {
      char dir[] = "/tmp/test_outputs_meta.XXXXXX", path[600];
      CHECK(mkdtemp(dir) != NULL);
      snprintf(path, sizeof path, "%s/meta.json", dir);
      CHECK_MSG(meta_write(&g.cases[0], &st, &tr, path, err, sizeof err) == 0, "%s", err);
      char *s = slurp(dir, "meta.json");
      snprintf(json, jsz, "%s", s ? s : "");
      free(s);
      fs_remove_tree(dir);
    }
    traj_free(&tr);
  }
  group_free(&g);
  return dmax;
}

static void test_energy(void) {
  /* E = xi'^2/2 + mu cos(th) xi' th' + th'^2/(2 alpha) + xi^2/2 + (K^2/alpha)(1 - cos th): T + V of
   * docs/theory.md §1 over J l^2 omega1^2; conserved without damping and forcing (theta0 = 1 rad:
   * the cubic terms matter) */
  int cons = 0;
  char json[8192];
  double d6 = drift_at("", 1e-6, &cons, NULL, 0), d9 = drift_at("", 1e-9, &cons, NULL, 0),
         d12 = drift_at("", 1e-12, &cons, json, sizeof json);
  printf("energy drift over tau in [0, 200]: rtol 1e-6: %.3g, 1e-9: %.3g, 1e-12: %.3g\n", d6, d9, d12);
  CHECK(cons == 1);
  CHECK(d6 > d9 && d9 > d12 && d12 < 1e-9 && d6 < 1e-3);
  CHECK(d6 > 30 * d12);
  CHECK_STR_CONTAINS(json, "\"conserved\": true");
  CHECK_STR_CONTAINS(json, "\"max_rel_drift\": ");
  /* damped: E falls, so no drift is claimed */
  double dd = drift_at(", c1: 0.05", 1e-9, &cons, json, sizeof json);
  CHECK(cons == 0 && isnan(dd));
  CHECK_STR_CONTAINS(json, "\"conserved\": false");
}

int main(void) {
  cp_log_level = 0;
  test_csv_fmt();
  test_keys();
  test_energy();
  test_hysteresis();
  CHECK_DONE();
}
