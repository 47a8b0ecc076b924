#!/bin/bash
# make format-check: the C files under src/, include/ and tests/ that do not
# follow .clang-format, each with how many of its lines clang-format would
# change, and the totals. Exit 1 if any file differs, 2 without
# clang-format (apt-get install clang-format). Changes nothing; the tree is
# reformatted in one commit (clang-format -i), not by this.
set -u
cd "$(dirname "$0")/.."
cf=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}
if [ -z "$cf" ]; then
  echo "format-check: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
files=0 lines=0 bad=0 all=0
while read -r f; do
  files=$((files + 1))
  all=$((all + $(wc -l <"$f")))
  n=$("$cf" --style=file "$f" | diff "$f" - | grep -c '^<')
  if [ "$n" -gt 0 ]; then
    printf '%5d %s\n' "$n" "$f"
    bad=$((bad + 1))
    lines=$((lines + n))
  fi
done < <(git ls-files 'src/*.c' 'src/*.h' 'include/*.h' 'tests/*.c' 'tests/*.h')
echo "format-check: $bad of $files files differ from .clang-format ($lines of $all lines would change; $("$cf" --version | sed 's/.*version /clang-format /'))"
[ "$bad" -eq 0 ]
