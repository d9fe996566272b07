/* case_int.h: what the case-file modules share (not part of the API).
 *
 *   case_keys.c  the key table, defaults, the key reference
 *   case_read.c  bytes -> checked text (size, UTF-8, YAML shape)
 *   case.c       text -> cp_group (walk the table, derive, expand sweeps) */
#ifndef CP_CASE_INT_H
#define CP_CASE_INT_H

#include <float.h>
#include <stddef.h>

#include <yaml.h>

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

/* v against row k's bounds: 0, or -1 with "must be positive, got 0" /
 * "5 is outside 16..8192 pixels" in msg. */
int key_check_value(const cp_keydef *k, double v, char *msg, size_t n);

/* s one of row k's words: 0 and *value, or -1 with "expected 'a' or 'b', got 'c'". */
int key_check_word(const cp_keydef *k, const char *s, int *value, char *msg, size_t n);

/* s a non-empty comma list of row k's words. */
int key_check_csv(const cp_keydef *k, const char *s, char *msg, size_t n);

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

/* ---- the walk (case.c, case_check.c) ---------------------------------- */

#define MAX_SWEEPS 4

typedef struct {
  yaml_node_t *node;   /* the sequence given for a scalar key */
  const cp_keydef *k;
  char key[64];        /* "section.key" */
  int count;
} sweep;

/* Parameters are read into a scratch block first: the form (physical,
 * paper, dimensionless) is only known once all keys are seen. */
typedef struct {
  double v[G_COUNT];
  int have[G_COUNT];
  yaml_mark_t mark[G_COUNT];
} pscratch;

/* One walk of the document against the table (one per case). */
typedef struct {
  const char *path;
  yaml_document_t *doc;
  char *err;
  size_t errsz;
  sweep sweeps[MAX_SWEEPS];
  int nsweep;
  int choice[MAX_SWEEPS];
  int discovering;             /* first walk: register sweeps */
  pscratch ps;
  int have[NKEYS_MAX];              /* key given (this walk) */
  yaml_mark_t mark[NKEYS_MAX];      /* where its value is */
  yaml_mark_t smark[NSECTIONS_MAX]; /* where each section's key is */
  int have_params;
} walk;

/* "path:line:col: message" at m into w->err; returns -1. */
int walk_fail(walk *w, yaml_mark_t m, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Where a cross-key error points: the key's value, else its section, else 1:1. */
yaml_mark_t walk_mark(const walk *w, const char *section, const char *key);

/* case_check.c: the name (given at m, or from the file name: from says so);
 * 'output' normalised in place; the cross-key checks of a built case. */
int walk_check_name(walk *w, const char *name, yaml_mark_t m, const char *from);
int walk_check_output(walk *w, char *out, yaml_mark_t m);
int walk_check_case(walk *w, const cp_case *c, yaml_node_t *root);

#endif
