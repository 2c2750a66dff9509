#!/bin/sh
# SPDX-License-Identifier: MIT
# The live view of a session of several ports (tmux, node-sims on
# pseudo-terminals serving the demo recording): a protocol v1 port with
# four nodes and a simulated WitMotion sensor (the pelvis, placed by its
# port) on a second port. From the session screen, v opens the live view:
# every node of both ports has its panel or row, the analysis sees them
# all (a swing's card), the status line has a counter group per port; p
# shows the session screen over it and v comes back; one port goes away
# and comes back while the other goes on. The session file is record's:
# a session UUID, every node with its port's device and its own rate;
# the swings are in the history.
# The ports' paths are read off the screen whole: keep them short
# whatever $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
n_tests=9
plan $n_tests
demo="$top_srcdir/recordings/demo.swrec"
# Without the demo recording (a partial tree) every test is skipped.
[ -f "$demo" ] || { seq "$n_tests" | while read -r _; do skip "no recordings/demo.swrec"; done; exit 0; }
# v1: nodes 1 2 3 5 of the demo on the link $scratch/v1 (a successor may
# take it over); wm: node 4 as a WitMotion sensor on $scratch/wm.
v1() {
	"$SWINGLAB" node-sim "$demo" --loop --nodes 1,2,3,5 --link "$scratch/v1" > "$scratch/v1.out" 2>/dev/null &
	echo $! > "$scratch/v1.pid"
	wait_for 10 test -e "$scratch/v1"
}
v1
"$SWINGLAB" node-sim "$demo" --loop --device witmotion --node 4 --link "$scratch/wm" > "$scratch/wm.out" 2>/dev/null &
wm_pid=$!
wait_for 10 test -e "$scratch/wm"

db=$scratch/h.db
tui_start "SWINGLAB_HISTORY=$db $SWINGLAB --recordings $scratch -p tty:$scratch/v1 -p tty:$scratch/wm=pelvis,device=witmotion"
screen_re "port 2 tty:$scratch/wm: witmotion, connected" >/dev/null
keys v
if screen_is "Live" "2 ports, 2 connected" "nodes 5" && screen_re "node [0-9] lead_wrist" &&
	screen_re "node [0-9] lead_thumb" && screen_re "node [0-9] thorax" && screen_re "node [0-9] pelvis " &&
	screen_re "node [0-9] trail_thigh" && screen_re "recording [0-9]+ samples to $scratch/xdg/swinglab/live-"; then
	ok "v: the live view of both ports, every node with its placement, recording"
else fail "v: the live view of both ports, every node with its placement, recording"; pane | sed 's/^/# | /'; fi
if screen_re "P1 [1-9][0-9]* crc 0 lost 0 r0  P2 [1-9][0-9]* crc 0 lost 0 r0"; then
	ok "the status line has a counter group per port"
else fail "the status line has a counter group per port"; pane | sed 's/^/# | /'; fi
if screen_re "node [0-9] pelvis .* (19[0-9]|20[0-9]) Hz" && screen_re "node [0-9] lead_wrist .* (9[0-9]|10[0-9]) Hz"; then
	ok "each node at its own rate: the WitMotion at 200 Hz, the protocol v1 nodes at 100 Hz"
else fail "each node at its own rate: the WitMotion at 200 Hz, the protocol v1 nodes at 100 Hz"; pane | sed 's/^/# | /'; fi
if wait_for 40 pane_has "Swing 1  (" && screen_is "swings 1"; then
	ok "the analysis of every port's nodes shows a swing's card"
else fail "the analysis of every port's nodes shows a swing's card"; pane | sed 's/^/# | /'; fi

keys p
if screen_re "port 1 tty:$scratch/v1: swinglab, connected" && screen_is "v or q back to the live view"; then
	keys v
	if screen_is "2 ports, 2 connected"; then ok "p: the session screen over the live view, v back"
	else fail "p: the session screen over the live view, v back"; fi
else fail "p: the session screen over the live view, v back"; pane | sed 's/^/# | /'; fi

# The protocol v1 port goes away and comes back while the WitMotion goes on.
kill "$(cat "$scratch/v1.pid")"
if screen_is "1 GONE, reconnecting"; then
	n2=$(pane | sed -n 's/.*P2 \([0-9]*\) crc.*/\1/p')
	v1
	if screen_re "P1 [0-9]+ crc 0 lost [0-9]+ r1 " && screen_is "2 ports, 2 connected" &&
		wait_for 10 sh -c "[ \$('$TMUX_BIN' -L '$tmux_sock' capture-pane -p -t t | sed -n 's/.*P2 \([0-9]*\) crc.*/\1/p') -gt $n2 ]"; then
		ok "port 1 gone and back (r1) while port 2 goes on"
	else fail "port 1 gone and back (r1) while port 2 goes on"; pane | sed 's/^/# | /'; fi
else fail "port 1 gone and back (r1) while port 2 goes on"; pane | sed 's/^/# | /'; fi

keys q
screen_is "Stop recording and leave the live view?" >/dev/null
keys y
screen_is "Ports 2" >/dev/null
keys q
screen_is "exit status 0" >/dev/null
f=$(ls "$scratch"/xdg/swinglab/live-*.swrec 2>/dev/null | head -n 1)
grep '^# \(node\|session\|rate_hz\|recorded\)' "$f" | sed 's/^/# file: /'
# node_has PLACEMENT RATE-RE DEVICE: its last node line says so.
node_has() {
	l=$(grep "^# node [0-9]* $1 " "$f" | tail -n 1)
	echo "$l" | grep -Eq " rate_hz $2(\.[0-9]+)?( |\$)" && echo "$l" | grep -q " device $3"
}
if [ -n "$f" ] && grep -Eq '^# session [0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-' "$f" &&
	node_has pelvis '(19[0-9]|20[0-9])' witmotion && node_has lead_wrist '(9[0-9]|10[0-9])' swinglab &&
	node_has lead_thumb '(9[0-9]|10[0-9])' swinglab && node_has thorax '(9[0-9]|10[0-9])' swinglab &&
	node_has trail_thigh '(9[0-9]|10[0-9])' swinglab; then
	ok "the session file: its UUID, every node of both ports with its device and own rate"
else fail "the session file: its UUID, every node of both ports with its device and own rate"; fi
if [ -n "$f" ] && grep -q '^# event impact ' "$f" && "$SWINGLAB" analyze "$f" > "$scratch/an.txt" 2>&1 &&
	grep -Eq '^[1-9][0-9]* swings?' "$scratch/an.txt"; then
	ok "the session file has the impact events and analyses to swings"
else fail "the session file has the impact events and analyses to swings"; sed 's/^/# /' "$scratch/an.txt"; fi
uuid=$(sed -n 's/^# session //p' "$f" 2>/dev/null)
if [ -n "$uuid" ] && command -v sqlite3 >/dev/null &&
	[ "$(sqlite3 "$db" "SELECT count(*) FROM swing w JOIN session s ON s.id = w.session_id WHERE s.uuid = '$uuid'" 2>/dev/null)" -ge 1 ]; then
	ok "the swings are in the history under the session's UUID"
else fail "the swings are in the history under the session's UUID"; fi
kill "$wm_pid" "$(cat "$scratch/v1.pid")" 2>/dev/null
