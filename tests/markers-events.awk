# SPDX-License-Identifier: MIT
# The golf capture's swing events straight from its raw markers (the
# `swinglab markers --csv` rows), without the model's gap filling,
# smoothing or splines: an independent check of the truth that
# `swinglab markers --imu` writes. Prints "takeaway F", "top F" and
# "impact F" in fractional frames from the first (0-based), with the
# definitions of core/synth/from_markers.h: the head (centroid of the
# three Marker_2 markers) 1 cm from its first position, the lead arm's
# line (LShoulderBack to LWristTop) reversing in its backswing plane, the
# head's closest return to its first position once 0.5 m away.
BEGIN { FS = "," }
NR == 1 { next }
{
	f = $1 - 1
	if (f > nf) nf = f
	if ($7 != 1) next
	if ($3 ~ /^Marker_2:2:[123]$/) { hx[f] += $4 / 3; hy[f] += $5 / 3; hz[f] += $6 / 3; hn[f]++ }
	if ($3 == "LShoulderBack") { sx[f] = $4; sy[f] = $5; sz[f] = $6; sv[f] = 1 }
	if ($3 == "LWristTop") { wx[f] = $4; wy[f] = $5; wz[f] = $6; wv[f] = 1 }
}
function dist0(f) { return sqrt((hx[f] - hx[0]) ^ 2 + (hy[f] - hy[0]) ^ 2 + (hz[f] - hz[0]) ^ 2) }
END {
	for (f = 1; f <= nf && !(hn[f] == 3 && dist0(f) >= 0.01); f++) ;
	printf "takeaway %.3f\n", (f - 1) + (0.01 - dist0(f - 1)) / (dist0(f) - dist0(f - 1))
	ta = f
	for (; f <= nf && !(hn[f] == 3 && dist0(f) >= 0.5); f++) ;
	best = 1e9
	for (; f <= nf; f++)
		if (hn[f] == 3 && dist0(f) < best) { best = dist0(f); imp = f }
	printf "impact %d\n", imp
	# The arm line, its farthest turn from takeaway, the plane normal.
	for (f = ta; f <= imp; f++) { dx[f] = wx[f] - sx[f]; dy[f] = wy[f] - sy[f]; dz[f] = wz[f] - sz[f] }
	cmin = 2
	for (f = ta; f <= imp; f++) {
		c = (dx[ta] * dx[f] + dy[ta] * dy[f] + dz[ta] * dz[f]) / sqrt((dx[ta] ^ 2 + dy[ta] ^ 2 + dz[ta] ^ 2) * (dx[f] ^ 2 + dy[f] ^ 2 + dz[f] ^ 2))
		if (c < cmin) { cmin = c; far = f }
	}
	nx = dy[ta] * dz[far] - dz[ta] * dy[far]
	ny = dz[ta] * dx[far] - dx[ta] * dz[far]
	nz = dx[ta] * dy[far] - dy[ta] * dx[far]
	# Turn between frames f and f + 1 about n (sign and size suffice).
	peak = 0
	for (f = ta; f < imp; f++) {
		r[f] = (dy[f] * dz[f + 1] - dz[f] * dy[f + 1]) * nx + (dz[f] * dx[f + 1] - dx[f] * dz[f + 1]) * ny + (dx[f] * dy[f + 1] - dy[f] * dx[f + 1]) * nz
		if (f <= far && r[f] > peak) peak = r[f]
	}
	for (f = ta; f < imp && r[f] < 0.5 * peak; f++) ;
	for (; f < imp && r[f] > 0; f++) ;
	# r[f] is the turn over (f, f + 1): its zero lies between the
	# midpoints f - 0.5 and f + 0.5.
	printf "top %.3f\n", (f - 0.5) + r[f - 1] / (r[f - 1] - r[f])
}
