/* test_buf.c: growable arrays and strings: growth, contents kept, overflow refused. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "check.h"

int main(void) {
  /* an array grows by doubling and keeps its elements */
  int *v = NULL;
  size_t cap = 0;
  for (int i = 0; i < 1000; i++) {
    CHECK(buf_grow((void **)&v, &cap, (size_t)i + 1, sizeof *v) == 0);
    v[i] = i * i;
  }
  CHECK(cap >= 1000 && cap < 2048);
  long bad = 0;
  for (int i = 0; i < 1000; i++) bad += v[i] != i * i;
  CHECK(bad == 0);
  /* a size that overflows is refused and the old memory kept */
  size_t cap2 = cap;
  CHECK(buf_grow((void **)&v, &cap2, SIZE_MAX / 2, sizeof *v) == -1);
  CHECK(cap2 == cap && v[999] == 999 * 999);
  free(v);

  /* int capacities (the analysis' branch arrays): parallel arrays grown from
   * copies of one capacity get the same one; a negative need is refused */
  double *xa = NULL, *ya = NULL;
  int icap = 0, n = 0;
  for (; n < 300; n++) {
    int ca = icap, cb = icap;
    CHECK(buf_grow_int((void **)&xa, &ca, n + 1, sizeof *xa) == 0 && buf_grow_int((void **)&ya, &cb, n + 1, sizeof *ya) == 0);
    CHECK(ca == cb && ca >= n + 1);
    icap = ca;
    xa[n] = n;
    ya[n] = -n;
  }
  CHECK(icap >= 300 && icap < 600 && xa[299] == 299 && ya[299] == -299);
  int icap2 = icap;
  CHECK(buf_grow_int((void **)&xa, &icap2, -1, sizeof *xa) == -1 && icap2 == icap);
  free(xa);
  free(ya);

  /* strings */
  cp_str s = {0};
  CHECK(!strcmp(str_cstr(&s), ""));
  CHECK(str_add(&s, "abc") == 0 && str_addf(&s, "-%d-%s", 42, "x") == 0);
  CHECK(!strcmp(str_cstr(&s), "abc-42-x") && s.len == 8);
  /* long text has no fixed limit */
  str_clear(&s);
  for (int i = 0; i < 5000; i++) CHECK(str_addf(&s, "%04d/", i % 10000) == 0);
  CHECK(s.len == 25000 && s.s[s.len] == '\0' && !strncmp(s.s + 24995, "4999/", 5));
  CHECK(str_path(&s, "out//", "/data/a.csv") == 0 && !strcmp(s.s, "out/data/a.csv"));
  CHECK(str_path(&s, "/", "x") == 0 && !strcmp(s.s, "/x"));
  CHECK(str_path(&s, "", "x") == 0 && !strcmp(s.s, "x"));
  str_free(&s);
  CHECK(s.s == NULL && s.len == 0);
  /* a formatted path of any length (no [1024] buffer truncates it) */
  char *deep = str_newf("%s", "");
  CHECK(deep && deep[0] == '\0');
  free(deep);
  cp_str want = {0};
  for (int i = 0; i < 400; i++) CHECK(str_add(&want, "nested/") == 0);
  deep = str_newf("%s%s.tmp.%d", want.s, "a.csv", 7);
  CHECK(deep && strlen(deep) == want.len + 11 && !strcmp(deep + want.len, "a.csv.tmp.7"));
  free(deep);
  str_free(&want);
  CHECK_DONE();
}
