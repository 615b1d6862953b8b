#!/usr/bin/env bash
# Installs the Debian packages RasterFlow needs, only those that are missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libglm-dev libopenmesh-dev nlohmann-json3-dev libcli11-dev libpng-dev
  libdeflate-dev            # the PNG writer's Adler-32 (SIMD)
  libjpeg62-turbo-dev       # JPEG textures (OBJ materials' map_Kd)
  libtbb-dev  # thread pool of the geometry stages
  libgtest-dev libgmock-dev libbenchmark-dev
  libvtk9-dev xvfb xauth libgl1-mesa-dri
  libosmesa6-dev            # make bench-mesa: Mesa's GL (llvmpipe, softpipe) as the peer
  libembree-dev             # visibility.embree: Intel Embree 3 beside the textbook ray caster
  libopenmpi-dev openmpi-bin  # mpirun -np N rasterflow run: sort-last rendering over MPI
  assimp-testmodels
  graphviz                  # rasterflow explain --svg (dot -Tsvg)
  chromium                  # tests of report.html in a real browser (headless)
  clang libclang-rt-14-dev  # make fuzz: clang with libFuzzer
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "installing missing packages: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "error: not root and no sudo: install these packages: ${missing[*]}" >&2
    exit 2
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
