/* glctx_egl.c: EGL context without a window system.
 *
 * Tries EGL_MESA_platform_surfaceless first (Mesa: llvmpipe or a render
 * node), then EGL_EXT_platform_device (GPU drivers such as NVIDIA's).  No
 * surface is created: the context is made current with EGL_NO_SURFACE
 * (EGL_KHR_surfaceless_context) and the renderer draws into FBOs. */
#include "glctx.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef CP_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>

/* The EGL calls, from libEGL (glvnd) opened at first use; EGL(f) is the
 * pointer typed from the header's declaration of f. */
#define EGL_FUNCS(X)                                                                                  \
  X(eglQueryString) X(eglGetProcAddress) X(eglGetError) X(eglInitialize) X(eglBindAPI) X(eglChooseConfig) \
  X(eglCreateContext) X(eglMakeCurrent) X(eglDestroyContext)
#define EGL_ENUM(n) EGLF_##n,
#define EGL_NAME(n) #n,
enum { EGL_FUNCS(EGL_ENUM) EGLF_N };
static const char *const egl_names[] = {EGL_FUNCS(EGL_NAME)};
static const char *const egl_libs[] = {"libEGL.so.1", "libEGL.so", NULL};
static cp_glproc egl_fn[EGLF_N];
static glctx_lib egl_lib = {"egl", "libegl1 and libegl-mesa0", egl_libs, egl_names, EGLF_N, egl_fn, 0, ""};
#define EGL(n) ((__typeof__(&n))egl_fn[EGLF_##n])

typedef struct {
  EGLDisplay dpy;
  EGLContext ctx;
} egl_impl;

/* EGL displays are per-process singletons: eglTerminate would pull the
 * display from under any other live renderer and unload the driver, which
 * the next renderer would load again.  So the display stays initialised for
 * the life of the process (eglInitialize on it again is a no-op); only
 * contexts are destroyed.  The lock serialises first initialisation. */
static pthread_mutex_t egl_lock = PTHREAD_MUTEX_INITIALIZER;

static cp_glproc egl_getproc(const char *name) {
  return (cp_glproc)EGL(eglGetProcAddress)(name);
}

static const char *egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error";
  }
}

static int has_ext(const char *list, const char *ext) {
  size_t n = strlen(ext);
  const char *p = list;
  while (p && (p = strstr(p, ext)) != NULL) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
    p += n;
  }
  return 0;
}

/* Find a display: surfaceless platform, else the first EGL device. */
static EGLDisplay egl_open_display(char *err, size_t errsz) {
  const char *cext = EGL(eglQueryString)(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_dpy;
  if (!cext || !has_ext(cext, "EGL_EXT_platform_base")) {
    snprintf(err, errsz, "eglQueryString: EGL_EXT_platform_base not supported (no libEGL vendor?)");
    return EGL_NO_DISPLAY;
  }
  get_dpy = (PFNEGLGETPLATFORMDISPLAYEXTPROC)EGL(eglGetProcAddress)("eglGetPlatformDisplayEXT");
  if (!get_dpy) {
    snprintf(err, errsz, "EGL(eglGetProcAddress)(eglGetPlatformDisplayEXT) returned NULL");
    return EGL_NO_DISPLAY;
  }
  if (has_ext(cext, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = get_dpy(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (d != EGL_NO_DISPLAY) return d;
  }
  if (has_ext(cext, "EGL_EXT_platform_device") && has_ext(cext, "EGL_EXT_device_enumeration")) {
    PFNEGLQUERYDEVICESEXTPROC qdev = (PFNEGLQUERYDEVICESEXTPROC)EGL(eglGetProcAddress)("eglQueryDevicesEXT");
    EGLDeviceEXT dev[8];
    EGLint ndev = 0;
    if (qdev && qdev(8, dev, &ndev) && ndev > 0) {
      EGLDisplay d = get_dpy(EGL_PLATFORM_DEVICE_EXT, dev[0], NULL);
      if (d != EGL_NO_DISPLAY) return d;
    }
  }
  snprintf(err, errsz, "eglGetPlatformDisplayEXT: neither EGL_MESA_platform_surfaceless nor "
           "EGL_EXT_platform_device gave a display (install libegl-mesa0)");
  return EGL_NO_DISPLAY;
}

static int egl_make_current(void *p, char *err, size_t errsz) {
  egl_impl *e = p;
  if (!EGL(eglMakeCurrent)(e->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, e->ctx)) {
    snprintf(err, errsz, "eglMakeCurrent: %s", egl_error_name(EGL(eglGetError)()));
    return -1;
  }
  return 0;
}

static void egl_release(egl_impl *e) {
  if (e->ctx != EGL_NO_CONTEXT) {
    EGL(eglMakeCurrent)(e->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    EGL(eglDestroyContext)(e->dpy, e->ctx);
  }
}

static void egl_destroy(void *p) {
  egl_impl *e = p;
  if (!e) return;
  egl_release(e);
  free(e);
}

int glctx_egl_create(cp_glctx *c, char *err, size_t errsz) {
  const EGLint cfg_attr[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                             EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                             EGL_NONE};
  EGLint major = 0, minor = 0, ncfg = 0;
  EGLConfig cfg = NULL;
  const char *dext;
  egl_impl *e;
  if (glctx_lib_open(&egl_lib, err, errsz) != 0) return -1;
  e = calloc(1, sizeof *e);
  if (!e) {
    snprintf(err, errsz, "egl: out of memory");
    return -1;
  }
  e->ctx = EGL_NO_CONTEXT;
  e->dpy = egl_open_display(err, errsz);
  if (e->dpy == EGL_NO_DISPLAY) {
    free(e);
    return -1;
  }
  pthread_mutex_lock(&egl_lock);
  if (!EGL(eglInitialize)(e->dpy, &major, &minor)) {
    pthread_mutex_unlock(&egl_lock);
    snprintf(err, errsz, "eglInitialize: %s", egl_error_name(EGL(eglGetError)()));
    free(e);
    return -1;
  }
  pthread_mutex_unlock(&egl_lock);
  /* from here on egl_destroy undoes everything */
  dext = EGL(eglQueryString)(e->dpy, EGL_EXTENSIONS);
  if (!dext || !has_ext(dext, "EGL_KHR_surfaceless_context")) {
    snprintf(err, errsz, "egl: display lacks EGL_KHR_surfaceless_context");
    goto fail;
  }
  if (!EGL(eglBindAPI)(EGL_OPENGL_API)) {
    snprintf(err, errsz, "EGL(eglBindAPI)(EGL_OPENGL_API): %s", egl_error_name(EGL(eglGetError)()));
    goto fail;
  }
  if (!EGL(eglChooseConfig)(e->dpy, cfg_attr, &cfg, 1, &ncfg) || ncfg < 1) {
    /* a config-less context is the other route on drivers with no pbuffer configs */
    if (!has_ext(dext, "EGL_KHR_no_config_context")) {
      snprintf(err, errsz, "eglChooseConfig: no RGB8 OpenGL config (%s)", egl_error_name(EGL(eglGetError)()));
      goto fail;
    }
    cfg = (EGLConfig)0;
  }
  e->ctx = EGL(eglCreateContext)(e->dpy, cfg, EGL_NO_CONTEXT, ctx_attr);
  if (e->ctx == EGL_NO_CONTEXT) {
    snprintf(err, errsz, "EGL(eglCreateContext)(OpenGL 3.3 core): %s", egl_error_name(EGL(eglGetError)()));
    goto fail;
  }
  if (egl_make_current(e, err, errsz) != 0) goto fail;
  c->name = "egl";
  c->impl = e;
  c->getproc = egl_getproc;
  c->make_current = egl_make_current;
  c->destroy = egl_destroy;
  return 0;
fail:
  egl_destroy(e);
  return -1;
}

#else

int glctx_egl_create(cp_glctx *c, char *err, size_t errsz) {
  (void)c;
  snprintf(err, errsz, "cartpend was built without EGL (CARTPEND_WITH_EGL=OFF or libegl-dev missing)");
  return -1;
}

#endif
