#!/bin/sh
# swinglab calibrate: the offsets fitted to a calibration recording made here
# (known offsets, AK8963 counts), refusals (one axis of rotation, one
# orientation held, no magnetometer), --apply writing them into a copy whose
# other bytes stay, fuse reading them back, and the usage and file errors of
# cli.md.
. "$top_srcdir/tests/lib.sh"
plan 14
cal="$scratch/cal.swrec"

# 25 s at 100 Hz. Node 1 turns through yaw 0.8 t, pitch 1.2 sin(0.45 t),
# roll 1.1 t (every direction), magnetometer offset (2, -1.5, 0.75) uT,
# accelerometer offset (0.1, -0.05, 0.2) m/s^2, its gyroscope reading 0
# (as if held still in every orientation); node 2 turns about z only, its
# accelerometer always up; node 3 has no magnetometer. Field: 49 uT, dip
# 60 deg.
awk 'BEGIN {
	print "# swinglab-recording 1"; print "# rate_hz 100"
	print "# node 1 lead_wrist mag 1"; print "# node 2 thorax mag 1"; print "# node 3 pelvis mag 0"
	print "t_s,node,ax,ay,az,gx,gy,gz,mx,my,mz"
	hy = 49 * cos(60 / 57.29578); hz = -49 * sin(60 / 57.29578)
	for (k = 0; k < 2500; k++) {
		t = k / 100
		for (n = 1; n <= 2; n++) {
			y = 0.8 * t; p = (n == 1) ? 1.2 * sin(0.45 * t) : 0; r = (n == 1) ? 1.1 * t : 0
			cy = cos(y); sy = sin(y); cp = cos(p); sp = sin(p); cr = cos(r); sr = sin(r)
			# m = R^T h with R = Rz(y) Ry(p) Rx(r), h = (0, hy, hz)
			mx = sy * cp * hy - sp * hz
			my = (cy * cr + sy * sp * sr) * hy + cp * sr * hz
			mz = (-cy * sr + sy * sp * cr) * hy + cp * cr * hz
			# gravity: g times the third row of R
			ax = -sp * 9.80665; ay = cp * sr * 9.80665; az = cp * cr * 9.80665
			if (n == 1) { mx += 2; my -= 1.5; mz += 0.75; ax += 0.1; ay -= 0.05; az += 0.2 }
			else { ax = 0; ay = 0; az = 9.81 }
			printf "%.2f,%d,%.5f,%.5f,%.5f,0,0,0,%.3f,%.3f,%.3f\n", t, n, ax, ay, az,
				0.15 * int(mx / 0.15 + (mx < 0 ? -0.5 : 0.5)), 0.15 * int(my / 0.15 + (my < 0 ? -0.5 : 0.5)),
				0.15 * int(mz / 0.15 + (mz < 0 ? -0.5 : 0.5))
		}
		printf "%.2f,3,0,0,9.81,0,0,0,,,\n", t
	}
}' >"$cal"

"$SWINGLAB" calibrate "$cal" >"$scratch/fit.csv" 2>"$scratch/err"
if [ $? -eq 0 ]; then ok "calibrate of a calibration recording"; else fail "calibrate: $(cat "$scratch/err")"; fi
if awk -F, '$1 == 1 { d = ($3 - 2) ^ 2 + ($4 + 1.5) ^ 2 + ($5 - 0.75) ^ 2; exit !(d < 0.05 ^ 2 && $10 == "ok" && $8 > 0.3 && $6 > 48.9 && $6 < 49.1) }' "$scratch/fit.csv"
then ok "node 1: the known offset within 0.05 uT, field 49 uT"; else fail "node 1: $(grep '^1,' "$scratch/fit.csv")"; fi
if awk -F, '$1 == 1 { d = ($11 - 0.1) ^ 2 + ($12 + 0.05) ^ 2 + ($13 - 0.2) ^ 2; exit !(d < 0.002 ^ 2 && $18 == "ok" && $14 > 9.80 && $14 < 9.81) }' "$scratch/fit.csv"
then ok "node 1: the known accelerometer offset within 0.002 m/s^2"; else fail "node 1 acc: $(grep '^1,' "$scratch/fit.csv")"; fi
if grep -q '^2,thorax,.*,held in too few orientations: hold it pointing every way$' "$scratch/fit.csv"
then ok "node 2's accelerometer (one orientation) refused"; else fail "node 2 acc: $(grep '^2,' "$scratch/fit.csv")"; fi
if grep -q '^2,thorax,.*,not turned through enough orientations' "$scratch/fit.csv"
then ok "node 2 (one axis of rotation) refused"; else fail "node 2: $(grep '^2,' "$scratch/fit.csv")"; fi
if grep -q '^3,pelvis,,,,,,,0,no magnetometer readings,' "$scratch/fit.csv"
then ok "node 3 has no magnetometer"; else fail "node 3: $(grep '^3,' "$scratch/fit.csv")"; fi

# --apply: node 1 of the demo recording gets the offset; nothing else changes.
demo="$top_srcdir/recordings/demo.swrec"
out="$scratch/demo-cal.swrec"
"$SWINGLAB" calibrate "$cal" --apply "$demo" -o "$out" >/dev/null 2>"$scratch/err"
if [ $? -eq 0 ] && grep -q "1 node calibrated" "$scratch/err"; then ok "--apply"; else fail "--apply: $(cat "$scratch/err")"; fi
line=$(grep '^# node 1 ' "$out")
if printf '%s\n' "$line" | grep -Eq '^# node 1 lead_wrist acc_range_g 16 gyro_range_dps 2000 mag 1 mag_offset_x (1\.99[5-9]|2\.00[0-5]) mag_offset_y -1\.(49[5-9]|50[0-5]) mag_offset_z 0\.7[45][0-9] acc_offset_x 0\.(099|100|101)[0-9] acc_offset_y -0\.0(49|50|51)[0-9] acc_offset_z 0\.(199|200|201)[0-9]$'
then ok "node 1's line carries both offsets (once)"; else fail "node line: $line"; fi
grep -v '^# node 1 ' "$demo" >"$scratch/a"
grep -v '^# node 1 ' "$out" >"$scratch/b"
if cmp -s "$scratch/a" "$scratch/b"; then ok "every other line unchanged"; else fail "other lines changed"; fi
# Applying again (in place) replaces the keys instead of adding more.
"$SWINGLAB" calibrate "$cal" --apply "$out" -o "$out" >/dev/null 2>&1
if [ "$(grep '^# node 1 ' "$out")" = "$line" ]; then ok "applied twice: the same line"; else fail "twice: $(grep '^# node 1 ' "$out")"; fi

# fuse reads the offset: node 1's quaternions move, the other nodes' do not.
"$SWINGLAB" fuse "$demo" -o "$scratch/q0.csv" 2>/dev/null
"$SWINGLAB" fuse "$out" -o "$scratch/q1.csv" 2>/dev/null
d1=$(paste -d, "$scratch/q0.csv" "$scratch/q1.csv" | awk -F, 'NR > 1 && $2 == 1 && $3 != $9 { n++ } END { print n + 0 }')
d2=$(paste -d, "$scratch/q0.csv" "$scratch/q1.csv" | awk -F, 'NR > 1 && $2 != 1 && $3 != $9 { n++ } END { print n + 0 }')
if [ "$d1" -gt 100 ] && [ "$d2" -eq 0 ]; then ok "fuse subtracts node 1's offset ($d1 rows differ), only node 1's"
else fail "fuse: node 1 $d1 rows differ, others $d2"; fi

"$SWINGLAB" calibrate "$cal" --apply "$demo" >/dev/null 2>&1
if [ $? -eq 2 ]; then ok "--apply without -o exits 2"; else fail "--apply without -o did not exit 2"; fi
"$SWINGLAB" calibrate "$scratch/none.swrec" >/dev/null 2>"$scratch/err"
if [ $? -eq 1 ] && grep -q "none.swrec" "$scratch/err"; then ok "a missing file: exit 1, named"; else fail "missing file: $(cat "$scratch/err")"; fi
printf 't_s,node\n' >"$scratch/plain.csv"
"$SWINGLAB" calibrate "$cal" --apply "$scratch/plain.csv" -o "$scratch/x.swrec" >/dev/null 2>"$scratch/err"
if [ $? -eq 1 ] && grep -q "plain.csv:1: not a swinglab recording" "$scratch/err" && [ ! -e "$scratch/x.swrec" ]
then ok "--apply to a non-recording: exit 1, file and line named, no output"; else fail "non-recording: $(cat "$scratch/err")"; fi
