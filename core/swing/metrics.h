/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: per-swing skill metrics and the textbook checks.
 *
 * Input: the events of one swing (core/swing/phase.h) and, per node, a track of
 * its samples with fused orientations over a window that covers the swing
 * (address to finish). Output: tempo, turns, X-factor, kinematic sequence,
 * wrist hinge, translations, an estimated club-head speed, and every check
 * against the chosen level's band. Definitions follow shared/spec/cli.md
 * (turns: magnitude of the twist about world Z of q(top) * conj(q(takeaway)),
 * which does not depend on how a node is strapped on).
 *
 * A value the nodes cannot give is NAN (printed as null). Left-handed
 * golfers need nothing special: placements are lead/trail, and turns are
 * magnitudes.
 *
 * Ownership: tracks are borrowed (the caller's arrays, read only during the
 * call); results are plain values. No allocation; nothing blocks.
 */
#ifndef SWL_METRICS_H
#define SWL_METRICS_H

#include <stddef.h>
#include <stdint.h>

#include "core/swing/phase.h"
#include "core/base/quat.h"
#include "core/base/sample.h"

/* One node's samples, time-ordered, with fused orientations. */
typedef struct swl_track {
	int placement;          /* enum swl_placement */
	size_t n;
	const double *t;        /* s */
	const swl_quat *q;      /* sensor to world (ENU) */
	const swl_vec3 *gyro;   /* rad/s, sensor frame */
	const swl_vec3 *acc;    /* m/s^2, sensor frame (specific force) */
	const uint32_t *flags;  /* SWL_FLAG_*; may be NULL */
	double gyro_range;      /* rad/s full scale (saturation), 0 unknown */
} swl_track;

enum swl_level { SWL_LEVEL_TOUR = 0, SWL_LEVEL_MID, SWL_LEVEL_NOVICE, SWL_LEVEL_COUNT };

/* "tour", "mid", "novice"; and back (-1 if unknown). */
const char *swl_level_name(int level);
int swl_level_from_name(const char *name);

#define SWL_MAX_CHECKS 16

typedef struct swl_check {
	const char *id;         /* "shoulder_turn_90" (static) */
	const char *source;     /* "Hogan 1985" (static) */
	const char *unit;       /* "deg", "ratio", "s", "cm" (static) */
	double value;
	double target;
	double tolerance;       /* pass when |value - target| <= tolerance */
	int pass;
	/* The same check with every level's band (tour, mid-level, novice):
	 * tolerance and pass above are those of the chosen level. */
	double tolerance_level[SWL_LEVEL_COUNT];
	int pass_level[SWL_LEVEL_COUNT];
} swl_check;

typedef struct swl_peak {
	int placement;
	double speed_dps;       /* largest angular speed in the downswing */
	double t;               /* its time */
	int saturated;          /* the node clipped there: a lower bound */
} swl_peak;

typedef struct swl_translation {
	int placement;          /* the node measured, SWL_PLACE_UNKNOWN if none */
	double sway_cm;         /* largest horizontal excursion from address, address..impact */
	double lift_cm;         /* largest vertical excursion from address */
	double at_impact_cm;    /* horizontal distance from address at impact */
	double error_cm;        /* expected error of these estimates (1 sigma) */
	double band_cm;         /* realistic band of the measured quantity (sway_cm
				   for thigh and shoulder, at_impact_cm for the
				   wrist) at the chosen level; NAN if none */
	int flagged;            /* 1: beyond band_cm + 2 error_cm, 0: not, -1 unknown */
} swl_translation;

typedef struct swl_swing_metrics {
	swl_swing ev;                 /* the events (copied) */
	double backswing_s, downswing_s, tempo_ratio;
	double shoulder_turn_deg, hip_turn_deg, thigh_turn_deg;
	double turn_ratio, x_factor_deg, x_factor_stretch_deg;
	int n_peaks;                  /* nodes with a peak, in sequence order */
	swl_peak peaks[SWL_MAX_NODES];
	double gain[SWL_MAX_NODES];   /* peak[i+1] / peak[i], i < n_peaks - 1 */
	double lag_s[SWL_MAX_NODES];  /* t[i+1] - t[i] */
	int sequence_ok;              /* proximal-to-distal order, -1 unknown */
	double hinge_address_deg, hinge_top_deg, hinge_impact_deg;
	double release_t;             /* the hinge starts to open in the downswing */
	double release_hinge_deg;
	swl_translation thigh, wrist, shoulder;
	double club_speed_mps;        /* estimate from the hand's (else the arm's)
					 rate and the club length */
	int club_speed_from_hand;     /* 1: from a hand/thumb/club node's rate,
					 0: from an arm node's alone (cruder) */
	int n_checks;
	swl_check checks[SWL_MAX_CHECKS];
} swl_swing_metrics;

typedef struct swl_metrics_opts {
	int level;                    /* enum swl_level */
	double club_length_m;         /* 0: 1.0 m */
	double arm_length_m;          /* 0: 0.62 m, shoulder to grip */
} swl_metrics_opts;

void swl_metrics_opts_default(swl_metrics_opts *o);

/* The target of the check with this id ("tempo_3_to_1" -> 3.0), the same
 * at every level, or NAN for an id no check has. */
double swl_check_target(const char *id);

/* Compute the metrics of one swing from n_tracks node tracks (one per
 * node; any may be missing). Returns 0, or SWL_ERR_ARG when the swing's
 * takeaway, top or impact is missing. */
int swl_metrics_compute(const swl_swing *sw, const swl_track *tracks, int n_tracks,
			const swl_metrics_opts *opts, swl_swing_metrics *out);

/* The band of the check check_id ("tempo_3_to_1") at level: 1 with its
 * target, tolerance and source (static text), 0 for an unknown id or
 * level. */
int swl_metrics_band(const char *check_id, int level, double *target, double *tolerance, const char **source);

/* A check in a golfer's words, for every renderer (the cards, analyze's
 * text and JSON): all static text. */
typedef struct swl_check_words {
	const char *label;      /* the quantity: "hip turn" */
	const char *did;        /* what the body did: "hips turned" */
	const char *under;      /* verdict below the band: "not turning enough" */
	const char *over;       /* verdict above it: "over-rotating" */
	const char *tag;        /* the band's source, short: "Hogan" */
} swl_check_words;

/* The words of the check check_id, or NULL for an id no check has. */
const swl_check_words *swl_check_words_get(const char *check_id);

/* The plain-language verdict of value against target +- tolerance: NULL
 * inside the band (and for a NAN value or an unknown id), else the
 * words' under or over text. */
const char *swl_check_verdict(const char *check_id, double value, double target, double tolerance);
/* The same with the words w (NULL: NULL). */
const char *swl_check_words_verdict(const swl_check_words *w, double value, double target, double tolerance);

/* The wrist hinge's rule, for the metrics and the live view's hinge
 * panel alike. Its nodes among n placements (enum swl_placement, one per
 * node; SWL_PLACE_UNKNOWN for a node to pass over): *arm the lead wrist,
 * else the lead forearm; *hand the lead thumb, else the lead hand, else
 * the club; the first node of a placement wins; -1 where none is. (The
 * hand node alone still gives the club speed.) Returns 1 when both are
 * found (a hinge can be measured), else 0. */
int swl_metrics_hinge_nodes(const int *placement, int n, int *arm, int *hand);

/* The time the hinge is measured from (zero hinge): the address, or half
 * a second before the takeaway when that is later (a long address drifts);
 * the takeaway when the address is unknown (NAN). */
double swl_metrics_hinge_t0(double address, double takeaway);

/* The orientation of a track at time t (slerp between samples; the first
 * or last sample outside the track). Returns 0 or SWL_ERR_ARG (empty). */
int swl_track_quat_at(const swl_track *tr, double t, swl_quat *q);

/* The signed twist about world Z, rad, of q(t1) * conj(q(t0)). */
double swl_track_twist(const swl_track *tr, double t0, double t1);

/* ---- across a session ---------------------------------------------------- */

typedef struct swl_stat {
	int n;          /* finite values */
	double mean, sd, min, max;
	double trend;   /* least-squares slope per swing, NAN below 3 values */
} swl_stat;

/* Statistics of values[0..n-1] (NANs ignored). */
void swl_stat_compute(const double *values, int n, swl_stat *out);

#endif
