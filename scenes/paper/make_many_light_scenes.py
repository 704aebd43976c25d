#!/usr/bin/env python3
"""Writes spheres_64_lights.json and spheres_256_lights.json: the paper scene (spheres.json) with
its one light replaced by an n x n grid of point lights over a 4 x 4 horizontal patch centred on
(0, 10, 4), total intensity kept at 120 (an area light imitated by point lights)."""
import json
import os
import re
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
    # One light_array (docs/scene-format.md): the same lights, in the same order, as writing
    # out the n x n points at x = -2 + 4 (i + 0.5) / n, z = 2 + 4 (j + 0.5) / n.
    scene["lights"] = [{"type": "light_array", "shape": "rectangle", "centre": [0, 10, 4],
                        "edges": [[4, 0, 0], [0, 0, 4]], "count": [n, n], "intensity": 120}]
    path = os.path.join(out_dir, f"spheres_{count}_lights.json")
    text = json.dumps(scene, indent=1)
    # Arrays of numbers on one line, as in spheres.json.
    text = re.sub(r"\[\s*([-0-9.e,\s]+?)\s*\]",
                  lambda m: "[" + ", ".join(v.strip() for v in m.group(1).split(",")) + "]", text)
    with open(path, "w") as f:
        f.write(text + "\n")
    print("wrote", path)
