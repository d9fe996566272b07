/* results.c: case results <-> result.bin, and the shared per-case store. */
#include "results.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fs.h"
#include "log.h"

#define MAGIC "cartpend-result 6\n"

/* Every field of these is written below: a change of the structs must come
 * with a change of res_save/res_load (and MAGIC), or a loaded result would
 * silently lack it.  The sizes are those of x86-64 and aarch64 (LP64). */
_Static_assert(sizeof(void *) != 8 || sizeof(analysis_out) == 312, "analysis_out changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(analysis_result) == 10688,
               "analysis_result changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(analysis_branch) == 48, "analysis_branch changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(analysis_history) == 304, "analysis_history changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(analysis_event) == 48, "analysis_event changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(f2p_result) == 48, "f2p_result changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(f2p_curve) == 80, "f2p_curve changed: update results.c");
_Static_assert(sizeof(void *) != 8 || sizeof(f2p_cusp) == 40, "f2p_cusp changed: update results.c");
#define MAX_N 200000000ULL /* no array of a case is longer */

/* ---- writing ------------------------------------------------------------ */

static void w_u64(FILE *fp, uint64_t v) { fwrite(&v, sizeof v, 1, fp); }
static void w_i64(FILE *fp, int64_t v) { fwrite(&v, sizeof v, 1, fp); }
static void w_f64(FILE *fp, double v) { fwrite(&v, sizeof v, 1, fp); }

static void w_arr(FILE *fp, const double *v, uint64_t n) {
  w_u64(fp, v ? n : 0);
  if (v && n) fwrite(v, sizeof *v, n, fp);
}

static void w_str(FILE *fp, const char *s) {
  uint64_t n = s ? strlen(s) : 0;
  w_u64(fp, n);
  if (n) fwrite(s, 1, n, fp);
}

static void w_branch(FILE *fp, const analysis_branch *b) {
  w_i64(fp, b->n);
  w_arr(fp, b->sigma1, (uint64_t)b->n);
  w_arr(fp, b->a, (uint64_t)b->n);
  w_arr(fp, b->b, (uint64_t)b->n);
  w_u64(fp, b->stable ? (uint64_t)b->n : 0);
  for (int i = 0; b->stable && i < b->n; i++) w_i64(fp, b->stable[i]);
  w_i64(fp, b->sign);
}

static void w_out(FILE *fp, const analysis_out *m) {
  w_i64(fp, m->done);
  w_str(fp, m->label);
  w_f64(fp, m->smin);
  w_f64(fp, m->smax);
  w_i64(fp, m->nbranch);
  for (int b = 0; b < m->nbranch; b++) w_branch(fp, &m->br[b]);
  w_i64(fp, m->ninterval);
  for (int i = 0; i < m->ninterval; i++) {
    w_i64(fp, m->iv[i].branch);
    w_i64(fp, m->iv[i].cls);
    w_f64(fp, m->iv[i].from);
    w_f64(fp, m->iv[i].to);
  }
  w_i64(fp, m->nevent);
  for (int i = 0; i < m->nevent; i++) {
    const analysis_event *e = &m->ev[i];
    w_str(fp, e->kind);
    w_i64(fp, e->branch);
    w_f64(fp, e->sigma1);
    w_f64(fp, e->a);
    w_f64(fp, e->b);
    w_i64(fp, e->before);
    w_i64(fp, e->after);
  }
  w_i64(fp, m->evorb != NULL); /* the orbit at each event (exact) */
  for (int i = 0; m->evorb && i < m->nevent; i++) {
    w_i64(fp, m->evorb[i].ok);
    for (int k = 0; k < 4; k++) w_f64(fp, m->evorb[i].y0[k]);
    for (int k = 0; k < 4; k++) w_f64(fp, m->evorb[i].mult_re[k]);
    for (int k = 0; k < 4; k++) w_f64(fp, m->evorb[i].mult_im[k]);
  }
  w_i64(fp, m->nfold);
  w_i64(fp, m->nhopf);
  w_f64(fp, m->peak_a);
  w_f64(fp, m->peak_sigma1);
  w_i64(fp, m->have_gamma);
  for (int i = 0; i < 4; i++) w_f64(fp, m->gamma_absmax[i]);
  w_i64(fp, m->have_err);
  w_f64(fp, m->err_peak_a);
  w_f64(fp, m->err_window_a);
  w_f64(fp, m->err_fold);
  w_f64(fp, m->slope_peak_a);
  w_f64(fp, m->slope_fold);
  w_f64(fp, m->slope_f[0]);
  w_f64(fp, m->slope_f[1]);
  w_str(fp, m->how);
}

/* The fold2p curves: their points (one block, as fold2p.c allocates
 * them), the end reasons and the cusps.  The continued branch behind a
 * curve (br, for f2p_crossings inside the analysis) is not kept. */
static void w_f2p(FILE *fp, const f2p_result *f) {
  w_i64(fp, f->param);
  w_i64(fp, f->ncurve);
  for (int i = 0; i < f->ncurve; i++) {
    const f2p_curve *c = &f->c[i];
    w_i64(fp, c->kind);
    w_i64(fp, c->param);
    w_i64(fp, c->np);
    size_t np = (size_t)c->np;
    if (np) {
      fwrite(c->sigma1, sizeof(double), 5 * np, fp);
      fwrite(c->neutral, sizeof(int), np, fp);
    }
    w_i64(fp, c->stop[0]);
    w_i64(fp, c->stop[1]);
  }
  w_i64(fp, f->ncusp);
  for (int i = 0; i < f->ncusp; i++) {
    const f2p_cusp *u = &f->cusp[i];
    w_f64(fp, u->sigma1);
    w_f64(fp, u->q);
    w_f64(fp, u->amp_xi);
    w_f64(fp, u->amp_th);
    w_i64(fp, u->curve);
  }
  w_f64(fp, f->seconds);
}

int res_save(const char *path, const cp_traj *t, const cp_sim_stats *st, const analysis_result *an,
             int have_an, char *err, size_t errsz) {
  cp_ofile of;
  if (ofile_open(&of, path, err, errsz)) return -1;
  FILE *fp = of.fp;
  fputs(MAGIC, fp);
  /* byte order and sizes: a store read elsewhere must match */
  w_u64(fp, 0x0102030405060708ULL);
  w_u64(fp, sizeof(double) | sizeof(long) << 8 | sizeof(int) << 16);
  w_arr(fp, t->tau, t->n);
  w_arr(fp, t->y, 4 * (uint64_t)t->n);
  const long sl[5] = {st->nsteps, st->nrhs, st->njac, st->netf, st->nncf};
  for (int i = 0; i < 5; i++) w_i64(fp, sl[i]);
  w_f64(fp, st->hlast);
  w_f64(fp, st->seconds);
  w_u64(fp, have_an ? 1 : 0);
  if (have_an) {
    fwrite(&an->sf, sizeof an->sf, 1, fp); /* plain doubles */
    w_f64(fp, an->eps);
    w_arr(fp, an->mms_tau, an->n_mms);
    w_arr(fp, an->mms_xi, an->n_mms);
    w_arr(fp, an->mms_th, an->n_mms);
    w_f64(fp, an->mms_err_xi);
    w_f64(fp, an->mms_err_th);
    for (int k = 0; k < 2; k++) {
      const analysis_history *h = &an->hist[k];
      w_arr(fp, h->tau, h->n);
      w_arr(fp, h->u, 4 * (uint64_t)h->n);
      w_arr(fp, h->delta, h->n);
      w_arr(fp, h->gamma, h->n);
      w_i64(fp, h->ok);
      w_str(fp, h->err);
    }
    w_i64(fp, ANALYSIS_NMETHOD);
    for (int m = 0; m < ANALYSIS_NMETHOD; m++) w_out(fp, &an->out[m]);
    w_i64(fp, an->hb_H);
    w_f2p(fp, &an->fold2p);
    w_i64(fp, an->nwarn);
    for (int i = 0; i < an->nwarn && i < ANALYSIS_MAX_WARN; i++) w_str(fp, an->warn[i]);
    w_f64(fp, an->seconds);
  }
  fputs(MAGIC, fp); /* the end mark: a short file is never taken */
  if (ferror(fp)) {
    cp_errf(err, errsz, "%s: write error", path);
    ofile_abort(&of);
    return -1;
  }
  return ofile_commit(&of, err, errsz);
}

/* ---- reading ------------------------------------------------------------- */

typedef struct {
  FILE *fp;
  int bad; /* sticky: any short read or implausible count */
} rd;

static uint64_t r_u64(rd *r) {
  uint64_t v = 0;
  if (!r->bad && fread(&v, sizeof v, 1, r->fp) != 1) r->bad = 1;
  return r->bad ? 0 : v;
}

static int64_t r_i64(rd *r) {
  int64_t v = 0;
  if (!r->bad && fread(&v, sizeof v, 1, r->fp) != 1) r->bad = 1;
  return r->bad ? 0 : v;
}

static double r_f64(rd *r) {
  double v = 0;
  if (!r->bad && fread(&v, sizeof v, 1, r->fp) != 1) r->bad = 1;
  return r->bad ? 0 : v;
}

/* An array written by w_arr; *n must be 0 or want (when want != 0). */
static double *r_arr(rd *r, uint64_t *n) {
  uint64_t k = r_u64(r);
  *n = k;
  if (r->bad || k == 0) return NULL;
  if (k > MAX_N) {
    r->bad = 1;
    return NULL;
  }
  double *v = malloc(k * sizeof *v);
  if (!v || fread(v, sizeof *v, k, r->fp) != k) {
    free(v);
    r->bad = 1;
    return NULL;
  }
  return v;
}

static double *r_arr_n(rd *r, uint64_t want) {
  uint64_t k;
  double *v = r_arr(r, &k);
  if (k != 0 && k != want) r->bad = 1;
  return v;
}

static void r_str(rd *r, char *out, size_t outsz) {
  uint64_t n = r_u64(r);
  if (r->bad || n >= outsz) {
    r->bad = 1;
    if (outsz) out[0] = '\0';
    return;
  }
  if (n && fread(out, 1, n, r->fp) != n) r->bad = 1;
  out[r->bad ? 0 : n] = '\0';
}

static void r_branch(rd *r, analysis_branch *b) {
  int64_t n = r_i64(r);
  if (n < 0 || (uint64_t)n > MAX_N) {
    r->bad = 1;
    return;
  }
  b->n = (int)n;
  b->sigma1 = r_arr_n(r, (uint64_t)n);
  b->a = r_arr_n(r, (uint64_t)n);
  b->b = r_arr_n(r, (uint64_t)n);
  uint64_t ns = r_u64(r);
  if (ns != 0 && ns != (uint64_t)n) r->bad = 1;
  if (ns && !r->bad) {
    b->stable = malloc(ns * sizeof *b->stable);
    if (!b->stable) r->bad = 1;
    for (uint64_t i = 0; i < ns && !r->bad; i++) b->stable[i] = (int)r_i64(r);
  }
  b->sign = (int)r_i64(r);
}

/* A count written by w_i64, 0..max. */
static int r_count(rd *r, int64_t max) {
  int64_t n = r_i64(r);
  if (n < 0 || n > max) r->bad = 1;
  return r->bad ? 0 : (int)n;
}

/* Method labels and event kinds are static strings in the analysis; a loaded one is kept
 * once per distinct text for the life of the process. */
static const char *intern(const char *s) {
  if (!s[0]) return NULL;
  static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
  static char pool[64][128];
  static int n;
  const char *hit = NULL;
  pthread_mutex_lock(&mu);
  for (int i = 0; i < n && !hit; i++)
    if (strcmp(pool[i], s) == 0) hit = pool[i];
  if (!hit && n < 64) {
    snprintf(pool[n], sizeof pool[n], "%s", s);
    hit = pool[n++];
  }
  pthread_mutex_unlock(&mu);
  return hit;
}

static void r_out(rd *r, analysis_out *m) {
  char text[128];
  m->done = (int)r_i64(r);
  r_str(r, text, sizeof text);
  m->label = intern(text);
  m->smin = r_f64(r);
  m->smax = r_f64(r);
  int nb = r_count(r, 100000);
  if (nb > 0 && !(m->br = calloc((size_t)nb, sizeof *m->br))) r->bad = 1;
  if (m->br) m->nbranch = nb;
  for (int b = 0; b < m->nbranch && !r->bad; b++) r_branch(r, &m->br[b]);
  int ni = r_count(r, 1000000);
  if (ni > 0 && !(m->iv = calloc((size_t)ni, sizeof *m->iv))) r->bad = 1;
  if (m->iv) m->ninterval = ni;
  for (int i = 0; i < m->ninterval && !r->bad; i++) {
    m->iv[i].branch = (int)r_i64(r);
    m->iv[i].cls = (int)r_i64(r);
    m->iv[i].from = r_f64(r);
    m->iv[i].to = r_f64(r);
  }
  int ne = r_count(r, 1000000);
  if (ne > 0 && !(m->ev = calloc((size_t)ne, sizeof *m->ev))) r->bad = 1;
  if (m->ev) m->nevent = ne;
  for (int i = 0; i < m->nevent && !r->bad; i++) {
    analysis_event *e = &m->ev[i];
    r_str(r, text, sizeof text);
    e->kind = intern(text);
    e->branch = (int)r_i64(r);
    e->sigma1 = r_f64(r);
    e->a = r_f64(r);
    e->b = r_f64(r);
    e->before = (int)r_i64(r);
    e->after = (int)r_i64(r);
  }
  if (r_i64(r) && m->nevent > 0 && !r->bad && !(m->evorb = calloc((size_t)m->nevent, sizeof *m->evorb))) r->bad = 1;
  for (int i = 0; m->evorb && i < m->nevent && !r->bad; i++) {
    m->evorb[i].ok = (int)r_i64(r);
    for (int k = 0; k < 4; k++) m->evorb[i].y0[k] = r_f64(r);
    for (int k = 0; k < 4; k++) m->evorb[i].mult_re[k] = r_f64(r);
    for (int k = 0; k < 4; k++) m->evorb[i].mult_im[k] = r_f64(r);
  }
  m->nfold = (int)r_i64(r);
  m->nhopf = (int)r_i64(r);
  m->peak_a = r_f64(r);
  m->peak_sigma1 = r_f64(r);
  m->have_gamma = (int)r_i64(r);
  for (int i = 0; i < 4; i++) m->gamma_absmax[i] = r_f64(r);
  m->have_err = (int)r_i64(r);
  m->err_peak_a = r_f64(r);
  m->err_window_a = r_f64(r);
  m->err_fold = r_f64(r);
  m->slope_peak_a = r_f64(r);
  m->slope_fold = r_f64(r);
  m->slope_f[0] = r_f64(r);
  m->slope_f[1] = r_f64(r);
  r_str(r, m->how, sizeof m->how);
}

static void r_f2p(rd *r, f2p_result *f) {
  f->param = (f2p_param)r_i64(r);
  int nc = r_count(r, 100000);
  if (nc > 0 && !(f->c = calloc((size_t)nc, sizeof *f->c))) r->bad = 1;
  if (f->c) f->ncurve = nc;
  for (int i = 0; i < f->ncurve && !r->bad; i++) {
    f2p_curve *c = &f->c[i];
    c->kind = (f2p_kind)r_i64(r);
    c->param = (f2p_param)r_i64(r);
    int np = r_count(r, 100000000);
    size_t n = (size_t)np;
    c->sigma1 = malloc(sizeof(double) * 5 * (n ? n : 1) + sizeof(int) * (n ? n : 1));
    if (!c->sigma1) {
      r->bad = 1;
      break;
    }
    c->np = np;
    c->q = c->sigma1 + n;
    c->amp_xi = c->q + n;
    c->amp_th = c->amp_xi + n;
    c->angle = c->amp_th + n;
    c->neutral = (int *)(void *)(c->angle + n);
    if (n && (fread(c->sigma1, sizeof(double), 5 * n, r->fp) != 5 * n ||
              fread(c->neutral, sizeof(int), n, r->fp) != n))
      r->bad = 1;
    c->stop[0] = (cont_stop)r_i64(r);
    c->stop[1] = (cont_stop)r_i64(r);
  }
  int nu = r_count(r, 100000);
  if (nu > 0 && !(f->cusp = calloc((size_t)nu, sizeof *f->cusp))) r->bad = 1;
  if (f->cusp) f->ncusp = nu, f->cuspcap = (size_t)nu;
  for (int i = 0; i < f->ncusp && !r->bad; i++) {
    f2p_cusp *u = &f->cusp[i];
    u->sigma1 = r_f64(r);
    u->q = r_f64(r);
    u->amp_xi = r_f64(r);
    u->amp_th = r_f64(r);
    u->curve = (int)r_i64(r);
  }
  f->seconds = r_f64(r);
}

int res_load(const char *path, cp_traj *t, cp_sim_stats *st, analysis_result *an, int *have_an) {
  memset(t, 0, sizeof *t);
  memset(st, 0, sizeof *st);
  memset(an, 0, sizeof *an);
  *have_an = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) return 0;
  rd r = {fp, 0};
  char magic[sizeof MAGIC];
  if (fread(magic, 1, sizeof MAGIC - 1, fp) != sizeof MAGIC - 1 || memcmp(magic, MAGIC, sizeof MAGIC - 1))
    r.bad = 1;
  if (r_u64(&r) != 0x0102030405060708ULL || r_u64(&r) != (sizeof(double) | sizeof(long) << 8 | sizeof(int) << 16))
    r.bad = 1;
  uint64_t n;
  t->tau = r_arr(&r, &n);
  t->n = (size_t)n;
  t->y = r_arr_n(&r, 4 * n);
  long *sl[5] = {&st->nsteps, &st->nrhs, &st->njac, &st->netf, &st->nncf};
  for (int i = 0; i < 5; i++) *sl[i] = (long)r_i64(&r);
  st->hlast = r_f64(&r);
  st->seconds = r_f64(&r);
  uint64_t ha = r_u64(&r);
  if (ha == 1 && !r.bad) {
    if (fread(&an->sf, sizeof an->sf, 1, fp) != 1) r.bad = 1;
    an->eps = r_f64(&r);
    an->mms_tau = r_arr(&r, &n);
    an->n_mms = (size_t)n;
    an->mms_xi = r_arr_n(&r, n);
    an->mms_th = r_arr_n(&r, n);
    an->mms_err_xi = r_f64(&r);
    an->mms_err_th = r_f64(&r);
    for (int k = 0; k < 2 && !r.bad; k++) {
      analysis_history *h = &an->hist[k];
      h->tau = r_arr(&r, &n);
      h->n = (size_t)n;
      h->u = r_arr_n(&r, 4 * n);
      h->delta = r_arr_n(&r, n);
      h->gamma = r_arr_n(&r, n);
      h->ok = (int)r_i64(&r);
      r_str(&r, h->err, sizeof h->err);
    }
    if (r_i64(&r) != ANALYSIS_NMETHOD) r.bad = 1; /* another program's method list */
    for (int m = 0; m < ANALYSIS_NMETHOD && !r.bad; m++) r_out(&r, &an->out[m]);
    an->hb_H = (int)r_i64(&r);
    if (!r.bad) r_f2p(&r, &an->fold2p);
    an->nwarn = r_count(&r, ANALYSIS_MAX_WARN);
    for (int i = 0; i < an->nwarn && !r.bad; i++) r_str(&r, an->warn[i], sizeof an->warn[i]);
    an->seconds = r_f64(&r);
    *have_an = 1;
  } else if (ha != 0) {
    r.bad = 1;
  }
  if (!r.bad && (fread(magic, 1, sizeof MAGIC - 1, fp) != sizeof MAGIC - 1 ||
                 memcmp(magic, MAGIC, sizeof MAGIC - 1) || fgetc(fp) != EOF))
    r.bad = 1;
  fclose(fp);
  if (r.bad) {
    traj_free(t);
    analysis_result_free(an);
    *have_an = 0;
    return 0;
  }
  return 1;
}

/* ---- the store ------------------------------------------------------------- */

/* Sections whose keys only shape pictures and pages, never the stored
 * simulation and analysis results: left out of the key, so that editing a
 * figure or animation option reuses every stored case. */
static int key_section_stored(const char *section) {
  return strcmp(section, "animation") != 0 && strcmp(section, "figures") != 0 && strcmp(section, "paper_figures") != 0;
}

int res_case_canon(const cp_case *c, cp_str *s) {
  /* what the stored files name (meta.json: case, group, source) and where they live */
  int bad = str_addf(s, "name=%s\ngroup=%s\nsource=%s\noutput=%s\n", c->name, c->group, c->source, c->outdir) != 0;
  /* the parameters as integrated (the form they were given in and both sets) */
  const cp_params *P = &c->par;
  bad |= str_addf(s, "given=%d physical=%d\npar=%a %a %a %a %a %a %a\n", (int)c->given, c->physical, P->mu, P->alpha,
                  P->K, P->c1, P->c2, P->f, P->p) != 0;
  const cp_physical *Q = &c->phys;
  if (c->physical)
    bad |= str_addf(s, "phys=%a %a %a %a %a %a %a %a %a\n", Q->M, Q->m, Q->l, Q->k, Q->b1, Q->b2, Q->F, Q->Omega,
                    Q->g) != 0;
  /* every other key of the table that the simulation or analysis reads, resolved (defaults included) */
  size_t nk = 0;
  const cp_keydef *K = case_keys(&nk);
  for (size_t i = 0; i < nk && !bad; i++) {
    const cp_keydef *k = &K[i];
    if ((k->flags & CP_KF_PARAM) || !key_section_stored(k->section) || (k->section[0] == '\0' && k->type == CP_KEY_STR))
      continue; /* parameters above; top-level texts are titles and labels, output above */
    const char *f = (const char *)c + k->off;
    bad |= str_addf(s, "%s.%s=", k->section, k->key) != 0;
    switch (k->type) {
      case CP_KEY_NUM: bad |= str_addf(s, "%a", *(const double *)(const void *)f) != 0; break;
      case CP_KEY_INT:
        bad |= str_addf(s, "%ld", k->size == sizeof(long) ? *(const long *)(const void *)f
                                                          : (long)*(const int *)(const void *)f) != 0;
        break;
      case CP_KEY_BOOL:
      case CP_KEY_ENUM: bad |= str_addf(s, "%d", *(const int *)(const void *)f) != 0; break;
      case CP_KEY_STR: bad |= str_addf(s, "%.*s", (int)k->size, f) != 0; break;
      case CP_KEY_LIST:
        for (int j = 0; j < k->nmax; j++)
          bad |= str_addf(s, "%s%a", j ? " " : "", ((const double *)(const void *)f)[j]) != 0;
        break;
    }
    bad |= str_add(s, "\n") != 0;
  }
  return bad ? -1 : 0;
}

void res_case_key(const char *program_id, const cp_group *g, const cp_case *c, char out[65]) {
  (void)g; /* not the file's bytes: an edit elsewhere in it leaves this case's key */
  cp_str s = {0};
  if (str_addf(&s, "cartpend-store 2\n%s\n", program_id ? program_id : "") != 0 || res_case_canon(c, &s) != 0) {
    /* out of memory: a key nothing matches, so the case is computed */
    str_free(&s);
    snprintf(out, 65, "%064d", 0);
    return;
  }
  fs_sha256_hex(s.s, s.len, out);
  str_free(&s);
}

int res_entry_path(cp_str *out, const char *root, const char *key) {
  str_clear(out);
  return str_addf(out, "%s/" RES_DIR "/%s", root, key);
}

int res_tmp_path(cp_str *out, const char *root) {
  static atomic_int seq;
  char host[256] = "host";
  if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "host");
  host[sizeof host - 1] = '\0';
  for (char *p = host; *p; p++)
    if (*p == '/' || *p == '.') *p = '_';
  str_clear(out);
  return str_addf(out, "%s/" RES_DIR "/.tmp.%s.%ld.%d", root, host, (long)getpid(),
                  atomic_fetch_add(&seq, 1));
}

int res_publish(const char *tmp, const char *final, char *err, size_t errsz) {
  if (rename(tmp, final) == 0) return 0;
  int e = errno;
  if ((e == EEXIST || e == ENOTEMPTY) && fs_exists(final)) {
    /* another shard published the same case first: keep theirs */
    fs_remove_tree(tmp);
    return 0;
  }
  cp_errf(err, errsz, "rename %s -> %s: %s", tmp, final, strerror(e));
  fs_remove_tree(tmp);
  return -1;
}
