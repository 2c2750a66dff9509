#!/bin/sh
# SPDX-License-Identifier: MIT
# The live screen in tmux: the demo (a simulated node on a pseudo-terminal,
# through the transport and the frame parser) shows its nodes, records the
# session, and shows a detected swing's card; q asks before it stops the
# recording, which then analyses like any recording; a port that goes away
# shows so and comes back.
# Paths under the scratch folder are read off the screen whole (ports,
# the recordings folder, files written): keep them short whatever
# $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 15

demo="$top_srcdir/recordings/demo.swrec"
if [ ! -f "$demo" ]; then
	for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15; do skip "no recordings/demo.swrec"; done
	exit 0
fi

tui_start "$SWINGLAB demo --recordings $top_srcdir/recordings"
if screen_is "Live" "demo: demo.swrec" "connected" "nodes 5" "node 1 lead_wrist" "node 4 pelvis" &&
	screen_re "recording [0-9]+ samples to $scratch/xdg/swinglab/demo-"; then
	ok "the demo streams 5 nodes through the port into a session file"
else fail "the demo streams 5 nodes through the port into a session file"; fi
if screen_re "frames [1-9][0-9]*  CRC errors 0  lost 0 .*latency [0-9]+ ms"; then ok "the status line counts frames, CRC errors, lost samples"; else fail "the status line counts frames, CRC errors, lost samples"; fi
if screen_re "wrist flex -?[0-9]+ ulna -?[0-9]+ pron -?[0-9]+  hip flex -?[0-9]+ addu -?[0-9]+ rota -?[0-9]+  deg( |$)" && pane_lacks "not calibrated"; then
	ok "joint angles of the wrist and the hip from node pairs, calibrated at address"
else fail "joint angles of the wrist and the hip from node pairs, calibrated at address"; fi
if wait_for 30 pane_has "Swing 1  (mid)" && screen_is "tempo" "shoulder turn" "90+-15" "checks in their band" "swings 1" &&
	pane_lacks "shoulder_turn_90" &&
	screen_re "phase +A*B+D+F+=*"; then
	ok "the demo shows a detected swing's card with its checks, and its phases in the band"
else fail "the demo shows a detected swing's card with its checks, and its phases in the band"; pane | sed 's/^/# | /'; fi
if pane_lacks "steel nearby?" && pane_lacks "field disturbed"; then ok "the demo's nodes, in the earth's field, show no field warning"
else fail "the demo's nodes, in the earth's field, show no field warning"; pane | sed 's/^/# | /'; fi
if screen_re "node 1 lead_wrist +r +-?[0-9]+ p +-?[0-9]+ h +-?[0-9]+ deg +100 Hz [0-9]\.[0-9][0-9] V 100%"; then
	ok "each node shows its orientation, rate, battery (STATUS) and the share of samples that arrived"
else fail "each node shows its orientation, rate, battery (STATUS) and the share of samples that arrived"; fi
if screen_re "wrist hinge \(rotation from address\)  now [0-9]+\.[0-9] deg" && pane_lacks "waits for an address" &&
	screen_is "right-handed, driver 1.143 m"; then
	ok "the hinge is plotted from the address on; the golfer is the demo recording's"
else fail "the hinge is plotted from the address on; the golfer is the demo recording's"; fi

# Record a little past the swing (the analysis wants its finish settled).
wait_for 20 pane_matches "connected t (9|[1-9][0-9])\.[0-9] s" >/dev/null
keys q
if screen_is "Stop recording and leave the live view?"; then ok "q asks before it stops the recording"; else fail "q asks before it stops the recording"; fi
keys y
if screen_is "Start" "Recordings in"; then
	f=$(ls "$scratch"/xdg/swinglab/demo-*.swrec | head -n 1)
	if [ -n "$f" ] && grep -q '^# event impact ' "$f" && "$SWINGLAB" analyze "$f" > "$scratch/an.txt" 2>&1 &&
		grep -Eq '^[1-9][0-9]* swings?' "$scratch/an.txt"; then
		ok "the session file has the impact events and analyses to swings"
	else fail "the session file has the impact events and analyses to swings"; cat "$scratch/an.txt" | sed 's/^/# /'; fi
else fail "the session file has the impact events and analyses to swings"; fi
# The demo takes its recording's calibration: the session's node lines keep it.
want=$(sed -n 's/^# node 1 lead_wrist .*\( mag_offset_x .*\)$/\1/p' "$demo")
if [ -n "$want" ] && grep -q "^# node 1 lead_wrist .*$want\$" "$f"; then ok "the demo's session file keeps the nodes' calibration"
else fail "the demo's session file keeps the nodes' calibration: $(grep '^# node 1 ' "$f")"; fi
keys q

# A port that goes away: a node-sim behind a symlink, killed and replaced.
link="$scratch/node"
"$SWINGLAB" node-sim "$demo" --loop --link "$link" > "$scratch/ns1.out" 2>/dev/null &
ns=$!
wait_for 10 test -e "$link"
awk -f "$top_srcdir/tests/calib-motion.awk" > "$scratch/cal.swrec"
tui_start "$SWINGLAB --recordings $scratch --port tty:$link --calibration $scratch/cal.swrec"
screen_is "connected" "nodes 5" >/dev/null
# --calibration: the session file's node 1 line has the offsets fitted to it.
f2=$(ls -t "$scratch"/xdg/swinglab/live-*.swrec | head -n 1)
if wait_for 10 sh -c "grep -q '^# node 1 .* mag_offset_x 2\.0[0-9]* .* acc_offset_x 0\.1[0-9]* ' '$f2'"; then
	ok "--calibration: the live session file carries the fitted offsets"
else fail "--calibration: the live session file carries the fitted offsets: $(grep '^# node 1 ' "$f2")"; fi
kill $ns; wait $ns 2>/dev/null
if screen_is "GONE, reconnecting"; then ok "a port that goes away shows so"; else fail "a port that goes away shows so"; fi
rm -f "$link"
"$SWINGLAB" node-sim "$demo" --loop --link "$link" > "$scratch/ns2.out" 2>/dev/null &
ns=$!
if screen_is "reconnects 1" && screen_re "tty:$link connected"; then ok "and reconnects when it is back"; else fail "and reconnects when it is back"; fi
kill $ns 2>/dev/null; wait $ns 2>/dev/null

# Steel beside the golfer from the start (synth --mag-disturbance, its nodes
# calibrated in the earth's field): the live view says so on the body
# nodes, whose field never has its calibrated strength.
mkdir -p "$scratch/steel"
"$SWINGLAB" synth --preset mid --swings 1 --address 1.5 --mag-disturbance --seed 9 --calibrate 20 \
	-o "$scratch/steel/demo" > /dev/null 2>&1
tui_start "$SWINGLAB demo --recordings $scratch/steel"
if screen_is "node 3 thorax" "steel nearby?" &&
	pane | awk '/node 3 thorax/ { getline; print }' | grep -qF "steel nearby?"; then
	ok "steel near a calibrated node: 'steel nearby?' on its plot"
else fail "steel near a calibrated node: 'steel nearby?' on its plot"; pane | sed 's/^/# | /'; fi
keys q

# Steel that comes and goes (recordings/mid-driver-magdist: set down at 8 s,
# carried away at 15 s): warned while it is there, not before or after.
md="$top_srcdir/recordings/mid-driver-magdist.swrec"
mkdir -p "$scratch/md"
cp "$md" "$scratch/md/demo.swrec"
tui_start "$SWINGLAB demo --recordings $scratch/md"
before=0 during=0 after=0
wait_for 20 pane_matches "connected t [5-6]\.[0-9] s" && pane_lacks "steel nearby?" && before=1
wait_for 20 pane_matches "connected t (9|1[0-3])\.[0-9] s" && pane_has "steel nearby?" && during=1
wait_for 30 pane_matches "connected t (1[7-9]|2[0-9])\.[0-9] s" && pane_lacks "steel nearby?" && after=1
if [ $before$during$after = 111 ]; then ok "steel set down and carried away: warned while it is there only"
else fail "steel set down and carried away: warned while it is there only ($before$during$after)"; pane | sed 's/^/# | /'; fi
keys q
