/* SPDX-License-Identifier: MIT */
/* swinglab core: the synthesizer's joint coordinates, each a C2 piecewise quintic
 * through knots (t, x, x', x''): appending knots, evaluating, and the
 * jerk conditions that keep the motion free of kinks (synth_internal.h). */
#include <config.h>

#include <math.h>

#include "core/base/error.h"
#include "core/base/grow.h"
#include "core/synth/synth_internal.h"

int synth_dof_add(dof *d, double t, double x, double v, double a)
{
	if (d->n > 0 && t <= d->k[d->n - 1].t) {
		/* Same instant: the later knot replaces the earlier one. */
		if (t == d->k[d->n - 1].t) {
			d->k[d->n - 1] = (knot){t, x, v, a};
			return d->n - 1;
		}
		return SWL_ERR_ARG;
	}
	if (swl_grow((void **)&d->k, &d->cap, (size_t)d->n + 1, sizeof *d->k, 64) < 0)
		return SWL_ERR_MEM;
	d->k[d->n] = (knot){t, x, v, a};
	return d->n++;
}

double synth_dof_last_t(const dof *d) { return d->n ? d->k[d->n - 1].t : 0.0; }
double synth_dof_last_x(const dof *d) { return d->n ? d->k[d->n - 1].x : 0.0; }

/* Value (and rate) at t; constant before the first and after the last knot. */
double synth_dof_eval(const dof *d, double t, double *rate)
{
	if (rate)
		*rate = 0.0;
	if (d->n == 0)
		return 0.0;
	if (t <= d->k[0].t)
		return d->k[0].x;
	if (t >= d->k[d->n - 1].t)
		return d->k[d->n - 1].x;
	int lo = 0, hi = d->n - 1;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (d->k[mid].t <= t)
			lo = mid;
		else
			hi = mid;
	}
	const knot *a = &d->k[lo], *b = &d->k[hi];
	double T = b->t - a->t, s = (t - a->t) / T, dx = b->x - a->x;
	double c1 = a->v * T, c2 = 0.5 * a->a * T * T;
	double c3 = 10 * dx - (6 * a->v + 4 * b->v) * T - (1.5 * a->a - 0.5 * b->a) * T * T;
	double c4 = -15 * dx + (8 * a->v + 7 * b->v) * T + (1.5 * a->a - b->a) * T * T;
	double c5 = 6 * dx - 3 * (a->v + b->v) * T - (0.5 * a->a - 0.5 * b->a) * T * T;
	if (rate)
		*rate = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / T;
	return a->x + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
}

/* Third derivative (per s^3) of the piece from knot a to knot b at its
 * start (at_end 0) or its end (1), from the coefficients of synth_dof_eval. */
static double piece_jerk(const knot *a, const knot *b, int at_end)
{
	double T = b->t - a->t, dx = b->x - a->x;
	double c3 = 10 * dx - (6 * a->v + 4 * b->v) * T - (1.5 * a->a - 0.5 * b->a) * T * T;
	double c4 = -15 * dx + (8 * a->v + 7 * b->v) * T + (1.5 * a->a - b->a) * T * T;
	double c5 = 6 * dx - 3 * (a->v + b->v) * T - (0.5 * a->a - 0.5 * b->a) * T * T;
	return (at_end ? 6 * c3 + 24 * c4 + 60 * c5 : 6 * c3) / (T * T * T);
}

/* Set the acceleration of knot ki of d (between two others) so that the
 * jerk is continuous there: both pieces' jerks at the knot are linear in
 * it. */
void synth_smooth_knot(dof *d, int ki)
{
	if (ki < 1 || ki + 1 >= d->n)
		return;
	knot *k = &d->k[ki];
	k->a = 0.0;
	double e0 = piece_jerk(&d->k[ki - 1], k, 1), s0 = piece_jerk(k, &d->k[ki + 1], 0);
	k->a = 1.0;
	double e1 = piece_jerk(&d->k[ki - 1], k, 1), s1 = piece_jerk(k, &d->k[ki + 1], 0);
	double den = (e1 - e0) - (s1 - s0);
	k->a = fabs(den) > 1e-12 ? (s0 - e0) / den : 0.0;
}

/* The follow-through's length: the piece from the impact knot (the last
 * of d) to rest at xfin whose jerk at impact equals the downswing's, so
 * the motion has no kink at the moment the ball would be struck (a body
 * does not know whether a ball is there; only the ball's shock marks
 * impact). The length nearest guess (between 0.4 and 3 times it) that
 * does this, else guess. */
double synth_follow_duration(const dof *d, double xfin, double guess)
{
	if (d->n < 2)
		return guess;
	const knot *imp = &d->k[d->n - 1];
	double want = piece_jerk(&d->k[d->n - 2], imp, 1);
	double best = guess, best_off = INFINITY, prev_dur = 0, prev_f = 0;
	for (int i = 0; i <= 260; i++) {
		double dur = guess * (0.4 + 0.01 * i);
		knot fin = {imp->t + dur, xfin, 0, 0};
		double f = piece_jerk(imp, &fin, 0) - want;
		if (i > 0 && (f > 0) != (prev_f > 0)) {
			double lo = prev_dur, hi = dur, flo = prev_f;
			for (int it = 0; it < 60; it++) {
				double mid = 0.5 * (lo + hi);
				knot m = {imp->t + mid, xfin, 0, 0};
				double fm = piece_jerk(imp, &m, 0) - want;
				if ((fm > 0) == (flo > 0))
					lo = mid, flo = fm;
				else
					hi = mid;
			}
			double root = 0.5 * (lo + hi);
			if (fabs(root - guess) < best_off)
				best = root, best_off = fabs(root - guess);
		}
		prev_dur = dur;
		prev_f = f;
	}
	return best;
}
