/* log.h: stage-tagged messages on stderr ("sim: fig2-omega1=2.5: ..."). */
#ifndef CP_LOG_H
#define CP_LOG_H

/* Verbosity: 0 quiet (errors only), 1 normal, 2 verbose. */
extern int cp_log_level;

void log_info(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_warn(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_error(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_debug(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Monotonic wall clock in seconds. */
double cp_now(void);

#endif
