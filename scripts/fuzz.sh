#!/usr/bin/env bash
# Fuzzing (issue 12): builds the libFuzzer targets of test/fuzz with clang + ASan + UBSan in
# their own build tree (.ws/build_fuzz, .ws/devel_fuzz; static libraries, so that libFuzzer
# sees the coverage of the whole core), runs each one, and prints per
# target the executions, the coverage (edges, features), the corpus and the findings.
#   bash scripts/fuzz.sh [--runs N] [--jobs J] [--smoke] [--only TARGET]
# --runs N   executions per target (default 100000)
# --jobs J   J fuzzing processes per target sharing its corpus, N/J executions each
#            (default 1; the reported executions are their sum)
# --smoke    a fixed-seed run of a few seconds per target plus its regression inputs: what
#            the test command runs
# Corpora grow in out/fuzz/corpus/<target>; a crashing input is saved in
# out/fuzz/findings/<target>/ (copy it to test/fuzz/regressions/<target>/ with the fix: every
# smoke run replays those). Exits non-zero on a finding or a failed build.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
PDT_WITH_FUZZ=1 pdt_setup >/dev/null || exit 1
set +e  # setup.sh's -e: a fuzzer's finding must be reported, not end the script
RUNS=100000
JOBS=1
SMOKE=0
ONLY=""
while [ $# -gt 0 ]; do
  case $1 in
    --runs) RUNS=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --smoke) SMOKE=1; shift ;;
    --only) ONLY=$2; shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument $1" >&2; exit 1 ;;
  esac
done
TARGETS=(depth_segmentation detector tracker bag_input)
[ -n "$ONLY" ] && TARGETS=("$ONLY")
OUT=$PDT_ROOT/out/fuzz
mkdir -p "$OUT"
log=$PDT_WS/build_fuzz.log
echo "[fuzz] building ${TARGETS[*]} with clang-14 -fsanitize=fuzzer,address,undefined ($log)"
build_targets=()
for t in "${TARGETS[@]}"; do build_targets+=("pdt_fuzz_$t"); done
if ! (cd "$PDT_WS" && PATH=/usr/bin:$PATH CC=clang-14 CXX=clang++-14 catkin_make -j2 \
    --build build_fuzz -DCATKIN_DEVEL_PREFIX="$PDT_WS/devel_fuzz" -DPDT_FUZZ=ON \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DBUILD_SHARED_LIBS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo "${build_targets[@]}" >"$log" 2>&1); then
  tail -n 30 "$log"
  echo "[fuzz] build FAILED"
  exit 1
fi
# A record length past any memory must throw std::bad_alloc as in production, not abort.
export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
"$PDT_VENV/bin/python" -c "import sys; sys.path.insert(0, '$PDT_ROOT/scripts'); \
from pdt_faults import fuzz_seed; fuzz_seed.main(['$OUT/seeds/bag_input'])" || exit 1

failed=()
report=$OUT/report.md
{
  echo "| target | executions | seconds | coverage (edges) | features | corpus | findings |"
  echo "|---|---|---|---|---|---|---|"
} >"$report"
for t in "${TARGETS[@]}"; do
  bin=$PDT_WS/devel_fuzz/lib/pdt/pdt_fuzz_$t
  corpus=$OUT/corpus/$t
  [ "$SMOKE" = 1 ] && corpus=$(mktemp -d)  # from the seeds only: the same run everywhere
  findings=$OUT/findings/$t
  mkdir -p "$corpus" "$findings"
  seeds=()
  [ -d "$OUT/seeds/$t" ] && seeds=("$OUT/seeds/$t")
  regressions=$PDT_ROOT/test/fuzz/regressions/$t
  if [ -d "$regressions" ] && compgen -G "$regressions/*" >/dev/null; then
    if ! "$bin" "$regressions"/* >"$OUT/$t.regressions.log" 2>&1; then
      echo "[fuzz] $t: a regression input fails again ($OUT/$t.regressions.log)"
      failed+=("$t")
      continue
    fi
    echo "[fuzz] $t: $(ls "$regressions" | wc -l) regression inputs pass"
  fi
  limit=(-runs="$RUNS")
  if [ "$SMOKE" = 1 ]; then
    # A fixed seed and run count: the test command's smoke is the same run every time (a
    # new finding must not make CI flaky), a few seconds per target.
    case $t in
      tracker) limit=(-runs=20000 -seed=1) ;;
      bag_input) limit=(-runs=200 -seed=1) ;;
      *) limit=(-runs=3000 -seed=1) ;;
    esac
  fi
  start=$(date +%s)
  touch "$OUT/$t.start"
  if [ "$SMOKE" = 0 ] && [ "$JOBS" -gt 1 ]; then
    limit[0]=-runs=$((RUNS / JOBS))
    # libFuzzer writes job i's output to fuzz-i.log in the working directory.
    (cd "$OUT" && rm -f fuzz-*.log && "$bin" "${limit[@]}" -jobs="$JOBS" -workers="$JOBS" \
      -print_final_stats=1 -max_len=65536 -rss_limit_mb=4096 -artifact_prefix="$findings/" \
      "$corpus" "${seeds[@]}" >"$OUT/$t.jobs.log" 2>&1)
    rc=$?
    cat "$OUT"/fuzz-*.log >"$OUT/$t.log"
    grep -q -E 'ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|invariant violated' \
      "$OUT/$t.log" && rc=1
  else
    "$bin" "${limit[@]}" -print_final_stats=1 -max_len=65536 -rss_limit_mb=4096 \
      -artifact_prefix="$findings/" "$corpus" "${seeds[@]}" >"$OUT/$t.log" 2>&1
    rc=$?
  fi
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$OUT/$t.log" | awk '{s += $2} END {print s}')
  status=$(grep -E '^#[0-9]+' "$OUT/$t.log" | tail -1)
  cov=$(echo "$status" | grep -o 'cov: [0-9]*' | awk '{print $2}')
  ft=$(echo "$status" | grep -o 'ft: [0-9]*' | awk '{print $2}')
  corp=$(echo "$status" | grep -o 'corp: [0-9]*' | awk '{print $2}')
  found=$(find "$findings" -type f -newer "$OUT/$t.start" | wc -l)
  if [ $rc -ne 0 ]; then
    found=$(( found > 0 ? found : 1 ))
    failed+=("$t")
    echo "[fuzz] $t: FINDING (exit $rc); see $OUT/$t.log and $findings/"
    grep -E "ERROR:|runtime error|invariant violated|deadly signal" "$OUT/$t.log" | head -3
  fi
  echo "| $t | ${execs:-?} | $secs | ${cov:-?} | ${ft:-?} | ${corp:-?} | $found |" >>"$report"
  echo "[fuzz] $t: ${execs:-?} executions in ${secs} s, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}, findings $found"
done
echo
cat "$report"
[ ${#failed[@]} -eq 0 ] || { echo "[fuzz] FAILED: ${failed[*]}"; exit 1; }
