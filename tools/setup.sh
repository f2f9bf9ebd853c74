#!/usr/bin/env bash
# Prepares a fresh machine for drake-director: system packages, Python 3.12,
# and a virtual environment in .venv with the project and its test extras.
# Safe to run again; it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

apt_packages=(iproute2 util-linux libusb-1.0-0 chromium)  # open3d links libusb; chromium: the 3D-view tests
missing=()
for pkg in "${apt_packages[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -eq 0 ]]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
  else
    echo "setup: please install: sudo apt-get install ${missing[*]}" >&2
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
