#!/usr/bin/env python3
"""Writes spheres_64_lights.json and spheres_256_lights.json: the paper scene (spheres.json) with
its one light replaced by an n x n grid of point lights over a 4 x 4 horizontal patch centred on
(0, 10, 4), total intensity kept at 120 (an area light imitated by point lights). The grid is one
light_array (docs/scene-format.md): the same lights, in the same order, as writing out the n x n
points at x = -2 + 4 (i + 0.5) / n, z = 2 + 4 (j + 0.5) / n."""
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
# Usage: make_many_light_scenes.py [OUT_DIR [GRID_SIDE ...]] (default: here, 8 and 16).
out_dir = sys.argv[1] if len(sys.argv) > 1 else here
sides = [int(a) for a in sys.argv[2:]] or [8, 16]
with open(os.path.join(here, "spheres.json")) as f:
    base = f.read()

for n in sides:
    count = n * n
    lights = ('"lights": [{"type": "light_array", "shape": "rectangle", "centre": [0, 10, 4],\n'
              '              "edges": [[4, 0, 0], [0, 0, 4]], "count": [%d, %d], "intensity": 120}],'
              % (n, n))
    # spheres.json's text with its name and its one light replaced: the rest stays as written.
    text, named = re.subn(r'"name": "spheres"', f'"name": "spheres_{count}_lights"', base)
    text, lit = re.subn(r'"lights": \[[^\n]*\],', lambda m: lights, text)
    if named != 1 or lit != 1:
        sys.exit("spheres.json no longer has one \"name\" and one \"lights\" line to replace")
    path = os.path.join(out_dir, f"spheres_{count}_lights.json")
    with open(path, "w") as f:
        f.write(text)
    print("wrote", path)
