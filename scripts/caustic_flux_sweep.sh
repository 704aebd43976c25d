#!/usr/bin/env bash
# The caustic flux of refracted LMM (physical weight) against RRTA's over the lattice step h:
# the direct light delivered to a disc (radius 1 by default) of the floor around the glass ball's caustic
# in scenes/paper/spheres.json (build/lmm_flux, integrators/surface_flux.h).
# Usage: scripts/caustic_flux_sweep.sh [STEPS...]   (default 0.15 0.1 0.075 0.05)
# Env: LMM_FLUX (default build/lmm_flux), EXTRA (more -D options for both methods), SCENE,
# CENTRE ("2.5 0 -1": where the line from the light through the ball's centre meets the floor),
# RADIUS (of the disc, default 1), SAMPLES (grid points per radius, default 100).
set -euo pipefail
cd "$(dirname "$0")/.."
flux=${LMM_FLUX:-build/lmm_flux}
scene=${SCENE:-scenes/paper/spheres.json}
read -r -a centre <<<"${CENTRE:-2.5 0 -1}"
samples=${SAMPLES:-100}
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(0.15 0.1 0.075 0.05)
common=(-D integrator.shadows=refracted -D integrator.caustic_weight=physical ${EXTRA:-}
        --centre "${centre[@]}" --radius "${RADIUS:-1}")
rrta=$("$flux" "$scene" "${common[@]}" -D integrator.method=rrta --samples $((4 * samples)) | awk '{print $2}')
printf '%-8s %-10s %-10s %-8s %s\n' h lmm_flux rrta_flux ratio prepare_s
for h in "${steps[@]}"; do
  read -r _ lmm _ _ _ _ _ prepare < <("$flux" "$scene" "${common[@]}" -D integrator.method=lmm \
    -D integrator.light_mesh.step="$h" --samples "$samples")
  printf '%-8s %-10s %-10s %-8s %s\n' "$h" "$lmm" "$rrta" \
    "$(awk -v a="$lmm" -v b="$rrta" 'BEGIN{printf "%.4f", a / b}')" "$prepare"
done
