#!/usr/bin/env bash
# Sets up (packages + Release build), runs the whole test suite, then runs it again built with
# AddressSanitizer + UBSan. Exits non-zero if anything fails. Usage: scripts/test.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/setup.sh" "$top/build"
(cd "$top/build" && ctest --output-on-failure -j"$(nproc)")

echo "== install, then build a consumer with find_package(puppetry)" >&2
cmake --install "$top/build" --prefix "$top/build/stage" >/dev/null
cmake -S "$top/tests/install" -B "$top/build/install-check" -G Ninja -DCMAKE_PREFIX_PATH="$top/build/stage" >/dev/null
cmake --build "$top/build/install-check"
"$top/build/install-check/install_check"

# retarget/ is left out here: libtorch is not instrumented, and its headers under ASan double the build.
echo "== tests under AddressSanitizer + UBSan (without retarget/)" >&2
cmake -S "$top" -B "$top/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUPPETRY_SANITIZE=ON \
  -DPUPPETRY_BUILD_BENCH=OFF -DPUPPETRY_BUILD_RETARGET=OFF
cmake --build "$top/build-asan" --parallel "$(nproc)"
(cd "$top/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j"$(nproc)")
