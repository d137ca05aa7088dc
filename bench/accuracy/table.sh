#!/usr/bin/env bash
# Markdown tables (stdout) from OUT/speed_vs_error.csv and OUT/reference.csv: one row per run
# (Hertz impact, PMB cylinder, spinning disk), errors in percent against the run's reference,
# then the references and their spreads.
set -euo pipefail
out="$1"
awk -F, '
  function p(x) { return x == "" ? "" : sprintf("%+.3g", 100 * x) }
  function g(x) { return x == "" ? "" : sprintf("%.4g", x) }
  # A guard message shortened to what stopped the run and when.
  function st(s,   t, o) {
    if (s !~ /^guard/) return s
    t = s; sub(/.*\(t = /, "", t); sub(/ s\).*/, "", t)
    o = s; sub(/.*overlap of /, "", o); sub(/ of the radius.*/, "", o)
    return "stopped by the overlap guard at t = " t " s (overlap " o " r)"
  }
  # A section: its title, then the table'"'"'s header and rule for columns separated by " | ".
  function heading(title, cols,   x, i, n, rule) {
    print "### " title "\n"
    print "| " cols " |"
    n = split(cols, x, / [|] /); rule = "|"
    for (i = 1; i <= n; ++i) rule = rule "---|"
    print rule
  }
  # A run'"'"'s family, with its role when it is not a sweep point.
  function family(f) {
    if (f[c["role"]] == "reference") return f[c["family"]] " (**reference**)"
    if (f[c["role"]] == "perturbed") return f[c["family"]] " (1 nm perturbed bed)"
    return f[c["family"]]
  }
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { rows[NR] = $0; has[$c["case"]] = 1 }
  END {
    if (has["hertz"]) {
    heading("Hertz impact (errors in %, against the converged reference of the same law)",
            "family | steps/contact | steps | wall (s) | cpu (s) | F_max err | t_c err | e err | worst")
    for (n = 2; n <= NR; ++n) { split(rows[n], f, ","); if (f[c["case"]] != "hertz" || f[c["role"]] == "reference") continue
      printf "| %s | %s | %s | %.3g | %.3g | %s | %s | %s | %s |\n", f[c["family"]], f[c["steps_per_contact"]], f[c["steps"]],
        f[c["wall_s"]], f[c["cpu_s"]], p(f[c["err_fmax_N"]]), p(f[c["err_tc_s"]]), p(f[c["err_restitution"]]), g(100 * f[c["max_abs_err"]]) }
    print "" }
    if (has["pmb"]) {
    heading("PMB cylinder (errors in %, against the converged reference of the same model and seed)",
            "family | steps/contact | seed | steps | wall (s) | cpu (s) | power (W) | power err | wrench RMS (N) | wrench err | worst | status")
    for (n = 2; n <= NR; ++n) { split(rows[n], f, ","); if (f[c["case"]] != "pmb") continue
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", family(f), f[c["steps_per_contact"]], f[c["seed"]],
        f[c["steps"]], g(f[c["wall_s"]]), g(f[c["cpu_s"]]), g(f[c["power_W"]]), p(f[c["err_power_W"]]), g(f[c["wrench_rms_N"]]),
        p(f[c["err_wrench_rms_N"]]), f[c["max_abs_err"]] == "" ? "" : g(100 * f[c["max_abs_err"]]), st(f[c["status"]]) }
    print "" }
    if (has["rotating"]) {
    heading("Spinning disk (errors in %, against the converged double reference)",
            "family | steps/contact | steps | wall (s) | cpu (s) | wall work (J) | err | normal damping (J) | err | sliding friction (J) | err | tangential damping (J) | err | \\|F\\| (N) | err | M_axis (N m) | err | worst | status")
    for (n = 2; n <= NR; ++n) { split(rows[n], f, ","); if (f[c["case"]] != "rotating") continue
      printf "| %s | %s | %s | %s | %s |", family(f), f[c["steps_per_contact"]], f[c["steps"]], g(f[c["wall_s"]]), g(f[c["cpu_s"]])
      split("wall_work_J normal_damping_J sliding_friction_J tangential_damping_J mean_force_N axial_moment_Nm", rq, " ")
      for (k = 1; k <= 6; ++k) printf " %s | %s |", g(f[c[rq[k]]]), p(f[c["err_" rq[k]]])
      printf " %s | %s |\n", f[c["max_abs_err"]] == "" ? "" : g(100 * f[c["max_abs_err"]]), st(f[c["status"]]) }
    print "" }
  }' "$out/speed_vs_error.csv"
awk -F, '
  function p(x) { return x == "" ? "" : sprintf("%+.3g", 100 * x) }
  function g(x) { return x == "" ? "" : sprintf("%.6g", x) }
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i
    print "### References and spreads (differences in %, config against versus)"; next }
  $c["case"] == "rotating" { rot[++nrot] = $0; next }
  !head++ {
    print "\n| kind | config | versus | F_max (N) | t_c (s) | e | power (W) | wrench RMS (N) | diff F_max | diff t_c | diff e | diff power | diff wrench | note |"
    print "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|" }
  { v = $c["versus"] == $c["config"] ? "" : $c["versus"]
    if ($c["kind"] == "reference") for (q in c) if (q ~ /^diff_/) $c[q] = ""
    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $c["kind"], $c["config"], v,
      g($c["fmax_N"]), g($c["tc_s"]), g($c["restitution"]), g($c["power_W"]), g($c["wrench_rms_N"]),
      p($c["diff_fmax_N"]), p($c["diff_tc_s"]), p($c["diff_restitution"]), p($c["diff_power_W"]), p($c["diff_wrench_rms_N"]), $c["note"] }
  END { if (!nrot) exit
    print "\n| kind | config | versus | wall work (J) | normal damping (J) | sliding friction (J) | tangential damping (J) | \\|F\\| (N) | M_axis (N m) | diff W | diff D_n | diff D_s | diff D_t | diff \\|F\\| | diff M | note |"
    print "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    split("wall_work_J normal_damping_J sliding_friction_J tangential_damping_J mean_force_N axial_moment_Nm", rq, " ")
    for (n = 1; n <= nrot; ++n) { split(rot[n], f, ","); v = f[c["versus"]] == f[c["config"]] ? "" : f[c["versus"]]
      printf "| %s | %s | %s |", f[c["kind"]], f[c["config"]], v
      for (k = 1; k <= 6; ++k) printf " %s |", g(f[c[rq[k]]])
      for (k = 1; k <= 6; ++k) printf " %s |", f[c["kind"]] == "reference" ? "" : p(f[c["diff_" rq[k]]])
      printf " %s |\n", f[c["note"]] } }' "$out/reference.csv"
