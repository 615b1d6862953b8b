#!/usr/bin/env bash
# Re-renders every graph in graphs/ and stores its PNGs as the golden images in tests/golden/.
# Look at every image before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD:-build}/bin/rasterflow
for graph in graphs/*.json; do
  name=$(basename "$graph" .json)
  tmp=$(mktemp -d)
  "$bin" run -q "$graph" -o "$tmp/out"
  rm -rf "tests/golden/$name"
  mkdir -p "tests/golden/$name"
  cp "$tmp"/out/*.png "tests/golden/$name/"
  rm -rf "$tmp"
  echo "tests/golden/$name: $(ls "tests/golden/$name" | tr '\n' ' ')"
done
