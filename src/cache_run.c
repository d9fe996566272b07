/* cache_run.c: the result cache as a run uses it (cache_run.h): a case's
 * stored results taken or put (results.h), a group's cache entry stored or
 * reused (cache.h). */
#include "cache_run.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cache.h"
#include "fs.h"
#include "log.h"
#include "results.h"

/* ------------------------------------------------------------ per case: the result store */

#define STORE_MANIFEST ".cache" /* the name of every cache manifest */

/* Every file of a store entry as its manifest recorded it (sizes, SHA-256):
 * a truncated, altered or missing file makes the case recompute, said so. */
static int store_verified(case_run *r, const cp_str *ent) {
  cache_entry e;
  char err[512] = "no manifest";
  int ok = cache_lookup(str_cstr(ent), STORE_MANIFEST, r->key, &e) == 1 && cache_verify(&e, str_cstr(ent), err, sizeof err) == 0;
  if (!ok) log_warn("store", "%s: stored result unusable (%s): recomputing", r->c->name, err);
  cache_entry_free(&e);
  return ok;
}

static int store_manifest(case_run *r, const char *dir) {
  cache_entry e;
  cache_entry_init(&e, r->key);
  int rc = cache_add_dir(&e, dir, r->err, sizeof r->err) == 0 && cache_store(&e, dir, STORE_MANIFEST, r->err, sizeof r->err) == 0 ? 0 : -1;
  cache_entry_free(&e);
  return rc;
}

void cache_case_setup(case_run *r, const cp_group *g, const char *store_old, const char *store_new) {
  res_case_key(cache_program_id(), g, r->c, r->key);
  r->store_old = store_old;
  r->store_new = store_new;
}

int cache_case_take(case_run *r) {
  if (!r->store_old) return 0;
  cp_str ent = {0}, bin = {0}, keep = {0};
  int ok = 0;
  if (res_entry_path(&ent, r->store_old, r->key) == 0 && fs_exists(str_cstr(&ent)) && !store_verified(r, &ent)) {
    /* said by store_verified: recomputed */
  } else if (str_path(&bin, str_cstr(&ent), RES_FILE) == 0 &&
      res_load(str_cstr(&bin), &r->traj, &r->st, &r->an, &r->have_an) == 1) {
    char err[512] = "";
    str_clear(&bin);
    ok = fs_link_tree(str_cstr(&ent), r->dir.s, err, sizeof err) == 0 && str_path(&bin, r->dir.s, RES_FILE) == 0 &&
         unlink(str_cstr(&bin)) == 0 && str_path(&bin, r->dir.s, STORE_MANIFEST) == 0 && unlink(str_cstr(&bin)) == 0;
    /* the store entry lives on in the new report */
    if (ok && r->store_new && res_entry_path(&keep, r->store_new, r->key) == 0 &&
        fs_link_tree(str_cstr(&ent), str_cstr(&keep), err, sizeof err) != 0)
      log_warn("store", "%s: %s", r->c->name, err);
    if (!ok) {
      log_warn("store", "%s: stored result unusable (%s): recomputing", r->c->name, err);
      traj_free(&r->traj);
      analysis_result_free(&r->an);
      r->have_an = 0;
    }
  }
  str_free(&ent);
  str_free(&bin);
  str_free(&keep);
  if (ok) log_info("store", "%s: taken from the result store", r->c->name);
  return ok;
}

int cache_case_put(case_run *r, int in_place) {
  cp_str tmp = {0}, fin = {0}, bin = {0};
  int rc = -1;
  if ((in_place ? str_add(&tmp, r->dir.s) : res_tmp_path(&tmp, r->store_new)) != 0 ||
      res_entry_path(&fin, r->store_new, r->key) != 0 || str_path(&bin, str_cstr(&tmp), RES_FILE) != 0) {
    cp_errf(r->err, sizeof r->err, "store: out of memory");
    goto done;
  }
  if (!in_place && fs_link_tree(r->dir.s, str_cstr(&tmp), r->err, sizeof r->err) != 0) goto done;
  if (res_save(str_cstr(&bin), &r->traj, &r->st, &r->an, r->have_an, r->err, sizeof r->err) != 0 ||
      store_manifest(r, str_cstr(&tmp)) != 0)
    goto done;
  rc = res_publish(str_cstr(&tmp), str_cstr(&fin), r->err, sizeof r->err);
done:
  if (rc != 0 && !in_place) fs_remove_tree(str_cstr(&tmp));
  str_free(&tmp);
  str_free(&fin);
  str_free(&bin);
  return rc;
}

int cache_case_private_dir(case_run *r) {
  str_clear(&r->dir);
  if (res_tmp_path(&r->dir, r->store_new) != 0) {
    cp_errf(r->err, sizeof r->err, "store: out of memory");
    return -1;
  }
  return fs_mkdirs(r->dir.s, r->err, sizeof r->err);
}

/* ------------------------------------------------------------ per group: the cache entry */

/* The key of a group's entry: its case file and the options that change its outputs. */
static void group_key(const pipe_opts *o, const cp_group *g, char key[CACHE_HEX]) {
  cp_str in = {0};
  str_addf(&in, "%s|%s|%g|%g|%s|%d|%d", g->sha256, o->formats, o->dpi, o->width_mm, o->backend, o->no_frames,
           (int)o->upto);
  cache_key(str_cstr(&in), key);
  str_free(&in);
}

static int manifest_name(cp_str *s, const cp_group *g) { return str_addf(s, "%s/" STORE_MANIFEST, g->name); }

/* A sweep's group figures (data/<group>/figures/) lie in no case's folder:
 * part of the entry too, or a reused report would lose them. */
static int group_figures_dir(cache_entry *e, const char *root, const cp_group *g, char *err, size_t errsz) {
  cp_str rel = {0}, full = {0};
  int rc = 0, listed = 0;
  if (str_addf(&rel, "data/%s/figures", g->name) != 0 || str_path(&full, root, rel.s) != 0) {
    cp_errf(err, errsz, "cache: out of memory");
    rc = -1;
  }
  for (size_t i = 0; rc == 0 && i < e->nfile && !listed; i++)
    listed = !strncmp(e->files[i].path, rel.s, rel.len) && e->files[i].path[rel.len] == '/';
  if (rc == 0 && !listed && fs_exists(full.s)) rc = cache_add_tree(e, root, rel.s, err, errsz);
  str_free(&rel);
  str_free(&full);
  return rc;
}

/* The files of a group's entry under root: its page, its page folder and its cases' data. */
static int group_files(cache_entry *e, const char *root, const cp_group *g, char *err, size_t errsz) {
  cp_str p = {0};
  int rc = str_addf(&p, "%s.html", g->name) != 0 || cache_add_file(e, root, p.s, err, errsz) != 0 ||
           cache_add_tree(e, root, g->name, err, errsz) != 0;
  for (int i = 0; i < g->ncase && !rc; i++) {
    str_clear(&p);
    rc = str_addf(&p, "data/%s", g->cases[i].outdir) != 0;
    cp_str full = {0};
    if (!rc && str_path(&full, root, p.s) == 0 && fs_exists(full.s)) rc = cache_add_tree(e, root, p.s, err, errsz);
    str_free(&full);
  }
  if (!rc) rc = group_figures_dir(e, root, g, err, errsz);
  str_free(&p);
  return rc ? -1 : 0;
}

int stage_group_cache(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  const char *stage = report_staging_dir(rep);
  const cp_group *g = gr->g;
  cp_str p = {0}, man = {0};
  cache_entry e;
  char key[CACHE_HEX];
  group_key(o, g, key);
  cache_entry_init(&e, key);
  int rc = -1;
  if (str_path(&p, stage, g->name) != 0 || fs_mkdirs(p.s, err, errsz) != 0 || str_add(&p, "/.entry") != 0 ||
      report_save_entry(rep, g->name, p.s, err, errsz) != 0)
    goto done;
  /* a group with a failed case is not cached: the next run retries it */
  rc = 0;
  for (int i = 0; i < g->ncase; i++)
    if (gr->runs[i].failed) goto done;
  rc = manifest_name(&man, g) != 0 || group_files(&e, stage, g, err, errsz) != 0 ||
       cache_store(&e, stage, man.s, err, errsz) != 0 ? -1 : 0;
done:
  cache_entry_free(&e);
  str_free(&p);
  str_free(&man);
  return rc;
}

/* The reused cases' stored results stay in the new report. */
static void keep_stored(const pipe_opts *o, group_run *gr) {
  for (int k = 0; k < gr->g->ncase; k++) {
    case_run *r = &gr->runs[k];
    cp_str a = {0}, b = {0};
    char lerr[256];
    if (res_entry_path(&a, o->outdir, r->key) == 0 && res_entry_path(&b, r->store_new, r->key) == 0 &&
        fs_exists(str_cstr(&a)) && fs_link_tree(str_cstr(&a), str_cstr(&b), lerr, sizeof lerr) != 0)
      log_warn("store", "%s: %s", r->c->name, lerr);
    str_free(&a);
    str_free(&b);
  }
}

int cache_group_reuse(const pipe_opts *o, cp_report *rep, group_run *gr) {
  const cp_group *g = gr->g;
  const char *stage = report_staging_dir(rep);
  char key[CACHE_HEX], err[1024] = "";
  cache_entry e;
  cp_str man = {0}, p = {0};
  group_key(o, g, key);
  int ok = manifest_name(&man, g) == 0 && cache_lookup(o->outdir, man.s, key, &e) == 1;
  if (!ok) goto done;
  ok = cache_link(&e, o->outdir, stage, err, sizeof err) == 0 && cache_store(&e, stage, man.s, err, sizeof err) == 0 &&
       str_addf(&p, "%s/%s/.entry", stage, g->name) == 0 && report_load_entry(rep, p.s, err, sizeof err) == 0;
  if (!ok) {
    log_warn("cache", "%s: %s: recomputing", g->name, err);
    /* nothing half-linked may stay: the page's files are placed afresh */
    for (size_t i = 0; i < e.nfile; i++) {
      str_clear(&p);
      if (str_path(&p, stage, e.files[i].path) == 0) unlink(p.s);
    }
  }
done:
  cache_entry_free(&e);
  str_free(&man);
  str_free(&p);
  if (ok) keep_stored(o, gr);
  return ok;
}
