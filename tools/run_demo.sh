#!/usr/bin/env bash
# Sets up the machine if needed, then runs `drake-director demo SCENARIO`
# inside the LCM sandbox, with Meshcat forwarded to http://127.0.0.1:7000.
# The demo gets SIGTERM if the sandbox's process dies (setpriv --pdeathsig),
# and its own processes die with it (see drake_director/app/demo.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
guard=()
if setpriv --help 2>/dev/null | grep -q -- --pdeathsig; then guard=(setpriv --pdeathsig TERM --); fi
exec .venv/bin/python tools/lcm_sandbox.py --forward 7000 -- \
  "${guard[@]}" .venv/bin/drake-director demo "${1:-valve}" --meshcat-port 7000 "${@:2}"
