/* plot_width.c: a figure width from the command line ("single", "double",
 * "120mm", "300pt") -> millimetres.  Apart from plot.c, in cp_util: the
 * front end parses --width without the plot library (engine.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "plot.h"

int pl_parse_width(const char *s, double *mm, char *err, size_t errsz) {
  if (!s || !*s) {
    cp_errf(err, errsz, "empty figure width");
    return -1;
  }
  if (strcmp(s, "single") == 0) {
    *mm = PL_WIDTH_SINGLE_MM;
    return 0;
  }
  if (strcmp(s, "double") == 0) {
    *mm = PL_WIDTH_DOUBLE_MM;
    return 0;
  }
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || errno || !isfinite(v) || v <= 0) {
    cp_errf(err, errsz, "figure width '%s': expected single, double or a length like 120mm", s);
    return -1;
  }
  while (*end && isspace((unsigned char)*end)) end++;
  double f;
  if (*end == '\0' || strcmp(end, "mm") == 0) f = 1.0;
  else if (strcmp(end, "pt") == 0) f = 1.0 / (72.0 / 25.4); /* 1 / PT_PER_MM (plot_int.h), as plot.c had it */
  else if (strcmp(end, "in") == 0) f = 25.4;
  else if (strcmp(end, "cm") == 0) f = 10.0;
  else {
    cp_errf(err, errsz, "figure width '%s': unknown unit '%s' (mm, cm, pt, in)", s, end);
    return -1;
  }
  *mm = v * f;
  return 0;
}
