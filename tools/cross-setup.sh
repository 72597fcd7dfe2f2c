#!/usr/bin/env bash
# Installs what `cargo xtask fmus` needs to build the FMUs for every platform they ship for,
# and what the tests need to run or inspect those builds (Debian 12, as root):
# - Windows x86-64: the rustup target, the MinGW-w64 linker (gcc-mingw-w64-x86-64), wine64
#   to run the test driver;
# - Linux aarch64: the rustup target, zig as the cross linker (PyPI `ziglang`, driven by
#   `cargo-zigbuild`), qemu-user with the arm64 C library (libc6-arm64-cross) to run it;
# - macOS x86-64 and arm64: the rustup targets, LLVM's Mach-O linker (lld: ld64.lld) with the
#   libSystem stubs that the same zig package ships (no Apple SDK), llvm-lipo (llvm) for the
#   universal library of FMI 2.0; llvm (llvm-readobj, llvm-nm, llvm-objdump) also reads the
#   ELF, PE and Mach-O tables of the static checks.
# Each part is skipped when present. Nothing here is needed for a Linux-only build
# (`FMU_PLATFORMS=linux cargo xtask fmus`).
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive
apt_packages=(gcc-mingw-w64-x86-64 wine64 qemu-user libc6-arm64-cross llvm lld)
if ! dpkg -s "${apt_packages[@]}" >/dev/null 2>&1; then
  apt-get update -qq
  # Without recommends: wine64's pull in fonts, gstreamer and X libraries the tests never use.
  apt-get install -y -qq --no-install-recommends "${apt_packages[@]}" >/dev/null
fi
targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin)
installed=$(rustup target list --installed)
for t in "${targets[@]}"; do
  grep -qx "$t" <<<"$installed" || rustup target add "$t"
done
# zig and cargo-zigbuild, in the venv the Python tests use (tools/test.sh).
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tools/cross-requirements.txt
