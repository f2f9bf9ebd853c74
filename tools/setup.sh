#!/usr/bin/env bash
# Prepares a fresh machine for drake-director: system packages, Python 3.12,
# and a virtual environment in .venv with the project and its test extras.
# Safe to run again; it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# "a|b": the first of these names that the distribution has (Ubuntu 24.04 and
# Debian 13 renamed some libraries with a t64 suffix).
apt_packages=(
  iproute2 util-linux  # the LCM sandbox
  libusb-1.0-0         # open3d links it
  chromium             # the 3D-view tests drive it through Playwright
  # Qt itself: PySide6's wheel brings Qt but not the system libraries it links
  "libglib2.0-0t64|libglib2.0-0" libdbus-1-3 libfontconfig1 libfreetype6 libgl1 libegl1
  # Qt's xcb platform plugin (windows on an X11 desktop)
  libx11-6 libx11-xcb1 libxcb1 libxcb-cursor0 libxcb-glx0 libxcb-icccm4 libxcb-image0 libxcb-keysyms1
  libxcb-randr0 libxcb-render0 libxcb-render-util0 libxcb-shape0 libxcb-shm0 libxcb-sync1 libxcb-util1
  libxcb-xfixes0 libxcb-xinerama0 libxcb-xkb1 libxkbcommon0 libxkbcommon-x11-0
  # Qt's wayland platform plugin and its shell and decoration plugins (a Wayland desktop)
  libwayland-client0 libwayland-cursor0 libwayland-egl1
  # the real-display test: a virtual X server, real clicks, screenshots (xwd)
  xvfb xdotool x11-apps
)
installed() { [[ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null)" == "install ok installed" ]]; }
pick() {  # of "a|b", the first name apt has a candidate for (else the first)
  local pkg names
  IFS='|' read -ra names <<<"$1"
  for pkg in "${names[@]}"; do
    [[ "$(apt-cache policy "$pkg" 2>/dev/null)" =~ Candidate:\ [^\(] ]] && { echo "$pkg"; return; }
  done
  echo "${names[0]}"
}
missing=()
for entry in "${apt_packages[@]}"; do
  IFS='|' read -ra names <<<"$entry"
  have=
  for pkg in "${names[@]}"; do installed "$pkg" && have=1; done
  [[ -n "$have" ]] || missing+=("$entry")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -eq 0 ]]; then apt-get update -qq; fi
  chosen=()
  for entry in "${missing[@]}"; do chosen+=("$(pick "$entry")"); done
  if [[ $(id -u) -eq 0 ]]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${chosen[@]}"
  else
    echo "setup: please install: sudo apt-get install ${chosen[*]}" >&2
    exit 1
  fi
fi

# Prefer Python 3.12 (what the project is tested with): $PYTHON, python3.12 on
# PATH, pyenv's 3.12, then any newer Python 3.
find_python() {
  local candidate version
  is_ok() { "$1" -c 'import sys; sys.exit(sys.version_info < (3, 12))' 2>/dev/null; }
  for candidate in "${PYTHON:-}" python3.12; do
    [[ -n "$candidate" ]] && command -v "$candidate" >/dev/null 2>&1 && is_ok "$candidate" &&
      { command -v "$candidate"; return 0; }
  done
  if command -v pyenv >/dev/null 2>&1; then
    for version in $(pyenv versions --bare 2>/dev/null | grep -E '^3\.12' | sort -V -r); do
      candidate="$(pyenv root)/versions/$version/bin/python3"
      [[ -x "$candidate" ]] && { echo "$candidate"; return 0; }
    done
  fi
  for candidate in python3.13 python3.14 python3; do
    command -v "$candidate" >/dev/null 2>&1 && is_ok "$candidate" && { command -v "$candidate"; return 0; }
  done
  return 1
}

if [[ ! -x .venv/bin/python ]] || ! .venv/bin/python -c 'import sys; sys.exit(sys.version_info < (3, 12))'; then
  python=$(find_python) || {
    echo "setup: drake-director needs Python >= 3.12; install it (e.g. with pyenv) or set PYTHON=/path/to/python3.12" >&2
    exit 1
  }
  rm -rf .venv
  "$python" -m venv .venv
fi
# Reinstall only when the project's requirements changed since the last run.
stamp=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [[ "$(cat .venv/.setup-stamp 2>/dev/null)" != "$stamp" ]]; then
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e '.[test]'
  echo "$stamp" > .venv/.setup-stamp
fi
echo "setup: ready ($(.venv/bin/python --version), .venv)"
