/* cache.c: entry manifests (key, files with sizes and SHA-256), lookup, reuse by hard links. */
#define _GNU_SOURCE /* dladdr: the module this code runs from (program_id_once) */
#include "cache.h"

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <inttypes.h>
#include <nettle/sha2.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <search.h>
#include <string.h>
#include <sys/stat.h>

#include "buf.h"
#include "fs.h"
#include "log.h"
#include "version.h"

static char program_id[CACHE_HEX];

/* Add a file's bytes to h; 0, or -1 when it cannot be read. */
static int hash_file(struct sha256_ctx *h, const char *path) {
  char *bin = NULL, err[256];
  size_t n = 0;
  if (fs_read_all(path, &bin, &n, err, sizeof err) != 0) return -1;
  sha256_update(h, n, (const uint8_t *)bin);
  free(bin);
  return 0;
}

/* The program is the executable and, where the code runs from a module
 * (the engine, cartpend-engine.so, dlopen'd by the front end: engine.h),
 * that module too: a rebuild that changes either changes the id. */
static void program_id_once(void) {
  struct sha256_ctx h;
  sha256_init(&h);
  int ok = hash_file(&h, "/proc/self/exe") == 0;
  Dl_info info;
  char *exe = realpath("/proc/self/exe", NULL), *mod = NULL;
  if (ok && dladdr(program_id, &info) != 0 && info.dli_fname && info.dli_fname[0])
    mod = realpath(info.dli_fname, NULL);
  if (ok && mod && (!exe || strcmp(mod, exe) != 0)) ok = hash_file(&h, mod) == 0;
  free(exe);
  free(mod);
  if (!ok) {
    snprintf(program_id, sizeof program_id, "%s-%s", CP_VERSION, CP_GIT_COMMIT);
    return;
  }
  uint8_t d[SHA256_DIGEST_SIZE];
  sha256_digest(&h, sizeof d, d);
  for (size_t i = 0; i < sizeof d; i++) snprintf(program_id + 2 * i, 3, "%02x", d[i]);
}

const char *cache_program_id(void) {
  /* once, whichever thread asks first: the group stages run on the pool's workers */
  static pthread_once_t once = PTHREAD_ONCE_INIT;
  pthread_once(&once, program_id_once);
  return program_id;
}

void cache_key(const char *inputs, char out[CACHE_HEX]) {
  cp_str s = {0};
  if (str_addf(&s, "%s|%s|%s", CP_VERSION, cache_program_id(), inputs) != 0) {
    out[0] = '\0'; /* out of memory: a key that matches nothing */
    return;
  }
  fs_sha256_hex(s.s, s.len, out);
  str_free(&s);
}

void cache_entry_init(cache_entry *e, const char *key) {
  memset(e, 0, sizeof *e);
  snprintf(e->key, sizeof e->key, "%s", key);
}

/* Inodes already seen, in a tsearch tree (the report hard-links data files
 * into its page folders, and a study has thousands: a linear scan per file
 * would be quadratic in the number of files). */
typedef struct {
  uint64_t dev, ino;
  size_t idx; /* the first file with this inode */
} inode_key;

static int inode_cmp(const void *a, const void *b) {
  const inode_key *x = a, *y = b;
  if (x->dev != y->dev) return x->dev < y->dev ? -1 : 1;
  return x->ino < y->ino ? -1 : x->ino > y->ino;
}

/* The index of the first file seen with (dev, ino), or idx after adding it
 * as that file; SIZE_MAX when out of memory. */
static size_t inode_seen(void **root, uint64_t dev, uint64_t ino, size_t idx) {
  inode_key *k = malloc(sizeof *k);
  if (!k) return SIZE_MAX;
  *k = (inode_key){dev, ino, idx};
  inode_key **got = tsearch(k, root, inode_cmp);
  if (!got) {
    free(k);
    return SIZE_MAX;
  }
  if (*got != k) free(k);
  return (*got)->idx;
}

static void inodes_free(void **root) {
  while (*root) {
    inode_key *k = *(inode_key **)*root;
    tdelete(k, root, inode_cmp);
    free(k);
  }
}

static int64_t mtime_ns(const struct stat *st) {
  return (int64_t)st->st_mtim.tv_sec * 1000000000 + (int64_t)st->st_mtim.tv_nsec;
}

void cache_entry_free(cache_entry *e) {
  inodes_free(&e->inodes);
  for (size_t i = 0; i < e->nfile; i++) free(e->files[i].path);
  free(e->files);
  memset(e, 0, sizeof *e);
}

static int sha256_file(const char *path, uint64_t *size, char out[CACHE_HEX], char *err, size_t errsz) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    cp_errf(err, errsz, "cache: %s: %s", path, strerror(errno));
    return -1;
  }
  struct sha256_ctx ctx;
  sha256_init(&ctx);
  unsigned char buf[65536], dig[SHA256_DIGEST_SIZE];
  size_t got;
  *size = 0;
  while ((got = fread(buf, 1, sizeof buf, fp)) > 0) {
    sha256_update(&ctx, got, buf);
    *size += got;
  }
  int bad = ferror(fp);
  fclose(fp);
  if (bad) {
    cp_errf(err, errsz, "cache: %s: read failed", path);
    return -1;
  }
  sha256_digest(&ctx, sizeof dig, dig);
  for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(out + 2 * i, 3, "%02x", dig[i]);
  return 0;
}

int cache_add_file(cache_entry *e, const char *root, const char *rel, char *err, size_t errsz) {
  cp_str p = {0};
  int rc = -1;
  if (buf_grow((void **)&e->files, &e->cap, e->nfile + 1, sizeof *e->files) != 0 || str_path(&p, root, rel) != 0) {
    cp_errf(err, errsz, "cache: out of memory");
    goto done;
  }
  cache_file *f = &e->files[e->nfile];
  memset(f, 0, sizeof *f);
  struct stat st;
  if (stat(p.s, &st) != 0) {
    cp_errf(err, errsz, "cache: %s: %s", p.s, strerror(errno));
    goto done;
  }
  f->dev = (uint64_t)st.st_dev;
  f->ino = (uint64_t)st.st_ino;
  f->mtime_ns = mtime_ns(&st);
  size_t k = inode_seen(&e->inodes, f->dev, f->ino, e->nfile);
  if (k == SIZE_MAX) {
    cp_errf(err, errsz, "cache: out of memory");
    goto done;
  }
  if (k < e->nfile) {
    f->size = e->files[k].size;
    memcpy(f->sha256, e->files[k].sha256, sizeof f->sha256);
  } else if (sha256_file(p.s, &f->size, f->sha256, err, errsz) != 0) {
    goto done;
  }
  if (!(f->path = strdup(rel))) {
    cp_errf(err, errsz, "cache: out of memory");
    goto done;
  }
  e->nfile++;
  rc = 0;
done:
  str_free(&p);
  return rc;
}

int cache_add_tree(cache_entry *e, const char *root, const char *rel, char *err, size_t errsz) {
  cp_str p = {0};
  if (str_path(&p, root, rel) != 0) {
    cp_errf(err, errsz, "cache: out of memory");
    return -1;
  }
  DIR *d = opendir(p.s);
  str_free(&p);
  if (!d) return cache_add_file(e, root, rel, err, errsz);
  int rc = 0;
  struct dirent *de;
  while (rc == 0 && (de = readdir(d)) != NULL) {
    if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
    cp_str sub = {0};
    if (str_path(&sub, rel, de->d_name) != 0) {
      cp_errf(err, errsz, "cache: out of memory");
      rc = -1;
    } else {
      rc = cache_add_tree(e, root, sub.s, err, errsz);
    }
    str_free(&sub);
  }
  closedir(d);
  return rc;
}

int cache_add_dir(cache_entry *e, const char *root, char *err, size_t errsz) {
  DIR *d = opendir(root);
  if (!d) {
    cp_errf(err, errsz, "cache: %s: %s", root, strerror(errno));
    return -1;
  }
  int rc = 0;
  struct dirent *de;
  while (rc == 0 && (de = readdir(d)) != NULL)
    if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0) rc = cache_add_tree(e, root, de->d_name, err, errsz);
  closedir(d);
  return rc;
}

/* Manifest: "key <hex>" then one "file <size> <mtime_ns> <sha256> <path>" per
 * line (the path last: it may hold spaces, never a newline). */
static int by_path(const void *a, const void *b) {
  return strcmp((*(const cache_file *const *)a)->path, (*(const cache_file *const *)b)->path);
}

int cache_store(const cache_entry *e, const char *root, const char *manifest, char *err, size_t errsz) {
  cp_str t = {0}, p = {0};
  /* sorted by path: the same files give the same bytes, whatever readdir's order */
  const cache_file **ord = calloc(e->nfile + 1, sizeof *ord);
  int rc = ord ? str_addf(&t, "key %s\n", e->key) : -1;
  for (size_t i = 0; ord && i < e->nfile; i++) ord[i] = &e->files[i];
  if (ord) qsort(ord, e->nfile, sizeof *ord, by_path);
  for (size_t i = 0; i < e->nfile && rc == 0; i++) {
    if (!strcmp(ord[i]->path, manifest)) continue;
    rc = str_addf(&t, "file %" PRIu64 " %" PRId64 " %s %s\n", ord[i]->size, ord[i]->mtime_ns, ord[i]->sha256,
                  ord[i]->path);
  }
  free(ord);
  if (rc == 0) rc = str_path(&p, root, manifest);
  if (rc != 0)
    cp_errf(err, errsz, "cache: out of memory");
  else
    rc = fs_write_atomic(p.s, t.s, t.len, err, errsz);
  str_free(&t);
  str_free(&p);
  return rc;
}

int cache_lookup(const char *root, const char *manifest, const char *key, cache_entry *e) {
  cp_str p = {0};
  char *text = NULL, err[256];
  size_t len = 0;
  memset(e, 0, sizeof *e);
  int ok = str_path(&p, root, manifest) == 0 && fs_read_all(p.s, &text, &len, err, sizeof err) == 0;
  struct stat mst;
  int64_t stored = ok && stat(p.s, &mst) == 0 ? mtime_ns(&mst) : 0;
  str_free(&p);
  if (!ok) return 0;
  char *save = NULL;
  char *line = strtok_r(text, "\n", &save);
  ok = line && !strncmp(line, "key ", 4) && !strcmp(line + 4, key) && key[0];
  if (ok) {
    cache_entry_init(e, key);
    e->stored_ns = stored;
  }
  while (ok && (line = strtok_r(NULL, "\n", &save)) != NULL) {
    cache_file f = {0};
    int at = 0;
    ok = sscanf(line, "file %" SCNu64 " %" SCNd64 " %64s %n", &f.size, &f.mtime_ns, f.sha256, &at) == 3 && at > 0 &&
         line[at] &&
         strstr(line + at, "..") == NULL && line[at] != '/';
    if (ok && buf_grow((void **)&e->files, &e->cap, e->nfile + 1, sizeof *e->files) == 0 &&
        (f.path = strdup(line + at)) != NULL)
      e->files[e->nfile++] = f;
    else
      ok = 0;
  }
  free(text);
  if (!ok) cache_entry_free(e);
  return ok;
}

int cache_verify(const cache_entry *e, const char *root, char *err, size_t errsz) {
  void *seen = NULL; /* hard links of one file (data and page folder) are read once */
  int rc = 0;
  for (size_t i = 0; i < e->nfile && rc == 0; i++) {
    const cache_file *f = &e->files[i];
    cp_str p = {0};
    struct stat st;
    char sha[CACHE_HEX];
    uint64_t size = 0;
    size_t k = 0;
    if (str_path(&p, root, f->path) != 0) {
      cp_errf(err, errsz, "cache: out of memory");
      rc = -1;
    } else if (lstat(p.s, &st) != 0 || !S_ISREG(st.st_mode)) {
      cp_errf(err, errsz, "cache: %s is missing", f->path);
      rc = -1;
    } else if ((uint64_t)st.st_size != f->size) {
      cp_errf(err, errsz, "cache: %s has %" PRIu64 " bytes, %" PRIu64 " when it was stored", f->path,
              (uint64_t)st.st_size, f->size);
      rc = -1;
    } else if (f->mtime_ns != 0 && mtime_ns(&st) == f->mtime_ns && f->mtime_ns < e->stored_ns) {
      /* untouched since it was stored (quick check, see cache.h) */
    } else if ((k = inode_seen(&seen, (uint64_t)st.st_dev, (uint64_t)st.st_ino, i)) == SIZE_MAX) {
      cp_errf(err, errsz, "cache: out of memory");
      rc = -1;
    } else if (k < i && strcmp(e->files[k].sha256, f->sha256) == 0) {
      /* a link of a file verified above */
    } else if (sha256_file(p.s, &size, sha, err, errsz) != 0) {
      rc = -1;
    } else if (size != f->size || strcmp(sha, f->sha256) != 0) {
      cp_errf(err, errsz, "cache: %s differs from the checksum recorded when it was stored", f->path);
      rc = -1;
    }
    str_free(&p);
  }
  inodes_free(&seen);
  return rc;
}

int cache_link(const cache_entry *e, const char *old_root, const char *new_root, char *err, size_t errsz) {
  /* everything checked before anything is linked: a bad entry leaves nothing staged */
  int rc = cache_verify(e, old_root, err, errsz);
  for (size_t i = 0; i < e->nfile && rc == 0; i++) {
    cp_str src = {0}, dst = {0};
    struct stat st;
    if (str_path(&src, old_root, e->files[i].path) != 0 || str_path(&dst, new_root, e->files[i].path) != 0) {
      cp_errf(err, errsz, "cache: out of memory");
      rc = -1;
    } else if (stat(src.s, &st) != 0 || (uint64_t)st.st_size != e->files[i].size) {
      cp_errf(err, errsz, "cache: %s is missing or changed since it was stored", src.s);
      rc = -1;
    } else {
      char *slash = strrchr(dst.s, '/');
      *slash = '\0';
      rc = fs_mkdirs(dst.s, err, errsz);
      *slash = '/';
      if (rc == 0) rc = fs_link_file(src.s, dst.s, err, errsz);
    }
    str_free(&src);
    str_free(&dst);
  }
  return rc;
}
