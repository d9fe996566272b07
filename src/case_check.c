/* case_check.c: a walked case -> its cross-key checks, each at the position
 * of the key it names: names and folders (nothing hidden, reserved or
 * outside OUT), the time window and its samples, the animation window,
 * frames and picture size, the figure sizes; and the command line's
 * overrides of case keys against the same rows. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "case_int.h"
#include "log.h"

/* A name becomes a folder and a page (OUT/<name>.html): not hidden, not
 * '.'/'..', not a name the report uses itself, not too long. */
int walk_check_name(walk *w, const char *name, yaml_mark_t m, const char *from) {
  static const char *reserved[] = {"index", "style", "data"};
  size_t n = strlen(name);
  if (n == 0) return walk_fail(w, m, "empty case name%s", from);
  if (n > CP_NAME_LEN_MAX) return walk_fail(w, m, "case name of %zu bytes%s: at most %d", n, from, CP_NAME_LEN_MAX);
  if (name[0] == '.') return walk_fail(w, m, "case name '%s'%s starts with '.' (hidden, or outside OUT); set 'name'", name, from);
  for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
    if (!strcmp(name, reserved[i]))
      return walk_fail(w, m, "case name '%s'%s is reserved by the report (index, style, data); set 'name'", name, from);
  return 0;
}

/* 'output': a relative folder inside OUT, normalised in place ('./a//b/' ->
 * 'a/b'); no '..', no hidden component, not OUT itself. */
int walk_check_output(walk *w, char *out, yaml_mark_t m) {
  if (out[0] == '/' || strchr(out, '\\'))
    return walk_fail(w, m, "'output': '%s' lies outside the output folder (use a relative path without '..')", out);
  cp_str norm = {0};
  int rc = 0;
  for (char *p = out; *p && rc == 0;) {
    char *q = strchr(p, '/');
    size_t len = q ? (size_t)(q - p) : strlen(p);
    if (len == 2 && p[0] == '.' && p[1] == '.')
      rc = walk_fail(w, m, "'output': '%s' lies outside the output folder (use a relative path without '..')", out);
    else if (len > 0 && !(len == 1 && p[0] == '.')) {
      if (p[0] == '.') rc = walk_fail(w, m, "'output': component '%.*s' is hidden (starts with '.')", (int)len, p);
      else if (len > CP_NAME_LEN_MAX) rc = walk_fail(w, m, "'output': a component longer than %d bytes", CP_NAME_LEN_MAX);
      for (size_t i = 0; i < len && rc == 0; i++)
        if ((unsigned char)p[i] < 0x20) rc = walk_fail(w, m, "'output': control character in the path");
      if (rc == 0 && ((norm.len && str_add(&norm, "/") != 0) || str_addn(&norm, p, len) != 0))
        rc = walk_fail(w, m, "'output': out of memory");
    }
    p += len + (q ? 1 : 0);
  }
  if (rc == 0 && norm.len == 0) rc = walk_fail(w, m, "'output': '%s' names the output folder itself", out);
  if (rc == 0) memcpy(out, norm.s, norm.len + 1);
  str_free(&norm);
  return rc;
}

/* ---- cross-key checks -------------------------------------------------- */

static int check_time(walk *w, const cp_case *c) {
  if (c->tau1 <= c->tau0)
    return walk_fail(w, walk_mark(w, "time", "tau_end"), "'time': tau_end (%g) must exceed tau_start (%g)", c->tau1, c->tau0);
  if (c->dtau > c->tau1 - c->tau0)
    return walk_fail(w, walk_mark(w, "time", "dtau"), "'time': dtau (%g) exceeds the window", c->dtau);
  double samples = floor((c->tau1 - c->tau0) / c->dtau + 1e-9) + 1;
  if (samples > (double)c->max_samples)
    return walk_fail(w, walk_mark(w, "time", "dtau"), "'time': %.0f output samples exceed max_samples = %ld (raise it, or dtau)",
                samples, c->max_samples);
  return 0;
}

/* Animation settings that can be judged before anything runs: picture size,
 * the frame window against the simulated range, the frame count. */
static int check_animation(walk *w, const cp_case *c) {
  const cp_anim_opts *a = &c->anim;
  yaml_mark_t m = walk_mark(w, "animation", "");
  if ((double)a->width * a->height > (double)CP_ANIM_MAX_PIXELS)
    return walk_fail(w, walk_mark(w, "animation", "width"), "'animation': picture %dx%d has more than %ld pixels (8K UHD)",
                a->width, a->height, (long)CP_ANIM_MAX_PIXELS);
  if (!a->enabled) return 0;
  if (!a->time_in_tau && !c->physical)
    return walk_fail(w, walk_mark(w, "animation", "time_unit"),
                "'animation': time_unit 'seconds' needs physical parameters (use 'tau')");
  double unit = a->time_in_tau ? 1.0 : c->phys.omega1; /* tau per window unit */
  const char *u = a->time_in_tau ? "tau" : "s";
  if (a->t_end < a->t_start)
    return walk_fail(w, walk_mark(w, "animation", "end"), "'animation': end (%g) before start (%g)", a->t_end, a->t_start);
  double lo = c->tau0 / unit, hi = c->tau1 / unit;
  if (a->t_start < lo - 1e-9 || a->t_end > hi + 1e-9)
    return walk_fail(w, m, "'animation': window [%g, %g] %s lies outside the simulated range [%g, %g] %s", a->t_start,
                a->t_end, u, lo, hi, u);
  if (a->still_at >= 0 && (a->still_at < lo - 1e-9 || a->still_at > hi + 1e-9))
    return walk_fail(w, walk_mark(w, "animation", "still_at"),
                "'animation': still_at = %g %s lies outside the simulated range [%g, %g] %s", a->still_at, u, lo, hi, u);
  double frames = floor((a->t_end - a->t_start) * a->fps + 1e-9) + 1;
  if (frames > (double)CP_ANIM_FRAMES_HARD_MAX)
    return walk_fail(w, walk_mark(w, "animation", "fps"), "'animation': %.0f frames exceed the hard limit of %ld (even with force)",
                frames, CP_ANIM_FRAMES_HARD_MAX);
  if (frames > (double)a->max_frames && !a->force)
    return walk_fail(w, m, "'animation': %.0f frames exceed max_frames = %ld (set force: true to allow)", frames,
                a->max_frames);
  return 0;
}

/* Figure PNG size: the tallest figure type is 0.75 of its width (x 1.35
 * below 120 mm), unless height_mm is given. */
/* Figure PNG size: the tallest figure type is 0.75 of its width (x 1.35
 * below 120 mm), unless height_mm is given.  0, or -1 with a message. */
static int fig_pixels(double width_mm, double height_mm, double dpi, char *msg, size_t n) {
  double wpx = width_mm / 25.4 * dpi;
  double hmm = height_mm > 0 ? height_mm : width_mm * 0.75 * (width_mm < 120 ? 1.35 : 1.0);
  double hpx = hmm / 25.4 * dpi;
  if (wpx <= CP_FIG_MAX_SIDE_PX && hpx <= CP_FIG_MAX_SIDE_PX && wpx * hpx <= CP_FIG_MAX_PIXELS) return 0;
  snprintf(msg, n, "%.0f x %.0f mm at %g dpi is %.0f x %.0f pixels (at most %d a side, %.0f Mpixel)", width_mm, hmm, dpi,
           wpx, hpx, CP_FIG_MAX_SIDE_PX, CP_FIG_MAX_PIXELS / 1e6);
  return -1;
}

static int check_figures(walk *w, const cp_case *c) {
  const cp_plot_opts *p = &c->plot;
  char msg[200];
  if (p->enabled && fig_pixels(p->width_mm, p->height_mm, p->dpi, msg, sizeof msg) != 0)
    return walk_fail(w, walk_mark(w, "figures", "dpi"), "'figures': %s", msg);
  return 0;
}

int walk_check_case(walk *w, const cp_case *c, yaml_node_t *root) {
  if (check_time(w, c) != 0) return -1;
  if (c->analysis.sigma1_max <= c->analysis.sigma1_min)
    return walk_fail(w, walk_mark(w, "analysis", "sigma1_max"), "'analysis': sigma1_max must exceed sigma1_min");
  const double *wr = c->analysis.wide_range;
  if ((wr[0] != 0.0 || wr[1] != 0.0) && !(wr[0] < wr[1] && wr[0] > -1.0))
    return walk_fail(w, walk_mark(w, "analysis", "wide_range"), "'analysis': wide_range needs -1 < lower < upper");
  if (check_animation(w, c) != 0 || check_figures(w, c) != 0) return -1;
  if (model_mass_det(&c->par, c->model, c->y0[2]) <= 0.0)
    return walk_fail(w, root->start_mark, "singular mass matrix at the initial angle");
  return 0;
}

/* The command line's figure and render options, against the same rows as
 * the case keys they override, and the figure sizes they give each case. */
int case_check_options(const cp_group *groups, int ngroups, const char *formats, double dpi, double width_mm,
                       const char *backend, char *err, size_t errsz) {
  char msg[200];
  int v;
  if (formats && formats[0] && key_check_csv(key_find("figures", "formats"), formats, msg, sizeof msg) != 0)
    return cp_errf(err, errsz, "--formats: %s", msg), -1;
  if (dpi > 0 && key_check_value(key_find("figures", "dpi"), dpi, msg, sizeof msg) != 0)
    return cp_errf(err, errsz, "--dpi: %s", msg), -1;
  if (width_mm > 0 && key_check_value(key_find("figures", "width_mm"), width_mm, msg, sizeof msg) != 0)
    return cp_errf(err, errsz, "--width: %s", msg), -1;
  if (backend && backend[0] && key_check_word(key_find("animation", "backend"), backend, &v, msg, sizeof msg) != 0)
    return cp_errf(err, errsz, "--backend: %s", msg), -1;
  if (dpi <= 0 && width_mm <= 0) return 0;
  for (int i = 0; i < ngroups; i++)
    for (int k = 0; k < groups[i].ncase; k++) {
      const cp_plot_opts *p = &groups[i].cases[k].plot;
      /* as the figure stage applies them: a width override drops height_mm */
      double w = width_mm > 0 ? width_mm : p->width_mm, h = width_mm > 0 ? 0.0 : p->height_mm, d = dpi > 0 ? dpi : p->dpi;
      if (p->enabled && fig_pixels(w, h, d, msg, sizeof msg) != 0)
        return cp_errf(err, errsz, "%s: case '%s' with --dpi/--width: figures %s", groups[i].path,
                       groups[i].cases[k].name, msg), -1;
    }
  return 0;
}

