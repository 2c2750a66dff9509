#!/bin/sh
# SPDX-License-Identifier: MIT
# The man page doc/swinglab.1: man --warnings is silent on it, and it
# names every command of tui/commands/commands.def and every long option that each
# command's --help prints (so a new option cannot be left out of it).
. "$top_srcdir/tests/lib.sh"
page=$top_srcdir/doc/swinglab.1
helps="tui demo replay ports record node-sim analyze calibrate fuse smooth markers synth simulate history"
n_helps=0
for c in $helps; do n_helps=$((n_helps + 1)); done
history_subs="add list stats exclude include benchmark compare export"
plan $((2 + n_helps + 3 + 8))

if ! command -v man >/dev/null 2>&1; then
	# A missing test dependency fails loudly (./bootstrap installs man-db).
	fail "man is needed to check the man page (install man-db and groff-base)"
else
	man --warnings -l "$page" > /dev/null 2> "$scratch/warnings"
	if [ -s "$scratch/warnings" ]; then
		sed 's/^/# /' "$scratch/warnings"; fail "man --warnings -l doc/swinglab.1 prints nothing"
	else ok "man --warnings -l doc/swinglab.1 prints nothing"; fi
fi

# The page as text, without hyphenation or line breaks inside words
# (the page says .nh; a wide line keeps options whole).
MANWIDTH=250 man -E ascii -l "$page" 2>/dev/null > "$scratch/page.txt"

# Every command: a subsection of its own in OPTIONS OF EACH COMMAND.
missing=
for c in $(sed -n 's/^CMD("\([^"]*\)".*/\1/p' "$top_srcdir/tui/commands/commands.def"); do
	grep -Eq "^   $c( |$)" "$scratch/page.txt" || missing="$missing $c"
done
if [ -z "$missing" ]; then ok "every command of tui/commands/commands.def has its section"
else diag "missing:$missing"; fail "every command of tui/commands/commands.def has its section"; fi

# Every long option of a --help, in the page; "$@" is the command line.
check_help() {
	"$SWINGLAB" "$@" --help > "$scratch/help" 2>&1
	missing=
	for o in $(grep -oE -- '--[a-z][a-z0-9-]*' "$scratch/help" | sort -u); do
		grep -Eq -- "(^|[^a-z0-9-])$o([^a-z0-9-]|$)" "$scratch/page.txt" || missing="$missing $o"
	done
	n=$(grep -oE -- '--[a-z][a-z0-9-]*' "$scratch/help" | sort -u | wc -l)
	if [ -z "$missing" ] && [ "$n" -gt 0 ]; then ok "every long option of '$*' --help is in the page ($n)"
	elif [ -z "$missing" ]; then ok "'$*' --help has no long option to check"
	else diag "missing:$missing"; fail "every long option of '$*' --help is in the page"; fi
}
for c in $helps; do check_help "$c"; done
check_help demo --headless
check_help simulate release
check_help simulate robot
for s in $history_subs; do check_help history "$s"; done
