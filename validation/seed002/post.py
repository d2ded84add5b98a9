#!/usr/bin/env python3
"""Post-processing of the seed-002 runs (validation/seed002/run.sh).

post.py summary OUT      per sweep and A: kept Poincaré points, mean D, the
                         spread of D (max - min) and the alternating part
                         (mean |D_k+1 - D_k| / 2), status; a period-1 verdict
post.py longrun JSON     the half-speed whirl in a long run (sweep.json of one
                         point, every section kept): the alternating part of
                         the section points and its decay rate fitted over the run
"""
import csv, glob, json, math, os, sys

C = 1e-5  # radial clearance [m]
TE = 2 * math.pi / 360.0  # excitation period [s]


def summary(out):
    print("# sweep: A [m], kept points n, mean D [m], spread max-min [m], alternating part [m], status")
    for d in sorted(glob.glob(os.path.join(out, "*_j[12]"))):
        name = os.path.basename(d)
        sw = json.load(open(os.path.join(d, "sweep.json")))
        worst = 0.0
        worst_abs = 0.0
        n_event = 0
        lines = []
        for p in sw["points"]:
            A = p.get("p1", p.get("value", 0.0))
            st = p.get("status")
            sec = p.get("sections") or p.get("poincare") or []
            Ds = []
            for s in sec:
                if isinstance(s, dict):
                    Ds.append(math.hypot(s["x"], s["y"]))
                else:
                    Ds.append(math.hypot(s[0], s[1]))
            if st != "ok":
                n_event += 1
                lines.append("  A = %.3e  %s at t = %.6g s" % (A, st, p.get("t_stop_s", float("nan"))))
                continue
            n = len(Ds)
            mean = sum(Ds) / n
            spread = max(Ds) - min(Ds)
            alt = sum(abs(Ds[k + 1] - Ds[k]) for k in range(n - 1)) / (2 * (n - 1)) if n > 1 else 0.0
            rel = spread / mean if mean > 0 else 0.0
            worst = max(worst, rel)
            worst_abs = max(worst_abs, spread)
            lines.append("  A = %.3e  n = %d  D = %.9e  spread = %.3e (%.2e rel)  alt = %.3e" % (A, n, mean, spread, rel, alt))
        verdict = ("all %d points events" % n_event) if n_event == len(sw["points"]) else \
            ("largest spread of D over the kept sections: %.2e of D, %.2e of the clearance"
             % (worst, worst_abs / C))
        print("%s: %s" % (name, verdict))
        for l in lines:
            print(l)


def longrun(path):
    p = json.load(open(path))["points"][0]
    sec = p["poincare"]
    t = [k * TE for k in range(len(sec))]  # every section kept (discard 0), from t = 0
    x = [s[0] for s in sec]; y = [s[1] for s in sec]
    print("# long run at A = %.1e m, k = 1e10 N/m, a = 0.5 l: %d sections over %.1f s (journal 1, absolute)"
          % (p["p1"], len(sec), t[-1]))
    # alternating part of the section points: w_k = |q_k+1 - q_k| / 2
    w = [math.hypot(x[k + 1] - x[k], y[k + 1] - y[k]) / 2 for k in range(len(sec) - 1)]
    pts = [(t[k], math.log(w[k])) for k in range(len(w)) if t[k] > 0.5 and w[k] > 0]
    n = len(pts)
    sx = sum(q[0] for q in pts); sy = sum(q[1] for q in pts)
    sxx = sum(q[0] ** 2 for q in pts); sxy = sum(q[0] * q[1] for q in pts)
    sigma = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    first = [w[k] for k in range(len(w)) if 0.5 < t[k] < 1.5]
    last = [w[k] for k in range(len(w)) if t[k] > t[-1] - 1.0]
    print("# alternating part |q_k+1 - q_k|/2: %.4e m (t = 0.5..1.5 s), %.4e m (last 1 s): %.2e of the clearance"
          % (sum(first) / len(first), sum(last) / len(last), sum(first) / len(first) / C))
    print("# fitted decay rate of the alternating part: %.4e 1/s (time constant %s s)"
          % (sigma, "%.0f" % (-1 / sigma) if sigma < 0 else "inf"))
    D = [math.hypot(a, b) for a, b in zip(x, y)]
    pm = [(D[k] + D[k + 1]) / 2 for k in range(len(D) - 1)]
    k0 = len(pm) // 10
    print("# D at the sections: mean %.9e m, spread %.3e m; spread of the pair means after 10 %%: %.3e m"
          % (sum(D) / len(D), max(D) - min(D), max(pm[k0:]) - min(pm[k0:])))


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("summary", "longrun"):
        sys.exit(__doc__)
    (summary if sys.argv[1] == "summary" else longrun)(sys.argv[2])
