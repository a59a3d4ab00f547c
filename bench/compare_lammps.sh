#!/usr/bin/env bash
# Times silodem and LAMMPS on the same settled packing, one after the other, on one core each,
# and prints both rates and their ratio. Usage: bench/compare_lammps.sh [path/to/silodem] [steps]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/app/silodem}
steps=${2:-4000}
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin" bench --large-n 0 --threads 1 --steps "$steps" --write-lammps "$tmp/pack.data" > "$tmp/silodem.txt"
ours=$(awk '/^particle-steps\/s:/ {print $2}' "$tmp/silodem.txt")
(cd "$tmp" && OMP_NUM_THREADS=1 lmp -in "$here/lammps/in.silo" -var data "$tmp/pack.data" \
   -var steps "$steps" -var radius 5 -log "$tmp/log.lammps" -screen none)
# The last "Loop time" line is the timed run (the first is the warm-up).
theirs=$(awk '/^Loop time of/ {t=$4; s=$9; n=$12} END {printf "%.6g", n*s/t}' "$tmp/log.lammps")
cat "$tmp/silodem.txt" | grep -v '^particle-steps/s:'
echo "silodem (1 thread): $ours particle-steps/s"
echo "LAMMPS  (1 core):   $theirs particle-steps/s"
awk -v a="$ours" -v b="$theirs" 'BEGIN {printf "ratio silodem/LAMMPS: %.2f\n", a/b}'
