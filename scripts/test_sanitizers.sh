#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer: CMakePresets.json's asan
# preset (build-asan/, -O1 -g, no -march=native, no benchmarks), built and run with ctest. -O1, as
# the sanitizers' own documentation advises: the ASan build is most of CI's time, and -O2 compiled
# its slowest file (test_table_kernel.cpp) in 250 s against -O1's 153 s. At -O1 with the
# sanitizers g++ 12 warns -Wmaybe-uninitialized inside libstdc++'s <regex> (std::function moves
# of _NFA states, in each of the three files that use it), so the preset turns that one warning
# off; the default build keeps it.
# Any sanitizer report fails the test it happens in. JOBS overrides the parallelism.
#   scripts/test_sanitizers.sh          the whole suite
#   scripts/test_sanitizers.sh --ci     all but the three tests that only drive outside compilers
#                                       (render_compile, embed_example, interactive_app: the code
#                                       they compile is not instrumented, so ASan adds nothing
#                                       there but time)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/jinja_python.sh test_sanitizers
# low_memory never runs here: ASan reserves terabytes of shadow address space, which its
# `ulimit -v` forbids. Nor MemoryEstimate.*: it holds the estimate against the process's measured
# peak, which under ASan is the shadow memory and the quarantine's (442 MB against the plain
# build's 79); the default suite runs it.
exclude=(-E '^(low_memory|MemoryEstimate\..*)$')
case "${1:-}" in
  "") ;;
  --ci) exclude=(-E '^(low_memory|MemoryEstimate\..*|render_compile|embed_example|interactive_app)$') ;;
  *) echo "usage: scripts/test_sanitizers.sh [--ci]" >&2; exit 2 ;;
esac
jobs="${JOBS:-$(nproc)}"
# ASAN_OPTIONS and UBSAN_OPTIONS come from the asan configure preset, which its build preset
# inherits too: what runs at build time (test discovery, stvk_add_model's precompute) is
# instrumented as well.
start=$(date +%s)
cmake --preset asan -DPython3_EXECUTABLE="$py" >/dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs" "${exclude[@]}"
echo "test_sanitizers: tests passed under ASan + UBSan in $(( $(date +%s) - start )) s"
