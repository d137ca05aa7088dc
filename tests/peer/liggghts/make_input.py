#!/usr/bin/env python3
"""Write a LIGGGHTS 3.8 input deck for the PMB-cylinder peer test.

Scene: a closed cylinder (axis z, inner radius R, inner length L, from z = 0 to z = L), N equal
steel balls, gravity -g z, the container moved x_c(t) = X sin(w (t - t0)) along z.

Like pdsim, the particles live in the container frame: the walls are STATIC LIGGGHTS primitives
(zcylinder + two zplanes) and the container motion enters as the fictitious acceleration
a_f(t) = -x_c''(t) = X w^2 sin(w (t - t0)) along +z (a second `fix gravity` with an equal-style
variable magnitude). The input power is P_in(t) = a_f(t) * sum_i m_i v_z,i; in steady state its
time average is the dissipated power (gravity is conservative; the mechanical energy in the
container frame is stationary).

Contact law (matched to pdsim's LSD + COULOMB, the PMB model):
  normal:     hooke/stiffness, absolute_damping on, limitForce on (never tensile):
              F_n = max(0, k_n d - c v_n), c chosen per pair so that the delivered restitution
              (contact ends when F_n reaches zero) equals --restitution for BOTH ball-ball
              (m* = m/2) and ball-wall (m* = m) contacts. The wall is atom type 2, so its
              coefficients are set independently of the ball-ball ones (LIGGGHTS would otherwise
              give the wall the particle material).
  tangential: no_history: F_t = -min(mu |F_n|, gamma_t |v_t|) v_t/|v_t|  (= pdsim COULOMB with
              contact.coulomb_viscosity = gamma_t), or history (--tangential history): linear
              spring k_t = ratio*k_n, Coulomb cap on the spring force with truncation, tangential
              damping off. NOTE: history is NOT pdsim's MINDLIN (pdsim damps the spring with
              c_t = 2 zeta sqrt(k_t m*), caps spring+damping and rotates the spring keeping its
              length; LIGGGHTS projects it); it is here for experiments only.
  rolling:    none.

Particles: a seeded random choice of N sites of an HCP lattice (spacing 1.02 d) filling the whole
cavity, written to a data file; they settle under gravity for --settle s before the shaking starts.

The defaults are the peer-test regime (see NOTES.md). Prints a JSON summary of the derived numbers (masses, damping coefficients, contact duration,
steps per contact, ...) to stdout.
"""
import argparse
import json
import math
import os
import random


def lsd_no_tension(zeta):
    """Restitution and duration factor of an LSD contact that ends when F = k x + c x' = 0.

    Returns (e, wd * t_contact) for damping ratio zeta = c / (2 sqrt(k m*)). Gravity ignored."""
    s = math.sqrt(1.0 - zeta * zeta)
    th = math.pi - math.atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta)
    e = -math.exp(-zeta / s * th) * (math.cos(th) - zeta / s * math.sin(th))
    return e, th


def zeta_for_restitution(e_target):
    """Damping ratio whose no-tension restitution is e_target (bisection; e decreases with zeta)."""
    lo, hi = 0.0, 0.7
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if lsd_no_tension(mid)[0] > e_target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def hcp_sites(r, spacing, R, L):
    """HCP lattice sites whose balls (radius r) fit inside the cylinder with a small margin."""
    a = spacing
    dz = a * math.sqrt(2.0 / 3.0)
    dy = a * math.sqrt(3.0) / 2.0
    margin = 0.01 * r
    rmax = R - r - margin
    sites = []
    nz = int((L - 2 * r - 2 * margin) / dz) + 1
    nrow = int(2 * rmax / dy) + 2
    ncol = int(2 * rmax / a) + 2
    for k in range(nz):
        z = r + margin + k * dz
        if z > L - r - margin:
            break
        # ABAB stacking
        ox = (a / 2.0) if (k % 2) else 0.0
        oy = (a / (2.0 * math.sqrt(3.0))) if (k % 2) else 0.0
        for j in range(-nrow, nrow + 1):
            y = j * dy + oy
            for i in range(-ncol, ncol + 1):
                x = i * a + (a / 2.0 if (j % 2) else 0.0) + ox
                if x * x + y * y <= rmax * rmax:
                    sites.append((x, y, z))
    return sites


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="output directory (in.cylinder, particles.data)")
    p.add_argument("--radius", type=float, default=1.5e-3, help="ball radius, m")
    p.add_argument("--density", type=float, default=7850.0, help="kg/m^3")
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--cyl-radius", type=float, default=15e-3, help="inner radius R, m")
    p.add_argument("--cyl-length", type=float, default=60e-3, help="inner length L, m")
    p.add_argument("--kn", type=float, default=1.0e5, help="LSD normal stiffness, N/m")
    p.add_argument("--kt-ratio", type=float, default=2.0 / 7.0, help="k_t/k_n (history only)")
    p.add_argument("--restitution", type=float, default=0.6,
                   help="delivered normal restitution (no-tension), ball-ball and ball-wall")
    p.add_argument("--restitution-wall", type=float, default=None, help="ball-wall, if different")
    p.add_argument("--friction", type=float, default=0.3, help="Coulomb mu, ball-ball and ball-wall")
    p.add_argument("--tangential", choices=["no_history", "history"], default="no_history")
    p.add_argument("--gammat", type=float, default=2.0,
                   help="N s/m, regularisation viscosity of no_history, every pair (= pdsim "
                        "contact.coulomb_viscosity); 0: pdsim's default rule gamma_t = (10/t_c) "
                        "(2/7) m* per pair, t_c = pi/w_d of the ball-ball contact")
    p.add_argument("--gravity", type=float, default=9.81, help="m/s^2, along -z")
    p.add_argument("--freq", type=float, default=15.0, help="Hz")
    p.add_argument("--Gamma", type=float, default=None, help="peak acceleration / g (sets amplitude)")
    p.add_argument("--amplitude", type=float, default=9.0e-3, help="m (--Gamma overrides)")
    p.add_argument("--steps-per-period", type=int, default=None,
                   help="dt = period / this (default: smallest giving >= --min-steps-per-contact)")
    p.add_argument("--min-steps-per-contact", type=float, default=20.0)
    p.add_argument("--settle", type=float, default=0.2, help="s of settling before the shaking")
    p.add_argument("--transient", type=float, default=0.4, help="s of shaking before the windows")
    p.add_argument("--window", type=float, default=0.8, help="s per averaging window")
    p.add_argument("--nwindows", type=int, default=2)
    p.add_argument("--seed", type=int, default=1, help="packing seed")
    p.add_argument("--diag-overlap", type=int, default=0,
                   help="write the largest ball-ball and ball-wall overlaps every N steps of the "
                        "shaking to overlap.dat (diagnostic; 0: off)")
    p.add_argument("--dump", type=float, default=0.0, help="s between particle dumps (0: none)")
    a = p.parse_args()

    r, rho, N = a.radius, a.density, a.count
    R, L = a.cyl_radius, a.cyl_length
    m = 4.0 / 3.0 * math.pi * r ** 3 * rho
    kn = a.kn
    kt = a.kt_ratio * kn
    e_pp = a.restitution
    e_pw = a.restitution_wall if a.restitution_wall is not None else a.restitution
    z_pp, z_pw = zeta_for_restitution(e_pp), zeta_for_restitution(e_pw)
    mstar_pp, mstar_pw = 0.5 * m, m
    c_pp = 2.0 * z_pp * math.sqrt(kn * mstar_pp)
    c_pw = 2.0 * z_pw * math.sqrt(kn * mstar_pw)
    w0_pp = math.sqrt(kn / mstar_pp)
    wd_pp = w0_pp * math.sqrt(1 - z_pp ** 2)
    tc_pp = lsd_no_tension(z_pp)[1] / wd_pp            # no-tension duration, ball-ball
    w0_pw = math.sqrt(kn / mstar_pw)
    tc_pw = lsd_no_tension(z_pw)[1] / (w0_pw * math.sqrt(1 - z_pw ** 2))
    tc_pdsim = math.pi / wd_pp  # pdsim's LSD contact duration (shortest pair)
    if a.gammat > 0:
        gt_pp = gt_pw = a.gammat
    else:
        gt_pp = (10.0 / tc_pdsim) * (2.0 / 7.0) * mstar_pp
        gt_pw = (10.0 / tc_pdsim) * (2.0 / 7.0) * mstar_pw

    w = 2.0 * math.pi * a.freq
    X = a.Gamma * a.gravity / w ** 2 if a.Gamma is not None else a.amplitude
    period = 1.0 / a.freq
    if a.steps_per_period:
        nper = a.steps_per_period
    else:
        nper = int(math.ceil(period / (tc_pp / a.min_steps_per_contact)))
    dt = period / nper
    ncyc_settle = int(round(a.settle / period))
    ncyc_trans = int(round(a.transient / period))
    ncyc_win = int(round(a.window / period))
    n_settle = ncyc_settle * nper
    n_drive = (ncyc_trans + a.nwindows * ncyc_win) * nper

    sites = hcp_sites(r, 2.04 * r, R, L)
    if len(sites) < N:
        raise SystemExit(f"only {len(sites)} lattice sites for {N} balls")
    rng = random.Random(a.seed)
    chosen = rng.sample(sites, N)

    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "particles.data"), "w") as f:
        f.write(f"PMB cylinder packing, seed {a.seed}\n\n{N} atoms\n2 atom types\n\n")
        f.write(f"{-R*1.05:.6g} {R*1.05:.6g} xlo xhi\n{-R*1.05:.6g} {R*1.05:.6g} ylo yhi\n")
        f.write(f"{-0.05*L:.6g} {1.05*L:.6g} zlo zhi\n\nAtoms\n\n")
        for i, (x, y, z) in enumerate(chosen, 1):
            f.write(f"{i} 1 {2*r:.10g} {rho:.10g} {x:.10g} {y:.10g} {z:.10g}\n")
        # small random initial velocities break the lattice symmetry
        f.write("\nVelocities\n\n")
        for i in range(1, N + 1):
            v = [rng.uniform(-0.05, 0.05) for _ in range(3)]
            f.write(f"{i} {v[0]:.6g} {v[1]:.6g} {v[2]:.6g} 0 0 0\n")

    def pair(v11, v12):  # peratomtypepair 2: 11 12 21 22 (type 2 = wall)
        return f"{v11:.10g} {v12:.10g} {v12:.10g} {v11:.10g}"

    if a.tangential == "no_history":
        tan = "tangential no_history"
        opts = "absolute_damping on limitForce on tangential_damping on"
    else:
        tan = "tangential history"
        opts = "absolute_damping on limitForce on tangential_damping off"
        gt_pp = gt_pw = 0.0
    model = f"model hooke/stiffness {tan}"

    t_drive0 = n_settle * dt
    diag = ""
    if a.diag_overlap > 0:
        diag = f"""compute pgl all pair/gran/local delta
compute dpp all reduce max c_pgl[1]
variable oc atom {r:.10g}-({R:.10g}-sqrt(x*x+y*y))
variable ob atom {r:.10g}-z
variable ot atom z-({L:.10g}-{r:.10g})
compute dpw all reduce max v_oc v_ob v_ot
"""
    deck = f"""# PMB cylinder peer test, generated by make_input.py (do not edit; regenerate)
# {json.dumps(vars(a))}
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
processors      1 1 1

read_data       particles.data
neighbor        {0.2*r:.6g} bin
neigh_modify    delay 0 every 1 check yes

# wall = atom type 2, its own coefficients (k_n equal, damping for m* = m)
fix m_kn all property/global kn peratomtypepair 2 {pair(kn, kn)}
fix m_kt all property/global kt peratomtypepair 2 {pair(kt, kt)}
fix m_gn all property/global gamman_abs peratomtypepair 2 {pair(c_pp, c_pw)}
fix m_gt all property/global gammat_abs peratomtypepair 2 {pair(gt_pp, gt_pw)}
fix m_mu all property/global coefficientFriction peratomtypepair 2 {pair(a.friction, a.friction)}

pair_style      gran {model} {opts}
pair_coeff      * *
timestep        {dt:.12g}

fix wall_c all wall/gran {model} primitive type 2 zcylinder {R:.10g} 0 0 {opts}
fix wall_b all wall/gran {model} primitive type 2 zplane 0 {opts}
fix wall_t all wall/gran {model} primitive type 2 zplane {L:.10g} {opts}

fix grav all gravity {a.gravity:.10g} vector 0 0 -1
fix integr all nve/sphere

compute ke all ke
compute rke all erotate/sphere
variable pe    equal mass(all)*{a.gravity:.10g}*xcm(all,z)
variable emech equal c_ke+c_rke+v_pe
variable zcm   equal xcm(all,z)
thermo_style    custom step time atoms c_ke c_rke v_zcm
thermo          {max(1, nper // 5)}
thermo_modify   norm no lost error

{diag}# ---- settling: {ncyc_settle} periods, gravity only
run             {n_settle}

# ---- shaking: x_c = X sin(w (t - t0)); fictitious acceleration -x_c'' along +z
variable X     equal {X:.12g}
variable w     equal {w:.12g}
variable t0    equal {t_drive0:.12g}
variable afict equal v_X*v_w*v_w*sin(v_w*(time-v_t0))
variable pin   equal v_afict*mass(all)*vcm(all,z)
fix shake all gravity v_afict vector 0 0 1
thermo          {nper}
# one row per period: mean input power over the period, and the mechanical energy at its end
fix avg_p all ave/time 1 {nper} {nper} v_pin v_zcm c_ke file pin.dat
fix avg_e all ave/time {nper} 1 {nper} v_emech c_ke c_rke v_pe file emech.dat
"""
    if a.diag_overlap > 0:
        deck += f"""fix diag_o all ave/time {a.diag_overlap} 1 {a.diag_overlap} c_dpp c_dpw[1] c_dpw[2] c_dpw[3] file overlap.dat
"""
    if a.dump > 0:
        nd = max(1, int(round(a.dump / dt)))
        deck += f"dump dmp all custom {nd} dump.*.txt id x y z vx vy vz\n"
    deck += f"""run             {n_drive}
"""
    with open(os.path.join(a.out, "in.cylinder"), "w") as f:
        f.write(deck)

    summary = dict(
        mass=m, total_mass=N * m, kn=kn, kt=kt, e_pp=e_pp, e_pw=e_pw, zeta_pp=z_pp, zeta_pw=z_pw,
        c_pp=c_pp, c_pw=c_pw, gammat_pp=gt_pp, gammat_pw=gt_pw, tc_pp=tc_pp, tc_pdsim=tc_pdsim, tc_pw=tc_pw, dt=dt,
        steps_per_contact_pp=tc_pp / dt, steps_per_period=nper, amplitude=X,
        Gamma=X * w * w / a.gravity, omega=w, period=period, n_settle=n_settle,
        n_drive=n_drive, t_drive0=t_drive0, periods_transient=ncyc_trans,
        periods_per_window=ncyc_win, nwindows=a.nwindows, lattice_sites=len(sites),
        fill_fraction=N * 4 / 3 * math.pi * r ** 3 / (math.pi * R * R * L),
    )
    with open(os.path.join(a.out, "setup.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
