/* glctx.c: back-end choice by name or CARTPEND_GL. */
#include "glctx.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int glctx_create(cp_glctx *c, const char *backend, char *err, size_t errsz) {
  char e1[512] = "", e2[512] = "";
  const char *env = getenv("CARTPEND_GL");
  memset(c, 0, sizeof *c);
  /* an explicit option wins over the environment, which wins over auto */
  if (!backend || !backend[0]) backend = (env && env[0]) ? env : "";
  if (!strcmp(backend, "osmesa")) return glctx_osmesa_create(c, err, errsz);
  if (!strcmp(backend, "egl")) return glctx_egl_create(c, err, errsz);
  if (backend[0]) {
    snprintf(err, errsz, "unknown render back end '%s' (expected \"osmesa\", \"egl\" or \"\")%s",
             backend, (env && !strcmp(env, backend)) ? " from CARTPEND_GL" : "");
    return -1;
  }
  if (glctx_osmesa_create(c, e1, sizeof e1) == 0) return 0;
  if (glctx_egl_create(c, e2, sizeof e2) == 0) return 0;
  snprintf(err, errsz, "no OpenGL back end available: osmesa: %s; egl: %s", e1, e2);
  return -1;
}

void glctx_destroy(cp_glctx *c) {
  if (!c) return;
  if (c->destroy && c->impl) c->destroy(c->impl);
  memset(c, 0, sizeof *c);
}
