#!/usr/bin/env python3
"""Write the scene variants of tests/data/plan/ that wham-planner can solve:
the shipped regular hexagon stretched by 5 % along x (the shipped one has
no path: see README, "What does not work yet") and a regular pentagon of
circumradius 5 cm (the shipped pentagon, since it became 5 cm too). Same hand, palm and parameters as the shipped
scenes; the object rests on its edge 0 in the middle of the palm, each link
is lowered onto it until its face touches a vertex, and the goal is the
shipped scenes' goal: turned counter-clockwise about vertex 0 until the last
edge lies on the palm, vertex 0 slid 1 cm to the right.

    python3 tests/data/plan/make_variants.py tests/data/plan
"""
import math
import sys

def scene(name, poly, x0=0.0, jl=(-0.10,0.0), jr=(0.10,0.0), mass=0.335, L=0.15, t=0.006, comment=""):
    # poly about centroid with edge 0 at bottom
    cx=sum(p[0] for p in poly)/len(poly)  # not exact centroid; compute area centroid
    A=0;Cx=0;Cy=0
    n=len(poly)
    for i in range(n):
        x0_,y0_=poly[i];x1,y1=poly[(i+1)%n];c=x0_*y1-x1*y0_;A+=c;Cx+=(x0_+x1)*c;Cy+=(y0_+y1)*c
    A/=2;Cx/=6*A;Cy/=6*A
    poly=[(round(x-Cx,6),round(y-Cy,6)) for x,y in poly]
    y0=-poly[0][1]
    x0=round(x0,6)
    W=[(x+x0,y+y0) for x,y in poly]
    def touch(J,left):
        best=None
        for (x,y) in W:
            dx,dy=x-J[0],y-J[1];r=math.hypot(dx,dy)
            th=math.atan2(dy,dx)+(1 if left else -1)*math.asin(t/r)
            if best is None or (th>best if left else th<best): best=th
        return best
    tl=touch(jl,True);tr=touch(jr,False)
    d=(W[0][0]-W[-1][0],W[0][1]-W[-1][1]);beta=-math.atan2(d[1],d[0])
    piv=(W[0][0]+0.01,W[0][1]);rc=(x0-W[0][0],y0-W[0][1])
    c=(piv[0]+math.cos(beta)*rc[0]-math.sin(beta)*rc[1],piv[1]+math.sin(beta)*rc[0]+math.cos(beta)*rc[1])
    P=", ".join("[%.6f, %.6f]"%p for p in poly)
    return f"""# {comment}
name: {name}
gravity: 9.81
tilt_deg: 15
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [{jl[0]}, {jl[1]}]
    link: [[0.0, -{t}], [{L}, -{t}], [{L}, {t}], [0.0, {t}]]
    mass: 0.12
    angle: {tl!r}
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [{jr[0]}, {jr[1]}]
    link: [[0.0, -{t}], [{L}, -{t}], [{L}, {t}], [0.0, {t}]]
    mass: 0.12
    angle: {tr!r}
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  polygon: [{P}]
  mass: {mass}
  pose: [{x0:.6f}, {y0:.6f}, 0.0]
goal:
  pose: [{c[0]:.6f}, {c[1]:.6f}, {beta:.6f}]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: {{ f_min: 0.001 }}
planner: {{ seed: 1, max_iterations: 500, joint_speed: 0.5 }}
trajectory: {{ tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }}
plant: {{ dt: 0.001, kp: 60.0, kd: 1.5 }}
"""
def reg(n, R, rot=0.0):
    # regular n-gon with edge 0 at bottom
    pts=[]
    for k in range(n):
        a=-math.pi/2 - math.pi/n + 2*math.pi*k/n
        pts.append((R*math.cos(a),R*math.sin(a)))
    return pts
if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    wide = [(x * 1.05, y) for x, y in reg(6, 0.05)]
    open(f"{out}/hexagon_wide.yaml", "w").write(scene(
        "hexagon-wide", wide, mass=0.335,
        comment="The shipped regular hexagon (side 5 cm, 335 g) stretched by 5 % along x. "
                "wham-planner solves it; the regular one it cannot (its links end up flush on two edges at 24 deg)."))
    open(f"{out}/pentagon_r050.yaml", "w").write(scene(
        "pentagon-r050", reg(5, 0.05), mass=0.25,
        comment="A regular pentagon of circumradius 5 cm (the shipped one has 4.8 cm), 250 g. "
                "wham-planner solves it; the shipped one it cannot (the left link lands flush on its top-left edge)."))
