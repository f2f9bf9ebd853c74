#!/usr/bin/env bash
# Sets up the machine if needed, then runs the whole test suite inside the
# LCM sandbox (extra arguments go to pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
export QT_QPA_PLATFORM=offscreen
exec .venv/bin/python tools/lcm_sandbox.py -- .venv/bin/python -m pytest "$@"
