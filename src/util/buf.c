/* buf.c: growable arrays and strings (see buf.h). */
#include "buf.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int buf_grow(void **p, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap) return 0;
  if (elem == 0) return -1;
  size_t nc = *cap ? *cap : 8;
  while (nc < need) {
    if (nc > SIZE_MAX / 2) return -1;
    nc *= 2;
  }
  if (nc > SIZE_MAX / elem) return -1;
  void *q = realloc(*p, nc * elem);
  if (!q) return -1;
  *p = q;
  *cap = nc;
  return 0;
}

int buf_grow_int(void **p, int *cap, int need, size_t elem) {
  if (need < 0 || *cap < 0) return -1;
  size_t c = (size_t)*cap;
  if (buf_grow(p, &c, (size_t)need, elem) != 0) return -1;
  *cap = c > INT_MAX ? INT_MAX : (int)c; /* at least need: room for INT_MAX is there */
  return 0;
}

int str_addn(cp_str *b, const char *s, size_t n) {
  if (n > SIZE_MAX - b->len - 1) return -1;
  if (buf_grow((void **)&b->s, &b->cap, b->len + n + 1, 1) != 0) return -1;
  if (n) memcpy(b->s + b->len, s, n);
  b->len += n;
  b->s[b->len] = '\0';
  return 0;
}

int str_add(cp_str *b, const char *s) { return str_addn(b, s, strlen(s)); }

int str_vaddf(cp_str *b, const char *fmt, va_list ap) {
  va_list ap2;
  va_copy(ap2, ap);
  int n = vsnprintf(NULL, 0, fmt, ap2);
  va_end(ap2);
  if (n < 0) return -1;
  if (buf_grow((void **)&b->s, &b->cap, b->len + (size_t)n + 1, 1) != 0) return -1;
  vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
  b->len += (size_t)n;
  return 0;
}

int str_addf(cp_str *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int rc = str_vaddf(b, fmt, ap);
  va_end(ap);
  return rc;
}

const char *str_cstr(const cp_str *b) { return b->s ? b->s : ""; }

void str_clear(cp_str *b) {
  b->len = 0;
  if (b->s) b->s[0] = '\0';
}

void str_free(cp_str *b) {
  free(b->s);
  b->s = NULL;
  b->len = b->cap = 0;
}

int str_path(cp_str *b, const char *a, const char *rest) {
  str_clear(b);
  size_t la = strlen(a);
  while (la > 1 && a[la - 1] == '/') la--;
  if (str_addn(b, a, la) != 0) return -1;
  while (*rest == '/') rest++;
  if (la && a[la - 1] != '/' && str_add(b, "/") != 0) return -1;
  return str_add(b, rest);
}

char *str_newf(const char *fmt, ...) {
  cp_str b = {0};
  va_list ap;
  va_start(ap, fmt);
  int rc = str_vaddf(&b, fmt, ap);
  va_end(ap);
  if (rc != 0) {
    str_free(&b);
    return NULL;
  }
  return b.s;
}
