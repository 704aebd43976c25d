#!/usr/bin/env bash
# End-to-end checks of the lmm binary: outputs, exit codes and error messages (the newer output
# and model checks are in cli_outputs_test.sh).
# Env: LMM (the binary), LMM_SOURCE_DIR (the repository).
set -u
source "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"

# 1. Renders the paper scene to EXR + PNG.
if "$LMM" render "$scenes/paper/spheres.json" -o out/a.exr --res 160x120 -q --stats-json a.json &&
   [ -s out/a.exr ] && [ -s out/a.png ] && grep -q '"render_s"' a.json; then
  ok "render writes EXR, PNG preview and stats JSON"
else
  fail "render writes EXR, PNG preview and stats JSON"
fi

# 2. --threads 1 and the default give the same pixels.
"$LMM" render "$scenes/paper/spheres.json" -o out/b.exr --res 160x120 -q --threads 1
if "$LMM" compare out/a.exr out/b.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "threads 1 == default (compare rmse 0)"
else
  fail "threads 1 == default: $("$LMM" compare out/a.exr out/b.exr)"
fi

# 3. compare exits 1 on a size mismatch.
"$LMM" render "$scenes/paper/spheres.json" -o out/c.exr --res 80x60 -q
"$LMM" compare out/a.exr out/c.exr >/dev/null 2>&1
[ $? -eq 1 ] && ok "compare exits 1 on size mismatch" || fail "compare exits 1 on size mismatch"

# 3b. compare's verdict for scripts: exit 3 above --fail-above, 0 at or below it; --mask depth
# counts only the pixels where the reference's depth AOV records a hit (the paper scene's sky is
# black in both images, so the RMSE over the hits is the larger).
"$LMM" render "$scenes/paper/spheres.json" -o out/lm.exr --res 160x120 -q --method lmm --aov depth
"$LMM" compare out/lm.exr out/a.exr --fail-above 1e-9 >/dev/null 2>fa.txt
rc_above=$?
"$LMM" compare out/lm.exr out/a.exr --fail-above 10 >/dev/null 2>&1
rc_below=$?
"$LMM" render "$scenes/paper/spheres.json" -o out/ad.exr --res 160x120 -q --aov depth
json_number() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p"; }
all=$("$LMM" compare out/lm.exr out/ad.exr --json | json_number rmse)
hits=$("$LMM" compare out/lm.exr out/ad.exr --json --mask depth | json_number rmse)
kept=$("$LMM" compare out/lm.exr out/ad.exr --json --mask depth | json_number compared_pixels)
if [ $rc_above -eq 3 ] && grep -q "above --fail-above" fa.txt && [ $rc_below -eq 0 ] &&
   [ -n "$kept" ] && [ "$kept" -gt 0 ] && [ "$kept" -lt 19200 ] &&
   awk -v a="$all" -v h="$hits" 'BEGIN { exit !(h > a) }'; then
  ok "compare --fail-above exits 3 above the threshold; --mask depth keeps the hits"
else
  fail "compare --fail-above / --mask: rc $rc_above/$rc_below, rmse $all vs masked $hits ($kept px), $(cat fa.txt)"
fi
expect_error "compare --mask depth without a depth AOV" "has no depth AOV" -- "$LMM" compare out/lm.exr out/a.exr --mask depth

# 3c. The output's format by extension: .png alone, .hdr/.tif float with a preview, --no-preview,
# and an unknown extension refused before any rendering.
mkdir -p fmt
"$LMM" render "$scenes/paper/spheres.json" --res 40x30 -q -o fmt/only.png --tonemap filmic --exposure 1
"$LMM" render "$scenes/paper/spheres.json" --res 40x30 -q -o fmt/f.hdr
"$LMM" render "$scenes/paper/spheres.json" --res 40x30 -q -o fmt/f.tif --no-preview
if [ -s fmt/only.png ] && [ ! -e fmt/only.exr ] && [ -s fmt/f.hdr ] && [ -s fmt/f.png ] &&
   [ -s fmt/f.tif ] && [ ! -e fmt/f.tif.png ] && [ "$(ls fmt | grep -c '^f\.')" -eq 3 ] &&
   oiiotool --info fmt/f.tif | grep -q "float"; then
  ok "-o picks the format by extension; --no-preview"
else
  fail "-o by extension: $(ls fmt)"
fi
"$LMM" render "$scenes/paper/spheres.json" --res 40x30 -q -o fmt/meta.exr -D 'camera.fov=30' -D 'name=a b' --method lmm
if oiiotool --info -v fmt/meta.exr | grep -q "lmm:command_line: .*-D camera.fov=30 -D 'name=a b' --method lmm" &&
   oiiotool --info -v fmt/meta.exr | grep -q 'lmm:version: "lmm ' &&
   oiiotool --info -v fmt/meta.exr | grep -q 'worldToCamera: ' &&
   oiiotool --info -v fmt/meta.exr | grep -q 'worldToNDC: ' &&
   oiiotool --info -v fmt/meta.exr | grep -A3 'lmm:overrides' | grep -q 'integrator.method="lmm"'; then
  ok "the EXR records lmm's version, the command line (shell-quoted), the overrides and the camera matrices"
else
  fail "EXR provenance: $(oiiotool --info -v fmt/meta.exr | grep -E 'lmm:(command|version|overrides)' -A2)"
fi
expect_error "unknown output format" "unknown image format '.bmp'" -- "$LMM" render "$scenes/paper/spheres.json" -q -o fmt/x.bmp

# 3d. The many-light baseline: K shadow rays per shading point, recorded; refused with LMM.
if "$LMM" render "$scenes/paper/spheres_256_lights.json" --res 64x48 -q --light-samples 8 \
     -o out/ls.exr --stats-json ls.json && grep -q '"light_samples": 8' ls.json; then
  ok "--light-samples 8 renders the 256-light scene and is recorded"
else
  fail "--light-samples 8: $(head -c 300 ls.json 2>&1)"
fi
expect_error "--light-samples with LMM" "RRTA's many-light baseline" -- "$LMM" render "$scenes/paper/spheres.json" -q --res 16x12 --method lmm --light-samples 2 -o out/lsl.exr

# 4. -D overrides a scene value by its dotted path.
"$LMM" render "$scenes/paper/spheres.json" -o out/d.exr -q -D 'camera.resolution=[40,30]'
if oiiotool --info out/d.exr 2>/dev/null | grep -q "40 x   30\|40 x 30"; then
  ok "-D override applies"
else
  fail "-D override applies: $(oiiotool --info out/d.exr 2>&1)"
fi

# 5. An OBJ model renders directly.
obj=/usr/share/assimp/models/OBJ/WusonOBJ.obj
if [ -f "$obj" ]; then
  "$LMM" render "$obj" -o out/w.exr --res 64x48 -q && [ -s out/w.png ] && ok "OBJ renders directly" || fail "OBJ renders directly"
fi

# 6. Bad inputs: one line naming file:line:col, non-zero exit.
bad_scene unknown_key '{"format": 1, "camera": {"eye": [0,0,-5], "look_at": [0,0,0], "fvo": 40}}'
expect_error "unknown key" 'bad_unknown_key\.json:1:[0-9]+: .*fvo' -- "$LMM" render bad_unknown_key.json -q
bad_scene negative_radius '{"format": 1,
 "camera": {"eye": [0,0,-5], "look_at": [0,0,0]},
 "materials": {"m": {}},
 "shapes": [{"type": "sphere", "centre": [0,0,0], "radius": -1, "material": "m"}]}'
expect_error "negative radius" 'bad_negative_radius\.json:4:[0-9]+: .*radius' -- "$LMM" render bad_negative_radius.json -q
bad_scene syntax '{"format": 1, "camera": {"eye": [0,0,-5] "look_at": [0,0,0]}}'
expect_error "syntax error" 'bad_syntax\.json:1:[0-9]+: ' -- "$LMM" render bad_syntax.json -q
bad_scene missing_mesh '{"format": 1,
 "camera": {"eye": [0,0,-5], "look_at": [0,0,0]},
 "materials": {"m": {}},
 "shapes": [{"type": "mesh", "file": "nowhere.ply", "material": "m"}]}'
expect_error "missing mesh file" 'bad_missing_mesh\.json:4:[0-9]+: .*nowhere\.ply' -- "$LMM" render bad_missing_mesh.json -q
bad_scene wrong_type '{"format": 1, "camera": {"eye": [0,0,-5], "look_at": [0,0,0], "fov": "wide"}}'
expect_error "wrong type" 'bad_wrong_type\.json:1:[0-9]+: .*fov' -- "$LMM" render bad_wrong_type.json -q
bad_scene overflow '{"format": 1, "camera": {"eye": [0,0,1e999], "look_at": [0,0,0]}}'
expect_error "infinite number" 'bad_overflow\.json:1:[0-9]+: ' -- "$LMM" render bad_overflow.json -q
bad_scene degenerate_quad '{"format": 1,
 "camera": {"eye": [0,0,-5], "look_at": [0,0,0]},
 "materials": {"m": {}},
 "shapes": [{"type": "quad", "corner": [0,0,0], "edge1": [1,0,0], "edge2": [2,0,0], "material": "m"}]}'
expect_error "degenerate quad" 'bad_degenerate_quad\.json:4:[0-9]+: .*' -- "$LMM" render bad_degenerate_quad.json -q
expect_error "missing scene file" 'nowhere\.json' -- "$LMM" render nowhere.json -q
expect_error "unknown method" "unknown method 'magic'" -- "$LMM" render "$scenes/paper/spheres.json" --method magic -q
expect_error "bad --res" "--res" -- "$LMM" render "$scenes/paper/spheres.json" --res 10by10 -q
expect_error "--res beyond int is not wrapped" "resolution" -- "$LMM" render "$scenes/paper/spheres.json" --res 4294967360x48 -q

# 6b. What can fail after a render fails before it, naming the file; a device is no scene.
touch not_a_folder
expect_error "unwritable output" "cannot create the folder of 'not_a_folder/x\.exr'" -- "$LMM" render "$scenes/paper/spheres.json" --res 8x6 -o not_a_folder/x.exr -q
expect_error "unwritable stats" "cannot .*not_a_folder/s\.json" -- "$LMM" render "$scenes/paper/spheres.json" --res 8x6 -o out/ok.exr --stats-json not_a_folder/s.json -q
[ ! -e out/ok.exr ] && ok "no output is left by a render that failed its checks" || fail "a failed check left out/ok.exr"
"$LMM" render "$scenes/paper/spheres.json" --res 8x6 -o out/small.exr -q
expect_error "reference of another size" "--reference 'out/small\.exr' is 8x6, the render 16x12" -- "$LMM" render "$scenes/paper/spheres.json" --res 16x12 -o out/r16.exr --reference out/small.exr -q
expect_error "a device is no scene" "'/dev/zero' is not a regular file" -- "$LMM" render /dev/zero -q

# Intensities whose products overflow float are refused where they are given, before any render
# (the render's own check for non-finite pixels stays behind it).
expect_error "overflowing intensities" "lights.0.intensity=.*'intensity\[0\]' must be in \[0, 1e\+15\], found 1e300" -- "$LMM" render "$scenes/paper/spheres.json" --res 8x6 -o out/inf.exr -D 'lights.0.intensity=[1e300,1e300,1e300]' -q
[ ! -e out/inf.exr ] && ok "no EXR is written for an overflowing scene" || fail "out/inf.exr was written"

# 7. LMM renders with soft shadows, reports its error against RRTA, and reuses a light-mesh cache.
"$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.15 -o out/l1.exr --res 160x120 -q \
  --light-mesh-cache out/mesh.cache --stats-json l1.json --reference out/a.exr
"$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.15 -o out/l2.exr --res 80x60 -q \
  -D camera.fov=30 --light-mesh-cache out/mesh.cache --stats-json l2.json
"$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.15 -o out/l3.exr --res 160x120 -q \
  --light-mesh-cache out/mesh.cache --stats-json l3.json
if grep -q '"rmse"' l1.json && grep -q '"cache": "recomputed' l1.json && grep -q '"cache": "hit"' l2.json &&
   grep -q '"cache": "hit"' l3.json && "$LMM" compare out/l1.exr out/l3.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "light-mesh cache is written, reused with another camera, and gives the same image"
else
  fail "light-mesh cache reuse: $(grep cache l1.json l2.json l3.json)"
fi
"$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.3 -o out/l4.exr --res 40x30 -q \
  --light-mesh-cache out/mesh.cache --stats-json l4.json 2>/dev/null
"$LMM" render "$scenes/paper/three_spheres.json" --method lmm --step 0.3 -o out/l5.exr --res 40x30 -q \
  --light-mesh-cache out/mesh.cache --stats-json l5.json 2>/dev/null
if grep -q '"cache": "recomputed' l4.json && grep -q '"cache": "recomputed' l5.json; then
  ok "a cache from another step or scene is rejected and recomputed"
else
  fail "cache rejection: $(grep cache l4.json l5.json)"
fi
expect_error "radius factor below sqrt(3)/2" "radius_factor|radius factor" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --radius-factor 0.5 -q
expect_error "radius factor above 8" "'radius_factor' must be <= 8" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --radius-factor 1e6 -q
expect_error "step whose radius overflows" "step h = 1e\+300 is too large" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 1e300 -q
expect_error "step longer than the scene" "larger than the scene" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 100 -q
expect_error "light mesh above the memory limit" "would hold about .* lattice points .*--force" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 1e-4 --lattice-points all -q
# The header's counts against the file's size: refused at the count, before any allocation.
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n' > huge_count.ply
head -c 1000 /dev/zero >> huge_count.ply
bad_scene huge_count '{"format": 1, "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov": 40, "resolution": [8, 6]},
 "lights": [{"position": [0, 5, 0], "intensity": 1}], "materials": {"m": {"kd": 1}},
 "shapes": [{"type": "mesh", "file": "huge_count.ply", "material": "m"}]}'
out=$("$LMM" render bad_huge_count.json -q 2>&1 >/dev/null)
if [ $? -ne 0 ] && printf '%s' "$out" | grep -q "huge_count.ply:3:16: error: PLY element 'vertex' declares 100000000 items"; then
  ok "PLY header counts larger than the file are a located error"
else
  fail "PLY header counts larger than the file: $out"
fi
# Lattice keys count from the scene's centre: the paper scene 1e6 from the origin renders by LMM.
sed -e 's/"eye": \[0, 6, -12\]/"eye": [1000000, 6, -12]/' -e 's/"look_at": \[0, 1, 0\]/"look_at": [1000000, 1, 0]/' \
    -e 's/"position": \[0, 10, 4\]/"position": [1000000, 10, 4]/' -e 's/"min": \[-6, -0.5, -6\], "max": \[6, 0, 6\]/"min": [999994, -0.5, -6], "max": [1000006, 0, 6]/' \
    -e 's/"centre": \[-2, 1, 0\]/"centre": [999998, 1, 0]/' -e 's/"centre": \[2, 2, 0\]/"centre": [1000002, 2, 0]/' \
    "$scenes/paper/spheres.json" > far.json
if grep -q 999994 far.json && grep -q 1000002 far.json &&
   "$LMM" render far.json --method lmm --res 32x24 -q -o out/far.exr --stats-json far_stats.json &&
   grep -q '"needed_points"' far_stats.json; then
  ok "a scene 1e6 from the origin renders with LMM"
else
  fail "a scene 1e6 from the origin renders with LMM"
fi

warned=$("$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.3 --res 16x12 -o out/nc.exr \
  --light-mesh-cache not_a_folder/mesh.lmc 2>&1 >/dev/null)
if [ $? -eq 0 ] && printf '%s' "$warned" | grep -q "warning: the light mesh was not cached: .*not_a_folder/mesh.lmc"; then
  ok "a cache that cannot be written is a warning on stderr, and the render goes on"
else
  fail "unwritable cache: $warned"
fi

# 8. Refracted shadow paths: both methods, the path statistics, and bad values.
"$LMM" render "$scenes/paper/spheres.json" --shadows refracted -o out/r1.exr --res 80x60 -q \
  --stats-json r1.json
"$LMM" render "$scenes/paper/spheres.json" --shadows refracted --method lmm --step 0.3 \
  --caustic-weight physical -o out/r2.exr --res 80x60 -q --stats-json r2.json
if grep -q '"paths_per_query"' r1.json && grep -q '"exact_sphere_paths"' r1.json &&
   grep -q '"caustic_weight": "physical"' r2.json && grep -q '"lattice"' r2.json; then
  ok "refracted shadows in RRTA and LMM report their path search"
else
  fail "refracted shadows: $(head -c 400 r1.json) $(head -c 400 r2.json)"
fi
expect_error "unknown caustic weight" "caustic weight 'bogus'" -- "$LMM" render "$scenes/paper/spheres.json" --shadows refracted --caustic-weight bogus -q
expect_error "unknown shadow mode" "shadow mode 'bent'" -- "$LMM" render "$scenes/paper/spheres.json" --shadows bent -q
expect_error "max crossings out of range" "max.crossings' must be in \\[1, 64\\]" -- "$LMM" render "$scenes/paper/spheres.json" --shadows refracted --max-crossings 0 -q
expect_error "max path seeds out of range" "max.seeds' must be in \\[0, 1000000\\]" -- "$LMM" render "$scenes/paper/spheres.json" --shadows refracted --max-path-seeds -1 -q
# A grid far beyond any memory is refused by its range before anything is estimated or traced.
expect_error "path grid out of range" "path.grid' must be in \\[2, 4096\\], found 65536" -- "$LMM" render "$scenes/paper/spheres.json" --shadows refracted --path-grid 65536 -q
# Queries cut at the seed budget: one warning on stderr for the whole render, and the count in
# the stats.
warned=$("$LMM" render "$scenes/paper/spheres.json" --shadows refracted --wavefront-spheres \
           --path-grid 32 --max-path-seeds 1 --res 40x30 -o out/cut.exr --stats-json cut.json \
           --no-progress 2>&1 >/dev/null)
if [ $? -eq 0 ] && [ "$(printf '%s\n' "$warned" | grep -c "queries were cut short at --max-path-seeds 1 ")" -eq 1 ] &&
   grep -Eq '"truncated_queries": [1-9]' cut.json; then
  ok "queries cut at the seed budget are one warning on stderr and counted in the stats"
else
  fail "seed budget: $warned"
fi
expect_error "unknown lmm directions" "LMM directions 'sideways'" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --shadows refracted --lmm-directions sideways -q
expect_error "unknown Psi weight" "Psi weight 'gaussian'" -- "$LMM" render "$scenes/paper/spheres.json" --method lmm --psi-weight gaussian -q
# Psi's weight: smooth by default (the same image as --psi-weight smooth), the paper's mean on
# request, each recorded in the summary, and the two images differ.
if "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.3 --res 80x60 -q -o out/pd.exr \
     --stats-json pd.json &&
   "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.3 --res 80x60 -q -o out/ps.exr \
     --psi-weight smooth --stats-json ps.json &&
   "$LMM" render "$scenes/paper/spheres.json" --method lmm --step 0.3 --res 80x60 -q -o out/pm.exr \
     --psi-weight mean --stats-json pm.json &&
   grep -q '"psi_weight": "smooth"' pd.json && grep -q '"psi_weight": "smooth"' ps.json &&
   grep -q '"psi_weight": "mean"' pm.json &&
   "$LMM" compare out/pd.exr out/ps.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]' &&
   ! "$LMM" compare out/pm.exr out/ps.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "--psi-weight: smooth by default, mean on request, recorded, different images"
else
  fail "--psi-weight: $(head -c 300 pd.json) $(head -c 300 pm.json)"
fi
# `lmm figures` reproduces the paper, whose formula (5) is the plain mean: figure 3's LMM render
# is the image of --psi-weight mean, not of the default.
if "$LMM" figures --scenes "$scenes/paper" --only 3 --res 40x30 -o fig > /dev/null &&
   "$LMM" render "$scenes/paper/spheres.json" --method lmm --psi-weight mean --res 40x30 -q \
     -o out/fm.exr &&
   "$LMM" compare fig/spheres_lmm_straight_h0.15_kl1.5.exr out/fm.exr --json |
     grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "figures render LMM with the paper's mean"
else
  fail "figures render LMM with the paper's mean"
fi

# 8b. The instancing example renders, its summary naming the stored triangles beside the rendered.
if "$LMM" render "$scenes/instancing/sphere_grid.json" -o out/i.exr --res 80x45 -q --stats-json i.json &&
   grep -q '"triangles": 61654' i.json && grep -q '"stored_triangles": 1270' i.json &&
   grep -q '"instances": 49' i.json; then
  ok "instanced example renders and counts rendered and stored triangles"
else
  fail "instanced example: $(head -c 600 i.json)"
fi
cp "$scenes/instancing/sphere.ply" .
bad_scene empty_instances '{"format": 1,
 "camera": {"eye": [0,0,-5], "look_at": [0,0,0]},
 "materials": {"m": {}},
 "shapes": [{"type": "instances", "file": "sphere.ply", "material": "m", "transforms": []}]}'
expect_error "empty instances" 'bad_empty_instances\.json:4:[0-9]+: .*transforms' -- "$LMM" render bad_empty_instances.json -q

# 9. bench -> report through the bench's folder: the contact sheet travels with the page; a
# missing real model is a one-line note, not a failure.
if "$LMM" bench --preset test --sweep lights -o bench -q --scenes "$scenes/paper" &&
   "$LMM" report -i bench -o report -q --gnuplot false 2>/dev/null &&
   [ -s report/sheets/lights_spheres_4_lights_48x27.png ] &&
   grep -q '](sheets/lights_spheres_4_lights_48x27.png)' report/README.md; then
  ok "report -i FOLDER copies and embeds the bench's contact sheets"
else
  fail "report -i FOLDER copies and embeds the bench's contact sheets"
fi
# Without -o the page goes to out/report (never over docs/results), its rows and raw rates beside
# it, and valid CSV there: the limits' method names hold commas.
if "$LMM" report -i bench -q --gnuplot false 2>/dev/null && [ -s out/report/README.md ] &&
   cmp -s bench/bench.csv out/report/bench.csv && [ -s out/report/bench_info.json ] &&
   grep -q '"commit": ' bench/bench_info.json && [ ! -e docs/results ] &&
   ! grep -q '](notes.md)' out/report/README.md; then
  ok "report writes to out/report with its bench.csv beside it"
else
  fail "report writes to out/report with its bench.csv beside it"
fi
note=$("$LMM" bench --quick --sweep model --model-scene absent.json -o bench_none -q 2>&1 >/dev/null)
if [ "$(printf '%s\n' "$note" | wc -l)" -eq 1 ] &&
   printf '%s' "$note" | grep -q "note: model sweep skipped: absent.json"; then
  ok "model sweep without its model is skipped with a note"
else
  fail "model sweep without its model: $note"
fi

# 10. A scene's "integrator" block describes the whole render: it renders as the same flags do,
# flags override it, and it is validated like the rest of the file.
scene_with_integrator() {  # scene_with_integrator BLOCK FILE: the paper scene with BLOCK
  sed 's#"integrator": {"light_mesh": {"step": 0.15, "radius_factor": 1.5}}#"integrator": '"$1"'#' \
    "$scenes/paper/spheres.json" > "$2"
}
scene_with_integrator '{"method": "lmm", "shadows": "refracted", "light_mesh": {"step": 0.1}}' block.json
"$LMM" render block.json -o out/block.exr --res 64x48 -q --stats-json block_stats.json
"$LMM" render "$scenes/paper/spheres.json" --method lmm --shadows refracted --step 0.1 \
  -o out/flags.exr --res 64x48 -q
if grep -q '"method": "lmm"' block_stats.json && grep -q '"shadows": "refracted"' block_stats.json &&
   "$LMM" compare out/block.exr out/flags.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "an integrator block renders as the same flags"
else
  fail "integrator block vs flags: $("$LMM" compare out/block.exr out/flags.exr)"
fi
"$LMM" render block.json --method rrta --shadows straight -o out/over.exr --res 64x48 -q \
  --stats-json over.json
"$LMM" render "$scenes/paper/spheres.json" -o out/plain.exr --res 64x48 -q
if grep -q '"method": "rrta"' over.json && grep -q '"shadows": "straight"' over.json &&
   "$LMM" compare out/over.exr out/plain.exr --json | grep -Eq '"rmse": *0(\.0)?[,}]'; then
  ok "flags override the integrator block"
else
  fail "flags override the integrator block: $(head -c 300 over.json)"
fi
scene_with_integrator '{"method": "lmm", "light_mesh": {"stpe": 0.3}}' bad_block.json
expect_error "unknown key in the integrator block" "bad_block\.json:[0-9]+:[0-9]+: .*unknown key 'stpe' in light_mesh \(did you mean 'step'\?\)" -- "$LMM" render bad_block.json -q
scene_with_integrator '{"method": "photon"}' bad_method.json
expect_error "unknown method in the block" "bad_method\.json:[0-9]+:[0-9]+: .*unknown method 'photon' \(expected 'rrta' or 'lmm'\)" -- "$LMM" render bad_method.json -q

# 11. Every command has a --help.
for cmd in render scene merge compare generate embree-limit figures bench report; do
  "$LMM" "$cmd" --help | grep -q "Usage" && ok "$cmd --help" || fail "$cmd --help"
done

finish
