#!/usr/bin/env python3
"""Harmonic amplitudes of a whirl transient at W/2 and W (seed 000 internal resonance).

  ir_post.py transient.csv W T_KEEP X0 Y0
Projects x - X0 and y - Y0 on exp(-i k W t / 2), k = 0..4, over the last whole periods of
W/2 inside [t_end - T_KEEP, t_end] (trapezoid rule on the output samples).  Prints
t0 t1 a1x a1y a2x a2y mean_x mean_y (amplitudes 0-pk at W/2 (a1) and W (a2)).
Standard library only."""
import csv, math, sys

path, W, keep, x0, y0 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
t, x, y = [], [], []
with open(path) as f:
    r = csv.reader(f)
    head = next(r)
    it, ix, iy = head.index('time [s]') if 'time [s]' in head else 0, None, None
    for k, h in enumerate(head):
        if h.startswith('n1_x'): ix = k
        if h.startswith('n1_y'): iy = k
    for row in r:
        t.append(float(row[it])); x.append(float(row[ix]) - x0); y.append(float(row[iy]) - y0)
P = 4 * math.pi / W                      # period of W/2
nper = int(keep / P)
t1 = t[-1]; t0 = t1 - nper * P
k0 = next(i for i, ti in enumerate(t) if ti >= t0 - 1e-9)
def proj(u, w):
    re = im = 0.0
    for i in range(k0, len(t) - 1):
        h = t[i + 1] - t[i]
        c0, s0 = math.cos(w * t[i]), math.sin(w * t[i])
        c1, s1 = math.cos(w * t[i + 1]), math.sin(w * t[i + 1])
        re += 0.5 * h * (u[i] * c0 + u[i + 1] * c1); im += 0.5 * h * (u[i] * s0 + u[i + 1] * s1)
    T = t[-1] - t[k0]
    return 2.0 / T * math.hypot(re, im)
mean = lambda u: sum(u[k0:]) / len(u[k0:])
print("%.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g" % (t[k0], t[-1], proj(x, W / 2), proj(y, W / 2), proj(x, W), proj(y, W), mean(x), mean(y)))
