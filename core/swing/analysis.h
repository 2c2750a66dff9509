/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: the analysis of a whole recording.
 *
 * Samples (interleaved nodes, time order) go in; out come, per node, its
 * samples with fused orientations, and for the session its swings (events
 * and metrics, see core/swing/phase.h and core/swing/metrics.h), what was rejected, the
 * gait of each instrumented leg (core/swing/gait.h) and statistics across swings.
 * The same detector as live runs here, so replay and live agree.
 *
 * Nodes are fused in parallel threads (one filter per node).
 *
 * It is the one place that wires fusion, joints, phases and metrics:
 * replay and analyze run it on a whole file, fuse and a parallel reader
 * feed it in blocks (swl_analysis_begin/_add/_end), the live view one
 * sample at a time with event callbacks (swl_analysis_feed,
 * swl_analysis_events) and reads what it draws from the accessors.
 *
 * Ownership: swl_analysis_run() allocates the result; the caller frees it
 * with swl_analysis_free(). The input is only read. Blocks for the time of
 * the computation (about 0.2 us per sample per core); no I/O.
 */
#ifndef SWL_ANALYSIS_H
#define SWL_ANALYSIS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "core/sensor/fusion.h"
#include "core/sensor/joints.h"
#include "core/swing/gait.h"
#include "core/swing/metrics.h"
#include "core/swing/metric_table.h"
#include "core/swing/phase.h"
#include "core/base/sample.h"

/* What an incremental feed (swl_analysis_begin) tells as it decides it,
 * for a view that follows the samples live; every callback may be NULL
 * and runs inside the call that decided it (_add, _feed, _flush, _end),
 * on its thread; none may call back into the analysis.
 * phase: every detector event in order (core/swing/phase.h: address,
 *   takeaway, top, impact, finish, then the swing or its rejection);
 * calibrated: the joints (swl_analysis_joints) were zeroed at the address
 *   at session time t, right after that address' phase event;
 * swing: a swing got its metrics, the same as a->swings[a->n_swings - 1]
 *   and as swl_analysis_run's for it (at most SWL_ANALYSIS_AFTER_S of
 *   samples past its finish later, at a flush; --smooth: at _end).
 * A detector restarted on a better driver (swl_analysis_add_session)
 * tells that driver's events from its first sample again. */
typedef struct swl_analysis_events {
	void *user;
	void (*phase)(void *user, const swl_phase_event *ev);
	void (*calibrated)(void *user, double t);
	void (*swing)(void *user, const swl_swing_metrics *m);
} swl_analysis_events;

typedef struct swl_analysis_opts {
	int level;              /* enum swl_level for the checks (mid) */
	int use_mag;            /* 1: 9D fusion where a magnetometer is (1) */
	int smooth;             /* 1: forward-backward fusion (offline, 0) */
	double club_length_m;   /* 0: from the session, else 1.0 */
	int threads;            /* 0: as many as cores (at most one per node) */
	const swl_phase_params *phase; /* NULL: defaults */
	int fuse_only;          /* 1: orientations only (the command fuse): no
				   detector, metrics or gait; with
				   swl_analysis_begin (causal only) a track then
				   holds just the block last added (see _add) */
	const swl_analysis_events *events; /* NULL: none; else the feed's
				   callbacks (swl_analysis_run calls none) and
				   the live state the accessors below read; must
				   outlive the analysis */
} swl_analysis_opts;

void swl_analysis_opts_default(swl_analysis_opts *o);

/* One node's samples, split out of the interleaved input: samples
 * [off, off + n) of the node's whole track. swl_analysis_run() keeps every
 * sample (off 0); fed causally with swl_analysis_flush() between the adds,
 * a track keeps only a sliding window (see there). */
typedef struct swl_node_track {
	swl_node_info info;
	size_t off;             /* the node's samples dropped before t[0] */
	size_t n;               /* samples held, t[0..n-1] */
	double *t;
	swl_quat *q;            /* fused, sensor to world */
	swl_vec3 *gyro, *acc, *mag; /* mag: NULL when fed causally (swl_analysis_begin) */
	uint32_t *flags;
	swl_fusion_stats fusion;
} swl_node_track;

typedef struct swl_leg_gait {
	int lead;               /* 1: the lead leg, 0: the trail leg */
	swl_gait_leg summary;
	int n_strides;
	swl_stride *strides;
} swl_leg_gait;

typedef struct swl_analysis {
	swl_session session;
	int n_nodes;
	swl_node_track nodes[SWL_MAX_NODES];
	int driver;                     /* node index driving the detector, -1 none */
	int n_swings;
	swl_swing_metrics *swings;
	int n_rejected;                 /* candidates that were not swings */
	int rejected_by[8];             /* per enum swl_reject_reason */
	int n_legs;
	swl_leg_gait legs[2];
	swl_stat summary[SWL_METRIC_COUNT]; /* per row of core/swing/metric_table.h,
					       across the valid swings */
	long samples, missing_samples, saturated_samples;
	struct swl_analysis_feed *feed; /* private: state of the incremental use */
} swl_analysis;

/* The rate every node is fused and detected at: the session's rate_hz,
 * else the one estimate of core/base/series.h over the time stamps of the
 * session's first node (the first sample's node when the session declares
 * none). 0 when neither gives one. swl_analysis_run and the command fuse
 * use it, so they agree on a recording without rate_hz. Never blocks. */
double swl_analysis_rate(const swl_session *s, const swl_sample *samples, size_t n);

/* Analyse samples[0..n-1] of session s. Returns 0 and *out, SWL_ERR_ARG
 * (no samples, or a rate the session lacks and the data cannot give), or
 * SWL_ERR_MEM. A recording without an arm node yields no swings (gait may
 * still be found). */
int swl_analysis_run(const swl_session *s, const swl_sample *samples, size_t n,
		     const swl_analysis_opts *opts, swl_analysis **out);

void swl_analysis_free(swl_analysis *a);

/* The same analysis fed in pieces (a reader that parses a file in parallel
 * blocks, io/recording.h's recording_scan): _begin with the session
 * (rate_hz > 0 needed: SWL_ERR_ARG otherwise) and the expected samples per
 * node (a capacity hint, 0 if unknown); _add_session when the session
 * gained nodes (never concurrently with _add); _add one node's next samples
 * in time order: the causal filter fuses them at once and the driver's
 * are fed to the swing detector (--smooth: both at the end; fuse_only:
 * the track then holds these n samples alone, t[0..n-1] and q[0..n-1]
 * their orientations, readable until the next _add for the node); calls for
 * different node indices may run in parallel threads, calls for one node
 * must not overlap; _end with the final session and the count of all
 * samples read (nodes outside the session included) completes the swings,
 * the gait and the statistics. The driver node is chosen from the session
 * given to _begin (nodes added later have no placement). The result
 * equals swl_analysis_run's on the same samples.
 * Returns 0 or SWL_ERR_MEM / SWL_ERR_ARG; after a failure only _free. */
int swl_analysis_begin(const swl_session *s, const swl_analysis_opts *opts, size_t expect,
		       swl_analysis **out);
int swl_analysis_add_session(swl_analysis *a, const swl_session *s);
int swl_analysis_add(swl_analysis *a, int node_index, const swl_sample *s, size_t n);
int swl_analysis_end(swl_analysis *a, const swl_session *s, long samples);

/* Between _add calls (none running), in a causal feed (no --smooth): the
 * swings the detector has decided and whose samples are all in (up to
 * SWL_ANALYSIS_AFTER_S past the finish) get their metrics now, and every
 * track drops the samples that neither a pending swing nor one still to
 * come can need (older than SWL_ANALYSIS_BEFORE_S before the address of
 * the oldest pending swing or of the detector's candidate, see
 * swl_phase_horizon). While the detector has no candidate and the node
 * has been still for long (at address, or the sensors put down), the
 * samples older than max_backswing_s + 5 s go as well, their sum kept for
 * the rest bias of a swing from that address. Memory then stays bounded
 * by the longest swing and a block, not the length of the file; a
 * swing followed within 2 s by the next address waits for that swing,
 * and a node that stops sending holds every later swing back until _end
 * (memory grows again from there, the result is still exact). The tracks
 * a gait analysis needs (a leg with a shank node) are kept whole. The
 * result of _end is the same as without the calls; afterwards a track
 * holds its last samples only (off > 0). Returns 0, SWL_ERR_MEM, or 0
 * doing nothing for a --smooth feed. Blocks for the metrics of the swings
 * it completes and a copy of each window. */
int swl_analysis_flush(swl_analysis *a);

#define SWL_ANALYSIS_BEFORE_S 2.0
#define SWL_ANALYSIS_AFTER_S 4.0

/* The live use: a feed with events (opts->events, causal: no --smooth,
 * no fuse_only). swl_analysis_feed takes one sample of node k (its index
 * in the session given to _begin or _add_session) and returns at once:
 * fused, fed to the detector when k drives it (the phase callback runs
 * then), and every SWL_ANALYSIS_FLUSH_S of session time a flush (the
 * swing callback of the swings it completes). Without events it is
 * swl_analysis_add of one sample. Returns 0, SWL_ERR_ARG or SWL_ERR_MEM. */
#define SWL_ANALYSIS_FLUSH_S 0.25
int swl_analysis_feed(swl_analysis *a, int k, const swl_sample *s);

/* The facing of the golfer at address for the joints' calibration: ENU
 * yaw 90 deg (north), the convention of the bundled recordings
 * (core/sensor/joints.h states the assumption). */
#define SWL_ANALYSIS_FACING_RAD (M_PI / 2)

/* Node k's newest fused orientation (sensor to world) and the state of
 * its magnetometer's field (swl_fusion_field): 1, or 0 (nothing written)
 * while its filter has fused nothing. Only for a feed (_begin). */
int swl_analysis_node_state(const swl_analysis *a, int k, swl_quat *q, int *field);

/* The detector's state now (enum swl_phase_state; IDLE without one);
 * a->driver is its node. */
int swl_analysis_phase_state(const swl_analysis *a);

/* A joint two nodes of the session allow, at the newest orientations. */
typedef struct swl_analysis_joint {
	int kind;           /* enum swl_joint_kind */
	int prox, dist;     /* node indices */
	int calibrated;     /* 1: zeroed at an address (calibrated callback) */
	double angle[3];    /* rad, in swl_joint_angle_name's order */
} swl_analysis_joint;

/* The joints (wrist, hip, knee; the lead side first, set up again when the
 * session's placements change) into out[0..max-1]: their count. Only a
 * feed with events has joints. Moves a calibrated joint's zero by the
 * headings the filters learnt since (swl_joint_shift_address). */
int swl_analysis_joints(swl_analysis *a, swl_analysis_joint *out, int max);

/* The nodes of the wrist hinge among the session's placements (the one
 * rule, swl_metrics_hinge_nodes): 1 and both indices, else 0 and -1. */
int swl_analysis_hinge_nodes(const swl_analysis *a, int *arm, int *hand);

/* The golfer took a club of length_m (> 0) during a feed: the swings
 * completed from now on are measured with it (unless the options fix
 * club_length_m); a swing decided but still waiting for its last samples
 * takes it too. */
void swl_analysis_set_club(swl_analysis *a, double length_m);

/* Build a metrics track (core/swing/metrics.h) over one node's samples. */
void swl_analysis_track(const swl_analysis *a, int node_index, swl_track *tr);

/* ---- joint rows: the joint angles of a whole recording (fuse --joints) ----
 *
 * Every row of a recording (interleaved nodes, in input order) with its
 * node's orientation, and the joint angles between the nodes of each
 * joint the session has. Causal: each node's own filter runs forward,
 * keeping the heading marks of the calibration window so that the joints'
 * address headings follow what the filter learns later (a heading
 * corrected by the magnetometer after the address). --smooth instead
 * fuses through swl_analysis_run and passes shift NULL. */

#define SWL_ANALYSIS_MAX_JOINTS 8

typedef struct swl_joint_column {
	swl_joint j;
	int prox, dist;              /* node indices in the session */
	char name[48];               /* "lead_knee" */
} swl_joint_column;

typedef struct swl_joint_rows {
	const swl_sample *samples;   /* the recording's rows */
	size_t n;
	unsigned char slot[256];     /* session index of each node id (SWL_MAX_NODES: none) */
	swl_quat *q;                 /* q[row], the caller's array of n */
	unsigned char *valid;        /* 1 where q[row] is set (n, the caller's) */
	float *shift;                /* NULL, or per row the heading error (rad) of the
				      * node's orientation at the end of the calibration
				      * window, as the offset learnt since says
				      * (swl_fusion_mark_heading; 0 inside it) */
} swl_joint_rows;

/* Every joint whose two nodes session ses has, at most
 * SWL_ANALYSIS_MAX_JOINTS, into jc. Returns how many. */
int swl_analysis_joint_find(const swl_session *ses, swl_joint_column *jc);

/* Fuse every row of w causally (q, valid and shift, which must be set),
 * nodes in parallel on up to threads threads (<= 0: one per core), at
 * rate Hz, the magnetometer where use_mag and the node has one, the marks
 * kept over the first calib_s seconds. stats[ses->n_nodes] receives each
 * node's filter statistics. Returns 0, or an error with *bad_node the
 * session index of the node whose filter could not start. Blocks. */
int swl_analysis_joint_fuse(const swl_session *ses, swl_joint_rows *w, double rate, int use_mag, double calib_s,
			    int threads, swl_fusion_stats *stats, int *bad_node);

/* The angles (deg) of n_joint joints at every row, ang[(row * n_joint +
 * k) * 3 + i], nan until both nodes have an orientation: each joint is
 * calibrated on the mean orientations of the first calib_s seconds,
 * facing facing_deg, then read with the latest orientation of each node
 * (nodes interleave instant by instant). Never blocks. */
void swl_analysis_joint_angles(const swl_joint_rows *w, double calib_s, double facing_deg, swl_joint_column *jc,
			       int n_joint, float *ang);

#endif
