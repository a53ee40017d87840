#!/usr/bin/env bash
# How much workpiece the forces need: the paper's geometry (2.0 × 0.3 mm, 1.0 mm of cut) at 17
# rows (dx = 18.75 µm) against a workpiece shortened ahead of the tool's last position and one
# with less height below the cut (the same dx: 13 rows over 0.225 mm). Two runs at a time, one
# thread each; prints one JSON line per variant.
#     scripts/workpiece_study.sh results/workpiece
set -euo pipefail
out=${1:-results/workpiece}
mkdir -p "$out"
run() {   # name, overrides...
    local name=$1; shift
    NUMBA_NUM_THREADS=1 sphcut run cases/ti6al4v.toml --out "$out/$name" --json \
        --set output.snapshots=0 "$@" > "$out/$name.json" 2> "$out/$name.log" || true
}
run paper --set workpiece.particles_over_height=17 &
run short --set workpiece.particles_over_height=17 --set workpiece.length_mm=1.6 &
wait
run thin --set workpiece.particles_over_height=13 --set workpiece.height_mm=0.225 &
run both --set workpiece.particles_over_height=13 --set workpiece.height_mm=0.225 \
    --set workpiece.length_mm=1.45 &
wait
for v in paper short thin both; do
    python -c "import json,sys; b=json.load(open('$out/$v.json')); f=b['forces']; \
print('$v', b['n_particles'], b['n_steps'], round(b['wall_time_s'],1), \
round(f['Fc'],1), round(f['Fc_sem'],1), round(f['Ft'],1), round(f['Ft_sem'],1))"
done
