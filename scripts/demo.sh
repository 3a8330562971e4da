#!/usr/bin/env bash
# Sets up (packages + Release build) and runs the main job on the built-in sample, and on the
# shared mocap when it is there. Usage: scripts/demo.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/setup.sh" "$top/build" >/dev/null
puppetry="$top/build/app/puppetry"
out="$top/out/demo"
mkdir -p "$out"
"$puppetry" info builtin:walk
"$puppetry" convert builtin:walk -o "$out/walk.bvh"
"$puppetry" convert builtin:walk --mirror --fps 30 -o "$out/walk_mirrored_30fps.bvh"
"$puppetry" convert builtin:walk -o "$out/walk_positions.csv"
data=${PUPPETRY_DATA:-$top/../shared/data}
if [ -d "$data" ]; then
  "$puppetry" info "$data/cmu-cgspeed-mb/02_01.bvh" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh"
fi
echo "demo outputs in $out" >&2
