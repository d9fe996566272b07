/* engine_mod.c: the engine module's one exported symbol (engine.h): a whole
 * command over pipeline_main, in the module's own copy of the utilities. */
#include "engine.h"

#include <stdio.h>

#include "log.h"
#include "sig.h"

/* The module's half of main(): its signal watcher (its temporary files are
 * the ones to remove), its log level, then the run. */
static int engine_run(pipe_opts *o, int log_level, const char *const *paths, int npaths) {
  char sigerr[256];
  cp_log_level = log_level;
  if (sig_install(sigerr, sizeof sigerr) != 0) fprintf(stderr, "cartpend: %s\n", sigerr); /* before any thread */
  return pipeline_main(o, paths, npaths);
}

__attribute__((visibility("default"))) extern const cp_engine cp_engine_v1;
const cp_engine cp_engine_v1 = {CP_ENGINE_BUILD, engine_run};
