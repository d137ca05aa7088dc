#!/usr/bin/env bash
# A variant of pdsim-bench-cuda with one CUDA file edited, built here (nvcc, no card needed) for an
# A/B on the GPU machine: carry the binaries (xz, about 2.3 MB each) and run them one after
# another in one call, so no device time goes to builds and every variant meets the same card.
#
#   bench/cuda_variant.sh NAME FILE.cu SED_EXPRESSION      -> build-variant/NAME/pdsim-bench-cuda.xz
#   bench/cuda_variant.sh fb4 force_kernels.cu 's/kForceBlocksPerSm<float> = 3/kForceBlocksPerSm<float> = 4/'
#
# FILE.cu is one of services/dem/cuda/*.cu. The first call configures build-variant (Release,
# sm_90, make) and builds the bench as it is (about 10 minutes on 2 cores); each variant then
# recompiles its one file and relinks against a copy of the library.
# Run the binary there after `source .devdeps/unpack.sh`.
set -euo pipefail
name=${1:?usage: cuda_variant.sh NAME FILE.cu SED_EXPRESSION}
file=${2:?usage: cuda_variant.sh NAME FILE.cu SED_EXPRESSION}
expr=${3:?usage: cuda_variant.sh NAME FILE.cu SED_EXPRESSION}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
src=$root/services/dem/cuda/$file
[ -f "$src" ] || { echo "cuda_variant: no $src (FILE.cu is one of services/dem/cuda/*.cu)" >&2; exit 2; }
build=$(realpath -m "${PDSIM_VARIANT_BUILD:-$root/build-variant}")  # or another configured sm_90 make build
# (absolute: the compile command below runs in another directory)
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Release \
  -DPDSIM_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 > /dev/null
cmake --build "$build" -j "$(nproc)" --target pdsim-bench-cuda > /dev/null
dir=$build/$name
mkdir -p "$dir"
sed "$expr" "$src" > "$dir/$file"
if cmp -s "$dir/$file" "$src"; then echo "cuda_variant: '$expr' changes nothing in $file" >&2; exit 2; fi
# The file's own compile command, pointed at the edited copy (make -n prints it without running).
touch "$src"
compile=$(make -n -C "$build" pdsim-bench-cuda 2>/dev/null | grep -E "nvcc .* -c $src " | head -1)
[ -n "$compile" ] || { echo "cuda_variant: no nvcc command for $file in $build" >&2; exit 2; }
object=CMakeFiles/pdsim_dem.dir/cuda/$file.o
compile=$(echo "$compile" | sed -E "s# -MD -MT [^ ]+ -MF [^ ]+##; s#-o $object#-o $dir/$file.o#; s#-c $src#-c $dir/$file#")
(eval "$compile")
cmake --build "$build" -j "$(nproc)" --target pdsim-bench-cuda > /dev/null  # the touched original again
cp "$build/services/dem/libpdsim_dem.a" "$dir/"
(cd "$dir" && ar r libpdsim_dem.a "$file.o")
link=$(cat "$build/bench/CMakeFiles/pdsim-bench-cuda.dir/link.txt")
link=${link//..\/services\/dem\/libpdsim_dem.a/$dir/libpdsim_dem.a}
link=${link//-o pdsim-bench-cuda/-o $dir/pdsim-bench-cuda}
(cd "$build/bench" && eval "$link")
strip "$dir/pdsim-bench-cuda"
xz -T0 -3 -f "$dir/pdsim-bench-cuda"
echo "cuda_variant: $dir/pdsim-bench-cuda.xz ($(du -h "$dir/pdsim-bench-cuda.xz" | cut -f1))"
