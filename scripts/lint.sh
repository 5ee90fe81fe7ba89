#!/usr/bin/env bash
# The lint of CI: clang-format (the repository's .clang-format) over the hand-written C++ and
# pyflakes over the Python. Prints every finding and exits non-zero if there is one. The
# committed output in generated/ is the renderer's to format, not this check's.
#   scripts/lint.sh
set -euo pipefail
cd "$(dirname "$0")/.."
for tool in clang-format pyflakes3; do
  command -v "$tool" >/dev/null || { echo "lint: $tool not found; run scripts/setup.sh" >&2; exit 1; }
done
status=0
# find rather than git ls-files, so that a file not yet added is checked too.
mapfile -t cxx < <(find generator runtime tests bench fuzz examples \
  -type d \( -name 'build*' -o -name __pycache__ \) -prune -o \
  -type f \( -name '*.cpp' -o -name '*.hpp' \) -print | sort)
mapfile -t python < <(find generator/render tests bench examples \
  -type d \( -name 'build*' -o -name __pycache__ \) -prune -o -type f -name '*.py' -print | sort)
if ! clang-format --dry-run -Werror "${cxx[@]}"; then
  echo "lint: clang-format findings above; fix them with clang-format -i FILE" >&2
  status=1
fi
if ! pyflakes3 "${python[@]}"; then
  echo "lint: pyflakes findings above" >&2
  status=1
fi
if [ "$status" = 0 ]; then
  echo "lint: ${#cxx[@]} C++ and ${#python[@]} Python files clean"
fi
exit "$status"
