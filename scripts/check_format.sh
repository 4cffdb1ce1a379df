#!/usr/bin/env bash
# Checks that every tracked C++ file is formatted with the repository's
# .clang-format (clang-format 14), except those listed in
# scripts/format-pending.txt (not yet formatted; remove a line once its file is).
# Usage: scripts/check_format.sh [--fix]   (--fix formats the offending files in place)
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format)}
if ! "$CLANG_FORMAT" --version | grep -q 'version 14\.'; then
  echo "check_format: clang-format 14 needed, found: $("$CLANG_FORMAT" --version)" >&2
  exit 2
fi
pending=scripts/format-pending.txt
list_sources() {
  git ls-files '*.cc' '*.h' '*.cpp' '*.hpp' 2>/dev/null ||
    find . -path ./build -prune -o -path './build-*' -prune -o -path ./tools -prune -o \
      \( -name '*.cc' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' \) -print |
    sed 's|^\./||' | sort
}
mapfile -t files < <(list_sources | grep -vxF -f <(grep -v '^#' "$pending" 2>/dev/null || true))
skipped=$(grep -cv '^#' "$pending" 2>/dev/null || true)
# One clang-format run; each unformatted file is named in its "error:" lines.
mapfile -t bad < <("$CLANG_FORMAT" --style=file --dry-run --Werror "${files[@]}" 2>&1 |
  sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error:.*/\1/p' | sort -u)
if [ "${#bad[@]}" -gt 0 ] && [ "${1:-}" = --fix ]; then
  "$CLANG_FORMAT" --style=file -i "${bad[@]}"
  echo "check_format: formatted ${#bad[@]} files: ${bad[*]}"
  exit 0
fi
if [ "${#bad[@]}" -gt 0 ]; then
  echo "check_format: ${#bad[@]} files differ from .clang-format (scripts/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ok, ${#files[@]} files (${skipped:-0} pending in $pending)"
