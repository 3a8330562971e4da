#!/usr/bin/env bash
# The longer tour (about an hour on two cores): the sampled search keeping a real dog walk up,
# every real dog clip validated, five minutes of autoencoder training on the real dog, the neural
# retargeting models at full size, and the yardstick over every method with its tracking rollouts. Needs ../shared/data (or $PUPPETRY_DATA). Usage: scripts/tour.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/setup.sh" "$top/build" >/dev/null
puppetry="$top/build/app/puppetry"
out="$top/out/tour"
data=${PUPPETRY_DATA:-$top/../shared/data}
if [ ! -d "$data" ]; then echo "tour: no shared data at $data (set PUPPETRY_DATA)" >&2; exit 2; fi
rm -rf "$out"
mkdir -p "$out"
echo "== validation of every real dog clip (reports in $out/validate_mann/index.html)"
"$puppetry" validate --batch "$data/mann-dog/bvh" -o "$out/validate_mann" 2>/dev/null
echo "== the MANN walk tracked without help for its whole 17.6 s by the search (a few minutes on two cores)"
"$puppetry" validate "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" --search -o "$out/validate_mann_walk_search"
echo "== the dog's autoencoder: 5 minutes of training on MANN (split by file), its test errors, a test clip decoded"
# Held out by name, so that every gait (the gallop too) is also in the training files, and two of
# the four walk/trot clips (D1_008, D1_009) train. Pose jitter: the test walk holds its neck 8–10°
# from the walking training clips' (mean Euler channels), a posture no training clip shows.
"$puppetry" train-ae --data "$data/mann-dog/bvh" --out "$out/mann_dog.pmodel" --minutes 5 --batch 32 --species mann-dog \
  --test D1_047z_KAN01_004.bvh D1_010_KAN01_002.bvh --validation D1_007_KAN01_001.bvh \
  --speeds 0.8,1,1.25 --pose-jitter 8 --json "$out/mann_dog_train.json"
"$puppetry" eval-ae --model "$out/mann_dog.pmodel" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" --joints
"$puppetry" reconstruct --model "$out/mann_dog.pmodel" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" -o "$out/mann_dog_decoded.bvh"
"$puppetry" strip "$out/mann_dog_decoded.bvh" -o "$out/mann_dog_decoded.svg"
# The network's output before the root and end effectors are pinned to the input: its paws float.
"$puppetry" reconstruct --no-ik --model "$out/mann_dog.pmodel" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" -o "$out/mann_dog_network.bvh"
"$puppetry" strip "$out/mann_dog_network.bvh" -o "$out/mann_dog_network.svg"
echo "== the neural models at full size (out/models-full: 8 min per autoencoder, 3 min per transfer, 6 for each shared space; about 65 min)"
models="$top/out/models-full"
"$top/scripts/train_models.sh" "$top/build/app" "$models" 8 3 lst,sls,sls-dummy,fnn human-dog,dog-human
"$top/scripts/train_models.sh" "$top/build/app" "$models" 8 3 lst human-hexapod
"$top/scripts/train_models.sh" "$top/build/app" "$models" 8 3 lst-unaligned,lst-nocontext,lst-latent,lst-nophase human-dog
echo "== the yardstick over every method, with its tracking rollouts (survival): $out/eval_sim/index.html"
"$puppetry" eval-retarget --data "$data" --sim --models "$models" \
  --methods kinematic,gait,lst,sls,sls-dummy,fnn,lst-unaligned,lst-nocontext,lst-latent,lst-nophase -o "$out/eval_sim"
echo "tour outputs in $out (open the .svg strips and the .html reports in a browser)" >&2
