#!/usr/bin/env python3
"""The shipped scenes' palm, finger angles, object polygon and pose, and goal
are what tools/scene-design/scene_design.py writes from the designs in
tests/data/traj/*_design.json (to 1e-12 in the angles, exactly elsewhere).

    scene_design_check.py REPO"""
import importlib.util
import json
import os
import re
import sys

repo = sys.argv[1]
spec = importlib.util.spec_from_file_location("scene_design", os.path.join(repo, "tools", "scene-design",
                                                                           "scene_design.py"))
sd = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sd)

NUM = r"-?[0-9.]+(?:e-?[0-9]+)?"


def numbers(text, key):
    """The numbers on the lines of `key:` (comments dropped), in order."""
    out = []
    for line in text.splitlines():
        line = line.split("#")[0]
        if re.match(r"\s*" + key + r":", line):
            out.append([float(x) for x in re.findall(NUM, line.split(":", 1)[1])])
    return out


failed = 0
for scene, design in (("paper_hexagon", "paper_design"), ("regular_hexagon", "regular_hexagon_design"),
                      ("pentagon", "pentagon_design")):
    shipped = open(os.path.join(repo, "scenes", scene + ".yaml")).read()
    d = json.load(open(os.path.join(repo, "tests", "data", "traj", design + ".json")))
    written = sd.scene_text(d, d["name"])
    before = failed
    for key, tol in (("angle", 1e-12), ("polygon", 0.0), ("pose", 0.0), ("mass", 0.0), ("goal_share", 0.0)):
        a, b = numbers(shipped, key), numbers(written, key)
        if len(a) != len(b) or any(len(x) != len(y) or any(abs(u - v) > tol for u, v in zip(x, y))
                                   for x, y in zip(a, b)):
            print(f"{scene}: {key} differs: shipped {a}, written from {design}.json {b}")
            failed += 1
    palm = re.search(r"palm:[^\n]*\n\s*- (\[\[.*\]\])", shipped).group(1)
    ws = [float(x) for x in re.findall(NUM, palm)]
    w, h = d["palm_half_width"], d["palm_top"]
    want = [-w, h - 0.03, w, h - 0.03, w, h, -w, h]
    if any(abs(u - v) > 1e-12 for u, v in zip(ws, want)) or len(ws) != 8:
        print(f"{scene}: palm differs: shipped {ws}, design {want}")
        failed += 1
    print(f"{scene}: {'matches' if failed == before else 'DIFFERS from'} {design}.json")
sys.exit(1 if failed else 0)
