/* bench_plot: synthetic case set -> every figure type in PNG, SVG and PDF,
 * timed per figure (wall and CPU of the process: the helper threads' too)
 * and in total.  Also the demo: the figures it writes (default
 * build/demo/) are the ones to look at.
 *
 * usage: bench_plot [outdir] [dpi] [reps]   (reps: the least of that many runs each)
 *        bench_plot --job NEW OLD CASE.yaml [runs]
 *
 * --job: issue 12's one-figure job, `PROG -q plot CASE --formats png,pdf
 * --dpi 300 -o DIR` into a fresh DIR, run alternately by the two programs
 * (e.g. this build's cartpend and one built from main or v0.1.0); prints the
 * medians of wall and CPU (user + sys) seconds of each, new/old, and the
 * new wall against matplotlib's 0.78 s for the same figure (issue 12). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "figures.h"
#include "fs.h"
#include "log.h"

#define NCASE 3

/* Duffing-like response curve a(sigma1) as one ordered branch through its
 * two folds, stability from the direction of travel; b follows a. */
static size_t frc_branch(double kappa, double f, double c, size_t n, double *s, double *a,
                         double *b, unsigned char *st) {
  double amax = f / c;
  size_t m = 0;
  for (int side = 0; side < 2; side++) {
    for (size_t i = 0; i < n / 2; i++) {
      double u = (double)i / (double)(n / 2 - 1);
      /* cluster points near the peak where the curve turns fastest */
      double aa = side == 0 ? amax * (0.02 + 0.98 * sin(0.5 * M_PI * u))
                            : amax * (0.02 + 0.98 * sin(0.5 * M_PI * (1.0 - u)));
      double r = (f / (2 * aa)) * (f / (2 * aa)) - 0.25 * c * c;
      double sq = r > 0 ? sqrt(r) : 0.0;
      double sg = kappa * aa * aa + (side == 0 ? -sq : sq);
      if (fabs(sg) > 0.1) continue; /* the paper's window */
      s[m] = sg;
      a[m] = aa;
      b[m] = 0.8 * aa / (1.0 + 30.0 * s[m] * s[m]);
      m++;
    }
  }
  for (size_t i = 0; i < m; i++) {
    size_t j = i + 1 < m ? i + 1 : i, k = i > 0 ? i - 1 : i;
    double ds = s[j] - s[k];
    /* on the return side (a falling) the middle branch runs leftwards */
    st[i] = !(a[j] < a[k] && ds < 0.0);
  }
  return m;
}

/* CPU seconds (user + sys) of this process so far, or of its waited-for children. */
static double cpu_seconds(int who) {
  struct rusage u;
  if (getrusage(who, &u) != 0) return NAN;
  return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec + (double)u.ru_stime.tv_sec +
         1e-6 * (double)u.ru_stime.tv_usec;
}

static int cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_dbl);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* One run of the job by prog into a fresh out: its wall and CPU seconds.  0, or -1. */
static int job_once(const char *prog, const char *casefile, const char *out, double *wall, double *cpu) {
  fs_remove_tree(out);
  double c0 = cpu_seconds(RUSAGE_CHILDREN), t0 = cp_now();
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execl(prog, prog, "-q", "plot", casefile, "--formats", "png,pdf", "--dpi", "300", "-o", out, (char *)NULL);
    _exit(127);
  }
  int st;
  if (waitpid(pid, &st, 0) != pid) return -1;
  *wall = cp_now() - t0;
  *cpu = cpu_seconds(RUSAGE_CHILDREN) - c0; /* the waited-for children's sum: this one's share */
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    fprintf(stderr, "bench_plot: %s -q plot %s failed (status %d)\n", prog, casefile, st);
    return -1;
  }
  return 0;
}

#define JOB_MAX_RUNS 101
#define MPL_SECONDS 0.78 /* matplotlib drawing the same figure (issue 12) */

static int job_bench(const char *prog_new, const char *prog_old, const char *casefile, int runs) {
  static double w[2][JOB_MAX_RUNS], c[2][JOB_MAX_RUNS];
  const char *prog[2] = {prog_new, prog_old};
  char out[2][64];
  if (runs < 1 || runs > JOB_MAX_RUNS) runs = 11;
  for (int k = 0; k < 2; k++) snprintf(out[k], sizeof out[k], "/tmp/bench_plot_job.%d.%d", (int)getpid(), k);
  /* one untimed run each (page cache), then alternately */
  for (int k = 0; k < 2; k++)
    if (job_once(prog[k], casefile, out[k], &w[k][0], &c[k][0]) != 0) return 1;
  for (int i = 0; i < runs; i++)
    for (int k = 0; k < 2; k++)
      if (job_once(prog[k], casefile, out[k], &w[k][i], &c[k][i]) != 0) return 1;
  for (int k = 0; k < 2; k++) fs_remove_tree(out[k]);
  double mw[2], mc[2];
  for (int k = 0; k < 2; k++) {
    mw[k] = median(w[k], runs);
    mc[k] = median(c[k], runs);
  }
  printf("bench_plot --job: PROG -q plot %s --formats png,pdf --dpi 300, median of %d runs each, alternately\n",
         casefile, runs);
  printf("  %-6s %-40s wall %7.3f s  cpu %7.3f s\n", "new", prog_new, mw[0], mc[0]);
  printf("  %-6s %-40s wall %7.3f s  cpu %7.3f s\n", "old", prog_old, mw[1], mc[1]);
  printf("  new/old: wall %.2f, cpu %.2f\n", mw[0] / mw[1], mc[0] / mc[1]);
  printf("  against matplotlib's %.2f s: new %.1fx faster (goal >= 10x: %s), old %.1fx\n", MPL_SECONDS,
         MPL_SECONDS / mw[0], MPL_SECONDS / mw[0] >= 10.0 ? "met" : "missed", MPL_SECONDS / mw[1]);
  return 0;
}

int main(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--job")) {
    if (argc < 5) {
      fprintf(stderr, "usage: bench_plot --job NEW OLD CASE.yaml [runs]\n");
      return 2;
    }
    return job_bench(argv[2], argv[3], argv[4], argc > 5 ? atoi(argv[5]) : 11);
  }
  const char *outdir = argc > 1 ? argv[1] : CP_BENCH_DEMO_DIR;
  double dpi = argc > 2 ? atof(argv[2]) : 300.0;
  int reps = argc > 3 ? atoi(argv[3]) : 1; /* the least time of reps runs of each */
  if (reps < 1) reps = 1;
  char err[1024], base[1100];
  if (fs_mkdirs(outdir, err, sizeof err)) {
    fprintf(stderr, "bench_plot: %s\n", err);
    return 1;
  }
  fig_opts o;
  fig_opts_default(&o);
  o.dpi = dpi;

  /* synthetic time histories: beating of two modes, damped */
  size_t n = 4001;
  double *buf = malloc(sizeof(double) * n * 3 * NCASE * 4);
  if (!buf) return 1;
  fig_th_case th[NCASE];
  fig_mod_case md[NCASE];
  static const char *labels[NCASE] = {"<i>ω</i><sub>1</sub> = 2.5 s<sup>−1</sup>",
                                      "<i>ω</i><sub>1</sub> = 2.7 s<sup>−1</sup>",
                                      "<i>ω</i><sub>1</sub> = 2.8 s<sup>−1</sup>"};
  for (int c = 0; c < NCASE; c++) {
    double *tau = buf + (size_t)c * 7 * n, *xi = tau + n, *thv = xi + n;
    double *ma = thv + n, *mb = ma + n, *md_ = mb + n, *mg = md_ + n;
    double K = 2.1 / (2.5 + 0.15 * c);
    for (size_t i = 0; i < n; i++) {
      double t = 0.05 * (double)i;
      tau[i] = t;
      double env = 0.5 * (1 + cos((1 - K) * t * 0.5));
      xi[i] = 0.04 * exp(-0.01 * t) * env * cos(t) + 0.01 * cos(1.02 * t);
      thv[i] = 0.12 * exp(-0.008 * t) * (1 - env) * sin(K * t);
      ma[i] = 0.04 * exp(-0.01 * t) * env + 0.005 * c;
      mb[i] = 0.12 * exp(-0.008 * t) * (1 - env);
      md_[i] = 0.3 * sin(0.02 * t * (c + 1));
      mg[i] = 0.5 * cos(0.015 * t) - 0.2 * c;
    }
    th[c] = (fig_th_case){labels[c], n, tau, xi, thv};
    md[c] = (fig_mod_case){labels[c], n, tau, ma, mb, md_, mg};
  }

  /* synthetic frequency responses with folds, and an "exact" overlay */
  enum { NB = 600, NE = 80 };
  static double fs[NCASE][NB], fa[NCASE][NB], fb[NCASE][NB];
  static double es[NCASE][NE], ea[NCASE][NE], eb[NCASE][NE];
  static unsigned char fst[NCASE][NB], est[NCASE][NE];
  fig_branch br[NCASE], ex[NCASE];
  fig_frc_case fc[NCASE];
  double vl[NCASE][1];
  static const char *vlab[1] = {"lin. mode 1"};
  for (int c = 0; c < NCASE; c++) {
    size_t m = frc_branch(6.0 + 1.5 * c, 0.0025, 0.025, NB, fs[c], fa[c], fb[c], fst[c]);
    br[c] = (fig_branch){m, fs[c], fa[c], fb[c], fst[c]};
    size_t me = frc_branch(6.5 + 1.5 * c, 0.0026, 0.025, NE, es[c], ea[c], eb[c], est[c]);
    ex[c] = (fig_branch){me, es[c], ea[c], eb[c], est[c]};
    vl[c][0] = -0.085 + 0.03 * c;
    fc[c] = (fig_frc_case){labels[c], 1, &br[c], 1, &ex[c], 1, vl[c], vlab, 0, NULL, 0, NULL};
  }

  /* MMS vs exact: a slow phase drift */
  double *cx = malloc(sizeof(double) * n * 5);
  if (!cx) return 1;
  double *cxe = cx, *cxm = cx + n, *cte = cx + 2 * n, *ctm = cx + 3 * n;
  for (size_t i = 0; i < n; i++) {
    double t = th[0].tau[i];
    cxe[i] = 0.04 * exp(-0.01 * t) * cos(t);
    cxm[i] = 0.04 * exp(-0.0102 * t) * cos(1.0015 * t);
    cte[i] = 0.1 * exp(-0.008 * t) * sin(0.84 * t);
    ctm[i] = 0.1 * exp(-0.008 * t) * sin(0.8405 * t) + 1e-4 * sin(2 * t);
  }
  fig_compare_data cd = {"MMS (second order) vs exact: <i>ω</i><sub>1</sub> = 2.5 s<sup>−1</sup>",
                         n, th[0].tau, cxe, cxm, cte, ctm};

  struct {
    const char *name;
    double t, cpu;
  } res[8];
  int nres = 0, rc = 0;
  double t0, c0;
#define RUN(NAME, CALL)                                                   \
  do {                                                                    \
    if (fs_join(base, sizeof base, outdir, NAME)) return 1;               \
    res[nres].name = NAME;                                                \
    res[nres].t = res[nres].cpu = INFINITY;                               \
    for (int rep = 0; rep < reps; rep++) {                                \
      t0 = cp_now();                                                      \
      c0 = cpu_seconds(RUSAGE_SELF);                                      \
      if (CALL) {                                                         \
        fprintf(stderr, "bench_plot: %s: %s\n", NAME, err);               \
        rc = 1;                                                           \
      }                                                                   \
      res[nres].cpu = fmin(res[nres].cpu, cpu_seconds(RUSAGE_SELF) - c0); \
      res[nres].t = fmin(res[nres].t, cp_now() - t0);                     \
    }                                                                     \
    nres++;                                                               \
  } while (0)
  RUN("time_history", fig_time_history(th, NCASE, 100, 200, &o, base, err, sizeof err));
  RUN("modulation_amp", fig_modulation(md, NCASE, FIG_MOD_AMPLITUDES, "paper eq. (34)", &o, base, err, sizeof err));
  RUN("modulation_phase", fig_modulation(md, NCASE, FIG_MOD_PHASES, "corrected slow flow", &o, base, err, sizeof err));
  RUN("frc", fig_frc(fc, NCASE, "paper eq. (34)", &o, base, err, sizeof err));
  RUN("compare_log", fig_compare(&cd, 1, &o, base, err, sizeof err));
  RUN("compare_lin", fig_compare(&cd, 0, &o, base, err, sizeof err));
  double total = 0.0, ctotal = 0.0; /* of the six types */
  for (int i = 0; i < nres; i++) total += res[i].t, ctotal += res[i].cpu;

  /* a 10^6-point series, decimated for drawing */
  size_t big = 1000000;
  double *bt = malloc(sizeof(double) * big * 3);
  if (!bt) return 1;
  for (size_t i = 0; i < big; i++) {
    bt[i] = 200.0 * (double)i / (double)(big - 1);
    bt[big + i] = 0.05 * sin(bt[i]) * cos(0.08 * bt[i]);
    bt[2 * big + i] = 0.1 * cos(0.84 * bt[i]);
  }
  fig_th_case bc = {"10<sup>6</sup> points", big, bt, bt + big, bt + 2 * big};
  RUN("time_history_1e6", fig_time_history(&bc, 1, 100, 200, &o, base, err, sizeof err));

  printf("bench_plot: %d figure types x (png@%.0fdpi, svg, pdf) + csv into %s, least of %d run(s)\n", nres - 1,
         dpi, outdir, reps);
  for (int i = 0; i < nres; i++) printf("  %-18s %8.3f s wall %8.3f s cpu\n", res[i].name, res[i].t, res[i].cpu);
  printf("  %-18s %8.3f s wall %8.3f s cpu (all figure types, 3 cases each)\n", "total", total, ctotal);
  free(bt);
  free(cx);
  free(buf);
  pl_shutdown();
  return rc;
}
