#!/bin/sh
# SPDX-License-Identifier: MIT
# The start screen lists the nodes behind each port: it listens to the
# port briefly from the one poll() loop (io/live: the transport and the
# frame parser of the live view) and shows each node's placement (INFO),
# rate (node clock), battery (STATUS) and the share of its samples that
# arrived; a silent port says "no node answering", a port that cannot be
# opened says why. The probe is closed before the live view opens the
# port, and r listens again. The node is `swinglab node-sim` on a
# pseudo-terminal; ports the system does not list come with --add-port.
# Paths under the scratch folder are read off the screen whole (ports,
# the recordings folder, files written): keep them short whatever
# $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 7

demo="$top_srcdir/recordings/demo.swrec"
if [ ! -f "$demo" ]; then
	for i in 1 2 3 4 5 6; do skip "no recordings/demo.swrec"; done
	exit 0
fi

rec="$scratch/rec"
mkdir -p "$rec"
link="$scratch/n"
fifo="$scratch/f"
mkfifo "$fifo"
"$SWINGLAB" node-sim "$demo" --loop --link "$link" > "$scratch/ns.out" 2> "$scratch/ns.err" &
ns=$!
trap 'kill $ns 2>/dev/null; T kill-server >/dev/null 2>&1; rm -rf "$scratch"' EXIT
wait_for 10 test -e "$link"

# Ports in this order, the last before the simulations: End, Up x4 selects the node's.
tui_start "$SWINGLAB --recordings $rec --add-port tty:$scratch/none --add-port tty:$fifo --add-port tty:$link"

# under PORT: the line under PORT's line on the pane.
under() { pane | grep -A1 -F "Port $1 " | sed -n 2p; }
under_is() { under "$1" | grep -qF -- "$2"; }
under_re() { under "$1" | grep -Eq -- "$2"; }

if screen_is "Port tty:$link" &&
	screen_re "node 1 lead_wrist +100 Hz  [34]\.[0-9][0-9] V  100% of samples arrived" &&
	screen_re "node 3 thorax +100 Hz  [34]\.[0-9][0-9] V  100% of samples arrived" &&
	screen_re "node 5 trail_thigh +100 Hz  [34]\.[0-9][0-9] V  100% of samples arrived"; then
	ok "the nodes behind a port: placement, rate, battery, share of samples arrived"
else fail "the nodes behind a port: placement, rate, battery, share of samples arrived"; fi
if under_is "tty:$link" "node 1 lead_wrist" && [ "$(pane | grep -c '^ *node [0-9] ')" -eq 5 ]; then
	ok "they are listed under their port, each once"
else fail "they are listed under their port, each once"; pane | sed 's/^/# | /'; fi
if pane | grep -F "Port tty:$link " | grep -qF "protocol v1" && ! pane | grep -F "Port tty:$fifo " | grep -qF "protocol v1"; then
	ok "a port with nodes says it speaks protocol v1, a silent one does not"
else fail "a port with nodes says it speaks protocol v1, a silent one does not"; pane | sed 's/^/# | /'; fi
if wait_for 10 under_is "tty:$fifo" "no node answering"; then ok "a port where nothing answers says so"; else fail "a port where nothing answers says so"; pane | sed 's/^/# | /'; fi
if wait_for 10 under_is "tty:$scratch/none" "cannot listen: "; then ok "a port that cannot be opened says why"; else fail "a port that cannot be opened says why"; pane | sed 's/^/# | /'; fi

keys End Up Up Up Up
if screen_is "> Port tty:$link"; then
	keys Enter
	# The port queued samples since the probe: the rate still comes
	# out right (from the node clock, not the burst's arrival).
	if screen_is "Live" "tty:$link connected" "nodes 5" "node 4 pelvis" &&
		screen_re "node 1 lead_wrist .* deg +100 Hz [34]\.[0-9][0-9] V"; then
		ok "Enter opens the live view on the port (the probe has let it go), at the node's rate"
	else fail "Enter opens the live view on the port (the probe has let it go), at the node's rate"; fi
else fail "Enter opens the live view on the port (the probe has let it go), at the node's rate"; fi
keys q
screen_is "Stop recording and leave the live view?" >/dev/null && keys y
if screen_is "Recordings in $rec" && screen_re "node 4 pelvis +100 Hz"; then
	kill $ns; wait $ns 2>/dev/null
	keys r
	if wait_for 10 under_re "tty:$link" "no node answering|cannot listen"; then
		"$SWINGLAB" node-sim "$demo" --loop --link "$link" > "$scratch/ns2.out" 2> "$scratch/ns2.err" &
		ns=$!
		wait_for 10 test -s "$scratch/ns2.out"
		keys r
		if wait_for 10 under_is "tty:$link" "node 1 lead_wrist" && screen_re "node 4 pelvis +100 Hz"; then
			ok "back on the start screen the nodes are listened to again; r probes anew"
		else fail "back on the start screen the nodes are listened to again; r probes anew"; pane | sed 's/^/# | /'; fi
	else fail "back on the start screen the nodes are listened to again; r probes anew"; pane | sed 's/^/# | /'; fi
else fail "back on the start screen the nodes are listened to again; r probes anew"; fi
keys q
