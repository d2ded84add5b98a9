/* whirl: text buffer, HTML escaping and base64 for the report writer. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "post/report_impl.h"

static int grow(rbuf *b, size_t extra) {
  if (b->failed) return 0;
  if (b->n + extra + 1 <= b->cap) return 1;
  size_t cap = b->cap ? b->cap : 4096;
  while (cap < b->n + extra + 1) {
    if (cap > ((size_t)-1) / 2) {
      b->failed = 1;
      return 0;
    }
    cap *= 2;
  }
  char *d = realloc(b->d, cap);
  if (!d) {
    b->failed = 1;
    return 0;
  }
  b->d = d;
  b->cap = cap;
  return 1;
}

void rb_putn(rbuf *b, const char *s, size_t n) {
  if (!grow(b, n)) return;
  memcpy(b->d + b->n, s, n);
  b->n += n;
  b->d[b->n] = '\0';
}

void rb_put(rbuf *b, const char *s) { rb_putn(b, s, strlen(s)); }

void rb_printf(rbuf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char small[512];
  int k = vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (k < 0) {
    b->failed = 1;
    return;
  }
  if ((size_t)k < sizeof small) {
    rb_putn(b, small, (size_t)k);
    return;
  }
  if (!grow(b, (size_t)k)) return;
  va_start(ap, fmt);
  vsnprintf(b->d + b->n, (size_t)k + 1, fmt, ap);
  va_end(ap);
  b->n += (size_t)k;
}

void rb_escape(rbuf *b, const char *s) {
  if (!s) return;
  for (const char *p = s; *p; p++) {
    switch (*p) {
    case '&': rb_put(b, "&amp;"); break;
    case '<': rb_put(b, "&lt;"); break;
    case '>': rb_put(b, "&gt;"); break;
    case '"': rb_put(b, "&quot;"); break;
    default: rb_putn(b, p, 1);
    }
  }
}

void rb_base64(rbuf *b, const unsigned char *data, size_t n) {
  static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (!grow(b, (n + 2) / 3 * 4)) return;
  char *o = b->d + b->n;
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    unsigned v = (unsigned)data[i] << 16 | (unsigned)data[i + 1] << 8 | data[i + 2];
    *o++ = tab[v >> 18 & 63];
    *o++ = tab[v >> 12 & 63];
    *o++ = tab[v >> 6 & 63];
    *o++ = tab[v & 63];
  }
  if (i < n) {
    unsigned v = (unsigned)data[i] << 16 | (i + 1 < n ? (unsigned)data[i + 1] << 8 : 0u);
    *o++ = tab[v >> 18 & 63];
    *o++ = tab[v >> 12 & 63];
    *o++ = i + 1 < n ? tab[v >> 6 & 63] : '=';
    *o++ = '=';
  }
  b->n = (size_t)(o - b->d);
  b->d[b->n] = '\0';
}

void rb_free(rbuf *b) {
  free(b->d);
  b->d = NULL;
  b->n = b->cap = 0;
}
