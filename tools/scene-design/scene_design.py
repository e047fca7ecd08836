#!/usr/bin/env python3
"""How the shipped scenes' palm, object size, placement and goal were chosen.

A design is a few numbers (see DESIGN_KEYS): the palm's half-width and the
height of its top face relative to the joint axes, the object (a polygon
scaled by `scale`, mass), where its centroid sits on the palm, and how far
vertex 0 has slid in the goal, which turns the object counter-clockwise about
vertex 0 until its last edge rests on the palm. The hand is the paper's: two
0.15 m links whose joints are 0.20 m apart, 7 N m actuators, the support plane
tilted 15 degrees, mu in [0, 0.1].

  scene_design.py write DESIGN.json [OUT.yaml]
      the scene of a design (each link lowered onto the object until its face
      touches a vertex; the goal computed as above)
  scene_design.py evaluate DESIGN.json --trajectory BIN [--seeds N] [--draws N]
      plan, generate and execute it for seeds 1..N: per seed whether Phase 2
      verified the trajectory, its modes, and how many runs reached the goal
  scene_design.py search --trajectory BIN [--designs N] [--steps N] [--rng S]
      random designs around the paper scene's (its hexagon's vertices moved,
      scaled, on a random palm and placement), then a local search from the
      best; prints the best design with its score

The shipped designs are tests/data/traj/*_design.json; the test
`scene_designs_match` checks that `write` gives the shipped scenes' numbers.
They were chosen by this procedure with more designs (2000) and steps, and
a score that also counted failed Check_Static steps; the paper scene's palm,
placement and slide were rounded afterwards and re-checked; the regular
hexagon and the pentagon were searched on that palm, over size, placement
and slide only, the regular hexagon also scored on its neighbours 1 mm
away. The score favours, in order: every execution reaching the goal, a
trajectory Phase 2 verifies, all three modes, a margin to the goal tolerance.
"""
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile

DESIGN_KEYS = ("polygon", "scale", "mass", "palm_half_width", "palm_top", "x", "slide", "goal_share", "seed")
LINK_HALF_THICKNESS = 0.006


def centroid(poly):
    a = cx = cy = 0.0
    for i, (x0, y0) in enumerate(poly):
        x1, y1 = poly[(i + 1) % len(poly)]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    a /= 2.0
    return cx / (6.0 * a), cy / (6.0 * a)


def touch_angle(world, joint, left):
    """The angle at which a link lowered onto the object first touches it."""
    best = None
    for (x, y) in world:
        dx, dy = x - joint[0], y - joint[1]
        r = math.hypot(dx, dy)
        th = math.atan2(dy, dx) + (1 if left else -1) * math.asin(LINK_HALF_THICKNESS / r)
        if not left and th < 0.0:
            th += 2.0 * math.pi
        if best is None or (th > best if left else th < best):
            best = th
    return best


def scene_numbers(d):
    """Polygon about its centroid (rounded to 1e-6 m), pose, finger angles, goal."""
    poly = [(x * d["scale"], y * d["scale"]) for x, y in d["polygon"]]
    cx, cy = centroid(poly)
    poly = [(round(x - cx, 6), round(y - cy, 6)) for x, y in poly]
    x0 = round(d["x"], 6)
    y0 = round(d["palm_top"] - poly[0][1], 6)
    world = [(x + x0, y + y0) for x, y in poly]
    left = touch_angle(world, (-0.10, 0.0), True)
    right = touch_angle(world, (0.10, 0.0), False)
    ex, ey = world[0][0] - world[-1][0], world[0][1] - world[-1][1]
    beta = -math.atan2(ey, ex)
    pivot = (world[0][0] + d["slide"], world[0][1])
    rx, ry = x0 - world[0][0], y0 - world[0][1]
    goal = (pivot[0] + math.cos(beta) * rx - math.sin(beta) * ry, pivot[1] + math.sin(beta) * rx + math.cos(beta) * ry,
            beta)
    return poly, (x0, y0), left, right, goal


def scene_text(d, name="design"):
    poly, pose, left, right, goal = scene_numbers(d)
    w, h = d["palm_half_width"], d["palm_top"]
    t = LINK_HALF_THICKNESS
    P = ", ".join("[%.6f, %.6f]" % v for v in poly)
    return f"""name: {name}
gravity: 9.81
tilt_deg: 15
palm:
  - [[{-w!r}, {h - 0.03!r}], [{w!r}, {h - 0.03!r}], [{w!r}, {h!r}], [{-w!r}, {h!r}]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -{t}], [0.15, -{t}], [0.15, {t}], [0.0, {t}]]
    mass: 0.12
    angle: {left!r}
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -{t}], [0.15, -{t}], [0.15, {t}], [0.0, {t}]]
    mass: 0.12
    angle: {right!r}
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  polygon: [{P}]
  mass: {d["mass"]!r}
  pose: [{pose[0]:.6f}, {pose[1]:.6f}, 0.0]
goal:
  pose: [{goal[0]:.6f}, {goal[1]:.6f}, {goal[2]:.6f}]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: {{ f_min: 0.001 }}
planner: {{ seed: {d.get("seed", 1)}, max_iterations: 500, joint_speed: 0.5, goal_share: {d["goal_share"]!r} }}
trajectory: {{ tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }}
plant: {{ dt: 0.001, kp: 60.0, kd: 1.5 }}
"""


def run_trajectory(binary, text, draws):
    fd, path = tempfile.mkstemp(suffix=".yaml")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    try:
        r = subprocess.run([binary, path, "--execute", "--draws", str(draws)], capture_output=True, text=True,
                           timeout=120)
    finally:
        os.unlink(path)
    out = r.stdout + r.stderr
    reached = -1
    m = re.search(r"^execution: (\d+) of (\d+)", out, re.M)
    if m:
        reached = int(m.group(1))
    modes = set(re.findall(r"^\s+(quasi-static|dynamic|caging)\s+[0-9.]+ -", out, re.M))
    worst = 0.0
    for ex, ey, ep in re.findall(r"final error ([0-9.]+) m ([0-9.]+) m ([0-9.]+) rad", out):
        worst = max(worst, float(ex) / 0.01, float(ey) / 0.01, float(ep) / 0.05)
    return {"exit": r.returncode, "verified": r.returncode == 0, "reached": reached, "runs": 5 + draws,
            "modes": sorted(modes), "worst": worst}


def score(binary, d, seeds=3, draws=5):
    total = 0.0
    rows = []
    for seed in range(1, seeds + 1):
        e = run_trajectory(binary, scene_text(dict(d, seed=seed)), draws)
        s = 10.0 * max(e["reached"], 0) / e["runs"] + 5.0 * e["verified"] + 2.0 * (len(e["modes"]) == 3)
        if e["reached"] == e["runs"]:
            s += 3.0 * max(0.0, 1.0 - e["worst"])
        total += s
        rows.append(e)
    return total / seeds, rows


def perturb(d, rng):
    q = dict(d)
    for key, sd, lo, hi in (("scale", 0.04, 0.8, 1.5), ("palm_top", 0.002, -0.02, 0.016),
                            ("palm_half_width", 0.003, 0.05, 0.095), ("x", 0.002, -0.025, 0.025),
                            ("slide", 0.001, 0.0, 0.01)):
        if rng.random() < 0.5:
            q[key] = min(hi, max(lo, q[key] + rng.gauss(0.0, sd)))
    poly = [list(v) for v in d["polygon"]]
    if rng.random() < 0.5:
        i = rng.randrange(len(poly))
        poly[i] = [poly[i][0] + rng.gauss(0.0, 0.002), poly[i][1] + rng.gauss(0.0, 0.002)]
        poly[1][1] = poly[0][1]
        if convex(poly):
            q["polygon"] = poly
    return q


def convex(poly):
    n = len(poly)
    for i in range(n):
        a, b, c = poly[i], poly[(i + 1) % n], poly[(i + 2) % n]
        if (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) <= 1e-6:
            return False
    return True


def search(binary, base, designs, steps, rng):
    best = None
    for _ in range(designs):
        poly = [[x + rng.gauss(0.0, 0.006), y + rng.gauss(0.0, 0.006)] for x, y in base["polygon"]]
        poly[1][1] = poly[0][1]
        if not convex(poly):
            continue
        d = dict(base, polygon=poly, scale=rng.uniform(0.8, 1.35), palm_top=rng.uniform(-0.02, 0.015),
                 palm_half_width=rng.uniform(0.05, 0.095), x=rng.uniform(-0.02, 0.02), slide=rng.uniform(0.0, 0.01))
        s, _ = score(binary, d, seeds=1)
        if best is None or s > best[0]:
            best = (s, d)
    for _ in range(steps):
        q = perturb(best[1], rng)
        s, _ = score(binary, q)
        if s >= best[0]:
            best = (s, q)
    return best


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        (sys.stdout if len(argv) >= 2 else sys.stderr).write(__doc__)
        return 0 if len(argv) >= 2 else 2
    cmd, args = argv[1], argv[2:]
    opts = {}
    rest = []
    i = 0
    while i < len(args):
        if args[i].startswith("--") and i + 1 < len(args):
            opts[args[i][2:]] = args[i + 1]
            i += 2
        else:
            rest.append(args[i])
            i += 1
    if cmd == "write" and rest:
        d = json.load(open(rest[0]))
        text = scene_text(d, d.get("name", "design"))
        if len(rest) > 1:
            open(rest[1], "w").write(text)
        else:
            sys.stdout.write(text)
        return 0
    if cmd == "evaluate" and rest and "trajectory" in opts:
        d = json.load(open(rest[0]))
        s, rows = score(opts["trajectory"], d, int(opts.get("seeds", 3)), int(opts.get("draws", 20)))
        for seed, e in enumerate(rows, 1):
            print(f"seed {seed}: {'verified' if e['verified'] else 'unverified'}, modes {','.join(e['modes'])}, "
                  f"{e['reached']} of {e['runs']} runs reached the goal, worst final error {e['worst']:.2f} x tolerance")
        print(f"score {s:.2f} (of 20)")
        return 0
    if cmd == "search" and "trajectory" in opts:
        here = os.path.dirname(os.path.abspath(__file__))
        base = json.load(open(os.path.join(here, "..", "..", "tests", "data", "traj", "paper_design.json")))
        s, d = search(opts["trajectory"], base, int(opts.get("designs", 50)), int(opts.get("steps", 20)),
                      random.Random(int(opts.get("rng", 1))))
        print(json.dumps(dict(d, score=s), indent=1))
        return 0
    sys.stderr.write("scene_design.py: unknown command or missing argument (see --help)\n")
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
