#!/usr/bin/env bash
# Reproduce the README's result tables: 5 seeds of each recipe, and the cross-criticism ablation
# (the same 5 seeds without it), 1000 trials each, two runs at a time (about 15 minutes on 2 cores).
#   bash train/reproduce.sh [OUT_DIR]        (default: runs/reproduce; an existing run is skipped)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/reproduce}
mkdir -p "$out"
jobs=()
for seed in 0 1 2 3 4; do
  jobs+=("paper $seed --config train/paper.yaml" "aligned $seed --config train/aligned.yaml"
         "aligned-nocc $seed --config train/aligned.yaml --no-cross-criticism"
         "paper-nocc $seed --config train/paper.yaml --no-cross-criticism")
done
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 sh -c '
  name=$0 seed=$1; shift
  run='"$out"'/$name-seed$seed
  if [ ! -f "$run/model.pt" ]; then
    rm -rf "$run"
    pmrobot train worlds/paper.yaml "$@" --seed "$seed" --out "$run" --quiet
  fi
  pmrobot evaluate "$run" > /dev/null'
pmrobot compare "$out"/paper-seed* "$out"/paper-nocc-seed* --plot "$out/ablation-paper.png" --force > "$out/paper.md"
pmrobot compare "$out"/aligned-seed* "$out"/aligned-nocc-seed* --plot "$out/ablation-aligned.png" --force > "$out/aligned.md"
cat "$out/paper.md" "$out/aligned.md"
