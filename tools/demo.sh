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

# The bake, the evacuation run and the rendered frames join this job as
# they land; today it describes and draws the building model.
"$throng" inspect assets/building.glb --png "$out/building.png"
"$throng" inspect assets/building.glb --json >"$out/building.json"
echo "demo: wrote $out/building.png and $out/building.json" >&2
