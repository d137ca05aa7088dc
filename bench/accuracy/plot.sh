#!/usr/bin/env bash
# OUT/speed_vs_error.png from OUT/speed_vs_error.csv and OUT/reference.csv: wall time against
# the worst relative error of each run (log-log), one series per family; panels, left to right:
# the Hertz impact, the PMB cylinder, the spinning disk. On the PMB and disk panels the vertical
# lines are the noise: errors left of them are not distinguishable from a different bed.
set -euo pipefail
out="$1"
dat="$out/plot-data"
rm -rf "$dat" && mkdir -p "$dat"
# One file per (case, family): worst |error| in %, wall time, steps per contact. Columns are
# found by name so that the CSV may grow.
awk -F, -v dir="$dat" '
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  $c["max_abs_err"] != "" && $c["wall_s"] != "" && $c["role"] != "perturbed" {
    name = $c["case"] "__" $c["family"]; gsub(/[^A-Za-z0-9_.-]/, "_", name)
    f = dir "/" name ".dat"
    if (!(f in seen)) { seen[f] = 1; print "# " $c["family"] > f }
    print 100 * $c["max_abs_err"], $c["wall_s"], $c["steps_per_contact"] >> f
  }' "$out/speed_vs_error.csv"
# The noise of a case (pmb, rotating): the largest |difference| of the seed-2 or of the perturbed
# reference (kind seed_spread or perturbation_spread).
noise() {
  awk -F, -v kind="$2" -v case_name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    $c["kind"] == kind && $c["case"] == case_name {
      m = 0; for (q in c) if (q ~ /^diff_/ && $c[q] != "") { v = $c[q] < 0 ? -$c[q] : $c[q]; if (v > m) m = v }
      printf "%.6g\n", 100 * m }' "$out/reference.csv"
}
seed_noise=$(noise pmb seed_spread)
pert_noise=$(noise pmb perturbation_spread)
rot_noise=$(noise rotating perturbation_spread)
panel() {  # the plot command of one case's series
  local first=1 cmd="plot"
  for f in "$dat/$1"__*.dat; do
    [ -e "$f" ] || continue
    local title
    title=$(head -1 "$f" | sed 's/^# //')
    [ $first = 1 ] || cmd="$cmd,"
    cmd="$cmd '$f' using 1:2 with linespoints pt 7 ps 0.8 title '$title' noenhanced"
    first=0
  done
  # A case the sweep did not run (--case) keeps its panel, empty and saying so.
  [ $first = 0 ] || cmd="set label 9 'not run' at graph 0.5, 0.5 center; plot [1:10] [1:10] NaN notitle; unset label 9"
  echo "$cmd"
}
{
  echo "set terminal pngcairo size 2400,700 font ',10'"
  echo "set output '$out/speed_vs_error.png'"
  echo "set datafile separator whitespace"
  echo "set logscale xy; set grid; set key left bottom font ',8'"
  echo "set xlabel 'worst relative error over the quantities (%)'; set ylabel 'wall time (s)'"
  echo "set multiplot layout 1,3"
  echo "set title 'Hertz impact: F_{max}, t_c, e (steel bead, 0.2 m/s); points 1/16 ... 1/256 of t_c'"
  echo "set xrange [*:3000]"
  panel hertz
  echo "set xrange [*:*]"
  echo "set title 'PMB cylinder: dissipated power, axial wrench RMS; dashed: seed spread, dotted: 1 nm perturbation'"
  [ -n "$seed_noise" ] && echo "set arrow 1 from $seed_noise, graph 0 to $seed_noise, graph 1 nohead dt 2 lw 2 lc 'black'"
  [ -n "$pert_noise" ] && echo "set arrow 2 from $pert_noise, graph 0 to $pert_noise, graph 1 nohead dt 3 lw 2 lc 'gray40'"
  panel pmb
  echo "unset arrow"
  echo "set title 'Spinning disk: wall work, damping, friction, mean |F| and M_{axis}; dotted: 1 nm perturbation'"
  [ -n "$rot_noise" ] && echo "set arrow 3 from $rot_noise, graph 0 to $rot_noise, graph 1 nohead dt 3 lw 2 lc 'gray40'"
  panel rotating
  echo "unset multiplot"
} > "$dat/plot.gp"
gnuplot "$dat/plot.gp"
