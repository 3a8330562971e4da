#!/usr/bin/env bash
# Trains the neural retargeting models into a folder, skipping any that are there: the three
# species' autoencoders on their procedural training sets (procedural_set.sh), then the latent
# transfers to and from the human. Interrupted, it resumes (each trainer keeps a checkpoint).
# Usage: train_models.sh PUPPETRY_BIN_DIR MODELS_DIR [AE_MINUTES] [TRANSFER_MINUTES] [METHODS] [PAIRS]
#   METHODS: comma-separated (default lst); PAIRS: from-to list (default human-dog,dog-human,human-hexapod)
set -euo pipefail
bin=$1 models=$2 ae_minutes=${3:-8} transfer_minutes=${4:-3} methods=${5:-lst}
pairs=${6:-human-dog,dog-human,human-hexapod}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$models"
species=$(echo "$pairs" | tr ',-' '\n\n' | sort -u)
# The autoencoders, one thread each, side by side.
pids=()
for s in $species; do
  [ -f "$models/$s.pmodel" ] && continue
  "$here/procedural_set.sh" "$bin/puppetry" "$s" "$models/data/$s"
  resume=()
  [ -f "$models/$s.pmodel.ckpt" ] && resume=(--resume)
  # The sets are canonical already (metres, Y-up): detection would turn the hexapod, knees high, upside down.
  "$bin/puppetry" train-ae --data "$models/data/$s" --out "$models/$s.pmodel" --species "$s" --minutes "$ae_minutes" --up y --unit m \
    --threads 1 "${resume[@]}" > "$models/$s.train.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
for method in ${methods//,/ }; do
  if [ "$method" = sls ]; then
    # The shared latent space (human and dog): a dog autoencoder without its tail, so both latents
    # have one size, then both trained together (twice a map's minutes).
    if [ ! -f "$models/dog-notail.pmodel" ]; then
      [ -d "$models/data/dog" ] || "$here/procedural_set.sh" "$bin/puppetry" dog "$models/data/dog"
      "$bin/puppetry" train-ae --data "$models/data/dog" --out "$models/dog-notail.pmodel" --species dog --minutes "$ae_minutes" \
        --up y --unit m --not-primal Tail1 --threads 1 > "$models/dog-notail.train.log" 2>&1
    fi
    [ -f "$models/sls/human-dog.map" ] || "$bin/puppetry" train-transfer --models "$models" --from human --to dog --method sls \
      --target-model "$models/dog-notail.pmodel" --minutes $((2 * transfer_minutes)) 2>> "$models/transfer.log"
    continue
  fi
  if [ "$method" = sls-dummy ]; then
    # The other way to one latent size: a human autoencoder with a dummy tail, beside the whole dog.
    if [ ! -f "$models/human-tail.pmodel" ]; then
      [ -d "$models/data/human" ] || "$here/procedural_set.sh" "$bin/puppetry" human "$models/data/human"
      "$bin/puppetry" train-ae --data "$models/data/human" --out "$models/human-tail.pmodel" --species human --minutes "$ae_minutes" \
        --up y --unit m --dummy Tail --threads 1 > "$models/human-tail.train.log" 2>&1
    fi
    [ -f "$models/sls-dummy/human-dog.map" ] || "$bin/puppetry" train-transfer --models "$models" --from human --to dog --method sls-dummy \
      --source-model "$models/human-tail.pmodel" --minutes $((2 * transfer_minutes)) 2>> "$models/transfer.log"
    continue
  fi
  for pair in ${pairs//,/ }; do
    from=${pair%-*} to=${pair#*-}
    [ -f "$models/$method/$from-$to.map" ] && continue
    resume=()
    [ -f "$models/$method/$from-$to.map.ckpt" ] && resume=(--resume)
    "$bin/puppetry" train-transfer --models "$models" --from "$from" --to "$to" --method "$method" \
      --minutes "$transfer_minutes" "${resume[@]}" 2>> "$models/transfer.log"
  done
done
