#!/bin/sh
# SPDX-License-Identifier: MIT
# The replay screen's `a` key in tmux: the replayed recording's swings go
# into the history (the default path, here under XDG_DATA_HOME), once;
# `swinglab history` then lists the same swings `history add` stores.
# Paths under the scratch folder are read off the screen whole (ports,
# the recordings folder, files written): keep them short whatever
# $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 4
rec=$top_srcdir/recordings/mid-iron7.swrec
db=$scratch/xdg/swinglab/history.db

tui_start "$SWINGLAB replay $rec"
if screen_is "Replay" "mid-iron7.swrec"; then
	keys a
	if screen_is "history: 2 swings added, 0 already stored"; then ok "a adds the recording's 2 swings"
	else fail "a adds the recording's 2 swings"; fi
	keys a
	if screen_is "history: 0 swings added, 2 already stored"; then ok "a again stores nothing twice"
	else fail "a again stores nothing twice"; fi
else
	fail "replay opens $rec"
	fail "a again stores nothing twice"
fi
keys q
n=$(sqlite3 "$db" 'SELECT count(*) FROM swing' 2>/dev/null)
[ "$n" = 2 ] && ok "the database under XDG_DATA_HOME holds 2 swings" || fail "swings in $db: '$n'"
# The same swings as `history add` of the file stores (its metrics).
"$SWINGLAB" history add "$rec" --db "$scratch/cli.db" > /dev/null
a=$("$SWINGLAB" history list --json --db "$db" | "$PYTHON3" -c 'import json,sys; print([sorted(w["metrics"].items()) for w in json.load(sys.stdin)["swings"]])')
b=$("$SWINGLAB" history list --json --db "$scratch/cli.db" | "$PYTHON3" -c 'import json,sys; print([sorted(w["metrics"].items()) for w in json.load(sys.stdin)["swings"]])')
[ -n "$a" ] && [ "$a" = "$b" ] && ok "the key stores the metrics history add stores" || fail "metrics differ: $a / $b"
