/* plot_geom.c: data -> device coordinates, clipping, M4 decimation of long
 * series, and the hit counts that place legends and labels. */
#include "plot_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- geometry: mapping, decimation, clipping ----------------------------- */

double pli_map_x(const pl_axes *a, double x) {
  return a->px + (x - a->x0) / (a->x1 - a->x0) * a->pw;
}

double pli_map_y(const pl_axes *a, double y) {
  if (a->ylog) y = y > 0.0 ? log10(y) : NAN;
  return a->py + a->ph - (y - a->y0) / (a->y1 - a->y0) * a->ph;
}

/* Liang-Barsky: clip segment p->q to the rectangle; 0 if nothing is left. */
static int clip_segment(double r[4], double *x0, double *y0, double *x1, double *y1) {
  double dx = *x1 - *x0, dy = *y1 - *y0;
  double p[4] = {-dx, dx, -dy, dy};
  double q[4] = {*x0 - r[0], r[2] - *x0, *y0 - r[1], r[3] - *y0};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; i++) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return 0;
    } else {
      double t = q[i] / p[i];
      if (p[i] < 0.0) {
        if (t > t1) return 0;
        if (t > t0) t0 = t;
      } else {
        if (t < t0) return 0;
        if (t < t1) t1 = t;
      }
    }
  }
  double ax = *x0 + t0 * dx, ay = *y0 + t0 * dy;
  double bx = *x0 + t1 * dx, by = *y0 + t1 * dy;
  *x0 = ax;
  *y0 = ay;
  *x1 = bx;
  *y1 = by;
  return 1;
}

/* Distance from (px, py) to the segment (ax, ay)-(bx, by). */
static double seg_dist(double px, double py, double ax, double ay, double bx, double by) {
  double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  double t = l2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
  return hypot(px - ax - t * dx, py - ay - t * dy);
}

/* Put the held-back end vertex on the path and make it the new anchor. */
static void simp_emit(seg_sink *k) {
  int e = k->nq - 1;
  cairo_line_to(k->cr, k->qx[e], k->qy[e]);
  k->qx[0] = k->qx[e];
  k->qy[0] = k->qy[e];
  k->nq = 1;
}

/* The next vertex (x, y) of the polyline being drawn.  The vertices held
 * back since the anchor are dropped while the segment from the anchor to
 * the newest one passes within tol of each of them: every dropped vertex
 * then lies within tol of the drawn line, and the drawn line within tol of
 * the curve (the curve's part between two kept vertices runs within tol of
 * their segment from one end to the other).  Kept vertices are original
 * ones, so extrema that stick out by more than tol stay. */
static void simp_add(seg_sink *k, double x, double y) {
  if (k->nq == SIMP_MAX) simp_emit(k);
  for (int i = 1; i < k->nq; i++) {
    if (seg_dist(k->qx[i], k->qy[i], k->qx[0], k->qy[0], x, y) > k->tol) {
      simp_emit(k);
      break;
    }
  }
  k->qx[k->nq] = x;
  k->qy[k->nq] = y;
  k->nq++;
}

/* End the polyline being drawn: its last vertex onto the path. */
static void simp_flush(seg_sink *k) {
  if (k->nq > 1) cairo_line_to(k->cr, k->qx[k->nq - 1], k->qy[k->nq - 1]);
  k->nq = 0;
}

static void sink_segment(seg_sink *k, double rect[4], double ax, double ay, double bx, double by) {
  if (!clip_segment(rect, &ax, &ay, &bx, &by)) {
    k->have_last = 0;
    return;
  }
  if (k->cr && k->tol > 0.0) {
    if (!k->have_last || ax != k->lx || ay != k->ly) {
      simp_flush(k);
      cairo_move_to(k->cr, ax, ay);
      k->qx[0] = ax;
      k->qy[0] = ay;
      k->nq = 1;
    }
    simp_add(k, bx, by);
  } else if (k->cr) {
    if (!k->have_last || ax != k->lx || ay != k->ly) cairo_move_to(k->cr, ax, ay);
    cairo_line_to(k->cr, bx, by);
  } else {
    double cx0 = ax, cy0 = ay, cx1 = bx, cy1 = by;
    if (clip_segment(k->box, &cx0, &cy0, &cx1, &cy1)) k->hits++;
  }
  k->lx = bx;
  k->ly = by;
  k->have_last = 1;
}

typedef struct {
  double X, Y;
  int fl;
} dpt;

/* Walk series s in device space: M4 decimation per column of width colw
 * (first, min, max, last of each run of points in one column), NaN breaks,
 * and the segments of style want (0 stable, 1 unstable) go to the sink.  A
 * segment between points of different flags is split at its midpoint. */
void pli_walk_series(const pl_axes *a, const series *s, double colw, int want, seg_sink *k) {
  double rect[4] = {a->px - 1.0, a->py - 1.0, a->px + a->pw + 1.0, a->py + a->ph + 1.0};
  dpt prev = {0, 0, 0};
  int have_prev = 0, nb = 0;
  double bcol = 0.0;
  size_t imin = 0, imax = 0;
  dpt first = {0, 0, 0}, mn = {0, 0, 0}, mx = {0, 0, 0}, last = {0, 0, 0};
  size_t ifirst = 0, ilast = 0;
  k->have_last = 0;
  k->nq = 0;

  for (size_t i = 0; i <= s->n; i++) {
    int brk = 1;
    dpt c = {0, 0, 0};
    if (i < s->n) {
      double x = s->x[i], y = s->y[i];
      if (isfinite(x) && isfinite(y) && fabs(x) <= MAX_ABS && fabs(y) <= MAX_ABS) {
        c.X = pli_map_x(a, x);
        c.Y = pli_map_y(a, y);
        c.fl = s->flag ? (s->flag[i] != 0) : 0;
        brk = !(isfinite(c.X) && isfinite(c.Y));
      }
    }
    double col = brk ? 0.0 : floor(c.X / colw);
    /* flush the bucket on a break or a new column */
    if (nb > 0 && (brk || col != bcol)) {
      /* order the bucket's extreme points by index */
      int m = 0;
      size_t idx[4] = {ifirst, imin, imax, ilast};
      dpt pts[4] = {first, mn, mx, last};
      for (int u = 0; u < 4; u++) {
        int dup = 0;
        for (int w = 0; w < m; w++)
          if (idx[w] == idx[u]) dup = 1;
        if (dup) continue;
        idx[m] = idx[u];
        pts[m] = pts[u];
        m++;
      }
      for (int u = 1; u < m; u++)
        for (int w = u; w > 0 && idx[w - 1] > idx[w]; w--) {
          size_t ti = idx[w];
          idx[w] = idx[w - 1];
          idx[w - 1] = ti;
          dpt tp = pts[w];
          pts[w] = pts[w - 1];
          pts[w - 1] = tp;
        }
      for (int u = 0; u < m; u++) {
        dpt p = pts[u];
        if (have_prev) {
          if (prev.fl == p.fl) {
            if (p.fl == want) sink_segment(k, rect, prev.X, prev.Y, p.X, p.Y);
            else k->have_last = 0;
          } else {
            double mxp = 0.5 * (prev.X + p.X), myp = 0.5 * (prev.Y + p.Y);
            if (prev.fl == want) sink_segment(k, rect, prev.X, prev.Y, mxp, myp);
            else k->have_last = 0;
            if (p.fl == want) sink_segment(k, rect, mxp, myp, p.X, p.Y);
            else k->have_last = 0;
          }
        }
        prev = p;
        have_prev = 1;
      }
      nb = 0;
    }
    if (brk) {
      have_prev = 0;
      k->have_last = 0;
      continue;
    }
    if (nb == 0) {
      bcol = col;
      first = mn = mx = last = c;
      ifirst = imin = imax = ilast = i;
      nb = 1;
    } else {
      if (c.Y < mn.Y) {
        mn = c;
        imin = i;
      }
      if (c.Y > mx.Y) {
        mx = c;
        imax = i;
      }
      last = c;
      ilast = i;
      nb++;
    }
  }
  if (k->cr) simp_flush(k);
}


int pli_valid_y(const pl_axes *a, double y) {
  return isfinite(y) && fabs(y) <= MAX_ABS && (!a->ylog || y > 0.0);
}

int pli_valid_x(double x) { return isfinite(x) && fabs(x) <= MAX_ABS; }

void pli_panel_name(const pl_axes *a, char *out, size_t n) {
  snprintf(out, n, "panel (%c)", 'a' + a->row * a->fig->o.cols + a->col);
}

/* Data segments and marker lines crossing box b (pt). */
long pli_legend_hits(const pl_axes *a, const double b[4], double colw) {
  long hits = 0;
  for (int k = 0; k < a->ns; k++) {
    for (int want = 0; want < 2; want++) {
      seg_sink sk;
      memset(&sk, 0, sizeof sk);
      memcpy(sk.box, b, sizeof sk.box);
      pli_walk_series(a, &a->s[k], colw, want, &sk);
      hits += sk.hits;
    }
    if (a->s[k].st.width_pt == 0.0 || a->s[k].n < 2) {
      /* marker-only series: count the points inside */
      for (size_t i = 0; i < a->s[k].n; i++) {
        double X = pli_map_x(a, a->s[k].x[i]), Y = pli_map_y(a, a->s[k].y[i]);
        if (X >= b[0] && X <= b[2] && Y >= b[1] && Y <= b[3]) hits++;
      }
    }
  }
  for (int k = 0; k < a->nv; k++) {
    double X = pli_map_x(a, a->v[k].x);
    if (X >= b[0] - 2 && X <= b[2] + 2) hits += 5;
  }
  return hits;
}

long pli_vlabel_hits(const pl_axes *a, const double b[4], double colw, double X) {
  double pb[4] = {b[0] - 1.0, b[1] - 1.0, b[2] + 1.0, b[3] + 1.0}; /* line widths, antialiasing */
  long hits = 0;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (int want = 0; s->st.width_pt > 0.0 && want < 2; want++) {
      seg_sink sk;
      memset(&sk, 0, sizeof sk);
      memcpy(sk.box, pb, sizeof sk.box);
      pli_walk_series(a, s, colw, want, &sk);
      hits += 1000 * sk.hits;
    }
    if (s->st.marker == PL_MARK_NONE && s->st.width_pt > 0.0) continue;
    size_t every = s->st.marker_every > 0 ? (size_t)s->st.marker_every : (s->n + 39) / 40;
    double r = 0.5 * (s->st.marker_pt > 0 ? s->st.marker_pt : 1.0) + 1.0;
    for (size_t i = 0; i < s->n; i += every > 0 ? every : 1) {
      if (!pli_valid_x(s->x[i]) || !pli_valid_y(a, s->y[i])) continue;
      double Xm = pli_map_x(a, s->x[i]), Ym = pli_map_y(a, s->y[i]);
      hits += 1000 * (Xm >= b[0] - r && Xm <= b[2] + r && Ym >= b[1] - r && Ym <= b[3] + r);
    }
  }
  for (size_t k = 0; k < a->narr; k++) {
    const arrow *w = &a->arr[k];
    if (!pli_valid_y(a, w->y0) || !pli_valid_y(a, w->y1)) continue;
    double x0 = pli_map_x(a, w->x0), y0 = pli_map_y(a, w->y0), x1 = pli_map_x(a, w->x1), y1 = pli_map_y(a, w->y1);
    hits += 1000 * clip_segment(pb, &x0, &y0, &x1, &y1);
  }
  for (int k = 0; k < a->nv; k++) {
    double Xq = pli_map_x(a, a->v[k].x);
    hits += fabs(Xq - X) >= 0.5 && Xq >= b[0] - 1.0 && Xq <= b[2] + 1.0;
  }
  return hits;
}
