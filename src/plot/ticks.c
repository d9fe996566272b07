/* ticks.c: nice ticks (1-2-5), shared exponent/offset, number formatting. */
#include "ticks.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MINUS "\xe2\x88\x92" /* U+2212, the typographic minus */
#define TIMES "\xc3\x97"     /* U+00D7 */

/* Copy s into out replacing ASCII '-' by U+2212. */
static void put_minus(const char *s, char *out, size_t outsz) {
  size_t j = 0;
  for (; *s && j + 4 < outsz; s++) {
    if (*s == '-') {
      memcpy(out + j, MINUS, 3);
      j += 3;
    } else {
      out[j++] = *s;
    }
  }
  out[j] = '\0';
}

void pl_format_number(double v, int sig, char *out, unsigned outsz) {
  char buf[64], mant[40], ex[16];
  if (outsz == 0) return;
  if (sig < 1) sig = 1;
  if (sig > 17) sig = 17;
  if (!isfinite(v)) {
    snprintf(out, outsz, "%s", isnan(v) ? "NaN" : (v > 0 ? "∞" : MINUS "∞"));
    return;
  }
  if (v == 0.0) {
    snprintf(out, outsz, "0");
    return;
  }
  int e = (int)floor(log10(fabs(v)));
  if (e >= -3 && e < 5) {
    int prec = sig > e + 1 ? sig : e + 1;
    snprintf(buf, sizeof buf, "%.*g", prec, v);
    put_minus(buf, out, outsz);
    return;
  }
  double m = v / pow(10.0, e);
  snprintf(buf, sizeof buf, "%.*g", sig, m);
  /* rounding may carry the mantissa to 10 */
  if (fabs(atof(buf)) >= 10.0) {
    e++;
    snprintf(buf, sizeof buf, "%.*g", sig, v / pow(10.0, e));
  }
  put_minus(buf, mant, sizeof mant);
  snprintf(buf, sizeof buf, "%d", e);
  put_minus(buf, ex, sizeof ex);
  if (strcmp(mant, "1") == 0)
    snprintf(out, outsz, "10<sup>%s</sup>", ex);
  else if (strcmp(mant, MINUS "1") == 0)
    snprintf(out, outsz, MINUS "10<sup>%s</sup>", ex);
  else
    snprintf(out, outsz, "%s" TIMES "10<sup>%s</sup>", mant, ex);
}

void pl_range_pad(double *lo, double *hi, double frac) {
  if (!isfinite(*lo) || !isfinite(*hi) || *lo > *hi) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  double mag = fmax(fabs(*lo), fabs(*hi));
  double span = *hi - *lo;
  if (!(span > 64.0 * DBL_EPSILON * mag) || span < 1e-300) {
    /* constant signal: widen around the value so the line sits mid-panel */
    double c = 0.5 * (*lo + *hi);
    double h = fabs(c) > 1e-300 ? 0.05 * fabs(c) : 1.0;
    *lo = c - h;
    *hi = c + h;
    return;
  }
  *lo -= frac * span;
  *hi += frac * span;
}

static const double MANT[3] = {1.0, 2.0, 5.0};

/* Count of multiples of s in [lo, hi] (a hair of tolerance at both ends). */
static double count_in(double lo, double hi, double s) {
  return floor(hi / s + 1e-9) - ceil(lo / s - 1e-9) + 1.0;
}

/* Linear ticks with at most maxn majors (see ticks.h). */
static int ticks_linear_n(double lo, double hi, int maxn, pl_ticks *t) {
  memset(t, 0, sizeof *t);
  if (!isfinite(lo) || !isfinite(hi) || !(hi > lo)) return -1;
  double w = hi - lo;
  double mag = fmax(fabs(lo), fabs(hi));
  if (!isfinite(w) || !(w > 64.0 * DBL_EPSILON * mag)) return -1;
  if (maxn > PL_MAX_TICKS) maxn = PL_MAX_TICKS;
  if (maxn < 2) maxn = 2;

  /* choose the 1-2-5 step whose count is closest (in ratio) to 5.5 */
  int k0 = (int)floor(log10(w));
  double best_s = 0.0, best_score = 1e300;
  int best_k = 0, best_m = 0;
  for (int pass = 0; pass < 2 && best_s == 0.0; pass++) {
    int minn = pass == 0 ? 4 : 2;
    for (int k = k0 - 2; k <= k0 + 1; k++) {
      for (int mi = 0; mi < 3; mi++) {
        double s = MANT[mi] * pow(10.0, k);
        double c = count_in(lo, hi, s);
        if (c < minn || c > maxn) continue;
        double score = fabs(log(c / 5.5));
        if (score < best_score - 1e-12) {
          best_score = score;
          best_s = s;
          best_k = k;
          best_m = mi;
        }
      }
    }
  }
  if (best_s == 0.0) return -1;
  double s = best_s;
  t->step = s;

  /* a shared offset when labels would need more than 5 digits */
  double o = 0.0;
  int digits = (int)floor(log10(mag)) - best_k + 1;
  if (digits > 5 && lo * hi > 0.0) {
    double q = pow(10.0, floor(log10(w)) + 1.0);
    o = floor(lo / q) * q;
  }
  t->offset = o;

  double slo = lo - o, shi = hi - o;
  double i0 = ceil(slo / s - 1e-9), i1 = floor(shi / s + 1e-9);
  double maxabs = 0.0;
  for (double i = i0; i <= i1 && t->n < PL_MAX_TICKS; i += 1.0) {
    double v = o + i * s;
    if (v < lo) v = lo; /* within the tolerance: clamp onto the range */
    if (v > hi) v = hi;
    t->v[t->n++] = v;
    if (fabs(i * s) > maxabs) maxabs = fabs(i * s);
  }

  /* a shared exponent for very large or small labels */
  int e = 0;
  if (maxabs >= 1e4 || (maxabs > 0.0 && maxabs < 1e-2)) e = (int)floor(log10(maxabs));
  t->exponent = e;
  int dec = e - best_k;
  if (dec < 0) dec = 0;
  double mant = MANT[best_m];
  for (int j = 0; j < t->n; j++) {
    char buf[64];
    double i = i0 + j;
    double val = i * mant * pow(10.0, best_k - e);
    if (i == 0.0) val = 0.0; /* never "-0" */
    snprintf(buf, sizeof buf, "%.*f", dec, val);
    put_minus(buf, t->label[j], PL_LABEL_MAX);
  }

  /* annotation: "×10^e", "+ offset" or both */
  char ebuf[48] = "", obuf[72] = "";
  if (e != 0) {
    char n[8], nm[24];
    snprintf(n, sizeof n, "%d", e);
    put_minus(n, nm, sizeof nm);
    snprintf(ebuf, sizeof ebuf, TIMES "10<sup>%s</sup>", nm);
  }
  if (o != 0.0) {
    char num[60];
    pl_format_number(fabs(o), 15, num, sizeof num);
    snprintf(obuf, sizeof obuf, "%s %s", o < 0 ? MINUS : "+", num);
  }
  snprintf(t->annot, sizeof t->annot, "%s%s%s", ebuf, (e != 0 && o != 0.0) ? " " : "", obuf);

  /* minor ticks: fifths of 1 and 5 steps, quarters of 2 steps */
  int sub = best_m == 1 ? 4 : 5;
  double ms = s / sub;
  double j0 = ceil(slo / ms - 1e-9), j1 = floor(shi / ms + 1e-9);
  for (double j = j0; j <= j1 && t->nminor < PL_MAX_MINOR; j += 1.0) {
    if (fmod(fabs(j), (double)sub) == 0.0) continue;
    t->minor[t->nminor++] = o + j * ms;
  }
  return 0;
}

int pl_ticks_linear(double lo, double hi, pl_ticks *t) {
  return ticks_linear_n(lo, hi, 10, t);
}

int pl_ticks_linear_max(double lo, double hi, int maxn, pl_ticks *t) {
  return ticks_linear_n(lo, hi, maxn, t);
}

int pl_ticks_log(double lo, double hi, pl_ticks *t) {
  memset(t, 0, sizeof *t);
  if (!isfinite(lo) || !isfinite(hi) || !(lo > 0.0) || !(hi > lo)) return -1;
  double l0 = log10(lo), l1 = log10(hi), d = l1 - l0;
  if (d >= 2.0) {
    /* decades: every m-th power of ten, at most 8 labels */
    static const int steps[] = {1, 2, 3, 5, 10, 20, 25, 50, 100};
    int m = 100;
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
      if (count_in(l0, l1, steps[i]) <= 8) {
        m = steps[i];
        break;
      }
    }
    t->step = m;
    double k0 = ceil(l0 / m - 1e-9), k1 = floor(l1 / m + 1e-9);
    for (double k = k0; k <= k1 && t->n < PL_MAX_TICKS; k += 1.0) {
      char n[16], nm[32];
      int p = (int)(k * m);
      t->v[t->n] = pow(10.0, p);
      snprintf(n, sizeof n, "%d", p);
      put_minus(n, nm, sizeof nm);
      snprintf(t->label[t->n], PL_LABEL_MAX, "10<sup>%s</sup>", nm);
      t->n++;
    }
    for (int p = (int)floor(l0); p <= (int)ceil(l1) && t->nminor < PL_MAX_MINOR; p++) {
      if (m == 1) {
        for (int j = 2; j <= 9 && t->nminor < PL_MAX_MINOR; j++) {
          double v = j * pow(10.0, p);
          if (v >= lo && v <= hi) t->minor[t->nminor++] = v;
        }
      } else if (p % m != 0 && m <= 5) {
        double v = pow(10.0, p);
        if (v >= lo && v <= hi) t->minor[t->nminor++] = v;
      }
    }
    return 0;
  }
  if (d >= 0.5) {
    /* about one decade: mantissas 1-2-5, or all nine when that is too few */
    static const int set125[] = {1, 2, 5}, set9[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    for (int pass = 0; pass < 2; pass++) {
      const int *ms = pass == 0 ? set125 : set9;
      int nm = pass == 0 ? 3 : 9;
      t->n = 0;
      for (int p = (int)floor(l0); p <= (int)ceil(l1); p++) {
        for (int j = 0; j < nm && t->n < PL_MAX_TICKS; j++) {
          double v = ms[j] * pow(10.0, p);
          if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) t->v[t->n++] = fmin(fmax(v, lo), hi);
        }
      }
      if (t->n >= 3) break;
    }
    for (int j = 0; j < t->n; j++) pl_format_number(t->v[j], 3, t->label[j], PL_LABEL_MAX);
    t->step = 0.0;
    for (int p = (int)floor(l0); p <= (int)ceil(l1); p++) {
      for (int j = 1; j <= 9 && t->nminor < PL_MAX_MINOR; j++) {
        double v = j * pow(10.0, p);
        int major = 0;
        for (int q = 0; q < t->n; q++)
          if (fabs(t->v[q] - v) <= 1e-9 * v) major = 1;
        if (!major && v >= lo && v <= hi) t->minor[t->nminor++] = v;
      }
    }
    return 0;
  }
  /* inside one decade a linear tick set reads best */
  return pl_ticks_linear(lo, hi, t);
}

static int whole_step(const pl_ticks *t) { return t->step > 0.999 && fabs(t->step - round(t->step)) < 1e-9; }

int pl_ticks_integer_max(double lo, double hi, int maxn, pl_ticks *t) {
  int bad = pl_ticks_linear_max(lo, hi, maxn, t);
  for (int n = maxn - 1; !bad && n >= 2 && !whole_step(t); n--) bad = pl_ticks_linear_max(lo, hi, n, t);
  if (bad || !whole_step(t)) {
    /* a range under one step of 1: the whole numbers inside, if any */
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || ceil(lo) > floor(hi)) return -1;
    memset(t, 0, sizeof *t);
    for (double v = ceil(lo); v <= floor(hi) && t->n < PL_MAX_TICKS; v += 1.0) {
      t->v[t->n] = v;
      pl_format_number(v, 6, t->label[t->n], sizeof t->label[t->n]);
      t->n++;
    }
    t->step = 1.0;
  }
  t->nminor = 0;
  return 0;
}
