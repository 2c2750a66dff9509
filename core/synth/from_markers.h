/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: IMU recordings from an optical marker capture.
 *
 * An optical capture (core/kalman/chain.h swl_markers, read by io/c3d)
 * gives marker trajectories; a body-worn node measures the rate and the
 * specific force of the segment it is strapped to. This model turns the
 * first into the second, so that the swing detector and the fusion can be
 * checked on real kinematics that nobody tuned them on:
 *
 *  1. every marker used is taken into the ENU world frame (the caller's
 *     rotation, the file's units), short gaps are filled with a cubic
 *     through the gap's ends and their velocities (at most max_gap_s,
 *     60 ms: the iron capture's club head is lost for 17 frames, 47 ms,
 *     in the follow-through; the same cubic over the same frames of the
 *     shaft and wrist markers, which were seen, misses them by 0.6-4.4 mm
 *     at most. A longer gap in a fast swing cannot be bridged by a
 *     curve: the marker is unusable and the model refuses it), and the
 *     trajectory is
 *     smoothed by a local cubic fit (Savitzky-Golay) of half width
 *     smooth_half_s: the swing's segment motion lies below about 10 Hz
 *     and passes it almost untouched (98 % at 10 Hz for the default 22 ms
 *     at 359 Hz, -3 dB near 23 Hz), while the markers' millimetre noise,
 *     which two differentiations raise by the square of the frequency,
 *     is cut above it;
 *  2. a natural cubic spline through the smoothed frames makes each
 *     marker a C2 function of time, so the motion can be read at any
 *     instant (the node's internal kHz rate);
 *  3. each segment's frame comes from three points (each the centroid of
 *     up to four markers): x from the origin to the axis point, z normal
 *     to the plane of the three (or, for a segment whose roll another
 *     segment carries, normal to x along that one's z), y = z x x; the
 *     node's sensor frame is that
 *     frame, its position the origin or the point on the x axis nearest
 *     an anchor (a node on the grip, below the lead hand);
 *  4. the timeline: a still address of lead_s held at the first frame's
 *     pose (a capture that starts in motion has none, and the detector and
 *     the fusion need one), the capture, then a settle of settle_s in
 *     which each segment's last rates die away smoothly (a capture that
 *     ends before the finish has settled) and a still hold_s;
 *  5. the body rate is the orientation's derivative (central difference
 *     of 1 ms of the spline motion), the specific force R^T (a - g) of the
 *     node's point (second difference of 2 ms), and the field R^T B of
 *     the synthesizer's local field;
 *  6. the sensor: the node's anti-alias low-pass run at the internal rate
 *     (core/synth/antialias.h, the synthesizer's), then bias, white noise
 *     over the output bandwidth, clipping at the 16-bit range and
 *     quantisation to its counts, with the synthesizer's default figures.
 *
 * Events (the truth, from the markers): takeaway when the club head has
 * left its address position by takeaway_m, top when the lead arm (the
 * line from the shoulder to the hand) reverses in its backswing plane (the
 * synthesizer's truth: its in-plane rate crosses zero), impact at the club head's
 * closest return to its address position after the top.
 *
 * Ownership: swl_fm_new copies what it needs from the markers; the caller
 * frees with swl_fm_free. No I/O, no printing; deterministic for a seed.
 */
#ifndef SWL_FROM_MARKERS_H
#define SWL_FROM_MARKERS_H

#include <stddef.h>
#include <stdint.h>

#include "core/base/quat.h"
#include "core/base/sample.h"
#include "core/kalman/chain.h"

#define SWL_FM_POINT_MAX 4
#define SWL_FM_MAX_SEGMENTS 8

/* A point: the centroid of n (1..4) markers, by index into swl_markers. */
typedef struct swl_fm_point {
	int n;
	int idx[SWL_FM_POINT_MAX];
} swl_fm_point;

/* One node: its placement (enum swl_placement) and its segment's frame. */
typedef struct swl_fm_segment {
	int placement;
	swl_fm_point origin, axis, plane;
	int has_anchor;         /* sensor at the x-axis point nearest anchor (first frame) */
	swl_fm_point anchor;
	/* 0, or segment number k (1-based): z is the part of segment k's z
	 * normal to x, and plane is not used. For a segment whose third
	 * point would come close to its axis: the forearm, whose only other
	 * marker is on the club, nearly in line with it at impact; the
	 * club's face normal, the wrist's hinge axis, stays across it. */
	int roll_from;
} swl_fm_segment;

typedef struct swl_fm_params {
	double world_from_file[9]; /* row-major rotation, file axes to ENU */
	double max_gap_s;       /* longest gap filled (0.06) */
	double smooth_half_s;   /* half width of the local cubic fit (0.022) */
	double lead_s;          /* still address prepended (1.0) */
	double settle_s;        /* the last rates die away over this (0.4) */
	double hold_s;          /* still after the settle (1.0) */
	double rate_hz;         /* output rate of every node */
	double oversample_hz;   /* internal rate of the anti-alias filter (2000) */
	int ideal;              /* 1: no bias, noise, clipping or counts (filter kept) */
	uint64_t seed;
	double acc_range_g, gyro_range_dps;
	double gyro_bias_dps, gyro_noise_dps_rthz, acc_bias_mps2, acc_noise_ug_rthz, mag_noise_ut;
	double takeaway_m;      /* head displacement that is the takeaway (0.01) */
} swl_fm_params;

/* The truth events of the capture, s on the recording's clock. */
typedef struct swl_fm_events {
	double takeaway, top, impact, finish;
	double impact_miss_m;   /* head's distance from its address position at impact */
	double club_top;        /* the club's own reversal (grip to head line) */
	double hand_highest;    /* the hand point's highest */
} swl_fm_events;

typedef struct swl_fm swl_fm;

/* Defaults (above) for an output rate. */
void swl_fm_params_default(swl_fm_params *p, double rate_hz);

/* Prepare the model. Errors: SWL_ERR_ARG (bad parameter, index or segment),
 * SWL_ERR_DATA (a marker the segments need is missing longer than
 * max_gap_s, or at the capture's ends; err names it and the frames),
 * SWL_ERR_MEM. */
int swl_fm_new(const swl_markers *m, const swl_fm_segment *segs, int n_segs, const swl_fm_params *p,
	       swl_fm **out, char *err, size_t errlen);
void swl_fm_free(swl_fm *fm);

/* Timeline: total duration, and where the capture lies on it. */
double swl_fm_duration(const swl_fm *fm);
double swl_fm_capture_start(const swl_fm *fm);
double swl_fm_capture_end(const swl_fm *fm);

/* The world position of a point at time t (held before the capture and
 * after it: for the events). */
swl_vec3 swl_fm_point_at(const swl_fm *fm, const swl_fm_point *pt, double t);

/* Node i's true motion at t: sensor-to-world orientation, position, body
 * rate (rad/s, sensor frame), specific force (m/s^2, sensor frame). Any
 * output may be NULL. */
void swl_fm_truth(const swl_fm *fm, int i, double t, swl_quat *q, swl_vec3 *pos, swl_vec3 *rate,
		  swl_vec3 *force);

/* The events from the club head, the lead arm's line (shoulder to hand)
 * and the club's (grip to head); every point's markers must be used by a
 * segment (SWL_ERR_ARG). Returns 0, or SWL_ERR_DATA when the head never
 * leaves its address or never comes back within 10 cm of it. */
int swl_fm_find_events(const swl_fm *fm, const swl_fm_point *head, const swl_fm_point *shoulder,
		       const swl_fm_point *hand, const swl_fm_point *grip, swl_fm_events *ev);

/* The session the samples belong to (nodes 1..n in segment order). */
const swl_session *swl_fm_session(const swl_fm *fm);
long swl_fm_sample_count(const swl_fm *fm);

/* The next sample in file order with its truth quaternion (sensor to
 * world at the nominal t). Returns 1, or 0 after the last. */
int swl_fm_next(swl_fm *fm, swl_sample *out, swl_quat *truth);

#endif
