/* modal_accuracy.c: case files -> the accuracy table of docs/theory.md §8.
 *
 * For every case of the given files (default: the paper's frequency-response
 * cases and the hysteresis example) the exact frequency response of the case's
 * model (shooting + continuation) over the case's sigma1 window against the
 * steady states of the modal averaging, the paper's (34) and the corrected
 * slow flow (modal_cmp.h): relative errors of the peak amplitudes of xi (a)
 * and theta (b), the largest relative error of a over the window, the largest
 * distance of an exact fold to the method's nearest fold.  Then the slopes in
 * f (their exact responses by harmonic balance, mc_exact_hb, which agrees with
 * shooting far below the errors measured; test_modal): the case rescaled along q = 2^-k (f ~ q, dampings ~ q^(2/3), the window's
 * offset from the resonant linear frequency ~ q^(2/3): the distinguished
 * limit of first-order averaging, which keeps the folds), four values of k
 * starting where the exact theta amplitude is below 0.3 rad, log-log
 * least-squares slopes of the peak-a error and of the fold error against f.
 *
 *   modal_accuracy [--no-slopes] [--markdown] [-v] [case.yaml ...]
 *
 * Output on stdout: an aligned plain-text table indented by four spaces (a
 * code block: readable as text and in any Markdown renderer, CommonMark has
 * no tables), or with --markdown a pipe table.  -v: each rescaled set on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "case.h"
#include "modal_cmp.h"

static const char *mname[MC_NMETH] = {"modal", "paper (34)", "corrected"};

enum { NCOL = 9 };
static const char *head[NCOL] = {"case", "method", "peak a err", "peak b err", "max a err over window (at σ₁)",
                                 "fold σ₁ err", "slope: peak a", "slope: fold", "slopes over f"};

/* the table's rows, printed at the end (aligned text needs every width) */
typedef struct {
  char cell[NCOL][96];
} row;
static row *rows;
static size_t nrows, caprows;

/* display width of UTF-8 text: code points, not bytes */
static size_t width(const char *t) {
  size_t w = 0;
  for (; *t; t++) w += ((unsigned char)*t & 0xC0) != 0x80;
  return w;
}

static void print_table(int markdown) {
  size_t w[NCOL];
  for (int k = 0; k < NCOL; k++) {
    w[k] = width(head[k]);
    for (size_t r = 0; r < nrows; r++) w[k] = width(rows[r].cell[k]) > w[k] ? width(rows[r].cell[k]) : w[k];
  }
  for (size_t r = 0; r <= nrows + 1; r++) {
    if (markdown && r == 1) {
      printf("|");
      for (int k = 0; k < NCOL; k++) printf(" --- |");
      printf("\n");
      continue;
    }
    if (!markdown && r == 1) continue;
    printf(markdown ? "|" : "    ");
    int last = NCOL - 1; /* no trailing blanks after the last non-empty cell */
    while (!markdown && last > 0 && !*(r == 0 ? head[last] : rows[r - 2].cell[last])) last--;
    for (int k = 0; k <= (markdown ? NCOL - 1 : last); k++) {
      const char *t = r == 0 ? head[k] : rows[r - 2].cell[k];
      if (markdown)
        printf(" %s |", t);
      else
        printf("%s%*s", t, k < last ? (int)(w[k] - width(t) + 2) : 0, "");
    }
    printf("\n");
  }
}

static void pct(char *b, size_t n, double v) {
  if (isnan(v))
    snprintf(b, n, "—");
  else if (isinf(v))
    snprintf(b, n, "no fold");
  else
    snprintf(b, n, "%.3g %%", 100.0 * v);
}

static void num(char *b, size_t n, double v, const char *none) {
  if (isnan(v))
    snprintf(b, n, "%s", none);
  else if (isinf(v))
    snprintf(b, n, "no fold");
  else
    snprintf(b, n, "%.3g", v);
}

int main(int argc, char **argv) {
  static const char *defaults[] = {"cases/paper/fig10.yaml", "cases/paper/fig12.yaml", "cases/examples/hysteresis.yaml"};
  int slopes = 1, verbose = 0, markdown = 0, nfiles = 0;
  const char *files[32];
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--no-slopes"))
      slopes = 0;
    else if (!strcmp(argv[i], "-v"))
      verbose = 1;
    else if (!strcmp(argv[i], "--markdown"))
      markdown = 1;
    else if (nfiles < 32)
      files[nfiles++] = argv[i];
  }
  if (nfiles == 0)
    for (int i = 0; i < 3; i++) files[nfiles++] = defaults[i];
  char err[512];
  for (int fi = 0; fi < nfiles; fi++) {
    cp_group g;
    if (case_load(files[fi], &g, err, sizeof err) != 0) {
      fprintf(stderr, "modal_accuracy: %s\n", err);
      return 2;
    }
    for (int ci = 0; ci < g.ncase; ci++) {
      const cp_case *c = &g.cases[ci];
      double smin = c->analysis.sigma1_min, smax = c->analysis.sigma1_max, s2 = c->analysis.sigma2;
      int npts = c->analysis.sigma1_points;
      mc_metrics base[MC_NMETH];
      int nfe = 0;
      double A0;
      if (mc_run_all(&c->par, c->model, s2, smin, smax, npts, 0, base, &nfe, &A0, err, sizeof err) != 0) {
        fprintf(stderr, "modal_accuracy: %s: %s\n", c->name, err);
        group_free(&g);
        return 1;
      }
      double slope_a[MC_NMETH], slope_f[MC_NMETH], frange[2] = {NAN, NAN};
      for (int k = 0; k < MC_NMETH; k++) slope_a[k] = slope_f[k] = NAN;
      if (slopes) {
        if (verbose) fprintf(stderr, "%s:\n", c->name);
        if (mc_slopes(&c->par, c->model, s2, smin, smax, npts, A0, slope_a, slope_f, frange, verbose ? stderr : NULL, err,
                      sizeof err) != 0) {
          fprintf(stderr, "modal_accuracy: %s: %s\n", c->name, err);
          return 1;
        }
      }
      for (int m = 0; m < MC_NMETH; m++) {
        char a[32], b[32], w[64], f[32], sa[32], sf[32], fr[64] = "—";
        if (m == 0 && !isnan(frange[0])) snprintf(fr, sizeof fr, "%.3g … %.3g", frange[0], frange[1]);
        if (m > 0) fr[0] = '\0';
        pct(a, sizeof a, base[m].peak_a);
        pct(b, sizeof b, base[m].peak_b);
        pct(w, sizeof w, base[m].max_a);
        if (!isnan(base[m].max_a_at)) snprintf(w + strlen(w), sizeof w - strlen(w), " (%.3g)", base[m].max_a_at);
        num(f, sizeof f, nfe > 0 ? base[m].fold : NAN, "(exact: none)");
        num(sa, sizeof sa, slope_a[m], "—");
        num(sf, sizeof sf, slope_f[m], "—");
        if (buf_grow((void **)&rows, &caprows, nrows + 1, sizeof *rows) != 0) {
          fprintf(stderr, "modal_accuracy: out of memory\n");
          return 1;
        }
        const char *cells[NCOL] = {m == 0 ? c->name : "", mname[m], a, b, w, f, sa, sf, fr};
        for (int k = 0; k < NCOL; k++) snprintf(rows[nrows].cell[k], sizeof rows[nrows].cell[k], "%s", cells[k]);
        nrows++;
      }
    }
    group_free(&g);
  }
  print_table(markdown);
  free(rows);
  return 0;
}
