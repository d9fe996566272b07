/* fs.h: paths -> files written atomically (temporary name, then rename).
 *
 * Every output of cartpend goes through these, so an interrupted or failed
 * run never leaves a half-written file and never destroys the last good one. */
#ifndef CP_FS_H
#define CP_FS_H

#include <stddef.h>
#include <stdio.h>

/* An output file being written under a temporary name beside its target. */
typedef struct {
  FILE *fp;
  char path[1024];  /* final name */
  char tmp[1100];   /* temporary name: <dir>/.<base>.tmp.<pid>.<n> */
} cp_ofile;

/* Open path's temporary sibling for writing ("wb").  Returns 0 or -1 + err. */
int ofile_open(cp_ofile *o, const char *path, char *err, size_t errsz);

/* Flush, fsync-free close and rename into place.  On any failure the
 * temporary is removed, the old target kept, and -1 returned with err. */
int ofile_commit(cp_ofile *o, char *err, size_t errsz);

/* Close and delete the temporary (on error paths); accepts a closed o. */
void ofile_abort(cp_ofile *o);

/* Write a whole buffer atomically to path. */
int fs_write_atomic(const char *path, const void *data, size_t n, char *err, size_t errsz);

/* Read a whole file; caller frees *data.  Adds a terminating NUL (not in *n). */
int fs_read_all(const char *path, char **data, size_t *n, char *err, size_t errsz);

/* mkdir -p.  Returns 0 or -1 + err. */
int fs_mkdirs(const char *path, char *err, size_t errsz);

/* Remove a directory tree (rm -rf); missing path is success. */
int fs_remove_tree(const char *path);

/* Join a and b with one '/' into out (truncation is an error: -1). */
int fs_join(char *out, size_t outsz, const char *a, const char *b);

/* Recreate the tree at src under dst with hard links to its files (copies
 * where linking fails).  Safe because every output is replaced by rename,
 * never rewritten in place.  Returns 0 or -1 + err. */
int fs_link_tree(const char *src, const char *dst, char *err, size_t errsz);

/* Hard-link (or copy) one file. */
int fs_link_file(const char *src, const char *dst, char *err, size_t errsz);

/* 1 if path exists. */
int fs_exists(const char *path);

/* SHA-256 of a buffer as 64 hex characters + NUL. */
void fs_sha256_hex(const void *data, size_t n, char out[65]);

#endif
