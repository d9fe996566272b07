/* test_plot_threads.c: figures drawn from several threads at once (the
 * pipeline draws the figures of different cases in parallel) come out
 * byte-identical to the same figure drawn alone, without crashes or Pango
 * font errors (each thread gets its own font map); a PNG drawn with the
 * helper threads is byte-identical to one drawn with them stopped. */
#include <pthread.h>
#include <stdlib.h>

#include "check.h"
#include "figures.h"
#include "fs.h"

#define NT 4
#define REPS 4
#define N 2000

static double tau[N], xi[N], th[N];
static char dir[256];

static int draw(const char *base, char *err, size_t errsz) {
  fig_opts o;
  fig_opts_default(&o);
  o.formats = PL_PNG;
  o.dpi = 100;
  fig_th_case c = {"case <i>a</i>", N, tau, xi, th};
  return fig_time_history(&c, 1, 100, 200, &o, base, err, errsz);
}

static void *worker(void *arg) {
  long id = (long)arg;
  for (int r = 0; r < REPS; r++) {
    char base[512], err[512];
    snprintf(base, sizeof base, "%s/t%ld_%d", dir, id, r);
    if (draw(base, err, sizeof err) != 0) {
      fprintf(stderr, "thread %ld: %s\n", id, err);
      return (void *)1;
    }
  }
  pl_shutdown();
  return NULL;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/cp_plot_threads.XXXXXX");
  if (!mkdtemp(dir)) return 1;
  for (int i = 0; i < N; i++) {
    tau[i] = 0.1 * i;
    xi[i] = 0.05 * sin(tau[i]) * exp(-0.01 * tau[i]);
    th[i] = 0.3 * cos(0.84 * tau[i]);
  }
  char base[512], err[512];
  snprintf(base, sizeof base, "%s/alone", dir);
  CHECK_MSG(draw(base, err, sizeof err) == 0, "%s", err);
  pthread_t t[NT];
  for (long i = 0; i < NT; i++) CHECK(pthread_create(&t[i], NULL, worker, (void *)i) == 0);
  for (int i = 0; i < NT; i++) {
    void *rv = NULL;
    pthread_join(t[i], &rv);
    CHECK(rv == NULL);
  }
  char *ref = NULL, *got = NULL;
  size_t nref = 0, ngot = 0;
  char path[600];
  snprintf(path, sizeof path, "%s/alone.png", dir);
  CHECK(fs_read_all(path, &ref, &nref, err, sizeof err) == 0);
  for (int i = 0; i < NT; i++)
    for (int r = 0; r < REPS; r++) {
      snprintf(path, sizeof path, "%s/t%d_%d.png", dir, i, r);
      CHECK_MSG(fs_read_all(path, &got, &ngot, err, sizeof err) == 0, "%s", err);
      CHECK_MSG(got && ngot == nref && memcmp(got, ref, nref) == 0, "%s differs from the figure drawn alone", path);
      free(got);
      got = NULL;
    }
  /* with the helper threads stopped every format is drawn on the caller,
   * not side by side as "alone" was (where there is a second core): same bytes */
  pl_shutdown();
  snprintf(base, sizeof base, "%s/whole", dir);
  CHECK_MSG(draw(base, err, sizeof err) == 0, "%s", err);
  snprintf(path, sizeof path, "%s/whole.png", dir);
  CHECK_MSG(fs_read_all(path, &got, &ngot, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(got && ngot == nref && memcmp(got, ref, nref) == 0, "%s differs from the figure drawn with the helper threads", path);
  free(got);
  free(ref);
  pl_shutdown();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) return 1;
  CHECK_DONE();
}
