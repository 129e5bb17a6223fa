#!/usr/bin/env bash
# The sanitizer tier (issue 12): the gtests and pdt_offline built with AddressSanitizer and
# UndefinedBehaviorSanitizer in their own build tree (.ws/build_san, .ws/devel_san), then
# every gtest and one runner pass over a generated sequence. Any report fails the tier.
#   bash scripts/sanitize.sh        (needs scripts/setup.sh's environment; test.sh runs it)
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
pdt_setup >/dev/null || exit 1
cd "$PDT_WS" || exit 1
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
log=$PDT_WS/build_san.log
echo "[sanitize] building the gtests and pdt_offline with -fsanitize=address,undefined ($log)"
if ! PATH=/usr/bin:$PATH catkin_make -j2 --build build_san -DCATKIN_DEVEL_PREFIX="$PDT_WS/devel_san" \
    -DPDT_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo tests pdt_offline >"$log" 2>&1; then
  tail -n 30 "$log"
  echo "[sanitize] build FAILED"
  exit 1
fi
# The nodelet plugin loaded by rostests is not part of this tier: roslaunch would load the
# uninstrumented manager. The glue gtests cover the ROS layer's conversions instead.
failed=()
for t in "$PDT_WS"/devel_san/lib/pdt/pdt_test_*; do
  name=$(basename "$t")
  if "$t" >"$PDT_WS/build_san/$name.log" 2>&1; then
    echo "[sanitize] $name: clean"
  else
    echo "[sanitize] $name: FAILED"
    grep -E "ERROR: (Address|Leak)Sanitizer|runtime error|FAILED" "$PDT_WS/build_san/$name.log" | head -5
    failed+=("$name")
  fi
done
bag_dir=$(mktemp -d)
trap 'rm -rf "$bag_dir"' EXIT
python "$PDT_ROOT/scripts/pdt_generate" walk_by --split eval --duration 4 --quiet --out "$bag_dir" \
  >/dev/null
if "$PDT_WS/devel_san/lib/pdt/pdt_offline" "$bag_dir"/walk_by_eval.bag --out "$bag_dir/run" \
    --quiet >"$PDT_WS/build_san/pdt_offline.log" 2>&1; then
  echo "[sanitize] pdt_offline on walk_by (4 s): clean"
else
  echo "[sanitize] pdt_offline on walk_by (4 s): FAILED"
  tail -n 20 "$PDT_WS/build_san/pdt_offline.log"
  failed+=(pdt_offline)
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "[sanitize] FAILED: ${failed[*]}"
  exit 1
fi
echo "[sanitize] all clean"
