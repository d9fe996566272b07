/* test_figtypes.c: the figure registry: ids and file names unique (case rows
 * carry the case's name), every row complete, the still's row the one drawn
 * elsewhere, caption templates well formed, filled from their values, and a
 * value a template names but nobody set is an error naming row and value. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figtypes.h"

/* The {names} of a caption template, in order (at most 16). */
static int placeholders(const char *t, char names[16][32]) {
  int n = 0;
  for (const char *p = strchr(t, '{'); p && n < 16; p = strchr(p + 1, '{')) {
    const char *q = strchr(p, '}');
    CHECK_MSG(q && q - p - 1 > 0 && q - p - 1 < 32 && !memchr(p + 1, '{', (size_t)(q - p - 1)), "bad template: %s", t);
    if (!q) break;
    snprintf(names[n++], 32, "%.*s", (int)(q - p - 1), p + 1);
  }
  return n;
}

int main(void) {
  cp_case c;
  memset(&c, 0, sizeof c);
  snprintf(c.name, sizeof c.name, "case-a");
  CHECK(n_fig_types >= 7);
  CHECK(fig_type_model >= fig_types && fig_type_model < fig_types + n_fig_types && fig_type_model->draw == NULL);
  for (size_t i = 0; i < n_fig_types; i++) {
    const fig_type *t = &fig_types[i];
    CHECK_MSG(t->id && t->title && t->caption && t->section && t->section[0], "row %zu incomplete", i);
    CHECK_MSG(t->scope == FIG_CASE || t->scope == FIG_GROUP, "row %s: scope", t->id);
    CHECK_MSG(t->draw || t == fig_type_model, "row %s: no draw function", t->id);
    CHECK_MSG(!(t->flags & FIG_THUMB) || t->paper, "row %s: a thumbnail row must say which paper figure", t->id);
    CHECK_MSG(t->theory >= 0 && t->theory <= 8, "row %s: theory section %d", t->id, t->theory);
    cp_str fi = {0}, fj = {0};
    CHECK(fig_file(&fi, t, "dir", &c) == 0);
    CHECK_MSG(!strncmp(fi.s, "dir/", 4), "%s", fi.s);
    if (t->scope == FIG_CASE && !t->file) CHECK_MSG(strstr(fi.s, "case-a") != NULL, "%s", fi.s);
    for (size_t j = 0; j < i; j++) {
      CHECK_MSG(strcmp(t->id, fig_types[j].id) != 0, "id %s twice", t->id);
      CHECK(fig_file(&fj, &fig_types[j], "dir", &c) == 0);
      CHECK_MSG(strcmp(fi.s, fj.s) != 0, "file %s twice", fi.s);
    }
    str_free(&fi);
    str_free(&fj);

    /* the caption template: every value given -> no brace left */
    char names[16][32];
    int n = placeholders(t->caption, names);
    fig_vars v = {0};
    for (int k = 0; k < n; k++) CHECK(fig_var(&v, names[k], "<%d>", k) == 0);
    fig_list l = {0};
    fig_made *f = fig_list_add(&l, t, -1);
    char err[512] = "";
    CHECK(f != NULL);
    if (!f) continue;
    CHECK_MSG(fig_caption(f, &v, err, sizeof err) == 0, "%s", err);
    CHECK_MSG(!strchr(str_cstr(&f->caption), '{') && (n == 0 || strstr(str_cstr(&f->caption), "<0>")), "%s",
              str_cstr(&f->caption));
    fig_vars_free(&v);
    /* one value missing: an error naming the row and the value */
    if (n > 0) {
      for (int k = 1; k < n; k++) CHECK(fig_var(&v, names[k], "x") == 0);
      CHECK(fig_caption(f, &v, err, sizeof err) != 0);
      CHECK_STR_CONTAINS(err, t->id);
      CHECK_STR_CONTAINS(err, names[0]);
      fig_vars_free(&v);
    }
    fig_list_free(&l);
  }
  CHECK_DONE();
}
