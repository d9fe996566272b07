/* fs.h: paths -> files written atomically (temporary name, then rename).
 *
 * Every output of cartpend goes through these, so an interrupted or failed
 * run never leaves a half-written file and never destroys the last good one.
 *
 * Confinement: after fs_confine(ROOT), every file and folder these functions
 * create below ROOT is reached by openat() one component at a time with
 * O_NOFOLLOW, so a symbolic link inside ROOT (a link planted in OUT, or one
 * left by the user) is refused instead of followed out of it.  ROOT itself and
 * the folders above it are the user's choice and may be links.
 *
 * Output failures: any write that fails (no space, read-only file system,
 * file size limit, permissions) is remembered for the whole process, so the
 * caller can tell "output could not be written" (exit 3) from a case that
 * failed in its computation, and the report swap can refuse to replace a good
 * report by one with missing results. */
#ifndef CP_FS_H
#define CP_FS_H

#include <stddef.h>
#include <stdio.h>

/* An output file being written under a temporary name beside its target. */
typedef struct cp_ofile {
  FILE *fp;
  char *path;       /* final name (of any length; freed by commit or abort) */
  char *tmp;        /* temporary name <dir>/.<base>.tmp.<pid>.<n>; NULL once renamed or removed */
  int dfd;          /* the target's folder (open while the file is) */
  struct cp_ofile *prev, *next; /* open temporaries, removed on SIGINT/SIGTERM */
} cp_ofile;

/* Open path's temporary sibling for writing ("wb").  Returns 0 or -1 + err. */
int ofile_open(cp_ofile *o, const char *path, char *err, size_t errsz);

/* Flush, fsync-free close and rename into place.  On any failure the
 * temporary is removed, the old target kept, and -1 returned with err. */
int ofile_commit(cp_ofile *o, char *err, size_t errsz);

/* Close and delete the temporary (on error paths); accepts a closed o.  A
 * stream that had a write error counts as an output failure. */
void ofile_abort(cp_ofile *o);

/* Write a whole buffer atomically to path. */
int fs_write_atomic(const char *path, const void *data, size_t n, char *err, size_t errsz);

/* Create path in one step (O_EXCL: its name appears at once, or it was
 * there already: kept, success) and write data into it.  For marker files,
 * whose presence is what counts: a writer killed at any instant leaves the
 * marker or nothing, never only a temporary of it.  0 or -1 + err. */
int fs_create_marker(const char *path, const void *data, size_t n, char *err, size_t errsz);

/* Read a whole file; caller frees *data.  Adds a terminating NUL (not in *n). */
int fs_read_all(const char *path, char **data, size_t *n, char *err, size_t errsz);

/* mkdir -p.  Below the confinement root, a symbolic link on the way is an
 * error, and temporaries of dead cartpend processes (.<name>.tmp.<pid>.<n>,
 * regular files of this user) in the final folder are removed.  0 or -1 + err. */
int fs_mkdirs(const char *path, char *err, size_t errsz);

/* Remove a directory tree (rm -rf, links not followed); missing path is success. */
int fs_remove_tree(const char *path);

/* The same, removing the top-level file `last` only after everything else
 * (just before the folder), so a removal cut short by a kill still leaves it:
 * the marker that tells the next run the folder is its to remove. */
int fs_remove_tree_last(const char *path, const char *last);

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

/* Confine writes below root (see above); NULL lifts the confinement.  The
 * path is copied.  Returns 0 or -1 (out of memory). */
int fs_confine(const char *root);

/* 1 if a write failed anywhere in this process (msg gets the first such
 * message; msg may be NULL), else 0. */
int fs_output_failed(char *msg, size_t msgsz);

/* Record an output failure found outside these functions. */
void fs_note_output_failure(const char *msg);

/* Hold an exclusive lock on <parent>/.<base>.lock beside path for the rest of
 * the process, waiting (and saying so) while another process holds it.
 * Returns 0 or -1 + err. */
int fs_lock_beside(const char *path, char *err, size_t errsz);

/* For the signal handler thread: stop every later ofile_open/commit and
 * fs_mkdirs (they block), then delete the open temporaries.  Never returns
 * control of the file functions; the caller exits.  Returns how many. */
int fs_abandon_temporaries(void);

#endif
