#!/usr/bin/env bash
# Checks that two builds render the same pixels (a refactoring's before/after): `lmm figures` and
# the paper scenes in all four modes (RRTA / LMM, straight / refracted shadows), each build with
# the scenes of its own checkout (a scene format may change between them), then `lmm compare`
# on every pair. Prints one line per image and exits 1 unless every RMSE is 0.
# Usage: scripts/same_images.sh OLD_CHECKOUT NEW_CHECKOUT [WxH] [OUT_DIR]
#   (each checkout's binary is CHECKOUT/build/lmm; default 320x240, a temporary folder)
set -euo pipefail
old=$1 new=$2 res=${3:-320x240}
out=${4:-$(mktemp -d)}
mkdir -p "$out/old" "$out/new"
for which in old new; do
  checkout=$old; [ "$which" = new ] && checkout=$new
  "$checkout/build/lmm" figures --scenes "$checkout/scenes/paper" --res "$res" \
    -o "$out/$which/figures" > /dev/null
  for scene in spheres three_spheres glass_mesh spheres_64_lights; do
    for method in rrta lmm; do
      for shadows in straight refracted; do
        "$checkout/build/lmm" render "$checkout/scenes/paper/$scene.json" --res "$res" -q \
          --method "$method" --shadows "$shadows" -o "$out/$which/$scene-$method-$shadows.exr"
      done
    done
  done
done
differing=0 count=0
while IFS= read -r image; do
  name=${image#"$out/old/"}
  rmse=$("$new/build/lmm" compare "$image" "$out/new/$name" --json |
    sed -n 's/^ *"rmse": *\([^,]*\),*/\1/p')
  count=$((count + 1))
  printf '%-60s rmse %s\n' "$name" "$rmse"
  case $rmse in 0 | 0.0) ;; *) differing=$((differing + 1)) ;; esac
done < <(find "$out/old" -name '*.exr' | sort)
echo "$count images, $differing differ (outputs in $out)"
[ "$count" -gt 0 ] && [ "$differing" -eq 0 ]
