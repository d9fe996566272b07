/* outpath.c: case groups + OUT -> checked output places.
 *
 * Folders are compared as paths, not strings: case.c normalises 'output'
 * ('./a//b/' -> 'a/b', no '..', nothing hidden), and the sort below orders
 * '/' before every other byte, so a folder's sub-folders follow it directly
 * and one pass over neighbours finds both equal and nested folders. */
#include "outpath.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "log.h"

typedef struct {
  const char *path;     /* folder or page name */
  const cp_case *c;     /* who writes there */
  const cp_group *g;
} place;

/* strcmp with '/' ranked lowest: "a" < "a/b" < "a-b" */
static int path_cmp(const char *a, const char *b) {
  for (;; a++, b++) {
    unsigned char x = (unsigned char)*a, y = (unsigned char)*b;
    if (x != y || !x) {
      int rx = x == '/' ? 1 : x == 0 ? 0 : x + 1, ry = y == '/' ? 1 : y == 0 ? 0 : y + 1;
      return rx - ry;
    }
  }
}

static int place_cmp(const void *pa, const void *pb) {
  const place *a = pa, *b = pb;
  int r = path_cmp(a->path, b->path);
  if (r) return r;
  /* equal paths: file order, so the later one is reported */
  return a->g < b->g ? -1 : a->g > b->g ? 1 : (a->c < b->c ? -1 : a->c > b->c);
}

/* 1 if b lies inside folder a */
static int inside(const char *a, const char *b) {
  size_t n = strlen(a);
  return strncmp(a, b, n) == 0 && b[n] == '/';
}

static int report(char *err, size_t errsz, const place *b, const place *a, int nested, int more) {
  char extra[64] = "";
  if (more > 0) snprintf(extra, sizeof extra, " (and %d more)", more);
  if (nested)
    cp_errf(err, errsz, "%s:%lu:%lu: case '%s' writes to folder '%s', inside the folder '%s' of case '%s' (%s)%s",
            b->c->source, b->c->name_line, b->c->name_col, b->c->name, b->path, a->path, a->c->name, a->c->source, extra);
  else
    cp_errf(err, errsz, "%s:%lu:%lu: case '%s' writes to folder '%s', as does case '%s' (%s)%s", b->c->source,
            b->c->name_line, b->c->name_col, b->c->name, b->path, a->c->name, a->c->source, extra);
  return -1;
}

static int sweep_places(place *pl, size_t n, char *err, size_t errsz) {
  qsort(pl, n, sizeof *pl, place_cmp);
  int nbad = 0;
  size_t first = 0;
  for (size_t i = 1; i < n; i++) {
    int same = path_cmp(pl[i - 1].path, pl[i].path) == 0, nested = !same && inside(pl[i - 1].path, pl[i].path);
    if (!same && !nested) continue;
    if (nbad++ == 0) first = i;
  }
  if (nbad == 0) return 0;
  const place *a = &pl[first - 1], *b = &pl[first];
  return report(err, errsz, b, a, path_cmp(a->path, b->path) != 0, nbad - 1);
}

int outpath_check_groups(const cp_group *groups, int ngroups, char *err, size_t errsz) {
  size_t ncase = 0;
  for (int i = 0; i < ngroups; i++) ncase += (size_t)groups[i].ncase;
  place *pl = calloc(ncase + (size_t)ngroups + 1, sizeof *pl);
  if (!pl) {
    cp_errf(err, errsz, "out of memory checking %zu output folders", ncase);
    return -1;
  }
  int rc = 0;
  /* pages: OUT/<group>.html and OUT/<group>/ */
  size_t n = 0;
  for (int i = 0; i < ngroups; i++)
    if (groups[i].ncase > 0) pl[n++] = (place){groups[i].name, &groups[i].cases[0], &groups[i]};
  qsort(pl, n, sizeof *pl, place_cmp);
  for (size_t i = 1; i < n && rc == 0; i++)
    if (!strcmp(pl[i - 1].path, pl[i].path)) {
      cp_errf(err, errsz, "%s:%lu:%lu: case name '%s' is also used by %s (one page per name)", pl[i].c->source,
              pl[i].c->name_line, pl[i].c->name_col, pl[i].path, pl[i - 1].c->source);
      rc = -1;
    }
  /* case folders */
  if (rc == 0) {
    n = 0;
    for (int i = 0; i < ngroups; i++)
      for (int k = 0; k < groups[i].ncase; k++) pl[n++] = (place){groups[i].cases[k].outdir, &groups[i].cases[k], &groups[i]};
    rc = sweep_places(pl, n, err, errsz);
  }
  free(pl);
  return rc;
}

static int dir_state(const char *out, char *err, size_t errsz) {
  DIR *d = opendir(out);
  if (!d) {
    cp_errf(err, errsz, "output folder %s: %s", out, strerror(errno));
    return -1;
  }
  int empty = 1, marked = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    empty = 0;
    if (!strcmp(e->d_name, CP_REPORT_MARKER)) marked = 1;
  }
  closedir(d);
  if (empty || marked) return 0;
  cp_errf(err, errsz, "output folder %s is a non-empty folder that is not a cartpend report; refusing to replace it "
          "(choose another -o)", out);
  return -1;
}

int outpath_check_out(const char *out, int whole_report, char *err, size_t errsz) {
  struct stat st;
  if (!out || !out[0]) {
    cp_errf(err, errsz, "empty output folder name");
    return -1;
  }
  /* a report replaces OUT itself (a symlink too); other commands write into it */
  int r = whole_report ? lstat(out, &st) : stat(out, &st);
  if (r != 0) {
    if (errno == ENOENT) return 0;
    cp_errf(err, errsz, "output folder %s: %s", out, strerror(errno));
    return -1;
  }
  if (!S_ISDIR(st.st_mode)) {
    cp_errf(err, errsz, "output folder %s exists and is not a folder", out);
    return -1;
  }
  return whole_report ? dir_state(out, err, errsz) : 0;
}
