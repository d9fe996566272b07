/* test_report_fixture.c: synthetic figures, frames and pages for the report
 * tests.  The pictures are drawn with cairo so the sample looks like a real
 * run (curves, axes, a cart-pendulum), but no physics is computed here. */
#include "test_report_fixture.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fs.h"

#define PI 3.14159265358979323846

/* Synthetic responses for three values of the swept parameter. */
static double sig_xi(int k, double tau) {
  double beat = 0.16 + 0.05 * k;
  return 0.9 * exp(-0.012 * tau) * cos(tau) * (0.55 + 0.45 * cos(beat * tau));
}
static double sig_th(int k, double tau) {
  double beat = 0.16 + 0.05 * k;
  return 0.7 * exp(-0.015 * tau) * sin((0.84 + 0.02 * k) * tau) * (0.5 + 0.5 * sin(beat * tau));
}
/* A folded resonance curve a(sigma1): parametric in s, with a stability flag. */
static void resp(int k, double s, double *x, double *y, int *stable) {
  double peak = 0.02 * k - 0.02;
  *x = -0.1 + 0.2 * s + 0.03 * sin(PI * s) * (1 + k * 0.3);
  *y = 0.2 + 0.8 / (1.0 + 300.0 * (*x - peak) * (*x - peak));
  *stable = !(s > 0.45 + 0.02 * k && s < 0.58 + 0.02 * k);
}

static const double series_rgb[3][3] = {{0.12, 0.36, 0.60}, {0.80, 0.33, 0.10}, {0.20, 0.55, 0.30}};

static void text_at(cairo_t *cr, double x, double y, const char *s, double align) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, s, &te);
  cairo_move_to(cr, x - align * te.width, y);
  cairo_show_text(cr, s);
}

/* One panel: frame, grid, ticks, label, and the curves of plot kind. */
static void panel(cairo_t *cr, double x0, double y0, double w, double h, int kind, const char *ylabel,
                  int variant) {
  double xmin = kind == 2 ? -0.1 : 0, xmax = kind == 2 ? 0.1 : 200, ymin = kind == 2 ? 0 : -1,
         ymax = kind == 2 ? 1.1 : 1;
  cairo_set_source_rgb(cr, 0.93, 0.94, 0.96);
  cairo_set_line_width(cr, 0.8);
  for (int i = 0; i <= 4; i++) {
    double gx = x0 + w * i / 4.0, gy = y0 + h * i / 4.0;
    cairo_move_to(cr, gx, y0);
    cairo_line_to(cr, gx, y0 + h);
    cairo_move_to(cr, x0, gy);
    cairo_line_to(cr, x0 + w, gy);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11);
  char buf[32];
  for (int i = 0; i <= 4; i++) {
    snprintf(buf, sizeof buf, "%g", xmin + (xmax - xmin) * i / 4.0);
    text_at(cr, x0 + w * i / 4.0, y0 + h + 14, buf, 0.5);
    snprintf(buf, sizeof buf, "%.2g", ymin + (ymax - ymin) * (4 - i) / 4.0);
    text_at(cr, x0 - 6, y0 + h * i / 4.0 + 4, buf, 1.0);
  }
  cairo_save(cr);
  cairo_move_to(cr, x0 - 40, y0 + h / 2);
  cairo_rotate(cr, -PI / 2);
  cairo_set_font_size(cr, 13);
  cairo_show_text(cr, ylabel);
  cairo_restore(cr);

  cairo_save(cr);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_clip(cr);
  for (int k = 0; k < 3; k++) {
    cairo_set_source_rgb(cr, series_rgb[k][0], series_rgb[k][1], series_rgb[k][2]);
    cairo_set_line_width(cr, 1.3);
    if (kind == 2) {
      /* solid: not unstable, dashed: unstable */
      int prev = -1;
      for (int i = 0; i <= 400; i++) {
        double x, y;
        int st;
        resp(k, i / 400.0, &x, &y, &st);
        double px = x0 + w * (x - xmin) / (xmax - xmin), py = y0 + h * (ymax - y) / (ymax - ymin);
        if (st != prev) {
          if (prev >= 0) {
            cairo_line_to(cr, px, py);
            cairo_stroke(cr);
          }
          double dash = 4.0;
          cairo_set_dash(cr, &dash, st ? 0 : 1, 0);
          cairo_move_to(cr, px, py);
          prev = st;
        } else {
          cairo_line_to(cr, px, py);
        }
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    } else {
      for (int i = 0; i <= 1600; i++) {
        double tau = xmax * i / 1600.0;
        double y = (kind == 0 ? sig_xi(k, tau) : sig_th(k, tau)) * (1.0 + 0.05 * variant);
        double px = x0 + w * tau / xmax, py = y0 + h * (ymax - y) / (ymax - ymin);
        if (i == 0)
          cairo_move_to(cr, px, py);
        else
          cairo_line_to(cr, px, py);
      }
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);
}

/* A whole figure: time histories (fig 0) or a frequency response (fig 1). */
static void draw_figure(cairo_t *cr, double W, double H, int fig, int variant) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const char *labels[3] = {"ω1 = 2.5 s⁻¹", "ω1 = 2.7 s⁻¹", "ω1 = 2.8 s⁻¹"};
  if (fig == 0) {
    double ph = (H - 90) / 2;
    panel(cr, 70, 20, W - 90, ph, 0, "ξ", variant);
    panel(cr, 70, 50 + ph, W - 90, ph, 1, "θ (rad)", variant);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 13);
    text_at(cr, 70 + (W - 90) / 2, H - 12, "τ = ω1 t", 0.5);
  } else {
    panel(cr, 70, 20, W - 90, H - 70, 2, "a", variant);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 13);
    text_at(cr, 70 + (W - 90) / 2, H - 12, "σ1", 0.5);
  }
  cairo_set_font_size(cr, 11);
  for (int k = 0; k < 3; k++) {
    double lx = W - 150, ly = 36 + 16 * k;
    cairo_set_source_rgb(cr, series_rgb[k][0], series_rgb[k][1], series_rgb[k][2]);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, lx, ly - 4);
    cairo_line_to(cr, lx + 20, ly - 4);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, lx + 26, ly);
    cairo_show_text(cr, labels[k]);
  }
}

static int cairo_ok(cairo_surface_t *s, cairo_t *cr, const char *what, char *err, size_t errsz) {
  cairo_status_t st = cr ? cairo_status(cr) : CAIRO_STATUS_SUCCESS;
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "%s: %s", what, cairo_status_to_string(st));
    return -1;
  }
  return 0;
}

/* Draw figure fig as base.png, base.svg, base.pdf in dir. */
static int save_figure(const char *dir, const char *base, int fig, int variant, char *err, size_t errsz) {
  const double W = 720, H = fig == 0 ? 440 : 360;
  char path[1200];
  for (int fmt = 0; fmt < 3; fmt++) {
    const char *ext = fmt == 0 ? "png" : fmt == 1 ? "svg" : "pdf";
    snprintf(path, sizeof path, "%s/%s.%s", dir, base, ext);
    cairo_surface_t *s = fmt == 0   ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)W, (int)H)
                         : fmt == 1 ? cairo_svg_surface_create(path, W, H)
                                    : cairo_pdf_surface_create(path, W, H);
    if (cairo_ok(s, NULL, "cairo_*_surface_create", err, errsz) != 0) {
      cairo_surface_destroy(s);
      return -1;
    }
    cairo_t *cr = cairo_create(s);
    draw_figure(cr, W, H, fig, variant);
    int rc = cairo_ok(s, cr, "cairo drawing", err, errsz);
    cairo_destroy(cr);
    if (rc == 0 && fmt == 0) {
      cairo_status_t st = cairo_surface_write_to_png(s, path);
      if (st != CAIRO_STATUS_SUCCESS) {
        snprintf(err, errsz, "cairo_surface_write_to_png %s: %s", path, cairo_status_to_string(st));
        rc = -1;
      }
    }
    cairo_surface_finish(s);
    if (rc == 0) rc = cairo_ok(s, NULL, "cairo_surface_finish", err, errsz);
    cairo_surface_destroy(s);
    if (rc != 0) return -1;
  }
  /* the data behind the figure */
  snprintf(path, sizeof path, "%s/%s.csv", dir, base);
  char buf[65536];
  size_t n = (size_t)snprintf(buf, sizeof buf, "# synthetic test data\ntau,xi,theta\n");
  for (int i = 0; i <= 400 && n < sizeof buf - 64; i++)
    n += (size_t)snprintf(buf + n, sizeof buf - n, "%.3f,%.6f,%.6f\n", i * 0.5, sig_xi(0, i * 0.5),
                          sig_th(0, i * 0.5));
  return fs_write_atomic(path, buf, n, err, errsz);
}

/* One animation frame: ground, spring, cart, link, force arrow, time. */
static int save_frame(const char *path, int i, int nframes, int w, int h, char *err, size_t errsz) {
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_ok(s, NULL, "cairo_image_surface_create", err, errsz) != 0) {
    cairo_surface_destroy(s);
    return -1;
  }
  cairo_t *cr = cairo_create(s);
  double t = 8.0 * i / (nframes > 1 ? nframes - 1 : 1);
  double xi = 0.25 * sin(2.5 * t), th = 0.6 * sin(2.1 * t + 0.5);
  double u = h / 10.0; /* scene unit */
  cairo_pattern_t *bg = cairo_pattern_create_linear(0, 0, 0, h);
  cairo_pattern_add_color_stop_rgb(bg, 0, 0.16, 0.19, 0.24);
  cairo_pattern_add_color_stop_rgb(bg, 1, 0.07, 0.08, 0.10);
  cairo_set_source(cr, bg);
  cairo_paint(cr);
  cairo_pattern_destroy(bg);
  double ground = 3.2 * u, wall = 0.8 * u;
  double cx = w / 2.0 + xi * 4 * u, cw = 2.0 * u, ch = 1.0 * u;
  /* rail and wall */
  cairo_set_source_rgb(cr, 0.55, 0.58, 0.62);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, wall, ground);
  cairo_line_to(cr, w - wall, ground);
  cairo_move_to(cr, wall, ground - 2.2 * u);
  cairo_line_to(cr, wall, ground);
  cairo_stroke(cr);
  /* spring: a zigzag from the wall to the cart */
  cairo_set_source_rgb(cr, 0.85, 0.75, 0.35);
  cairo_set_line_width(cr, 1.6);
  double sx0 = wall, sx1 = cx - cw / 2, sy = ground - ch / 2;
  cairo_move_to(cr, sx0, sy);
  for (int k = 1; k < 16; k++) cairo_line_to(cr, sx0 + (sx1 - sx0) * k / 16.0, sy + ((k % 2) ? -0.25 : 0.25) * u);
  cairo_line_to(cr, sx1, sy);
  cairo_stroke(cr);
  /* cart */
  cairo_set_source_rgb(cr, 0.25, 0.55, 0.85);
  cairo_rectangle(cr, cx - cw / 2, ground - ch, cw, ch);
  cairo_fill(cr);
  /* link from the hinge at the cart's centre */
  double hx = cx, hy = ground - ch / 2, L = 5.0 * u;
  double ex = hx + L * sin(th), ey = hy + L * cos(th);
  cairo_set_source_rgb(cr, 0.9, 0.35, 0.25);
  cairo_set_line_width(cr, 0.3 * u);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, hx, hy);
  cairo_line_to(cr, ex, ey);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.95, 0.95, 0.95);
  cairo_arc(cr, hx, hy, 0.12 * u, 0, 2 * PI);
  cairo_fill(cr);
  /* force at the link's lower end */
  double F = 1.2 * u * cos(2.6 * t);
  cairo_set_source_rgb(cr, 0.4, 0.85, 0.45);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, ex, ey);
  cairo_line_to(cr, ex + F, ey);
  cairo_stroke(cr);
  /* overlay */
  char label[64];
  snprintf(label, sizeof label, "t = %.2f s   frame %d", t, i + 1);
  cairo_select_font_face(cr, "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 0.45 * u);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  cairo_move_to(cr, 0.3 * u, 0.7 * u);
  cairo_show_text(cr, label);
  int rc = cairo_ok(s, cr, "cairo drawing (frame)", err, errsz);
  cairo_destroy(cr);
  if (rc == 0) {
    cairo_status_t st = cairo_surface_write_to_png(s, path);
    if (st != CAIRO_STATUS_SUCCESS) {
      snprintf(err, errsz, "cairo_surface_write_to_png %s: %s", path, cairo_status_to_string(st));
      rc = -1;
    }
  }
  cairo_surface_destroy(s);
  return rc;
}

int fixture_assets(const char *dir, int nframes, int w, int h, char *err, size_t errsz) {
  char path[1200];
  if (fs_mkdirs(dir, err, errsz) != 0) return -1;
  for (int v = 0; v < 2; v++) {
    char base[64];
    snprintf(base, sizeof base, "fig2-time-v%d", v);
    if (save_figure(dir, base, 0, v, err, errsz) != 0) return -1;
    snprintf(base, sizeof base, "fig10-response-v%d", v);
    if (save_figure(dir, base, 1, v, err, errsz) != 0) return -1;
  }
  snprintf(path, sizeof path, "%s/frames", dir);
  if (fs_mkdirs(path, err, errsz) != 0) return -1;
  for (int i = 0; i < nframes; i++) {
    snprintf(path, sizeof path, "%s/frames/frame_%05d.png", dir, i);
    if (save_frame(path, i, nframes, w, h, err, errsz) != 0) return -1;
  }
  snprintf(path, sizeof path, "%s/fig2.yaml", dir);
  const char *yaml =
      "# Figure 2 of the paper: three cart frequencies\n"
      "name: fig2\ntitle: \"Fig. 2: time histories for three ω1\"\n"
      "omega1: [2.5, 2.7, 2.8]\nomega2: 2.1\nc1: 0.02\nc2: 0.03\nM: 1.0\nm: 0.2\nf: 0.05\n";
  return fs_write_atomic(path, yaml, strlen(yaml), err, errsz);
}

int fixture_pages(cp_report *r, const char *dir, int variant, char *err, size_t errsz) {
  char png[4][1200], svg[4][1200], pdf[4][1200], csv[4][1200], caseyaml[1200], fdir[1200];
  const char *bases[4] = {"fig2-time-v0", "fig10-response-v0", "fig2-time-v1", "fig10-response-v1"};
  for (int i = 0; i < 4; i++) {
    snprintf(png[i], sizeof png[i], "%s/%s.png", dir, bases[i]);
    snprintf(svg[i], sizeof svg[i], "%s/%s.svg", dir, bases[i]);
    snprintf(pdf[i], sizeof pdf[i], "%s/%s.pdf", dir, bases[i]);
    snprintf(csv[i], sizeof csv[i], "%s/%s.csv", dir, bases[i]);
  }
  snprintf(caseyaml, sizeof caseyaml, "%s/fig2.yaml", dir);
  snprintf(fdir, sizeof fdir, "%s/frames", dir);
  int v = variant ? 2 : 0;

  /* frames: whatever the asset folder holds, in order */
  static char names[512][32];
  const char *files[512];
  int nframes = 0;
  for (int i = 0; i < 512; i++) {
    char p[1300];
    snprintf(names[i], sizeof names[i], "frame_%05d.png", i);
    if (fs_join(p, sizeof p, fdir, names[i]) != 0 || !fs_exists(p)) break;
    files[nframes++] = names[i];
  }

  /* page 1: a full case */
  static const char *phys_head[] = {"quantity", "symbol", "value", "unit"};
  static const char *phys_cells[] = {
      "cart mass", "M", "1.000", "kg",          "link mass", "m", "0.200", "kg",
      "link length", "l", "0.3401", "m",        "spring", "k", "7.500", "N/m",
      "cart damper", "b1", "0.0600", "N s/m",   "hinge damper", "b2", "0.000694", "N m s",
      "force amplitude", "F*", "0.1276", "N",   "forcing frequency", "Ω", "2.55", "rad/s"};
  static const char *dim_head[] = {"symbol", "definition", "value"};
  static const char *dim_cells[] = {"μ", "m / 2J", "0.08333", "α", "3J / m", "18.00", "K", "ω2 / ω1", "0.8400",
                                    "c1", "b1 / (J ω1)", "0.02000", "c2", "b2 / (I ω1)", "0.03000",
                                    "f", "F* / (J l ω1²)", "0.05000", "p", "Ω / ω1", "1.0200"};
  static const char *der_head[] = {"quantity", "value", "note"};
  static const char *der_cells[] = {
      "μα", "1.500", "O(1): the ε-ordering of (10) does not hold",
      "ε (chosen)", "0.08333", "= μ",
      "ĉ1, ĉ2, μ̂, f̂", "0.240, 0.360, 1.000, 7.200", "c/ε, μ/ε, f/ε²",
      "|1 − K − σ2|", "0.1570", "paper uses σ2 = 0.003",
      "linear frequencies", "0.6602, 1.2723", "units of ω1 (uncoupled: 1, K)"};
  static const char *stab_head[] = {"flow", "stable for σ1 in", "neutral / unstable", "source"};
  static const char *stab_cells[] = {
      "paper, as printed", "−0.1 ≤ σ1 ≤ −0.052", "—", "§6 of the paper",
      "paper eq. (34)", "none (trace 0)", "neutral: [−0.100, −0.061]", "this run",
      "corrected slow flow", "[−0.100, −0.048]", "unstable: (−0.048, −0.013)", "this run",
      "exact (Floquet)", "[−0.100, −0.044]", "unstable: (−0.044, −0.009)", "this run"};
  static const char *mms_head[] = {"ε", "order 0", "order 1", "order 2", "ratio (ε halved)"};
  static const char *mms_cells[] = {"0.040", "3.1e-2", "1.6e-3", "6.4e-5", "—",
                                    "0.020", "1.5e-2", "4.1e-4", "8.1e-6", "7.9",
                                    "0.010", "7.7e-3", "1.0e-4", "1.0e-6", "8.1"};
  const char *warnings[] = {"near-singular divisor 1/(K² − 1): |K² − 1| = 0.294 (the non-resonant expansion is poor)",
                            "μα = 1.5 is O(1): the paper's ε-ordering does not hold for a physical cart-pendulum"};
  const char *differs[] = {
      "The paper's §6 reports stability for −0.1 ≤ σ1 ≤ −0.052 at ω1 = 2.5. Its slow flow (34) has a "
      "Jacobian with zero trace at every steady state, so the Routh–Hurwitz conditions (40) can never hold: "
      "the states it calls stable are at best neutrally stable.",
      variant ? "Second run: the corrected slow flow and the exact periodic orbits agree to within 0.004 in σ1."
              : "The corrected slow flow (damping restored) and the exact periodic orbits agree to within 0.004 in σ1."};
  report_figure figs[2] = {
      {"Figure 2: ξ(τ) and θ(τ) for ω1 = 2.5, 2.7, 2.8 s⁻¹",
       "Paper Fig. 2. Assumed (the paper gives no value): M = 1 kg, m = 0.2 kg, f = 0.05, initial state at rest "
       "with θ(0) = 0.1 rad.",
       png[v], svg[v], pdf[v], csv[v], "Time histories", 0},
      {"Figure 10: amplitude a against σ1",
       "Paper Fig. 10: c1 = 0.03, σ2 = 0.003. Solid: not unstable; dashed: unstable.", png[v + 1], svg[v + 1],
       pdf[v + 1], csv[v + 1], "Frequency response", 0}};
  report_timing tim[] = {{"simulate", 0.84, 0}, {"analyse", 2.31, 0}, {"frames", 1.05, 0}, {"figures", 0.42, 0}};
  report_kv prov[] = {{"tolerances", "rtol 1e-10, atol 1e-12"}, {"cache key", "3f9a…e1"}};
  report_kv keys[] = {{"ω1", "2.5, 2.7, 2.8 s⁻¹"}, {"ω2", "2.1 s⁻¹"}, {"c1, c2", "0.02, 0.03"}};

  report_case c;
  memset(&c, 0, sizeof c);
  c.name = "fig2";
  c.title = variant ? "Fig. 2: time histories for three ω1 (run 2)" : "Fig. 2: time histories for three ω1";
  c.description = "Cart and link responses for three cart frequencies ω1 with ω2 = 2.1 s⁻¹.\n\n"
                  "The paper does not give the masses, the force or the initial state; the values assumed "
                  "are listed with the figures.";
  c.status = REPORT_OK;
  c.warnings = warnings;
  c.nwarn = 2;
  c.params_physical = (report_table){"Physical (SI)", "Given in the case file; derived values in italics are not.",
                                     4, 8, phys_head, phys_cells};
  c.params_dimless = (report_table){"Dimensionless (eq. 5)", "", 3, 7, dim_head, dim_cells};
  c.derived = (report_table){"Derived", "", 3, 5, der_head, der_cells};
  c.figures = figs;
  c.nfig = 2;
  c.frames = (report_frames){fdir, files, nframes, 12.0, 0.0, 8.0 / (nframes > 1 ? nframes - 1 : 1), "s", 0, 0, NULL};
  c.stability = (report_table){"", "Intervals of σ1 in [−0.1, 0.1] where the steady state is not unstable.", 4, 4,
                               stab_head, stab_cells};
  c.mms_errors = (report_table){"", "Maximum |ξ_MMS − ξ_exact| over τ ∈ [0, 4/ε]; second order falls like ε³.", 5,
                                3, mms_head, mms_cells};
  c.differs = differs;
  c.ndiffers = 2;
  c.case_file = caseyaml;
  c.case_sha256 = "9c1185a5c5e9fc54612808977ee8f548b2258d31f0b4b1f1f0f5e0c6b8b7a6d5";
  c.solver = "CVODE (BDF, dense direct), rtol 1e-10, atol 1e-12";
  c.date = "2024-05-01 12:00:00 UTC";
  c.timings = tim;
  c.ntiming = 4;
  c.provenance = prov;
  c.nprov = 2;
  c.key_params = keys;
  c.nkey = 3;
  if (report_write_case(r, &c, err, errsz) != 0) return -1;

  /* page 2: markup in the title and text must show as text */
  report_figure fig3 = {"<b>bold?</b> Figure with markup", "Caption with <em>tags</em> & \"quotes\".", png[v + 1],
                        NULL, NULL, csv[v + 1], NULL, 0};
  report_kv keys2[] = {{"<K>", "0.84 & more"}};
  memset(&c, 0, sizeof c);
  c.name = "script-title";
  c.title = "<script>alert('x')</script> & friends";
  c.description = "A description with <i>markup</i> that must stay text.";
  c.figures = &fig3;
  c.nfig = 1;
  c.reused = 1;
  c.date = "2024-05-01 12:00:00 UTC";
  c.key_params = keys2;
  c.nkey = 1;
  if (report_write_case(r, &c, err, errsz) != 0) return -1;

  /* page 3: a failed case still gets a page */
  report_timing tim3[] = {{"simulate", 0.02, 0}, {"analyse", -1, 0}};
  memset(&c, 0, sizeof c);
  c.name = "fig3-omega2=2.3";
  c.title = "Fig. 3: ω2 = 2.3";
  c.status = REPORT_FAILED;
  c.failure = "CVode: CV_TOO_MUCH_WORK at tau=37.2 (max_steps 5000)";
  c.case_file = caseyaml;
  c.timings = tim3;
  c.ntiming = 2;
  c.date = "2024-05-01 12:00:00 UTC";
  if (report_write_case(r, &c, err, errsz) != 0) return -1;

  /* a case that never got a page */
  return report_add_failed(r, "broken", "cases/broken.yaml",
                           "cases/broken.yaml:12:3: unknown key 'omgea1' (did you mean 'omega1'?)", err, errsz);
}

int fixture_index(cp_report *r, int variant, char *err, size_t errsz) {
  report_timing tot[] = {{"simulate", 0.86, 0}, {"analyse", 2.31, 0}, {"frames", 1.05, 0}, {"figures", 0.84, 0},
                         {"report", 0.05, 0}};
  report_summary s = {variant ? "cartpend: paper cases (run 2)" : "cartpend: paper cases",
                      "Reproduction of the figures of “Resonance in the Cart-Pendulum System — An Asymptotic "
                      "Approach”, with the exact answers beside the paper's.",
                      5, 1, 5.11, tot, 5, "cartpend run cases/paper -o out/paper", "2024-05-01 12:00:00 UTC"};
  return report_write_index(r, &s, err, errsz);
}

int fixture_report(const char *out_dir, const char *asset_dir, int variant, char *err, size_t errsz) {
  cp_report *r = report_begin(out_dir, CP_SOURCE_DIR "/templates", err, errsz);
  if (!r) return -1;
  int rc = fixture_pages(r, asset_dir, variant, err, errsz);
  if (rc == 0) rc = fixture_index(r, variant, err, errsz);
  if (rc == 0) rc = report_commit(r, err, errsz);
  report_destroy(r);
  return rc;
}

void fixture_cleanup(void) {
  /* release cairo's and fontconfig's caches so LeakSanitizer sees a clean exit */
  cairo_debug_reset_static_data();
  FcFini();
}
