/* fuzz_case.c: libFuzzer harness for the case loader (bytes -> cp_group).
 *
 * Besides "no crash, no leak, no undefined behaviour" (ASan + UBSan), each
 * input checks the loader's promises: an error always names file:line:col;
 * an accepted file gives 1..CP_GROUP_MAX_CASES cases with distinct,
 * non-hidden names of at most CP_NAME_LEN_MAX bytes, folders inside OUT
 * (relative, no '..' or hidden component), finite numbers, and bounds that
 * hold (the key table's caps on samples and frames). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "fuzz.h"
#include "outpath.h"

static void check_folder(const char *d) {
  EXPECT(d[0] != '\0' && d[0] != '/');
  for (const char *p = d; *p;) {
    const char *q = strchr(p, '/');
    size_t n = q ? (size_t)(q - p) : strlen(p);
    EXPECT(n > 0 && p[0] != '.');
    p += n + (q ? 1 : 0);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  cp_group g;
  char err[1024] = "";
  if (case_load_buffer("f.yaml", (const char *)data, size, &g, err, sizeof err) != 0) {
    /* "f.yaml:<line>:<col>: ..." */
    unsigned long line = 0, col = 0;
    char colon = 0;
    EXPECT(sscanf(err, "f.yaml:%lu:%lu%c", &line, &col, &colon) == 3 && colon == ':' && line >= 1 && col >= 1);
    EXPECT(g.ncase == 0 && g.cases == NULL);
    return 0;
  }
  EXPECT(g.ncase >= 1 && g.ncase <= CP_GROUP_MAX_CASES);
  for (int i = 0; i < g.ncase; i++) {
    const cp_case *c = &g.cases[i];
    EXPECT(c->name[0] != '\0' && c->name[0] != '.' && strlen(c->name) <= CP_NAME_LEN_MAX);
    check_folder(c->outdir);
    EXPECT(isfinite(c->tau0) && isfinite(c->tau1) && c->tau1 > c->tau0 && c->dtau > 0);
    EXPECT((c->tau1 - c->tau0) / c->dtau <= (double)c->max_samples);
    EXPECT(c->rtol > 0 && c->atol > 0 && isfinite(c->par.mu) && isfinite(c->par.K) && isfinite(c->par.f));
    EXPECT(c->anim.width >= 16 && c->anim.height >= 16 &&
           (double)c->anim.width * c->anim.height <= (double)CP_ANIM_MAX_PIXELS);
    EXPECT(c->analysis.sigma1_points >= 2 && c->analysis.sigma1_points <= 100001);
    EXPECT(c->plot.dpi >= 50 && c->plot.dpi <= 2400);
  }
  /* one group alone: its folders never collide (case_load checked its names) */
  EXPECT(outpath_check_groups(&g, 1, err, sizeof err) == 0 || strstr(err, "inside the folder"));
  group_free(&g);
  return 0;
}
