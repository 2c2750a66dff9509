#!/bin/sh
# `swinglab analyze --json` on every bundled recording with truth (and the
# long session generated into the build tree): the spec's JSON shape, the
# swing count (no false swings), event timing, turns and tempo against the
# .truth files. The cases come from tests/analyze_truth.py.
. "$top_srcdir/tests/lib.sh"
if [ -z "$PYTHON3" ]; then
	plan 1; fail "python3 is needed for this test (./bootstrap installs it)"; exit 0
fi
files=$(ls "$top_srcdir"/recordings/*.swrec)
# The generated long session is in the build tree (the same folder as the
# bundled ones when building in the source tree).
long=$top_builddir/recordings/long-session.swrec
[ -f "$long" ] && [ "$(cd "$top_builddir" && pwd -P)" != "$(cd "$top_srcdir" && pwd -P)" ] && files="$files $long"
out="$scratch/out"
: > "$out"
for f in $files; do
	[ -f "${f%.swrec}.truth" ] || continue
	"$PYTHON3" "$top_srcdir/tests/analyze_truth.py" "$SWINGLAB" "$f" >> "$out"
done
n=$(grep -c '^\(ok\|not ok\)' "$out")
plan "$n"
i=0
while IFS= read -r line; do
	case "$line" in
	"ok - "*) ok "${line#ok - }" ;;
	"not ok - "*) fail "${line#not ok - }" ;;
	esac
done < "$out"
