# Sourced by a case's Allrun right after `cd "$(dirname "$0")"`: a run never edits tracked files.
# When the case directory is tracked by git (a case of this repository, not a copy of it), the Allrun re-runs
# itself on a scratch copy of the inputs in ./run (ignored by git; ./Allclean removes it) and the results land
# there; a copy of the case (cp -r cases/X /somewhere) runs in place as before. A second ./Allrun continues in
# the same scratch copy (restart from its latest write time). RESUSFOAM_SCRATCH=DIR chooses another place.
if [ -z "${RESUSFOAM_IN_SCRATCH:-}" ] && command -v git >/dev/null 2>&1 \
        && git ls-files --error-unmatch Allrun >/dev/null 2>&1; then
    _scratch=${RESUSFOAM_SCRATCH:-$PWD/run}
    mkdir -p "$_scratch"
    if [ ! -f "$_scratch/system/controlDict" ]; then
        for _f in 0 constant system initial Allrun Allclean ./*.py customRegexp; do
            [ -e "$_f" ] && cp -a "$_f" "$_scratch/"
        done
        rm -rf "$_scratch/constant/polyMesh"
    fi
    echo "Allrun: $PWD is tracked by git: running on the scratch copy $_scratch (tracked files stay unchanged)" >&2
    export RESUSFOAM_ROOT=${RESUSFOAM_ROOT:-$(cd ../.. && pwd)} RESUSFOAM_IN_SCRATCH=1
    exec "$_scratch/Allrun" "$@"
fi
