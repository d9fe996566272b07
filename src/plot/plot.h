/* plot.h: data series -> publication figures (PNG, SVG, PDF) via cairo + Pango.
 *
 * A figure is a grid of panels (axes) sized in millimetres with fonts in
 * points; the same layout is drawn into all three formats.  Text is Pango
 * markup, so labels may hold Greek letters, <i>italics</i>, <sub>sub</sub>-
 * and <sup>super</sup>scripts.  Series are copied in; NaN (or inf) in x or y
 * breaks a line, and a per-point "unstable" flag switches a series between
 * its solid and its dashed style.  Fonts come from a private fontconfig set
 * (DejaVu Sans) so output is the same on every machine. */
#ifndef CP_PLOT_H
#define CP_PLOT_H

#include <stddef.h>

#include "ticks.h"

#define PL_WIDTH_SINGLE_MM 85.0  /* journal single column */
#define PL_WIDTH_DOUBLE_MM 175.0 /* journal double column */
#define PL_MAX_ROWS 4
#define PL_MAX_COLS 4
#define PL_MAX_VLABELS 16 /* marker-line labels per panel */

typedef enum { PL_PNG = 1, PL_SVG = 2, PL_PDF = 4 } pl_format;

typedef enum { PL_BRIGHT = 0, PL_VIBRANT = 1, PL_MUTED = 2 } pl_palette;

typedef enum {
  PL_DASH_SOLID = 0,
  PL_DASH_DASHED,  /* unstable branches */
  PL_DASH_LONG,    /* long dashes */
  PL_DASH_DASHDOT,
  PL_DASH_DOTTED
} pl_dash;

typedef enum {
  PL_MARK_NONE = 0,
  PL_MARK_CIRCLE,
  PL_MARK_SQUARE,
  PL_MARK_TRIANGLE,
  PL_MARK_DIAMOND,
  PL_MARK_CROSS
} pl_marker;

typedef enum {
  PL_LEGEND_NONE = 0,
  PL_LEGEND_AUTO /* the corner of the panel with least data under it */
} pl_legend_pos;

typedef struct {
  double r, g, b; /* 0..1 */
} pl_rgb;

/* How a series is drawn. */
typedef struct {
  pl_rgb color;
  double width_pt;       /* line width (pt); 0: markers only */
  pl_dash dash;          /* style of points not flagged unstable */
  pl_dash dash_unstable; /* style of points flagged unstable */
  pl_marker marker;
  double marker_pt;      /* marker size (pt) */
  int marker_every;      /* draw a marker on every n-th point; 0: auto (<= 40 per series) */
  int marker_open;       /* 1: outline only */
} pl_style;

/* Figure layout. */
typedef struct {
  double width_mm, height_mm; /* physical size (10..1000 mm) */
  double font_pt;             /* base font size (4..30 pt) */
  int rows, cols;             /* panel grid (1..4 each) */
  int panel_letters;          /* label panels (a), (b), ... */
  pl_palette palette;
} pl_figure_opts;

typedef struct pl_figure pl_figure;
typedef struct pl_axes pl_axes;

/* The i-th colour of a Paul Tol palette (bright: 7 colours, vibrant: 7,
 * muted: 9; cycles). */
pl_rgb pl_palette_color(pl_palette p, int i);

/* Number of distinct colours of a palette (7 or 9). */
int pl_palette_size(pl_palette p);

/* A colour map: t in [0, 1] -> colour (e.g. hm_cmap_viridis). */
typedef pl_rgb (*pl_cmap_fn)(double t);

/* A style for the i-th case: palette colour, 1 pt solid line, and for
 * i > 0 a distinct dash pattern so cases survive black-and-white printing. */
pl_style pl_style_for(pl_palette p, int i);

/* Default options: 175 x 110 mm, 8 pt, 1 x 1, letters on, bright palette. */
pl_figure_opts pl_figure_defaults(void);

/* Parse a size preset: "single" (85 mm), "double" (175 mm), "<x>mm", "<x>pt",
 * "<x>in" or a bare number of mm.  Returns 0 or -1 + err. */
int pl_parse_width(const char *s, double *mm, char *err, size_t errsz);

/* Parse a comma list of formats ("png,svg,pdf") into a PL_* bit mask.
 * Returns 0 or -1 + err naming the unknown entry. */
int pl_parse_formats(const char *list, unsigned *mask, char *err, size_t errsz);

/* Create an empty figure.  Returns NULL + err on bad options or no memory.
 * Caller owns the result; free with pl_figure_destroy. */
pl_figure *pl_figure_create(const pl_figure_opts *o, char *err, size_t errsz);

/* Free a figure and everything added to it; accepts NULL. */
void pl_figure_destroy(pl_figure *f);

/* Panel at (row, col), or NULL when outside the grid.  Owned by the figure. */
pl_axes *pl_figure_axes(pl_figure *f, int row, int col);

/* Title above all panels (markup, may be NULL).  Returns 0 or -1 (no memory). */
int pl_figure_set_title(pl_figure *f, const char *markup);

/* Relative heights of the rows (e.g. {2, 1}); n must equal rows. 0 or -1. */
int pl_figure_set_row_weights(pl_figure *f, const double *w, int n);

/* Add an entry to the legend row drawn above the panels.  0 or -1. */
int pl_figure_add_legend(pl_figure *f, const char *markup, const pl_style *st);

/* Axis labels (markup; NULL keeps none).  Returns 0 or -1 (no memory). */
int pl_axes_set_labels(pl_axes *a, const char *xlabel, const char *ylabel);

/* Fixed axis limits; NaN for either end means automatic. */
void pl_axes_set_xlim(pl_axes *a, double lo, double hi);
void pl_axes_set_ylim(pl_axes *a, double lo, double hi);

/* Log scale for y (values <= 0 become gaps).  Decade ticks. */
void pl_axes_set_ylog(pl_axes *a, int on);

/* Light grid at the major ticks. */
void pl_axes_set_grid(pl_axes *a, int on);

/* Hide the x tick labels (a panel stacked above one sharing its x axis). */
void pl_axes_hide_xticklabels(pl_axes *a, int hide);

/* Where this panel's own legend goes (default: auto, if any entry). */
void pl_axes_set_legend(pl_axes *a, pl_legend_pos pos);

/* Add a series of n points (copied).  unstable may be NULL; else unstable[i]
 * != 0 draws the segments around point i in st->dash_unstable.  label (may
 * be NULL) puts the series in the panel's legend.  Returns 0 or -1 + err. */
int pl_axes_add_series(pl_axes *a, const double *x, const double *y, const unsigned char *unstable,
                       size_t n, const pl_style *st, const char *label, char *err, size_t errsz);

/* Add a legend entry with no data (e.g. "stable" / "unstable").  0 or -1. */
int pl_axes_add_legend(pl_axes *a, const char *markup, const pl_style *st);

/* A vertical marker line at x with a small rotated label beside it, where
 * it covers nothing (e.g. a linear natural frequency).  Returns 0 or -1 + err. */
int pl_axes_add_vline(pl_axes *a, double x, const char *label, const pl_style *st, char *err,
                      size_t errsz);

/* An arrow from (x0, y0) to (x1, y1) (data units) in st's colour and line
 * width, stopping st->marker_pt short of both ends (e.g. a sweep's jump
 * between two of its markers).  Returns 0 or -1 + err. */
int pl_axes_add_arrow(pl_axes *a, double x0, double y0, double x1, double y1, const pl_style *st, char *err,
                      size_t errsz);

/* Leave this panel of the grid empty (not drawn). */
void pl_axes_hide(pl_axes *a);

/* The x (y = 0) or y (y = 1) ticks of a panel as laid out by the last
 * save.  Returns 0, or -1 before any save. */
int pl_axes_ticks(const pl_axes *a, int y, pl_ticks *out);

/* The colour bar's box from the last save ({x, y, w, h}, pt; low values at
 * the bottom).  Returns 0, or -1 when there is none. */
int pl_figure_colorbar_box(const pl_figure *f, double r[4]);

/* Title centred above the panel's frame (markup; NULL: none).  0 or -1. */
int pl_axes_set_title(pl_axes *a, const char *markup);

/* Ticks at the caller's n positions (increasing) with their labels
 * (markup, copied; a heat map's swept values) instead of automatic ones.
 * When labels would collide, every k-th is labelled (k = 2, 5, 10, ...)
 * and the rest are minor ticks.  n = 0 restores automatic ticks.  0 or -1. */
int pl_axes_set_xticks(pl_axes *a, const double *v, const char *const *labels, int n);
int pl_axes_set_yticks(pl_axes *a, const double *v, const char *const *labels, int n);

/* A grid of nx x ny filled cells under the data: cell (i, j) spans
 * [xe[i], xe[i+1]] x [ye[j], ye[j+1]] in data units (edges increasing),
 * colour rgb[j * nx + i]; missing (may be NULL) marks cells with no value,
 * drawn hatched grey.  Replaces earlier cells.  Returns 0 or -1 + err. */
int pl_axes_add_cells(pl_axes *a, int nx, int ny, const double *xe, const double *ye,
                      const pl_rgb *rgb, const unsigned char *missing, char *err, size_t errsz);

/* A colour bar at the right of all panels for values lo..hi (lo < hi)
 * through cmap, labelled label (markup, may be NULL); missing_label (may
 * be NULL) adds the hatched "no value" swatch with that text.  0 or -1. */
int pl_figure_set_colorbar(pl_figure *f, pl_cmap_fn cmap, double lo, double hi, const char *label,
                           const char *missing_label);

/* The colour bar shows a count: ticks on whole numbers only, no minor ticks
 * (a tick at 1.4 orbits would say there could be one). */
void pl_figure_colorbar_integer(pl_figure *f, int on);

/* Curves are drawn simplified (default on): a vertex whose removal moves
 * the drawn line by less than 0.02 pixel (PNG) or 0.01 pt (SVG, PDF) is
 * left out; the M4 decimation to the output's columns happens either way.
 * Off draws every vertex that decimation keeps (tests compare the two). */
void pl_figure_set_simplify(pl_figure *f, int on);

/* Draw the figure into path as fmt (PNG at dpi, 50..2400; dpi is ignored
 * for vector formats).  Written to a temporary name, then renamed.
 * Returns 0 or -1 + err naming the failed call. */
int pl_figure_save(pl_figure *f, const char *path, pl_format fmt, double dpi, char *err,
                   size_t errsz);

/* pl_figure_save for each format in the mask, to outbase.png/.svg/.pdf,
 * drawn side by side by helper threads where there are spare cores (each
 * format whole, so the bytes do not depend on the cores).  Returns 0 or -1 + err (none requested, or the failed
 * save: the first in format order). */
int pl_figure_save_formats(pl_figure *f, unsigned formats, double dpi, const char *outbase,
                           char *err, size_t errsz);

/* pl_figure_save_formats in two steps, so the caller can do other work (a
 * figure's CSV) while helper threads draw: start hands the formats to the
 * helpers and returns at once (NULL + err: none requested, no memory);
 * finish draws what they have not started, waits for the rest and frees s;
 * it returns what pl_figure_save_formats would.  f must not change, nor be
 * saved otherwise, in between; after finish it holds the layout of the last
 * format drawn. */
typedef struct pl_saving pl_saving;
pl_saving *pl_figure_save_start(pl_figure *f, unsigned formats, double dpi, const char *outbase, char *err,
                                size_t errsz);
int pl_figure_save_finish(pl_saving *s, char *err, size_t errsz);

/* The plot rectangle (frame) of a panel as laid out by the last save:
 * r = {x, y, w, h} in pt from the top left.  Returns 0, or -1 before any save. */
int pl_axes_frame(const pl_axes *a, double r[4]);

/* The panel legend's box from the last save ({x, y, w, h}, pt).  Returns 0,
 * or -1 when the panel drew no legend. */
int pl_axes_legend_box(const pl_axes *a, double r[4]);

/* The boxes ({x0, y0, x1, y1}, pt) of the marker-line labels the last save
 * drew, at most max of them.  Returns how many. */
int pl_axes_vline_label_boxes(const pl_axes *a, double (*r)[4], int max);

/* Whether the last save drew the label of the panel's k-th marker line (in
 * the order added): 0 when it has none, lies outside the x range, or found
 * no place clear of the other labels, the legend, the curves, markers and
 * arrows. */
int pl_axes_vline_labelled(const pl_axes *a, int k);

/* Stop the helper threads and release the calling thread's font map and
 * PNG buffers (end of program, or of a thread that drew; optional). */
void pl_shutdown(void);

#endif
