/* SPDX-License-Identifier: MIT */
/* swinglab ports [--probe] [-p PORT]...: the serial ports libserialport
 * finds, and with --probe what each one speaks (shared/spec/devices.md,
 * "Telling the devices apart"), recognised from its bytes. */
#include <config.h>

#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/live.h"
#include "io/transport.h"
#include "tui/commands/commands.h"
#include "tui/cmdtable.h"

/* devices.md: a port that says nothing known in 3 s is named as such. */
#define PORTS_PROBE_S 3.0
#define PORTS_MAX 64

static int ports_exec(const cmdtable_args *a);

static const cmdtable_opt ports_rows[] = {
	{CT_FLAG("--probe", "listen to each port for up to 3 s (sending nothing) and add what it speaks: "
			    "swinglab, witmotion, ximu3, silent (no byte), unknown (bytes of none of them), or why it "
			    "could not be opened")},
	{CT_STRING("--port", "PORT", NULL,
		   "a port to list and probe besides those libserialport finds (tty:PATH for pseudo-terminals, "
		   "which it does not list); repeatable"),
	 .short_name = 'p', .repeat = 1},
};

const cmdtable_command cmd_ports_table = {
	.name = "ports",
	.synopsis = "[--probe] [-p PORT]...",
	.about = "One line per serial port that libserialport finds: name, description\n"
		 "and USB VID:PID where known (tab-separated). Says so plainly when there\n"
		 "is none. Pseudo-terminals are not listed: open them as tty:PATH, or\n"
		 "name them with -p. With --probe a last column says what each port\n"
		 "speaks, from up to 3 s of its bytes; nothing is sent to any port.\n",
	.opts = ports_rows,
	.n_opts = CT_COUNT(ports_rows),
	.exec = ports_exec,
};

int cmd_ports(int argc, char **argv)
{
	return cmdtable_run(&cmd_ports_table, argc, argv);
}

/* One port being probed. */
typedef struct probe {
	live *l;            /* NULL: could not be opened (why) */
	char why[TRANSPORT_MSG_LEN];
} probe;

static int probe_done(const probe *p)
{
	return !p->l || live_device(p->l) || live_state(p->l) != LIVE_CONNECTED;
}

/* What probe p found, for the last column. */
static const char *probe_verdict(const probe *p, char *buf, size_t len)
{
	if (!p->l)
		return p->why;
	if (live_device(p->l))
		return live_device(p->l)->name;
	if (live_state(p->l) != LIVE_CONNECTED)
		return live_message(p->l);
	device_counters c;
	live_device_counters(p->l, &c);
	if (c.bytes == 0)
		return "silent";
	snprintf(buf, len, "unknown (%llu bytes)", (unsigned long long)c.bytes);
	return buf;
}

/* Open every port without configuring it and read them all in one poll
 * loop until each is recognised, gone, or PORTS_PROBE_S has passed. */
static void probe_all(const char *const *names, int n, probe *pr)
{
	for (int i = 0; i < n; i++) {
		pr[i].why[0] = '\0';
		if (live_open_device(names[i], 0, NULL, 0, 0, &pr[i].l, pr[i].why, sizeof pr[i].why) < 0)
			pr[i].l = NULL;
	}
	double end = live_now() + PORTS_PROBE_S;
	for (double now = live_now(); now < end; now = live_now()) {
		struct pollfd fds[PORTS_MAX];
		int nf = 0, open = 0;
		for (int i = 0; i < n; i++) {
			if (probe_done(&pr[i]))
				continue;
			open++;
			fds[nf++] = (struct pollfd){.fd = live_fd(pr[i].l), .events = POLLIN};
		}
		if (!open)
			break;
		poll(fds, (nfds_t)nf, 50);
		for (int i = 0; i < n; i++) {
			if (probe_done(&pr[i]))
				continue;
			live_service(pr[i].l, live_now());
			swl_sample s;
			while (live_next(pr[i].l, live_now(), 1, &s, NULL)) /* a probe keeps no sample */
				;
		}
	}
}

static int ports_exec(const cmdtable_args *a)
{
	char err[TRANSPORT_MSG_LEN];
	transport_port_info *v = NULL;
	int n = transport_list_ports(&v, err, sizeof err);
	if (n < 0) {
		fprintf(stderr, "swinglab ports: %s\n", err);
		return 1;
	}
	int extra = cmdtable_given(a, "--port");
	if (n + extra > PORTS_MAX) {
		fprintf(stderr, "swinglab ports: %d ports: at most %d are listed\n", n + extra, PORTS_MAX);
		n = n > PORTS_MAX ? PORTS_MAX : n;
		extra = PORTS_MAX - n;
	}
	if (n + extra == 0)
		printf("no serial ports found\n");
	const char *names[PORTS_MAX];
	for (int i = 0; i < n; i++)
		names[i] = v[i].name;
	for (int i = 0; i < extra; i++)
		names[n + i] = cmdtable_nth(a, "--port", i);
	static probe pr[PORTS_MAX];
	int probing = cmdtable_given(a, "--probe");
	if (probing)
		probe_all(names, n + extra, pr);
	for (int i = 0; i < n + extra; i++) {
		if (i < n) {
			printf("%s\t%s", v[i].name, v[i].description[0] ? v[i].description : "-");
			if (v[i].usb_vid >= 0)
				printf("\t%04x:%04x", v[i].usb_vid & 0xFFFF, v[i].usb_pid & 0xFFFF);
			else if (probing)
				printf("\t-");
		} else {
			printf("%s\t-%s", names[i], probing ? "\t-" : "");
		}
		if (probing) {
			char buf[64];
			printf("\t%s", probe_verdict(&pr[i], buf, sizeof buf));
			live_free(pr[i].l);
		}
		printf("\n");
	}
	free(v);
	return 0;
}
