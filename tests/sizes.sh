#!/bin/sh
# SPDX-License-Identifier: MIT
# The size limits of the design card, checked on the sources outside
# tests/: no C file above 800 lines, no function above 120 lines. Small
# files with one job and functions that fit a screen or two are what a
# newcomer can read; a limit nobody measures creeps up one line at a time.
. "$top_srcdir/tests/lib.sh"
plan 5
cd "$top_srcdir" || exit 1
max_file=800
max_func=120
# Files that still break a limit (issue 22), each to be removed from this
# list when it fits. An entry that no longer violates fails the test too,
# so the list cannot go stale.
allow='
'
funcs() { awk -f "$top_srcdir/tests/code.awk" "$@" | awk -f "$top_srcdir/tests/funclen.awk"; }
allowed() { echo "$allow" | grep -qxF "$1"; }
src=$(find core io tui -name '*.[ch]' -type f | LC_ALL=C sort)
long_files=$(wc -l $src | awk -v m=$max_file '$2 != "total" && $1 > m { print $2 ":" $1 }')
long_funcs=$(funcs $(echo "$src" | grep '\.c$') |
	awk -v m=$max_func '$3 > m { print $1 " " $2 "() " $3 }')
bad=""; seen=""
for v in $long_files; do
	f=${v%%:*}; seen="$seen $f"
	allowed "$f" || bad="$bad $v"
done
[ -z "$bad" ] && ok "no C file above $max_file lines (allow-list aside)" ||
	fail "files above $max_file lines:$bad"
bad=$(echo "$long_funcs" | while read -r where name n; do
	[ -n "$where" ] || continue
	f=${where%%:*}
	allowed "$f" || echo "$where $name $n lines;"
done)
[ -z "$bad" ] && ok "no function above $max_func lines (allow-list aside)" ||
	fail "functions above $max_func lines: $bad"
# Every allow-listed file still breaks a limit: one that fits is removed.
stale=$(echo "$allow" | while read -r f; do
	case $f in ""|"#"*) continue ;; esac
	echo "$long_files" | grep -q "^$f:" && continue
	echo "$long_funcs" | grep -q "^$f:" && continue
	echo "$f"
done)
[ -z "$stale" ] && ok "every allow-listed file still needs its split" ||
	fail "allow-listed files that now fit (remove them from tests/sizes.sh): $stale"
# The measure itself: a 3-line body, braces in comments and strings and
# a table initialiser that is no function.
cat >"$scratch/m.c" <<'C'
static const int table[] = {
	1, 2,
};
int f(int x)
{
	/* } */ return x + "}"[0];
}
C
got=$(funcs "$scratch/m.c" | sed 's/.*: //')
[ "$got" = "f 3" ] && ok "the measure finds one 3-line function" ||
	fail "the measure found '$got' (want 'f 3')"
n=$(echo "$long_funcs" | grep -c .)
diag "functions above $max_func lines: $n; files above $max_file lines: $(echo "$long_files" | grep -c .)"
[ -n "$src" ] && ok "read $(echo "$src" | wc -l) sources" || fail "no sources found"
