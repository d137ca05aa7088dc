#!/usr/bin/env bash
# Packs this machine's Debian LIGGGHTS (apt-get install liggghts) with the Open MPI runtime it
# needs into one archive of absolute paths, for a benchmark host that has no package registry
# (the GPU machine: Ubuntu 24.04). LIGGGHTS is the CPU peer the CUDA ratios are taken against
# (docs/PERFORMANCE.md); this is benchmark tooling, not a test.
#
#   bench/liggghts_bundle.sh OUT.tar.xz          (here; about 22 MB)
#   tar -xJf OUT.tar.xz -C / --skip-old-files     (there, as root: adds files, replaces none)
#   OMPI_MCA_plm_rsh_agent=cat liggghts -in DECK  (there)
#
# Even one process starts Open MPI's orted (a singleton), which loads its plugins (mca_*.so,
# PMIx, hwloc) from their Debian paths, so they travel at those paths with their libraries.
# Files the host already has (its glibc, libstdc++, ...) are kept: --skip-old-files.
# orted asks only that an rsh agent exists, and the host may have no ssh, so any program will
# do (`cat`).
set -euo pipefail
out=${1:?usage: liggghts_bundle.sh OUT.tar.xz}
command -v liggghts > /dev/null || { echo "liggghts_bundle: liggghts is not installed (apt-get install liggghts)" >&2; exit 2; }
command -v orted > /dev/null && command -v mpirun > /dev/null \
  || { echo "liggghts_bundle: orted or mpirun is not installed (apt-get install openmpi-bin)" >&2; exit 2; }
list=$(mktemp)
trap 'rm -f "$list" "$list.so"' EXIT
# mpirun (for run_cpu_vs_liggghts.sh -p) is a chain of links through /etc/alternatives: each hop
# travels, so the chain resolves there as here.
links() { local p; p=$(command -v "$1"); while [ -L "$p" ]; do echo "$p"; p=$(cd "$(dirname "$p")" && realpath -s "$(readlink "$p")"); done; echo "$p"; }
{
  command -v liggghts; command -v orted; links mpirun
  find /usr/lib/x86_64-linux-gnu/openmpi /usr/lib/x86_64-linux-gnu/pmix2 /usr/lib/x86_64-linux-gnu/hwloc \
    /etc/openmpi /usr/share/openmpi /usr/share/pmix /usr/share/hwloc -type f 2>/dev/null || true
} > "$list"
# The shared libraries of every binary and plugin, and the files their links point to.
grep -E '\.so|/bin/' "$list" | while read -r f; do ldd "$f" 2>/dev/null | awk '$3 ~ /^\// {print $3}'; done | sort -u > "$list.so"
cat "$list.so" >> "$list"
while read -r f; do [ -L "$f" ] && readlink -f "$f"; done < "$list.so" >> "$list"
# glibc's own libraries must match the host's loader: never carried.
sort -u "$list" | grep -vE '/(libc|libm|libpthread|libdl|librt|ld-linux-x86-64)\.so' | sed 's#^/##' \
  | tar -cf - -C / --files-from=- | xz -T0 -6 > "$out"
echo "liggghts_bundle: $(wc -l < "$list") files, $(du -h "$out" | cut -f1) in $out"
