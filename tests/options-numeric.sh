#!/bin/sh
# SPDX-License-Identifier: MIT
# Every numeric option of every command rejects a non-number, NaN, an
# infinity, an overflowing literal and an out-of-range value: exit 2 with a
# message naming the option, never a crash or a run. The options are the
# int and double rows of `swinglab --options` (the commands' own tables,
# tui/cmdtable.h), so a new option is tested as soon as it is in a table.
# The plan comes at the end (TAP allows it).
. "$top_srcdir/tests/lib.sh"

demo="$top_srcdir/recordings/demo.swrec"
c3d=$(ls "$SHARED_DATA"/*/*.c3d "$SHARED_DATA"/*.c3d 2>/dev/null | head -n 1)
[ -n "$c3d" ] || c3d=$demo
# command | the arguments that make it runnable apart from the option
commands="analyze|$demo
fuse|$demo -o $scratch/out.csv
markers|$c3d
smooth|$c3d -o $scratch/out.csv
synth|-o $scratch/syn
record|-p tty:$scratch/none -o $scratch/rec.swrec
node-sim|$demo
simulate release|
simulate robot|
tui|
demo|
demo --headless|$demo
replay|$demo
history compare|1 --db $scratch/h.db"
# table_options CMD...: the int and double rows of the command's table.
table_options() {
	"$SWINGLAB" --options | awk -F '\t' -v cmd="$*" 'NR > 1 && $1 == cmd && ($5 == "int" || $5 == "double") { print $2 }'
}

# try EXPECT-DESC CMDARGS OPT VALUE: one case.
try() {
	local cmd=$1 args=$2 opt=$3 val=$4
	# shellcheck disable=SC2086
	timeout 20 "$SWINGLAB" $cmd $args "$opt" "$val" </dev/null >"$scratch/out" 2>"$scratch/err"
	echo $? >"$scratch/rc"
}
# Every command with numeric rows needs its runnable arguments above.
"$SWINGLAB" --options | awk -F '\t' 'NR > 1 && ($5 == "int" || $5 == "double") { print $1 }' | sort -u >"$scratch/tabled"
while read -r cmd; do
	echo "$commands" | grep -q "^$cmd|" || echo "not ok - $cmd: numeric options in --options but no arguments in this test"
done <"$scratch/tabled" >"$scratch/unknown"
echo "$commands" | while IFS='|' read -r cmd args; do
	# shellcheck disable=SC2086
	opts=$(table_options $cmd)
	if [ -z "$opts" ]; then
		diag "$cmd: no numeric options"
		continue
	fi
	for opt in $opts; do
		for val in abc nan inf 1e999; do
			try "$cmd" "$args" "$opt" "$val"
			rc=$(cat "$scratch/rc")
			if [ "$rc" -eq 2 ] && grep -q -- "$opt" "$scratch/err"; then
				ok "$cmd $opt $val: exit 2 naming the option"
			else
				fail "$cmd $opt $val: exit 2 naming the option (exit $rc: $(head -c 200 "$scratch/err"))"
			fi
		done
		# Out of range: 1e12, or -1e12 where 1e12 is allowed (seeds).
		r=""
		for val in 1e12 -1e12; do
			try "$cmd" "$args" "$opt" "$val"
			rc=$(cat "$scratch/rc")
			if [ "$rc" -eq 2 ] && grep -q -- "$opt" "$scratch/err"; then r=$val; break; fi
			[ "$rc" -ge 124 ] && break
		done
		if [ -n "$r" ]; then ok "$cmd $opt out of range ($r): exit 2 naming the option"
		else fail "$cmd $opt out of range (1e12 and -1e12 accepted or crashed: exit $rc: $(head -c 200 "$scratch/err"))"; fi
	done
done >"$scratch/tap"
cat "$scratch/unknown" >>"$scratch/tap"
cat "$scratch/tap"
plan "$(grep -c '^\(not \)\{0,1\}ok ' "$scratch/tap")"
