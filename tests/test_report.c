/* test_report.c: the generated report from synthetic data: valid HTML (tidy),
 * every href/src resolves to a file inside the folder (also after copying the
 * folder elsewhere), values escaped, warnings and failures shown, provenance
 * and the case file present, and the misuse errors. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "report.h"
#include "test_report_fixture.h"

static char *slurp(const char *path) {
  char *s;
  size_t n;
  char err[256];
  if (fs_read_all(path, &s, &n, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return NULL;
  }
  return s;
}

/* Decode the entities tmpl writes and %XX escapes, in place. */
static void decode(char *s) {
  static const struct {
    const char *ent;
    char c;
  } ents[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&#39;", '\''}};
  char *w = s;
  for (char *r = s; *r;) {
    int done = 0;
    for (size_t k = 0; k < sizeof ents / sizeof ents[0] && !done; k++) {
      size_t n = strlen(ents[k].ent);
      if (strncmp(r, ents[k].ent, n) == 0) {
        *w++ = ents[k].c;
        r += n;
        done = 1;
      }
    }
    if (done) continue;
    if (r[0] == '%' && r[1] && r[2]) {
      char hex[3] = {r[1], r[2], 0};
      *w++ = (char)strtol(hex, NULL, 16);
      r += 3;
      continue;
    }
    *w++ = *r++;
  }
  *w = '\0';
}

/* Check every href="..." and src="..." of page (in folder root): relative,
 * inside root, and existing.  Returns the number of links checked. */
static int check_links(const char *root, const char *page) {
  char path[1400];
  snprintf(path, sizeof path, "%s/%s", root, page);
  char *html = slurp(path);
  CHECK_MSG(html != NULL, "cannot read %s", path);
  if (!html) return 0;
  int n = 0;
  const char *attrs[] = {" href=\"", " src=\""};
  for (int a = 0; a < 2; a++) {
    for (const char *p = strstr(html, attrs[a]); p; p = strstr(p + 1, attrs[a])) {
      const char *v = p + strlen(attrs[a]);
      const char *e = strchr(v, '"');
      if (!e) break;
      char link[1200];
      snprintf(link, sizeof link, "%.*s", (int)(e - v), v);
      decode(link);
      char *hash = strchr(link, '#');
      if (hash == link) { /* in-page anchor: its id must exist */
        char id[1300];
        snprintf(id, sizeof id, "id=\"%s\"", link + 1);
        CHECK_MSG(strstr(html, id) != NULL, "%s: anchor %s has no target", page, link);
        n++;
        continue;
      }
      if (hash) *hash = '\0';
      CHECK_MSG(link[0] != '\0', "%s: empty link", page);
      CHECK_MSG(link[0] != '/' && !strstr(link, "://") && strncmp(link, "data:", 5) != 0 &&
                    strncmp(link, "file:", 5) != 0,
                "%s: link '%s' is not relative", page, link);
      CHECK_MSG(!strstr(link, ".."), "%s: link '%s' leaves the report folder", page, link);
      char target[2600];
      snprintf(target, sizeof target, "%s/%s", root, link);
      CHECK_MSG(fs_exists(target), "%s: link '%s' -> %s does not exist", page, link, target);
      n++;
    }
  }
  free(html);
  return n;
}

/* Run tidy on a page: returns its exit status (0 clean, 1 warnings, 2 errors). */
static int tidy(const char *file, char *out, size_t outsz) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "tidy -q -e -utf8 '%s' 2>&1", file);
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  size_t n = 0;
  char line[1024];
  /* tidy 5.8 predates the img attribute loading="lazy" (HTML living
   * standard): that warning alone is dropped, every other one counts */
  while (fgets(line, sizeof line, p))
    if (!strstr(line, "proprietary attribute \"loading\"") && n + strlen(line) < outsz) {
      memcpy(out + n, line, strlen(line));
      n += strlen(line);
    }
  out[n] = '\0';
  int st = pclose(p);
  if (!WIFEXITED(st)) return -1;
  return WEXITSTATUS(st) == 1 && n == 0 ? 0 : WEXITSTATUS(st);
}

static int count(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle)) n++;
  return n;
}

int main(void) {
  char err[1024], root[512], assets[600], out[600], copy[600], path[1400];
  snprintf(root, sizeof root, "%s/test_report.%ld", CP_BINARY_DIR, (long)getpid());
  snprintf(assets, sizeof assets, "%s/assets", root);
  snprintf(out, sizeof out, "%s/out", root);
  snprintf(copy, sizeof copy, "%s/copied/report", root);
  fs_remove_tree(root);
  CHECK_MSG(fixture_assets(assets, 12, 320, 180, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(fixture_report(out, assets, 0, err, sizeof err) == 0, "%s", err);

  const char *pages[] = {"index.html", "fig2.html", "script-title.html", "fig3-omega2=2.3.html"};
  const int npages = 4;

  /* valid HTML: tidy finds neither errors nor warnings */
  if (system("command -v tidy >/dev/null 2>&1") == 0) {
    for (int i = 0; i < npages; i++) {
      char msg[4096];
      snprintf(path, sizeof path, "%s/%s", out, pages[i]);
      int rc = tidy(path, msg, sizeof msg);
      CHECK_MSG(rc == 0, "tidy %s: exit %d:\n%s", pages[i], rc, msg);
    }
  } else {
    fprintf(stderr, "test_report: tidy is not installed: HTML VALIDITY NOT CHECKED (run scripts/setup.sh)\n");
    CHECK(0);
  }

  /* every link and image resolves inside the folder, here and in a copy */
  int nlinks = 0;
  for (int i = 0; i < npages; i++) nlinks += check_links(out, pages[i]);
  CHECK_MSG(nlinks > 40, "only %d links checked", nlinks);
  char cmd[2000];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s/copied' && cp -r '%s' '%s'", root, out, copy);
  CHECK(system(cmd) == 0);
  int ncopy = 0;
  for (int i = 0; i < npages; i++) ncopy += check_links(copy, pages[i]);
  CHECK(ncopy == nlinks);

  char *index = NULL, *fig2 = NULL, *xss = NULL, *failed = NULL;
  snprintf(path, sizeof path, "%s/index.html", out);
  index = slurp(path);
  snprintf(path, sizeof path, "%s/fig2.html", out);
  fig2 = slurp(path);
  snprintf(path, sizeof path, "%s/script-title.html", out);
  xss = slurp(path);
  snprintf(path, sizeof path, "%s/fig3-omega2=2.3.html", out);
  failed = slurp(path);
  CHECK(index && fig2 && xss && failed);
  if (index && fig2 && xss && failed) {
    /* no absolute paths of this machine leak into the pages */
    CHECK(!strstr(index, CP_BINARY_DIR) && !strstr(fig2, CP_BINARY_DIR) && !strstr(fig2, CP_SOURCE_DIR));

    /* a title with markup is text everywhere */
    CHECK_STR_CONTAINS(xss, "<h1>&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; friends");
    CHECK_STR_CONTAINS(xss, "<title>&lt;script&gt;");
    CHECK_STR_CONTAINS(xss, "Caption with &lt;em&gt;tags&lt;/em&gt; &amp; &quot;quotes&quot;.");
    CHECK(!strstr(xss, "<script>alert") && !strstr(xss, "<em>tags"));
    CHECK_STR_CONTAINS(index, "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;");
    CHECK(!strstr(index, "<script>alert"));
    CHECK_STR_CONTAINS(index, "<dt>&lt;K&gt;</dt><dd>0.84 &amp; more</dd>");

    /* warnings at the top: before the parameters and the first figure */
    const char *warn = strstr(fig2, "alert-warn"), *params = strstr(fig2, "id=\"parameters\""),
               *figure = strstr(fig2, "<figure");
    CHECK(warn && params && figure && warn < params && warn < figure);
    CHECK_STR_CONTAINS(fig2, "near-singular divisor 1/(K² − 1)");
    CHECK_STR_CONTAINS(fig2, "Where the paper differs");
    /* figures inline with their links */
    CHECK(count(fig2, "<img src=\"fig2/fig2-time-v0.png\"") == 1);
    /* figures and thumbnails load lazily (a study page holds many): every img but the player's frame */
    CHECK(count(fig2, "<img ") >= 2 && count(fig2, "loading=\"lazy\"") == count(fig2, "<img ") - count(fig2, "class=\"player-frame\""));
    CHECK(count(index, "<img ") >= 1 && count(index, "loading=\"lazy\"") == count(index, "<img "));
    CHECK_STR_CONTAINS(fig2, "href=\"fig2/fig2-time-v0.svg\"");
    CHECK_STR_CONTAINS(fig2, "href=\"fig2/fig2-time-v0.pdf\"");
    CHECK_STR_CONTAINS(fig2, "href=\"fig2/fig2-time-v0.csv\"");
    /* the player lists every frame and links the folder */
    CHECK(count(fig2, "<li><a href=\"fig2/frames/frame_") == 12);
    CHECK_STR_CONTAINS(fig2, "href=\"fig2/frames/\"");
    CHECK_STR_CONTAINS(fig2, "type=\"range\" min=\"0\" max=\"11\"");
    /* tables */
    CHECK_STR_CONTAINS(fig2, "<td>|1 − K − σ2|</td><td>0.1570</td>");
    CHECK_STR_CONTAINS(fig2, "<td>corrected slow flow</td>");
    CHECK_STR_CONTAINS(fig2, "<th scope=\"col\">order 2</th>");
    /* provenance */
    CHECK_STR_CONTAINS(fig2, "9c1185a5c5e9fc54612808977ee8f548b2258d31f0b4b1f1f0f5e0c6b8b7a6d5");
    CHECK_STR_CONTAINS(fig2, "CVODE (BDF, dense direct), rtol 1e-10, atol 1e-12");
    CHECK_STR_CONTAINS(fig2, "<td>analyse</td><td>2.31 s</td>");
    CHECK_STR_CONTAINS(fig2, "<a href=\"fig2/fig2.yaml\">fig2.yaml</a>");
    char *a = NULL, *b = NULL;
    snprintf(path, sizeof path, "%s/fig2.yaml", assets);
    a = slurp(path);
    snprintf(path, sizeof path, "%s/fig2/fig2.yaml", out);
    b = slurp(path);
    CHECK(a && b && strcmp(a, b) == 0);
    free(a);
    free(b);
    /* the case file is a copy, the figures may be hard links */
    struct stat s1, s2;
    snprintf(path, sizeof path, "%s/fig2.yaml", assets);
    CHECK(stat(path, &s1) == 0);
    snprintf(path, sizeof path, "%s/fig2/fig2.yaml", out);
    CHECK(stat(path, &s2) == 0 && s1.st_ino != s2.st_ino);

    /* failures: the page says so, the index too, the unrendered case has no link */
    CHECK_STR_CONTAINS(failed, "alert-failed");
    CHECK_STR_CONTAINS(failed, "CVode: CV_TOO_MUCH_WORK at tau=37.2");
    CHECK_STR_CONTAINS(failed, "<td>analyse</td><td>not run</td>");
    CHECK_STR_CONTAINS(index, "CV_TOO_MUCH_WORK");
    CHECK_STR_CONTAINS(index, "unknown key &#39;omgea1&#39; (did you mean &#39;omega1&#39;?)");
    CHECK(count(index, "<article class=\"card failed\">") == 2);
    CHECK(count(index, "<article class=\"card warnings\">") == 1);
    CHECK(count(index, "<article class=\"card ok\">") == 1);
    CHECK_STR_CONTAINS(index, "href=\"fig3-omega2%3D2.3.html\"");
    CHECK(!strstr(index, "href=\"broken.html\""));
    /* run summary */
    CHECK_STR_CONTAINS(index, "<span class=\"stat-num\">4</span><span class=\"stat-label\">pages</span>");
    CHECK_STR_CONTAINS(index, "<span class=\"stat-num\">1</span><span class=\"stat-label\">reused from cache</span>");
    CHECK_STR_CONTAINS(index, "<span class=\"stat-num\">2</span><span class=\"stat-label\">failed</span>");
    CHECK_STR_CONTAINS(index, "<img src=\"fig2/fig2-time-v0.png\"");
  }
  free(index);
  free(fig2);
  free(xss);
  free(failed);

  /* the stylesheet loads nothing from anywhere */
  snprintf(path, sizeof path, "%s/style.css", out);
  char *css = slurp(path);
  CHECK(css && !strstr(css, "url(") && !strstr(css, "@import") && !strstr(css, "http"));
  free(css);

  /* misuse is reported, and the report stays usable */
  {
    cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK_MSG(r != NULL, "%s", err);
    report_case c;
    memset(&c, 0, sizeof c);
    c.name = "../escape";
    CHECK(report_write_case(r, &c, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "'../escape'");
    c.name = "a/b";
    CHECK(report_write_case(r, &c, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "not allowed");
    c.name = "index";
    CHECK(report_write_case(r, &c, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "reserved");
    report_figure f = {"missing", "", "/nonexistent/fig.png", NULL, NULL, NULL, NULL, 0};
    c.name = "missing-figure";
    c.figures = &f;
    c.nfig = 1;
    CHECK(report_write_case(r, &c, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "/nonexistent/fig.png");
    c.name = "ok-page";
    c.figures = NULL;
    c.nfig = 0;
    CHECK_MSG(report_write_case(r, &c, err, sizeof err) == 0, "%s", err);
    CHECK(report_write_case(r, &c, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "written twice");
    /* abort leaves the committed report as it was */
    char staging[1200];
    snprintf(staging, sizeof staging, "%s", report_staging_dir(r));
    CHECK(fs_exists(staging));
    report_destroy(r);
    CHECK(!fs_exists(staging));
    snprintf(path, sizeof path, "%s/fig2.html", out);
    CHECK(fs_exists(path));
    snprintf(path, sizeof path, "%s/ok-page.html", out);
    CHECK(!fs_exists(path));
  }
  {
    /* a bad templates folder is caught at the start */
    cp_report *r = report_begin(out, "/nonexistent-templates", err, sizeof err);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err, "/nonexistent-templates");
    /* a folder that is not a report is never replaced */
    char other[700];
    snprintf(other, sizeof other, "%s/precious", root);
    snprintf(path, sizeof path, "%s/data.txt", other);
    CHECK(fs_mkdirs(other, err, sizeof err) == 0);
    CHECK(fs_write_atomic(path, "keep", 4, err, sizeof err) == 0);
    r = report_begin(other, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK(r != NULL);
    if (r) {
      CHECK(report_commit(r, err, sizeof err) != 0);
      CHECK_STR_CONTAINS(err, "not a cartpend report");
      report_destroy(r);
    }
    CHECK(fs_exists(path));
  }

  {
    /* the theory document: Markdown -> theory.html in the report's look, its
     * raw section anchors kept; a page's figure links to a section of it */
    char md[700], th[700];
    snprintf(md, sizeof md, "%s/theory.md", root);
    const char *doc = "# Theory\n\n<a id=\"s7\"></a>\n## 7. Slow flow\n\nA *corrected* flow & more.\n";
    CHECK(fs_write_atomic(md, doc, strlen(doc), err, sizeof err) == 0);
    cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK_MSG(r != NULL, "%s", err);
    if (r) {
      CHECK_MSG(report_write_theory(r, md, err, sizeof err) == 0, "%s", err);
      char png[700];
      snprintf(png, sizeof png, "%s/fig2-time-v0.png", assets);
      report_figure f = {"with theory", "caption", png, NULL, NULL, NULL, "Time histories", 7};
      report_case c;
      memset(&c, 0, sizeof c);
      c.name = "cites";
      c.figures = &f;
      c.nfig = 1;
      CHECK_MSG(report_write_case(r, &c, err, sizeof err) == 0, "%s", err);
      CHECK_MSG(report_write_index(r, &(report_summary){0}, err, sizeof err) == 0, "%s", err);
      CHECK_MSG(report_commit(r, err, sizeof err) == 0, "%s", err);
      report_destroy(r);
    }
    snprintf(th, sizeof th, "%s/theory.html", out);
    char *html = NULL;
    size_t n = 0;
    CHECK(fs_read_all(th, &html, &n, err, sizeof err) == 0);
    if (html) {
      CHECK_STR_CONTAINS(html, "<a id=\"s7\"></a>");
      CHECK_STR_CONTAINS(html, "<h2>7. Slow flow</h2>");
      CHECK_STR_CONTAINS(html, "<em>corrected</em> flow &amp; more");
      CHECK_STR_CONTAINS(html, "href=\"style.css\"");
      CHECK(strstr(html, "<!-- theory -->") == NULL);
      char tout[4096];
      CHECK_MSG(tidy(th, tout, sizeof tout) == 0, "tidy: %s", tout);
    }
    free(html);
    snprintf(th, sizeof th, "%s/cites.html", out);
    CHECK(fs_read_all(th, &html, &n, err, sizeof err) == 0);
    if (html) {
      CHECK_STR_CONTAINS(html, "href=\"theory.html#s7\">theory §7</a>");
      CHECK_STR_CONTAINS(html, "<h3 class=\"fig-section\">Time histories</h3>");
    }
    free(html);
    snprintf(th, sizeof th, "%s/index.html", out);
    CHECK(fs_read_all(th, &html, &n, err, sizeof err) == 0);
    if (html) CHECK_STR_CONTAINS(html, "href=\"theory.html\"");
    free(html);
    /* a missing document is an error naming it, never a silent skip */
    r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK(r != NULL);
    if (r) {
      CHECK(report_write_theory(r, "/nonexistent/theory.md", err, sizeof err) != 0);
      CHECK_STR_CONTAINS(err, "/nonexistent/theory.md");
      report_destroy(r);
    }
  }

  if (check_failures_ == 0) fs_remove_tree(root);
  fixture_cleanup();
  CHECK_DONE();
}
