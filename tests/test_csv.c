/* test_csv.c: csv_fmt (shortest round-trip digits laid out as %g) writes
 * every double byte for byte as the plain %.15g..%.17g loop csv_fmt_ref does:
 * random bit patterns, and the values where the shortest digits and %g can
 * part -- powers of 2 (the read-back interval narrower below), exact ties of
 * the 16th and 17th digit, subnormals -- and those near the layout's
 * switches (exponent form, leading zeros); csv_num and csv_nums write the
 * same text.  csv_fmt17 and csv_nums17 against printf's %.17g, on the same
 * values. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "csv.h"

static uint64_t rng = 88172645463325252ULL;

static uint64_t next(void) {
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return rng;
}

static double from_bits(uint64_t b) {
  double v;
  memcpy(&v, &b, sizeof v);
  return v;
}

static long compared, differ, compared17, differ17;
static int with17 = 1; /* csv_fmt17 checked too */

/* csv_fmt(v) = csv_fmt_ref(v); csv_fmt17(v) = %.17g */
static void same(double v) {
  char a[40], r[40];
  csv_fmt(a, sizeof a, v);
  csv_fmt_ref(r, sizeof r, v);
  compared++;
  if (strcmp(a, r) != 0 && differ++ < 10) fprintf(stderr, "csv_fmt(%a) = %s, reference %s\n", v, a, r);
  if (!with17) return;
  csv_fmt17(a, sizeof a, v);
  snprintf(r, sizeof r, "%.17g", v);
  compared17++;
  if (strcmp(a, r) != 0 && differ17++ < 10) fprintf(stderr, "csv_fmt17(%a) = %s, printf %s\n", v, a, r);
}

/* v and its neighbours either side, each of either sign */
static void around(double v) {
  for (int s = 0; s < 2; s++, v = -v) {
    same(v);
    same(nextafter(v, INFINITY));
    same(nextafter(v, -INFINITY));
  }
}

/* significant digits of csv_fmt's text */
static int digits(const char *s) {
  int n = 0, lead = 1;
  for (; *s && *s != 'e'; s++) {
    if (*s < '0' || *s > '9') continue;
    lead &= *s == '0';
    n += !lead;
  }
  return n;
}

int main(void) {
  char b[40];
  /* the text a reader sees */
  CHECK(!strcmp(csv_fmt(b, sizeof b, 0.1), "0.1"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, 0.1 + 0.2), "0.30000000000000004"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, 1e15), "1e+15") && !strcmp(csv_fmt(b, sizeof b, 123456789012345.0), "123456789012345"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, 1e-5), "1e-05") && !strcmp(csv_fmt(b, sizeof b, 1e16 + 2), "10000000000000002"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, 0.0001), "0.0001") && !strcmp(csv_fmt(b, sizeof b, -0.0), "-0"));
  CHECK(!strcmp(csv_fmt(b, sizeof b, INFINITY), "inf") && !strcmp(csv_fmt(b, sizeof b, -INFINITY), "-inf"));
  /* NaN as nan whatever its sign bit (the loop would print -nan): strtod reads both */
  CHECK(!strcmp(csv_fmt(b, sizeof b, NAN), "nan") && !strcmp(csv_fmt(b, sizeof b, -NAN), "nan"));
  CHECK(!strcmp(csv_fmt(b, 4, 0.1 + 0.2), "0.3")); /* a short buffer gets a cut, terminated text */

  /* 10^6 random bit patterns (every exponent, subnormals; csv_fmt17 on the first 3 10^5); the 15-,
   * 16- and 17-digit cases all met */
  int len_seen[18] = {0};
  for (int i = 0; i < 1000000; i++) {
    with17 = i < 300000;
    double v = from_bits(next());
    if (!isfinite(v)) continue;
    csv_fmt(b, sizeof b, v);
    int d = digits(b);
    if (d >= 15 && d <= 17) len_seen[d]++;
    same(v);
  }
  CHECK_MSG(len_seen[15] > 0 && len_seen[16] > 0 && len_seen[17] > 0, "digits 15/16/17: %d %d %d", len_seen[15],
            len_seen[16], len_seen[17]);
  with17 = 1;

  /* zeros, subnormals, the ends of the range */
  same(0.0);
  same(-0.0);
  around(from_bits(1));                     /* smallest subnormal */
  around(from_bits((1ULL << 52) - 1));      /* largest subnormal */
  around(DBL_MIN);
  around(DBL_MAX);
  around(DBL_EPSILON);
  for (int i = 0; i < 20000; i++) same(from_bits(next() & ((1ULL << 52) - 1))); /* subnormals */

  /* powers of 2 across the range, and their neighbours */
  for (int e = -1074; e <= 1023; e++) around(ldexp(1.0, e));
  /* powers of 10, as strtod reads them, and their neighbours; multiples of them */
  for (int e = -323; e <= 308; e++) {
    char t[16];
    snprintf(t, sizeof t, "1e%d", e);
    around(strtod(t, NULL));
    snprintf(t, sizeof t, "%de%d", (int)(next() % 9) + 1, e);
    around(strtod(t, NULL));
  }

  /* integers up to 2^53 (every magnitude), and beyond, where the spacing is 2, 4, ... */
  for (int k = 1; k <= 53; k++)
    for (int i = 0; i < 500; i++) same((double)(next() >> (64 - k)));
  around(9007199254740992.0); /* 2^53 */
  for (int i = 0; i < 20000; i++) same(ldexp((double)((next() >> 11) | (1ULL << 52)), (int)(next() % 6)));

  /* decimals of 1..17 digits at every exponent from 1e-30 to 1e30: the layout's switches
   * (exponent form from 10^-5 down and from 10^15, 10^16, 10^17 up by precision) */
  for (int x = -30; x <= 30; x++)
    for (int k = 1; k <= 17; k++)
      for (int i = 0; i < 20; i++) {
        char t[48];
        int j = 0;
        t[j++] = (char)('1' + next() % 9);
        t[j++] = '.';
        for (int q = 1; q < k; q++) t[j++] = (char)('0' + next() % 10);
        snprintf(t + j, sizeof t - (size_t)j, "e%d", x);
        same(strtod(t, NULL) * (next() & 1 ? -1 : 1));
      }

  /* exact ties: v = m 2^-n is a decimal of 17 digits (a 16-digit tie) or 18 (a 17-digit tie)
   * ending in 5, e.g. 1234567890123456.5; and of 16 (a 15-digit tie, decided by %.16g) */
  int ties = 0;
  for (int n = 1; n <= 26; n++) {
    double p5 = pow(5.0, n);
    for (int want = 16; want <= 18; want++) {
      /* odd m with m 5^n in [10^(want-1), 10^want), m < 2^53 */
      double lo = ceil(pow(10.0, want - 1) / p5), hi = fmin(floor(pow(10.0, want) / p5), 9007199254740991.0);
      if (lo > hi) continue;
      for (int i = 0; i < 1000; i++) {
        double m = lo + floor((double)(next() >> 11) / 9007199254740992.0 * (hi - lo + 1));
        if (m > hi) m = hi;
        if (fmod(m, 2.0) == 0.0) m = m + 1 <= hi ? m + 1 : m - 1;
        if (m < lo) continue;
        same(ldexp(m, -n) * (i & 1 ? -1 : 1));
        ties++;
      }
    }
  }
  CHECK_MSG(ties > 50000, "%d exact ties", ties);
  CHECK_MSG(differ == 0, "%ld of %ld values formatted unlike the reference loop", differ, compared);
  CHECK_MSG(differ17 == 0, "%ld of %ld values formatted unlike %%.17g", differ17, compared17);
  /* NaN's sign as printf shows it; the text a reader sees */
  CHECK(!strcmp(csv_fmt17(b, sizeof b, -NAN), "-nan") && !strcmp(csv_fmt17(b, sizeof b, NAN), "nan"));
  CHECK(!strcmp(csv_fmt17(b, sizeof b, 0.1), "0.10000000000000001") && !strcmp(csv_fmt17(b, sizeof b, 0.5), "0.5"));

  /* csv_num and csv_nums: the same numbers; a row longer than csv_nums' buffer */
  double row[40];
  for (int i = 0; i < 40; i++) row[i] = i % 3 ? from_bits(next() >> 1) : (double)i * 0.1 - 1.0;
  char *mem = NULL;
  size_t msz = 0;
  FILE *fp = open_memstream(&mem, &msz);
  CHECK(fp != NULL);
  if (fp) {
    csv_nums(fp, row, 40);
    fputc('\n', fp);
    for (int i = 0; i < 40; i++) csv_num(fp, row[i]), fputc(i < 39 ? ',' : '\n', fp);
    csv_nums(fp, row, 0);
    csv_nums17(fp, row, 40);
    CHECK(fclose(fp) == 0);
    char *want = calloc(40 * 33 * 3 + 4, 1);
    size_t j = 0;
    for (int i = 0; i < 40; i++) j += (size_t)sprintf(want + j, ",%s", csv_fmt_ref(b, sizeof b, row[i]));
    want[j++] = '\n';
    for (int i = 0; i < 40; i++) j += (size_t)sprintf(want + j, "%s%c", csv_fmt_ref(b, sizeof b, row[i]), i < 39 ? ',' : '\n');
    for (int i = 0; i < 40; i++) j += (size_t)sprintf(want + j, ",%.17g", row[i]);
    CHECK_MSG(want && msz == j && !memcmp(mem, want, j), "rows written:\n%.*s\nwanted:\n%s", (int)msz, mem, want);
    free(want);
    free(mem);
  }
  printf("%ld values compared with the reference loop, %ld with %%.17g (%d exact ties)\n", compared, compared17, ties);
  CHECK_DONE();
}
