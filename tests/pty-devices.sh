#!/bin/sh
# SPDX-License-Identifier: MIT
# End to end over pseudo-terminals: node-sim --device serves a recording
# as a WitMotion or an x-IMU3, tests/devread reads it through the tty:
# transport, the recogniser and the device parsers. The simulated
# WitMotion changes its rate after the host's unlock + rate command and
# keeps it without one. `ports --probe` says what each port speaks and
# sends nothing.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/pty-common.sh"
plan 15
DEVREAD=$top_builddir/tests/devread
src=$scratch/src.swrec
make_source "$src" 4

# near HZ WANT: HZ within 15 % of WANT (a busy machine's timing)
near() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > 0.85 * b && a < 1.15 * b) }'; }

# stop_nodesim: end it with SIGTERM, wait for its summary
stop_nodesim() { kill -TERM "$NS_PID" 2>/dev/null; wait "$NS_PID" 2>/dev/null; }

# 1. WitMotion, configured at 1.5 s: 100 Hz, then 200 Hz with the time packet
start_nodesim "$scratch/ns1.out" "$scratch/ns1.err" "$src" --device witmotion --node 1 --loop ||
	{ fail "node-sim --device witmotion did not start"; exit 0; }
"$DEVREAD" "tty:$NS_PTY" witmotion 4 --configure 1.5 > "$scratch/r1" 2> "$scratch/r1.err"
stop_nodesim
sed 's/^/# /' "$scratch/r1" "$scratch/r1.err"
grep 'device' "$scratch/ns1.err" | sed 's/^/# /'
check "witmotion: recognised from its first 0.5 s" [ "$(kv "$scratch/r1" detected)" = witmotion ]
check "witmotion: no checksum error, garbage byte or lost sample" [ "$(kv "$scratch/r1" bad)" = 0 ]
check "witmotion: 100 Hz before the configuration" near "$(kv "$scratch/r1" before_hz)" 100
check "witmotion: 200 Hz after unlock + rate" near "$(kv "$scratch/r1" after_hz)" 200
check "witmotion: the time packet after the content command" [ "$(kv "$scratch/r1" sensor_clock)" -gt 100 ]
check "witmotion: the simulator obeyed 2 commands, ends at 200 Hz" \
	sh -c "[ '$(kv "$scratch/ns1.err" commands)' = 2 ] && [ '$(kv "$scratch/ns1.err" rate_hz)' = 200 ]"

# 2. WitMotion left alone: no command sent, the rate stays
start_nodesim "$scratch/ns2.out" "$scratch/ns2.err" "$src" --device witmotion --node 3 --rate 50 --loop ||
	{ fail "node-sim --device witmotion did not start"; exit 0; }
"$DEVREAD" "tty:$NS_PTY" witmotion 2 > "$scratch/r2" 2> "$scratch/r2.err"
stop_nodesim
sed 's/^/# /' "$scratch/r2"
check "witmotion unconfigured: 50 Hz, no command, no time packet" sh -c \
	"awk -v a='$(kv "$scratch/r2" before_hz)' 'BEGIN { exit !(a > 42.5 && a < 57.5) }' && \
	 [ '$(kv "$scratch/ns2.err" commands)' = 0 ] && [ '$(kv "$scratch/r2" sensor_clock)' = 0 ]"

# 3. x-IMU3, ASCII and binary, at 400 Hz with the field at 20 Hz
for form in ascii binary; do
	extra=; [ $form = binary ] && extra=--binary
	start_nodesim "$scratch/ns3.out" "$scratch/ns3.err" "$src" --device ximu3 --node 1 --loop $extra ||
		{ fail "node-sim --device ximu3 did not start"; exit 0; }
	"$DEVREAD" "tty:$NS_PTY" ximu3 2 > "$scratch/r3" 2> "$scratch/r3.err"
	stop_nodesim
	sed 's/^/# /' "$scratch/r3" "$scratch/r3.err"
	check "ximu3 $form: recognised, nothing dropped" sh -c \
		"[ '$(kv "$scratch/r3" detected)' = ximu3 ] && [ '$(kv "$scratch/r3" bad)' = 0 ]"
	check "ximu3 $form: 400 Hz" near "$(kv "$scratch/r3" before_hz)" 400
	check "ximu3 $form: most samples carry the 20 Hz field" sh -c \
		"[ '$(kv "$scratch/r3" mag)' -gt \$(( $(kv "$scratch/r3" samples) * 8 / 10 )) ]"
done

# 4. ports --probe: three simulators, a port that is none of them
start_nodesim "$scratch/p1.out" "$scratch/p1.err" "$src" --device witmotion --node 1 --loop || { fail "p1"; exit 0; }
P1_PID=$NS_PID P1=$NS_PTY
start_nodesim "$scratch/p2.out" "$scratch/p2.err" "$src" --device ximu3 --node 1 --loop --binary || { fail "p2"; exit 0; }
P2_PID=$NS_PID P2=$NS_PTY
start_nodesim "$scratch/p3.out" "$scratch/p3.err" "$src" --nodes 2 --loop || { fail "p3"; exit 0; }
P3_PID=$NS_PID P3=$NS_PTY
"$SWINGLAB" ports --probe -p "tty:$P1" -p "tty:$P2" -p "tty:$P3" -p tty:/nonexistent > "$scratch/probe" 2>&1
st=$?
kill -TERM $P1_PID $P2_PID $P3_PID
wait $P1_PID $P2_PID $P3_PID
sed 's/^/# /' "$scratch/probe"
check "ports --probe names what each port speaks, and a port it cannot open" sh -c "
	test $st -eq 0 &&
	grep -q '^tty:$P1	-	-	witmotion\$' '$scratch/probe' && grep -q '^tty:$P2	-	-	ximu3\$' '$scratch/probe' &&
	grep -q '^tty:$P3	-	-	swinglab\$' '$scratch/probe' &&
	grep -q '^tty:/nonexistent	-	-	tty:/nonexistent: No such file or directory\$' '$scratch/probe'"
check "ports --probe sends nothing to a sensor" sh -c "
	test '$(kv "$scratch/p1.err" host_bytes)' = 0 && test '$(kv "$scratch/p2.err" host_bytes)' = 0"
