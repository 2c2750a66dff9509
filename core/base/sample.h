/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: the sample, the one currency between input and analysis.
 *
 * Live input (io/protocol) and replay (io/recording) both produce
 * swl_sample values; every analysis consumes them. Units are SI throughout:
 * time in s, acceleration (specific force) in m/s^2, angular rate in rad/s,
 * magnetic field in uT, all in the node's sensor frame.
 *
 * Ownership: plain values, no pointers; copy freely.
 */
#ifndef SWL_SAMPLE_H
#define SWL_SAMPLE_H

#include <stdint.h>
#include <stddef.h>

#define SWL_GRAVITY 9.80665 /* standard gravity, m/s^2 */
#define SWL_MAX_NODES 32    /* nodes one session handles at once */

/* swl_sample.flags */
#define SWL_FLAG_ACC_MISSING  (1u << 0) /* some accelerometer axis is nan/empty */
#define SWL_FLAG_GYRO_MISSING (1u << 1) /* some gyroscope axis is nan/empty */
#define SWL_FLAG_MAG_MISSING  (1u << 2) /* no magnetometer value */
#define SWL_FLAG_ACC_SAT(axis)  (1u << (3 + (axis))) /* axis 0..2 at full scale */
#define SWL_FLAG_GYRO_SAT(axis) (1u << (6 + (axis))) /* axis 0..2 at full scale */
#define SWL_FLAG_ACC_SAT_ANY  (7u << 3)
#define SWL_FLAG_GYRO_SAT_ANY (7u << 6)
#define SWL_FLAG_SAT_ANY (SWL_FLAG_ACC_SAT_ANY | SWL_FLAG_GYRO_SAT_ANY)

typedef struct swl_sample {
	double t;         /* s, on the recording's (or host's) time axis */
	double acc[3];    /* specific force, m/s^2 (+g up at rest) */
	double gyro[3];   /* angular rate, rad/s, right-handed */
	double mag[3];    /* magnetic field, uT (valid unless MAG_MISSING) */
	uint32_t flags;   /* SWL_FLAG_* */
	uint8_t node;     /* node id 1..255 */
} swl_sample;

/* Where a node is strapped on: the placement names of the recording format.
 * lead_* and trail_* are relative to the golfer's handedness. */
enum swl_placement {
	SWL_PLACE_UNKNOWN = 0,
	SWL_PLACE_PELVIS,
	SWL_PLACE_THORAX,
	SWL_PLACE_HEAD,
	SWL_PLACE_LEAD_UPPER_ARM,
	SWL_PLACE_LEAD_FOREARM,
	SWL_PLACE_LEAD_WRIST,
	SWL_PLACE_LEAD_THUMB,
	SWL_PLACE_LEAD_HAND,
	SWL_PLACE_TRAIL_UPPER_ARM,
	SWL_PLACE_TRAIL_FOREARM,
	SWL_PLACE_TRAIL_WRIST,
	SWL_PLACE_TRAIL_HAND,
	SWL_PLACE_LEAD_THIGH,
	SWL_PLACE_LEAD_SHANK,
	SWL_PLACE_LEAD_FOOT,
	SWL_PLACE_TRAIL_THIGH,
	SWL_PLACE_TRAIL_SHANK,
	SWL_PLACE_TRAIL_FOOT,
	SWL_PLACE_CLUB,
	SWL_PLACE_COUNT
};

/* The recording-format name of a placement ("lead_wrist"); "unknown" for
 * SWL_PLACE_UNKNOWN or out-of-range values. Static string. */
const char *swl_placement_name(int placement);

/* Parse a placement name; returns SWL_PLACE_UNKNOWN (0) if not one. */
int swl_placement_from_name(const char *name);

enum swl_handedness { SWL_RIGHT_HANDED = 0, SWL_LEFT_HANDED = 1 };

/* What is known about one node: from the recording header or INFO frames. */
typedef struct swl_node_info {
	uint8_t id;             /* 1..255 */
	int placement;          /* enum swl_placement */
	double acc_range_g;     /* full scale, g (default 16) */
	double gyro_range_dps;  /* full scale, deg/s (default 2000) */
	int has_mag;            /* 1 if a magnetometer is present */
	/* Offsets from a calibration motion (core/sensor/calib.h, swinglab
	 * calibrate), to subtract from the readings; 0 unless has_*. */
	int has_mag_offset;
	double mag_offset[3];   /* uT, from mx my mz (hard iron) */
	double mag_field_ut;    /* uT, the field's strength where the magnetometer
				 * was calibrated (the fitted sphere's radius);
				 * 0: unknown. A filter can tell a disturbed field
				 * from the first sample with it. */
	int has_acc_offset;
	double acc_offset[3];   /* m/s^2, from ax ay az */
	double rate_hz;         /* this node's own rate where the nodes of a
				 * session differ; 0: the session's */
	/* What the node is (recording node keys `device`, `model`): the
	 * device family ("swinglab", "witmotion", "ximu3") and the model as
	 * the device names itself; "" where unknown. One word each. */
	char device[16];
	char model[32];
} swl_node_info;

/* Defaults a host assumes until it knows better (node protocol, INFO). */
#define SWL_DEFAULT_ACC_RANGE_G 16.0
#define SWL_DEFAULT_GYRO_RANGE_DPS 2000.0

/* Fill *info with the protocol defaults for node id. */
void swl_node_info_default(swl_node_info *info, uint8_t id);

/* Copy into *info the calibration cal has (magnetometer and accelerometer
 * offsets, each if present); cal may be NULL (nothing changes). */
void swl_node_info_take_calibration(swl_node_info *info, const swl_node_info *cal);

/* A session: the nodes and context that come with a stream of samples. */
typedef struct swl_session {
	double rate_hz;            /* nominal rate of every node; 0 if unknown */
	int handedness;            /* enum swl_handedness */
	char club[32];             /* club name, "" if unknown */
	double club_length_m;      /* 0 if unknown */
	int n_nodes;
	swl_node_info nodes[SWL_MAX_NODES];
} swl_session;

/* Initialise an empty right-handed session with no nodes. */
void swl_session_init(swl_session *s);

/* The node entry for id, or NULL if the session has none. */
const swl_node_info *swl_session_node(const swl_session *s, uint8_t id);

/* Index (0..n_nodes-1) of node id, or -1. */
int swl_session_node_index(const swl_session *s, uint8_t id);

/* Add or replace the entry for info->id. Returns its index, or SWL_ERR_ARG
 * when the session is full or the id is 0. */
int swl_session_set_node(swl_session *s, const swl_node_info *info);

/* The rate of node id: its own where it has one (nodes of different makes
 * in one session), else the session's; 0 if neither is known. */
double swl_session_node_rate(const swl_session *s, uint8_t id);

/* Index of the first node with this placement, or -1. */
int swl_session_find_placement(const swl_session *s, int placement);

#endif
