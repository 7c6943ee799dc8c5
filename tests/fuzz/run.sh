#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Bounded fuzz job: libFuzzer (clang, with AddressSanitizer and UBSan) over the three readers
# of untrusted input, each seeded with its corpus, FUZZ_SECONDS in all (default 60) split
# between them (scene reader and World's validation 1/2, checkpoint reader 1/3, protocol
# reader 1/6, by how much code each reaches):
#   scene_fuzz       tests/fuzz/corpus/*.json            regressions in tests/fuzz/regressions/
#   checkpoint_fuzz  tests/fuzz/corpus/checkpoint/       regressions in tests/fuzz/regressions/checkpoint/
#   protocol_fuzz    tests/fuzz/corpus/protocol/         regressions in tests/fuzz/regressions/protocol/
# A crash fails the job; copy the reported crash-* file into the target's regressions folder
# so that its *_fuzz_regressions test replays it from then on.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${FUZZ_SECONDS:-60}
out=${FUZZ_BUILD_DIR:-$root/build-fuzz}
cxx=$(command -v clang++-14 || command -v clang++)
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -ffp-contract=off
       -I "$root/libdda/include" -I /usr/include/eigen3)
mkdir -p "$out/artifacts"
# The engine once, as objects shared by the three targets.
objs=()
for src in "$root"/libdda/src/*.cpp "$root"/libdda/src/solver/*.cpp; do
  obj="$out/obj/$(basename "${src%.cpp}").o"
  objs+=("$obj")
  if [ ! -f "$obj" ] || [ -n "$(find "$root/libdda" -newer "$obj" -name '*.[ch]*' | head -1)" ]; then
    mkdir -p "$out/obj"
    "$cxx" "${flags[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}" -c "$src" -o "$obj"
  fi
done
failed=0
run_target() {  # name, corpus dir, share of the seconds (percent), max input length
  local name=$1 corpus=$2 share=$3 max_len=$4
  local exe="$out/$name" secs=$(( seconds * share / 100 ))
  [ "$secs" -ge 1 ] || secs=1
  if [ ! -x "$exe" ] || [ -n "$(find "$root/libdda" "$root/tests/fuzz" -newer "$exe" -name '*.[ch]*' | head -1)" ]; then
    echo "fuzz: building $name with $cxx"
    "$cxx" "${flags[@]}" "$root/tests/fuzz/$name.cpp" "${objs[@]}" -o "$exe"
  fi
  mkdir -p "$out/corpus/$name"
  find "$corpus" -maxdepth 1 -type f -exec cp {} "$out/corpus/$name/" \;
  echo "fuzz: running $name for ${secs} s"
  if ! "$exe" -max_total_time="$secs" -max_len="$max_len" -timeout=20 -rss_limit_mb=2048 \
      -artifact_prefix="$out/artifacts/$name-" -print_final_stats=1 "$out/corpus/$name" > "$out/$name.log" 2>&1; then
    echo "fuzz: $name FOUND A CRASH (artifacts in $out/artifacts/$name-*)"
    failed=1
  fi
  tail -n 12 "$out/$name.log"
}
run_target scene_fuzz "$root/tests/fuzz/corpus" 50 16384
run_target checkpoint_fuzz "$root/tests/fuzz/corpus/checkpoint" 34 16384
run_target protocol_fuzz "$root/tests/fuzz/corpus/protocol" 16 4096
[ "$failed" -eq 0 ] || exit 1
echo "fuzz: no crash in ${seconds} s"
