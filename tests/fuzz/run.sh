#!/usr/bin/env bash
# Bounded fuzz job: libFuzzer (clang, with AddressSanitizer and UBSan) over the scene reader
# and World's input validation, seeded with tests/fuzz/corpus, for FUZZ_SECONDS (default 60).
# A crash fails the job; copy the reported crash-* file into tests/fuzz/regressions/ so that
# the scene_fuzz_regressions test replays it from then on.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${FUZZ_SECONDS:-60}
out=${FUZZ_BUILD_DIR:-$root/build-fuzz}
mkdir -p "$out/corpus" "$out/artifacts"
cxx=$(command -v clang++-14 || command -v clang++)
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -ffp-contract=off
       -I "$root/libdda/include" -I /usr/include/eigen3)
if [ ! -x "$out/scene_fuzz" ] || [ -n "$(find "$root/libdda" "$root/tests/fuzz" -newer "$out/scene_fuzz" -name '*.[ch]*' | head -1)" ]; then
  echo "fuzz: building scene_fuzz with $cxx"
  "$cxx" "${flags[@]}" "$root/tests/fuzz/scene_fuzz.cpp" "$root"/libdda/src/*.cpp -o "$out/scene_fuzz"
fi
cp "$root"/tests/fuzz/corpus/* "$out/corpus/"
echo "fuzz: running for ${seconds} s"
"$out/scene_fuzz" -max_total_time="$seconds" -max_len=16384 -timeout=20 -rss_limit_mb=2048 \
  -artifact_prefix="$out/artifacts/" -print_final_stats=1 "$out/corpus" 2>&1 | tail -n 12
echo "fuzz: no crash in ${seconds} s"
