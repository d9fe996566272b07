/* test_tmpl.c: the template engine: escaping, sections, inverted sections,
 * partials, dotted names, standalone lines, and the errors for undefined
 * names and malformed templates (file, line and name in the message). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "tmpl.h"

/* Render text with ctx; returns the output (caller frees) or NULL with err. */
static char *render(const char *text, const tmpl_value *ctx, const char *pdir, char *err, size_t errsz) {
  tmpl *t;
  err[0] = '\0';
  if (tmpl_parse("t.html", text, strlen(text), &t, err, errsz) != 0) return NULL;
  char *out;
  size_t n;
  int rc = tmpl_render(t, ctx, pdir, &out, &n, err, errsz);
  tmpl_destroy(t);
  if (rc != 0) return NULL;
  if (strlen(out) != n) {
    free(out);
    snprintf(err, errsz, "length mismatch");
    return NULL;
  }
  return out;
}

/* Expect text to render to want. */
#define EXPECT(text, ctx, want)                                                \
  do {                                                                         \
    char e_[512];                                                              \
    char *o_ = render(text, ctx, pdir, e_, sizeof e_);                         \
    CHECK_MSG(o_ && strcmp(o_, want) == 0, "render(%s) = [%s], want [%s] (%s)", \
              #text, o_ ? o_ : "(null)", want, e_);                            \
    free(o_);                                                                  \
  } while (0)

/* Expect text to fail (parse or render) with every needle in the message. */
#define EXPECT_ERR(text, ctx, n1, n2)                                          \
  do {                                                                         \
    char e_[512];                                                              \
    char *o_ = render(text, ctx, pdir, e_, sizeof e_);                         \
    CHECK_MSG(o_ == NULL, "render(%s) should fail, got [%s]", #text, o_ ? o_ : ""); \
    free(o_);                                                                  \
    CHECK_STR_CONTAINS(e_, n1);                                                \
    CHECK_STR_CONTAINS(e_, n2);                                                \
  } while (0)

int main(void) {
  /* partials live in a scratch folder */
  char pdir[256];
  snprintf(pdir, sizeof pdir, "%s/test_tmpl_partials.%ld", CP_BINARY_DIR, (long)getpid());
  char err[512];
  CHECK(fs_mkdirs(pdir, err, sizeof err) == 0);
  char path[512];
  snprintf(path, sizeof path, "%s/_row.html", pdir);
  const char *row = "<li>{{name}}={{value}}</li>\n";
  CHECK(fs_write_atomic(path, row, strlen(row), err, sizeof err) == 0);
  snprintf(path, sizeof path, "%s/_bad.html", pdir);
  const char *bad = "one\ntwo {{missing_in_partial}}\n";
  CHECK(fs_write_atomic(path, bad, strlen(bad), err, sizeof err) == 0);
  snprintf(path, sizeof path, "%s/_loop.html", pdir);
  const char *loop = "{{>_loop}}";
  CHECK(fs_write_atomic(path, loop, strlen(loop), err, sizeof err) == 0);

  tmpl_value *c = tv_object();
  CHECK(c != NULL);
  tv_str(c, "title", "<script>alert(\"x\") & 'y'</script>");
  tv_str(c, "plain", "σ1 = 0.05");
  tv_str(c, "empty", "");
  tv_str(c, "nul", NULL);
  tv_bool(c, "yes", 1);
  tv_bool(c, "no", 0);
  tv_strf(c, "num", "%.3f", 3.14159);
  tmpl_value *list = tv_list(c, "items");
  for (int i = 0; i < 3; i++) {
    tmpl_value *it = tv_push(list);
    tv_strf(it, "name", "k%d", i);
    tv_strf(it, "value", "%d", i * i);
    tv_bool(it, "first", i == 0);
  }
  tv_list(c, "none");
  tmpl_value *prov = tv_child(c, "prov");
  tv_str(prov, "commit", "abc123");
  tmpl_value *solver = tv_child(prov, "solver");
  tv_str(solver, "name", "CVODE BDF");
  tv_str(c, "replaced", "old");
  tv_str(c, "replaced", "new");
  CHECK(tv_status(c) == 0);

  /* escaping: every inserted value is text, in content and attributes */
  EXPECT("<h1>{{title}}</h1>", c,
         "<h1>&lt;script&gt;alert(&quot;x&quot;) &amp; &#39;y&#39;&lt;/script&gt;</h1>");
  EXPECT("<a title=\"{{title}}\">", c,
         "<a title=\"&lt;script&gt;alert(&quot;x&quot;) &amp; &#39;y&#39;&lt;/script&gt;\">");
  EXPECT("{{plain}} {{ num }}", c, "σ1 = 0.05 3.142");
  EXPECT("[{{empty}}][{{nul}}]", c, "[][]");
  EXPECT("{{replaced}}", c, "new");
  EXPECT("no tags at all", c, "no tags at all");
  EXPECT("", c, "");
  EXPECT("a {{! a comment }}b", c, "a b");

  /* sections over lists, booleans, strings, objects */
  EXPECT("{{#items}}{{name}}={{value}};{{/items}}", c, "k0=0;k1=1;k2=4;");
  EXPECT("{{#items}}{{name}}{{#first}}*{{/first}}{{^first}}-{{/first}}{{/items}}", c, "k0*k1-k2-");
  EXPECT("{{#none}}x{{/none}}", c, "");
  EXPECT("{{#yes}}Y{{/yes}}{{#no}}N{{/no}}", c, "Y");
  EXPECT("{{#plain}}has {{plain}}{{/plain}}{{#empty}}E{{/empty}}", c, "has σ1 = 0.05");
  EXPECT("{{#prov}}{{commit}} {{solver.name}}{{/prov}}", c, "abc123 CVODE BDF");
  /* names inside a section fall back to outer contexts */
  EXPECT("{{#items}}{{num}}{{/items}}", c, "3.1423.1423.142");

  /* inverted sections */
  EXPECT("{{^none}}no items{{/none}}", c, "no items");
  EXPECT("{{^items}}no items{{/items}}", c, "");
  EXPECT("{{^no}}N{{/no}}{{^yes}}Y{{/yes}}{{^empty}}E{{/empty}}{{^prov}}P{{/prov}}", c, "NE");

  /* dotted names */
  EXPECT("{{prov.commit}}/{{prov.solver.name}}", c, "abc123/CVODE BDF");

  /* standalone section lines vanish with their newline; inline ones do not */
  EXPECT("<ul>\n  {{#items}}\n  <li>{{name}}</li>\n  {{/items}}\n</ul>\n", c,
         "<ul>\n  <li>k0</li>\n  <li>k1</li>\n  <li>k2</li>\n</ul>\n");
  EXPECT("a {{#yes}}b{{/yes}} c\n", c, "a b c\n");
  EXPECT("x\n{{! note }}\ny\n", c, "x\ny\n");

  /* partials render in the current context */
  EXPECT("<ul>\n{{#items}}\n{{>_row}}\n{{/items}}\n</ul>", c,
         "<ul>\n<li>k0=0</li>\n<li>k1=1</li>\n<li>k2=4</li>\n</ul>");

  /* undefined names: file, line and the name */
  EXPECT_ERR("line one\nline two {{nope}}\n", c, "t.html:2:", "'nope'");
  EXPECT_ERR("a\nb\nc {{prov.missing}}", c, "t.html:3:", "'prov.missing'");
  EXPECT_ERR("{{#items}}\n\n{{nosuch}}{{/items}}", c, "t.html:3:", "'nosuch'");
  EXPECT_ERR("{{#absent}}x{{/absent}}", c, "t.html:1:", "'absent'");
  EXPECT_ERR("x\n{{>_bad}}", c, "_bad.html:2:", "'missing_in_partial'");
  EXPECT_ERR("x\n{{>_bad}}", c, "included from t.html:2", "undefined");
  /* type errors */
  EXPECT_ERR("{{items}}", c, "t.html:1:", "is a list");
  EXPECT_ERR("{{yes}}", c, "t.html:1:", "is a boolean");
  /* bad partials */
  EXPECT_ERR("\n{{>_nofile}}", c, "t.html:2:", "_nofile.html");
  EXPECT_ERR("{{>../etc/passwd}}", c, "t.html:1:", "inside the template folder");
  EXPECT_ERR("{{>_loop}}", c, "_loop.html:1:", "deeper than 16");

  /* malformed templates: each error names the file and the line */
  EXPECT_ERR("a\n{{#items}}\nb\n", c, "t.html:2:", "unclosed section {{#items}}");
  EXPECT_ERR("{{#items}}\n{{#first}}\n{{/items}}\n", c, "t.html:3:", "does not match {{#first}} opened at line 2");
  EXPECT_ERR("ok\n\n{{/items}}", c, "t.html:3:", "closes no open section");
  EXPECT_ERR("a\nb {{title", c, "t.html:2:", "unterminated tag");
  EXPECT_ERR("{{}}", c, "t.html:1:", "bad tag name");
  EXPECT_ERR("\n{{bad name}}", c, "t.html:2:", "bad tag name 'bad name'");
  EXPECT_ERR("{{{title}}}", c, "t.html:1:", "unsupported tag");
  EXPECT_ERR("x\n{{&title}}", c, "t.html:2:", "unsupported tag");
  EXPECT_ERR("{{>p}}", c, "t.html:1:", "partial");

  /* the partial-less render refuses partials */
  {
    tmpl *t;
    CHECK(tmpl_parse("n.html", "{{>_row}}", 9, &t, err, sizeof err) == 0);
    char *o = NULL;
    CHECK(tmpl_render(t, c, NULL, &o, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "no partial folder");
    tmpl_destroy(t);
  }

  /* misuse marks the tree and the render refuses it */
  {
    tmpl_value *m = tv_object();
    tv_push(m); /* not a list */
    CHECK(tv_status(m) != 0);
    tmpl *t;
    CHECK(tmpl_parse("m.html", "x", 1, &t, err, sizeof err) == 0);
    char *o = NULL;
    CHECK(tmpl_render(t, m, NULL, &o, NULL, err, sizeof err) != 0);
    CHECK(o == NULL);
    CHECK_STR_CONTAINS(err, "could not be built");
    tmpl_destroy(t);
    tv_destroy(m);
  }

  /* tmpl_render_file: loads from the folder and writes the output file */
  {
    snprintf(path, sizeof path, "%s/page.html", pdir);
    const char *page = "<ul>\n{{#items}}\n{{>_row}}\n{{/items}}\n</ul>\n";
    CHECK(fs_write_atomic(path, page, strlen(page), err, sizeof err) == 0);
    char outp[512];
    snprintf(outp, sizeof outp, "%s/out.html", pdir);
    CHECK_MSG(tmpl_render_file(pdir, "page.html", c, outp, err, sizeof err) == 0, "%s", err);
    char *got;
    size_t n;
    CHECK(fs_read_all(outp, &got, &n, err, sizeof err) == 0);
    CHECK(got && strcmp(got, "<ul>\n<li>k0=0</li>\n<li>k1=1</li>\n<li>k2=4</li>\n</ul>\n") == 0);
    free(got);
    CHECK(tmpl_render_file(pdir, "nosuch.html", c, outp, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "nosuch.html");
  }

  tv_destroy(c);
  tv_destroy(NULL);
  tmpl_destroy(NULL);
  fs_remove_tree(pdir);
  CHECK_DONE();
}
