/* test_cache.c: the result cache's entries: a stored entry is found under its
 * key and nowhere else, recreated elsewhere by hard links with the recorded
 * sizes and SHA-256 (checked against nettle's, via fs_sha256_hex), a changed
 * or missing file makes reuse fail, hard-linked copies carry one checksum and
 * a manifest naming a path outside its root is refused. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cache.h"
#include "check.h"
#include "fs.h"

static void put(const char *root, const char *rel, const char *text) {
  char path[1200], err[256];
  snprintf(path, sizeof path, "%s/%s", root, rel);
  char *slash = strrchr(path, '/');
  *slash = '\0';
  CHECK(fs_mkdirs(path, err, sizeof err) == 0);
  *slash = '/';
  CHECK_MSG(fs_write_atomic(path, text, strlen(text), err, sizeof err) == 0, "%s", err);
}

static const cache_file *find(const cache_entry *e, const char *rel) {
  for (size_t i = 0; i < e->nfile; i++)
    if (!strcmp(e->files[i].path, rel)) return &e->files[i];
  return NULL;
}

int main(void) {
  char root[600], a[700], b[700], c[700], err[1024], path[1200];
  snprintf(root, sizeof root, "%s/test_cache.%ld", CP_BINARY_DIR, (long)getpid());
  snprintf(a, sizeof a, "%s/old", root);
  snprintf(b, sizeof b, "%s/new", root);
  snprintf(c, sizeof c, "%s/third", root);
  fs_remove_tree(root);
  put(a, "g.html", "<p>page</p>");
  put(a, "g/fig.csv", "x,y\n1,2\n");
  put(a, "g/.entry", "name\tg\n");
  put(a, "data/case 1/trajectory.csv", "tau\n0\n");
  /* a hard link, as the report makes from data/ into its page folders */
  snprintf(path, sizeof path, "%s/g/trajectory.csv", a);
  char src[1200];
  snprintf(src, sizeof src, "%s/data/case 1/trajectory.csv", a);
  CHECK(link(src, path) == 0);

  /* keys: the same inputs the same key, other inputs another */
  char k1[CACHE_HEX], k2[CACHE_HEX], k3[CACHE_HEX];
  cache_key("sha|png|300", k1);
  cache_key("sha|png|300", k2);
  cache_key("sha|png|600", k3);
  CHECK(strlen(k1) == 64 && !strcmp(k1, k2) && strcmp(k1, k3) != 0);
  CHECK(strlen(cache_program_id()) > 0);

  cache_entry e;
  cache_entry_init(&e, k1);
  CHECK_MSG(cache_add_file(&e, a, "g.html", err, sizeof err) == 0, "%s", err);
  CHECK_MSG(cache_add_tree(&e, a, "g", err, sizeof err) == 0, "%s", err);
  CHECK_MSG(cache_add_tree(&e, a, "data/case 1", err, sizeof err) == 0, "%s", err);
  CHECK(e.nfile == 5);
  const cache_file *f = find(&e, "g/fig.csv");
  char want[65];
  fs_sha256_hex("x,y\n1,2\n", 8, want);
  CHECK(f && f->size == 8 && !strcmp(f->sha256, want));
  CHECK(find(&e, "g/.entry") != NULL); /* hidden files belong to the entry too */
  const cache_file *l1 = find(&e, "g/trajectory.csv"), *l2 = find(&e, "data/case 1/trajectory.csv");
  fs_sha256_hex("tau\n0\n", 6, want);
  CHECK(l1 && l2 && !strcmp(l1->sha256, want) && !strcmp(l2->sha256, want) && l1->size == 6);
  CHECK_MSG(cache_store(&e, a, "g/.cache", err, sizeof err) == 0, "%s", err);
  cache_entry_free(&e);

  /* found under its key only */
  cache_entry got;
  CHECK(cache_lookup(a, "g/.cache", k3, &got) == 0 && got.nfile == 0);
  CHECK(cache_lookup(a, "missing/.cache", k1, &got) == 0);
  CHECK(cache_lookup(a, "g/.cache", k1, &got) == 1);
  CHECK(got.nfile == 5 && find(&got, "data/case 1/trajectory.csv") != NULL);
  f = find(&got, "g/fig.csv");
  fs_sha256_hex("x,y\n1,2\n", 8, want);
  CHECK(f && f->size == 8 && !strcmp(f->sha256, want));

  /* reuse: every file recreated, as hard links to the old ones */
  CHECK_MSG(cache_link(&got, a, b, err, sizeof err) == 0, "%s", err);
  struct stat so, sn;
  snprintf(src, sizeof src, "%s/g/fig.csv", a);
  snprintf(path, sizeof path, "%s/g/fig.csv", b);
  CHECK(stat(src, &so) == 0 && stat(path, &sn) == 0 && so.st_ino == sn.st_ino);
  snprintf(path, sizeof path, "%s/data/case 1/trajectory.csv", b);
  CHECK(fs_exists(path));

  /* a file changed since (another size) or gone: no reuse */
  put(a, "g/fig.csv", "x,y\n1,2\n3,4\n");
  CHECK(cache_link(&got, a, c, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "fig.csv");
  put(a, "g/fig.csv", "x,y\n1,2\n");
  CHECK_MSG(cache_link(&got, a, c, err, sizeof err) == 0, "%s", err); /* the same bytes again: reused */

  /* the same size, other bytes: caught by the checksum, since the edit moved
   * the file's time; with the recorded time put back (an edit that hides
   * itself) it is trusted only while that time is older than the manifest */
  put(a, "g/fig.csv", "x,y\n9,9\n");
  CHECK(cache_link(&got, a, c, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "differs");
  const cache_file *fc = find(&got, "g/fig.csv");
  snprintf(path, sizeof path, "%s/g/fig.csv", a);
  struct timespec ts[2] = {{0, UTIME_OMIT}, {(time_t)(fc->mtime_ns / 1000000000), (long)(fc->mtime_ns % 1000000000)}};
  CHECK(utimensat(AT_FDCWD, path, ts, 0) == 0);
  got.stored_ns = fc->mtime_ns; /* racy: the manifest written in the file's own tick */
  CHECK(cache_link(&got, a, c, err, sizeof err) != 0);
  got.stored_ns = fc->mtime_ns + 1;
  CHECK(cache_link(&got, a, c, err, sizeof err) == 0); /* quick check: not read */
  put(a, "g/fig.csv", "x,y\n1,2\n");
  snprintf(path, sizeof path, "%s/g.html", a);
  CHECK(unlink(path) == 0);
  CHECK(cache_link(&got, a, c, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "g.html");
  cache_entry_free(&got);

  /* a manifest pointing outside its root is not an entry */
  char bad[300];
  snprintf(bad, sizeof bad, "key %s\nfile 3 1 %064d ../../etc/passwd\n", k1, 0);
  put(a, "h/.cache", bad);
  CHECK(cache_lookup(a, "h/.cache", k1, &got) == 0 && got.nfile == 0);
  snprintf(bad, sizeof bad, "key %s\nfile 3 1 %064d /etc/passwd\n", k1, 0);
  put(a, "h/.cache", bad);
  CHECK(cache_lookup(a, "h/.cache", k1, &got) == 0);
  put(a, "h/.cache", "garbage\n");
  CHECK(cache_lookup(a, "h/.cache", k1, &got) == 0);

  if (check_failures_ == 0) fs_remove_tree(root);
  CHECK_DONE();
}
