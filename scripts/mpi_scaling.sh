#!/bin/bash
# The MPI overhead measurement of docs/CLUSTERS.md: 5 WOA iterations of
# configs/paper-robust.toml (500 designs x 50 members = 25 000 crossings) on 1, 2 and 3
# ranks with two threads in all (1 rank x 2 threads; 2 and 3 ranks x 1 thread each),
# twice. Prints the total and optimisation wall times, the best cost (identical on every
# line) and rank 0's traffic line.
#
#     cargo build --release --features mpi && scripts/mpi_scaling.sh [BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/tmdopt}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e 's/max_iterations = 200/max_iterations = 5/' configs/paper-robust.toml > "$work/robust5.toml"
mpi="mpirun --allow-run-as-root --oversubscribe"
for rep in 1 2; do
    for n in 1 2 3; do
        if [ "$n" = 1 ]; then launch="env RAYON_NUM_THREADS=2"; else launch="$mpi -n $n -x RAYON_NUM_THREADS=1"; fi
        start=$(date +%s.%N)
        $launch "$bin" run --config "$work/robust5.toml" --json > "$work/out.json" 2> "$work/err"
        end=$(date +%s.%N)
        python3 - "$work/out.json" "$rep" "$n" "$start" "$end" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rep, n, start, end = sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
print(f"rep {rep} ranks {n} total {end - start:.2f} s, optimisation {d['wall_s']:.2f} s, best {d['best_cost']:.17g}")
PY
        grep "mpi:" "$work/err" || true
    done
done
