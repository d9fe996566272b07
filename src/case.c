/* case.c: checked case-file text -> cp_group of read-only cp_case.
 *
 * The libyaml document (its nodes keep line/column marks) is walked against
 * the key table (case_keys.c) once per sweep combination, so every case is
 * built from the defaults by the same code; the parameter form is resolved,
 * then the cross-key checks of case_check.c run.  case_read.c has bounded
 * the bytes and the YAML shape before this sees them. */
#include "case.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "case_int.h"
#include "fs.h"
#include "log.h"

#define KEYS CP_KEYS
#define NKEYS CP_NKEYS
#define SECTIONS CP_SECTIONS
#define NSECTIONS CP_NSECTIONS

/* ---- the walk ---------------------------------------------------------- */

int walk_fail(walk *w, yaml_mark_t m, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cp_errf(w->err, w->errsz, "%s:%lu:%lu: %s", w->path, (unsigned long)m.line + 1, (unsigned long)m.column + 1, msg);
  return -1;
}

yaml_mark_t walk_mark(const walk *w, const char *section, const char *key) {
  const cp_keydef *k = key_find(section, key);
  if (k && w->have[k - KEYS]) return w->mark[k - KEYS];
  for (size_t i = 0; i < NSECTIONS; i++)
    if (!strcmp(SECTIONS[i], section)) return w->smark[i];
  return (yaml_mark_t){0, 0, 0};
}

static const char *scalar(yaml_node_t *n) { return (const char *)n->data.scalar.value; }

/* Levenshtein distance, for did-you-mean suggestions. */
static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  size_t row[64];
  if (lb >= 63 || la > 200) return 99;
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t prev = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t cur = row[j];
      size_t sub = prev + (tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]) ? 0 : 1);
      size_t del = row[j] + 1, ins = row[j - 1] + 1;
      row[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
      prev = cur;
    }
  }
  return row[lb];
}

static const char *suggest(const char *section, const char *key) {
  const char *best = NULL;
  size_t bestd = 3;
  for (size_t i = 0; i < NKEYS; i++) {
    if (strcmp(KEYS[i].section, section) != 0) continue;
    size_t d = edit_distance(key, KEYS[i].key);
    if (d < bestd) bestd = d, best = KEYS[i].key;
  }
  if (section[0] == '\0') {
    for (size_t i = 0; i < NSECTIONS; i++) {
      size_t d = edit_distance(key, SECTIONS[i]);
      if (d < bestd) bestd = d, best = SECTIONS[i];
    }
  }
  return best;
}

/* A finite number within the row's bounds. */
static int parse_number(walk *w, yaml_node_t *n, const cp_keydef *k, double *out) {
  const char *key = k->key;
  if (n->type != YAML_SCALAR_NODE) return walk_fail(w, n->start_mark, "'%s': expected a number", key);
  const char *s = scalar(n);
  if (s[0] == '\0') return walk_fail(w, n->start_mark, "'%s': missing value", key);
  /* YAML 1.1 spells non-finite values .nan / .inf / -.inf */
  const char *t = (s[0] == '-' || s[0] == '+') ? s + 1 : s;
  if (!strcasecmp(t, ".nan") || !strcasecmp(t, ".inf") || !strcasecmp(t, "nan") || !strcasecmp(t, "inf") ||
      !strcasecmp(t, "infinity"))
    return walk_fail(w, n->start_mark, "'%s': value must be finite, got '%.40s'", key, s);
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  while (end && isspace((unsigned char)*end)) end++;
  if (end == s || (end && *end != '\0'))
    return walk_fail(w, n->start_mark, "'%s': expected a number, got '%.40s'", key, s);
  if (!isfinite(v)) return walk_fail(w, n->start_mark, "'%s': value must be finite, got '%.40s'", key, s);
  if (errno == ERANGE && fabs(v) > 1.0) return walk_fail(w, n->start_mark, "'%s': value out of range: '%.40s'", key, s);
  if (k->type == CP_KEY_INT && v != floor(v))
    return walk_fail(w, n->start_mark, "'%s': expected an integer, got %g", key, v);
  char msg[160];
  if (key_check_value(k, v, msg, sizeof msg) != 0) return walk_fail(w, n->start_mark, "'%s': %s", key, msg);
  *out = v;
  return 0;
}

static int parse_bool(walk *w, yaml_node_t *n, const char *key, int *out) {
  if (n->type == YAML_SCALAR_NODE) {
    const char *s = scalar(n);
    if (!strcmp(s, "true") || !strcmp(s, "yes") || !strcmp(s, "on")) return *out = 1, 0;
    if (!strcmp(s, "false") || !strcmp(s, "no") || !strcmp(s, "off")) return *out = 0, 0;
  }
  return walk_fail(w, n->start_mark, "'%s': expected true or false", key);
}

/* The word's value, or an error listing the words. */
static int parse_word(walk *w, yaml_node_t *n, const cp_keydef *k, const char *s, int *value) {
  char msg[200];
  if (key_check_word(k, s, value, msg, sizeof msg) != 0) return walk_fail(w, n->start_mark, "'%s': %s", k->key, msg);
  return 0;
}

/* The node to use for a scalar key: the node itself, or the chosen element
 * of a sweep list (registered in the first walk). */
static int pick(walk *w, yaml_node_t *n, const cp_keydef *k, yaml_node_t **out) {
  if (n->type != YAML_SEQUENCE_NODE || !(k->flags & CP_KF_SWEEP)) {
    *out = n;
    return 0;
  }
  int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
  if (count == 0) return walk_fail(w, n->start_mark, "'%s': empty sweep list", k->key);
  int idx = -1;
  for (int i = 0; i < w->nsweep; i++)
    if (w->sweeps[i].node == n) idx = i;
  if (idx < 0) {
    if (!w->discovering) return walk_fail(w, n->start_mark, "'%s': internal: unknown sweep", k->key);
    if (w->nsweep >= MAX_SWEEPS) return walk_fail(w, n->start_mark, "'%s': at most %d sweep keys per file", k->key, MAX_SWEEPS);
    idx = w->nsweep++;
    sweep *s = &w->sweeps[idx];
    s->node = n;
    s->k = k;
    s->count = count;
    snprintf(s->key, sizeof s->key, "%s%s%s", k->section, k->section[0] ? "." : "", k->key);
    w->choice[idx] = 0;
    /* every value is checked once, in the first walk */
    for (int i = 0; i < count; i++) {
      yaml_node_t *it = yaml_document_get_node(w->doc, n->data.sequence.items.start[i]);
      if (!it || it->type != YAML_SCALAR_NODE)
        return walk_fail(w, it ? it->start_mark : n->start_mark, "'%s': sweep values must be %s", k->key,
                    k->type == CP_KEY_ENUM ? "words" : "numbers");
    }
  }
  yaml_node_t *item = yaml_document_get_node(w->doc, n->data.sequence.items.start[w->choice[idx]]);
  if (!item || item->type != YAML_SCALAR_NODE) return walk_fail(w, n->start_mark, "'%s': sweep values must be scalars", k->key);
  *out = item;
  return 0;
}

static int parse_list(walk *w, yaml_node_t *n, const cp_keydef *k, cp_case *c) {
  if (n->type != YAML_SEQUENCE_NODE)
    return walk_fail(w, n->start_mark, "'%s': expected a list of %s%d numbers", k->key,
                     k->nmin < k->nmax ? "up to " : "", k->nmax);
  int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
  if (count < k->nmin || count > k->nmax) {
    if (k->nmin == k->nmax) return walk_fail(w, n->start_mark, "'%s': expected %d numbers, got %d", k->key, k->nmax, count);
    if (k->nmin == 0) return walk_fail(w, n->start_mark, "'%s': expected at most %d numbers, got %d", k->key, k->nmax, count);
    return walk_fail(w, n->start_mark, "'%s': expected %d to %d numbers, got %d", k->key, k->nmin, k->nmax, count);
  }
  double *dst = (double *)(void *)((char *)c + k->off);
  for (int i = 0; i < count; i++) {
    yaml_node_t *it = yaml_document_get_node(w->doc, n->data.sequence.items.start[i]);
    if (!it || parse_number(w, it, k, &dst[i]) != 0) return -1;
  }
  if (k->nmin < k->nmax) *(int *)(void *)((char *)c + k->cnt_off) = count;
  return 0;
}

/* CP_KF_CSV: a non-empty comma list of the row's words */
static int check_csv(walk *w, yaml_node_t *n, const cp_keydef *k, const char *s) {
  char msg[200];
  if (key_check_csv(k, s, msg, sizeof msg) != 0) return walk_fail(w, n->start_mark, "'%s': %s", k->key, msg);
  return 0;
}

/* CP_KF_CASES: first, all, none, auto or case indices */
static int check_cases(walk *w, yaml_node_t *n, const cp_keydef *k, const char *s) {
  char msg[200];
  int mx;
  if (case_sel_check(s, &mx, msg, sizeof msg) != 0) return walk_fail(w, n->start_mark, "'%s': %s", k->key, msg);
  return 0;
}

/* CP_KF_CASES given as a YAML list of indices: kept as their comma list */
static int set_cases_list(walk *w, yaml_node_t *n, const cp_keydef *k, char *f) {
  size_t used = 0;
  f[0] = '\0';
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
    yaml_node_t *e = yaml_document_get_node(w->doc, *it);
    if (!e || e->type != YAML_SCALAR_NODE) return walk_fail(w, e ? e->start_mark : n->start_mark, "'%s': expected case indices", k->key);
    int np = snprintf(f + used, k->size - used, "%s%s", used ? "," : "", scalar(e));
    if (np < 0 || used + (size_t)np >= k->size)
      return walk_fail(w, n->start_mark, "'%s': longer than %zu bytes", k->key, k->size - 1);
    used += (size_t)np;
  }
  if (used == 0) return walk_fail(w, n->start_mark, "'%s': empty case list", k->key);
  return check_cases(w, n, k, f);
}

static int set_key(walk *w, cp_case *c, const cp_keydef *k, yaml_node_t *val) {
  char *f = (char *)c + k->off;
  yaml_node_t *n = val;
  if (k->type == CP_KEY_LIST) return parse_list(w, val, k, c);
  if (pick(w, val, k, &n) != 0) return -1;
  if (n->type == YAML_MAPPING_NODE) return walk_fail(w, n->start_mark, "'%s': expected a value, got a mapping", k->key);
  switch (k->type) {
    case CP_KEY_NUM: {
      double v;
      if (parse_number(w, n, k, &v) != 0) return -1;
      if (k->flags & CP_KF_PARAM) {
        w->ps.v[k->param] = v;
        w->ps.have[k->param] = 1;
        w->ps.mark[k->param] = n->start_mark;
      } else {
        *(double *)(void *)f = v;
      }
      return 0;
    }
    case CP_KEY_INT: {
      double v;
      if (parse_number(w, n, k, &v) != 0) return -1;
      if (k->size == sizeof(long)) *(long *)(void *)f = (long)v;
      else *(int *)(void *)f = (int)v;
      return 0;
    }
    case CP_KEY_BOOL: return parse_bool(w, n, k->key, (int *)(void *)f);
    case CP_KEY_ENUM:
      if (n->type != YAML_SCALAR_NODE) return walk_fail(w, n->start_mark, "'%s': expected a word", k->key);
      return parse_word(w, n, k, scalar(n), (int *)(void *)f);
    case CP_KEY_STR: {
      if ((k->flags & CP_KF_CASES) && n->type == YAML_SEQUENCE_NODE) return set_cases_list(w, n, k, f);
      if (n->type != YAML_SCALAR_NODE) return walk_fail(w, n->start_mark, "'%s': expected a string", k->key);
      const char *s = scalar(n);
      if (n->data.scalar.length >= k->size)
        return walk_fail(w, n->start_mark, "'%s': longer than %zu bytes", k->key, k->size - 1);
      int v;
      if (k->words && !(k->flags & CP_KF_CSV) && parse_word(w, n, k, s, &v) != 0) return -1;
      if (k->words && (k->flags & CP_KF_CSV) && check_csv(w, n, k, s) != 0) return -1;
      if ((k->flags & CP_KF_CASES) && check_cases(w, n, k, s) != 0) return -1;
      memcpy(f, s, n->data.scalar.length + 1);
      return 0;
    }
    case CP_KEY_LIST: break;
  }
  return 0;
}

static int walk_mapping(walk *w, cp_case *c, yaml_node_t *map, const char *section) {
  unsigned char seen[NKEYS_MAX], sseen[NSECTIONS_MAX];
  memset(seen, 0, sizeof seen);
  memset(sseen, 0, sizeof sseen);
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; pr++) {
    yaml_node_t *kn = yaml_document_get_node(w->doc, pr->key);
    yaml_node_t *vn = yaml_document_get_node(w->doc, pr->value);
    if (!kn || !vn) continue;
    if (kn->type != YAML_SCALAR_NODE) return walk_fail(w, kn->start_mark, "keys must be plain names");
    const char *key = scalar(kn);

    /* a section: recurse */
    int sec = -1;
    if (section[0] == '\0')
      for (size_t i = 0; i < NSECTIONS; i++)
        if (!strcmp(key, SECTIONS[i])) sec = (int)i;
    if (sec >= 0) {
      if (sseen[sec]++) return walk_fail(w, kn->start_mark, "section '%s' given twice", key);
      if (vn->type != YAML_MAPPING_NODE) return walk_fail(w, vn->start_mark, "'%s': expected a mapping of keys", key);
      w->smark[sec] = kn->start_mark;
      if (!strcmp(key, "parameters")) w->have_params = 1;
      if (walk_mapping(w, c, vn, key) != 0) return -1;
      continue;
    }

    const cp_keydef *k = key_find(section, key);
    if (!k) {
      const char *s = suggest(section, key);
      char where[80] = "";
      if (section[0]) snprintf(where, sizeof where, " in '%s'", section);
      if (s) return walk_fail(w, kn->start_mark, "unknown key '%.60s'%s (did you mean '%s'?)", key, where, s);
      return walk_fail(w, kn->start_mark, "unknown key '%.60s'%s", key, where);
    }
    size_t ki = (size_t)(k - KEYS);
    if (seen[ki]++) return walk_fail(w, kn->start_mark, "key '%s' given twice%s%s", key, section[0] ? " in " : "", section);
    if (vn->type == YAML_SCALAR_NODE && scalar(vn)[0] == '\0' && vn->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
      return walk_fail(w, vn->start_mark, "'%s': missing value", key);
    w->have[ki] = 1;
    w->mark[ki] = vn->start_mark;
    if (set_key(w, c, k, vn) != 0) return -1;
  }
  return 0;
}

/* ---- deriving the dimensionless set ------------------------------------ */

static int need(walk *w, int g, const char *name, const char *form) {
  if (w->ps.have[g]) return 0;
  return walk_fail(w, walk_mark(w, "parameters", ""), "missing key '%s' in 'parameters' (needed for the %s form)", name, form);
}

/* a parameter as given, else its default from the table */
static double pv(walk *w, int g) { return w->ps.have[g] ? w->ps.v[g] : param_default(g); }

/* Work out the parameter form from the keys present and fill c->par/phys. */
static int resolve_params(walk *w, cp_case *c) {
  pscratch *ps = &w->ps;
  if (!w->have_params) return walk_fail(w, (yaml_mark_t){0, 0, 0}, "missing section 'parameters'");
  int dimless = ps->have[G_mu] || ps->have[G_alpha] || ps->have[G_K];
  int paper = ps->have[G_omega1] || ps->have[G_omega2];
  int phys = ps->have[G_k] || ps->have[G_l] || ps->have[G_b1] || ps->have[G_b2] || ps->have[G_F];
  if (dimless + paper + phys > 1) {
    /* name one conflicting key, at its line */
    int g = dimless ? (ps->have[G_mu] ? G_mu : ps->have[G_alpha] ? G_alpha : G_K) : G_omega1;
    if (!dimless) g = ps->have[G_omega1] ? G_omega1 : G_omega2;
    return walk_fail(w, ps->mark[g],
                "parameters mix the %s form with the %s form; give one of: physical (M m l k b1 b2 F Omega g), "
                "paper (omega1 omega2 c1 c2 M m f p), dimensionless (mu alpha K c1 c2 f p)",
                dimless ? "dimensionless" : "paper", phys ? "physical" : "paper");
  }
  cp_physical *P = &c->phys;
  memset(P, 0, sizeof *P);
  P->g = pv(w, G_g);
  if (dimless) {
    if (ps->have[G_M] || ps->have[G_m] || ps->have[G_Omega])
      return walk_fail(w, ps->mark[ps->have[G_M] ? G_M : ps->have[G_m] ? G_m : G_Omega],
                  "masses and Omega are not used in the dimensionless form");
    if (need(w, G_mu, "mu", "dimensionless") || need(w, G_alpha, "alpha", "dimensionless") ||
        need(w, G_K, "K", "dimensionless"))
      return -1;
    c->given = CP_GIVEN_DIMLESS;
    c->physical = 0;
    c->par.mu = ps->v[G_mu];
    c->par.alpha = ps->v[G_alpha];
    c->par.K = ps->v[G_K];
    c->par.c1 = pv(w, G_c1);
    c->par.c2 = pv(w, G_c2);
    c->par.f = pv(w, G_f);
    c->par.p = pv(w, G_p);
    if (c->par.mu * c->par.mu * c->par.alpha >= 1.0)
      return walk_fail(w, ps->mark[G_mu], "singular mass matrix: mu^2 alpha = %g >= 1 (the accelerations cannot be solved)",
                  c->par.mu * c->par.mu * c->par.alpha);
    if (fabs(c->par.mu * c->par.alpha - 1.5) > 1e-9)
      case_warn(c, "mu*alpha = %g differs from 3/2: no physical cart-pendulum has these parameters", c->par.mu * c->par.alpha);
    return 0;
  }
  if (need(w, G_M, "M", paper ? "paper" : "physical") || need(w, G_m, "m", paper ? "paper" : "physical")) return -1;
  P->M = ps->v[G_M];
  P->m = ps->v[G_m];
  P->J = P->M + P->m;
  if (paper) {
    if (need(w, G_omega1, "omega1", "paper") || need(w, G_omega2, "omega2", "paper")) return -1;
    if (ps->have[G_p] && ps->have[G_Omega]) return walk_fail(w, ps->mark[G_Omega], "give p or Omega, not both");
    c->given = CP_GIVEN_PAPER;
    P->omega1 = ps->v[G_omega1];
    P->omega2 = ps->v[G_omega2];
    P->l = 3.0 * P->g / (2.0 * P->omega2 * P->omega2);
    P->Ilink = P->m * P->l * P->l / 3.0;
    P->k = P->J * P->omega1 * P->omega1;
    double c1 = pv(w, G_c1), c2 = pv(w, G_c2), f = pv(w, G_f);
    P->b1 = c1 * P->J * P->omega1;
    P->b2 = c2 * P->Ilink * P->omega1;
    P->F = f * P->J * P->l * P->omega1 * P->omega1;
    P->Omega = ps->have[G_Omega] ? ps->v[G_Omega] : pv(w, G_p) * P->omega1;
  } else {
    if (ps->have[G_c1] || ps->have[G_c2] || ps->have[G_f] || ps->have[G_p])
      return walk_fail(w, ps->mark[ps->have[G_c1] ? G_c1 : ps->have[G_c2] ? G_c2 : ps->have[G_f] ? G_f : G_p],
                  "dimensionless keys (c1 c2 f p) cannot be mixed with the physical form (use b1 b2 F Omega)");
    if (need(w, G_l, "l", "physical") || need(w, G_k, "k", "physical")) return -1;
    c->given = CP_GIVEN_PHYSICAL;
    P->l = ps->v[G_l];
    P->k = ps->v[G_k];
    P->b1 = pv(w, G_b1);
    P->b2 = pv(w, G_b2);
    P->F = pv(w, G_F);
    P->Ilink = P->m * P->l * P->l / 3.0;
    P->omega1 = sqrt(P->k / P->J);
    P->omega2 = sqrt(3.0 * P->g / (2.0 * P->l));
    P->Omega = (ps->have[G_Omega] ? ps->v[G_Omega] : P->omega1);
  }
  c->physical = 1;
  return case_derive(c, w->err, w->errsz);
}

int case_derive(cp_case *c, char *err, size_t errsz) {
  if (!c->physical) return 0;
  cp_physical *P = &c->phys;
  if (!(P->M > 0 && P->m > 0 && P->l > 0 && P->k > 0 && P->g > 0)) {
    snprintf(err, errsz, "%s: physical parameters must be positive", c->source);
    return -1;
  }
  P->J = P->M + P->m;
  P->Ilink = P->m * P->l * P->l / 3.0;
  P->omega1 = sqrt(P->k / P->J);
  P->omega2 = sqrt(3.0 * P->g / (2.0 * P->l));
  /* eq. (5), with the misprints read as in docs/theory.md §1: alpha = J l^2 / I = 3J/m */
  c->par.mu = P->m / (2.0 * P->J);
  c->par.alpha = P->J * P->l * P->l / P->Ilink;
  c->par.K = P->omega2 / P->omega1;
  c->par.c1 = P->b1 / (P->J * P->omega1);
  c->par.c2 = P->b2 / (P->Ilink * P->omega1);
  c->par.f = P->F / (P->J * P->l * P->omega1 * P->omega1);
  c->par.p = P->Omega / P->omega1;
  return 0;
}

void case_scalings(const cp_case *c, cp_scalings *s) {
  memset(s, 0, sizeof *s);
  const cp_params *P = &c->par;
  /* eps: the case's choice, else mu (the coupling's order in (10)) */
  s->eps = c->analysis.eps > 0 ? c->analysis.eps : P->mu;
  if (s->eps > 0) {
    s->c1h = P->c1 / s->eps;
    s->c2h = P->c2 / s->eps;
    s->muh = P->mu / s->eps;
    s->fh = P->f / (s->eps * s->eps);
  }
  s->coupling = P->mu * P->alpha;
  s->sigma2_mismatch = fabs(1.0 - P->K - c->analysis.sigma2);
  if (model_linear_freqs(P, s->w_lin) != 0) s->w_lin[0] = s->w_lin[1] = NAN;
}



/* ---- names and folders ------------------------------------------------- */

static void sanitize(char *s) {
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '-' || *s == '_' || *s == '=' || *s == '.')) *s = '_';
}

/* A readable legend label for a swept key (Unicode for the figures). */
static void sweep_label(char *out, size_t n, const char *key, const char *text) {
  static const struct { const char *key, *sym, *unit; } L[] = {
      {"omega1", "ω₁", " s⁻¹"}, {"omega2", "ω₂", " s⁻¹"}, {"c1", "c₁", ""}, {"c2", "c₂", ""},
      {"mu", "μ", ""},          {"alpha", "α", ""},      {"K", "K", ""},   {"f", "f", ""},
      {"p", "p", ""},           {"sigma2", "σ₂", ""},     {"M", "M", " kg"}, {"m", "m", " kg"},
      {"l", "l", " m"},         {"k", "k", " N/m"},      {"b1", "b₁", " N s/m"}, {"b2", "b₂", " N m s"},
      {"F", "F*", " N"},        {"Omega", "Ω", " rad/s"}, {"theta", "θ(0)", " rad"}, {"xi", "ξ(0)", ""},
  };
  for (size_t i = 0; i < sizeof L / sizeof L[0]; i++)
    if (!strcmp(L[i].key, key)) {
      snprintf(out, n, "%s = %s%s", L[i].sym, text, L[i].unit);
      return;
    }
  snprintf(out, n, "%s = %s", key, text);
}

/* The shortest %g that reads back as v: 2.5 stays "2.5", 2.500001 keeps
 * its digits (so distinct values never share a case name). */
static void shortest_g(char *out, size_t n, double v) {
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(out, n, "%.*g", prec, v);
    if (strtod(out, NULL) == v) return;
  }
}

/* ---- loading ----------------------------------------------------------- */

/* cases held by loaded groups, all together (each ~15 kB) */
static atomic_long run_cases;

static int build_case(walk *w, cp_case *c, const char *path, const char *base) {
  case_defaults(c);
  memset(&w->ps, 0, sizeof w->ps);
  memset(w->have, 0, sizeof w->have);
  memset(w->smark, 0, sizeof w->smark);
  w->have_params = 0;
  snprintf(c->source, sizeof c->source, "%s", path);
  yaml_node_t *root = yaml_document_get_root_node(w->doc);
  if (!root) return walk_fail(w, (yaml_mark_t){0, 0, 0}, "empty case file");
  if (root->type != YAML_MAPPING_NODE) return walk_fail(w, root->start_mark, "a case file is a mapping of keys");
  if (walk_mapping(w, c, root, "") != 0) return -1;
  if (resolve_params(w, c) != 0) return -1;
  if (c->rtol < 1e-14) case_warn(c, "rtol = %g is below what double precision supports; results limited by round-off", c->rtol);

  /* the name: given, else the file's; it becomes a folder and a page */
  const cp_keydef *kn = key_find("", "name"), *ko = key_find("", "output");
  yaml_mark_t nm = w->have[kn - KEYS] ? w->mark[kn - KEYS] : (yaml_mark_t){0, 0, 0};
  if (c->name[0] == '\0') snprintf(c->name, sizeof c->name, "%s", base);
  sanitize(c->name);
  if (walk_check_name(w, c->name, nm, w->have[kn - KEYS] ? "" : " (from the file name)") != 0) return -1;
  snprintf(c->group, sizeof c->group, "%s", c->name);
  c->name_line = (unsigned long)nm.line + 1;
  c->name_col = (unsigned long)nm.column + 1;
  if (c->outdir[0]) {
    yaml_mark_t om = w->mark[ko - KEYS];
    if (walk_check_output(w, c->outdir, om) != 0) return -1;
    c->name_line = (unsigned long)om.line + 1;
    c->name_col = (unsigned long)om.column + 1;
  }
  return walk_check_case(w, c, root);
}

static void base_name(const char *path, char *out, size_t n) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(out, n, "%s", b);
  char *dot = strrchr(out, '.');
  if (dot && dot != out) *dot = '\0';
}

static int cmp_name(const void *a, const void *b) {
  return strcmp((*(const cp_case *const *)a)->name, (*(const cp_case *const *)b)->name);
}

/* Name and label of a swept case, from the chosen values. */
static int name_swept(walk *w, cp_case *c) {
  char label[CP_NAME_MAX] = "";
  for (int i = 0; i < w->nsweep; i++) {
    yaml_node_t *it = yaml_document_get_node(w->doc, w->sweeps[i].node->data.sequence.items.start[w->choice[i]]);
    const cp_keydef *k = w->sweeps[i].k;
    char text[64], lab[96];
    double v = 0;
    if (k->type == CP_KEY_ENUM) {
      int e = 0;
      for (int j = 0; k->words[j].word; j++)
        if (!strcmp(k->words[j].word, scalar(it))) e = k->words[j].value;
      v = e;
      snprintf(text, sizeof text, "%.60s", scalar(it));
    } else {
      v = strtod(scalar(it), NULL);
      shortest_g(text, sizeof text, v);
    }
    size_t nl = strlen(c->name);
    int np = snprintf(c->name + nl, sizeof c->name - nl, "-%s=%s", k->key, text);
    if (np < 0 || nl + (size_t)np > CP_NAME_LEN_MAX)
      return walk_fail(w, w->sweeps[i].node->start_mark, "case name '%s-%s=%s...' longer than %d bytes; shorten 'name'",
                  c->group, k->key, text, CP_NAME_LEN_MAX);
    sweep_label(lab, sizeof lab, k->key, text);
    size_t ll = strlen(label);
    snprintf(label + ll, sizeof label - ll, "%s%s", ll ? ", " : "", lab);
    if (i < CP_STUDY_KEYS) {
      snprintf(c->sweep_keys[i], sizeof c->sweep_keys[i], "%s", w->sweeps[i].key);
      c->sweep_values[i] = v;
    }
    c->nsweep = w->nsweep;
    if (i == 0) {
      snprintf(c->sweep_key, sizeof c->sweep_key, "%s", w->sweeps[i].key);
      c->sweep_value = v;
      if (k->type == CP_KEY_ENUM) snprintf(c->sweep_text, sizeof c->sweep_text, "%s", text);
    }
  }
  sanitize(c->name);
  if (c->label[0] == '\0') snprintf(c->label, sizeof c->label, "%s", label[0] ? label : c->name);
  return 0;
}

int case_load(const char *path, cp_group *g, char *err, size_t errsz) {
  memset(g, 0, sizeof *g);
  char *text = NULL;
  size_t len = 0;
  if (case_read_file(path, &text, &len, err, errsz) != 0) return -1;
  int rc = case_load_buffer(path, text, len, g, err, errsz);
  free(text);
  return rc;
}

int case_load_buffer(const char *path, const char *text, size_t len, cp_group *g, char *err, size_t errsz) {
  memset(g, 0, sizeof *g);
  if (NKEYS > NKEYS_MAX || NSECTIONS > NSECTIONS_MAX) {
    cp_errf(err, errsz, "%s: internal: key table larger than NKEYS_MAX", path);
    return -1;
  }
  if (len > (size_t)CP_CASE_MAX_BYTES) {
    cp_errf(err, errsz, "%s:1:1: %zu bytes exceed the limit of %ld bytes", path, len, (long)CP_CASE_MAX_BYTES);
    return -1;
  }
  if (case_check_text(path, text, len, err, errsz) != 0) return -1;

  yaml_parser_t parser;
  yaml_document_t doc;
  int rc = -1, have_doc = 0;
  cp_case probe, **order = NULL;
  if (!yaml_parser_initialize(&parser)) {
    cp_errf(err, errsz, "%s: yaml_parser_initialize failed", path);
    return -1;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  if (!yaml_parser_load(&parser, &doc)) {
    case_yaml_error(&parser, path, text, len, err, errsz);
    goto done;
  }
  have_doc = 1;

  walk w;
  memset(&w, 0, sizeof w);
  w.path = path;
  w.doc = &doc;
  w.err = err;
  w.errsz = errsz;
  char base[CP_NAME_MAX];
  base_name(path, base, sizeof base);

  /* first walk: validate and discover sweeps */
  w.discovering = 1;
  if (build_case(&w, &probe, path, base) != 0) goto done;
  w.discovering = 0;

  /* the product of the sweep lengths, capped before anything is allocated */
  long total = 1;
  for (int i = 0; i < w.nsweep; i++) {
    total *= w.sweeps[i].count; /* both <= CP_CASE_MAX_NODES: no overflow in a long */
    if (total > CP_GROUP_MAX_CASES) {
      walk_fail(&w, w.sweeps[i].node->start_mark, "'%s': the sweep expands to more than %d cases (limit per file)",
           w.sweeps[i].k->key, CP_GROUP_MAX_CASES);
      goto done;
    }
  }
  if (atomic_fetch_add(&run_cases, total) + total > CP_RUN_MAX_CASES) {
    atomic_fetch_sub(&run_cases, total);
    walk_fail(&w, w.nsweep ? w.sweeps[0].node->start_mark : (yaml_mark_t){0, 0, 0},
         "more than %d cases loaded at once (all case files together)", CP_RUN_MAX_CASES);
    goto done;
  }
  g->counted = total;
  g->cases = calloc((size_t)total, sizeof(cp_case));
  order = calloc((size_t)total, sizeof *order);
  if (!g->cases || !order) {
    walk_fail(&w, (yaml_mark_t){0, 0, 0}, "out of memory for %ld cases", total);
    goto done;
  }
  snprintf(g->name, sizeof g->name, "%s", probe.name);
  snprintf(g->path, sizeof g->path, "%s", path);
  fs_sha256_hex(text, len, g->sha256);

  for (long idx = 0; idx < total; idx++) {
    long r = idx;
    for (int i = w.nsweep - 1; i >= 0; i--) {
      w.choice[i] = (int)(r % w.sweeps[i].count);
      r /= w.sweeps[i].count;
    }
    cp_case *c = &g->cases[idx];
    if (build_case(&w, c, path, base) != 0 || name_swept(&w, c) != 0) goto done;
    snprintf(c->group, sizeof c->group, "%s", probe.name);
    /* the folder: output (a sweep: one sub-folder per case), else the name */
    if (c->outdir[0] && total > 1) {
      size_t ol = strlen(c->outdir);
      if (ol + 1 + strlen(c->name) >= sizeof c->outdir) {
        walk_fail(&w, w.mark[key_find("", "output") - KEYS], "'output': path too long");
        goto done;
      }
      snprintf(c->outdir + ol, sizeof c->outdir - ol, "/%s", c->name);
    } else if (!c->outdir[0]) {
      memcpy(c->outdir, c->name, sizeof c->name);
    }
    order[idx] = c;
    c->index = (int)idx;
    c->ngroup = (int)total;
    g->ncase++;
  }
  /* a case selection lists cases of this group only */
  for (size_t i = 0; i < NKEYS; i++) {
    if (!(KEYS[i].flags & CP_KF_CASES) || !w.have[i]) continue;
    int mx;
    char msg[200];
    const char *sel = (const char *)g->cases + KEYS[i].off;
    if (case_sel_check(sel, &mx, msg, sizeof msg) == 0 && mx >= total) {
      walk_fail(&w, w.mark[i], "'%s': case %d does not exist (the file has %ld case%s, 0 to %ld)", KEYS[i].key, mx, total,
                total == 1 ? "" : "s", total - 1);
      goto done;
    }
  }

  /* two sweep values, one name (e.g. a value listed twice) */
  qsort(order, (size_t)total, sizeof *order, cmp_name);
  for (long i = 1; i < total; i++)
    if (!strcmp(order[i]->name, order[i - 1]->name)) {
      walk_fail(&w, w.sweeps[0].node->start_mark, "two sweep values give the same case '%s'", order[i]->name);
      goto done;
    }
  rc = 0;

done:
  free(order);
  if (rc != 0) group_free(g);
  if (have_doc) yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  return rc;
}

void group_free(cp_group *g) {
  if (!g) return;
  if (g->counted > 0) atomic_fetch_sub(&run_cases, g->counted);
  free(g->cases);
  memset(g, 0, sizeof *g);
}
