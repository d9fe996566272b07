/* plot_int.h: shared internals of the plot module (font map, tick fitting). */
#ifndef CP_PLOT_INT_H
#define CP_PLOT_INT_H

#include <pango/pangocairo.h>

#include "plot.h"

/* The process-wide Pango font map over the private DejaVu set (created on
 * first use; NULL if Pango could not create one).  Owned by the module. */
PangoFontMap *pl_font_map(void);

/* 1 when the private DejaVu set is in use, 0 when falling back to the system. */
int pl_font_private(void);

#endif
