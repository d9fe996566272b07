/* conv.h: convergence-study helper for the tests: errors at several step
 * sizes (or eps) -> the observed order, the least-squares slope of
 * log(error) against log(h). */
#ifndef CP_CONV_H
#define CP_CONV_H

#include <math.h>

/* Fitted slope of log(e[k]) against log(h[k]), k < n (n >= 2, all > 0). */
static inline double conv_slope(int n, const double *h, const double *e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < n; k++) {
    double lx = log(h[k]), ly = log(e[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

#endif
