/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: what a port speaks, for the start screen
 * (shared/spec/devices.md, "Telling the devices apart"): the port is
 * opened, nothing is sent to it, and its first bytes go through
 * io/devdetect.h until a device is recognised, DEVDETECT_ENOUGH_BYTES
 * say nothing known, or PORTS_PROBE_S pass (silent, or too few bytes
 * to tell). The verdict names the device, or says that the port speaks
 * nothing known with the hint to name its device (a WitMotion whose
 * output was switched off speaks only once configured).
 *
 * Ownership: the probe is the caller's memory (embedded in its state);
 * ports_probe_stop closes the port and removes its descriptor.
 */
#ifndef SWL_TUI_PORTS_PROBE_H
#define SWL_TUI_PORTS_PROBE_H

#include <stddef.h>
#include <stdint.h>

#include "io/devdetect.h"
#include "io/transport.h"
#include "tui/app.h"

#define PORTS_PROBE_S 3.0 /* the spec's "after 3 s": silent or unknown */

enum ports_probe_state {
	PORTS_PROBE_IDLE = 0, /* never started */
	PORTS_PROBE_LISTENING,
	PORTS_PROBE_DONE,
};

typedef struct ports_probe {
	int state;              /* enum ports_probe_state */
	char port[256];
	transport *t;           /* open while listening */
	int fd;                 /* registered with the app, or -1 */
	double t0;              /* when it opened (live_now) */
	uint8_t buf[DEVDETECT_ENOUGH_BYTES];
	size_t n;
	devdetect_result r;
	char err[TRANSPORT_MSG_LEN]; /* why it could not be opened or read */
} ports_probe;

/* Open port and listen (the probe's previous state is dropped). */
void ports_probe_start(app *a, ports_probe *p, const char *port);

/* Read what arrived, decide when there is enough (or time is up) at
 * host time now (live_now). Returns 1 while still listening. */
int ports_probe_service(app *a, ports_probe *p, double now);

/* Close the port (the verdict so far stays). */
void ports_probe_stop(app *a, ports_probe *p);

/* One line: "speaks witmotion", "speaks nothing known ...", "silent for
 * 3 s ...", "listening ...", or why it could not listen. */
void ports_probe_verdict(const ports_probe *p, char *buf, size_t len);

#endif
