#!/usr/bin/env bash
# Installs the Debian packages this project needs, when they are missing.
# Uses apt-get (through sudo when not root) and says what it installs.
# Also fetches, once, the Debian kernel package used by the vcan VM tests (see scripts/vm/),
# unless called with --no-vm.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential pkg-config          # compiler, make, pkg-config
  libcmocka-dev                       # unit tests
  liblcm-dev liblcm-bin               # LCM transport, lcm-gen, lcm-logger, lcm-logplayer
  libjansson-dev                      # scenario files (JSON)
  libosmesa6-dev libpng-dev           # headless rendering
  zlib1g-dev                          # crc32 as the reference of the sweep journal's checksum
  gnuplot-nox                         # plots (pngcairo terminal)
  ffmpeg                              # MP4 from rendered frames
  can-utils python3-can python3-venv  # tools on the CAN bus; venv for cantools
  python3-dev                         # Python.h for the Python package's C extension (python/)
  gcc-arm-none-eabi libnewlib-arm-none-eabi   # firmware builds for Cortex-M0+, M3, M4F, M7
  gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf # firmware build for RV32IMAC
  qemu-system-x86 busybox-static cpio iproute2 xz-utils # the vcan VM
  libmujoco-dev                       # side-by-side benchmark
  libeigen3-dev                       # Pinocchio's C++ ABA in the side-by-side benchmark (bench_pinocchio.py)
  valgrind cppcheck clang             # checks
  qemu-system-arm                     # runs the Cortex-M images (microbit, mps2-an385/-an386/-an500)
  qemu-system-misc                    # runs the RV32IMAC images (virt)
  slurm-wlm munge                     # sweeps as Slurm job arrays (tests/sweep/test_slurm.sh)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q "${missing[@]}"
fi

# The vcan VM needs Debian's stock kernel; fetched once into the cache folder, for the
# tests and benchmarks only (`deps.sh --no-vm`, as `make run` calls it, skips it).
if [ "${1:-}" != "--no-vm" ] && [ -x scripts/vm/fetch-kernel.sh ]; then
  scripts/vm/fetch-kernel.sh
fi
