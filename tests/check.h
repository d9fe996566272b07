/* check.h: minimal test assertions.  Each failed check prints file:line and
 * the values, and the program exits non-zero at the end (CHECK_DONE). */
#ifndef CP_CHECK_H
#define CP_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures_ = 0;
static int check_count_ = 0;

#define CHECK(cond)                                                        \
  do {                                                                     \
    check_count_++;                                                        \
    if (!(cond)) {                                                         \
      check_failures_++;                                                   \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                      \
  } while (0)

#define CHECK_MSG(cond, ...)                                               \
  do {                                                                     \
    check_count_++;                                                        \
    if (!(cond)) {                                                         \
      check_failures_++;                                                   \
      fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                        \
      fputc('\n', stderr);                                                 \
    }                                                                      \
  } while (0)

/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol)                                              \
  do {                                                                     \
    double ca_ = (a), cb_ = (b), ct_ = (tol);                              \
    check_count_++;                                                        \
    if (!(fabs(ca_ - cb_) <= ct_)) {                                       \
      check_failures_++;                                                   \
      fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", \
              __FILE__, __LINE__, #a, ca_, #b, cb_, fabs(ca_ - cb_), ct_); \
    }                                                                      \
  } while (0)

#define CHECK_STR_CONTAINS(hay, needle)                                    \
  do {                                                                     \
    const char *ch_ = (hay), *cn_ = (needle);                              \
    check_count_++;                                                        \
    if (!ch_ || !strstr(ch_, cn_)) {                                       \
      check_failures_++;                                                   \
      fprintf(stderr, "%s:%d: expected \"%s\" in \"%s\"\n", __FILE__, __LINE__, cn_, ch_ ? ch_ : "(null)"); \
    }                                                                      \
  } while (0)

#define CHECK_DONE()                                                       \
  do {                                                                     \
    printf("%d checks, %d failed\n", check_count_, check_failures_);       \
    return check_failures_ ? 1 : 0;                                        \
  } while (0)

#endif
