/* report_folder.c: the report's staging folder beside OUT, its strings, and
 * the atomic swap into OUT (renameat2 RENAME_EXCHANGE). */
#define _GNU_SOURCE /* renameat2(RENAME_EXCHANGE): the atomic swap of two folders */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fs.h"
#include "log.h"
#include "report_int.h"
#include "sig.h"
#include "version.h"

/* ---------------------------------------------------------- begin / commit */

static int pid_alive(long pid) { return pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM); }

/* A report folder is removed marker last: a kill half-way leaves a folder the
 * next run still recognises (and an empty one, which rmdir takes). */
static int remove_ours(const char *path) { return fs_remove_tree_last(path, REPORT_MARKER); }

/* The marker, created in one step (fs_create_marker): a writer killed while
 * making a staging folder leaves it empty or marked, never holding only the
 * marker's temporary (which no later run could tell as ours). */
static int write_marker(const char *path, char *err, size_t errsz) {
  static const char text[] = "cartpend report folder: replaced as a whole by the next run\n";
  return fs_create_marker(path, text, sizeof text - 1, err, errsz);
}

/* 1 if folder path is a cartpend report folder: no link, holding our marker
 * as a regular file (a staging folder gets it first thing; a report swapped
 * out of OUT carries its own). */
static int ours(const char *path) {
  struct stat st;
  cp_str marker = {0};
  int ok = lstat(path, &st) == 0 && S_ISDIR(st.st_mode) && str_path(&marker, path, REPORT_MARKER) == 0 &&
           lstat(marker.s, &st) == 0 && S_ISREG(st.st_mode);
  str_free(&marker);
  return ok;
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
    cp_str path = {0};
    if (str_path(&path, parent, n) != 0) continue;
    if (!ours(path.s) && rmdir(path.s) != 0) { /* an empty one holds nothing of anybody's */
      log_warn("report", "%s looks like a leftover of a cartpend run but has no %s marker: left alone", path.s,
               REPORT_MARKER);
      str_free(&path);
      continue;
    }
    if (is_old && !fs_exists(out) && rename(path.s, out) == 0)
      log_warn("report", "restored %s from %s (an earlier run was interrupted)", out, n);
    else {
      log_info("report", "removing %s left by an interrupted run", path.s);
      remove_ours(path.s);
    }
    str_free(&path);
  }
  closedir(d);
}

static void report_free(cp_report *r) {
  pthread_mutex_destroy(&r->mu);
  str_free(&r->out);
  str_free(&r->tmp);
  str_free(&r->tdir);
  free(r);
}

cp_report *report_begin(const char *out_dir, const char *templates_dir, char *err, size_t errsz) {
  cp_report *r = calloc(1, sizeof *r);
  cp_str parent = {0}, probe = {0}, marker = {0};
  if (!r) {
    cp_errf(err, errsz, "report: out of memory");
    return NULL;
  }
  pthread_mutex_init(&r->mu, NULL);
  size_t n = strlen(out_dir);
  while (n > 1 && out_dir[n - 1] == '/') n--;
  if (n == 0) {
    cp_errf(err, errsz, "report: the output folder is empty");
    goto fail;
  }
  /* templates: argument, environment, the source tree for build-tree runs, else the install prefix */
  const char *td = templates_dir;
  if (!td || !*td) td = getenv("CARTPEND_TEMPLATES");
  if ((!td || !*td) && fs_exists(CP_SOURCE_DIR "/templates/case.html")) td = CP_SOURCE_DIR "/templates";
  if (!td || !*td) td = CP_TEMPLATE_INSTALL_DIR;
  /* the temporary folder lives beside OUT so the final rename stays on one file system */
  const char *slash = memrchr(out_dir, '/', n);
  if (str_addn(&r->out, out_dir, n) != 0 || str_addf(&r->tmp, "%s.tmp.%ld", r->out.s, (long)getpid()) != 0 ||
      str_add(&r->tdir, td) != 0 || str_path(&probe, td, "case.html") != 0 ||
      (slash == out_dir ? str_add(&parent, "/") : slash ? str_addn(&parent, out_dir, (size_t)(slash - out_dir))
                                                        : str_add(&parent, ".")) != 0 ||
      str_path(&marker, r->tmp.s, REPORT_MARKER) != 0) {
    cp_errf(err, errsz, "report: out of memory");
    goto fail;
  }
  if (!fs_exists(probe.s)) {
    cp_errf(err, errsz, "report: templates folder '%s' has no case.html (set CARTPEND_TEMPLATES)", td);
    goto fail;
  }
  if (fs_mkdirs(parent.s, err, errsz) != 0) goto fail;
  clean_leftovers(parent.s, report_base_name(r->out.s), r->out.s);
  if (ours(r->tmp.s)) remove_ours(r->tmp.s); /* an earlier process with our pid */
  if (mkdir(r->tmp.s, 0777) != 0) {
    cp_errf(err, errsz, "report: mkdir %s: %s", r->tmp.s, strerror(errno));
    goto fail;
  }
  /* first thing in the folder: clean_leftovers removes only folders that hold it */
  if (write_marker(marker.s, err, errsz) != 0) {
    remove_ours(r->tmp.s);
    goto fail;
  }
  sig_remove_on_exit(r->tmp.s); /* SIGINT/SIGTERM: no staging folder left behind */
  str_free(&parent);
  str_free(&probe);
  str_free(&marker);
  return r;
fail:
  str_free(&parent);
  str_free(&probe);
  str_free(&marker);
  report_free(r);
  return NULL;
}

const char *report_staging_dir(const cp_report *r) { return r->tmp.s; }

void *report_alloc(cp_report *r, size_t n) {
  arena_str *s = calloc(1, sizeof *s + (n ? n : 1));
  if (!s) return NULL;
  pthread_mutex_lock(&r->mu);
  s->next = r->strings;
  r->strings = s;
  pthread_mutex_unlock(&r->mu);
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
  pthread_mutex_lock(&r->mu);
  s->next = r->strings;
  r->strings = s;
  pthread_mutex_unlock(&r->mu);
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
  cp_str marker = {0};
  int ours = str_path(&marker, path, REPORT_MARKER) == 0 && fs_exists(marker.s);
  str_free(&marker);
  if (ours) return 1;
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
  if (replaceable(out, err, errsz) < 0 || fs_mkdirs(out, err, errsz) != 0) return -1;
  cp_str marker = {0};
  int rc = -1;
  if (str_path(&marker, out, REPORT_MARKER) != 0)
    cp_errf(err, errsz, "report: out of memory");
  else /* several shards may do this at once: the first creates it, the rest find it */
    rc = write_marker(marker.s, err, errsz);
  str_free(&marker);
  return rc;
}

static int commit_swap(cp_report *r, char *err, size_t errsz);

/* The swap is one critical section against SIGINT/SIGTERM (sig.h). */
int report_commit(cp_report *r, char *err, size_t errsz) {
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out.s);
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
  int have = replaceable(r->out.s, err, errsz);
  if (have < 0) return -1;
  if (have == 0) {
    if (rename(r->tmp.s, r->out.s) != 0) {
      snprintf(err, errsz, "report: rename %s -> %s: %s", r->tmp.s, r->out.s, strerror(errno));
      return -1;
    }
    r->finished = 1;
    return 0;
  }
  /* one atomic exchange: OUT is the old or the new report at every instant */
  if (renameat2(AT_FDCWD, r->tmp.s, AT_FDCWD, r->out.s, RENAME_EXCHANGE) == 0) {
    r->finished = 1;
    remove_ours(r->tmp.s); /* now the previous report */
    return 0;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) {
    snprintf(err, errsz, "report: renameat2 %s <-> %s: %s", r->tmp.s, r->out.s, strerror(errno));
    return -1;
  }
  /* file system without exchange: two renames; report_begin restores OUT.old
   * if a crash falls between them */
  cp_str old = {0};
  int rc = -1;
  if (str_addf(&old, "%s.old.%ld", r->out.s, (long)getpid()) != 0) {
    cp_errf(err, errsz, "report: out of memory");
    return -1;
  }
  remove_ours(old.s);
  if (rename(r->out.s, old.s) != 0) {
    cp_errf(err, errsz, "report: rename %s -> %s: %s", r->out.s, old.s, strerror(errno));
  } else if (rename(r->tmp.s, r->out.s) != 0) {
    cp_errf(err, errsz, "report: rename %s -> %s: %s", r->tmp.s, r->out.s, strerror(errno));
    if (rename(old.s, r->out.s) != 0)
      log_error("report", "rename %s -> %s: %s (the previous report is in %s)", old.s, r->out.s, strerror(errno),
                old.s);
  } else {
    r->finished = 1;
    remove_ours(old.s);
    rc = 0;
  }
  str_free(&old);
  return rc;
}

void report_abort(cp_report *r) {
  if (!r || r->finished) return;
  log_warn("report", "nothing committed: %s is unchanged", r->out.s);
  remove_ours(r->tmp.s);
  r->finished = 1;
  sig_remove_on_exit(NULL);
}

void report_destroy(cp_report *r) {
  if (!r) return;
  report_abort(r);
  for (size_t i = 0; i < r->nentry; i++) report_entry_free(&r->entries[i]);
  free(r->entries);
  while (r->strings) {
    arena_str *next = r->strings->next;
    free(r->strings);
    r->strings = next;
  }
  report_free(r);
}

