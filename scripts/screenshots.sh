#!/usr/bin/env bash
# The screenshots of docs/img/: each kind of report.html of the shipped examples, the top
# of the page as a reader first sees it (1000 × 1500 px), rendered by headless chromium.
# Run from the repository after `cargo build --release`: bash scripts/screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
T=target/release/tmdopt
tmp=$(mktemp -d)
$T bench --config configs/bench-coco-quick.toml --out "$tmp/bench" >/dev/null
$T study paper --quick --out "$tmp/study-paper" >/dev/null 2>&1
$T study pareto --quick --out "$tmp/study-pareto" >/dev/null 2>&1
$T assess --config configs/designs/paper-s1-optimum.toml --out "$tmp/assess" >/dev/null
$T run --config configs/cma-es-f9.toml --out "$tmp/run" >/dev/null
$T simulate --out "$tmp/simulate" >/dev/null
mkdir -p docs/img
for r in bench study-paper study-pareto assess run simulate; do
    chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1000,1500 \
        --host-resolver-rules="MAP * ~NOTFOUND" --screenshot="docs/img/report-$r.png" \
        "file://$tmp/$r/report.html" >/dev/null 2>&1
done
# The bench's ECDF and convergence figures on their own, as they appear in its report.
for f in ecdf_5D_all convergence_bbob-f8-5d; do
    chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=900,560 \
        --screenshot="docs/img/$f.png" "file://$tmp/bench/$f.svg" >/dev/null 2>&1
done
ls -la docs/img
