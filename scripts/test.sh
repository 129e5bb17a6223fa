#!/usr/bin/env bash
# The README's test command: installs what is missing, builds warning-free, then runs every
# test tier. Exits non-zero if any linter or test runner failed.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
PDT_WERROR=1 PDT_WITH_FUZZ=1 pdt_setup || exit 1
cd "$PDT_ROOT" || exit 1
# The rostests run their own master on this machine; a machine whose hostname does not
# resolve (a container, a fresh chroot) must still reach it: use the loopback address.
[ -n "${ROS_HOSTNAME:-}" ] || export ROS_IP=${ROS_IP:-127.0.0.1}

# Tests that need ../shared/data fail rather than skip when it is missing (CI semantics):
# this is the command CI runs.
export CI=${CI:-1}

failed=()
run() {
  local name=$1
  shift
  echo "=== $name: $*"
  if "$@"; then echo "=== $name: OK"; else echo "=== $name: FAILED"; failed+=("$name"); fi
}

run ruff ruff check scripts test python examples setup.py
run catkin_lint catkin_lint --strict -W1 "$PDT_WS/src/pdt"
# gtests (core, no master) and rostests (nodelet manager + bag): built, then run by ctest,
# whose exit status reflects failures (catkin_make run_tests does not).
run build-tests bash -c "cd '$PDT_WS' && catkin_make -j2 tests >>'$PDT_WS/build.log' 2>&1"
run ctest bash -c "cd '$PDT_WS/build' && ctest --output-on-failure 2>&1 | tail -n 40; \
  exit \${PIPESTATUS[0]}"
run catkin_test_results catkin_test_results "$PDT_WS/build/test_results"
run pytest python -m pytest -q test/pytest
# The gtests and the runner again, built with AddressSanitizer + UBSan in .ws/build_san.
run sanitizers bash scripts/sanitize.sh
# libFuzzer smoke: each fuzz target for seconds, and every saved finding replayed.
run fuzz-smoke bash scripts/fuzz.sh --smoke

echo
if [ ${#failed[@]} -eq 0 ]; then
  echo "pdt tests: all runners passed"
  exit 0
fi
echo "pdt tests: FAILED: ${failed[*]}"
exit 1
