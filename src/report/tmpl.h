/* tmpl.h: template text + value tree -> rendered text (a strict mustache subset).
 *
 * Why hand-written: Debian 12 packages mustache engines for C++ (mstch,
 * kainjow-mustache), Java, Python, JS and others, but none for C; the subset
 * the report needs is a few hundred lines, and we want it stricter than
 * mustache (a missing name is an error, not an empty string).
 *
 * Tags:
 *   {{name}}            value, HTML-escaped (& < > " ')
 *   {{a.b.c}}           dotted name: a is looked up the context stack, then b, c inside
 *   {{#name}}..{{/name}} section: bool true / non-empty string: once; object: once
 *                       with the object pushed; list: once per item, item pushed
 *   {{^name}}..{{/name}} inverted: once if false / empty string / empty list
 *   {{>name}}           partial: <partial_dir>/<name>.html rendered in the current context
 *   {{! comment }}      dropped
 * A tag alone on its line (sections, comments, partials) takes its line with it.
 * There is no raw (unescaped) form: every inserted value is text.
 *
 * Errors name the template file and line: "templates/case.html:12: undefined
 * name 'figure.caption'", "x.html:3: unclosed section {{#rows}}". */
#ifndef CP_TMPL_H
#define CP_TMPL_H

#include <stddef.h>

/* ---- values: a tree of objects, lists of objects, strings and booleans ---- */

/* A node of the context tree.  Objects map keys to nodes; lists hold objects. */
typedef struct tmpl_value tmpl_value;

/* A new empty root object.  Caller owns it; free with tv_destroy.
 * Building is "sticky": a failed allocation anywhere in the tree marks the
 * root, later calls on that tree are harmless, and tmpl_render reports it. */
tmpl_value *tv_object(void);

/* Free a tree (accepts NULL).  Only roots are destroyed; children belong to them. */
void tv_destroy(tmpl_value *v);

/* Set obj[key] to a copy of s (NULL: the empty string).  Replaces an old value. */
void tv_str(tmpl_value *obj, const char *key, const char *s);

/* Set obj[key] to a formatted string. */
void tv_strf(tmpl_value *obj, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Set obj[key] to a boolean (non-zero: true). */
void tv_bool(tmpl_value *obj, const char *key, int b);

/* Set obj[key] to a new empty object and return it (NULL on failure). */
tmpl_value *tv_child(tmpl_value *obj, const char *key);

/* Set obj[key] to a new empty list and return it (NULL on failure). */
tmpl_value *tv_list(tmpl_value *obj, const char *key);

/* Append a new empty object to a list and return it (NULL on failure). */
tmpl_value *tv_push(tmpl_value *list);

/* 0 if every build call on this tree succeeded, -1 after an allocation failure
 * or a misuse (tv_push on a non-list, a NULL node). */
int tv_status(const tmpl_value *v);

/* ---- templates ---- */

/* A parsed template. */
typedef struct tmpl tmpl;

/* Parse len bytes of text; name (usually the file path) is used in messages.
 * Returns 0 and *out (free with tmpl_destroy), or -1 with "name:line: ..." in err. */
int tmpl_parse(const char *name, const char *text, size_t len, tmpl **out, char *err, size_t errsz);

/* Read and parse a template file (its path is its name in messages). */
int tmpl_load(const char *path, tmpl **out, char *err, size_t errsz);

/* Free a template (accepts NULL). */
void tmpl_destroy(tmpl *t);

/* Render t with the root object ctx.  Partials come from partial_dir/<name>.html
 * (partial_dir NULL: any partial is an error).  Returns 0 with a NUL-terminated
 * *out of *outlen bytes (caller frees with free()), or -1 with "file:line: ..."
 * in err for an undefined name, a type mismatch, a bad partial or a failed build. */
int tmpl_render(const tmpl *t, const tmpl_value *ctx, const char *partial_dir, char **out,
                size_t *outlen, char *err, size_t errsz);

/* Load dir/name, render it with ctx (partials also from dir) and write the
 * result atomically to path. */
int tmpl_render_file(const char *dir, const char *name, const tmpl_value *ctx, const char *path,
                     char *err, size_t errsz);

#endif
