#!/usr/bin/env bash
# Checks the binary wheel in dist/ as a user without a build toolchain would meet it: a fresh venv,
# `pip install dist/quadcopter-*.whl` timed (at most WHEEL_INSTALL_SECONDS, default 30), then
# tools/check_wheel.py (CVODE, every batch level, an env step, the extension's shared-library needs).
# Where this user may make a private mount namespace (root, unshare), both the install and the check
# run with the C++ compilers and Debian's Eigen and SUNDIALS hidden, as on a bare machine.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
VENV=build/wheel-venv
LIMIT=${WHEEL_INSTALL_SECONDS:-30}

shopt -s nullglob
wheels=(dist/quadcopter-*.whl)
if [ ${#wheels[@]} -ne 1 ]; then
  echo "check-wheel: expected one wheel in dist/, found ${#wheels[@]} (run make wheel)" >&2
  exit 1
fi
rm -rf "$VENV"
"$PYTHON" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip >/dev/null

# With the compilers and Debian's Eigen and SUNDIALS hidden where that can be done (root, unshare).
if tools/bare-machine.sh --no-compiler true 2>/dev/null; then
  bare=(tools/bare-machine.sh --no-compiler)
  where="compilers and Debian Eigen/SUNDIALS hidden"
else
  bare=()
  where="on this machine as it is (not root or no unshare: nothing hidden)"
fi

start=$(date +%s.%N)
"${bare[@]}" "$VENV/bin/python" -m pip install -q --no-compile "${wheels[0]}"
end=$(date +%s.%N)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
echo "check-wheel: pip install ${wheels[0]} took ${seconds} s (limit ${LIMIT} s), ${where}"
awk -v s="$seconds" -v l="$LIMIT" 'BEGIN { exit !(s <= l) }' || { echo "check-wheel: the install took longer than ${LIMIT} s" >&2; exit 1; }

# The env check needs gymnasium (the [envs] extra): installed after the timed install.
"$VENV/bin/python" -m pip install -q "gymnasium>=1.0"
"${bare[@]}" "$VENV/bin/python" tools/check_wheel.py
