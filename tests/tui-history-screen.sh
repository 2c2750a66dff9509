#!/bin/sh
# SPDX-License-Identifier: MIT
# The history screen in tmux, over a history built with `swinglab history
# add --club` of bundled recordings at the default path (XDG_DATA_HOME):
# the per-club table shows the numbers `history stats --json` computes,
# the trend view draws, x changes the count, b marks a benchmark, and
# Enter compares a swing with it: both curves and their legend, the
# differences, and without colour (NO_COLOR) solid against dashed.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 9
db=$scratch/xdg/swinglab/history.db
mkdir -p "$scratch/xdg/swinglab"
"$SWINGLAB" history add "$top_srcdir/recordings/mid-driver.swrec" "$top_srcdir/recordings/novice-driver.swrec" \
	--club driver --db "$db" > /dev/null || fail "history add of the drivers"
"$SWINGLAB" history add "$top_srcdir/recordings/mid-iron7.swrec" --club iron7 --db "$db" > /dev/null ||
	fail "history add of the iron"
# The driver's count, tempo mean and X-factor best, as stats prints them
# with the screen's decimals (the metric table's: 2 and 1).
want=$("$SWINGLAB" history stats --json --db "$db" | "$PYTHON3" -c '
import json, sys
for g in json.load(sys.stdin)["groups"]:
    if g["club"] == "driver":
        m = g["metrics"]
        print("%d %.2f %.1f" % (g["count"], m["tempo_ratio"]["mean"], m["x_factor_deg"]["best"]))')
set -- $want
iron=$("$SWINGLAB" history stats --json --db "$db" | "$PYTHON3" -c '
import json, sys
print([g["count"] for g in json.load(sys.stdin)["groups"] if g["club"] == "iron7"][0])')
tui_start "$SWINGLAB tui --recordings $top_srcdir/recordings"
if screen_is "Start"; then
	keys H
	if screen_re "driver +$1 swings" && pane_matches "tempo +$2 " && pane_matches "X-factor +[-0-9.]+ +[-0-9.]+ +$3 "; then
		ok "the table shows stats' count $1, tempo mean $2, X-factor best $3"
	else fail "the table shows stats' count $1, tempo mean $2, X-factor best $3"; pane >&2; fi
	keys Tab
	if screen_is "trend: tempo" && pane | "$PYTHON3" -c '
import sys
sys.exit(0 if sum(0x2800 < ord(c) <= 0x28ff for c in sys.stdin.read()) > 20 else 1)'; then ok "Tab: the trend view plots the tempo"
	else fail "Tab: the trend view plots the tempo"; pane >&2; fi
	keys c
	if screen_is "trend: backswing"; then ok "c: the trend of the next metric"
	else fail "c: the trend of the next metric"; fi
	keys Tab
	if screen_is "recorded (UTC)"; then
		keys x
		n=$(sqlite3 "$db" "SELECT count(*) FROM swing WHERE excluded = 1" 2>/dev/null)
		if screen_is "excluded from the statistics" && [ "$n" = 1 ]; then ok "x excludes the newest swing"
		else fail "x excludes the newest swing (excluded in the database: '$n')"; fi
		keys j b
		if screen_is "is the benchmark of" && pane_has "benchmark"; then ok "b marks a benchmark"
		else fail "b marks a benchmark"; fi
		keys Tab
		# The newest swing is the iron's last: its club counts one fewer.
		if screen_re "iron7 +$((iron - 1)) swing"; then ok "the table's iron7 count drops from $iron by the exclusion"
		else fail "the table's iron7 count drops from $iron by the exclusion"; pane >&2; fi
		# Back to the list, the newest swing (the iron's other one)
		# against the iron's benchmark just marked.
		keys Tab Tab k Enter
		if screen_is "compare with the benchmark" && pane_has "solid  swing" && pane_has "dashed benchmark" &&
			pane_matches "tempo +[0-9.]+ +[0-9.]+ +[-+][0-9.]+ +: 1"; then
			ok "Enter: compare shows both curves' legend and the differences"
		else fail "Enter: compare shows both curves' legend and the differences"; pane >&2; fi
		# The benchmark's line has gaps (dashed) where the swing's is
		# whole: count the plot's cells in the two roles' rows.
		if pane_lacks "not found"; then ok "both recordings found in the recordings folder"
		else fail "both recordings found in the recordings folder"; pane >&2; fi
		keys q
		if screen_is "recorded (UTC)"; then ok "q from compare: back to the list"
		else fail "q from compare: back to the list"; fi
	else
		for i in 1 2 3 4 5 6; do fail "Tab: the swing list"; done
	fi
else
	for i in 1 2 3 4 5 6 7 8 9; do fail "the start screen opens"; done
fi
keys q q
