#!/usr/bin/env bash
# Runs the libFuzzer targets of a fuzzing build (cmake --preset fuzz; README.md, section Fuzzing)
# for SECONDS each, one after the other, and fails if any of them finds a crash, a sanitizer
# report, a leak, an input slower than 10 s or one needing more than 2 GB.
#   scripts/run_fuzzers.sh BUILD_DIR SECONDS [FUZZER...]    (default: all five)
# Extra libFuzzer flags come from FUZZ_FLAGS (e.g. FUZZ_FLAGS="-jobs=8 -workers=8").
# Inputs that found new coverage accumulate in BUILD_DIR/fuzz-corpus/FUZZER across runs, beside
# the seeds (BUILD_DIR/fuzz-seeds/FUZZER, refreshed every run); a failing input is written to
# BUILD_DIR/fuzz-artifacts/ and can be replayed with `BUILD_DIR/tests/fuzz/FUZZER FILE`.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS [scene_fuzzer|ply_fuzzer|obj_fuzzer|gltf_fuzzer|light_mesh_cache_fuzzer ...]" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
fuzzers=("$@")
[ ${#fuzzers[@]} -gt 0 ] || fuzzers=(scene_fuzzer ply_fuzzer obj_fuzzer gltf_fuzzer light_mesh_cache_fuzzer)
corpus="$root/tests/fuzz/corpus"

seeds_for() {
  local dir="$build/fuzz-seeds/$1"
  rm -rf "$dir" && mkdir -p "$dir"
  case $1 in
    # Not scenes/models: the real model it loads takes a second per input.
    scene_fuzzer) find "$root/scenes/paper" "$root/scenes/instancing" "$corpus/scene" -name '*.json' \
                    -exec cp {} "$dir/" \; ;;
    ply_fuzzer) cp "$corpus"/ply/*.ply "$dir/" ;;
    obj_fuzzer) cp "$corpus"/obj/* "$dir/" ;;
    gltf_fuzzer) cp "$corpus"/gltf/* "$dir/" ;;
    light_mesh_cache_fuzzer) "$build/tests/fuzz/make_cache_seeds" "$dir" ;;
    *) echo "unknown fuzzer $1" >&2; exit 2 ;;
  esac
  echo "$dir"
}

mkdir -p "$build/fuzz-artifacts"
status=0
for fuzzer in "${fuzzers[@]}"; do
  seeds=$(seeds_for "$fuzzer")
  mkdir -p "$build/fuzz-corpus/$fuzzer"
  echo "== $fuzzer: $seconds s"
  dict=()
  [ -f "$root/tests/fuzz/$fuzzer.dict" ] && dict=("-dict=$root/tests/fuzz/$fuzzer.dict")
  # shellcheck disable=SC2086  # FUZZ_FLAGS is a list of flags
  if ! "$build/tests/fuzz/$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$fuzzer-" "${dict[@]}" \
      ${FUZZ_FLAGS:-} "$build/fuzz-corpus/$fuzzer" "$seeds" 2>"$build/fuzz-artifacts/$fuzzer.log"; then
    tail -n 60 "$build/fuzz-artifacts/$fuzzer.log"
    echo "FAILED: $fuzzer (log: $build/fuzz-artifacts/$fuzzer.log)"
    status=1
  else
    grep -E '^stat::(number_of_executed_units|peak_rss_mb)|cov:' "$build/fuzz-artifacts/$fuzzer.log" | tail -n 3
  fi
done
exit $status
