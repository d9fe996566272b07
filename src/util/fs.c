/* fs.c: atomic file output and small path helpers. */
#include "fs.h"

#include <errno.h>
#include <ftw.h>
#include <nettle/sha2.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static atomic_uint tmp_counter;

int fs_join(char *out, size_t outsz, const char *a, const char *b) {
  int n;
  if (a[0] == '\0')
    n = snprintf(out, outsz, "%s", b);
  else if (a[strlen(a) - 1] == '/')
    n = snprintf(out, outsz, "%s%s", a, b);
  else
    n = snprintf(out, outsz, "%s/%s", a, b);
  return (n < 0 || (size_t)n >= outsz) ? -1 : 0;
}

int fs_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

int ofile_open(cp_ofile *o, const char *path, char *err, size_t errsz) {
  memset(o, 0, sizeof *o);
  if (strlen(path) >= sizeof o->path) {
    snprintf(err, errsz, "%s: path too long", path);
    return -1;
  }
  strcpy(o->path, path);
  /* the temporary lives in the target's directory so rename() is atomic */
  const char *slash = strrchr(path, '/');
  int dirlen = slash ? (int)(slash - path + 1) : 0;
  const char *base = slash ? slash + 1 : path;
  unsigned n = atomic_fetch_add(&tmp_counter, 1u);
  snprintf(o->tmp, sizeof o->tmp, "%.*s.%s.tmp.%ld.%u", dirlen, path, base, (long)getpid(), n);
  o->fp = fopen(o->tmp, "wb");
  if (!o->fp) {
    snprintf(err, errsz, "%s: cannot create: %s", o->tmp, strerror(errno));
    return -1;
  }
  return 0;
}

void ofile_abort(cp_ofile *o) {
  if (o->fp) {
    fclose(o->fp);
    o->fp = NULL;
  }
  if (o->tmp[0]) unlink(o->tmp);
  o->tmp[0] = '\0';
}

int ofile_commit(cp_ofile *o, char *err, size_t errsz) {
  int bad = ferror(o->fp);
  if (fclose(o->fp) != 0) bad = 1;
  o->fp = NULL;
  if (bad) {
    snprintf(err, errsz, "%s: write failed: %s", o->path, strerror(errno));
    ofile_abort(o);
    return -1;
  }
  if (rename(o->tmp, o->path) != 0) {
    snprintf(err, errsz, "%s: rename failed: %s", o->path, strerror(errno));
    ofile_abort(o);
    return -1;
  }
  o->tmp[0] = '\0';
  return 0;
}

int fs_write_atomic(const char *path, const void *data, size_t n, char *err, size_t errsz) {
  cp_ofile o;
  if (ofile_open(&o, path, err, errsz) != 0) return -1;
  if (n && fwrite(data, 1, n, o.fp) != n) {
    snprintf(err, errsz, "%s: write failed: %s", path, strerror(errno));
    ofile_abort(&o);
    return -1;
  }
  return ofile_commit(&o, err, errsz);
}

int fs_read_all(const char *path, char **data, size_t *n, char *err, size_t errsz) {
  *data = NULL;
  *n = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap);
  if (!buf) goto nomem;
  for (;;) {
    if (len + 1 >= cap) {
      char *nb = realloc(buf, cap * 2);
      if (!nb) goto nomem;
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + len, 1, cap - len - 1, fp);
    len += got;
    if (got == 0) break;
  }
  if (ferror(fp)) {
    snprintf(err, errsz, "%s: read failed: %s", path, strerror(errno));
    free(buf);
    fclose(fp);
    return -1;
  }
  fclose(fp);
  buf[len] = '\0';
  *data = buf;
  *n = len;
  return 0;
nomem:
  free(buf);
  fclose(fp);
  snprintf(err, errsz, "%s: out of memory", path);
  return -1;
}

int fs_mkdirs(const char *path, char *err, size_t errsz) {
  char buf[1024];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
    snprintf(err, errsz, "%s: path too long", path);
    return -1;
  }
  for (char *p = buf + 1;; p++) {
    if (*p == '/' || *p == '\0') {
      char save = *p;
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errsz, "%s: cannot create directory: %s", buf, strerror(errno));
        return -1;
      }
      *p = save;
      if (save == '\0') break;
    }
  }
  return 0;
}

static int rm_one(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

int fs_remove_tree(const char *path) {
  if (!fs_exists(path)) return 0;
  return nftw(path, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

void fs_sha256_hex(const void *data, size_t n, char out[65]) {
  struct sha256_ctx ctx;
  uint8_t d[SHA256_DIGEST_SIZE];
  sha256_init(&ctx);
  sha256_update(&ctx, n, data);
  sha256_digest(&ctx, sizeof d, d);
  for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(out + 2 * i, 3, "%02x", d[i]);
}

int fs_link_file(const char *src, const char *dst, char *err, size_t errsz) {
  if (link(src, dst) == 0) return 0;
  if (errno == EEXIST) unlink(dst);
  if (link(src, dst) == 0) return 0;
  char *data = NULL;
  size_t n = 0;
  if (fs_read_all(src, &data, &n, err, errsz) != 0) return -1;
  int rc = fs_write_atomic(dst, data, n, err, errsz);
  free(data);
  return rc;
}

/* nftw has no user pointer: the tree copy keeps its state here, one at a time */
static struct {
  const char *src, *dst;
  size_t srclen;
  char *err;
  size_t errsz;
} lt;
static pthread_mutex_t lt_lock = PTHREAD_MUTEX_INITIALIZER;

static int link_one(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb;
  (void)ftw;
  char target[2048];
  if (snprintf(target, sizeof target, "%s%s", lt.dst, p + lt.srclen) >= (int)sizeof target) {
    snprintf(lt.err, lt.errsz, "%s: path too long", p);
    return -1;
  }
  if (flag == FTW_D) return fs_mkdirs(target, lt.err, lt.errsz);
  if (flag == FTW_F) return fs_link_file(p, target, lt.err, lt.errsz);
  return 0; /* symlinks and others are not part of our outputs */
}

int fs_link_tree(const char *src, const char *dst, char *err, size_t errsz) {
  pthread_mutex_lock(&lt_lock);
  lt.src = src;
  lt.dst = dst;
  lt.srclen = strlen(src);
  lt.err = err;
  lt.errsz = errsz;
  int rc = nftw(src, link_one, 16, FTW_PHYS) == 0 ? 0 : -1;
  pthread_mutex_unlock(&lt_lock);
  return rc;
}
