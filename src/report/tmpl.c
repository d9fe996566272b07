/* tmpl.c: the template engine of tmpl.h (parse to a node tree, render with a
 * context stack).  Hand-written: no C mustache library is packaged in Debian. */
#include "tmpl.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"

#define TMPL_MAX_DEPTH 64   /* context stack and partial nesting */

/* ------------------------------------------------------------------ values */

typedef enum { TV_STR, TV_BOOL, TV_LIST, TV_OBJ } tv_type;

struct tmpl_value {
  tv_type type;
  char *key;                      /* member name inside the parent object */
  char *str;                      /* TV_STR */
  int b;                          /* TV_BOOL */
  tmpl_value *first, *last;       /* TV_OBJ members / TV_LIST items */
  tmpl_value *next;               /* sibling */
  tmpl_value *root;               /* the tree's root, which holds the status */
  int failed;                     /* root only: a build call failed */
};

static void tv_free_node(tmpl_value *v) {
  while (v) {
    tmpl_value *next = v->next;
    tv_free_node(v->first);
    free(v->key);
    free(v->str);
    free(v);
    v = next;
  }
}

tmpl_value *tv_object(void) {
  tmpl_value *v = calloc(1, sizeof *v);
  if (!v) return NULL;
  v->type = TV_OBJ;
  v->root = v;
  return v;
}

void tv_destroy(tmpl_value *v) {
  if (!v) return;
  /* only roots own a tree; a child passed here is a misuse, mark and ignore */
  if (v->root != v) {
    v->root->failed = 1;
    return;
  }
  tv_free_node(v->first);
  free(v);
}

int tv_status(const tmpl_value *v) { return (v && !v->root->failed) ? 0 : -1; }

static void tv_fail(tmpl_value *v) {
  if (v) v->root->failed = 1;
}

/* Create obj[key] of the given type, replacing an existing member in place. */
static tmpl_value *tv_member(tmpl_value *obj, const char *key, tv_type type) {
  if (!obj) return NULL;
  if (obj->type != TV_OBJ || !key) {
    tv_fail(obj);
    return NULL;
  }
  tmpl_value *v = calloc(1, sizeof *v);
  char *k = strdup(key);
  if (!v || !k) {
    free(v);
    free(k);
    tv_fail(obj);
    return NULL;
  }
  v->type = type;
  v->key = k;
  v->root = obj->root;
  for (tmpl_value **pp = &obj->first; *pp; pp = &(*pp)->next) {
    if (strcmp((*pp)->key, key) == 0) {
      tmpl_value *old = *pp;
      v->next = old->next;
      *pp = v;
      if (obj->last == old) obj->last = v;
      old->next = NULL;
      tv_free_node(old);
      return v;
    }
  }
  if (obj->last)
    obj->last->next = v;
  else
    obj->first = v;
  obj->last = v;
  return v;
}

void tv_str(tmpl_value *obj, const char *key, const char *s) {
  tmpl_value *v = tv_member(obj, key, TV_STR);
  if (!v) return;
  v->str = strdup(s ? s : "");
  if (!v->str) tv_fail(obj);
}

void tv_strf(tmpl_value *obj, const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) {
    tv_fail(obj);
    return;
  }
  char *buf = malloc((size_t)n + 1);
  if (!buf) {
    tv_fail(obj);
    return;
  }
  va_start(ap, fmt);
  vsnprintf(buf, (size_t)n + 1, fmt, ap);
  va_end(ap);
  tmpl_value *v = tv_member(obj, key, TV_STR);
  if (v)
    v->str = buf;
  else
    free(buf);
}

void tv_bool(tmpl_value *obj, const char *key, int b) {
  tmpl_value *v = tv_member(obj, key, TV_BOOL);
  if (v) v->b = b != 0;
}

tmpl_value *tv_child(tmpl_value *obj, const char *key) { return tv_member(obj, key, TV_OBJ); }

tmpl_value *tv_list(tmpl_value *obj, const char *key) { return tv_member(obj, key, TV_LIST); }

tmpl_value *tv_push(tmpl_value *list) {
  if (!list) return NULL;
  if (list->type != TV_LIST) {
    tv_fail(list);
    return NULL;
  }
  tmpl_value *v = calloc(1, sizeof *v);
  if (!v) {
    tv_fail(list);
    return NULL;
  }
  v->type = TV_OBJ;
  v->root = list->root;
  if (list->last)
    list->last->next = v;
  else
    list->first = v;
  list->last = v;
  return v;
}

/* ------------------------------------------------------------------ parser */

typedef enum { N_TEXT, N_VAR, N_SECTION, N_INVERTED, N_PARTIAL } node_type;

typedef struct node {
  node_type type;
  int line;                 /* 1-based line of the tag in the template */
  const char *text;         /* N_TEXT: points into the template's source */
  size_t len;
  char name[128];           /* tag name */
  struct node *child;       /* sections: body */
  struct node *next;
} node;

struct tmpl {
  char *name;               /* file name for messages */
  char *src;                /* owned copy of the text */
  node *root;
};

static void node_free(node *n) {
  while (n) {
    node *next = n->next;
    node_free(n->child);
    free(n);
    n = next;
  }
}

void tmpl_destroy(tmpl *t) {
  if (!t) return;
  node_free(t->root);
  free(t->name);
  free(t->src);
  free(t);
}

static int name_ok(const char *s, int partial) {
  if (!*s) return 0;
  for (; *s; s++) {
    char c = *s;
    int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-' || c == '.' || (partial && c == '/');
    if (!ok) return 0;
  }
  return 1;
}

static int count_lines(const char *from, const char *to) {
  int n = 0;
  for (; from < to; from++)
    if (*from == '\n') n++;
  return n;
}

/* Append a node to the list whose tail pointer is *tail. */
static node *node_add(node ***tail, node_type type, int line) {
  node *n = calloc(1, sizeof *n);
  if (!n) return NULL;
  n->type = type;
  n->line = line;
  **tail = n;
  *tail = &n->next;
  return n;
}

int tmpl_parse(const char *name, const char *text, size_t len, tmpl **out, char *err, size_t errsz) {
  *out = NULL;
  tmpl *t = calloc(1, sizeof *t);
  if (!t) goto nomem;
  t->name = strdup(name);
  t->src = malloc(len + 1);
  if (!t->name || !t->src) goto nomem;
  memcpy(t->src, text, len);
  t->src[len] = '\0';

  /* open sections: the node and where its body's tail pointer is */
  node *open[TMPL_MAX_DEPTH];
  node **tails[TMPL_MAX_DEPTH + 1];
  int depth = 0;
  tails[0] = &t->root;

  const char *src = t->src, *end = src + len, *p = src;
  int line = 1;
  while (p < end) {
    const char *tag = strstr(p, "{{");
    if (!tag) tag = end;
    const char *text_end = tag;
    if (tag == end) {
      if (text_end > p) {
        node *n = node_add(&tails[depth], N_TEXT, line);
        if (!n) goto nomem;
        n->text = p;
        n->len = (size_t)(text_end - p);
      }
      break;
    }
    int tag_line = line + count_lines(p, tag);
    const char *close = strstr(tag + 2, "}}");
    if (!close) {
      snprintf(err, errsz, "%s:%d: unterminated tag '{{' (no closing '}}')", name, tag_line);
      goto fail;
    }
    const char *inner = tag + 2;
    char kind = *inner;
    if (kind == '{' || kind == '&' || kind == '=') {
      snprintf(err, errsz, "%s:%d: unsupported tag '{{%c' (raw and delimiter tags are not part of this engine)",
               name, tag_line, kind);
      goto fail;
    }
    if (kind == '#' || kind == '^' || kind == '/' || kind == '>' || kind == '!')
      inner++;
    else
      kind = 0;
    const char *after = close + 2;

    /* a section, comment or partial tag alone on its line takes the line with it */
    const char *skip_to = after;
    if (kind) {
      const char *ls = tag;
      while (ls > src && (ls[-1] == ' ' || ls[-1] == '\t')) ls--;
      int starts_line = (ls == src || ls[-1] == '\n');
      const char *le = after;
      while (le < end && (*le == ' ' || *le == '\t')) le++;
      if (le < end && *le == '\r' && le + 1 < end && le[1] == '\n') le++;
      int ends_line = (le == end || *le == '\n');
      if (starts_line && ends_line && ls >= p) {
        text_end = ls;
        skip_to = (le < end) ? le + 1 : end;
      }
    }
    if (text_end > p) {
      node *n = node_add(&tails[depth], N_TEXT, line);
      if (!n) goto nomem;
      n->text = p;
      n->len = (size_t)(text_end - p);
    }
    line = tag_line + count_lines(tag, skip_to);
    p = skip_to;
    if (kind == '!') continue;

    /* the tag's name, trimmed */
    while (inner < close && (*inner == ' ' || *inner == '\t')) inner++;
    const char *ne = close;
    while (ne > inner && (ne[-1] == ' ' || ne[-1] == '\t')) ne--;
    char tname[128];
    size_t nlen = (size_t)(ne - inner);
    if (nlen >= sizeof tname) {
      snprintf(err, errsz, "%s:%d: tag name too long", name, tag_line);
      goto fail;
    }
    memcpy(tname, inner, nlen);
    tname[nlen] = '\0';
    if (!name_ok(tname, kind == '>')) {
      snprintf(err, errsz, "%s:%d: bad tag name '%s' (letters, digits, _ - . only)", name,
               tag_line, tname);
      goto fail;
    }
    if (kind == '>' && (strstr(tname, "..") || tname[0] == '/')) {
      snprintf(err, errsz, "%s:%d: partial name '%s' must stay inside the template folder", name,
               tag_line, tname);
      goto fail;
    }

    if (kind == '/') {
      if (depth == 0) {
        snprintf(err, errsz, "%s:%d: {{/%s}} closes no open section", name, tag_line, tname);
        goto fail;
      }
      node *o = open[depth - 1];
      if (strcmp(o->name, tname) != 0) {
        snprintf(err, errsz, "%s:%d: {{/%s}} does not match {{%c%s}} opened at line %d", name,
                 tag_line, tname, o->type == N_SECTION ? '#' : '^', o->name, o->line);
        goto fail;
      }
      depth--;
      continue;
    }
    node_type nt = kind == '#' ? N_SECTION : kind == '^' ? N_INVERTED : kind == '>' ? N_PARTIAL : N_VAR;
    node *n = node_add(&tails[depth], nt, tag_line);
    if (!n) goto nomem;
    memcpy(n->name, tname, nlen + 1);
    if (nt == N_SECTION || nt == N_INVERTED) {
      if (depth == TMPL_MAX_DEPTH) {
        snprintf(err, errsz, "%s:%d: sections nested deeper than %d", name, tag_line, TMPL_MAX_DEPTH);
        goto fail;
      }
      open[depth++] = n;
      tails[depth] = &n->child;
    }
  }
  if (depth > 0) {
    node *o = open[depth - 1];
    snprintf(err, errsz, "%s:%d: unclosed section {{%c%s}} (no {{/%s}} before the end)", name,
             o->line, o->type == N_SECTION ? '#' : '^', o->name, o->name);
    goto fail;
  }
  *out = t;
  return 0;
nomem:
  snprintf(err, errsz, "%s: out of memory", name);
fail:
  tmpl_destroy(t);
  return -1;
}

int tmpl_load(const char *path, tmpl **out, char *err, size_t errsz) {
  char *text;
  size_t n;
  *out = NULL;
  if (fs_read_all(path, &text, &n, err, errsz) != 0) return -1;
  int rc = tmpl_parse(path, text, n, out, err, errsz);
  free(text);
  return rc;
}

/* ------------------------------------------------------------------ render */

/* The rendered text: a growing string that remembers running out of memory. */
typedef struct {
  cp_str s;
  int nomem;
} outbuf;

static void out_put(outbuf *o, const char *s, size_t n) {
  if (!o->nomem && str_addn(&o->s, s, n) != 0) o->nomem = 1;
}

static void out_escaped(outbuf *o, const char *s) {
  const char *run = s;
  for (; *s; s++) {
    const char *rep = NULL;
    switch (*s) {
      case '&': rep = "&amp;"; break;
      case '<': rep = "&lt;"; break;
      case '>': rep = "&gt;"; break;
      case '"': rep = "&quot;"; break;
      case '\'': rep = "&#39;"; break;
      default: break;
    }
    if (rep) {
      out_put(o, run, (size_t)(s - run));
      out_put(o, rep, strlen(rep));
      run = s + 1;
    }
  }
  out_put(o, run, (size_t)(s - run));
}

/* Partials loaded during one render, kept until it ends. */
typedef struct loaded {
  char name[128];
  tmpl *t;
  struct loaded *next;
} loaded;

typedef struct {
  const char *partial_dir;
  loaded *partials;
  const tmpl_value *stack[TMPL_MAX_DEPTH];
  int depth;
  int nest;                 /* partial nesting */
  outbuf out;
  char *err;
  size_t errsz;
} render_state;

static const tmpl_value *obj_get(const tmpl_value *obj, const char *key, size_t klen) {
  if (obj->type != TV_OBJ) return NULL;
  for (const tmpl_value *m = obj->first; m; m = m->next)
    if (strlen(m->key) == klen && memcmp(m->key, key, klen) == 0) return m;
  return NULL;
}

/* Resolve a (dotted) name: first part up the stack, the rest inside it. */
static const tmpl_value *lookup(const render_state *rs, const char *name) {
  const char *dot = strchr(name, '.');
  size_t first = dot ? (size_t)(dot - name) : strlen(name);
  const tmpl_value *v = NULL;
  for (int i = rs->depth - 1; i >= 0 && !v; i--) v = obj_get(rs->stack[i], name, first);
  while (v && dot) {
    const char *part = dot + 1;
    dot = strchr(part, '.');
    size_t plen = dot ? (size_t)(dot - part) : strlen(part);
    v = obj_get(v, part, plen);
  }
  return v;
}

static const char *type_name(tv_type t) {
  switch (t) {
    case TV_STR: return "a string";
    case TV_BOOL: return "a boolean";
    case TV_LIST: return "a list";
    case TV_OBJ: return "an object";
  }
  return "?";
}

static int render_nodes(render_state *rs, const tmpl *t, const node *n);

static int push(render_state *rs, const tmpl *t, const node *n, const tmpl_value *v) {
  if (rs->depth == TMPL_MAX_DEPTH) {
    snprintf(rs->err, rs->errsz, "%s:%d: sections nested deeper than %d", t->name, n->line,
             TMPL_MAX_DEPTH);
    return -1;
  }
  rs->stack[rs->depth++] = v;
  return 0;
}

static int render_partial(render_state *rs, const tmpl *t, const node *n) {
  if (!rs->partial_dir) {
    snprintf(rs->err, rs->errsz, "%s:%d: partial {{>%s}} but no partial folder given", t->name,
             n->line, n->name);
    return -1;
  }
  if (rs->nest >= 16) {
    snprintf(rs->err, rs->errsz, "%s:%d: partials nested deeper than 16 (recursive {{>%s}}?)",
             t->name, n->line, n->name);
    return -1;
  }
  loaded *l = rs->partials;
  while (l && strcmp(l->name, n->name) != 0) l = l->next;
  if (!l) {
    cp_str path = {0};
    l = calloc(1, sizeof *l);
    if (!l || str_addf(&path, "%s/%s.html", rs->partial_dir, n->name) != 0) {
      free(l);
      str_free(&path);
      snprintf(rs->err, rs->errsz, "%s:%d: out of memory", t->name, n->line);
      return -1;
    }
    memcpy(l->name, n->name, sizeof l->name);
    char perr[512];
    int bad = tmpl_load(path.s, &l->t, perr, sizeof perr) != 0;
    str_free(&path);
    if (bad) {
      snprintf(rs->err, rs->errsz, "%s:%d: partial {{>%s}}: %s", t->name, n->line, n->name, perr);
      free(l);
      return -1;
    }
    l->next = rs->partials;
    rs->partials = l;
  }
  rs->nest++;
  int rc = render_nodes(rs, l->t, l->t->root);
  rs->nest--;
  if (rc != 0) {
    /* say where the failing partial was included from */
    size_t used = strlen(rs->err);
    if (used + 1 < rs->errsz)
      snprintf(rs->err + used, rs->errsz - used, " (included from %s:%d)", t->name, n->line);
  }
  return rc;
}

static int render_nodes(render_state *rs, const tmpl *t, const node *n) {
  for (; n; n = n->next) {
    if (n->type == N_TEXT) {
      out_put(&rs->out, n->text, n->len);
      continue;
    }
    if (n->type == N_PARTIAL) {
      if (render_partial(rs, t, n) != 0) return -1;
      continue;
    }
    const tmpl_value *v = lookup(rs, n->name);
    if (!v) {
      snprintf(rs->err, rs->errsz, "%s:%d: undefined name '%s'", t->name, n->line, n->name);
      return -1;
    }
    if (n->type == N_VAR) {
      if (v->type != TV_STR) {
        snprintf(rs->err, rs->errsz, "%s:%d: {{%s}} is %s, not text", t->name, n->line, n->name,
                 type_name(v->type));
        return -1;
      }
      out_escaped(&rs->out, v->str);
      continue;
    }
    int truthy = (v->type == TV_BOOL && v->b) || (v->type == TV_STR && v->str[0]) ||
                 (v->type == TV_LIST && v->first) || v->type == TV_OBJ;
    if (n->type == N_INVERTED) {
      if (!truthy && render_nodes(rs, t, n->child) != 0) return -1;
      continue;
    }
    if (v->type == TV_LIST) {
      for (const tmpl_value *item = v->first; item; item = item->next) {
        if (push(rs, t, n, item) != 0) return -1;
        int rc = render_nodes(rs, t, n->child);
        rs->depth--;
        if (rc != 0) return -1;
      }
    } else if (v->type == TV_OBJ) {
      if (push(rs, t, n, v) != 0) return -1;
      int rc = render_nodes(rs, t, n->child);
      rs->depth--;
      if (rc != 0) return -1;
    } else if (truthy) {
      if (render_nodes(rs, t, n->child) != 0) return -1;
    }
  }
  return 0;
}

int tmpl_render(const tmpl *t, const tmpl_value *ctx, const char *partial_dir, char **out,
                size_t *outlen, char *err, size_t errsz) {
  *out = NULL;
  if (outlen) *outlen = 0;
  if (!ctx || tv_status(ctx) != 0) {
    snprintf(err, errsz, "%s: the template context could not be built (out of memory or misuse)",
             t->name);
    return -1;
  }
  if (ctx->type != TV_OBJ) {
    snprintf(err, errsz, "%s: the context must be an object", t->name);
    return -1;
  }
  render_state rs;
  memset(&rs, 0, sizeof rs);
  rs.partial_dir = partial_dir;
  rs.err = err;
  rs.errsz = errsz;
  rs.stack[rs.depth++] = ctx;
  int rc = render_nodes(&rs, t, t->root);
  if (rc == 0 && rs.out.nomem) {
    snprintf(err, errsz, "%s: out of memory", t->name);
    rc = -1;
  }
  while (rs.partials) {
    loaded *next = rs.partials->next;
    tmpl_destroy(rs.partials->t);
    free(rs.partials);
    rs.partials = next;
  }
  if (rc != 0) {
    str_free(&rs.out.s);
    return -1;
  }
  if (!rs.out.s.s) {
    rs.out.s.s = calloc(1, 1);
    if (!rs.out.s.s) {
      snprintf(err, errsz, "%s: out of memory", t->name);
      return -1;
    }
  }
  *out = rs.out.s.s;
  if (outlen) *outlen = rs.out.s.len;
  return 0;
}

int tmpl_render_file(const char *dir, const char *name, const tmpl_value *ctx, const char *path,
                     char *err, size_t errsz) {
  cp_str tpath = {0};
  if (str_path(&tpath, dir, name) != 0) {
    snprintf(err, errsz, "%s/%s: out of memory", dir, name);
    return -1;
  }
  tmpl *t;
  int bad = tmpl_load(tpath.s, &t, err, errsz) != 0;
  str_free(&tpath);
  if (bad) return -1;
  char *text;
  size_t n;
  int rc = tmpl_render(t, ctx, dir, &text, &n, err, errsz);
  tmpl_destroy(t);
  if (rc != 0) return -1;
  rc = fs_write_atomic(path, text, n, err, errsz);
  free(text);
  return rc;
}
