/* case.h: case file (YAML) -> read-only case descriptions (cp_case).
 *
 * A case file holds one parameter set, or a sweep: any scalar key given as
 * a list expands into one case per value (several list keys: their product),
 * named "<name>-<key>=<value>".  The cases of one file form a group, which
 * the report and the figures treat together (the paper's Figs 2-5 overlay
 * three cases each).  Parameters may be given physically (SI), in the
 * paper's figure form (omega1, omega2, c1, c2 with M, m, f), or directly
 * dimensionless; cp_case always carries the dimensionless set of eq. (5). */
#ifndef CP_CASE_H
#define CP_CASE_H

#include <stddef.h>

#include "model.h"

#define CP_NAME_MAX 128
#define CP_STUDY_KEYS 4 /* sweep keys a case remembers by name and value (study axes) */
#define CP_TEXT_MAX 2048
#define CP_PATH_MAX 1024
#define CP_MAX_WARN 16
#define CP_EXACT_AT_MAX 64 /* sigma1 values of analysis.exact_at */

/* Load-time caps (README "Case files: limits"); each refusal names file:line:col. */
#define CP_CASE_MAX_BYTES (1L << 20)  /* a case file's size */
#define CP_CASE_MAX_DEPTH 16          /* nesting of mappings and lists */
#define CP_CASE_MAX_NODES 100000      /* YAML events in one file */
#define CP_GROUP_MAX_CASES 20000      /* cases one file expands to (a parameter study: 100 x 100 and more) */
#define CP_RUN_MAX_CASES 20000        /* cases loaded at one time, all files together (~16 KB each) */
#define CP_NAME_LEN_MAX 120           /* a case or page name, in bytes */
#define CP_ANIM_FRAMES_HARD_MAX 10000000L /* frames of one animation, even with force */
#define CP_ANIM_MAX_PIXELS (7680L * 4320L) /* one picture (8K UHD) */
#define CP_ANIM_MIN_SIDE 16           /* a picture's width or height, pixels */
#define CP_ANIM_MAX_SIDE 8192
#define CP_FIG_MAX_SIDE_PX 32767      /* a figure PNG's side */
#define CP_FIG_MAX_PIXELS 1.2e8       /* a figure PNG's area */

typedef enum { CP_GIVEN_PHYSICAL = 0, CP_GIVEN_PAPER = 1, CP_GIVEN_DIMLESS = 2 } cp_given;
typedef enum { CP_METHOD_ADAMS = 0, CP_METHOD_BDF = 1 } cp_method;

/* Physical parameter set (SI); valid when case.physical != 0. */
typedef struct {
  double M, m;       /* kg: cart, link */
  double l;          /* m: link length */
  double k;          /* N/m: spring */
  double b1;         /* N s/m: cart damper */
  double b2;         /* N m s: hinge damper */
  double F;          /* N: force amplitude F* */
  double Omega;      /* rad/s: forcing frequency */
  double g;          /* m/s^2 */
  /* derived */
  double J, Ilink;   /* kg, kg m^2: M + m, link inertia about the hinge m l^2/3 */
  double omega1;     /* rad/s: sqrt(k/J), time unit tau = omega1 t */
  double omega2;     /* rad/s: sqrt(3g/2l) */
} cp_physical;

/* Slow-flow / frequency-response analysis options. */
typedef struct {
  int enabled;            /* run the analysis stage */
  double sigma1_min;      /* detuning range p = 1 + sigma1 */
  double sigma1_max;
  int sigma1_points;      /* samples of the range (default 201) */
  double sigma2;          /* internal detuning, 1 = K + sigma2 (paper: free) */
  double eps;             /* small parameter for the MMS scaling (default: from mu) */
  double a0, b0;          /* slow-flow initial amplitudes (default: from the IC) */
  double phase1_0, phase2_0; /* slow-flow initial modified phases theta1, theta2 (rad) */
  int exact;              /* shoot periodic orbits of the full equations */
  int sweeps;             /* up/down sweeps in time as a cross-check */
  int sweep_points;       /* sigma1 values per sweep (default 41) */
  int hb;                 /* harmonic balance of the full equations (hb.h) beside shooting */
  char fold2p[8];         /* second parameter of the fold and NS curves (fold2p.h; "" none) */
  double fold2p_range[2]; /* its range ([0, 0]: q/4 .. 3q of the case's value) */
  int wide;               /* also the exact response over both coupled linear frequencies (analysis/wide.c) */
  double wide_range[2];   /* its sigma1 window ([0, 0]: from the linear frequencies) */
  double shoot_rtol, shoot_atol; /* CVODE tolerances of one shooting period (exact, sweeps, exact_at) */
  double shoot_tol;       /* |y(T) - y(0)|_inf accepted as periodic (Newton, continuation corrector) */
  int shoot_samples;      /* samples per period for harmonics, peak-to-peak and sampled orbits */
  double slowflow_rtol, slowflow_atol; /* CVODE tolerances of the slow-flow time histories */
  double exact_at[CP_EXACT_AT_MAX]; /* sigma1 values of exact_at.csv (n_exact_at of them) */
  int n_exact_at;
  int exact_at_orbits;    /* also exact_at_orbits.csv: each orbit sampled over its period */
  int accuracy_slopes;    /* the accuracy row also fits the error slopes in f (modal_cmp.h mc_slopes) */
} cp_analysis_opts;

/* Animation and still-frame options. */
typedef struct {
  int enabled;
  int width, height;      /* pixels */
  double fps;             /* frames per second of physical time (or per unit tau) */
  int time_in_tau;        /* 1: window and fps are in tau; 0: in seconds */
  double t_start, t_end;  /* frame window */
  double still_at;        /* time of the still (same unit); <0: none */
  int msaa;               /* anti-aliasing: 0 none, 1 FXAA (CPU, fast), >= 2 multisample FBO samples */
  int overlay;            /* draw the text overlay */
  double x_scale;         /* exaggerate the cart displacement in the picture */
  double cam_eye[3], cam_target[3]; /* metres, scene units */
  double fov_deg;         /* <=0: orthographic */
  double ortho_height;    /* metres visible vertically when orthographic */
  double bg[3], cart_rgb[3], link_rgb[3], spring_rgb[3], arrow_rgb[3]; /* 0..1 */
  int png_level;          /* zlib level 0..9 */
  int png_filter;         /* 0 none, 1 sub, 2 up, 3 avg, 4 paeth, 5 all */
  long max_frames;        /* refuse more unless forced */
  int force;              /* allow past max_frames */
  char backend[16];       /* "osmesa", "egl" or "" (auto / CARTPEND_GL) */
  char cases[64];         /* the cases of the group that render frames (case_sel_has) */
} cp_anim_opts;

/* Figure options. */
typedef struct {
  int enabled;
  char formats[32];       /* comma list of png,svg,pdf */
  double width_mm;        /* figure width */
  double height_mm;       /* 0: from aspect */
  double font_pt;
  double dpi;
  double windows[2];      /* tau windows of the time histories (paper: 100, 200) */
  char cases[64];         /* the cases of the group that draw their own figures (case_sel_has) */
} cp_plot_opts;

/* One read-only case. */
typedef struct {
  char name[CP_NAME_MAX];       /* unique, file-name safe */
  char group[CP_NAME_MAX];      /* the case file's name */
  char title[CP_TEXT_MAX];
  char description[CP_TEXT_MAX];
  char label[CP_NAME_MAX];      /* legend label, e.g. "ω1 = 2.5 s⁻¹" */
  char source[CP_PATH_MAX];     /* case file path */
  char paper_claim[CP_TEXT_MAX];/* what the paper states (shown beside our answer) */
  char figure_note[CP_TEXT_MAX];/* caption note: what was assumed */
  /* the paper's figure numbers these outputs reproduce ("" if none), for captions */
  char pfig_time_history[64], pfig_modulation[64], pfig_frc[64], pfig_model[64];
  char outdir[CP_PATH_MAX];     /* folder under OUT for this case's files (relative) */
  char sweep_key[64];           /* key that varies in the group ("" if none) */
  double sweep_value;           /* its value (enum keys: the enum's number) */
  char sweep_text[64];          /* its value as a word, for enum sweeps ("" for numbers) */
  int nsweep;                   /* sweep keys of the group (a study: 2 or more); the first CP_STUDY_KEYS below */
  char sweep_keys[CP_STUDY_KEYS][64];  /* in the case file's order */
  double sweep_values[CP_STUDY_KEYS];  /* this case's values of them (enum keys: the enum's number) */
  int index, ngroup;            /* this case's place in its group (0-based) and the group's size */
  unsigned long name_line, name_col; /* where the name or output that decides outdir was given (1-based; 1:1 if from the file name) */

  cp_given given;
  int physical;                 /* physical parameters known (given or derived) */
  cp_physical phys;
  cp_params par;                /* dimensionless set actually integrated */
  cp_model model;

  double y0[4];                 /* xi, xi', th, th' at tau0 */
  double tau0, tau1;            /* integration window */
  double dtau;                  /* output spacing */
  long max_samples;             /* refuse more output samples than this */
  cp_method method;
  double rtol, atol;
  long max_steps;               /* CVODE mxstep */

  cp_analysis_opts analysis;
  cp_anim_opts anim;
  cp_plot_opts plot;

  int nwarn;
  char warn[CP_MAX_WARN][256];  /* load-time warnings (e.g. mu*alpha != 3/2) */
} cp_case;

/* All cases of one file. */
typedef struct {
  char name[CP_NAME_MAX];
  char path[CP_PATH_MAX];
  char sha256[65];              /* of the file's bytes, for provenance and caching */
  int ncase;
  cp_case *cases;               /* owned */
  long counted;                 /* cases held against CP_RUN_MAX_CASES (released by group_free) */
} cp_group;

/* ---- the key table ----------------------------------------------------
 * Every case-file key is one row (like Redis's static_configs[]): where it
 * lives in cp_case, its default, its bounds and its help text.  case_defaults,
 * case_anim_defaults, the loader's checks and README's key reference
 * (`cartpend keys --markdown`) all come from these rows. */
typedef enum {
  CP_KEY_NUM,   /* double */
  CP_KEY_INT,   /* int or long (by the field's size) */
  CP_KEY_BOOL,  /* int 0/1 */
  CP_KEY_STR,   /* char[size]; optional word list (enums) it must be one of, or a comma list of (CP_KF_CSV) */
  CP_KEY_ENUM,  /* int field set from a word (enums) */
  CP_KEY_LIST   /* double[nmax]; nmin..nmax numbers; count in an int at cnt_off when nmin < nmax */
} cp_keytype;

typedef struct {
  const char *word;
  int value;
} cp_keyword;

enum {
  CP_KF_SWEEP = 1u,   /* a list of values is a sweep */
  CP_KF_PARAM = 2u,   /* a physical/paper/dimensionless parameter (form decided after reading) */
  CP_KF_CSV = 4u,     /* CP_KEY_STR: a comma list of the words */
  CP_KF_LO_OPEN = 8u, /* the lower bound itself is excluded (value > lo) */
  CP_KF_ZERO_OK = 16u, /* 0 is allowed besides [lo, hi] ("0: automatic") */
  CP_KF_CASES = 32u    /* CP_KEY_STR: a case selection (case_sel_check), also given as a YAML list of indices */
};

typedef struct {
  const char *section;          /* "" for top level */
  const char *key;
  cp_keytype type;
  size_t off;                   /* offsetof(cp_case, field) (unused for CP_KF_PARAM) */
  size_t size;                  /* sizeof the field */
  double dflt;                  /* NUM/INT/BOOL/ENUM default; NAN: no default (parameters) */
  const char *sdflt;            /* STR default */
  const double *vdflt;          /* LIST default (nmax values) */
  double lo, hi;                /* bounds, inclusive unless CP_KF_LO_OPEN */
  unsigned flags;               /* CP_KF_* */
  const cp_keyword *words;      /* ENUM / STR word list, NULL-terminated */
  int nmin, nmax;               /* LIST counts */
  size_t cnt_off;               /* LIST with nmin < nmax: int count field */
  int param;                    /* CP_KF_PARAM: index into the parameter scratch */
  const char *unit;             /* for messages and the reference, e.g. "pixels" */
  const char *help;
} cp_keydef;

/* The table: *n rows.  Read-only. */
const cp_keydef *case_keys(size_t *n);

/* A case selection (figures.cases, animation.cases): "first", "all",
 * "none", "auto" (all when the group has at most 8 cases, else the
 * first) or a comma list of 0-based case indices ("0, 5, 9").
 * case_sel_check: 0, or -1 with why in msg; *max_index the largest index
 * listed (-1: none).  case_sel_has: 1 when case `index` of a group of
 * `ncase` is selected. */
int case_sel_check(const char *sel, int *max_index, char *msg, size_t n);
int case_sel_has(const char *sel, int index, int ncase);

/* The key reference as Markdown (one table per section), as README shows it.
 * Caller owns *out (free()).  Returns 0 or -1 (out of memory). */
int case_keys_markdown(char **out);

/* `cartpend keys [--markdown]`: print the reference; returns the exit status. */
int case_keys_main(int argc, char **argv);

/* The animation options' defaults alone (1280x720, FXAA, automatic camera,
 * print-friendly colours, PNG level 1 unfiltered; not enabled, 30 fps over
 * [0, 10] s).  Also the renderer's suggested options (render_opts_defaults). */
void case_anim_defaults(cp_anim_opts *a);

/* Fill every option with its default (the file then overrides). */
void case_defaults(cp_case *c);

/* Derive the dimensionless set and physical values from what was given;
 * checks consistency.  Returns 0 or -1 with a message in err. */
int case_derive(cp_case *c, char *err, size_t errsz);

/* Read a case file into a group.  On error returns -1 with
 * "file:line:col: message" in err and leaves g empty.
 * Caller owns g; free with group_free. */
int case_load(const char *path, cp_group *g, char *err, size_t errsz);

/* The same from len bytes of text in memory (need not be NUL-terminated);
 * path names it in messages. */
int case_load_buffer(const char *path, const char *text, size_t len, cp_group *g, char *err, size_t errsz);

/* Command-line overrides of case keys (--formats, --dpi, --width,
 * --backend; 0 or "" = not given) against the same rows' bounds and words,
 * and the figure sizes they give every loaded case.  0, or -1 with
 * "--dpi: 20 is outside 50..2400" in err. */
int case_check_options(const cp_group *groups, int ngroups, const char *formats, double dpi, double width_mm,
                       const char *backend, char *err, size_t errsz);

/* Release a group's cases (accepts an empty group). */
void group_free(cp_group *g);

/* Add a warning to a case (ignored past CP_MAX_WARN). */
void case_warn(cp_case *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* epsilon orders for the report: suggested eps and the hat-parameters of (10). */
typedef struct {
  double eps;                   /* chosen small parameter */
  double c1h, c2h, muh, fh;     /* c1/eps, c2/eps, mu/eps, f/eps^2 */
  double coupling;              /* mu*alpha: the O(1) coupling of (12) */
  double sigma2_mismatch;       /* |1 - K - sigma2| */
  double w_lin[2];              /* linear natural frequencies (units of omega1) */
} cp_scalings;

void case_scalings(const cp_case *c, cp_scalings *s);

#endif
