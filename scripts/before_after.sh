#!/usr/bin/env bash
# Times two lmm binaries (e.g. before and after a change) on the same scenes in one run, the
# binaries interleaved, and prints BVH + preprocess + render seconds per method, each LMM image's
# RMSE against its RRTA, and whether the new LMM image is the old one.
# Usage: scripts/before_after.sh OLD_LMM NEW_LMM SCENE.json WxH STEP [more lmm render flags]
set -euo pipefail
old=$1 new=$2 scene=$3 res=$4 step=$5
shift 5
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
seconds() {  # total of the phases from a --stats-json file
  python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["phases"]; print("%.3f" % (p["bvh_build_s"]+p["preprocess_s"]+p["render_s"]))' "$1"
}
for method in rrta lmm; do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    "$bin" render "$scene" --res "$res" --method "$method" --step "$step" -q "$@" \
      -o "$dir/$which-$method.exr" --stats-json "$dir/$which-$method.json"
    echo "$which $method $(seconds "$dir/$which-$method.json") s"
  done
done
echo "new LMM against new RRTA: $("$new" compare "$dir/new-lmm.exr" "$dir/new-rrta.exr" | grep -E "^RMSE")"
echo "old LMM against old RRTA: $("$new" compare "$dir/old-lmm.exr" "$dir/old-rrta.exr" | grep -E "^RMSE")"
# A pure speed change leaves LMM's image as it was: "identical", or its RMSE.
echo "new LMM against old LMM: $("$new" compare "$dir/new-lmm.exr" "$dir/old-lmm.exr" |
  grep -E "identical|^RMSE" | head -1)"
