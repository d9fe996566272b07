/* csv.h: numbers for the CSV files at full precision.
 *
 * Every number a CSV file holds is written as the shortest of %.15g..%.17g
 * that reads back (strtod) as the same double, so a user who reads a file
 * gets the program's doubles exactly; NaN and the infinities as nan, inf,
 * -inf (what strtod reads back).  docs/theory.md §11. */
#ifndef CP_CSV_H
#define CP_CSV_H

#include <stdio.h>

/* v at full precision into out (n >= 32); returns out. */
char *csv_fmt(char *out, size_t n, double v);

/* The same by the plain loop over %.15g..%.17g (the reference csv_fmt is
 * checked against). */
char *csv_fmt_ref(char *out, size_t n, double v);

/* v at full precision. */
void csv_num(FILE *fp, double v);

/* The rest of a row: ",v[0],v[1],...", each at full precision. */
void csv_nums(FILE *fp, const double *v, int n);

/* v as printf("%.17g", v) prints it, byte for byte, into out (n >= 32);
 * returns out.  Digits by std::to_chars (dtoa.h), ~4x less CPU than
 * printf: for the files whose columns have always been %.17g
 * (trajectory.csv's states), kept identical. */
char *csv_fmt17(char *out, size_t n, double v);

/* The rest of a row: ",v[0],v[1],...", each as %.17g prints it. */
void csv_nums17(FILE *fp, const double *v, int n);

#endif
