#!/usr/bin/env python3
"""Window averages of the dissipated power of a finished make_input.py / LIGGGHTS run.

Reads setup.json, pin.dat (per-period mean input power) and emech.dat (mechanical energy in the
container frame at the end of each period) from the run directory. For each averaging window it
reports the mean input power  <P_in>  and the energy-balance dissipation
  P_diss = <P_in> - (E_mech(end) - E_mech(start)) / T_window
(contact elastic energy is left out: in this regime it is of order 1e-3 of a window's
dissipated energy or less).
Prints one JSON object; with --series also the per-period table."""
import argparse
import json
import os
import statistics


def read_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(x) for x in line.split()])
    return rows


def main():
    p = argparse.ArgumentParser()
    p.add_argument("run_dir")
    p.add_argument("--series", action="store_true")
    p.add_argument("--window-periods", type=int, default=None,
                   help="re-window the data (default: the run's own window)")
    p.add_argument("--skip-periods", type=int, default=None,
                   help="periods of transient to skip (default: the run's own)")
    a = p.parse_args()
    s = json.load(open(os.path.join(a.run_dir, "setup.json")))
    pin = read_table(os.path.join(a.run_dir, "pin.dat"))
    em = read_table(os.path.join(a.run_dir, "emech.dat"))
    nper = s["steps_per_period"]
    n0 = s["n_settle"]
    T = s["period"]
    # period k (1-based) of the shaking ends at step n0 + k nper
    P = {int(round((r[0] - n0) / nper)): r[1] for r in pin}
    E = {int(round((r[0] - n0) / nper)): r[1] for r in em}
    skip = a.skip_periods if a.skip_periods is not None else s["periods_transient"]
    wp = a.window_periods or s["periods_per_window"]
    kmax = max(P)
    wins = []
    k = skip
    while k + wp <= kmax:
        ks = range(k + 1, k + wp + 1)
        pm = sum(P[j] for j in ks) / wp
        dE = E[k + wp] - E[k]
        wins.append(dict(t_start=k * T, t_end=(k + wp) * T, p_in=pm,
                         p_diss=pm - dE / (wp * T), dE_over_Ewin=dE / (pm * wp * T)))
        k += wp
    vals = [w["p_diss"] for w in wins]
    out = dict(run=a.run_dir, periods=kmax, window_periods=wp, window_s=wp * T,
               skip_periods=skip, windows=wins)
    if vals:
        mean = statistics.fmean(vals)
        out["mean_p_diss"] = mean
        out["max_rel_dev"] = max(abs(v - mean) / mean for v in vals)
        if len(vals) > 1:
            out["rel_std"] = statistics.stdev(vals) / mean
    if a.series:
        out["series"] = [(k, P[k], E.get(k)) for k in sorted(P)]
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
