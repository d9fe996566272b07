/* report_params.c: case parameters -> report tables (strings kept in the report). */
#include "report_params.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"

/* A table being filled: fixed leading columns, then one value per case. */
typedef struct {
  cp_report *r;
  report_table *t;
  const char **head, **cells;
  int lead, n, maxrow, nrow, nomem;
  int ncase; /* cases given; > REPORT_PARAMS_MAX_COLS: summarised in one column */
} tb;

static void tb_init(tb *b, cp_report *r, report_table *t, const cp_case *cases, int n, int lead,
                    const char *const *lead_head, int maxrow) {
  memset(b, 0, sizeof *b);
  b->r = r;
  b->t = t;
  b->lead = lead;
  b->n = n;
  b->maxrow = maxrow;
  b->ncase = n;
  if (n > REPORT_PARAMS_MAX_COLS) b->n = 1; /* one column: the common value, or the range */
  int ncol = lead + b->n;
  b->head = report_alloc(r, sizeof(char *) * (size_t)ncol);
  b->cells = report_alloc(r, sizeof(char *) * (size_t)(ncol * maxrow));
  if (!b->head || !b->cells) {
    b->nomem = 1;
    return;
  }
  for (int j = 0; j < lead; j++) b->head[j] = lead_head[j];
  if (b->n < n) {
    b->head[lead] = report_fmt(r, "value (all %d cases)", n);
    if (!b->head[lead]) b->nomem = 1;
    return;
  }
  for (int i = 0; i < n; i++) {
    const cp_case *c = &cases[i];
    b->head[lead + i] = n == 1 ? "value" : report_fmt(r, "%s", c->label[0] ? c->label : c->name);
    if (!b->head[lead + i]) b->nomem = 1;
  }
}

/* The one cell of a summarised row: the value all cases share, else the
 * first and last case's (a study's cases run through the product of its
 * sweep lists in order, so these are its corners). */
static const char *tb_summary(tb *b, const char *const *vals) {
  const char *v0 = vals[0] ? vals[0] : "—";
  int same = 1;
  for (int i = 1; i < b->ncase && same; i++) same = strcmp(vals[i] ? vals[i] : "—", v0) == 0;
  if (same) return v0;
  return report_fmt(b->r, "varies: %s (first case) … %s (last case)", vals[0] ? vals[0] : "—",
                    vals[b->ncase - 1] ? vals[b->ncase - 1] : "—");
}

/* Add a row: the leading cells, then each case's value (NULL: "—"). */
static void tb_row(tb *b, const char *const *lead, const char *const *vals) {
  if (b->nomem || b->nrow == b->maxrow) return;
  int ncol = b->lead + b->n;
  for (int j = 0; j < b->lead; j++) b->cells[b->nrow * ncol + j] = lead[j];
  if (b->n < b->ncase) {
    const char *v = tb_summary(b, vals);
    if (!v) b->nomem = 1;
    b->cells[b->nrow * ncol + b->lead] = v ? v : "—";
  } else {
    for (int i = 0; i < b->n; i++) b->cells[b->nrow * ncol + b->lead + i] = vals[i] ? vals[i] : "—";
  }
  b->nrow++;
}

static void tb_done(tb *b, const char *title, const char *note) {
  if (b->nomem) return;
  b->t->title = title;
  b->t->note = note;
  b->t->ncol = b->lead + b->n;
  b->t->nrow = b->nrow;
  b->t->head = b->head;
  b->t->cells = b->cells;
}

/* 1 when one of the first nsw sweep keys of c is parameters.a or parameters.b (b may be NULL). */
static int swept(const cp_case *c, int nsw, const char *a, const char *b) {
  for (int j = 0; j < nsw; j++) {
    const char *k = c->nsweep ? c->sweep_keys[j] : c->sweep_key, *dot = strrchr(k, '.');
    const char *name = dot ? dot + 1 : k;
    if (!strncmp(k, "parameters.", 11) && (!strcmp(name, a) || (b && !strcmp(name, b)))) return 1;
  }
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int report_params_fill(cp_report *r, const cp_case *cases, int n, report_case *page, char *err,
                       size_t errsz) {
  if (n < 1) {
    snprintf(err, errsz, "report: no case on the page");
    return -1;
  }
  int nomem = 0, any_phys = 0;
  const char **v = report_alloc(r, sizeof *v * (size_t)n);
  cp_scalings *S = report_alloc(r, sizeof *S * (size_t)n);
  if (!v || !S) {
    snprintf(err, errsz, "report: out of memory filling the parameter tables");
    return -1;
  }
  for (int i = 0; i < n; i++) any_phys |= cases[i].physical;
#define ROW(b, lead, expr)                                             \
  do {                                                                 \
    for (int i_ = 0; i_ < n; i_++) {                                   \
      const cp_case *c = &cases[i_];                                   \
      (void)c;                                                         \
      v[i_] = (expr);                                                  \
    }                                                                  \
    tb_row(&(b), (lead), v);                                           \
  } while (0)
#define NUM(x) report_fmt(r, "%.4g", (double)(x))

  /* physical parameters, SI */
  memset(&page->params_physical, 0, sizeof page->params_physical);
  if (any_phys) {
    static const char *h[] = {"quantity", "symbol", "unit"};
    static const struct {
      const char *q, *sym, *unit;
      size_t off;
    } P[] = {
        {"cart mass", "M", "kg", offsetof(cp_physical, M)},
        {"link mass", "m", "kg", offsetof(cp_physical, m)},
        {"link length", "l", "m", offsetof(cp_physical, l)},
        {"spring stiffness", "k", "N/m", offsetof(cp_physical, k)},
        {"cart damping", "b1", "N s/m", offsetof(cp_physical, b1)},
        {"hinge damping", "b2", "N m s", offsetof(cp_physical, b2)},
        {"force amplitude", "F*", "N", offsetof(cp_physical, F)},
        {"forcing frequency", "Ω", "rad/s", offsetof(cp_physical, Omega)},
        {"gravity", "g", "m/s²", offsetof(cp_physical, g)},
        {"total mass", "J = M + m", "kg", offsetof(cp_physical, J)},
        {"link inertia", "I = m l²/3", "kg m²", offsetof(cp_physical, Ilink)},
        {"cart frequency", "ω1 = √(k/J)", "rad/s", offsetof(cp_physical, omega1)},
        {"link frequency", "ω2 = √(3g/2l)", "rad/s", offsetof(cp_physical, omega2)},
    };
    tb b;
    tb_init(&b, r, &page->params_physical, cases, n, 3, h, (int)(sizeof P / sizeof P[0]));
    for (size_t k = 0; k < sizeof P / sizeof P[0]; k++) {
      const char *lead[3] = {P[k].q, P[k].sym, P[k].unit};
      ROW(b, lead, c->physical ? NUM(*(const double *)((const char *)&c->phys + P[k].off)) : NULL);
    }
    nomem |= b.nomem;
    tb_done(&b, "Physical (SI)", "The last four rows are derived from the others.");
  }

  /* dimensionless set of eq. (5) */
  {
    static const char *h[] = {"symbol", "definition"};
    tb b;
    tb_init(&b, r, &page->params_dimless, cases, n, 2, h, 7);
    const char *l1[] = {"μ", "m / 2J"}, *l2[] = {"α", "3J / m"}, *l3[] = {"K", "ω2 / ω1"},
               *l4[] = {"c1", "b1 / (J ω1)"}, *l5[] = {"c2", "b2 / (I ω1)"},
               *l6[] = {"f", "F* / (J l ω1²)"}, *l7[] = {"p", "Ω / ω1"};
    ROW(b, l1, NUM(c->par.mu));
    ROW(b, l2, NUM(c->par.alpha));
    ROW(b, l3, NUM(c->par.K));
    ROW(b, l4, NUM(c->par.c1));
    ROW(b, l5, NUM(c->par.c2));
    ROW(b, l6, NUM(c->par.f));
    ROW(b, l7, NUM(c->par.p));
    nomem |= b.nomem;
    tb_done(&b, "Dimensionless (eq. 5)",
            any_phys ? "Time unit τ = ω1 t, displacement unit ξ = X / l."
                     : "Given directly in dimensionless form: no physical cart-pendulum behind it unless μα = 3/2.");
  }

  /* derived quantities and the expansions' small divisors */
  {
    static const char *h[] = {"quantity", "note"};
    for (int i = 0; i < n; i++) case_scalings(&cases[i], &S[i]);
    tb b;
    tb_init(&b, r, &page->derived, cases, n, 2, h, 12);
#define SC (S[c - cases])
    const char *l1[] = {"μα", "= 3/2 for any physical set; O(1), so (10) does not hold"};
    const char *l2[] = {"ε", "small parameter of the multiple-scales expansion"};
    const char *l3[] = {"ĉ1, ĉ2", "c1/ε, c2/ε"};
    const char *l4[] = {"μ̂, f̂", "μ/ε, f/ε²"};
    const char *l5[] = {"σ2", "internal detuning, 1 = K + σ2 (free in the paper)"};
    const char *l6[] = {"|1 − K − σ2|", "mismatch of (28) with the case's K"};
    const char *l7[] = {"linear frequencies", "of the undamped linearised (6)–(7), units of ω1"};
    const char *l8[] = {"K² − 1", "divisor of (22)–(27): small near K = 1"};
    const char *l9[] = {"9K² − 1", "divisor: small near 3K = 1"};
    const char *l10[] = {"1 − p²", "divisor: small near p = 1"};
    const char *l11[] = {"K² − p²", "divisor: small near p = K"};
    const char *l12[] = {"min det (mass matrix)", "1 − μ²α: the accelerations' solvability"};
    ROW(b, l1, NUM(SC.coupling));
    ROW(b, l2, NUM(SC.eps));
    ROW(b, l3, report_fmt(r, "%.4g, %.4g", SC.c1h, SC.c2h));
    ROW(b, l4, report_fmt(r, "%.4g, %.4g", SC.muh, SC.fh));
    ROW(b, l5, NUM(c->analysis.sigma2));
    ROW(b, l6, NUM(SC.sigma2_mismatch));
    ROW(b, l7, isnan(SC.w_lin[0]) ? "not oscillatory"
               : c->physical ? report_fmt(r, "%.4g, %.4g (%.4g, %.4g rad/s)", SC.w_lin[0], SC.w_lin[1],
                                          SC.w_lin[0] * c->phys.omega1, SC.w_lin[1] * c->phys.omega1)
                             : report_fmt(r, "%.4g, %.4g", SC.w_lin[0], SC.w_lin[1]));
    ROW(b, l8, NUM(c->par.K * c->par.K - 1));
    ROW(b, l9, NUM(9 * c->par.K * c->par.K - 1));
    ROW(b, l10, NUM(1 - c->par.p * c->par.p));
    ROW(b, l11, NUM(c->par.K * c->par.K - c->par.p * c->par.p));
    ROW(b, l12, NUM(1 - c->par.mu * c->par.mu * c->par.alpha));
#undef SC
    nomem |= b.nomem;
    tb_done(&b, "Derived", "");
  }

  /* index key values: the swept keys first (their distinct values, or
   * their range and count when many), then K, c1, c2 */
  {
    const cp_case *c0 = &cases[0];
    int nsw = n > 1 ? (c0->nsweep < CP_STUDY_KEYS ? c0->nsweep : CP_STUDY_KEYS) : 0;
    if (n > 1 && nsw == 0 && c0->sweep_key[0]) nsw = 1;
    report_kv *kv = report_alloc(r, sizeof *kv * (size_t)(3 + nsw));
    double *vals = report_alloc(r, sizeof *vals * (size_t)n);
    if (!kv || !vals) {
      nomem = 1;
    } else {
      int k = 0;
      for (int j = 0; j < nsw; j++) {
        int nd = 0;
        for (int i = 0; i < n; i++) vals[i] = c0->nsweep ? cases[i].sweep_values[j] : cases[i].sweep_value;
        qsort(vals, (size_t)n, sizeof *vals, cmp_double);
        for (int i = 0; i < n; i++)
          if (nd == 0 || vals[i] != vals[nd - 1]) vals[nd++] = vals[i];
        cp_str t = {0};
        if (nd <= 6)
          for (int i = 0; i < nd; i++) str_addf(&t, "%s%g", i ? ", " : "", vals[i]);
        else
          str_addf(&t, "%d values, %g … %g", nd, vals[0], vals[nd - 1]);
        kv[k].key = c0->nsweep ? c0->sweep_keys[j] : c0->sweep_key;
        kv[k++].value = t.s ? report_fmt(r, "%s", t.s) : NULL;
        str_free(&t);
      }
      /* the first case's values, of the keys no sweep varies */
      if (!swept(c0, nsw, "K", NULL)) {
        kv[k].key = "K";
        kv[k++].value = NUM(c0->par.K);
      }
      if (!swept(c0, nsw, "c1", "c2")) {
        kv[k].key = "c1, c2";
        kv[k++].value = report_fmt(r, "%.4g, %.4g", c0->par.c1, c0->par.c2);
      }
      if (!swept(c0, nsw, "f", "p")) {
        kv[k].key = "f, p";
        kv[k++].value = report_fmt(r, "%.4g, %.4g", c0->par.f, c0->par.p);
      }
      for (int i = 0; i < k; i++) nomem |= kv[i].value == NULL;
      page->key_params = kv;
      page->nkey = k;
    }
  }
#undef ROW
#undef NUM
  for (int j = 0; j < page->derived.ncol * page->derived.nrow && !nomem; j++)
    nomem |= page->derived.cells[j] == NULL;
  for (int j = 0; j < page->params_dimless.ncol * page->params_dimless.nrow && !nomem; j++)
    nomem |= page->params_dimless.cells[j] == NULL;
  if (nomem) {
    snprintf(err, errsz, "report: out of memory filling the parameter tables");
    return -1;
  }
  return 0;
}
