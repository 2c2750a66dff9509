#!/bin/sh
# SPDX-License-Identifier: MIT
# The swing card in words (issue 20): in replay, each metric with its unit
# (deg, then rad with three decimals and mph after a settings switch), its
# target band, the plain-language verdict of a value outside its band, the
# estimate note on the club speed and no internal check id anywhere; and
# analyze's text in the same words, with the range bar, while analyze
# --json keeps the check ids.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 7

demo="$top_srcdir/recordings/demo.swrec"
if [ ! -f "$demo" ] || [ -z "$PYTHON3" ]; then
	for i in 1 2 3 4 5 6 7; do skip "no recordings/demo.swrec or no python3"; done
	exit 0
fi
"$SWINGLAB" analyze "$demo" --json > "$scratch/demo.json"
field() { "$PYTHON3" -c 'import json,sys; print(json.load(open(sys.argv[1]))["swings"][0][sys.argv[2]])' "$scratch/demo.json" "$1"; }
shoulder=$(field shoulder_turn_deg)
speed=$(field club_speed_estimate_mps)
ids="shoulder_turn_90 hip_turn_45 thigh_turn_45 turn_ratio_half tempo_3_to_1 speed_gain_1_5 sequence_proximal sway_small PASS FAIL"
no_ids() {
	for id in $ids; do
		pane_lacks "$id" || { diag "'$id' is on the pane"; return 1; }
	done
}

tui_start "$SWINGLAB replay $demo"
screen_is "demo.swrec" >/dev/null
keys '>'
if screen_is "Swing 1 of " && screen_re "shoulder turn +[0-9]+\.[0-9] deg 90\+-15" &&
	screen_re "hip turn +[0-9]+\.[0-9] deg 45\+-12" && screen_re "tempo +[0-9]\.[0-9]{2} : 1 3\+-0\.75"; then
	ok "the card shows each metric in degrees with its target band"
else fail "the card shows each metric in degrees with its target band"; fi
# The demo's driver backswing (0.84 s) is beyond Blast's 0.75 +- 0.075 s.
if screen_re "backswing +0\.8[0-9]{2} s 0\.75\+-0\.075" && screen_is "slow backswing" "mid players: 0.43" &&
	screen_re "club speed +[0-9]+\.[0-9] m/s est\." && screen_is "checks in their band" && no_ids; then
	ok "the club's backswing band, its verdict in words, the estimate note, the observed ratio; no ids"
else fail "the club's backswing band, its verdict in words, the estimate note, the observed ratio; no ids"; pane | sed 's/^/# | /'; fi
# Settings: angles in radians, speeds in mph.
keys o Down Right Down Right Escape
# The card beside the plots is 33 cells wide at 100 columns: a band that
# does not fit beside its value goes on the line below, never cut.
if screen_re "shoulder turn +[0-9]\.[0-9]{3} rad" && screen_is "target 1.571 +- 0.262" &&
	screen_re "hip turn +[0-9]\.[0-9]{3} rad( 0\.785\+-0\.209)?\$" && pane_lacks "1.571+-0. "; then
	got=$(pane | sed -n 's/.*shoulder turn  *\([0-9.]*\) rad.*/\1/p' | head -n 1)
	if awk -v a="$got" -v d="$shoulder" 'BEGIN { e = a - d * 3.14159265 / 180; exit !(e < 0.0006 && e > -0.0006) }'; then
		ok "after the settings switch angles show in rad with three decimals ($got rad = $shoulder deg)"
	else fail "rad value $got is not $shoulder deg"; fi
else fail "after the settings switch angles show in rad with three decimals"; fi
if screen_re "club speed +[0-9]+\.[0-9] mph est\."; then
	got=$(pane | sed -n 's/.*club speed  *\([0-9.]*\) mph.*/\1/p' | head -n 1)
	if awk -v a="$got" -v s="$speed" 'BEGIN { e = a - s * 2.2369363; exit !(e < 0.06 && e > -0.06) }' && no_ids; then
		ok "the club speed shows in mph ($got mph = $speed m/s), still marked an estimate"
	else fail "the club speed $got mph is not $speed m/s"; fi
else fail "the club speed shows in mph"; pane | sed 's/^/# | /'; fi

# analyze's text: the same words, the band, the bar, the source.
"$SWINGLAB" analyze "$demo" > "$scratch/demo.txt"
if grep -Eq "^    hip turn +[0-9.]+ deg +target 45 \+- 12  \[---\|[-*]{5}\|---\]  \(Hogan 1985; Nicklaus 2007\)" "$scratch/demo.txt" &&
	grep -q "backswing took 0.8[0-9]* s, target 0.75 +- 0.075: slow backswing" "$scratch/demo.txt" &&
	grep -q "club speed .* m/s   estimate from hand speed and club length" "$scratch/demo.txt"; then
	ok "analyze's text gives each metric its band, range bar, source and verdict in words"
else fail "analyze's text gives each metric its band, range bar, source and verdict in words"; sed 's/^/# | /' "$scratch/demo.txt" | head -25; fi
if ! grep -Eq "shoulder_turn_90|sway_small|tempo_3_to_1|\[pass\]|\[FAIL\]" "$scratch/demo.txt"; then
	ok "analyze's text has no check ids"
else fail "analyze's text has no check ids"; fi
# The JSON keeps its contract: the same check ids.
ck=$("$PYTHON3" -c 'import json,sys; print(" ".join(c["id"] for c in json.load(open(sys.argv[1]))["swings"][0]["checks"]))' "$scratch/demo.json")
words=$("$PYTHON3" -c 'import json,sys; c=json.load(open(sys.argv[1]))["swings"][0]["checks"][1]; print(c["label"], c["verdict"])' "$scratch/demo.json")
if [ "$ck" = "shoulder_turn_90 hip_turn_45 thigh_turn_45 turn_ratio_half tempo_3_to_1 speed_gain_1_5 sequence_proximal_to_distal sway_small" ] &&
	[ "$words" = "hip turn None" ]; then
	ok "analyze --json keeps its check ids and adds the words (a passing check's verdict is null)"
else fail "analyze --json keeps its check ids ($ck)"; fi
