// dtoa.cc: dtoa.h over std::to_chars (scientific, shortest round trip).
// C++ only because the routine is; nothing here throws or allocates.
#include "dtoa.h"

#include <charconv>
#include <cstdlib>

extern "C" int cp_dtoa_shortest(double v, char *d, int *x) {
  char s[32];  // -d.dddddddddddddddde-308: 24
  std::to_chars_result r = std::to_chars(s, s + sizeof s, v, std::chars_format::scientific);
  const char *p = s + (*s == '-');
  int len = 0;
  for (; p < r.ptr && *p != 'e'; p++)
    if (*p != '.') d[len++] = *p;
  // the exponent: e[+-]dd or e[+-]ddd
  int e = 0;
  for (const char *q = p + 2; q < r.ptr; q++) e = e * 10 + (*q - '0');
  *x = p + 1 < r.ptr && p[1] == '-' ? -e : e;
  return len;
}
