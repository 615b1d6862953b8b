#!/usr/bin/env bash
# Re-blesses the golden images of ONE graph: scripts/update-goldens.sh GRAPH (a name in graphs/,
# e.g. default). First shows what changes: the golden test for that graph reports how many
# pixels differ and writes a diff image (red = differing pixels) for each changed file; then
# the graph's PNGs replace tests/golden/GRAPH/. Look at every new image before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 1 ] || [ ! -f "graphs/$1.json" ]; then
  echo "usage: scripts/update-goldens.sh GRAPH   (one of: $(cd graphs && ls *.json | sed 's/\.json$//' | tr '\n' ' '))" >&2
  exit 2
fi
name=$1
build=${BUILD:-build}
bin=$build/bin/rasterflow
if [ -d "tests/golden/$name" ]; then
  echo "== what changes (golden test for $name):"
  "$build/bin/rasterflow_tests" --gtest_filter="Graphs/GoldenTest.*/$name" --gtest_brief=1 || true
  echo "   diff images: $build/golden-out/$name-t1/*.diff.png"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" run -q "graphs/$name.json" -o "$tmp/out"
rm -rf "tests/golden/$name"
mkdir -p "tests/golden/$name"
cp "$tmp"/out/*.png "tests/golden/$name/"
echo "tests/golden/$name: $(ls "tests/golden/$name" | tr '\n' ' ')"
