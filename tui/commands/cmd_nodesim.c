/* SPDX-License-Identifier: MIT */
/* swinglab node-sim FILE: serve a recording as a sensor node (protocol v1)
 * on a new pseudo-terminal (io/nodesim.h). */
#include <config.h>

#include <signal.h>
#include <stddef.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "core/base/error.h"
#include "io/nodesim.h"
#include "io/witmotion.h"
#include "io/recording.h"
#include "tui/stopsig.h"
#include "tui/commands/commands.h"
#include "tui/commands/counters_out.h"
#include "tui/cmdtable.h"
#include "tui/opts.h"

static atomic_int nodesim_stop;

static void on_signal(int sig)
{
	(void)sig;
	atomic_store(&nodesim_stop, 1);
}

/* In the order of enum nodesim_device (io/nodesim.h). */
static const char *const nodesim_devices[] = {"swinglab", "witmotion", "ximu3", NULL};

#define FAULT(n, h) {CT_INT(n, "N", 0, 1000000000L, "0", "", h)}

static const cmdtable_opt nodesim_rows[] = {
	{CT_FLAG("--loop", "start over at the end of FILE (node clocks and seq go on)")},
	{CT_DOUBLE("--speed", "X", 0.01, 1000, "1", "",
		   "X times faster than real time (node clocks run in host time, so the stream looks like a "
		   "faster node)")},
	{CT_FILE("--link", "PATH", "make PATH a symlink to the terminal (a successor may take it over: "
				   "reconnect tests)")},
	{CT_INT("--clock-start", "US", 0, 4294967295L, NULL, "us",
		"node clocks start at US + 1000*id microseconds (default id * 1 s); near 4294967295 to test "
		"the 32-bit wrap")},
	{CT_FLAG("--no-wait", "stream at once, even before a reader opens the terminal")},
	{CT_STRING("--nodes", "LIST", NULL, "serve only these nodes of FILE (ids, comma-separated)")},
	{CT_DOUBLE("--start-at", "T", 0, 1e11, NULL, "s",
		   "begin streaming at the unix time T, so that several simulators start together")},
	{CT_DOUBLE("--clock-offset", "S", -1e6, 1e6, "0", "s",
		   "add S seconds to every node clock (clock skew; a device's too: WitMotion time packet, x-IMU3 "
		   "timestamps)")},
	{CT_DOUBLE("--clock-drift", "PPM", -1e4, 1e4, "0", "ppm",
		   "node clocks run 1 + PPM/1e6 times as fast as real time")},
	{CT_DOUBLE("--latency", "MS", 0, 10000, "0", "ms",
		   "each SAMPLE frame (a device's output period) leaves a random 0..MS ms late, in order (a "
		   "Bluetooth link's buffering; a constant delay is invisible to any host, so only the varying part "
		   "is simulated)")},
	{CT_INT("--seed", "N", 0, 2147483647L, "1", "", "seed of the fault injection")},
	{CT_SECTION("\na bought sensor instead (one node of FILE; the faults are protocol v1's):")},
	{CT_CHOICE("--device", "D", nodesim_devices, "swinglab",
		   "witmotion: the WitMotion serial protocol, acceleration, rate, angles and field; it obeys "
		   "unlock + rate/content commands sent to it; ximu3: x-IMU3 messages (I, M at a twentieth of "
		   "the rate, H where 24 g clips)")},
	{CT_INT("--node", "ID", 1, 255, NULL, "", "the node of FILE to serve (default: the first)")},
	{CT_INT("--rate", "HZ", 1, 2000, NULL, "Hz",
		"output rate (default 100 witmotion, 400 ximu3; the recording's latest sample of each instant "
		"is sent)")},
	{CT_FLAG("--binary", "ximu3: binary messages instead of ASCII")},
	{CT_SECTION("\nfault injection, each on every Nth SAMPLE frame (0: never):")},
	FAULT("--garbage", "1..64 random bytes (many fake syncs) before the frame"),
	FAULT("--flip", "one flipped bit after the len byte (bad CRC)"),
	FAULT("--drop", "frame not sent (a seq gap)"),
	FAULT("--ascii", "sent as a checksummed $IMU line instead"),
	FAULT("--ascii-nosum", "sent as a $IMU line without *XX"),
	FAULT("--ascii-badsum", "sent as a $IMU line with a wrong *XX"),
	FAULT("--truncate", "frame cut short"),
	FAULT("--oversize", "len byte set to 255"),
	FAULT("--long-line", "a 10 kB ASCII line before the frame"),
};

static int nodesim_exec(const cmdtable_args *a);

/* --nodes 1,3: the ids to serve. */
static int parse_nodes(const cmdtable_args *a, const char *v, nodesim_opts *o)
{
	char buf[512];
	snprintf(buf, sizeof buf, "%s", v);
	char *save = NULL;
	for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		long id;
		if (opts_long("node-sim", "--nodes", tok, 1, 255, &id) < 0)
			return -1;
		o->only[id] = 1;
		o->nodes_set = 1;
	}
	if (!o->nodes_set)
		return cmdtable_usage_error(a, "--nodes '%s': no node id", v), -1;
	return 0;
}

const cmdtable_command cmd_nodesim_table = {
	.name = "node-sim",
	.synopsis = "FILE [--loop] [--speed X] [OPTIONS]",
	.about = "Serve the recording FILE as a sensor node speaking protocol v1 (binary\n"
		 "frames: INFO at the start and about once a second, STATUS every 5 s,\n"
		 "one SAMPLE per data line) on a new pseudo-terminal. The terminal's path\n"
		 "is the first line on stdout; streaming starts when a reader opens it and\n"
		 "runs in real time until the end of FILE, SIGINT or SIGTERM. A summary of\n"
		 "what was sent (and every injected fault) goes to stderr at the end.\n",
	.opts = nodesim_rows,
	.n_opts = CT_COUNT(nodesim_rows),
	.min_args = 1,
	.max_args = 1,
	.exec = nodesim_exec,
};


int cmd_nodesim(int argc, char **argv)
{
	return cmdtable_run(&cmd_nodesim_table, argc, argv);
}

/* The summary on stderr: what was sent, every fault injected. */
static void print_stats(const nodesim_stats *st)
{
	const counters_out_row rows[] = {
		{"frames", st->frames}, {"samples", st->samples}, {"info", st->info_frames},
		{"bytes", st->bytes}, {"fault_bytes", st->fault_bytes}, {"lost", st->lost},
		{"garbage", st->garbage}, {"garbage_bytes", st->garbage_bytes}, {"flipped", st->flipped},
		{"dropped", st->dropped}, {"ascii", st->ascii}, {"ascii_nosum", st->nosum},
		{"ascii_badsum", st->badsum}, {"truncated", st->truncated}, {"oversized", st->oversized},
		{"long_lines", st->long_lines}, {"write_dropped", st->write_dropped},
		{"loops", (uint64_t)st->loops},
	};
	fprintf(stderr, "node-sim:");
	counters_out_print(stderr, rows, COUNTERS_OUT_COUNT(rows));
	fprintf(stderr, "\n");
}

static int nodesim_exec(const cmdtable_args *a)
{
	const char *file = a->argv[0];
	nodesim_opts o;
	nodesim_opts_default(&o);
	struct { const char *name; long *v; } faults[] = {
		{"--garbage", &o.faults.garbage}, {"--flip", &o.faults.flip},
		{"--drop", &o.faults.drop}, {"--ascii", &o.faults.ascii},
		{"--ascii-nosum", &o.faults.nosum}, {"--ascii-badsum", &o.faults.badsum},
		{"--truncate", &o.faults.truncate}, {"--oversize", &o.faults.oversize},
		{"--long-line", &o.faults.longline},
	};
	for (size_t k = 0; k < sizeof faults / sizeof faults[0]; k++)
		if (cmdtable_given(a, faults[k].name))
			*faults[k].v = cmdtable_long(a, faults[k].name);
	o.loop = cmdtable_given(a, "--loop");
	o.no_wait = cmdtable_given(a, "--no-wait");
	o.speed = cmdtable_double(a, "--speed");
	if (cmdtable_given(a, "--link"))
		o.link = cmdtable_string(a, "--link");
	if (cmdtable_given(a, "--seed"))
		o.seed = (uint64_t)cmdtable_long(a, "--seed");
	if (cmdtable_given(a, "--clock-start")) {
		o.clock_set = 1;
		o.clock_start_us = (uint32_t)cmdtable_long(a, "--clock-start");
	}
	if (cmdtable_given(a, "--nodes") && parse_nodes(a, cmdtable_string(a, "--nodes"), &o) < 0)
		return 2;
	o.clock_offset_s = cmdtable_double(a, "--clock-offset");
	o.clock_drift_ppm = cmdtable_double(a, "--clock-drift");
	o.latency_ms = cmdtable_double(a, "--latency");
	if (cmdtable_given(a, "--start-at"))
		o.start_at_unix = cmdtable_double(a, "--start-at");
	static const int device_of[] = {NODESIM_SWINGLAB, NODESIM_WITMOTION, NODESIM_XIMU3};
	o.device = device_of[cmdtable_choice(a, "--device")];
	if (cmdtable_given(a, "--node"))
		o.device_node = (uint8_t)cmdtable_long(a, "--node");
	if (cmdtable_given(a, "--rate"))
		o.device_rate_hz = (int)cmdtable_long(a, "--rate");
	o.ximu3_binary = cmdtable_given(a, "--binary");
	const nodesim_faults none = {0};
	if (o.device != NODESIM_SWINGLAB && memcmp(&o.faults, &none, sizeof none) != 0)
		return cmdtable_usage_error(a, "the fault options are for protocol v1, not --device");
	if (o.device == NODESIM_WITMOTION && o.device_rate_hz) {
		uint8_t probe[WITMOTION_CMD_LEN];
		if (witmotion_cmd_rate(probe, o.device_rate_hz) < 0)
			return cmdtable_usage_error(a, "--rate %d: a WitMotion sends at 10, 20, 50, 100, 125 or 200 Hz",
						    o.device_rate_hz);
	}
	char err[RECORDING_MSG_LEN + 128];
	recording *rec = NULL;
	if (recording_load(file, &rec, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab node-sim: %s\n", err);
		return 1;
	}
	nodesim *ns = NULL;
	if (nodesim_new(rec, &o, &ns, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab node-sim: %s\n", err);
		recording_free(rec);
		return 1;
	}
	stopsig_catch(on_signal);
	printf("%s\n", nodesim_path(ns));
	fflush(stdout);
	int r = nodesim_run(ns, &nodesim_stop);
	const nodesim_stats *st = nodesim_get_stats(ns);
	print_stats(st);
	if (o.device != NODESIM_SWINGLAB) {
		fprintf(stderr, "node-sim: device rate_hz=%d commands=%llu commands_ignored=%llu host_bytes=%llu",
			st->rate_hz, (unsigned long long)st->commands, (unsigned long long)st->commands_ignored,
			(unsigned long long)st->host_bytes_total);
		/* What the host wrote, in hex (the first 64 bytes): a test
		 * checks a configuration byte for byte. */
		fprintf(stderr, " host_hex=");
		for (size_t i = 0; i < st->n_host_bytes; i++)
			fprintf(stderr, "%02x", st->host_bytes[i]);
		fprintf(stderr, "%s\n", st->n_host_bytes ? "" : "-");
	}
	if (r < 0)
		fprintf(stderr, "swinglab node-sim: %s: write failed: %s\n", nodesim_path(ns), swl_strerror(r));
	nodesim_free(ns);
	recording_free(rec);
	return r < 0 ? 1 : 0;
}
