/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: the state of an incremental analysis (swl_analysis_begin),
 * private to core/swing/analysis.c and analysis_live.c (not installed):
 * the feed's filters, detector and pending swings, and the live state
 * (joints zeroed at address) behind the accessors of analysis.h.
 */
#ifndef SWL_ANALYSIS_PRIV_H
#define SWL_ANALYSIS_PRIV_H

#include "core/sensor/joints.h"
#include "core/swing/analysis.h"

/* Swings in order of detection. */
struct swing_list {
	swl_swing *v;
	int n, cap;
};

/* A joint the nodes allow, with what each node's filter knew of its
 * magnetometer offset at the joint's calibration (the offset learnt
 * since then corrects the address headings: swl_joint_shift_address). */
struct live_joint {
	int kind, prox, dist;
	swl_joint j;
	swl_fusion_mark mark_prox, mark_dist;
};

/* The live state, kept when the options carry events. */
struct swl_analysis_live {
	int placement[SWL_MAX_NODES]; /* the placements the joints were set up for */
	int n_placed;                 /* nodes then */
	struct live_joint joint[SWL_JOINT_KIND_COUNT];
	int n_joints;
	double next_flush;            /* session time of the next flush (s) */
};

/* The incremental use (swl_analysis_begin): options, rate, a filter and
 * counts per node, and the capacity of each track. */
struct swl_analysis_feed {
	swl_analysis_opts opts;
	double rate;
	size_t expect;
	size_t cap[SWL_MAX_NODES];
	swl_fusion *f[SWL_MAX_NODES];
	long missing[SWL_MAX_NODES], saturated[SWL_MAX_NODES];
	/* A causal feed detects as the driver's samples come (window 1). */
	int window;
	swl_phase *ph;          /* the driver's detector, NULL without a driver */
	struct swing_list *pend; /* decided swings without metrics yet */
	int cap_swings;         /* of a->swings */
	int whole[SWL_MAX_NODES]; /* 1: the gait needs the whole track */
	int limit_free;         /* 1: a settling limit past finish + 2 s changes nothing */
	double fold_s;          /* a stillness older than this is folded (s) */
	struct rest_fold {      /* per node: the rest-bias sum of the samples
				   dropped during a long stillness */
		int on;
		double from, upto;  /* samples with from <= t < upto are in sum */
		swl_vec3 sum;
		long c;
	} fold[SWL_MAX_NODES];
	struct swl_analysis_live *live; /* NULL: the options carry no events */
};

/* Live hooks (analysis_live.c), called only when feed->live is set:
 * the joints for the session's placements (again when they change), and
 * their zero at the address event ev; the events go to the callbacks. */
int swl_analysis_live_setup(swl_analysis *a);
void swl_analysis_live_event(swl_analysis *a, const swl_phase_event *ev);

#endif
