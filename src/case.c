/* case.c: YAML case files (libyaml document API) -> cp_group of cp_case.
 *
 * The file is loaded once into a libyaml document, whose nodes keep their
 * line/column marks, then walked against a key table.  Sweeps (lists given
 * for scalar keys) are found in a first walk and expanded by re-walking the
 * document once per combination, so each case is built from defaults by the
 * same code path. */
#include "case.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "fs.h"

#define MAX_SWEEPS 4
#define MAX_GROUP_CASES 256

/* ---- defaults ---------------------------------------------------------- */

void case_defaults(cp_case *c) {
  memset(c, 0, sizeof *c);
  c->model = CP_MODEL_FULL;
  c->given = CP_GIVEN_DIMLESS;
  c->phys.g = 9.81;
  c->par.p = 1.0;
  c->tau0 = 0.0;
  c->tau1 = 200.0;
  c->dtau = 0.1;
  c->method = CP_METHOD_ADAMS;
  c->rtol = 1e-10;
  c->atol = 1e-12;
  c->max_steps = 500000;

  cp_analysis_opts *a = &c->analysis;
  a->enabled = 1;
  a->sigma1_min = -0.1;
  a->sigma1_max = 0.1;
  a->sigma1_points = 201;
  a->sigma2 = 0.003;
  a->eps = 0.0;
  a->a0 = -1.0; /* <0: from the initial conditions */
  a->b0 = -1.0;
  a->exact = 1; /* the exact periodic responses (shooting + continuation), ~1-2 s a case */
  a->sweeps = 0; /* slow (integration to steady state per sigma1): opt in */
  a->sweep_points = 41;

  /* the renderer's suggested look, animated in tau by default */
  case_anim_defaults(&c->anim);
  c->anim.enabled = 1;
  c->anim.fps = 25.0;
  c->anim.time_in_tau = 1;
  c->anim.t_end = 20.0;

  cp_plot_opts *p = &c->plot;
  p->enabled = 1;
  snprintf(p->formats, sizeof p->formats, "png,svg,pdf");
  p->width_mm = 175.0;
  p->height_mm = 0.0;
  p->font_pt = 8.0;
  p->dpi = 300.0;
  p->windows[0] = 100.0;
  p->windows[1] = 200.0;
}

void case_warn(cp_case *c, const char *fmt, ...) {
  if (c->nwarn >= CP_MAX_WARN) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->warn[c->nwarn], sizeof c->warn[0], fmt, ap);
  va_end(ap);
  c->nwarn++;
}

/* ---- key table --------------------------------------------------------- */

typedef enum { T_NUM, T_INT, T_BOOL, T_STR, T_VEC3, T_VEC2, T_MODEL, T_METHOD, T_TIMEUNIT } ktype;

/* value constraints */
enum { C_ANY = 0, C_POS = 1, C_NONNEG = 2, C_UNIT = 3 /* 0..1 */ };

/* parameter keys are recorded as "given" so the parameter form can be told */
enum {
  G_NONE = 0,
  G_M, G_m, G_l, G_k, G_b1, G_b2, G_F, G_Omega, G_g,
  G_omega1, G_omega2, G_c1, G_c2, G_f, G_p, G_mu, G_alpha, G_K,
  G_COUNT
};

typedef struct {
  const char *section; /* "" for top level */
  const char *key;
  ktype type;
  size_t off;          /* offset into cp_case (or into the scratch for params) */
  size_t size;         /* for strings */
  int constraint;
  int given;           /* G_* for parameter keys */
  const char *help;
} keydef;

/* Parameters are read into a scratch block first: the form (physical,
 * paper, dimensionless) is only known once all keys are seen. */
typedef struct {
  double v[G_COUNT];
  int have[G_COUNT];
  yaml_mark_t mark[G_COUNT];
} pscratch;

#define OFF(field) offsetof(cp_case, field)
#define SZ(field) sizeof(((cp_case *)0)->field)

static const keydef KEYS[] = {
    {"", "name", T_STR, OFF(name), SZ(name), 0, 0, "case name (file-name safe)"},
    {"", "title", T_STR, OFF(title), SZ(title), 0, 0, "title"},
    {"", "description", T_STR, OFF(description), SZ(description), 0, 0, "description"},
    {"", "label", T_STR, OFF(label), SZ(label), 0, 0, "legend label"},
    {"", "model", T_MODEL, OFF(model), 0, 0, 0, "full | small-angle"},
    {"", "output", T_STR, 0, 0, 0, 0, "output sub-folder (inside OUT)"},
    {"", "paper_claim", T_STR, OFF(paper_claim), SZ(paper_claim), 0, 0, "what the paper states, for comparison"},
    {"", "figure_note", T_STR, OFF(figure_note), SZ(figure_note), 0, 0, "caption note (what was assumed)"},

    {"parameters", "M", T_NUM, 0, 0, C_POS, G_M, "cart mass, kg"},
    {"parameters", "m", T_NUM, 0, 0, C_POS, G_m, "link mass, kg"},
    {"parameters", "l", T_NUM, 0, 0, C_POS, G_l, "link length, m"},
    {"parameters", "k", T_NUM, 0, 0, C_POS, G_k, "spring stiffness, N/m"},
    {"parameters", "b1", T_NUM, 0, 0, C_NONNEG, G_b1, "cart damping, N s/m"},
    {"parameters", "b2", T_NUM, 0, 0, C_NONNEG, G_b2, "hinge damping, N m s"},
    {"parameters", "F", T_NUM, 0, 0, C_ANY, G_F, "force amplitude F*, N"},
    {"parameters", "Omega", T_NUM, 0, 0, C_POS, G_Omega, "forcing frequency, rad/s"},
    {"parameters", "g", T_NUM, 0, 0, C_POS, G_g, "gravity, m/s^2"},
    {"parameters", "omega1", T_NUM, 0, 0, C_POS, G_omega1, "sqrt(k/J), 1/s"},
    {"parameters", "omega2", T_NUM, 0, 0, C_POS, G_omega2, "sqrt(3g/2l), 1/s"},
    {"parameters", "c1", T_NUM, 0, 0, C_NONNEG, G_c1, "dimensionless cart damping"},
    {"parameters", "c2", T_NUM, 0, 0, C_NONNEG, G_c2, "dimensionless hinge damping"},
    {"parameters", "f", T_NUM, 0, 0, C_ANY, G_f, "dimensionless force amplitude"},
    {"parameters", "p", T_NUM, 0, 0, C_POS, G_p, "Omega/omega1"},
    {"parameters", "mu", T_NUM, 0, 0, C_POS, G_mu, "m/2J"},
    {"parameters", "alpha", T_NUM, 0, 0, C_POS, G_alpha, "3J/m"},
    {"parameters", "K", T_NUM, 0, 0, C_POS, G_K, "omega2/omega1"},

    {"initial", "xi", T_NUM, OFF(y0[0]), 0, 0, 0, "X/l at tau0"},
    {"initial", "xi_dot", T_NUM, OFF(y0[1]), 0, 0, 0, "dxi/dtau"},
    {"initial", "theta", T_NUM, OFF(y0[2]), 0, 0, 0, "link angle, rad"},
    {"initial", "theta_dot", T_NUM, OFF(y0[3]), 0, 0, 0, "dtheta/dtau"},

    {"time", "tau_start", T_NUM, OFF(tau0), 0, C_NONNEG, 0, "start of integration"},
    {"time", "tau_end", T_NUM, OFF(tau1), 0, C_POS, 0, "end of integration"},
    {"time", "dtau", T_NUM, OFF(dtau), 0, C_POS, 0, "output spacing"},

    {"solver", "method", T_METHOD, OFF(method), 0, 0, 0, "adams | bdf"},
    {"solver", "rtol", T_NUM, OFF(rtol), 0, C_POS, 0, "relative tolerance"},
    {"solver", "atol", T_NUM, OFF(atol), 0, C_POS, 0, "absolute tolerance"},
    {"solver", "max_steps", T_INT, OFF(max_steps), 0, C_POS, 0, "CVODE mxstep"},

    {"analysis", "enabled", T_BOOL, OFF(analysis.enabled), 0, 0, 0, ""},
    {"analysis", "sigma1_min", T_NUM, OFF(analysis.sigma1_min), 0, 0, 0, ""},
    {"analysis", "sigma1_max", T_NUM, OFF(analysis.sigma1_max), 0, 0, 0, ""},
    {"analysis", "sigma1_points", T_INT, OFF(analysis.sigma1_points), 0, C_POS, 0, ""},
    {"analysis", "sigma2", T_NUM, OFF(analysis.sigma2), 0, 0, 0, ""},
    {"analysis", "eps", T_NUM, OFF(analysis.eps), 0, C_NONNEG, 0, ""},
    {"analysis", "a0", T_NUM, OFF(analysis.a0), 0, 0, 0, ""},
    {"analysis", "b0", T_NUM, OFF(analysis.b0), 0, 0, 0, ""},
    {"analysis", "theta1_0", T_NUM, OFF(analysis.phase1_0), 0, 0, 0, ""},
    {"analysis", "theta2_0", T_NUM, OFF(analysis.phase2_0), 0, 0, 0, ""},
    {"analysis", "exact", T_BOOL, OFF(analysis.exact), 0, 0, 0, ""},
    {"analysis", "sweeps", T_BOOL, OFF(analysis.sweeps), 0, 0, 0, ""},
    {"analysis", "sweep_points", T_INT, OFF(analysis.sweep_points), 0, C_POS, 0, "sigma1 values per sweep"},

    {"animation", "enabled", T_BOOL, OFF(anim.enabled), 0, 0, 0, ""},
    {"animation", "width", T_INT, OFF(anim.width), 0, C_POS, 0, ""},
    {"animation", "height", T_INT, OFF(anim.height), 0, C_POS, 0, ""},
    {"animation", "fps", T_NUM, OFF(anim.fps), 0, C_POS, 0, ""},
    {"animation", "time_unit", T_TIMEUNIT, OFF(anim.time_in_tau), 0, 0, 0, "tau | seconds"},
    {"animation", "start", T_NUM, OFF(anim.t_start), 0, 0, 0, ""},
    {"animation", "end", T_NUM, OFF(anim.t_end), 0, 0, 0, ""},
    {"animation", "still_at", T_NUM, OFF(anim.still_at), 0, 0, 0, ""},
    {"animation", "msaa", T_INT, OFF(anim.msaa), 0, C_NONNEG, 0, "0 none, 1 FXAA, >=2 MSAA samples"},
    {"animation", "overlay", T_BOOL, OFF(anim.overlay), 0, 0, 0, ""},
    {"animation", "x_scale", T_NUM, OFF(anim.x_scale), 0, C_POS, 0, ""},
    {"animation", "camera_eye", T_VEC3, OFF(anim.cam_eye), 0, 0, 0, ""},
    {"animation", "camera_target", T_VEC3, OFF(anim.cam_target), 0, 0, 0, ""},
    {"animation", "fov_deg", T_NUM, OFF(anim.fov_deg), 0, 0, 0, "<= 0: orthographic"},
    {"animation", "ortho_height", T_NUM, OFF(anim.ortho_height), 0, C_NONNEG, 0, ""},
    {"animation", "background", T_VEC3, OFF(anim.bg), 0, C_UNIT, 0, ""},
    {"animation", "cart_color", T_VEC3, OFF(anim.cart_rgb), 0, C_UNIT, 0, ""},
    {"animation", "link_color", T_VEC3, OFF(anim.link_rgb), 0, C_UNIT, 0, ""},
    {"animation", "spring_color", T_VEC3, OFF(anim.spring_rgb), 0, C_UNIT, 0, ""},
    {"animation", "arrow_color", T_VEC3, OFF(anim.arrow_rgb), 0, C_UNIT, 0, ""},
    {"animation", "png_level", T_INT, OFF(anim.png_level), 0, C_NONNEG, 0, "zlib 0..9"},
    {"animation", "png_filter", T_INT, OFF(anim.png_filter), 0, C_NONNEG, 0, "0..5"},
    {"animation", "max_frames", T_INT, OFF(anim.max_frames), 0, C_POS, 0, ""},
    {"animation", "force", T_BOOL, OFF(anim.force), 0, 0, 0, ""},
    {"animation", "backend", T_STR, OFF(anim.backend), SZ(anim.backend), 0, 0, "osmesa | egl"},

    {"paper_figures", "time_history", T_STR, OFF(pfig_time_history), SZ(pfig_time_history), 0, 0, "e.g. Fig. 2"},
    {"paper_figures", "modulation", T_STR, OFF(pfig_modulation), SZ(pfig_modulation), 0, 0, "e.g. Figs 6-7"},
    {"paper_figures", "frequency_response", T_STR, OFF(pfig_frc), SZ(pfig_frc), 0, 0, "e.g. Figs 10-11"},
    {"paper_figures", "model", T_STR, OFF(pfig_model), SZ(pfig_model), 0, 0, "e.g. Fig. 1"},

    {"figures", "enabled", T_BOOL, OFF(plot.enabled), 0, 0, 0, ""},
    {"figures", "formats", T_STR, OFF(plot.formats), SZ(plot.formats), 0, 0, "png,svg,pdf"},
    {"figures", "width_mm", T_NUM, OFF(plot.width_mm), 0, C_POS, 0, ""},
    {"figures", "height_mm", T_NUM, OFF(plot.height_mm), 0, C_NONNEG, 0, ""},
    {"figures", "font_pt", T_NUM, OFF(plot.font_pt), 0, C_POS, 0, ""},
    {"figures", "dpi", T_NUM, OFF(plot.dpi), 0, C_POS, 0, ""},
    {"figures", "windows", T_VEC2, OFF(plot.windows), 0, C_POS, 0, "two tau windows"},
};
#define NKEYS (sizeof KEYS / sizeof KEYS[0])

static const char *SECTIONS[] = {"parameters", "initial", "time",    "solver",
                                 "analysis",   "animation", "figures", "paper_figures"};
#define NSECTIONS (sizeof SECTIONS / sizeof SECTIONS[0])

/* ---- walking context --------------------------------------------------- */

typedef struct {
  yaml_node_t *node;   /* the sequence given for a scalar key */
  char key[64];        /* "section.key" */
  char shortkey[32];   /* "key" */
  int count;
} sweep;

typedef struct {
  const char *path;
  yaml_document_t *doc;
  char *err;
  size_t errsz;
  sweep sweeps[MAX_SWEEPS];
  int nsweep;
  int choice[MAX_SWEEPS];
  int discovering;     /* first walk: register sweeps */
  pscratch ps;
  char output[CP_PATH_MAX];
  yaml_mark_t output_mark;
  yaml_mark_t params_mark;
  yaml_mark_t anim_mark;   /* the 'animation' key, for cross-key errors */
  int have_params;
} walk;

static int fail(walk *w, yaml_mark_t m, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(walk *w, yaml_mark_t m, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  snprintf(w->err, w->errsz, "%s:%lu:%lu: %s", w->path, (unsigned long)m.line + 1,
           (unsigned long)m.column + 1, msg);
  return -1;
}

static const char *scalar(yaml_node_t *n) { return (const char *)n->data.scalar.value; }

/* Levenshtein distance, for did-you-mean suggestions. */
static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  size_t row[64];
  if (lb >= 63) return 99;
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

static int parse_number(walk *w, yaml_node_t *n, const char *key, int constraint, double *out) {
  if (n->type != YAML_SCALAR_NODE) return fail(w, n->start_mark, "'%s': expected a number", key);
  const char *s = scalar(n);
  if (s[0] == '\0') return fail(w, n->start_mark, "'%s': missing value", key);
  /* YAML 1.1 spells non-finite values .nan / .inf / -.inf */
  const char *t = (s[0] == '-' || s[0] == '+') ? s + 1 : s;
  if (!strcasecmp(t, ".nan") || !strcasecmp(t, ".inf") || !strcasecmp(t, "nan") || !strcasecmp(t, "inf") ||
      !strcasecmp(t, "infinity"))
    return fail(w, n->start_mark, "'%s': value must be finite, got '%s'", key, s);
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  while (end && isspace((unsigned char)*end)) end++;
  if (end == s || (end && *end != '\0'))
    return fail(w, n->start_mark, "'%s': expected a number, got '%s'", key, s);
  /* YAML spells these .nan/.inf; strtod's nan/inf are caught here too */
  if (!isfinite(v))
    return fail(w, n->start_mark, "'%s': value must be finite, got '%s'", key, s);
  if (errno == ERANGE) return fail(w, n->start_mark, "'%s': value out of range: '%s'", key, s);
  if (constraint == C_POS && !(v > 0.0))
    return fail(w, n->start_mark, "'%s': must be positive, got %g", key, v);
  if (constraint == C_NONNEG && !(v >= 0.0))
    return fail(w, n->start_mark, "'%s': must not be negative, got %g", key, v);
  if (constraint == C_UNIT && !(v >= 0.0 && v <= 1.0))
    return fail(w, n->start_mark, "'%s': must lie in [0, 1], got %g", key, v);
  *out = v;
  return 0;
}

static int parse_bool(walk *w, yaml_node_t *n, const char *key, int *out) {
  if (n->type == YAML_SCALAR_NODE) {
    const char *s = scalar(n);
    if (!strcmp(s, "true") || !strcmp(s, "yes") || !strcmp(s, "on")) return *out = 1, 0;
    if (!strcmp(s, "false") || !strcmp(s, "no") || !strcmp(s, "off")) return *out = 0, 0;
  }
  return fail(w, n->start_mark, "'%s': expected true or false", key);
}

/* The node to use for a scalar key: the node itself, or the chosen element
 * of a sweep list (registered in the first walk). */
static int pick(walk *w, yaml_node_t *n, const char *section, const char *key, yaml_node_t **out) {
  if (n->type != YAML_SEQUENCE_NODE) {
    *out = n;
    return 0;
  }
  int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
  if (count == 0) return fail(w, n->start_mark, "'%s': empty sweep list", key);
  int idx = -1;
  for (int i = 0; i < w->nsweep; i++)
    if (w->sweeps[i].node == n) idx = i;
  if (idx < 0) {
    if (!w->discovering) return fail(w, n->start_mark, "'%s': internal: unknown sweep", key);
    if (w->nsweep >= MAX_SWEEPS) return fail(w, n->start_mark, "'%s': at most %d sweep keys per file", key, MAX_SWEEPS);
    idx = w->nsweep++;
    sweep *s = &w->sweeps[idx];
    s->node = n;
    s->count = count;
    snprintf(s->key, sizeof s->key, "%s%s%s", section, section[0] ? "." : "", key);
    snprintf(s->shortkey, sizeof s->shortkey, "%s", key);
    w->choice[idx] = 0;
  }
  yaml_node_t *item = yaml_document_get_node(w->doc, n->data.sequence.items.start[w->choice[idx]]);
  if (!item || item->type != YAML_SCALAR_NODE)
    return fail(w, n->start_mark, "'%s': sweep values must be numbers", key);
  *out = item;
  return 0;
}

static int parse_vec(walk *w, yaml_node_t *n, const keydef *k, double *dst, int dim) {
  if (n->type != YAML_SEQUENCE_NODE) return fail(w, n->start_mark, "'%s': expected a list of %d numbers", k->key, dim);
  int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
  if (count != dim) return fail(w, n->start_mark, "'%s': expected %d numbers, got %d", k->key, dim, count);
  for (int i = 0; i < dim; i++) {
    yaml_node_t *it = yaml_document_get_node(w->doc, n->data.sequence.items.start[i]);
    if (!it || parse_number(w, it, k->key, k->constraint, &dst[i]) != 0) return -1;
  }
  return 0;
}

static int set_key(walk *w, cp_case *c, const keydef *k, yaml_node_t *val) {
  char *base = (char *)c;
  yaml_node_t *n = val;
  if (k->type == T_NUM || k->type == T_INT) {
    if (pick(w, val, k->section, k->key, &n) != 0) return -1;
  } else if (val->type == YAML_MAPPING_NODE) {
    return fail(w, val->start_mark, "'%s': expected a value, got a mapping", k->key);
  }
  switch (k->type) {
    case T_NUM: {
      double v;
      if (parse_number(w, n, k->key, k->constraint, &v) != 0) return -1;
      if (k->given) {
        w->ps.v[k->given] = v;
        w->ps.have[k->given] = 1;
        w->ps.mark[k->given] = n->start_mark;
      } else {
        *(double *)(void *)(base + k->off) = v;
      }
      return 0;
    }
    case T_INT: {
      double v;
      if (parse_number(w, n, k->key, k->constraint, &v) != 0) return -1;
      if (v != floor(v) || fabs(v) > 1e9) return fail(w, n->start_mark, "'%s': expected an integer, got %g", k->key, v);
      if (!strcmp(k->key, "max_steps") || !strcmp(k->key, "max_frames"))
        *(long *)(void *)(base + k->off) = (long)v;
      else
        *(int *)(void *)(base + k->off) = (int)v;
      return 0;
    }
    case T_BOOL:
      return parse_bool(w, n, k->key, (int *)(void *)(base + k->off));
    case T_STR: {
      if (n->type != YAML_SCALAR_NODE) return fail(w, n->start_mark, "'%s': expected a string", k->key);
      const char *s = scalar(n);
      if (!strcmp(k->key, "output")) {
        if (strlen(s) >= sizeof w->output) return fail(w, n->start_mark, "'output': path too long");
        strcpy(w->output, s);
        w->output_mark = n->start_mark;
        return 0;
      }
      if (strlen(s) >= k->size) return fail(w, n->start_mark, "'%s': longer than %zu characters", k->key, k->size - 1);
      strcpy(base + k->off, s);
      return 0;
    }
    case T_VEC3:
      return parse_vec(w, n, k, (double *)(void *)(base + k->off), 3);
    case T_VEC2:
      return parse_vec(w, n, k, (double *)(void *)(base + k->off), 2);
    case T_MODEL: {
      const char *s = n->type == YAML_SCALAR_NODE ? scalar(n) : "";
      if (!strcmp(s, "full")) c->model = CP_MODEL_FULL;
      else if (!strcmp(s, "small-angle") || !strcmp(s, "small_angle")) c->model = CP_MODEL_SMALL;
      else return fail(w, n->start_mark, "'model': expected 'full' or 'small-angle', got '%s'", s);
      return 0;
    }
    case T_METHOD: {
      const char *s = n->type == YAML_SCALAR_NODE ? scalar(n) : "";
      if (!strcmp(s, "adams")) c->method = CP_METHOD_ADAMS;
      else if (!strcmp(s, "bdf")) c->method = CP_METHOD_BDF;
      else return fail(w, n->start_mark, "'method': expected 'adams' or 'bdf', got '%s'", s);
      return 0;
    }
    case T_TIMEUNIT: {
      const char *s = n->type == YAML_SCALAR_NODE ? scalar(n) : "";
      if (!strcmp(s, "tau")) c->anim.time_in_tau = 1;
      else if (!strcmp(s, "seconds") || !strcmp(s, "s")) c->anim.time_in_tau = 0;
      else return fail(w, n->start_mark, "'time_unit': expected 'tau' or 'seconds', got '%s'", s);
      return 0;
    }
  }
  return 0;
}

static int walk_mapping(walk *w, cp_case *c, yaml_node_t *map, const char *section) {
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; pr++) {
    yaml_node_t *kn = yaml_document_get_node(w->doc, pr->key);
    yaml_node_t *vn = yaml_document_get_node(w->doc, pr->value);
    if (!kn || !vn) continue;
    if (kn->type != YAML_SCALAR_NODE) return fail(w, kn->start_mark, "keys must be plain names");
    const char *key = scalar(kn);

    /* a section: recurse */
    int is_section = 0;
    if (section[0] == '\0')
      for (size_t i = 0; i < NSECTIONS; i++)
        if (!strcmp(key, SECTIONS[i])) is_section = 1;
    if (is_section) {
      if (vn->type != YAML_MAPPING_NODE) return fail(w, vn->start_mark, "'%s': expected a mapping of keys", key);
      if (!strcmp(key, "parameters")) {
        w->params_mark = kn->start_mark;
        w->have_params = 1;
      }
      if (!strcmp(key, "animation")) w->anim_mark = kn->start_mark;
      if (walk_mapping(w, c, vn, key) != 0) return -1;
      continue;
    }

    const keydef *k = NULL;
    for (size_t i = 0; i < NKEYS; i++)
      if (!strcmp(KEYS[i].section, section) && !strcmp(KEYS[i].key, key)) k = &KEYS[i];
    if (!k) {
      const char *s = suggest(section, key);
      char where[80] = "";
      if (section[0]) snprintf(where, sizeof where, " in '%s'", section);
      if (s) return fail(w, kn->start_mark, "unknown key '%s'%s (did you mean '%s'?)", key, where, s);
      return fail(w, kn->start_mark, "unknown key '%s'%s", key, where);
    }
    if (vn->type == YAML_SCALAR_NODE && scalar(vn)[0] == '\0' && vn->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
      return fail(w, vn->start_mark, "'%s': missing value", key);
    if (set_key(w, c, k, vn) != 0) return -1;
  }
  return 0;
}

/* ---- deriving the dimensionless set ------------------------------------ */

static int need(walk *w, int g, const char *name, const char *form) {
  if (w->ps.have[g]) return 0;
  return fail(w, w->params_mark, "missing key '%s' in 'parameters' (needed for the %s form)", name, form);
}

static double pv(walk *w, int g, double dflt) { return w->ps.have[g] ? w->ps.v[g] : dflt; }

/* Work out the parameter form from the keys present and fill c->par/phys. */
static int resolve_params(walk *w, cp_case *c) {
  pscratch *ps = &w->ps;
  if (!w->have_params) return fail(w, (yaml_mark_t){0, 0, 0}, "missing section 'parameters'");
  int dimless = ps->have[G_mu] || ps->have[G_alpha] || ps->have[G_K];
  int paper = ps->have[G_omega1] || ps->have[G_omega2];
  int phys = ps->have[G_k] || ps->have[G_l] || ps->have[G_b1] || ps->have[G_b2] || ps->have[G_F];
  if (dimless + paper + phys > 1) {
    /* name one conflicting key, at its line */
    int g = dimless ? (ps->have[G_mu] ? G_mu : ps->have[G_alpha] ? G_alpha : G_K) : G_omega1;
    if (!dimless) g = ps->have[G_omega1] ? G_omega1 : G_omega2;
    return fail(w, ps->mark[g],
                "parameters mix the %s form with the %s form; give one of: physical (M m l k b1 b2 F Omega g), "
                "paper (omega1 omega2 c1 c2 M m f p), dimensionless (mu alpha K c1 c2 f p)",
                dimless ? "dimensionless" : "paper", phys ? "physical" : "paper");
  }
  cp_physical *P = &c->phys;
  memset(P, 0, sizeof *P);
  P->g = pv(w, G_g, 9.81);
  if (dimless) {
    if (ps->have[G_M] || ps->have[G_m] || ps->have[G_Omega])
      return fail(w, ps->mark[ps->have[G_M] ? G_M : ps->have[G_m] ? G_m : G_Omega],
                  "masses and Omega are not used in the dimensionless form");
    if (need(w, G_mu, "mu", "dimensionless") || need(w, G_alpha, "alpha", "dimensionless") ||
        need(w, G_K, "K", "dimensionless"))
      return -1;
    c->given = CP_GIVEN_DIMLESS;
    c->physical = 0;
    c->par.mu = ps->v[G_mu];
    c->par.alpha = ps->v[G_alpha];
    c->par.K = ps->v[G_K];
    c->par.c1 = pv(w, G_c1, 0.0);
    c->par.c2 = pv(w, G_c2, 0.0);
    c->par.f = pv(w, G_f, 0.0);
    c->par.p = pv(w, G_p, 1.0);
    if (c->par.mu * c->par.mu * c->par.alpha >= 1.0)
      return fail(w, ps->mark[G_mu], "singular mass matrix: mu^2 alpha = %g >= 1 (the accelerations cannot be solved)",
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
    if (ps->have[G_p] && ps->have[G_Omega]) return fail(w, ps->mark[G_Omega], "give p or Omega, not both");
    c->given = CP_GIVEN_PAPER;
    P->omega1 = ps->v[G_omega1];
    P->omega2 = ps->v[G_omega2];
    P->l = 3.0 * P->g / (2.0 * P->omega2 * P->omega2);
    P->Ilink = P->m * P->l * P->l / 3.0;
    P->k = P->J * P->omega1 * P->omega1;
    double c1 = pv(w, G_c1, 0.0), c2 = pv(w, G_c2, 0.0), f = pv(w, G_f, 0.0);
    P->b1 = c1 * P->J * P->omega1;
    P->b2 = c2 * P->Ilink * P->omega1;
    P->F = f * P->J * P->l * P->omega1 * P->omega1;
    P->Omega = ps->have[G_Omega] ? ps->v[G_Omega] : pv(w, G_p, 1.0) * P->omega1;
  } else {
    if (ps->have[G_c1] || ps->have[G_c2] || ps->have[G_f] || ps->have[G_p])
      return fail(w, ps->mark[ps->have[G_c1] ? G_c1 : ps->have[G_c2] ? G_c2 : ps->have[G_f] ? G_f : G_p],
                  "dimensionless keys (c1 c2 f p) cannot be mixed with the physical form (use b1 b2 F Omega)");
    if (need(w, G_l, "l", "physical") || need(w, G_k, "k", "physical")) return -1;
    c->given = CP_GIVEN_PHYSICAL;
    P->l = ps->v[G_l];
    P->k = ps->v[G_k];
    P->b1 = pv(w, G_b1, 0.0);
    P->b2 = pv(w, G_b2, 0.0);
    P->F = pv(w, G_F, 0.0);
    P->Ilink = P->m * P->l * P->l / 3.0;
    P->omega1 = sqrt(P->k / P->J);
    P->omega2 = sqrt(3.0 * P->g / (2.0 * P->l));
    P->Omega = pv(w, G_Omega, P->omega1);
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
  /* eq. (5), with the misprints read as in NOTES.md s1: alpha = J l^2 / I = 3J/m */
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

/* ---- names and labels -------------------------------------------------- */

static void sanitize(char *s) {
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '-' || *s == '_' || *s == '=' || *s == '.')) *s = '_';
}

/* A readable legend label for a swept key (Unicode for the figures). */
static void sweep_label(char *out, size_t n, const char *key, double v) {
  static const struct { const char *key, *sym, *unit; } L[] = {
      {"omega1", "ω₁", " s⁻¹"}, {"omega2", "ω₂", " s⁻¹"}, {"c1", "c₁", ""}, {"c2", "c₂", ""},
      {"mu", "μ", ""},          {"alpha", "α", ""},      {"K", "K", ""},   {"f", "f", ""},
      {"p", "p", ""},           {"sigma2", "σ₂", ""},     {"M", "M", " kg"}, {"m", "m", " kg"},
      {"l", "l", " m"},         {"k", "k", " N/m"},      {"b1", "b₁", " N s/m"}, {"b2", "b₂", " N m s"},
      {"F", "F*", " N"},        {"Omega", "Ω", " rad/s"}, {"theta", "θ(0)", " rad"}, {"xi", "ξ(0)", ""},
  };
  for (size_t i = 0; i < sizeof L / sizeof L[0]; i++)
    if (!strcmp(L[i].key, key)) {
      snprintf(out, n, "%s = %g%s", L[i].sym, v, L[i].unit);
      return;
    }
  snprintf(out, n, "%s = %g", key, v);
}

/* ---- loading ----------------------------------------------------------- */

static int check_animation(walk *w, const cp_case *c);

static int build_case(walk *w, cp_case *c, const char *path, const char *base) {
  case_defaults(c);
  memset(&w->ps, 0, sizeof w->ps);
  w->output[0] = '\0';
  w->have_params = 0;
  w->anim_mark = (yaml_mark_t){0, 0, 0};
  snprintf(c->source, sizeof c->source, "%s", path);
  yaml_node_t *root = yaml_document_get_root_node(w->doc);
  if (!root) return fail(w, (yaml_mark_t){0, 0, 0}, "empty case file");
  if (root->type != YAML_MAPPING_NODE) return fail(w, root->start_mark, "a case file is a mapping of keys");
  if (walk_mapping(w, c, root, "") != 0) return -1;
  if (resolve_params(w, c) != 0) return -1;
  if (c->name[0] == '\0') snprintf(c->name, sizeof c->name, "%s", base);
  sanitize(c->name);
  snprintf(c->group, sizeof c->group, "%s", c->name);

  /* the output folder must stay inside OUT */
  if (w->output[0]) {
    if (w->output[0] == '/' || strstr(w->output, "..") || strchr(w->output, '\\'))
      return fail(w, w->output_mark, "'output': '%s' lies outside the output folder (use a relative path without '..')",
                  w->output);
  }

  /* cross-key checks, each at a line */
  if (c->tau1 <= c->tau0) return fail(w, root->start_mark, "'time': tau_end (%g) must exceed tau_start (%g)", c->tau1, c->tau0);
  if (c->dtau > c->tau1 - c->tau0) return fail(w, root->start_mark, "'time': dtau (%g) exceeds the window", c->dtau);
  if ((c->tau1 - c->tau0) / c->dtau > 5e7) return fail(w, root->start_mark, "'time': more than 5e7 output samples");
  if (c->rtol < 1e-14) case_warn(c, "rtol = %g is below what double precision supports; results limited by round-off", c->rtol);
  if (c->analysis.sweep_points < 2)
    return fail(w, root->start_mark, "'analysis': sweep_points must be at least 2");
  if (c->analysis.sigma1_max <= c->analysis.sigma1_min)
    return fail(w, root->start_mark, "'analysis': sigma1_max must exceed sigma1_min");
  if (c->anim.png_level > 9) return fail(w, root->start_mark, "'animation': png_level must be 0..9");
  if (c->anim.png_filter > 5) return fail(w, root->start_mark, "'animation': png_filter must be 0..5");
  if (check_animation(w, c) != 0) return -1;
  if (model_mass_det(&c->par, c->model, c->y0[2]) <= 0.0)
    return fail(w, root->start_mark, "singular mass matrix at the initial angle");
  return 0;
}

/* Animation settings that can be judged before anything runs: picture size,
 * the frame window against the simulated range, the frame count. */
static int check_animation(walk *w, const cp_case *c) {
  const cp_anim_opts *a = &c->anim;
  yaml_mark_t m = w->anim_mark;
  if (!a->enabled) return 0;
  if (a->width < 16 || a->width > 8192 || a->height < 16 || a->height > 8192)
    return fail(w, m, "'animation': picture %dx%d outside 16..8192 pixels per side", a->width, a->height);
  if (a->msaa > 16) return fail(w, m, "'animation': msaa %d: at most 16 samples", a->msaa);
  if (!a->time_in_tau && !c->physical)
    return fail(w, m, "'animation': time_unit 'seconds' needs physical parameters (use 'tau')");
  double unit = a->time_in_tau ? 1.0 : c->phys.omega1; /* tau per window unit */
  const char *u = a->time_in_tau ? "tau" : "s";
  if (a->t_end < a->t_start) return fail(w, m, "'animation': end (%g) before start (%g)", a->t_end, a->t_start);
  double lo = c->tau0 / unit, hi = c->tau1 / unit;
  if (a->t_start < lo - 1e-9 || a->t_end > hi + 1e-9)
    return fail(w, m, "'animation': window [%g, %g] %s lies outside the simulated range [%g, %g] %s", a->t_start,
                a->t_end, u, lo, hi, u);
  if (a->still_at >= 0 && (a->still_at < lo - 1e-9 || a->still_at > hi + 1e-9))
    return fail(w, m, "'animation': still_at = %g %s lies outside the simulated range [%g, %g] %s", a->still_at, u, lo,
                hi, u);
  double frames = floor((a->t_end - a->t_start) * a->fps + 1e-9) + 1;
  if (frames > (double)a->max_frames && !a->force)
    return fail(w, m, "'animation': %.0f frames exceed max_frames = %ld (set force: true to allow)", frames,
                a->max_frames);
  return 0;
}

static void base_name(const char *path, char *out, size_t n) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(out, n, "%s", b);
  char *dot = strrchr(out, '.');
  if (dot && dot != out) *dot = '\0';
}

int case_load(const char *path, cp_group *g, char *err, size_t errsz) {
  memset(g, 0, sizeof *g);
  char *text = NULL;
  size_t len = 0;
  if (fs_read_all(path, &text, &len, err, errsz) != 0) return -1;

  yaml_parser_t parser;
  yaml_document_t doc;
  int rc = -1, have_doc = 0;
  if (!yaml_parser_initialize(&parser)) {
    snprintf(err, errsz, "%s: yaml_parser_initialize failed", path);
    free(text);
    return -1;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  if (!yaml_parser_load(&parser, &doc)) {
    snprintf(err, errsz, "%s:%lu:%lu: YAML syntax error: %s", path, (unsigned long)parser.problem_mark.line + 1,
             (unsigned long)parser.problem_mark.column + 1, parser.problem ? parser.problem : "unknown");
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
  cp_case probe;
  w.discovering = 1;
  if (build_case(&w, &probe, path, base) != 0) goto done;
  w.discovering = 0;

  int total = 1;
  for (int i = 0; i < w.nsweep; i++) total *= w.sweeps[i].count;
  if (total > MAX_GROUP_CASES) {
    snprintf(err, errsz, "%s: sweep expands to %d cases (limit %d)", path, total, MAX_GROUP_CASES);
    goto done;
  }
  g->cases = calloc((size_t)total, sizeof(cp_case));
  if (!g->cases) {
    snprintf(err, errsz, "%s: out of memory", path);
    goto done;
  }
  snprintf(g->name, sizeof g->name, "%s", probe.name);
  snprintf(g->path, sizeof g->path, "%s", path);
  fs_sha256_hex(text, len, g->sha256);

  for (int idx = 0; idx < total; idx++) {
    int r = idx;
    for (int i = w.nsweep - 1; i >= 0; i--) {
      w.choice[i] = r % w.sweeps[i].count;
      r /= w.sweeps[i].count;
    }
    cp_case *c = &g->cases[idx];
    if (build_case(&w, c, path, base) != 0) goto done;
    snprintf(c->group, sizeof c->group, "%s", probe.name);
    /* name and label from the swept values */
    char label[CP_NAME_MAX] = "";
    for (int i = 0; i < w.nsweep; i++) {
      yaml_node_t *it = yaml_document_get_node(&doc, w.sweeps[i].node->data.sequence.items.start[w.choice[i]]);
      double v = strtod(scalar(it), NULL);
      char part[96], lab[96];
      snprintf(part, sizeof part, "-%s=%g", w.sweeps[i].shortkey, v);
      size_t nl = strlen(c->name);
      snprintf(c->name + nl, sizeof c->name - nl, "%s", part);
      sweep_label(lab, sizeof lab, w.sweeps[i].shortkey, v);
      size_t ll = strlen(label);
      snprintf(label + ll, sizeof label - ll, "%s%s", ll ? ", " : "", lab);
      if (i == 0) {
        memcpy(c->sweep_key, w.sweeps[i].key, sizeof c->sweep_key);
        c->sweep_value = v;
      }
    }
    sanitize(c->name);
    if (w.output[0] && total == 1)
      memcpy(c->outdir, w.output, sizeof c->outdir);
    else if (w.output[0] && fs_join(c->outdir, sizeof c->outdir, w.output, c->name) != 0) {
      snprintf(err, errsz, "%s: 'output' path too long", path);
      goto done;
    }
    else if (!w.output[0])
      memcpy(c->outdir, c->name, sizeof c->name);
    if (c->label[0] == '\0') snprintf(c->label, sizeof c->label, "%s", label[0] ? label : c->name);
    g->ncase++;
  }
  rc = 0;

done:
  if (rc != 0) group_free(g);
  if (have_doc) yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  free(text);
  return rc;
}

void group_free(cp_group *g) {
  if (!g) return;
  free(g->cases);
  memset(g, 0, sizeof *g);
}
