#!/bin/sh
# SPDX-License-Identifier: MIT
# The live view of a 6-node session at 100x30 (tmux): every node is on
# the screen, the first four with their plots, the others one row each
# with the same readout (orientation, rate, battery, share received), and
# Tab turns the plots to the next nodes. The session file of a real port
# (live-*, the demo's are demo-*) has a fresh UUID and the golfer and
# note given on the command line, and a club changed in the settings
# during the session is a "# club_at" line.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 5

# Six nodes at 100 Hz, each turning slowly about its own axis.
nodes_recording "$scratch/six.swrec" lead_wrist thorax pelvis trail_thigh lead_thumb club
link="$scratch/node"
"$SWINGLAB" node-sim "$scratch/six.swrec" --loop --link "$link" > "$scratch/ns.out" 2>/dev/null &
ns=$!
wait_for 10 test -e "$link"
tui_start "$SWINGLAB --recordings $scratch --port tty:$link --golfer \"Ann Example\" --note \"six nodes\""
if screen_is "connected" "nodes 6" "node 1 lead_wrist" "node 4 trail_thigh"; then
	ok "a 6-node session: the first four nodes plotted"
else fail "a 6-node session: the first four nodes plotted"; fi
if screen_re "node 5 lead_thumb +r +-?[0-9]+ p +-?[0-9]+ h +-?[0-9]+ deg +100 Hz [0-9]\.[0-9][0-9] V 100%" &&
	screen_re "node 6 club +r +-?[0-9]+ p +-?[0-9]+ h +-?[0-9]+ deg +100 Hz"; then
	ok "nodes 5 and 6 each have a row with their readout and counters"
else fail "nodes 5 and 6 each have a row with their readout and counters"; fi
keys Tab
# After Tab nodes 5 and 6 are plotted first: their line is followed by the plot's scale.
if wait_for 10 sh -c "'$TMUX_BIN' -L '$tmux_sock' capture-pane -p -t t | grep -A1 'node 5 lead_thumb' | tail -n 1 | grep -Eq '^ +[0-9]+ '" &&
	pane_has "node 1 lead_wrist"; then
	ok "Tab plots the next nodes; the others keep their rows"
else fail "Tab plots the next nodes; the others keep their rows"; pane | sed 's/^/# | /'; fi
settings_next_club
screen_is "nodes 6" >/dev/null
f=$(ls "$scratch"/xdg/swinglab/live-*.swrec 2>/dev/null | head -n 1)
club=$(sed -n 's/^club \([^ ]*\) .*/\1/p' "$scratch/config/swinglab/settings.conf" 2>/dev/null)
if [ -n "$club" ] && [ "$club" != driver ] && wait_for 10 grep -Eq "^# club_at [0-9]+\.[0-9]{6} $club [0-9.]+\$" "$f" &&
	grep -qx '# club driver 1.143' "$f"; then
	ok "a club changed mid-session: '# club_at T $club', the header keeps the first"
else fail "a club changed mid-session: '# club_at T $club', the header keeps the first"; grep '^# club' "$f" | sed 's/^/# /'; fi
keys q
screen_is "Stop recording and leave the live view?" >/dev/null
keys y
screen_is "Recordings in" >/dev/null
f=$(ls "$scratch"/xdg/swinglab/live-*.swrec 2>/dev/null | head -n 1)
if [ -n "$f" ] && ! ls "$scratch"/xdg/swinglab/demo-*.swrec >/dev/null 2>&1 &&
	grep -Eq '^# session [0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$' "$f" &&
	grep -qx '# golfer Ann Example' "$f" && grep -qx '# note six nodes' "$f" && grep -q '^# node 6 club ' "$f"; then
	ok "the session file: live-*, a UUID, the golfer, the note, all six nodes"
else fail "the session file: live-*, a UUID, the golfer, the note, all six nodes"; [ -n "$f" ] && head -n 14 "$f" | sed 's/^/# /'; fi
kill $ns 2>/dev/null; wait $ns 2>/dev/null
