#!/usr/bin/env bash
# Sets up the machine, builds Throng and runs the main job on the default
# scene, the office building. Outputs go to out/ (override with OUT=DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}

bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
throng=build/release/apps/throng/throng
mkdir -p "$out"

# The evacuation run and the rendered frames join this job as they land;
# today it draws the building, bakes it, draws its convex cells and plans a
# path from the lobby to the far end of the south corridor.
"$throng" inspect assets/building.glb --png "$out/building.png"
"$throng" bake assets/building.glb -o "$out/building.navmesh"
"$throng" inspect "$out/building.navmesh" --json >"$out/building.navmesh.json"
"$throng" -q inspect "$out/building.navmesh" --stage cells --png "$out/building-cells.png"
"$throng" path "$out/building.navmesh" --from 3,20 --to 55,6.5 --png "$out/building-path.png" >"$out/building-path.txt"
echo "demo: wrote $out/building.png, building.navmesh(.json), building-cells.png, building-path.png/.txt" >&2
