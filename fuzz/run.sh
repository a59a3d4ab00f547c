#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/*.cpp) with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer, writes a seed corpus from real configs, packings and checkpoints,
# and runs each target for a while. Any crash, sanitizer report, leak or timeout fails the script;
# the input that caused it is left in the build folder's artifacts/.
#   fuzz/run.sh [seconds per target]   (default 30; SILODEM_FUZZ_BUILD_DIR, SILODEM_JOBS)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
build=${SILODEM_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${SILODEM_JOBS:-$(nproc)}

if ! command -v clang++ >/dev/null; then
  echo "fuzz/run.sh: clang++ not found; install clang (./build.sh deps does)" >&2
  exit 2
fi
# The engine links OpenMP. Without LLVM's runtime (libomp-dev), compile against GCC's omp.h and
# link libgomp: clang then ignores the pragmas, which the fuzz targets do not need.
omp=()
if ! printf '#include <omp.h>\nint main() { return omp_get_max_threads() < 1; }\n' |
     clang++ -fopenmp -x c++ - -o /dev/null 2>/dev/null; then
  gomp=$(gcc -print-file-name=libgomp.so)
  omp=(-DOpenMP_C_FLAGS=-fopenmp=libgomp -DOpenMP_CXX_FLAGS=-fopenmp=libgomp
       -DOpenMP_C_LIB_NAMES=gomp -DOpenMP_CXX_LIB_NAMES=gomp -DOpenMP_gomp_LIBRARY="$gomp")
fi

san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" \
      -DSILODEM_FUZZ=ON -DSILODEM_TESTS=OFF -DSILODEM_RENDER=OFF "${omp[@]}" >/dev/null
cmake --build "$build" -j "$jobs" --target fuzz_config fuzz_state_file fuzz_checkpoint fuzz_seeds

corpus="$build/corpus"
artifacts="$build/artifacts"
rm -rf "$corpus"
mkdir -p "$artifacts"
"$build/fuzz/fuzz_seeds" "$corpus"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMP_NUM_THREADS=1
status=0
for target in config state_file checkpoint; do
  echo "fuzz/run.sh: fuzz_$target for $seconds s"
  if ! "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$artifacts/${target}-" "$corpus/$target" \
       >"$build/fuzz_$target.log" 2>&1; then
    echo "fuzz/run.sh: fuzz_$target FAILED; log: $build/fuzz_$target.log, input: $artifacts/" >&2
    tail -n 40 "$build/fuzz_$target.log" >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^Done" "$build/fuzz_$target.log" || true
  fi
done
exit $status
