/* `whirl sweep`: bifurcation diagrams and chaos maps (include/whirl/sweep.h)
 * over one or two parameters, in OpenMP threads and — when started by
 * mpirun — MPI ranks, resumable from a journal of completed points.
 *
 * MPI: initialised only when the process was launched by OpenMPI's mpirun
 * (OMPI_COMM_WORLD_SIZE in the environment), so plain runs never touch it.
 * Rank r computes the points with index % n_ranks == r; the points travel
 * to rank 0 as the same %.17g text lines the journal holds (exact round
 * trip), and rank 0 writes everything: the files are the serial run's bytes.
 *
 * Journal: DIR/journal-<rank>.txt, a header line with a fingerprint of the
 * model file and the sweep options, then one line per completed point,
 * flushed as it completes.  --resume reads every journal-*.txt in DIR
 * (complete, newline-terminated lines with the same fingerprint), skips
 * those points and appends to its own; a line cut by a kill is dropped (the
 * rank's own journal is truncated to its last complete line). */
#include <dirent.h>
#include <errno.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef WHIRL_HAVE_MPI
#include <mpi.h>
#endif

#include "cli/cli_impl.h"
#include "whirl/io.h"
#include "whirl/plot.h"
#include "whirl/spectrum.h"
#include "whirl/sweep.h"
#include "whirl/units.h"

#define JOURNAL_MAGIC "# whirl sweep journal 1"

static const cli_option sweep_options[] = {
    {"param", 1, "swept parameter PATH=FROM:TO:N (SI values): a model path (base_motion.y, masses[0].m, "
                 "journal_bearings[0].viscosity, ...) or speed [rad/s] or frequency [rad/s]; required"},
    {"param2", 1, "second parameter PATH=FROM:TO:N: a 2-D map (chaos) or a family of diagrams"},
    {"kind", 1, "bifurcation (default: Poincaré points vs the parameter) or chaos (two trajectories a point)"},
    {"t-end", 1, "run length per point with unit (200s, 500ms); whole excitation periods are run; required"},
    {"discard", 1, "fraction of each run discarded as transient (default 0.5; chaos 2/3 as in seed 000)"},
    {"probe", 1, "sampled node NODE[:x|y|r] (default: the first unbalance node, else the first node; coordinate "
                 "y for base motion in y only, else x)"},
    {"offset", 1, "initial offset NODE:DOF:VALUE[,...] (DOF x y z tx ty tz; VALUE in m or rad) of the first "
                  "trajectory; the second starts at (1 + 0.005) of it"},
    {"speed", 1, "constant spin speed (314rad/s, 3000rpm) unless swept (default: the model's operating.speed)"},
    {"kappa", 1, "chaos threshold 0 < kappa < 1 of the criterion |x - x~| > kappa A_x (default 0.1)"},
    {"strobe-phase", 1, "excitation phase of the Poincaré section in rad, or with deg (default 0)"},
    {"samples", 1, "samples per excitation period (default 32)"},
    {"lyapunov", 1, "largest Lyapunov exponent on every K-th value of each parameter (K >= 1; default none)"},
    {"rtol", 1, "relative tolerance of the transient (default 1e-6)"},
    {"atol", 1, "absolute tolerance on displacements in m or rad (default 1e-12; scale it with the model's "
                "lengths, e.g. a dimensionless model)"},
    {"atol-s", 1, "absolute tolerance on internal element states, e.g. Bouc-Wen forces in N (default 1e-9)"},
    {"at", 1, "phase portrait, Poincaré map and spectrum at the grid points nearest to V[,V...] (2-D: V1:V2)"},
    {"out", 1, "output directory (sweep.json, sweep.csv, plots, journal); required"},
    {"resume", 0, "continue a killed sweep from the journal in --out"},
    {"threads", 1, "OpenMP threads (default: all cores)"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

/* ---- parsing ------------------------------------------------------------------- */

static int parse_number(const char *text, double *v) {
  char *end = NULL;
  errno = 0;
  *v = strtod(text, &end);
  return end == text || *end || errno || !isfinite(*v) ? -1 : 0;
}

/* PATH=FROM:TO:N */
static int parse_param(const char *opt, const char *text, whirl_sweep_param *p) {
  const char *eq = strchr(text, '=');
  char buf[256];
  if (!eq || eq == text || (size_t)(eq - text) >= sizeof p->path || strlen(eq + 1) >= sizeof buf) goto bad;
  memcpy(p->path, text, (size_t)(eq - text));
  p->path[eq - text] = '\0';
  snprintf(buf, sizeof buf, "%s", eq + 1);
  char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2) goto bad;
  *c1 = *c2 = '\0';
  double n;
  if (parse_number(buf, &p->from) || parse_number(c1 + 1, &p->to) || parse_number(c2 + 1, &n) || n < 1 ||
      n > 100000 || n != floor(n))
    goto bad;
  p->n = (size_t)n;
  return 0;
bad:
  fprintf(stderr, "whirl sweep: --%s: expected PATH=FROM:TO:N with numbers in SI units and 1 <= N <= 100000 "
                  "(e.g. base_motion.y=0:8e-4:81), got '%s'\n", opt, text);
  return -1;
}

static int dof_index(const char *s, size_t len) {
  static const char *const names[6] = {"x", "y", "z", "tx", "ty", "tz"};
  for (int d = 0; d < 6; d++)
    if (strlen(names[d]) == len && strncmp(names[d], s, len) == 0) return d;
  return -1;
}

static int parse_offsets(const char *text, const whirl_model *md, const whirl_system *sys, double *off) {
  const char *p = text;
  for (;;) {
    const char *c1 = strchr(p, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2) goto bad;
    char *end = NULL;
    errno = 0;
    long id = strtol(p, &end, 10);
    if (end != c1 || errno) goto bad;
    int d = dof_index(c1 + 1, (size_t)(c2 - c1 - 1));
    if (d < 0) goto bad;
    const char *vend = strchr(c2 + 1, ',');
    char buf[64];
    size_t vl = vend ? (size_t)(vend - c2 - 1) : strlen(c2 + 1);
    if (vl == 0 || vl >= sizeof buf) goto bad;
    memcpy(buf, c2 + 1, vl);
    buf[vl] = '\0';
    double v;
    if (parse_number(buf, &v)) goto bad;
    long node = whirl_model_find_node(md, id);
    if (node < 0) {
      fprintf(stderr, "whirl sweep: --offset: the model has no node with id %ld\n", id);
      return WHIRL_EXIT_FAIL;
    }
    if (whirl_system_dof(sys, (size_t)node, d) < 0) {
      fprintf(stderr, "whirl sweep: --offset: node %ld has no live DOF %.*s\n", id, (int)(c2 - c1 - 1), c1 + 1);
      return WHIRL_EXIT_FAIL;
    }
    off[6 * (size_t)node + (size_t)d] += v;
    if (!vend) return WHIRL_EXIT_OK;
    p = vend + 1;
  }
bad:
  fprintf(stderr, "whirl sweep: --offset: expected NODE:DOF:VALUE[,...] (DOF x, y, z, tx, ty, tz; VALUE in m or "
                  "rad), got '%s'\n", text);
  return WHIRL_EXIT_USAGE;
}

static int parse_probe(const char *text, const whirl_model *md, whirl_sweep_opts *o) {
  char *end = NULL;
  errno = 0;
  long id = strtol(text, &end, 10);
  if (end == text || errno || (*end && *end != ':')) goto bad;
  if (*end == ':') {
    if (strcmp(end + 1, "x") == 0) o->coord = WHIRL_SWEEP_COORD_X;
    else if (strcmp(end + 1, "y") == 0) o->coord = WHIRL_SWEEP_COORD_Y;
    else if (strcmp(end + 1, "r") == 0) o->coord = WHIRL_SWEEP_COORD_R;
    else goto bad;
  }
  long node = whirl_model_find_node(md, id);
  if (node < 0) {
    fprintf(stderr, "whirl sweep: --probe: the model has no node with id %ld\n", id);
    return WHIRL_EXIT_FAIL;
  }
  o->probe = (size_t)node;
  return WHIRL_EXIT_OK;
bad:
  fprintf(stderr, "whirl sweep: --probe: expected NODE[:x|y|r], got '%s'\n", text);
  return WHIRL_EXIT_USAGE;
}

/* ---- journal ------------------------------------------------------------------------ */

/* FNV-1a 64 over bytes */
static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* Fingerprint of the model file and every option that changes results. */
static int fingerprint(const char *model_path, const whirl_sweep_opts *o, const char *const *texts, size_t n_texts,
                       uint64_t *out) {
  FILE *f = fopen(model_path, "rb");
  if (!f) return -1;
  uint64_t h = 1469598103934665603ull;
  char buf[8192];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) h = fnv(h, buf, n);
  fclose(f);
  char s[1024];
  int len = snprintf(s, sizeof s, "%d|%s|%.17g|%.17g|%zu|%s|%.17g|%.17g|%zu|%.17g|%.17g|%d|%.17g|%zu|%d|%.17g|%.17g|"
                     "%.17g|%zu|%.17g|%d|%.17g|%.17g|%.17g",
                     o->kind, o->p1.path, o->p1.from, o->p1.to, o->p1.n, o->p2.path, o->p2.from, o->p2.to, o->p2.n,
                     o->t_end, o->discard, o->samples_per_period, o->strobe_phase, o->probe, (int)o->coord, o->speed,
                     o->kappa, o->perturb_rel, o->lyapunov_every, o->lyap_d0, o->lyap_periods, o->rtol,
                     o->atol_q, o->atol_s);
  h = fnv(h, s, (size_t)len);
  for (size_t k = 0; k < n_texts; k++) {
    const char *t = texts[k] ? texts[k] : "";
    h = fnv(h, t, strlen(t) + 1);
  }
  *out = h;
  return 0;
}

typedef struct journal {
  FILE *fp;            /* own journal, append */
  size_t written;      /* lines written in this run */
  long stop_after;     /* WHIRL_SWEEP_STOP_AFTER: stop after this many (test hook); < 0 never */
  int failed;          /* a write failed */
} journal;

static int on_point(size_t index, const whirl_sweep_point *pt, void *ctx) {
  journal *j = ctx;
  if (j->stop_after >= 0 && (long)j->written >= j->stop_after) return 1;
  char *line = NULL;
  whirl_error err;
  if (whirl_sweep_point_format(index, pt, &line, &err)) return 1;
  if (fprintf(j->fp, "%s\n", line) < 0 || fflush(j->fp)) j->failed = 1;
  free(line);
  j->written++;
  if (j->failed) return 1;
  return j->stop_after >= 0 && (long)j->written >= j->stop_after;
}

/* Read one journal: header check, then complete lines into sw (done[] set).
 * Returns the byte length of the valid prefix in *valid_len. */
static int read_journal(const char *path, uint64_t fp, whirl_sweep *sw, unsigned char *done, long *valid_len) {
  FILE *f = fopen(path, "rb");
  *valid_len = 0;
  if (!f) return errno == ENOENT ? 0 : -1;
  size_t cap = 1 << 16;
  char *line = malloc(cap);
  int rc = 0, first = 1;
  long pos = 0;
  while (line) {
    size_t len = 0;
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n') {
      if (len + 2 > cap) {
        char *nl = realloc(line, cap *= 2);
        if (!nl) {
          rc = -1;
          goto out;
        }
        line = nl;
      }
      line[len++] = (char)c;
    }
    if (c == EOF) break; /* no newline: cut by a kill, dropped */
    line[len] = '\0';
    if (first) {
      char want[96];
      snprintf(want, sizeof want, "%s %016llx", JOURNAL_MAGIC, (unsigned long long)fp);
      if (strcmp(line, want) != 0) {
        fprintf(stderr, "whirl sweep: %s is the journal of a different sweep (model file or options changed); "
                        "remove it or run without --resume\n", path);
        rc = -2;
        goto out;
      }
      first = 0;
    } else {
      size_t idx;
      whirl_error err;
      if (whirl_sweep_point_parse(sw, line, &idx, &err)) {
        fprintf(stderr, "whirl sweep: %s: %s; remove the journal or run without --resume\n", path, err.message);
        rc = -2;
        goto out;
      }
      done[idx] = 1;
    }
    pos += (long)len + 1;
    *valid_len = pos;
  }
out:
  free(line);
  fclose(f);
  return rc;
}

/* --resume: every journal-*.txt of the directory. */
static int read_journals(const char *dir, uint64_t fp, whirl_sweep *sw, unsigned char *done, int rank,
                         long *own_len) {
  DIR *d = opendir(dir);
  *own_len = 0;
  if (!d) return 0;
  struct dirent *e;
  int rc = 0;
  char own[64];
  snprintf(own, sizeof own, "journal-%d.txt", rank);
  /* read in sorted order so a duplicated point resolves the same way everywhere */
  char **names = NULL;
  size_t n = 0, cap = 0;
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (strncmp(e->d_name, "journal-", 8) || l < 13 || strcmp(e->d_name + l - 4, ".txt")) continue;
    if (n == cap) {
      char **nn = realloc(names, (cap = cap ? 2 * cap : 8) * sizeof *names);
      if (!nn) break;
      names = nn;
    }
    names[n++] = strdup(e->d_name);
  }
  closedir(d);
  for (size_t a = 1; a < n; a++)
    for (size_t b = a; b > 0 && strcmp(names[b - 1], names[b]) > 0; b--) {
      char *t = names[b];
      names[b] = names[b - 1];
      names[b - 1] = t;
    }
  for (size_t k = 0; k < n && !rc; k++) {
    char *p = cli_join_path(dir, names[k]);
    long len = 0;
    rc = p ? read_journal(p, fp, sw, done, &len) : -1;
    if (!rc && strcmp(names[k], own) == 0) *own_len = len;
    free(p);
  }
  for (size_t k = 0; k < n; k++) free(names[k]);
  free(names);
  return rc;
}

/* ---- progress -------------------------------------------------------------------------- */

typedef struct progress_ctx {
  int on;
  int last;
} progress_ctx;

static void progress(size_t done, size_t total, void *ctx) {
  progress_ctx *pc = ctx;
  if (!pc->on || total == 0) return;
  int pct = (int)(100.0 * (double)done / (double)total);
  if (pct == pc->last) return;
  pc->last = pct;
  fprintf(stderr, "\rwhirl sweep: %3d %% (%zu of %zu points)", pct, done, total);
  if (done >= total) fputc('\n', stderr);
}

/* ---- outputs ------------------------------------------------------------------------------ */

static int write_outputs(const char *dir, const whirl_sweep *sw) {
  whirl_error err;
  whirl_error_clear(&err);
  char *json = NULL;
  char *pj = cli_join_path(dir, "sweep.json"), *pc = cli_join_path(dir, "sweep.csv");
  char *p1 = cli_join_path(dir, sw->kind == WHIRL_SWEEP_CHAOS ? "chaos.svg" : "bifurcation.svg");
  char *p2 = cli_join_path(dir, "amplitude.svg");
  whirl_status s = (!pj || !pc || !p1 || !p2) ? whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory")
                                              : WHIRL_OK;
  if (!s) s = whirl_sweep_to_json(sw, &json, &err);
  if (!s) s = whirl_write_file_atomic(pj, json, strlen(json), &err);
  if (!s) s = whirl_sweep_write_csv(sw, pc, &err);
  if (!s) s = sw->kind == WHIRL_SWEEP_CHAOS ? whirl_sweep_plot_chaos(sw, p1, &err)
                                           : whirl_sweep_plot_bifurcation(sw, p1, &err);
  if (!s && sw->kind == WHIRL_SWEEP_CHAOS) s = whirl_sweep_plot_amplitude(sw, p2, &err);
  free(json);
  free(pj);
  free(pc);
  free(p1);
  free(p2);
  if (s) {
    cli_report(&err);
    return WHIRL_EXIT_FAIL;
  }
  return WHIRL_EXIT_OK;
}

/* Phase portrait, Poincaré map and spectrum of the grid point nearest to
 * each --at value. */
static int write_at(const char *dir, const char *text, const whirl_model *md, const whirl_sweep_opts *o,
                    const whirl_sweep *sw) {
  char *copy = strdup(text), *save = NULL;
  if (!copy) return WHIRL_EXIT_FAIL;
  int rc = WHIRL_EXIT_OK, n = 0;
  for (char *tok = strtok_r(copy, ",", &save); tok && !rc; tok = strtok_r(NULL, ",", &save), n++) {
    double v1, v2 = 0.0;
    char *c = strchr(tok, ':');
    if (c) *c = '\0';
    if (parse_number(tok, &v1) || (c && parse_number(c + 1, &v2)) || (c && !o->p2.n) || (!c && o->p2.n)) {
      fprintf(stderr, "whirl sweep: --at: expected values V[,V...]%s, got '%s'\n", o->p2.n ? " as V1:V2" : "", text);
      rc = WHIRL_EXIT_USAGE;
      break;
    }
    size_t best = 0;
    double bd = INFINITY;
    for (size_t k = 0; k < sw->n1 * sw->n2; k++) {
      double d1 = (sw->pt[k].p1 - v1) / (fabs(o->p1.to - o->p1.from) + 1e-300);
      double d2 = o->p2.n ? (sw->pt[k].p2 - v2) / (fabs(o->p2.to - o->p2.from) + 1e-300) : 0.0;
      double d = d1 * d1 + d2 * d2;
      if (d < bd) bd = d, best = k;
    }
    whirl_trajectory *tr = NULL;
    whirl_error err;
    whirl_error_clear(&err);
    double t1 = 0, nu = 0;
    if (whirl_sweep_point_trajectory(md, o, best, &tr, &t1, &nu, &err)) {
      cli_report(&err);
      whirl_trajectory_free(tr);
      rc = WHIRL_EXIT_FAIL;
      break;
    }
    const whirl_sweep_point *pt = &sw->pt[best];
    char title[320], name[64];
    if (o->p2.n) snprintf(title, sizeof title, "%s = %.6g, %s = %.6g", o->p1.path, pt->p1, o->p2.path, pt->p2);
    else snprintf(title, sizeof title, "%s = %.6g", o->p1.path, pt->p1);
    size_t k0 = 0;
    while (k0 < tr->n_samples && tr->t[k0] < t1) k0++;
    size_t m = tr->n_samples - k0;
    int dsel = o->coord == WHIRL_SWEEP_COORD_Y ? 1 : 0;
    double *x = malloc((m ? m : 1) * sizeof *x), *xd = malloc((m ? m : 1) * sizeof *xd);
    whirl_status s = (!x || !xd) ? whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory") : WHIRL_OK;
    for (size_t k = 0; !s && k < m; k++) {
      x[k] = 1e3 * tr->q[6 * (k0 + k) + (size_t)dsel];
      xd[k] = 1e3 * tr->qd[6 * (k0 + k) + (size_t)dsel];
    }
    /* phase portrait */
    if (!s) {
      whirl_plot *p = whirl_plot_new(520, 420, 1);
      char xl[32], yl[32], tt[480];
      snprintf(xl, sizeof xl, "%s [mm]", dsel ? "y" : "x");
      snprintf(yl, sizeof yl, "d%s/dt [mm/s]", dsel ? "y" : "x");
      snprintf(tt, sizeof tt, "phase portrait, %s", title);
      s = p ? WHIRL_OK : WHIRL_ENOMEM;
      if (!s) s = whirl_plot_title(p, tt);
      if (!s) s = whirl_plot_axes(p, 0, xl, yl, WHIRL_PLOT_GRID);
      whirl_plot_style st = {.color = whirl_plot_palette(0), .width = 0.6};
      if (!s) s = whirl_plot_line(p, 0, x, xd, m, &st);
      snprintf(name, sizeof name, "phase_%d.svg", n);
      char *path = cli_join_path(dir, name);
      if (!s) s = whirl_plot_save(p, path, &err);
      free(path);
      whirl_plot_free(p);
    }
    /* Poincaré map */
    if (!s) {
      char tt[480], *path;
      snprintf(tt, sizeof tt, "Poincaré map, %s", title);
      snprintf(name, sizeof name, "poincare_%d.svg", n);
      path = cli_join_path(dir, name);
      size_t ns = whirl_poincare_sample(tr, 0, (size_t)sw->samples_per_period, t1, NULL, 0);
      double *sec = malloc((ns ? 4 * ns : 1) * sizeof *sec);
      if (sec) whirl_poincare_sample(tr, 0, (size_t)sw->samples_per_period, t1, sec, ns);
      s = sec ? whirl_poincare_plot(sec, ns, o->coord, tt, path, &err) : WHIRL_ENOMEM;
      free(sec);
      free(path);
    }
    /* spectrum of the kept part */
    if (!s && m >= 8) {
      whirl_spectrum *sp = NULL;
      double dt = tr->t[1] - tr->t[0];
      s = whirl_spectrum_amplitude(x, m, dt, WHIRL_WINDOW_HANN, 1, &sp, &err);
      if (!s) {
        whirl_plot *p = whirl_plot_new(520, 360, 1);
        char tt[480];
        snprintf(tt, sizeof tt, "spectrum of %s (Hann), %s; excitation %.4g Hz", dsel ? "y" : "x", title,
                 nu / 6.283185307179586);
        s = p ? WHIRL_OK : WHIRL_ENOMEM;
        if (!s) s = whirl_plot_title(p, tt);
        if (!s) s = whirl_plot_axes(p, 0, "frequency [Hz]", "amplitude 0-pk [mm]", WHIRL_PLOT_GRID | WHIRL_PLOT_LOGY);
        whirl_plot_style st = {.color = whirl_plot_palette(0)};
        if (!s) s = whirl_plot_line(p, 0, sp->freq, sp->amp, sp->n_freq, &st);
        snprintf(name, sizeof name, "spectrum_%d.svg", n);
        char *path = cli_join_path(dir, name);
        if (!s) s = whirl_plot_save(p, path, &err);
        free(path);
        whirl_plot_free(p);
      }
      whirl_spectrum_free(sp);
    }
    free(x);
    free(xd);
    whirl_trajectory_free(tr);
    if (s) {
      if (!err.code) whirl_error_set(&err, s, NULL, 0, 0, "--at plots: %s", whirl_status_string(s));
      cli_report(&err);
      rc = WHIRL_EXIT_FAIL;
    }
  }
  free(copy);
  return rc;
}

/* ---- MPI ------------------------------------------------------------------------------------ */

typedef struct mpi_info {
  int on, rank, size;
} mpi_info;

static mpi_info mpi_start(void) {
  mpi_info m = {0, 0, 1};
#ifdef WHIRL_HAVE_MPI
  const char *ws = getenv("OMPI_COMM_WORLD_SIZE");
  if (ws && atoi(ws) > 1) {
    if (MPI_Init(NULL, NULL) == MPI_SUCCESS) {
      m.on = 1;
      MPI_Comm_rank(MPI_COMM_WORLD, &m.rank);
      MPI_Comm_size(MPI_COMM_WORLD, &m.size);
    }
  }
#endif
  return m;
}

/* Agree on a status across ranks: the worst (highest) exit code. */
static int mpi_agree(const mpi_info *m, int rc) {
#ifdef WHIRL_HAVE_MPI
  if (m->on) {
    int all = rc;
    MPI_Allreduce(&rc, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
  }
#else
  (void)m;
#endif
  return rc;
}

/* Send every rank's newly computed points to rank 0 as text lines. */
static int mpi_gather(const mpi_info *m, whirl_sweep *sw, const unsigned char *skip) {
#ifdef WHIRL_HAVE_MPI
  if (!m->on) return 0;
  size_t total = sw->n1 * sw->n2, len = 0, cap = 1 << 12;
  char *buf = malloc(cap);
  int bad = !buf;
  for (size_t k = (size_t)m->rank; k < total && !bad && m->rank > 0; k += (size_t)m->size) {
    if (skip[k] || sw->pt[k].status == WHIRL_SWEEP_PT_PENDING) continue;
    char *line = NULL;
    whirl_error err;
    if (whirl_sweep_point_format(k, &sw->pt[k], &line, &err)) {
      bad = 1;
      break;
    }
    size_t l = strlen(line);
    if (len + l + 2 > cap) {
      while (len + l + 2 > cap) cap *= 2;
      char *nb = realloc(buf, cap);
      if (!nb) {
        free(line);
        bad = 1;
        break;
      }
      buf = nb;
    }
    memcpy(buf + len, line, l);
    buf[len + l] = '\n';
    len += l + 1;
    free(line);
  }
  if (mpi_agree(m, bad)) {
    free(buf);
    return -1;
  }
  if (len > 0x7fffffff) return -1;
  int mylen = (int)len, *lens = NULL, *displ = NULL;
  char *all = NULL;
  if (m->rank == 0) {
    lens = calloc((size_t)m->size, sizeof *lens);
    displ = calloc((size_t)m->size, sizeof *displ);
  }
  MPI_Gather(&mylen, 1, MPI_INT, lens, 1, MPI_INT, 0, MPI_COMM_WORLD);
  long tot = 0;
  if (m->rank == 0) {
    for (int r = 0; r < m->size; r++) {
      displ[r] = (int)tot;
      tot += lens[r];
    }
    all = malloc((size_t)tot + 1);
  }
  MPI_Gatherv(buf, mylen, MPI_CHAR, all, lens, displ, MPI_CHAR, 0, MPI_COMM_WORLD);
  free(buf);
  int rc = 0;
  if (m->rank == 0) {
    all[tot] = '\0';
    char *save = NULL;
    for (char *line = strtok_r(all, "\n", &save); line && !rc; line = strtok_r(NULL, "\n", &save)) {
      whirl_error err;
      size_t idx;
      if (whirl_sweep_point_parse(sw, line, &idx, &err)) {
        fprintf(stderr, "whirl sweep: MPI gather: %s\n", err.message);
        rc = -1;
      }
    }
    free(all);
    free(lens);
    free(displ);
  }
  return rc;
#else
  (void)m;
  (void)sw;
  (void)skip;
  return 0;
#endif
}

static void mpi_stop(const mpi_info *m) {
#ifdef WHIRL_HAVE_MPI
  if (m->on) MPI_Finalize();
#else
  (void)m;
#endif
}

/* ---- the command ------------------------------------------------------------------------------ */

static int sweep_main(const cli_command *cmd, const cli_args *args, const mpi_info *mpi) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl sweep %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  whirl_sweep_opts o = whirl_sweep_opts_default();
  if (!(v = cli_get(cmd, args, "param"))) {
    fprintf(stderr, "whirl sweep: --param PATH=FROM:TO:N is required\n");
    return WHIRL_EXIT_USAGE;
  }
  if (parse_param("param", v, &o.p1)) return WHIRL_EXIT_USAGE;
  if ((v = cli_get(cmd, args, "param2")) && parse_param("param2", v, &o.p2)) return WHIRL_EXIT_USAGE;
  static const char *const kind_names[] = {"bifurcation", "chaos", NULL};
  static const whirl_sweep_kind kinds[] = {WHIRL_SWEEP_BIFURCATION, WHIRL_SWEEP_CHAOS};
  int kind = -1;
  if (cli_keyword(cmd, args, "kind", kind_names, &kind)) return WHIRL_EXIT_USAGE;
  if (kind >= 0) o.kind = kinds[kind];
  o.discard = o.kind == WHIRL_SWEEP_CHAOS ? 2.0 / 3.0 : 0.5;
  if (!(v = cli_get(cmd, args, "t-end"))) {
    fprintf(stderr, "whirl sweep: --t-end is required (e.g. --t-end 200s)\n");
    return WHIRL_EXIT_USAGE;
  }
  int r = cli_parse_time(v, &o.t_end);
  if (r || !(o.t_end > 0)) {
    fprintf(stderr, "whirl sweep: --t-end: expected a positive time with unit (200s, 500ms), got '%s'%s\n", v,
            r == -2 ? " (no unit)" : "");
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "discard")) && (parse_number(v, &o.discard) || !(o.discard >= 0 && o.discard < 1))) {
    fprintf(stderr, "whirl sweep: --discard: expected a fraction in [0, 1), got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "kappa")) && (parse_number(v, &o.kappa) || !(o.kappa > 0 && o.kappa < 1))) {
    fprintf(stderr, "whirl sweep: --kappa: expected a number in (0, 1), got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "strobe-phase"))) {
    char *end = NULL;
    o.strobe_phase = strtod(v, &end);
    if (end != v && strcmp(end, "deg") == 0) o.strobe_phase *= 3.14159265358979323846 / 180.0;
    else if (end == v || (*end && strcmp(end, "rad") != 0) || !isfinite(o.strobe_phase)) {
      fprintf(stderr, "whirl sweep: --strobe-phase: expected an angle in rad (or with deg), got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
  }
  double num;
  if ((v = cli_get(cmd, args, "samples"))) {
    if (parse_number(v, &num) || num < 1 || num > 100000 || num != floor(num)) {
      fprintf(stderr, "whirl sweep: --samples: expected an integer 1..100000, got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
    o.samples_per_period = (int)num;
  }
  if ((v = cli_get(cmd, args, "lyapunov"))) {
    if (parse_number(v, &num) || num < 1 || num > 100000 || num != floor(num)) {
      fprintf(stderr, "whirl sweep: --lyapunov: expected an integer K >= 1, got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
    o.lyapunov_every = (size_t)num;
  }
  if ((v = cli_get(cmd, args, "rtol")) && (parse_number(v, &o.rtol) || !(o.rtol > 0 && o.rtol < 0.1))) {
    fprintf(stderr, "whirl sweep: --rtol: expected a number in (0, 0.1), got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "atol")) && (parse_number(v, &o.atol_q) || !(o.atol_q > 0 && isfinite(o.atol_q)))) {
    fprintf(stderr, "whirl sweep: --atol: expected a positive number, got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "atol-s")) && (parse_number(v, &o.atol_s) || !(o.atol_s > 0 && isfinite(o.atol_s)))) {
    fprintf(stderr, "whirl sweep: --atol-s: expected a positive number, got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "threads"))) {
    if (parse_number(v, &num) || num < 1 || num > 1024 || num != floor(num)) {
      fprintf(stderr, "whirl sweep: --threads: expected an integer 1..1024, got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
    o.threads = (int)num;
  }
  whirl_error err;
  whirl_error_clear(&err);
  if ((v = cli_get(cmd, args, "speed")) && whirl_parse_speed(v, &o.speed, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl sweep: --speed: %s\n", err.message);
    return WHIRL_EXIT_USAGE;
  }
  const char *out = cli_get(cmd, args, "out");
  if (!out || !*out) {
    fprintf(stderr, "whirl sweep: --out DIR is required\n");
    return WHIRL_EXIT_USAGE;
  }
  int resume = cli_get(cmd, args, "resume") != NULL;

  whirl_model *model = NULL;
  whirl_system *sys = NULL;
  double *off = NULL;
  whirl_sweep *sw = NULL;
  unsigned char *skip = NULL;
  journal jn = {NULL, 0, -1, 0};
  char *jpath = NULL;
  int rc;
  if ((rc = cli_load_system(path, &model, &sys))) goto done;
  /* default probe and coordinate */
  o.probe = model->n_unbalances ? model->unbalances[0].node : 0;
  o.coord = model->base_motion.present && model->base_motion.amp[WHIRL_DOF_X] == 0.0 &&
                    model->base_motion.amp[WHIRL_DOF_Y] != 0.0
                ? WHIRL_SWEEP_COORD_Y
                : WHIRL_SWEEP_COORD_X;
  if ((v = cli_get(cmd, args, "probe")) && (rc = parse_probe(v, model, &o))) goto done;
  off = calloc(sys->n_full, sizeof *off);
  if (!off) {
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if ((v = cli_get(cmd, args, "offset")) && (rc = parse_offsets(v, model, sys, off))) goto done;
  /* an offset at a rigid link's master moves its slaves with it (the
   * transient refuses slave entries that are not the master's rigid motion) */
  whirl_system_fill_dependent(sys, off, 1);
  o.q_offset = off;
  if (whirl_sweep_check(model, &o, &err) || whirl_sweep_new(&o, &sw, &err)) {
    if (!err.file[0] && err.line > 0) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  size_t total = sw->n1 * sw->n2;
  skip = calloc(total, 1);
  if (!skip) {
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  /* journal */
  const char *texts[] = {cli_get(cmd, args, "offset")};
  uint64_t fpr = 0;
  if (fingerprint(path, &o, texts, 1, &fpr)) {
    fprintf(stderr, "whirl sweep: cannot read '%s': %s\n", path, strerror(errno));
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (whirl_mkdir_p(out, &err)) {
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  char jname[64];
  snprintf(jname, sizeof jname, "journal-%d.txt", mpi->rank);
  jpath = cli_join_path(out, jname);
  long own_len = 0;
  rc = 0;
  if (resume) {
    int jr = read_journals(out, fpr, sw, skip, mpi->rank, &own_len);
    if (jr) rc = WHIRL_EXIT_FAIL;
  } else if (mpi->rank == 0) {
    /* a fresh run: old journals of any rank are void */
    DIR *d = opendir(out);
    struct dirent *e;
    while (d && (e = readdir(d))) {
      size_t l = strlen(e->d_name);
      if (strncmp(e->d_name, "journal-", 8) == 0 && l > 12 && strcmp(e->d_name + l - 4, ".txt") == 0) {
        char *p = cli_join_path(out, e->d_name);
        if (p) unlink(p);
        free(p);
      }
    }
    if (d) closedir(d);
  }
#ifdef WHIRL_HAVE_MPI
  if (mpi->on) MPI_Barrier(MPI_COMM_WORLD); /* rank 0's clean-up before anyone writes */
#endif
  if ((rc = mpi_agree(mpi, rc))) goto done;
  if (resume && own_len > 0) {
    /* drop a line cut by a kill, then append */
    if (truncate(jpath, own_len) != 0) {
      fprintf(stderr, "whirl sweep: cannot truncate %s: %s\n", jpath, strerror(errno));
      rc = WHIRL_EXIT_FAIL;
    }
    jn.fp = rc ? NULL : fopen(jpath, "ab");
  } else {
    jn.fp = fopen(jpath, "wb");
    if (jn.fp) fprintf(jn.fp, "%s %016llx\n", JOURNAL_MAGIC, (unsigned long long)fpr), fflush(jn.fp);
  }
  if (!jn.fp) {
    fprintf(stderr, "whirl sweep: cannot write %s: %s\n", jpath, strerror(errno));
    rc = WHIRL_EXIT_FAIL;
  }
  if ((rc = mpi_agree(mpi, rc))) goto done;
  const char *sa = getenv("WHIRL_SWEEP_STOP_AFTER");
  if (sa && *sa) jn.stop_after = atol(sa);

  o.skip = skip;
  o.rank = mpi->rank;
  o.n_ranks = mpi->size;
  o.on_point = on_point;
  o.on_point_ctx = &jn;
  progress_ctx pc = {mpi->rank == 0 && cli_show_progress(cmd, args), -1};
  o.progress = progress;
  o.progress_ctx = &pc;
#ifdef __GLIBC__
  /* Every point allocates and frees its two trajectories (seed 000: ~0.2 MB each at 64
   * samples a period), above glibc's mmap threshold: fresh pages per point (page faults),
   * then munmap / heap trimming with TLB shootdowns across the threads.  Keeping them in
   * the heap saves ~20 % of the CPU time of seed 000's chaos map (bench/bench_sweep
   * --seed000); the numbers are unchanged.  A process-wide setting, so in the CLI only. */
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  whirl_status s = whirl_sweep_run(model, &o, sw, &err);
  if (pc.on && pc.last >= 0 && pc.last < 100) fputc('\n', stderr);
  fclose(jn.fp);
  jn.fp = NULL;
  if (s) {
    if (s == WHIRL_EINTERNAL && jn.stop_after >= 0)
      fprintf(stderr, "whirl sweep: stopped after %zu points (WHIRL_SWEEP_STOP_AFTER); continue with --resume\n",
              jn.written);
    else {
      if (!err.file[0] && err.line > 0) snprintf(err.file, sizeof err.file, "%s", path);
      cli_report(&err);
    }
    rc = WHIRL_EXIT_FAIL;
  }
  if (jn.failed) {
    fprintf(stderr, "whirl sweep: writing the journal %s failed\n", jpath);
    rc = WHIRL_EXIT_FAIL;
  }
  if ((rc = mpi_agree(mpi, rc))) goto done;
  if (mpi_gather(mpi, sw, skip)) {
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (mpi->rank == 0) {
    whirl_sweep_count(sw);
    if ((rc = write_outputs(out, sw))) goto done;
    if ((v = cli_get(cmd, args, "at")) && (rc = write_at(out, v, model, &o, sw))) goto done;
    const whirl_sweep_stats *st = &sw->stats;
    printf("whirl sweep: %s, %s over %s (%zu)", path, sw->kind == WHIRL_SWEEP_CHAOS ? "chaos map" : "bifurcation diagram",
           o.p1.path, sw->n1);
    if (o.p2.n) printf(" x %s (%zu)", o.p2.path, sw->n2);
    printf(", %zu points: %zu ok, %zu events, %zu failed", total, st->n_ok, st->n_event, st->n_failed);
    if (sw->kind == WHIRL_SWEEP_CHAOS) printf(", %zu chaotic", st->n_chaotic);
    if (st->n_lyapunov) printf(", %zu Lyapunov exponents", st->n_lyapunov);
    printf("; %zu computed now (%zu from the journal)%s, %.3g s\n", st->n_computed, resume ? st->n_skipped : 0,
           mpi->on ? " on rank 0" : "", st->seconds);
    if (st->n_failed && err.message[0]) fprintf(stderr, "whirl sweep: warning: first failure: %s\n", err.message);
  }
done:
  if (jn.fp) fclose(jn.fp);
  free(jpath);
  free(skip);
  whirl_sweep_free(sw);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

static int run_sweep(const cli_command *cmd, const cli_args *args) {
  mpi_info m = mpi_start();
  int rc = sweep_main(cmd, args, &m);
  mpi_stop(&m);
  return rc;
}

const cli_command cli_cmd_sweep = {
    "sweep",
    "MODEL --param PATH=FROM:TO:N [--param2 PATH=FROM:TO:N] [--kind bifurcation|chaos] --t-end T "
    "[--discard F] [--probe NODE[:x|y|r]] [--offset NODE:DOF:V] [--speed S] [--kappa K] [--strobe-phase P] "
    "[--samples N] [--lyapunov K] [--rtol R] [--atol A] [--atol-s A] [--at V,...] --out DIR [--resume] [--threads N] [--quiet]",
    "parameter studies of the transient: bifurcation diagrams, chaos maps, Lyapunov exponents",
    "Runs the transient at every value of one parameter (or on a grid of two) with the spin\n"
    "held at --speed.  The excitation is the model's base motion, else its first harmonic\n"
    "load, else the unbalance at the spin speed; each run starts on the Poincaré section\n"
    "(excitation phase --strobe-phase) and lasts the whole excitation periods in --t-end.\n"
    "bifurcation: the probe's position once per excitation period over the kept part of the\n"
    "run (after --discard) vs the parameter.  chaos: two runs from initial states --offset\n"
    "and 1.005 x --offset; chaotic in x when |x - x~| > kappa A_x somewhere in the kept part,\n"
    "A_x = (max x - min x)/2 (seed 000's wandering-trajectories criterion).  --lyapunov K\n"
    "adds the largest Lyapunov exponent (Benettin renormalisation) on every K-th value.\n"
    "--out DIR gets sweep.json, sweep.csv, bifurcation.svg or chaos.svg and amplitude.svg,\n"
    "and with --at phase_N.svg, poincare_N.svg, spectrum_N.svg.  Points run in OpenMP\n"
    "threads; under mpirun (mpirun -n 2 whirl sweep ...) the points are spread over the\n"
    "ranks and rank 0 writes the same files as a serial run.  Completed points are\n"
    "journalled in DIR (journal-RANK.txt); --resume continues a killed sweep and gives the\n"
    "same files as an uninterrupted run.  Exit status: 0 done (failed points are marked in\n"
    "the results), 1 bad model or options, interrupted, 2 bad command line.",
    sweep_options,
    run_sweep};
