/* case_int.h: what the case-file modules share (not part of the API).
 *
 *   case_keys.c  the key table, defaults, the key reference
 *   case_read.c  bytes -> checked text (size, UTF-8, YAML shape)
 *   case.c       text -> cp_group (walk the table, derive, expand sweeps) */
#ifndef CP_CASE_INT_H
#define CP_CASE_INT_H

#include <float.h>
#include <stddef.h>

#include "buf.h"
#include "case.h"

#define NOLIM DBL_MAX

/* parameter keys go to a scratch block: the form (physical, paper,
 * dimensionless) is only known once all of them are read */
enum {
  G_NONE = 0,
  G_M, G_m, G_l, G_k, G_b1, G_b2, G_F, G_Omega, G_g,
  G_omega1, G_omega2, G_c1, G_c2, G_f, G_p, G_mu, G_alpha, G_K,
  G_COUNT
};

extern const cp_keydef CP_KEYS[];
extern const size_t CP_NKEYS;
extern const char *const CP_SECTIONS[];
extern const size_t CP_NSECTIONS;
#define NKEYS_MAX 128        /* >= CP_NKEYS (checked by test_case) */
#define NSECTIONS_MAX 16

/* The row of section.key, or NULL. */
const cp_keydef *key_find(const char *section, const char *key);

/* Write row k's default into its field f (a list's count into *count, if
 * not NULL); parameters have none. */
void key_default(const cp_keydef *k, char *f, int *count);

/* A parameter's default (NAN: none; the form decides). */
double param_default(int g);

/* Number for messages and the reference: "%g", or the infinities. */
void num_text(char *out, size_t n, double v);

/* "a, b or c" of a word list (for enum keys, aliases left out). */
void words_text(cp_str *s, const cp_keyword *w, int is_enum, const char *quote);

/* case_read.c: read path, a regular file of at most CP_CASE_MAX_BYTES
 * (FIFOs and devices refused unread).  Caller frees *text (NUL-terminated).
 * 0, or -1 with "path:line:col: message". */
int case_read_file(const char *path, char **text, size_t *len, char *err, size_t errsz);

/* Check text: UTF-8 without control characters, and a YAML event stream of
 * one document with bounded depth and node count and no NUL in a scalar. */
int case_check_text(const char *path, const char *text, size_t len, char *err, size_t errsz);

/* "path:line:col: message" of a libyaml parser error (reader errors carry
 * a byte offset, converted here). */
int case_yaml_error(const void *parser, const char *path, const char *text, size_t len, char *err, size_t errsz);

#endif
