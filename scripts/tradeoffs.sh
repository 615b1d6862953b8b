#!/usr/bin/env bash
# Regenerates the "What accuracy costs" tables and plots: runs `rasterflow compare` on every
# graphs/tradeoff_*.json, writes docs/tradeoffs/NAME.png (the plot) and puts one Markdown
# table per graph into README.md between the tradeoffs:begin and tradeoffs:end markers.
# Each variant is timed in interleaved rounds until its 95 % interval is within ±3 % of its
# median (at least REPEAT rounds, at most 40): ★ marks the Pareto front drawn on those
# intervals, and "no measurable difference" is said where they overlap.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD:-build}/bin/rasterflow
repeat=${REPEAT:-10}
run=()
if [ -z "${DISPLAY:-}" ]; then run=(xvfb-run -a); fi
mkdir -p docs/tradeoffs
tables=$(mktemp)
trap 'rm -f "$tables"' EXIT

compare() { # NAME TITLE ARGS...
  local name=$1 title=$2
  shift 2
  local out=out/tradeoffs/$name
  echo "== $name: rasterflow compare graphs/$name.json $*" >&2
  "${run[@]}" "$bin" compare "graphs/$name.json" "$@" --repeat "$repeat" -o "$out" > /dev/null
  cp "$out/tradeoff.png" "docs/tradeoffs/$name.png"
  {
    echo "#### $title"
    echo
    echo "\`rasterflow compare graphs/$name.json $*\`"
    echo
    echo "| variant | ms: median [95 % interval] (runs) | vs reference | id mismatches | mean colour error | PSNR (dB) | max depth error |"
    echo "|---|---:|---|---:|---:|---:|---:|"
    # compare.csv is RFC 4180 (labels may hold quoted commas): read it with a CSV parser.
    python3 - "$out/compare.csv" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    label = r["label"] + (" (reference)" if r["reference"] == "1" else "")
    if r["status"] != "ok":
        print(f"| {label} | failed: {r['error']} | | | | | |")
        continue
    if r["pareto"] == "1":
        label += " ★"
    verdict = "" if r["reference"] == "1" else r["vs_reference"]
    print(f"| {label} | {float(r['total_ms_median']):.2f} [{float(r['total_ms_ci_low']):.2f}, "
          f"{float(r['total_ms_ci_high']):.2f}] ({r['runs']}) | {verdict} | {r['id_mismatch_pixels']} "
          f"({float(r['id_mismatch_percent']):.3f}%) | {float(r['color_mean_error']):.5f} | "
          f"{r['psnr_db']} | {float(r['depth_max_error']):.2g} |")
PY
    echo
    echo "![$title](docs/tradeoffs/$name.png)"
    echo
  } >> "$tables"
}

# graphs/tradeoffs.txt: GRAPH | TITLE | ARGS, one sweep a line.
while IFS='|' read -r name title args <&3; do
  name=$(echo "$name" | xargs)
  case "$name" in ''|'#'*) continue ;; esac
  title=$(echo "$title" | sed 's/^ *//; s/ *$//')
  # shellcheck disable=SC2086 # the arguments are split at spaces on purpose
  compare "$name" "$title" $args
done 3< graphs/tradeoffs.txt
# Splice the tables into README.md.
awk -v tables="$tables" '
  /<!-- tradeoffs:begin -->/ { print; while ((getline line < tables) > 0) print line; skip = 1; next }
  /<!-- tradeoffs:end -->/ { skip = 0 }
  !skip { print }' README.md > README.md.new
mv README.md.new README.md
echo "updated README.md and docs/tradeoffs/*.png" >&2
