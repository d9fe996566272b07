/* dtoa.h: the shortest decimal digits of a double that read back as it, by
 * the C++ library's std::to_chars (libstdc++: Ryu), behind a C interface
 * (dtoa.cc, the one C++ file; libstdc++ is linked statically). */
#ifndef CP_DTOA_H
#define CP_DTOA_H

#ifdef __cplusplus
extern "C" {
#endif

/* v = d[0].d[1]...d[len-1] * 10^*x with the fewest digits that read back
 * (strtod) as v, the closest to v of those, a remaining tie to the even
 * digit (C++17 [charconv.to.chars]: %g's rounding); no sign, no trailing
 * zeros, not terminated.  v finite and nonzero; d holds 17.  Returns len. */
int cp_dtoa_shortest(double v, char *d, int *x);

#ifdef __cplusplus
}
#endif

#endif
