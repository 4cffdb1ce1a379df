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
fix=0
[ "${1:-}" = --fix ] && fix=1
pending=scripts/format-pending.txt
bad=()
skipped=0
while IFS= read -r f; do
  if [ -f "$pending" ] && grep -qxF "$f" "$pending"; then
    skipped=$((skipped + 1))
    continue
  fi
  if ! "$CLANG_FORMAT" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    bad+=("$f")
  fi
done < <(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp')
if [ "${#bad[@]}" -gt 0 ] && [ "$fix" = 1 ]; then
  "$CLANG_FORMAT" --style=file -i "${bad[@]}"
  echo "check_format: formatted ${#bad[@]} files: ${bad[*]}"
  exit 0
fi
if [ "${#bad[@]}" -gt 0 ]; then
  echo "check_format: ${#bad[@]} files differ from .clang-format (scripts/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ok ($skipped files pending in $pending)"
