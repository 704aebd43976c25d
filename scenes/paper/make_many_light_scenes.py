#!/usr/bin/env python3
"""Writes spheres_64_lights.json and spheres_256_lights.json: the paper scene (spheres.json) with
its one light replaced by an n x n grid of point lights over a 4 x 4 horizontal patch centred on
(0, 10, 4), total intensity kept at 120 (an area light imitated by point lights)."""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
# Usage: make_many_light_scenes.py [OUT_DIR [GRID_SIDE ...]] (default: here, 8 and 16).
out_dir = sys.argv[1] if len(sys.argv) > 1 else here
sides = [int(a) for a in sys.argv[2:]] or [8, 16]
with open(os.path.join(here, "spheres.json")) as f:
    base = json.load(f)

for n in sides:
    scene = dict(base)
    count = n * n
    scene["name"] = f"spheres_{count}_lights"
    lights = []
    for i in range(n):
        for j in range(n):
            x = -2.0 + 4.0 * (i + 0.5) / n
            z = 2.0 + 4.0 * (j + 0.5) / n
            lights.append({"position": [round(x, 6), 10, round(z, 6)],
                           "intensity": 120.0 / count})
    scene["lights"] = lights
    path = os.path.join(out_dir, f"spheres_{count}_lights.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    print("wrote", path)
