#!/usr/bin/env bash
# Renders under mpirun with 1, 2 and 3 processes on this machine and checks that the image and
# the counters are those of the single-process render, for RRTA and LMM, straight and refracted,
# with and without a light-mesh cache; and that a failing process ends the job cleanly.
# Env: LMM (the binary), LMM_SOURCE_DIR (the repository), LMM_HAVE_MPI (ON when built with MPI).
# Exits 77 (skipped) without MPI.
set -u
if [ "${LMM_HAVE_MPI:-OFF}" != ON ]; then
  echo "skipped: lmm was built without MPI (LMM_MPI off or no MPI found)"
  exit 77
fi
if ! command -v mpirun > /dev/null; then
  echo "skipped: no mpirun (Debian: apt-get install openmpi-bin)"
  exit 77
fi
source "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"

scene="$LMM_SOURCE_DIR/scenes/paper/spheres.json"
run_mpi() {  # run_mpi N ARGS...: lmm with N processes of one thread each
  local n=$1
  shift
  mpirun --allow-run-as-root --oversubscribe ${LMM_TEST_FAIL_RANK:+-x LMM_TEST_FAIL_RANK} \
    ${LMM_TEST_KILL_RANK:+-x LMM_TEST_KILL_RANK} \
    -np "$n" "$LMM" "$@"
}
# The counters of a stats file: its integer and derived values outside the timings and outside
# the per-process section, which differ between runs by nature.
counters() {
  sed '/"distributed"/,$d' "$1" | grep -E '^ *"[a-z_0-9]+": -?[0-9.e+-]+,?$' |
    grep -vE '"[a-z_0-9]*(_s|seconds|per_s|threads)"'
}
# Every channel of every pixel (the beauty, the alpha) equal: lmm compare reads the beauty,
# idiff (openimageio-tools) all channels.
same_pixels() {
  "$LMM" compare "$1" "$2" 2>&1 | grep -q 'the images are identical' &&
    { ! command -v idiff > /dev/null || idiff -q -fail 0 -warn 0 "$1" "$2" > /dev/null 2>&1; }
}
same_render() {  # same_render NAME A B: A's and B's images and counters are equal
  if same_pixels "$2.exr" "$3.exr" &&
     diff <(counters "$2.json") <(counters "$3.json") > /dev/null; then
    ok "$1"
  else
    fail "$1 ($("$LMM" compare "$2.exr" "$3.exr" 2>&1 | grep -E 'RMSE|identical|error' | head -1);" \
         "counters: $(diff <(counters "$2.json") <(counters "$3.json") | head -4 | tr '\n' ' '))"
  fi
}

# LMM twice: its points from a view pass (the pass's tiles and the search split too) and every
# point near a surface (the search split).
for method in rrta lmm_view lmm_all; do
  for shadows in straight refracted; do
    flags=(render "$scene" --res 96x54 --method "${method%%_*}" --shadows "$shadows" --no-progress -q)
    [ "$method" = rrta ] || flags+=(--lattice-points "${method#lmm_}")
    name=${method}_$shadows
    "$LMM" "${flags[@]}" -o "$name.exr" --stats-json "$name.json" --no-preview || fail "$name single"
    [ "$(counters "$name.json" | wc -l)" -gt 5 ] || fail "$name: the stats hold no counters"
    for n in 1 2 3; do
      out=${name}_np$n
      if run_mpi "$n" "${flags[@]}" --threads 1 -o "$out.exr" --stats-json "$out.json"; then
        same_render "$name: mpirun -np $n equals one process" "$name" "$out"
      else
        fail "$name: mpirun -np $n failed"
      fi
    done
    grep -q '"rank_2"' "${name}_np3.json" && ok "$name: per-rank times in the stats" ||
      fail "$name: per-rank times in the stats"
  done
done

# A crop window (tiles clipped at its edges) with every AOV: all channels gathered in place.
flags=(render "$scene" --res 96x54 --crop 0.13,0.71,0.2,0.9 --aov depth,normal,shadow_rays
       --method lmm --no-progress -q --no-preview)
"$LMM" "${flags[@]}" -o crop.exr --stats-json crop.json || fail "crop single"
if run_mpi 3 "${flags[@]}" --threads 1 -o crop_np3.exr --stats-json crop_np3.json; then
  same_render "a crop with AOVs: mpirun -np 3 equals one process" crop crop_np3
else
  fail "a crop with AOVs: mpirun -np 3 failed"
fi

# A light-mesh cache: written once by 2 processes, read by 3 and by one, the same image each time.
for shadows in straight refracted; do
  flags=(render "$scene" --res 96x54 --method lmm --shadows "$shadows" --no-progress -q --no-preview)
  name=cache_$shadows
  run_mpi 2 "${flags[@]}" --light-mesh-cache "$name.lmesh" -o "${name}_write.exr" \
    --stats-json "${name}_write.json" && [ -s "$name.lmesh" ] && ! ls "$name".lmesh?* 2> /dev/null &&
    ok "$name: 2 processes write one cache" || fail "$name: 2 processes write one cache"
  run_mpi 3 "${flags[@]}" --light-mesh-cache "$name.lmesh" -o "${name}_read.exr" \
    --stats-json "${name}_read.json" || fail "$name: 3 processes read the cache"
  grep -q '"cache": "hit"' "${name}_read.json" && ok "$name: 3 processes read the cache" ||
    fail "$name: 3 processes read the cache (not a hit)"
  "$LMM" "${flags[@]}" --light-mesh-cache "$name.lmesh" -o "${name}_single.exr" || fail "$name single"
  "$LMM" "${flags[@]}" -D integrator.light_mesh.lattice_points=all -o "${name}_all.exr" ||
    fail "$name single without cache"
  for part in write read single; do
    same_pixels "${name}_$part.exr" "${name}_all.exr" &&
      ok "$name: the $part render equals one process's" ||
      fail "$name: the $part render differs from one process's"
  done
done

# A process that fails after loading the scene ends the job: non-zero exit, one message of ours
# naming it, no output left.
err=$(LMM_TEST_FAIL_RANK=1 run_mpi 2 render "$scene" --res 96x54 \
  --method lmm --no-progress -o fault/out.exr --stats-json fault/out.json 2>&1 > /dev/null)
rc=$?
ours=$(printf '%s\n' "$err" | grep -c '^lmm: ')
if [ "$rc" -ne 0 ] && [ "$ours" -eq 1 ] && printf '%s' "$err" | grep -q 'rank 1 of 2: test fault' &&
   [ -z "$(ls -A fault 2> /dev/null)" ]; then
  ok "a failing process ends the job, named, with no output"
else
  fail "a failing process ends the job (rc=$rc, $ours lines of ours, files: $(ls fault 2>&1)): $err"
fi

# A process killed mid-render (SIGKILL once its tiles are done, while process 0 waits for their
# pixels): mpirun ends the job with a non-zero exit and nothing is written.
LMM_TEST_KILL_RANK=1 run_mpi 2 render "$scene" --res 96x54 --method lmm --no-progress -q \
  -o killed/out.exr --stats-json killed/out.json > killed.log 2>&1
rc=$?
if [ "$rc" -ne 0 ] && [ -z "$(ls -A killed 2> /dev/null)" ]; then
  ok "a killed process ends the job with no output"
else
  fail "a killed process ends the job (rc=$rc, files: $(ls killed 2>&1)): $(tail -3 killed.log)"
fi

finish
