#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` into a fresh prefix, the consumer
# project of examples/consumer built against it alone, and its e (and the installed Python
# module's) compared, to the last digit, with the program's `collide --json`.
# Usage: install_consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR PENDULAR_BIN
set -euo pipefail
build=$1 source=$2 work=$3 pendular=$4
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in include/pendular/pendular.hpp lib/cmake/pendular/pendularConfig.cmake; do
  [ -f "$work/prefix/$f" ] || { echo "install_consumer: $f was not installed"; exit 1; }
done
cmake -S "$source/examples/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
status=0
for run in "stainless-steel-smooth 0.205" "alumina-44um 0.9" "chrome-steel-14um 0.05"; do
  set -- $run
  got=$("$work/consumer/restitution" "$1" "$2")
  echo "$got"
  e_lib=$(sed -n 's/.* e = \([^ ]*\) .*/\1/p' <<< "$got")
  e_cli=$("$pendular" collide --preset "$1" --v0 "$2" --json | python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["e"]))')
  if python3 -c "import sys; sys.exit(0 if float('$e_lib') == float('$e_cli') else 1)"; then
    echo "  = pendular collide: $e_cli"
  else
    echo "  differs from pendular collide: $e_cli"; status=1
  fi
done
# the installed Python module, from the prefix alone
e_py=$(cd "$work" && PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
  'import pendular; print(repr(pendular.collide(pendular.preset("alumina-smooth"), St=4.0).e))')
e_cli=$("$pendular" collide --preset alumina-smooth --St 4 --json | python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["e"]))')
[ "$e_py" = "$e_cli" ] || { echo "install_consumer: installed module e = $e_py, pendular collide $e_cli"; status=1; }
echo "installed Python module: e = $e_py = pendular collide"
# bad input through the library: exit 2 with the program's message
if msg=$("$work/consumer/restitution" no-such-preset 0.2 2>&1); then
  echo "install_consumer: an unknown preset was accepted"; exit 1
fi
grep -q 'preset = "no-such-preset" is unknown; allowed:' <<< "$msg" || { echo "install_consumer: message: $msg"; exit 1; }
exit $status
