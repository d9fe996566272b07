/* engine.h: command line -> the engine module (simulate, analyse, plot,
 * render, run), opened when a command needs it.
 *
 * The executable holds the front end only: options, `check`, `keys`,
 * `--version`, `--help` (main.c, cli.c and the case loader), linked with
 * libc, libm, libyaml and libnettle.  Everything else, with its libraries
 * (SUNDIALS, FFTW, cairo/Pango, libpng, cmark, ...), is the module
 * cartpend-engine.so, so those are loaded, relocated and initialised only by
 * a command that computes something: `check` and `--version` start in about
 * a millisecond.  The module exports one symbol, CP_ENGINE_SYMBOL, a table;
 * it keeps its own copy of the case loader and utilities (static state
 * included: log level, signal watcher, temporary files), so the front end
 * hands it plain options and lets it do the whole run. */
#ifndef CP_ENGINE_H
#define CP_ENGINE_H

#include <stddef.h>

#include "pipeline.h"
#include "version.h"

#define CP_ENGINE_FILE "cartpend-engine.so"
#define CP_ENGINE_SYMBOL "cp_engine_v1"

/* The module's table.  build must equal the front end's (CP_VERSION and
 * CP_GIT_COMMIT): pipe_opts is passed as it is laid out in that build. */
typedef struct {
  const char *build;
  /* the whole command: signal watcher, then pipeline_main; the exit status */
  int (*run)(pipe_opts *o, int log_level, const char *const *paths, int npaths);
} cp_engine;

/* The build string both halves compare. */
#define CP_ENGINE_BUILD CP_VERSION " (git " CP_GIT_COMMIT ")"

/* Open the module: beside the executable (a build tree), else in the
 * install's library folder (CP_ENGINE_REL_DIR from the executable's folder).
 * 0, or -1 with err naming the path and dlerror().  Never closed. */
int engine_open(const cp_engine **e, char *err, size_t errsz);

#endif
