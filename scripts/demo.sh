#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, then runs the whole job on
# the bundled default sequence: generate it (cached when present), run the offline
# pipeline (segmentation, blob filter, HOG, Haar, tracker) over it for the integrated
# detector and the paper's comparison variants, evaluate against the ground truth, print
# the summary table and the path of the report.
#   bash scripts/demo.sh [--with-rviz]   (--with-rviz also installs rviz for play_bag.launch)
set -euo pipefail
for arg in "$@"; do
  case $arg in
    --with-rviz) export PDT_WITH_RVIZ=1 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument $arg" >&2; exit 1 ;;
  esac
done
set --
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
pdt_setup || exit 1
out=$PDT_ROOT/out/demo
bag=$out/demo_eval.bag
mkdir -p "$out"
if [ -f "$bag" ]; then
  echo "[pdt demo] using the cached sequence $bag (delete it to regenerate)"
else
  python "$PDT_ROOT/scripts/pdt_generate" demo --split eval --out "$out"
fi
python "$PDT_ROOT/scripts/pdt_contact_sheet" "$bag" -o "$out/demo_contact_sheet.png" >/dev/null
runner=$PDT_WS/devel/lib/pdt/pdt_offline
for variant in integrated seg_hog haar hog_full; do
  echo "[pdt demo] offline pipeline, variant $variant"
  quiet=--quiet
  [ "$variant" = integrated ] && quiet=
  "$runner" "$bag" --out "$out/runs/$variant" --variant "$variant" $quiet
done
python "$PDT_ROOT/scripts/pdt_evaluate" --bag "$bag" --out "$out/report" \
  --run "$out/runs/integrated" --run "$out/runs/seg_hog" --run "$out/runs/haar" \
  --run "$out/runs/hog_full"
echo
echo "[pdt demo] contact sheet: $out/demo_contact_sheet.png"
echo "[pdt demo] report:        $out/report/report.md"
echo "[pdt demo] replay in rviz: source scripts/setup.sh && activate && roslaunch pdt play_bag.launch bag:=$bag"
command -v rviz >/dev/null || echo "[pdt demo] rviz is not installed: bash scripts/demo.sh --with-rviz, or add rviz:=false"
