#!/usr/bin/env python3
"""Writes swing.json: an analytic stand-in for `superclothoid simulate` output.

Three blades of grass clamped upright on the ground sway: their nodal curvatures oscillate,
kappa_j(t) = A (j / N) sin(2 pi f t + phase), so each blade stays a G2 clothoid. Two blades
carry the exact "curve", the third only "points" (K samples uniform in arc length), so the
renderer's two paths are both exercised. Run: python3 make_swing.py > swing.json
"""
import json
import math

PPM = 1000.0
WIDTH, HEIGHT = 640, 360
FPS, DURATION = 30, 2.0
K = 25  # samples per rod
SUB = 200  # integration steps per element

BLADES = [  # name, base x (m), length (m), elements, amplitude (1/m), frequency (Hz), phase, colour
    ("left", 0.16, 0.22, 3, 9.0, 0.9, 0.0, "#2e7d32"),
    ("middle", 0.32, 0.27, 4, 7.0, 0.7, 1.3, "#558b2f"),
    ("right", 0.48, 0.20, 3, 11.0, 1.1, 2.4, "#33691e"),
]
GROUND_Y = 0.03


def curvature(kappa, lengths, s):
    acc = 0.0
    for e, l in enumerate(lengths):
        if s <= acc + l or e == len(lengths) - 1:
            u = min(max((s - acc) / l, 0.0), 1.0)
            return kappa[e] * (1 - u) + kappa[e + 1] * u
        acc += l
    return kappa[-1]


def points_of(r0, theta0, lengths, kappa, count):
    """Positions at `count` abscissae uniform in arc length (midpoint rule on theta)."""
    total = sum(lengths)
    n = SUB * len(lengths)
    h = total / n
    xs, ys = [r0[0]], [r0[1]]
    theta = theta0
    x, y = r0
    for i in range(n):
        # theta at the midpoint: theta + kappa(s) h / 2 (second order)
        km = curvature(kappa, lengths, (i + 0.5) * h)
        k0 = curvature(kappa, lengths, i * h)
        mid = theta + 0.5 * h * (k0 + km) / 2
        x += h * math.cos(mid)
        y += h * math.sin(mid)
        theta += h * (k0 + curvature(kappa, lengths, (i + 1) * h)) / 2
        xs.append(x)
        ys.append(y)
    out = []
    for j in range(count):
        u = j * n / (count - 1)
        i = min(int(u), n - 1)
        w = u - i
        out.append([round(xs[i] * (1 - w) + xs[i + 1] * w, 7), round(ys[i] * (1 - w) + ys[i + 1] * w, 7)])
    return out


def main():
    frames = []
    count = int(round(DURATION * FPS)) + 1
    for f in range(count):
        t = f / FPS
        rods = []
        for b, (name, x0, length, n, amp, freq, phase, _) in enumerate(BLADES):
            lengths = [length / n] * n
            kappa = [amp * j / n * math.sin(2 * math.pi * freq * t + phase) for j in range(n + 1)]
            r0 = [x0, GROUND_Y]
            theta0 = math.pi / 2
            rod = {"name": name, "points": points_of(r0, theta0, lengths, kappa, K),
                   "q": kappa + [theta0, r0[0], r0[1]],
                   "energy": {"kinetic": 0.0, "elastic": 0.0, "gravity": 0.0}}
            if b != 2:
                rod["curve"] = {"model": "clothoid", "r0": r0, "theta0": theta0,
                                "lengths": lengths, "kappa": [round(k, 9) for k in kappa]}
            if b == 0:
                rod["contacts"] = [r0]
            rods.append(rod)
        frames.append({"t": round(t, 9), "rods": rods})
    scene = {
        "pixels_per_meter": PPM, "width": WIDTH, "height": HEIGHT, "gravity": [0, -9.81],
        "ground": {"y": GROUND_Y, "friction": 0.3},
        "obstacles": [{"type": "circle", "center": [0.56, 0.12], "radius": 0.025},
                      {"type": "segment", "a": [0.04, 0.26], "b": [0.12, 0.3]}],
        "fps": FPS, "duration": DURATION,
        "rods": [{"name": name, "model": "super-clothoid", "elements": n, "length": length,
                  "color": color, "width": 9, "tip_width": 1.5}
                 for name, _, length, n, _, _, _, color in BLADES],
    }
    doc = {"scene": scene, "frames": frames,
           "stats": {"steps": count, "retries": 0, "cpu_s": 0.0,
                     "generator": "samples/trajectories/make_swing.py (analytic, not simulated)"}}
    print(json.dumps(doc, separators=(",", ":")))


if __name__ == "__main__":
    main()
