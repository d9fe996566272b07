/* pool.c: pool.h's ready list under one mutex: a worker picks the ready
 * task of highest prio (ties: the lower index, so the order is the same
 * every run), runs it outside the lock, then unblocks its successor.  A
 * linear scan per pick: n^2 over a run, a few million steps for thousands
 * of cases, against seconds of work per task. */
#include "pool.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "cores.h"
#include "trace.h"

typedef struct {
  pool_task *t;
  int n, ndone;
  int exclusive_running;
  int nstarted;           /* worker rows of the trace */
  pthread_mutex_t mu;
  pthread_cond_t cv;
} pool;

/* The task to start now, or NULL (mu held).  The exclusive tasks form one
 * lane that must not stand idle while work for it is left (frames: the
 * longest serial chain of a run): a ready exclusive task goes first, and
 * while none is ready or running, nor a task that readies one, the cheapest
 * task that unblocks one feeds the lane; otherwise the highest prio. */
static pool_task *pick_locked(pool *s) {
  pool_task *best = NULL, *lane = NULL, *feed = NULL;
  int lane_busy = s->exclusive_running;
  for (int i = 0; i < s->n; i++) {
    pool_task *t = &s->t[i];
    if (t->state == 1 && t->then >= 0 && s->t[t->then].exclusive) lane_busy = 1; /* being fed */
    if (t->state != 0 || t->waits > 0) continue;
    if (t->exclusive) {
      lane_busy = 1;
      if (!s->exclusive_running && (!lane || t->prio > lane->prio)) lane = t;
      continue;
    }
    if (t->then >= 0 && s->t[t->then].exclusive && (!feed || t->cost < feed->cost)) feed = t;
    if (!best || t->prio > best->prio) best = t;
  }
  if (lane) return lane;
  if (feed && !lane_busy) return feed;
  return best;
}

static void *worker(void *arg) {
  pool *s = arg;
  pthread_mutex_lock(&s->mu);
  int me = ++s->nstarted;
  pthread_mutex_unlock(&s->mu);
  if (trace_on()) {
    char name[32];
    snprintf(name, sizeof name, "worker %d", me);
    trace_thread_name(name);
  }
  pthread_mutex_lock(&s->mu);
  for (;;) {
    pool_task *t = pick_locked(s);
    if (!t) {
      if (s->ndone == s->n) break;
      pthread_cond_wait(&s->cv, &s->mu);
      continue;
    }
    t->state = 1;
    if (t->exclusive) s->exclusive_running = 1;
    pthread_mutex_unlock(&s->mu);
    cores_take_one();
    t->run(t->arg);
    cores_give(1);
    pthread_mutex_lock(&s->mu);
    t->state = 2;
    s->ndone++;
    if (t->exclusive) s->exclusive_running = 0;
    if (t->then >= 0) s->t[t->then].waits--;
    pthread_cond_broadcast(&s->cv);
  }
  pthread_mutex_unlock(&s->mu);
  return NULL;
}

void pool_run(pool_task *t, int n, int nthreads) {
  if (n <= 0) return;
  for (int i = 0; i < n; i++) t[i].waits = 0, t[i].state = 0;
  for (int i = 0; i < n; i++)
    if (t[i].then >= 0 && t[i].then < n) t[t[i].then].waits++;
    else t[i].then = -1;
  /* prio: the cost down the chain (chains are short: case -> frames -> group) */
  for (int i = 0; i < n; i++) {
    double p = 0;
    int steps = 0;
    for (int k = i; k >= 0 && steps <= n; k = t[k].then, steps++) p += t[k].cost > 0 ? t[k].cost : 0;
    t[i].prio = p;
  }
  pool s = {t, n, 0, 0, 0, PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER};
  if (nthreads > n) nthreads = n;
  pthread_t *th = calloc((size_t)(nthreads > 0 ? nthreads : 1), sizeof *th);
  int started = 0;
  cores_give(1); /* the caller's core goes to the workers while it waits */
  for (int i = 0; th && i < nthreads; i++) {
    if (pthread_create(&th[i], NULL, worker, &s) != 0) break;
    started++;
  }
  if (started == 0) worker(&s); /* no threads to be had: this one does it all */
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  cores_take_one();
  free(th);
  pthread_mutex_destroy(&s.mu);
  pthread_cond_destroy(&s.cv);
}
