/* glctx.h: back-end name -> current off-screen OpenGL 3.3 core context.
 *
 * Two back ends behind one small interface: OSMesa (libOSMesa, removed from
 * Mesa in 25.1) and EGL without a window system (EGL_MESA_platform_surfaceless,
 * else EGL_EXT_platform_device, as on GPU nodes).  The renderer draws into its
 * own framebuffer objects, so neither back end needs a real surface. */
#ifndef CP_GLCTX_H
#define CP_GLCTX_H

#include <stddef.h>

#include "glfn.h"

/* One created context.  impl is the back end's own state. */
typedef struct {
  const char *name;          /* "osmesa" or "egl" */
  void *impl;                /* owned by the back end */
  cp_getproc_fn getproc;     /* entry-point lookup for glfn_load */
  int (*make_current)(void *impl, char *err, size_t errsz);
  void (*destroy)(void *impl);
} cp_glctx;

/* A back end's library, opened with dlopen when its first context is made,
 * not linked: libOSMesa pulls in libLLVM, whose start-up would cost every
 * cartpend command (even --version) tens of milliseconds.  The first of
 * libs[] that loads is used (RTLD_NOW | RTLD_LOCAL; never closed: Mesa does
 * not unload cleanly) and names[i] resolved into fns[i]. */
typedef struct {
  const char *backend;        /* "osmesa" or "egl", for messages */
  const char *pkg;            /* Debian package(s) that provide it */
  const char *const *libs;    /* sonames to try, NULL-terminated */
  const char *const *names;   /* symbols to resolve, nfns of them */
  size_t nfns;
  cp_glproc *fns;             /* filled when opened */
  int state;                  /* 0 not tried, 1 open, -1 failed (reason in why) */
  char why[768];
} glctx_lib;

/* Open l once per process (thread-safe; later calls give the first
 * outcome).  Returns 0, or -1 with err naming the back end, every library
 * tried with dlerror's reason, and the package to install. */
int glctx_lib_open(glctx_lib *l, char *err, size_t errsz);

/* Create and make current an OSMesa core-profile 3.3 context.  Returns 0, or
 * -1 with the cause in err (including "not built with OSMesa"). */
int glctx_osmesa_create(cp_glctx *c, char *err, size_t errsz);

/* Create and make current an EGL (surfaceless or device platform) core 3.3
 * context.  Returns 0, or -1 with the cause in err. */
int glctx_egl_create(cp_glctx *c, char *err, size_t errsz);

/* Create a context by name: "osmesa", "egl", or "" / NULL for automatic
 * (environment CARTPEND_GL if set, else OSMesa, then EGL).  Contexts of the
 * two back ends cannot be alive together in one process (see glctx.c): the
 * second kind is refused, and automatic choice follows the live kind.
 * Returns 0 or -1; on failure err names the back end(s) tried and why. */
int glctx_create(cp_glctx *c, const char *backend, char *err, size_t errsz);

/* Release a context created by glctx_create (accepts a zeroed c). */
void glctx_destroy(cp_glctx *c);

#endif
