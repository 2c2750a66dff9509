#!/bin/sh
# SPDX-License-Identifier: MIT
# Sensors a golfer can buy, end to end over pseudo-terminals
# (shared/spec/devices.md): one `record` of three ports at once, two
# simulated WitMotions and a protocol v1 node-sim, each with its own
# clock skew and link latency, every device recognised from its bytes.
# The host configures each WitMotion on open (the simulator logs the
# bytes and obeys them: 100 Hz becomes 200 Hz with the time packet), the
# ports' placements and devices are in the node lines,
# one WitMotion port vanishes and comes back (configured again) while the
# others go on (their steps line up on one axis within a sample period),
# and a fourth port that speaks nothing known is named
# without stopping the rest. Then configure=no sends nothing, and two
# device ports naming one placement are refused.
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/pty-common.sh"
plan 14

# A 1 s source at 1 kHz looped: every node's ax steps from 0 to 5 g at
# 0.5025 s and back at 1.0 s; the steps of the three nodes are one
# instant, so their recorded times tell how well the session's axis lines
# the ports up. The step falls between two periods of a 200 Hz WitMotion
# (it sends the latest sample of each instant: its step is at 0.505 s,
# the protocol v1 node's at 0.503 s), so the sampling alone moves no edge
# by a whole period.
src=$scratch/steps.swrec
awk 'BEGIN {
	print "# swinglab-recording 1"; print "# rate_hz 1000"; print "# handedness right"
	print "# node 1 lead_wrist acc_range_g 16 gyro_range_dps 2000 mag 1"
	print "# node 2 thorax acc_range_g 16 gyro_range_dps 2000 mag 1"
	print "# node 3 club acc_range_g 16 gyro_range_dps 2000 mag 1"
	print "t_s,node,ax,ay,az,gx,gy,gz,mx,my,mz"
	for (i = 0; i < 1000; i++) {
		t = i / 1000.0; ax = i >= 503 ? 49.03325 : 0
		for (id = 1; id <= 3; id++)
			printf "%.3f,%d,%.5f,0.5,9.80665,0.1,-0.2,0.3,20.0,5.0,-40.0\n", t, id, ax
	}
}' > "$src"

at=$(awk -v t="$(date +%s.%N)" 'BEGIN { printf "%.3f", t + 2 }')
link=$scratch/wit2
start_nodesim "$scratch/w1.out" "$scratch/w1.err" "$src" --device witmotion --node 1 --loop \
	--start-at "$at" --clock-offset 7.25 --clock-drift 50 --latency 12 --seed 3 ||
	{ fail "node-sim witmotion 1 started"; exit 0; }
W1_PID=$NS_PID W1=$NS_PTY
start_nodesim "$scratch/w2.out" "$scratch/w2.err" "$src" --device witmotion --node 3 --loop \
	--start-at "$at" --clock-offset -2.5 --latency 6 --seed 4 --link "$link" ||
	{ fail "node-sim witmotion 2 started"; exit 0; }
W2_PID=$NS_PID
start_nodesim "$scratch/v.out" "$scratch/v.err" "$src" --nodes 2 --loop \
	--start-at "$at" --clock-offset 0.75 --latency 3 --seed 5 || { fail "node-sim v1 started"; exit 0; }
V_PID=$NS_PID V=$NS_PTY
# A fourth port that speaks nothing known: modem chatter on a FIFO.
mkfifo "$scratch/modem"
(for i in $(seq 80); do echo "AT+CSQ OK +CREG: 0,1"; sleep 0.1; done) > "$scratch/modem" &
M_PID=$!

"$SWINGLAB" record -p "tty:$W1=lead_wrist" -p "tty:$link=club" -p "tty:$V=thorax" -p "tty:$scratch/modem" \
	-o "$scratch/rec.swrec" 2> "$scratch/rec.err" &
rec_pid=$!
# Node ids follow the header's placements (ids go to whoever is heard first).
id_of() { sed -n "s/^# node \([0-9]*\) $1 .*/\1/p" "$scratch/rec.swrec" | head -n 1; }
lines_of() { grep -c "^[0-9.]*,$1," "$scratch/rec.swrec" 2>/dev/null || echo 0; }
wait_for 10 grep -q '^t_s,' "$scratch/rec.swrec"
ID_W1=$(id_of lead_wrist) ID_W2=$(id_of club) ID_V=$(id_of thorax)
# 8 s of the first WitMotion: five steps after its configuration settled.
wait_for 15 sh -c "test \$(grep -c '^[0-9.]*,$ID_W1,' '$scratch/rec.swrec') -ge 1600"
diag "node lines: $(grep '^# node' "$scratch/rec.swrec" | tr '\n' '|')"
kill -TERM $W2_PID
wait $W2_PID
wait_for 5 grep -q "tty:$link.*went away" "$scratch/rec.err"
n1=$(lines_of "$ID_W1") nv=$(lines_of "$ID_V") n2=$(lines_of "$ID_W2")
sleep 1
check "while one WitMotion port is gone the others go on" sh -c \
	"test \$(( \$(grep -c '^[0-9.]*,$ID_W1,' '$scratch/rec.swrec') - $n1 )) -ge 150 && \
	 test \$(( \$(grep -c '^[0-9.]*,$ID_V,' '$scratch/rec.swrec') - $nv )) -ge 150"
"$SWINGLAB" node-sim "$src" --device witmotion --node 3 --loop --link "$link" \
	> "$scratch/w3.out" 2> "$scratch/w3.err" &
W3_PID=$!
check "the gone port reconnects on its own and its sensor records again" \
	wait_for 8 sh -c "grep -q 'reconnected' '$scratch/rec.err' && \
		test \$(grep -c '^[0-9.]*,$ID_W2,' '$scratch/rec.swrec') -ge $((n2 + 300))"
kill -TERM $rec_pid
wait $rec_pid
st=$?
kill -TERM $W1_PID $V_PID $W3_PID 2>/dev/null
wait $W1_PID $V_PID $W3_PID
kill $M_PID 2>/dev/null
wait $M_PID 2>/dev/null
check "record of four ports exits 0" test $st -eq 0
diag "$(grep -v '^record:' "$scratch/rec.err" | tr '\n' '|')"
diag "$(grep '^record:' "$scratch/rec.err" | cut -c1-300 | tr '\n' '|')"
diag "$(grep 'device' "$scratch/w1.err" "$scratch/w2.err" "$scratch/w3.err" | tr '\n' '|')"

# Configuration: unlock, 200 Hz (0B), time + acceleration + rate + field
# (17 00), byte for byte; no save (FF AA 00); obeyed, so 200 Hz arrive.
config=ffaa6988b5ffaa030b00ffaa021700
sent=$(for f in w1 w2 w3; do kv "$scratch/$f.err" host_hex; done | sort -u | tr '\n' ' ')
check "the host sent unlock, rate and content to each WitMotion, never save ($sent)" test "$sent" = "$config "
obeyed=$(for f in w1 w2 w3; do echo "$(kv "$scratch/$f.err" commands)@$(kv "$scratch/$f.err" rate_hz)"; done |
	sort -u | tr '\n' ' ')
check "each simulated WitMotion obeyed both and ends at 200 Hz ($obeyed)" test "$obeyed" = "2@200 "
r1=$(kv "$scratch/rec.err" "node${ID_W1}_rate_hz") r2=$(kv "$scratch/rec.err" "node${ID_W2}_rate_hz")
check "record says the WitMotions arrive at 200 Hz ($r1, $r2)" \
	awk -v a="$r1" -v b="$r2" 'BEGIN { exit !(a > 190 && a < 210 && b > 190 && b < 210) }'

check "every port recognised from its bytes, and counted" sh -c "
	test \$(grep -c '^record: tty:.*device=witmotion' '$scratch/rec.err') -eq 2 &&
	test \$(grep -c '^record: tty:.*device=swinglab' '$scratch/rec.err') -eq 1 &&
	grep '^record: tty:.*device=witmotion' '$scratch/rec.err' | grep -q 'checksum_errors=0 garbage_bytes=0'"
check "the node lines carry placement, device and rate" sh -c "
	grep -Eq '^# node $ID_W1 lead_wrist acc_range_g 16 gyro_range_dps 2000 mag 1 .*device witmotion' '$scratch/rec.swrec' &&
	grep -Eq '^# node $ID_W2 club .*device witmotion' '$scratch/rec.swrec' &&
	grep -Eq '^# node $ID_V thorax .*device swinglab' '$scratch/rec.swrec'"
check "the port that speaks nothing known is named, not fatal" \
	grep -q "tty:$scratch/modem: [0-9]* bytes in 3 s but none that swinglab, witmotion, ximu3 speaks" "$scratch/rec.err"

# One time axis: the rising steps (ax over 2.5 g) of the three nodes while
# all three ran from the common start, skews of 7.25 s, -2.5 s and 0.75 s
# and latencies of up to 12, 6 and 3 ms injected. Each step of the first
# WitMotion (after its configuration settled: t > 2 s, before the second
# went away) against the nearest of each other node: the median of each
# pair's signed differences is where the session put that port's axis,
# and it must be within one sample period (5 ms at 200 Hz; the sampling
# alone puts the protocol v1 node's steps 2 ms before the WitMotions').
# The worst single step is shown, not checked: one step delivered during
# a scheduling stall of a loaded machine is the host's, not the axis'.
# What makes this independent of scheduling: the recorded times are the
# nodes' own clocks (the time packet's milliseconds, protocol v1's
# microseconds) plus each node's smallest arrival delay, and node-sim
# times every stream from the common --start-at instant, not from when
# its process woke (io/nodesim.c stream_origin), so the three steps are
# one host instant on the sensors' clocks whatever the load; the arrival
# times themselves (latency, a late wake) enter only through that
# smallest delay.
awk -F, -v a="$ID_W1" -v b="$ID_W2" -v c="$ID_V" -v until="$(awk -v n="$n1" 'BEGIN { print n / 200 - 1 }')" '
	function median(v, n,   i, j, x) {
		for (i = 2; i <= n; i++) { x = v[i]; for (j = i - 1; j >= 1 && v[j] > x; j--) v[j + 1] = v[j]; v[j + 1] = x }
		return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
	}
	/^#/ || /^t_s/ { next }
	{ hi = $3 > 24.5; if (hi && !was[$2]) edge[$2, ++ne[$2]] = $1; was[$2] = hi }
	END {
		worst = 0; used = 0; split(b " " c, other, " ")
		for (i = 1; i <= ne[a]; i++) {
			t = edge[a, i]; if (t < 2 || t > until) continue
			used++
			for (k = 1; k <= 2; k++) {
				best = 1e9
				for (j = 1; j <= ne[other[k]]; j++) {
					d = edge[other[k], j] - t
					if ((d < 0 ? -d : d) < (best < 0 ? -best : best)) best = d
				}
				diff[k, used] = best
				if ((best < 0 ? -best : best) > worst) worst = best < 0 ? -best : best
			}
		}
		m = 0
		for (k = 1; k <= 2; k++) {
			for (i = 1; i <= used; i++) col[i] = diff[k, i]
			x = used ? median(col, used) : 1e9; x = x < 0 ? -x : x
			if (x > m) m = x
		}
		printf "edges=%d median_ms=%.2f worst_ms=%.2f\n", used, m * 1000, worst * 1000
	}' "$scratch/rec.swrec" > "$scratch/edges"
# Before that anchoring the WitMotions came out 2 to 11 ms off, varying
# from run to run: the simulators woke that far apart (measured: 3.8 ms
# between the two WitMotions' start, 3.9 ms between their steps), while
# the host mapped every WitMotion sample within 0.5 ms of its simulator's
# schedule (the time packet path is not the cause).
diag "one time axis: $(cat "$scratch/edges")"
check "the three ports' steps line up within a sample period ($(cat "$scratch/edges"))" \
	awk -v s="$(cat "$scratch/edges")" 'BEGIN { split(s, f, /[ =]/); exit !(f[2] >= 3 && f[4] < 5) }'
check "samples in non-decreasing time, none invented while the port was gone" \
	awk -F, '/^[0-9]/ { if ($1 < last) exit 1; last = $1 }' "$scratch/rec.swrec"

# configure=no: the sensor is left alone, its 100 Hz stays.
start_nodesim "$scratch/n.out" "$scratch/n.err" "$src" --device witmotion --node 1 --loop ||
	{ fail "node-sim witmotion (left alone) started"; exit 0; }
N_PID=$NS_PID N=$NS_PTY
"$SWINGLAB" record -p "tty:$N=lead_wrist,configure=no" -o "$scratch/no.swrec" --seconds 3 2> "$scratch/no.err"
st=$?
kill -TERM $N_PID
wait $N_PID
diag "$(tr '\n' '|' < "$scratch/no.err") $(grep device "$scratch/n.err")"
got="$st $(kv "$scratch/n.err" host_bytes) $(kv "$scratch/n.err" rate_hz)"
r=$(kv "$scratch/no.err" node1_rate_hz)
check "configure=no: exit 0, not one byte sent, the sensor stays at 100 Hz ($got, $r)" sh -c "
	test '$got' = '0 0 100' && awk -v r='$r' 'BEGIN { exit !(r > 95 && r < 105) }'"
# The smoother's spacing after its warm-up (50 samples): uniform 10 ms
# but where a stall of the loaded host (over 0.25 s, taken for a dropped
# link) moved the line: at most 5 % of the steps off by more than 1 ms.
spacing=$(awk -F, '/^[0-9]/ { if (n++ > 50) { m++; d = $1 - last; if (d < 0.009 || d > 0.011) bad++ } last = $1 }
	END { printf "steps=%d off=%d", m, bad }' "$scratch/no.swrec")
check "configure=no: the arrival times are smoothed to the sensor's period ($spacing)" \
	awk -v s="$spacing" 'BEGIN { split(s, f, /[ =]/); exit !(f[2] > 200 && f[4] <= f[2] / 20) }'

"$SWINGLAB" record -p "tty:/dev/null=club,device=witmotion" -p "tty:/dev/zero=club,device=ximu3" \
	-o "$scratch/x.swrec" 2> "$scratch/dup.err"
st=$?
check "two device ports naming one placement: exit 2, naming both" sh -c "
	test $st -eq 2 && grep -q 'tty:/dev/null and tty:/dev/zero both name the placement club' '$scratch/dup.err'"
