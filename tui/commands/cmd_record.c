/* SPDX-License-Identifier: MIT */
/* swinglab record -p PORT [-p PORT]... -o FILE: headless recording of a
 * live session of one or more ports (io/liverec.h) until Ctrl-C, SIGTERM
 * or --seconds. */
#include <config.h>

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "core/base/error.h"
#include "io/liverec.h"
#include "io/recording.h"
#include "io/transport.h"
#include "tui/stopsig.h"
#include "tui/commands/commands.h"
#include "tui/commands/counters_out.h"
#include "tui/cmdtable.h"
#include "tui/opts.h"

static volatile sig_atomic_t record_stop;

static void on_signal(int sig)
{
	(void)sig;
	record_stop = 1;
}

static const char *const record_hands[] = {"right", "left", NULL};

static const cmdtable_opt record_opts[] = {
	{CT_STRING("--port", "PORT", NULL,
		   "a device (/dev/ttyUSB0, through libserialport, or termios if it is a terminal libserialport "
		   "cannot open), serial:NAME (libserialport), tty:PATH (termios: pseudo-terminals, pipes), or "
		   "file:REC.swrec (a recording played in real time as if live, from the start again at its end). "
		   "Repeat for several ports. =PLACEMENT places the port's node (a one-sensor port's, or a "
		   "protocol v1 port's first); device=, baud=, configure=no set this port alone"),
	 .short_name = 'p', .repeat = 1},
	{CT_FILE("--output", "FILE", "the recording to write (replaced if it exists)"), .short_name = 'o'},
	{CT_INT("--baud", "N", 50, 20000000L, CMDTABLE_STR(TRANSPORT_DEFAULT_BAUD), "baud",
		"line speed of ports that do not say (USB CDC ignores it)")},
	{CT_STRING("--device", "D", "auto", "what ports that do not say speak: auto (recognised from the bytes) or "
					  "a device name of the port syntax")},
	{CT_FLAG("--no-configure", "send nothing to the sensors of ports that do not say")},
	{CT_OPEN("--seconds", "S", 0, 1e9, NULL, "s", "stop after S seconds")},
	{CT_STRING("--club", "NAME[:L]", NULL, "the club, with its length L in metres, for the header")},
	{CT_CHOICE("--handedness", "H", record_hands, "right", "the golfer's")},
	{CT_STRING("--golfer", "NAME", NULL, "who swings (the history groups by it)")},
	{CT_STRING("--note", "TEXT", NULL, "a note of the golfer's, in the header")},
	{CT_FILE("--calibration", "CAL", "a recording of the calibration motion of the same nodes (see swinglab "
					 "calibrate): their fitted offsets go into FILE's node lines")},
};

static int record_exec(const cmdtable_args *a);

const cmdtable_command cmd_record_table = {
	.name = "record",
	.synopsis = "-p PORT[=PLACEMENT][,device=D][,baud=N][,configure=no] [-p ...]... -o FILE [OPTIONS]",
	.about = "Record every node of every PORT into the recording FILE (.swrec) until\n"
		 "Ctrl-C, SIGTERM or S seconds. A port speaks protocol v1 (binary frames\n"
		 "and ASCII lines), the WitMotion serial protocol or x-IMU3, recognised\n"
		 "from its first bytes unless named with device=; nothing is sent to a\n"
		 "port before it is recognised, then a WitMotion is configured (unlock,\n"
		 "200 Hz, time + acceleration + rate + field; never saved to its flash)\n"
		 "unless configure=no. All ports are read at once, on one time axis (each\n"
		 "node's own clock mapped onto the host's). The header is written once the\n"
		 "nodes are known (up to 1.5 s); nodes that appear later are declared when\n"
		 "they do. A port that goes away is reported on stderr and reopened when it\n"
		 "comes back while the others go on; the recording goes on in the same file.\n"
		 "A port silent for 3 s is named on stderr, not fatal. At the end one line\n"
		 "of counters per port goes to stderr; a recording that received no sample\n"
		 "at all exits 1.\n",
	.opts = record_opts,
	.n_opts = CT_COUNT(record_opts),
	.exec = record_exec,
};

int cmd_record(int argc, char **argv)
{
	return cmdtable_run(&cmd_record_table, argc, argv);
}

/* Protocol v1's own counters (io/protocol.h), the keys tests read. */
static void v1_counters(const protocol_counters *c)
{
	const counters_out_row rows[] = {
		{"frames_ok", c->frames_ok}, {"crc_errors", c->crc_errors},
		{"garbage_bytes", c->garbage_bytes}, {"lost_samples", c->lost_samples},
		{"ascii_ok", c->ascii_ok}, {"ascii_unchecked", c->ascii_unchecked},
		{"ascii_bad_checksum", c->ascii_bad_checksum}, {"ascii_bad", c->ascii_bad},
		{"ascii_long", c->ascii_long}, {"bad_len", c->bad_len},
		{"bad_frames", c->bad_frames}, {"unknown_types", c->unknown_types},
		{"info", c->info_frames}, {"status", c->status_frames},
	};
	counters_out_print(stderr, rows, COUNTERS_OUT_COUNT(rows));
}

/* The counters every device keeps (io/device.h). */
static void device_counters_out(const live *l)
{
	device_counters dc;
	live_device_counters(l, &dc);
	const counters_out_row rows[] = {
		{"bytes", dc.bytes}, {"packets", dc.packets}, {"checksum_errors", dc.checksum_errors},
		{"garbage_bytes", dc.garbage_bytes}, {"lost_samples", dc.lost_samples},
		{"dropped", dc.dropped}, {"skipped", dc.skipped},
	};
	counters_out_print(stderr, rows, COUNTERS_OUT_COUNT(rows));
}

static void port_summary(const liverec *lr, int pi)
{
	const livesession *ses = liverec_session(lr);
	const live *l = livesession_port(ses, pi);
	const protocol_counters *c = live_counters(l);
	const device_ops *dev = live_device(l);
	fprintf(stderr, "record: %s -> %s: device=%s", live_port(l), liverec_path(lr), dev ? dev->name : "unknown");
	if (pi == 0)
		fprintf(stderr, " samples=%ld", liverec_samples(lr));
	uint8_t ids[SWL_MAX_NODES];
	int n = livesession_nodes(ses, ids), mine = 0;
	livesession_node_state nd;
	for (int i = 0; i < n; i++)
		mine += livesession_node(ses, ids[i], &nd) && nd.port == pi;
	fprintf(stderr, " nodes=%d", mine);
	if (c)
		v1_counters(c);
	else
		device_counters_out(l);
	fprintf(stderr, " reconnects=%ld", live_reconnects(l));
	for (int i = 0; i < n; i++) {
		if (!livesession_node(ses, ids[i], &nd) || nd.port != pi)
			continue;
		fprintf(stderr, " node%u_lost=%ld node%u_placement=%s", ids[i], nd.lost, ids[i],
			swl_placement_name(nd.info.placement));
		/* devices.md: the rate a bought sensor is received at. */
		if (nd.dev->one_sensor)
			fprintf(stderr, " node%u_rate_hz=%.1f", ids[i], nd.rate_hz);
	}
	fprintf(stderr, "\n");
}

static void summary(const liverec *lr)
{
	for (int i = 0; i < livesession_n_ports(liverec_session(lr)); i++)
		port_summary(lr, i);
}

/* What `record` was asked, after the options. */
typedef struct record_args {
	portspec ports[PORTSPEC_MAX];
	int n_ports;
	const char *out, *cal_path;
	long baud;
	const device_ops *dev;
	int configure;
	double seconds;
	liverec_meta meta;
} record_args;

/* --club NAME[:LENGTH_M] */
static int parse_club(const char *cmd, const char *v, liverec_meta *m)
{
	const char *colon = strchr(v, ':');
	size_t n = colon ? (size_t)(colon - v) : strlen(v);
	if (n == 0 || n >= sizeof m->club || memchr(v, ' ', n))
		return opts_usage_error(cmd, "--club '%s': a name of 1 to %zu characters without blanks", v,
					sizeof m->club - 1);
	memcpy(m->club, v, n);
	m->club[n] = '\0';
	m->club_length_m = 0;
	if (colon && opts_double_open(cmd, "--club LENGTH_M", colon + 1, 0, 3, &m->club_length_m) < 0)
		return 2;
	return 0;
}

static int copy_text(const char *cmd, const char *opt, const char *v, char *dst, size_t len)
{
	if (strlen(v) >= len)
		return opts_usage_error(cmd, "%s: at most %zu characters", opt, len - 1);
	snprintf(dst, len, "%s", v);
	return 0;
}

/* One option with its value v; 0, or 2 after the message. */
static int take_option(const char *cmd, const char *a, const char *v, record_args *ra)
{
	char err[512];
	if (strcmp(a, "-p") == 0 || strcmp(a, "--port") == 0) {
		if (ra->n_ports == PORTSPEC_MAX)
			return opts_usage_error(cmd, "at most %d ports", PORTSPEC_MAX);
		if (portspec_parse(v, &ra->ports[ra->n_ports], err, sizeof err) < 0)
			return opts_usage_error(cmd, "-p %s", err);
		ra->n_ports++;
	} else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0)
		ra->out = v;
	else if (strcmp(a, "--calibration") == 0)
		ra->cal_path = v;
	else if (strcmp(a, "--baud") == 0)
		return opts_long(cmd, a, v, 50, 20000000L, &ra->baud) < 0 ? 2 : 0;
	else if (strcmp(a, "--seconds") == 0)
		return opts_double_open(cmd, a, v, 0, 1e9, &ra->seconds) < 0 ? 2 : 0;
	else if (strcmp(a, "--device") == 0) {
		if (portspec_device(v, &ra->dev, err, sizeof err) < 0)
			return opts_usage_error(cmd, "--device: %s", err);
	} else if (strcmp(a, "--club") == 0)
		return parse_club(cmd, v, &ra->meta);
	else if (strcmp(a, "--handedness") == 0) {
		static const char *const hands[] = {"right", "left", NULL};
		return opts_choice(cmd, a, v, hands, &ra->meta.handedness) < 0 ? 2 : 0;
	} else if (strcmp(a, "--golfer") == 0)
		return copy_text(cmd, a, v, ra->meta.golfer, sizeof ra->meta.golfer);
	else if (strcmp(a, "--note") == 0)
		return copy_text(cmd, a, v, ra->meta.note, sizeof ra->meta.note);
	else
		return opts_usage_error(cmd, "unknown argument '%s'", a);
	return 0;
}

/* What the option rows say, into *ra; 0, or 2 after a usage message. */
static int read_args(const cmdtable_args *a, record_args *ra)
{
	const char *cmd = "record";
	memset(ra, 0, sizeof *ra);
	ra->baud = cmdtable_long(a, "--baud");
	ra->configure = !cmdtable_given(a, "--no-configure");
	ra->meta.handedness = cmdtable_choice(a, "--handedness") == 1 ? SWL_LEFT_HANDED : SWL_RIGHT_HANDED;
	if (cmdtable_given(a, "--seconds"))
		ra->seconds = cmdtable_double(a, "--seconds");
	ra->out = cmdtable_string(a, "--output");
	ra->cal_path = cmdtable_string(a, "--calibration");
	for (int i = 0; i < cmdtable_given(a, "--port"); i++)
		if (take_option(cmd, "--port", cmdtable_nth(a, "--port", i), ra))
			return 2;
	static const char *const texts[] = {"--device", "--club", "--golfer", "--note"};
	for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++)
		if (cmdtable_given(a, texts[k]) && take_option(cmd, texts[k], cmdtable_string(a, texts[k]), ra))
			return 2;
	if (!ra->n_ports || !ra->out)
		return cmdtable_usage_error(a, "%s is missing", !ra->n_ports ? "-p PORT" : "-o FILE");
	portspec_defaults(ra->ports, ra->n_ports, ra->dev, ra->baud, ra->configure);
	char err[512];
	if (portspec_check(ra->ports, ra->n_ports, err, sizeof err) < 0)
		return cmdtable_usage_error(a, "%s", err);
	return 0;
}

/* Each port's news of the last turn: gone, back, silent. */
static void report_ports(const liverec *lr)
{
	const livesession *ses = liverec_session(lr);
	for (int i = 0; i < livesession_n_ports(ses); i++)
		if (livesession_port_events(ses, i) & (LIVE_EV_GONE | LIVE_EV_BACK | LIVESESSION_EV_SILENT)) {
			fprintf(stderr, "swinglab record: %s\n", livesession_port_message(ses, i));
			fflush(stderr);
		}
}

static int record_exec(const cmdtable_args *a)
{
	static record_args ra;
	int pr = read_args(a, &ra);
	if (pr)
		return pr;
	const char *out = ra.out, *cal_path = ra.cal_path;
	double seconds = ra.seconds;
	char err[512];
	/* The file is created with the header, once the nodes are known:
	 * say now, not in 1.5 s, when its folder cannot take it. */
	char dir[1024];
	snprintf(dir, sizeof dir, "%s", out);
	char *slash = strrchr(dir, '/');
	if (slash)
		*(slash == dir ? slash + 1 : slash) = '\0';
	else
		snprintf(dir, sizeof dir, ".");
	if (access(dir, W_OK) != 0) {
		fprintf(stderr, "swinglab record: %s: cannot write in %s: %s\n", out, dir, strerror(errno));
		return 1;
	}
	/* The calibration first: a bad one is said before anything records. */
	static swl_session cal;
	static recording_node_calib fits[SWL_MAX_NODES];
	if (cal_path) {
		int fitted = recording_fit_calibration(cal_path, &cal, fits, err, sizeof err);
		if (fitted <= 0) {
			fprintf(stderr, "swinglab record: %s\n", err);
			return 1;
		}
	}
	liverec *lr = NULL;
	if (liverec_open_session(ra.ports, ra.n_ports, out, &lr, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab record: %s\n", err);
		return 1;
	}
	/* The session's own identity, by which the history finds it again. */
	if (liverec_uuid(ra.meta.session) < 0) {
		fprintf(stderr, "swinglab record: /dev/urandom: cannot read a session id\n");
		liverec_free(lr);
		return 1;
	}
	liverec_set_meta(lr, &ra.meta);
	if (cal_path)
		liverec_set_calibration(lr, cal.nodes, cal.n_nodes);
	stopsig_catch(on_signal);
	signal(SIGPIPE, SIG_IGN);

	double start = live_now();
	int status = 0;
	while (!record_stop) {
		double now = live_now();
		if (seconds > 0 && now - start >= seconds)
			break;
		int timeout = liverec_timeout_ms(lr, now);
		if (seconds > 0) {
			int left = (int)((start + seconds - now) * 1000) + 1;
			if (left < timeout)
				timeout = left;
		}
		struct pollfd p[PORTSPEC_MAX];
		poll(p, (nfds_t)liverec_pollfds(lr, p, PORTSPEC_MAX), timeout);
		unsigned ev = 0;
		if (liverec_service(lr, live_now(), &ev, err, sizeof err) < 0) {
			fprintf(stderr, "swinglab record: %s\n", err);
			status = 1;
			break;
		}
		report_ports(lr);
	}
	/* After a write error (already said: full disk, file-size limit) the
	 * finish fails too; one message is enough. */
	if (liverec_finish(lr, err, sizeof err) < 0 && status == 0) {
		fprintf(stderr, "swinglab record: %s\n", err);
		status = 1;
	}
	/* Asked to record, it recorded nothing: a job that did not reach what
	 * was asked (cli.md), not a success with an empty file. */
	if (status == 0 && liverec_samples(lr) == 0) {
		fprintf(stderr, "swinglab record: %s: no sample received\n", ra.ports[0].port);
		status = 1;
	}
	summary(lr);
	liverec_free(lr);
	return status;
}
