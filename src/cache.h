/* cache.h: results of an earlier run, reused when their inputs are unchanged.
 *
 * An entry is a named unit of results (today a case group: its page, its
 * figures and its cases' raw data; the API is the same for one case) stored
 * under a report folder: a manifest listing the key it was computed under
 * and every file it consists of (path relative to the folder, size,
 * modification time, SHA-256).  The key is the SHA-256 of everything that changes the outputs:
 * the case file's bytes, this program (the SHA-256 of its executable) and
 * the output options.
 *
 *   cache_entry e = {0};
 *   if (cache_lookup(old_root, "fig02/.cache", key, &e) == 1 &&
 *       cache_link(&e, old_root, new_root, err, sizeof err) == 0)  ... reused
 *   cache_entry_free(&e);
 *
 *   cache_entry_init(&e, key);                       after computing
 *   cache_add_tree(&e, root, "fig02", err, errsz);   (and cache_add_file)
 *   cache_store(&e, root, "fig02/.cache", err, errsz);
 *
 * Reuse checks every file's size against the manifest, and its SHA-256
 * unless its modification time is the one recorded (rsync's quick check: a
 * warm run then reads no file; a copy, an edit or a restore changes the time
 * and is hashed; as in git, a time not older than the manifest's own is not
 * trusted, since file times are coarser than a write).  A file that changed or vanished is a miss: the entry is
 * recomputed; `--force` recomputes regardless. */
#ifndef CP_CACHE_H
#define CP_CACHE_H

#include <stdint.h>
#include <stddef.h>

#define CACHE_HEX 65 /* 64 hex digits of a SHA-256 + NUL */

/* One file of an entry. */
typedef struct {
  char *path;              /* relative to the entry's root folder */
  uint64_t size;           /* bytes */
  int64_t mtime_ns;        /* modification time when stored, ns since the epoch; 0: unknown (hash it) */
  char sha256[CACHE_HEX];  /* of its contents */
  uint64_t dev, ino;       /* where it was read (a hard link to a file already hashed is not read again); 0 when loaded */
} cache_file;

/* An entry: its key and its files. */
typedef struct {
  char key[CACHE_HEX];
  cache_file *files;
  size_t nfile, cap;
  void *inodes;            /* tsearch tree of the files' (dev, ino): each inode hashed once */
  int64_t stored_ns;       /* the manifest's modification time when looked up; 0: unknown */
} cache_entry;

/* This program's identity: the SHA-256 of the running executable (computed
 * once; version and commit when it cannot be read), so any rebuild with
 * changed code recomputes. */
const char *cache_program_id(void);

/* The key of an entry: SHA-256 of this program's identity and `inputs` (the
 * caller's description of everything else that changes the outputs). */
void cache_key(const char *inputs, char out[CACHE_HEX]);

/* Start an empty entry under key. */
void cache_entry_init(cache_entry *e, const char *key);

/* Add root/rel (a file), or every regular file below root/rel (a folder,
 * hidden files included), with sizes and checksums.  0 or -1 + err. */
int cache_add_file(cache_entry *e, const char *root, const char *rel, char *err, size_t errsz);
int cache_add_tree(cache_entry *e, const char *root, const char *rel, char *err, size_t errsz);

/* Add every regular file below root itself (paths relative to root). */
int cache_add_dir(cache_entry *e, const char *root, char *err, size_t errsz);

/* Write the manifest atomically to root/manifest (it never lists itself). */
int cache_store(const cache_entry *e, const char *root, const char *manifest, char *err, size_t errsz);

/* Read root/manifest into e.  1: present and made under key; 0: missing,
 * unreadable or another key (e then empty); never an error. */
int cache_lookup(const char *root, const char *manifest, const char *key, cache_entry *e);

/* Check every file of the entry under root against the manifest: a regular
 * file (no link), its size, and its SHA-256.  0, or -1 + err naming the first
 * file that is missing or differs.  Per entry, so any subset of entries (a
 * shard) can be checked on its own. */
int cache_verify(const cache_entry *e, const char *root, char *err, size_t errsz);

/* Recreate the entry's files from old_root under new_root (hard links,
 * copies where linking fails) after cache_verify of old_root: -1 + err if a
 * file is missing or differs (the caller then recomputes, nothing linked). */
int cache_link(const cache_entry *e, const char *old_root, const char *new_root, char *err, size_t errsz);

/* Release e's files (accepts an empty entry); e becomes empty. */
void cache_entry_free(cache_entry *e);

#endif
