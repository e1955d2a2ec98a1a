#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) from the library sources
# and runs each for a bounded time on its seed corpus (tests/fuzz/corpus_*):
#   bash scripts/fuzz.sh [seconds per target]   (default 60)
# A crash, leak or sanitizer report fails the script; the reproducer is left in
# build-fuzz/. Needs a configured build tree for version.h (made here).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
out=build-fuzz
cmake -S . -B "$out/cfg" -DFLAPFE_BUILD_TESTS=OFF -DFLAPFE_BUILD_EXAMPLES=OFF \
  -DFLAPFE_BUILD_BENCH=OFF -DFLAPFE_ARPACK=OFF >/dev/null
srcs=$(ls src/*/*.c)
for target in wing motion gmsh; do
  clang -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -DFLAPFE_BUILDING -Iinclude -I"$out/cfg/include" $srcs "tests/fuzz/fuzz_$target.c" \
    $(pkg-config --libs lapacke) $( (pkg-config --libs openblas || pkg-config --libs blas) 2>/dev/null) \
    -lm -lpthread -o "$out/fuzz_$target"
  mkdir -p "$out/corpus_$target"
  (cd "$out" && ./"fuzz_$target" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
     "corpus_$target" "../tests/fuzz/corpus_$target" 2>&1 | tail -n 3)
done
echo "fuzzing: no crash in ${secs} s per target"
