/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: the live side of the incremental analysis (see
 * analysis.h): a feed of one sample at a time, the events it tells, and
 * the state a live view draws (each node's newest orientation and field,
 * the detector's phase, the joints zeroed at address).
 */
#include <config.h>

#include <string.h>

#include "core/base/error.h"
#include "core/swing/analysis.h"
#include "core/swing/analysis_priv.h"

/* A node's place on the body as the joints read it: a placement told
 * twice in a session counts once (the first node wins). */
static int joint_node(const swl_analysis *a, const int pl[2])
{
	for (int k = 0; k < a->n_nodes; k++) {
		int p = a->session.nodes[k].placement;
		if (p != SWL_PLACE_UNKNOWN && (p == pl[0] || p == pl[1]))
			return k;
	}
	return -1;
}

int swl_analysis_live_setup(swl_analysis *a)
{
	struct swl_analysis_live *lv = a->feed->live;
	int same = lv->n_placed == a->n_nodes;
	for (int k = 0; same && k < a->n_nodes; k++)
		same = lv->placement[k] == a->session.nodes[k].placement;
	if (same)
		return 0; /* set up for these placements: keep their zero */
	lv->n_placed = a->n_nodes;
	for (int k = 0; k < a->n_nodes; k++)
		lv->placement[k] = a->session.nodes[k].placement;
	/* The wrist (lead), hip and knee: the lead side first, else the
	 * trail side. */
	static const int kinds[] = {SWL_JOINT_WRIST, SWL_JOINT_HIP, SWL_JOINT_KNEE};
	lv->n_joints = 0;
	for (size_t ki = 0; ki < sizeof kinds / sizeof kinds[0]; ki++)
		for (int lead = 1; lead >= 0; lead--) {
			int prox[2], dist[2];
			if (swl_joint_placements(kinds[ki], lead, prox, dist) != 0)
				continue;
			struct live_joint *lj = &lv->joint[lv->n_joints];
			lj->prox = joint_node(a, prox);
			lj->dist = joint_node(a, dist);
			if (lj->prox >= 0 && lj->dist >= 0 &&
			    swl_joint_init(&lj->j, kinds[ki], lead, a->session.handedness) == 0) {
				lj->kind = kinds[ki];
				lv->n_joints++;
				break;
			}
		}
	return 0;
}

/* The newest orientation of node k, 0 when its filter has none yet. */
static int newest_quat(const swl_analysis *a, int k, swl_quat *q)
{
	const swl_node_track *nt = &a->nodes[k];
	if (!a->feed->f[k] || nt->n == 0)
		return 0;
	*q = nt->q[nt->n - 1];
	return 1;
}

void swl_analysis_live_event(swl_analysis *a, const swl_phase_event *ev)
{
	struct swl_analysis_feed *fd = a->feed;
	const swl_analysis_events *cb = fd->opts.events;
	if (cb->phase)
		cb->phase(cb->user, ev);
	if (ev->type != SWL_EVENT_ADDRESS)
		return;
	/* Zero at address: the strap-on of every joint is calibrated at
	 * the orientations its nodes have now (the driver's address is
	 * decided as its samples come, the others' are as recent). */
	int done = 0;
	for (int i = 0; i < fd->live->n_joints; i++) {
		struct live_joint *lj = &fd->live->joint[i];
		swl_quat qp, qd;
		if (!newest_quat(a, lj->prox, &qp) || !newest_quat(a, lj->dist, &qd))
			continue;
		swl_joint_calibrate(&lj->j, qp, qd, SWL_ANALYSIS_FACING_RAD);
		swl_fusion_mark_get(fd->f[lj->prox], &lj->mark_prox);
		swl_fusion_mark_get(fd->f[lj->dist], &lj->mark_dist);
		done = 1;
	}
	if (done && cb->calibrated)
		cb->calibrated(cb->user, ev->t);
}

int swl_analysis_feed(swl_analysis *a, int k, const swl_sample *s)
{
	int rc = swl_analysis_add(a, k, s, 1);
	if (rc < 0 || !a->feed->live)
		return rc;
	/* A flush moves each track's window: every sample would be a copy
	 * of the window each time. */
	struct swl_analysis_live *lv = a->feed->live;
	if (s->t >= lv->next_flush) {
		lv->next_flush = s->t + SWL_ANALYSIS_FLUSH_S;
		rc = swl_analysis_flush(a);
	}
	return rc;
}

int swl_analysis_node_state(const swl_analysis *a, int k, swl_quat *q, int *field)
{
	if (!a->feed || k < 0 || k >= a->n_nodes || !newest_quat(a, k, q))
		return 0;
	*field = swl_fusion_get_field(a->feed->f[k]);
	return 1;
}

int swl_analysis_phase_state(const swl_analysis *a)
{
	return a->feed && a->feed->ph ? swl_phase_get_state(a->feed->ph) : SWL_PHASE_IDLE;
}

int swl_analysis_joints(swl_analysis *a, swl_analysis_joint *out, int max)
{
	struct swl_analysis_live *lv = a->feed ? a->feed->live : NULL;
	int n = 0;
	for (int i = 0; lv && i < lv->n_joints && n < max; i++) {
		struct live_joint *lj = &lv->joint[i];
		swl_quat qp, qd;
		if (!newest_quat(a, lj->prox, &qp) || !newest_quat(a, lj->dist, &qd))
			continue;
		/* The headings learnt since the calibration move its zero. */
		if (lj->j.calibrated)
			swl_joint_shift_address(&lj->j, swl_fusion_mark_heading(a->feed->f[lj->prox], &lj->mark_prox),
						swl_fusion_mark_heading(a->feed->f[lj->dist], &lj->mark_dist));
		swl_analysis_joint *o = &out[n++];
		o->kind = lj->kind;
		o->prox = lj->prox;
		o->dist = lj->dist;
		o->calibrated = lj->j.calibrated;
		swl_joint_angles(&lj->j, qp, qd, o->angle);
	}
	return n;
}

int swl_analysis_hinge_nodes(const swl_analysis *a, int *arm, int *hand)
{
	int placement[SWL_MAX_NODES];
	for (int k = 0; k < a->n_nodes; k++)
		placement[k] = a->session.nodes[k].placement;
	if (swl_metrics_hinge_nodes(placement, a->n_nodes, arm, hand))
		return 1;
	*arm = *hand = -1;
	return 0;
}

void swl_analysis_set_club(swl_analysis *a, double length_m)
{
	if (length_m > 0)
		a->session.club_length_m = length_m;
}
