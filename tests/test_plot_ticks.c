/* test_plot_ticks: the tick generator over many ranges -> nice, inside,
 * 4-10 majors, short distinct labels; log decades; number formatting. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "ticks.h"

/* Number of UTF-8 code points in s, markup tags not counted. */
static int visible_len(const char *s) {
  int n = 0, tag = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '<') tag = 1;
    else if (*p == '>') tag = 0;
    else if (!tag && (*p & 0xC0) != 0x80) n++;
  }
  return n;
}

static void check_linear(double lo, double hi) {
  pl_ticks t;
  int rc = pl_ticks_linear(lo, hi, &t);
  CHECK_MSG(rc == 0, "range [%.17g, %.17g]", lo, hi);
  if (rc) return;
  CHECK_MSG(t.n >= 4 && t.n <= 10, "[%.17g, %.17g]: %d ticks", lo, hi, t.n);
  /* step is 1, 2 or 5 times a power of ten */
  double e = floor(log10(t.step));
  double m = t.step / pow(10.0, e);
  CHECK_MSG(fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9,
            "[%.17g, %.17g]: step %.17g", lo, hi, t.step);
  for (int i = 0; i < t.n; i++) {
    CHECK_MSG(t.v[i] >= lo && t.v[i] <= hi, "[%.17g, %.17g]: tick %.17g outside", lo, hi, t.v[i]);
    /* on the step grid (relative to the offset) */
    double k = (t.v[i] - t.offset) / t.step;
    double tol = 1e-6 + 64 * DBL_EPSILON * fmax(fabs(lo), fabs(hi)) / t.step;
    CHECK_MSG(fabs(k - round(k)) <= tol, "[%.17g, %.17g]: tick %.17g off the grid (k=%.9g)", lo,
              hi, t.v[i], k);
    if (i > 0) CHECK(t.v[i] > t.v[i - 1]);
    CHECK_MSG(visible_len(t.label[i]) <= 6, "[%.17g, %.17g]: long label '%s'", lo, hi, t.label[i]);
    CHECK_MSG(strstr(t.label[i], "00000") == NULL && strstr(t.label[i], "99999") == NULL,
              "ugly label '%s'", t.label[i]);
    for (int j = 0; j < i; j++)
      CHECK_MSG(strcmp(t.label[i], t.label[j]) != 0, "[%.17g, %.17g]: duplicate label '%s'", lo,
                hi, t.label[i]);
  }
  /* minor ticks inside the range and between majors */
  for (int i = 0; i < t.nminor; i++) CHECK(t.minor[i] >= lo - 1e-9 * t.step && t.minor[i] <= hi + 1e-9 * t.step);
}

int main(void) {
  /* many ranges: ordinary, tiny, huge, negative, across zero, narrow, offset */
  const double r[][2] = {
      {0, 1},          {0, 100},        {0, 200},          {-1, 1},         {-0.1, 0.1},
      {0.3, 0.7},      {1e-9, 3e-9},    {-5e-7, 2e-7},     {1e-300, 5e-300}, {0, 1e12},
      {-3e15, 4e15},   {1e200, 9e200},  {-100, -37},       {-1e-3, -2e-4},  {-0.013, 0.27},
      {1, 1 + 1e-12},  {0, 1e-12},      {1e12, 1e12 + 1},  {1e12, 1e12 + 7e3}, {-1e12 - 5, -1e12},
      {0.1, 0.30000000000000004}, {9.5, 10.5}, {99990, 100010}, {2.5, 2.8},  {0.999, 1.001},
      {-7.3, 42.1},    {123456, 123457}, {3.14159, 3.14160}, {0, 0.05},    {-0.35, 0.02},
  };
  for (size_t i = 0; i < sizeof r / sizeof r[0]; i++) check_linear(r[i][0], r[i][1]);
  /* a scan of widths and positions */
  for (int e = -10; e <= 10; e += 2)
    for (double w = 1.0; w < 10.0; w *= 1.37)
      for (double c = -3.0; c <= 3.0; c += 1.1) check_linear(c * pow(10.0, e), (c + w) * pow(10.0, e));

  /* 0.1 .. 0.3: labels without binary noise */
  pl_ticks t;
  CHECK(pl_ticks_linear(0.0, 0.3, &t) == 0);
  int found = 0;
  for (int i = 0; i < t.n; i++) found |= strcmp(t.label[i], "0.30") == 0 || strcmp(t.label[i], "0.3") == 0;
  CHECK(found);
  /* crossing zero: a zero label, never "-0" */
  CHECK(pl_ticks_linear(-1.0, 1.0, &t) == 0);
  found = 0;
  for (int i = 0; i < t.n; i++) {
    found |= strcmp(t.label[i], "0.0") == 0 || strcmp(t.label[i], "0") == 0;
    CHECK(strstr(t.label[i], "-0") == NULL && strstr(t.label[i], "\xe2\x88\x92" "0.0") == NULL);
  }
  CHECK(found);
  /* negative labels use the typographic minus */
  CHECK(pl_ticks_linear(-100, -37, &t) == 0);
  CHECK_STR_CONTAINS(t.label[0], "\xe2\x88\x92");
  /* huge and tiny: a shared exponent */
  CHECK(pl_ticks_linear(0, 1e12, &t) == 0);
  CHECK(t.exponent == 12 || t.exponent == 11);
  CHECK_STR_CONTAINS(t.annot, "10<sup>");
  CHECK(pl_ticks_linear(1e-9, 3e-9, &t) == 0);
  CHECK(t.exponent == -9);
  /* large offset: a shared offset, labels short */
  CHECK(pl_ticks_linear(1e12, 1e12 + 1, &t) == 0);
  CHECK(t.offset == 1e12);
  CHECK_STR_CONTAINS(t.annot, "+ 10<sup>12</sup>");
  /* bad ranges are refused */
  CHECK(pl_ticks_linear(1, 1, &t) == -1);
  CHECK(pl_ticks_linear(2, 1, &t) == -1);
  CHECK(pl_ticks_linear(NAN, 1, &t) == -1);
  CHECK(pl_ticks_linear(0, INFINITY, &t) == -1);
  CHECK(t.n == 0);

  /* padding: a constant gets a range around it; zero gets [-1, 1] */
  double lo = 3.0, hi = 3.0;
  pl_range_pad(&lo, &hi, 0.05);
  CHECK(lo < 3.0 && hi > 3.0);
  CHECK_NEAR(0.5 * (lo + hi), 3.0, 1e-12);
  lo = hi = 0.0;
  pl_range_pad(&lo, &hi, 0.05);
  CHECK(lo == -1.0 && hi == 1.0);
  lo = NAN;
  hi = 1.0;
  pl_range_pad(&lo, &hi, 0.05);
  CHECK(lo == 0.0 && hi == 1.0);
  lo = 0.0;
  hi = 10.0;
  pl_range_pad(&lo, &hi, 0.05);
  CHECK_NEAR(lo, -0.5, 1e-12);
  CHECK_NEAR(hi, 10.5, 1e-12);

  /* log axis: decades over a wide range, mantissas over about one */
  CHECK(pl_ticks_log(1e-8, 1e2, &t) == 0);
  CHECK(t.n >= 3 && t.n <= 11);
  for (int i = 0; i < t.n; i++) {
    double k = log10(t.v[i]);
    CHECK_NEAR(k, round(k), 1e-12);
    CHECK_STR_CONTAINS(t.label[i], "10<sup>");
  }
  CHECK(t.nminor > 0);
  CHECK(pl_ticks_log(1e-300, 1e300, &t) == 0);
  CHECK(t.n >= 3 && t.n <= 9);
  CHECK(pl_ticks_log(0.02, 0.5, &t) == 0);
  CHECK(t.n >= 3);
  for (int i = 0; i < t.n; i++) CHECK(t.v[i] >= 0.02 && t.v[i] <= 0.5);
  CHECK(pl_ticks_log(2.0, 3.0, &t) == 0);
  CHECK(t.n >= 4);
  CHECK(pl_ticks_log(0.0, 1.0, &t) == -1);
  CHECK(pl_ticks_log(-1.0, 1.0, &t) == -1);

  /* number formatting */
  char buf[64];
  pl_format_number(0.02, 3, buf, sizeof buf);
  CHECK(strcmp(buf, "0.02") == 0);
  pl_format_number(2.5e-5, 3, buf, sizeof buf);
  CHECK(strcmp(buf, "2.5\xc3\x97" "10<sup>\xe2\x88\x92" "5</sup>") == 0);
  pl_format_number(-1e12, 3, buf, sizeof buf);
  CHECK(strcmp(buf, "\xe2\x88\x92" "10<sup>12</sup>") == 0);
  pl_format_number(9.9999e7, 3, buf, sizeof buf);
  CHECK(strcmp(buf, "10<sup>8</sup>") == 0);
  /* counts (a colour bar of coexisting orbits): every tick a whole number,
   * inside the range, no minor ticks; none when no whole number is inside */
  static const double cnt[][2] = {{0.5, 2.5}, {-0.5, 1.5}, {0.5, 7.5}, {0.5, 40.5}, {0.7, 1.2}, {2.5, 3.5}};
  for (size_t k = 0; k < sizeof cnt / sizeof cnt[0]; k++) {
    pl_ticks tc;
    CHECK(pl_ticks_integer_max(cnt[k][0], cnt[k][1], 6, &tc) == 0);
    CHECK(tc.n >= 1 && tc.nminor == 0);
    for (int i = 0; i < tc.n; i++)
      CHECK_MSG(tc.v[i] == round(tc.v[i]) && tc.v[i] >= cnt[k][0] && tc.v[i] <= cnt[k][1], "[%g, %g]: tick %g",
                cnt[k][0], cnt[k][1], tc.v[i]);
  }
  pl_ticks t0;
  CHECK(pl_ticks_integer_max(0.1, 0.9, 6, &t0) == -1);
  CHECK_DONE();
}
