/* csv.c: full-precision numbers for CSV files (csv.h).
 *
 * The result is what the loop
 *     for (p = 15; p <= 17; p++) { snprintf(out, n, "%.*g", p, v); if (strtod(out, NULL) == v) break; }
 * gives (csv_fmt_ref), from the shortest round-trip digits (dtoa.h) laid out
 * as %g lays them out: no printf, no strtod, ~12x less CPU than the loop.  Why
 * that is the loop's answer, for a normal double v with L shortest digits
 * (its read-back interval is under 2.3e-16 v wide):
 *   - L <= 15: %.15g reads back, and no other 15-digit decimal lies within
 *     the interval (they are over 1e-15 v apart): %.15g is those digits.
 *   - L = 16 or 17: %.15g (and at 17, %.16g) cannot read back, else fewer
 *     digits would; %.Lg is the L-digit decimal nearest v, ties to even,
 *     which the shortest digits are too (the closest that reads back, ties
 *     to even) -- unless v is a power of 2: its interval is half as wide
 *     below v as above, so the nearest L-digit decimal may lie below, outside
 *     it, while a farther one above reads back (then the loop takes L + 1).
 * Those powers of 2 (L >= 16; of the 4 092 normal +-2^e) and subnormals
 * (|v| < 2.2e-308: a wider interval) take the loop itself; computed values
 * are rarely either.  tests/test_csv.c checks the whole against the loop;
 * bench/bench_csv.c times it. */
#include "csv.h"

#include "dtoa.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

char *csv_fmt_ref(char *out, size_t n, double v) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(out, n, "%.*g", prec, v);
    if (strtod(out, NULL) == v) break;
  }
  return out;
}

/* %.{prec}g's layout of the k digits d (d[0] != 0) times 10^x, trailing
 * zeros dropped, at b (32 bytes); returns the length */
static int layout(char *b, int neg, const char *d, int k, int x, int prec) {
  while (k > 1 && d[k - 1] == '0') k--;
  int j = 0;
  if (neg) b[j++] = '-';
  if (x < -4 || x >= prec) {
    b[j++] = d[0];
    if (k > 1) {
      b[j++] = '.';
      memcpy(b + j, d + 1, (size_t)(k - 1));
      j += k - 1;
    }
    int ax = abs(x);
    b[j++] = 'e';
    b[j++] = x < 0 ? '-' : '+';
    if (ax >= 100) b[j++] = (char)('0' + ax / 100);
    b[j++] = (char)('0' + ax / 10 % 10);
    b[j++] = (char)('0' + ax % 10);
  } else if (x >= 0) {
    for (int i = 0; i <= x; i++) b[j++] = i < k ? d[i] : '0';
    if (k > x + 1) {
      b[j++] = '.';
      memcpy(b + j, d + x + 1, (size_t)(k - x - 1));
      j += k - x - 1;
    }
  } else {
    b[j++] = '0';
    b[j++] = '.';
    for (int i = 0; i < -x - 1; i++) b[j++] = '0';
    memcpy(b + j, d, (size_t)k);
    j += k;
  }
  b[j] = '\0';
  return j;
}

/* v is +-2^e: its read-back interval is half as wide below as above */
static int pow2(double v) {
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  return (bits & ((UINT64_C(1) << 52) - 1)) == 0;
}

/* the text of the values both formats print without digits: NaN (with its
 * sign bit as printf shows it, or without), the infinities, the zeros, at
 * b; returns the length, or -1 for any other value */
static int special(char *b, double v, int nan_sign) {
  const char *t = isnan(v) ? (nan_sign && signbit(v) ? "-nan" : "nan")
                  : isinf(v) ? (v > 0 ? "inf" : "-inf")
                  : v == 0.0 ? (signbit(v) ? "-0" : "0")
                             : NULL;
  if (!t) return -1;
  size_t len = strlen(t);
  memcpy(b, t, len + 1);
  return (int)len;
}

/* csv_fmt into b (32 bytes); returns the length */
static int fmt(char *b, double v) {
  int len = special(b, v, 0);
  if (len >= 0) return len;
  if (fpclassify(v) == FP_SUBNORMAL) return (int)strlen(csv_fmt_ref(b, 32, v));
  char d[20];
  int x, k = cp_dtoa_shortest(v, d, &x);
  if (k >= 16 && pow2(v)) return (int)strlen(csv_fmt_ref(b, 32, v));
  return layout(b, signbit(v) != 0, d, k, x, k <= 15 ? 15 : k);
}

/* csv_fmt17 into b (32 bytes); returns the length */
static int fmt17(char *b, double v) {
  int len = special(b, v, 1);
  if (len >= 0) return len;
  char d[20];
  int x;
  cp_dtoa_prec(v, 17, d, &x);
  return layout(b, signbit(v) != 0, d, 17, x, 17);
}

/* b[0..len) as a C string into out[0..n) (cut to fit) */
static char *copy_out(char *out, size_t n, const char *b, size_t len) {
  if (len >= n) len = n ? n - 1 : 0;
  memcpy(out, b, len);
  if (n) out[len] = '\0';
  return out;
}

char *csv_fmt(char *out, size_t n, double v) {
  char b[32];
  return copy_out(out, n, b, (size_t)fmt(b, v));
}

char *csv_fmt17(char *out, size_t n, double v) {
  char b[32];
  return copy_out(out, n, b, (size_t)fmt17(b, v));
}

void csv_num(FILE *fp, double v) {
  char b[32];
  fwrite(b, 1, (size_t)fmt(b, v), fp);
}

/* ",v[0],v[1],..." by f, the whole row (up to 16 numbers at a time) in one write */
static void row(FILE *fp, const double *v, int n, int (*f)(char *, double)) {
  char b[16 * 33];
  size_t j = 0;
  for (int i = 0; i < n; i++) {
    if (j + 33 > sizeof b) {
      fwrite(b, 1, j, fp);
      j = 0;
    }
    b[j++] = ',';
    j += (size_t)f(b + j, v[i]);
  }
  fwrite(b, 1, j, fp);
}

void csv_nums(FILE *fp, const double *v, int n) { row(fp, v, n, fmt); }

void csv_nums17(FILE *fp, const double *v, int n) { row(fp, v, n, fmt17); }
