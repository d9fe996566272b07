/* test_case.c: case files: derived parameters, sweeps, and one test per
 * bad-input class (message with file:line:col, non-zero exit, nothing written). */
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "case.h"
#include "check.h"
#include "fs.h"
#include "log.h"
#include "outpath.h"

static char tmpdir[256];

static void write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  if (!fp) {
    perror(path);
    exit(1);
  }
  fputs(text, fp);
  fclose(fp);
}

static const char *case_path(const char *name, const char *text) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", tmpdir, name);
  write_file(path, text);
  return path;
}

/* Physical and paper forms both give eq. (5)'s set; mu*alpha = 3/2 always. */
static void test_derived(void) {
  char err[1024];
  cp_group g;
  const char *p = case_path("phys",
                            "# physical form\n"
                            "parameters: {M: 2.0, m: 0.6, l: 0.5, k: 40, b1: 0.2, b2: 0.01, F: 0.3, Omega: 4.0}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase == 1) {
    const cp_case *c = &g.cases[0];
    double J = 2.6, I = 0.6 * 0.25 / 3, w1 = sqrt(40 / J), w2 = sqrt(3 * 9.81 / (2 * 0.5));
    CHECK_NEAR(c->par.mu * c->par.alpha, 1.5, 1e-14);
    CHECK_NEAR(c->par.mu, 0.6 / (2 * J), 1e-15);
    CHECK_NEAR(c->par.alpha, 3 * J / 0.6, 1e-12);
    CHECK_NEAR(c->par.K, w2 / w1, 1e-14);
    CHECK_NEAR(c->par.c1, 0.2 / (J * w1), 1e-15);
    CHECK_NEAR(c->par.c2, 0.01 / (I * w1), 1e-14);
    CHECK_NEAR(c->par.f, 0.3 / (J * 0.5 * w1 * w1), 1e-15);
    CHECK_NEAR(c->par.p, 4.0 / w1, 1e-14);
    CHECK(c->physical && c->given == CP_GIVEN_PHYSICAL);
    CHECK(c->nwarn == 0);
  }
  group_free(&g);

  /* the paper's form: omega1, omega2, c1, c2 with M, m, f */
  p = case_path("paper", "parameters: {omega1: 2.5, omega2: 2.1, c1: 0.02, c2: 0.03, M: 1, m: 0.5, f: 0.01, p: 1.02}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase == 1) {
    const cp_case *c = &g.cases[0];
    CHECK_NEAR(c->par.K, 2.1 / 2.5, 1e-14);
    CHECK_NEAR(c->par.c1, 0.02, 1e-15);
    CHECK_NEAR(c->par.c2, 0.03, 1e-15);
    CHECK_NEAR(c->par.f, 0.01, 1e-15);
    CHECK_NEAR(c->par.p, 1.02, 1e-15);
    CHECK_NEAR(c->par.mu * c->par.alpha, 1.5, 1e-14);
    CHECK_NEAR(c->phys.omega1, 2.5, 1e-14);
    CHECK_NEAR(c->phys.omega2, 2.1, 1e-14);
    CHECK_NEAR(c->phys.l, 3 * 9.81 / (2 * 2.1 * 2.1), 1e-14);
  }
  group_free(&g);

  /* dimensionless with mu*alpha != 3/2: accepted, with a warning */
  p = case_path("dimless", "parameters: {mu: 0.05, alpha: 2, K: 0.7}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase == 1) {
    CHECK(g.cases[0].nwarn == 1);
    CHECK_STR_CONTAINS(g.cases[0].warn[0], "no physical cart-pendulum");
  }
  group_free(&g);
}

static void test_sweep(void) {
  char err[1024];
  cp_group g;
  const char *p = case_path("fig2",
                            "name: fig2\n"
                            "parameters:\n"
                            "  omega1: [2.5, 2.7, 2.8]   # a sweep\n"
                            "  omega2: 2.1\n  M: 1\n  m: 0.5\n"
                            "animation: {camera_eye: [0, 1, 3]}   # a vector, not a sweep\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  CHECK(g.ncase == 3);
  if (g.ncase == 3) {
    CHECK(!strcmp(g.cases[0].name, "fig2-omega1=2.5"));
    CHECK(!strcmp(g.cases[2].name, "fig2-omega1=2.8"));
    CHECK(!strcmp(g.cases[1].group, "fig2"));
    CHECK_STR_CONTAINS(g.cases[1].label, "2.7");
    CHECK_NEAR(g.cases[1].par.K, 2.1 / 2.7, 1e-14);
    CHECK_NEAR(g.cases[2].anim.cam_eye[1], 1.0, 0);
    CHECK(strlen(g.sha256) == 64);
  }
  group_free(&g);
  /* two sweep keys: their product */
  p = case_path("two", "parameters: {mu: 0.1, alpha: 15, K: [0.8, 0.9], c1: [0.01, 0.02, 0.03]}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  CHECK(g.ncase == 6);
  group_free(&g);
}

typedef struct {
  const char *name;
  const char *text;
  const char *line_col; /* ":line:col:" expected after the path */
  const char *msg;      /* expected in the message */
} bad_case;

static const bad_case BAD[] = {
    {"unknown", "parameters:\n  mu: 0.1\n  alpha: 15\n  K: 0.9\n  c11: 0.1\n", ":5:3:", "unknown key 'c11' in 'parameters' (did you mean 'c1'?)"},
    {"unknown_top", "paramters: {mu: 0.1}\n", ":1:1:", "did you mean 'parameters'?"},
    {"wrongtype", "parameters: {mu: 0.1, alpha: 15, K: fast}\n", ":1:37:", "'K': expected a number, got 'fast'"},
    {"missing_value", "parameters:\n  mu:\n  alpha: 15\n  K: 0.9\n", ":2:6:", "'mu': missing value"},
    {"missing_key", "parameters: {mu: 0.1, alpha: 15}\n", ":1:1:", "missing key 'K'"},
    {"nan", "parameters: {mu: 0.1, alpha: 15, K: .nan}\n", ":1:37:", "must be finite"},
    {"inf", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\ninitial: {theta: .inf}\n", ":2:18:", "must be finite"},
    {"neg_mass", "parameters: {M: -1, m: 0.5, l: 0.3, k: 10}\n", ":1:17:", "'M': must be positive"},
    {"zero_length", "parameters: {M: 1, m: 0.5, l: 0, k: 10}\n", ":1:31:", "'l': must be positive"},
    {"neg_stiffness", "parameters: {M: 1, m: 0.5, l: 0.3, k: -10}\n", ":1:39:", "'k': must be positive"},
    {"zero_tol", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nsolver: {rtol: 0}\n", ":2:16:", "'rtol': must be positive"},
    {"singular", "parameters: {mu: 0.5, alpha: 4, K: 0.9}\n", ":1:18:", "singular mass matrix"},
    {"outside", "output: ../../etc\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:9:", "outside the output folder"},
    {"absolute", "output: /tmp/x\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:9:", "outside the output folder"},
    {"mixed", "parameters: {mu: 0.1, alpha: 15, K: 0.9, omega1: 2.5}\n", ":1:", "mix the"},
    {"syntax", "parameters: {mu: 0.1, alpha: [15\n", ":", "YAML syntax error"},
    {"badenum", "model: tiny\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:8:", "expected 'full' or 'small-angle'"},
    /* issue 10's classes, one each (the corpus in tests/hostile/ has more) */
    {"dotname", "name: ..\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:7:", "starts with '.'"},
    {"reserved", "name: index\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:7:", "reserved"},
    {"outdot", "output: ./.\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:9:", "names the output folder itself"},
    {"sweepdup", "parameters: {mu: 0.1, alpha: 15, K: [0.9, 0.9]}\n", ":1:37:", "two sweep values give the same case"},
    {"overflow", "parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29],"
                 " c2: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29], f: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29]}\n", ":1:", "more than 20000 cases"},
    {"dupkey", "parameters:\n  mu: 0.1\n  alpha: 15\n  K: 0.9\n  mu: 0.2\n", ":5:3:", "key 'mu' given twice"},
    {"dupsection", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nparameters: {mu: 0.1}\n", ":2:1:", "given twice"},
    {"twodocs", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\n---\nparameters: {mu: 0.2}\n", ":2:1:", "second YAML document"},
    {"samples", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\ntime: {tau_end: 200, dtau: 1e-5}\n", ":2:28:", "max_samples"},
    {"sigmapts", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nanalysis: {sigma1_points: 1e9}\n", ":2:27:", "outside 2..100001"},
    {"pixels", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nanimation: {width: 8192, height: 8192}\n", ":2:20:", "pixels (8K UHD)"},
    {"dpi", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nfigures: {dpi: 5000}\n", ":2:16:", "outside 50..2400"},
    {"formats", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nfigures: {formats: \"png,gif\"}\n", ":2:20:", "expected 'png', 'svg' or 'pdf', got 'gif'"},
    {"backend", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nanimation: {backend: vulkan}\n", ":2:22:", "got 'vulkan'"},
    {"hardmax", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nanimation: {fps: 1e6, force: true}\n", ":2:18:", "hard limit"},
    {"deep", "parameters: {mu: 0.1, alpha: 15, K: [[[[[[[[[[[[[[[[[[[[0.9]]]]]]]]]]]]]]]]]]]]}\n", ":1:51:", "nesting deeper than 16"},
    {"nul", "output: \"a\\0b\"\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\n", ":1:9:", "NUL character inside a string"},
    {"utf8", "title: ok\nparameters: {mu: 0.1, alpha: 15, K: 0.9}\ndescription: caf\xc3\x28\n", ":3:17:", "invalid UTF-8"},
};

/* Each bad input: case_load names file:line:col, and the CLI exits 2 with
 * nothing written. */
static void test_bad(void) {
  for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
    char err[1024] = "";
    cp_group g;
    const char *p = case_path(BAD[i].name, BAD[i].text);
    int rc = case_load(p, &g, err, sizeof err);
    CHECK_MSG(rc == -1, "%s: accepted", BAD[i].name);
    char want[600];
    snprintf(want, sizeof want, "%s%s", p, BAD[i].line_col);
    CHECK_STR_CONTAINS(err, want);
    CHECK_STR_CONTAINS(err, BAD[i].msg);
    CHECK(g.ncase == 0 && g.cases == NULL);

    /* the command line: exit status 2, message on stderr, no output folder */
    char out[512], cmd[2048], log[512];
    snprintf(out, sizeof out, "%s/out_%s", tmpdir, BAD[i].name);
    snprintf(log, sizeof log, "%s/err_%s.txt", tmpdir, BAD[i].name);
    snprintf(cmd, sizeof cmd, "%s/cartpend -q simulate -o %s %s 2>%s", CP_BINARY_DIR, out, p, log);
    int st = system(cmd);
    CHECK_MSG(WIFEXITED(st) && WEXITSTATUS(st) == 2, "%s: exit status %d", BAD[i].name, WEXITSTATUS(st));
    struct stat sb;
    CHECK_MSG(stat(out, &sb) != 0, "%s: output folder was created", BAD[i].name);
    FILE *fp = fopen(log, "r");
    char line[1024] = "";
    if (fp) {
      if (!fgets(line, sizeof line, fp)) line[0] = '\0';
      fclose(fp);
    }
    CHECK_STR_CONTAINS(line, BAD[i].msg);
  }
}

/* README's key reference is the table's (every key documented, every
 * documented key exists): the text between the markers is regenerated and
 * compared. */
static void test_readme_keys(void) {
  char *md = NULL, *readme = NULL, err[512];
  size_t n = 0;
  CHECK(case_keys_markdown(&md) == 0);
  CHECK_MSG(fs_read_all(CP_SOURCE_DIR "/README.md", &readme, &n, err, sizeof err) == 0, "%s", err);
  if (md && readme) {
    const char *a = strstr(readme, "<!-- keys:begin -->\n"), *b = strstr(readme, "<!-- keys:end -->");
    CHECK_MSG(a && b && b > a, "README.md lacks the keys:begin/keys:end markers");
    if (a && b && b > a) {
      a += strlen("<!-- keys:begin -->\n");
      int same = (size_t)(b - a) == strlen(md) && !strncmp(a, md, (size_t)(b - a));
      CHECK_MSG(same, "README.md's key reference differs from the key table: paste `cartpend keys --markdown` "
                      "between its markers");
    }
  }
  /* every row is described and lies in a known section; bounds are ordered */
  size_t nk = 0;
  const cp_keydef *k = case_keys(&nk);
  CHECK(nk > 80);
  for (size_t i = 0; i < nk; i++) {
    CHECK_MSG(k[i].help && k[i].help[0], "%s.%s has no help text", k[i].section, k[i].key);
    CHECK_MSG(k[i].lo <= k[i].hi, "%s.%s: bounds reversed", k[i].section, k[i].key);
    if (md) {
      char cell[96];
      snprintf(cell, sizeof cell, "| `%s` |", k[i].key);
      CHECK_MSG(strstr(md, cell) != NULL, "%s missing from the reference", k[i].key);
    }
  }
  free(md);
  free(readme);
}

/* The defaults come from the table: case_defaults and case_anim_defaults
 * agree with it, and the renderer's defaults differ only in the time base. */
static void test_defaults(void) {
  cp_case c;
  cp_anim_opts a;
  case_defaults(&c);
  case_anim_defaults(&a);
  CHECK(c.tau1 == 200 && c.dtau == 0.1 && c.rtol == 1e-10 && c.max_steps == 500000 && c.max_samples == 1000000);
  CHECK(c.analysis.sigma1_points == 201 && c.analysis.sweep_points == 41 && c.analysis.a0 == -1);
  CHECK(c.anim.width == 1280 && c.anim.height == 720 && c.anim.fps == 25 && c.anim.time_in_tau == 1);
  CHECK(!strcmp(c.plot.formats, "png,svg,pdf") && c.plot.windows[1] == 200 && c.plot.dpi == 300);
  CHECK(c.phys.g == 9.81 && c.par.p == 1.0 && c.model == CP_MODEL_FULL && c.method == CP_METHOD_ADAMS);
  CHECK(a.width == c.anim.width && a.msaa == c.anim.msaa && a.bg[0] == c.anim.bg[0] && a.max_frames == c.anim.max_frames);
  CHECK(!a.enabled && a.fps == 30 && a.time_in_tau == 0 && a.t_end == 10);
}

/* model and solver.method sweep like numbers */
static void test_enum_sweep(void) {
  char err[1024];
  cp_group g;
  const char *p = case_path("esweep", "model: [full, small-angle]\nsolver: {method: [adams, bdf]}\n"
                                      "parameters: {mu: 0.1, alpha: 15, K: 0.9}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  CHECK(g.ncase == 4);
  if (g.ncase == 4) {
    CHECK(!strcmp(g.cases[3].name, "esweep-model=small-angle-method=bdf"));
    CHECK(g.cases[3].model == CP_MODEL_SMALL && g.cases[3].method == CP_METHOD_BDF);
    CHECK(g.cases[0].model == CP_MODEL_FULL && g.cases[0].method == CP_METHOD_ADAMS);
    CHECK(!strcmp(g.cases[2].sweep_key, "model") && !strcmp(g.cases[2].sweep_text, "small-angle"));
  }
  group_free(&g);
}

/* outpath: equal and nested folders found, neighbours that only share a
 * prefix ("a", "a-b") not; 4096 folders checked in a few milliseconds
 * (~65 MB of cases: kept below the run cap to keep the test light). */
static void test_outpath(void) {
  enum { NG = 16, NC = 256 };
  cp_group *g = calloc(NG, sizeof *g);
  char err[1024];
  CHECK(g != NULL);
  if (!g) return;
  for (int i = 0; i < NG; i++) {
    g[i].ncase = NC;
    g[i].cases = calloc(NC, sizeof(cp_case));
    snprintf(g[i].name, sizeof g[i].name, "g%03d", i);
    for (int k = 0; k < NC && g[i].cases; k++) {
      cp_case *c = &g[i].cases[k];
      snprintf(c->name, sizeof c->name, "g%03d-c=%d", i, k);
      snprintf(c->outdir, sizeof c->outdir, "%s", c->name);
      snprintf(c->source, sizeof c->source, "g%03d.yaml", i);
      c->name_line = 2, c->name_col = 7;
    }
  }
  /* a gross complexity guard, in CPU time so a loaded machine cannot fail it:
   * the old pairwise check needed minutes for 500 x 256 folders */
  clock_t t0 = clock();
  CHECK_MSG(outpath_check_groups(g, NG, err, sizeof err) == 0, "%s", err);
  double dt = (double)(clock() - t0) / CLOCKS_PER_SEC;
  CHECK_MSG(dt < 1.0, "%d folders took %.2f s of CPU", NG * NC, dt);
  /* "g000-c=1" and "g000-c=10": a shared prefix, not nested */
  snprintf(g[5].cases[7].outdir, sizeof g[5].cases[7].outdir, "g000-c=1");
  CHECK(outpath_check_groups(g, NG, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "as does case 'g000-c=1' (g000.yaml)");
  CHECK_STR_CONTAINS(err, "g005.yaml:2:7: case 'g005-c=7'");
  snprintf(g[5].cases[7].outdir, sizeof g[5].cases[7].outdir, "g000-c=1/sub");
  CHECK(outpath_check_groups(g, NG, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "inside the folder 'g000-c=1'");
  snprintf(g[5].cases[7].outdir, sizeof g[5].cases[7].outdir, "g000-c=1-x");
  CHECK_MSG(outpath_check_groups(g, NG, err, sizeof err) == 0, "%s", err);
  snprintf(g[9].name, sizeof g[9].name, "g003");
  CHECK(outpath_check_groups(g, NG, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "case name 'g003' is also used by");
  for (int i = 0; i < NG; i++) free(g[i].cases);
  free(g);

  /* OUT: missing or a folder for simulate; for run also empty or a report */
  char out[300], file[400], cmd[400];
  snprintf(out, sizeof out, "%s/outp", tmpdir);
  CHECK(outpath_check_out(out, 1, err, sizeof err) == 0);
  CHECK(mkdir(out, 0777) == 0);
  CHECK(outpath_check_out(out, 1, err, sizeof err) == 0);
  snprintf(file, sizeof file, "%s/mine.txt", out);
  write_file(file, "mine");
  CHECK(outpath_check_out(out, 0, err, sizeof err) == 0);
  CHECK(outpath_check_out(out, 1, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "not a cartpend report");
  snprintf(file, sizeof file, "%s/" CP_REPORT_MARKER, out);
  write_file(file, "");
  CHECK(outpath_check_out(out, 1, err, sizeof err) == 0);
  snprintf(file, sizeof file, "%s/mine.txt", out);
  CHECK(outpath_check_out(file, 0, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "exists and is not a folder");
  snprintf(cmd, sizeof cmd, "rm -rf %s", out);
  CHECK(system(cmd) == 0);
}

/* the loader from memory: the same answers as from a file, and a buffer
 * need not end in NUL */
static void test_buffer(void) {
  char err[1024];
  cp_group g;
  const char text[] = "parameters: {mu: 0.1, alpha: 15, K: [0.8, 0.9]}XXXX";
  CHECK_MSG(case_load_buffer("mem.yaml", text, sizeof text - 5, &g, err, sizeof err) == 0, "%s", err);
  CHECK(g.ncase == 2 && !strcmp(g.cases[1].name, "mem-K=0.9"));
  group_free(&g);
  CHECK(case_load_buffer("mem.yaml", text, sizeof text - 1, &g, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "mem.yaml:1:");
}

/* command-line overrides: the rows' bounds and words, and the figure size
 * they give each case */
static void test_options(void) {
  char err[1024];
  cp_group g;
  const char *p = case_path("opts", "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nfigures: {width_mm: 175, height_mm: 100}\n");
  CHECK_MSG(case_load(p, &g, err, sizeof err) == 0, "%s", err);
  CHECK(case_check_options(&g, 1, "", 0, 0, "", err, sizeof err) == 0);
  CHECK(case_check_options(&g, 1, "svg, pdf", 600, 85, "egl", err, sizeof err) == 0);
  CHECK(case_check_options(&g, 1, "png,tiff", 0, 0, "", err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "--formats: expected 'png', 'svg' or 'pdf', got 'tiff'");
  CHECK(case_check_options(&g, 1, NULL, 49, 0, NULL, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "--dpi: 49 is outside 50..2400");
  CHECK(case_check_options(&g, 1, NULL, 0, 1001, NULL, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "--width: 1001 is outside 10..1000 mm");
  CHECK(case_check_options(&g, 1, NULL, 0, 0, "OSMesa", err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "--backend:");
  /* 175 x 100 mm at 2400 dpi: 16535 x 9449 = 156 Mpixel > 120 */
  CHECK(case_check_options(&g, 1, NULL, 2400, 0, NULL, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "16535 x 9449 pixels");
  /* a width override drops height_mm (the aspect decides): 175 x 131 mm at 2000 dpi = 12.9 k x 10.3 k px */
  CHECK(case_check_options(&g, 1, NULL, 2000, 175, NULL, err, sizeof err) != 0);
  CHECK(case_check_options(&g, 1, NULL, 1800, 175, NULL, err, sizeof err) == 0);
  group_free(&g);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/cp_test_case.XXXXXX");
  if (!mkdtemp(tmpdir)) return 1;
  test_derived();
  test_sweep();
  test_bad();
  test_readme_keys();
  test_defaults();
  test_enum_sweep();
  test_outpath();
  test_buffer();
  test_options();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd) != 0) return 1;
  CHECK_DONE();
}
