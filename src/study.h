/* study.h: a case group with two or more sweep keys (a parameter study)
 * -> headline numbers per case, maps over the first two keys (small
 * multiples over a third), OUT/<group>/study.csv and the study table pages.
 *
 * Axes: the case file's first sweep key is x, the second y, a third one
 * panel per value (at most HM_MAX_PANELS, evenly chosen); cases with a
 * fourth key's value other than its first are left out of the maps (all
 * are in study.csv and the table).  Each quantity is one row of
 * study_quantities[]: to add one, write its value function in study.c and
 * add a row there and a map row in figtypes.c. */
#ifndef CP_STUDY_H
#define CP_STUDY_H

#include <stddef.h>

#include "buf.h"
#include "figures.h"
#include "heatmap.h"
#include "run.h"

/* One headline number of a case. */
typedef struct {
  const char *id;    /* CSV column and map file stem fig_map_<id> */
  const char *label; /* colour-bar label (markup) */
  const char *title; /* map title (plain) */
  double (*value)(const case_run *r); /* NaN: not computed for this case */
  int count;         /* a whole number (the map's colour bar ticks only those) */
} study_quantity;

extern const study_quantity study_quantities[];
extern const size_t n_study_quantities;

/* Line figures overlay at most this many cases of a group per panel (so
 * the 9-colour muted palette never repeats within one). */
#define STUDY_MAX_CURVES 8

/* 1 when case i of g is drawn in the group's line figures: all of them up
 * to STUDY_MAX_CURVES, else that many evenly spread over the cases (first
 * and last included); every case stays in the maps and the table. */
int study_curve_shown(const cp_group *g, int i);

/* The sentence a caption adds when a group has more cases than its line
 * figures draw: "8 of N cases shown (...): <their labels>. ..." into out.
 * 0 or -1 (out of memory). */
int study_shown_text(const cp_group *g, cp_str *out);

/* The palette for a group's line figures: the muted 9-colour one when more
 * than 7 curves are drawn, else p. */
pl_palette study_palette(const cp_group *g, pl_palette p);

/* 1 when the group is a study (its cases have two or more sweep keys). */
int study_is(const cp_group *g);

/* The map of quantity q for the group into outbase.{formats,csv}.  Returns
 * 0 drawn, 1 nothing to draw (not a study, or no case has the quantity),
 * -1 + err. */
int study_map(const group_run *gr, size_t q, const fig_opts *fo, const char *outbase, char *err, size_t errsz);

/* 1 when the group gets study.csv and the table pages: a study, or a
 * sweep of more cases than its line figures draw. */
int study_has_table(const cp_group *g);

/* "N cases over f (10 values, 0.002 … 0.02) × p (...); ..." into out.  0 or -1. */
int study_axes_text(const cp_group *g, cp_str *out);

/* The curves drawn over the map panel of third-key value `third` (NaN: no
 * third key), from the cases' two-parameter fold curves (analysis.fold2p,
 * parameter q): a map over (p, q) gets the fold curves of the panel's
 * first case with them (sigma1 = p - 1); a map with q on one axis and
 * another key on the other gets each row's cusp (the smallest q where
 * that row's folds merge), joined row to row.  *out holds *n curves whose
 * points are in *pts (caller frees both); label: their legend text ("" when
 * none).  0 (possibly no curve) or -1 out of memory. */
int study_overlay(const group_run *gr, double third, hm_curve **out, int *n, double **pts, char *label,
                  size_t labelsz);

/* study.csv (one row per case: name, swept values, status, every
 * quantity at full precision) and the table pages study.html,
 * study_2.html, ... (rows_per_page rows each, plain HTML links between
 * them, sortable by clicking a heading where JavaScript runs) in dir;
 * each case links to its data folder.  0, 1 no table (study_has_table), or -1 + err. */
int study_write_table(const group_run *gr, const char *dir, int rows_per_page, char *err, size_t errsz);

#endif
