#!/usr/bin/env bash
# Regenerates the option tables in docs/stages/*.md from the binary's
# `scan2bim convert --print-options=markdown` (the options' single definition:
# the Visit() entries), so the docs cannot drift from the code. A table sits
# between
#   <!-- BEGIN OPTIONS section... -->   and   <!-- END OPTIONS -->
# (sections as in the report's "options": read, frame, origins, ...).
# Usage: scripts/gen_option_docs.sh [--check] [SCAN2BIM]
#   --check: change nothing, exit 1 when a table differs (a CTest test runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = --check ]; then check=1; shift; fi
bin=${1:-build/src/app/scan2bim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" convert --print-options=markdown > "$tmp/all.md"
# One file per section: the lines after "## name" up to the next heading.
awk -v dir="$tmp" '/^## /{f = dir "/" $2 ".table"; next} f && NF {print > f}' "$tmp/all.md"
stale=0
for doc in docs/stages/*.md; do
  awk -v dir="$tmp" -v doc="$doc" '
    /^<!-- BEGIN OPTIONS .* -->$/ {
      print; skipping = 1
      for (i = 4; i < NF; i++) {
        f = dir "/" $i ".table"
        if ((getline line < f) <= 0) { print doc ": no option section " $i > "/dev/stderr"; exit 2 }
        if (NF > 5) print "\n`" $i "`:\n"; else print ""
        do print line; while ((getline line < f) > 0)
        close(f)
      }
      print ""
      next
    }
    /^<!-- END OPTIONS -->$/ { skipping = 0 }
    !skipping { print }' "$doc" > "$tmp/doc.md"
  if ! cmp -s "$doc" "$tmp/doc.md"; then
    if [ $check = 1 ]; then
      echo "gen_option_docs: $doc is out of date (run scripts/gen_option_docs.sh):" >&2
      diff "$doc" "$tmp/doc.md" | head -20 >&2 || true
      stale=1
    else
      cp "$tmp/doc.md" "$doc"
      echo "gen_option_docs: updated $doc"
    fi
  fi
done
[ $stale = 0 ] && [ $check = 1 ] && echo "gen_option_docs: ok, docs/stages/*.md match $bin"
exit $stale
