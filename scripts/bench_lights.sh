#!/usr/bin/env bash
# Benchmark (not a test): RRTA against LMM on the paper scene as the number of point lights
# grows (n x n lights over the 4x4 patch, total intensity 120), total time with preprocessing,
# and LMM's error against the RRTA image. One run, same machine, methods interleaved per count.
# Usage: scripts/bench_lights.sh [WxH] [STEP] [GRID_SIDES...]   (defaults 1280x720 0.15 1 2 4 8 16)
# SHADOWS=refracted [WEIGHT=physical] compares both methods with refracted shadow paths.
# PSI_WEIGHT=mean: LMM with the paper's plain mean (the tables in docs/results/notes.md measured
# before the smooth weight became the default).
set -euo pipefail
cd "$(dirname "$0")/.."
res=${1:-1280x720}
step=${2:-0.15}
shift $(( $# > 2 ? 2 : $# )) || true
sides=("$@")
[ ${#sides[@]} -eq 0 ] && sides=(1 2 4 8 16)
shadows=${SHADOWS:-straight}
weight=${WEIGHT:-paper}
flags=(--shadows "$shadows" --caustic-weight "$weight")
psi_weight=${PSI_WEIGHT:-smooth}
out=out/bench_lights_${shadows}_${weight}
mkdir -p "$out"
python3 scenes/paper/make_many_light_scenes.py "$out" "${sides[@]}" >/dev/null
lmm=build/lmm
total() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); p=d['phases']; print(p['bvh_build_s']+p['preprocess_s']+p['render_s'])" "$1"; }
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['error'][sys.argv[2]])" "$1" "$2"; }
printf "%-7s %-10s %-10s %-9s %-9s %-8s\n" lights rrta_s lmm_s speedup rmse psnr_db
for n in "${sides[@]}"; do
  count=$((n * n))
  scene="$out/spheres_${count}_lights.json"
  "$lmm" render "$scene" --res "$res" -q "${flags[@]}" -o "$out/rrta_$count.exr" \
    --stats-json "$out/rrta_$count.json"
  "$lmm" render "$scene" --res "$res" -q "${flags[@]}" --method lmm --step "$step" --psi-weight "$psi_weight" -o "$out/lmm_$count.exr" \
    --stats-json "$out/lmm_$count.json" --reference "$out/rrta_$count.exr"
  r=$(total "$out/rrta_$count.json"); l=$(total "$out/lmm_$count.json")
  printf "%-7s %-10.3f %-10.3f %-9.2f %-9.5f %-8.2f\n" "$count" "$r" "$l" \
    "$(python3 -c "print($r/$l)")" "$(field "$out/lmm_$count.json" rmse)" "$(field "$out/lmm_$count.json" psnr_db)"
done
