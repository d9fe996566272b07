/* render_gate.h: a GL test is skipped only when the machine has no back end.
 *
 * render_gate(backend) probes for a context alone (render_probe): when none
 * can be made the test exits 77 (ctest: skipped) and says why on stdout.
 * Everything after the probe (shaders, framebuffers, drawing) is the test's
 * to check, so a broken shader fails instead of skipping.  ctest passes the
 * back ends this build was configured with in CARTPEND_TEST_GL (e.g.
 * "osmesa,egl"); a back end listed there that cannot be created fails the
 * test: the build found its package, so its absence is a defect, not a
 * machine without GL. */
#ifndef CP_RENDER_GATE_H
#define CP_RENDER_GATE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

static void render_gate(const char *backend) {
  char err[2048];
  const char *want = getenv("CARTPEND_TEST_GL");
  const char *name = backend && backend[0] ? backend : "automatic";
  int expected;
  if (render_probe(backend, err, sizeof err) == 0) return;
  expected = want && want[0] && (!backend || !backend[0] || strstr(want, backend));
  if (expected) {
    printf("FAIL: OpenGL back end %s: this build has %s (CARTPEND_TEST_GL) but no context can be made: %s\n", name,
           want, err);
    fflush(stdout);
    exit(1);
  }
  printf("SKIP: no OpenGL back end (%s) on this machine: %s\n", name, err);
  fflush(stdout);
  exit(77);
}

#endif
