#!/usr/bin/env bash
# Real frames as a validation set (issue 8): import the real data into ISR-layout bags
# (cached), run the shipped pipeline (pdt_offline, config/*.yaml, no overrides) on every
# bag, score per person in the camera frame and print + write out/real/results_table.md.
#
#   bash scripts/evaluate_real.sh [--config-dir DIR] [--variant V] [--out DIR] [--force] [--readme]
#
# --config-dir is passed through to pdt_offline (default: its shipped config/); --readme
# writes the pooled table into README.md between its real:begin / real:end markers.
# Needs the built workspace (.ws/devel/lib/pdt/pdt_offline; scripts/test.sh or demo.sh).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=$ROOT/out/real
VARIANT=integrated
CONFIG_ARGS=()
FORCE=()
README=0
while [ $# -gt 0 ]; do
  case $1 in
    --config-dir) CONFIG_ARGS=(--config-dir "$2"); shift 2 ;;
    --variant) VARIANT=$2; shift 2 ;;
    --out) OUT=$(realpath -m "$2"); shift 2 ;;  # the scoring runs from scripts/
    --force) FORCE=(--force); shift ;;
    --readme) README=1; shift ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "evaluate_real.sh: unknown argument $1" >&2; exit 1 ;;
  esac
done
if [ "$README" = 1 ] && [ ${#CONFIG_ARGS[@]} -gt 0 ]; then
  echo "evaluate_real.sh: --readme takes the shipped config only (the README's table is its)" >&2
  exit 1
fi
PY=$ROOT/.venv/bin/python
RUNNER=$ROOT/.ws/devel/lib/pdt/pdt_offline
[ -x "$RUNNER" ] || { echo "evaluate_real.sh: $RUNNER not built (run scripts/test.sh)" >&2; exit 1; }
if [ -f "$ROOT/.ws/devel/setup.bash" ]; then
  set +u
  # shellcheck disable=SC1091
  source "$ROOT/.ws/devel/setup.bash"
  set -u
fi

"$PY" "$ROOT/scripts/pdt_import_real" --out "$OUT" "${FORCE[@]}"
RUNS=$OUT/runs/$VARIANT
mkdir -p "$RUNS"
n=0
for bag in "$OUT"/*.bag; do
  stem=$(basename "$bag" .bag)
  "$RUNNER" "$bag" --out "$RUNS/$stem" --variant "$VARIANT" "${CONFIG_ARGS[@]}" --quiet
  n=$((n + 1))
  printf '\rpdt_offline: %d bags' "$n" >&2
done
echo >&2
cd "$ROOT/scripts"
"$PY" -m pdt_real.table --bags "$OUT" --runs "$RUNS" --variant "$VARIANT" \
  "${CONFIG_ARGS[@]}" --out "$OUT/results_table.md"
echo "written: $OUT/results_table.md"
if [ "$README" = 1 ]; then
  "$PY" -m pdt_real.readme "$ROOT/README.md" real "$OUT/results_table.md" \
    --until "Every source frame"
  echo "README.md: real-frames table updated"
fi
