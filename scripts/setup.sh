#!/usr/bin/env bash
# Sets up a Debian 12 machine (as root) and builds imuposer into build/.
# Idempotent: installs only the Debian packages that are missing, then configures and builds.
#   bash scripts/setup.sh            release build (programs, tests, benchmarks) in build/
#   bash scripts/setup.sh --sanitize AddressSanitizer/UBSan build in build-asan/
#   bash scripts/setup.sh --sanitize TARGET...  … of these targets only (.ci/run: the unit tests')
#   bash scripts/setup.sh --fuzz     libFuzzer targets (clang) in build-fuzz/
set -euo pipefail
cd "$(dirname "$0")/.."

mode=release
case "${1:-}" in
  "") ;;
  --sanitize) mode=asan ;;
  --fuzz) mode=fuzz ;;
  *) echo "setup.sh: unknown option '$1' (expected --sanitize or --fuzz)" >&2; exit 2 ;;
esac
[ $# -gt 0 ] && shift
targets=("$@")
if [ ${#targets[@]} -gt 0 ] && [ "$mode" != asan ]; then
  echo "setup.sh: targets (${targets[*]}) go after --sanitize only" >&2
  exit 2
fi

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libzip-dev zlib1g-dev libassimp-dev
  libosmesa6-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libcairo2-dev fonts-dejavu-core
  libtorch-dev libopenblas-dev libgloo-dev   # libgloo-dev: the Gloo headers of libtorch's distributed engine (train --world-size)
  slurm-wlm munge               # tests: a single-node Slurm cluster runs the job scripts (scripts/slurm/)
  python3-torch python3-numpy   # tests: a TorchScript module exported as a PyTorch user would
  python3-scipy                 # tests: pickles in the layouts of SMPL .pkl (scipy.sparse) and DIP-IMU
  chromium                      # tests: the MP4s play in a browser's <video>
  libgtest-dev libgmock-dev libbenchmark-dev
)
[ "$mode" = fuzz ] && packages+=(clang libclang-rt-14-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "setup: run as root to install packages (or install them: ${missing[*]})" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Bandai-Namco dataset-2 (../shared/data, when present) is read unpacked, under build/data/ (never the repository).
bandai=../shared/data/mocap/bandai-namco-2/bandai-namco-2.tar.xz
bandai_dir=build/data/dataset/Bandai-Namco-Research-Motiondataset-2/data
if [ -f "$bandai" ] && [ ! -f "$bandai_dir/.unpacked" ]; then
  echo "setup: unpacking $bandai into build/data/"
  mkdir -p build/data
  tar -xJf "$bandai" -C build/data/ && touch "$bandai_dir/.unpacked"
fi

jobs=$(nproc)
case "$mode" in
  release)
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
    cmake --build build -j "$jobs" ;;
  asan)
    cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIMUPOSER_SANITIZE=ON -DIMUPOSER_BUILD_BENCH=OFF
    cmake --build build-asan -j "$jobs" ${targets[@]:+--target "${targets[@]}"} ;;
  fuzz)
    CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIMUPOSER_FUZZ=ON \
      -DIMUPOSER_BUILD_TESTS=OFF -DIMUPOSER_BUILD_BENCH=OFF
    cmake --build build-fuzz -j "$jobs" --target npz_fuzz npz_fuzz_seeds pickle_fuzz bvh_fuzz asf_amc_fuzz packet_fuzz ;;
esac
