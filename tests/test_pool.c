/* test_pool.c: the task graph of pool.h and the core budget of cores.h.
 *  - every task runs once, after the task it waits for has finished;
 *  - exclusive tasks never overlap, and on one worker the order is the
 *    stated rule: a ready exclusive task first, the cheapest feeder of the
 *    lane while the lane is idle, else the longest chain (prio), ties by index;
 *  - a worker holds a core while it runs: a task's cores_take finds none
 *    free while both workers of a 2-core budget run, and all of them when
 *    it runs alone; the budget is whole again afterwards. */
#include <pthread.h>
#include <stdatomic.h>
#include <time.h>

#include "check.h"
#include "cores.h"
#include "pool.h"

typedef struct {
  int id;
  atomic_int *clock;      /* shared event counter */
  int start, end;         /* its clock at start and end */
  int runs;
  atomic_int *excl_live;  /* exclusive tasks running now */
  int exclusive;
  int max_excl;           /* the most exclusive tasks seen running at once */
  int extra;              /* cores_take(8) inside the task */
} job;

static void nap(void) {
  struct timespec ts = {0, 2000000}; /* 2 ms: long enough for the other worker to be inside its task */
  nanosleep(&ts, NULL);
}

static void run_job(void *arg) {
  job *j = arg;
  j->start = atomic_fetch_add(j->clock, 1);
  j->runs++;
  if (j->exclusive) {
    int live = atomic_fetch_add(j->excl_live, 1) + 1;
    if (live > j->max_excl) j->max_excl = live;
  }
  nap();
  if (j->exclusive) atomic_fetch_sub(j->excl_live, 1);
  j->end = atomic_fetch_add(j->clock, 1);
}

static pthread_barrier_t both; /* the two greedy tasks inside their tasks at once */

/* a task that asks for every free core and gives them back; with `both`
 * (id 0 and 1 of a pair) it asks only while the other is inside its task too */
static void greedy(void *arg) {
  job *j = arg;
  j->runs++;
  if (j->id < 2) pthread_barrier_wait(&both);
  j->extra = cores_take(8);
  if (j->id < 2) pthread_barrier_wait(&both);
  cores_give(j->extra);
}

int main(void) {
  atomic_int clock = 0, live = 0;
  enum { N = 40 };
  job jb[N];
  pool_task t[N];

  /* a graph like a run's: 12 chains case -> frames (exclusive) -> group, plus loose tasks */
  for (int i = 0; i < N; i++) {
    jb[i] = (job){i, &clock, -1, -1, 0, &live, 0, 0, 0};
    t[i] = (pool_task){run_job, &jb[i], 1.0 + (i % 7), 0, -1, 0, 0, 0};
  }
  for (int c = 0; c < 12; c++) {
    int a = c, f = 12 + c, g = 24 + c / 3; /* groups of 3 cases */
    t[a].then = f;
    t[f].then = g;
    t[f].exclusive = jb[f].exclusive = 1;
  }
  pool_run(t, N, 2);
  int maxx = 0;
  for (int i = 0; i < N; i++) {
    CHECK_MSG(jb[i].runs == 1, "task %d ran %d times", i, jb[i].runs);
    if (t[i].then >= 0) CHECK_MSG(jb[i].end < jb[t[i].then].start, "task %d ended after its successor %d started", i, t[i].then);
    if (jb[i].max_excl > maxx) maxx = jb[i].max_excl;
    CHECK(t[i].state == 2);
  }
  CHECK_MSG(maxx == 1, "%d exclusive tasks ran at once", maxx);

  /* one worker: the order is the rule's, exactly */
  {
    atomic_int ck = 0;
    job o[5];
    pool_task u[5];
    /* 0: long loose (prio 10); 1: feeder of 2 (cost 3, prio 3 + 1); 2: exclusive; 3: feeder of 4 (cost 2); 4: exclusive */
    double cost[5] = {10, 3, 1, 2, 1};
    int then[5] = {-1, 2, -1, 4, -1};
    for (int i = 0; i < 5; i++) {
      o[i] = (job){i, &ck, -1, -1, 0, &live, i == 2 || i == 4, 0, 0};
      u[i] = (pool_task){run_job, &o[i], cost[i], i == 2 || i == 4, then[i], 0, 0, 0};
    }
    pool_run(u, 5, 1);
    /* the lane idle: the cheapest feeder (3), then its exclusive task (4), lane idle again: feeder 1, its 2, then 0 */
    int want[5] = {3, 4, 1, 2, 0};
    for (int k = 0; k < 5; k++) CHECK_MSG(o[want[k]].start == 2 * k, "step %d: task %d started at %d", k, want[k], o[want[k]].start);
    CHECK_NEAR(u[1].prio, 4.0, 0);
    CHECK_NEAR(u[0].prio, 10.0, 0);
  }

  /* the core budget: two workers on 2 cores leave nothing free; one task alone gets the rest */
  cores_init(2);
  {
    job g[3];
    pool_task u[3];
    for (int i = 0; i < 3; i++) {
      g[i] = (job){i, &clock, -1, -1, 0, &live, 0, 0, -1};
      u[i] = (pool_task){greedy, &g[i], 1, 0, -1, 0, 0, 0};
    }
    pthread_barrier_init(&both, NULL, 2);
    pool_run(u, 2, 2);
    pthread_barrier_destroy(&both);
    CHECK_MSG(g[0].extra == 0 && g[1].extra == 0, "both workers busy, yet %d + %d cores taken", g[0].extra, g[1].extra);
    pool_run(u + 2, 1, 2); /* id 2: no partner */
    CHECK_MSG(g[2].extra == 1, "alone on 2 cores: %d extra core(s), want 1", g[2].extra);
  }
  cores_init(4);
  CHECK(cores_total() == 4);
  CHECK(cores_take(8) == 3); /* the caller holds one */
  CHECK(cores_take(1) == 0);
  cores_give(3);
  CHECK(cores_take(2) == 2);
  cores_give(2);
  CHECK_DONE();
}
