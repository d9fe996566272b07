/* modal_trace.c: the slaved reduction's steady states over a sigma1 grid ->
 * ordered branches through their folds (root counts, bisection), Hopf points;
 * the diagram's peaks and lines; comparing frequency responses
 * (docs/theory.md §8). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "log.h"
#include "modal.h"

/* ---- branches ------------------------------------------------------------ */

/* A track: states at increasing sigma1 between two ends; each end open (-1) or
 * joined at a fold to an end of another track (2 * track + end, end 0 = start). */
typedef struct {
  md_state *pt;
  size_t n, cap;
  int link[2];
  int used;
} track;

typedef struct {
  const md_system *sys;
  track *tr;
  size_t ntr, captr;
  int act[MD_MAX_STATES]; /* track of each current state (current states sorted by |w|) */
  int nact;
  int max_count;
  char *err;
  size_t errsz;
} tracer;

static int track_push(tracer *T, int t, const md_state *st) {
  track *k = &T->tr[t];
  if (buf_grow((void **)&k->pt, &k->cap, k->n + 1, sizeof *k->pt) != 0) return -1;
  k->pt[k->n++] = *st;
  return 0;
}

static int track_new(tracer *T) {
  if (buf_grow((void **)&T->tr, &T->captr, T->ntr + 1, sizeof *T->tr) != 0) return -1;
  memset(&T->tr[T->ntr], 0, sizeof T->tr[0]);
  T->tr[T->ntr].link[0] = T->tr[T->ntr].link[1] = -1;
  return (int)T->ntr++;
}

static int states_at(tracer *T, double sigma, md_state *S, int *n) {
  if (md_states(T->sys, 1.0 + sigma, S, n, T->err, T->errsz) != 0) return -1;
  if (*n > T->max_count) T->max_count = *n;
  return 0;
}

/* best assignment of the na states A into the nb >= na states B (least largest
 * distance), by trying every injective map (at most 5! = 120); perm[i] = index into B */
static void assign_rec(const md_state *A, int na, const md_state *B, int nb, int i, int *cur, int *used, double dmax,
                       double *best, int *perm) {
  if (dmax >= *best) return;
  if (i == na) {
    *best = dmax;
    memcpy(perm, cur, sizeof(int) * (size_t)na);
    return;
  }
  for (int j = 0; j < nb; j++) {
    if (used[j]) continue;
    used[j] = 1;
    cur[i] = j;
    assign_rec(A, na, B, nb, i + 1, cur, used, fmax(dmax, cabs(A[i].w - B[j].w)), best, perm);
    used[j] = 0;
  }
}

static double assign(const md_state *A, int na, const md_state *B, int nb, int *perm) {
  int cur[MD_MAX_STATES], used[MD_MAX_STATES] = {0};
  double best = INFINITY;
  if (na == 0) return 0.0;
  assign_rec(A, na, B, nb, 0, cur, used, 0.0, &best, perm);
  return best;
}

static double min_sep(const md_state *S, int n) {
  double d = INFINITY;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) d = fmin(d, cabs(S[i].w - S[j].w));
  return d;
}

/* a fold point between the two states a, b at sigma (their midpoint, re-described) */
static md_state fold_point(const md_system *s, const md_state *a, const md_state *b) {
  md_state f = *a;
  f.w = 0.5 * (a->w + b->w);
  f.ws = 0.5 * (a->ws + b->ws);
  md_describe(s, &f);
  f.fold = 1;
  return f;
}

/* advance the current states A (at sa, tracks T->act) to B at sb, subdividing
 * until every step is a plain continuation or a single fold */
static int advance(tracer *T, double sa, const md_state *A, int na, double sb, const md_state *B, int nb,
                   int depth) {
  double width = sb - sa, tiny = 1e-10 * (1.0 + fabs(sb));
  int perm[MD_MAX_STATES];
  if (na == nb) {
    double d = assign(A, na, B, nb, &perm[0]);
    double sep = fmin(min_sep(A, na), min_sep(B, nb));
    if (d <= 0.3 * sep || width <= tiny || depth > 60) {
      int act[MD_MAX_STATES];
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
      }
      memcpy(T->act, act, sizeof(int) * (size_t)nb);
      return 0;
    }
  } else if (abs(na - nb) == 2 && (width <= tiny || depth > 60)) {
    int act[MD_MAX_STATES], k = 0, lone[2];
    if (nb > na) { /* a pair is born: a new branch folds out of nothing */
      assign(A, na, B, nb, perm);
      int taken[MD_MAX_STATES] = {0};
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
        taken[perm[i]] = 1;
      }
      for (int j = 0; j < nb; j++)
        if (!taken[j]) lone[k++] = j;
      md_state f = fold_point(T->sys, &B[lone[0]], &B[lone[1]]);
      int t1 = track_new(T), t2 = track_new(T);
      if (t1 < 0 || t2 < 0) return -1;
      if (track_push(T, t1, &f) || track_push(T, t1, &B[lone[0]]) || track_push(T, t2, &f) ||
          track_push(T, t2, &B[lone[1]]))
        return -1;
      T->tr[t1].link[0] = 2 * t2;
      T->tr[t2].link[0] = 2 * t1;
      act[lone[0]] = t1;
      act[lone[1]] = t2;
    } else { /* a pair dies: the two tracks join at the fold */
      assign(B, nb, A, na, perm);
      int taken[MD_MAX_STATES] = {0};
      for (int j = 0; j < nb; j++) {
        if (track_push(T, T->act[perm[j]], &B[j]) != 0) return -1;
        act[j] = T->act[perm[j]];
        taken[perm[j]] = 1;
      }
      for (int i = 0; i < na; i++)
        if (!taken[i]) lone[k++] = i;
      md_state f = fold_point(T->sys, &A[lone[0]], &A[lone[1]]);
      int t1 = T->act[lone[0]], t2 = T->act[lone[1]];
      if (track_push(T, t1, &f) || track_push(T, t2, &f)) return -1;
      T->tr[t1].link[1] = 2 * t2 + 1;
      T->tr[t2].link[1] = 2 * t1 + 1;
    }
    memcpy(T->act, act, sizeof(int) * (size_t)nb);
    T->nact = nb;
    return 0;
  } else if (width <= tiny || depth > 60) {
    /* a state through infinity (the quintic's degree drops): it ends or starts a track */
    int act[MD_MAX_STATES], taken[MD_MAX_STATES] = {0};
    if (nb > na) {
      assign(A, na, B, nb, perm);
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
        taken[perm[i]] = 1;
      }
      for (int j = 0; j < nb; j++) {
        if (taken[j]) continue;
        int t = track_new(T);
        if (t < 0 || track_push(T, t, &B[j]) != 0) return -1;
        act[j] = t;
      }
    } else {
      assign(B, nb, A, na, perm);
      for (int j = 0; j < nb; j++) {
        if (track_push(T, T->act[perm[j]], &B[j]) != 0) return -1;
        act[j] = T->act[perm[j]];
      }
    }
    memcpy(T->act, act, sizeof(int) * (size_t)nb);
    T->nact = nb;
    return 0;
  }
  /* subdivide */
  double sm = 0.5 * (sa + sb);
  md_state M[MD_MAX_STATES];
  int nm;
  if (states_at(T, sm, M, &nm) != 0) return -1;
  if (advance(T, sa, A, na, sm, M, nm, depth + 1) != 0) return -1;
  return advance(T, sm, M, nm, sb, B, nb, depth + 1);
}

static int branch_push(md_branch *b, const md_state *st) {
  if (buf_grow((void **)&b->pt, &b->cap, b->n + 1, sizeof *b->pt) != 0) return -1;
  b->pt[b->n++] = *st;
  return 0;
}

static int diagram_new_branch(md_diagram *d) {
  if (buf_grow((void **)&d->br, &d->capb, d->nbranch + 1, sizeof *d->br) != 0) return -1;
  memset(&d->br[d->nbranch], 0, sizeof d->br[0]);
  return (int)d->nbranch++;
}

static int diagram_event(md_diagram *d, md_event_kind k, int b, int i, const md_state *st) {
  if (buf_grow((void **)&d->ev, &d->cape, d->nevent + 1, sizeof *d->ev) != 0) return -1;
  d->ev[d->nevent++] = (md_event){k, b, i, st->sigma1, *st};
  return 0;
}

/* walk the chain of tracks from track t entered at end e (0: start) into branch b */
static int walk(md_diagram *d, track *tr, int t, int e, int b) {
  for (;;) {
    track *k = &tr[t];
    k->used = 1;
    for (size_t i = 0; i < k->n; i++) {
      const md_state *st = &k->pt[e == 0 ? i : k->n - 1 - i];
      md_branch *B = &d->br[b];
      /* a fold point shared by two tracks is stored once */
      if (B->n > 0 && st->fold && B->pt[B->n - 1].fold && B->pt[B->n - 1].sigma1 == st->sigma1) continue;
      if (branch_push(B, st) != 0) return -1;
    }
    int far = 1 - e, next = k->link[far];
    if (next < 0) return 0;
    int nt = next / 2, ne = next % 2;
    if (tr[nt].used) return 0; /* a closed loop */
    t = nt;
    e = ne;
  }
}

/* Hopf points: trace through 0 with det > 0 between neighbours, by bisection */
static int find_hopf(md_diagram *d, char *err, size_t errsz) {
  for (size_t b = 0; b < d->nbranch; b++) {
    md_branch *B = &d->br[b];
    for (size_t i = 0; i + 1 < B->n; i++) {
      md_state lo = B->pt[i], hi = B->pt[i + 1];
      if (!(lo.det > 0.0 && hi.det > 0.0) || (lo.trace < 0.0) == (hi.trace < 0.0) || lo.fold || hi.fold) continue;
      for (int it = 0; it < 50; it++) {
        double sm = 0.5 * (lo.sigma1 + hi.sigma1);
        md_state S[MD_MAX_STATES];
        int n;
        if (md_states(&d->sys, 1.0 + sm, S, &n, err, errsz) != 0 || n == 0) return -1;
        double complex guess = 0.5 * (lo.w + hi.w);
        int best = 0;
        for (int k = 1; k < n; k++)
          if (cabs(S[k].w - guess) < cabs(S[best].w - guess)) best = k;
        if ((S[best].trace < 0.0) == (lo.trace < 0.0))
          lo = S[best];
        else
          hi = S[best];
      }
      if (diagram_event(d, MD_EV_HOPF, (int)b, (int)i, &lo) != 0) return -1;
    }
  }
  return 0;
}

int md_diagram_trace(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err,
                     size_t errsz) {
  memset(d, 0, sizeof *d);
  d->sys = *s;
  d->smin = smin;
  d->smax = smax;
  if (npts < 2 || !(smax > smin)) {
    cp_errf(err, errsz, "modal: need at least 2 points on an increasing sigma1 range");
    return -1;
  }
  tracer T = {.sys = &d->sys, .err = err, .errsz = errsz};
  md_state A[MD_MAX_STATES], B[MD_MAX_STATES];
  int na, nb, rc = -1;
  if (states_at(&T, smin, A, &na) != 0) goto done;
  for (int i = 0; i < na; i++) {
    int t = track_new(&T);
    if (t < 0 || track_push(&T, t, &A[i]) != 0) goto nomem;
    T.act[i] = t;
  }
  T.nact = na;
  for (int k = 1; k < npts; k++) {
    double sb = smin + (smax - smin) * k / (npts - 1);
    if (states_at(&T, sb, B, &nb) != 0) goto done;
    if (advance(&T, smin + (smax - smin) * (k - 1) / (npts - 1), A, na, sb, B, nb, 0) != 0) goto done;
    memcpy(A, B, sizeof B);
    na = nb;
  }
  /* join the tracks into branches: open chains first, then closed loops */
  for (int pass = 0; pass < 2; pass++)
    for (size_t t = 0; t < T.ntr; t++) {
      if (T.tr[t].used) continue;
      int e;
      if (T.tr[t].link[0] < 0)
        e = 0;
      else if (T.tr[t].link[1] < 0)
        e = 1;
      else if (pass == 1)
        e = 0;
      else
        continue;
      int b = diagram_new_branch(d);
      if (b < 0 || walk(d, T.tr, (int)t, e, b) != 0) goto nomem;
    }
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++)
      if (d->br[b].pt[i].fold && diagram_event(d, MD_EV_FOLD, (int)b, (int)i, &d->br[b].pt[i]) != 0) goto nomem;
  if (find_hopf(d, err, errsz) != 0) goto done;
  d->max_count = T.max_count;
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "modal: out of memory");
done:
  for (size_t t = 0; t < T.ntr; t++) free(T.tr[t].pt);
  free(T.tr);
  if (rc != 0) md_diagram_free(d);
  return rc;
}

void md_diagram_free(md_diagram *d) {
  if (!d) return;
  for (size_t b = 0; b < d->nbranch; b++) free(d->br[b].pt);
  free(d->br);
  free(d->ev);
  d->br = NULL;
  d->ev = NULL;
  d->nbranch = d->nevent = 0;
  d->capb = d->cape = 0;
}

double md_diagram_peak(const md_diagram *d, int which, double *sigma1) {
  double best = 0.0, at = NAN;
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++) {
      double a = which == 0 ? d->br[b].pt[i].amp_xi : d->br[b].pt[i].amp_th;
      if (d->br[b].pt[i].valid && a > best) {
        best = a;
        at = d->br[b].pt[i].sigma1;
      }
    }
  if (sigma1) *sigma1 = at;
  return best;
}

/* ---- comparing frequency responses --------------------------------------- */

double md_lines_peak(const md_line *L, int nl, double *at) {
  double best = 0.0, s = NAN, s0 = INFINITY, s1 = -INFINITY;
  for (int l = 0; l < nl; l++)
    for (size_t i = 0; i < L[l].n; i++) s0 = fmin(s0, L[l].sigma1[i]), s1 = fmax(s1, L[l].sigma1[i]);
  for (int l = 0; l < nl; l++) {
    const double *x = L[l].sigma1, *a = L[l].amp;
    size_t im = 0;
    for (size_t i = 1; i < L[l].n; i++)
      if (a[i] > a[im]) im = i;
    if (L[l].n == 0) continue;
    double am = a[im], sm = x[im];
    if (im > 0 && im + 1 < L[l].n) {
      /* the vertex of the parabola through the three points around the largest,
       * in arclength of the curve scaled to the window and the amplitude */
      double ws = s1 > s0 ? s1 - s0 : 1.0, wa = am > 0.0 ? am : 1.0;
      double h0 = hypot((x[im] - x[im - 1]) / ws, (a[im] - a[im - 1]) / wa);
      double h1 = hypot((x[im + 1] - x[im]) / ws, (a[im + 1] - a[im]) / wa);
      double t[3] = {-h0, 0.0, h1}, y[3] = {a[im - 1], a[im], a[im + 1]};
      double d01 = (y[1] - y[0]) / (t[1] - t[0]), d12 = (y[2] - y[1]) / (t[2] - t[1]);
      double c2 = (d12 - d01) / (t[2] - t[0]), c1 = d01 - c2 * (t[0] + t[1]);
      if (c2 < 0.0 && h0 > 0.0 && h1 > 0.0) {
        double tv = -c1 / (2.0 * c2);
        if (tv > t[0] && tv < t[2]) {
          am = y[1] + c1 * tv + c2 * tv * tv;
          sm = tv < 0 ? x[im] + (x[im] - x[im - 1]) * tv / h0 : x[im] + (x[im + 1] - x[im]) * tv / h1;
        }
      }
    }
    if (am > best) {
      best = am;
      s = sm;
    }
  }
  if (at) *at = s;
  return best;
}

double md_lines_max_relerr(const md_line *m, int nm, const md_line *ref, int nref, double *at) {
  double worst = 0.0, ws = NAN;
  for (int r = 0; r < nref; r++)
    for (size_t i = 0; i < ref[r].n; i++) {
      double s = ref[r].sigma1[i], A = ref[r].amp[i], best = INFINITY;
      for (int l = 0; l < nm; l++)
        for (size_t j = 0; j + 1 < m[l].n; j++) {
          double s0 = m[l].sigma1[j], s1 = m[l].sigma1[j + 1], tol = 1e-9 * (1.0 + fabs(s));
          if (!(fmin(s0, s1) - tol <= s && s <= fmax(s0, s1) + tol)) continue;
          double t = s1 != s0 ? fmin(1.0, fmax(0.0, (s - s0) / (s1 - s0))) : 0.0;
          double Am = m[l].amp[j] + t * (m[l].amp[j + 1] - m[l].amp[j]);
          best = fmin(best, fabs(Am - A));
        }
      double e = isfinite(best) ? (A > 0.0 ? best / A : 0.0) : 1.0;
      if (e > worst) {
        worst = e;
        ws = s;
      }
    }
  if (at) *at = ws;
  return worst;
}

double md_fold_error(const double *fm, int nfm, const double *fref, int nfref) {
  if (nfref == 0) return 0.0;
  if (nfm == 0) return INFINITY;
  double worst = 0.0;
  for (int i = 0; i < nfref; i++) {
    double best = INFINITY;
    for (int j = 0; j < nfm; j++) best = fmin(best, fabs(fm[j] - fref[i]));
    worst = fmax(worst, best);
  }
  return worst;
}

int md_next_run(const md_branch *B, size_t *i, size_t *j) {
  while (*i < B->n && !B->pt[*i].valid) (*i)++;
  if (*i >= B->n) return 0;
  *j = *i;
  while (*j < B->n && B->pt[*j].valid) (*j)++;
  return 1;
}

int md_diagram_lines(const md_diagram *d, int which, md_line *L, int maxl, double **buf) {
  size_t tot = 0;
  for (size_t b = 0; b < d->nbranch; b++) tot += d->br[b].n;
  double *v = malloc(sizeof(double) * (2 * tot + 1));
  if (!v) return -1;
  *buf = v;
  int nl = 0;
  for (size_t b = 0; b < d->nbranch; b++) {
    const md_branch *B = &d->br[b];
    for (size_t i = 0, j; md_next_run(B, &i, &j); i = j) {
      if (nl < maxl) {
        size_t n = j - i;
        for (size_t k = 0; k < n; k++) {
          v[k] = B->pt[i + k].sigma1;
          v[n + k] = which == 0 ? B->pt[i + k].amp_xi : B->pt[i + k].amp_th;
        }
        L[nl++] = (md_line){n, v, v + n};
        v += 2 * n;
      }
    }
  }
  return nl;
}
