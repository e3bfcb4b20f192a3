#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release) with all cores.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
# The presets use Ninja; a tree configured earlier with another generator is configured afresh
# (CMake refuses to switch generators in place). Only CMake's cache is removed.
cache="build/$preset/CMakeCache.txt"
if [ -f "$cache" ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=Ninja$" "$cache"; then
  echo "build: build/$preset was configured with another generator; configuring it for Ninja"
  rm -rf "$cache" "build/$preset/CMakeFiles"
fi
cmake --preset "$preset" > /dev/null
cmake --build --preset "$preset" -j "$(nproc)"
