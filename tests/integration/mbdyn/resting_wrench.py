"""Compares an MBDyn axial rotation joint's reaction (.jnt) with the closed form for balls at rest
on a node that turns at a constant rate about z: each ball at p (node frame, from the node)
pushes its cavity with m (g + omega^2 p_perp) (its weight and the centrifugal force), and the
wrench about the node is the sum of those forces and of p x force. The joint's reaction on the
node is minus that wrench (the node, on the axis with a symmetric inertia, needs none of its own).

usage: resting_wrench.py JNT LABEL TURNS RADIUS STEPS TOL X,Y,Z [X,Y,Z ...]
TURNS: the node's turns per second about z (signed); RADIUS: the steel balls' radius (m);
X,Y,Z: each ball's centre at rest, node frame. Averages the last STEPS output lines of joint
LABEL; each component of the force and of the moment must be within TOL x the magnitude of its
vector. Prints the table, exits 1 if not."""
import math
import sys

G = (0.0, 0.0, -9.81)  # the scene's gravity, in the node frame too (the node turns about z)
STEEL = 7850.0         # kg/m^3, the scenes' steel


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def expected(omega, mass, balls):
    force, moment = [0.0] * 3, [0.0] * 3
    for p in balls:
        f = (mass * (G[0] + omega**2 * p[0]), mass * (G[1] + omega**2 * p[1]), mass * G[2])
        m = cross(p, f)
        for i in range(3):
            force[i] += f[i]
            moment[i] += m[i]
    return [-v for v in force], [-v for v in moment]  # the joint's reaction


def measured(path, label, steps):
    rows = [line.split() for line in open(path) if line.split() and line.split()[0] == str(label)]
    if len(rows) < steps:
        sys.exit(f"FAIL: {path} has {len(rows)} lines of joint {label}, fewer than the {steps} to average")
    tail = rows[-steps:]
    # columns 2-4: the reaction force in the node's frame; 5-7: the reaction moment, same frame
    return [sum(float(r[c]) for r in tail) / steps for c in range(1, 4)], \
           [sum(float(r[c]) for r in tail) / steps for c in range(4, 7)], tail


def main():
    path, label, steps, tol = sys.argv[1], int(sys.argv[2]), int(sys.argv[5]), float(sys.argv[6])
    omega = 2 * math.pi * float(sys.argv[3])
    mass = STEEL * 4 / 3 * math.pi * float(sys.argv[4]) ** 3
    balls = [tuple(float(v) for v in arg.split(",")) for arg in sys.argv[7:]]
    fe, me = expected(omega, mass, balls)
    fm, mm, _ = measured(path, label, steps)
    bad = 0
    for name, e, m in (("force", fe, fm), ("moment", me, mm)):
        scale = math.sqrt(sum(v * v for v in e))
        for axis, ev, mv in zip("xyz", e, m):
            rel = (mv - ev) / scale
            print(f"joint {label} {name} {axis}: expected {ev:+.6e} measured {mv:+.6e} ({rel:+.2e} of |{name}|)")
            if abs(rel) > tol:
                bad += 1
    if bad:
        print(f"FAIL: {bad} component(s) of joint {label}'s reaction differ by more than {tol} of the magnitude")
    sys.exit(1 if bad else 0)


main()
