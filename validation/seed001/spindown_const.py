#!/usr/bin/env python3
"""Constant-torque spin-down of the seed-001 rotor (spindown.md): the speed
against the closed form, the envelopes and the figure.
Usage: spindown_const.py NONLINEAR.csv [LINEAR.csv] [--svg FILE]

* Speed: with a constant resisting torque T and no unbalance the spin
  equation is Jp W' = -T, so W(t) = W0 - T t / Jp (reference note:
  T = 0.001 N m, Jp = 6.509e-3 kg m^2).  Printed: the largest deviation of
  the CSV's speed from that line, the slope of a least-squares line and its
  Jp, and the largest deviation from the fitted line (what any coupling of
  the whirl into the spin, e.g. an unbalance reaction, would leave).
* Envelopes: per 1-s window the largest hub tilt |(tx, ty)| (node 3, the
  centre of mass; equal to the rigid rotor's tilt) and the largest radial
  vibration |(x, y)| at the lower (2) and upper (4) bearing and the hub (3)
  (the operating point is on the axis); the largest values after the first
  10 % of the run and below 120 rad/s with time and speed, the local maxima
  of the tilt envelope, the time where 61.3 rad/s is passed.
* --svg: hub tilt and lower-bearing radial envelopes vs time (both runs),
  with the time axis also labelled in speed, 61.3 rad/s and the largest
  values below 120 rad/s (the passage through the veering) marked;
  plain SVG (no plotting library on the machine; rsvg-convert makes a PNG)."""
import csv, math, sys

T, JP, W0 = 0.001, 6.509e-3, 314.0
args = [a for a in sys.argv[1:]]
svg = None
if "--svg" in args:
    i = args.index("--svg"); svg = args[i + 1]; del args[i:i + 2]
paths = args


def read(path, W=1.0):
    """Per-window envelopes and the speed check of one transient.csv."""
    wins = {}  # window -> [t0, mean-speed sum, n, (max, t, speed) for tilt3, r2, r3, r4]
    n = 0; sx = sy = sxx = sxy = 0.0; dev_cf = 0.0; rows = []
    t61 = None; prev = None
    with open(path) as f:
        rd = csv.reader(f)
        head = next(rd)
        col = {h.split(" ")[0]: i for i, h in enumerate(head)}
        it, isp = col["t"], col["speed"]
        ix = {nd: (col["n%d_x" % nd], col["n%d_y" % nd], col["n%d_tx" % nd], col["n%d_ty" % nd]) for nd in (2, 3, 4)}
        for row in rd:
            t = float(row[it]); s = float(row[isp])
            n += 1; sx += t; sy += s; sxx += t * t; sxy += t * s
            dev_cf = max(dev_cf, abs(s - (W0 - T * t / JP)))
            if prev and prev[1] > 61.3 >= s:
                t61 = prev[0] + (prev[1] - 61.3) / (prev[1] - s) * (t - prev[0])
            prev = (t, s)
            if n % 500 == 1: rows.append((t, s))
            w = int(t / W)
            e = wins.get(w)
            if e is None:
                e = wins[w] = [w * W, 0.0, 0, [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]]
            e[1] += s; e[2] += 1
            q = [float(row[k]) for k in ix[3]]
            v = (math.hypot(q[2], q[3]),
                 math.hypot(float(row[ix[2][0]]), float(row[ix[2][1]])),
                 math.hypot(q[0], q[1]),
                 math.hypot(float(row[ix[4][0]]), float(row[ix[4][1]])))
            for k in range(4):
                if v[k] > e[3 + k][0]: e[3 + k] = [v[k], t, s]
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx); icpt = (sy - slope * sx) / n
    dev_fit = 0.0
    with open(path) as f:  # second pass: deviation from the fitted line
        rd = csv.reader(f); next(rd)
        for row in rd:
            dev_fit = max(dev_fit, abs(float(row[isp]) - (icpt + slope * float(row[it]))))
    wl = [wins[k] for k in sorted(wins)]
    full = max(e[2] for e in wl)
    wl = [e for e in wl if e[2] >= full // 2]  # the end sample alone is no window
    return dict(wins=wl, slope=slope, icpt=icpt, dev_cf=dev_cf, dev_fit=dev_fit, t61=t61, rows=rows)


runs = [(p, read(p)) for p in paths]
names = ["tilt hub [mrad]", "radial lower bearing (2) [mm]", "radial hub (3) [mm]", "radial upper bearing (4) [mm]"]
for p, r in runs:
    wl = r["wins"]; t_end = wl[-1][0] + 1.0
    print("== %s" % p)
    print("speed: max |W - (W0 - T t/Jp)| = %.3e rad/s (Jp %.4e, T %.4g); fitted slope %.9e rad/s^2 (T/slope = "
          "Jp %.6e kg m^2), intercept %.9f rad/s, max deviation from the fitted line %.3e rad/s; 61.3 rad/s at "
          "t = %.2f s (closed form %.2f s)"
          % (r["dev_cf"], JP, T, r["slope"], -T / r["slope"], r["icpt"], r["dev_fit"], r["t61"] or float("nan"),
             (W0 - 61.3) * JP / T))
    print("window [s]  mean speed  " + "  ".join(names))
    for k, e in enumerate(wl):
        if k % 50 == 0 or k == len(wl) - 1:
            print("%8.0f  %9.3f  " % (e[0], e[1] / e[2]) + "  ".join("%10.5f" % (1e3 * e[3 + i][0]) for i in range(4)))
    skip = [e for e in wl if e[0] >= 0.1 * t_end]
    for i, nm in enumerate(names):
        m = max(skip, key=lambda e: e[3 + i][0])
        print("largest %s after %.0f s: %.5g at t = %.2f s, speed %.3f rad/s"
              % (nm, 0.1 * t_end, 1e3 * m[3 + i][0], m[3 + i][1], m[3 + i][2]))
        low = [e for e in wl if e[3 + i][2] < 120.0]  # the passage through the veering (~85 rad/s)
        if low:
            m = max(low, key=lambda e: e[3 + i][0])
            print("  below 120 rad/s: %.5g at t = %.2f s, speed %.3f rad/s" % (1e3 * m[3 + i][0], m[3 + i][1], m[3 + i][2]))
    e0 = wl[0]
    print("first window: " + ", ".join("%s %.4g" % (nm, 1e3 * e0[3 + i][0]) for i, nm in enumerate(names)))
    # local maxima of the tilt envelope (larger than the 20 windows either side), after 10 %
    loc = [e for k, e in enumerate(wl) if 20 <= k < len(wl) - 20 and e[0] >= 0.1 * t_end and
           e[3][0] > max(x[3][0] for x in wl[k - 20:k]) and e[3][0] > max(x[3][0] for x in wl[k + 1:k + 21])]
    big = sorted(loc, key=lambda e: -e[3][0])[:6]
    for e in sorted(big, key=lambda e: e[0]):
        print("  local maximum of the tilt envelope: %.4g mrad at t = %.2f s, speed %.3f rad/s"
              % (1e3 * e[3][0], e[3][1], e[3][2]))

if svg:
    Wd, Hd, L, R, Tm, B, gap = 720, 520, 70, 20, 40, 50, 40
    ph = (Hd - Tm - B - gap) / 2
    t_max = max(r["wins"][-1][0] + 1 for _, r in runs)
    cols = ["#1f77b4", "#d62728"]
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">'
           % (Wd, Hd), '<rect width="100%" height="100%" fill="white"/>']
    def X(t): return L + (Wd - L - R) * t / t_max
    for pi_, (k, lab, sc) in enumerate(((3, "hub tilt |(θx, θy)| [mrad]", 1e3), (4, "lower bearing |(x, y)| [mm]", 1e3))):
        y0 = Tm + pi_ * (ph + gap)
        vmax = max(max(e[k][0] for e in r["wins"]) for _, r in runs) * sc * 1.08
        step = 10 ** math.floor(math.log10(vmax / 6))
        for mult in (1, 2, 5, 10):
            if vmax / (mult * step) <= 6: step *= mult; break
        def Y(v): return y0 + ph - ph * v / vmax
        out.append('<rect x="%g" y="%g" width="%g" height="%g" fill="none" stroke="black"/>' % (L, y0, Wd - L - R, ph))
        v = 0.0
        while v <= vmax:
            out.append('<line x1="%g" x2="%g" y1="%g" y2="%g" stroke="#ddd"/>' % (L, Wd - R, Y(v), Y(v)))
            out.append('<text x="%g" y="%g" text-anchor="end">%g</text>' % (L - 4, Y(v) + 4, round(v, 6)))
            v += step
        for tt in range(0, int(t_max) + 1, 200):
            out.append('<line x1="%g" x2="%g" y1="%g" y2="%g" stroke="#ddd"/>' % (X(tt), X(tt), y0, y0 + ph))
            out.append('<text x="%g" y="%g" text-anchor="middle">%d</text>' % (X(tt), y0 + ph + 14, tt))
            out.append('<text x="%g" y="%g" text-anchor="middle" fill="#555">%.0f rad/s</text>'
                       % (X(tt), y0 - 4, W0 - T * tt / JP))
        out.append('<text x="14" y="%g" transform="rotate(-90 14 %g)" text-anchor="middle">%s</text>'
                   % (y0 + ph / 2, y0 + ph / 2, lab))
        t61 = (W0 - 61.3) * JP / T
        out.append('<line x1="%g" x2="%g" y1="%g" y2="%g" stroke="#2ca02c" stroke-dasharray="4,3"/>'
                   % (X(t61), X(t61), y0, y0 + ph))
        out.append('<text x="%g" y="%g" fill="#2ca02c" text-anchor="end">61.3 rad/s </text>' % (X(t61), y0 + 14))
        for ci, (p, r) in enumerate(runs):
            pts = " ".join("%.1f,%.1f" % (X(e[0] + 0.5), Y(sc * e[k][0])) for e in r["wins"])
            out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="1"/>' % (pts, cols[ci]))
            wl = r["wins"]; t_end = wl[-1][0] + 1
            m = max((e for e in wl if e[k][2] < 120.0), key=lambda e: e[k][0])  # the veering passage
            out.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="none" stroke="%s"/>' % (X(m[k][1]), Y(sc * m[k][0]), cols[ci]))
            lab2 = "nonlinear" if ci == 0 else "linearised"
            out.append('<text x="%g" y="%g" fill="%s">%s: largest below 120 rad/s %.3g at %.0f s, %.1f rad/s</text>'
                       % (L + 8, y0 + ph - 8 - 14 * (len(runs) - 1 - ci), cols[ci], lab2, sc * m[k][0], m[k][1], m[k][2]))
    out.append('<text x="%g" y="%g" text-anchor="middle">time [s] (speed above each panel: W0 − T t / Jp)</text>'
               % (L + (Wd - L - R) / 2, Hd - 12))
    out.append('<text x="%g" y="16" text-anchor="middle" font-size="13">seed 001, constant torque 0.001 N m only: '
               '1-s envelopes</text>' % (Wd / 2))
    out.append("</svg>")
    open(svg, "w").write("\n".join(out) + "\n")
