#!/usr/bin/env python3
"""Measure the normal restitution LIGGGHTS delivers with the contact settings of make_input.py.

The step is a fixed fraction of the contact, so the discrete restitution depends on where in a
step the contact begins; the check samples --phases onsets and reports mean, min and max.

Two head-on impacts without gravity or friction effects (central, no spin):
  ball-ball: two balls approaching at +-v/2 (relative speed v), e = -v_rel'/v_rel;
  ball-wall: one ball moving at -v onto a static zplane primitive (atom type 2), e = v'/v.
Compares with the no-tension closed form used by make_input.py and prints JSON; exits 1 if a
measured e differs from the target by more than --tol. Needs /usr/bin/liggghts (or $LIGGGHTS).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_input import lsd_no_tension, zeta_for_restitution  # noqa: E402


def deck(kind, r, rho, kn, c_pp, c_pw, gt, mu, dt, v, nsteps):
    pair = lambda a, b: f"{a:.10g} {b:.10g} {b:.10g} {a:.10g}"
    opts = "absolute_damping on limitForce on tangential_damping on"
    model = "model hooke/stiffness tangential no_history"
    L = 20 * r
    s = f"""atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block {-L} {L} {-L} {L} {-L} {L} units box
create_box 2 box
neighbor {0.2*r} bin
neigh_modify delay 0
fix m_kn all property/global kn peratomtypepair 2 {pair(kn, kn)}
fix m_kt all property/global kt peratomtypepair 2 {pair(kn*2/7, kn*2/7)}
fix m_gn all property/global gamman_abs peratomtypepair 2 {pair(c_pp, c_pw)}
fix m_gt all property/global gammat_abs peratomtypepair 2 {pair(gt, gt)}
fix m_mu all property/global coefficientFriction peratomtypepair 2 {pair(mu, mu)}
pair_style gran {model} {opts}
pair_coeff * *
timestep {dt:.12g}
"""
    if kind == "pp":
        s += f"""create_atoms 1 single 0 0 {-1.2*r} units box
create_atoms 1 single 0 0 {1.2*r} units box
set atom * diameter {2*r} density {rho}
velocity all set 0 0 0
set atom 1 vz {v/2}
set atom 2 vz {-v/2}
"""
    else:
        s += f"""fix wall all wall/gran {model} primitive type 2 zplane {-2*r} {opts}
create_atoms 1 single 0 0 {-0.8*r} units box
set atom * diameter {2*r} density {rho}
velocity all set 0 0 0
set atom 1 vz {-v}
"""
    s += f"""fix integr all nve/sphere
variable v1 equal vz[1]
variable v2 equal {"vz[2]" if kind == "pp" else "0"}
thermo_style custom step v_v1 v_v2
run {nsteps}
print "RESULT {kind} ${{v1}} ${{v2}}"
"""
    return s


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--radius", type=float, default=1.5e-3)
    p.add_argument("--density", type=float, default=7850.0)
    p.add_argument("--kn", type=float, default=1.0e5)
    p.add_argument("--restitution", type=float, default=0.6)
    p.add_argument("--friction", type=float, default=0.3)
    p.add_argument("--speed", type=float, default=0.5, help="relative impact speed, m/s")
    p.add_argument("--steps-per-contact", type=float, default=20.0)
    p.add_argument("--tol", type=float, default=0.01, help="on the phase-averaged e")
    p.add_argument("--phases", type=int, default=8, help="contact onsets per step sampled")
    a = p.parse_args()
    r, rho, kn, e = a.radius, a.density, a.kn, a.restitution
    m = 4 / 3 * math.pi * r ** 3 * rho
    z = zeta_for_restitution(e)
    c_pp, c_pw = 2 * z * math.sqrt(kn * m / 2), 2 * z * math.sqrt(kn * m)
    tc_pp = lsd_no_tension(z)[1] / (math.sqrt(kn / (m / 2)) * math.sqrt(1 - z * z))
    tc_pw = tc_pp * math.sqrt(2)
    dt = tc_pp / a.steps_per_contact
    gt = (m / 7) / (0.25 * tc_pp)
    exe = os.environ.get("LIGGGHTS", "liggghts")
    res = dict(target_e=e, zeta=z, c_pp=c_pp, c_pw=c_pw, tc_pp=tc_pp, tc_pw=tc_pw, dt=dt)
    ok = True
    with tempfile.TemporaryDirectory() as d:
        for kind in ("pp", "pw"):
            es = []
            # contact onset at different fractions of a step: the discrete restitution depends on it
            for k in range(a.phases):
                gap0 = 0.4 * r if kind == "pp" else 0.2 * r
                gap = gap0 + a.speed * dt * k / a.phases
                nsteps = int((gap / a.speed + 3 * tc_pw) / dt)
                text = deck(kind, r, rho, kn, c_pp, c_pw, gt, a.friction, dt, a.speed, nsteps)
                if kind == "pp":
                    text = text.replace(f"single 0 0 {1.2*r} ", f"single 0 0 {1.2*r + (gap - gap0)} ")
                else:
                    text = text.replace(f"single 0 0 {-0.8*r} ", f"single 0 0 {-0.8*r + (gap - gap0)} ")
                with open(os.path.join(d, f"in.{kind}"), "w") as f:
                    f.write(text)
                out = subprocess.run([exe, "-in", f"in.{kind}", "-log", "none"], cwd=d,
                                     capture_output=True, text=True, check=True).stdout
                line = [l for l in out.splitlines() if l.startswith("RESULT")][-1].split()
                v1, v2 = float(line[2]), float(line[3])
                es.append((v2 - v1) / a.speed if kind == "pp" else v1 / a.speed)
            mean = sum(es) / len(es)
            res[f"e_{kind}_mean"] = mean
            res[f"e_{kind}_min"] = min(es)
            res[f"e_{kind}_max"] = max(es)
            ok &= abs(mean - e) <= a.tol
    res["ok"] = ok
    print(json.dumps(res, indent=1))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
