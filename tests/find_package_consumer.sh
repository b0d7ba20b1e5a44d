#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds examples/consumer against it with
# find_package(armtune CONFIG): the exported package must work from another CMake project.
set -euo pipefail
build_dir=$1
src_dir=$2
cxx_flags=${3:-}     # the build's own flags (e.g. -fsanitize=... in the debug preset), so the
linker_flags=${4:-}  # consumer links against the installed libraries as they were built
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build_dir" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src_dir/examples/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$tmp/build" -j2 >/dev/null
"$tmp/build/armtune_consumer" "$src_dir/configs/default.toml"
