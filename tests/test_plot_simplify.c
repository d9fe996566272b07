/* test_plot_simplify: curves simplified to a tolerance (plot.h,
 * pl_figure_set_simplify) against the same figure drawn with every vertex
 * the M4 decimation keeps (the way before):
 *   - SVG: the simplified path's vertices lie on the exact line; every
 *     exact vertex lies within the tolerance (0.01 pt, plus cairo's
 *     rounding to 1/256 pt) of the simplified line; a one-sample spike
 *     stays; a dense curve needs far fewer vertices;
 *   - PNG at 300 dpi: dense solid curves change no pixel by more than a few
 *     levels of 255 (a line edge moved by 0.02 pixel changes a pixel's
 *     coverage by 0.02 at most: 5 levels; round joins and crossing lines
 *     add to that), and few pixels at all; dashed curves a little more (a
 *     dash starts where the path length says, and a chord is shorter than
 *     the vertices it replaces). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "check.h"
#include "fs.h"
#include "plot.h"
#include "pngio.h"

#define N 4001

static char dir[256];
static double tau[N], y[3][N];

static const char *path_of(const char *name) {
  static char p[2][512];
  static int k = 0;
  k ^= 1;
  snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
  return p[k];
}

/* A beating signal like a time history: 4001 samples over a few hundred
 * points of width; series i in style i (0 solid, > 0 dashed) or all solid. */
static pl_figure *dense_figure(int dashed, int simplify) {
  pl_figure_opts o = pl_figure_defaults();
  o.width_mm = 85.0;
  o.height_mm = 55.0;
  char err[256];
  pl_figure *f = pl_figure_create(&o, err, sizeof err);
  CHECK_MSG(f != NULL, "%s", err);
  if (!f) return NULL;
  pl_figure_set_simplify(f, simplify);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  for (int i = 0; i < 3; i++) {
    pl_style st = pl_style_for(PL_BRIGHT, dashed ? i : 0);
    st.color = pl_palette_color(PL_BRIGHT, i);
    if (i == 0) st.color = (pl_rgb){1, 0, 0}; /* the SVG check finds it by colour */
    CHECK_MSG(pl_axes_add_series(a, tau, y[i], NULL, N, &st, NULL, err, sizeof err) == 0, "%s", err);
  }
  CHECK(pl_axes_set_labels(a, "<i>τ</i>", "<i>ξ</i>") == 0);
  return f;
}

static int save(pl_figure *f, const char *name, pl_format fmt) {
  char err[512];
  int rc = pl_figure_save(f, path_of(name), fmt, 300.0, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  return rc;
}

/* ---- SVG: the red curve's polylines ---------------------------------------- */

typedef struct {
  double x, y;
  int start; /* 1: a move-to (a new polyline) */
} vtx;

typedef struct {
  vtx *v;
  size_t n, cap;
} poly;

static void poly_add(poly *p, double x, double yy, int start) {
  if (buf_grow((void **)&p->v, &p->cap, p->n + 1, sizeof *p->v) != 0) abort();
  p->v[p->n++] = (vtx){x, yy, start};
}

/* Vertices of every path stroked pure red (cairo: style="...stroke:rgb(100%,0%,0%);..."). */
static void red_paths(const char *svg, poly *p) {
  for (const char *s = svg; (s = strstr(s, "<path")); s++) {
    const char *end = strchr(s, '>');
    const char *col = strstr(s, "stroke:rgb(100%,0%,0%);");
    const char *d = strstr(s, " d=\"");
    if (!end || !col || col > end || !d || d > end) continue;
    d += 4;
    int start = 0;
    while (*d && *d != '"') {
      if (*d == 'M' || *d == 'L') {
        start = *d == 'M';
        d++;
        continue;
      }
      char *e1, *e2;
      double x = strtod(d, &e1);
      if (e1 == d) {
        d++;
        continue;
      }
      double yy = strtod(e1, &e2);
      poly_add(p, x, yy, start);
      start = 0;
      d = e2;
    }
  }
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by) {
  double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot(px - ax - t * dx, py - ay - t * dy);
}

/* The largest distance of a vertex of p from line q (its polylines), each
 * vertex against q's segments from the last one matched on (a window of 160: more than the vertices a simplified segment replaces). */
static double near_line(const poly *p, const poly *q) {
  double worst = 0.0;
  size_t k = 0; /* q's segment (k, k+1) last matched */
  for (size_t i = 0; i < p->n; i++) {
    double best = INFINITY;
    size_t bk = k;
    for (size_t m = k; m + 1 < q->n && m < k + 160; m++) {
      if (q->v[m + 1].start) continue; /* no segment across a move-to */
      double d = seg_dist(p->v[i].x, p->v[i].y, q->v[m].x, q->v[m].y, q->v[m + 1].x, q->v[m + 1].y);
      if (d < best) best = d, bk = m;
    }
    k = bk;
    if (best > worst) worst = best;
  }
  return worst;
}

static char *slurp(const char *name) {
  char *buf = NULL, err[256];
  size_t n = 0;
  CHECK_MSG(fs_read_all(path_of(name), &buf, &n, err, sizeof err) == 0, "%s", err);
  return buf;
}

static void test_svg(void) {
  pl_figure *fe = dense_figure(0, 0), *fs = dense_figure(0, 1);
  if (!fe || !fs) return;
  save(fe, "exact.svg", PL_SVG);
  save(fs, "simple.svg", PL_SVG);
  char *se = slurp("exact.svg"), *ss = slurp("simple.svg");
  poly pe = {0}, ps = {0};
  if (se && ss) {
    red_paths(se, &pe);
    red_paths(ss, &ps);
  }
  CHECK_MSG(pe.n > 1000, "exact red path: %zu vertices", pe.n);
  /* far fewer vertices for the dense curve */
  CHECK_MSG(ps.n > 0 && 2 * ps.n < pe.n, "simplified %zu vertices, exact %zu", ps.n, pe.n);
  /* the simplified vertices lie on the exact line (they are data vertices;
   * not all of them are in the exact path: cairo itself merges segments
   * that are collinear in its 1/256 fixed point), and every exact vertex
   * lies within the tolerance of the simplified line, both near their own
   * place along it (segments searched from the last match on) */
  double on = near_line(&ps, &pe), worst = near_line(&pe, &ps);
  CHECK_MSG(on <= 2e-6, "a simplified vertex is %.3g pt off the exact line", on);
  /* cairo rounds every vertex to 1/256 pt: a point and the two ends of its
   * segment move by up to sqrt(2)/512 each */
  CHECK_MSG(worst <= 0.01 + 3 * M_SQRT2 / 512, "an exact vertex is %.4g pt off the simplified line (tolerance 0.01)",
            worst);
  printf("svg: %zu -> %zu vertices of a dense curve, largest offset %.4f pt\n", pe.n, ps.n, worst);
  free(se);
  free(ss);
  free(pe.v);
  free(ps.v);
  pl_figure_destroy(fe);
  pl_figure_destroy(fs);

  /* a one-sample spike on a flat line stays, and the flat line is two vertices */
  static double sx[201], sy[201];
  for (int i = 0; i <= 200; i++) sx[i] = i, sy[i] = i == 137 ? 1.0 : 0.0;
  pl_figure_opts o = pl_figure_defaults();
  char err[256];
  pl_figure *f = pl_figure_create(&o, err, sizeof err);
  CHECK_MSG(f != NULL, "%s", err);
  if (!f) return;
  pl_style st = pl_style_for(PL_BRIGHT, 0);
  st.color = (pl_rgb){1, 0, 0};
  pl_axes *a = pl_figure_axes(f, 0, 0);
  CHECK(pl_axes_add_series(a, sx, sy, NULL, 201, &st, NULL, err, sizeof err) == 0);
  pl_axes_set_ylim(a, -0.1, 1.1);
  save(f, "spike.svg", PL_SVG);
  double fr[4];
  CHECK(pl_axes_frame(a, fr) == 0);
  char *sv = slurp("spike.svg");
  poly p = {0};
  if (sv) red_paths(sv, &p);
  double ymin = 1e30;
  for (size_t i = 0; i < p.n; i++) ymin = fmin(ymin, p.v[i].y);
  /* y = 1 maps to 1/1.2 of the way up the frame */
  CHECK_NEAR(ymin, fr[1] + fr[3] * (0.1 / 1.2), 1e-3);
  CHECK_MSG(p.n == 5, "spike path has %zu vertices (want 5: ends, foot, tip, foot)", p.n);
  free(sv);
  free(p.v);
  pl_figure_destroy(f);
}

/* ---- PNG: pixel differences ------------------------------------------------ */

static void png_diff(const char *a, const char *b, int *maxd, double *frac) {
  uint8_t *pa = NULL, *pb = NULL;
  int wa, ha, wb, hb;
  char err[256];
  *maxd = 256;
  *frac = 1.0;
  CHECK_MSG(cp_png_read_rgb(path_of(a), &pa, &wa, &ha, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(cp_png_read_rgb(path_of(b), &pb, &wb, &hb, err, sizeof err) == 0, "%s", err);
  if (pa && pb && wa == wb && ha == hb) {
    long nd = 0;
    int m = 0;
    for (long i = 0; i < (long)wa * ha; i++) {
      int d = 0;
      for (int c = 0; c < 3; c++) {
        int v = abs((int)pa[3 * i + c] - (int)pb[3 * i + c]);
        if (v > d) d = v;
      }
      nd += d > 0;
      if (d > m) m = d;
    }
    *maxd = m;
    *frac = (double)nd / ((double)wa * ha);
  }
  free(pa);
  free(pb);
}

static void test_png(void) {
  for (int dashed = 0; dashed < 2; dashed++) {
    pl_figure *fe = dense_figure(dashed, 0), *fs = dense_figure(dashed, 1);
    if (!fe || !fs) return;
    save(fe, "exact.png", PL_PNG);
    save(fs, "simple.png", PL_PNG);
    int maxd;
    double frac;
    png_diff("exact.png", "simple.png", &maxd, &frac);
    printf("png 300 dpi, %s curves: largest channel difference %d of 255, %.2f %% of the pixels differ\n",
           dashed ? "dashed" : "solid", maxd, 100.0 * frac);
    if (dashed) {
      CHECK_MSG(maxd <= 48 && frac < 0.05, "dashed: max %d, %.3f of the pixels", maxd, frac);
    } else {
      CHECK_MSG(maxd <= 10 && frac < 0.03, "solid: max %d, %.3f of the pixels", maxd, frac);
    }
    pl_figure_destroy(fe);
    pl_figure_destroy(fs);
  }
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/cp_plot_simplify.XXXXXX");
  if (!mkdtemp(dir)) return 1;
  for (int i = 0; i < N; i++) {
    double t = 0.05 * i;
    tau[i] = t;
    for (int c = 0; c < 3; c++) {
      double K = 2.1 / (2.5 + 0.15 * c), env = 0.5 * (1 + cos((1 - K) * t * 0.5));
      y[c][i] = 0.04 * exp(-0.01 * t) * env * cos(t) + 0.01 * cos(1.02 * t) + 0.002 * c;
    }
  }
  test_svg();
  test_png();
  pl_shutdown();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (!getenv("KEEP") && system(cmd) != 0) return 1;
  CHECK_DONE();
}
