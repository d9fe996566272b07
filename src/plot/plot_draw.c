/* plot_draw.c: drawing a laid-out figure with cairo: styles and markers,
 * panels (grid, data, frame, ticks, labels), legends, header, colour bar. */
#include "plot_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"

/* ---- styles --------------------------------------------------------------- */

static void set_dash(cairo_t *cr, pl_dash d, double lw) {
  /* patterns in pt, stretched a little for heavy lines */
  double k = lw > 1.0 ? lw : 1.0;
  double p[4];
  int n = 0;
  switch (d) {
  case PL_DASH_DASHED: p[0] = 3.2 * k; p[1] = 2.0 * k; n = 2; break;
  case PL_DASH_LONG: p[0] = 7.0 * k; p[1] = 2.5 * k; n = 2; break;
  case PL_DASH_DASHDOT: p[0] = 5.0 * k; p[1] = 1.6 * k; p[2] = 1.2 * k; p[3] = 1.6 * k; n = 4; break;
  case PL_DASH_DOTTED: p[0] = 1.0 * k; p[1] = 1.5 * k; n = 2; break;
  case PL_DASH_SOLID:
  default: n = 0; break;
  }
  cairo_set_dash(cr, n ? p : NULL, n, 0.0);
}

static void draw_marker(cairo_t *cr, const pl_style *st, double X, double Y) {
  double r = 0.5 * st->marker_pt;
  cairo_new_path(cr);
  switch (st->marker) {
  case PL_MARK_CIRCLE: cairo_arc(cr, X, Y, r, 0.0, 2.0 * M_PI); break;
  case PL_MARK_SQUARE: cairo_rectangle(cr, X - 0.85 * r, Y - 0.85 * r, 1.7 * r, 1.7 * r); break;
  case PL_MARK_TRIANGLE:
    cairo_move_to(cr, X, Y - 1.1 * r);
    cairo_line_to(cr, X + r, Y + 0.7 * r);
    cairo_line_to(cr, X - r, Y + 0.7 * r);
    cairo_close_path(cr);
    break;
  case PL_MARK_DIAMOND:
    cairo_move_to(cr, X, Y - 1.15 * r);
    cairo_line_to(cr, X + 0.85 * r, Y);
    cairo_line_to(cr, X, Y + 1.15 * r);
    cairo_line_to(cr, X - 0.85 * r, Y);
    cairo_close_path(cr);
    break;
  case PL_MARK_CROSS:
    cairo_move_to(cr, X - r, Y - r);
    cairo_line_to(cr, X + r, Y + r);
    cairo_move_to(cr, X - r, Y + r);
    cairo_line_to(cr, X + r, Y - r);
    break;
  case PL_MARK_NONE:
  default: return;
  }
  cairo_set_dash(cr, NULL, 0, 0.0);
  cairo_set_line_width(cr, 0.6);
  if (st->marker == PL_MARK_CROSS) {
    cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
    cairo_stroke(cr);
    return;
  }
  if (st->marker_open) cairo_set_source_rgb(cr, 1, 1, 1);
  else cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
  cairo_stroke(cr);
}

/* Legend sample: a short line in the style's solid dash, a marker at its middle. */
static void draw_sample(cairo_t *cr, const pl_style *st, double x, double y, double len) {
  if (st->width_pt > 0.0) {
    cairo_new_path(cr);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + len, y);
    cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
    cairo_set_line_width(cr, st->width_pt);
    set_dash(cr, st->dash, st->width_pt);
    cairo_stroke(cr);
  }
  if (st->marker != PL_MARK_NONE) draw_marker(cr, st, x + 0.5 * len, y);
}

/* The "no value" pattern: light grey with dark diagonal hatching anchored
 * to the page, so neighbouring missing cells join up. */
static void hatch_rect(cairo_t *cr, double x, double y, double w, double h) {
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgb(cr, 0.86, 0.86, 0.86);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  const double sp = 2.5;
  double c0 = floor((x - y - h) / sp) * sp;
  cairo_new_path(cr);
  for (double c = c0; c <= x + w - y; c += sp) {
    /* the line X - Y = c across the box */
    cairo_move_to(cr, y + c, y);
    cairo_line_to(cr, y + h + c, y + h);
  }
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 0.4);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  cairo_restore(cr);
}

static void draw_cells(cairo_t *cr, const pl_axes *a, double colw) {
  const cell_grid *g = &a->cells;
  if (g->nx == 0) return;
  /* each cell overlaps the next one drawn by a pixel: no hairline seams
   * where anti-aliased edges meet */
  double ov = colw > 0.2 ? colw : 0.2;
  for (int j = 0; j < g->ny; j++) {
    double Yb = pli_map_y(a, g->ye[j]), Yt = pli_map_y(a, g->ye[j + 1]);
    double up = j + 1 < g->ny ? ov : 0.0;
    for (int i = 0; i < g->nx; i++) {
      size_t k = (size_t)j * (size_t)g->nx + (size_t)i;
      if (g->miss[k]) continue;
      double X0 = pli_map_x(a, g->xe[i]), X1 = pli_map_x(a, g->xe[i + 1]);
      double right = i + 1 < g->nx ? ov : 0.0;
      cairo_new_path(cr);
      cairo_rectangle(cr, X0, Yt - up, X1 - X0 + right, Yb - Yt + up);
      cairo_set_source_rgb(cr, g->rgb[k].r, g->rgb[k].g, g->rgb[k].b);
      cairo_fill(cr);
    }
  }
  for (int j = 0; j < g->ny; j++) {
    for (int i = 0; i < g->nx; i++) {
      size_t k = (size_t)j * (size_t)g->nx + (size_t)i;
      if (!g->miss[k]) continue;
      double X0 = pli_map_x(a, g->xe[i]), X1 = pli_map_x(a, g->xe[i + 1]);
      double Yb = pli_map_y(a, g->ye[j]), Yt = pli_map_y(a, g->ye[j + 1]);
      hatch_rect(cr, X0, Yt, X1 - X0, Yb - Yt);
    }
  }
}

/* The bar beside the panels' frames: the colour map as a gradient, ticks
 * and labels on its right, the quantity's label beyond them, and the
 * "no value" swatch below it. */
int pli_cbar_draw(textctx *tc, cairo_t *cr, pl_figure *f) {
  if (!f->cbar.cmap) return 0;
  double fs = f->o.font_pt, bar = 1.2 * fs;
  const pl_axes *top = &f->ax[0], *bot = &f->ax[(f->o.rows - 1) * PL_MAX_COLS];
  double x0 = f->W - f->cbar.w + CB_GAP, y0 = top->py, y1 = bot->py + bot->ph;
  double sw = 0.0, sh = 0.0;
  if (f->cbar.missing && pli_text_size(tc, f->cbar.missing, 0.92 * fs, &sw, &sh)) return -1;
  double ybar1 = f->cbar.missing ? y1 - sh - 2.0 * PAD : y1;
  if (ybar1 - y0 < 20.0) ybar1 = y1;
  f->cbar.ybar1 = ybar1;
  /* the gradient: low values at the bottom */
  cairo_pattern_t *pat = cairo_pattern_create_linear(0.0, ybar1, 0.0, y0);
  for (int i = 0; i <= 64; i++) {
    pl_rgb c = f->cbar.cmap(i / 64.0);
    cairo_pattern_add_color_stop_rgb(pat, i / 64.0, c.r, c.g, c.b);
  }
  cairo_new_path(cr);
  cairo_rectangle(cr, x0, y0, bar, ybar1 - y0);
  cairo_set_source(cr, pat);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(pat);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.5);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  /* ticks, labels, shared exponent above */
  const pl_ticks *t = &f->cbar.t;
  double wl = 0.0, w, h;
  for (int i = 0; i < t->n; i++) {
    double Y = ybar1 - (t->v[i] - f->cbar.lo) / (f->cbar.hi - f->cbar.lo) * (ybar1 - y0);
    cairo_new_path(cr);
    cairo_move_to(cr, x0 + bar - TICK_LEN, Y);
    cairo_line_to(cr, x0 + bar + TICK_LEN, Y);
    cairo_set_line_width(cr, 0.45);
    cairo_stroke(cr);
    if (pli_text_put(tc, cr, t->label[i], fs, 0, x0 + bar + TICK_LEN + PAD, Y, 0.0, 0.5, 0.0)) return -1;
    if (pli_text_size(tc, t->label[i], fs, &w, &h)) return -1;
    if (w > wl) wl = w;
  }
  if (t->annot[0] && pli_text_put(tc, cr, t->annot, 0.9 * fs, 0, x0, y0 - PAD, 0.0, 1.0, 0.0))
    return -1;
  if (f->cbar.label && pli_text_put(tc, cr, f->cbar.label, fs, 0, x0 + bar + TICK_LEN + 2.0 * PAD + wl,
                                0.5 * (y0 + ybar1), 0.5, 0.0, -0.5 * M_PI))
    return -1;
  if (f->cbar.missing && ybar1 < y1) {
    hatch_rect(cr, x0, y1 - sh, bar, sh);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (pli_text_put(tc, cr, f->cbar.missing, 0.92 * fs, 0, x0 + bar + PAD, y1 - 0.5 * sh, 0.0, 0.5,
                 0.0))
      return -1;
  }
  return 0;
}

static int draw_legend_box(textctx *tc, cairo_t *cr, const pl_axes *a) {
  if (a->lw <= 0.0) return 0;
  double fs = 0.92 * tc->font_pt;
  double w, h, rh;
  if (pli_legend_size(tc, &a->leg, fs, &w, &h, &rh)) return -1;
  cairo_new_path(cr);
  cairo_rectangle(cr, a->lx, a->ly, a->lw, a->lh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.4);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  for (int i = 0; i < a->leg.n; i++) {
    double yc = a->ly + 2.0 + (i + 0.5) * rh;
    draw_sample(cr, &a->leg.e[i].st, a->lx + 3.0, yc, SAMPLE_LEN);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (pli_text_put(tc, cr, a->leg.e[i].label, fs, 0, a->lx + 6.0 + SAMPLE_LEN, yc, 0.0, 0.5, 0.0))
      return -1;
  }
  return 0;
}

/* Figure header: title and the legend row(s).  With draw == 0 only measures
 * the height it needs. */
int pli_draw_header(textctx *tc, cairo_t *cr, const pl_figure *f, int draw, double *height) {
  double fs = f->o.font_pt, y = 2.0;
  if (f->title) {
    text t;
    if (pli_text_make(tc, f->title, fs, 0, &t)) return -1;
    if (draw) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      pli_text_draw(cr, &t, 0.5 * f->W, y, 0.5, 0.0, 0.0);
    }
    y += t.h + PAD;
    pli_text_free(&t);
  }
  if (f->leg.n > 0) {
    /* entries flow left to right, wrapped, each row centred */
    double lfs = 0.92 * fs, maxw = f->W - 12.0, gap = 10.0;
    int i = 0;
    while (i < f->leg.n) {
      double roww = 0.0, rowh = 0.0;
      int j = i;
      while (j < f->leg.n) {
        double w, h;
        if (pli_text_size(tc, f->leg.e[j].label, lfs, &w, &h)) return -1;
        double ew = SAMPLE_LEN + 3.0 + w;
        if (j > i && roww + gap + ew > maxw) break;
        roww += (j > i ? gap : 0.0) + ew;
        if (h > rowh) rowh = h;
        j++;
      }
      if (draw) {
        double x = 0.5 * (f->W - roww);
        for (int k = i; k < j; k++) {
          text t;
          if (pli_text_make(tc, f->leg.e[k].label, lfs, 0, &t)) return -1;
          draw_sample(cr, &f->leg.e[k].st, x, y + 0.5 * rowh, SAMPLE_LEN);
          cairo_set_source_rgb(cr, 0, 0, 0);
          pli_text_draw(cr, &t, x + SAMPLE_LEN + 3.0, y + 0.5 * rowh, 0.0, 0.5, 0.0);
          x += SAMPLE_LEN + 3.0 + t.w + gap;
          pli_text_free(&t);
        }
      }
      y += rowh + 1.0;
      i = j;
    }
    y += PAD;
  }
  *height = y;
  return 0;
}

/* ---- drawing -------------------------------------------------------------- */

static void stroke_line(cairo_t *cr, double x0, double y0, double x1, double y1) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
}

int pli_draw_axes(textctx *tc, cairo_t *cr, pl_axes *a, int index, double colw, double tol) {
  double fs = tc->font_pt;
  double L = a->px, T = a->py, Rr = a->px + a->pw, B = a->py + a->ph;
  cairo_set_dash(cr, NULL, 0, 0);

  /* grid under everything */
  if (a->grid) {
    cairo_new_path(cr);
    for (int i = 0; i < a->xt.n; i++) {
      double X = pli_map_x(a, a->xt.v[i]);
      stroke_line(cr, X, T, X, B);
    }
    for (int i = 0; i < a->yt.n; i++) {
      double Y = pli_map_y(a, a->yt.v[i]);
      stroke_line(cr, L, Y, Rr, Y);
    }
    cairo_set_source_rgb(cr, 0.87, 0.87, 0.87);
    cairo_set_line_width(cr, 0.35);
    cairo_stroke(cr);
  }

  /* data, clipped to the frame */
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, L, T, a->pw, a->ph);
  cairo_clip(cr);
  draw_cells(cr, a, colw);
  for (int k = 0; k < a->nv; k++) {
    const vline *v = &a->v[k];
    if (v->x < a->x0 || v->x > a->x1) continue;
    double X = pli_map_x(a, v->x);
    cairo_new_path(cr);
    stroke_line(cr, X, T, X, B);
    cairo_set_source_rgb(cr, v->st.color.r, v->st.color.g, v->st.color.b);
    cairo_set_line_width(cr, v->st.width_pt > 0 ? v->st.width_pt : 0.6);
    set_dash(cr, v->st.dash, v->st.width_pt);
    cairo_stroke(cr);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    if (s->st.width_pt > 0.0) {
      for (int want = 0; want < 2; want++) {
        seg_sink sk;
        memset(&sk, 0, sizeof sk);
        sk.cr = cr;
        sk.tol = tol;
        cairo_new_path(cr);
        pli_walk_series(a, s, colw, want, &sk);
        cairo_set_source_rgb(cr, s->st.color.r, s->st.color.g, s->st.color.b);
        cairo_set_line_width(cr, s->st.width_pt);
        set_dash(cr, want ? s->st.dash_unstable : s->st.dash, s->st.width_pt);
        cairo_stroke(cr);
      }
    }
    if (s->st.marker != PL_MARK_NONE && s->n > 0) {
      size_t every = s->st.marker_every > 0 ? (size_t)s->st.marker_every : (s->n + 39) / 40;
      if (every < 1) every = 1;
      for (size_t i = 0; i < s->n; i += every) {
        if (!pli_valid_x(s->x[i]) || !pli_valid_y(a, s->y[i])) continue;
        double X = pli_map_x(a, s->x[i]), Y = pli_map_y(a, s->y[i]);
        if (X < L - 2 || X > Rr + 2 || Y < T - 2 || Y > B + 2) continue;
        draw_marker(cr, &s->st, X, Y);
      }
    }
  }
  /* arrows: a line that stops short of both ends (the markers there) and a filled head */
  for (size_t k = 0; k < a->narr; k++) {
    const arrow *w = &a->arr[k];
    if (!pli_valid_y(a, w->y0) || !pli_valid_y(a, w->y1)) continue;
    double X0 = pli_map_x(a, w->x0), Y0 = pli_map_y(a, w->y0), X1 = pli_map_x(a, w->x1), Y1 = pli_map_y(a, w->y1);
    double len = hypot(X1 - X0, Y1 - Y0), gap = 0.6 * w->st.marker_pt + 0.5, head = 2.5 + 1.5 * w->st.width_pt;
    if (len <= 2.0 * gap + head) continue;
    double ux = (X1 - X0) / len, uy = (Y1 - Y0) / len;
    double tx = X1 - gap * ux, ty = Y1 - gap * uy; /* the tip */
    cairo_new_path(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    stroke_line(cr, X0 + gap * ux, Y0 + gap * uy, tx - head * ux, ty - head * uy);
    cairo_set_source_rgb(cr, w->st.color.r, w->st.color.g, w->st.color.b);
    cairo_set_line_width(cr, w->st.width_pt > 0 ? w->st.width_pt : 0.6);
    cairo_stroke(cr);
    cairo_new_path(cr);
    cairo_move_to(cr, tx, ty);
    cairo_line_to(cr, tx - head * ux - 0.45 * head * uy, ty - head * uy + 0.45 * head * ux);
    cairo_line_to(cr, tx - head * ux + 0.45 * head * uy, ty - head * uy - 0.45 * head * ux);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_restore(cr);

  /* frame and inward ticks on all four sides */
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_new_path(cr);
  cairo_rectangle(cr, L, T, a->pw, a->ph);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.45);
  for (int i = 0; i < a->xt.n; i++) {
    double X = pli_map_x(a, a->xt.v[i]);
    stroke_line(cr, X, B, X, B - TICK_LEN);
    stroke_line(cr, X, T, X, T + TICK_LEN);
  }
  for (int i = 0; i < a->xt.nminor; i++) {
    double X = pli_map_x(a, a->xt.minor[i]);
    stroke_line(cr, X, B, X, B - 0.5 * TICK_LEN);
    stroke_line(cr, X, T, X, T + 0.5 * TICK_LEN);
  }
  for (int i = 0; i < a->yt.n; i++) {
    double Y = pli_map_y(a, a->yt.v[i]);
    stroke_line(cr, L, Y, L + TICK_LEN, Y);
    stroke_line(cr, Rr, Y, Rr - TICK_LEN, Y);
  }
  for (int i = 0; i < a->yt.nminor; i++) {
    double Y = pli_map_y(a, a->yt.minor[i]);
    stroke_line(cr, L, Y, L + 0.5 * TICK_LEN, Y);
    stroke_line(cr, Rr, Y, Rr - 0.5 * TICK_LEN, Y);
  }
  cairo_stroke(cr);

  /* tick labels */
  double hx = 0.0, wd;
  if (pli_text_size(tc, "0123456789", fs, &wd, &hx)) return -1;
  if (!a->hide_xtl) {
    for (int i = 0; i < a->xt.n; i++)
      if (pli_text_put(tc, cr, a->xt.label[i], fs, 0, pli_map_x(a, a->xt.v[i]), B + PAD, 0.5, 0.0, 0.0))
        return -1;
  }
  for (int i = 0; i < a->yt.n; i++)
    if (pli_text_put(tc, cr, a->yt.label[i], fs, 0, L - PAD - 1.0, pli_map_y(a, a->yt.v[i]), 1.0, 0.5, 0.0))
      return -1;

  /* axis labels, shared exponents, panel letter */
  double yrow = B + PAD + (a->hide_xtl ? 0.0 : hx + PAD);
  if (a->xlabel && pli_text_put(tc, cr, a->xlabel, fs, 0, L + 0.5 * a->pw, yrow, 0.5, 0.0, 0.0))
    return -1;
  if (a->xt.annot[0] && !a->hide_xtl &&
      pli_text_put(tc, cr, a->xt.annot, 0.9 * fs, 0, Rr, yrow, 1.0, 0.0, 0.0))
    return -1;
  if (a->ylabel && pli_text_put(tc, cr, a->ylabel, fs, 0, L - a->ml + 1.0, T + 0.5 * a->ph, 0.5, 0.0,
                            -0.5 * M_PI))
    return -1;
  if (a->yt.annot[0] && pli_text_put(tc, cr, a->yt.annot, 0.9 * fs, 0, L, T - PAD, 0.0, 1.0, 0.0))
    return -1;
  if (a->title && pli_text_put(tc, cr, a->title, fs, 0, L + 0.5 * a->pw, T - PAD, 0.5, 1.0, 0.0))
    return -1;
  if (a->fig->o.panel_letters && a->fig->o.rows * a->fig->o.cols > 1) {
    char letter[16];
    snprintf(letter, sizeof letter, "<b>(%c)</b>", 'a' + index);
    if (pli_text_put(tc, cr, letter, fs, 0, L - a->ml + 1.0, T - PAD, 0.0, 1.0, 0.0)) return -1;
  }

  /* marker-line labels, reading upwards beside their line, each where it
   * overlaps no earlier label nor the legend, and covers no curve, marker or
   * arrow (collision test over both sides of its line and every height;
   * crossing another marker line only counts as a tie-break); left out
   * where there is no such place (pl_axes_vline_labelled says so) */
  a->nlab = 0;
  for (int k = 0; k < a->nv; k++) {
    vline *v = &a->v[k];
    v->labelled = 0;
    if (!v->label || v->x < a->x0 || v->x > a->x1 || a->nlab >= PL_MAX_VLABELS) continue;
    text t;
    if (pli_text_make(tc, v->label, 0.8 * fs, 0, &t)) return -1;
    double X = pli_map_x(a, v->x), best[4] = {0, 0, 0, 0};
    long best_hits = -1;
    for (double y0 = T + 3.0; y0 + t.w <= B - 2.0 && best_hits != 0; y0 += 2.0) {
      for (int side = 0; side < 2 && best_hits != 0; side++) {
        double x0 = side ? X + 1.0 : X - 1.0 - t.h;
        double b[4] = {x0, y0, x0 + t.h, y0 + t.w};
        if (b[0] < L + 1.0 || b[2] > Rr - 1.0) continue;
        int clash = a->lw > 0.0 && b[0] < a->lx + a->lw && b[2] > a->lx && b[1] < a->ly + a->lh && b[3] > a->ly;
        for (int q = 0; q < a->nlab && !clash; q++)
          clash = b[0] < a->lab[q][2] + 1.0 && b[2] > a->lab[q][0] - 1.0 && b[1] < a->lab[q][3] + 1.0 &&
                  b[3] > a->lab[q][1] - 1.0;
        if (clash) continue;
        long hits = pli_vlabel_hits(a, b, colw, X);
        if (best_hits < 0 || hits < best_hits) best_hits = hits, memcpy(best, b, sizeof best);
      }
    }
    if (best_hits >= 0 && best_hits < 1000) {
      v->labelled = 1;
      memcpy(a->lab[a->nlab++], best, sizeof best);
      cairo_new_path(cr);
      cairo_rectangle(cr, best[0], best[1], t.h, t.w);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, v->st.color.r, v->st.color.g, v->st.color.b);
      pli_text_draw(cr, &t, best[0], best[1] + t.w, 0.0, 0.0, -0.5 * M_PI);
    }
    pli_text_free(&t);
  }

  if (!a->has_data) {
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    if (pli_text_put(tc, cr, a->ns > 0 ? "<i>no finite data</i>" : "<i>no data</i>", fs, 0,
                 L + 0.5 * a->pw, T + 0.5 * a->ph, 0.5, 0.5, 0.0))
      return -1;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  return draw_legend_box(tc, cr, a);
}
