#!/usr/bin/env bash
# The README's evaluation command: the whole held-out evaluation split, every method
# variant, both segmentation modes, then the report and the README's results table.
#   bash scripts/evaluate_split.sh            (about 25 minutes on 2 cores; bags ~10 GB)
#   env: PDT_EVAL_OUT (default out/eval), PDT_BASELINE_STRIDE (default 3: the full-frame
#        Haar and HOG baselines, 120-180 ms per frame, see every 3rd frame)
# Bags are generated when missing (deterministic per seed), runs are redone every time.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
pdt_setup || exit 1
out=${PDT_EVAL_OUT:-$PDT_ROOT/out/eval}
stride=${PDT_BASELINE_STRIDE:-3}
bags=$out/bags
runs=$out/runs
runner=$PDT_WS/devel/lib/pdt/pdt_offline
mkdir -p "$bags"
rm -rf "$runs"

mapfile -t scenarios < <(python - <<'PY'
import sys
sys.path.insert(0, "scripts")
from pdt_synth import scenarios
print("\n".join(n for n in scenarios.LIBRARY if n != "demo"))
PY
)

echo "[pdt eval] ${#scenarios[@]} scenarios: ${scenarios[*]}"
for s in "${scenarios[@]}"; do
  [ -f "$bags/${s}_eval.bag" ] || echo "$s"
done | xargs -r -P 2 -I{} python "$PDT_ROOT/scripts/pdt_generate" {} --split eval --quiet \
  --out "$bags"

jobs=$out/jobs.txt
: >"$jobs"
for s in "${scenarios[@]}"; do
  for v in integrated seg_hog; do
    for m in robust paper; do
      echo "$bags/${s}_eval.bag --out $runs/$s/${v}_$m --variant $v --segmentation-mode $m" >>"$jobs"
    done
  done
  for v in haar hog_full; do
    echo "$bags/${s}_eval.bag --out $runs/$s/$v --variant $v --stride $stride" >>"$jobs"
  done
done
total=$(wc -l <"$jobs")
echo "[pdt eval] $total offline runs, 2 at a time"
# shellcheck disable=SC2086
xargs -P 2 -L 1 bash -c '"$0" "$@" --quiet && echo "done: $3"' "$runner" <"$jobs" \
  | awk -v n="$total" '{ printf "[pdt eval] %d/%d %s\n", NR, n, $0 }'

python "$PDT_ROOT/scripts/pdt_evaluate" --runs-root "$runs" --bags "$bags" --split eval \
  --out "$out/report" --markdown-table >"$out/results_table.md"
cat "$out/results_table.md"
python - "$PDT_ROOT/README.md" "$out/results_table.md" <<'PY'
import sys
readme, table = sys.argv[1], open(sys.argv[2]).read().strip()
text = open(readme).read()
begin, end = "<!-- results:begin -->", "<!-- results:end -->"
head, rest = text.split(begin)
_, tail = rest.split(end)
open(readme, "w").write(f"{head}{begin}\n{table}\n{end}{tail}")
PY
echo "[pdt eval] report: $out/report/report.md; README results table updated"
