#!/usr/bin/env bash
# Installs everything pdt needs on Debian 12 (as root) and builds the catkin workspace.
# Idempotent: apt runs only when a package is missing, pip only when requirements changed,
# catkin_make only rebuilds what changed. Sourced by demo.sh and test.sh.
#   env: PDT_WERROR=1 builds with -Werror (the test command sets it);
#        PDT_WITH_FUZZ=1 also installs clang and libFuzzer (requirements/apt-fuzz.txt; the
#        test command's fuzz smoke, scripts/fuzz.sh);
#        PDT_WITH_RVIZ=1 also installs rviz (requirements/apt-rviz.txt, ~150 packages with
#        Qt and OGRE: not needed headless, so not by default; demo.sh --with-rviz sets it).
set -euo pipefail

PDT_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PDT_VENV=$PDT_ROOT/.venv
PDT_WS=$PDT_ROOT/.ws
export PDT_ROOT PDT_VENV PDT_WS

log() { printf '[pdt setup] %s\n' "$*"; }

install_apt_packages() {
  local lists=("$PDT_ROOT/requirements/apt.txt")
  if [ "${PDT_WITH_RVIZ:-0}" = 1 ]; then lists+=("$PDT_ROOT/requirements/apt-rviz.txt"); fi
  if [ "${PDT_WITH_FUZZ:-0}" = 1 ]; then lists+=("$PDT_ROOT/requirements/apt-fuzz.txt"); fi
  mapfile -t wanted < <(cat "${lists[@]}" | grep -v '^\s*#' | grep -v '^\s*$')
  local missing=()
  for pkg in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" \
      || missing+=("$pkg")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "apt: all ${#wanted[@]} packages present"
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "[pdt setup] missing Debian packages: ${missing[*]}; run as root to install" >&2
    exit 1
  fi
  log "apt: installing ${#missing[@]} packages (first run: ~700 packages, a few minutes)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || return 1
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null || {
    echo "[pdt setup] apt-get install failed for: ${missing[*]}" >&2
    return 1
  }
}

# ROS resolves "localhost" (roslaunch, rostest's master URI); a minimal root without
# /etc/hosts cannot, so give it the standard entry when it is missing.
ensure_localhost() {
  getent hosts localhost >/dev/null && return 0
  if [ "$(id -u)" -eq 0 ]; then
    log "localhost does not resolve; adding '127.0.0.1 localhost' to /etc/hosts"
    echo "127.0.0.1 localhost" >>/etc/hosts
  else
    echo "[pdt setup] localhost does not resolve; ROS needs it in /etc/hosts" >&2
    return 1
  fi
}

install_python_packages() {
  # The venv sees Debian's rospy/rosbag/cv2/numpy; the numpy pin keeps pip from
  # replacing the numpy that Debian's cv2 was built against (docs: ros-on-debian.md).
  [ -x "$PDT_VENV/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$PDT_VENV" \
    || return 1
  local stamp=$PDT_VENV/.pdt-requirements
  local want
  want=$(cat "$PDT_ROOT"/requirements/*.txt | sha256sum | cut -d' ' -f1)
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
    log "pip: requirements unchanged"
    return
  fi
  log "pip: installing requirements into $PDT_VENV"
  "$PDT_VENV/bin/pip" install -q --disable-pip-version-check \
    -c "$PDT_ROOT/requirements/constraints.txt" -r "$PDT_ROOT/requirements/requirements.txt" \
    && "$PDT_VENV/bin/pip" install -q --disable-pip-version-check --no-deps \
      -c "$PDT_ROOT/requirements/constraints.txt" \
      -r "$PDT_ROOT/requirements/requirements-nodeps.txt" \
    || { echo "[pdt setup] pip install into $PDT_VENV failed" >&2; return 1; }
  echo "$want" >"$stamp"
}

build_workspace() {
  mkdir -p "$PDT_WS/src"
  [ -L "$PDT_WS/src/pdt" ] || ln -sfn "$PDT_ROOT" "$PDT_WS/src/pdt"
  local werror=OFF
  [ "${PDT_WERROR:-0}" = 1 ] && werror=ON
  log "catkin_make (Release, -Wall -Wextra, -Werror=$werror)"
  # /usr/bin first: catkin must run Debian's python, not a pyenv one (ros-on-debian.md).
  (cd "$PDT_WS" && PATH=/usr/bin:$PATH catkin_make -j2 \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DCMAKE_BUILD_TYPE=Release -DPDT_WERROR=$werror "$@" >"$PDT_WS/build.log" 2>&1) || {
    tail -n 60 "$PDT_WS/build.log"
    echo "[pdt setup] build failed; full log: $PDT_WS/build.log" >&2
    exit 1
  }
  link_python_module
}

# `import pdt` from the venv without sourcing ROS (issue 13): the workspace's python
# folder (pdt._core, pdt.msg) on the venv's path.
link_python_module() {
  local site
  site=$("$PDT_VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_path("purelib"))') \
    || return 1
  echo "$PDT_WS/devel/lib/python3/dist-packages" >"$site/pdt_workspace.pth"
}

# Puts the built workspace and the venv on this shell's paths.
activate() {
  set +u
  # shellcheck disable=SC1091
  source "$PDT_WS/devel/setup.bash"
  set -u
  export PATH=$PDT_VENV/bin:$PATH
  export ROS_HOME=${ROS_HOME:-$PDT_ROOT/out/ros_home}
  export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PDT_ROOT/out/numba_cache}
  mkdir -p "$ROS_HOME" "$NUMBA_CACHE_DIR"
}

# Each step checks its own status: callers run this as `pdt_setup || exit 1`, and bash
# ignores `set -e` inside a function called from such a list.
pdt_setup() {
  install_apt_packages || return 1
  ensure_localhost || return 1
  install_python_packages || return 1
  build_workspace "$@" || return 1
  activate
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  pdt_setup "$@"
fi
