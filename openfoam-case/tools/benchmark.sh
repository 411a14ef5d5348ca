#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
#
# Side-by-side timing of simpleFoam on the quick mesh: glibc malloc tuning on/off and
# 1 against 2 ranks, each for the same iterations from the same start, in one run.
#
#   openfoam-case/tools/benchmark.sh [ITERATIONS] [WORKDIR]     (default 150, a temporary dir)
#
# Prints one line per configuration (wall-clock and CPU seconds per iteration) and the
# ratios to the first. The machine is shared: compare within one run, not across runs.
set -e
case_dir=$(cd "$(dirname "$0")/.." && pwd)
iterations=${1:-150}
work=${2:-$(mktemp -d)}
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
tuned=glibc.malloc.mmap_threshold=268435456:glibc.malloc.trim_threshold=2147483647:glibc.malloc.top_pad=268435456

mkdir -p "$work/base"
cp -r "$case_dir/0" "$case_dir/constant" "$case_dir/system" "$case_dir/tools" "$work/base/"
(cd "$work/base" && /usr/bin/python3 tools/valve_mesh.py quick > /dev/null && blockMesh > log.blockMesh 2>&1)
printf 'endTime %s;\nwriteInterval %s;\n' "$iterations" "$iterations" > "$work/base/system/runControl"

# run NAME RANKS MALLOC: time simpleFoam in a fresh copy of the meshed case.
run() {
    rm -rf "$work/$1" && cp -r "$work/base" "$work/$1"
    cd "$work/$1"
    if [ "$3" = tuned ]; then export GLIBC_TUNABLES=$tuned; else unset GLIBC_TUNABLES; fi
    if [ "$2" -gt 1 ]; then
        printf 'numberOfSubdomains %s;\ncoeffs { n (1 %s 1); order xyz; }\n' "$2" "$2" > system/decomposeRanks
        decomposePar -force > log.decomposePar 2>&1
        mpirun -np "$2" ${GLIBC_TUNABLES:+-x GLIBC_TUNABLES} simpleFoam -parallel > log.simpleFoam 2>&1
    else
        simpleFoam > log.simpleFoam 2>&1
    fi
    grep -o 'ExecutionTime = [0-9.]* s  ClockTime = [0-9.]* s' log.simpleFoam | tail -1 |
        awk -v name="$1" -v it="$iterations" '{printf "%-22s clock %.3f s/it  cpu %.3f s/it\n", name, $7 / it, $3 / it}'
    cd - > /dev/null
}

echo "simpleFoam, quick mesh, $iterations iterations, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
{
    run serial-default-malloc 1 default
    run serial-tuned-malloc 1 tuned
    run 2-ranks-tuned-malloc 2 tuned
} | tee "$work/results.txt"
awk 'NR == 1 { c = $3; u = $6 } { printf "%-22s clock ratio %.2f  cpu ratio %.2f\n", $1, $3 / c, $6 / u }' "$work/results.txt"
echo "cases kept in $work"
