/* buf.h: growable arrays and strings (one growth rule instead of a realloc per site).
 *
 * The model is Lua's luaM_growvector / luaL_Buffer: a pointer, a count and a
 * capacity that doubles.  Arrays:
 *
 *   point *pt = NULL; size_t n = 0, cap = 0;
 *   if (buf_grow((void **)&pt, &cap, n + 1, sizeof *pt) != 0) goto nomem;
 *   pt[n++] = p;
 *
 * Strings (paths, messages, generated text) have no fixed size:
 *
 *   cp_str s = {0};
 *   str_addf(&s, "%s/%s", dir, name);  ...  str_free(&s);
 *
 * Every function returns 0 or -1 (out of memory or size overflow); on -1 the
 * old contents are kept, so a caller can still free them. */
#ifndef CP_BUF_H
#define CP_BUF_H

#include <stdarg.h>
#include <stddef.h>

/* Make room for at least `need` elements of `elem` bytes in *p (capacity
 * *cap, doubled as needed, never shrunk).  0, or -1 with *p and *cap kept. */
int buf_grow(void **p, size_t *cap, size_t need, size_t elem);

/* The same for callers that count in int (need >= 0; the capacity stops at
 * INT_MAX).  Parallel arrays sharing one capacity grow each from a copy of
 * it: the same rule gives each the same new capacity. */
int buf_grow_int(void **p, int *cap, int need, size_t elem);

/* A NUL-terminated string that grows; {0} is the empty string. */
typedef struct {
  char *s;      /* NULL until the first append; then always NUL-terminated */
  size_t len;   /* bytes before the NUL */
  size_t cap;   /* bytes allocated */
} cp_str;

/* Append n bytes / a NUL-terminated string / printf-formatted text. */
int str_addn(cp_str *b, const char *s, size_t n);
int str_add(cp_str *b, const char *s);
int str_addf(cp_str *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int str_vaddf(cp_str *b, const char *fmt, va_list ap) __attribute__((format(printf, 2, 0)));

/* The text so far ("" before any append); valid until the next append. */
const char *str_cstr(const cp_str *b);

/* Empty the string, keeping its memory. */
void str_clear(cp_str *b);

/* Free the memory; b becomes {0} again. */
void str_free(cp_str *b);

/* A path a/b as a new string (one '/' between them). */
int str_path(cp_str *b, const char *a, const char *rest);

/* printf into a new malloc'd string of the size it needs (asprintf); NULL
 * when out of memory.  The caller frees it. */
char *str_newf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
