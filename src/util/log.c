/* log.c: stage-tagged messages on stderr; one fprintf per line so lines
 * from worker threads do not interleave. */
#include "log.h"

#include <stdarg.h>
#include <stdio.h>
#include <time.h>

int cp_log_level = 1;

__attribute__((format(printf, 3, 0)))
static void emit(const char *stage, const char *kind, const char *fmt, va_list ap) {
  char msg[2048];
  vsnprintf(msg, sizeof msg, fmt, ap);
  fprintf(stderr, "%s: %s%s\n", stage, kind, msg);
}

void log_info(const char *stage, const char *fmt, ...) {
  if (cp_log_level < 1) return;
  va_list ap;
  va_start(ap, fmt);
  emit(stage, "", fmt, ap);
  va_end(ap);
}

void log_debug(const char *stage, const char *fmt, ...) {
  if (cp_log_level < 2) return;
  va_list ap;
  va_start(ap, fmt);
  emit(stage, "", fmt, ap);
  va_end(ap);
}

void log_warn(const char *stage, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  emit(stage, "warning: ", fmt, ap);
  va_end(ap);
}

void log_error(const char *stage, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  emit(stage, "error: ", fmt, ap);
  va_end(ap);
}

double cp_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cp_errf(char *err, size_t errsz, const char *fmt, ...) {
  if (!err || errsz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errsz, fmt, ap);
  va_end(ap);
}
