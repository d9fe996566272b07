// dtoa.cc: dtoa.h over std::to_chars in scientific form.
// C++ only because the routine is; nothing here throws or allocates.
#include "dtoa.h"

#include <charconv>

// the digits and exponent of to_chars' [-]d.ddde[+-]xx in s[0..end)
static int digits_of(const char *s, const char *end, char *d, int *x) {
  const char *p = s + (*s == '-');
  int len = 0;
  for (; p < end && *p != 'e'; p++)
    if (*p != '.') d[len++] = *p;
  int e = 0;
  for (const char *q = p + 2; q < end; q++) e = e * 10 + (*q - '0');
  *x = p + 1 < end && p[1] == '-' ? -e : e;
  return len;
}

extern "C" int cp_dtoa_shortest(double v, char *d, int *x) {
  char s[32];  // -d.dddddddddddddddde-308: 24
  std::to_chars_result r = std::to_chars(s, s + sizeof s, v, std::chars_format::scientific);
  return digits_of(s, r.ptr, d, x);
}

extern "C" int cp_dtoa_prec(double v, int prec, char *d, int *x) {
  char s[32];
  std::to_chars_result r = std::to_chars(s, s + sizeof s, v, std::chars_format::scientific, prec - 1);
  return digits_of(s, r.ptr, d, x);
}
