/* report.c: page structs -> HTML pages in a temporary folder -> atomic swap. */
#define _GNU_SOURCE /* renameat2(RENAME_EXCHANGE): the atomic swap of two folders */
#include "report.h"


#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "buf.h"

#include "fs.h"
#include "log.h"
#include "sig.h"
#include "tmpl.h"
#include "version.h"

#define MARKER ".cartpend-report" /* marks a folder as ours, so commit may replace it */

/* One line of the index, copied from its page. */
typedef struct {
  char *name, *title, *message, *thumb; /* thumb: href relative to OUT, or NULL */
  report_status status;
  int nwarn, linked, reused;
  int nkey;
  char **keys, **values;
} entry;

/* Strings handed out by report_fmt. */
typedef struct arena_str {
  struct arena_str *next;
  char s[];
} arena_str;

struct cp_report {
  char out[1024];      /* final folder */
  char tmp[1100];      /* folder being filled */
  char tdir[1024];     /* templates */
  entry *entries;
  int nentry, capentry;
  arena_str *strings;
  int finished;        /* committed or aborted */
};

/* ------------------------------------------------------------ small helpers */

static char *xstrdup(const char *s) { return strdup(s ? s : ""); }

static void now_utc(char *buf, size_t n) {
  time_t t = time(NULL);
  struct tm tm;
  if (!gmtime_r(&t, &tm) || strftime(buf, n, "%Y-%m-%d %H:%M:%S UTC", &tm) == 0)
    snprintf(buf, n, "unknown");
}

static const char *base_name(const char *path) {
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
    snprintf(err, errsz, "report: %s '%s': %s", what, src, strerror(errno));
    return -1;
  }
  if (!S_ISREG(ss.st_mode)) {
    snprintf(err, errsz, "report: %s '%s' is not a regular file", what, src);
    return -1;
  }
  char dst[1400];
  if (fs_join(dst, sizeof dst, dir, base_name(src)) != 0) {
    snprintf(err, errsz, "report: %s '%s': path too long", what, src);
    return -1;
  }
  if (stat(dst, &ds) == 0) {
    /* already there: a stage wrote straight into the staging folder */
    if (ds.st_dev == ss.st_dev && ds.st_ino == ss.st_ino) return 0;
    snprintf(err, errsz, "report: %s '%s': another file named '%s' is already on this page", what,
             src, base_name(src));
    return -1;
  }
  if (may_link && link(src, dst) == 0) return 0;
  char cerr[512];
  if (copy_file(src, dst, cerr, sizeof cerr) != 0) {
    snprintf(err, errsz, "report: %s: %s", what, cerr);
    return -1;
  }
  return 0;
}

/* href of a placed file: "<page>/<base>" percent-encoded. */
static void page_href(char *out, size_t n, const char *page, const char *sub, const char *path) {
  /* no fixed size: a long page name and file name must not be cut */
  cp_str rel = {0};
  int rc = sub ? str_addf(&rel, "%s/%s/%s", page, sub, base_name(path))
               : str_addf(&rel, "%s/%s", page, base_name(path));
  if (rc != 0 || report_url(out, n, rel.s) != 0) out[0] = '\0';
  str_free(&rel);
}

static const char *status_class(report_status s) {
  return s == REPORT_FAILED ? "failed" : s == REPORT_WARNINGS ? "warnings" : "ok";
}

static const char *status_label(report_status s) {
  return s == REPORT_FAILED ? "failed" : s == REPORT_WARNINGS ? "warnings" : "ok";
}

/* ---------------------------------------------------------- begin / commit */

static int pid_alive(long pid) { return pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM); }

/* A report folder is removed marker last: a kill half-way leaves a folder the
 * next run still recognises (and an empty one, which rmdir takes). */
static int remove_ours(const char *path) { return fs_remove_tree_last(path, MARKER); }

/* 1 if folder path is a cartpend report folder: no link, holding our marker
 * as a regular file (a staging folder gets it first thing; a report swapped
 * out of OUT carries its own). */
static int ours(const char *path) {
  struct stat st;
  char marker[1200];
  return lstat(path, &st) == 0 && S_ISDIR(st.st_mode) && fs_join(marker, sizeof marker, path, MARKER) == 0 &&
         lstat(marker, &st) == 0 && S_ISREG(st.st_mode);
}

/* Remove <base>.tmp.<pid> and <base>.old.<pid> of dead processes; restore an
 * old report that a crash between the two renames of the fallback swap left aside.
 * Only folders that carry our marker are touched (and only of dead pids):
 * a user's own folder of that name is left alone, and said so. */
static void clean_leftovers(const char *parent, const char *base, const char *out) {
  DIR *d = opendir(parent);
  if (!d) return;
  size_t bl = strlen(base);
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    const char *n = e->d_name;
    if (strncmp(n, base, bl) != 0) continue;
    int is_old = strncmp(n + bl, ".old.", 5) == 0;
    if (!is_old && strncmp(n + bl, ".tmp.", 5) != 0) continue;
    char *endp;
    long pid = strtol(n + bl + 5, &endp, 10);
    if (*endp != '\0' || endp == n + bl + 5 || pid_alive(pid)) continue;
    char path[1400];
    if (fs_join(path, sizeof path, parent, n) != 0) continue;
    if (!ours(path) && rmdir(path) != 0) { /* an empty one holds nothing of anybody's */
      log_warn("report", "%s looks like a leftover of a cartpend run but has no %s marker: left alone", path,
               MARKER);
      continue;
    }
    if (is_old && !fs_exists(out)) {
      if (rename(path, out) == 0) {
        log_warn("report", "restored %s from %s (an earlier run was interrupted)", out, n);
        continue;
      }
    }
    log_info("report", "removing %s left by an interrupted run", path);
    remove_ours(path);
  }
  closedir(d);
}

cp_report *report_begin(const char *out_dir, const char *templates_dir, char *err, size_t errsz) {
  cp_report *r = calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, errsz, "report: out of memory");
    return NULL;
  }
  size_t n = strlen(out_dir);
  while (n > 1 && out_dir[n - 1] == '/') n--;
  if (n == 0 || n >= sizeof r->out - 32) {
    snprintf(err, errsz, "report: output folder '%s' is empty or too long", out_dir);
    free(r);
    return NULL;
  }
  memcpy(r->out, out_dir, n);
  r->out[n] = '\0';
  snprintf(r->tmp, sizeof r->tmp, "%s.tmp.%ld", r->out, (long)getpid());

  /* templates: argument, environment, then the source tree */
  const char *td = templates_dir;
  if (!td || !*td) td = getenv("CARTPEND_TEMPLATES");
  /* the source tree for build-tree runs, else the install prefix */
  if ((!td || !*td) && fs_exists(CP_SOURCE_DIR "/templates/case.html")) td = CP_SOURCE_DIR "/templates";
  if (!td || !*td) td = CP_TEMPLATE_INSTALL_DIR;
  snprintf(r->tdir, sizeof r->tdir, "%s", td);
  char probe[1200];
  if (fs_join(probe, sizeof probe, r->tdir, "case.html") != 0 || !fs_exists(probe)) {
    snprintf(err, errsz, "report: templates folder '%s' has no case.html (set CARTPEND_TEMPLATES)", r->tdir);
    free(r);
    return NULL;
  }

  /* the temporary folder lives beside OUT so the final rename stays on one file system */
  char parent[1024];
  const char *slash = strrchr(r->out, '/');
  if (slash == r->out)
    snprintf(parent, sizeof parent, "/");
  else if (slash)
    snprintf(parent, sizeof parent, "%.*s", (int)(slash - r->out), r->out);
  else
    snprintf(parent, sizeof parent, ".");
  if (fs_mkdirs(parent, err, errsz) != 0) {
    free(r);
    return NULL;
  }
  clean_leftovers(parent, base_name(r->out), r->out);
  if (ours(r->tmp)) remove_ours(r->tmp); /* an earlier process with our pid */
  if (mkdir(r->tmp, 0777) != 0) {
    snprintf(err, errsz, "report: mkdir %s: %s", r->tmp, strerror(errno));
    free(r);
    return NULL;
  }
  char marker[1200];
  /* first thing in the folder: clean_leftovers removes only folders that hold it */
  const char *mtext = "cartpend report folder: replaced as a whole by the next run\n";
  if (fs_join(marker, sizeof marker, r->tmp, MARKER) != 0 ||
      fs_write_atomic(marker, mtext, strlen(mtext), err, errsz) != 0) {
    remove_ours(r->tmp);
    free(r);
    return NULL;
  }
  sig_remove_on_exit(r->tmp); /* SIGINT/SIGTERM: no staging folder left behind */
  return r;
}

const char *report_staging_dir(const cp_report *r) { return r->tmp; }

void *report_alloc(cp_report *r, size_t n) {
  arena_str *s = calloc(1, sizeof *s + (n ? n : 1));
  if (!s) return NULL;
  s->next = r->strings;
  r->strings = s;
  return s->s;
}

const char *report_fmt(cp_report *r, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) return NULL;
  arena_str *s = malloc(sizeof *s + (size_t)n + 1);
  if (!s) return NULL;
  va_start(ap, fmt);
  vsnprintf(s->s, (size_t)n + 1, fmt, ap);
  va_end(ap);
  s->next = r->strings;
  r->strings = s;
  return s->s;
}

/* Is path a folder we may replace: missing, empty, or holding our marker? */
static int replaceable(const char *path, char *err, size_t errsz) {
  struct stat st;
  if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
  if (!S_ISDIR(st.st_mode)) {
    snprintf(err, errsz, "report: %s exists and is not a folder; refusing to replace it", path);
    return -1;
  }
  char marker[1200];
  if (fs_join(marker, sizeof marker, path, MARKER) == 0 && fs_exists(marker)) return 1;
  DIR *d = opendir(path);
  if (!d) {
    snprintf(err, errsz, "report: opendir %s: %s", path, strerror(errno));
    return -1;
  }
  int empty = 1;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) empty = 0;
  closedir(d);
  if (!empty) {
    snprintf(err, errsz,
             "report: %s is a non-empty folder that is not a cartpend report; refusing to replace it",
             path);
    return -1;
  }
  return 1;
}

int report_claim_folder(const char *out, char *err, size_t errsz) {
  int have = replaceable(out, err, errsz);
  if (have < 0) return -1;
  char marker[1200];
  const char *mtext = "cartpend report folder: replaced as a whole by the next run\n";
  if (fs_mkdirs(out, err, errsz) != 0) return -1;
  if (fs_join(marker, sizeof marker, out, MARKER) != 0) {
    snprintf(err, errsz, "report: %s: path too long", out);
    return -1;
  }
  /* several shards may do this at once: same bytes, atomic rename */
  return fs_exists(marker) ? 0 : fs_write_atomic(marker, mtext, strlen(mtext), err, errsz);
}

static int commit_swap(cp_report *r, char *err, size_t errsz);

/* The swap is one critical section against SIGINT/SIGTERM (sig.h). */
int report_commit(cp_report *r, char *err, size_t errsz) {
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out);
    return -1;
  }
  /* a file that could not be written (disk full, read-only, size limit) means
   * results are missing: the previous report is kept as it is */
  char why[512];
  if (fs_output_failed(why, sizeof why)) {
    cp_errf(err, errsz, "report: output could not be written: %s", why);
    return -1;
  }
  sig_hold();
  int rc = commit_swap(r, err, errsz);
  if (r->finished) sig_remove_on_exit(NULL);
  sig_release();
  return rc;
}

static int commit_swap(cp_report *r, char *err, size_t errsz) {
  int have = replaceable(r->out, err, errsz);
  if (have < 0) return -1;
  if (have == 0) {
    if (rename(r->tmp, r->out) != 0) {
      snprintf(err, errsz, "report: rename %s -> %s: %s", r->tmp, r->out, strerror(errno));
      return -1;
    }
    r->finished = 1;
    return 0;
  }
  /* one atomic exchange: OUT is the old or the new report at every instant */
  if (renameat2(AT_FDCWD, r->tmp, AT_FDCWD, r->out, RENAME_EXCHANGE) == 0) {
    r->finished = 1;
    remove_ours(r->tmp); /* now the previous report */
    return 0;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) {
    snprintf(err, errsz, "report: renameat2 %s <-> %s: %s", r->tmp, r->out, strerror(errno));
    return -1;
  }
  /* file system without exchange: two renames; report_begin restores OUT.old
   * if a crash falls between them */
  char old[1100];
  snprintf(old, sizeof old, "%s.old.%ld", r->out, (long)getpid());
  remove_ours(old);
  if (rename(r->out, old) != 0) {
    snprintf(err, errsz, "report: rename %s -> %s: %s", r->out, old, strerror(errno));
    return -1;
  }
  if (rename(r->tmp, r->out) != 0) {
    snprintf(err, errsz, "report: rename %s -> %s: %s", r->tmp, r->out, strerror(errno));
    if (rename(old, r->out) != 0)
      log_error("report", "rename %s -> %s: %s (the previous report is in %s)", old, r->out,
                strerror(errno), old);
    return -1;
  }
  r->finished = 1;
  remove_ours(old);
  return 0;
}

void report_abort(cp_report *r) {
  if (!r || r->finished) return;
  log_warn("report", "nothing committed: %s is unchanged", r->out);
  remove_ours(r->tmp);
  r->finished = 1;
  sig_remove_on_exit(NULL);
}

static void entry_free(entry *e) {
  free(e->name);
  free(e->title);
  free(e->message);
  free(e->thumb);
  for (int i = 0; i < e->nkey; i++) {
    free(e->keys[i]);
    free(e->values[i]);
  }
  free(e->keys);
  free(e->values);
}

void report_destroy(cp_report *r) {
  if (!r) return;
  report_abort(r);
  for (int i = 0; i < r->nentry; i++) entry_free(&r->entries[i]);
  free(r->entries);
  while (r->strings) {
    arena_str *next = r->strings->next;
    free(r->strings);
    r->strings = next;
  }
  free(r);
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
static void put_common(tmpl_value *ctx) {
  tv_str(ctx, "css", "style.css");
  tv_str(ctx, "version", CP_VERSION);
  tv_str(ctx, "commit", CP_GIT_COMMIT);
}

/* Place the page's files; fills the context with their hrefs. */
static int place_assets(cp_report *r, const report_case *c, tmpl_value *page, char *thumb,
                        size_t thumbsz, char *err, size_t errsz) {
  char dir[1200], href[1400];
  if (fs_join(dir, sizeof dir, r->tmp, c->name) != 0 || fs_mkdirs(dir, err, errsz) != 0) {
    if (err[0] == '\0') snprintf(err, errsz, "report: %s: path too long", c->name);
    return -1;
  }
  thumb[0] = '\0';

  /* figures */
  tmpl_value *figs = tv_list(page, "figures");
  for (int i = 0; i < c->nfig; i++) {
    const report_figure *f = &c->figures[i];
    char what[200];
    snprintf(what, sizeof what, "figure %d (%s)", i + 1, f->title ? f->title : "untitled");
    if (!f->png) {
      snprintf(err, errsz, "report: %s has no PNG to show", what);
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
    const char *files[4] = {f->png, f->svg, f->pdf, f->csv};
    const char *keys[4] = {"png", "svg", "pdf", "csv"};
    for (int k = 0; k < 4; k++) {
      if (!files[k]) {
        tv_str(o, keys[k], "");
        continue;
      }
      if (place_file(files[k], dir, 1, what, err, errsz) != 0) return -1;
      page_href(href, sizeof href, c->name, NULL, files[k]);
      tv_str(o, keys[k], href);
    }
    if (i == 0 && !c->thumbnail) page_href(thumb, thumbsz, c->name, NULL, f->png);
  }
  if (c->thumbnail) {
    if (place_file(c->thumbnail, dir, 1, "thumbnail", err, errsz) != 0) return -1;
    page_href(thumb, thumbsz, c->name, NULL, c->thumbnail);
  }

  /* animation frames */
  tmpl_value *player = tv_list(page, "player");
  const report_frames *fr = &c->frames;
  if (fr->dir && fr->nfiles > 0) {
    char fdir[1300], src[1400];
    if (fs_join(fdir, sizeof fdir, dir, "frames") != 0 || fs_mkdirs(fdir, err, errsz) != 0) {
      if (err[0] == '\0') snprintf(err, errsz, "report: %s/frames: path too long", dir);
      return -1;
    }
    tmpl_value *o = tv_push(player);
    tmpl_value *files = tv_list(o, "frames");
    for (int i = 0; i < fr->nfiles; i++) {
      if (strchr(fr->files[i], '/') || fs_join(src, sizeof src, fr->dir, fr->files[i]) != 0) {
        snprintf(err, errsz, "report: frame '%s' must be a plain file name", fr->files[i]);
        return -1;
      }
      if (place_file(src, fdir, 1, "animation frame", err, errsz) != 0) return -1;
      page_href(href, sizeof href, c->name, "frames", src);
      tmpl_value *it = tv_push(files);
      tv_str(it, "src", href);
      if (i == 0) tv_str(o, "first", href);
      if (i == 0 && !thumb[0]) snprintf(thumb, thumbsz, "%s", href);
    }
    tv_strf(o, "count", "%d", fr->nfiles);
    tv_strf(o, "last", "%d", fr->nfiles - 1);
    tv_strf(o, "fps", "%g", fr->fps > 0 ? fr->fps : 25.0);
    tv_strf(o, "t0", "%.17g", fr->t0);
    tv_strf(o, "dt", "%.17g", fr->dt);
    tv_str(o, "unit", fr->time_unit ? fr->time_unit : "");
    tv_strf(o, "width", "%d", fr->width > 0 ? fr->width : 640);
    tv_strf(o, "height", "%d", fr->height > 0 ? fr->height : 360);
    page_href(href, sizeof href, c->name, NULL, "frames");
    tv_strf(o, "dir", "%s/", href);
    if (fr->mp4) {
      if (place_file(fr->mp4, dir, 1, "animation video", err, errsz) != 0) return -1;
      page_href(href, sizeof href, c->name, NULL, fr->mp4);
      tv_str(o, "mp4", href);
    } else {
      tv_str(o, "mp4", "");
    }
  }

  /* the case file itself, copied (it may be edited in place later) */
  if (c->case_file) {
    if (place_file(c->case_file, dir, 0, "case file", err, errsz) != 0) return -1;
    page_href(href, sizeof href, c->name, NULL, c->case_file);
    tv_str(page, "case_href", href);
    tv_str(page, "case_file", base_name(c->case_file));
  } else {
    tv_str(page, "case_href", "");
    tv_str(page, "case_file", "");
  }
  return 0;
}

static int add_entry(cp_report *r, const char *name, const char *title, report_status st,
                     const char *message, int nwarn, const char *thumb, int linked, int reused,
                     const report_kv *keys, int nkey, char *err, size_t errsz) {
  for (int i = 0; i < r->nentry; i++)
    if (strcmp(r->entries[i].name, name) == 0) {
      snprintf(err, errsz, "report: page '%s' written twice", name);
      return -1;
    }
  if (r->nentry == r->capentry) {
    int cap = r->capentry ? r->capentry * 2 : 16;
    entry *ne = realloc(r->entries, (size_t)cap * sizeof *ne);
    if (!ne) goto nomem;
    r->entries = ne;
    r->capentry = cap;
  }
  entry *e = &r->entries[r->nentry];
  memset(e, 0, sizeof *e);
  e->name = xstrdup(name);
  e->title = xstrdup(title && *title ? title : name);
  e->message = xstrdup(message);
  e->thumb = (thumb && *thumb) ? xstrdup(thumb) : NULL;
  e->status = st;
  e->nwarn = nwarn;
  e->linked = linked;
  e->reused = reused;
  if (nkey > 0 && keys) {
    e->keys = calloc((size_t)nkey, sizeof *e->keys);
    e->values = calloc((size_t)nkey, sizeof *e->values);
    if (!e->keys || !e->values) {
      entry_free(e);
      goto nomem;
    }
    e->nkey = nkey;
    for (int i = 0; i < nkey; i++) {
      e->keys[i] = xstrdup(keys[i].key);
      e->values[i] = xstrdup(keys[i].value);
    }
  }
  int bad = !e->name || !e->title || !e->message || (thumb && *thumb && !e->thumb);
  for (int i = 0; i < e->nkey; i++) bad |= !e->keys[i] || !e->values[i];
  if (bad) {
    entry_free(e);
    goto nomem;
  }
  r->nentry++;
  return 0;
nomem:
  snprintf(err, errsz, "report: out of memory");
  return -1;
}

/* Entry files: one "field<TAB>value" per line; tabs, newlines and
 * backslashes in values escaped, so any title or message round-trips. */
static void put_escaped(FILE *fp, const char *s) {
  for (; s && *s; s++) {
    if (*s == '\\') fputs("\\\\", fp);
    else if (*s == '\n') fputs("\\n", fp);
    else if (*s == '\t') fputs("\\t", fp);
    else fputc(*s, fp);
  }
}

static void unescape(char *s) {
  char *w = s;
  for (char *p = s; *p; p++) {
    if (*p == '\\' && p[1]) {
      p++;
      *w++ = *p == 'n' ? '\n' : *p == 't' ? '\t' : *p;
    } else {
      *w++ = *p;
    }
  }
  *w = '\0';
}

int report_save_entry(const cp_report *r, const char *name, const char *path, char *err, size_t errsz) {
  const entry *e = NULL;
  for (int i = 0; i < r->nentry; i++)
    if (strcmp(r->entries[i].name, name) == 0) e = &r->entries[i];
  if (!e) {
    snprintf(err, errsz, "report: no page '%s' to save", name);
    return -1;
  }
  cp_ofile o;
  if (ofile_open(&o, path, err, errsz) != 0) return -1;
  const char *f[] = {"name", "title", "message", "thumb"};
  const char *v[] = {e->name, e->title, e->message, e->thumb ? e->thumb : ""};
  for (int i = 0; i < 4; i++) {
    fprintf(o.fp, "%s\t", f[i]);
    put_escaped(o.fp, v[i]);
    fputc('\n', o.fp);
  }
  fprintf(o.fp, "status\t%d\nnwarn\t%d\nlinked\t%d\n", (int)e->status, e->nwarn, e->linked);
  for (int i = 0; i < e->nkey; i++) {
    fputs("key\t", o.fp);
    put_escaped(o.fp, e->keys[i]);
    fputc('\t', o.fp);
    put_escaped(o.fp, e->values[i]);
    fputc('\n', o.fp);
  }
  return ofile_commit(&o, err, errsz);
}

int report_load_entry(cp_report *r, const char *path, char *err, size_t errsz) {
  char *text = NULL;
  size_t len = 0;
  if (fs_read_all(path, &text, &len, err, errsz) != 0) return -1;
  char *name = NULL, *title = NULL, *message = NULL, *thumb = NULL;
  int status = -1, nwarn = 0, linked = 0, nkey = 0;
  report_kv keys[32];
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    char *tab = strchr(line, '\t');
    if (!tab) continue;
    *tab = '\0';
    char *val = tab + 1;
    if (!strcmp(line, "key") && nkey < 32) {
      char *t2 = strchr(val, '\t');
      if (!t2) continue;
      *t2 = '\0';
      unescape(val);
      unescape(t2 + 1);
      keys[nkey].key = val;
      keys[nkey].value = t2 + 1;
      nkey++;
      continue;
    }
    unescape(val);
    if (!strcmp(line, "name")) name = val;
    else if (!strcmp(line, "title")) title = val;
    else if (!strcmp(line, "message")) message = val;
    else if (!strcmp(line, "thumb")) thumb = val;
    else if (!strcmp(line, "status")) status = atoi(val);
    else if (!strcmp(line, "nwarn")) nwarn = atoi(val);
    else if (!strcmp(line, "linked")) linked = atoi(val);
  }
  int rc;
  if (!name || !title || !message || status < REPORT_OK || status > REPORT_FAILED) {
    snprintf(err, errsz, "%s: not a saved report entry", path);
    rc = -1;
  } else {
    rc = add_entry(r, name, title, (report_status)status, message, nwarn, thumb, linked, 1, keys, nkey, err, errsz);
  }
  free(text);
  return rc;
}

int report_write_case(cp_report *r, const report_case *c, char *err, size_t errsz) {
  err[0] = '\0';
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out);
    return -1;
  }
  if (name_check(c->name, err, errsz) != 0) return -1;
  for (int i = 0; i < r->nentry; i++)
    if (strcmp(r->entries[i].name, c->name) == 0) {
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
  put_common(ctx);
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
  tv_bool(page, "has_differs", c->ndiffers > 0);
  tv_bool(page, "has_params", c->params_physical.ncol > 0 || c->params_dimless.ncol > 0 ||
                                  c->derived.ncol > 0);
  tv_bool(page, "has_figures", c->nfig > 0);
  tv_bool(page, "has_player", c->frames.dir && c->frames.nfiles > 0);
  tv_bool(page, "has_stability", c->stability.ncol > 0);
  tv_bool(page, "has_mms", c->mms_errors.ncol > 0);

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

  char thumb[1400];
  int rc = place_assets(r, c, page, thumb, sizeof thumb, err, errsz);
  char path[1200];
  if (rc == 0) {
    snprintf(path, sizeof path, "%s/%s.html", r->tmp, c->name);
    rc = tmpl_render_file(r->tdir, "case.html", ctx, path, err, errsz);
  }
  tv_destroy(ctx);
  if (rc != 0) return -1;
  return add_entry(r, c->name, c->title, st, st == REPORT_FAILED ? c->failure : "", c->nwarn, thumb, 1,
                   c->reused, c->key_params, c->nkey, err, errsz);
}

int report_add_failed(cp_report *r, const char *name, const char *title, const char *message,
                      char *err, size_t errsz) {
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out);
    return -1;
  }
  return add_entry(r, name ? name : "unnamed", title, REPORT_FAILED,
                   message ? message : "failed (no message)", 0, NULL, 0, 0, NULL, 0, err, errsz);
}

int report_write_index(cp_report *r, const report_summary *s, char *err, size_t errsz) {
  err[0] = '\0';
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out);
    return -1;
  }
  tmpl_value *ctx = tv_object();
  if (!ctx) {
    snprintf(err, errsz, "report: out of memory");
    return -1;
  }
  put_common(ctx);
  tv_str(ctx, "title", s->title ? s->title : "cartpend report");
  tv_str(ctx, "doc_title", s->title ? s->title : "cartpend report");
  put_paragraphs(ctx, "intro", s->intro);
  int nok = 0, nwarn = 0, nfail = 0;
  tmpl_value *list = tv_list(ctx, "entries");
  char href[300];
  for (int i = 0; i < r->nentry; i++) {
    const entry *e = &r->entries[i];
    nok += e->status == REPORT_OK;
    nwarn += e->status == REPORT_WARNINGS;
    nfail += e->status == REPORT_FAILED;
    tmpl_value *o = tv_push(list);
    tv_str(o, "name", e->name);
    tv_str(o, "title", e->title);
    char page[160];
    snprintf(page, sizeof page, "%s.html", e->name);
    if (e->linked && report_url(href, sizeof href, page) == 0)
      tv_str(o, "href", href);
    else
      tv_str(o, "href", "");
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
  tv_strf(sum, "npages", "%d", r->nentry);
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

  char path[1200], css[1200];
  snprintf(path, sizeof path, "%s/index.html", r->tmp);
  int rc = tmpl_render_file(r->tdir, "index.html", ctx, path, err, errsz);
  tv_destroy(ctx);
  if (rc != 0) return -1;
  if (fs_join(css, sizeof css, r->tdir, "style.css") != 0) {
    snprintf(err, errsz, "report: %s/style.css: path too long", r->tdir);
    return -1;
  }
  char cerr[512], dst[1200];
  /* a second index call replaces the stylesheet copy */
  if (fs_join(dst, sizeof dst, r->tmp, "style.css") == 0) unlink(dst);
  if (place_file(css, r->tmp, 0, "stylesheet", cerr, sizeof cerr) != 0) {
    snprintf(err, errsz, "%s", cerr);
    return -1;
  }
  return 0;
}
