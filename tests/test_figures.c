/* test_figures: the paper's figure types -> every requested format plus a
 * CSV holding exactly the plotted data; branches kept in order (folds),
 * stability as solid/dashed paths, and bad input refused with a message. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figures.h"
#include "fs.h"

static char outdir[1024];

static const char *base(const char *name) {
  static char p[1200];
  snprintf(p, sizeof p, "%s/%s", outdir, name);
  return p;
}

/* File bytes (NUL terminated) or NULL. */
static char *slurp(const char *b, const char *ext, size_t *n) {
  char path[1300], err[256];
  char *d = NULL;
  snprintf(path, sizeof path, "%s.%s", b, ext);
  if (fs_read_all(path, &d, n, err, sizeof err)) return NULL;
  return d;
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

static void check_outputs(const char *name, const char *header, int rows) {
  size_t n;
  const char *ext[3] = {"png", "svg", "pdf"};
  for (int i = 0; i < 3; i++) {
    char *d = slurp(base(name), ext[i], &n);
    CHECK_MSG(d && n > 1000, "%s.%s missing or tiny", name, ext[i]);
    free(d);
  }
  char *csv = slurp(base(name), "csv", &n);
  CHECK_MSG(csv != NULL, "%s.csv missing", name);
  if (!csv) return;
  CHECK_MSG(strncmp(csv, header, strlen(header)) == 0 && csv[strlen(header)] == '\n',
            "%s.csv header: %.80s", name, csv);
  CHECK_MSG(count_lines(csv) == rows + 1, "%s.csv: %d lines, want %d", name, count_lines(csv), rows + 1);
  free(csv);
}

/* Stroked paths of the SVG in colour c: solid ones and dashed ones. */
static void count_paths(const char *svg, pl_rgb c, int *solid, int *dashed) {
  for (const char *p = strstr(svg, "<path"); p; p = strstr(p + 1, "<path")) {
    const char *end = strchr(p, '>');
    const char *sty = strstr(p, "style=\"");
    if (!end || !sty || sty > end) continue;
    const char *col = strstr(sty, "stroke:rgb(");
    if (!col || col > end) continue;
    double r, g, b;
    if (sscanf(col, "stroke:rgb(%lf%%,%lf%%,%lf%%)", &r, &g, &b) != 3) continue;
    if (fabs(r / 100 - c.r) > 0.01 || fabs(g / 100 - c.g) > 0.01 || fabs(b / 100 - c.b) > 0.01) continue;
    const char *da = strstr(sty, "stroke-dasharray");
    if (da && da < end) (*dashed)++;
    else (*solid)++;
  }
}


/* Does segment (x0,y0)-(x1,y1) meet rectangle r = {x0, y0, x1, y1}?  (Its
 * own Liang-Barsky, independent of the plot module's.) */
static int seg_meets_box(const double r[4], double x0, double y0, double x1, double y1) {
  double t0 = 0.0, t1 = 1.0, dx = x1 - x0, dy = y1 - y0;
  double p[4] = {-dx, dx, -dy, dy}, q[4] = {x0 - r[0], r[2] - x0, y0 - r[1], r[3] - y0};
  for (int i = 0; i < 4; i++) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return 0;
      continue;
    }
    double t = q[i] / p[i];
    if (p[i] < 0.0) t0 = t > t0 ? t : t0;
    else t1 = t < t1 ? t : t1;
    if (t0 > t1) return 0;
  }
  return 1;
}

static int boxes_meet(const double a[4], const double b[4]) {
  return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

/* Stroked paths of the SVG in colour c (any dash). */
static int paths_in(const char *svg, pl_rgb c) {
  int solid = 0, dashed = 0;
  count_paths(svg, c, &solid, &dashed);
  return solid + dashed;
}

/* Filled paths of the SVG in colour c. */
static int fills_in(const char *svg, pl_rgb c) {
  int n = 0;
  for (const char *p = strstr(svg, "<path"); p; p = strstr(p + 1, "<path")) {
    const char *end = strchr(p, '>'), *f = strstr(p, "fill:rgb(");
    double r, g, b;
    if (!end || !f || f > end || sscanf(f, "fill:rgb(%lf%%,%lf%%,%lf%%)", &r, &g, &b) != 3) continue;
    n += fabs(r / 100 - c.r) < 0.01 && fabs(g / 100 - c.g) < 0.01 && fabs(b / 100 - c.b) < 0.01;
  }
  return n;
}

/* A 90 x 60 mm figure of one panel (NULL after a failed CHECK). */
static pl_figure *small_figure(void) {
  char err[256];
  pl_figure_opts po = pl_figure_defaults();
  po.width_mm = 90;
  po.height_mm = 60;
  pl_figure *pf = pl_figure_create(&po, err, sizeof err);
  CHECK_MSG(pf != NULL, "%s", err);
  return pf;
}

int main(void) {
  char err[1024];
  snprintf(outdir, sizeof outdir, "%s/test_figures_out", CP_BINARY_DIR);
  fs_remove_tree(outdir);
  CHECK_MSG(fs_mkdirs(outdir, err, sizeof err) == 0, "%s", err);
  fig_opts o;
  fig_opts_default(&o);
  o.dpi = 100; /* fast; sizes are checked in test_plot */

  /* time histories: 3 cases, samples to tau = 250; the CSV keeps tau <= 200 */
  enum { N = 2501 };
  static double tau[N], xi[3][N], th[3][N];
  for (int i = 0; i < N; i++) {
    tau[i] = 0.1 * i;
    for (int c = 0; c < 3; c++) {
      xi[c][i] = 0.05 * exp(-0.01 * tau[i]) * cos((1 + 0.05 * c) * tau[i]);
      th[c][i] = 0.1 * sin(0.84 * tau[i] + c);
    }
  }
  fig_th_case tc[3] = {{"<i>ω</i><sub>1</sub> = 2.5 s<sup>−1</sup>", N, tau, xi[0], th[0]},
                       {"c, with comma", N, tau, xi[1], th[1]},
                       {NULL, N, tau, xi[2], th[2]}};
  CHECK_MSG(fig_time_history(tc, 3, 100, 200, &o, base("th"), err, sizeof err) == 0, "%s", err);
  check_outputs("th", "case,tau,xi,theta_rad", 3 * 2001);
  size_t n;
  char *csv = slurp(base("th"), "csv", &n);
  CHECK_STR_CONTAINS(csv, "\nω1 = 2.5 s−1,0,0.05,"); /* markup flattened */
  CHECK_STR_CONTAINS(csv, "\n\"c, with comma\",");  /* quoted */
  CHECK_STR_CONTAINS(csv, "\ncase 3,");
  CHECK_STR_CONTAINS(csv, "\ncase 3,0.30000000000000004,"); /* 0.1 * 3 at full precision */
  free(csv);

  /* modulation: amplitudes, phases and both */
  static double ma[N], mb[N], md[N], mg[N];
  for (int i = 0; i < N; i++) {
    ma[i] = 0.04 * (1 + cos(0.03 * tau[i])) / 2;
    mb[i] = 0.1 * (1 - cos(0.03 * tau[i])) / 2;
    md[i] = 0.2 * sin(0.01 * tau[i]);
    mg[i] = 0.3 * cos(0.01 * tau[i]);
  }
  fig_mod_case mc[2] = {{"case A", N, tau, ma, mb, md, mg}, {"case B", N, tau, mb, ma, mg, md}};
  CHECK_MSG(fig_modulation(mc, 2, FIG_MOD_AMPLITUDES, "paper eq. (34)", &o, base("mod_a"), err,
                           sizeof err) == 0, "%s", err);
  check_outputs("mod_a", "case,tau,a,b", 2 * N);
  CHECK_MSG(fig_modulation(mc, 2, FIG_MOD_BOTH, "corrected slow flow", &o, base("mod_ab"), err,
                           sizeof err) == 0, "%s", err);
  check_outputs("mod_ab", "case,tau,a,b,delta_rad,gamma_rad", 2 * N);
  char *svg = slurp(base("mod_ab"), "svg", &n);
  CHECK(svg != NULL);
  free(svg);
  fig_mod_case bad = {"x", N, tau, ma, mb, NULL, NULL};
  CHECK(fig_modulation(&bad, 1, FIG_MOD_PHASES, "x", &o, base("mod_bad"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "lacks");

  /* frequency response: a folded branch (S-shape), unstable middle part */
  enum { NB = 300 };
  static double s1[NB], a1[NB], b1[NB];
  static unsigned char st[NB];
  for (int i = 0; i < NB; i++) {
    double u = (double)i / (NB - 1);           /* arclength-like parameter */
    a1[i] = 0.01 + 0.1 * u;
    s1[i] = 0.3 * (u - 0.5) - 2.0 * (u - 0.5) * (u - 0.5) * (u - 0.5) * 4; /* two folds */
    b1[i] = 0.5 * a1[i];
    double ds = 0.3 - 24.0 * (u - 0.5) * (u - 0.5);
    st[i] = ds > 0; /* unstable where the branch runs backwards */
  }
  int folds = 0;
  for (int i = 2; i < NB; i++) folds += (s1[i] - s1[i - 1]) * (s1[i - 1] - s1[i - 2]) < 0;
  CHECK(folds == 2);
  fig_branch br = {NB, s1, a1, b1, st};
  double vl[2] = {-0.05, 0.04};
  const char *vll[2] = {"<i>ω</i><sub>I</sub>", "<i>ω</i><sub>II</sub>"};
  fig_frc_case fc = {"<i>c</i><sub>1</sub> = 0.03", 1, &br, 1, &br, 2, vl, vll, 0, NULL, 0, NULL};
  CHECK_MSG(fig_frc(&fc, 1, "paper eq. (34)", &o, base("frc"), err, sizeof err) == 0, "%s", err);
  check_outputs("frc", "case,curve,branch,sigma1,a,b,stable", 2 * NB);
  /* the CSV keeps the branch order (folds), not sorted by sigma1 */
  csv = slurp(base("frc"), "csv", &n);
  if (csv) {
    char *p = strchr(csv, '\n') + 1;
    double prev2 = NAN, prev = NAN;
    int turns = 0;
    for (int i = 0; i < NB; i++) {
      char *q = p;
      for (int k = 0; k < 3; k++) q = strchr(q, ',') + 1;
      double v = strtod(q, NULL);
      if (i >= 2) turns += (v - prev) * (prev - prev2) < 0;
      prev2 = prev;
      prev = v;
      p = strchr(p, '\n') + 1;
    }
    CHECK_MSG(turns == 2, "CSV branch has %d turns, want 2 (not sorted)", turns);
  }
  free(csv);
  /* solid and dashed curve paths: the slow flow in the case colour, the
   * exact response in the next one (a single case) */
  svg = slurp(base("frc"), "svg", &n);
  if (svg) {
    for (int ci = 0; ci < 2; ci++) {
      int solid = 0, dashed = 0;
      count_paths(svg, pl_palette_color(PL_BRIGHT, ci), &solid, &dashed);
      /* 2 panels give one solid and one dashed each (+ legend sample, marker lines) */
      CHECK_MSG(dashed >= 2 && solid >= 2, "frc svg colour %d: %d solid, %d dashed", ci, solid, dashed);
    }
  }
  free(svg);

  /* folds, NS points and the sweeps: in the CSV at full precision, the
   * sweep's jump drawn as an arrow (a filled head in the sweep's colour) */
  fig_event evs[3] = {{FIG_EV_FOLD, 1, -0.1234567890123456, 0.05, 0.025},
                      {FIG_EV_NS, 1, 0.0987654321098765, 0.07, 0.035},
                      {FIG_EV_FOLD, 0, 0.0111111111111111, 0.03, NAN}};
  enum { NW = 40 };
  static double ws[NW], wa[NW], wb[NW];
  for (int i = 0; i < NW; i++) {
    ws[i] = -0.2 + 0.01 * i;
    wa[i] = i < 25 ? 0.02 + 0.004 * i : 0.03; /* one jump down after i = 24 */
    wb[i] = 0.5 * wa[i];
  }
  fig_branch wbr[2] = {{NW, ws, wa, wb, NULL}, {NW, ws, wb, wa, NULL}};
  fig_frc_case fe = {"events", 1, &br, 1, &br, 2, vl, vll, 3, evs, 1, wbr};
  CHECK_MSG(fig_frc(&fe, 1, "x", &o, base("frc_ev"), err, sizeof err) == 0, "%s", err);
  check_outputs("frc_ev", "case,curve,branch,sigma1,a,b,stable", 2 * NB + NW + 3);
  csv = slurp(base("frc_ev"), "csv", &n);
  if (csv) {
    const char *kind[3] = {"exact_fold", "exact_ns", "slow_flow_fold"};
    for (int k = 0; k < 3; k++) {
      char key[64];
      snprintf(key, sizeof key, "\nevents,%s,0,", kind[k]);
      const char *p = strstr(csv, key);
      CHECK_MSG(p != NULL, "no %s row", kind[k]);
      if (p) CHECK_MSG(strtod(p + strlen(key), NULL) == evs[k].sigma1, "%s sigma1 not at full precision", kind[k]);
    }
    CHECK_STR_CONTAINS(csv, "\nevents,sweep_up,1,-0.2,");
  }
  free(csv);
  svg = slurp(base("frc_ev"), "svg", &n);
  if (svg) {
    int solid = 0, dashed = 0, solid0 = 0, dashed0 = 0;
    count_paths(svg, pl_palette_color(PL_BRIGHT, 2), &solid, &dashed);
    char *plain = slurp(base("frc"), "svg", &n);
    if (plain) count_paths(plain, pl_palette_color(PL_BRIGHT, 2), &solid0, &dashed0);
    free(plain);
    /* the arrow's shaft in each panel (markers only otherwise) */
    CHECK_MSG(solid >= solid0 + 2, "sweep arrows: %d solid paths in its colour, %d without", solid, solid0);
  }
  free(svg);
  /* a sweep's points that did not settle (stable 0) are drawn open: 10 of
   * them -> 10 fewer filled markers in its colour per panel, 10 more white ones */
  {
    static unsigned char settled[NW];
    for (int i = 0; i < NW; i++) settled[i] = !(i >= 25 && i < 35);
    fig_branch wopen[1] = {{NW, ws, wa, wb, settled}};
    fig_frc_case fo1 = fe, fo0 = fe;
    fo1.sweep = wopen;
    fo0.sweep = wbr;
    fo1.nsweep = fo0.nsweep = 1;
    CHECK_MSG(fig_frc(&fo1, 1, "x", &o, base("frc_open"), err, sizeof err) == 0, "%s", err);
    CHECK_MSG(fig_frc(&fo0, 1, "x", &o, base("frc_closed"), err, sizeof err) == 0, "%s", err);
    char *sv1 = slurp(base("frc_open"), "svg", &n), *sv0 = slurp(base("frc_closed"), "svg", &n);
    if (sv1 && sv0) {
      pl_rgb sc = pl_palette_color(PL_BRIGHT, 2), white = {1, 1, 1};
      CHECK_MSG(fills_in(sv0, sc) - fills_in(sv1, sc) == 2 * 10, "filled sweep markers: %d settled-only, %d with 10 open",
                fills_in(sv0, sc), fills_in(sv1, sc));
      CHECK_MSG(fills_in(sv1, white) - fills_in(sv0, white) == 2 * 10 + 1, "white fills: %d, %d", fills_in(sv1, white),
                fills_in(sv0, white)); /* the legend's open key: one more */
    }
    free(sv1);
    free(sv0);
  }
  fig_frc_case fbad = fe;
  fbad.nsweep = 3;
  CHECK(fig_frc(&fbad, 1, "x", &o, base("frc_bad3"), err, sizeof err) == -1);
  fig_branch nob = {5, NULL, a1, b1, NULL};
  fig_frc_case bc = {"bad", 1, &nob, 0, NULL, 0, NULL, NULL, 0, NULL, 0, NULL};
  CHECK(fig_frc(&bc, 1, NULL, &o, base("frc_bad"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "lacks");
  CHECK(!fs_exists(base("frc_bad.png")));

  /* empty and all-NaN branches: a sensible figure, not an error */
  static double nanv[4] = {NAN, NAN, NAN, NAN};
  fig_branch eb[2] = {{0, s1, a1, b1, NULL}, {4, nanv, nanv, nanv, NULL}};
  fig_frc_case ec = {"empty", 2, eb, 0, NULL, 0, NULL, NULL, 0, NULL, 0, NULL};
  CHECK_MSG(fig_frc(&ec, 1, NULL, &o, base("frc_empty"), err, sizeof err) == 0, "%s", err);
  check_outputs("frc_empty", "case,curve,branch,sigma1,a,b,stable", 4);

  /* marker-line labels: two lines 0.002 apart and a curve across the top of
   * the panel (where a label goes first) -> both labelled, their boxes
   * apart and clear of the curve */
  {
    pl_figure *pf = small_figure();
    pl_axes *pa = pf ? pl_figure_axes(pf, 0, 0) : NULL;
    if (pa) {
      double lx[2] = {0.0, 1.0}, ly[2] = {0.93, 0.93};
      pl_style ls = pl_style_for(PL_BRIGHT, 0);
      pl_axes_set_xlim(pa, 0.0, 1.0);
      pl_axes_set_ylim(pa, 0.0, 1.0);
      CHECK(pl_axes_add_series(pa, lx, ly, NULL, 2, &ls, NULL, err, sizeof err) == 0);
      CHECK(pl_axes_add_vline(pa, 0.5, "linear <i>ω</i><sub>a</sub>", &ls, err, sizeof err) == 0);
      CHECK(pl_axes_add_vline(pa, 0.502, "linear <i>ω</i><sub>b</sub>", &ls, err, sizeof err) == 0);
      CHECK_MSG(pl_figure_save(pf, base("vlabels.svg"), PL_SVG, 100, err, sizeof err) == 0, "%s", err);
      double bx[4][4], fr[4];
      int nb = pl_axes_vline_label_boxes(pa, bx, 4);
      CHECK_MSG(nb == 2, "%d labels drawn, want 2", nb);
      CHECK(pl_axes_frame(pa, fr) == 0);
      double Yc = fr[1] + fr[3] * (1.0 - 0.93);
      for (int q = 0; q < nb; q++)
        CHECK_MSG(bx[q][1] > Yc + 0.5 || bx[q][3] < Yc - 0.5, "label %d [%g, %g] crosses the curve at y = %g", q,
                  bx[q][1], bx[q][3], Yc);
      if (nb == 2)
        CHECK_MSG(bx[0][2] <= bx[1][0] || bx[1][2] <= bx[0][0] || bx[0][3] <= bx[1][1] || bx[1][3] <= bx[0][1],
                  "label boxes overlap");
    }
    pl_figure_destroy(pf);
  }


  /* folds and NS points in their curve's colour: two cases, each with events
   * on its slow flow and its exact response -> each case's colour gains two
   * stroked markers per event (both panels), black gains nothing */
  {
    fig_branch br2 = br;
    fig_event e0[2] = {{FIG_EV_FOLD, 0, -0.02, 0.05, 0.025}, {FIG_EV_NS, 1, 0.03, 0.06, 0.03}};
    fig_event e1[1] = {{FIG_EV_FOLD, 1, 0.01, 0.04, 0.02}};
    fig_frc_case two[2] = {{"one", 1, &br, 1, &br, 0, NULL, NULL, 2, e0, 0, NULL},
                           {"two", 1, &br2, 1, &br2, 0, NULL, NULL, 1, e1, 0, NULL}};
    fig_frc_case none[2] = {two[0], two[1]};
    none[0].nevent = none[1].nevent = 0;
    CHECK_MSG(fig_frc(two, 2, "x", &o, base("frc_evcol"), err, sizeof err) == 0, "%s", err);
    CHECK_MSG(fig_frc(none, 2, "x", &o, base("frc_evnone"), err, sizeof err) == 0, "%s", err);
    char *sv = slurp(base("frc_evcol"), "svg", &n), *s0 = slurp(base("frc_evnone"), "svg", &n);
    CHECK(sv && s0);
    if (sv && s0) {
      for (int ci = 0; ci < 2; ci++) {
        pl_rgb col = pl_palette_color(PL_BRIGHT, ci);
        int want = 2 * (ci == 0 ? 2 : 1);
        CHECK_MSG(paths_in(sv, col) - paths_in(s0, col) == want, "case %d: %d marker paths in its colour, want %d", ci,
                  paths_in(sv, col) - paths_in(s0, col), want);
        for (int k = 0; k < (ci ? 1 : 2); k++) {
          pl_rgb evc = fig_frc_event_color(&o, two, 2, ci, (ci ? e1 : e0)[k].exact);
          CHECK(evc.r == col.r && evc.g == col.g && evc.b == col.b);
        }
      }
      pl_rgb black = {0, 0, 0};
      CHECK_MSG(paths_in(sv, black) == paths_in(s0, black), "black paths %d with events, %d without",
                paths_in(sv, black), paths_in(s0, black));
    }
    free(sv);
    free(s0);
    /* a single case: the exact response (and its events) in the next colour, the slow flow's in its own */
    pl_rgb x1 = fig_frc_event_color(&o, two, 1, 0, 1), x0 = fig_frc_event_color(&o, two, 1, 0, 0);
    pl_rgb p1 = pl_palette_color(PL_BRIGHT, 1), p0 = pl_palette_color(PL_BRIGHT, 0);
    CHECK(x1.r == p1.r && x1.g == p1.g && x0.r == p0.r && x0.b == p0.b);
    /* an exact response alone: in its case's colour */
    fig_frc_case ex_only = two[0];
    ex_only.nbranch = 0;
    pl_rgb xe = fig_frc_event_color(&o, &ex_only, 1, 0, 1);
    CHECK(xe.r == p0.r && xe.g == p0.g && xe.b == p0.b);
    CHECK_MSG(fig_frc(&ex_only, 1, "exact", &o, base("frc_exonly"), err, sizeof err) == 0, "%s", err);
  }

  /* marker-line labels among curves, markers and a legend (the paper's Fig. 10
   * crowding: three lines 0.01 apart where the curves peak): every label
   * drawn is clear of the curves' polylines, their markers, the other
   * labels and the legend, checked with this file's own geometry; a line
   * whose every place is covered is left without a label */
  {
    pl_figure *pf = small_figure();
    pl_axes *pa = pf ? pl_figure_axes(pf, 0, 0) : NULL;
    enum { NC = 3, NP = 201 };
    static double cx[NP], cy[NC][NP];
    for (int i = 0; i < NP; i++) {
      cx[i] = (double)i / (NP - 1);
      for (int k = 0; k < NC; k++) /* peaks near x = 0.5, up to y = 0.55 */
        cy[k][i] = 0.1 + 0.45 / (1.0 + 400.0 * (cx[i] - 0.48 - 0.02 * k) * (cx[i] - 0.48 - 0.02 * k));
    }
    double lines[5] = {0.49, 0.50, 0.51, 0.8, 0.2};
    if (pa) {
      pl_axes_set_xlim(pa, 0.0, 1.0);
      pl_axes_set_ylim(pa, 0.0, 1.0);
      for (int k = 0; k < NC; k++) {
        pl_style cs = pl_style_for(PL_BRIGHT, k);
        cs.marker = PL_MARK_CIRCLE;
        cs.marker_every = 10;
        CHECK(pl_axes_add_series(pa, cx, cy[k], NULL, NP, &cs, k == 0 ? "curve" : NULL, err, sizeof err) == 0);
      }
      /* a zigzag filling the top of the panel over x in [0.15, 0.25]: no clear place at 0.2 */
      static double zx[400], zy[400];
      for (int i = 0; i < 400; i++) zx[i] = 0.15 + 0.1 * i / 399.0, zy[i] = i % 2 ? 1.0 : 0.0;
      pl_style zs = pl_style_for(PL_BRIGHT, 4);
      CHECK(pl_axes_add_series(pa, zx, zy, NULL, 400, &zs, NULL, err, sizeof err) == 0);
      pl_style ls = pl_style_for(PL_BRIGHT, 0);
      ls.dash = PL_DASH_DOTTED;
      for (int k = 0; k < 5; k++) CHECK(pl_axes_add_vline(pa, lines[k], "linear <i>ω</i><sub>b</sub>", &ls, err, sizeof err) == 0);
      CHECK_MSG(pl_figure_save(pf, base("vlabels_crowd.svg"), PL_SVG, 100, err, sizeof err) == 0, "%s", err);
      double bx[8][4], fr[4], lg[4];
      int nb = pl_axes_vline_label_boxes(pa, bx, 8);
      CHECK(pl_axes_frame(pa, fr) == 0);
      int have_lg = pl_axes_legend_box(pa, lg) == 0;
      double lgb[4] = {lg[0], lg[1], lg[0] + lg[2], lg[1] + lg[3]};
      for (int k = 0; k < 4; k++) CHECK_MSG(pl_axes_vline_labelled(pa, k), "line %d at %g unlabelled", k, lines[k]);
      CHECK_MSG(!pl_axes_vline_labelled(pa, 4), "the line in the zigzag got a label");
      CHECK_MSG(nb == 4, "%d labels drawn, want 4", nb);
      for (int q = 0; q < nb; q++) {
        for (int r = 0; r < q; r++) CHECK_MSG(!boxes_meet(bx[q], bx[r]), "labels %d and %d overlap", q, r);
        CHECK_MSG(!have_lg || !boxes_meet(bx[q], lgb), "label %d under the legend", q);
        for (int k = 0; k < NC; k++)
          for (int i = 0; i < NP; i++) {
            double X = fr[0] + fr[2] * cx[i], Y = fr[1] + fr[3] * (1.0 - cy[k][i]);
            if (i > 0) {
              double Xp = fr[0] + fr[2] * cx[i - 1], Yp = fr[1] + fr[3] * (1.0 - cy[k][i - 1]);
              CHECK_MSG(!seg_meets_box(bx[q], Xp, Yp, X, Y), "label %d crosses curve %d at x = %g", q, k, cx[i]);
            }
            double rm = 0.5 * 3.5; /* the circle markers' radius */
            double grown[4] = {bx[q][0] - rm, bx[q][1] - rm, bx[q][2] + rm, bx[q][3] + rm};
            if (i % 10 == 0)
              CHECK_MSG(!(X > grown[0] && X < grown[2] && Y > grown[1] && Y < grown[3]), "label %d covers a marker of curve %d", q, k);
          }
      }
    }
    pl_figure_destroy(pf);
  }

  /* MMS vs exact, log and linear differences */
  static double xm[N], tm[N];
  for (int i = 0; i < N; i++) {
    xm[i] = xi[0][i] * (1 + 1e-3 * sin(tau[i]));
    tm[i] = th[0][i] + 1e-4;
  }
  fig_compare_data cd = {"MMS vs exact", N, tau, xi[0], xm, th[0], tm};
  CHECK_MSG(fig_compare(&cd, 1, &o, base("cmp_log"), err, sizeof err) == 0, "%s", err);
  check_outputs("cmp_log", "tau,xi_exact,xi_mms,xi_diff,theta_exact_rad,theta_mms_rad,theta_diff_rad", N);
  fig_compare_data cx = {NULL, N, tau, xi[0], xm, NULL, NULL};
  CHECK_MSG(fig_compare(&cx, 0, &o, base("cmp_lin"), err, sizeof err) == 0, "%s", err);
  check_outputs("cmp_lin", "tau,xi_exact,xi_mms,xi_diff", N);

  /* bad input */
  CHECK(fig_time_history(tc, 0, 100, 200, &o, base("none"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "no cases");
  fig_th_case nul = {"x", 10, tau, NULL, th[0]};
  CHECK(fig_time_history(&nul, 1, 100, 200, &o, base("none"), err, sizeof err) == -1);
  fig_opts none = o;
  none.formats = 0;
  CHECK(fig_time_history(tc, 1, 100, 200, &none, base("none"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "no figure format");
  fig_opts bigdpi = o;
  bigdpi.dpi = 1e5;
  CHECK(fig_time_history(tc, 1, 100, 200, &bigdpi, base("none"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "dpi");
  CHECK(!fs_exists(base("none.png")));
  fig_opts fo;
  CHECK(fig_opts_from("png,svg", 85, 0, 0, 600, &fo, err, sizeof err) == 0);
  CHECK(fo.formats == (PL_PNG | PL_SVG) && fo.width_mm == 85 && fo.dpi == 600 && fo.font_pt == 8);
  CHECK(fig_opts_from("png,jpeg", 0, 0, 0, 0, &fo, err, sizeof err) == -1);

  /* single column: the 2 x 2 figure still lays out */
  fig_opts narrow = o;
  narrow.width_mm = PL_WIDTH_SINGLE_MM;
  CHECK_MSG(fig_time_history(tc, 3, 100, 200, &narrow, base("th_single"), err, sizeof err) == 0,
            "%s", err);
  pl_shutdown();
  CHECK_DONE();
}
