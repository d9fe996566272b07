/* trace.c: spans and CPU samples in memory while the run goes, one JSON
 * file at the end (trace.h).  Events are appended under one lock with the
 * time taken inside it, so the list is in time order and each thread's
 * B/E events are in its program order: balanced and nested by construction. */
#define _GNU_SOURCE /* syscall(SYS_gettid): the kernel thread id Perfetto shows per row */
#include "trace.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include "buf.h"
#include "fs.h"
#include "log.h"

typedef struct {
  char ph;          /* 'B', 'E', 'C' (a CPU sample), 'M' (a thread's name) */
  int tid;
  double ts;        /* seconds since trace_start */
  const char *name; /* stage name (caller's literal) */
  char *what;       /* case or group (B), thread name (M); owned */
  double a, b;      /* E: thread CPU s of the span; C: cores busy in this process, on the machine */
} trace_ev;

static struct {
  atomic_int on;
  pthread_mutex_t mu;
  pthread_cond_t stop_cv;
  int stop;
  pthread_t sampler;
  int have_sampler;
  cp_str path;
  int ncores;
  double t0, cpu0, mach0;   /* at trace_start: wall, process CPU, machine busy seconds */
  trace_ev *ev;
  size_t nev, cap;
  int nomem;                /* an event was lost: the file says so */
} T = {.mu = PTHREAD_MUTEX_INITIALIZER, .stop_cv = PTHREAD_COND_INITIALIZER};

static double clock_s(clockid_t id) {
  struct timespec ts;
  if (clock_gettime(id, &ts) != 0) return 0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int my_tid(void) { return (int)syscall(SYS_gettid); }

/* Busy seconds of every core of the machine so far (/proc/stat), or -1. */
static double machine_busy_s(void) {
  FILE *fp = fopen("/proc/stat", "r");
  if (!fp) return -1;
  unsigned long long v[8] = {0};
  int n = fscanf(fp, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                 &v[7]);
  fclose(fp);
  if (n < 4) return -1;
  /* user nice system idle iowait irq softirq steal: all but idle and iowait are busy */
  unsigned long long busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
  long hz = sysconf(_SC_CLK_TCK);
  return (double)busy / (double)(hz > 0 ? hz : 100);
}

/* Append one event under T.mu; ts is taken here so the list stays in time order. */
static void push_locked(char ph, int tid, const char *name, char *what, double a, double b) {
  if (buf_grow((void **)&T.ev, &T.cap, T.nev + 1, sizeof *T.ev) != 0) {
    T.nomem = 1;
    free(what);
    return;
  }
  T.ev[T.nev++] = (trace_ev){ph, tid, cp_now() - T.t0, name, what, a, b};
}

/* The sampler: every 50 ms the cores this process and the machine kept busy. */
static void *sampler_main(void *arg) {
  (void)arg;
  double t = cp_now(), cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID), mach = machine_busy_s();
  pthread_mutex_lock(&T.mu);
  while (!T.stop) {
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_nsec += 50000000L;
    if (until.tv_nsec >= 1000000000L) until.tv_sec++, until.tv_nsec -= 1000000000L;
    pthread_cond_timedwait(&T.stop_cv, &T.mu, &until);
    double t1 = cp_now(), cpu1 = clock_s(CLOCK_PROCESS_CPUTIME_ID), mach1 = machine_busy_s();
    if (t1 - t > 1e-3)
      push_locked('C', 0, "cores busy", NULL, (cpu1 - cpu) / (t1 - t),
                  mach >= 0 && mach1 >= 0 ? (mach1 - mach) / (t1 - t) : -1);
    t = t1, cpu = cpu1, mach = mach1;
  }
  pthread_mutex_unlock(&T.mu);
  return NULL;
}

int trace_start(const char *path, int ncores, char *err, size_t errsz) {
  if (!path || !path[0] || atomic_load(&T.on)) return 0;
  /* the file's folder must take it: found now, not after a long run */
  cp_ofile probe;
  if (ofile_open(&probe, path, err, errsz) != 0) return -1;
  ofile_abort(&probe);
  str_clear(&T.path);
  if (str_add(&T.path, path) != 0) {
    cp_errf(err, errsz, "trace: out of memory");
    return -1;
  }
  T.ncores = ncores > 0 ? ncores : 1;
  T.t0 = cp_now();
  T.cpu0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  T.mach0 = machine_busy_s();
  T.stop = 0;
  T.nomem = 0;
  atomic_store(&T.on, 1);
  trace_thread_name("main");
  /* without the sampler the spans still come; only the counter track is missing */
  T.have_sampler = pthread_create(&T.sampler, NULL, sampler_main, NULL) == 0;
  return 0;
}

int trace_on(void) { return atomic_load_explicit(&T.on, memory_order_relaxed); }

void trace_thread_name(const char *name) {
  if (!trace_on()) return;
  char *copy = str_newf("%s", name);
  pthread_mutex_lock(&T.mu);
  if (copy) push_locked('M', my_tid(), NULL, copy, 0, 0);
  else T.nomem = 1;
  pthread_mutex_unlock(&T.mu);
}

void trace_begin(trace_span *s, const char *name, const char *what) {
  s->name = name;
  s->what = what;
  s->t0 = -1;
  if (!trace_on()) return;
  s->cpu0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
  char *copy = what ? str_newf("%s", what) : NULL;
  pthread_mutex_lock(&T.mu);
  if (what && !copy) T.nomem = 1;
  push_locked('B', my_tid(), name, copy, 0, 0);
  s->t0 = T.nev ? T.ev[T.nev - 1].ts : 0;
  pthread_mutex_unlock(&T.mu);
}

void trace_end(trace_span *s) {
  if (s->t0 < 0 || !trace_on()) return;
  double cpu = clock_s(CLOCK_THREAD_CPUTIME_ID) - s->cpu0;
  pthread_mutex_lock(&T.mu);
  push_locked('E', my_tid(), s->name, NULL, cpu, 0);
  pthread_mutex_unlock(&T.mu);
  s->t0 = -1;
}

/* A JSON string (the names are file-name safe; quotes and controls escaped anyway). */
static void json_str(FILE *fp, const char *s) {
  fputc('"', fp);
  for (; s && *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') fprintf(fp, "\\%c", ch);
    else if (ch < 0x20) fprintf(fp, "\\u%04x", ch);
    else fputc(ch, fp);
  }
  fputc('"', fp);
}

static void write_events(FILE *fp, const trace_stats *st) {
  int pid = (int)getpid();
  fprintf(fp, "{\"displayTimeUnit\":\"ms\",\n\"otherData\":{\"wall_s\":%.6f,\"cpu_s\":%.6f,\"cores\":%d,"
              "\"busy\":%.4f,\"machine_busy\":%.4f,\"events_lost\":%d},\n\"traceEvents\":[\n",
          st->wall_s, st->cpu_s, st->ncores, st->busy, st->machine, T.nomem);
  fprintf(fp, "{\"ph\":\"M\",\"pid\":%d,\"tid\":%d,\"name\":\"process_name\",\"args\":{\"name\":\"cartpend\"}}", pid,
          pid);
  for (size_t i = 0; i < T.nev; i++) {
    const trace_ev *e = &T.ev[i];
    double us = e->ts * 1e6;
    fputs(",\n", fp);
    switch (e->ph) {
    case 'M':
      fprintf(fp, "{\"ph\":\"M\",\"pid\":%d,\"tid\":%d,\"name\":\"thread_name\",\"args\":{\"name\":", pid, e->tid);
      json_str(fp, e->what);
      fputs("}}", fp);
      break;
    case 'B':
      fprintf(fp, "{\"ph\":\"B\",\"pid\":%d,\"tid\":%d,\"ts\":%.1f,\"name\":", pid, e->tid, us);
      json_str(fp, e->name);
      fputs(",\"args\":{\"case\":", fp);
      json_str(fp, e->what ? e->what : "");
      fputs("}}", fp);
      break;
    case 'E':
      fprintf(fp, "{\"ph\":\"E\",\"pid\":%d,\"tid\":%d,\"ts\":%.1f,\"name\":", pid, e->tid, us);
      json_str(fp, e->name);
      fprintf(fp, ",\"args\":{\"cpu_ms\":%.3f}}", e->a * 1e3);
      break;
    default: /* 'C' */
      fprintf(fp, "{\"ph\":\"C\",\"pid\":%d,\"ts\":%.1f,\"name\":\"cores busy\",\"args\":{\"cartpend\":%.3f", pid, us,
              e->a);
      if (e->b >= 0) fprintf(fp, ",\"machine\":%.3f", e->b);
      fputs("}}", fp);
    }
  }
  fputs("\n]}\n", fp);
}

int trace_finish(trace_stats *out, char *err, size_t errsz) {
  if (!atomic_load(&T.on)) return 0;
  if (T.have_sampler) {
    pthread_mutex_lock(&T.mu);
    T.stop = 1;
    pthread_cond_broadcast(&T.stop_cv);
    pthread_mutex_unlock(&T.mu);
    pthread_join(T.sampler, NULL);
    T.have_sampler = 0;
  }
  atomic_store(&T.on, 0);
  trace_stats st;
  st.wall_s = cp_now() - T.t0;
  st.cpu_s = clock_s(CLOCK_PROCESS_CPUTIME_ID) - T.cpu0;
  st.ncores = T.ncores;
  st.busy = st.wall_s > 0 ? st.cpu_s / (st.wall_s * T.ncores) : 0;
  double m1 = machine_busy_s();
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  st.machine = T.mach0 >= 0 && m1 >= 0 && st.wall_s > 0 ? (m1 - T.mach0) / (st.wall_s * (double)(ncpu > 0 ? ncpu : 1)) : -1;
  if (out) *out = st;
  int rc = 0;
  cp_ofile o;
  if (ofile_open(&o, T.path.s, err, errsz) != 0) rc = -1;
  else {
    write_events(o.fp, &st);
    rc = ofile_commit(&o, err, errsz);
  }
  if (rc == 0)
    log_info("trace", "%s: %.2f s wall, %.2f CPU-s, busy %.2f of %d core(s) (machine %.2f)", T.path.s, st.wall_s,
             st.cpu_s, st.busy, st.ncores, st.machine);
  for (size_t i = 0; i < T.nev; i++) free(T.ev[i].what);
  free(T.ev);
  T.ev = NULL;
  T.nev = T.cap = 0;
  str_free(&T.path);
  return rc;
}
