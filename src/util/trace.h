/* trace.h: the run's stages -> a timeline (CARTPEND_TRACE=FILE), Chrome
 * trace-event JSON that Perfetto (ui.perfetto.dev) and chrome://tracing open.
 *
 * One row per thread (its kernel thread id and name), one span per stage of
 * a case or group ("analysis" of "fig10-..."), with the thread's CPU time in
 * the span's args; a counter track "cores busy" samples the process's CPU
 * use (cores in use, 0..N) and the whole machine's beside it, so idle cores
 * show as gaps.  Off (the default), every call is one load and a branch.
 *
 *   trace_start(getenv("CARTPEND_TRACE"), err, sizeof err);
 *   trace_span s; trace_begin(&s, "analysis", c->name); ...; trace_end(&s);
 *   trace_finish(err, sizeof err);  (writes FILE atomically, logs the busy fraction)
 *
 * Thread-safe: spans from any thread. */
#ifndef CP_TRACE_H
#define CP_TRACE_H

#include <stddef.h>

/* A span being timed (on the caller's stack). */
typedef struct {
  const char *name;  /* stage name (a string literal or one that outlives the span) */
  const char *what;  /* case or group name; copied at trace_end */
  double t0, cpu0;   /* wall and thread CPU seconds at trace_begin; t0 < 0: tracing off */
} trace_span;

/* Start recording into `path` (NULL or "": tracing stays off, success);
 * `ncores` is what the run may use (the busy fraction's denominator).
 * 0, or -1 + err when path's folder cannot take the file. */
int trace_start(const char *path, int ncores, char *err, size_t errsz);

/* 1 while a trace is being recorded. */
int trace_on(void);

/* Name the calling thread's row ("worker 1"). */
void trace_thread_name(const char *name);

/* Open and close a span on the calling thread.  Spans of one thread nest. */
void trace_begin(trace_span *s, const char *name, const char *what);
void trace_end(trace_span *s);

/* What the timeline says (trace_finish logs it too). */
typedef struct {
  double wall_s;      /* trace_start to trace_finish */
  double cpu_s;       /* process CPU (user + sys) in that time */
  double busy;        /* cpu_s / (wall_s * ncores): 1 = every core busy all the time */
  double machine;     /* the machine's busy fraction (all processes) in that time */
  int ncores;
} trace_stats;

/* Stop the sampler, write the file under a temporary name and rename it
 * into place, free everything.  *st (may be NULL) receives the summary.
 * No trace running: 0.  -1 + err when the file cannot be written. */
int trace_finish(trace_stats *st, char *err, size_t errsz);

#endif
