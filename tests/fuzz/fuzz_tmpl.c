/* fuzz_tmpl.c: libFuzzer harness for the template engine (src/report/tmpl.c):
 * any bytes as a template, parsed and rendered against a fixed context (a
 * string, booleans, an object, a list of objects).  Errors must name the
 * template ("t.html:<line>: ..."); output must be NUL-terminated at outlen
 * and carry no value unescaped: rendered against a tree whose values hold
 * < > " ' and against the same tree with letters there, both outputs have
 * as many of those characters (the template's own). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "tmpl.h"

/* raw: values with < > " ' in them; else the same tree with letters there */
static tmpl_value *context(int raw) {
  tmpl_value *root = tv_object();
  tv_str(root, "title", raw ? "T<i>&\"'" : "T_i_&__");
  tv_str(root, "empty", "");
  tv_bool(root, "yes", 1);
  tv_bool(root, "no", 0);
  tmpl_value *o = tv_child(root, "obj");
  tv_str(o, "x", raw ? "<x>" : "_x_");
  tmpl_value *in = tv_child(o, "inner");
  tv_str(in, "y", raw ? "'y'" : "_y_");
  tmpl_value *l = tv_list(root, "rows");
  for (int i = 0; i < 3; i++) {
    tmpl_value *r = tv_push(l);
    tv_strf(r, "name", raw ? "row<%d>" : "row_%d_", i);
    tv_bool(r, "first", i == 0);
  }
  tv_list(root, "none");
  return root;
}

static size_t count_special(const char *s, size_t len) {
  size_t n = 0;
  for (size_t i = 0; i < len; i++) n += s[i] == '<' || s[i] == '>' || s[i] == '"' || s[i] == '\'';
  return n;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static tmpl_value *ctx[2];
  if (!ctx[0]) ctx[0] = context(0), ctx[1] = context(1); /* built once, read-only */
  EXPECT(tv_status(ctx[0]) == 0 && tv_status(ctx[1]) == 0);
  tmpl *t = NULL;
  char err[512] = "";
  if (tmpl_parse("t.html", (const char *)data, size, &t, err, sizeof err) != 0) {
    EXPECT(strncmp(err, "t.html:", 7) == 0 && t == NULL);
    return 0;
  }
  /* the two trees differ only in the characters HTML escaping replaces, so
   * both renders have them in the same number: those of the template only */
  char *out[2] = {NULL, NULL};
  size_t n[2] = {0, 0};
  int rc[2];
  for (int k = 0; k < 2; k++) {
    rc[k] = tmpl_render(t, ctx[k], NULL, &out[k], &n[k], err, sizeof err);
    if (rc[k] == 0) EXPECT(out[k] != NULL && out[k][n[k]] == '\0');
    else EXPECT(strncmp(err, "t.html:", 7) == 0);
  }
  EXPECT(rc[0] == rc[1]);
  if (rc[0] == 0) EXPECT(count_special(out[0], n[0]) == count_special(out[1], n[1]));
  free(out[0]);
  free(out[1]);
  tmpl_destroy(t);
  return 0;
}
