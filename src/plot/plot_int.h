/* plot_int.h: internals shared by the plot module's files.
 *
 *   plot.c        the figure model: creation, panels, series, setters, queries
 *   plot_text.c   Pango text: the per-drawing context, markup, measuring, drawing
 *   plot_geom.c   data -> device mapping, clipping, M4 decimation, hit counts
 *   plot_layout.c data limits, ticks, margins, legend and colour-bar placement
 *   plot_draw.c   drawing a laid-out figure: panels, legends, header, colour bar
 *   plot_save.c   one figure -> PNG (libdeflate, pngio.h), SVG, PDF files
 *   plot_fonts.c  the private DejaVu font set
 *
 * Functions here are prefixed pli_ (plot internal); nothing outside
 * src/plot includes this header. */
#ifndef CP_PLOT_INT_H
#define CP_PLOT_INT_H

#include <cairo.h>
#include <pango/pangocairo.h>
#include <stddef.h>

#include "plot.h"

#define PT_PER_MM (72.0 / 25.4)
#define MAX_ABS 1e300      /* larger values are not plottable (spans overflow) */
#define TICK_LEN 3.0       /* pt, major ticks (minor: half) */
#define PAD 2.0            /* pt, between text and what it labels */
#define VEC_COL_PT (72.0 / 600.0) /* decimation column width of vector output */
/* Drawn polylines drop a vertex when the line without it stays within this
 * distance of every dropped vertex (plot_geom.c): a fiftieth of a pixel in a
 * PNG, 0.01 pt (3.5 um, a third of a 2400-dpi printer's dot) in SVG/PDF */
#define SIMP_TOL_PX 0.02
#define SIMP_TOL_PT 0.01
#define SIMP_MAX 64        /* vertices held back at most (bounds the work per vertex) */
#define MAX_PIXELS 1.2e8   /* refuse PNGs above this many pixels */
#define CB_GAP 8.0         /* pt between the panels and the colour bar */
#define SAMPLE_LEN 16.0    /* pt, the line sample of a legend entry */
/* Figure PNGs (pngio.h), measured on the paper's 300 dpi figures: level 2
 * beats 1 in time and size; no row filter beats "up" by 10-17 % in time and
 * is 20 % smaller for the frequency responses and slow flows (the time
 * histories the same, the MMS comparisons 7-11 % larger).  The same pixels
 * either way. */
#define PL_PNG_LEVEL 2
#define PL_PNG_FILTER CP_PNG_FILTER_NONE

/* ---- model -------------------------------------------------------------- */

typedef struct {
  double *x, *y;
  unsigned char *flag; /* NULL: all stable */
  size_t n;
  pl_style st;
  char *label;
} series;

typedef struct {
  double x;
  char *label;
  pl_style st;
  int labelled; /* the last save drew its label */
} vline;

typedef struct {
  char *label;
  pl_style st;
} legend_entry;

/* An arrow from (x0, y0) to (x1, y1) in data units (a sweep's jump). */
typedef struct {
  double x0, y0, x1, y1;
  pl_style st;
} arrow;

/* Tick positions and labels given by the caller (a heat map's swept values). */
typedef struct {
  double *v;
  char (*label)[PL_LABEL_MAX];
  int n;
} fixed_ticks;

/* A grid of filled cells under the data (a heat map). */
typedef struct {
  int nx, ny;
  double *xe, *ye;     /* nx + 1, ny + 1 cell edges (data units, increasing) */
  pl_rgb *rgb;         /* nx * ny, cell (i, j) at j * nx + i */
  unsigned char *miss; /* nx * ny: 1 = no value (hatched) */
} cell_grid;

typedef struct {
  legend_entry *e;
  int n;
  size_t cap;
} legend_list;

struct pl_axes {
  pl_figure *fig;
  int row, col;
  char *xlabel, *ylabel;
  double xlim[2], ylim[2]; /* fixed limits; NaN: automatic */
  int ylog, grid, hide_xtl;
  pl_legend_pos legend;
  series *s;
  int ns;
  size_t scap;
  vline *v;
  int nv;
  size_t vcap;
  arrow *arr;
  size_t narr, arrcap;
  legend_list leg;
  char *title;            /* above the frame (small multiples) */
  int hidden;             /* an unused cell of the grid: not drawn */
  fixed_ticks fxt, fyt;   /* caller's ticks; n == 0: automatic */
  cell_grid cells;
  /* layout results */
  double x0, x1, y0, y1;  /* final data limits (log axes: log10 of them) */
  int has_data;           /* some finite point exists */
  pl_ticks xt, yt;
  double px, py, pw, ph;  /* plot rectangle (pt, origin top left) */
  double ml, mr, mt, mb;  /* margins (pt) */
  double lx, ly, lw, lh;  /* legend box (pt); lw == 0: none */
  double lab[PL_MAX_VLABELS][4]; /* marker-line label boxes {x0, y0, x1, y1} (pt) */
  int nlab;
};

struct pl_figure {
  pl_figure_opts o;
  char *title;
  double roww[PL_MAX_ROWS];
  pl_axes ax[PL_MAX_ROWS * PL_MAX_COLS];
  legend_list leg;
  double W, H; /* pt */
  int exact_paths; /* curves not simplified (pl_figure_set_simplify) */
  struct {
    pl_cmap_fn cmap; /* NULL: no colour bar */
    double lo, hi;
    int integer;     /* counts: ticks on whole numbers only */
    char *label, *missing;
    pl_ticks t;
    double w;        /* width of the strip at the right (pt), from the last layout */
    double ybar1;    /* bottom of the bar (pt), from the last drawing */
  } cbar;
};

/* ---- fonts (plot_fonts.c) ------------------------------------------------ */

/* The process-wide Pango font map over the private DejaVu set (created on
 * first use; NULL if Pango could not create one).  Owned by the module. */
PangoFontMap *pl_font_map(void);

/* 1 when the private DejaVu set is in use, 0 when falling back to the system. */
int pl_font_private(void);

/* ---- text (plot_text.c) ---------------------------------------------------- */

typedef struct {
  PangoContext *pc;
  PangoFontDescription *fd;
  double font_pt;
  char *err;
  size_t errsz;
} textctx;

typedef struct {
  PangoLayout *l;
  double w, h; /* logical size (pt) */
} text;

/* A text context for drawing on cr at font size font_pt: unhinted metrics
 * (the same layout at every resolution and format), 72 units per inch.
 * err/errsz receive the text functions' errors.  0, or -1 + err; free with
 * pli_text_end (also after a failure). */
int pli_text_begin(textctx *tc, cairo_t *cr, double font_pt, char *err, size_t errsz);
void pli_text_end(textctx *tc);

/* Lay out markup at size pt (bold flag).  Returns 0 or -1 + err. */
int pli_text_make(textctx *tc, const char *markup, double pt, int bold, text *t);
void pli_text_free(text *t);
/* Measure markup; returns 0 or -1 + err. */
int pli_text_size(textctx *tc, const char *markup, double pt, double *w, double *h);
/* Draw a laid-out text with its anchor (ax, ay in 0..1 of its box) at (x, y),
 * rotated by rot radians about the anchor. */
void pli_text_draw(cairo_t *cr, const text *t, double x, double y, double ax, double ay, double rot);
/* Make, draw and free in one go. */
int pli_text_put(textctx *tc, cairo_t *cr, const char *markup, double pt, int bold, double x, double y,
                 double ax, double ay, double rot);

/* ---- geometry (plot_geom.c) ---------------------------------------------- */

/* Receives the clipped sub-segments of one style of one series. */
typedef struct {
  cairo_t *cr;        /* drawing: build a path */
  double tol;         /* drawing: simplification tolerance (user units; 0: none) */
  double lx, ly;      /* end of the last emitted sub-segment */
  int have_last;
  double box[4];      /* counting: segments crossing this box */
  long hits;
  /* drawing with tol > 0: the vertices since the last one put on the path
   * (its anchor, at 0), not yet known to be needed */
  double qx[SIMP_MAX], qy[SIMP_MAX];
  int nq;
} seg_sink;

double pli_map_x(const pl_axes *a, double x);
double pli_map_y(const pl_axes *a, double y);
/* Walk series s in device space (M4 decimation per column of width colw),
 * the segments of style want (0 stable, 1 unstable) to the sink.  A drawing
 * sink with tol > 0 gets the polylines simplified to tol (the path is
 * complete when this returns). */
void pli_walk_series(const pl_axes *a, const series *s, double colw, int want, seg_sink *k);
int pli_valid_y(const pl_axes *a, double y);
int pli_valid_x(double x);
/* "panel (a)", ... for messages */
void pli_panel_name(const pl_axes *a, char *out, size_t n);
/* Data segments and marker lines crossing box b (pt). */
long pli_legend_hits(const pl_axes *a, const double b[4], double colw);
/* What a marker-line label at box b beside its line at X would cover: 1000
 * per curve segment, marker or arrow within a point of b, 1 per other marker
 * line it crosses. */
long pli_vlabel_hits(const pl_axes *a, const double b[4], double colw, double X);

/* ---- layout (plot_layout.c) ---------------------------------------------- */

/* Data limits of a panel.  0 or -1 + err. */
int pli_axes_limits(pl_axes *a, char *err, size_t errsz);
/* The colour bar's ticks and the width of its strip (f->cbar.w). */
int pli_cbar_measure(textctx *tc, pl_figure *f, char *err, size_t errsz);
/* All panels below height top: margins, ticks, frames.  0 or -1 + err. */
int pli_layout_all(pl_figure *f, textctx *tc, double top, char *err, size_t errsz);
/* Size of a panel legend box (pt). */
int pli_legend_size(textctx *tc, const legend_list *l, double fs, double *w, double *h, double *rowh);
/* The panel legend's corner; 1 when the y limits grew for it, -1 on error. */
int pli_place_legend(textctx *tc, pl_axes *a, double colw, int grow);

/* ---- drawing (plot_draw.c) ----------------------------------------------- */

/* Title and legend row(s); draw == 0 only measures their height. */
int pli_draw_header(textctx *tc, cairo_t *cr, const pl_figure *f, int draw, double *height);
/* One laid-out panel (index: its letter); curves simplified to tol (user units). */
int pli_draw_axes(textctx *tc, cairo_t *cr, pl_axes *a, int index, double colw, double tol);
int pli_cbar_draw(textctx *tc, cairo_t *cr, pl_figure *f);

/* ---- output (plot_save.c) ------------------------------------------------ */

/* Stop and join the helper threads that draw formats side by side (each
 * frees its font map as it ends); pl_shutdown calls it. */
void pli_save_shutdown(void);
/* Free the calling thread's PNG buffers (kept between figures); pl_shutdown calls it. */
void pli_save_thread_end(void);

#endif
