/* Plot module: tick selection, colour maps, file output and robustness.
 *
 * Tick expectations are worked by hand from the rule "smallest step m 10^k,
 * m in {1, 2, 5}, giving at most max_ticks ticks".  Viridis reference values
 * are rows of the published 256-entry table (bids/colormap, matplotlib):
 * row 0 #440154, row 128 #21918C, row 255 #FDE725.  Cool-warm endpoints are
 * Moreland's (2009) RGB (59, 76, 192), (180, 4, 38) and its white point
 * (221, 221, 221).
 *
 * Set WHIRL_PLOT_DEMO_DIR to keep the demo figures (Campbell, Bode, orbit,
 * polar, mode shapes, bifurcation scatter, heat maps) for looking at; else
 * they are drawn into a temporary directory and removed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cairo.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "post/plot_impl.h"
#include "whirl/plot.h"

#define PI 3.14159265358979323846

/* ---- helpers ---- */

static char tmpdir[256];

static int setup_dir(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/whirl_plot_test_XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown_dir(void **state) {
  (void)state;
  DIR *d = opendir(tmpdir);
  if (d) {
    struct dirent *e;
    char path[512];
    while ((e = readdir(d)))
      if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
        snprintf(path, sizeof path, "%s/%s", tmpdir, e->d_name);
        remove(path);
      }
    closedir(d);
  }
  rmdir(tmpdir);
  return 0;
}

static const char *tpath(const char *name) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, name);
  return buf[k];
}

static int file_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static size_t read_all(const char *path, unsigned char *buf, size_t cap) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t n = fread(buf, 1, cap, f);
  fclose(f);
  return n;
}

/* No "<name>.tmp.*" temporaries left in the test directory. */
static int no_temporaries(void) {
  DIR *d = opendir(tmpdir);
  if (!d) return 0;
  struct dirent *e;
  int ok = 1;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp.")) ok = 0;
  closedir(d);
  return ok;
}

static int is_nice_step(double s) {
  double k = floor(log10(s) + 1e-9), m = s / pow(10.0, k);
  return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9;
}

static void check_linear_ticks(double lo, double hi, int max, int snap, const double *expect,
                               int n_expect, double step_expect) {
  plot_ticks t;
  int n = plot_ticks_linear(lo, hi, max, snap, 0, &t);
  assert_int_equal(n, n_expect);
  assert_true(fabs(t.step - step_expect) <= 1e-12 * step_expect);
  assert_true(is_nice_step(t.step));
  for (int i = 0; i < n; i++) {
    assert_true(fabs(t.v[i] - expect[i]) <= 1e-9 * t.step);
    double q = t.v[i] / t.step;
    assert_true(fabs(q - nearbyint(q)) < 1e-9); /* a multiple of the step */
  }
  if (snap) { /* the ticks cover the range and are the limits */
    assert_true(t.v[0] <= lo && t.v[n - 1] >= hi);
    assert_true(t.lo == t.v[0] && t.hi == t.v[n - 1]);
  } else {
    assert_true(t.v[0] >= lo && t.v[n - 1] <= hi);
  }
  assert_true(n >= 3 && n <= 10);
}

/* ---- ticks ---- */

static void test_ticks_linear(void **state) {
  (void)state;
  /* [0, 1], at most 8: 0.1 gives 11 ticks, 0.2 gives 6. */
  const double a[] = {0, 0.2, 0.4, 0.6, 0.8, 1.0};
  check_linear_ticks(0, 1, 8, 1, a, 6, 0.2);
  /* [0, 12000]: 1000 gives 13, 2000 gives 7. */
  const double b[] = {0, 2000, 4000, 6000, 8000, 10000, 12000};
  check_linear_ticks(0, 12000, 8, 1, b, 7, 2000);
  /* [-3.7, 42.1] snapped: 5 spans -5..45 = 11 ticks, 10 spans -10..50 = 7. */
  const double c[] = {-10, 0, 10, 20, 30, 40, 50};
  check_linear_ticks(-3.7, 42.1, 8, 1, c, 7, 10);
  /* ... and inside fixed limits: 5 gives 0..40 = 9 ticks, 10 gives 0..40 = 5. */
  const double d[] = {0, 10, 20, 30, 40};
  check_linear_ticks(-3.7, 42.1, 8, 0, d, 5, 10);
  /* Small numbers: [0, 1e-3] at most 6: 1e-4 gives 11, 2e-4 gives 6. */
  const double e[] = {0, 2e-4, 4e-4, 6e-4, 8e-4, 1e-3};
  check_linear_ticks(0, 1e-3, 6, 1, e, 6, 2e-4);
  /* Negative range away from zero: [-0.93, -0.41] at most 8: 0.05 -> -0.95..-0.40 = 12,
   * 0.1 -> -1.0..-0.4 = 7. */
  const double f[] = {-1.0, -0.9, -0.8, -0.7, -0.6, -0.5, -0.4};
  check_linear_ticks(-0.93, -0.41, 8, 1, f, 7, 0.1);

  /* A fixed step (phase in degrees). */
  plot_ticks t;
  assert_int_equal(plot_ticks_linear(-180, 180, 8, 0, 90, &t), 5);
  assert_true(t.v[0] == -180 && t.v[4] == 180);

  /* Degenerate input gives no ticks, never a crash. */
  assert_int_equal(plot_ticks_linear(1, 1, 8, 1, 0, &t), 0);
  assert_int_equal(plot_ticks_linear(NAN, 1, 8, 1, 0, &t), 0);
  assert_int_equal(plot_ticks_linear(0, INFINITY, 8, 1, 0, &t), 0);
  /* Huge span or offset: the two ends. */
  assert_int_equal(plot_ticks_linear(-1e308, 1e308, 8, 1, 0, &t), 2);
  assert_int_equal(plot_ticks_linear(1e300, 1e300 + 1e290, 8, 1, 0, &t) >= 2, 1);
}

static void check_label(const plot_ticks *t, int i, const char *expect) {
  char buf[64];
  plot_tick_label(t, i, buf, sizeof buf);
  assert_string_equal(buf, expect);
}

static void test_tick_labels(void **state) {
  (void)state;
  plot_ticks t;
  plot_ticks_linear(0, 1, 8, 1, 0, &t);
  check_label(&t, 0, "0");
  check_label(&t, 1, "0.2");
  check_label(&t, 5, "1.0");
  plot_ticks_linear(0, 12000, 8, 1, 0, &t);
  check_label(&t, 6, "12000");
  plot_ticks_linear(-3.7, 42.1, 8, 1, 0, &t);
  check_label(&t, 0, "\u221210"); /* typographic minus */
  plot_ticks_linear(0, 1e-3, 6, 1, 0, &t);
  check_label(&t, 1, "2e\u22124");
  check_label(&t, 5, "1e\u22123");
  plot_ticks_linear(0, 5e5, 8, 1, 0, &t); /* step 1e5 */
  check_label(&t, 1, "1e5");
  plot_ticks_linear(0, 1.5e5, 8, 1, 0, &t); /* 2e4 would need 9 ticks; 5e4 gives 4 */
  assert_int_equal(t.n, 4);
  check_label(&t, 1, "5e4");
  check_label(&t, 3, "1.5e5");
  plot_ticks_linear(-180, 180, 8, 0, 90, &t);
  check_label(&t, 0, "\u2212180");
  check_label(&t, 2, "0");
  plot_ticks_linear(0, 1, 8, 0, 0.25, &t);
  check_label(&t, 1, "0.25");
  /* Steps below 1e-6: a 1e-7 m quantity spread over 1e-13 m (seed 002's
   * Poincaré points) was labelled "0" at every tick.  Step 2e-14 here, so
   * 2.5257408e-7 needs 7 digits after the mantissa's point. */
  assert_true(plot_ticks_linear(2.52574086e-7, 2.5257420e-7, 9, 1, 0, &t) >= 2);
  assert_true(fabs(t.step - 2e-14) < 1e-28);
  check_label(&t, 0, "2.5257408e\u22127");
  /* Round-off about zero (an undamped model's log decrement): no "−0". */
  plot_ticks_linear(-1.3e-13, 1.1e-13, 6, 1, 0, &t);
  for (int i = 0; i < t.n; i++) {
    char buf[64];
    plot_tick_label(&t, i, buf, sizeof buf);
    assert_true(strcmp(buf, "\u22120") != 0 && strcmp(buf, "-0") != 0);
    if (fabs(t.v[i]) > 0.5 * t.step) assert_true(strchr(buf, 'e') != NULL); /* 5e−14, not 0 */
  }
}

static void test_ticks_log(void **state) {
  (void)state;
  plot_ticks t;
  /* [1e-7, 1e-3]: five decades, every decade labelled, minor ticks 2..9. */
  assert_int_equal(plot_ticks_log(1e-7, 1e-3, 8, 1, &t), 5);
  for (int i = 0; i < 5; i++) assert_true(fabs(t.v[i] / pow(10.0, -7 + i) - 1) < 1e-12);
  assert_true(t.decade && t.step == 1);
  assert_int_equal(t.n_minor, 4 * 8);
  check_label(&t, 0, "10\u207b\u2077"); /* 10⁻⁷ */
  check_label(&t, 4, "10\u207b\u00b3");
  /* Snapping [3, 40] out to whole decades: 1, 10, 100 in plain numbers. */
  assert_int_equal(plot_ticks_log(3, 40, 8, 1, &t), 3);
  assert_true(t.lo == 1 && t.hi == 100);
  check_label(&t, 0, "1");
  check_label(&t, 2, "100");
  /* One decade: 1-2-5 ticks. */
  assert_int_equal(plot_ticks_log(1, 10, 8, 1, &t), 4);
  assert_true(t.v[1] == 2 && t.v[2] == 5);
  check_label(&t, 1, "2");
  /* Forty decades at most 8: every 10th decade, 1e-20 .. 1e20. */
  assert_int_equal(plot_ticks_log(1e-20, 1e20, 8, 1, &t), 5);
  assert_true(t.step == 10 && fabs(t.v[2] - 1) < 1e-12);
  check_label(&t, 4, "10\u00b2\u2070");
  /* Less than a decade: linear ticks inside. */
  assert_true(plot_ticks_log(2, 3, 8, 0, &t) >= 3);
  assert_true(t.v[0] >= 2 && t.v[t.n - 1] <= 3);
  /* Invalid ranges: nothing. */
  assert_int_equal(plot_ticks_log(-1, 10, 8, 1, &t), 0);
  assert_int_equal(plot_ticks_log(0, 10, 8, 1, &t), 0);
  assert_int_equal(plot_ticks_log(10, 1, 8, 1, &t), 0);
}

static void test_pad_range(void **state) {
  (void)state;
  double lo = 5, hi = 5;
  plot_pad_range(&lo, &hi, 0);
  assert_true(fabs(lo - 4.5) < 1e-12 && fabs(hi - 5.5) < 1e-12);
  lo = hi = 0;
  plot_pad_range(&lo, &hi, 0);
  assert_true(lo == -1 && hi == 1);
  lo = HUGE_VAL, hi = -HUGE_VAL; /* no data */
  plot_pad_range(&lo, &hi, 0);
  assert_true(lo == 0 && hi == 1);
  lo = hi = 10;
  plot_pad_range(&lo, &hi, 1);
  assert_true(lo == 5 && hi == 20);
  lo = -3, hi = 7; /* a real range is kept */
  plot_pad_range(&lo, &hi, 0);
  assert_true(lo == -3 && hi == 7);
}

/* ---- colours ---- */

static void assert_rgb(whirl_rgba c, double r, double g, double b, double tol) {
  assert_true(fabs(c.r - r) <= tol && fabs(c.g - g) <= tol && fabs(c.b - b) <= tol);
}

static void test_colormaps(void **state) {
  (void)state;
  /* Viridis rows 0 and 255 exactly, t = 0.5 half-way between rows 127 and 128. */
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, 0), 0.267004, 0.004874, 0.329415, 1e-9);
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, 1), 0.993248, 0.906157, 0.143936, 1e-9);
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, 0.5), 33 / 255.0, 145 / 255.0, 140 / 255.0,
             4e-3); /* #21918C */
  /* Clamping and NaN. */
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, -3), 0.267004, 0.004874, 0.329415, 1e-9);
  assert_true(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, NAN).a == 0);

  /* Lightness rises monotonically along viridis and greys falls. */
  double prev_v = -1, prev_g = 101;
  for (int i = 0; i <= 200; i++) {
    double lv = plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, i / 200.0));
    double lg = plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_GREYS, i / 200.0));
    assert_true(lv > prev_v);
    assert_true(lg < prev_g);
    prev_v = lv;
    prev_g = lg;
  }
  assert_true(fabs(plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, 0)) - 16) < 2);
  assert_true(fabs(plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, 1)) - 92) < 2);

  /* Cool-warm: Moreland's endpoints, a light grey middle, lightness up then down. */
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_COOLWARM, 0), 59 / 255.0, 76 / 255.0, 192 / 255.0, 4e-3);
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_COOLWARM, 1), 180 / 255.0, 4 / 255.0, 38 / 255.0, 4e-3);
  assert_rgb(whirl_plot_cmap_eval(WHIRL_PLOT_COOLWARM, 0.5), 221 / 255.0, 221 / 255.0, 221 / 255.0,
             8e-3);
  double prev = -1;
  for (int i = 0; i <= 50; i++) {
    double l = plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_COOLWARM, i / 100.0));
    assert_true(l > prev);
    prev = l;
  }
  for (int i = 51; i <= 100; i++) {
    double l = plot_lightness(whirl_plot_cmap_eval(WHIRL_PLOT_COOLWARM, i / 100.0));
    assert_true(l < prev);
    prev = l;
  }
  /* Okabe-Ito blue #0072B2 first; the palette wraps. */
  assert_rgb(whirl_plot_palette(0), 0, 114 / 255.0, 178 / 255.0, 3e-3);
  assert_rgb(whirl_plot_palette(8), 0, 114 / 255.0, 178 / 255.0, 3e-3);
  assert_rgb(whirl_plot_palette(-1), whirl_plot_palette(7).r, whirl_plot_palette(7).g,
             whirl_plot_palette(7).b, 0);
}

/* ---- output ---- */

static whirl_plot *sine_plot(void) {
  whirl_plot *p = whirl_plot_new(360, 270, 1);
  double x[200], y[200];
  for (int i = 0; i < 200; i++) {
    x[i] = i * 0.05;
    y[i] = sin(x[i]);
  }
  whirl_plot_axes(p, 0, "time [s]", "displacement [mm]", 0);
  whirl_plot_line(p, 0, x, y, 200, &(whirl_plot_style){.width = 2, .label = "sin t"});
  return p;
}

static void png_size(const char *path, unsigned *w, unsigned *h) {
  unsigned char b[32];
  assert_int_equal(read_all(path, b, sizeof b), 32);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  assert_memory_equal(b, sig, 8);
  assert_memory_equal(b + 12, "IHDR", 4);
  *w = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
  *h = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
}

static void test_save_formats(void **state) {
  (void)state;
  whirl_plot *p = sine_plot();
  whirl_error err;
  unsigned w, h;
  assert_int_equal(whirl_plot_save(p, tpath("a.png"), &err), WHIRL_OK);
  png_size(tpath("a.png"), &w, &h);
  assert_int_equal(w, 720); /* 360 pt x WHIRL_PLOT_PNG_SCALE */
  assert_int_equal(h, 540);
  assert_int_equal(whirl_plot_save_png(p, tpath("b.PNG"), 1.0, &err), WHIRL_OK);
  png_size(tpath("b.PNG"), &w, &h);
  assert_true(w == 360 && h == 270);
  assert_int_equal(whirl_plot_save_png(p, tpath("c.png"), 3.3, &err), WHIRL_OK);
  png_size(tpath("c.png"), &w, &h);
  assert_true(w == 1188 && h == 891);

  static unsigned char buf[1 << 20];
  assert_int_equal(whirl_plot_save(p, tpath("a.svg"), &err), WHIRL_OK);
  size_t n = read_all(tpath("a.svg"), buf, sizeof buf - 1);
  buf[n] = 0;
  assert_non_null(strstr((char *)buf, "<svg"));
  assert_non_null(strstr((char *)buf, "width=\"360pt\""));
  assert_int_equal(whirl_plot_save(p, tpath("a.pdf"), &err), WHIRL_OK);
  n = read_all(tpath("a.pdf"), buf, sizeof buf);
  assert_true(n > 100 && memcmp(buf, "%PDF", 4) == 0);
  assert_true(no_temporaries());
  whirl_plot_free(p);
}

static void test_save_errors(void **state) {
  (void)state;
  whirl_plot *p = sine_plot();
  whirl_error err;
  char missing[512];
  snprintf(missing, sizeof missing, "%s/no/such/dir/x.png", tmpdir);
  assert_int_equal(whirl_plot_save(p, missing, &err), WHIRL_EIO);
  assert_int_equal(err.code, WHIRL_EIO);
  assert_false(file_exists(missing));
  snprintf(missing, sizeof missing, "%s/no/such/dir/x.svg", tmpdir);
  assert_int_equal(whirl_plot_save(p, missing, &err), WHIRL_EIO);
  assert_false(file_exists(missing));

  assert_int_equal(whirl_plot_save(p, tpath("x.jpg"), &err), WHIRL_EINVAL);
  assert_true(strlen(err.message) > 0);
  assert_false(file_exists(tpath("x.jpg")));
  assert_int_equal(whirl_plot_save(p, tpath("noext"), &err), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_save(p, tpath("dir.png/x"), &err), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_save(p, NULL, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_save(NULL, tpath("n.png"), NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_save_png(p, tpath("s.png"), 0, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_save_png(p, tpath("s.png"), NAN, &err), WHIRL_EINVAL);
  assert_false(file_exists(tpath("s.png")));
  /* Too many pixels: refused before anything is written. */
  whirl_plot *big = whirl_plot_new(10000, 10000, 1);
  assert_int_equal(whirl_plot_save_png(big, tpath("big.png"), 20, &err), WHIRL_ELIMIT);
  assert_false(file_exists(tpath("big.png")));
  whirl_plot_free(big);
  assert_true(no_temporaries());
  whirl_plot_free(p);
}

/* Pixels in the middle of the image (well inside the plot area) that are not white. */
static size_t inked_pixels(const char *png, size_t *blue) {
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  int stride = cairo_image_surface_get_stride(s);
  const unsigned char *d = cairo_image_surface_get_data(s);
  size_t n = 0;
  *blue = 0;
  for (int y = (int)(0.3 * h); y < (int)(0.7 * h); y++)
    for (int x = (int)(0.3 * w); x < (int)(0.7 * w); x++) {
      uint32_t px = *(const uint32_t *)(d + (size_t)y * (size_t)stride + 4 * (size_t)x);
      int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      if (r < 240 || g < 240 || b < 240) n++;
      if (b > r + 80 && b > g + 20) (*blue)++; /* the first palette colour, #0072B2 */
    }
  cairo_surface_destroy(s);
  return n;
}

static void test_png_not_blank(void **state) {
  (void)state;
  whirl_error err;
  whirl_plot *p = sine_plot();
  assert_int_equal(whirl_plot_save(p, tpath("line.png"), &err), WHIRL_OK);
  size_t blue, n = inked_pixels(tpath("line.png"), &blue);
  assert_true(n > 200);
  assert_true(blue > 100);
  whirl_plot_free(p);

  /* An empty plot (no grid) is blank there: the check above can fail. */
  p = whirl_plot_new(360, 270, 1);
  whirl_plot_axes(p, 0, "x [m]", "y [m]", 0);
  assert_int_equal(whirl_plot_save(p, tpath("empty.png"), &err), WHIRL_OK);
  assert_int_equal(inked_pixels(tpath("empty.png"), &blue), 0);
  whirl_plot_free(p);
}

/* ---- robustness ---- */

static void save_both(whirl_plot *p, const char *stem) {
  char a[64], b[64];
  whirl_error err;
  snprintf(a, sizeof a, "%s.png", stem);
  snprintf(b, sizeof b, "%s.svg", stem);
  assert_int_equal(whirl_plot_save(p, tpath(a), &err), WHIRL_OK);
  assert_int_equal(whirl_plot_save(p, tpath(b), &err), WHIRL_OK);
}

static void test_bad_data(void **state) {
  (void)state;
  whirl_plot *p = whirl_plot_new(300, 400, 3);
  assert_non_null(p);
  double x[6] = {0, 1, NAN, 3, 4, INFINITY}, y[6] = {1, NAN, 2, 3, -INFINITY, 5};
  double c[6] = {NAN, 1, 2, INFINITY, -INFINITY, 3};
  /* Panel 0: NaN-broken lines, empty series, a lone point, a coloured line. */
  assert_int_equal(whirl_plot_line(p, 0, x, y, 6, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_line(p, 0, NULL, NULL, 0, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_line(p, 0, x, y, 1, &(whirl_plot_style){.marker = WHIRL_PLOT_MARKER_CIRCLE}),
                   WHIRL_OK);
  assert_int_equal(whirl_plot_line_colored(p, 0, x, y, c, 6, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_scatter(p, 0, x, y, c, 6, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_heatmap(p, 0, NULL, 0, 0, 0, 1, 0, 1), WHIRL_OK);
  whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
  /* Panel 1: log axes with non-positive and far-away data, fixed limits inside. */
  double bx[5] = {-1, 0, 1e-300, 1e300, 10}, by[5] = {0, -5, 1e-300, 1e300, 1};
  whirl_plot_axes(p, 1, "f [Hz]", "|H| [m/N]", WHIRL_PLOT_LOGX | WHIRL_PLOT_LOGY | WHIRL_PLOT_GRID);
  assert_int_equal(whirl_plot_line(p, 1, bx, by, 5, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_limits(p, 1, 0.5, 20, NAN, NAN), WHIRL_OK);
  assert_int_equal(whirl_plot_band(p, 1, WHIRL_PLOT_X, -5, 2, (whirl_rgba){0}, "band"), WHIRL_OK);
  assert_int_equal(whirl_plot_abline(p, 1, 2, 0, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_text(p, 1, 1, 1, "centre", WHIRL_PLOT_C, 0, 0), WHIRL_OK);
  /* Panel 2: all-NaN data and constant data, equal aspect. */
  double nx[3] = {NAN, NAN, NAN}, k[3] = {7, 7, 7};
  whirl_plot_axes(p, 2, NULL, NULL, WHIRL_PLOT_EQUAL_ASPECT);
  assert_int_equal(whirl_plot_line(p, 2, nx, nx, 3, NULL), WHIRL_OK);
  assert_int_equal(whirl_plot_line(p, 2, k, k, 3, NULL), WHIRL_OK);
  double z[4] = {NAN, NAN, NAN, NAN};
  assert_int_equal(whirl_plot_heatmap(p, 2, z, 2, 2, 6, 8, 6, 8), WHIRL_OK);
  save_both(p, "bad");
  whirl_plot_free(p);

  /* Far-away points with fixed limits: clipped in double precision. */
  p = whirl_plot_new(300, 200, 1);
  double fx[3] = {-1e200, 0.5, 1e200}, fy[3] = {-1e200, 0.5, 1e200};
  whirl_plot_line(p, 0, fx, fy, 3, NULL);
  whirl_plot_scatter(p, 0, fx, fy, NULL, 3, NULL);
  whirl_plot_limits(p, 0, 0, 1, 0, 1);
  save_both(p, "far");
  whirl_plot_free(p);

  /* Invalid UTF-8 and control characters in strings: drawn with replacements,
   * the figure still saves (cairo would refuse the whole surface). */
  p = whirl_plot_new(300, 200, 1);
  whirl_plot_title(p, "bad \xff\xfe utf-8 \xe2\x82");
  whirl_plot_axes(p, 0, "x\n[m]\t", "\xc0\xaf overlong", 0);
  whirl_plot_line(p, 0, k, k, 3, &(whirl_plot_style){.label = "\xed\xa0\x80 surrogate"});
  whirl_plot_text(p, 0, 7, 7, "\x01\x02", WHIRL_PLOT_C, 0, 0);
  whirl_plot_text(p, 0, 7, 7, "", WHIRL_PLOT_C, 0, 0);
  whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
  save_both(p, "utf8");
  whirl_plot_free(p);

  /* A panel with nothing at all, and a tiny page with many panels. */
  p = whirl_plot_new(50, 50, 16);
  whirl_plot_title(p, "a title much wider than this tiny page can hold");
  whirl_plot_colorbar(p, 3, WHIRL_PLOT_COOLWARM, NAN, NAN, "c [-]", 0);
  whirl_plot_heatmap(p, 3, k, 3, 1, 0, 1, 0, 1);
  save_both(p, "tiny");
  whirl_plot_free(p);
}

static void test_bad_arguments(void **state) {
  (void)state;
  assert_null(whirl_plot_new(0, 100, 1));
  assert_null(whirl_plot_new(100, NAN, 1));
  assert_null(whirl_plot_new(100, 1e9, 1));
  assert_null(whirl_plot_new(100, 100, 0));
  assert_null(whirl_plot_new(100, 100, WHIRL_PLOT_MAX_PANELS + 1));
  whirl_plot_free(NULL);
  whirl_plot *p = whirl_plot_new(200, 200, 2);
  double x[2] = {0, 1};
  assert_int_equal(whirl_plot_line(p, 2, x, x, 2, NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line(p, -1, x, x, 2, NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line(NULL, 0, x, x, 2, NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line(p, 0, NULL, x, 2, NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line_colored(p, 0, x, x, NULL, 2, NULL), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line(p, 0, x, x, 2, &(whirl_plot_style){.width = NAN}), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_line(p, 0, x, x, 2, &(whirl_plot_style){.marker = 99}), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_limits(p, 0, 1, 0, NAN, NAN), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_limits(p, 0, 1, 1, NAN, NAN), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_limits(p, 0, -INFINITY, 1, NAN, NAN), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_axes(p, 0, "x", "y", 1u << 20), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_tick_step(p, 0, WHIRL_PLOT_Y, -1), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_text(p, 0, 0, 0, NULL, WHIRL_PLOT_C, 0, 0), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_text(p, 0, NAN, 0, "t", WHIRL_PLOT_C, 0, 0), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_heatmap(p, 0, NULL, 2, 2, 0, 1, 0, 1), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_heatmap(p, 0, x, 1, 1, 0, 0, 0, 1), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_heatmap(p, 0, x, 100000, 1, 0, 1, 0, 1), WHIRL_ELIMIT);
  assert_int_equal(whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, 2, 1, NULL, 0), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, -1, 1, NULL, WHIRL_PLOT_LOGC),
                   WHIRL_EINVAL);
  assert_int_equal(whirl_plot_colorbar(p, 0, (whirl_plot_cmap)7, NAN, NAN, NULL, 0), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_band(p, 0, (whirl_plot_axis)2, 0, 1, (whirl_rgba){0}, NULL),
                   WHIRL_EINVAL);
  assert_int_equal(whirl_plot_legend(p, 0, (whirl_plot_anchor)42), WHIRL_EINVAL);
  assert_int_equal(whirl_plot_panel_weight(p, 0, 0), WHIRL_EINVAL);
  whirl_plot_free(p);
}

static void test_svg_repeatable(void **state) {
  (void)state;
  whirl_plot *p = sine_plot();
  whirl_error err;
  assert_int_equal(whirl_plot_save(p, tpath("r1.svg"), &err), WHIRL_OK);
  assert_int_equal(whirl_plot_save(p, tpath("r2.svg"), &err), WHIRL_OK);
  static unsigned char a[1 << 20], b[1 << 20];
  size_t na = read_all(tpath("r1.svg"), a, sizeof a), nb = read_all(tpath("r2.svg"), b, sizeof b);
  assert_true(na > 0 && na == nb);
  assert_memory_equal(a, b, na);
  whirl_plot_free(p);
}

/* ---- demo figures ---- */

static const char *demo_path(const char *name) {
  static char buf[512];
  const char *dir = getenv("WHIRL_PLOT_DEMO_DIR");
  snprintf(buf, sizeof buf, "%s/%s", dir && *dir ? dir : tmpdir, name);
  return buf;
}

static void save_demo(whirl_plot *p, const char *stem) {
  char name[128];
  whirl_error err;
  snprintf(name, sizeof name, "%s.png", stem);
  assert_int_equal(whirl_plot_save(p, demo_path(name), &err), WHIRL_OK);
  snprintf(name, sizeof name, "%s.svg", stem);
  assert_int_equal(whirl_plot_save(p, demo_path(name), &err), WHIRL_OK);
}

/* Campbell-like: three mode pairs splitting with speed (forward up, backward
 * down), coloured by a log decrement, 1X/2X lines, critical speeds where 1X
 * crosses a forward branch, a veering band and the operating range. */
#define NS 121
static double campbell_f(int mode, int fw, double rpm) {
  static const double f0[3] = {18, 52, 95}, g[3] = {0.0010, 0.0022, 0.0009};
  double split = g[mode] * rpm;
  return fw ? f0[mode] + split : f0[mode] - split / (1 + rpm / 20000);
}

static void test_demo_campbell(void **state) {
  (void)state;
  for (int colored = 0; colored < 2; colored++) {
    whirl_plot *p = whirl_plot_new(colored ? 520 : 420, 300, 1);
    whirl_plot_title(p, colored ? "Campbell diagram (colour: log decrement)"
                                : "Campbell diagram");
    whirl_plot_axes(p, 0, "rotor speed [rpm]", "natural frequency [Hz]", WHIRL_PLOT_GRID);
    whirl_plot_band(p, 0, WHIRL_PLOT_X, 6500, 7500, (whirl_rgba){0}, "veering");
    whirl_plot_band(p, 0, WHIRL_PLOT_X, 9000, 10500, (whirl_rgba){0.0, 0.62, 0.45, 0.15},
                    "operating range");
    double rpm[NS], f[NS], ld[NS];
    for (int m = 0; m < 3; m++)
      for (int fw = 1; fw >= 0; fw--) {
        for (int i = 0; i < NS; i++) {
          rpm[i] = 12000.0 * i / (NS - 1);
          f[i] = campbell_f(m, fw, rpm[i]);
          ld[i] = (fw ? 0.35 : 0.5) - (fw ? 0.45 : 0.1) * rpm[i] / 12000 + 0.1 * m;
        }
        whirl_plot_style st = {.color = whirl_plot_palette(fw ? 0 : 1), .width = 1.5,
                               .dash = fw ? WHIRL_PLOT_SOLID : WHIRL_PLOT_DASHED};
        if (m == 0) st.label = fw ? "forward" : "backward";
        if (colored)
          whirl_plot_line_colored(p, 0, rpm, f, ld, NS, &st);
        else
          whirl_plot_line(p, 0, rpm, f, NS, &st);
      }
    whirl_plot_style ex = {.color = {0.3, 0.3, 0.3, 1}, .width = 0.9, .dash = WHIRL_PLOT_DASHDOT,
                           .label = "1X, 2X"};
    whirl_plot_abline(p, 0, 1.0 / 60, 0, &ex);
    ex.label = NULL;
    whirl_plot_abline(p, 0, 2.0 / 60, 0, &ex);
    whirl_plot_text(p, 0, 60.0 * 114, 114, "1X", WHIRL_PLOT_W, 4, 0);
    whirl_plot_text(p, 0, 30.0 * 114, 114, "2X", WHIRL_PLOT_W, 4, 0);
    /* Critical speeds: 1X meets a forward branch, rpm/60 = f0 + g rpm (bisection). */
    double cx[3], cy[3];
    for (int m = 0; m < 3; m++) {
      double a = 0, b = 12000;
      for (int it = 0; it < 60; it++) {
        double c = 0.5 * (a + b);
        if (c / 60 - campbell_f(m, 1, c) < 0) a = c; else b = c;
      }
      cx[m] = 0.5 * (a + b);
      cy[m] = cx[m] / 60;
      char lab[32];
      snprintf(lab, sizeof lab, "%.0f rpm", cx[m]);
      whirl_plot_text(p, 0, cx[m], cy[m], lab, WHIRL_PLOT_SE, -5, 3);
    }
    whirl_plot_scatter(p, 0, cx, cy, NULL, 3,
                       &(whirl_plot_style){.color = {0, 0, 0, 1}, .marker = WHIRL_PLOT_MARKER_CIRCLE,
                                           .marker_size = 6, .marker_open = 1,
                                           .label = "critical speed"});
    if (colored)
      whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, NAN, NAN, "log decrement [-]", 0);
    whirl_plot_legend(p, 0, colored ? WHIRL_PLOT_OUTSIDE : WHIRL_PLOT_BEST);
    save_demo(p, colored ? "campbell_logdec" : "campbell");
    whirl_plot_free(p);
  }
}

/* Bode: a two-degree-of-freedom receptance |H| and phase, shared speed axis. */
static void test_demo_bode(void **state) {
  (void)state;
  enum { N = 600 };
  double f[N], a1[N], p1[N], a2[N], p2[N];
  for (int i = 0; i < N; i++) {
    f[i] = 1 + 199.0 * i / (N - 1);
    for (int k = 0; k < 2; k++) {
      double fn = k ? 120 : 40, z = k ? 0.03 : 0.05, r = f[i] / fn;
      double re = 1 - r * r, im = 2 * z * r, mag = 1e-6 / sqrt(re * re + im * im);
      double ph = -atan2(im, re) * 180 / PI;
      (k ? a2 : a1)[i] = mag * 1e6; /* µm per N */
      (k ? p2 : p1)[i] = ph;
    }
  }
  whirl_plot *p = whirl_plot_new(400, 340, 2);
  whirl_plot_title(p, "Unbalance response at bearing 1");
  whirl_plot_share_x(p, 1);
  whirl_plot_panel_weight(p, 0, 1.6);
  whirl_plot_axes(p, 0, NULL, "amplitude [\u00b5m]", WHIRL_PLOT_LOGY | WHIRL_PLOT_GRID);
  whirl_plot_axes(p, 1, "speed [Hz]", "phase [deg]", WHIRL_PLOT_GRID | WHIRL_PLOT_TIGHT);
  whirl_plot_line(p, 0, f, a1, N, &(whirl_plot_style){.label = "mode 1 (40 Hz)"});
  whirl_plot_line(p, 0, f, a2, N, &(whirl_plot_style){.label = "mode 2 (120 Hz)"});
  whirl_plot_line(p, 1, f, p1, N, NULL);
  whirl_plot_line(p, 1, f, p2, N, NULL);
  whirl_plot_limits(p, 1, NAN, NAN, -180, 0);
  whirl_plot_tick_step(p, 1, WHIRL_PLOT_Y, 45);
  for (int k = 0; k < 2; k++) {
    whirl_plot_vline(p, k, 40, &(whirl_plot_style){.color = {0.4, 0.4, 0.4, 1}, .width = 0.8,
                                                    .dash = WHIRL_PLOT_DOTTED});
    whirl_plot_vline(p, k, 120, &(whirl_plot_style){.color = {0.4, 0.4, 0.4, 1}, .width = 0.8,
                                                     .dash = WHIRL_PLOT_DOTTED});
  }
  whirl_plot_legend(p, 0, WHIRL_PLOT_NE);
  save_demo(p, "bode");
  whirl_plot_free(p);
}

/* Orbits: ellipses at three stations plus a figure-eight (2X content). */
static void test_demo_orbit(void **state) {
  (void)state;
  enum { N = 181 };
  double x[N], y[N];
  whirl_plot *p = whirl_plot_new(320, 300, 1);
  whirl_plot_title(p, "Orbits at 9000 rpm");
  whirl_plot_axes(p, 0, "x [\u00b5m]", "y [\u00b5m]", WHIRL_PLOT_EQUAL_ASPECT | WHIRL_PLOT_GRID);
  const char *names[4] = {"bearing 1", "disk", "bearing 2", "coupling (1X + 2X)"};
  for (int k = 0; k < 4; k++) {
    double a = 12 + 18 * (k == 1), b = 6 + 9 * (k == 1), tilt = 0.3 + 0.4 * k;
    for (int i = 0; i < N; i++) {
      double t = 2 * PI * i / (N - 1);
      double u = a * cos(t), v = b * sin(t);
      if (k == 3) {
        u = 8 * cos(t) + 5 * cos(2 * t);
        v = 6 * sin(t) + 5 * sin(2 * t);
      }
      x[i] = u * cos(tilt) - v * sin(tilt);
      y[i] = u * sin(tilt) + v * cos(tilt);
    }
    whirl_plot_line(p, 0, x, y, N, &(whirl_plot_style){.label = names[k]});
    /* Keyphasor dot at t = 0. */
    whirl_plot_scatter(p, 0, x, y, NULL, 1,
                       &(whirl_plot_style){.color = whirl_plot_palette(k),
                                           .marker = WHIRL_PLOT_MARKER_CIRCLE, .marker_size = 5});
  }
  whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
  save_demo(p, "orbit");
  whirl_plot_free(p);
}

/* Polar: response vector of one mode through resonance (a circle), with speed labels. */
static void test_demo_polar(void **state) {
  (void)state;
  enum { N = 400 };
  double re[N], im[N];
  for (int i = 0; i < N; i++) {
    double r = 0.2 + 1.8 * i / (N - 1), d = 1 - r * r, e = 2 * 0.08 * r, m = d * d + e * e;
    re[i] = r * r * d / m; /* unbalance response ~ r^2 H(r) */
    im[i] = -r * r * e / m;
  }
  whirl_plot *p = whirl_plot_new(320, 320, 1);
  whirl_plot_title(p, "Polar plot, 1X vector at probe A");
  whirl_plot_axes(p, 0, "in phase [\u00b5m]", "quadrature [\u00b5m]",
                  WHIRL_PLOT_EQUAL_ASPECT | WHIRL_PLOT_GRID);
  whirl_plot_line(p, 0, re, im, N, NULL);
  static const double rr[4] = {0.8, 0.95, 1.0, 1.1};
  for (int k = 0; k < 4; k++) {
    int i = (int)lrint((rr[k] - 0.2) / 1.8 * (N - 1));
    whirl_plot_scatter(p, 0, &re[i], &im[i], NULL, 1,
                       &(whirl_plot_style){.color = {0, 0, 0, 1},
                                           .marker = WHIRL_PLOT_MARKER_SQUARE, .marker_size = 4});
    char lab[32];
    snprintf(lab, sizeof lab, "%.0f rpm", rr[k] * 3000);
    whirl_plot_text(p, 0, re[i], im[i], lab, WHIRL_PLOT_W, 5, 0);
  }
  save_demo(p, "polar");
  whirl_plot_free(p);
}

/* Mode shapes of a pinned-pinned shaft, nodes marked. */
static void test_demo_modeshape(void **state) {
  (void)state;
  enum { N = 13 };
  double z[N], w[N];
  whirl_plot *p = whirl_plot_new(400, 240, 1);
  whirl_plot_title(p, "Mode shapes");
  whirl_plot_axes(p, 0, "axial position z [m]", "deflection [-]", WHIRL_PLOT_GRID);
  whirl_plot_abline(p, 0, 0, 0, &(whirl_plot_style){.color = {0.5, 0.5, 0.5, 1}, .width = 0.6});
  static const whirl_plot_marker mk[3] = {WHIRL_PLOT_MARKER_CIRCLE, WHIRL_PLOT_MARKER_SQUARE,
                                          WHIRL_PLOT_MARKER_TRIANGLE};
  for (int m = 1; m <= 3; m++) {
    for (int i = 0; i < N; i++) {
      z[i] = 1.2 * i / (N - 1);
      w[i] = sin(m * PI * z[i] / 1.2);
    }
    char lab[32];
    snprintf(lab, sizeof lab, "mode %d: %.1f Hz", m, 21.3 * m * m);
    whirl_plot_line(p, 0, z, w, N, &(whirl_plot_style){.marker = mk[m - 1], .label = lab});
  }
  whirl_plot_limits(p, 0, NAN, NAN, -1.2, 1.2);
  whirl_plot_legend(p, 0, WHIRL_PLOT_SW);
  save_demo(p, "modeshape");
  whirl_plot_free(p);
}

/* Bifurcation diagram of the logistic map: 240 000 tiny points. */
static void test_demo_scatter(void **state) {
  (void)state;
  enum { NR = 1200, NK = 200 };
  double *x = malloc(NR * NK * sizeof *x), *y = malloc(NR * NK * sizeof *y);
  assert_non_null(x);
  assert_non_null(y);
  size_t n = 0;
  for (int i = 0; i < NR; i++) {
    double r = 2.8 + 1.2 * i / (NR - 1), v = 0.5;
    for (int k = 0; k < 300; k++) v = r * v * (1 - v);
    for (int k = 0; k < NK; k++) {
      v = r * v * (1 - v);
      x[n] = r;
      y[n] = v;
      n++;
    }
  }
  whirl_plot *p = whirl_plot_new(420, 280, 1);
  whirl_plot_title(p, "Bifurcation diagram (logistic map)");
  whirl_plot_axes(p, 0, "parameter r [-]", "x [-]", WHIRL_PLOT_TIGHT);
  whirl_plot_scatter(p, 0, x, y, NULL, n,
                     &(whirl_plot_style){.color = {0.1, 0.1, 0.1, 1}, .marker_size = 0.6});
  save_demo(p, "bifurcation");
  whirl_plot_free(p);
  free(x);
  free(y);
}

/* Heat maps: a spectrogram of a run-up (viridis) and a chaos map (diverging). */
static void test_demo_heatmap(void **state) {
  (void)state;
  enum { NX = 160, NY = 100 };
  static double z[NX * NY];
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++) {
      double rpm = 12000.0 * (i + 0.5) / NX, f = 400.0 * (j + 0.5) / NY, a = 1e-3;
      for (int o = 1; o <= 3; o++) {
        double d = (f - o * rpm / 60) / 4;
        a += exp(-d * d) / o;
      }
      double d = (f - 95) / 3;
      a += 0.3 * exp(-d * d);
      z[(size_t)j * NX + i] = 20 * log10(a);
    }
  whirl_plot *p = whirl_plot_new(420, 300, 1);
  whirl_plot_title(p, "Run-up spectrogram");
  whirl_plot_axes(p, 0, "speed [rpm]", "frequency [Hz]", WHIRL_PLOT_TIGHT);
  whirl_plot_heatmap(p, 0, z, NX, NY, 0, 12000, 0, 400);
  whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, -40, NAN, "amplitude [dB re 1 \u00b5m]", 0);
  whirl_plot_text(p, 0, 9000, 150, "1X", WHIRL_PLOT_SE, 2, -2);
  save_demo(p, "spectrogram");
  whirl_plot_free(p);

  static double lz[NX * NY];
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++) {
      double u = (i + 0.5) / NX - 0.5, v = (j + 0.5) / NY - 0.5;
      lz[(size_t)j * NX + i] = sin(9 * u) * cos(7 * v) - 0.3 + (u * u + v * v > 0.2 ? NAN : 0);
    }
  p = whirl_plot_new(420, 300, 1);
  whirl_plot_title(p, "Largest Lyapunov exponent");
  whirl_plot_axes(p, 0, "unbalance [g mm]", "clearance [\u00b5m]", WHIRL_PLOT_TIGHT);
  whirl_plot_heatmap(p, 0, lz, NX, NY, 10, 90, 50, 150);
  whirl_plot_colorbar(p, 0, WHIRL_PLOT_COOLWARM, -1.3, 1.3, "\u03bb\u2081 [1/s]", 0);
  save_demo(p, "chaosmap");
  whirl_plot_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ticks_linear),   cmocka_unit_test(test_tick_labels),
      cmocka_unit_test(test_ticks_log),      cmocka_unit_test(test_pad_range),
      cmocka_unit_test(test_colormaps),      cmocka_unit_test(test_save_formats),
      cmocka_unit_test(test_save_errors),    cmocka_unit_test(test_png_not_blank),
      cmocka_unit_test(test_bad_data),       cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_svg_repeatable), cmocka_unit_test(test_demo_campbell),
      cmocka_unit_test(test_demo_bode),      cmocka_unit_test(test_demo_orbit),
      cmocka_unit_test(test_demo_polar),     cmocka_unit_test(test_demo_modeshape),
      cmocka_unit_test(test_demo_scatter),   cmocka_unit_test(test_demo_heatmap),
  };
  return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
