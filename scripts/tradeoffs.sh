#!/usr/bin/env bash
# Regenerates the "What accuracy costs" tables and plots: runs `rasterflow compare` on every
# graphs/tradeoff_*.json, writes docs/tradeoffs/NAME.png (the plot) and puts one Markdown
# table per graph into README.md between the tradeoffs:begin and tradeoffs:end markers.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD:-build}/bin/rasterflow
repeat=${REPEAT:-5}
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
    echo "| variant | ms (median) | id mismatches | mean colour error | PSNR (dB) | max depth error |"
    echo "|---|---:|---:|---:|---:|---:|"
    # compare.csv: variant,label,reference,total_ms_median,total_ms_min,id_mismatch_pixels,
    # id_mismatch_percent,color_max_error,color_mean_error,psnr_db,depth_max_error,...,pareto
    tail -n +2 "$out/compare.csv" | awk -F, '{
      label = $2; gsub(/"/, "", label); if ($3 == 1) label = label " (reference)";
      if ($NF == 1) label = label " ★";
      printf "| %s | %.2f | %d (%.3f%%) | %.5f | %s | %.2g |\n", label, $4, $6, $7, $9, $10, $11 }'
    echo
    echo "![$title](docs/tradeoffs/$name.png)"
    echo
  } >> "$tables"
}

compare tradeoff_depth "Depth format on a deep scene" \
  --set visibility.depth_format=unorm16,unorm24,float32,float32_reversed
compare tradeoff_subpixel "Subpixel bits on slivers" --set visibility.subpixel_bits=0,4,8,16
compare tradeoff_shading "Flat, Gouraud and Phong on a tight highlight" \
  --set lighting.shading=flat,gouraud,phong
compare tradeoff_visibility "Painter's, z-buffer, ray casting and BSP on interpenetrating objects" \
  --swap visibility=visibility.painter,visibility.zbuffer,visibility.raycast,visibility.bsp
compare tradeoff_clipping "Analytic clipping, guard band and scissoring across the near plane" \
  --swap clip=clip.homogeneous,clip.guardband,clip.none
compare tradeoff_precision "Float vs double transforms 10^6 units from the origin" \
  --set model.precision=float32,float64 --set view.precision=float32,float64
# Splice the tables into README.md.
awk -v tables="$tables" '
  /<!-- tradeoffs:begin -->/ { print; while ((getline line < tables) > 0) print line; skip = 1; next }
  /<!-- tradeoffs:end -->/ { skip = 0 }
  !skip { print }' README.md > README.md.new
mv README.md.new README.md
echo "updated README.md and docs/tradeoffs/*.png" >&2
