#!/usr/bin/env bash
# The unverified-floor retry (person_detector.yaml: unverified_floor_retry/_margin) and the
# depth profile backed by a HOG margin (head_shoulders/min_hog_margin_uncut) measured on
# the SYNTHETIC evaluation split with the floor fit off and the configured prior (1.10 m,
# 10 deg) standing in for the random true mountings: the floor is then the prior alone, as
# on a robot whose floor returns no depth. Prints detection precision/recall per setting.
#   bash scripts/evaluate_unverified_floor.sh [--stride N]   (default 3; ~7 min on 2 cores)
# env: PDT_EVAL_OUT (bags folder's parent, default out/eval; bags generated when missing).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
pdt_setup || exit 1
stride=3
[ "${1:-}" = "--stride" ] && stride=$2
bags=${PDT_EVAL_OUT:-$PDT_ROOT/out/eval}/bags
work=$PDT_ROOT/out/unverified_floor
rm -rf "$work" && mkdir -p "$work"
ln -sfn "$PDT_ROOT/models" "$work/models"  # config's model_path is ../models
# name:unverified_floor_retry:unverified_floor_margin:min_hog_margin_uncut
settings=(off:false:0.5:.nan retry:true:0.5:.nan retry+profile:true:0.5:0.0
  retry0+profile:true:0.0:0.0)
for s in "${settings[@]}"; do
  IFS=: read -r name retry margin uncut <<<"$s"
  cfg=$work/config_$name
  cp -r "$PDT_ROOT/config" "$cfg"
  sed -i 's/^mounting_source: tf/mounting_source: params/' "$cfg/camera.yaml"
  sed -i 's/^  estimate: true/  estimate: false/' "$cfg/segmentation.yaml"
  sed -i "s/^unverified_floor_retry: .*/unverified_floor_retry: $retry/; \
s/^unverified_floor_margin: .*/unverified_floor_margin: $margin/; \
s/^  min_hog_margin_uncut: .*/  min_hog_margin_uncut: $uncut/" "$cfg/person_detector.yaml"
done
mapfile -t scenarios < <(python -c "
import sys; sys.path.insert(0, '$PDT_ROOT/scripts')
from pdt_synth import scenarios; print('\n'.join(n for n in scenarios.LIBRARY if n != 'demo'))")
for sc in "${scenarios[@]}"; do
  [ -f "$bags/${sc}_eval.bag" ] || echo "$sc"
done | xargs -r -P 2 -I{} python "$PDT_ROOT/scripts/pdt_generate" {} --split eval --quiet --out "$bags"
jobs=$work/jobs.txt
for s in "${settings[@]}"; do
  name=${s%%:*}
  for sc in "${scenarios[@]}"; do
    echo "$bags/${sc}_eval.bag --out $work/$name/$sc/integrated --config-dir $work/config_$name --stride $stride --quiet" >>"$jobs"
  done
done
total=$(wc -l <"$jobs")
xargs -P 2 -L 1 bash -c '"$0" "$@" && echo "$3"' "$PDT_WS/devel/lib/pdt/pdt_offline" <"$jobs" \
  | awk -v n="$total" '{ printf "\r[unverified floor] %d/%d runs", NR, n } END { print "" }'
for s in "${settings[@]}"; do
  name=${s%%:*}
  python "$PDT_ROOT/scripts/pdt_evaluate" --runs-root "$work/$name" --bags "$bags" --split eval \
    --out "$work/report_$name" --no-plots --quiet >/dev/null
done
python - "$work" "${settings[@]}" <<'PY'
import json, sys
work = sys.argv[1]
print("SYNTHETIC eval split, floor fit off, prior 1.10 m / 10 deg (integrated detector)")
print(f"{'setting':16s} {'frame P':>8s} {'frame R':>8s} {'FP':>5s} {'inst P':>7s} {'inst R':>7s}")
for s in sys.argv[2:]:
    name = s.split(":")[0]
    d = json.load(open(f"{work}/report_{name}/summary.json"))["overall"]["integrated"]["detection"]
    f, i = d["frame_level"], d["instance_dist"]
    print(f"{name:16s} {f['precision']:8.3f} {f['recall']:8.3f} {f['FP']:5d} {i['precision']:7.3f} {i['recall']:7.3f}")
PY
