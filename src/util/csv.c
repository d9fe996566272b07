/* csv.c: full-precision numbers for CSV files (csv.h). */
#include "csv.h"

#include <math.h>
#include <stdlib.h>

char *csv_fmt(char *out, size_t n, double v) {
  if (isnan(v)) {
    snprintf(out, n, "nan");
  } else if (isinf(v)) {
    snprintf(out, n, v > 0 ? "inf" : "-inf");
  } else {
    /* %.17g always round-trips; a shorter form is kept when it does too */
    for (int prec = 15; prec <= 17; prec++) {
      snprintf(out, n, "%.*g", prec, v);
      if (strtod(out, NULL) == v) break;
    }
  }
  return out;
}

void csv_num(FILE *fp, double v) {
  char b[40];
  fputs(csv_fmt(b, sizeof b, v), fp);
}

void csv_nums(FILE *fp, const double *v, int n) {
  for (int i = 0; i < n; i++) {
    fputc(',', fp);
    csv_num(fp, v[i]);
  }
}
