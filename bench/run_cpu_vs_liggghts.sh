#!/usr/bin/env bash
# CPU throughput of pdsim against LIGGGHTS 3.8 on the PMB cylinder scaled to N balls.
# The numbers go into docs/PERFORMANCE.md with the machine named; this is not a test.
#
#   bench/run_cpu_vs_liggghts.sh [-o OUT] [-n "1000 10000 100000"] [-r REPEATS] [-b BENCH]
#                                [-t THREADS] [-p RANKS]
#
# -b names a pdsim-bench-cpu built elsewhere (the GPU host: built here and carried, so no build
# there spends its device time); without it the script builds one in build-bench. Beds already
# in OUT/beds are used as they are. -t sets the threads of pdsim's second run (default 2). -p adds
# LIGGGHTS on RANKS MPI processes (mpirun -np RANKS, one per hardware thread, LIGGGHTS' own domain split
# `processors * * *`), the peer on a whole node, as a LIGGGHTS user would run it.
#
# Scene: scenarios/pmb-cylinder.pbtxt scaled to N (bench/pmb_cylinder_scaled.h): LSD k_n 1e5,
# e 0.6, history-free COULOMB (gamma_t 2.0, mu 0.3), 15 Hz / 9 mm, dt = 1.6632569898374998e-06,
# the cylinder's radius and length scaled by (N/1000)^(1/3). LIGGGHTS runs the deck of the peer
# test (tests/peer/liggghts/make_input.py: hooke/stiffness + absolute damping + limitForce,
# tangential no_history, static primitive walls of atom type 2, the container motion as a
# second fix gravity), with the same skin (0.2 r = 0.3 mm).
#
# Protocol, per N:
#  1. The bed: the packer's lattice settled by pdsim (bench/pmb_cylinder_scaled.h: 25 g ramped to
#     1 g while it lands), cached in OUT/beds; the first run at N = 1e5 spends 2-4 min here.
#  2. Two windows, each timed over S steps after a warm-up of W shaking steps from the settled bed
#     (S = 2000 for N <= 1e4, 1000 at 1e5):
#       lifted:  the scenario's phase 0, W = 4000 (6.7 ms): the container accelerates downwards,
#                the effective gravity turned upwards at step 785 (8.15 sin(wt) = 1) and the bed
#                is lifting off the base as a slug whose contacts have opened (0.02-0.15 per
#                ball): the bed in flight, which is most of a cycle in the steady regime.
#       pressed: phase pi, W = 1000: the container accelerates upwards and presses the bed onto
#                the base at 2.3 g, rising to 3.5 g (S = 1000) or 4.7 g (S = 2000): 4-5 contacts
#                per ball, the contact-rich part of a cycle (the slug sitting on a cap).
#  3. pdsim-bench-cpu runs the warm-up and times S steps, with OMP_NUM_THREADS=1 (per core) and
#     2. Its first 1-thread run also writes the state at the start of the timed window as a
#     LIGGGHTS data file (positions, velocities and spins in the container frame).
#  4. LIGGGHTS (1 process) starts from exactly that state, with the fictitious acceleration at the
#     same phase, and runs the same S steps; its "Loop time" line (set-up excluded) gives the
#     rate. Both codes integrate the same grains, contacts and motion over the same window.
#     Runs alternate (pdsim 1 thread, LIGGGHTS, [LIGGGHTS on RANKS,] pdsim THREADS), REPEATS times (5 at N = 1e3,
#     3 at 1e4, 1 at 1e5 unless -r), and the table keeps the best of each; OUT/runs.csv has all.
#  5. Contacts: LIGGGHTS' compute contact/atom on the shared start state, on its own end state and
#     on pdsim's end state (an extra pdsim run of W + S steps, N <= 1e4 only); neighbours: pairs
#     closer than 2 r + skin, per ball (both balls of a pair counted); wall contacts per ball.
#
# Load: each run prints the 1-minute load average before it and how many cores other processes
# kept busy during it (/proc/stat minus the run's own CPU time). A busy neighbour on the host
# does not show there: compare runs of the same code (OUT/runs.csv) to see the noise.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/build-bench"
OUT="$BUILD/bench-cpu-vs-liggghts"
SIZES="1000 10000 100000"
REPEATS=""
PREBUILT=""
THREADS=2
RANKS=""
while getopts "o:n:r:b:t:p:h" opt; do
  case "$opt" in
    o) OUT="$OPTARG" ;;
    n) SIZES="$OPTARG" ;;
    r) REPEATS="$OPTARG" ;;
    b) PREBUILT="$OPTARG" ;;
    t) THREADS="$OPTARG" ;;
    p) RANKS="$OPTARG" ;;
    *) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 2 ;;
  esac
done
positive() { [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "run_cpu_vs_liggghts: $1 '$2' is not a positive whole number ($3)" >&2; exit 2; }; }
positive -t "$THREADS" "threads of pdsim's second run, e.g. -t 16"
[ "$THREADS" -gt 1 ] || { echo "run_cpu_vs_liggghts: -t $THREADS: the second pdsim run needs 2 threads or more (the first has 1)" >&2; exit 2; }
if [ -n "$RANKS" ]; then
  positive -p "$RANKS" "MPI processes of LIGGGHTS' second run, e.g. -p 16"
  command -v mpirun > /dev/null || { echo "run_cpu_vs_liggghts: -p $RANKS needs mpirun (Debian: apt-get install openmpi-bin)" >&2; exit 2; }
  # Open MPI refuses root unless told; the bench hosts run as root.
  [ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
command -v liggghts > /dev/null || { echo "liggghts is not on PATH (Debian: apt-get install liggghts)" >&2; exit 2; }

# A CPU benchmark: no CUDA code to compile, even where nvcc is found (the GPU machine). Ninja
# where it is installed, else make (the GPU machine has no Ninja).
if [ -n "$PREBUILT" ]; then
  [ -x "$PREBUILT" ] || { echo "run_cpu_vs_liggghts: -b $PREBUILT is not an executable pdsim-bench-cpu" >&2; exit 2; }
  BENCH="$(cd "$(dirname "$PREBUILT")" && pwd)/$(basename "$PREBUILT")"
else
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    generator=$(command -v ninja > /dev/null && echo Ninja || echo "Unix Makefiles")
    cmake -S "$ROOT" -B "$BUILD" -G "$generator" -DCMAKE_BUILD_TYPE=Release -DPDSIM_CUDA=OFF > /dev/null
  fi
  cmake --build "$BUILD" -j "$(nproc)" --target pdsim-bench-cpu > /dev/null
  BENCH="$BUILD/bench/pdsim-bench-cpu"
fi
mkdir -p "$OUT/beds"
export PDSIM_BENCH_BED_DIR="$OUT/beds"
PI=3.141592653589793
ok() { [ "$1" = 0 ] || { echo "run_cpu_vs_liggghts: $2 failed (exit $1); see $3" >&2; exit 1; }; }

# measure LOGFILE CMD...: runs CMD (stdout to LOGFILE) and prints "load1 other_cores wall_s rc".
measure() {
  local log="$1"; shift
  python3 - "$log" "$@" <<'EOF'
import os, resource, subprocess, sys, time
def busy():
    f = open("/proc/stat").readline().split()[1:]
    v = [int(x) for x in f]
    return sum(v) - v[3] - v[4], sum(v)  # busy and total ticks (idle and iowait excluded)
load1 = os.getloadavg()[0]
r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
b0, _ = busy(); t0 = time.time()
with open(sys.argv[1], "w") as log:
    rc = subprocess.call(sys.argv[2:], stdout=log)
wall = time.time() - t0
b1, _ = busy()
r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
hz = os.sysconf("SC_CLK_TCK")
own = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
other = max(0.0, ((b1 - b0) / hz - own) / wall)
print(f"{load1:.2f} {other:.2f} {wall:.1f} {rc}")
EOF
}

# pdsim-bench-cpu's particle-steps/s from its log (its last line: N us/step rate dt).
pdsim_rate() { awk '$1 ~ /^[0-9]+$/ {r = $3} END {print r}' "$1"; }

# liggghts_deck N DATAFILE T_EXPORT PHASE STEPS DECK: the peer test's deck for the scaled
# cylinder, reading DATAFILE and running STEPS steps with the motion at the pdsim state's phase.
liggghts_deck() {
  local n="$1" data="$2" texp="$3" phase="$4" steps="$5" deck="$6"
  local dir; dir="$(dirname "$deck")"
  local geo; geo="$(python3 -c "import math; s = math.cbrt($n / 1000); print(f'{0.015 * s!r} {0.06 * s!r}')")"
  mkdir -p "$dir/gen"
  python3 "$ROOT/tests/peer/liggghts/make_input.py" --out "$dir/gen" --count "$n" \
    --cyl-radius "${geo% *}" --cyl-length "${geo#* }" --steps-per-period 40082 \
    --settle 0 --transient 0 --window 0.0666666666666667 --nwindows 1 > "$dir/gen/setup.json.out"
  python3 - "$dir/gen/in.cylinder" "$deck" "$data" "$texp" "$phase" "$steps" "${geo% *}" "${geo#* }" <<'EOF'
import math, re, sys
src, dst, data, texp, phase, steps, R, L = sys.argv[1:]
d = open(src).read()
def sub(old, new, count=1):
    global d
    if old not in d: sys.exit(f"liggghts_deck: '{old}' not in {src}")
    d = d.replace(old, new, count)
sub("read_data       particles.data", f"read_data       {data}")
sub("run             0\n", "")                       # no settling: the bed comes from pdsim
w = 2 * math.pi * 15
# pdsim at t_p = texp + time feels X w^2 sin(w t_p + phase) along +z; LIGGGHTS: sin(w (time - t0))
sub("variable t0    equal 0", f"variable t0    equal {-(float(texp) + float(phase) / w)!r}")
d, k = re.subn(r"fix avg_[pe] .*\n", "", d)             # per-step power sums: not part of a step
if k != 2: sys.exit("liggghts_deck: expected the two fix ave/time lines")
d, k = re.subn(r"thermo          40082\n", f"""compute cpa all contact/atom
compute cpn all contact/atom skin 0.0003
variable wc atom (0.0015>({R}-sqrt(x*x+y*y)))+(z<0.0015)+(z>({L}-0.0015))
compute cps all reduce sum c_cpa c_cpn v_wc
thermo_style    custom step time atoms c_cps[1] c_cps[2] c_cps[3]
thermo          {steps if int(steps) > 0 else 1}
""", d)
if k != 1: sys.exit("liggghts_deck: thermo line not found")
d, k = re.subn(r"run             \d+\n$", f"run             {steps}\n", d)
if k != 1: sys.exit("liggghts_deck: final run line not found")
open(dst, "w").write(d)
EOF
}

# liggghts_stats LOG: "rate contacts0 contacts1 neighbours0 walls0 builds" per ball.
liggghts_stats() {
  python3 - "$1" <<'EOF'
import re, sys
t = open(sys.argv[1]).read()
rows = re.findall(r"^\s+(\d+)\s+(\S+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", t, re.M)
loop = re.findall(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", t)
builds = re.findall(r"Neighbor list builds = (\d+)", t)
n = int(rows[0][2])
c = [float(r[3]) / n for r in rows]
rate = int(loop[-1][1]) * int(loop[-1][2]) / float(loop[-1][0]) if int(loop[-1][1]) > 0 else 0
print(f"{rate:.4g} {c[0]:.3f} {c[-1]:.3f} {float(rows[0][4]) / n:.2f} {float(rows[0][5]) / n:.3f} {builds[-1] if builds else '-'}")
EOF
}

TABLE="$OUT/table.md"
echo "n,window,steps,warmup,code,run,particle_steps_per_s,load1,other_cores_busy,wall_s" > "$OUT/runs.csv"
codes="pdsim1 liggghts${RANKS:+ liggghtsmpi} pdsim$THREADS"
{
  echo "| N | window | S | pdsim 1 thread | pdsim $THREADS threads | LIGGGHTS 1 core | pdsim(1)/LIGGGHTS |${RANKS:+ LIGGGHTS $RANKS procs | pdsim($THREADS)/LIGGGHTS($RANKS) |} contacts/ball start | LIGGGHTS end | pdsim end | neighbours/ball | wall contacts/ball | LIGGGHTS list builds |"
  echo "|---|---|---|---|---|---|---|${RANKS:+---|---|}---|---|---|---|---|---|"
} > "$TABLE"
echo "# machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; $(uptime)"
for n in $SIZES; do
  s=2000; [ "$n" -gt 10000 ] && s=1000
  reps="${REPEATS:-$(if [ "$n" -gt 10000 ]; then echo 1; elif [ "$n" -gt 1000 ]; then echo 3; else echo 5; fi)}"
  d="$OUT/n$n"; mkdir -p "$d"
  echo "== N = $n: settling (cached in $PDSIM_BENCH_BED_DIR)"
  read -r l o w rc < <(OMP_NUM_THREADS=$THREADS measure "$d/settle.log" "$BENCH" --particles "$n" --warmup 0 --steps 1 --tangential COULOMB)
  ok "$rc" "settling" "$d/settle.log"
  echo "   bed ready in $w s"
  for win in lifted pressed; do
    if [ "$win" = lifted ]; then phase=0; warm=4000; else phase=$PI; warm=1000; fi
    export PDSIM_BENCH_MOTION_PHASE="$phase"
    wd="$d/$win"; mkdir -p "$wd"
    best1=0; best2=0; bestl=0; bestm=0
    # pdsim 1 thread, LIGGGHTS (1 process, then RANKS), pdsim THREADS, in turn, so that all see
    # the same machine
    for rep in $(seq "$reps"); do
      for code in $codes; do
        if [ "$code" = liggghtsmpi ]; then
          [ "$rep" = 1 ] && sed 's/^processors .*/processors      * * */' "$wd/in.bench" > "$wd/in.bench-mpi"
          read -r l o w rc < <(cd "$wd" && measure /dev/null mpirun -np "$RANKS" --use-hwthread-cpus --map-by hwthread --bind-to hwthread \
            liggghts -in in.bench-mpi -log "log.bench-mpi-$rep" -echo none -screen none)
          ok "$rc" "liggghts on $RANKS processes" "$wd/log.bench-mpi-$rep"
          read -r r _ < <(liggghts_stats "$wd/log.bench-mpi-$rep")
          bestm="$(python3 -c "print(max($bestm, $r))")"
        elif [ "$code" = liggghts ]; then
          if [ "$rep" = 1 ]; then
            data="$wd/start/particles-$n.data"
            texp="$(head -1 "$data" | awk '{print $(NF-1)}')"
            liggghts_deck "$n" "$data" "$texp" "$phase" "$s" "$wd/in.bench"
          fi
          read -r l o w rc < <(cd "$wd" && measure /dev/null liggghts -in in.bench -log "log.bench-$rep" -echo none -screen none)
          ok "$rc" "liggghts" "$wd/log.bench-$rep"
          read -r r c0 c1 nb wc builds < <(liggghts_stats "$wd/log.bench-$rep")
          bestl="$(python3 -c "print(max($bestl, $r))")"
        else
          th="${code#pdsim}"
          extra=(); [ "$th" = 1 ] && [ "$rep" = 1 ] && extra=(--liggghts-dir "$wd/start")
          read -r l o w rc < <(OMP_NUM_THREADS=$th measure "$wd/pdsim-$th-$rep.log" "$BENCH" --particles "$n" \
            --warmup "$warm" --steps "$s" --tangential COULOMB "${extra[@]}")
          ok "$rc" "pdsim-bench-cpu" "$wd/pdsim-$th-$rep.log"
          r="$(pdsim_rate "$wd/pdsim-$th-$rep.log")"
          if [ "$th" = 1 ]; then best1="$(python3 -c "print(max($best1, $r))")"; else best2="$(python3 -c "print(max($best2, $r))")"; fi
        fi
        echo "   $win $code run $rep: $r particle-steps/s  (load1 $l, other cores busy $o, $w s)"
        echo "$n,$win,$s,$warm,$code,$rep,$r,$l,$o,$w" >> "$OUT/runs.csv"
      done
    done
    pend="-"
    if [ "$n" -le 10000 ]; then  # pdsim's own end state, counted by LIGGGHTS (run 0)
      OMP_NUM_THREADS=$THREADS "$BENCH" --particles "$n" --warmup $((warm + s)) --steps 1 --tangential COULOMB \
        --liggghts-dir "$wd/end" > "$wd/pdsim-end.log"
      edata="$wd/end/particles-$n.data"
      liggghts_deck "$n" "$edata" 0 0 0 "$wd/in.count-end"
      (cd "$wd" && liggghts -in in.count-end -log log.count-end -echo none -screen none > /dev/null)
      read -r _ pend _ < <(liggghts_stats "$wd/log.count-end")
    fi
    ratio="$(python3 -c "print(f'{$best1 / $bestl:.2f}')")"
    fmt() { python3 -c "print(f'{$1:.3g}')"; }
    mpi=""; [ -n "$RANKS" ] && mpi=" $(fmt "$bestm") | $(python3 -c "print(f'{$best2 / $bestm:.2f}')") |"
    echo "| $n | $win | $s | $(fmt "$best1") | $(fmt "$best2") | $(fmt "$bestl") | $ratio |$mpi $c0 | $c1 | $pend | $nb | $wc | $builds |" >> "$TABLE"
  done
done
unset PDSIM_BENCH_MOTION_PHASE
echo
echo "particle-steps/s, best of the runs above; contacts and neighbours per ball (pairs counted at both balls)"
cat "$TABLE"
