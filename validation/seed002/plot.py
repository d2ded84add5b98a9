#!/usr/bin/env python3
"""Figures of the seed-002 validation as plain SVG (no plotting library on the
machine): plot.py OUT FIGDIR.  Reads OUT/<sweep>/sweep.json (run.sh).
  bifurcation_k<k>.svg  D_i at the Poincaré sections vs A, all a and journals
  poincare_k<k>.svg     section points (x, y) of journal 1, a = 0.5 l, at
                        A = 3e-4, 5e-4, 7e-4 m, relative to their mean, in nm
  printed_events.svg    printed variant: film-rupture time vs A
"""
import json, math, os, sys

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def nice_ticks(lo, hi, n=5):
    if hi <= lo:
        hi = lo + (abs(lo) or 1.0) * 1e-6
    span = hi - lo
    step = 10 ** math.floor(math.log10(span / n))
    for m in (1, 2, 5, 10):
        if span / (m * step) <= n:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-9 * step:
        out.append(0.0 if abs(t) < 1e-9 * step else t)
        t += step
    return out, step


def fmt(v, step):
    d = max(0, -int(math.floor(math.log10(step)))) if step < 1 else 0
    return "%.*f" % (d, v)


class Plot:
    def __init__(self, w, h, title):
        self.w, self.h, self.el = w, h, []
        self.el.append('<text x="%d" y="18" font-size="14" text-anchor="middle">%s</text>' % (w / 2, title))

    def panel(self, x0, y0, pw, ph, xr, yr, xlabel, ylabel, sub=""):
        self.p = (x0, y0, pw, ph, xr, yr)
        el = self.el
        el.append('<rect x="%g" y="%g" width="%g" height="%g" fill="none" stroke="black"/>' % (x0, y0, pw, ph))
        xt, xs = nice_ticks(*xr)
        yt, ys = nice_ticks(*yr)
        for t in xt:
            X = self.X(t)
            el.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#ddd"/>' % (X, y0, X, y0 + ph))
            el.append('<text x="%g" y="%g" font-size="11" text-anchor="middle">%s</text>' % (X, y0 + ph + 14, fmt(t, xs)))
        for t in yt:
            Y = self.Y(t)
            el.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#ddd"/>' % (x0, Y, x0 + pw, Y))
            el.append('<text x="%g" y="%g" font-size="11" text-anchor="end">%s</text>' % (x0 - 4, Y + 4, fmt(t, ys)))
        el.append('<text x="%g" y="%g" font-size="12" text-anchor="middle">%s</text>' % (x0 + pw / 2, y0 + ph + 30, xlabel))
        el.append('<text x="%g" y="%g" font-size="12" text-anchor="middle" transform="rotate(-90 %g %g)">%s</text>'
                  % (x0 - 48, y0 + ph / 2, x0 - 48, y0 + ph / 2, ylabel))
        if sub:
            el.append('<text x="%g" y="%g" font-size="12" text-anchor="middle">%s</text>' % (x0 + pw / 2, y0 - 6, sub))

    def X(self, v):
        x0, y0, pw, ph, xr, yr = self.p
        return x0 + (v - xr[0]) / (xr[1] - xr[0]) * pw

    def Y(self, v):
        x0, y0, pw, ph, xr, yr = self.p
        return y0 + ph - (v - yr[0]) / (yr[1] - yr[0]) * ph

    def points(self, pts, color, r=1.6):
        for x, y in pts:
            self.el.append('<circle cx="%.2f" cy="%.2f" r="%g" fill="%s"/>' % (self.X(x), self.Y(y), r, color))

    def legend(self, x, y, items):
        for k, (name, color) in enumerate(items):
            self.el.append('<circle cx="%g" cy="%g" r="4" fill="%s"/>' % (x, y + 16 * k, color))
            self.el.append('<text x="%g" y="%g" font-size="11">%s</text>' % (x + 8, y + 16 * k + 4, name))

    def save(self, path):
        with open(path, "w") as f:
            f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif">\n'
                    '<rect width="100%%" height="100%%" fill="white"/>\n' % (self.w, self.h))
            f.write("\n".join(self.el))
            f.write("\n</svg>\n")


def load(out, name):
    p = os.path.join(out, name, "sweep.json")
    return json.load(open(p)) if os.path.exists(p) else None


def bifurcation(out, figdir, k):
    series = []
    for a in ("0.5", "0.4", "0.2"):
        for j in ("1", "2"):
            sw = load(out, "corr_k%s_a%s_j%s" % (k, a, j))
            if sw:
                pts = [(p["p1"] * 1e3, math.hypot(s[0], s[1]) * 1e6) for p in sw["points"] for s in p["poincare"]]
                series.append(("a = %s l, journal %s" % (a, j), pts))
    allp = [q for _, s in series for q in s]
    ylo, yhi = min(q[1] for q in allp), max(q[1] for q in allp)
    pad = 0.05 * (yhi - ylo or abs(yhi) or 1)
    pl = Plot(760, 460, "Seed 002, corrected model, k = %s N/m: D_i at the Poincaré sections (last half of each run)" % k)
    pl.panel(80, 40, 480, 360, (0, 0.8), (ylo - pad, yhi + pad), "A [mm]", "D_i = sqrt(x² + y²) [µm]")
    for c, (name, pts) in enumerate(series):
        pl.points(pts, COLORS[c])
    pl.legend(575, 60, [(n, COLORS[c]) for c, (n, _) in enumerate(series)])
    spread = 0.0
    for _, pts in series:
        by = {}
        for A, D in pts:
            by.setdefault(A, []).append(D)
        spread = max([spread] + [max(v) - min(v) for v in by.values()])
    pl.el.append('<text x="575" y="170" font-size="11">each A: ~115 section points;</text>')
    pl.el.append('<text x="575" y="185" font-size="11">largest spread %.2g µm</text>' % spread)
    pl.el.append('<text x="575" y="200" font-size="11">(clearance = 10 µm)</text>')
    pl.save(os.path.join(figdir, "bifurcation_k%s.svg" % k))


NOTE = {
    "1e10": "clearance = 10 000 nm. Two clusters 0.015 nm apart: the slowly decaying half-speed whirl (+ integration noise)",
    "1e8": "clearance = 10 000 nm. Spread of a few nm: half-speed whirl and integration noise; period 1",
    "1e6": "clearance = 10 000 nm. Vertical spread: the start transient of the mount modes (zeta ~ 0.01), "
           "1700x smaller in a 24 s run",
}


def poincare(out, figdir, k, prefix="corr", a="0.5", note=NOTE):
    sw = load(out, "%s_k%s_a%s_j1" % (prefix, k, a))
    pl = Plot(960, 380, "Seed 002, corrected model, k = %s N/m, a = %s l: Poincaré sections of journal 1 (x, y about their mean)" % (k, a))
    for c, A in enumerate((3e-4, 5e-4, 7e-4)):
        p = min(sw["points"], key=lambda p: abs(p["p1"] - A))
        s = p["poincare"]
        mx = sum(q[0] for q in s) / len(s); my = sum(q[1] for q in s) / len(s)
        pts = [((q[0] - mx) * 1e9, (q[1] - my) * 1e9) for q in s]
        r = max(max(abs(q[0]) for q in pts), max(abs(q[1]) for q in pts), 1e-3) * 1.2
        pl.panel(80 + 300 * c, 50, 220, 260, (-r, r), (-r, r), "x - mean [nm]", "y - mean [nm]" if c == 0 else "",
                 "A = %.0e m: %d points" % (p["p1"], len(s)))
        pl.points(pts, COLORS[c], 2)
    pl.el.append('<text x="480" y="370" font-size="11" text-anchor="middle">%s</text>' % note.get(k, ""))
    pl.save(os.path.join(figdir, "poincare_k%s.svg" % k))


def printed(out, figdir):
    series = []
    for c, a in enumerate(("0.5", "0.4")):
        sw = load(out, "printed_k1e10_a%s_j1" % a)
        if sw:
            series.append(("a = %s l" % a, [(p["p1"] * 1e3, p["t_stop_s"] * 1e3) for p in sw["points"]]))
    allp = [q for _, s in series for q in s]
    pl = Plot(760, 440, "Seed 002 AS PRINTED, k = 1e10 N/m, unloaded, eps0 = 0.1: time of film rupture (eps = 0.95)")
    pl.panel(80, 40, 480, 340, (0, 0.8), (0, max(q[1] for q in allp) * 1.2), "A [mm]", "rupture time [ms]")
    for c, (name, pts) in enumerate(series):
        pl.points(pts, COLORS[c], 3 - c)
    pl.legend(575, 60, [(n, COLORS[c]) for c, (n, _) in enumerate(series)])
    pl.el.append('<text x="575" y="110" font-size="11">every run ends in an event:</text>')
    pl.el.append('<text x="575" y="125" font-size="11">no Poincaré points at any A</text>')
    pl.save(os.path.join(figdir, "printed_events.svg"))


if __name__ == "__main__":
    out, figdir = sys.argv[1], sys.argv[2]
    os.makedirs(figdir, exist_ok=True)
    for k in ("1e10", "1e8", "1e6"):
        bifurcation(out, figdir, k)
        poincare(out, figdir, k)
    printed(out, figdir)
