/* SPDX-License-Identifier: MIT */
/* swinglab tui: what the live view shows of a session of several ports
 * (ports_live.h). */
#include <config.h>

#include <string.h>

#include "tui/ports_live.h"

/* The counters of every port of a session summed (packets as frames)
 * into *sum. */
const protocol_counters *ports_live_counters(const ports_session *ps, protocol_counters *sum)
{
	memset(sum, 0, sizeof *sum);
	for (int p = 0; p < ports_session_n_ports(ps); p++) {
		const live *l = livesession_port(ports_session_live(ps), p);
		device_counters c;
		live_device_counters(l, &c);
		sum->frames_ok += c.packets;
		sum->crc_errors += c.checksum_errors;
		sum->lost_samples += c.lost_samples;
	}
	return sum;
}

/* Several ports: a counter group per port on the counters' line
 * ("P1 1234 crc 0 lost 0 r0": packets, checksum errors, lost samples,
 * reconnects; GONE while it is), the latency after them. */
void ports_live_status(const ports_session *ps, plot_grid *g, int y, int p95)
{
	int W = g->w, x = 1;
	for (int p = 0; p < ports_session_n_ports(ps) && x < W - 2; p++) {
		const live *l = livesession_port(ports_session_live(ps), p);
		device_counters c;
		live_device_counters(l, &c);
		int gone = live_state(l) == LIVE_GONE;
		x += app_printf(g, x, y, W - 1 - x, gone ? THEME_BAD : c.lost_samples ? THEME_WARN : THEME_NORMAL,
				"P%d %s%llu crc %llu lost %llu r%ld", p + 1, gone ? "GONE " : "",
				(unsigned long long)c.packets, (unsigned long long)c.checksum_errors,
				(unsigned long long)c.lost_samples, live_reconnects(l)) + 2;
	}
	if (x < W - 2)
		app_printf(g, x, y, W - 1 - x, THEME_NORMAL, "latency p95 %d ms", p95);
}
