"""Checks STL solids with trimesh (pip package: trimesh).

usage: stl_check.py FILE.stl...
Prints one JSON object: for each file its name, whether trimesh finds it
watertight, its winding consistent and it a volume (outward normals), its
volume in cm³ and its bounds in mm. Exit 1, naming the files, when any is
not a watertight, consistently wound, positive volume.
"""
import json
import sys

import trimesh


def main() -> int:
    out = {}
    bad = []
    for path in sys.argv[1:]:
        m = trimesh.load(path, force="mesh")
        name = path.replace("\\", "/").split("/")[-1]
        out[name] = {
            "watertight": bool(m.is_watertight),
            "winding_consistent": bool(m.is_winding_consistent),
            "is_volume": bool(m.is_volume),
            "volume_cm3": float(m.volume) / 1e3,
            "bounds_mm": m.bounds.tolist(),
        }
        if not (m.is_watertight and m.is_winding_consistent and m.is_volume and m.volume > 0):
            bad.append(name)
    print(json.dumps(out))
    for b in bad:
        print(f"{b}: not a closed, outward solid", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
