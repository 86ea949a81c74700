#!/bin/sh
# Creates peers/.venv (if missing) and installs peers/requirements.txt into it.
# Idempotent: a stamp in the venv holds the hash of requirements.txt, and a
# run with an unchanged file returns at once.  On failure prints one line on
# stderr and exits non-zero, so a caller can go on without the peers.
#   usage: sh peers/setup.sh        (from anywhere)
set -u
here=$(cd "$(dirname "$0")" && pwd)
venv="$here/.venv"
req="$here/requirements.txt"
stamp="$venv/.requirements.sha256"

fail() { echo "peers/setup.sh: $*" >&2; exit 1; }

[ -f "$req" ] || fail "missing $req"
hash=$(python3 -c 'import hashlib,sys; print(hashlib.sha256(open(sys.argv[1],"rb").read()).hexdigest())' "$req" 2>/dev/null) \
    || fail "python3 not found or not working"
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$hash" ]; then
    exit 0
fi
if [ ! -x "$venv/bin/python" ]; then
    rm -rf "$venv"
    python3 -m venv "$venv" >/dev/null 2>&1 || {
        rm -rf "$venv"
        fail "python3 -m venv failed (on Debian: apt-get install python3-venv)"
    }
fi
"$venv/bin/python" -m pip --version >/dev/null 2>&1 || fail "pip is not available in $venv"
log="$venv/pip-install.log"
"$venv/bin/python" -m pip install --disable-pip-version-check --no-input -r "$req" >"$log" 2>&1 || {
    rm -f "$stamp"
    fail "pip install -r peers/requirements.txt failed (see $log: $(tail -n 1 "$log"))"
}
"$venv/bin/python" -c 'import numpy, scipy, qpsolvers' >>"$log" 2>&1 \
    || fail "installed, but numpy/scipy/qpsolvers do not import (see $log)"
echo "$hash" >"$stamp"
echo "peers/setup.sh: $venv ready" >&2
