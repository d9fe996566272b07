/* case_keys.c: the key table (every case-file key, one row) -> defaults
 * and the key reference (README's "Case file keys", `cartpend keys`).
 *
 * Adding a key is one row here plus its field in cp_case; the loader, the
 * defaults, the bounds checks and the reference all read the row. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_int.h"

_Static_assert(sizeof(cp_model) == sizeof(int) && sizeof(cp_method) == sizeof(int), "enum keys are stored as int");

/* ---- the key table ----------------------------------------------------- */

static const cp_keyword W_MODEL[] = {{"full", CP_MODEL_FULL}, {"small-angle", CP_MODEL_SMALL}, {"small_angle", CP_MODEL_SMALL}, {NULL, 0}};
static const cp_keyword W_METHOD[] = {{"adams", CP_METHOD_ADAMS}, {"bdf", CP_METHOD_BDF}, {NULL, 0}};
static const cp_keyword W_TIMEUNIT[] = {{"tau", 1}, {"seconds", 0}, {"s", 0}, {NULL, 0}};
static const cp_keyword W_BACKEND[] = {{"osmesa", 0}, {"egl", 0}, {"", 0}, {NULL, 0}};
static const cp_keyword W_FOLD2P[] = {{"", 0}, {"f", 0}, {"c1", 0}, {"c2", 0}, {"K", 0}, {"mu", 0}, {"alpha", 0}, {NULL, 0}};
static const cp_keyword W_FORMATS[] = {{"png", 0}, {"svg", 0}, {"pdf", 0}, {NULL, 0}};

static const double D_ZERO3[3] = {0, 0, 0}, D_ZERO2[2] = {0, 0};
static const double D_BG[3] = {0.97, 0.97, 0.96}, D_CART[3] = {0.20, 0.42, 0.72}, D_LINK[3] = {0.85, 0.50, 0.15},
                    D_SPRING[3] = {0.55, 0.57, 0.60}, D_ARROW[3] = {0.80, 0.12, 0.12};
static const double D_WINDOWS[2] = {100.0, 200.0};

#define FLD(field) .off = offsetof(cp_case, field), .size = sizeof(((cp_case *)0)->field)
#define SW CP_KF_SWEEP
#define POS (CP_KF_LO_OPEN)

/* one row per key kind; bounds inclusive unless POS (> lo) */
#define NUM(s, k, field, d, l, h, fl, u, hp) \
  {s, k, CP_KEY_NUM, FLD(field), .dflt = d, .lo = l, .hi = h, .flags = fl, .unit = u, .help = hp}
#define INT(s, k, field, d, l, h, u, hp) \
  {s, k, CP_KEY_INT, FLD(field), .dflt = d, .lo = l, .hi = h, .flags = SW, .unit = u, .help = hp}
#define BOOL(s, k, field, d, hp) {s, k, CP_KEY_BOOL, FLD(field), .dflt = d, .lo = 0, .hi = 1, .help = hp}
#define STR(s, k, field, d, hp) {s, k, CP_KEY_STR, FLD(field), .sdflt = d, .help = hp}
#define CASES(s, k, field, d, hp) {s, k, CP_KEY_STR, FLD(field), .sdflt = d, .flags = CP_KF_CASES, .help = hp}
#define WORDS(s, k, field, d, w, fl, hp) {s, k, CP_KEY_STR, FLD(field), .sdflt = d, .words = w, .flags = fl, .help = hp}
#define ENUM(s, k, field, d, w, hp) {s, k, CP_KEY_ENUM, FLD(field), .dflt = d, .words = w, .flags = SW, .help = hp}
#define VEC(s, k, field, n, d, l, h, fl, hp) \
  {s, k, CP_KEY_LIST, FLD(field), .vdflt = d, .lo = l, .hi = h, .flags = fl, .nmin = n, .nmax = n, .help = hp}
/* a list of 0..n numbers, empty by default, its count in cnt */
#define VECN(s, k, field, cnt, n, l, h, fl, hp)                                                                   \
  {s, k, CP_KEY_LIST, FLD(field), .lo = l, .hi = h, .flags = fl, .nmin = 0, .nmax = n,                          \
   .cnt_off = offsetof(cp_case, cnt), .help = hp}
#define PAR(k, g, d, l, fl, u, hp) \
  {"parameters", k, CP_KEY_NUM, .dflt = d, .lo = l, .hi = NOLIM, .flags = CP_KF_PARAM | SW | (fl), .param = g, .unit = u, .help = hp}

const cp_keydef CP_KEYS[] = {
    STR("", "name", name, "", "case name, file-name safe (default: the file name)"),
    STR("", "title", title, "", "page title"),
    STR("", "description", description, "", "free text for the report page"),
    STR("", "label", label, "", "legend label (default: from the swept values)"),
    ENUM("", "model", model, CP_MODEL_FULL, W_MODEL, "equations (6)-(7) or the small-angle (8)-(9)"),
    STR("", "output", outdir, "", "folder under OUT for this case's files (default: its name)"),
    STR("", "paper_claim", paper_claim, "", "what the paper states, shown beside what the equations give"),
    STR("", "figure_note", figure_note, "", "caption note (what was assumed)"),

    PAR("M", G_M, NAN, 0, POS, "kg", "cart mass (physical, paper form)"),
    PAR("m", G_m, NAN, 0, POS, "kg", "link mass (physical, paper form)"),
    PAR("l", G_l, NAN, 0, POS, "m", "link length (physical form)"),
    PAR("k", G_k, NAN, 0, POS, "N/m", "spring stiffness (physical form)"),
    PAR("b1", G_b1, 0, 0, 0, "N s/m", "cart damping (physical form)"),
    PAR("b2", G_b2, 0, 0, 0, "N m s", "hinge damping (physical form)"),
    PAR("F", G_F, 0, -NOLIM, 0, "N", "force amplitude F* (physical form)"),
    PAR("Omega", G_Omega, NAN, 0, POS, "rad/s", "forcing frequency (default: omega1)"),
    PAR("g", G_g, 9.81, 0, POS, "m/s^2", "gravity"),
    PAR("omega1", G_omega1, NAN, 0, POS, "1/s", "sqrt(k/J) (paper form)"),
    PAR("omega2", G_omega2, NAN, 0, POS, "1/s", "sqrt(3g/2l) (paper form)"),
    PAR("c1", G_c1, 0, 0, 0, "", "dimensionless cart damping (paper, dimensionless form)"),
    PAR("c2", G_c2, 0, 0, 0, "", "dimensionless hinge damping (paper, dimensionless form)"),
    PAR("f", G_f, 0, -NOLIM, 0, "", "dimensionless force amplitude (paper, dimensionless form)"),
    PAR("p", G_p, 1, 0, POS, "", "Omega/omega1 (paper, dimensionless form)"),
    PAR("mu", G_mu, NAN, 0, POS, "", "m/2J (dimensionless form)"),
    PAR("alpha", G_alpha, NAN, 0, POS, "", "3J/m (dimensionless form)"),
    PAR("K", G_K, NAN, 0, POS, "", "omega2/omega1 (dimensionless form)"),

    NUM("initial", "xi", y0[0], 0, -NOLIM, NOLIM, SW, "", "X/l at tau_start"),
    NUM("initial", "xi_dot", y0[1], 0, -NOLIM, NOLIM, SW, "", "dxi/dtau"),
    NUM("initial", "theta", y0[2], 0, -NOLIM, NOLIM, SW, "rad", "link angle"),
    NUM("initial", "theta_dot", y0[3], 0, -NOLIM, NOLIM, SW, "", "dtheta/dtau"),

    NUM("time", "tau_start", tau0, 0, 0, 1e5, SW, "", "start of integration"),
    NUM("time", "tau_end", tau1, 200, 0, 1e5, SW | POS, "", "end of integration (caps the work with max_steps)"),
    NUM("time", "dtau", dtau, 0.1, 0, NOLIM, SW | POS, "", "output spacing"),
    INT("time", "max_samples", max_samples, 1e6, 1, 1e8, "", "refuse more output samples (tau window / dtau)"),

    ENUM("solver", "method", method, CP_METHOD_ADAMS, W_METHOD, "CVODE's linear multistep family"),
    NUM("solver", "rtol", rtol, 1e-10, 0, 1, SW | POS, "", "relative tolerance"),
    NUM("solver", "atol", atol, 1e-12, 0, NOLIM, SW | POS, "", "absolute tolerance"),
    INT("solver", "max_steps", max_steps, 500000, 1, 1e9, "", "CVODE mxstep (steps per output sample)"),

    BOOL("analysis", "enabled", analysis.enabled, 1, "run the analysis stage"),
    NUM("analysis", "sigma1_min", analysis.sigma1_min, -0.1, -NOLIM, NOLIM, SW, "", "detuning range p = 1 + sigma1: lower end"),
    NUM("analysis", "sigma1_max", analysis.sigma1_max, 0.1, -NOLIM, NOLIM, SW, "", "upper end (> sigma1_min)"),
    INT("analysis", "sigma1_points", analysis.sigma1_points, 201, 2, 100001, "", "samples of the detuning range"),
    NUM("analysis", "sigma2", analysis.sigma2, 0.003, -NOLIM, NOLIM, SW, "", "internal detuning, 1 = K + sigma2"),
    NUM("analysis", "eps", analysis.eps, 0, 0, NOLIM, SW, "", "small parameter of the MMS scaling (0: mu)"),
    NUM("analysis", "a0", analysis.a0, -1, -NOLIM, NOLIM, SW, "", "slow-flow initial amplitude a (< 0: from the initial state)"),
    NUM("analysis", "b0", analysis.b0, -1, -NOLIM, NOLIM, SW, "", "slow-flow initial amplitude b (< 0: from the initial state)"),
    NUM("analysis", "theta1_0", analysis.phase1_0, 0, -NOLIM, NOLIM, SW, "rad", "slow-flow initial phase theta1"),
    NUM("analysis", "theta2_0", analysis.phase2_0, 0, -NOLIM, NOLIM, SW, "rad", "slow-flow initial phase theta2"),
    BOOL("analysis", "exact", analysis.exact, 1, "exact periodic responses (shooting, continuation; ~1-2 s a case)"),
    BOOL("analysis", "sweeps", analysis.sweeps, 0, "up/down sweeps in time (slow: opt in)"),
    INT("analysis", "sweep_points", analysis.sweep_points, 41, 2, 1001, "", "sigma1 values per sweep"),
    BOOL("analysis", "hb", analysis.hb, 0, "harmonic balance of the full equations beside shooting (H by a convergence test; ~1 s)"),
    WORDS("analysis", "fold2p", analysis.fold2p, "", W_FOLD2P, 0,
          "continue the folds and Neimark-Sacker points of the harmonic-balance response in this parameter (f, c1, c2, K, mu, alpha)"),
    VEC("analysis", "fold2p_range", analysis.fold2p_range, 2, D_ZERO2, -NOLIM, NOLIM, 0,
        "range of the fold2p parameter ([0, 0]: a quarter to three times the case's value)"),
    BOOL("analysis", "wide", analysis.wide, 1,
         "with exact: also the exact response over a sigma1 window holding both coupled linear frequencies (harmonic balance; its own figure)"),
    VEC("analysis", "wide_range", analysis.wide_range, 2, D_ZERO2, -1, NOLIM, 0,
        "that window ([0, 0]: both linear frequencies with half their gap on either side)"),
    NUM("analysis", "shoot_rtol", analysis.shoot_rtol, 1e-10, 0, 1e-3, SW | POS, "",
        "CVODE relative tolerance of a shooting period (exact, sweeps, exact_at)"),
    NUM("analysis", "shoot_atol", analysis.shoot_atol, 1e-12, 0, 1e-3, SW | POS, "", "its absolute tolerance"),
    NUM("analysis", "shoot_tol", analysis.shoot_tol, 1e-9, 0, 1e-3, SW | POS, "",
        "periodicity accepted by Newton and the continuation (max norm of y(T) - y(0))"),
    INT("analysis", "shoot_samples", analysis.shoot_samples, 128, 8, 65536, "",
        "samples per period for the harmonics, peak-to-peak amplitudes and sampled orbits"),
    NUM("analysis", "slowflow_rtol", analysis.slowflow_rtol, 1e-10, 0, 1e-3, SW | POS, "",
        "CVODE relative tolerance of the slow-flow time histories"),
    NUM("analysis", "slowflow_atol", analysis.slowflow_atol, 1e-12, 0, 1e-3, SW | POS, "", "their absolute tolerance"),
    VECN("analysis", "exact_at", analysis.exact_at, analysis.n_exact_at, CP_EXACT_AT_MAX, -1, NOLIM, POS,
         "exact periodic orbits at these sigma1 (exact_at.csv: initial state, period, amplitudes, Floquet multipliers)"),
    BOOL("analysis", "exact_at_orbits", analysis.exact_at_orbits, 0,
         "also exact_at_orbits.csv: each exact_at orbit sampled shoot_samples times over its period"),
    BOOL("analysis", "accuracy_slopes", analysis.accuracy_slopes, 0,
         "the accuracy row also fits each asymptotic method's error slopes in f (four rescaled sets, each with its exact response)"),

    BOOL("animation", "enabled", anim.enabled, 1, "render frames and a still"),
    INT("animation", "width", anim.width, 1280, CP_ANIM_MIN_SIDE, CP_ANIM_MAX_SIDE, "pixels", "picture width (width x height at most 7680 x 4320 pixels)"),
    INT("animation", "height", anim.height, 720, CP_ANIM_MIN_SIDE, CP_ANIM_MAX_SIDE, "pixels", "picture height"),
    NUM("animation", "fps", anim.fps, 25, 0, NOLIM, SW | POS, "", "frames per unit of time_unit"),
    ENUM("animation", "time_unit", anim.time_in_tau, 1, W_TIMEUNIT, "unit of start, end, still_at and fps (seconds needs physical parameters)"),
    NUM("animation", "start", anim.t_start, 0, -NOLIM, NOLIM, SW, "", "frame window start (inside the simulated range)"),
    NUM("animation", "end", anim.t_end, 20, -NOLIM, NOLIM, SW, "", "frame window end"),
    NUM("animation", "still_at", anim.still_at, -1, -NOLIM, NOLIM, SW, "", "time of the still (< 0: none)"),
    INT("animation", "msaa", anim.msaa, 1, 0, 16, "", "0 none, 1 FXAA (CPU), >= 2 multisample FBO samples"),
    BOOL("animation", "overlay", anim.overlay, 1, "draw the text overlay"),
    NUM("animation", "x_scale", anim.x_scale, 1, 0, NOLIM, SW | POS, "", "exaggerate the cart displacement in the picture"),
    VEC("animation", "camera_eye", anim.cam_eye, 3, D_ZERO3, -NOLIM, NOLIM, 0, "camera position, m (eye = target: automatic)"),
    VEC("animation", "camera_target", anim.cam_target, 3, D_ZERO3, -NOLIM, NOLIM, 0, "camera target, m"),
    NUM("animation", "fov_deg", anim.fov_deg, 30, -NOLIM, 170, SW, "deg", "vertical field of view (<= 0: orthographic)"),
    NUM("animation", "ortho_height", anim.ortho_height, 0, 0, NOLIM, SW, "m", "height visible when orthographic (0: automatic)"),
    VEC("animation", "background", anim.bg, 3, D_BG, 0, 1, 0, "RGB 0..1"),
    VEC("animation", "cart_color", anim.cart_rgb, 3, D_CART, 0, 1, 0, "RGB 0..1"),
    VEC("animation", "link_color", anim.link_rgb, 3, D_LINK, 0, 1, 0, "RGB 0..1"),
    VEC("animation", "spring_color", anim.spring_rgb, 3, D_SPRING, 0, 1, 0, "RGB 0..1"),
    VEC("animation", "arrow_color", anim.arrow_rgb, 3, D_ARROW, 0, 1, 0, "RGB 0..1"),
    INT("animation", "png_level", anim.png_level, 1, 0, 9, "", "zlib level"),
    INT("animation", "png_filter", anim.png_filter, 0, 0, 5, "", "0 none, 1 sub, 2 up, 3 avg, 4 paeth, 5 all"),
    INT("animation", "max_frames", anim.max_frames, 20000, 1, (double)CP_ANIM_FRAMES_HARD_MAX, "",
        "refuse more frames unless force"),
    BOOL("animation", "force", anim.force, 0, "allow more than max_frames (never past 10^7)"),
    WORDS("animation", "backend", anim.backend, "", W_BACKEND, 0, "render back end (empty: automatic or CARTPEND_GL)"),
    CASES("animation", "cases", anim.cases, "first", "the cases of a sweep or study whose frames are rendered (a list: [0, 5] or \"0, 5\")"),

    STR("paper_figures", "time_history", pfig_time_history, "", "paper figure the time histories reproduce, e.g. Fig. 2"),
    STR("paper_figures", "modulation", pfig_modulation, "", "e.g. Figs 6-7"),
    STR("paper_figures", "frequency_response", pfig_frc, "", "e.g. Figs 10-11"),
    STR("paper_figures", "model", pfig_model, "", "e.g. Fig. 1"),

    BOOL("figures", "enabled", plot.enabled, 1, "draw the figures"),
    WORDS("figures", "formats", plot.formats, "png,svg,pdf", W_FORMATS, CP_KF_CSV, "comma list"),
    NUM("figures", "width_mm", plot.width_mm, 175, 10, 1000, SW, "mm", "figure width"),
    NUM("figures", "height_mm", plot.height_mm, 0, 10, 1000, SW | CP_KF_ZERO_OK, "mm", "figure height (0: from the aspect)"),
    NUM("figures", "font_pt", plot.font_pt, 8, 4, 30, SW, "pt", "font size"),
    NUM("figures", "dpi", plot.dpi, 300, 50, 2400, SW, "", "PNG resolution (at most 32767 pixels a side, 1.2e8 in all)"),
    VEC("figures", "windows", plot.windows, 2, D_WINDOWS, 0, NOLIM, POS, "tau windows of the two time-history rows"),
    CASES("figures", "cases", plot.cases, "auto", "the cases that draw their own figures (MMS vs exact, fold2p, the still); the group figures and maps are drawn in any case"),
};
const size_t CP_NKEYS = sizeof CP_KEYS / sizeof CP_KEYS[0];
#define KEYS CP_KEYS
#define NKEYS CP_NKEYS

const char *const CP_SECTIONS[] = {"parameters", "initial", "time",    "solver",
                                 "analysis",   "animation", "figures", "paper_figures"};
const size_t CP_NSECTIONS = sizeof CP_SECTIONS / sizeof CP_SECTIONS[0];

const cp_keydef *case_keys(size_t *n) {
  if (n) *n = NKEYS;
  return KEYS;
}

const cp_keydef *key_find(const char *section, const char *key) {
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(KEYS[i].section, section) && !strcmp(KEYS[i].key, key)) return &KEYS[i];
  return NULL;
}

/* ---- bounds and words ---------------------------------------------------- */

int key_check_value(const cp_keydef *k, double v, char *msg, size_t n) {
  if ((k->flags & CP_KF_ZERO_OK) && v == 0.0) return 0;
  int lo_ok = (k->flags & CP_KF_LO_OPEN) ? v > k->lo : v >= k->lo;
  const char *sp = k->unit && k->unit[0] ? " " : "", *unit = k->unit ? k->unit : "";
  char lo[32], hi[32];
  num_text(lo, sizeof lo, k->lo);
  num_text(hi, sizeof hi, k->hi);
  if (lo_ok && v <= k->hi) return 0;
  if (!lo_ok && k->lo >= 0 && !(v > 0.0))
    snprintf(msg, n, "must %s, got %g", (k->lo > 0 || (k->flags & CP_KF_LO_OPEN)) ? "be positive" : "not be negative", v);
  else if (k->hi >= NOLIM)
    snprintf(msg, n, "%g must be %s %s%s%s", v, (k->flags & CP_KF_LO_OPEN) ? ">" : ">=", lo, sp, unit);
  else if (k->lo <= -NOLIM)
    snprintf(msg, n, "%g must be <= %s%s%s", v, hi, sp, unit);
  else
    snprintf(msg, n, "%g is outside %s..%s%s%s%s", v, lo, hi, sp, unit, (k->flags & CP_KF_ZERO_OK) ? " (or 0)" : "");
  return -1;
}

int key_check_word(const cp_keydef *k, const char *s, int *value, char *msg, size_t n) {
  for (int i = 0; k->words[i].word; i++)
    if (!strcmp(k->words[i].word, s)) return *value = k->words[i].value, 0;
  cp_str list = {0};
  words_text(&list, k->words, k->type == CP_KEY_ENUM, "'");
  snprintf(msg, n, "expected %s, got '%.60s'", str_cstr(&list), s);
  str_free(&list);
  return -1;
}

int key_check_csv(const cp_keydef *k, const char *s, char *msg, size_t n) {
  int ntok = 0, v;
  for (const char *p = s; *p;) {
    while (*p == ',' || isspace((unsigned char)*p)) p++;
    if (!*p) break;
    const char *q = p;
    while (*q && *q != ',' && !isspace((unsigned char)*q)) q++;
    char tok[32];
    if ((size_t)(q - p) >= sizeof tok) return snprintf(msg, n, "'%.40s' is not in the list", p), -1;
    memcpy(tok, p, (size_t)(q - p));
    tok[q - p] = '\0';
    if (key_check_word(k, tok, &v, msg, n) != 0) return -1;
    ntok++;
    p = q;
  }
  if (ntok == 0) return snprintf(msg, n, "empty list"), -1;
  return 0;
}

/* ---- case selections ---------------------------------------------------- */

#define SEL_AUTO_ALL 8 /* "auto": every case of a group this small */

/* Check the comma list sel; *hit = 1 when it lists want (hit NULL: check
 * only); *max_index its largest.  0, or -1 + msg. */
static int sel_list(const char *sel, int want, int *hit, int *max_index, char *msg, size_t n) {
  int count = 0;
  *max_index = -1;
  for (const char *p = sel; *p;) {
    while (*p == ',' || isspace((unsigned char)*p)) p++;
    if (!*p) break;
    if (!isdigit((unsigned char)*p))
      return snprintf(msg, n, "expected first, all, none, auto or case indices from 0, got '%.40s'", p), -1;
    char *e;
    long v = strtol(p, &e, 10);
    if (v > CP_GROUP_MAX_CASES || (*e && *e != ',' && !isspace((unsigned char)*e)))
      return snprintf(msg, n, "'%.40s' is not a case index", p), -1;
    if (v > *max_index) *max_index = (int)v;
    if (hit && v == want) *hit = 1;
    count++;
    p = e;
  }
  if (count == 0) return snprintf(msg, n, "empty case list"), -1;
  return 0;
}

static int sel_word(const char *sel, const char *w) { return strcmp(sel, w) == 0; }

int case_sel_check(const char *sel, int *max_index, char *msg, size_t n) {
  *max_index = -1;
  if (sel_word(sel, "first") || sel_word(sel, "all") || sel_word(sel, "none") || sel_word(sel, "auto")) return 0;
  return sel_list(sel, -1, NULL, max_index, msg, n);
}

int case_sel_has(const char *sel, int index, int ncase) {
  if (sel_word(sel, "all")) return 1;
  if (sel_word(sel, "none")) return 0;
  if (sel_word(sel, "first")) return index == 0;
  if (sel_word(sel, "auto")) return ncase <= SEL_AUTO_ALL || index == 0;
  int hit = 0, mx;
  char msg[8];
  return sel_list(sel, index, &hit, &mx, msg, sizeof msg) == 0 && hit;
}

/* ---- defaults ---------------------------------------------------------- */

void key_default(const cp_keydef *k, char *f, int *count) {
  if (k->flags & CP_KF_PARAM) return;
  switch (k->type) {
    case CP_KEY_NUM: *(double *)(void *)f = k->dflt; break;
    case CP_KEY_INT:
      if (k->size == sizeof(long)) *(long *)(void *)f = (long)k->dflt;
      else *(int *)(void *)f = (int)k->dflt;
      break;
    case CP_KEY_BOOL:
    case CP_KEY_ENUM: *(int *)(void *)f = (int)k->dflt; break;
    case CP_KEY_STR: snprintf(f, k->size, "%s", k->sdflt ? k->sdflt : ""); break;
    case CP_KEY_LIST: /* no vdflt: an empty list (VECN) */
      if (k->vdflt) memcpy(f, k->vdflt, (size_t)k->nmax * sizeof(double));
      if (count) *count = k->vdflt ? k->nmax : 0;
      break;
  }
}

double param_default(int g) {
  for (size_t i = 0; i < NKEYS; i++)
    if ((KEYS[i].flags & CP_KF_PARAM) && KEYS[i].param == g) return KEYS[i].dflt;
  return NAN;
}

void case_defaults(cp_case *c) {
  memset(c, 0, sizeof *c);
  for (size_t i = 0; i < NKEYS; i++) {
    const cp_keydef *k = &KEYS[i];
    int *count = k->type == CP_KEY_LIST && k->nmin < k->nmax ? (int *)(void *)((char *)c + k->cnt_off) : NULL;
    key_default(k, (char *)c + k->off, count);
  }
  c->given = CP_GIVEN_DIMLESS;
  c->phys.g = param_default(G_g);
  c->par.p = param_default(G_p);
}

void case_warn(cp_case *c, const char *fmt, ...) {
  if (c->nwarn >= CP_MAX_WARN) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->warn[c->nwarn], sizeof c->warn[0], fmt, ap);
  va_end(ap);
  c->nwarn++;
}

/* ---- the key reference ------------------------------------------------- */

void num_text(char *out, size_t n, double v) {
  if (v >= NOLIM) snprintf(out, n, "∞");
  else if (v <= -NOLIM) snprintf(out, n, "−∞");
  else snprintf(out, n, "%g", v);
}

/* "a, b or c" of a word list; for enum keys, aliases (a value already
 * listed) are left out */
void words_text(cp_str *s, const cp_keyword *w, int is_enum, const char *quote) {
  int n = 0, shown[32];
  for (int i = 0; w[i].word && n < 32; i++) {
    int alias = 0;
    for (int j = 0; j < n && is_enum; j++)
      if (w[shown[j]].value == w[i].value) alias = 1;
    if (!alias) shown[n++] = i;
  }
  for (int i = 0; i < n; i++) {
    const char *word = w[shown[i]].word, *sep = i == 0 ? "" : i == n - 1 ? " or " : ", ";
    if (word[0]) str_addf(s, "%s%s%s%s", sep, quote, word, quote);
    else str_addf(s, "%sempty", sep);
  }
}

static void key_default_text(const cp_keydef *k, cp_str *s) {
  char a[64];
  switch (k->type) {
    case CP_KEY_NUM:
    case CP_KEY_INT:
      if (isnan(k->dflt)) str_add(s, "—");
      else num_text(a, sizeof a, k->dflt), str_addf(s, "`%s`", a);
      break;
    case CP_KEY_BOOL: str_add(s, k->dflt != 0 ? "`true`" : "`false`"); break;
    case CP_KEY_ENUM:
      for (int i = 0; k->words[i].word; i++)
        if (k->words[i].value == (int)k->dflt) {
          str_addf(s, "`%s`", k->words[i].word);
          break;
        }
      break;
    case CP_KEY_STR: str_add(s, k->sdflt && k->sdflt[0] ? "" : "—"); if (k->sdflt && k->sdflt[0]) str_addf(s, "`%s`", k->sdflt); break;
    case CP_KEY_LIST:
      str_add(s, "`[");
      for (int i = 0; k->vdflt && i < k->nmax; i++) num_text(a, sizeof a, k->vdflt[i]), str_addf(s, "%s%s", i ? ", " : "", a);
      str_add(s, "]`");
      break;
  }
}

static void key_range_text(const cp_keydef *k, cp_str *s) {
  char lo[64], hi[64];
  num_text(lo, sizeof lo, k->lo);
  num_text(hi, sizeof hi, k->hi);
  switch (k->type) {
    case CP_KEY_NUM:
    case CP_KEY_INT:
    case CP_KEY_LIST:
      if (k->type == CP_KEY_LIST)
        str_addf(s, "%s%d numbers", k->nmin < k->nmax ? "up to " : "", k->nmax),
            str_add(s, k->lo > -NOLIM || k->hi < NOLIM ? ", each " : "");
      if (k->lo <= -NOLIM && k->hi >= NOLIM) {
        if (k->type != CP_KEY_LIST) str_add(s, k->type == CP_KEY_INT ? "integer" : "any");
      } else if (k->hi >= NOLIM) {
        str_addf(s, "%s %s", (k->flags & CP_KF_LO_OPEN) ? ">" : "≥", lo);
      } else if (k->lo <= -NOLIM) {
        str_addf(s, "≤ %s", hi);
      } else {
        str_addf(s, "%s%s … %s]", (k->flags & CP_KF_LO_OPEN) ? "(" : "[", lo, hi);
      }
      if (k->flags & CP_KF_ZERO_OK) str_add(s, " or 0");
      break;
    case CP_KEY_BOOL: str_add(s, "true, false"); break;
    case CP_KEY_ENUM: words_text(s, k->words, 1, "`"); break;
    case CP_KEY_STR:
      if (k->flags & CP_KF_CASES) {
        str_add(s, "`first`, `all`, `none`, `auto` (all up to 8 cases, else first) or a list of case indices from 0");
      } else if (k->words) {
        if (k->flags & CP_KF_CSV) str_add(s, "comma list of ");
        words_text(s, k->words, 0, "`");
      } else {
        str_addf(s, "text, < %zu bytes", k->size);
      }
      break;
  }
}

int case_keys_markdown(char **out) {
  cp_str s = {0};
  const char *prev = NULL;
  for (size_t i = 0; i < NKEYS; i++) {
    const cp_keydef *k = &KEYS[i];
    if (!prev || strcmp(prev, k->section) != 0) {
      str_addf(&s, "%s| %s | default | values | unit | sweep | what |\n| --- | --- | --- | --- | --- | --- |\n", prev ? "\n" : "",
               k->section[0] ? k->section : "(top level)");
      prev = k->section;
    }
    str_addf(&s, "| `%s` | ", k->key);
    key_default_text(k, &s);
    str_add(&s, " | ");
    key_range_text(k, &s);
    str_addf(&s, " | %s | %s | %s |\n", k->unit ? k->unit : "", (k->flags & CP_KF_SWEEP) ? "yes" : "", k->help);
  }
  if (!s.s) str_add(&s, "");
  if (!s.s) return -1;
  *out = s.s;
  return 0;
}

int case_keys_main(int argc, char **argv) {
  if (argc > 2 || (argc == 2 && strcmp(argv[1], "--markdown") != 0)) {
    fprintf(stderr, "usage: cartpend keys [--markdown]\n");
    return 2;
  }
  char *md = NULL;
  if (case_keys_markdown(&md) != 0) {
    fprintf(stderr, "cartpend: out of memory\n");
    return 1;
  }
  fputs(md, stdout);
  free(md);
  return 0;
}

