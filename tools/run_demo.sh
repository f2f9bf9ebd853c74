#!/usr/bin/env bash
# Sets up the machine if needed, then runs `drake-director demo SCENARIO`
# inside the LCM sandbox, with Meshcat forwarded to http://127.0.0.1:7000.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
exec .venv/bin/python tools/lcm_sandbox.py --forward 7000 -- \
  .venv/bin/drake-director demo "${1:-valve}" --meshcat-port 7000 "${@:2}"
