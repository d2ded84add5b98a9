/* whirl: private parts of the HTML report (include/whirl/report.h).
 *
 * report.c         the page: sections, tables, verdict
 * report_buf.c     growable text buffer, HTML escaping, base64
 * rotor_drawing.c  the inline SVG drawing of the rotor */
#ifndef WHIRL_REPORT_IMPL_H
#define WHIRL_REPORT_IMPL_H

#include <stdarg.h>
#include <stddef.h>

/* Append-only text; `failed` sticks after the first allocation failure so
 * callers check once at the end. */
typedef struct rbuf {
  char *d;
  size_t n, cap;
  int failed;
} rbuf;

void rb_put(rbuf *b, const char *s);
void rb_putn(rbuf *b, const char *s, size_t n);
void rb_printf(rbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* s with &, <, >, " escaped for HTML text and attribute values. */
void rb_escape(rbuf *b, const char *s);
/* Base64 (RFC 4648, with padding) of n bytes. */
void rb_base64(rbuf *b, const unsigned char *data, size_t n);
void rb_free(rbuf *b);

#endif
