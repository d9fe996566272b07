/* dtoa.h: the decimal digits of a double by the C++ library's std::to_chars
 * (libstdc++: Ryu), behind a C interface (dtoa.cc, the one C++ file;
 * libstdc++ is linked statically).  Both give v = d[0].d[1]...d[len-1] *
 * 10^*x, no sign, not terminated; v finite and nonzero, d holds 17. */
#ifndef CP_DTOA_H
#define CP_DTOA_H

#ifdef __cplusplus
extern "C" {
#endif

/* The fewest digits that read back (strtod) as v, the closest to v of those,
 * a remaining tie to the even digit (C++17 [charconv.to.chars]: %g's
 * rounding); no trailing zeros.  Returns len. */
int cp_dtoa_shortest(double v, char *d, int *x);

/* v rounded to prec (1..17) significant digits, the digits printf("%.*e",
 * prec - 1, v) prints (to nearest, ties to even); trailing zeros kept.
 * Returns prec. */
int cp_dtoa_prec(double v, int prec, char *d, int *x);

#ifdef __cplusplus
}
#endif

#endif
