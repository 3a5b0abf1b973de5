#!/usr/bin/env bash
# Pinocchio as a benchmark peer, in one command:
#
#   scripts/pinocchio.sh [ROBOT...]
#
# ROBOT: ur5e, panda, humanoid, chain32 (fixed base), quadruped_floating,
# humanoid_floating (a free-flyer root: Pinocchio's JointModelFreeFlyer
# against the module generated with --floating-base). A robot runs when its
# name contains any ROBOT argument (`humanoid` selects both humanoids,
# `floating` both floating-base robots); default: all.
#
# 1. installs the `pin` 4.1.0 wheel from PyPI (with its cmeel-* dependencies,
#    and the Eigen and urdfdom headers the wheel leaves out) into a virtualenv
#    under the target directory ($CARGO_TARGET_DIR or ./target, /pinocchio);
# 2. compiles benches/pinocchio/harness.cpp against it with g++ -O3
#    -march=native (once; again when the source changes);
# 3. runs `cargo bench -p symdyn-benches --bench pinocchio` with
#    SYMDYN_PINOCCHIO_HARNESS pointing at the harness: the same URDFs and
#    inputs on both sides, agreement checked first, then alternating timed
#    batches (see benches/pinocchio.rs). Output: the table on stdout.
#    Fails (non-zero) if the two disagree on any input.
#
# Skips (exit status 0, with a message) when python3 -m venv, the wheel or a
# C++ compiler is not available. Environment: CXX (default g++), PYTHON
# (default python3).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
dir=$target/pinocchio
cxx=${CXX:-g++}
python=${PYTHON:-python3}

skip() {
    echo "pinocchio: skipped: $*" >&2
    exit 0
}

command -v "$cxx" >/dev/null 2>&1 || skip "no C++ compiler ($cxx)"
command -v "$python" >/dev/null 2>&1 || skip "no $python"
mkdir -p "$dir"
if [ ! -x "$dir/venv/bin/python" ]; then
    "$python" -m venv "$dir/venv" || skip "$python -m venv failed"
fi
if [ ! -f "$dir/venv/.installed" ]; then
    "$dir/venv/bin/pip" install --quiet pin==4.1.0 cmeel-eigen==3.4.1 cmeel-urdfdom-headers==3.0.0 ||
        skip "could not install the pin wheel from PyPI"
    touch "$dir/venv/.installed"
fi
prefix=$("$dir/venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')
[ -f "$prefix/include/pinocchio/algorithm/rnea.hpp" ] || skip "no Pinocchio headers under $prefix"

harness=$dir/harness
source=$root/benches/pinocchio/harness.cpp
if [ ! -x "$harness" ] || [ "$source" -nt "$harness" ]; then
    echo "pinocchio: compiling the harness (a few minutes: Pinocchio is header templates)" >&2
    # The wheel's alignment and allocator (see harness.cpp); the Boost limits
    # are the ones Pinocchio's CMake targets export. -Wno-stringop-overread:
    # GCC 12 false positives in Pinocchio's composite joint (not used here).
    "$cxx" -std=c++17 -O3 -march=native -DNDEBUG -Wno-stringop-overread \
        -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1 \
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
        -DPINOCCHIO_WITH_URDFDOM \
        -I"$prefix/include" -I"$prefix/include/eigen3" \
        -I"$prefix/include/urdfdom_headers" -I"$prefix/include/urdfdom" \
        "$source" -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
        -lpinocchio_parsers -lpinocchio_default -lurdfdom_model \
        -o "$harness.tmp"
    mv "$harness.tmp" "$harness"
fi

cd "$root"
SYMDYN_PINOCCHIO_HARNESS=$harness exec cargo bench -p symdyn-benches --bench pinocchio -- "$@"
