/* results.h: one case's computed results (trajectory, solver statistics,
 * analysis) <-> one binary file, and the per-case result store
 * OUT/.results/<key>/ that shards running at once on different machines
 * fill and a later run reuses.
 *
 * The file holds the exact doubles, so a run that loads it draws and
 * writes byte for byte what the run that computed it would have.  It is
 * native-endian with a byte-order and size check in its header: a store
 * read on a machine of another kind is a miss (recomputed), not an error.
 *
 * Store protocol (NFS-safe: no locks, no clocks): a case is computed into
 * a private folder OUT/.results/.tmp.<host>.<pid>.<n>/, its result file
 * written last, and the folder renamed to OUT/.results/<key>.  rename(2)
 * of a folder is atomic on the server; when two shards computed the same
 * case the second rename fails (the target exists) and its copy is
 * dropped.  An entry is complete exactly when its folder has that name. */
#ifndef CP_RESULTS_H
#define CP_RESULTS_H

#include <stddef.h>

#include "analysis.h"
#include "buf.h"
#include "case.h"
#include "sim.h"

#define RES_FILE "result.bin"
#define RES_DIR ".results"

/* Write t, st and (when have_an) an to path atomically.  0 or -1 + err. */
int res_save(const char *path, const cp_traj *t, const cp_sim_stats *st, const analysis_result *an,
             int have_an, char *err, size_t errsz);

/* Read path into t, st, an (zeroed first; free with traj_free and
 * analysis_result_free even after a failure).  Returns 1 loaded, 0 no
 * usable file (missing, other machine kind, truncated, corrupt: the
 * caller recomputes), never an error. */
int res_load(const char *path, cp_traj *t, cp_sim_stats *st, analysis_result *an, int *have_an);

/* The canonical text of what decides a case's stored results: its name,
 * group, source path and output folder (the stored files name them), the
 * parameters as integrated, and every resolved key of the sections the
 * simulation and analysis read (all but animation, figures, paper_figures
 * and the top-level texts), numbers exact (%a).  Appended to s; 0 or -1. */
int res_case_canon(const cp_case *c, cp_str *s);

/* The store key of a case: SHA-256 (hex) of the program's identity and
 * res_case_canon.  Not the case file's bytes: editing one swept value
 * changes the keys of the cases it touches only, so a run reuses the rest. */
void res_case_key(const char *program_id, const cp_group *g, const cp_case *c, char out[65]);

/* out = root/.results/<key> (the entry) or root/.results/.tmp.<host>.<pid>.<n> (fresh). */
int res_entry_path(cp_str *out, const char *root, const char *key);
int res_tmp_path(cp_str *out, const char *root);

/* Publish the filled folder tmp as the entry final: rename, or when the
 * entry already exists (another shard was first) drop tmp.  0 or -1 + err. */
int res_publish(const char *tmp, const char *final, char *err, size_t errsz);

#endif
