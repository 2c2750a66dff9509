/* SPDX-License-Identifier: MIT */
/* swinglab tui: what a port speaks (ports_probe.h). */
#include <config.h>

#include <poll.h>
#include <stdio.h>
#include <string.h>

#include "core/base/error.h"
#include "io/live.h"
#include "tui/ports_probe.h"

static void fd_ready(app *a, void *user, short revents)
{
	(void)revents;
	ports_probe_service(a, user, live_now());
	app_dirty(a);
}

void ports_probe_stop(app *a, ports_probe *p)
{
	if (p->fd >= 0)
		app_fd_remove(a, p->fd);
	p->fd = -1;
	if (p->t)
		transport_close(p->t);
	p->t = NULL;
	if (p->state == PORTS_PROBE_LISTENING)
		p->state = PORTS_PROBE_DONE;
}

void ports_probe_start(app *a, ports_probe *p, const char *port)
{
	memset(p, 0, sizeof *p);
	p->fd = -1;
	snprintf(p->port, sizeof p->port, "%s", port);
	p->t0 = live_now();
	p->state = PORTS_PROBE_LISTENING;
	/* At the default baud: a port that needs another is named with
	 * baud= in -p, as in record. */
	if (transport_open(port, 0, &p->t, p->err, sizeof p->err) != 0) {
		p->t = NULL;
		p->state = PORTS_PROBE_DONE;
		return;
	}
	if (app_fd_add(a, transport_fd(p->t), POLLIN, fd_ready, p) == 0)
		p->fd = transport_fd(p->t);
}

int ports_probe_service(app *a, ports_probe *p, double now)
{
	if (p->state != PORTS_PROBE_LISTENING)
		return 0;
	ssize_t got = 0;
	while (p->n < sizeof p->buf &&
	       (got = transport_read(p->t, p->buf + p->n, sizeof p->buf - p->n, p->err, sizeof p->err)) > 0)
		p->n += (size_t)got;
	int status = devdetect_guess(p->buf, p->n, &p->r);
	if (got == SWL_ERR_GONE || status != DEVDETECT_NEED_MORE || p->n == sizeof p->buf ||
	    now - p->t0 >= PORTS_PROBE_S) {
		ports_probe_stop(a, p);
		return 0;
	}
	p->err[0] = '\0';
	return 1;
}

void ports_probe_verdict(const ports_probe *p, char *buf, size_t len)
{
	if (p->state == PORTS_PROBE_IDLE) {
		snprintf(buf, len, "not probed");
	} else if (p->r.status == DEVDETECT_FOUND) {
		snprintf(buf, len, "speaks %s (%ld messages)", devdetect_kind_name(p->r.kind),
			 p->r.messages[p->r.kind]);
	} else if (p->state == PORTS_PROBE_LISTENING) {
		snprintf(buf, len, "listening ...");
	} else if (p->err[0] && p->n == 0) {
		snprintf(buf, len, "cannot listen: %.200s", p->err);
	} else if (p->n == 0) {
		snprintf(buf, len, "silent for %.0f s: name its device (-p PORT,device=D; a sensor whose "
			 "output is off speaks once configured)", PORTS_PROBE_S);
	} else {
		snprintf(buf, len, "speaks nothing known (%zu bytes): name its device with -p PORT,device=D", p->n);
	}
}
