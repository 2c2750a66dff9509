#!/bin/sh
# SPDX-License-Identifier: MIT
# The interface over several ports (tmux, node-sims on pseudo-terminals):
# -p repeated opens one live session of every port on the session
# screen, a row per port (what it speaks, connected or gone, reconnects,
# counters) and a row per node. An unplaced node is placed from the
# menu, remembered for its sensor in the settings file and recalled in
# the next session; a placement another node has is refused naming both
# ports, on the command line and in the menu. One port goes away and
# comes back while the other goes on. Six ports of one node each at
# 100x30: every node has its row, and a silent port is said to be so;
# a placement a node names itself wins over one only remembered.
# The ports' paths are read off the screen whole: keep them short
# whatever $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 9

# Six nodes at 100 Hz; node 2 has no placement of its own.
nodes_recording "$scratch/six.swrec" lead_wrist unknown pelvis trail_thigh lead_thumb club
# sim N: node N of the recording on the terminal $scratch/nN (a link a
# successor can take over); its pid in $scratch/nN.pid.
sim() {
	"$SWINGLAB" node-sim "$scratch/six.swrec" --loop --nodes "$1" --link "$scratch/n$1" \
		> "$scratch/n$1.out" 2>/dev/null &
	echo $! > "$scratch/n$1.pid"
	wait_for 10 test -e "$scratch/n$1"
}
sim 1; sim 2
conf="$scratch/config/swinglab/settings.conf"
two="-p tty:$scratch/n1 -p tty:$scratch/n2"

tui_start "$SWINGLAB --recordings $scratch $two"
if screen_re "port 1 tty:$scratch/n1: swinglab, connected, reconnects 0; packets [1-9]" &&
	screen_re "port 2 tty:$scratch/n2: swinglab, connected" &&
	screen_re "node 1 +lead_wrist +1 +(9[0-9]|10[0-9]) Hz" && screen_re "node 2 +unplaced +2 +(9[0-9]|10[0-9]) Hz"; then
	ok "two ports: a row each with what it speaks; node 2 unplaced; both at 100 Hz"
else fail "two ports: a row each with what it speaks; node 2 unplaced; both at 100 Hz"; fi

# The menu: Down to node 2, Enter, then pelvis (the first placement).
keys Down Enter
screen_is "Place the selected node" >/dev/null
keys Down Enter
if screen_re "node 2 +pelvis +2 .*placed now" &&
	wait_for 10 grep -qx "placement tty:$scratch/n2 node 2 pelvis" "$conf"; then
	ok "node 2 placed at pelvis from the menu, remembered in the settings file"
else fail "node 2 placed at pelvis from the menu, remembered in the settings file"; cat "$conf" | sed 's/^/# /'; fi

# lead_wrist is node 1's: the menu refuses it for node 2, naming both ports.
keys Enter
screen_is "Place the selected node" >/dev/null
keys Down Down Down Down Down Enter
# (The status line keeps the message's end when it is wider.)
if screen_re "(lead_wrist is node 1's on tty:$scratch/n1|\\.\\.\\.[^ ]*n1) already: node 2 on tty:$scratch/n2 not placed there" &&
	screen_re "node 2 +pelvis"; then
	ok "a placement another node has is refused, naming both ports"
else fail "a placement another node has is refused, naming both ports"; fi

# Port 2 goes away (its simulator killed) and comes back (a new one on
# the same link) while port 1 goes on.
kill "$(cat "$scratch/n2.pid")"
if screen_re "port 2 tty:$scratch/n2: swinglab, gone"; then
	n1=$(pane | sed -n 's/.*port 1 .*packets \([0-9]*\).*/\1/p')
	sim 2
	if screen_re "port 2 tty:$scratch/n2: swinglab, connected, reconnects 1" &&
		wait_for 10 sh -c "[ \$('$TMUX_BIN' -L '$tmux_sock' capture-pane -p -t t | sed -n 's/.*port 1 .*packets \([0-9]*\).*/\1/p') -gt $n1 ]"; then
		ok "port 2 gone and back (reconnects 1) while port 1 goes on"
	else fail "port 2 gone and back (reconnects 1) while port 1 goes on"; fi
else fail "port 2 gone and back (reconnects 1) while port 1 goes on"; fi
keys q
screen_is "exit status 0" >/dev/null

# The next session recalls node 2's placement.
tui_start "$SWINGLAB --recordings $scratch $two"
if screen_re "node 2 +pelvis +2 .*remembered"; then
	ok "the next session recalls node 2 at pelvis (remembered)"
else fail "the next session recalls node 2 at pelvis (remembered)"; fi
keys q
screen_is "exit status 0" >/dev/null

# The command line: two ports naming one placement.
"$SWINGLAB" -p "tty:$scratch/n1=club" -p "tty:$scratch/n2=club" > "$scratch/dup.out" 2> "$scratch/dup.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "ports tty:$scratch/n1 and tty:$scratch/n2 both name the placement club" "$scratch/dup.err"; then
	ok "-p A=club -p B=club: exit 2 naming both ports"
else fail "-p A=club -p B=club: exit 2 naming both ports (status $rc)"; sed 's/^/# /' "$scratch/dup.err"; fi

# Six ports of one node each, plus one that stays silent.
sim 3; sim 4; sim 5; sim 6
"$SWINGLAB" node-sim "$scratch/six.swrec" --nodes 1 --start-at "$(($(date +%s) + 3600))" \
	--link "$scratch/quiet" > /dev/null 2>&1 &
quiet=$!
wait_for 10 test -e "$scratch/quiet"
six=""
for i in 1 2 3 4 5 6; do six="$six -p tty:$scratch/n$i"; done
tui_start "$SWINGLAB --recordings $scratch $six -p tty:$scratch/quiet"
all=1
for i in 1 2 3 4 5 6; do
	screen_re "node $i +[a-z_]+ +$i +(9[0-9]|10[0-9]) Hz +[0-9]+ +[0-9]+ +9\.81" >/dev/null || all=0
done
if [ $all = 1 ] && screen_is "Ports 7  nodes 6" && screen_re "node 5 +lead_thumb" && screen_re "node 6 +club"; then
	ok "a 6-node session at 100x30: every node has its row with rate and counters"
else fail "a 6-node session at 100x30: every node has its row with rate and counters"; pane | sed 's/^/# | /'; fi
if screen_re "port 7 tty:$scratch/quiet: silent, connected"; then
	ok "the silent port is listed as silent, the others go on"
else fail "the silent port is listed as silent, the others go on"; fi
# Node 3 names pelvis itself: node 2's remembered pelvis yields to it.
if screen_re "node 3 +pelvis +3 " && screen_re "node 2 +unplaced +2 "; then
	ok "a node's own placement wins over one another node only remembered"
else fail "a node's own placement wins over one another node only remembered"; fi
keys q
screen_is "exit status 0" >/dev/null
kill $quiet 2>/dev/null
for i in 1 2 3 4 5 6; do kill "$(cat "$scratch/n$i.pid")" 2>/dev/null; done
wait 2>/dev/null
