/* plot_fonts.c: private fontconfig set (DejaVu Sans) -> one Pango font map.
 *
 * The system font configuration differs between machines and would change
 * glyphs and metrics; a configuration holding only the DejaVu Sans files
 * makes every figure byte-for-byte reproducible. */
#include "plot_int.h"

#include <pango/pangofc-fontmap.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>

#include <fontconfig/fontconfig.h>

#include "buf.h"
#include "log.h"

/* One fontconfig set for the process (read-only once built), but one Pango
 * font map per thread: PangoFcFontMap is not thread-safe, and the pipeline
 * draws figures of several cases at once. */
static pthread_once_t font_once = PTHREAD_ONCE_INIT;
static FcConfig *font_cfg = NULL;
static int font_private = 0;
static pthread_key_t map_key;
static atomic_int font_ready; /* font_init ran (pl_shutdown must not start it) */

static const char *const font_dirs[] = {
    "/usr/share/fonts/truetype/dejavu",
    "/usr/share/fonts/dejavu",
    "/usr/local/share/fonts/dejavu",
};
static const char *const font_files[] = {
    "DejaVuSans.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans-Bold.ttf",
    "DejaVuSans-BoldOblique.ttf",
};

static void map_free(void *m) {
  if (m) g_object_unref(m);
}

static void font_init(void) {
  pthread_key_create(&map_key, map_free);
  font_ready = 1;
  FcConfig *cfg = FcConfigCreate();
  int added = 0;
  cp_str path = {0};
  for (size_t d = 0; cfg && d < sizeof font_dirs / sizeof font_dirs[0] && !added; d++) {
    for (size_t i = 0; i < sizeof font_files / sizeof font_files[0]; i++) {
      str_clear(&path);
      if (str_path(&path, font_dirs[d], font_files[i]) != 0) break; /* out of memory: system fonts */
      if (FcConfigAppFontAddFile(cfg, (const FcChar8 *)path.s)) added++;
    }
  }
  str_free(&path);
  if (added > 0) {
    font_cfg = cfg;
    font_private = 1;
  } else {
    if (cfg) FcConfigDestroy(cfg);
    log_warn("plot", "DejaVu Sans not found (install fonts-dejavu-core); "
                     "using the system fonts, output may differ between machines");
  }
}

PangoFontMap *pl_font_map(void) {
  pthread_once(&font_once, font_init);
  PangoFontMap *m = pthread_getspecific(map_key);
  if (m) return m;
  m = pango_cairo_font_map_new_for_font_type(CAIRO_FONT_TYPE_FT);
  if (!m) return NULL;
  /* the font map takes its own reference to the configuration */
  if (font_cfg) pango_fc_font_map_set_config(PANGO_FC_FONT_MAP(m), font_cfg);
  if (pthread_setspecific(map_key, m) != 0) {
    g_object_unref(m);
    return NULL;
  }
  return m;
}

int pl_font_private(void) {
  pthread_once(&font_once, font_init);
  return font_private;
}

void pl_shutdown(void) {
  pli_save_shutdown();
  pli_save_thread_end();
  if (!font_ready) return; /* nothing was drawn: nothing to free */
  PangoFontMap *m = pthread_getspecific(map_key);
  if (m) {
    pthread_setspecific(map_key, NULL);
    g_object_unref(m);
  }
}
