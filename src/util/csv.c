/* csv.c: full-precision numbers for CSV files (csv.h).
 *
 * The result is what the loop
 *     for (p = 15; p <= 17; p++) { snprintf(out, n, "%.*g", p, v); if (strtod(out, NULL) == v) break; }
 * gives (csv_fmt_ref), from one %.16e conversion instead of up to three %g
 * ones: its 17 digits are rounded to 15 and 16 as text, each candidate
 * checked by strtod, and the first that reads back is laid out as %g lays
 * it out.  Where rounding the 17 digits cannot tell which way %.*g rounds
 * (the digits cut off read exactly half), that candidate is made by
 * snprintf.  Three times faster than the loop: the CSV files of a case hold
 * ~10^5 numbers. */
#include "csv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

char *csv_fmt_ref(char *out, size_t n, double v) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(out, n, "%.*g", prec, v);
    if (strtod(out, NULL) == v) break;
  }
  return out;
}

/* %g's layout of the k digits d (d[0] != 0 unless the value is 0) times
 * 10^x, trailing zeros dropped */
static void layout(char *out, size_t n, int neg, const char *d, int k, int x) {
  while (k > 1 && d[k - 1] == '0') k--;
  char b[48];
  int j = 0;
  if (neg) b[j++] = '-';
  if (x < -4 || x >= 17) {
    b[j++] = d[0];
    if (k > 1) {
      b[j++] = '.';
      for (int i = 1; i < k; i++) b[j++] = d[i];
    }
    int ax = abs(x);
    b[j++] = 'e';
    b[j++] = x < 0 ? '-' : '+';
    if (ax >= 100) b[j++] = (char)('0' + ax / 100);
    b[j++] = (char)('0' + ax / 10 % 10);
    b[j++] = (char)('0' + ax % 10);
    b[j] = '\0';
  } else if (x >= 0) {
    for (int i = 0; i <= x; i++) b[j++] = i < k ? d[i] : '0';
    if (k > x + 1) {
      b[j++] = '.';
      for (int i = x + 1; i < k; i++) b[j++] = d[i];
    }
    b[j] = '\0';
  } else {
    b[j++] = '0';
    b[j++] = '.';
    for (int i = 0; i < -x - 1; i++) b[j++] = '0';
    for (int i = 0; i < k; i++) b[j++] = d[i];
    b[j] = '\0';
  }
  size_t len = (size_t)j + strlen(b + j);
  if (len >= n) len = n ? n - 1 : 0;
  memcpy(out, b, len);
  if (n) out[len] = '\0';
}

/* the decimal text of x (|x| < 1000) at s */
static void exp_text(char *s, int x) {
  int j = 0, ax = abs(x);
  if (x < 0) s[j++] = '-';
  if (ax >= 100) s[j++] = (char)('0' + ax / 100);
  if (ax >= 10) s[j++] = (char)('0' + ax / 10 % 10);
  s[j++] = (char)('0' + ax % 10);
  s[j] = '\0';
}

char *csv_fmt(char *out, size_t n, double v) {
  if (isnan(v)) {
    snprintf(out, n, "nan");
    return out;
  }
  if (isinf(v)) {
    snprintf(out, n, v > 0 ? "inf" : "-inf");
    return out;
  }
  char e[40], dig[17];
  snprintf(e, sizeof e, "%.16e", v); /* [-]d.dddddddddddddddde[+-]xx: 17 digits */
  const char *p = e;
  int neg = *p == '-', nd = 0;
  if (neg) p++;
  for (; *p && *p != 'e' && nd < 17; p++)
    if (*p != '.') dig[nd++] = *p;
  int x = atoi(p + 1);
  for (int k = 15; k <= 16; k++) {
    /* the cut-off digits: below half, above half, or exactly half as far as 17 digits show */
    int half = dig[k] == '5', up = dig[k] > '5';
    for (int i = k + 1; i < 17; i++) half &= dig[i] == '0', up |= dig[k] == '5' && dig[i] != '0';
    if (half) {
      /* %g rounds the exact binary value: ask it */
      snprintf(out, n, "%.*g", k, v);
      if (strtod(out, NULL) == v) return out;
      continue;
    }
    /* a candidate farther from v than half its ulp cannot read back: skip the strtod.
     * The 17 digits are v to half a unit of their last place (u); the cut-off ones
     * put the candidate dist units from them */
    int dropped = 0, unit = 1;
    for (int i = k; i < 17; i++) dropped = dropped * 10 + (dig[i] - '0'), unit *= 10;
    double dist = up ? unit - dropped : dropped, u = pow(10.0, x - 16), half_ulp;
    int ex;
    frexp(v, &ex);
    half_ulp = ldexp(1.0, ex - 54 < -1075 ? -1075 : ex - 54);
    if ((dist - 0.5) * u > half_ulp * (1.0 + 1e-9)) continue;
    char d[17];
    int xk = x;
    memcpy(d, dig, (size_t)k);
    if (up) {
      int i = k - 1;
      while (i >= 0 && d[i] == '9') d[i--] = '0';
      if (i >= 0) {
        d[i]++;
      } else { /* 99..9 -> 100..0 */
        d[0] = '1';
        xk++;
      }
    }
    char c[48];
    int j = 0;
    if (neg) c[j++] = '-';
    c[j++] = d[0];
    c[j++] = '.';
    memcpy(c + j, d + 1, (size_t)(k - 1));
    j += k - 1;
    c[j++] = 'e';
    exp_text(c + j, xk);
    if (strtod(c, NULL) == v) {
      /* %.*g switches to exponents from 10^k on, which the loop's precision k decides */
      if (xk >= k) {
        snprintf(out, n, "%.*g", k, v);
        return out;
      }
      layout(out, n, neg, d, k, xk);
      return out;
    }
  }
  if (x >= 17) {
    snprintf(out, n, "%.17g", v);
    return out;
  }
  layout(out, n, neg, dig, 17, x); /* 17 digits always read back */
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
