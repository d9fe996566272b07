/* test_report_atomic.c: a report writer killed (SIGKILL) at any point leaves
 * OUT byte-identical to the previous report, or (after the swap) to the
 * complete new one; leftovers of the dead writer are cleaned by the next run. */
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "log.h"
#include "report.h"
#include "test_report_fixture.h"

/* ---- a manifest: "relative-path sha256" per file, sorted ---- */

#define MAXF 4096
static char *mf_lines[MAXF];
static int mf_n;
static size_t mf_root_len;
static int mf_bad;

static int mf_visit(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
  (void)st;
  (void)ftw;
  if (flag != FTW_F) return 0;
  char *data;
  size_t n;
  char err[256], hex[65];
  if (fs_read_all(path, &data, &n, err, sizeof err) != 0 || mf_n == MAXF) {
    mf_bad = 1;
    return 0;
  }
  fs_sha256_hex(data, n, hex);
  free(data);
  size_t len = strlen(path + mf_root_len) + 70;
  mf_lines[mf_n] = malloc(len);
  if (!mf_lines[mf_n]) {
    mf_bad = 1;
    return 0;
  }
  snprintf(mf_lines[mf_n++], len, "%s %s\n", path + mf_root_len, hex);
  return 0;
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Manifest of a folder (caller frees); "" if it does not exist. */
static char *manifest(const char *dir) {
  mf_n = 0;
  mf_bad = 0;
  mf_root_len = strlen(dir);
  if (fs_exists(dir)) nftw(dir, mf_visit, 16, FTW_PHYS);
  qsort(mf_lines, (size_t)mf_n, sizeof mf_lines[0], cmp_str);
  size_t total = 1;
  for (int i = 0; i < mf_n; i++) total += strlen(mf_lines[i]);
  char *s = malloc(total);
  if (!s) return NULL;
  s[0] = '\0';
  for (int i = 0; i < mf_n; i++) {
    strcat(s, mf_lines[i]);
    free(mf_lines[i]);
  }
  if (mf_bad) {
    free(s);
    return NULL;
  }
  return s;
}

/* Child: write variant's report, killing itself at step stop (-1: run to the end). */
static void child_write(const char *out, const char *assets, int variant, int stop) {
  char err[1024];
  cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
  if (!r) _exit(3);
  if (stop == 0) raise(SIGKILL);
  if (fixture_pages(r, assets, variant, err, sizeof err) != 0) _exit(4);
  if (stop == 1) raise(SIGKILL);
  if (fixture_index(r, variant, err, sizeof err) != 0) _exit(5);
  if (stop == 2) raise(SIGKILL);
  if (report_commit(r, err, sizeof err) != 0) _exit(6);
  report_destroy(r);
  _exit(0);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void) {
  cp_log_level = 0;
  char err[1024], root[512], assets[600], out[600], ref[600];
  snprintf(root, sizeof root, "%s/test_report_atomic.%ld", CP_BINARY_DIR, (long)getpid());
  snprintf(assets, sizeof assets, "%s/assets", root);
  snprintf(out, sizeof out, "%s/out", root);
  snprintf(ref, sizeof ref, "%s/ref2", root);
  fs_remove_tree(root);
  CHECK_MSG(fixture_assets(assets, 40, 320, 180, err, sizeof err) == 0, "%s", err);

  /* the two complete reports every outcome must match */
  CHECK_MSG(fixture_report(ref, assets, 1, err, sizeof err) == 0, "%s", err);
  char *v2 = manifest(ref);
  double t0 = now_s();
  CHECK_MSG(fixture_report(out, assets, 0, err, sizeof err) == 0, "%s", err);
  double t_write = now_s() - t0;
  char *v1 = manifest(out);
  CHECK(v1 && v2 && strlen(v1) > 0 && strcmp(v1, v2) != 0);
  if (!v1 || !v2) CHECK_DONE();

  /* deterministic kills: after begin, after the pages, after the index */
  for (int stop = 0; stop < 3; stop++) {
    pid_t pid = fork();
    if (pid == 0) child_write(out, assets, 1, stop);
    int st = 0;
    CHECK(waitpid(pid, &st, 0) == pid);
    CHECK_MSG(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL, "stop %d: child status %d", stop, st);
    char *now = manifest(out);
    CHECK_MSG(now && strcmp(now, v1) == 0, "stop %d: OUT changed by a killed writer", stop);
    free(now);
    /* the dead writer's folder is still there, and the next run removes it */
    char left[700];
    snprintf(left, sizeof left, "%s.tmp.%ld", out, (long)pid);
    CHECK(fs_exists(left));
    cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK_MSG(r != NULL, "%s", err);
    CHECK(!fs_exists(left));
    report_destroy(r);
  }

  /* a writer killed right after creating its staging folder's marker, before
   * writing a byte into it, leaves an empty marker: still recognised as ours
   * and removed (the marker is created in one step, never renamed into place,
   * so no kill leaves a folder holding only the marker's temporary) */
  {
    pid_t dead = fork();
    if (dead == 0) _exit(0);
    CHECK(dead > 0 && waitpid(dead, NULL, 0) == dead);
    char left[700], mk[760];
    snprintf(left, sizeof left, "%s.tmp.%ld", out, (long)dead);
    snprintf(mk, sizeof mk, "%s/.cartpend-report", left);
    CHECK(mkdir(left, 0777) == 0);
    FILE *fp = fopen(mk, "wb");
    CHECK(fp && fclose(fp) == 0);
    cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK_MSG(r != NULL, "%s", err);
    CHECK_MSG(!fs_exists(left), "an empty marker was not taken as ours: %s left", left);
    report_destroy(r);
    char *now = manifest(out);
    CHECK(now && strcmp(now, v1) == 0);
    free(now);
  }

  /* how long a whole child run takes (fork included), then back to v1 */
  t0 = now_s();
  pid_t pid0 = fork();
  if (pid0 == 0) child_write(out, assets, 1, -1);
  int st0 = 0;
  CHECK(waitpid(pid0, &st0, 0) == pid0 && WIFEXITED(st0) && WEXITSTATUS(st0) == 0);
  double t_child = now_s() - t0;
  char *m2 = manifest(out);
  CHECK(m2 && strcmp(m2, v2) == 0);
  free(m2);
  CHECK_MSG(fixture_report(out, assets, 0, err, sizeof err) == 0, "%s", err);

  /* kills at random moments, the swap included: OUT is always one complete report */
  srand(12345u);
  int nold = 0, nnew = 0, nbad = 0;
  char *cur = v1;
  for (int it = 0; it < 24; it++) {
    int variant = (cur == v1) ? 1 : 0;
    pid_t pid = fork();
    if (pid == 0) child_write(out, assets, variant, -1);
    double delay = t_child * 1.2 * (double)rand() / RAND_MAX;
    struct timespec ts = {(time_t)delay, (long)((delay - (double)(time_t)delay) * 1e9)};
    nanosleep(&ts, NULL);
    kill(pid, SIGKILL);
    int st = 0;
    CHECK(waitpid(pid, &st, 0) == pid);
    CHECK_MSG(WIFSIGNALED(st) || (WIFEXITED(st) && WEXITSTATUS(st) == 0), "child status %d", st);
    char *now = manifest(out);
    const char *want_new = variant ? v2 : v1;
    if (now && strcmp(now, cur) == 0) {
      nold++;
    } else if (now && strcmp(now, want_new) == 0) {
      nnew++;
      cur = variant ? v2 : v1;
    } else {
      nbad++;
    }
    free(now);
  }
  CHECK_MSG(nbad == 0, "%d of 24 killed runs left an incomplete report", nbad);
  printf("random kills: %d left the old report, %d the new (write %.1f ms, child %.1f ms)\n", nold, nnew,
         t_write * 1e3, t_child * 1e3);

  /* a run to the end replaces the report and leaves nothing beside it */
  CHECK_MSG(fixture_report(out, assets, 1, err, sizeof err) == 0, "%s", err);
  char *fin = manifest(out);
  CHECK(fin && strcmp(fin, v2) == 0);
  free(fin);
  char cmd[800];
  snprintf(cmd, sizeof cmd, "ls '%s' | grep -q -e '^out\\.tmp\\.' -e '^out\\.old\\.'", root);
  CHECK(system(cmd) != 0);

  free(v1);
  free(v2);
  if (check_failures_ == 0) fs_remove_tree(root);
  fixture_cleanup();
  CHECK_DONE();
}
