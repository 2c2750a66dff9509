/* SPDX-License-Identifier: MIT */
/* swinglab tui: the live view's swing analysis (see live_swing.h). */
#include <config.h>

#include <curses.h>
#include <stdio.h>
#include <string.h>

#include "tui/card.h"
#include "tui/live_history.h"
#include "tui/live_swing.h"

/* The golfer's handedness and club: the demo recording's header, else
 * the settings (a port says neither). */
int live_swing_handedness(const app *a, const struct live_view *s)
{
	return s->demo_rec ? s->demo_rec->session.handedness : a->set.handedness;
}

void live_swing_club(const app *a, const struct live_view *s, char *name, size_t len, double *length)
{
	if (s->demo_rec && s->demo_rec->session.club_length_m > 0) {
		snprintf(name, len, "%s", s->demo_rec->session.club);
		*length = s->demo_rec->session.club_length_m;
	} else {
		snprintf(name, len, "%s", a->set.club);
		*length = a->set.club_length_m;
	}
}

int live_swing_placement(const struct live_view *s, uint8_t id)
{
	const protocol_node *pn = live_node(s->src, id);
	return pn ? pn->info.placement : SWL_PLACE_UNKNOWN;
}

/* The joints the nodes allow: wrist (lead), hip and knee (lead side
 * first, else trail). Again whenever a node appears. */
void live_swing_joints_setup(app *a, struct live_view *s)
{
	for (int i = 0; i < s->n_nodes; i++) {
		const protocol_node *pn = live_node(s->src, s->node[i].id);
		if (!pn || !pn->info_seen)
			return; /* placements not all known yet */
	}
	s->joints_nodes = s->n_nodes;
	/* The hinge's nodes: core/swing/metrics.h's rule. */
	int placement[LIVE_NODES];
	for (int i = 0; i < s->n_nodes; i++)
		placement[i] = live_swing_placement(s, s->node[i].id);
	if (!swl_metrics_hinge_nodes(placement, s->n_nodes, &s->hinge_arm, &s->hinge_hand))
		s->hinge_arm = s->hinge_hand = -1;
	s->hinge_ok = 0;
	static const int kinds[] = {SWL_JOINT_WRIST, SWL_JOINT_HIP, SWL_JOINT_KNEE};
	s->n_joints = 0;
	for (size_t ki = 0; ki < sizeof kinds / sizeof kinds[0]; ki++) {
		for (int lead = 1; lead >= 0; lead--) {
			int prox[2], dist[2], pi = -1, di = -1;
			if (swl_joint_placements(kinds[ki], lead, prox, dist) != 0)
				continue;
			for (int i = 0; i < s->n_nodes; i++) {
				int pl = live_swing_placement(s, s->node[i].id);
				if (pi < 0 && pl && (pl == prox[0] || pl == prox[1]))
					pi = i;
				if (di < 0 && pl && (pl == dist[0] || pl == dist[1]))
					di = i;
			}
			struct live_joint *lj = &s->joint[s->n_joints];
			int hand = live_swing_handedness(a, s);
			if (pi >= 0 && di >= 0 && swl_joint_init(&lj->j, kinds[ki], lead, hand) == 0) {
				lj->kind = kinds[ki];
				lj->prox = pi;
				lj->dist = di;
				s->n_joints++;
				break;
			}
		}
	}
}

/* The detector follows the node core/swing/phase.h prefers, once the nodes
 * have told their placements. */
void live_swing_driver_pick(struct live_view *s)
{
	/* Let every node of the port show up first (INFO comes at start and
	 * about once a second). */
	if (s->driver >= 0 || s->t_last < 0.5)
		return;
	swl_session ses;
	swl_session_init(&ses);
	for (int i = 0; i < s->n_nodes; i++) {
		const protocol_node *pn = live_node(s->src, s->node[i].id);
		if (!pn || !pn->info_seen || !s->node[i].fu)
			return; /* wait until every node is known */
		swl_session_set_node(&ses, &pn->info);
	}
	int k = swl_phase_driver_node(&ses);
	if (k < 0)
		return;
	for (int i = 0; i < s->n_nodes; i++)
		if (s->node[i].id == ses.nodes[k].id) {
			s->ph = swl_phase_new(s->node[i].rate, NULL);
			if (s->ph)
				s->driver = i;
		}
}

static void swing_card(app *a, struct live_view *s, const swl_swing *sw)
{
	swl_track tr[LIVE_NODES];
	int n = 0;
	for (int i = 0; i < s->n_nodes; i++) {
		struct live_node *nd = &s->node[i];
		if (!nd->fu || nd->n == 0)
			continue;
		const protocol_node *pn = live_node(s->src, nd->id);
		tr[n].placement = live_swing_placement(s, nd->id);
		tr[n].n = nd->n;
		tr[n].t = nd->t;
		tr[n].q = nd->q;
		tr[n].gyro = nd->gyro;
		tr[n].acc = nd->acc;
		tr[n].flags = nd->flags;
		tr[n].gyro_range = pn ? pn->info.gyro_range_dps / RAD2DEG : 0;
		n++;
	}
	swl_metrics_opts o;
	swl_metrics_opts_default(&o);
	o.level = a->set.level;
	char club[32];
	live_swing_club(a, s, club, sizeof club, &o.club_length_m);
	if (swl_metrics_compute(sw, tr, n, &o, &s->card) == 0) {
		s->have_card = 1;
		int failed = 0;
		for (int c = 0; c < s->card.n_checks; c++)
			failed += !s->card.checks[c].pass;
		if (s->bell && failed)
			flash();
	}
}

/* Last index of the history of nd with t <= tc, or -1. */
long live_swing_hist_index(const struct live_node *nd, double tc)
{
	size_t lo = 0, hi = nd->n;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (nd->t[mid] <= tc)
			lo = mid + 1;
		else
			hi = mid;
	}
	return (long)lo - 1;
}

double live_swing_hinge_value(const struct live_view *s, swl_quat q_arm, swl_quat q_hand)
{
	return swl_quat_angle_between(swl_quat_mul(swl_quat_conj(q_arm), q_hand), s->hinge_rel0);
}

/* Measure the hinge from time t0 (core/metrics: the address, or half a
 * second before the takeaway when that is later): the relative
 * orientation there, and the values since then again (a few hundred
 * samples, once a swing). */
static void hinge_from(struct live_view *s, double t0)
{
	if (s->hinge_hand < 0)
		return;
	struct live_node *ar = &s->node[s->hinge_arm], *ha = &s->node[s->hinge_hand];
	long ia = live_swing_hist_index(ar, t0), ih = live_swing_hist_index(ha, t0);
	if (ia < 0 || ih < 0)
		return;
	s->hinge_rel0 = swl_quat_mul(swl_quat_conj(ar->q[ia]), ha->q[ih]);
	s->hinge_ok = 1;
	for (size_t i = (size_t)ih; i < ha->n; i++) {
		long j = live_swing_hist_index(ar, ha->t[i]);
		ha->hinge[i] = j >= 0 ? live_swing_hinge_value(s, ar->q[j], ha->q[i]) : NAN;
	}
}

void live_swing_events(app *a, struct live_view *s, const swl_phase_event *ev, int n)
{
	for (int i = 0; i < n; i++) {
		const swl_phase_event *e = &ev[i];
		if (e->type <= SWL_EVENT_FINISH && s->w)
			recording_writer_event(s->w, swl_event_name(e->type), e->t);
		if (e->type == SWL_EVENT_IMPACT && s->bell)
			beep();
		if (e->type == SWL_EVENT_ADDRESS)
			s->address_t = e->t;
		if (e->type == SWL_EVENT_ADDRESS || e->type == SWL_EVENT_TAKEAWAY)
			hinge_from(s, e->type == SWL_EVENT_ADDRESS ? e->t : swl_metrics_hinge_t0(s->address_t, e->t));
		if (e->type == SWL_EVENT_ADDRESS)
			for (int k = 0; k < s->n_joints; k++) {
				/* Zero at address: calibrate the strap-on there. */
				struct live_joint *lj = &s->joint[k];
				const struct live_node *p = &s->node[lj->prox], *d = &s->node[lj->dist];
				if (p->n && d->n && p->fu && d->fu) {
					swl_joint_calibrate(&lj->j, p->q[p->n - 1], d->q[d->n - 1], LIVE_FACING_RAD);
					swl_fusion_mark_get(p->fu, &lj->mark_prox);
					swl_fusion_mark_get(d->fu, &lj->mark_dist);
				}
			}
		if (e->type == SWL_EVENT_SWING) {
			s->n_swings++;
			swing_card(a, s, &e->swing);
			if (s->have_card) live_history_swing(a, s, &s->card);
		} else if (e->type == SWL_EVENT_REJECTED) {
			s->n_rejected++;
		}
	}
}
