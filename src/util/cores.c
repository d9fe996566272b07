/* cores.c: the free-core count of cores.h under one mutex, with a condition
 * for cores_take_one. */
#include "cores.h"

#include <pthread.h>
#include <unistd.h>

static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t freed = PTHREAD_COND_INITIALIZER;
static int total = 0, nfree = 0; /* total 0: not set yet */

static int online(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (int)n : 1;
}

/* the default budget on first use (mu held) */
static void ensure_locked(void) {
  if (total > 0) return;
  total = online();
  nfree = total - 1;
}

void cores_init(int n) {
  pthread_mutex_lock(&mu);
  total = n > 0 ? n : online();
  nfree = total - 1;
  pthread_mutex_unlock(&mu);
}

int cores_total(void) {
  pthread_mutex_lock(&mu);
  ensure_locked();
  int n = total;
  pthread_mutex_unlock(&mu);
  return n;
}

int cores_take(int max) {
  if (max <= 0) return 0;
  pthread_mutex_lock(&mu);
  ensure_locked();
  int k = nfree < max ? (nfree > 0 ? nfree : 0) : max;
  nfree -= k;
  pthread_mutex_unlock(&mu);
  return k;
}

void cores_take_one(void) {
  pthread_mutex_lock(&mu);
  ensure_locked();
  while (nfree <= 0) pthread_cond_wait(&freed, &mu);
  nfree--;
  pthread_mutex_unlock(&mu);
}

void cores_give(int n) {
  if (n <= 0) return;
  pthread_mutex_lock(&mu);
  ensure_locked();
  nfree += n;
  pthread_cond_broadcast(&freed);
  pthread_mutex_unlock(&mu);
}
