/* test_buf.c: growable arrays and strings: growth, contents kept, overflow refused. */
#include <stdint.h>
#include <stdlib.h>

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
  CHECK_DONE();
}
