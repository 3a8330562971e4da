#!/usr/bin/env bash
# Writes a built-in creature's procedural training set: every gait at several Froude numbers,
# straight and turning, some starting and stopping, three seeds; 8 s at 30 fps. None of it uses
# eval-retarget's held-out seed (9001) or 7 s duration. Usage: procedural_set.sh PUPPETRY CREATURE DIR
set -euo pipefail
puppetry=$1 creature=$2 out=$3
mkdir -p "$out"
case $creature in
  human) gaits="walk:0.1,0.2,0.35,0.55 jog:0.45,0.8,1.2 run:1.0,1.6,2.4" ;;
  dog) gaits="walk:0.1,0.2,0.35,0.55 trot:0.35,0.6,1.0 canter:0.8,1.3 gallop:1.5,2.4" ;;
  hexapod) gaits="wave:0.05,0.1,0.2 tripod:0.15,0.3,0.5" ;;
  *) echo "procedural_set.sh: unknown creature $creature" >&2; exit 2 ;;
esac
n=0
for seed in 1 2 3; do
  for spec in $gaits; do
    gait=${spec%%:*}
    for fr in ${spec#*:}; do
      fr=${fr//,/ }
      for f in $fr; do
        for yaw in 0 25 -40; do
          extra=()
          [ "$yaw" = 25 ] && [ "$seed" = 2 ] && extra=(--start --stop)
          "$puppetry" gait --creature "$creature" --gait "$gait" --froude "$f" --yaw-rate "$yaw" --seed "$seed" \
            --phase "0.$((seed * 3))" --seconds 8 --fps 30 "${extra[@]}" -o "$out/${gait}_fr${f}_yaw${yaw}_s${seed}.bvh" >/dev/null
          n=$((n + 1))
        done
      done
    done
  done
  for still in idle sit; do
    "$puppetry" gait --creature "$creature" --gait "$still" --seed "$seed" --seconds 8 --fps 30 -o "$out/${still}_s${seed}.bvh" >/dev/null 2>&1 || true
  done
done
echo "procedural_set.sh: $creature: $(ls "$out" | wc -l) clips in $out" >&2
