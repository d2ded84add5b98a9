/* whirl: the model-file reader (format v1, docs/model-format.md).
 *
 * Two stages.  First libyaml's event parser builds a small read-only tree of
 * the document (ydoc below) in which every scalar, list and mapping keeps its
 * line and column; this is where the hostile-input limits are enforced
 * (size, NUL bytes, nesting depth, event count, anchors, aliases, tags).
 * Then a schema walk turns the tree into a whirl_model: each table is read by
 * one generic routine driven by a field table (key, kind, slot, offset), so
 * adding a key is one line.  References to nodes and materials are resolved
 * through sorted tables with binary search, so a model with n nodes costs
 * O(n log n), not O(n^2).  Range rules that also apply to programmatic models
 * live in validate.c; the reader hands it the per-field positions it
 * recorded (whirl_srcmap) so every message points at the offending token.
 *
 * Scalars are typed by the YAML 1.2 core schema: a quoted or block scalar is
 * always a string; a plain scalar is null, a boolean, an integer (decimal,
 * 0o octal, 0x hex), a float (1e6, .5, 2.), .inf, .nan or else a string. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "model/parse_impl.h"
#include "whirl/units.h"

#define WHIRL_MAX_DEPTH 64           /* nested lists/mappings; the format needs 4 */
#define WHIRL_MAX_EVENTS 10000000u   /* YAML events per file (about 2 per scalar) */
#define SHOW_MAX 40                  /* bytes of user text quoted in a message */

/* ====================================================================== */
/* The document tree                                                      */
/* ====================================================================== */

typedef enum ykind { Y_SCALAR, Y_SEQ, Y_MAP } ykind;

#define YNONE UINT32_MAX /* "no node"; indexes fit 32 bits because of WHIRL_MAX_EVENTS */

typedef struct ynode {
  unsigned char kind;  /* ykind */
  unsigned char plain; /* scalar written without quotes (only plain scalars can be numbers) */
  int line, col;       /* 1-based start of the token */
  uint32_t next;       /* next sibling or YNONE; a mapping's children alternate key, value */
  uint32_t first;      /* scalar: offset of its NUL-terminated text; collection: first child */
  uint32_t len;        /* scalar: text length in bytes; collection: number of children */
} ynode;

typedef struct ydoc {
  ynode *nodes; /* nodes[0] is the root once built */
  size_t n, cap;
  char *text; /* all scalar texts, each followed by a NUL */
  size_t tlen, tcap;
} ydoc;

static void ydoc_free(ydoc *d) {
  free(d->nodes);
  free(d->text);
  memset(d, 0, sizeof *d);
}

/* Grow `*p` (of `*cap` elements of `size` bytes) to hold at least `need`. */
static bool grow(void **p, size_t *cap, size_t need, size_t size) {
  if (need <= *cap) return true;
  size_t c = *cap ? *cap : 64;
  while (c < need) {
    if (c > SIZE_MAX / 2 / size) return false;
    c *= 2;
  }
  void *q = realloc(*p, c * size);
  if (!q) return false;
  *p = q;
  *cap = c;
  return true;
}

/* ====================================================================== */
/* The reader state and its messages                                      */
/* ====================================================================== */

typedef struct reader {
  const char *name; /* file name for messages */
  const char *input;
  size_t input_len;
  whirl_error *err;
  ydoc doc;
  whirl_model *m;
  whirl_srcmap map;
  size_t map_cap[WHIRL_SEC_COUNT]; /* allocated entries of map.pos[s] */
  whirl_node_key *node_table;      /* sorted by id, built after `nodes:` */
  whirl_material_key *mat_table;   /* sorted by name, built after `materials:` */
  size_t *slaves;                  /* the rigid link being read: its slave indexes */
  size_t slaves_cap;
  size_t slave_pos_cap;            /* allocated entries of map.slave_pos */
} reader;

static whirl_status fail_at(reader *r, whirl_status code, int line, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static whirl_status fail_at(reader *r, whirl_status code, int line, int col, const char *fmt, ...) {
  char msg[WHIRL_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return whirl_error_set(r->err, code, r->name, line, col, "%s", msg);
}

#define FAIL(r, code, node, ...) fail_at((r), (code), (node)->line, (node)->col, __VA_ARGS__)

static whirl_status no_memory(reader *r) {
  return whirl_error_set(r->err, WHIRL_ENOMEM, r->name, 0, 0, "out of memory reading the model");
}

/* Quote user text for a message: at most SHOW_MAX bytes, cut at a UTF-8
 * character boundary, control bytes as \xNN.  Returns buf. */
static const char *show(char *buf, size_t size, const char *s, size_t len) {
  size_t o = 0, i = 0;
  for (; i < len && i < SHOW_MAX && o + 5 < size; i++) {
    unsigned char c = (unsigned char)s[i];
    if (c < 0x20 || c == 0x7f)
      o += (size_t)snprintf(buf + o, size - o, "\\x%02x", c);
    else
      buf[o++] = (char)c;
  }
  if (i < len) {
    while (o > 0 && ((unsigned char)buf[o - 1] & 0xC0) == 0x80) o--; /* continuation bytes */
    if (o > 0 && (unsigned char)buf[o - 1] >= 0xC0) o--;             /* the lead byte */
    if (o + 4 <= size) memcpy(buf + o, "...", 3), o += 3;
  }
  buf[o < size ? o : size - 1] = '\0';
  return buf;
}

#define SHOWBUF (SHOW_MAX * 4 + 8)

/* Line and column (1-based, columns in characters like libyaml's marks) of
 * byte `off` of the input. */
static void offset_pos(const char *s, size_t len, size_t off, int *line, int *col) {
  long ln = 1, cl = 1;
  for (size_t i = 0; i < off && i < len; i++) {
    unsigned char c = (unsigned char)s[i];
    if (c == '\n' || (c == '\r' && !(i + 1 < len && s[i + 1] == '\n'))) {
      ln++;
      cl = 1;
    } else if ((c & 0xC0) != 0x80 && c != '\r') {
      cl++;
    }
  }
  *line = ln > INT_MAX ? INT_MAX : (int)ln;
  *col = cl > INT_MAX ? INT_MAX : (int)cl;
}

static int mark_num(size_t v) { return v >= (size_t)INT_MAX ? INT_MAX : (int)v + 1; }

/* ====================================================================== */
/* Stage 1: YAML events to the tree, with the safety limits               */
/* ====================================================================== */

typedef struct builder {
  uint32_t open[WHIRL_MAX_DEPTH]; /* open collections, innermost last */
  uint32_t last[WHIRL_MAX_DEPTH]; /* their last child so far, or YNONE */
  int depth;
  int documents;
} builder;

static whirl_status yaml_failure(reader *r, const yaml_parser_t *p) {
  int line, col;
  switch (p->error) {
  case YAML_MEMORY_ERROR: return no_memory(r);
  case YAML_READER_ERROR:
    /* Encoding problems carry a byte offset rather than a mark. */
    offset_pos(r->input, r->input_len, p->problem_offset, &line, &col);
    if (p->problem_value >= 0)
      return fail_at(r, WHIRL_EPARSE, line, col, "%s (byte 0x%02x): the file must be UTF-8 text",
                     p->problem ? p->problem : "unreadable input", (unsigned)p->problem_value & 0xffu);
    return fail_at(r, WHIRL_EPARSE, line, col, "%s: the file must be UTF-8 text",
                   p->problem ? p->problem : "unreadable input");
  default: break;
  }
  line = mark_num(p->problem_mark.line);
  col = mark_num(p->problem_mark.column);
  /* libyaml's most common complaint about a tab is "found character that
   * cannot start any token"; say why when the offending line has one. */
  const char *hint = "";
  size_t ls = 0;
  int l = 1;
  for (size_t i = 0; i < r->input_len && l < line; i++)
    if (r->input[i] == '\n') l++, ls = i + 1;
  for (size_t i = ls; i < r->input_len && r->input[i] != '\n'; i++)
    if (r->input[i] == '\t') {
      hint = " (tabs are not allowed for indentation in YAML; use spaces)";
      break;
    }
  if (p->context)
    return fail_at(r, WHIRL_EPARSE, line, col, "YAML syntax error: %s (%s at line %d, column %d)%s",
                   p->problem ? p->problem : "malformed YAML", p->context,
                   mark_num(p->context_mark.line), mark_num(p->context_mark.column), hint);
  return fail_at(r, WHIRL_EPARSE, line, col, "YAML syntax error: %s%s",
                 p->problem ? p->problem : "malformed YAML", hint);
}

/* Append a node under the innermost open collection. */
static whirl_status add_ynode(reader *r, builder *b, ykind kind, const yaml_mark_t *mark,
                              uint32_t *index) {
  ydoc *d = &r->doc;
  if (b->depth == 0 && d->n > 0) /* cannot happen with libyaml: one root per document */
    return fail_at(r, WHIRL_EINTERNAL, mark_num(mark->line), mark_num(mark->column), "second root node");
  if (!grow((void **)&d->nodes, &d->cap, d->n + 1, sizeof *d->nodes)) return no_memory(r);
  uint32_t k = (uint32_t)d->n++;
  d->nodes[k] = (ynode){.kind = (unsigned char)kind, .line = mark_num(mark->line),
                        .col = mark_num(mark->column), .next = YNONE, .first = YNONE, .len = 0};
  if (b->depth > 0) {
    ynode *parent = &d->nodes[b->open[b->depth - 1]];
    uint32_t *last = &b->last[b->depth - 1];
    if (*last == YNONE)
      parent->first = k;
    else
      d->nodes[*last].next = k;
    *last = k;
    parent->len++;
  }
  *index = k;
  return WHIRL_OK;
}

/* Anchors, aliases and tags are refused: aliases are the expansion-bomb
 * vector (billion laughs) and a model never needs them; explicit tags would
 * change how a scalar is typed, which the format does not allow. */
static whirl_status check_props(reader *r, const yaml_mark_t *mark, const yaml_char_t *anchor,
                                const yaml_char_t *tag) {
  if (anchor)
    return fail_at(r, WHIRL_ELIMIT, mark_num(mark->line), mark_num(mark->column),
                   "anchors and aliases are not supported (anchor '&%.40s')", (const char *)anchor);
  if (tag)
    return fail_at(r, WHIRL_EUNSUPPORTED, mark_num(mark->line), mark_num(mark->column),
                   "YAML tags are not supported (tag '%.40s'); write plain values", (const char *)tag);
  return WHIRL_OK;
}

static whirl_status root_check(reader *r);

static whirl_status on_event(reader *r, builder *b, const yaml_event_t *ev, bool *done) {
  const yaml_mark_t *mk = &ev->start_mark;
  ydoc *d = &r->doc;
  uint32_t k;
  whirl_status st;
  switch (ev->type) {
  case YAML_NO_EVENT:
  case YAML_STREAM_START_EVENT:
  case YAML_DOCUMENT_END_EVENT: return WHIRL_OK;
  case YAML_STREAM_END_EVENT: *done = true; return WHIRL_OK;
  case YAML_DOCUMENT_START_EVENT:
    if (++b->documents > 1)
      return fail_at(r, WHIRL_EPARSE, mark_num(mk->line), mark_num(mk->column),
                     "a model file holds one YAML document; found a second one");
    return WHIRL_OK;
  case YAML_ALIAS_EVENT:
    return fail_at(r, WHIRL_ELIMIT, mark_num(mk->line), mark_num(mk->column),
                   "anchors and aliases are not supported (alias '*%.40s')",
                   (const char *)ev->data.alias.anchor);
  case YAML_SCALAR_EVENT: {
    if ((st = check_props(r, mk, ev->data.scalar.anchor, ev->data.scalar.tag)) != WHIRL_OK) return st;
    size_t len = ev->data.scalar.length;
    if (len >= UINT32_MAX - d->tlen - 1 || !grow((void **)&d->text, &d->tcap, d->tlen + len + 1, 1))
      return no_memory(r);
    if ((st = add_ynode(r, b, Y_SCALAR, mk, &k)) != WHIRL_OK) return st;
    ynode *n = &d->nodes[k];
    n->plain = ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    n->first = (uint32_t)d->tlen;
    n->len = (uint32_t)len;
    if (len) memcpy(d->text + d->tlen, ev->data.scalar.value, len);
    d->text[d->tlen + len] = '\0';
    d->tlen += len + 1;
    return k == 0 ? root_check(r) : WHIRL_OK;
  }
  case YAML_SEQUENCE_START_EVENT:
  case YAML_MAPPING_START_EVENT: {
    bool seq = ev->type == YAML_SEQUENCE_START_EVENT;
    st = seq ? check_props(r, mk, ev->data.sequence_start.anchor, ev->data.sequence_start.tag)
             : check_props(r, mk, ev->data.mapping_start.anchor, ev->data.mapping_start.tag);
    if (st != WHIRL_OK) return st;
    if (b->depth >= WHIRL_MAX_DEPTH)
      return fail_at(r, WHIRL_ELIMIT, mark_num(mk->line), mark_num(mk->column),
                     "lists and mappings nested deeper than %d levels", WHIRL_MAX_DEPTH);
    if ((st = add_ynode(r, b, seq ? Y_SEQ : Y_MAP, mk, &k)) != WHIRL_OK) return st;
    if (k == 0 && (st = root_check(r)) != WHIRL_OK) return st;
    b->open[b->depth] = k;
    b->last[b->depth] = YNONE;
    b->depth++;
    return WHIRL_OK;
  }
  case YAML_SEQUENCE_END_EVENT:
  case YAML_MAPPING_END_EVENT:
    if (b->depth > 0) b->depth--;
    return WHIRL_OK;
  }
  return WHIRL_OK;
}

static whirl_status build_tree(reader *r) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) return no_memory(r);
  yaml_parser_set_input_string(&p, (const unsigned char *)r->input, r->input_len);
  yaml_parser_set_encoding(&p, YAML_UTF8_ENCODING);
  builder b = {.depth = 0, .documents = 0};
  whirl_status st = WHIRL_OK;
  bool done = false;
  for (size_t events = 0; !done && st == WHIRL_OK; events++) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) {
      st = yaml_failure(r, &p);
      break;
    }
    if (events >= WHIRL_MAX_EVENTS)
      st = fail_at(r, WHIRL_ELIMIT, mark_num(ev.start_mark.line), mark_num(ev.start_mark.column),
                   "more than %u YAML events: the file is too large to be a model",
                   WHIRL_MAX_EVENTS);
    else
      st = on_event(r, &b, &ev, &done);
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&p);
  if (st == WHIRL_OK && r->doc.n == 0)
    st = fail_at(r, WHIRL_EPARSE, 1, 1,
                 "empty model file: no YAML document (a model starts with 'whirl: 1')");
  return st;
}

/* ====================================================================== */
/* Scalars under the YAML 1.2 core schema                                 */
/* ====================================================================== */

typedef enum stype { S_NULL, S_BOOL, S_INT, S_FLOAT, S_INF, S_NAN, S_STRING, S_LIST, S_MAP } stype;

static const char *const stype_name[] = {
    "null (an empty value)", "a boolean", "an integer", "a number", "an infinity", "a NaN",
    "a string", "a list", "a mapping",
};

static bool all_digits(const char *s, size_t n, int base) {
  if (n == 0) return false;
  for (size_t i = 0; i < n; i++) {
    int c = (unsigned char)s[i];
    bool ok = base == 16 ? isxdigit(c) : base == 8 ? (c >= '0' && c <= '7') : isdigit(c);
    if (!ok) return false;
  }
  return true;
}

static bool is_one_of(const char *s, const char *const *words) {
  for (; *words; words++)
    if (strcmp(s, *words) == 0) return true;
  return false;
}

/* [-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )? */
static bool is_core_float(const char *s, size_t n) {
  size_t i = 0, d0;
  if (i < n && (s[i] == '-' || s[i] == '+')) i++;
  d0 = i;
  while (i < n && isdigit((unsigned char)s[i])) i++;
  size_t int_digits = i - d0, frac_digits = 0;
  if (i < n && s[i] == '.') {
    size_t f0 = ++i;
    while (i < n && isdigit((unsigned char)s[i])) i++;
    frac_digits = i - f0;
    if (int_digits == 0 && frac_digits == 0) return false;
  } else if (int_digits == 0) {
    return false;
  }
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    i++;
    if (i < n && (s[i] == '-' || s[i] == '+')) i++;
    size_t e0 = i;
    while (i < n && isdigit((unsigned char)s[i])) i++;
    if (i == e0) return false;
  }
  return i == n;
}

/* Core-schema type of a node; for integers also the base and where the
 * digits start. */
static stype classify(const reader *r, const ynode *v, int *base, size_t *digits) {
  if (v->kind == Y_SEQ) return S_LIST;
  if (v->kind == Y_MAP) return S_MAP;
  if (!v->plain) return S_STRING;
  static const char *const nulls[] = {"", "~", "null", "Null", "NULL", NULL};
  static const char *const bools[] = {"true", "True", "TRUE", "false", "False", "FALSE", NULL};
  static const char *const infs[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                     "-.inf", "-.Inf", "-.INF", NULL};
  static const char *const nans[] = {".nan", ".NaN", ".NAN", NULL};
  const char *s = r->doc.text + v->first;
  size_t n = v->len;
  if (is_one_of(s, nulls)) return S_NULL;
  if (is_one_of(s, bools)) return S_BOOL;
  if (is_one_of(s, infs)) return S_INF;
  if (is_one_of(s, nans)) return S_NAN;
  size_t sign = (n > 0 && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (all_digits(s + sign, n - sign, 10)) {
    *base = 10, *digits = 0;
    return S_INT;
  }
  if (n > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'o') && all_digits(s + 2, n - 2, s[1] == 'x' ? 16 : 8)) {
    *base = s[1] == 'x' ? 16 : 8, *digits = 2;
    return S_INT;
  }
  if (is_core_float(s, n)) return S_FLOAT;
  return S_STRING;
}

/* The document root must be a mapping.  Checked as soon as the root's first
 * event arrives, so that a huge file that is one big list is refused before
 * it is read into memory. */
static whirl_status root_check(reader *r) {
  const ynode *root = &r->doc.nodes[0];
  if (root->kind == Y_MAP) return WHIRL_OK;
  int base;
  size_t digits;
  return FAIL(r, WHIRL_EPARSE, root, "the top level of a model must be a mapping (key: value), got %s",
              stype_name[classify(r, root, &base, &digits)]);
}

/* ====================================================================== */
/* Typed values                                                           */
/* ====================================================================== */

/* Where a value sits, for messages: "'kxx' in bearing" or "'gravity'". */
typedef struct place {
  const char *key;
  const char *what; /* entry kind, NULL at the top level */
} place;

static const char *place_str(char *buf, size_t size, place at) {
  if (at.what)
    snprintf(buf, size, "'%s' in %s", at.key, at.what);
  else
    snprintf(buf, size, "'%s'", at.key);
  return buf;
}

#define PLACEBUF 96

static const char *scalar_text(const reader *r, const ynode *v) { return r->doc.text + v->first; }

/* "expected <want> for <place>, got <type> [text]", or for a list "got a
 * list of <n>" (the usual mistake is a wrong length). */
static whirl_status type_error(reader *r, const ynode *v, place at, const char *want) {
  char pb[PLACEBUF], sb[SHOWBUF];
  int base;
  size_t digits;
  stype got = classify(r, v, &base, &digits);
  if (v->kind == Y_SCALAR && got != S_NULL) {
    const char *q = got == S_STRING ? "\"" : "";
    return FAIL(r, WHIRL_EPARSE, v, "expected %s for %s, got %s %s%s%s", want,
                place_str(pb, sizeof pb, at), stype_name[got], q,
                show(sb, sizeof sb, scalar_text(r, v), v->len), q);
  }
  if (v->kind == Y_SEQ)
    return FAIL(r, WHIRL_EPARSE, v, "expected %s for %s, got a list of %u", want,
                place_str(pb, sizeof pb, at), v->len);
  return FAIL(r, WHIRL_EPARSE, v, "expected %s for %s, got %s", want, place_str(pb, sizeof pb, at),
              stype_name[got]);
}

/* Value of a hex or octal digit string as a double (exact below 2^53,
 * rounded above, infinite when absurdly long). */
static double digits_value(const char *s, size_t n, int base) {
  double v = 0;
  for (size_t i = 0; i < n; i++) {
    int c = (unsigned char)s[i];
    int d = isdigit(c) ? c - '0' : tolower(c) - 'a' + 10;
    v = v * base + d;
  }
  return v;
}

static whirl_status get_number(reader *r, const ynode *v, place at, double *out) {
  int base = 10;
  size_t digits = 0;
  stype t = classify(r, v, &base, &digits);
  char pb[PLACEBUF], sb[SHOWBUF];
  const char *s = scalar_text(r, v);
  switch (t) {
  case S_INT:
  case S_FLOAT: {
    double x;
    if (t == S_INT && base != 10) {
      x = digits_value(s + digits, v->len - digits, base);
    } else {
      x = strtod(s, NULL); /* the text matched the core-schema pattern, so all of it is the number */
    }
    if (!isfinite(x))
      return FAIL(r, WHIRL_EINVAL, v, "number %s for %s is out of range (too large for a double)",
                  show(sb, sizeof sb, s, v->len), place_str(pb, sizeof pb, at));
    *out = x;
    return WHIRL_OK;
  }
  case S_INF:
  case S_NAN:
    return FAIL(r, WHIRL_EINVAL, v, "%s must be a finite number, got %s", place_str(pb, sizeof pb, at),
                show(sb, sizeof sb, s, v->len));
  default: return type_error(r, v, at, "a number");
  }
}

/* An integer: an integer literal, or a float literal with an integral value
 * (1.0, 1e3), within the range of long. */
static whirl_status get_integer(reader *r, const ynode *v, place at, long *out) {
  int base = 10;
  size_t digits = 0;
  stype t = classify(r, v, &base, &digits);
  char pb[PLACEBUF], sb[SHOWBUF];
  const char *s = scalar_text(r, v);
  if (t == S_INT) {
    errno = 0;
    long x = strtol(s + digits, NULL, base);
    if (errno == ERANGE)
      return FAIL(r, WHIRL_EINVAL, v, "integer %s for %s is out of range",
                  show(sb, sizeof sb, s, v->len), place_str(pb, sizeof pb, at));
    *out = x;
    return WHIRL_OK;
  }
  if (t == S_FLOAT) {
    double x = strtod(s, NULL);
    /* 2^63 bounds long on LP64; the comparison is exact in double. */
    const double lim = -(double)LONG_MIN;
    if (!isfinite(x) || x < -lim || x >= lim)
      return FAIL(r, WHIRL_EINVAL, v, "integer %s for %s is out of range",
                  show(sb, sizeof sb, s, v->len), place_str(pb, sizeof pb, at));
    if (x != floor(x))
      return FAIL(r, WHIRL_EPARSE, v, "expected an integer for %s, got %s",
                  place_str(pb, sizeof pb, at), show(sb, sizeof sb, s, v->len));
    *out = (long)x;
    return WHIRL_OK;
  }
  return type_error(r, v, at, "an integer");
}

/* A string: a quoted or block scalar, or a plain scalar that the core
 * schema does not read as null, boolean or number. */
static whirl_status get_string(reader *r, const ynode *v, place at, const char **text, size_t *len) {
  int base;
  size_t digits;
  stype t = classify(r, v, &base, &digits);
  char pb[PLACEBUF], sb[SHOWBUF];
  if (t != S_STRING) {
    if (v->kind == Y_SCALAR && t != S_NULL) {
      show(sb, sizeof sb, scalar_text(r, v), v->len);
      return FAIL(r, WHIRL_EPARSE, v, "expected a string for %s, got %s %s (quote it: \"%s\")",
                  place_str(pb, sizeof pb, at), stype_name[t], sb, sb);
    }
    return type_error(r, v, at, "a string");
  }
  if (memchr(scalar_text(r, v), '\0', v->len))
    return FAIL(r, WHIRL_EPARSE, v, "%s contains a NUL character", place_str(pb, sizeof pb, at));
  *text = scalar_text(r, v);
  *len = v->len;
  return WHIRL_OK;
}

/* A number, or for `n` > 1 a list of exactly n numbers; when `broadcast`, a
 * single number stands for all n (a uniform rod's `od: 0.05`).  The position
 * of element k goes to slots[k]. */
static whirl_status get_numbers(reader *r, const ynode *v, place at, size_t n, bool broadcast,
                                double *out, whirl_srcpos *slots) {
  whirl_status st;
  if (v->kind == Y_SCALAR && broadcast) {
    if ((st = get_number(r, v, at, &out[0])) != WHIRL_OK) return st;
    for (size_t k = 0; k < n; k++) out[k] = out[0], slots[k] = (whirl_srcpos){v->line, v->col};
    return WHIRL_OK;
  }
  if (v->kind != Y_SEQ || v->len != n) {
    char want[64];
    snprintf(want, sizeof want, "%sa list of %zu numbers", broadcast ? "a number or " : "", n);
    return type_error(r, v, at, want);
  }
  size_t k = 0;
  for (uint32_t c = v->first; c != YNONE; c = r->doc.nodes[c].next, k++) {
    const ynode *e = &r->doc.nodes[c];
    if ((st = get_number(r, e, at, &out[k])) != WHIRL_OK) return st;
    slots[k] = (whirl_srcpos){e->line, e->col};
  }
  return WHIRL_OK;
}

/* ====================================================================== */
/* "did you mean"                                                         */
/* ====================================================================== */

static const char *word_at(const void *set, size_t i);

/* Optimal-string-alignment (restricted Damerau-Levenshtein) distance,
 * ASCII case-insensitive, capped: returns cap + 1 as soon as it must exceed
 * `cap`.  0 means equal but for letter case. */
#define SUGGEST_MAX 2
#define SUGGEST_LEN 64 /* longer words get no suggestion */
static int edit_distance(const char *a, size_t na, const char *b, size_t nb, int cap) {
  if (na > SUGGEST_LEN || nb > SUGGEST_LEN) return cap + 1;
  if ((na > nb ? na - nb : nb - na) > (size_t)cap) return cap + 1;
  int d[SUGGEST_LEN + 1][SUGGEST_LEN + 1];
  for (size_t i = 0; i <= na; i++) d[i][0] = (int)i;
  for (size_t j = 0; j <= nb; j++) d[0][j] = (int)j;
  for (size_t i = 1; i <= na; i++) {
    int row_min = INT_MAX;
    for (size_t j = 1; j <= nb; j++) {
      int ai = tolower((unsigned char)a[i - 1]), bj = tolower((unsigned char)b[j - 1]);
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + (ai != bj) < v) v = d[i - 1][j - 1] + (ai != bj);
      if (i > 1 && j > 1 && ai == tolower((unsigned char)b[j - 2]) &&
          tolower((unsigned char)a[i - 2]) == bj && d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1; /* transposition */
      d[i][j] = v;
      if (v < row_min) row_min = v;
    }
    if (row_min > cap) return cap + 1;
  }
  return d[na][nb];
}

/* The candidate closest to `word` within SUGGEST_MAX edits (first on ties),
 * or NULL.  A candidate that differs only in letter case is always a match;
 * otherwise one is not suggested when every character would have to change
 * ('x' is not a typo of 'm').  name_at(set, i) gives candidate i. */
static const char *suggest(const char *word, size_t len, const void *set, size_t n,
                           const char *(*name_at)(const void *, size_t)) {
  const char *best = NULL;
  int best_d = SUGGEST_MAX + 1;
  for (size_t i = 0; i < n; i++) {
    const char *c = name_at(set, i);
    size_t nc = strlen(c);
    int dist = edit_distance(word, len, c, nc, SUGGEST_MAX);
    if (dist < best_d && (dist == 0 || (size_t)dist < (len > nc ? len : nc))) best = c, best_d = dist;
  }
  return best;
}

const char *whirl_closest_name(const char *word, const char *const *names, size_t n) {
  if (!word || !names) return NULL;
  return suggest(word, strlen(word), names, n, word_at);
}

/* " (did you mean 'x'?)" or "" */
static const char *did_you_mean(char *buf, size_t size, const char *hit) {
  if (hit)
    snprintf(buf, size, " (did you mean '%s'?)", hit);
  else
    buf[0] = '\0';
  return buf;
}

/* ====================================================================== */
/* Tables of the file format                                              */
/* ====================================================================== */

typedef enum fkind {
  F_NUMBER,  /* double */
  F_ENDS,    /* double[2]: one number for both ends, or [start, end] */
  F_INT,     /* int */
  F_LABEL,   /* long: the node's own id */
  F_NAME,    /* char[WHIRL_NAME_MAX] */
  F_NODE,    /* size_t: index of the node with this id */
  F_NODE_TO, /* long: the same, WHIRL_GROUND when the key is absent */
  F_NODES2,  /* size_t[2]: [a, b], both node ids */
  F_MATERIAL, /* size_t: index of the material with this name */
  F_SPEED,   /* double [rad/s]: a number in rad/s, or a string with a unit ("3000rpm") */
  F_BOOL,    /* int 0 or 1: true / false, or the integers 0 / 1 */
  F_NODE_LIST, /* rigid link slaves: a non-empty list of node ids (reader's buffer) */
  F_COEF,    /* bearing coefficient: a number (the double at offset), or a list of numbers over the
                bearing's `speeds` (table index slot - WHIRL_BRG_KXX, malloc'd into the record) */
  F_SPEED_LIST /* bearing `speeds`: a list of speeds (numbers in rad/s or strings with a unit) */
} fkind;

typedef struct field {
  const char *key;
  fkind kind;
  int slot;      /* first source-position slot (F_ENDS, F_NODES2 use two) */
  size_t offset; /* into the section's record */
  bool required;
} field;

/* A material as read: nu is not part of the model (G is derived from it). */
typedef struct material_rec {
  whirl_material mat;
  double nu;
} material_rec;

/* One entry while it is being read; every member starts with the model's
 * struct, so the record's address is the item's address. */
typedef union record {
  material_rec material;
  whirl_node node;
  whirl_rod rod;
  whirl_mass mass;
  struct bearing_rec {
    whirl_bearing b;              /* speeds[] and table[] malloc'd by the reader, freed after adding */
    size_t n_table[WHIRL_BRG_NTABLES]; /* length of each table list as read */
  } bearing;
  whirl_unbalance unbalance;
  whirl_load load;
  struct magnet_rec {
    whirl_magnet_bearing mb;
    char magnetisation[WHIRL_NAME_MAX]; /* "same" or "alternating" */
    char ring_model[WHIRL_NAME_MAX];    /* "circular" or "square" */
  } magnet;
  struct journal_rec {
    whirl_journal_bearing jb;
    char model[WHIRL_NAME_MAX];      /* short | long | finite | seed002_printed */
    char cavitation[WHIRL_NAME_MAX]; /* pi_film | positive_pressure | reynolds */
  } journal;
  whirl_rigid_link link; /* slaves point into the reader's buffer until added */
  whirl_magnetic_control magctl;
  whirl_harmonic_load harmonic;
  whirl_base_motion base;
  whirl_operating operating;
} record;

#define MAT(f) offsetof(material_rec, f)
static const field material_fields[] = {
    {"name", F_NAME, WHIRL_MAT_NAME, MAT(mat.name), true},
    {"E", F_NUMBER, WHIRL_MAT_E, MAT(mat.E), true},
    {"nu", F_NUMBER, WHIRL_MAT_NU, MAT(nu), false},
    {"G", F_NUMBER, WHIRL_MAT_G, MAT(mat.G), false},
    {"rho", F_NUMBER, WHIRL_MAT_RHO, MAT(mat.rho), true},
};
#undef MAT
static const field node_fields[] = {
    {"id", F_LABEL, WHIRL_NODE_ID, offsetof(whirl_node, id), true},
    {"z", F_NUMBER, WHIRL_NODE_Z, offsetof(whirl_node, z), true},
};
static const field rod_fields[] = {
    {"nodes", F_NODES2, WHIRL_ROD_NODE0, offsetof(whirl_rod, node), true},
    {"od", F_ENDS, WHIRL_ROD_OD0, offsetof(whirl_rod, od), true},
    {"id", F_ENDS, WHIRL_ROD_ID0, offsetof(whirl_rod, id), false},
    {"material", F_MATERIAL, WHIRL_ROD_MATERIAL, offsetof(whirl_rod, material), true},
    {"divisions", F_INT, WHIRL_ROD_DIVISIONS, offsetof(whirl_rod, divisions), false},
    {"added_mass", F_NUMBER, WHIRL_ROD_ADDED_MASS, offsetof(whirl_rod, added_mass), false},
    {"shear_coef", F_NUMBER, WHIRL_ROD_SHEAR_COEF, offsetof(whirl_rod, shear_coef), false},
};
static const field mass_fields[] = {
    {"node", F_NODE, WHIRL_MASS_NODE, offsetof(whirl_mass, node), true},
    {"m", F_NUMBER, WHIRL_MASS_M, offsetof(whirl_mass, m), true},
    {"Jt", F_NUMBER, WHIRL_MASS_JT, offsetof(whirl_mass, Jt), false},
    {"Jp", F_NUMBER, WHIRL_MASS_JP, offsetof(whirl_mass, Jp), false},
};
#define BRG(f, S) {#f, F_NUMBER, WHIRL_BRG_##S, offsetof(whirl_bearing, f), false}
#define BRGT(f, S) {#f, F_COEF, WHIRL_BRG_##S, offsetof(whirl_bearing, f), false}
_Static_assert(WHIRL_BRG_CYY - WHIRL_BRG_KXX == WHIRL_BRG_TABLE_CYY - WHIRL_BRG_TABLE_KXX &&
                   WHIRL_BRG_TABLE_KXX == 0,
               "bearing coefficient slots kxx..cyy follow the table order");
static const field bearing_fields[] = {
    {"node", F_NODE, WHIRL_BRG_NODE, offsetof(whirl_bearing, node), true},
    {"to", F_NODE_TO, WHIRL_BRG_TO, offsetof(whirl_bearing, to), false},
    {"speeds", F_SPEED_LIST, WHIRL_BRG_SPEEDS, offsetof(whirl_bearing, speeds), false},
    BRGT(kxx, KXX), BRGT(kxy, KXY), BRGT(kyx, KYX), BRGT(kyy, KYY),
    BRGT(cxx, CXX), BRGT(cxy, CXY), BRGT(cyx, CYX), BRGT(cyy, CYY),
    BRG(kzz, KZZ), BRG(czz, CZZ), BRG(ktt, KTT), BRG(ctt, CTT),
    BRG(ktor, KTOR), BRG(ctor, CTOR),
};
#undef BRG
#undef BRGT
static const field unbalance_fields[] = {
    {"node", F_NODE, WHIRL_UNB_NODE, offsetof(whirl_unbalance, node), true},
    {"me", F_NUMBER, WHIRL_UNB_ME, offsetof(whirl_unbalance, me), true},
    {"phase", F_NUMBER, WHIRL_UNB_PHASE, offsetof(whirl_unbalance, phase), false},
};
#define LOAD(key, S, arr, k) {key, F_NUMBER, WHIRL_LOAD_##S, offsetof(whirl_load, arr) + (k) * sizeof(double), false}
static const field load_fields[] = {
    {"node", F_NODE, WHIRL_LOAD_NODE, offsetof(whirl_load, node), true},
    LOAD("fx", FX, f, 0), LOAD("fy", FY, f, 1), LOAD("fz", FZ, f, 2),
    LOAD("mx", MX, mom, 0), LOAD("my", MY, mom, 1), LOAD("mz", MZ, mom, 2),
};
#undef LOAD
#define MAG(key, kind, S, f, req) {key, kind, WHIRL_MAG_##S, offsetof(struct magnet_rec, f), req}
static const field magnet_fields[] = {
    MAG("node", F_NODE, NODE, mb.node, true),
    MAG("to", F_NODE_TO, TO, mb.to, false),
    MAG("rings", F_INT, RINGS, mb.rings, true),
    MAG("rotor_od", F_NUMBER, ROTOR_OD, mb.rotor_od, true),
    MAG("rotor_id", F_NUMBER, ROTOR_ID, mb.rotor_id, false),
    MAG("rotor_h", F_NUMBER, ROTOR_H, mb.rotor_h, true),
    MAG("stator_od", F_NUMBER, STATOR_OD, mb.stator_od, true),
    MAG("stator_id", F_NUMBER, STATOR_ID, mb.stator_id, false),
    MAG("stator_h", F_NUMBER, STATOR_H, mb.stator_h, true),
    MAG("spacing", F_NUMBER, SPACING, mb.spacing, false),
    MAG("Br", F_NUMBER, BR, mb.Br, true),
    MAG("magnetisation", F_NAME, MAGNETISATION, magnetisation, false),
    MAG("offset", F_NUMBER, OFFSET, mb.offset, true),
    MAG("ring_model", F_NAME, RING_MODEL, ring_model, false),
    MAG("tol", F_NUMBER, TOL, mb.tol, false),
};
#undef MAG
#define JB(key, kind, S, f, req) {key, kind, WHIRL_JB_##S, offsetof(struct journal_rec, f), req}
static const field journal_fields[] = {
    JB("node", F_NODE, NODE, jb.node, true),
    JB("to", F_NODE_TO, TO, jb.to, false),
    JB("model", F_NAME, MODEL, model, true),
    JB("diameter", F_NUMBER, DIAMETER, jb.D, true),     /* [m] */
    JB("length", F_NUMBER, LENGTH, jb.L, true),         /* [m] */
    JB("clearance", F_NUMBER, CLEARANCE, jb.c, true),   /* radial [m] */
    JB("viscosity", F_NUMBER, VISCOSITY, jb.mu, true),  /* dynamic [Pa s] */
    JB("cavitation", F_NAME, CAVITATION, cavitation, false),
    JB("eps_max", F_NUMBER, EPS_MAX, jb.eps_max, false),
    JB("n_theta", F_INT, N_THETA, jb.n_theta, false),
    JB("n_axial", F_INT, N_AXIAL, jb.n_axial, false),
    JB("tol", F_NUMBER, TOL, jb.tol, false),
    JB("feed_at_max_film", F_BOOL, FEED, jb.feed_at_max_film, false),
};
#undef JB
static const field rigid_fields[] = {
    {"master", F_NODE, WHIRL_RL_MASTER, offsetof(whirl_rigid_link, master), true},
    {"slaves", F_NODE_LIST, WHIRL_RL_SLAVES, offsetof(whirl_rigid_link, slaves), true},
};
#define MC(f, S) {#f, F_NUMBER, WHIRL_MC_##S, offsetof(whirl_magnetic_control, f), false}
static const field magctl_fields[] = {
    {"node", F_NODE, WHIRL_MC_NODE, offsetof(whirl_magnetic_control, node), true},
    {"to", F_NODE_TO, WHIRL_MC_TO, offsetof(whirl_magnetic_control, to), false},
    MC(kp, KP), MC(kd, KD), MC(x0, X0), MC(y0, Y0), MC(eta, ETA),
    MC(kz, KZ), MC(beta, BETA), MC(sigma, SIGMA), MC(n, N),
};
#undef MC
#define HL(key, S, f) {key, F_NUMBER, WHIRL_HL_##S, offsetof(whirl_harmonic_load, f), false}
static const field harmonic_fields[] = {
    {"node", F_NODE, WHIRL_HL_NODE, offsetof(whirl_harmonic_load, node), true},
    HL("fx", FX, f[0]), HL("fy", FY, f[1]), HL("fz", FZ, f[2]),
    HL("mx", MX, mom[0]), HL("my", MY, mom[1]), HL("mz", MZ, mom[2]),
    {"freq", F_NUMBER, WHIRL_HL_FREQ, offsetof(whirl_harmonic_load, freq), true}, /* [rad/s] */
    HL("phase", PHASE, phase),
};
#undef HL
#define BASE(key, S, f) {key, F_NUMBER, S, offsetof(whirl_base_motion, f), false}
static const field base_fields[] = {
    BASE("x", WHIRL_BASE_AMP + 0, amp[0]), BASE("y", WHIRL_BASE_AMP + 1, amp[1]),
    BASE("z", WHIRL_BASE_AMP + 2, amp[2]), BASE("tx", WHIRL_BASE_AMP + 3, amp[3]),
    BASE("ty", WHIRL_BASE_AMP + 4, amp[4]), BASE("tz", WHIRL_BASE_AMP + 5, amp[5]),
    BASE("phase_x", WHIRL_BASE_PHASE + 0, phase[0]), BASE("phase_y", WHIRL_BASE_PHASE + 1, phase[1]),
    BASE("phase_z", WHIRL_BASE_PHASE + 2, phase[2]), BASE("phase_tx", WHIRL_BASE_PHASE + 3, phase[3]),
    BASE("phase_ty", WHIRL_BASE_PHASE + 4, phase[4]), BASE("phase_tz", WHIRL_BASE_PHASE + 5, phase[5]),
    {"freq", F_NUMBER, WHIRL_BASE_FREQ, offsetof(whirl_base_motion, freq), true}, /* [rad/s] */
};
#undef BASE
static const field operating_fields[] = {
    {"speed", F_SPEED, WHIRL_OP_SPEED, offsetof(whirl_operating, speed), false},
    {"speed_min", F_SPEED, WHIRL_OP_SPEED_MIN, offsetof(whirl_operating, speed_min), false},
    {"speed_max", F_SPEED, WHIRL_OP_SPEED_MAX, offsetof(whirl_operating, speed_max), false},
};

struct section;
typedef whirl_status (*finish_fn)(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);

typedef struct section {
  whirl_section sec;
  const char *key;  /* top-level key */
  const char *what; /* one entry, for messages */
  const field *fields;
  size_t n_fields;
  size_t pos_offset;       /* of the entry's whirl_srcpos in the record */
  finish_fn finish;        /* rules across fields, may be NULL */
  bool single;             /* a top-level mapping (base_motion), not a list of entries */
} section;

static whirl_status finish_material(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_rod(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_magnet(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_journal(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_magctl(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_base(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_operating(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);
static whirl_status finish_bearing(reader *r, const ynode *map, record *rec, whirl_srcpos *slots);

#define NFIELDS(a) (sizeof(a) / sizeof((a)[0]))
static const section sections[] = {
    {WHIRL_SEC_MATERIAL, "materials", "material", material_fields, NFIELDS(material_fields),
     offsetof(material_rec, mat.pos), finish_material, false},
    {WHIRL_SEC_NODE, "nodes", "node", node_fields, NFIELDS(node_fields), offsetof(whirl_node, pos), NULL, false},
    {WHIRL_SEC_ROD, "rods", "rod", rod_fields, NFIELDS(rod_fields), offsetof(whirl_rod, pos), finish_rod, false},
    {WHIRL_SEC_MASS, "masses", "mass", mass_fields, NFIELDS(mass_fields), offsetof(whirl_mass, pos), NULL, false},
    {WHIRL_SEC_BEARING, "bearings", "bearing", bearing_fields, NFIELDS(bearing_fields),
     offsetof(struct bearing_rec, b.pos), finish_bearing, false},
    {WHIRL_SEC_UNBALANCE, "unbalance", "unbalance", unbalance_fields, NFIELDS(unbalance_fields),
     offsetof(whirl_unbalance, pos), NULL, false},
    {WHIRL_SEC_LOAD, "loads", "load", load_fields, NFIELDS(load_fields), offsetof(whirl_load, pos), NULL, false},
    {WHIRL_SEC_MAGNET, "magnet_bearings", "magnet bearing", magnet_fields, NFIELDS(magnet_fields),
     offsetof(struct magnet_rec, mb.pos), finish_magnet, false},
    {WHIRL_SEC_JOURNAL, "journal_bearings", "journal bearing", journal_fields, NFIELDS(journal_fields),
     offsetof(struct journal_rec, jb.pos), finish_journal, false},
    {WHIRL_SEC_RIGID, "rigid_links", "rigid link", rigid_fields, NFIELDS(rigid_fields),
     offsetof(whirl_rigid_link, pos), NULL, false},
    {WHIRL_SEC_MAGCTL, "magnetic_controls", "magnetic control", magctl_fields, NFIELDS(magctl_fields),
     offsetof(whirl_magnetic_control, pos), finish_magctl, false},
    {WHIRL_SEC_HARMONIC, "harmonic_loads", "harmonic load", harmonic_fields, NFIELDS(harmonic_fields),
     offsetof(whirl_harmonic_load, pos), NULL, false},
    {WHIRL_SEC_BASE, "base_motion", "base motion", base_fields, NFIELDS(base_fields),
     offsetof(whirl_base_motion, pos), finish_base, true},
    {WHIRL_SEC_OPERATING, "operating", "operating", operating_fields, NFIELDS(operating_fields),
     offsetof(whirl_operating, pos), finish_operating, true},
};
#define N_SECTIONS NFIELDS(sections)
#define MAX_FIELDS 32 /* keys per mapping (size of read_entry's keys[], vals[]) */
#define MAX_SLOTS WHIRL_BRG_NSLOTS /* the most slots of any section */
_Static_assert(NFIELDS(bearing_fields) <= MAX_FIELDS && NFIELDS(rod_fields) <= MAX_FIELDS &&
                   NFIELDS(journal_fields) <= MAX_FIELDS && NFIELDS(base_fields) <= MAX_FIELDS,
               "read_entry's keys[] is too small");
_Static_assert((int)WHIRL_ROD_NSLOTS <= (int)MAX_SLOTS && (int)WHIRL_LOAD_NSLOTS <= (int)MAX_SLOTS &&
                   (int)WHIRL_MAT_NSLOTS <= (int)MAX_SLOTS && (int)WHIRL_MASS_NSLOTS <= (int)MAX_SLOTS &&
                   (int)WHIRL_MAG_NSLOTS <= (int)MAX_SLOTS && (int)WHIRL_JB_NSLOTS <= (int)MAX_SLOTS &&
                   (int)WHIRL_MC_NSLOTS <= (int)MAX_SLOTS && (int)WHIRL_HL_NSLOTS <= (int)MAX_SLOTS &&
                   (int)WHIRL_BASE_NSLOTS <= (int)MAX_SLOTS && (int)WHIRL_OP_NSLOTS <= (int)MAX_SLOTS,
               "read_entry's slots[] is too small");

_Static_assert(N_SECTIONS == WHIRL_SEC_COUNT - WHIRL_SEC_MATERIAL, "one row of sections[] per whirl_section");

/* Top-level keys other than the sections. */
enum { TOP_WHIRL, TOP_TITLE, TOP_GRAVITY, TOP_ANALYSES, TOP_FIRST_SECTION };
#define N_TOP (TOP_FIRST_SECTION + N_SECTIONS)
/* sections[] lists the tables in whirl_section order from WHIRL_SEC_MATERIAL. */
#define TOP_OF(sec) ((size_t)TOP_FIRST_SECTION + (size_t)((sec)-WHIRL_SEC_MATERIAL))
static const char *top_key(const void *set, size_t i) {
  (void)set;
  static const char *const keys[TOP_FIRST_SECTION] = {"whirl", "title", "gravity", "analyses"};
  return i < TOP_FIRST_SECTION ? keys[i] : sections[i - TOP_FIRST_SECTION].key;
}
static const char *field_key(const void *set, size_t i) { return ((const field *)set)[i].key; }
static const char *word_at(const void *set, size_t i) { return ((const char *const *)set)[i]; }

/* ====================================================================== */
/* Stage 2: mappings                                                      */
/* ====================================================================== */

/* Whether `key` is the scalar `word` (exactly: scalars may hold NULs). */
static bool key_is(const reader *r, const ynode *key, const char *word) {
  return key->kind == Y_SCALAR && key->len == strlen(word) && strcmp(scalar_text(r, key), word) == 0;
}

/* Check the keys of `map` against a set of n names (name_at(set, k)): each
 * key a scalar, known, and given once.  Then keys[k] and vals[k] are the key
 * and value nodes given for name k, or NULL.  `what` names the mapping in
 * messages ("bearing"), NULL for the top level. */
static whirl_status scan_keys(reader *r, const ynode *map, const char *what, const void *set, size_t n,
                              const char *(*name_at)(const void *, size_t), const ynode **keys,
                              const ynode **vals) {
  char sb[SHOWBUF], hint[64], where[PLACEBUF];
  if (what)
    snprintf(where, sizeof where, " in %s", what);
  else
    where[0] = '\0';
  const char *level = what ? "" : "top-level ";
  for (size_t k = 0; k < n; k++) keys[k] = vals[k] = NULL;
  for (uint32_t c = map->first; c != YNONE;) {
    const ynode *key = &r->doc.nodes[c];
    const ynode *val = &r->doc.nodes[key->next]; /* a mapping's children come in pairs */
    c = val->next;
    if (key->kind != Y_SCALAR)
      return FAIL(r, WHIRL_EPARSE, key, "%skeys%s must be plain names, got %s", level, where,
                  key->kind == Y_SEQ ? "a list" : "a mapping");
    size_t k = 0;
    while (k < n && !key_is(r, key, name_at(set, k))) k++;
    if (k == n) {
      const char *text = scalar_text(r, key);
      return FAIL(r, WHIRL_EPARSE, key, "unknown %skey '%s'%s%s", level, show(sb, sizeof sb, text, key->len),
                  where, did_you_mean(hint, sizeof hint, suggest(text, key->len, set, n, name_at)));
    }
    if (keys[k])
      return FAIL(r, WHIRL_EPARSE, key, "duplicate %skey '%s'%s (first given at line %d, column %d)", level,
                  name_at(set, k), where, keys[k]->line, keys[k]->col);
    keys[k] = key;
    vals[k] = val;
  }
  return WHIRL_OK;
}

/* ====================================================================== */
/* Stage 2: entries                                                       */
/* ====================================================================== */

static whirl_status find_node(reader *r, const ynode *v, place at, size_t *index) {
  long id;
  whirl_status st = get_integer(r, v, at, &id);
  if (st != WHIRL_OK) return st;
  long k = whirl_node_table_find(r->node_table, r->m->n_nodes, id);
  if (k < 0) {
    char pb[PLACEBUF];
    return FAIL(r, WHIRL_EINVAL, v, "%s refers to undefined node %ld", place_str(pb, sizeof pb, at), id);
  }
  *index = (size_t)k;
  return WHIRL_OK;
}

static const char *material_name_at(const void *set, size_t i) {
  return ((const whirl_model *)set)->materials[i].name;
}

static whirl_status find_material(reader *r, const ynode *v, place at, size_t *index) {
  const char *name;
  size_t len;
  whirl_status st = get_string(r, v, at, &name, &len);
  if (st != WHIRL_OK) return st;
  long k = whirl_material_table_find(r->mat_table, r->m->n_materials, name);
  if (k < 0) {
    char pb[PLACEBUF], sb[SHOWBUF], hint[WHIRL_NAME_MAX + 32];
    /* Suggesting costs O(materials); models have a handful. */
    const char *near = r->m->n_materials <= 1000
                           ? suggest(name, len, r->m, r->m->n_materials, material_name_at)
                           : NULL;
    return FAIL(r, WHIRL_EINVAL, v, "%s refers to undefined material '%s'%s", place_str(pb, sizeof pb, at),
                show(sb, sizeof sb, name, len), did_you_mean(hint, sizeof hint, near));
  }
  *index = (size_t)k;
  return WHIRL_OK;
}

/* A speed: a plain number is rad/s; text goes through the one speed parser. */
static whirl_status get_speed(reader *r, const ynode *v, place at, double *out) {
  char pb[PLACEBUF];
  whirl_status st;
  double x;
  if (v->kind == Y_SCALAR && classify(r, v, &(int){0}, &(size_t){0}) == S_STRING) {
    const char *s;
    size_t len;
    whirl_error perr;
    if ((st = get_string(r, v, at, &s, &len)) != WHIRL_OK) return st;
    if (whirl_parse_speed(s, &x, &perr) != WHIRL_OK)
      return FAIL(r, WHIRL_EINVAL, v, "%s: %s", place_str(pb, sizeof pb, at), perr.message);
    if (!isfinite(x))
      return FAIL(r, WHIRL_EINVAL, v, "%s is out of range (too large for a double)", place_str(pb, sizeof pb, at));
  } else if ((st = get_number(r, v, at, &x)) != WHIRL_OK) {
    if (st == WHIRL_EPARSE) return type_error(r, v, at, "a speed (a number in rad/s, or e.g. 3000rpm)");
    return st;
  }
  *out = x;
  return WHIRL_OK;
}

/* Read one value into the record according to its field. */
static whirl_status read_field(reader *r, const field *f, const char *what, const ynode *v, record *rec,
                               whirl_srcpos *slots) {
  char *dst = (char *)rec + f->offset;
  place at = {f->key, what};
  whirl_srcpos here = {v->line, v->col};
  whirl_status st = WHIRL_OK;
  char pb[PLACEBUF];
  switch (f->kind) {
  case F_NUMBER: {
    double x;
    if ((st = get_number(r, v, at, &x)) == WHIRL_OK) memcpy(dst, &x, sizeof x);
    break;
  }
  case F_ENDS: {
    double x[2];
    if ((st = get_numbers(r, v, at, 2, true, x, &slots[f->slot])) == WHIRL_OK) memcpy(dst, x, sizeof x);
    return st;
  }
  case F_INT: {
    long x;
    if ((st = get_integer(r, v, at, &x)) != WHIRL_OK) return st;
    if (x < INT_MIN || x > INT_MAX)
      return FAIL(r, WHIRL_EINVAL, v, "integer %ld for %s is out of range", x, place_str(pb, sizeof pb, at));
    int i = (int)x;
    memcpy(dst, &i, sizeof i);
    break;
  }
  case F_LABEL: {
    long x;
    if ((st = get_integer(r, v, at, &x)) == WHIRL_OK) memcpy(dst, &x, sizeof x);
    break;
  }
  case F_NAME: {
    const char *s;
    size_t len;
    if ((st = get_string(r, v, at, &s, &len)) != WHIRL_OK) return st;
    if (len == 0) return FAIL(r, WHIRL_EINVAL, v, "%s is empty", place_str(pb, sizeof pb, at));
    if (len >= WHIRL_NAME_MAX)
      return FAIL(r, WHIRL_EINVAL, v, "%s is longer than %d bytes", place_str(pb, sizeof pb, at),
                  WHIRL_NAME_MAX - 1);
    memcpy(dst, s, len);
    dst[len] = '\0';
    break;
  }
  case F_NODE:
  case F_MATERIAL: {
    size_t k;
    st = f->kind == F_NODE ? find_node(r, v, at, &k) : find_material(r, v, at, &k);
    if (st == WHIRL_OK) memcpy(dst, &k, sizeof k);
    break;
  }
  case F_NODE_TO: {
    size_t k;
    if ((st = find_node(r, v, at, &k)) == WHIRL_OK) {
      long to = (long)k;
      memcpy(dst, &to, sizeof to);
    }
    break;
  }
  case F_NODES2: {
    if (v->kind != Y_SEQ || v->len != 2) return type_error(r, v, at, "a list of 2 node ids [a, b]");
    size_t k[2], j = 0;
    for (uint32_t c = v->first; c != YNONE; c = r->doc.nodes[c].next, j++) {
      const ynode *e = &r->doc.nodes[c];
      if ((st = find_node(r, e, at, &k[j])) != WHIRL_OK) return st;
      slots[f->slot + (int)j] = (whirl_srcpos){e->line, e->col};
    }
    memcpy(dst, k, sizeof k);
    return WHIRL_OK;
  }
  case F_SPEED: {
    double x;
    if ((st = get_speed(r, v, at, &x)) != WHIRL_OK) return st;
    memcpy(dst, &x, sizeof x);
    break;
  }
  case F_SPEED_LIST:
  case F_COEF: {
    bool speeds = f->kind == F_SPEED_LIST;
    if (!speeds && v->kind != Y_SEQ) {
      double x;
      if ((st = get_number(r, v, at, &x)) != WHIRL_OK) return st; /* (a list is the table form) */
      memcpy(dst, &x, sizeof x);
      break;
    }
    if (v->kind != Y_SEQ) return type_error(r, v, at, "a list of speeds (numbers in rad/s, or e.g. 3000rpm)");
    double *a = malloc((v->len ? v->len : 1) * sizeof *a);
    if (!a) return no_memory(r);
    size_t j = 0;
    for (uint32_t c = v->first; c != YNONE && st == WHIRL_OK; c = r->doc.nodes[c].next, j++) {
      const ynode *e = &r->doc.nodes[c];
      st = speeds ? get_speed(r, e, at, &a[j]) : get_number(r, e, at, &a[j]);
    }
    struct bearing_rec *br = &rec->bearing;
    if (speeds) {
      br->b.speeds = a;
      br->b.n_speeds = v->len;
    } else {
      int k = f->slot - WHIRL_BRG_KXX;
      br->b.table[k] = a;
      br->n_table[k] = v->len;
      memset(dst, 0, sizeof(double)); /* the scalar is unused when the table is given */
    }
    if (st != WHIRL_OK) return st;
    break;
  }
  case F_BOOL: {
    int base;
    size_t digits;
    stype t = classify(r, v, &base, &digits);
    int b;
    if (t == S_BOOL) {
      b = tolower((unsigned char)scalar_text(r, v)[0]) == 't';
    } else if (t == S_INT || t == S_FLOAT) {
      long x;
      if ((st = get_integer(r, v, at, &x)) != WHIRL_OK) return st;
      if (x != 0 && x != 1)
        return FAIL(r, WHIRL_EINVAL, v, "%s must be true or false (or 1 or 0), got %ld", place_str(pb, sizeof pb, at), x);
      b = (int)x;
    } else {
      return type_error(r, v, at, "true or false");
    }
    memcpy(dst, &b, sizeof b);
    break;
  }
  case F_NODE_LIST: {
    /* Node ids into the reader's buffer (the adder copies it), each
     * position appended to the map's slave list. */
    if (v->kind != Y_SEQ) return type_error(r, v, at, "a list of node ids");
    if (v->len == 0) return FAIL(r, WHIRL_EINVAL, v, "%s is empty: list at least one node id", place_str(pb, sizeof pb, at));
    if (!grow((void **)&r->slaves, &r->slaves_cap, v->len, sizeof *r->slaves) ||
        !grow((void **)&r->map.slave_pos, &r->slave_pos_cap, r->map.n_slave_pos + v->len, sizeof(whirl_srcpos)))
      return no_memory(r);
    size_t j = 0;
    for (uint32_t c = v->first; c != YNONE; c = r->doc.nodes[c].next, j++) {
      const ynode *e = &r->doc.nodes[c];
      if ((st = find_node(r, e, at, &r->slaves[j])) != WHIRL_OK) return st;
      r->map.slave_pos[r->map.n_slave_pos + j] = (whirl_srcpos){e->line, e->col};
    }
    r->map.n_slave_pos += j;
    whirl_rigid_link *link = &rec->link;
    link->slaves = r->slaves;
    link->n_slaves = j;
    break;
  }
  }
  if (st == WHIRL_OK) slots[f->slot] = here;
  return st;
}

/* Record the slot positions of the entry just added to section `sec`. */
static whirl_status map_push(reader *r, whirl_section sec, const whirl_srcpos *slots) {
  size_t ns = (size_t)whirl_section_nslots[sec];
  size_t n = r->map.n_entries[sec];
  if (!grow((void **)&r->map.pos[sec], &r->map_cap[sec], (n + 1) * ns, sizeof(whirl_srcpos)))
    return no_memory(r);
  memcpy(&r->map.pos[sec][n * ns], slots, ns * sizeof *slots);
  r->map.n_entries[sec] = n + 1;
  return WHIRL_OK;
}

static whirl_status add_record(reader *r, whirl_section sec, const record *rec) {
  whirl_model *m = r->m;
  whirl_status st = WHIRL_EINTERNAL;
  switch (sec) {
  case WHIRL_SEC_MATERIAL: st = whirl_model_add_material(m, &rec->material.mat, NULL); break;
  case WHIRL_SEC_NODE: st = whirl_model_add_node(m, &rec->node, NULL); break;
  case WHIRL_SEC_ROD: st = whirl_model_add_rod(m, &rec->rod, NULL); break;
  case WHIRL_SEC_MASS: st = whirl_model_add_mass(m, &rec->mass, NULL); break;
  case WHIRL_SEC_BEARING: st = whirl_model_add_bearing(m, &rec->bearing.b, NULL); break;
  case WHIRL_SEC_UNBALANCE: st = whirl_model_add_unbalance(m, &rec->unbalance, NULL); break;
  case WHIRL_SEC_LOAD: st = whirl_model_add_load(m, &rec->load, NULL); break;
  case WHIRL_SEC_MAGNET: st = whirl_model_add_magnet_bearing(m, &rec->magnet.mb, NULL); break;
  case WHIRL_SEC_JOURNAL: st = whirl_model_add_journal_bearing(m, &rec->journal.jb, NULL); break;
  case WHIRL_SEC_RIGID: st = whirl_model_add_rigid_link(m, &rec->link, NULL); break;
  case WHIRL_SEC_MAGCTL: st = whirl_model_add_magnetic_control(m, &rec->magctl, NULL); break;
  case WHIRL_SEC_HARMONIC: st = whirl_model_add_harmonic_load(m, &rec->harmonic, NULL); break;
  case WHIRL_SEC_BASE: m->base_motion = rec->base, st = WHIRL_OK; break;
  case WHIRL_SEC_OPERATING: m->operating = rec->operating, st = WHIRL_OK; break;
  case WHIRL_SEC_TOP:
  case WHIRL_SEC_COUNT: break;
  }
  return st == WHIRL_OK ? WHIRL_OK : no_memory(r);
}

/* Defaults that are not zero. */
static void record_defaults(whirl_section sec, record *rec) {
  memset(rec, 0, sizeof *rec);
  if (sec == WHIRL_SEC_ROD) rec->rod.divisions = 1;
  if (sec == WHIRL_SEC_BEARING) rec->bearing.b.to = WHIRL_GROUND;
  if (sec == WHIRL_SEC_MAGNET) rec->magnet.mb.to = WHIRL_GROUND;
  if (sec == WHIRL_SEC_JOURNAL) rec->journal.jb.to = WHIRL_GROUND;
  if (sec == WHIRL_SEC_MAGCTL) {
    rec->magctl.to = WHIRL_GROUND;
    rec->magctl.eta = 1.0; /* pure PD bearing: no hysteresis states */
    rec->magctl.n = 1.0;
  }
}

/* The reader's own arrays of a record (the adders copy them). */
static void record_release(whirl_section sec, record *rec) {
  if (sec != WHIRL_SEC_BEARING) return;
  free(rec->bearing.b.speeds);
  rec->bearing.b.speeds = NULL;
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
    free(rec->bearing.b.table[k]);
    rec->bearing.b.table[k] = NULL;
  }
}

/* One mapping entry of a section: keys checked against the field table
 * (unknown, repeated), values read and required keys demanded in table
 * order, cross-field rules applied, then the item and its field positions
 * appended to the model. */
static whirl_status read_entry(reader *r, const section *s, const ynode *map) {
  if (map->kind != Y_MAP) {
    char want[64];
    if (s->single)
      snprintf(want, sizeof want, "a mapping (key: value)");
    else
      snprintf(want, sizeof want, "a mapping (one %s)", s->what);
    place at = {s->key, NULL};
    return type_error(r, map, at, want);
  }
  record rec;
  record_defaults(s->sec, &rec);
  whirl_srcpos entry = {map->line, map->col};
  memcpy((char *)&rec + s->pos_offset, &entry, sizeof entry);
  whirl_srcpos slots[MAX_SLOTS] = {{0, 0}};
  const ynode *keys[MAX_FIELDS], *vals[MAX_FIELDS];
  whirl_status st = scan_keys(r, map, s->what, s->fields, s->n_fields, field_key, keys, vals);
  if (st != WHIRL_OK) return st;
  for (size_t f = 0; f < s->n_fields; f++) {
    if (vals[f]) {
      if ((st = read_field(r, &s->fields[f], s->what, vals[f], &rec, slots)) != WHIRL_OK) goto out;
    } else if (s->fields[f].required) {
      st = FAIL(r, WHIRL_EPARSE, map, "missing required key '%s' in %s", s->fields[f].key, s->what);
      goto out;
    }
  }
  if (s->finish && (st = s->finish(r, map, &rec, slots)) != WHIRL_OK) goto out;
  if ((st = add_record(r, s->sec, &rec)) != WHIRL_OK) goto out;
  st = map_push(r, s->sec, slots);
out:
  record_release(s->sec, &rec);
  return st;
}

/* Exactly one of nu and G; G = E / (2 (1 + nu)) for an isotropic solid. */
/* The two keyword fields of a magnet bearing. */
static whirl_status finish_magnet(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  struct magnet_rec *mr = &rec->magnet;
  static const char *const patterns[] = {"same", "alternating"};
  static const char *const models[] = {"circular", "square"};
  const struct {
    const char *value;
    const char *const *words;
    int *dst;
    int slot;
    const char *key;
  } kw[] = {{mr->magnetisation, patterns, &mr->mb.alternating, WHIRL_MAG_MAGNETISATION, "magnetisation"},
            {mr->ring_model, models, &mr->mb.ring_model, WHIRL_MAG_RING_MODEL, "ring_model"}};
  for (size_t k = 0; k < sizeof kw / sizeof kw[0]; k++) {
    *kw[k].dst = 0; /* default: the first word */
    if (slots[kw[k].slot].line == 0) continue;
    if (strcmp(kw[k].value, kw[k].words[0]) == 0) continue;
    if (strcmp(kw[k].value, kw[k].words[1]) == 0) {
      *kw[k].dst = 1;
      continue;
    }
    return fail_at(r, WHIRL_EPARSE, slots[kw[k].slot].line, slots[kw[k].slot].col,
                   "%s must be '%s' or '%s', not '%s'", kw[k].key, kw[k].words[0], kw[k].words[1], kw[k].value);
  }
  return WHIRL_OK;
}

static whirl_status finish_material(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  material_rec *mr = &rec->material;
  bool has_nu = slots[WHIRL_MAT_NU].line > 0, has_G = slots[WHIRL_MAT_G].line > 0;
  if (has_nu && has_G)
    return fail_at(r, WHIRL_EPARSE, slots[WHIRL_MAT_G].line, slots[WHIRL_MAT_G].col,
                   "material '%s' gives both 'nu' and 'G'; give exactly one (G = E / (2 (1 + nu)))",
                   mr->mat.name);
  if (!has_nu && !has_G)
    return FAIL(r, WHIRL_EPARSE, map, "missing required key 'nu' or 'G' in material (give exactly one)");
  if (has_nu) {
    /* The bounds of an isotropic solid: K > 0 needs nu < 1/2, G > 0 needs nu > -1. */
    if (!(mr->nu > -1.0 && mr->nu < 0.5))
      return fail_at(r, WHIRL_EINVAL, slots[WHIRL_MAT_NU].line, slots[WHIRL_MAT_NU].col,
                     "Poisson's ratio nu = %g must be in (-1, 0.5)", mr->nu);
    mr->mat.G = mr->mat.E / (2.0 * (1.0 + mr->nu));
    slots[WHIRL_MAT_G] = slots[WHIRL_MAT_NU]; /* problems with G are problems with nu */
  }
  return WHIRL_OK;
}

/* Store the rod so that z increases from node[0] to node[1], swapping the
 * end values (and their positions) when the file lists them the other way. */
static whirl_status finish_rod(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  whirl_rod *rod = &rec->rod;
  if (r->m->nodes[rod->node[0]].z <= r->m->nodes[rod->node[1]].z) return WHIRL_OK;
  static const int pairs[][2] = {{WHIRL_ROD_NODE0, WHIRL_ROD_NODE1},
                                 {WHIRL_ROD_OD0, WHIRL_ROD_OD1},
                                 {WHIRL_ROD_ID0, WHIRL_ROD_ID1}};
  size_t tn = rod->node[0];
  rod->node[0] = rod->node[1], rod->node[1] = tn;
  double t = rod->od[0];
  rod->od[0] = rod->od[1], rod->od[1] = t;
  t = rod->id[0];
  rod->id[0] = rod->id[1], rod->id[1] = t;
  for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
    whirl_srcpos p = slots[pairs[k][0]];
    slots[pairs[k][0]] = slots[pairs[k][1]];
    slots[pairs[k][1]] = p;
  }
  return WHIRL_OK;
}

/* A keyword field: the index of `value` in words[0..n), or an error at
 * the field listing the words (with a suggestion).  Absent: *out = 0, the
 * first word being the default. */
static whirl_status keyword(reader *r, const whirl_srcpos *slots, int slot, const char *key, const char *value,
                            const char *const *words, size_t n, int *out) {
  *out = 0;
  if (slots[slot].line == 0) return WHIRL_OK;
  for (size_t k = 0; k < n; k++)
    if (strcmp(value, words[k]) == 0) {
      *out = (int)k;
      return WHIRL_OK;
    }
  char list[160] = "", sb[SHOWBUF], hint[64];
  for (size_t k = 0; k < n; k++) {
    size_t o = strlen(list);
    snprintf(list + o, sizeof list - o, "%s'%s'", k == 0 ? "" : k + 1 == n ? " or " : ", ", words[k]);
  }
  return fail_at(r, WHIRL_EPARSE, slots[slot].line, slots[slot].col, "%s must be %s, not '%s'%s", key, list,
                 show(sb, sizeof sb, value, strlen(value)),
                 did_you_mean(hint, sizeof hint, suggest(value, strlen(value), words, n, word_at)));
}

/* Film model and region by name (the order of WHIRL_JOURNAL_* and
 * WHIRL_CAV_*). */
static whirl_status finish_journal(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  static const char *const models[] = {"short", "long", "finite", "seed002_printed"};
  static const char *const cavs[] = {"pi_film", "positive_pressure", "reynolds"};
  struct journal_rec *jr = &rec->journal;
  whirl_status st = keyword(r, slots, WHIRL_JB_MODEL, "model", jr->model, models, NFIELDS(models), &jr->jb.model);
  if (st == WHIRL_OK)
    st = keyword(r, slots, WHIRL_JB_CAVITATION, "cavitation", jr->cavitation, cavs, NFIELDS(cavs), &jr->jb.cavitation);
  return st;
}

/* The Bouc-Wen part (eta < 1) has no meaningful default slope: kz must be
 * written.  Checked here because only the reader knows what was written;
 * an out-of-range eta is left to validate.c. */
static whirl_status finish_magctl(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  const whirl_magnetic_control *mc = &rec->magctl;
  if (mc->eta >= 0.0 && mc->eta < 1.0 && slots[WHIRL_MC_KZ].line == 0)
    return fail_at(r, WHIRL_EPARSE, slots[WHIRL_MC_ETA].line, slots[WHIRL_MC_ETA].col,
                   "missing key 'kz' in magnetic control: eta = %g < 1 adds the Bouc-Wen hysteresis, "
                   "whose initial slope kz [N/m] must be given", mc->eta);
  return WHIRL_OK;
}

static whirl_status finish_base(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)r, (void)map, (void)slots;
  rec->base.present = 1;
  return WHIRL_OK;
}

/* A range needs its upper end; a lower end alone is a forgotten key. */
static whirl_status finish_operating(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  rec->operating.present = 1;
  if (slots[WHIRL_OP_SPEED_MIN].line > 0 && slots[WHIRL_OP_SPEED_MAX].line == 0)
    return fail_at(r, WHIRL_EPARSE, slots[WHIRL_OP_SPEED_MIN].line, slots[WHIRL_OP_SPEED_MIN].col,
                   "'speed_min' in operating needs 'speed_max' (the operating speed range)");
  return WHIRL_OK;
}

/* Speed tables: every coefficient list needs `speeds` and its length, and
 * `speeds` needs a list to go with.  The range rules (at least 2 points,
 * strictly increasing, finite) are validate.c's, shared with programmatic
 * models. */
static whirl_status finish_bearing(reader *r, const ynode *map, record *rec, whirl_srcpos *slots) {
  (void)map;
  struct bearing_rec *br = &rec->bearing;
  int any = 0;
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
    if (!br->b.table[k]) continue;
    any = 1;
    const whirl_srcpos *p = &slots[WHIRL_BRG_KXX + k];
    if (!br->b.speeds)
      return fail_at(r, WHIRL_EPARSE, p->line, p->col,
                     "'%s' in bearing is a table over speed: give 'speeds' (rad/s, or e.g. [1000rpm, 2000rpm]) "
                     "with as many values",
                     whirl_bearing_table_name(k));
    if (br->n_table[k] != br->b.n_speeds)
      return fail_at(r, WHIRL_EINVAL, p->line, p->col, "'%s' in bearing has %zu values but 'speeds' has %zu",
                     whirl_bearing_table_name(k), br->n_table[k], br->b.n_speeds);
  }
  if (br->b.speeds && br->b.n_speeds == 0)
    return fail_at(r, WHIRL_EINVAL, slots[WHIRL_BRG_SPEEDS].line, slots[WHIRL_BRG_SPEEDS].col,
                   "'speeds' in bearing is empty: a table needs at least 2 points");
  if (br->b.speeds && !any)
    return fail_at(r, WHIRL_EPARSE, slots[WHIRL_BRG_SPEEDS].line, slots[WHIRL_BRG_SPEEDS].col,
                   "'speeds' in bearing without a coefficient table: give kxx, ..., cyy as lists over the speeds");
  return WHIRL_OK;
}

/* A section's list, entry by entry; then the lookup table it provides. */
static whirl_status read_section(reader *r, const section *s, const ynode *list) {
  whirl_status st;
  if (list && s->single) {
    if ((st = read_entry(r, s, list)) != WHIRL_OK) return st;
  } else if (list) {
    if (list->kind != Y_SEQ) {
      char want[64];
      snprintf(want, sizeof want, "a list of %s entries", s->what);
      place at = {s->key, NULL};
      return type_error(r, list, at, want);
    }
    for (uint32_t c = list->first; c != YNONE; c = r->doc.nodes[c].next)
      if ((st = read_entry(r, s, &r->doc.nodes[c])) != WHIRL_OK) return st;
  }
  if (s->sec == WHIRL_SEC_NODE) return whirl_node_table(r->m, &r->map, &r->node_table, r->err);
  if (s->sec == WHIRL_SEC_MATERIAL) return whirl_material_table(r->m, &r->map, &r->mat_table, r->err);
  return WHIRL_OK;
}

/* ====================================================================== */
/* Stage 2: analyses                                                      */
/* ====================================================================== */

/* `analyses:` is not a table of numbers: each entry names a command and
 * carries its command-line options as text, so it has its own reader.  The
 * rules on the values (known command, name syntax, unique names) are
 * validate.c's; here only shapes and types. */

static const char *const analysis_keys[] = {"name", "command", "options"};
enum { AN_NAME, AN_COMMAND, AN_OPTIONS, AN_NKEYS };

static char *dup_text(const char *s, size_t len) {
  char *d = malloc(len + 1);
  if (d) memcpy(d, s, len), d[len] = '\0';
  return d;
}

/* A name-like string value (command, name) into buf[WHIRL_NAME_MAX]. */
static whirl_status get_word(reader *r, const ynode *v, place at, char *buf) {
  const char *s;
  size_t len;
  char pb[PLACEBUF];
  whirl_status st = get_string(r, v, at, &s, &len);
  if (st != WHIRL_OK) return st;
  if (len == 0) return FAIL(r, WHIRL_EINVAL, v, "%s is empty", place_str(pb, sizeof pb, at));
  if (len >= WHIRL_NAME_MAX)
    return FAIL(r, WHIRL_EINVAL, v, "%s is longer than %d bytes", place_str(pb, sizeof pb, at), WHIRL_NAME_MAX - 1);
  memcpy(buf, s, len + 1);
  return WHIRL_OK;
}

/* The command-line text of one option value: a scalar as written (numbers
 * keep their spelling: 1e-8 stays 1e-8), a boolean as a flag, a list of
 * scalars joined with ',' (the CLI's way of giving several values). */
static whirl_status option_value(reader *r, const ynode *v, place at, whirl_analysis_option *o) {
  char pb[PLACEBUF];
  int base;
  size_t digits;
  stype t = classify(r, v, &base, &digits);
  if (t == S_MAP) return type_error(r, v, at, "a value (text, a number, true for a flag, or a list of values)");
  if (t == S_NULL)
    return FAIL(r, WHIRL_EPARSE, v, "%s has no value: give one (or true for a flag)", place_str(pb, sizeof pb, at));
  if (t == S_BOOL) {
    o->flag = 1;
    o->value = dup_text(tolower((unsigned char)scalar_text(r, v)[0]) == 't' ? "true" : "false", 5);
    return o->value ? WHIRL_OK : no_memory(r);
  }
  if (t != S_LIST) {
    if (memchr(scalar_text(r, v), '\0', v->len))
      return FAIL(r, WHIRL_EPARSE, v, "%s contains a NUL character", place_str(pb, sizeof pb, at));
    o->value = dup_text(scalar_text(r, v), v->len);
    return o->value ? WHIRL_OK : no_memory(r);
  }
  if (v->len == 0) return FAIL(r, WHIRL_EINVAL, v, "%s is an empty list", place_str(pb, sizeof pb, at));
  size_t total = 0;
  for (uint32_t c = v->first; c != YNONE; c = r->doc.nodes[c].next) {
    const ynode *e = &r->doc.nodes[c];
    stype te = classify(r, e, &base, &digits);
    if (te == S_LIST || te == S_MAP || te == S_NULL || te == S_BOOL)
      return type_error(r, e, at, "text or a number in the list");
    if (memchr(scalar_text(r, e), '\0', e->len))
      return FAIL(r, WHIRL_EPARSE, e, "%s contains a NUL character", place_str(pb, sizeof pb, at));
    total += e->len + 1;
  }
  char *buf = malloc(total);
  if (!buf) return no_memory(r);
  size_t o2 = 0;
  for (uint32_t c = v->first; c != YNONE; c = r->doc.nodes[c].next) {
    const ynode *e = &r->doc.nodes[c];
    if (o2) buf[o2++] = ',';
    memcpy(buf + o2, scalar_text(r, e), e->len);
    o2 += e->len;
  }
  buf[o2] = '\0';
  o->value = buf;
  return WHIRL_OK;
}

static void options_free(whirl_analysis_option *opts, size_t n) {
  for (size_t k = 0; k < n; k++) free(opts[k].key), free(opts[k].value);
  free(opts);
}

/* The `options:` mapping of analysis `a` into a->options (malloc'd). */
static whirl_status read_options(reader *r, const ynode *map, whirl_analysis *a) {
  char sb[SHOWBUF], what[WHIRL_NAME_MAX + 40];
  snprintf(what, sizeof what, "the options of analysis '%s'", a->name);
  if (map->kind != Y_MAP)
    return type_error(r, map, (place){"options", "analysis"}, "a mapping of option: value (the command's long options without '--')");
  size_t n = map->len / 2;
  if (n > WHIRL_ANALYSIS_OPTIONS_MAX)
    return FAIL(r, WHIRL_ELIMIT, map, "more than %d options in analysis '%s'", WHIRL_ANALYSIS_OPTIONS_MAX, a->name);
  whirl_analysis_option *opts = calloc(n ? n : 1, sizeof *opts);
  if (!opts) return no_memory(r);
  size_t k = 0;
  whirl_status st = WHIRL_OK;
  for (uint32_t c = map->first; c != YNONE && st == WHIRL_OK; k++) {
    const ynode *key = &r->doc.nodes[c];
    const ynode *val = &r->doc.nodes[key->next];
    c = val->next;
    if (key->kind != Y_SCALAR) {
      st = FAIL(r, WHIRL_EPARSE, key, "option names in analysis '%s' must be plain names, got %s", a->name,
                key->kind == Y_SEQ ? "a list" : "a mapping");
      break;
    }
    const char *s;
    size_t len;
    if ((st = get_string(r, key, (place){"option name", what}, &s, &len)) != WHIRL_OK) break;
    bool ok = len > 0 && len < WHIRL_NAME_MAX;
    for (size_t i = 0; ok && i < len; i++) ok = isalnum((unsigned char)s[i]) || s[i] == '-' || s[i] == '_';
    if (ok && s[0] == '-') {
      size_t d = 0;
      while (d < len && s[d] == '-') d++;
      st = FAIL(r, WHIRL_EPARSE, key, "option '%s' in analysis '%s': write option names without the leading '--' ('%s')",
                show(sb, sizeof sb, s, len), a->name, d < len ? s + d : "");
      break;
    }
    if (!ok) {
      st = FAIL(r, WHIRL_EPARSE, key, "'%s' in analysis '%s' is not an option name (letters, digits and '-')",
                show(sb, sizeof sb, s, len), a->name);
      break;
    }
    for (size_t p = 0; p < k; p++)
      if (strcmp(opts[p].key, s) == 0) {
        st = FAIL(r, WHIRL_EPARSE, key, "duplicate option '%s' in analysis '%s' (first given at line %d, column %d)", s,
                  a->name, opts[p].key_pos.line, opts[p].key_pos.col);
        break;
      }
    if (st != WHIRL_OK) break;
    opts[k].key_pos = (whirl_srcpos){key->line, key->col};
    opts[k].value_pos = (whirl_srcpos){val->line, val->col};
    if (!(opts[k].key = dup_text(s, len))) {
      st = no_memory(r);
      break;
    }
    char at_key[WHIRL_NAME_MAX];
    memcpy(at_key, s, len + 1);
    char pb[PLACEBUF];
    if (val->kind == Y_SCALAR && classify(r, val, &(int){0}, &(size_t){0}) == S_NULL) /* `speed0:` alone */
      st = FAIL(r, WHIRL_EPARSE, key, "%s has no value: give one (or true for a flag)",
                place_str(pb, sizeof pb, (place){at_key, what}));
    else
      st = option_value(r, val, (place){at_key, what}, &opts[k]);
  }
  if (st != WHIRL_OK) {
    options_free(opts, n);
    return st;
  }
  a->options = opts;
  a->n_options = n;
  return WHIRL_OK;
}

static whirl_status read_analyses(reader *r, const ynode *list) {
  if (list->kind != Y_SEQ) return type_error(r, list, (place){"analyses", NULL}, "a list of analysis entries");
  if (list->len > WHIRL_ANALYSIS_MAX)
    return FAIL(r, WHIRL_ELIMIT, list, "more than %d analyses", WHIRL_ANALYSIS_MAX);
  size_t index = 0;
  for (uint32_t c = list->first; c != YNONE; c = r->doc.nodes[c].next, index++) {
    const ynode *map = &r->doc.nodes[c];
    if (map->kind != Y_MAP) return type_error(r, map, (place){"analyses", NULL}, "a mapping (one analysis)");
    const ynode *keys[AN_NKEYS], *vals[AN_NKEYS];
    whirl_status st = scan_keys(r, map, "analysis", analysis_keys, AN_NKEYS, word_at, keys, vals);
    if (st != WHIRL_OK) return st;
    whirl_analysis a;
    memset(&a, 0, sizeof a);
    a.pos = (whirl_srcpos){map->line, map->col};
    if (!vals[AN_COMMAND])
      return FAIL(r, WHIRL_EPARSE, map, "missing required key 'command' in analysis (modal, transient, sweep, ...)");
    if ((st = get_word(r, vals[AN_COMMAND], (place){"command", "analysis"}, a.command)) != WHIRL_OK) return st;
    a.command_pos = (whirl_srcpos){vals[AN_COMMAND]->line, vals[AN_COMMAND]->col};
    if (vals[AN_NAME]) {
      if ((st = get_word(r, vals[AN_NAME], (place){"name", "analysis"}, a.name)) != WHIRL_OK) return st;
      a.name_pos = (whirl_srcpos){vals[AN_NAME]->line, vals[AN_NAME]->col};
    } else {
      snprintf(a.name, sizeof a.name, "%.40s-%zu", a.command, index + 1);
      a.name_pos = a.pos;
    }
    if (vals[AN_OPTIONS] && (st = read_options(r, vals[AN_OPTIONS], &a)) != WHIRL_OK) return st;
    st = whirl_model_add_analysis(r->m, &a, NULL);
    options_free(a.options, a.n_options);
    if (st != WHIRL_OK) return no_memory(r);
  }
  return WHIRL_OK;
}

/* ====================================================================== */
/* Stage 2: the top level                                                 */
/* ====================================================================== */

static whirl_status read_top(reader *r) {
  const ynode *root = &r->doc.nodes[0]; /* a mapping: see root_check */
  whirl_status st;

  /* The version first: a newer file may well have keys this reader does
   * not know, and "unsupported version" is then the useful message. */
  const ynode *version = NULL;
  for (uint32_t c = root->first; c != YNONE && !version; c = r->doc.nodes[r->doc.nodes[c].next].next)
    if (key_is(r, &r->doc.nodes[c], "whirl")) version = &r->doc.nodes[r->doc.nodes[c].next];
  if (!version)
    return FAIL(r, WHIRL_EPARSE, root,
                "missing required key 'whirl' (the format version; a model starts with 'whirl: %d')",
                WHIRL_FORMAT_VERSION);
  long v;
  if ((st = get_integer(r, version, (place){"whirl", NULL}, &v)) != WHIRL_OK) return st;
  whirl_srcpos vpos = {version->line, version->col};
  if ((st = whirl_check_version(r->m, v, vpos, r->err)) != WHIRL_OK) return st;
  r->m->version = (int)v;
  r->map.pos[WHIRL_SEC_TOP][WHIRL_TOP_VERSION] = vpos;

  /* Every key known and given once. */
  const ynode *keyn[N_TOP], *val[N_TOP];
  if ((st = scan_keys(r, root, NULL, NULL, N_TOP, top_key, keyn, val)) != WHIRL_OK) return st;

  if (val[TOP_TITLE]) {
    const char *s;
    size_t len;
    if ((st = get_string(r, val[TOP_TITLE], (place){"title", NULL}, &s, &len)) != WHIRL_OK) return st;
    if (!(r->m->title = malloc(len + 1))) return no_memory(r);
    memcpy(r->m->title, s, len);
    r->m->title[len] = '\0';
  }
  if (val[TOP_GRAVITY]) {
    const ynode *g = val[TOP_GRAVITY];
    st = get_numbers(r, g, (place){"gravity", NULL}, 3, false, r->m->gravity,
                     &r->map.pos[WHIRL_SEC_TOP][WHIRL_TOP_GX]);
    if (st != WHIRL_OK) return st;
    r->m->gravity_pos = (whirl_srcpos){g->line, g->col};
  }
  if (!val[TOP_OF(WHIRL_SEC_NODE)])
    return FAIL(r, WHIRL_EPARSE, root, "missing required key 'nodes' (a model needs at least one node)");
  for (size_t k = 0; k < N_SECTIONS; k++)
    if ((st = read_section(r, &sections[k], val[TOP_FIRST_SECTION + k])) != WHIRL_OK) return st;
  if (r->m->n_nodes == 0)
    return FAIL(r, WHIRL_EINVAL, val[TOP_OF(WHIRL_SEC_NODE)], "'nodes' is empty: a model needs at least one node");
  if (val[TOP_ANALYSES]) return read_analyses(r, val[TOP_ANALYSES]);
  return WHIRL_OK;
}

/* ====================================================================== */
/* Entry points                                                           */
/* ====================================================================== */

static void reader_free(reader *r) {
  ydoc_free(&r->doc);
  for (int s = 0; s < WHIRL_SEC_COUNT; s++) free(r->map.pos[s]);
  free(r->node_table);
  free(r->mat_table);
  free(r->slaves);
  free(r->map.slave_pos);
}

whirl_status whirl_model_parse(const char *text, size_t len, const char *name, whirl_model **out,
                               whirl_error *err) {
  whirl_error_clear(err);
  if (!name) name = "<memory>";
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, name, 0, 0, "no output model pointer");
  *out = NULL;
  if (!text && len > 0) return whirl_error_set(err, WHIRL_EINVAL, name, 0, 0, "no input text");
  if (!text) text = "";
  if (len > WHIRL_MODEL_MAX_BYTES)
    return whirl_error_set(err, WHIRL_ELIMIT, name, 0, 0,
                           "model is %zu bytes, larger than the limit of %u bytes (16 MiB)", len,
                           WHIRL_MODEL_MAX_BYTES);
  reader r = {.name = name, .input = text, .input_len = len, .err = err};
  whirl_status st;
  const char *nul = memchr(text, '\0', len);
  if (nul) {
    int line, col;
    offset_pos(text, len, (size_t)(nul - text), &line, &col);
    return fail_at(&r, WHIRL_EPARSE, line, col,
                   "NUL byte in the file (binary data, or UTF-16? the file must be UTF-8 text)");
  }
  if (!(r.m = whirl_model_new(name))) return no_memory(&r);
  if (!(r.map.pos[WHIRL_SEC_TOP] = calloc(WHIRL_TOP_NSLOTS, sizeof(whirl_srcpos)))) {
    st = no_memory(&r);
    goto done;
  }
  r.map.n_entries[WHIRL_SEC_TOP] = 1;
  if ((st = build_tree(&r)) != WHIRL_OK) goto done;
  if ((st = read_top(&r)) != WHIRL_OK) goto done;
  st = whirl_model_check(r.m, &r.map, err);
done:
  reader_free(&r);
  if (st != WHIRL_OK) {
    whirl_model_free(r.m);
    return st;
  }
  *out = r.m;
  return WHIRL_OK;
}

whirl_status whirl_model_load(const char *path, whirl_model **out, whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, path, 0, 0, "no output model pointer");
  *out = NULL;
  if (!path) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no model file name");
  FILE *fp = fopen(path, "rb");
  if (!fp) return whirl_error_set(err, WHIRL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
  /* Read at most one byte past the limit, so that /dev/zero or a growing
   * file cannot make us read (or allocate) without bound. */
  size_t cap = 0, len = 0;
  char *buf = NULL;
  whirl_status st = WHIRL_OK;
  for (;;) {
    if (len == cap) {
      size_t ncap = cap ? cap * 2 : 65536;
      if (ncap > (size_t)WHIRL_MODEL_MAX_BYTES + 1) ncap = (size_t)WHIRL_MODEL_MAX_BYTES + 1;
      if (ncap == cap) {
        st = whirl_error_set(err, WHIRL_ELIMIT, path, 0, 0,
                             "file is larger than the limit of %u bytes (16 MiB)", WHIRL_MODEL_MAX_BYTES);
        break;
      }
      char *nb = realloc(buf, ncap);
      if (!nb) {
        st = whirl_error_set(err, WHIRL_ENOMEM, path, 0, 0, "out of memory reading the file");
        break;
      }
      buf = nb, cap = ncap;
    }
    size_t got = fread(buf + len, 1, cap - len, fp);
    len += got;
    if (got == 0) {
      if (ferror(fp)) st = whirl_error_set(err, WHIRL_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
      break;
    }
  }
  fclose(fp);
  if (st == WHIRL_OK) st = whirl_model_parse(buf, len, path, out, err);
  free(buf);
  return st;
}

/* ====================================================================== */
/* Parameter access by file path (whirl_model_set_number / _get_number)   */
/* ====================================================================== */

/* A path names a value by the keys of the file, so the same tables that read
 * the file resolve it: "<section>[<entry>].<key>" for a list section,
 * "<section>.<key>" for a mapping section, "gravity[<k>]" at the top level,
 * and "<key>[<k>]" for one end of a two-ended field (a tapered rod's
 * "rods[0].od[1]").  Entry and list indexes are 0-based.  Values are SI. */

#define PATH_WORD 64 /* longest section or key name in a path */

typedef struct ppath {
  char sec[PATH_WORD];
  long idx; /* -1: none given */
  char key[PATH_WORD];
  long sub; /* -1: none given */
} ppath;

static whirl_status param_fail(whirl_error *err, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static whirl_status param_fail(whirl_error *err, const char *path, const char *fmt, ...) {
  char msg[WHIRL_ERROR_MSG_MAX], sb[SHOWBUF];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "parameter '%s': %s",
                         show(sb, sizeof sb, path, strlen(path)), msg);
}

/* A name [A-Za-z0-9_]+ at *p into buf; false when empty or too long. */
static bool path_word(const char **p, char *buf) {
  size_t n = 0;
  while (isalnum((unsigned char)**p) || **p == '_') {
    if (n + 1 >= PATH_WORD) return false;
    buf[n++] = *(*p)++;
  }
  buf[n] = '\0';
  return n > 0;
}

/* An optional "[digits]" at *p: *out = -1 when absent.  Indexes beyond
 * LONG_MAX / 10 are simply out of range for any model. */
static bool path_index(const char **p, long *out) {
  *out = -1;
  if (**p != '[') return true;
  (*p)++;
  long v = 0;
  if (!isdigit((unsigned char)**p)) return false;
  while (isdigit((unsigned char)**p)) {
    if (v > LONG_MAX / 10 - 1) v = LONG_MAX / 10 - 1; /* saturate: reported as out of range */
    v = v * 10 + (*(*p)++ - '0');
  }
  if (*(*p)++ != ']') return false;
  *out = v;
  return true;
}

static bool path_split(const char *path, ppath *pp) {
  const char *p = path;
  pp->key[0] = '\0';
  pp->sub = -1;
  if (!path_word(&p, pp->sec) || !path_index(&p, &pp->idx)) return false;
  if (*p == '.') {
    p++;
    if (!path_word(&p, pp->key) || !path_index(&p, &pp->sub)) return false;
  }
  return *p == '\0';
}

/* The storage of one numeric value a path names, and how to convert. */
typedef enum pkind { P_DOUBLE, P_INT, P_BOOL, P_NU } pkind;
typedef struct ptarget {
  char *addr;   /* double or int; for P_NU the material */
  pkind kind;
  int pair;     /* F_ENDS without an end index: both ends (addr is the first) */
  int *present; /* a mapping section's `present` flag, set by a successful set; else NULL */
} ptarget;

/* The struct of a mapping section in the model, and its size. */
static char *single_entry(const whirl_model *m, whirl_section sec, size_t *size) {
  switch (sec) {
  case WHIRL_SEC_BASE: *size = sizeof m->base_motion; return (char *)&m->base_motion;
  case WHIRL_SEC_OPERATING: *size = sizeof m->operating; return (char *)&m->operating;
  default: *size = 0; return NULL;
  }
}

static whirl_status path_resolve(const whirl_model *m, const char *path, ptarget *t, bool for_set,
                                 whirl_error *err) {
  ppath pp;
  char hint[PATH_WORD + 32];
  if (!path) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no parameter path given");
  if (!m) return param_fail(err, path, "no model");
  if (!path_split(path, &pp))
    return param_fail(err, path, "malformed path: write e.g. 'masses[0].m', 'base_motion.y' or 'gravity[1]'");
  memset(t, 0, sizeof *t);
  if (strcmp(pp.sec, "gravity") == 0) {
    if (pp.key[0]) return param_fail(err, path, "'gravity' is a list of 3 numbers: write 'gravity[0]' to 'gravity[2]'");
    if (pp.idx < 0 || pp.idx > 2)
      return param_fail(err, path, "'gravity' has 3 components: write 'gravity[0]' to 'gravity[2]'");
    t->addr = (char *)&m->gravity[pp.idx];
    t->kind = P_DOUBLE;
    return WHIRL_OK;
  }
  if (strcmp(pp.sec, "whirl") == 0) return param_fail(err, path, "'whirl' is the format version, not a parameter");
  if (strcmp(pp.sec, "title") == 0) return param_fail(err, path, "'title' is text, not a number");
  const section *s = NULL;
  for (size_t k = 0; k < N_SECTIONS && !s; k++)
    if (strcmp(sections[k].key, pp.sec) == 0) s = &sections[k];
  if (!s)
    return param_fail(err, path, "unknown section '%s'%s", pp.sec,
                      did_you_mean(hint, sizeof hint, suggest(pp.sec, strlen(pp.sec), NULL, N_TOP, top_key)));
  size_t n, size;
  const char *base = whirl_section_entries(m, s->sec, &n, &size);
  size_t entry = 0;
  if (s->single) {
    if (pp.idx >= 0) return param_fail(err, path, "'%s' is a mapping, not a list: write '%s.<key>'", s->key, s->key);
    if (n == 0 && !for_set) return param_fail(err, path, "the model has no '%s' section", s->key);
  } else {
    if (pp.idx < 0)
      return param_fail(err, path, "'%s' is a list: give an entry index, e.g. '%s[0].%s'", s->key, s->key,
                        pp.key[0] ? pp.key : s->fields[s->n_fields > 1].key);
    if ((size_t)pp.idx >= n) {
      if (n == 0) return param_fail(err, path, "index %ld is out of range: '%s' is empty in this model", pp.idx, s->key);
      return param_fail(err, path, "index %ld is out of range: '%s' has %zu entr%s (0 to %zu)", pp.idx, s->key, n,
                        n == 1 ? "y" : "ies", n - 1);
    }
    entry = (size_t)pp.idx;
  }
  if (!pp.key[0]) return param_fail(err, path, "name a key of the %s, e.g. '%s%s.%s'", s->what, pp.sec,
                                    s->single ? "" : "[0]", s->fields[s->n_fields > 1].key);
  const field *f = NULL;
  for (size_t k = 0; k < s->n_fields && !f; k++)
    if (strcmp(s->fields[k].key, pp.key) == 0) f = &s->fields[k];
  if (!f)
    return param_fail(err, path, "unknown key '%s' in %s%s", pp.key, s->what,
                      did_you_mean(hint, sizeof hint, suggest(pp.key, strlen(pp.key), s->fields, s->n_fields, field_key)));
  /* The entry as stored; a mapping section being set for the first time
   * lives in the model struct all the same. */
  char *e = s->single ? single_entry(m, s->sec, &size) : (char *)base + entry * size;
  if (s->single) {
    t->present = (int *)(void *)e; /* `present` is the first member of every mapping section */
  }
  if (f->kind == F_COEF || f->kind == F_SPEED_LIST) {
    /* bearing coefficients: a scalar, or entry `sub` of a table over speed */
    whirl_bearing *b = (whirl_bearing *)(void *)e;
    double *tab = f->kind == F_SPEED_LIST ? b->speeds : b->n_speeds ? b->table[f->slot - WHIRL_BRG_KXX] : NULL;
    size_t nt = b->n_speeds;
    t->kind = P_DOUBLE;
    if (!tab) {
      if (f->kind == F_SPEED_LIST)
        return param_fail(err, path, "this bearing has no speed table: 'speeds' is not given");
      if (pp.sub >= 0) return param_fail(err, path, "'%s' is a single value here, not a table over speed", f->key);
      t->addr = e + f->offset;
      return WHIRL_OK;
    }
    if (pp.sub < 0 || (size_t)pp.sub >= nt)
      return param_fail(err, path, "'%s' is a table of %zu values over speed: write '%s[0]' to '%s[%zu]'", f->key, nt,
                        f->key, f->key, nt - 1);
    t->addr = (char *)&tab[pp.sub];
    return WHIRL_OK;
  }
  bool list_field = f->kind == F_ENDS;
  if (pp.sub >= 0 && !list_field) return param_fail(err, path, "'%s' is a single value, not a list", f->key);
  switch (f->kind) {
  case F_COEF:
  case F_SPEED_LIST: break; /* above */
  case F_NUMBER:
  case F_SPEED: t->kind = P_DOUBLE; break;
  case F_ENDS:
    if (pp.sub > 1) return param_fail(err, path, "'%s' has 2 ends: write '%s[0]' or '%s[1]'", f->key, f->key, f->key);
    t->kind = P_DOUBLE;
    t->pair = pp.sub < 0;
    break;
  case F_INT: t->kind = P_INT; break;
  case F_BOOL: t->kind = P_BOOL; break;
  case F_LABEL: return param_fail(err, path, "'%s' is a node label, not a parameter", f->key);
  case F_NODE:
  case F_NODE_TO:
  case F_NODES2:
  case F_NODE_LIST: return param_fail(err, path, "'%s' refers to nodes; only numbers can be set by path", f->key);
  case F_MATERIAL: return param_fail(err, path, "'%s' refers to a material; only numbers can be set by path", f->key);
  case F_NAME: return param_fail(err, path, "'%s' is a name or keyword, not a number", f->key);
  }
  if (s->sec == WHIRL_SEC_MATERIAL && f->slot == WHIRL_MAT_NU) {
    /* nu is not stored: the model keeps G = E / (2 (1 + nu)). */
    t->addr = e;
    t->kind = P_NU;
    return WHIRL_OK;
  }
  size_t width = t->kind == P_DOUBLE ? sizeof(double) * (list_field ? 2 : 1) : sizeof(int);
  if (f->offset + width > size) /* a field only the reader keeps */
    return param_fail(err, path, "'%s' is not kept in the model", f->key);
  t->addr = e + f->offset + (pp.sub > 0 ? sizeof(double) : 0);
  return WHIRL_OK;
}

whirl_status whirl_model_get_number(const whirl_model *m, const char *path, double *value, whirl_error *err) {
  whirl_error_clear(err);
  ptarget t;
  whirl_status st = path_resolve(m, path, &t, false, err);
  if (st != WHIRL_OK) return st;
  if (!value) return param_fail(err, path, "no output value pointer");
  double d[2];
  int i;
  switch (t.kind) {
  case P_DOUBLE:
    memcpy(d, t.addr, (t.pair ? 2 : 1) * sizeof(double));
    if (t.pair && memcmp(&d[0], &d[1], sizeof d[0]) != 0)
      return param_fail(err, path, "the two ends differ (%g and %g): write '[0]' or '[1]' after the key", d[0], d[1]);
    *value = d[0];
    break;
  case P_INT:
  case P_BOOL:
    memcpy(&i, t.addr, sizeof i);
    *value = i;
    break;
  case P_NU: {
    const whirl_material *mat = (const whirl_material *)(const void *)t.addr;
    *value = mat->E / (2.0 * mat->G) - 1.0;
    break;
  }
  }
  return WHIRL_OK;
}

whirl_status whirl_model_set_number(whirl_model *m, const char *path, double value, whirl_error *err) {
  whirl_error_clear(err);
  ptarget t;
  whirl_status st = path_resolve(m, path, &t, true, err);
  if (st != WHIRL_OK) return st;
  if (!isfinite(value)) return param_fail(err, path, "value %g is not a finite number", value);
  switch (t.kind) {
  case P_DOUBLE:
    memcpy(t.addr, &value, sizeof value);
    if (t.pair) memcpy(t.addr + sizeof value, &value, sizeof value);
    break;
  case P_BOOL:
    if (value != 0.0 && value != 1.0) return param_fail(err, path, "expected 0 or 1, got %g", value);
    /* fall through */
  case P_INT: {
    if (value != floor(value) || value < INT_MIN || value > INT_MAX)
      return param_fail(err, path, "expected an integer, got %g", value);
    int i = (int)value;
    memcpy(t.addr, &i, sizeof i);
    break;
  }
  case P_NU: {
    /* The bounds of an isotropic solid, as for the file's nu. */
    if (!(value > -1.0 && value < 0.5))
      return param_fail(err, path, "Poisson's ratio nu = %g must be in (-1, 0.5)", value);
    whirl_material *mat = (whirl_material *)(void *)t.addr;
    mat->G = mat->E / (2.0 * (1.0 + value));
    break;
  }
  }
  if (t.present) *t.present = 1;
  return WHIRL_OK;
}
