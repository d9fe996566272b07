/* glctx.c: back-end choice by name or CARTPEND_GL. */
#include "glctx.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Live contexts per back end.  OSMesa and EGL must not be alive together in
 * one process: with libglvnd, making an EGL context current patches the
 * entry points of Mesa's shared libglapi, which OSMesa's functions are, so
 * OSMesa calls would land in the EGL context (seen on Debian 12 / Mesa
 * 22.3).  One after the other is fine. */
static pthread_mutex_t live_lock = PTHREAD_MUTEX_INITIALIZER;
static int live_osmesa = 0, live_egl = 0;

static pthread_mutex_t lib_lock = PTHREAD_MUTEX_INITIALIZER;

static int lib_load(glctx_lib *l) {
  void *h = NULL;
  const char *used = NULL;
  size_t len = 0;
  /* llvmpipe reads LP_NUM_THREADS once, when its screen is made (the first
   * context): unless the user set it, rasterise on the calling thread.  Its
   * own threads drew a 1280x720 frame in 4.3 ms of wall time but 7.2 ms of
   * CPU (binning, hand-over, waiting); alone it takes 5.0 ms of CPU, and a
   * frame sequence keeps the other cores busy with its encoder threads
   * (bench_render).  Same pixels either way (test_render, test_anim).  Set
   * once, before the first back-end library is opened (under lib_lock);
   * setenv does not overwrite a value the user gave. */
  if (setenv("LP_NUM_THREADS", "0", 0) != 0) {
    snprintf(l->why, sizeof l->why, "%s back end: setenv(LP_NUM_THREADS): out of memory", l->backend);
    return -1;
  }
  for (size_t i = 0; l->libs[i]; i++) {
    const char *e;
    if ((h = dlopen(l->libs[i], RTLD_NOW | RTLD_LOCAL))) {
      used = l->libs[i];
      break;
    }
    e = dlerror();
    /* keep each library's own reason: a wrong architecture reads differently from a missing file */
    if (len < sizeof l->why) {
      int k = snprintf(l->why + len, sizeof l->why - len, "%s%s", len ? "; " : "", e ? e : l->libs[i]);
      if (k > 0) len += (size_t)k;
    }
  }
  if (!h) {
    char tried[sizeof l->why];
    snprintf(tried, sizeof tried, "%s", l->why);
    snprintf(l->why, sizeof l->why, "%s back end: cannot load its library (%.600s); install %s", l->backend, tried,
             l->pkg);
    return -1;
  }
  for (size_t i = 0; i < l->nfns; i++) {
    void *sym = dlsym(h, l->names[i]);
    if (!sym) {
      snprintf(l->why, sizeof l->why, "%s back end: %s lacks %s", l->backend, used, l->names[i]);
      return -1;
    }
    /* object pointer -> function pointer without the cast ISO C leaves undefined */
    memcpy(&l->fns[i], &sym, sizeof l->fns[i]);
  }
  return 0;
}

int glctx_lib_open(glctx_lib *l, char *err, size_t errsz) {
  int st;
  pthread_mutex_lock(&lib_lock);
  if (!l->state) l->state = lib_load(l) == 0 ? 1 : -1;
  st = l->state;
  pthread_mutex_unlock(&lib_lock);
  if (st > 0) return 0;
  snprintf(err, errsz, "%s", l->why);
  return -1;
}

static int create_kind(cp_glctx *c, int egl, char *err, size_t errsz) {
  int rc;
  pthread_mutex_lock(&live_lock);
  if (egl ? live_osmesa : live_egl) {
    pthread_mutex_unlock(&live_lock);
    snprintf(err, errsz, "cannot create an %s context while an %s renderer is alive in this process "
             "(libglvnd and OSMesa share GL entry points); destroy it first", egl ? "EGL" : "OSMesa",
             egl ? "OSMesa" : "EGL");
    return -1;
  }
  rc = egl ? glctx_egl_create(c, err, errsz) : glctx_osmesa_create(c, err, errsz);
  if (rc == 0) {
    if (egl)
      live_egl++;
    else
      live_osmesa++;
  }
  pthread_mutex_unlock(&live_lock);
  return rc;
}

int glctx_create(cp_glctx *c, const char *backend, char *err, size_t errsz) {
  char e1[512] = "", e2[512] = "";
  const char *env = getenv("CARTPEND_GL");
  int first_egl;
  memset(c, 0, sizeof *c);
  /* an explicit option wins over the environment, which wins over auto */
  if (!backend || !backend[0]) backend = (env && env[0]) ? env : "";
  if (!strcmp(backend, "osmesa")) return create_kind(c, 0, err, errsz);
  if (!strcmp(backend, "egl")) return create_kind(c, 1, err, errsz);
  if (backend[0]) {
    snprintf(err, errsz, "unknown render back end '%s' (expected \"osmesa\", \"egl\" or \"\")%s",
             backend, (env && !strcmp(env, backend)) ? " from CARTPEND_GL" : "");
    return -1;
  }
  /* automatic: OSMesa first, unless EGL contexts are already alive */
  pthread_mutex_lock(&live_lock);
  first_egl = live_egl > 0;
  pthread_mutex_unlock(&live_lock);
  if (create_kind(c, first_egl, e1, sizeof e1) == 0) return 0;
  if (create_kind(c, !first_egl, e2, sizeof e2) == 0) return 0;
  snprintf(err, errsz, "no OpenGL back end available: %s: %s; %s: %s", first_egl ? "egl" : "osmesa", e1,
           first_egl ? "osmesa" : "egl", e2);
  return -1;
}

void glctx_destroy(cp_glctx *c) {
  if (!c) return;
  if (c->destroy && c->impl) {
    c->destroy(c->impl);
    pthread_mutex_lock(&live_lock);
    if (c->name && !strcmp(c->name, "egl"))
      live_egl--;
    else
      live_osmesa--;
    pthread_mutex_unlock(&live_lock);
  }
  memset(c, 0, sizeof *c);
}
