/* pool.h: tasks that wait for each other -> worker threads, the task with
 * the most expected work still behind it first.
 *
 * Each task may unblock one later task (`then`): a case's frames wait for its
 * analysis, a group's page waits for every task of its cases.  A ready task
 * is picked by its expected seconds from its start to the end of its chain
 * (its own cost plus its successors'), so the long chains start first and no
 * core sits idle at the end while one long case runs alone (list scheduling,
 * highest level first).  Tasks marked exclusive never run two at a time (one
 * animation renders at a time: GL contexts and llvmpipe's threads) and other
 * work takes the worker meanwhile; that lane is kept busy first (a ready
 * exclusive task, else the cheapest task that readies one, goes before the
 * rest).  A worker holds one core of cores.h while
 * it runs a task and none while it waits for one, so a task's own helper
 * threads can take the cores left free.  With the trace on (trace.h) every
 * worker has its own row. */
#ifndef CP_POOL_H
#define CP_POOL_H

typedef struct {
  void (*run)(void *arg);  /* the work; reports its own failures */
  void *arg;
  double cost;             /* expected seconds (only their ratios matter) */
  int exclusive;           /* 1: never while another exclusive task runs */
  int then;                /* index of the task waiting for this one, or -1 */
  /* set by pool_run */
  int waits;               /* unfinished tasks before it */
  int state;               /* 0 not started, 1 running, 2 done */
  double prio;             /* cost + the successors' costs */
} pool_task;

/* Run every task of t[0..n-1] on up to nthreads worker threads (the
 * calling thread gives its core to them and waits); `then` links must form
 * chains without cycles.  Without threads the calling thread runs them all. */
void pool_run(pool_task *t, int n, int nthreads);

#endif
