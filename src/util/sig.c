/* sig.c: a watcher thread turns SIGINT/SIGTERM/SIGHUP into a clean exit. */
#include "sig.h"

#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fs.h"
#include "log.h"

static pthread_mutex_t hold = PTHREAD_MUTEX_INITIALIZER;   /* the critical section */
static pthread_mutex_t doomed_lock = PTHREAD_MUTEX_INITIALIZER;
static char *doomed;                                        /* folder removed on a signal */
static sigset_t watched;

void sig_remove_on_exit(const char *dir) {
  pthread_mutex_lock(&doomed_lock);
  free(doomed);
  doomed = dir ? strdup(dir) : NULL;
  pthread_mutex_unlock(&doomed_lock);
}

void sig_hold(void) { pthread_mutex_lock(&hold); }
void sig_release(void) { pthread_mutex_unlock(&hold); }

static void *watch(void *arg) {
  (void)arg;
  int sig = 0;
  while (sigwait(&watched, &sig) != 0) {}
  const char *name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  pthread_mutex_lock(&hold); /* never released: the process ends here */
  pthread_mutex_lock(&doomed_lock);
  int n = fs_abandon_temporaries();
  int left = 0;
  if (doomed) {
    /* folders are made under the gate (held now), but a worker may still add
     * a file to a folder that exists (a hard link, a rename): retry for up to
     * half a second, by then every such operation in flight has ended */
    for (int pass = 0; pass < 50 && fs_exists(doomed); pass++) {
      fs_remove_tree(doomed);
      if (fs_exists(doomed)) nanosleep(&(struct timespec){0, 10000000L}, NULL);
    }
    left = fs_exists(doomed);
  }
  log_error("run", "interrupted by %s: %d open temporary file(s) removed%s%s%s; exit status %d", name, n,
            doomed ? (left ? ", could not remove " : ", removed ") : "", doomed ? doomed : "",
            doomed ? (left ? " (the next run does)" : " (the previous report is unchanged)") : "", 128 + sig);
  _exit(128 + sig);
}

int sig_install(char *err, size_t errsz) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  sigemptyset(&watched);
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
    /* one the parent ignores stays ignored (nohup, background jobs) */
    struct sigaction sa;
    if (sigaction(sigs[i], NULL, &sa) == 0 && sa.sa_handler == SIG_IGN) continue;
    sigaddset(&watched, sigs[i]);
  }
  signal(SIGXFSZ, SIG_IGN);
  int e = pthread_sigmask(SIG_BLOCK, &watched, NULL);
  pthread_t th;
  if (e == 0) e = pthread_create(&th, NULL, watch, NULL);
  if (e == 0) e = pthread_detach(th);
  if (e != 0) {
    cp_errf(err, errsz, "signal handling: %s", strerror(e));
    return -1;
  }
  return 0;
}
