#!/usr/bin/env bash
# Build LIGGGHTS 3.8 from Debian's own source package (liggghts 3.8.0+repack1, the same source as the installed
# binary) with resusfoam.dem's contact models compiled in their optimised (templated) form.
#
# Why: LIGGGHTS instantiates an optimised pair loop only for the model combinations listed in its whitelist at
# compile time; any other combination runs through a generic loop ("not located in any whitelist ... increasing
# runtime by up to 20%" in the log). The Debian build's list has no combination of Table 2's hooke/stiffness with
# tangential history and rolling friction cdt, with or without the washino capillary cohesion (checked with
# nm -DC on libliggghts.so). This script writes a whitelist with exactly the combinations resusfoam.dem uses.
# Measured (scripts/bench_dem.py --liggghts liggghts .cache/liggghts-opt/bin/liggghts, 1 s of vibration): 1.02-1.04x
# faster than Debian's binary, with identical final grain positions; not the 20 % LIGGGHTS' warning suggests.
#
# Result: .cache/liggghts-opt/bin/liggghts. Use it with
#     export RESUSFOAM_LIGGGHTS=$PWD/.cache/liggghts-opt/bin/liggghts
# Nothing else changes: the same decks, the same physics (scripts/bench_dem.py --liggghts compares both binaries
# on the same point, results and CPU time). Optional: the tests and the tutorial use Debian's binary.
# Needs the deb-src entry that scripts/install-openfoam.sh adds, cmake, mpicxx. 3 min 42 s on 2 cores here (download to binary).
# Options: --jobs N (parallel compile jobs, default: number of cores), --force (rebuild from scratch).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
CACHE="$ROOT/.cache"
SRC="$CACHE/liggghts-src"
BUILD="$CACHE/liggghts-opt/build"
PREFIX="$CACHE/liggghts-opt"
JOBS="$(nproc)"
FORCE=0
while [ $# -gt 0 ]; do
    case "$1" in
        --jobs) JOBS="$2"; shift 2 ;;
        --force) FORCE=1; shift ;;
        -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
        *) echo "build-liggghts-optimised: unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
done
log() { echo "[build-liggghts-optimised] $*"; }
SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo

if [ "$FORCE" = 0 ] && [ -x "$PREFIX/bin/liggghts" ]; then
    log "already built: $PREFIX/bin/liggghts (--force rebuilds)"; exit 0
fi
[ "$FORCE" = 0 ] || rm -rf "$BUILD" "$PREFIX/bin"
for p in cmake g++ mpicxx; do
    command -v "$p" >/dev/null || { log "apt-get install cmake g++ libopenmpi-dev"
        $SUDO apt-get update -qq; DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq cmake g++ libopenmpi-dev >/dev/null; break; }
done

# 1. Debian's source tarball (only the upstream .orig.tar.xz is needed: the Debian patches touch packaging)
mkdir -p "$SRC"
if [ ! -d "$SRC/LIGGGHTS-PUBLIC-3.8.0/src" ]; then
    ( cd "$SRC"
      ls liggghts_3.8.0+repack1.orig.tar.xz >/dev/null 2>&1 || apt-get source --download-only liggghts >/dev/null 2>&1 || true
      [ -f liggghts_3.8.0+repack1.orig.tar.xz ] || { log "could not download Debian's liggghts source (needs the deb-src entry of scripts/install-openfoam.sh)"; exit 1; }
      log "extracting liggghts_3.8.0+repack1.orig.tar.xz"
      tar xf liggghts_3.8.0+repack1.orig.tar.xz )
fi
S="$SRC/LIGGGHTS-PUBLIC-3.8.0/src"
# GCC 12 refuses upstream's static_cast of a temporary ostringstream in utils.h (Debian patches it too; its patch
# tarball is not needed for anything else): the same function written with a named stream.
sed -i 's|return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();|std::ostringstream s; s << std::dec << a; return s.str();|' "$S/utils.h"
# Without VTK (resusfoam.dem writes text dumps), the one VTK source that is not behind LAMMPS_VTK is left out: dump
# mesh/vtk (Make.sh regenerates the style headers from the remaining sources).
# finish.cpp tests a pointer with "> 0", an error for GCC 12: the same test written as "!= NULL".
sed -i 's|neighbor->lists\[m\]->numneigh > 0|neighbor->lists[m]->numneigh != NULL|' "$S/finish.cpp"
rm -f "$S/dump_mesh_vtk.cpp" "$S/dump_mesh_vtk.h"

# 2. The whitelist: resusfoam.dem's pair styles and walls (deck.py): hooke/stiffness, tangential history,
#    with or without washino capillary cohesion and cdt rolling friction, default surface.
cat > "$S/style_contact_model.whitelist" <<'EOF'
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_WASHINO_CAPILLARY_VISCOUS, ROLLING_CDT, SURFACE_DEFAULT)
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_CDT, SURFACE_DEFAULT)
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_WASHINO_CAPILLARY_VISCOUS, ROLLING_OFF, SURFACE_DEFAULT)
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT)
EOF
log "whitelist: $(wc -l < "$S/style_contact_model.whitelist") model combinations"

# 3. Configure and build the binary only (upstream's default flags; no VTK/JPEG output is used by resusfoam.dem)
mkdir -p "$BUILD"
cd "$BUILD"
log "cmake (upstream flags -O2 -funroll-loops + -fpermissive, MPI)"
cmake "$S" -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_CXX_FLAGS="-O2 -funroll-loops -fstrict-aliasing -Wall -Wno-uninitialized -std=c++11 -Wno-literal-suffix -fPIC -fpermissive" -DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON -DCMAKE_DISABLE_FIND_PACKAGE_JPEG=ON \
    > "$PREFIX/cmake.log" 2>&1 || { log "cmake failed: see $PREFIX/cmake.log"; exit 1; }
log "make -j$JOBS liggghts_bin (log: $PREFIX/make.log)"
start=$(date +%s)
make -k -j"$JOBS" liggghts_bin > "$PREFIX/make.log" 2>&1 || { log "make failed: see $PREFIX/make.log"; tail -20 "$PREFIX/make.log"; exit 1; }
mkdir -p "$PREFIX/bin"
cp liggghts "$PREFIX/bin/liggghts"
log "built $PREFIX/bin/liggghts in $(( $(date +%s) - start )) s"
log "use it: export RESUSFOAM_LIGGGHTS=$PREFIX/bin/liggghts"
