#!/usr/bin/env bash
# Runs a command as on a machine without Debian's Eigen and SUNDIALS (and, with --no-compiler, without
# the C/C++ compilers): in a private mount namespace (unshare -m, root only) where those paths are
# covered by empty ones. Nothing outside the command sees a change, and nothing is uninstalled.
#   tools/bare-machine.sh [--no-compiler] COMMAND [ARGS...]
# Without root or unshare it says so and exits 3 (tools/check-wheel.sh then checks as the machine is).
set -euo pipefail
hide_compilers=0
if [ "${1:-}" = "--no-compiler" ]; then hide_compilers=1; shift; fi
[ $# -ge 1 ] || { echo "usage: $0 [--no-compiler] COMMAND [ARGS...]" >&2; exit 2; }
if [ "$(id -u)" -ne 0 ] || ! unshare -m true 2>/dev/null; then
  echo "bare-machine: needs root and unshare -m to hide the system's packages" >&2
  exit 3
fi

hidden=()
for p in /usr/include/eigen3 /usr/share/eigen3 /usr/lib/cmake/eigen3 /usr/include/sundials /usr/include/cvode \
         /usr/include/cvodes /usr/include/nvector /usr/include/sunlinsol /usr/include/sunmatrix \
         /usr/include/sunnonlinsol /usr/include/sunmemory /usr/include/sunadaptcontroller \
         /usr/lib/x86_64-linux-gnu/cmake/sundials /usr/lib/x86_64-linux-gnu/libsundials_*; do
  [ -e "$p" ] && hidden+=("$p")
done
if [ "$hide_compilers" = 1 ]; then
  for p in /usr/bin/g++* /usr/bin/c++ /usr/bin/gcc* /usr/bin/cc /usr/bin/x86_64-linux-gnu-g++* \
           /usr/bin/x86_64-linux-gnu-gcc* /usr/bin/clang*; do
    [ -e "$p" ] && hidden+=("$p")
  done
fi

empty=$(mktemp -d)
trap 'rmdir "$empty" 2>/dev/null || true' EXIT
# Inside: bind an empty folder over each hidden folder, /dev/null over each file, then run the command.
script='set -e; n=$1; shift; for ((i = 0; i < n; i++)); do p=$1; shift
  if [ -d "$p" ]; then mount --bind "$EMPTY" "$p"; else mount --bind /dev/null "$p"; fi; done; exec "$@"'
EMPTY="$empty" unshare -m bash -c "$script" bare-machine "${#hidden[@]}" "${hidden[@]}" "$@"
