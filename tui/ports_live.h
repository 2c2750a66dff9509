/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: what the live view (tui/screen_live.c) shows of a session
 * of several ports (tui/ports_session.h) beyond its nodes: the counters of
 * every port summed, for --stats, and a counter group per port on the
 * status line. Reads the session only; never blocks.
 */
#ifndef SWL_TUI_PORTS_LIVE_H
#define SWL_TUI_PORTS_LIVE_H

#include "io/protocol.h"
#include "tui/app.h"
#include "tui/ports_session.h"

/* The counters of every port summed (packets as frames_ok) into *sum
 * (returned). */
const protocol_counters *ports_live_counters(const ports_session *ps, protocol_counters *sum);

/* Row y of g: per port "P1 1234 crc 0 lost 0 r0" (packets, checksum
 * errors, lost samples, reconnects; GONE while it is), then the frame
 * latency's p95 (ms). */
void ports_live_status(const ports_session *ps, plot_grid *g, int y, int p95);

#endif
