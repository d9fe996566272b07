/* engine.c: the front end's loader of the engine module (engine.h). */
#include "engine.h"

#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "buf.h"
#include "log.h"

/* Open one candidate: 1 if it is not there, 0 opened, -1 there but broken (err said why). */
static int try_open(const char *path, const cp_engine **e, char *err, size_t errsz) {
  if (access(path, F_OK) != 0 && errno == ENOENT) return 1;
  /* RTLD_LOCAL: the module's copies of the utilities stay its own */
  void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    cp_errf(err, errsz, "engine module %s: %s", path, dlerror());
    return -1;
  }
  const cp_engine *t = (const cp_engine *)dlsym(h, CP_ENGINE_SYMBOL);
  if (!t) {
    cp_errf(err, errsz, "engine module %s: %s", path, dlerror());
    dlclose(h);
    return -1;
  }
  if (!t->build || strcmp(t->build, CP_ENGINE_BUILD) != 0) {
    cp_errf(err, errsz, "engine module %s is of build %s, this program of %s (reinstall both)", path,
            t->build ? t->build : "(none)", CP_ENGINE_BUILD);
    dlclose(h);
    return -1;
  }
  *e = t;
  return 0;
}

int engine_open(const cp_engine **e, char *err, size_t errsz) {
  char *exe = realpath("/proc/self/exe", NULL);
  if (!exe) {
    cp_errf(err, errsz, "engine module: cannot find this program's folder (/proc/self/exe: %s)", strerror(errno));
    return -1;
  }
  char *slash = strrchr(exe, '/');
  if (slash) *slash = '\0';
  cp_str a = {0}, b = {0};
  int rc = -1;
  if (str_addf(&a, "%s/%s", exe, CP_ENGINE_FILE) != 0 ||
      str_addf(&b, "%s/%s/%s", exe, CP_ENGINE_REL_DIR, CP_ENGINE_FILE) != 0) {
    cp_errf(err, errsz, "engine module: out of memory");
    goto done;
  }
  /* the build tree's module beside the program, else the installed one */
  rc = try_open(a.s, e, err, errsz);
  if (rc == 1) rc = try_open(b.s, e, err, errsz);
  if (rc == 1) {
    cp_errf(err, errsz, "engine module not found: neither %s nor %s exists (build or install it with the program)",
            a.s, b.s);
    rc = -1;
  }
done:
  str_free(&a);
  str_free(&b);
  free(exe);
  return rc;
}
