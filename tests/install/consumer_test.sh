#!/usr/bin/env bash
# Installs the build to a temporary prefix and uses it as a user would: the installed program runs the
# default catch from outside the source tree (its trial.json is the reference) and passes `regress`
# against its installed references (and the build tree's program against its checkout's);
# examples/consumer is configured against the prefix with find_package(eyecatch), built with the
# default flags and with -march=native (AVX-512 here: another Eigen alignment than the library's
# unless the exported definitions pin it), and each build must report exactly the reference outcome
# and numbers.
# With `python`, the installed Python package must import from the prefix with only PYTHONPATH set.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR [python|no-python]
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
python=${3:-no-python}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
cmake=${CMAKE:-cmake}
fail() { echo "consumer_test: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "install failed"; }
for f in bin/eyecatch lib/cmake/eyecatch/eyecatchConfig.cmake lib/cmake/eyecatch/eyecatchConfigVersion.cmake \
         lib/cmake/eyecatch/eyecatchTargets.cmake lib/libeyecatch_sim.a include/eyecatch/sim/closed_loop.h \
         include/eyecatch/core/abi_check.h share/eyecatch/golden/regress.json share/eyecatch/plot_trial.py \
         share/eyecatch/scenes/default.yaml; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
if find "$prefix/include" -name internal | grep -q .; then fail "internal headers installed"; fi

# The installed program, run away from the source tree, uses its installed data.
cd "$tmp"
"$prefix/bin/eyecatch" regress --help | grep -q -- "$prefix/share/eyecatch/golden" ||
  fail "the installed eyecatch regress does not default to $prefix/share/eyecatch/golden"
"$prefix/bin/eyecatch" regress --quiet > "$tmp/regress.log" || { cat "$tmp/regress.log"; fail "the installed regress failed"; }
# So does the build tree's program (its share/eyecatch links the checkout's references).
"$build/bin/eyecatch" regress --quiet > "$tmp/regress_build.log" ||
  { cat "$tmp/regress_build.log"; fail "the build tree's regress, run outside the checkout, failed"; }
"$prefix/bin/eyecatch" catch --out "$tmp/ref" --set output.eye_frames=false --set output.video=false \
  --set output.plots=false > /dev/null

for flags in "" "-march=native"; do
  b=$tmp/consumer${flags:+-native}
  "$cmake" -S "$src/examples/consumer" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_CXX_FLAGS="$flags" > "$b.log" 2>&1 || { cat "$b.log"; fail "configure failed (flags '$flags')"; }
  "$cmake" --build "$b" -j 1 >> "$b.log" 2>&1 || { cat "$b.log"; fail "build failed (flags '$flags')"; }
  "$b/catch_default" "$b.json" > "$b.out" || fail "the consumer failed (flags '$flags')"
  echo "flags '$flags': $(cat "$b.out")"
  # Every field of the trial, exactly (the wall-clock ones aside).
  /usr/bin/python3 - "$tmp/ref/trial.json" "$b.json" "$flags" <<'PY'
import json, sys
ref, got = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("wall_s", "timing"): ref.pop(k, None)
bad = [f"{k}: consumer {got.get(k)!r}, eyecatch catch {v!r}" for k, v in ref.items() if got.get(k) != v]
bad += [f"{k}: not in trial.json" for k in got if k not in ref]
if bad: sys.exit(f"consumer_test: the consumer built with flags '{sys.argv[3]}' differs from trial.json:\n  " + "\n  ".join(bad))
PY
done
if [ "$python" = python ]; then
  PYTHONPATH=$prefix/lib/python3/dist-packages /usr/bin/python3 -B - "$prefix" <<'PY' || fail "the installed Python package does not work"
import sys, eyecatch
assert eyecatch.__file__.startswith(sys.argv[1]), eyecatch.__file__
loop = eyecatch.ClosedLoop(eyecatch.load_scene(set={"duration_s": 0.1}))
assert loop.step() and loop.eye_frame().shape == (256, 256, 3)
assert len(loop.result().timeline()["t_s"]) >= 1
import eyecatch.torch
assert eyecatch.torch.__file__.startswith(sys.argv[1]), eyecatch.torch.__file__
PY
  echo "the installed Python package imports from $prefix"
fi
echo "consumer_test: both builds report the library's outcome"
