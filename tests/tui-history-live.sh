#!/bin/sh
# SPDX-License-Identifier: MIT
# A live session's swings go into the history as they are found (tmux):
# a node-sim serving the demo recording over a pseudo-terminal is a real
# port (not the demo, whose swings are never stored); each swing is
# stored with the session's UUID and the club in use at that moment (a
# club changed in the settings mid-session is the club of the later
# swings); adding the finished session file later stores nothing twice;
# a history that cannot be opened is a line in the status bar, not a stop.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 5
demo="$top_srcdir/recordings/demo.swrec"
if ! command -v sqlite3 >/dev/null; then
	echo "Bail out! sqlite3 is needed (./bootstrap installs it)"
	exit 1
fi
db=$scratch/h.db
link="$scratch/node"
"$SWINGLAB" node-sim "$demo" --link "$link" > "$scratch/ns.out" 2>/dev/null &
ns=$!
wait_for 10 test -e "$link"
tui_start "SWINGLAB_HISTORY=$db $SWINGLAB --recordings $scratch --port tty:$link"
q() { sqlite3 "$db" "$1" 2>/dev/null; }
# The first swing (impact near 5 s of the recording): stored as found.
if wait_for 40 sh -c "[ \"\$(sqlite3 '$db' 'SELECT count(*) FROM swing' 2>/dev/null)\" -ge 1 ]"; then
	f=$(ls "$scratch"/xdg/swinglab/live-*.swrec 2>/dev/null | head -n 1)
	uuid=$(sed -n 's/^# session //p' "$f")
	if [ -n "$uuid" ] && [ "$(q "SELECT s.uuid FROM swing w JOIN session s ON s.id = w.session_id WHERE w.id = 1")" = "$uuid" ] &&
		[ "$(q "SELECT c.name FROM swing w JOIN club c ON c.id = w.club_id WHERE w.id = 1")" = driver ]; then
		ok "the first swing is stored as it is found, with the session's UUID and the club (driver)"
	else fail "first swing: uuid '$uuid', rows: $(q 'SELECT * FROM swing')"; fi
else fail "the first swing is stored as it is found"; pane | sed 's/^/# | /'; fi
# Another club in the settings: the swings after it are that club's.
settings_next_club
club=$(sed -n 's/^club \([^ ]*\) .*/\1/p' "$scratch/config/swinglab/settings.conf" 2>/dev/null)
n1=$(q 'SELECT count(*) FROM swing')
if [ -n "$club" ] && [ "$club" != driver ] &&
	wait_for 40 sh -c "[ \"\$(sqlite3 '$db' 'SELECT count(*) FROM swing' 2>/dev/null)\" -gt $n1 ]" &&
	[ "$(q "SELECT c.name FROM swing w JOIN club c ON c.id = w.club_id ORDER BY w.id DESC LIMIT 1")" = "$club" ] &&
	[ "$(q "SELECT count(DISTINCT session_id) FROM swing")" = 1 ]; then
	ok "after a club change mid-session ($club) the next swing is stored as $club, same session"
else fail "club change: '$club': $(q 'SELECT w.id, c.name FROM swing w LEFT JOIN club c ON c.id = w.club_id')"; fi
if [ "$(q 'PRAGMA integrity_check')" = ok ] && [ "$(q 'SELECT count(*) FROM recording')" = 1 ]; then
	ok "one recording row for the session, the database sound"
else fail "recording rows: $(q 'SELECT * FROM recording')"; fi
keys q
screen_is "Stop recording and leave the live view?" >/dev/null
keys y
screen_is "Recordings in" >/dev/null
kill $ns 2>/dev/null; wait $ns 2>/dev/null
# The finished file added later: its swings known by session and impact.
n=$(q 'SELECT count(*) FROM swing')
"$SWINGLAB" history add "$f" --db "$db" > "$scratch/add.out" 2>&1
# (a swing the live view had not finished when it stopped may be new)
if grep -Eq ": [0-9]+ swings? added, $n already stored" "$scratch/add.out"; then
	ok "history add of the finished session file: the $n live swings already stored ($(cat "$scratch/add.out"))"
else fail "history add of the session file: $(cat "$scratch/add.out") (live: $n)"; fi
keys q
# A history that cannot be opened: a status line, the session goes on.
printf 'not a database\n' > "$scratch/notes.db"
"$SWINGLAB" node-sim "$demo" --link "$link.2" > /dev/null 2>&1 &
ns=$!
wait_for 10 test -e "$link.2"
tui_start "SWINGLAB_HISTORY=$scratch/notes.db $SWINGLAB --recordings $scratch --port tty:$link.2"
# (a long path loses its start on the line: the cause is the end)
if wait_for 40 pane_has "not a swinglab history database" && wait_for 10 pane_has "connected"; then
	ok "a history that cannot be opened: a line in the status bar, the live view goes on"
else fail "unopenable history"; pane | sed 's/^/# | /'; fi
kill $ns 2>/dev/null; wait $ns 2>/dev/null
