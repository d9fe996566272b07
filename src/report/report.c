/* report.c: page structs -> HTML pages and the index in the staging folder
 * (report_folder.c swaps it into place; report_entry.c keeps the index lines). */
#include "report.h"

#include <cmark.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "fs.h"
#include "log.h"
#include "report_int.h"
#include "tmpl.h"
#include "version.h"

/* ------------------------------------------------------------ small helpers */

static void now_utc(char *buf, size_t n) {
  time_t t = time(NULL);
  struct tm tm;
  if (!gmtime_r(&t, &tm) || strftime(buf, n, "%Y-%m-%d %H:%M:%S UTC", &tm) == 0)
    snprintf(buf, n, "unknown");
}

const char *report_base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

int report_url(char *out, size_t outsz, const char *path) {
  static const char hex[] = "0123456789ABCDEF";
  size_t j = 0;
  for (const unsigned char *p = (const unsigned char *)path; *p; p++) {
    int keep = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
               *p == '-' || *p == '_' || *p == '.' || *p == '~' || *p == '/';
    if (j + (keep ? 1 : 3) >= outsz) return -1;
    if (keep) {
      out[j++] = (char)*p;
    } else {
      out[j++] = '%';
      out[j++] = hex[*p >> 4];
      out[j++] = hex[*p & 15];
    }
  }
  if (j >= outsz) return -1;
  out[j] = '\0';
  return 0;
}

/* href of a relative path as a report string (percent-encoded), or NULL. */
static const char *href_of(cp_report *r, const char *rel) {
  size_t n = 3 * strlen(rel) + 1; /* every byte encoded at worst */
  char *h = report_alloc(r, n);
  return h && report_url(h, n, rel) == 0 ? h : NULL;
}

/* Page names become file names and URLs: keep them to a safe alphabet. */
static int name_check(const char *name, char *err, size_t errsz) {
  size_t n = name ? strlen(name) : 0;
  if (n == 0 || n > 120 || name[0] == '.' || strcmp(name, "index") == 0 || strcmp(name, "style") == 0) {
    snprintf(err, errsz, "report: page name '%s' is empty, too long, hidden or reserved",
             name ? name : "");
    return -1;
  }
  for (const char *p = name; *p; p++) {
    char c = *p;
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
          c == '_' || c == '=' || c == '+' || c == '-')) {
      snprintf(err, errsz, "report: page name '%s': character '%c' is not allowed (A-Z a-z 0-9 . _ = + -)",
               name, c);
      return -1;
    }
  }
  return 0;
}

/* Copy src to dst through a temporary (streaming, any size). */
static int copy_file(const char *src, const char *dst, char *err, size_t errsz) {
  FILE *in = fopen(src, "rb");
  if (!in) {
    snprintf(err, errsz, "%s: cannot open: %s", src, strerror(errno));
    return -1;
  }
  cp_ofile o;
  if (ofile_open(&o, dst, err, errsz) != 0) {
    fclose(in);
    return -1;
  }
  char buf[65536];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, in)) > 0) {
    if (fwrite(buf, 1, got, o.fp) != got) {
      snprintf(err, errsz, "%s: write failed: %s", dst, strerror(errno));
      fclose(in);
      ofile_abort(&o);
      return -1;
    }
  }
  if (ferror(in)) {
    snprintf(err, errsz, "%s: read failed: %s", src, strerror(errno));
    fclose(in);
    ofile_abort(&o);
    return -1;
  }
  fclose(in);
  return ofile_commit(&o, err, errsz);
}

/* Place src as dir/<base name of src>: a hard link when allowed (outputs of
 * the pipeline are only ever replaced by rename, never rewritten in place),
 * else a copy.  what names the file in messages. */
static int place_file(const char *src, const char *dir, int may_link, const char *what, char *err,
                      size_t errsz) {
  struct stat ss, ds;
  if (stat(src, &ss) != 0) {
    cp_errf(err, errsz, "report: %s '%s': %s", what, src, strerror(errno));
    return -1;
  }
  if (!S_ISREG(ss.st_mode)) {
    cp_errf(err, errsz, "report: %s '%s' is not a regular file", what, src);
    return -1;
  }
  cp_str dst = {0};
  int rc = -1;
  if (str_path(&dst, dir, report_base_name(src)) != 0) {
    cp_errf(err, errsz, "report: out of memory");
  } else if (stat(dst.s, &ds) == 0) {
    /* already there: a stage wrote straight into the staging folder */
    if (ds.st_dev == ss.st_dev && ds.st_ino == ss.st_ino)
      rc = 0;
    else
      cp_errf(err, errsz, "report: %s '%s': another file named '%s' is already on this page", what, src,
              report_base_name(src));
  } else if (may_link && link(src, dst.s) == 0) {
    rc = 0;
  } else {
    char cerr[512];
    rc = copy_file(src, dst.s, cerr, sizeof cerr);
    if (rc != 0) cp_errf(err, errsz, "report: %s: %s", what, cerr);
  }
  str_free(&dst);
  return rc;
}

/* href of a placed file: "<page>/[<sub>/]<base>" percent-encoded ("" when out of memory). */
static const char *page_href(cp_report *r, const char *page, const char *sub, const char *path) {
  const char *rel = sub ? report_fmt(r, "%s/%s/%s", page, sub, report_base_name(path))
                        : report_fmt(r, "%s/%s", page, report_base_name(path));
  const char *h = rel ? href_of(r, rel) : NULL;
  return h ? h : "";
}

static const char *status_class(report_status s) {
  return s == REPORT_FAILED ? "failed" : s == REPORT_WARNINGS ? "warnings" : "ok";
}

static const char *status_label(report_status s) {
  return s == REPORT_FAILED ? "failed" : s == REPORT_WARNINGS ? "warnings" : "ok";
}

/* ----------------------------------------------------------- page contents */

static void put_table(tmpl_value *page, const char *key, const report_table *t) {
  tmpl_value *list = tv_list(page, key);
  if (t->ncol <= 0 || !t->head) return;
  tmpl_value *o = tv_push(list);
  tv_str(o, "title", t->title);
  tv_str(o, "note", t->note);
  tv_strf(o, "ncol", "%d", t->ncol);
  tmpl_value *head = tv_list(o, "head");
  for (int j = 0; j < t->ncol; j++) tv_str(tv_push(head), "text", t->head[j]);
  tmpl_value *rows = tv_list(o, "rows");
  for (int i = 0; i < t->nrow && t->cells; i++) {
    tmpl_value *cells = tv_list(tv_push(rows), "cells");
    for (int j = 0; j < t->ncol; j++) tv_str(tv_push(cells), "text", t->cells[i * t->ncol + j]);
  }
}

static void put_text_list(tmpl_value *page, const char *key, const char *const *items, int n) {
  tmpl_value *list = tv_list(page, key);
  for (int i = 0; i < n && items; i++) tv_str(tv_push(list), "text", items[i]);
}

/* Paragraphs of a description: split on blank lines. */
static void put_paragraphs(tmpl_value *page, const char *key, const char *text) {
  tmpl_value *list = tv_list(page, key);
  const char *p = text ? text : "";
  while (*p) {
    while (*p == '\n' || *p == ' ') p++;
    if (!*p) break;
    const char *e = strstr(p, "\n\n");
    size_t len = e ? (size_t)(e - p) : strlen(p);
    while (len > 0 && (p[len - 1] == '\n' || p[len - 1] == ' ')) len--;
    tv_strf(tv_push(list), "text", "%.*s", (int)len, p);
    p += e ? (size_t)(e - p) : strlen(p);
  }
}

static void put_timings(tmpl_value *o, const char *key, const report_timing *t, int n) {
  tmpl_value *list = tv_list(o, key);
  for (int i = 0; i < n && t; i++) {
    tmpl_value *it = tv_push(list);
    tv_str(it, "stage", t[i].stage);
    if (t[i].seconds < 0)
      tv_str(it, "seconds", "not run");
    else
      tv_strf(it, "seconds", "%.2f s", t[i].seconds);
    tv_bool(it, "cached", t[i].cached);
    tv_bool(it, "ran", t[i].seconds >= 0);
  }
}

/* Common fields of every page: generator and stylesheet. */
static void put_common(const cp_report *r, tmpl_value *ctx) {
  tv_bool(ctx, "has_theory", r->have_theory);
  tv_str(ctx, "css", "style.css");
  tv_str(ctx, "version", CP_VERSION);
  tv_str(ctx, "commit", CP_GIT_COMMIT);
}

/* Place the page's files; fills the context with their hrefs. */
/* The figures: each placed beside the page, with its links and its section heading. */
static int place_figures(cp_report *r, const report_case *c, const char *dir, tmpl_value *page, const char **thumb,
                         char *err, size_t errsz) {
  tmpl_value *figs = tv_list(page, "figures");
  for (int i = 0; i < c->nfig; i++) {
    const report_figure *f = &c->figures[i];
    const char *what = report_fmt(r, "figure %d (%s)", i + 1, f->title ? f->title : "untitled");
    if (!what) {
      cp_errf(err, errsz, "report: out of memory");
      return -1;
    }
    if (!f->png) {
      cp_errf(err, errsz, "report: %s has no PNG to show", what);
      return -1;
    }
    tmpl_value *o = tv_push(figs);
    tv_strf(o, "id", "fig-%d", i + 1);
    tv_str(o, "title", f->title);
    tv_str(o, "caption", f->caption);
    /* a heading where the section changes */
    const char *prev = i > 0 ? c->figures[i - 1].section : NULL;
    int head = f->section && f->section[0] && (!prev || strcmp(prev, f->section) != 0);
    tv_bool(o, "has_section", head);
    tv_str(o, "section", head ? f->section : "");
    /* the theory section it rests on, in the report's copy of docs/theory.md */
    tv_bool(o, "has_theory", f->theory > 0 && r->have_theory);
    tv_strf(o, "theory", "%d", f->theory);
    tv_strf(o, "theory_href", "theory.html#s%d", f->theory);
    const char *files[4] = {f->png, f->svg, f->pdf, f->csv};
    const char *keys[4] = {"png", "svg", "pdf", "csv"};
    for (int k = 0; k < 4; k++) {
      if (!files[k]) {
        tv_str(o, keys[k], "");
        continue;
      }
      if (place_file(files[k], dir, 1, what, err, errsz) != 0) return -1;
      tv_str(o, keys[k], page_href(r, c->name, NULL, files[k]));
    }
    if (i == 0 && !c->thumbnail) *thumb = page_href(r, c->name, NULL, f->png);
  }
  if (c->thumbnail) {
    if (place_file(c->thumbnail, dir, 1, "thumbnail", err, errsz) != 0) return -1;
    *thumb = page_href(r, c->name, NULL, c->thumbnail);
  }
  return 0;
}

/* The animation: its frames placed in dir/frames, the player's values. */
static int place_frames(cp_report *r, const report_case *c, const char *dir, tmpl_value *page, const char **thumb,
                        char *err, size_t errsz) {
  tmpl_value *player = tv_list(page, "player");
  const report_frames *fr = &c->frames;
  if (!fr->dir || fr->nfiles <= 0) return 0;
  const char *fdir = report_fmt(r, "%s/frames", dir);
  if (!fdir) {
    cp_errf(err, errsz, "report: out of memory");
    return -1;
  }
  if (fs_mkdirs(fdir, err, errsz) != 0) return -1;
  tmpl_value *o = tv_push(player);
  tmpl_value *files = tv_list(o, "frames");
  for (int i = 0; i < fr->nfiles; i++) {
    const char *src = report_fmt(r, "%s/%s", fr->dir, fr->files[i]);
    if (strchr(fr->files[i], '/') || !src) {
      cp_errf(err, errsz, "report: frame '%s' must be a plain file name", fr->files[i]);
      return -1;
    }
    if (place_file(src, fdir, 1, "animation frame", err, errsz) != 0) return -1;
    const char *href = page_href(r, c->name, "frames", src);
    tv_str(tv_push(files), "src", href);
    if (i == 0) tv_str(o, "first", href);
    if (i == 0 && !**thumb) *thumb = href;
  }
  tv_strf(o, "count", "%d", fr->nfiles);
  tv_strf(o, "last", "%d", fr->nfiles - 1);
  tv_strf(o, "fps", "%g", fr->fps > 0 ? fr->fps : 25.0);
  tv_strf(o, "t0", "%.17g", fr->t0);
  tv_strf(o, "dt", "%.17g", fr->dt);
  tv_str(o, "unit", fr->time_unit ? fr->time_unit : "");
  tv_strf(o, "width", "%d", fr->width > 0 ? fr->width : 640);
  tv_strf(o, "height", "%d", fr->height > 0 ? fr->height : 360);
  tv_strf(o, "dir", "%s/", page_href(r, c->name, NULL, "frames"));
  if (fr->mp4) {
    if (place_file(fr->mp4, dir, 1, "animation video", err, errsz) != 0) return -1;
    tv_str(o, "mp4", page_href(r, c->name, NULL, fr->mp4));
  } else {
    tv_str(o, "mp4", "");
  }
  return 0;
}

/* Place the page's files; fills the context with their hrefs. */
static int place_assets(cp_report *r, const report_case *c, tmpl_value *page, const char **thumb, char *err,
                        size_t errsz) {
  const char *dir = report_fmt(r, "%s/%s", r->tmp.s, c->name);
  *thumb = "";
  if (!dir) {
    cp_errf(err, errsz, "report: out of memory");
    return -1;
  }
  if (fs_mkdirs(dir, err, errsz) != 0 || place_figures(r, c, dir, page, thumb, err, errsz) != 0 ||
      place_frames(r, c, dir, page, thumb, err, errsz) != 0)
    return -1;
  /* the case file itself, copied (it may be edited in place later) */
  if (c->case_file) {
    if (place_file(c->case_file, dir, 0, "case file", err, errsz) != 0) return -1;
    tv_str(page, "case_href", page_href(r, c->name, NULL, c->case_file));
    tv_str(page, "case_file", report_base_name(c->case_file));
  } else {
    tv_str(page, "case_href", "");
    tv_str(page, "case_file", "");
  }
  return 0;
}

int report_write_case(cp_report *r, const report_case *c, char *err, size_t errsz) {
  err[0] = '\0';
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out.s);
    return -1;
  }
  if (name_check(c->name, err, errsz) != 0) return -1;
  if (report_has_entry(r, c->name)) {
    snprintf(err, errsz, "report: page '%s' written twice", c->name);
    return -1;
  }
  report_status st = c->status;
  if (st == REPORT_OK && c->nwarn > 0) st = REPORT_WARNINGS;

  tmpl_value *ctx = tv_object();
  if (!ctx) {
    snprintf(err, errsz, "report: out of memory");
    return -1;
  }
  put_common(r, ctx);
  tmpl_value *page = tv_child(ctx, "page");
  tv_str(page, "name", c->name);
  tv_str(page, "title", c->title && *c->title ? c->title : c->name);
  put_paragraphs(page, "description", c->description);
  tv_str(page, "status", status_class(st));
  tv_str(page, "status_label", status_label(st));
  tv_bool(page, "failed", st == REPORT_FAILED);
  tv_str(page, "failure", c->failure ? c->failure : (st == REPORT_FAILED ? "failed (no message)" : ""));
  put_text_list(page, "warnings", c->warnings, c->nwarn);
  put_table(page, "params_physical", &c->params_physical);
  put_table(page, "params_dimless", &c->params_dimless);
  put_table(page, "derived", &c->derived);
  put_table(page, "stability", &c->stability);
  put_table(page, "mms_errors", &c->mms_errors);
  put_text_list(page, "differs", c->differs, c->ndiffers);
  tv_str(ctx, "doc_title", c->title && *c->title ? c->title : c->name);
  tv_bool(page, "has_warnings", c->nwarn > 0);
  tv_bool(page, "paper", 0); /* _differs.html's values, when fill gives them */
  int nfilled = c->fill ? c->fill(page, c->fill_arg) : 0;
  tv_bool(page, "has_differs", c->ndiffers > 0 || nfilled > 0);
  tv_bool(page, "has_params", c->params_physical.ncol > 0 || c->params_dimless.ncol > 0 ||
                                  c->derived.ncol > 0);
  tv_bool(page, "has_figures", c->nfig > 0);
  tv_bool(page, "has_player", c->frames.dir && c->frames.nfiles > 0);
  tv_bool(page, "has_stability", c->stability.ncol > 0);
  tv_bool(page, "has_mms", c->mms_errors.ncol > 0);
  tv_bool(page, "study", 0);
  if (c->study_href) {
    tmpl_value *sv = tv_child(page, "study");
    tv_str(sv, "text", c->study_text ? c->study_text : "");
    tv_str(sv, "href", href_of(r, c->study_href));
    tv_str(sv, "csv", c->study_csv ? href_of(r, c->study_csv) : "");
  }

  tmpl_value *prov = tv_child(page, "prov");
  char date[64];
  now_utc(date, sizeof date);
  tv_str(prov, "version", c->version ? c->version : CP_VERSION);
  tv_str(prov, "commit", c->git_commit ? c->git_commit : CP_GIT_COMMIT);
  tv_str(prov, "sha256", c->case_sha256);
  tv_str(prov, "solver", c->solver);
  tv_str(prov, "date", c->date ? c->date : date);
  tv_bool(prov, "reused", c->reused);
  put_timings(prov, "timings", c->timings, c->ntiming);
  tmpl_value *extra = tv_list(prov, "extra");
  for (int i = 0; i < c->nprov && c->provenance; i++) {
    tmpl_value *it = tv_push(extra);
    tv_str(it, "key", c->provenance[i].key);
    tv_str(it, "value", c->provenance[i].value);
  }

  const char *thumb = "";
  int rc = place_assets(r, c, page, &thumb, err, errsz);
  const char *path = rc == 0 ? report_fmt(r, "%s/%s.html", r->tmp.s, c->name) : NULL;
  if (rc == 0 && !path) {
    cp_errf(err, errsz, "report: out of memory");
    rc = -1;
  }
  if (rc == 0) rc = tmpl_render_file(r->tdir.s, "case.html", ctx, path, err, errsz);
  tv_destroy(ctx);
  if (rc != 0) return -1;
  return report_entry_add(r, c->name, c->title, st, st == REPORT_FAILED ? c->failure : "", c->nwarn, thumb, 1,
                   c->reused, c->key_params, c->nkey, err, errsz);
}

int report_write_index(cp_report *r, const report_summary *s, char *err, size_t errsz) {
  err[0] = '\0';
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out.s);
    return -1;
  }
  tmpl_value *ctx = tv_object();
  if (!ctx) {
    snprintf(err, errsz, "report: out of memory");
    return -1;
  }
  put_common(r, ctx);
  tv_str(ctx, "title", s->title ? s->title : "cartpend report");
  tv_str(ctx, "doc_title", s->title ? s->title : "cartpend report");
  put_paragraphs(ctx, "intro", s->intro);
  int nok = 0, nwarn = 0, nfail = 0;
  tmpl_value *list = tv_list(ctx, "entries");
  for (size_t i = 0; i < r->nentry; i++) {
    const report_entry *e = &r->entries[i];
    nok += e->status == REPORT_OK;
    nwarn += e->status == REPORT_WARNINGS;
    nfail += e->status == REPORT_FAILED;
    tmpl_value *o = tv_push(list);
    tv_str(o, "name", e->name);
    tv_str(o, "title", e->title);
    const char *page = report_fmt(r, "%s.html", e->name);
    const char *href = e->linked && page ? href_of(r, page) : NULL;
    tv_str(o, "href", href ? href : "");
    tv_str(o, "status", status_class(e->status));
    tv_str(o, "status_label", status_label(e->status));
    tv_str(o, "message", e->message);
    tv_strf(o, "nwarn", "%d", e->nwarn);
    tv_bool(o, "has_warnings", e->nwarn > 0);
    tv_bool(o, "reused", e->reused);
    tv_str(o, "thumb", e->thumb ? e->thumb : "");
    tv_bool(o, "has_keys", e->nkey > 0);
    tmpl_value *keys = tv_list(o, "keys");
    for (int k = 0; k < e->nkey; k++) {
      tmpl_value *it = tv_push(keys);
      tv_str(it, "key", e->keys[k]);
      tv_str(it, "value", e->values[k]);
    }
  }
  tmpl_value *sum = tv_child(ctx, "summary");
  char date[64];
  now_utc(date, sizeof date);
  tv_strf(sum, "npages", "%zu", r->nentry);
  tv_strf(sum, "ncases", "%d", s->ncases);
  tv_strf(sum, "nreused", "%d", s->nreused);
  tv_strf(sum, "nok", "%d", nok);
  tv_strf(sum, "nwarn", "%d", nwarn);
  tv_strf(sum, "nfailed", "%d", nfail);
  tv_bool(sum, "any_failed", nfail > 0);
  tv_strf(sum, "seconds", "%.2f s", s->seconds);
  tv_str(sum, "command", s->command);
  tv_str(sum, "date", s->date ? s->date : date);
  put_timings(sum, "timings", s->timings, s->ntiming);

  const char *path = report_fmt(r, "%s/index.html", r->tmp.s), *css = report_fmt(r, "%s/style.css", r->tdir.s),
             *dst = report_fmt(r, "%s/style.css", r->tmp.s);
  if (!path || !css || !dst) {
    cp_errf(err, errsz, "report: out of memory");
    return -1;
  }
  int rc = tmpl_render_file(r->tdir.s, "index.html", ctx, path, err, errsz);
  tv_destroy(ctx);
  if (rc != 0) return -1;
  /* a second index call replaces the stylesheet copy */
  unlink(dst);
  return place_file(css, r->tmp.s, 0, "stylesheet", err, errsz);
}

/* ----------------------------------------------------------- the theory document */

/* The page body of templates/theory.html is the line holding only this marker:
 * the template engine inserts text, never markup, so the rendered document is
 * spliced in there. */
#define THEORY_MARK "<!-- theory -->\n"

static const char *theory_default(void) {
  const char *e = getenv("CARTPEND_DOCS");
  if (e && *e) return e;
  /* the source tree for build-tree runs, else the install prefix */
  return fs_exists(CP_SOURCE_DIR "/docs/theory.md") ? CP_SOURCE_DIR "/docs" : CP_DOCS_INSTALL_DIR;
}

int report_write_theory(cp_report *r, const char *md, char *err, size_t errsz) {
  const char *path = md ? md : report_fmt(r, "%s/theory.md", theory_default());
  const char *out = report_fmt(r, "%s/theory.html", r->tmp.s), *tpath = report_fmt(r, "%s/theory.html", r->tdir.s);
  char *text = NULL, *body = NULL, *page = NULL;
  size_t len = 0, plen = 0;
  tmpl *t = NULL;
  tmpl_value *ctx = tv_object();
  int rc = -1;
  if (!path || !out || !tpath || !ctx) {
    cp_errf(err, errsz, "report: out of memory");
    goto done;
  }
  /* every page cites it: a report without it is an error, never a skip */
  char rerr[512];
  if (fs_read_all(path, &text, &len, rerr, sizeof rerr) != 0) {
    cp_errf(err, errsz, "report: the theory document cannot be read (CARTPEND_DOCS names its folder): %s", rerr);
    goto done;
  }
  /* our own document: its raw HTML (the <a id="sN"> section anchors) is kept */
  body = cmark_markdown_to_html(text, len, CMARK_OPT_UNSAFE | CMARK_OPT_SMART);
  if (!body) {
    cp_errf(err, errsz, "report: %s: cmark failed", path);
    goto done;
  }
  put_common(r, ctx);
  tv_str(ctx, "doc_title", "cartpend — theory");
  tv_str(ctx, "source", "docs/theory.md");
  if (tmpl_load(tpath, &t, err, errsz) != 0 || tmpl_render(t, ctx, r->tdir.s, &page, &plen, err, errsz) != 0)
    goto done;
  const char *mark = strstr(page, THEORY_MARK);
  if (!mark) {
    cp_errf(err, errsz, "%s: no line '<!-- theory -->' where the document goes", tpath);
    goto done;
  }
  cp_str all = {0};
  size_t pre = (size_t)(mark - page);
  if (str_addn(&all, page, pre) != 0 || str_add(&all, body) != 0 || str_add(&all, mark + strlen(THEORY_MARK)) != 0) {
    str_free(&all);
    cp_errf(err, errsz, "report: out of memory");
    goto done;
  }
  rc = fs_write_atomic(out, all.s, all.len, err, errsz);
  str_free(&all);
  r->have_theory = rc == 0;
done:
  free(text);
  free(body);
  free(page);
  tmpl_destroy(t);
  tv_destroy(ctx);
  return rc;
}
