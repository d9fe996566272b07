/* bench_csv.c: the cost of one CSV number (csv.h): ns per number for the
 * plain %.15g..%.17g loop (csv_fmt_ref), the previous csv_fmt (one %.16e
 * conversion and strtod checks, copied below as it was) and the current one
 * (shortest digits by double-conversion), on a trajectory-like set and on
 * random bit patterns; and printf's %.17g against csv_fmt17 (trajectory.csv's
 * state columns).  CPU time of this thread, best of 5.  Each pair agrees byte
 * for byte (tests/test_csv.c; counted again here).  Not a test. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "csv.h"

/* ---- the previous csv_fmt (commit 7a25deb), verbatim but for the names ---- */

/* %g's layout of the k digits d (d[0] != 0 unless the value is 0) times
 * 10^x, trailing zeros dropped */
static void old_layout(char *out, size_t n, int neg, const char *d, int k, int x) {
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
static void old_exp_text(char *s, int x) {
  int j = 0, ax = abs(x);
  if (x < 0) s[j++] = '-';
  if (ax >= 100) s[j++] = (char)('0' + ax / 100);
  if (ax >= 10) s[j++] = (char)('0' + ax / 10 % 10);
  s[j++] = (char)('0' + ax % 10);
  s[j] = '\0';
}

static char *old_fmt(char *out, size_t n, double v) {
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
    old_exp_text(c + j, xk);
    if (strtod(c, NULL) == v) {
      /* %.*g switches to exponents from 10^k on, which the loop's precision k decides */
      if (xk >= k) {
        snprintf(out, n, "%.*g", k, v);
        return out;
      }
      old_layout(out, n, neg, d, k, xk);
      return out;
    }
  }
  if (x >= 17) {
    snprintf(out, n, "%.17g", v);
    return out;
  }
  old_layout(out, n, neg, dig, 17, x); /* 17 digits always read back */
  return out;
}


/* ---- the benchmark -------------------------------------------------------- */

typedef char *(*fmt_fn)(char *, size_t, double);

static double cpu_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static volatile size_t sink; /* keeps the formatting from being optimised away */

/* ns per number, best of 5 passes over v[0..n) */
static double ns_per(fmt_fn f, const double *v, int n) {
  double best = 1e30;
  for (int r = 0; r < 5; r++) {
    char b[40];
    size_t s = 0;
    double t0 = cpu_now();
    for (int i = 0; i < n; i++) s += strlen(f(b, sizeof b, v[i]));
    double dt = cpu_now() - t0;
    sink += s;
    if (dt < best) best = dt;
  }
  return best / n * 1e9;
}

static char *printf17(char *out, size_t n, double v) {
  snprintf(out, n, "%.17g", v);
  return out;
}

static void row(const char *label, const double *v, int n) {
  fmt_fn fn[3] = {csv_fmt_ref, old_fmt, csv_fmt};
  double ns[3];
  for (int k = 0; k < 3; k++) ns[k] = ns_per(fn[k], v, n);
  int differ = 0;
  for (int i = 0; i < n; i++) {
    char a[40], b[40], c[40];
    differ += strcmp(csv_fmt_ref(a, sizeof a, v[i]), old_fmt(b, sizeof b, v[i])) != 0 ||
              strcmp(a, csv_fmt(c, sizeof c, v[i])) != 0;
  }
  printf("%-30s %8.1f %8.1f %8.1f   %6.2fx %6.2fx   %d\n", label, ns[0], ns[1], ns[2], ns[0] / ns[2], ns[1] / ns[2],
         differ);
  double p = ns_per(printf17, v, n), q = ns_per(csv_fmt17, v, n);
  differ = 0;
  for (int i = 0; i < n; i++) {
    char a[40], b[40];
    differ += strcmp(printf17(a, sizeof a, v[i]), csv_fmt17(b, sizeof b, v[i])) != 0;
  }
  printf("%-30s %8.1f %8s %8.1f   %6.2fx %7s   %d\n", "  %.17g: printf, csv_fmt17", p, "", q, p / q, "", differ);
}

int main(void) {
  enum { N = 200000 };
  double *v = malloc(N * sizeof *v);
  if (!v) return 1;
  printf("bench_csv: ns per number (thread CPU time, best of 5 over %d numbers)\n", N);
  printf("%-30s %8s %8s %8s   %7s %7s   %s\n", "set", "loop", "old", "new", "loop/new", "old/new", "differ");
  /* a trajectory's columns: tau on a 0.05 grid, a decaying two-mode oscillation */
  for (int i = 0; i < N; i++) {
    double tau = (i / 4) * 0.05;
    switch (i % 4) {
      case 0: v[i] = tau; break;
      case 1: v[i] = 0.05 * exp(-0.01 * tau) * cos(0.97 * tau) + 0.01 * sin(2.3 * tau); break;
      case 2: v[i] = -0.1 * exp(-0.02 * tau) * sin(0.97 * tau + 0.3); break;
      default: v[i] = 0.3 * exp(-0.015 * tau) * cos(2.1 * tau); break;
    }
  }
  row("trajectory-like (tau, xi, ..)", v, N);
  uint64_t x = 88172645463325252ULL;
  for (int i = 0; i < N; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    v[i] = ldexp((double)(x >> 11), -53) * pow(10.0, (double)((int)(x % 13) - 6)) * ((x & 1) ? -1 : 1);
  }
  row("random, |v| in [1e-6, 1e7)", v, N);
  for (int i = 0; i < N; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    uint64_t b = x;
    memcpy(&v[i], &b, sizeof b);
    if (!isfinite(v[i])) v[i] = 1.0;
  }
  row("random bit patterns", v, N);
  free(v);
  return 0;
}
