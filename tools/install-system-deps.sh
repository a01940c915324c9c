#!/usr/bin/env bash
# Installs the Debian (12, bookworm) packages the project needs, only those missing. Idempotent and
# quick when everything is present. Without root (and without password-less sudo) it prints the
# command to run. `install-system-deps.sh core` is what the Python package and the demo build with
# (Eigen, SUNDIALS for CVODE): everything that changes the extension, so that `make demo` and
# `make test` build it once; `install-system-deps.sh test` (the default) adds Catch2 for the C++
# tests and qemu-user, whose CPU models without AVX run the batched engine's baseline path in the tests.
# SKIP_SYSTEM_DEPS=1 skips the check (for machines that provide the tools another way).
set -euo pipefail
[ "${SKIP_SYSTEM_DEPS:-0}" = 1 ] && exit 0

packages=(g++ make cmake ninja-build libeigen3-dev libsundials-dev)
if [ "${1:-test}" != core ]; then packages+=(catch2 qemu-user); fi
# The virtual environment needs the venv module; Debian's own python3 ships it separately.
if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then packages+=(python3-venv); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-system-deps: missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo apt-get update -qq
  sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-system-deps: not root; run this, then try again:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
