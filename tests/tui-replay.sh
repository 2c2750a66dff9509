#!/bin/sh
# SPDX-License-Identifier: MIT
# The replay screen in tmux on a small recording written here: stepping
# to impact through the events, sample steps, playing to the end, channel
# and units, and the errors of `swinglab replay`.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 14

rec="$scratch/swing.swrec"
# 2 nodes at 100 Hz for 3 s; node 1 spins at 30 rad/s (1718.9 deg/s) for
# one sample at t = 1.50 s, the impact written in the file.
{
	printf '# swinglab-recording 1\n# rate_hz 100\n# handedness right\n'
	printf '# node 1 lead_wrist acc_range_g 16 gyro_range_dps 2000 mag 0\n'
	printf '# node 7 thorax acc_range_g 16 gyro_range_dps 2000 mag 0\n'
	printf 't_s,node,ax,ay,az,gx,gy,gz,mx,my,mz\n'
	printf '# event takeaway 0.5\n# event top 1.2\n# event impact 1.5\n# event finish 2.2\n'
	i=0
	while [ $i -lt 300 ]; do
		t=$(printf '%d.%02d' $((i / 100)) $((i % 100)))
		g=0.5
		[ $i -eq 150 ] && g=30
		printf '%s,1,0.1,0.2,9.81,0,0,%s,,,\n%s,7,0,0,9.81,0.1,0,0,,,\n' "$t" "$g" "$t"
		i=$((i + 1))
	done
} > "$rec"

tui_start "$SWINGLAB replay $rec --speed 8"
if screen_is "Replay" "swing.swrec" "100 Hz, 2 nodes, 2.990 s, 600 samples" "node 1 lead_wrist" "node 7 thorax" "paused"; then
	ok "replay opens the recording with one panel per node"
else fail "replay opens the recording with one panel per node"; fi

keys n
if screen_is "t    0.500 s" "event: takeaway"; then ok "n jumps to the first event"; else fail "n jumps to the first event"; fi
keys n n
if screen_is "t    1.500 s" "event: impact (file)" "now 1718.9 deg/s" && screen_re "gyro +0\.0 +0\.0 +1718\.9 deg/s"; then
	ok "stepping through events reaches impact with its spike"
else fail "stepping through events reaches impact with its spike"; fi
keys Right
if screen_is "t    1.510 s" "now 28.6 deg/s" && wait_for 5 pane_lacks "event: impact"; then
	ok "Right steps one sample forward"
else fail "Right steps one sample forward"; fi
keys Left Left
if screen_is "t    1.490 s"; then ok "Left steps back sample by sample"; else fail "Left steps back sample by sample"; fi
keys p
if screen_is "t    1.200 s" "event: top"; then ok "p jumps to the previous event"; else fail "p jumps to the previous event"; fi

keys Tab
if screen_is "node 7" && screen_re "gyro +5\.7 +0\.0 +0\.0 deg/s"; then ok "Tab shows the next node's readout"; else fail "Tab shows the next node's readout"; fi

# From 1.200 s, the end (2.990 s) is reached only by playing (0.22 s at
# 8x, too short to catch "playing" reliably on the pane).
keys Space
if screen_is "t    2.990 s" "paused 8x"; then
	ok "Space plays (at --speed 8) to the end and pauses"
else fail "Space plays (at --speed 8) to the end and pauses"; fi

keys o Down Right Escape c
if screen_is "|specific force|" "now 9.8 m/s^2" && screen_re "gyro +0\.1 +0\.0 +0\.0 rad/s"; then
	ok "c plots specific force; settings switch the readout to rad/s"
else fail "c plots specific force; settings switch the readout to rad/s"; fi

"$SWINGLAB" replay "$scratch/none.swrec" > "$scratch/out" 2> "$scratch/err"
st=$?
"$SWINGLAB" replay > /dev/null 2>&1
st2=$?
if [ $st -eq 1 ] && grep -q "none.swrec" "$scratch/err" && [ ! -s "$scratch/out" ] && [ $st2 -eq 2 ]; then
	ok "replay of a missing file: status 1 naming the file; no file: status 2"
else fail "replay of a missing file: status 1 naming the file; no file: status 2 ($st, $st2)"; fi

# The bundled demo recording: the detected swings (core/analysis, as
# `swinglab analyze`) on the timeline, their cards, the summary.
demo="$top_srcdir/recordings/demo.swrec"
if [ -f "$demo" ] && [ -n "$PYTHON3" ]; then
	"$SWINGLAB" analyze "$demo" --json > "$scratch/demo.json"
	imp=$("$PYTHON3" -c 'import json,sys; print("%.3f" % json.load(open(sys.argv[1]))["swings"][0]["events"]["impact"])' "$scratch/demo.json")
	tempo=$("$PYTHON3" -c 'import json,sys; print(json.load(open(sys.argv[1]))["swings"][0]["tempo_ratio"])' "$scratch/demo.json")
	# Settings are saved: back to the defaults (degrees) after the rad/s case.
	rm -f "$scratch/config/swinglab/settings.conf"
	tui_start "$SWINGLAB replay $demo"
	screen_is "demo.swrec" >/dev/null
	keys '>'
	if screen_is "t    $imp s" "event: impact (swing 1)" "Swing 1 of " "90+-15" "checks in their band" &&
		pane_lacks "shoulder_turn_90" &&
		screen_re "phase +B+D+F+"; then
		ok "> jumps to the first swing's impact ($imp s, as analyze) and shows its card and phases"
	else fail "> jumps to the first swing's impact ($imp s, as analyze) and shows its card and phases"; fi
	shown=$(pane | sed -n 's/.*tempo  *\([0-9.]*\) : 1.*/\1/p' | head -n 1)
	if [ -n "$shown" ] && awk -v a="$shown" -v b="$tempo" 'BEGIN { d = a - b; exit !(d < 0.006 && d > -0.006) }'; then
		ok "the card's tempo $shown is analyze's $tempo"
	else fail "the card's tempo '$shown' is analyze's $tempo"; fi
	keys v
	if screen_is "Session summary:" "tempo_ratio" "club_speed_mps"; then ok "v shows the session summary"; else fail "v shows the session summary"; fi
	# Back to the top of swing 1: the hinge plot's value is the card's and
	# analyze's hinge at top.
	keys v
	top=$("$PYTHON3" -c 'import json,sys; print(json.load(open(sys.argv[1]))["swings"][0]["hinge_top_deg"])' "$scratch/demo.json")
	n=0
	while [ $n -lt 6 ] && ! pane_has "event: top (swing 1)"; do
		# One key at a time: wait until the cursor has moved.
		before=$(pane | sed -n 's/^ t  *\([0-9.]*\) s of.*/\1/p')
		keys p
		wait_for 5 sh -c "! $TMUX_BIN -L $tmux_sock capture-pane -p -t t | grep -q '^ t  *$before s of'" >/dev/null
		n=$((n + 1))
	done
	if screen_is "event: top (swing 1)" "wrist hinge (rotation from address)"; then
		plot=$(pane | sed -n 's/.*wrist hinge (rotation from address)  now \([0-9.-]*\) deg.*/\1/p' | head -n 1)
		card=$(pane | sed -n 's/.*hinge top  *\([0-9.-]*\) deg.*/\1/p' | head -n 1)
		if [ -n "$plot" ] && [ -n "$card" ] && awk -v a="$plot" -v b="$card" -v c="$top" \
			'BEGIN { d = a - b; e = a - c; exit !(d < 0.25 && d > -0.25 && e < 0.25 && e > -0.25) }'; then
			ok "the hinge plot at the top reads $plot deg: the card's $card, analyze's $top"
		else fail "the hinge plot at the top reads '$plot' deg: the card's '$card', analyze's $top"; pane | sed "s/^/# | /"; fi
	else fail "the hinge plot at the top reads the card's hinge at top"; fi
else
	skip "no recordings/demo.swrec or no python3"
	skip "no recordings/demo.swrec or no python3"
	skip "no recordings/demo.swrec or no python3"
	skip "no recordings/demo.swrec or no python3"
fi
