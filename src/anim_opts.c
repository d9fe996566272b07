/* anim_opts.c: the animation options' defaults, from the key table: the
 * case files' defaults with the time base of a stand-alone renderer (not
 * enabled, 30 frames per second over [0, 10] s), which has no simulated
 * window to fit.  In the case layer (cp_core), beside the table. */
#include <stddef.h>
#include <string.h>

#include "case_int.h"

void case_anim_defaults(cp_anim_opts *n) {
  const size_t base = offsetof(cp_case, anim);
  memset(n, 0, sizeof *n);
  for (size_t i = 0; i < CP_NKEYS; i++) {
    const cp_keydef *k = &CP_KEYS[i];
    if (!(k->flags & CP_KF_PARAM) && k->off >= base && k->off + k->size <= base + sizeof *n)
      key_default(k, (char *)n + (k->off - base), NULL);
  }
  n->enabled = 0;
  n->fps = 30.0;
  n->time_in_tau = 0;
  n->t_end = 10.0;
}
