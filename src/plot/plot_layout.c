/* plot_layout.c: data limits, ticks that fit, margins shared per row and
 * column, legend corners and the colour bar's strip. */
#include "plot_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "ticks.h"

/* The caller's ticks inside [lo, hi] that fit length len (pt): every k-th
 * labelled (k = 1, 2, 5, 10, ...) so neighbours are at least `need` pt
 * apart (plus the label width when tc is given, an x axis), the rest minor. */
static int fixed_fit(const fixed_ticks *ft, pl_ticks *out, double len, double lo, double hi,
                     textctx *tc, double need) {
  static const int steps[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000};
  double wmax = 0.0;
  if (tc) {
    for (int i = 0; i < ft->n; i++) {
      double w, h;
      if (pli_text_size(tc, ft->label[i], tc->font_pt, &w, &h)) return -2;
      if (w > wmax) wmax = w;
    }
  }
  int k = steps[0];
  for (size_t s = 0; s < sizeof steps / sizeof steps[0]; s++) {
    k = steps[s];
    int nlab = 0;
    double last = NAN, gap = INFINITY;
    for (int i = 0; i < ft->n; i += k) {
      if (ft->v[i] < lo || ft->v[i] > hi) continue;
      double X = len * (ft->v[i] - lo) / (hi - lo);
      if (!isnan(last) && X - last < gap) gap = X - last;
      last = X;
      nlab++;
    }
    if (nlab <= PL_MAX_TICKS && gap >= wmax + need) break;
  }
  memset(out, 0, sizeof *out);
  for (int i = 0; i < ft->n; i++) {
    if (ft->v[i] < lo || ft->v[i] > hi) continue;
    if (i % k == 0 && out->n < PL_MAX_TICKS) {
      out->v[out->n] = ft->v[i];
      memcpy(out->label[out->n], ft->label[i], PL_LABEL_MAX);
      out->n++;
    } else if (out->nminor < PL_MAX_MINOR) {
      out->minor[out->nminor++] = ft->v[i];
    }
  }
  return 0;
}

/* The colour bar's ticks and the width of its strip (f->cbar.w). */
int pli_cbar_measure(textctx *tc, pl_figure *f, char *err, size_t errsz) {
  f->cbar.w = 0.0;
  if (!f->cbar.cmap) return 0;
  double fs = f->o.font_pt, bar = 1.2 * fs;
  if ((f->cbar.integer ? pl_ticks_integer_max : pl_ticks_linear_max)(f->cbar.lo, f->cbar.hi, 6, &f->cbar.t)) {
    cp_errf(err, errsz, "colour bar: no ticks for [%g, %g]", f->cbar.lo, f->cbar.hi);
    return -1;
  }
  double wl = 0.0, w, h;
  for (int i = 0; i < f->cbar.t.n; i++) {
    if (pli_text_size(tc, f->cbar.t.label[i], fs, &w, &h)) return -1;
    if (w > wl) wl = w;
  }
  double need = bar + TICK_LEN + PAD + wl;
  if (f->cbar.label) {
    if (pli_text_size(tc, f->cbar.label, fs, &w, &h)) return -1;
    need += PAD + h;
  }
  if (f->cbar.missing) {
    if (pli_text_size(tc, f->cbar.missing, 0.92 * fs, &w, &h)) return -1;
    if (bar + PAD + w > need) need = bar + PAD + w;
  }
  f->cbar.w = CB_GAP + need + 2.0;
  if (f->cbar.w > 0.4 * f->W) {
    cp_errf(err, errsz, "figure too small: the colour bar needs %.0f of %.0f pt width", f->cbar.w,
            f->W);
    return -1;
  }
  return 0;
}

/* ---- limits --------------------------------------------------------------- */

/* Data limits of a panel: automatic ends from its finite data (x exact, y
 * padded by 5%), fixed ends as given.  Returns 0 or -1 + err. */
int pli_axes_limits(pl_axes *a, char *err, size_t errsz) {
  char name[32];
  pli_panel_name(a, name, sizeof name);
  for (int i = 0; i < 2; i++) {
    if (isinf(a->xlim[i]) || isinf(a->ylim[i]) || (!isnan(a->ylim[i]) && a->ylog && !(a->ylim[i] > 0))) {
      cp_errf(err, errsz, "%s: axis limit is infinite or not positive on a log axis", name);
      return -1;
    }
  }
  if (!isnan(a->xlim[0]) && !isnan(a->xlim[1]) && !(a->xlim[0] < a->xlim[1])) {
    cp_errf(err, errsz, "%s: x limits [%g, %g] are not increasing", name, a->xlim[0], a->xlim[1]);
    return -1;
  }
  if (!isnan(a->ylim[0]) && !isnan(a->ylim[1]) && !(a->ylim[0] < a->ylim[1])) {
    cp_errf(err, errsz, "%s: y limits [%g, %g] are not increasing", name, a->ylim[0], a->ylim[1]);
    return -1;
  }
  /* x: exact data range of the points that can be drawn */
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (size_t i = 0; i < s->n; i++) {
      /* a log axis's non-positive y still spans x (e.g. a zero error at tau = 0) */
      if (!pli_valid_x(s->x[i]) || !isfinite(s->y[i])) continue;
      if (s->x[i] < lo) lo = s->x[i];
      if (s->x[i] > hi) hi = s->x[i];
    }
  }
  a->has_data = lo <= hi || a->cells.nx > 0;
  if (!isnan(a->xlim[0])) lo = a->xlim[0];
  if (!isnan(a->xlim[1])) hi = a->xlim[1];
  if (!(lo < hi)) {
    if (!a->has_data && isnan(a->xlim[0]) && isnan(a->xlim[1])) {
      lo = 0.0;
      hi = 1.0;
    } else {
      pl_range_pad(&lo, &hi, 0.0);
    }
  }
  a->x0 = lo;
  a->x1 = hi;
  /* y: range of the points inside the x window, padded */
  double ylo = INFINITY, yhi = -INFINITY;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (size_t i = 0; i < s->n; i++) {
      if (!pli_valid_x(s->x[i]) || !pli_valid_y(a, s->y[i])) continue;
      if (s->x[i] < a->x0 || s->x[i] > a->x1) continue;
      double y = a->ylog ? log10(s->y[i]) : s->y[i];
      if (y < ylo) ylo = y;
      if (y > yhi) yhi = y;
    }
  }
  int auto_lo = isnan(a->ylim[0]), auto_hi = isnan(a->ylim[1]);
  if (ylo <= yhi) {
    double plo = ylo, phi = yhi;
    pl_range_pad(&plo, &phi, 0.05);
    ylo = plo;
    yhi = phi;
  } else {
    ylo = a->ylog ? 0.0 : 0.0;
    yhi = 1.0;
  }
  if (!auto_lo) ylo = a->ylog ? log10(a->ylim[0]) : a->ylim[0];
  if (!auto_hi) yhi = a->ylog ? log10(a->ylim[1]) : a->ylim[1];
  if (!(ylo < yhi)) pl_range_pad(&ylo, &yhi, 0.0);
  if (a->ylog) {
    /* decades a double can hold */
    if (ylo < -300.0) ylo = -300.0;
    if (yhi > 300.0) yhi = 300.0;
    if (!(ylo < yhi)) {
      ylo = -300.0;
      yhi = 300.0;
    }
  }
  a->y0 = ylo;
  a->y1 = yhi;
  return 0;
}

/* ---- layout --------------------------------------------------------------- */

typedef struct {
  double cx, cy, cw, ch; /* cell (pt) */
} cell;

/* y ticks that fit the panel height ph (labels of height lh). */
static int fit_yticks(pl_axes *a, double ph, double lh) {
  if (a->fyt.n > 0) return fixed_fit(&a->fyt, &a->yt, ph, a->y0, a->y1, NULL, 1.5 * lh);
  if (a->ylog) return pl_ticks_log(pow(10.0, a->y0), pow(10.0, a->y1), &a->yt);
  for (int maxn = 10; maxn >= 2; maxn--) {
    if (pl_ticks_linear_max(a->y0, a->y1, maxn, &a->yt)) return -1;
    double sp = ph * a->yt.step / (a->y1 - a->y0);
    if (sp >= 1.5 * lh) return 0;
  }
  return 0;
}

/* x ticks whose labels do not collide in width pw. */
static int fit_xticks(textctx *tc, pl_axes *a, double pw) {
  if (a->fxt.n > 0) return fixed_fit(&a->fxt, &a->xt, pw, a->x0, a->x1, tc, 0.8 * tc->font_pt);
  for (int maxn = 10; maxn >= 2; maxn--) {
    if (pl_ticks_linear_max(a->x0, a->x1, maxn, &a->xt)) return -1;
    double wmax = 0.0;
    for (int i = 0; i < a->xt.n; i++) {
      double w, h;
      if (pli_text_size(tc, a->xt.label[i], tc->font_pt, &w, &h)) return -2;
      if (w > wmax) wmax = w;
    }
    double sp = pw * a->xt.step / (a->x1 - a->x0);
    if (sp >= wmax + 0.8 * tc->font_pt) return 0;
  }
  return 0;
}

/* The largest width of the y tick labels. */
static int ytick_width(textctx *tc, const pl_axes *a, double *wmax) {
  *wmax = 0.0;
  for (int i = 0; i < a->yt.n; i++) {
    double w, h;
    if (pli_text_size(tc, a->yt.label[i], tc->font_pt, &w, &h)) return -1;
    if (w > *wmax) *wmax = w;
  }
  return 0;
}

/* The error of a panel that does not fit: -1. */
static int too_small(const pl_axes *a, const char *dim, double got, double need, char *err, size_t errsz) {
  char name[32];
  pli_panel_name(a, name, sizeof name);
  cp_errf(err, errsz, "figure too small: %s would be %.0f pt %s (need %.0f); "
          "enlarge the figure or reduce font_pt", name, got, dim, need);
  return -1;
}

/* Lay out all panels of f below height top: margins shared per row/column
 * so the frames line up, ticks fitted to the space.  Returns 0 or -1. */
int pli_layout_all(pl_figure *f, textctx *tc, double top, char *err, size_t errsz) {
  int R = f->o.rows, C = f->o.cols;
  double fs = f->o.font_pt;
  double wdig, hx, hl;
  if (pli_text_size(tc, "0123456789", fs, &wdig, &hx)) return -1;
  if (pli_text_size(tc, "<b>(a)</b>", fs, &wdig, &hl)) return -1;
  double mt[PL_MAX_ROWS] = {0}, mb[PL_MAX_ROWS] = {0}, ml[PL_MAX_COLS] = {0}, mr[PL_MAX_COLS] = {0};
  double wsum = 0.0;
  for (int r = 0; r < R; r++) wsum += f->roww[r];
  double gh = f->H - top - 2.0, cw = (f->W - f->cbar.w) / C;
  double rowy[PL_MAX_ROWS], rowh[PL_MAX_ROWS];
  double y = top;
  for (int r = 0; r < R; r++) {
    rowy[r] = y;
    rowh[r] = gh * f->roww[r] / wsum;
    y += rowh[r];
  }
  /* vertical margins: letters/exponent above, tick labels and label below */
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      /* one text row above the frame: the panel letter and the y exponent */
      double t = hl + PAD;
      double b = PAD;
      if (!a->hide_xtl) b += hx + PAD;
      if (a->xlabel) {
        double w, h;
        if (pli_text_size(tc, a->xlabel, fs, &w, &h)) return -1;
        b += h + PAD;
      } else if (!a->hide_xtl) {
        b += hx + PAD; /* room for a shared exponent of the x labels */
      }
      if (t > mt[r]) mt[r] = t;
      if (b > mb[r]) mb[r] = b;
    }
  }
  /* y ticks from the heights; left margins from their labels */
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      double ph = rowh[r] - mt[r] - mb[r];
      if (ph < 15.0) return too_small(a, "high", ph, 15.0, err, errsz);
      if (fit_yticks(a, ph, hx)) {
        cp_errf(err, errsz, "no y ticks for range [%g, %g]", a->y0, a->y1);
        return -1;
      }
      double yw;
      if (ytick_width(tc, a, &yw)) return -1;
      double l = 1.0 + yw + PAD + 1.0;
      if (a->ylabel) {
        double w, h;
        if (pli_text_size(tc, a->ylabel, fs, &w, &h)) return -1;
        l += h + PAD;
      }
      if (l > ml[c]) ml[c] = l;
      if (mr[c] < 0.6 * fs + 2.0) mr[c] = 0.6 * fs + 2.0;
    }
  }
  /* x ticks from the widths; the last label may overhang the frame */
  for (int pass = 0; pass < 2; pass++) {
    for (int r = 0; r < R; r++) {
      for (int c = 0; c < C; c++) {
        pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
        double pw = cw - ml[c] - mr[c];
        if (pw < 20.0) return too_small(a, "wide", pw, 20.0, err, errsz);
        int rc = fit_xticks(tc, a, pw);
        if (rc == -2) return -1;
        if (rc) {
          cp_errf(err, errsz, "no x ticks for range [%g, %g]", a->x0, a->x1);
          return -1;
        }
        if (a->xt.n > 0 && !a->hide_xtl) {
          double w, h;
          if (pli_text_size(tc, a->xt.label[a->xt.n - 1], fs, &w, &h)) return -1;
          double over = 0.5 * w - pw * (a->x1 - a->xt.v[a->xt.n - 1]) / (a->x1 - a->x0) + 1.0;
          if (over > mr[c]) mr[c] = over;
        }
      }
    }
  }
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      a->ml = ml[c];
      a->mr = mr[c];
      a->mt = mt[r];
      a->mb = mb[r];
      a->px = c * cw + ml[c];
      a->pw = cw - ml[c] - mr[c];
      a->py = rowy[r] + mt[r];
      a->ph = rowh[r] - mt[r] - mb[r];
    }
  }
  return 0;
}

/* ---- legends -------------------------------------------------------------- */

/* Size of a panel legend box (pt). */
int pli_legend_size(textctx *tc, const legend_list *l, double fs, double *w, double *h,
                       double *rowh) {
  double tw = 0.0, th = 0.0;
  for (int i = 0; i < l->n; i++) {
    double ew, eh;
    if (pli_text_size(tc, l->e[i].label, fs, &ew, &eh)) return -1;
    if (ew > tw) tw = ew;
    if (eh > th) th = eh;
  }
  *rowh = th + 0.5;
  *w = 3.0 + SAMPLE_LEN + 3.0 + tw + 3.0;
  *h = 2.0 + l->n * *rowh + 2.0;
  return 0;
}

/* Put the panel legend in the corner with least data under it; if every
 * corner is covered and the y top is automatic, raise the top (grow) until
 * an upper corner is free.  Returns 1 when the y limits changed. */
int pli_place_legend(textctx *tc, pl_axes *a, double colw, int grow) {
  a->lw = 0.0;
  if (a->legend == PL_LEGEND_NONE || a->leg.n == 0) return 0;
  double w, h, rh;
  if (pli_legend_size(tc, &a->leg, 0.92 * tc->font_pt, &w, &h, &rh)) return -1;
  if (w > a->pw - 4.0 || h > a->ph - 4.0) return 0; /* does not fit: no legend */
  double inset = 3.0;
  double cand[4][2] = {
      {a->px + a->pw - inset - w, a->py + inset},          /* upper right */
      {a->px + inset, a->py + inset},                      /* upper left */
      {a->px + a->pw - inset - w, a->py + a->ph - inset - h}, /* lower right */
      {a->px + inset, a->py + a->ph - inset - h},          /* lower left */
  };
  long best = -1;
  int bi = 0;
  for (int i = 0; i < 4; i++) {
    double b[4] = {cand[i][0], cand[i][1], cand[i][0] + w, cand[i][1] + h};
    long hits = pli_legend_hits(a, b, colw);
    if (best < 0 || hits < best) {
      best = hits;
      bi = i;
    }
  }
  int changed = 0;
  if (best > 0 && grow && isnan(a->ylim[1])) {
    double y1 = a->y1, span = a->y1 - a->y0;
    for (double g = 0.1; g <= 1.01; g += 0.1) {
      a->y1 = y1 + g * span;
      for (int i = 0; i < 2; i++) {
        double b[4] = {cand[i][0], cand[i][1], cand[i][0] + w, cand[i][1] + h};
        if (pli_legend_hits(a, b, colw) == 0) {
          bi = i;
          changed = 1;
          break;
        }
      }
      if (changed) break;
    }
    if (!changed) a->y1 = y1;
  }
  a->lx = cand[bi][0];
  a->ly = cand[bi][1];
  a->lw = w;
  a->lh = h;
  return changed;
}
