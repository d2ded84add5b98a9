#!/usr/bin/env python3
"""Envelope of a `whirl transient` run of the seed-001 rotor (transient.csv):
per window of W seconds the largest radial vibration |(x, y)| and tilt
|(tx, ty)| of each probe node (the operating point is on the axis: the
bearings are axisymmetric and gravity acts along z), with the mean speed;
then the largest values after the first 10 % of the run (time, speed) and
the local maxima of the envelope (a window larger than the 10 on either side).
Usage: spindown_envelope.py transient.csv [W=1.0] [node=3]"""
import csv, math, sys

path = sys.argv[1]
W = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
node = sys.argv[3] if len(sys.argv) > 3 else "3"
with open(path) as f:
    rd = csv.reader(f)
    head = next(rd)
    col = {h.split(" ")[0]: i for i, h in enumerate(head)}
    ix, iy, itx, ity = (col["n%s_%s" % (node, d)] for d in ("x", "y", "tx", "ty"))
    it, isp = col["t"], col["speed"]
    wins = []  # [t_start, max r, t at max, speed at max, max tilt, t, speed, sum speed, n]
    for row in rd:
        t = float(row[it]); w = int(t / W)
        while len(wins) <= w:
            wins.append([len(wins) * W, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0])
        r = math.hypot(float(row[ix]), float(row[iy])); a = math.hypot(float(row[itx]), float(row[ity]))
        s = float(row[isp]); e = wins[w]
        if r > e[1]: e[1:4] = [r, t, s]
        if a > e[4]: e[4:7] = [a, t, s]
        e[7] += s; e[8] += 1
wins = [e for e in wins if e[8] > 0]
t_end = wins[-1][0] + W
print("window [s]  mean speed [rad/s]  max radial [mm]  max tilt [mrad]   (node %s, every %g s shown)" % (node, 10 * W))
for k, e in enumerate(wins):
    if k % 10 == 0 or k == len(wins) - 1:
        print("%8.1f  %10.3f  %12.5f  %12.5f" % (e[0], e[7] / e[8], 1e3 * e[1], 1e3 * e[4]))
skip = [e for e in wins if e[0] >= 0.1 * t_end]
for name, i in (("radial", 1), ("tilt", 4)):
    m = max(skip, key=lambda e: e[i])
    print("largest %s after %.3g s: %.5g %s at t = %.2f s, speed %.3f rad/s" %
          (name, 0.1 * t_end, 1e3 * m[i], "mm" if i == 1 else "mrad", m[i + 1], m[i + 2]))
    peaks = [e for k, e in enumerate(wins) if 10 <= k < len(wins) - 10 and
             e[i] > max(x[i] for x in wins[k - 10:k]) and e[i] > max(x[i] for x in wins[k + 1:k + 11])]
    for e in peaks[:12]:
        print("  local maximum of the %s envelope: %.5g at t = %.2f s, speed %.3f rad/s" % (name, 1e3 * e[i], e[i + 1], e[i + 2]))
