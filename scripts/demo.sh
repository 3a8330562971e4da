#!/usr/bin/env bash
# Sets up (packages + Release build) and runs the main job: a small built-in data set of matched
# human and dog gaits (BVH, stick-figure strips, manifest) with its summary, a few more creatures
# and gaits, and the shared mocap when it is there. Usage: scripts/demo.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/setup.sh" "$top/build" >/dev/null
puppetry="$top/build/app/puppetry"
out="$top/out/demo"
rm -rf "$out"
mkdir -p "$out"
"$puppetry" creature list
echo
echo "== built-in data set: human and dog, matched by gait class, Froude number and phase"
"$puppetry" pairs --a human --b dog --gaits walk,trot,run,idle,sit --froude 0.2,0.45 --phase 0,0.5 \
  --seconds 8 --strips -o "$out/dataset"
echo
echo "== more: a hexapod tripod, a turning dog that starts and stops, a biped from standing"
"$puppetry" gait --creature hexapod --gait tripod --seconds 6 -o "$out/hexapod_tripod.bvh" --strip "$out/hexapod_tripod.svg"
"$puppetry" gait --creature dog --gait walk --yaw-rate 30 --start --stop --seconds 10 -o "$out/dog_turn.bvh" \
  --strip "$out/dog_turn.svg" --summary "$out/dog_turn.json"
"$puppetry" gait --creature human --gait jog --start --seconds 6 -o "$out/human_jog_start.bvh" --strip "$out/human_jog_start.svg"
"$puppetry" info "$out/dataset/dog_trot_fr0.45_ph0.00.bvh"
echo
echo "== physics: the dog's MuJoCo model, and a validation of the dog trot against its human source"
"$puppetry" model --creature dog -o "$out/dog.xml"
"$puppetry" validate "$out/dataset/dog_trot_fr0.45_ph0.00.bvh" --creature dog \
  --source "$out/dataset/human_jog_fr0.45_ph0.00.bvh" --source-creature human -o "$out/validate_dog_trot"
data=${PUPPETRY_DATA:-$top/../shared/data}
if [ -d "$data" ]; then
  echo
  echo "== shared mocap: the motion core on real clips, and a creature described from a BVH file"
  "$puppetry" info "$data/cmu-cgspeed-mb/02_01.bvh" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh"
  sed "s|^skeleton = .*|skeleton = \"$data/mesh2motion-cc0/bvh/fox_Rest_Pose.bvh\"|" \
    "$top/models/creatures/examples/fox.toml" > "$out/fox.toml"
  "$puppetry" gait --creature "$out/fox.toml" --gait trot --seconds 6 -o "$out/fox_trot.bvh" --strip "$out/fox_trot.svg"
  "$puppetry" strip "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" -o "$out/mann_dog_D1_047z.svg"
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
fi
echo "demo outputs in $out (open the .svg strips and report.html files in a browser)" >&2
