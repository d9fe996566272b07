/* glctx_osmesa.c: OSMesa core-profile context (software, llvmpipe). */
#include "glctx.h"

#include <stdio.h>
#include <stdlib.h>

#ifdef CP_HAVE_OSMESA
#include <GL/osmesa.h>

/* The OSMesa calls, from the library opened at first use; OSM(f) is the
 * pointer typed from the header's declaration of f. */
#define OSM_FUNCS(X) X(OSMesaCreateContextAttribs) X(OSMesaMakeCurrent) X(OSMesaDestroyContext) X(OSMesaGetProcAddress)
#define OSM_ENUM(n) OSM_##n,
#define OSM_NAME(n) #n,
enum { OSM_FUNCS(OSM_ENUM) OSM_N };
static const char *const osm_names[] = {OSM_FUNCS(OSM_NAME)};
static const char *const osm_libs[] = {"libOSMesa.so.8", "libOSMesa.so", NULL};
static cp_glproc osm_fn[OSM_N];
static glctx_lib osm_lib = {"osmesa", "libosmesa6", osm_libs, osm_names, OSM_N, osm_fn, 0, ""};
#define OSM(n) ((__typeof__(&n))osm_fn[OSM_##n])

/* OSMesa needs a colour buffer to make a context current even though every
 * frame goes to the renderer's FBOs; a tiny one suffices. */
#define CP_OSM_DUMMY 16

typedef struct {
  OSMesaContext ctx;
  unsigned char buf[CP_OSM_DUMMY * CP_OSM_DUMMY * 4];
} osm_impl;

static cp_glproc osm_getproc(const char *name) {
  return (cp_glproc)OSM(OSMesaGetProcAddress)(name);
}

static int osm_make_current(void *p, char *err, size_t errsz) {
  osm_impl *o = p;
  if (!OSM(OSMesaMakeCurrent)(o->ctx, o->buf, GL_UNSIGNED_BYTE, CP_OSM_DUMMY, CP_OSM_DUMMY)) {
    snprintf(err, errsz, "OSMesaMakeCurrent failed");
    return -1;
  }
  return 0;
}

static void osm_destroy(void *p) {
  osm_impl *o = p;
  if (!o) return;
  if (o->ctx) OSM(OSMesaDestroyContext)(o->ctx);
  free(o);
}

int glctx_osmesa_create(cp_glctx *c, char *err, size_t errsz) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                         OSMESA_STENCIL_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  osm_impl *o;
  if (glctx_lib_open(&osm_lib, err, errsz) != 0) return -1;
  o = calloc(1, sizeof *o);
  if (!o) {
    snprintf(err, errsz, "osmesa: out of memory");
    return -1;
  }
  o->ctx = OSM(OSMesaCreateContextAttribs)(attribs, NULL);
  if (!o->ctx) {
    snprintf(err, errsz, "OSMesaCreateContextAttribs: no OpenGL 3.3 core context");
    free(o);
    return -1;
  }
  if (osm_make_current(o, err, errsz) != 0) {
    osm_destroy(o);
    return -1;
  }
  c->name = "osmesa";
  c->impl = o;
  c->getproc = osm_getproc;
  c->make_current = osm_make_current;
  c->destroy = osm_destroy;
  return 0;
}

#else

int glctx_osmesa_create(cp_glctx *c, char *err, size_t errsz) {
  (void)c;
  snprintf(err, errsz, "cartpend was built without OSMesa (CARTPEND_WITH_OSMESA=OFF or libosmesa6-dev missing)");
  return -1;
}

#endif
