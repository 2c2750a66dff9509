/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: a simulated sensor node. It serves a recording as node
 * protocol v1 binary frames (io/protocol.h) on a new pseudo-terminal, in
 * real time or faster, so that the demo, the tests and hardware all reach
 * the same transport and parser.
 *
 * Each node of the recording gets its own 32-bit microsecond clock (by
 * default starting at id * 1 s; wraps), its own seq, an INFO frame at the
 * start, about once a second (host time) and at the end, a STATUS frame
 * every 5 s, and one SAMPLE frame per data line, quantised with the
 * node's ranges. Streaming starts when a reader opens the terminal. A
 * reader that falls behind is waited for (up to 2 s at a time, then the
 * bytes are dropped); while no reader has the terminal open, bytes are
 * dropped and counted, as a UART's would be.
 *
 * Faults for tests, each "every Nth SAMPLE frame" (0: off), deterministic
 * from the seed; the stats count exactly what was injected.
 *
 * Clock and link for multi-port tests: a node clock offset (s) and drift
 * (ppm: the node's clock runs 1 + ppm * 1e-6 times as fast as the host's),
 * and a link latency: each SAMPLE frame leaves a random 0..latency_ms
 * after its node time says (uniform, from its own seed; frames keep their
 * order), as a Bluetooth link's buffering delays them. A constant delay
 * is invisible to any host, so only its varying part is simulated. With
 * start_at the stream begins at that wall-clock instant, so that several
 * simulators start together: its times count from that instant even when
 * the process wakes a little after it (up to 1 s), so the ports of one
 * test carry one source instant at one host instant however the machine
 * schedules them; `nodes` serves only some nodes of the file.
 *
 * Ownership: a nodesim is owned by the caller (nodesim_free); it keeps a
 * pointer to the recording, which must outlive it. nodesim_run() blocks
 * (sleeps between frames) until the end, an error, or *stop becomes
 * non-zero (it checks at least every 50 ms; safe to set from a signal
 * handler or another thread).
 */
#ifndef SWL_IO_NODESIM_H
#define SWL_IO_NODESIM_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "io/recording.h"

typedef struct nodesim_faults {
	long garbage;   /* random bytes (1..64, many 0xA5 and '$') before the frame */
	long flip;      /* one bit flipped after the len byte: bad CRC */
	long drop;      /* not sent at all: a seq gap */
	long ascii;     /* sent as a checksummed $IMU line instead (no seq used) */
	long nosum;     /* sent as a $IMU line without *XX */
	long badsum;    /* sent as a $IMU line with a wrong *XX (dropped by hosts) */
	long truncate;  /* cut after 3..len+4 bytes */
	long oversize;  /* len byte set to 255 */
	long longline;  /* a 10 kB ASCII line before the frame */
} nodesim_faults;

/* What the simulator speaks (nodesim_opts.device). */
enum nodesim_device {
	NODESIM_SWINGLAB = 0, /* protocol v1, every node of the recording */
	NODESIM_WITMOTION,    /* one node as a WitMotion (io/witmotion.h) */
	NODESIM_XIMU3,        /* one node as an x-IMU3 (io/ximu3.h) */
};

typedef struct nodesim_opts {
	double speed;          /* > 0; 1 = real time */
	int loop;              /* start over at the end */
	nodesim_faults faults;
	uint64_t seed;         /* for the faults */
	int clock_set;         /* use clock_start_us instead of id * 1 s */
	uint32_t clock_start_us;
	const char *link;      /* make this path a symlink to the terminal (NULL: none) */
	int no_wait;           /* stream even before a reader opens the terminal */
	double clock_offset_s; /* added to every node clock */
	double clock_drift_ppm;
	double latency_ms;     /* each frame late by a random 0..latency_ms */
	double start_at_unix;  /* > 0: start streaming at this wall-clock time */
	int nodes_set;         /* serve only the nodes with only[id] set */
	uint8_t only[256];
	/* A bought sensor (shared/spec/devices.md): one node of the
	 * recording (device_node, 0: the first) as that device, at the
	 * device's own output rate (device_rate_hz, 0: 100 Hz WitMotion,
	 * 400 Hz x-IMU3), the recording's sample of each instant held.
	 * WitMotion: content device_content (0: acceleration, rate, angles,
	 * field; no time packet), and it obeys the configuration commands
	 * the host writes (unlock, then rate / content; locked: ignored).
	 * x-IMU3: inertial messages, the magnetometer at a twentieth of the
	 * rate, high-g messages (200 g) where the main accelerometer (24 g)
	 * clips; ASCII, or binary with ximu3_binary. The faults above are
	 * protocol v1's only; the clock offset and drift apply to the
	 * device's clock (WitMotion time packet, x-IMU3 timestamps), the
	 * latency to each output period. What the host writes is kept in
	 * the stats (host_bytes). */
	int device;            /* enum nodesim_device */
	uint8_t device_node;
	int device_rate_hz;
	unsigned device_content;
	int ximu3_binary;
} nodesim_opts;

/* Fill *o with the defaults: speed 1, no loop, no faults, seed 1. */
void nodesim_opts_default(nodesim_opts *o);

typedef struct nodesim_stats {
	uint64_t frames;        /* binary frames written (valid ones); devices: packets / messages */
	uint64_t samples;       /* samples delivered intact (frames + good lines) */
	uint64_t info_frames;
	uint64_t bytes;         /* bytes written */
	uint64_t fault_bytes;   /* bytes a host must count as garbage */
	uint64_t garbage, garbage_bytes, flipped, dropped, ascii, nosum, badsum,
		 truncated, oversized, long_lines;
	uint64_t lost;          /* SAMPLE seq numbers a host never sees intact */
	uint64_t write_dropped; /* bytes no reader took */
	long loops;
	/* devices */
	uint64_t commands;      /* configuration commands obeyed (WitMotion) */
	uint64_t commands_ignored; /* sent while locked, or unknown */
	int rate_hz;            /* the output rate at the end */
	uint8_t host_bytes[64]; /* the first bytes the host wrote to the terminal */
	size_t n_host_bytes;
	uint64_t host_bytes_total; /* all it wrote */
} nodesim_stats;

typedef struct nodesim nodesim;

/* Open a pseudo-terminal (raw mode) for rec and make the link if asked.
 * Returns 0 and *out, or a negative SWL_ERR_* with err set. */
int nodesim_new(const recording *rec, const nodesim_opts *o, nodesim **out, char *err, size_t errlen);

/* Serve rec on fd instead (a stream socket; nodesim takes it over and
 * closes it at nodesim_free). No terminal, no link, no wait for a reader:
 * the file: transport (io/transport_file.c) reads the other end. */
int nodesim_new_fd(const recording *rec, const nodesim_opts *o, int fd, nodesim **out, char *err,
		   size_t errlen);

/* The slave side's path, "/dev/pts/N" ("" for nodesim_new_fd; valid until
 * nodesim_free). */
const char *nodesim_path(const nodesim *ns);

/* Stream; see the top. Returns 0 at the end of the recording (or on
 * stop), negative on a write error other than "no reader". */
int nodesim_run(nodesim *ns, atomic_int *stop);

/* Stream from a thread of the nodesim's own (a nodesim_new_fd one): as
 * nodesim_run, then the socket is shut for writing so that its reader
 * sees end of file. nodesim_free stops and joins the thread. Returns 0,
 * SWL_ERR_ARG (not a socket's, or started already) or SWL_ERR_IO (no
 * thread). Does not block. */
int nodesim_start(nodesim *ns);

const nodesim_stats *nodesim_get_stats(const nodesim *ns);

/* Stop and join nodesim_start's thread, close the terminal (readers see
 * end of file / EIO), remove the link. */
void nodesim_free(nodesim *ns);

#endif
