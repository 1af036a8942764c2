#!/usr/bin/env bash
# The README's main command: on a bare Debian 12 machine, install everything (OpenFOAM v1912 + headers and wmake,
# Python venv), build libresusFoam and pimpleKinematicParcelFoam, and run the tutorial case end to end.
# Usage: scripts/run-tutorial.sh [CASE] [Allrun options]    (default CASE: channelRANS, full mode)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CASE=${1:-channelRANS}; [ $# -gt 0 ] && shift
bash "$ROOT/scripts/install-openfoam.sh"
bash "$ROOT/scripts/build.sh"
bash "$ROOT/scripts/setup-python.sh" >/dev/null
cd "$ROOT/cases/$CASE"
[ ! -x ./Allclean ] || ./Allclean
echo "[run-tutorial] cases/$CASE: ./Allrun $*"
time ./Allrun "$@"
# a case of the repository runs on its scratch copy ./run (scripts/allrun-scratch.sh): tracked files stay unchanged
out=.; [ -d run ] && out=run
for f in resuspension.csv resuspension.png deposit.png; do
    [ -f "$out/$f" ] && echo "[run-tutorial] wrote cases/$CASE/${out#.}${out:+/}$f" | sed 's|//|/|'  || true
done
