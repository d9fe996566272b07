/* case_read.c: a case file's bytes -> checked text, in bounded time and
 * memory: a regular file under CP_CASE_MAX_BYTES, strict UTF-8, and a YAML
 * event stream of one document with bounded depth and node count -- all
 * before libyaml's document loader sees it. */
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

#include "case_int.h"
#include "log.h"

/* ---- reading: bounded, UTF-8, shape ------------------------------------ */

/* 1-based line and column (in characters, as libyaml counts) of byte off */
static void offset_pos(const char *text, size_t len, size_t off, unsigned long *line, unsigned long *col) {
  unsigned long l = 1, c = 1;
  if (off > len) off = len;
  for (size_t i = 0; i < off; i++) {
    unsigned char b = (unsigned char)text[i];
    if (b == '\n' || (b == '\r' && (i + 1 >= len || text[i + 1] != '\n'))) l++, c = 1;
    else if (b != '\r' && (b & 0xC0) != 0x80) c++;
  }
  *line = l;
  *col = c;
}

static int failpos(char *err, size_t errsz, const char *path, unsigned long line, unsigned long col, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
static int failpos(char *err, size_t errsz, const char *path, unsigned long line, unsigned long col, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cp_errf(err, errsz, "%s:%lu:%lu: %s", path, line, col, msg);
  return -1;
}

/* A regular file of at most CP_CASE_MAX_BYTES: FIFOs and devices are
 * refused before reading (open does not wait for a FIFO's writer). */
static int read_case_file(const char *path, char **text, size_t *len, char *err, size_t errsz) {
  *text = NULL;
  *len = 0;
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    cp_errf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    return failpos(err, errsz, path, 1, 1, "not a regular file (a case file cannot be a folder, FIFO or device)");
  }
  if (st.st_size > CP_CASE_MAX_BYTES) {
    close(fd);
    return failpos(err, errsz, path, 1, 1, "file of %lld bytes exceeds the limit of %ld bytes", (long long)st.st_size,
                   (long)CP_CASE_MAX_BYTES);
  }
  /* the size may change under us: read at most one byte past the cap */
  size_t cap = (size_t)CP_CASE_MAX_BYTES + 2;
  char *buf = malloc(cap);
  if (!buf) {
    close(fd);
    cp_errf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  size_t n = 0;
  while (n < cap - 1) {
    ssize_t r = read(fd, buf + n, cap - 1 - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      cp_errf(err, errsz, "%s: read: %s", path, strerror(errno));
      free(buf);
      close(fd);
      return -1;
    }
    if (r == 0) break;
    n += (size_t)r;
  }
  close(fd);
  if (n > (size_t)CP_CASE_MAX_BYTES) {
    free(buf);
    return failpos(err, errsz, path, 1, 1, "file exceeds the limit of %ld bytes", (long)CP_CASE_MAX_BYTES);
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return 0;
}

/* Strict UTF-8 (no overlongs, surrogates or code points past U+10FFFF)
 * and no control characters but tab and line breaks: the first offender
 * is reported where it is. */
static int check_text(const char *path, const char *text, size_t len, char *err, size_t errsz) {
  const unsigned char *s = (const unsigned char *)text;
  for (size_t i = 0; i < len;) {
    unsigned b = s[i];
    size_t n = b < 0x80 ? 1 : (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : (b & 0xF8) == 0xF0 ? 4 : 0;
    unsigned long cp = n == 1 ? b : n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    int ok = n > 0 && i + n <= len;
    for (size_t j = 1; ok && j < n; j++) {
      if ((s[i + j] & 0xC0) != 0x80) ok = 0;
      cp = (cp << 6) | (s[i + j] & 0x3F);
    }
    if (ok && ((n == 2 && cp < 0x80) || (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10FFFF ||
               (cp >= 0xD800 && cp <= 0xDFFF)))
      ok = 0;
    unsigned long line, col;
    if (!ok) {
      offset_pos(text, len, i, &line, &col);
      return failpos(err, errsz, path, line, col, "invalid UTF-8 (byte 0x%02X); case files are UTF-8", b);
    }
    if (cp == 0 || (cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r') || cp == 0x7F) {
      offset_pos(text, len, i, &line, &col);
      return failpos(err, errsz, path, line, col, "%s (U+%04lX) in the file", cp == 0 ? "NUL character" : "control character",
                     cp);
    }
    i += n;
  }
  return 0;
}

int case_yaml_error(const void *parser, const char *path, const char *text, size_t len, char *err, size_t errsz) {
  const yaml_parser_t *p = parser;
  unsigned long line = (unsigned long)p->problem_mark.line + 1, col = (unsigned long)p->problem_mark.column + 1;
  /* the reader's errors carry a byte offset, not a mark */
  if (p->error == YAML_READER_ERROR) offset_pos(text, len, p->problem_offset, &line, &col);
  if (p->error == YAML_MEMORY_ERROR) return failpos(err, errsz, path, line, col, "out of memory reading YAML");
  return failpos(err, errsz, path, line, col, "YAML syntax error: %s%s%s", p->problem ? p->problem : "unknown",
                 p->context ? " " : "", p->context ? p->context : "");
}

/* The event stream, before the document loader builds anything: one
 * document, nesting depth and node count under their caps, no NUL inside a
 * scalar (a quoted "\0" would silently cut a path short). */
static int check_shape(const char *path, const char *text, size_t len, char *err, size_t errsz) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) {
    cp_errf(err, errsz, "%s: yaml_parser_initialize failed", path);
    return -1;
  }
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  int rc = 0, depth = 0, docs = 0;
  long nodes = 0;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) {
      rc = case_yaml_error(&p, path, text, len, err, errsz);
      break;
    }
    unsigned long line = (unsigned long)ev.start_mark.line + 1, col = (unsigned long)ev.start_mark.column + 1;
    yaml_event_type_t t = ev.type;
    if (t == YAML_DOCUMENT_START_EVENT && ++docs > 1)
      rc = failpos(err, errsz, path, line, col, "a second YAML document: a case file holds one");
    if (t == YAML_SEQUENCE_START_EVENT || t == YAML_MAPPING_START_EVENT) {
      if (++depth > CP_CASE_MAX_DEPTH)
        rc = failpos(err, errsz, path, line, col, "nesting deeper than %d levels", CP_CASE_MAX_DEPTH);
    }
    if (t == YAML_SEQUENCE_END_EVENT || t == YAML_MAPPING_END_EVENT) depth--;
    if ((t == YAML_SCALAR_EVENT || t == YAML_ALIAS_EVENT || t == YAML_SEQUENCE_START_EVENT ||
         t == YAML_MAPPING_START_EVENT) &&
        ++nodes > CP_CASE_MAX_NODES)
      rc = failpos(err, errsz, path, line, col, "more than %d YAML nodes", CP_CASE_MAX_NODES);
    if (t == YAML_SCALAR_EVENT && memchr(ev.data.scalar.value, 0, ev.data.scalar.length))
      rc = failpos(err, errsz, path, line, col, "NUL character inside a string");
    yaml_event_delete(&ev);
    if (rc != 0 || t == YAML_STREAM_END_EVENT) break;
  }
  yaml_parser_delete(&p);
  return rc;
}


int case_read_file(const char *path, char **text, size_t *len, char *err, size_t errsz) {
  return read_case_file(path, text, len, err, errsz);
}

int case_check_text(const char *path, const char *text, size_t len, char *err, size_t errsz) {
  if (check_text(path, text, len, err, errsz) != 0) return -1;
  return check_shape(path, text, len, err, errsz);
}
