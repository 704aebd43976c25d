#!/usr/bin/env bash
# End-to-end checks of the lmm binary's outputs and habits: progress lines, --crop, --pixel,
# "did you mean", and models rendered directly on their stage.
# Env: LMM (the binary), LMM_SOURCE_DIR (the repository).
set -u
source "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"

# 12. Progress: plain lines when stderr is no terminal, at most ~12 per phase; -q and
# --no-progress print none.
"$LMM" render "$scenes/paper/spheres.json" --method lmm --lattice-points view --step 0.1 \
  --res 480x360 --spp 4 -o out/prog.exr 2>prog.txt >/dev/null
most=$(grep -Eo '^[a-z ]+ +[0-9]+% \(' prog.txt | sed -E 's/ +[0-9]+% \($//' | sort | uniq -c | sort -rn | head -1 | awk '{print $1}')
if ! grep -q $'\r' prog.txt && grep -q '^render 100% (690/690) ' prog.txt &&
   grep -q '^bvh 100% ' prog.txt && grep -q '^view pass 100% ' prog.txt &&
   grep -q '^light mesh 100% ' prog.txt && grep -q '^write 100% ' prog.txt &&
   [ -n "$most" ] && [ "$most" -le 12 ]; then
  ok "a non-terminal render prints plain progress lines, at most 12 per phase ($most)"
else
  fail "plain progress ($most lines in a phase): $(cat prog.txt)"
fi
quiet=$("$LMM" render "$scenes/paper/spheres.json" --res 32x24 -o out/np.exr --no-progress 2>&1 >/dev/null)
if [ -z "$quiet" ] && [ -z "$("$LMM" render "$scenes/paper/spheres.json" --res 32x24 -o out/q.exr -q 2>&1)" ]; then
  ok "--no-progress and -q print no progress"
else
  fail "--no-progress / -q: $quiet"
fi

# 13. --crop: the window's pixels of the whole render, in an EXR whose data window sits in the
# whole display window; the same scene hash; a PNG preview of just the crop.
"$LMM" render "$scenes/paper/spheres.json" --res 96x72 --spp 2 -o out/full.exr -q
"$LMM" render "$scenes/paper/spheres.json" --res 96x72 --spp 2 --crop 0.25,0.75,0.1,0.6 \
  -o out/crop.exr -q
oiiotool out/full.exr --cut 48x36+24+8 -o out/cut.exr
info=$(oiiotool --info -v out/crop.exr)
hash_of() { oiiotool --info -v "$1" | grep 'lmm:scene_hash' | sed -E 's/.*"(.*)"/\1/'; }
if printf '%s' "$info" | grep -q '48 x   36' && printf '%s' "$info" | grep -q 'pixel data origin: x=24, y=8' &&
   printf '%s' "$info" | grep -q 'full/display size: 96 x 72' &&
   "$LMM" compare out/cut.exr out/crop.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]' &&
   oiiotool --info out/crop.png | grep -q '48 x   36' &&
   [ -n "$(hash_of out/crop.exr)" ] && [ "$(hash_of out/crop.exr)" = "$(hash_of out/full.exr)" ]; then
  ok "--crop writes the whole render's window with its data window and the same scene hash"
else
  fail "--crop: $info $("$LMM" compare out/cut.exr out/crop.exr)"
fi
"$LMM" render "$scenes/paper/spheres.json" --res 96x72 --spp 2 -D lights.0.intensity=100 \
  --crop 0.25,0.75,0.1,0.6 -o out/crop2.exr -q
if [ "$(hash_of out/crop2.exr)" != "$(hash_of out/crop.exr)" ] &&
   oiiotool --info -v out/crop.exr | grep -Eq 'lmm:commit: "([0-9a-f]{40}(-dirty)?|unknown)"' &&
   oiiotool --info -v out/full.exr | grep -q 'channel list: R, G, B, A'; then
  ok "an override changes the scene hash; EXRs carry lmm:commit and an alpha channel"
else
  fail "scene hash / commit / alpha: $(oiiotool --info -v out/crop2.exr | grep -E 'lmm:|channel')"
fi
"$LMM" render "$scenes/paper/spheres.json" --res 96x72 --spp 2 --crop 0.25,0.75,0.1,0.6 \
  -o out/crop3.exr --reference out/full.exr --stats-json crop_ref.json -q
# A crop as wide as the image, too.
"$LMM" render "$scenes/paper/spheres.json" --res 96x72 --spp 2 --crop 0,1,0.5,1 \
  -o out/crop5.exr --reference out/full.exr --stats-json crop_wide.json -q
if grep -Eq '"rmse": *0(\.0)?[,}]?$' crop_ref.json && grep -q '"crop": "\[24, 72) x \[8, 44)"' crop_ref.json &&
   grep -Eq '"rmse": *0(\.0)?[,}]?$' crop_wide.json; then
  ok "a crop is compared with the window of a whole-image --reference"
else
  fail "crop against a whole reference: $(head -c 400 crop_ref.json)"
fi
"$LMM" render "$scenes/paper/spheres.json" -o out/c.exr --res 80x60 -q
expect_error "--reference of neither size" "--reference 'out/c\.exr' is 80x60, the render 96x72 \(its crop 48x36\)" -- "$LMM" render "$scenes/paper/spheres.json" --res 96x72 --crop 0.25,0.75,0.1,0.6 --reference out/c.exr -o out/crop4.exr -q
expect_error "--crop out of order" "--crop 0.5,0.2,0,1: needs x0 < x1 and y0 < y1" -- "$LMM" render "$scenes/paper/spheres.json" --crop 0.5,0.2,0,1 -q
expect_error "--crop out of [0, 1]" "every bound must be in \[0, 1\], found 1.5" -- "$LMM" render "$scenes/paper/spheres.json" --crop 0,1.5,0,1 -q
expect_error "--crop of no pixel" "holds no pixel of the 100x100 image \(pixels \[51, 51\)" -- "$LMM" render "$scenes/paper/spheres.json" --res 100x100 --crop 0.501,0.505,0,1 -q
expect_error "--crop malformed" "--crop expects x0,x1,y0,y1" -- "$LMM" render "$scenes/paper/spheres.json" --crop 0,1,0 -q

# 14. --pixel: the pixel's Whitted tree on stdout, no image. (19, 36) of 80x60 is floor in the
# opaque sphere's shadow.
tree=$("$LMM" render "$scenes/paper/spheres.json" --res 80x60 --pixel 19,36 -o out/px.exr 2>/dev/null)
if printf '%s\n' "$tree" | grep -q '^pixel (19, 36) of 80x60, rrta' &&
   printf '%s\n' "$tree" | sed -n 3p | grep -q 'material "floor"' &&
   printf '%s\n' "$tree" | sed -n 5p | grep -Eq '^  light 0 at \(0, 10, 4\): Q \(0\.[0-9]+, .* visibility 0 -> \(0, 0, 0\)' &&
   [ ! -e out/px.exr ]; then
  ok "--pixel prints the pixel's tree: a floor hit in shadow, visibility 0"
else
  fail "--pixel: $tree"
fi
tree=$("$LMM" render "$scenes/paper/spheres.json" --res 80x60 --pixel 19,36 --method lmm --step 0.3 2>/dev/null)
if printf '%s\n' "$tree" | grep -Eq 'light mesh: m = [1-9]' &&
   printf '%s\n' "$tree" | sed -n 5p | grep -q 'visibility 0 interpolated 0\.'; then
  ok "--pixel with LMM shows the interpolated value beside the exact visibility"
else
  fail "--pixel lmm: $tree"
fi
expect_error "--pixel outside the image" "--pixel 900,1: outside the 80x60 image" -- "$LMM" render "$scenes/paper/spheres.json" --res 80x60 --pixel 900,1
expect_error "--pixel malformed" "--pixel expects x,y" -- "$LMM" render "$scenes/paper/spheres.json" --pixel 5

# 15. Habits: did you mean, --threads above the cores, --reference checked before the load.
expect_error "misspelt subcommand" "unknown command 'rendr' \(did you mean 'render'\?\)" -- "$LMM" rendr "$scenes/paper/spheres.json"
expect_error "misspelt flag" "--resx.* \(did you mean '--res'\?\)" -- "$LMM" render "$scenes/paper/spheres.json" --resx 10x10
expect_error "misspelt flag of compare" "\(did you mean '--fail-above'\?\)" -- "$LMM" compare out/a.exr out/b.exr --fail-abov 1
threads=$("$LMM" render "$scenes/paper/spheres.json" --res 16x12 -o out/th.exr --threads 4096 --no-progress 2>&1 >/dev/null)
if printf '%s' "$threads" | grep -q "warning: --threads 4096 is more than the [0-9]* cores of this machine"; then
  ok "--threads above the core count warns"
else
  fail "--threads warning: $threads"
fi
echo "not an exr" > not.exr
expect_error "unreadable --reference, before the scene is read" "cannot read 'not\.exr'" -- "$LMM" render nowhere.json --reference not.exr -q

# 12. Models render directly on their stage: PLY to a real PNG, STL, glTF; `lmm scene` writes
# the JSON of that stage, which renders the same image; --no-floor; the LMM step "auto".
png_magic() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
ply="$scenes/instancing/sphere.ply"
"$LMM" render "$ply" -o out/s.png --res 64x48 --stats-json s.json 2>ply_warn.txt >/dev/null
if png_magic out/s.png && grep -q "the model has no materials" ply_warn.txt; then
  ok "a PLY renders directly to a PNG, warning it has no materials"
else
  fail "a PLY renders directly to a PNG: $(cat ply_warn.txt)"
fi
"$LMM" render "$ply" -o out/s_bare.exr --res 64x48 -q --no-floor --stats-json bare.json
if grep -Eq '"triangles": *1260' s.json && grep -Eq '"triangles": *1258' bare.json; then
  ok "--no-floor leaves the floor's two triangles out"
else
  fail "--no-floor: $(grep triangles s.json bare.json)"
fi
"$LMM" scene "$ply" > staged.json 2>/dev/null
"$LMM" render staged.json -o out/staged.exr --res 64x48 -q
"$LMM" render "$ply" -o out/direct.exr --res 64x48 -q
if "$LMM" compare out/staged.exr out/direct.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "lmm scene writes the scene that direct rendering renders (rmse 0)"
else
  fail "lmm scene round trip: $("$LMM" compare out/staged.exr out/direct.exr)"
fi
"$LMM" render "$ply" -o out/s_lmm.exr --res 64x48 -q --method lmm --stats-json lmm.json
if grep -Eq '"step_source": *"auto"' lmm.json; then
  ok "direct models use the auto LMM step, recorded in the stats"
else
  fail "auto step in the stats: $(grep -o '"step[^,]*' lmm.json)"
fi
printf 'solid tri\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid tri\n' > tri.stl
"$LMM" render tri.stl -o out/tri.png --res 64x48 -q && png_magic out/tri.png && ok "an ascii STL renders directly" || fail "an ascii STL renders directly"
printf 'solid tri\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 x\n' > bad.stl
expect_error "a bad STL names its line" 'bad\.stl:5:12: error: ascii STL: expected a number' -- "$LMM" render bad.stl -q
engine=/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
if [ -f "$engine" ]; then
  "$LMM" render "$engine" -o out/e.exr --res 64x64 -q && [ -s out/e.png ] && ok "a GLB renders directly" || fail "a GLB renders directly"
  "$LMM" scene "$engine" -q > engine.json && "$LMM" render engine.json -o out/e_scene.exr --res 64x64 -q
  if "$LMM" compare out/e_scene.exr out/e.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
    ok "lmm scene of a GLB (its camera, instances) renders the direct image"
  else
    fail "lmm scene of a GLB: $("$LMM" compare out/e_scene.exr out/e.exr)"
  fi
fi
# A flat model whose plane holds the eye, and a scene without light, each get one warning.
printf 'v 0 0 0\nv 0 1 0\nv 0 1 1\nv 0 0 1\nf 1 2 3 4\n' > flat.obj
"$LMM" render flat.obj -o out/flat.exr --res 32x24 --no-floor 2>flat_warn.txt >/dev/null
[ "$(grep -c "seen edge-on" flat_warn.txt)" -eq 1 ] && ok "a flat model seen edge-on is warned about" || fail "edge-on warning: $(cat flat_warn.txt)"
"$LMM" render "$ply" -o out/dark.exr --res 32x24 -D lights.0.intensity=0 -D 'render.ambient=[0,0,0]' 2>dark_warn.txt >/dev/null
[ "$(grep -c "the image is black" dark_warn.txt)" -eq 1 ] && ok "a black image is warned about" || fail "black image warning: $(cat dark_warn.txt)"
"$LMM" render "$ply" -o out/lit.exr --res 32x24 2>lit_warn.txt >/dev/null
! grep -q "black\|edge-on" lit_warn.txt && ok "a lit model gets neither warning" || fail "spurious warning: $(cat lit_warn.txt)"

# 16. lmm merge: four crops of an LMM render make the whole render (RMSE 0); overlapping or
# missing parts and parts of another scene are refused, naming them.
for crop in 0,0.5,0,0.5 0.5,1,0,0.5 0,0.5,0.5,1 0.5,1,0.5,1; do
  "$LMM" render "$scenes/paper/spheres.json" --res 97x61 --spp 2 --method lmm --crop "$crop" \
    -o "out/part_$crop.exr" -q
done
"$LMM" render "$scenes/paper/spheres.json" --res 97x61 --spp 2 --method lmm -o out/whole.exr -q
if "$LMM" merge out/part_*.exr -o out/merged.exr -q &&
   "$LMM" compare out/merged.exr out/whole.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]' &&
   oiiotool --info -v out/merged.exr | grep -q 'lmm:merged_parts: 4'; then
  ok "lmm merge of four crops equals the whole render"
else
  fail "lmm merge: $("$LMM" compare out/merged.exr out/whole.exr 2>&1)"
fi
expect_error "merge of overlapping parts" "part_0,0\.5,0,0\.5\.exr \[0, 49\) x \[0, 31\) and .*part_0,0\.5,0,0\.5\.exr .* overlap" -- \
  "$LMM" merge out/part_*.exr "out/part_0,0.5,0,0.5.exr" -o out/m2.exr
expect_error "merge with a part missing" "the parts leave pixel 0, 31 of the 97x61 image uncovered" -- \
  "$LMM" merge "out/part_0,0.5,0,0.5.exr" "out/part_0.5,1,0,0.5.exr" -o out/m3.exr
"$LMM" render "$scenes/paper/spheres.json" --res 97x61 --spp 2 --method lmm --crop 0,0.5,0,0.5 \
  -D lights.0.intensity=50 -o out/other.exr -q
expect_error "merge of parts of other scenes" "has scene hash [0-9a-f]+, .* has [0-9a-f]+: parts of different scenes" -- \
  "$LMM" merge out/other.exr "out/part_0.5,1,0,0.5.exr" "out/part_0,0.5,0.5,1.exr" "out/part_0.5,1,0.5,1.exr" -o out/m4.exr
[ ! -e out/m2.exr ] && [ ! -e out/m3.exr ] && [ ! -e out/m4.exr ] && ok "a refused merge writes nothing" || fail "a refused merge left a file"

# 17. scripts/slurm/crops_array.sbatch's tasks, run here as Slurm runs them (SLURM_ARRAY_TASK_ID
# set), cut the image into crops that merge into the whole render.
for task in 0 1 2 3 4 5 6 7 8; do
  SLURM_ARRAY_TASK_ID=$task SCENE="$scenes/paper/spheres.json" TILES=3 OUT=farm LMM="$LMM" \
    ARGS="--res 97x61 --spp 2 --method lmm" bash "$LMM_SOURCE_DIR/scripts/slurm/crops_array.sbatch"
done
if "$LMM" merge farm/part_*.exr -o farm/whole.exr -q &&
   "$LMM" compare farm/whole.exr out/whole.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "the Slurm array's nine crops merge into the whole render"
else
  fail "Slurm array crops: $(ls farm)"
fi

finish
