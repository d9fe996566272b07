/* plot_fonts.c: private fontconfig set (DejaVu Sans) -> one Pango font map.
 *
 * The system font configuration differs between machines and would change
 * glyphs and metrics; a configuration holding only the DejaVu Sans files
 * makes every figure byte-for-byte reproducible. */
#include "plot_int.h"

#include <pango/pangofc-fontmap.h>
#include <pthread.h>
#include <stdio.h>

#include <fontconfig/fontconfig.h>

#include "log.h"

static pthread_once_t font_once = PTHREAD_ONCE_INIT;
static PangoFontMap *font_map = NULL;
static int font_private = 0;

static const char *const font_dirs[] = {
    "/usr/share/fonts/truetype/dejavu",
    "/usr/share/fonts/dejavu",
    "/usr/local/share/fonts/dejavu",
};
static const char *const font_files[] = {
    "DejaVuSans.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans-Bold.ttf",
    "DejaVuSans-BoldOblique.ttf",
};

static void font_init(void) {
  FcConfig *cfg = FcConfigCreate();
  int added = 0;
  for (size_t d = 0; cfg && d < sizeof font_dirs / sizeof font_dirs[0] && !added; d++) {
    for (size_t i = 0; i < sizeof font_files / sizeof font_files[0]; i++) {
      char path[512];
      snprintf(path, sizeof path, "%s/%s", font_dirs[d], font_files[i]);
      if (FcConfigAppFontAddFile(cfg, (const FcChar8 *)path)) added++;
    }
  }
  font_map = pango_cairo_font_map_new_for_font_type(CAIRO_FONT_TYPE_FT);
  if (!font_map) {
    if (cfg) FcConfigDestroy(cfg);
    return;
  }
  if (added > 0) {
    /* the font map takes its own reference to the configuration */
    pango_fc_font_map_set_config(PANGO_FC_FONT_MAP(font_map), cfg);
    font_private = 1;
  } else {
    log_warn("plot", "DejaVu Sans not found (install fonts-dejavu-core); "
                     "using the system fonts, output may differ between machines");
  }
  if (cfg) FcConfigDestroy(cfg);
}

PangoFontMap *pl_font_map(void) {
  pthread_once(&font_once, font_init);
  return font_map;
}

int pl_font_private(void) {
  pthread_once(&font_once, font_init);
  return font_private;
}

void pl_shutdown(void) {
  if (font_map) {
    g_object_unref(font_map);
    font_map = NULL;
  }
}
