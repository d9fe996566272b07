/* plot_save.c: one figure -> files: lay out and draw on a cairo surface per
 * format; PNG through pngio (libdeflate), SVG and PDF through cairo. */
#include "plot_int.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"
#include "log.h"

/* Lay out and draw the whole figure on cr (user units: pt). */
static int render(pl_figure *f, cairo_t *cr, double colw, char *err, size_t errsz) {
  int rc = -1;
  textctx tc;
  if (pli_text_begin(&tc, cr, f->o.font_pt, err, errsz)) goto done;

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  int n = f->o.rows * f->o.cols;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (pli_axes_limits(a, err, errsz)) goto done;
  }
  double top;
  if (pli_draw_header(&tc, cr, f, 0, &top)) goto done;
  if (top > 0.4 * f->H) {
    cp_errf(err, errsz, "figure too small: title and legend take %.0f of %.0f pt height", top, f->H);
    goto done;
  }
  if (pli_cbar_measure(&tc, f, err, errsz)) goto done;
  if (pli_layout_all(f, &tc, top, err, errsz)) goto done;
  int changed = 0;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    int c = pli_place_legend(&tc, a, colw, 1);
    if (c < 0) goto done;
    changed |= c;
  }
  if (changed) {
    if (pli_layout_all(f, &tc, top, err, errsz)) goto done;
    for (int i = 0; i < n; i++) {
      pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
      if (pli_place_legend(&tc, a, colw, 0) < 0) goto done;
    }
  }
  if (pli_draw_header(&tc, cr, f, 1, &top)) goto done;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (!a->hidden && pli_draw_axes(&tc, cr, a, i, colw)) goto done;
  }
  if (pli_cbar_draw(&tc, cr, f)) goto done;
  cairo_status_t st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo drawing: %s", cairo_status_to_string(st));
    goto done;
  }
  rc = 0;
done:
  pli_text_end(&tc);
  return rc;
}

/* ---- output --------------------------------------------------------------- */

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int len) {
  FILE *fp = closure;
  return fwrite(data, 1, len, fp) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int pl_figure_save(pl_figure *f, const char *path, pl_format fmt, double dpi, char *err,
                   size_t errsz) {
  if (!f || !path) {
    cp_errf(err, errsz, "pl_figure_save: no figure or path");
    return -1;
  }
  cp_ofile of;
  cairo_surface_t *sf = NULL;
  cairo_t *cr = NULL;
  int rc = -1;
  double colw = VEC_COL_PT;
  int wpx = 0, hpx = 0;
  if (fmt == PL_PNG) {
    if (!(dpi >= 50.0 && dpi <= 2400.0)) {
      cp_errf(err, errsz, "%s: dpi %g is outside 50..2400", path, dpi);
      return -1;
    }
    wpx = (int)lround(f->W / 72.0 * dpi);
    hpx = (int)lround(f->H / 72.0 * dpi);
    if (wpx > 32767 || hpx > 32767 || (double)wpx * hpx > MAX_PIXELS) {
      cp_errf(err, errsz, "%s: %d x %d pixels is too large (at most %.0f Mpixel, 32767 a side); "
              "lower the dpi or the size", path, wpx, hpx, MAX_PIXELS / 1e6);
      return -1;
    }
    colw = 72.0 / dpi;
  } else if (fmt != PL_SVG && fmt != PL_PDF) {
    cp_errf(err, errsz, "%s: unknown format %d", path, (int)fmt);
    return -1;
  }
  if (ofile_open(&of, path, err, errsz)) return -1;

  if (fmt == PL_PNG) {
    sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
  } else if (fmt == PL_SVG) {
    sf = cairo_svg_surface_create_for_stream(write_cb, of.fp, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS)
      cairo_svg_surface_set_document_unit(sf, CAIRO_SVG_UNIT_PT);
  } else {
    sf = cairo_pdf_surface_create_for_stream(write_cb, of.fp, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS) {
      cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_CREATOR, "cartpend");
      if (f->title) cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_TITLE, f->title);
    }
  }
  cairo_status_t st = cairo_surface_status(sf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "%s: cairo_%s_surface_create: %s", path,
            fmt == PL_PNG ? "image" : fmt == PL_SVG ? "svg" : "pdf", cairo_status_to_string(st));
    goto done;
  }
  cr = cairo_create(sf);
  st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "%s: cairo_create: %s", path, cairo_status_to_string(st));
    goto done;
  }
  if (fmt == PL_PNG) cairo_scale(cr, dpi / 72.0, dpi / 72.0);
  if (render(f, cr, colw, err, errsz)) {
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", err ? err : "");
    cp_errf(err, errsz, "%s: %s", path, tmp);
    goto done;
  }
  cairo_destroy(cr);
  cr = NULL;
  if (fmt == PL_PNG) {
    cairo_surface_flush(sf);
    st = cairo_surface_write_to_png_stream(sf, write_cb, of.fp);
    if (st != CAIRO_STATUS_SUCCESS) {
      cp_errf(err, errsz, "%s: cairo_surface_write_to_png_stream: %s", path,
              cairo_status_to_string(st));
      goto done;
    }
  } else {
    cairo_surface_finish(sf);
    st = cairo_surface_status(sf);
    if (st != CAIRO_STATUS_SUCCESS) {
      cp_errf(err, errsz, "%s: cairo_surface_finish: %s", path, cairo_status_to_string(st));
      goto done;
    }
  }
  cairo_surface_destroy(sf);
  sf = NULL;
  if (ofile_commit(&of, err, errsz)) return -1;
  return 0;
done:
  if (cr) cairo_destroy(cr);
  if (sf) cairo_surface_destroy(sf);
  ofile_abort(&of);
  return rc;
}

int pl_figure_save_formats(pl_figure *f, unsigned formats, double dpi, const char *outbase,
                           char *err, size_t errsz) {
  static const struct {
    pl_format f;
    const char *ext;
  } fmts[3] = {{PL_PNG, "png"}, {PL_SVG, "svg"}, {PL_PDF, "pdf"}};
  if (!(formats & (PL_PNG | PL_SVG | PL_PDF))) {
    cp_errf(err, errsz, "%s: no figure format requested", outbase);
    return -1;
  }
  cp_str path = {0};
  int rc = 0;
  for (int i = 0; i < 3 && rc == 0; i++) {
    if (!(formats & (unsigned)fmts[i].f)) continue;
    str_clear(&path);
    if (str_addf(&path, "%s.%s", outbase, fmts[i].ext)) {
      cp_errf(err, errsz, "%s: out of memory", outbase);
      rc = -1;
    } else {
      rc = pl_figure_save(f, str_cstr(&path), fmts[i].f, dpi > 0 ? dpi : 300.0, err, errsz);
    }
  }
  str_free(&path);
  return rc;
}
