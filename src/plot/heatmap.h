/* heatmap.h: a quantity on the grid of two swept keys -> heat maps with a
 * colour bar (PNG, SVG, PDF) and their data as long-form CSV.
 *
 * Cells sit at the swept values (edges half-way between neighbours), tick
 * labels are the swept values themselves, a cell with no value (NaN) is
 * hatched grey and named beside the colour bar.  Curves given in the keys'
 * own values (e.g. two-parameter fold curves) are drawn over the map.  With
 * a third key, one map per value (small multiples) shares one colour scale.
 * The colour map is perceptually uniform (see hm_cmap_viridis). */
#ifndef CP_HEATMAP_H
#define CP_HEATMAP_H

#include <stddef.h>

#include "plot.h"

#define HM_MAX_PANELS (PL_MAX_ROWS * PL_MAX_COLS)

/* A viridis-like colour map built here, not copied: straight segments in
 * the Oklab colour space through viridis's five landmark colours
 * (#440154, #3b528b, #21918c, #5ec962, #fde725), walked at constant speed,
 * so equal steps in t are equal perceived steps and lightness rises
 * monotonically (it stays readable in grey).  t outside [0, 1] is clamped. */
pl_rgb hm_cmap_viridis(double t);

/* sRGB colour -> Oklab (L, a, b); L is perceived lightness in [0, 1]. */
void hm_oklab(pl_rgb c, double lab[3]);

/* How an axis places the swept values. */
typedef enum {
  HM_SCALE_AUTO = 0, /* linear if evenly spaced, log if evenly spaced in log, else index */
  HM_SCALE_LINEAR,
  HM_SCALE_LOG,      /* all values > 0 */
  HM_SCALE_INDEX     /* one equal cell per value, in order */
} hm_scale;

typedef struct {
  const char *name;  /* the key as a CSV column ("f") */
  const char *label; /* axis label (markup) */
  int n;             /* number of swept values (>= 1) */
  const double *v;   /* n, strictly increasing */
  hm_scale scale;
} hm_axis;

/* An overlay curve in the keys' values (NaN breaks it). */
typedef struct {
  size_t n;
  const double *x, *y;
} hm_curve;

/* One map: the quantity at every grid point, optional overlay curves. */
typedef struct {
  const char *title;  /* above the map (markup; NULL: none), e.g. the third key's value */
  double value;       /* the third key's value for the CSV (ignored without third_name) */
  const double *z;    /* x.n * y.n: z[j * x.n + i] at (x.v[i], y.v[j]); NaN: no value */
  int ncurve;
  const hm_curve *curve;
} hm_panel;

typedef struct {
  hm_axis x, y;
  const char *third_name;    /* CSV column of the panels' key (NULL: one map) */
  const char *qname;         /* CSV column of the quantity */
  const char *qlabel;        /* colour-bar label (markup) */
  const char *title;         /* figure title (markup) or NULL */
  const char *missing_label; /* what a hatched cell means (NULL: "no value") */
  const char *curve_label;   /* legend entry of the overlay curves (NULL: none) */
  double zlo, zhi;           /* colour range; NaN: the data's range */
  int zinteger;              /* the quantity is a count: whole-number ticks, each value a colour band's centre */
  int npanel;                /* 1..HM_MAX_PANELS */
  const hm_panel *panel;
  unsigned formats;          /* PL_PNG | PL_SVG | PL_PDF */
  double width_mm, height_mm, font_pt, dpi; /* 0: defaults (175 mm, from the grid, 8 pt, 300) */
} hm_map;

/* The scale an axis would use (resolves HM_SCALE_AUTO); -1 on a bad axis. */
int hm_axis_scale(const hm_axis *ax);

/* The coordinate of key value v on the axis (linear: v, log: log10 v,
 * index: piecewise-linear in the values, extrapolated at the ends). */
double hm_axis_coord(const hm_axis *ax, int scale, double v);

/* Cell edges of the axis in its coordinate (n + 1 values into e). */
void hm_axis_edges(const hm_axis *ax, int scale, double *e);

/* Write outbase.<fmt> for each format and outbase.csv (header, then one
 * row per cell: [third,] x, y, quantity; full precision; "nan" for no
 * value).  Returns 0 or -1 + err. */
int hm_write(const hm_map *m, const char *outbase, char *err, size_t errsz);

#endif
