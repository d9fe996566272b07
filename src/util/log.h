/* log.h: stage-tagged messages on stderr ("sim: fig2-omega1=2.5: ..."). */
#ifndef CP_LOG_H
#define CP_LOG_H

#include <stddef.h>

/* Verbosity: 0 quiet (errors only), 1 normal, 2 verbose. */
extern int cp_log_level;

void log_info(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_warn(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_error(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void log_debug(const char *stage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Format a message into a caller's error buffer (err may be NULL or errsz 0). */
void cp_errf(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Monotonic wall clock in seconds. */
double cp_now(void);

#endif
