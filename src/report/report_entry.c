/* report_entry.c: the index's entries: recorded per page, saved beside a
 * page for the result cache and loaded back when the page is reused. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "log.h"
#include "report_int.h"

static char *xstrdup(const char *s) { return strdup(s ? s : ""); }

void report_entry_free(report_entry *e) {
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

static int entry_add_locked(cp_report *r, const char *name, const char *title, report_status st, const char *message,
                            int nwarn, const char *thumb, int linked, int reused, const report_kv *keys, int nkey,
                            char *err, size_t errsz) {
  for (size_t i = 0; i < r->nentry; i++)
    if (strcmp(r->entries[i].name, name) == 0) {
      snprintf(err, errsz, "report: page '%s' written twice", name);
      return -1;
    }
  if (buf_grow((void **)&r->entries, &r->capentry, r->nentry + 1, sizeof *r->entries) != 0) goto nomem;
  report_entry *e = &r->entries[r->nentry];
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
      report_entry_free(e);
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
    report_entry_free(e);
    goto nomem;
  }
  r->nentry++;
  return 0;
nomem:
  snprintf(err, errsz, "report: out of memory");
  return -1;
}

int report_entry_add(cp_report *r, const char *name, const char *title, report_status st, const char *message,
                     int nwarn, const char *thumb, int linked, int reused, const report_kv *keys, int nkey, char *err,
                     size_t errsz) {
  pthread_mutex_lock(&r->mu);
  int rc = entry_add_locked(r, name, title, st, message, nwarn, thumb, linked, reused, keys, nkey, err, errsz);
  pthread_mutex_unlock(&r->mu);
  return rc;
}

int report_has_entry(cp_report *r, const char *name) {
  pthread_mutex_lock(&r->mu);
  int found = 0;
  for (size_t i = 0; i < r->nentry && !found; i++) found = strcmp(r->entries[i].name, name) == 0;
  pthread_mutex_unlock(&r->mu);
  return found;
}

/* The position of name in names[0..n-1], n when absent (such entries go last). */
static size_t rank_of(const char *name, const char *const *names, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (names[i] && strcmp(names[i], name) == 0) return i;
  return n;
}

void report_order(cp_report *r, const char *const *names, int n) {
  pthread_mutex_lock(&r->mu);
  /* insertion sort: stable, and the entries are few (one per page) */
  for (size_t i = 1; i < r->nentry; i++) {
    report_entry e = r->entries[i];
    size_t k = rank_of(e.name, names, (size_t)n), j = i;
    for (; j > 0 && rank_of(r->entries[j - 1].name, names, (size_t)n) > k; j--) r->entries[j] = r->entries[j - 1];
    r->entries[j] = e;
  }
  pthread_mutex_unlock(&r->mu);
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

/* An entry's lines (r->mu held: another thread may add an entry meanwhile). */
static int save_entry_locked(const cp_report *r, const char *name, const char *path, char *err, size_t errsz) {
  const report_entry *e = NULL;
  for (size_t i = 0; i < r->nentry; i++)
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

int report_save_entry(cp_report *r, const char *name, const char *path, char *err, size_t errsz) {
  pthread_mutex_lock(&r->mu);
  int rc = save_entry_locked(r, name, path, err, errsz);
  pthread_mutex_unlock(&r->mu);
  return rc;
}

int report_load_entry(cp_report *r, const char *path, char *err, size_t errsz) {
  char *text = NULL;
  size_t len = 0;
  if (fs_read_all(path, &text, &len, err, errsz) != 0) return -1;
  char *name = NULL, *title = NULL, *message = NULL, *thumb = NULL;
  int status = -1, nwarn = 0, linked = 0, nkey = 0;
  report_kv *keys = NULL;
  size_t capk = 0;
  int nomem = 0;
  char *save = NULL; /* strtok_r: entries are loaded by several threads at once */
  for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    char *tab = strchr(line, '\t');
    if (!tab) continue;
    *tab = '\0';
    char *val = tab + 1;
    if (!strcmp(line, "key")) {
      if (buf_grow((void **)&keys, &capk, (size_t)nkey + 1, sizeof *keys) != 0) {
        nomem = 1;
        break;
      }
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
  if (nomem) {
    cp_errf(err, errsz, "report: out of memory");
    rc = -1;
  } else if (!name || !title || !message || status < REPORT_OK || status > REPORT_FAILED) {
    snprintf(err, errsz, "%s: not a saved report entry", path);
    rc = -1;
  } else {
    rc = report_entry_add(r, name, title, (report_status)status, message, nwarn, thumb, linked, 1, keys, nkey, err, errsz);
  }
  free(keys);
  free(text);
  return rc;
}

int report_add_failed(cp_report *r, const char *name, const char *title, const char *message,
                      char *err, size_t errsz) {
  if (r->finished) {
    snprintf(err, errsz, "report: %s: already committed or aborted", r->out.s);
    return -1;
  }
  return report_entry_add(r, name ? name : "unnamed", title, REPORT_FAILED,
                   message ? message : "failed (no message)", 0, NULL, 0, 0, NULL, 0, err, errsz);
}

