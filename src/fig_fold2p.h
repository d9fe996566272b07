/* fig_fold2p.h: a case's fold and Neimark-Sacker curves (analysis row fold2p) -> the (sigma1, q) figure and its CSV.
 *
 * The draw function of the figure registry's "fold2p" row (figtypes.c):
 * fold curves solid (inside them the response is three-valued: hysteresis),
 * NS curves long-dashed (dotted where the critical pair is real: neutral
 * saddle, no bifurcation), cusps as triangles, the case's value of q as a
 * thin line with the folds (x) and NS points (diamonds) of its harmonic-
 * balance response on it. */
#ifndef CP_FIG_FOLD2P_H
#define CP_FIG_FOLD2P_H

#include <stddef.h>

#include "figtypes.h"

/* 0 drawn, 1 nothing to draw (no curves for this case), -1 + err. */
int fig_draw_fold2p(const fig_job *j, char *err, size_t errsz);

#endif
