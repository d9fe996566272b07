/* fs.c: atomic file output, confinement below OUT, and small path helpers. */
#include "fs.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <nettle/sha2.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "buf.h"
#include "log.h"

static atomic_uint tmp_counter;

/* The writer gate: ofile registration, renames into place and folder
 * creation take it, so the signal thread, once it holds it, sees a fixed set
 * of temporaries and no new file appears. */
static pthread_mutex_t gate = PTHREAD_MUTEX_INITIALIZER;
static cp_ofile *open_files; /* list of open temporaries (under gate) */

static char *confine_root;   /* no trailing '/'; NULL: not confined */
static size_t confine_len;

static atomic_int out_failed;
static pthread_mutex_t fail_lock = PTHREAD_MUTEX_INITIALIZER;
static char *fail_msg;       /* the first failure (under fail_lock) */

/* ------------------------------------------------------------ failures */

void fs_note_output_failure(const char *msg) {
  pthread_mutex_lock(&fail_lock);
  if (!atomic_exchange(&out_failed, 1)) fail_msg = strdup(msg ? msg : "write failed");
  pthread_mutex_unlock(&fail_lock);
}

int fs_output_failed(char *msg, size_t msgsz) {
  if (!atomic_load(&out_failed)) return 0;
  if (msg && msgsz) {
    pthread_mutex_lock(&fail_lock);
    snprintf(msg, msgsz, "%s", fail_msg ? fail_msg : "write failed");
    pthread_mutex_unlock(&fail_lock);
  }
  return 1;
}

/* "<path>: <what>: <strerror(e)>" into err, remembered as an output failure */
static void out_fail(char *err, size_t errsz, const char *path, const char *what, int e) {
  cp_str m = {0};
  str_addf(&m, "%s: %s: %s", path, what, strerror(e));
  fs_note_output_failure(str_cstr(&m));
  cp_errf(err, errsz, "%s", str_cstr(&m));
  str_free(&m);
}

/* ------------------------------------------------------------ small helpers */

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

int fs_confine(const char *root) {
  free(confine_root);
  confine_root = NULL;
  confine_len = 0;
  if (!root) return 0;
  size_t n = strlen(root);
  while (n > 1 && root[n - 1] == '/') n--;
  confine_root = strndup(root, n);
  if (!confine_root) return -1;
  confine_len = n;
  return 0;
}

/* The part of path below the confinement root ("" for the root itself), or
 * NULL when path is not below it. */
static const char *below_root(const char *path) {
  if (!confine_root || strncmp(path, confine_root, confine_len) != 0) return NULL;
  const char *rest = path + confine_len;
  if (*rest == '\0') return rest;
  if (*rest != '/' && confine_root[confine_len - 1] != '/') return NULL;
  while (*rest == '/') rest++;
  return rest;
}

/* Open folder dir for *at() calls.  Below the root every component is
 * opened with O_NOFOLLOW (and created when create is set).  -1 + err. */
static int open_dir(const char *dir, int create, char *err, size_t errsz) {
  const char *rel = below_root(dir);
  if (!rel) {
    int fd = open(dir[0] ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) out_fail(err, errsz, dir[0] ? dir : ".", "cannot open folder", errno);
    return fd;
  }
  int fd = open(confine_root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    out_fail(err, errsz, confine_root, "cannot open folder", errno);
    return -1;
  }
  char *copy = strdup(rel), *save = NULL;
  if (!copy) {
    close(fd);
    cp_errf(err, errsz, "%s: out of memory", dir);
    return -1;
  }
  for (char *c = strtok_r(copy, "/", &save); c; c = strtok_r(NULL, "/", &save)) {
    if (!strcmp(c, ".")) continue;
    if (!strcmp(c, "..")) {
      cp_errf(err, errsz, "%s: '..' leads out of the output folder %s", dir, confine_root);
      fs_note_output_failure(err);
      goto fail;
    }
    if (create && mkdirat(fd, c, 0777) != 0 && errno != EEXIST) {
      out_fail(err, errsz, dir, "cannot create directory", errno);
      goto fail;
    }
    int next = openat(fd, c, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (next < 0) {
      struct stat st;
      if (fstatat(fd, c, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode)) {
        cp_errf(err, errsz,
                "%s: '%s' is a symbolic link inside the output folder %s; cartpend does not write "
                "through links there (remove it)",
                dir, c, confine_root);
        fs_note_output_failure(err);
      } else {
        out_fail(err, errsz, dir, "cannot open folder", errno);
      }
      goto fail;
    }
    close(fd);
    fd = next;
  }
  free(copy);
  return fd;
fail:
  free(copy);
  close(fd);
  return -1;
}

/* Split path into its folder (opened, see open_dir) and base name. */
static int open_parent(const char *path, const char **base, char *err, size_t errsz) {
  const char *slash = strrchr(path, '/');
  *base = slash ? slash + 1 : path;
  if (!**base) {
    cp_errf(err, errsz, "%s: not a file name", path);
    fs_note_output_failure(err);
    return -1;
  }
  if (!slash) return open_dir(".", 0, err, errsz);
  char *dir = slash == path ? strdup("/") : strndup(path, (size_t)(slash - path));
  if (!dir) {
    cp_errf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  int fd = open_dir(dir, 0, err, errsz);
  free(dir);
  return fd;
}

/* ------------------------------------------------------------ atomic files */

static const char *tmp_base(const cp_ofile *o) {
  const char *s = strrchr(o->tmp, '/');
  return s ? s + 1 : o->tmp;
}

static void list_remove(cp_ofile *o) {
  if (o->prev) o->prev->next = o->next;
  else if (open_files == o) open_files = o->next;
  if (o->next) o->next->prev = o->prev;
  o->prev = o->next = NULL;
}

/* The names are freed once the file is committed or aborted. */
static void ofile_release(cp_ofile *o) {
  free(o->path);
  free(o->tmp);
  o->path = o->tmp = NULL;
}

int ofile_open(cp_ofile *o, const char *path, char *err, size_t errsz) {
  memset(o, 0, sizeof *o);
  o->dfd = -1;
  const char *base;
  int dfd = open_parent(path, &base, err, errsz);
  if (dfd < 0) return -1;
  /* the temporary lives in the target's directory so rename() is atomic */
  unsigned n = atomic_fetch_add(&tmp_counter, 1u);
  o->path = strdup(path);
  o->tmp = str_newf("%.*s.%s.tmp.%ld.%u", (int)(base - path), path, base, (long)getpid(), n);
  if (!o->path || !o->tmp) {
    cp_errf(err, errsz, "%s: out of memory", path);
    close(dfd);
    ofile_release(o);
    return -1;
  }
  pthread_mutex_lock(&gate);
  int fd = openat(dfd, tmp_base(o), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd >= 0) {
    o->next = open_files;
    if (open_files) open_files->prev = o;
    open_files = o;
  }
  pthread_mutex_unlock(&gate);
  if (fd < 0) {
    out_fail(err, errsz, o->tmp, "cannot create", errno);
    close(dfd);
    ofile_release(o);
    return -1;
  }
  o->dfd = dfd;
  o->fp = fdopen(fd, "wb");
  if (!o->fp) {
    out_fail(err, errsz, o->tmp, "fdopen", errno);
    close(fd);
    ofile_abort(o);
    return -1;
  }
  return 0;
}

void ofile_abort(cp_ofile *o) {
  if (o->fp) {
    /* a stream that failed to write is an output failure, whoever noticed */
    if (ferror(o->fp)) {
      cp_str msg = {0};
      str_addf(&msg, "%s: write failed", o->path ? o->path : "?");
      fs_note_output_failure(str_cstr(&msg));
      str_free(&msg);
    }
    fclose(o->fp);
    o->fp = NULL;
  }
  pthread_mutex_lock(&gate);
  if (o->tmp && o->dfd >= 0) unlinkat(o->dfd, tmp_base(o), 0);
  list_remove(o);
  pthread_mutex_unlock(&gate);
  ofile_release(o);
  if (o->dfd >= 0) close(o->dfd);
  o->dfd = -1;
}

int ofile_commit(cp_ofile *o, char *err, size_t errsz) {
  int bad = ferror(o->fp), e = EIO;
  if (fclose(o->fp) != 0) bad = 1, e = errno;
  o->fp = NULL;
  if (bad) {
    out_fail(err, errsz, o->path, "write failed", e);
    ofile_abort(o);
    return -1;
  }
  const char *slash = strrchr(o->path, '/');
  const char *base = slash ? slash + 1 : o->path;
  pthread_mutex_lock(&gate);
  int rc = renameat(o->dfd, tmp_base(o), o->dfd, base);
  e = errno;
  if (rc == 0) list_remove(o), free(o->tmp), o->tmp = NULL;
  pthread_mutex_unlock(&gate);
  if (rc != 0) {
    out_fail(err, errsz, o->path, "rename failed", e);
    ofile_abort(o);
    return -1;
  }
  ofile_release(o);
  close(o->dfd);
  o->dfd = -1;
  return 0;
}

int fs_abandon_temporaries(void) {
  pthread_mutex_lock(&gate); /* kept: the process is about to exit */
  int n = 0;
  for (cp_ofile *o = open_files; o; o = o->next)
    if (o->tmp && o->dfd >= 0 && unlinkat(o->dfd, tmp_base(o), 0) == 0) n++;
  return n;
}

int fs_write_atomic(const char *path, const void *data, size_t n, char *err, size_t errsz) {
  cp_ofile o;
  if (ofile_open(&o, path, err, errsz) != 0) return -1;
  if (n && fwrite(data, 1, n, o.fp) != n) {
    out_fail(err, errsz, path, "write failed", errno);
    ofile_abort(&o);
    return -1;
  }
  return ofile_commit(&o, err, errsz);
}

int fs_create_marker(const char *path, const void *data, size_t n, char *err, size_t errsz) {
  const char *base;
  int dfd = open_parent(path, &base, err, errsz);
  if (dfd < 0) return -1;
  pthread_mutex_lock(&gate); /* like any new file: none appears once the signal thread holds it */
  int fd = openat(dfd, base, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  int e = errno;
  pthread_mutex_unlock(&gate);
  close(dfd);
  if (fd < 0) {
    if (e == EEXIST) return 0; /* another writer's (a shard beside us): the same marker */
    out_fail(err, errsz, path, "cannot create", e);
    return -1;
  }
  const char *p = data;
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      out_fail(err, errsz, path, "write failed", w < 0 ? errno : EIO);
      close(fd);
      return -1;
    }
    p += w;
    n -= (size_t)w;
  }
  if (close(fd) != 0) {
    out_fail(err, errsz, path, "write failed", errno);
    return -1;
  }
  return 0;
}

int fs_read_all(const char *path, char **data, size_t *n, char *err, size_t errsz) {
  *data = NULL;
  *n = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  size_t cap = 0, len = 0;
  char *buf = NULL;
  for (;;) {
    /* room for 4 KiB more and the NUL (doubling) */
    if (len + 1 >= cap && buf_grow((void **)&buf, &cap, len + 4096, 1) != 0) goto nomem;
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

/* ------------------------------------------------------------ folders */

static int pid_dead(long pid) { return pid > 0 && pid != (long)getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH; }

/* pid of a temporary name ".<base>.tmp.<pid>.<n>", or -1 */
static long tmp_pid(const char *name) {
  if (name[0] != '.') return -1;
  const char *t = strstr(name + 1, ".tmp.");
  if (!t || t == name + 1) return -1;
  while (strstr(t + 1, ".tmp.")) t = strstr(t + 1, ".tmp."); /* the last one */
  char *end;
  long pid = strtol(t + 5, &end, 10);
  if (end == t + 5 || *end != '.' || end[1] == '\0') return -1;
  for (const char *p = end + 1; *p; p++)
    if (*p < '0' || *p > '9') return -1;
  return pid;
}

/* Remove what killed cartpend processes left in folder dfd: only regular
 * files of this user, named as ofile_open names its temporaries, whose
 * process no longer exists. */
static void clean_stale(int dfd, const char *dir) {
  int fd = dup(dfd);
  DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
  if (!d) {
    if (fd >= 0) close(fd);
    return;
  }
  int removed = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    struct stat st;
    if (!pid_dead(tmp_pid(e->d_name))) continue;
    if (fstatat(dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode) || st.st_uid != geteuid())
      continue;
    if (unlinkat(dfd, e->d_name, 0) == 0) removed++;
  }
  closedir(d);
  if (removed) log_info("fs", "%s: removed %d temporary file(s) left by interrupted runs", dir, removed);
}

int fs_mkdirs(const char *path, char *err, size_t errsz) {
  /* above the root (or unconfined) plain mkdir -p, below it one component at a time */
  const char *rel = below_root(path);
  char *buf = strdup(rel ? confine_root : path);
  if (!buf) {
    cp_errf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  /* under the gate: once the signal thread holds it no folder appears, so it
   * can remove the staging folder without a worker recreating it */
  pthread_mutex_lock(&gate);
  for (char *p = buf + 1;; p++) {
    if (*p == '/' || *p == '\0') {
      char save = *p;
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        out_fail(err, errsz, buf, "cannot create directory", errno);
        pthread_mutex_unlock(&gate);
        free(buf);
        return -1;
      }
      *p = save;
      if (save == '\0') break;
    }
  }
  free(buf);
  if (!rel) {
    pthread_mutex_unlock(&gate);
    return 0;
  }
  int fd = open_dir(path, 1, err, errsz);
  pthread_mutex_unlock(&gate);
  if (fd < 0) return -1;
  clean_stale(fd, path);
  close(fd);
  return 0;
}

/* Remove name in folder dfd and, for a folder, everything in it except the
 * entry `keep` (NULL: none); links are removed, never followed. */
static int rm_at(int dfd, const char *name, const char *keep) {
  struct stat st;
  if (fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) != 0) return errno == ENOENT ? 0 : -1;
  if (!S_ISDIR(st.st_mode)) return unlinkat(dfd, name, 0) == 0 || errno == ENOENT ? 0 : -1;
  int fd = openat(dfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
  if (!d) {
    if (fd >= 0) close(fd);
    return -1;
  }
  int rc = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") || (keep && !strcmp(e->d_name, keep))) continue;
    if (rm_at(fd, e->d_name, NULL) != 0) rc = -1;
  }
  closedir(d);
  /* the top folder is the caller's (it removes `keep` first) */
  if (!keep && dfd != AT_FDCWD && unlinkat(dfd, name, AT_REMOVEDIR) != 0) rc = -1;
  return rc;
}

int fs_remove_tree_last(const char *path, const char *last) {
  struct stat st;
  if (lstat(path, &st) != 0) return 0;
  if (!S_ISDIR(st.st_mode)) return unlink(path);
  /* the contents, then `last`, then the folder: cut short, it still holds `last` */
  int rc = rm_at(AT_FDCWD, path, last);
  if (last) {
    cp_str p = {0};
    if (str_path(&p, path, last) == 0) unlink(p.s);
    str_free(&p);
  }
  return rmdir(path) == 0 && rc == 0 ? 0 : -1;
}

int fs_remove_tree(const char *path) { return fs_remove_tree_last(path, NULL); }

void fs_sha256_hex(const void *data, size_t n, char out[65]) {
  struct sha256_ctx ctx;
  uint8_t d[SHA256_DIGEST_SIZE];
  sha256_init(&ctx);
  sha256_update(&ctx, n, data);
  sha256_digest(&ctx, sizeof d, d);
  for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(out + 2 * i, 3, "%02x", d[i]);
}

int fs_link_file(const char *src, const char *dst, char *err, size_t errsz) {
  const char *base;
  int dfd = open_parent(dst, &base, err, errsz);
  if (dfd < 0) return -1;
  int rc = linkat(AT_FDCWD, src, dfd, base, 0);
  if (rc != 0 && errno == EEXIST && unlinkat(dfd, base, 0) == 0) rc = linkat(AT_FDCWD, src, dfd, base, 0);
  close(dfd);
  if (rc == 0) return 0;
  /* another file system, or links not allowed: a copy */
  char *data = NULL;
  size_t n = 0;
  if (fs_read_all(src, &data, &n, err, errsz) != 0) return -1;
  rc = fs_write_atomic(dst, data, n, err, errsz);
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
  cp_str target = {0};
  if (str_addf(&target, "%s%s", lt.dst, p + lt.srclen) != 0) {
    cp_errf(lt.err, lt.errsz, "%s: out of memory", p);
    return -1;
  }
  int rc = 0;
  if (flag == FTW_D) rc = fs_mkdirs(str_cstr(&target), lt.err, lt.errsz);
  if (flag == FTW_F) rc = fs_link_file(p, str_cstr(&target), lt.err, lt.errsz);
  /* symlinks and others are not part of our outputs */
  str_free(&target);
  return rc;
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

/* ------------------------------------------------------------ lock */

static int lock_fd = -1;

int fs_lock_beside(const char *path, char *err, size_t errsz) {
  if (lock_fd >= 0) return 0;
  size_t n = strlen(path);
  while (n > 1 && path[n - 1] == '/') n--;
  const char *slash = NULL;
  for (size_t i = 0; i < n; i++)
    if (path[i] == '/') slash = path + i;
  cp_str lp = {0};
  int rc = slash ? str_addf(&lp, "%.*s/.%.*s.lock", (int)(slash - path), path, (int)(n - (size_t)(slash - path) - 1), slash + 1)
                 : str_addf(&lp, ".%.*s.lock", (int)n, path);
  if (rc != 0) {
    cp_errf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  int fd = open(str_cstr(&lp), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    out_fail(err, errsz, str_cstr(&lp), "cannot create the lock file", errno);
    str_free(&lp);
    return -1;
  }
  struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
  if (fcntl(fd, F_SETLK, &fl) != 0) {
    if (errno == EACCES || errno == EAGAIN) {
      log_info("run", "another cartpend run is writing %.*s: waiting for it to finish", (int)n, path);
      while ((rc = fcntl(fd, F_SETLKW, &fl)) != 0 && errno == EINTR) {}
    } else {
      rc = -1;
    }
    if (rc != 0) {
      cp_errf(err, errsz, "%s: cannot lock: %s", str_cstr(&lp), strerror(errno));
      close(fd);
      str_free(&lp);
      return -1;
    }
  }
  str_free(&lp);
  lock_fd = fd;
  return 0;
}
