#!/usr/bin/env bash
# Sets up (packages + Release build) and runs the main job, a newcomer's first minutes: a built-in
# data set of matched human and dog gaits, a human driving the dog (both methods, validated), the
# dog driving the human and the human a hexapod, and with the shared mocap, real clips retargeted
# and the yardstick over all of them. The long tour is scripts/tour.sh. Usage: scripts/demo.sh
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
echo
echo "== retargeting: a human walk drives the dog (kinematic and gait methods), each validated against it"
for method in kinematic gait; do
  "$puppetry" retarget builtin:human-walk --to dog --method "$method" -o "$out/human_to_dog_$method.bvh" \
    --strip "$out/human_to_dog_$method.svg" --validate "$out/human_to_dog_$method"
done
echo "== seeing it: the dog's simulated body with the retarget as its ghost, the human beside it (offscreen)"
"$puppetry" render "$out/human_to_dog_gait.bvh" --canonical --creature dog --source builtin:human-walk --sheet 8 \
  --size 320x240 -o "$out/human_to_dog_gait_sheet.png"
"$puppetry" render "$out/human_to_dog_gait.bvh" --canonical --creature dog --source builtin:human-walk --end 3 \
  --show trails,support -o "$out/human_to_dog_gait_frames/"
echo "   (in a window: puppetry view $out/human_to_dog_gait.bvh --canonical --creature dog --source builtin:human-walk --report $out/human_to_dog_gait)"
"$puppetry" retarget builtin:dog-trot --to human -o "$out/dog_to_human.bvh" --strip "$out/dog_to_human.svg"
"$puppetry" retarget builtin:human-walk --to hexapod --method gait -o "$out/human_to_hexapod.bvh" --strip "$out/human_to_hexapod.svg"
echo
echo "== neural retargeting: the human's and the dog's autoencoders and the human -> dog latent transfer"
echo "   (cached in out/models; a first run trains small ones, about 5 minutes; scripts/tour.sh trains full ones)"
models="$top/out/models"
"$top/scripts/train_models.sh" "$top/build/app" "$models" 2 2 lst human-dog
data=${PUPPETRY_DATA:-$top/../shared/data}
lst_source=builtin:human-walk
[ -d "$data" ] && lst_source="$data/cmu-cgspeed-mb/07_04.bvh"
echo "== a human clip ($lst_source) drives the dog through the networks (lst), validated"
"$puppetry" retarget "$lst_source" --to dog --method lst --models "$models" -o "$out/human_to_dog_lst.bvh" \
  --strip "$out/human_to_dog_lst.svg" --validate "$out/human_to_dog_lst"
if [ -d "$data" ]; then
  echo
  echo "== shared mocap: the motion core on real clips, and a creature described from a BVH file"
  "$puppetry" info "$data/cmu-cgspeed-mb/02_01.bvh" "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh"
  sed "s|^skeleton = .*|skeleton = \"$data/mesh2motion-cc0/bvh/fox_Rest_Pose.bvh\"|" \
    "$top/models/creatures/examples/fox.toml" > "$out/fox.toml"
  "$puppetry" gait --creature "$out/fox.toml" --gait trot --seconds 6 -o "$out/fox_trot.bvh" --strip "$out/fox_trot.svg"
  "$puppetry" strip "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" -o "$out/mann_dog_D1_047z.svg"
  echo "== real mocap retargeted: a CMU walk and run drive the dog, the MANN walk drives the human"
  "$puppetry" retarget "$data/cmu-cgspeed-mb/07_04.bvh" --to dog -o "$out/cmu_walk_to_dog.bvh" \
    --strip "$out/cmu_walk_to_dog.svg" --validate "$out/cmu_walk_to_dog"
  "$puppetry" retarget "$data/cmu-cgspeed-mb/09_01.bvh" --to dog --method gait -o "$out/cmu_run_to_dog.bvh" \
    --strip "$out/cmu_run_to_dog.svg" --validate "$out/cmu_run_to_dog"
  "$puppetry" retarget "$data/mann-dog/bvh/D1_047z_KAN01_004.bvh" --to human -o "$out/mann_walk_to_human.bvh" \
    --strip "$out/mann_walk_to_human.svg"
  echo "== the yardstick: both methods on held-out pairs and every shared clip ($out/eval/index.html)"
  "$puppetry" eval-retarget --data "$data" -o "$out/eval" 2>/dev/null
fi
echo "demo outputs in $out (open the .svg strips and report.html files in a browser)" >&2
