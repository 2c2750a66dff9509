/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the simulate screen's results (screen_simulate.h): the
 * sweep's or the tuning's progress, a failed run's message, the numbers
 * of the last run in the units of the settings, and its time history
 * (angles, head speed, torques, energy) and the sweep as plots.
 */
#include <config.h>

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>

#include "tui/screen_simulate.h"

#define MPH_PER_MPS 2.2369362920544

static double speed_val(const app *a, double mps)
{
	return a->set.speed_unit == APP_MPH ? mps * MPH_PER_MPS : mps;
}

static const char *speed_unit(const app *a)
{
	return a->set.speed_unit == APP_MPH ? "mph" : "m/s";
}

static double ang(const app *a, double deg)
{
	return a->set.angle_unit == APP_DEG ? deg : deg * DEG;
}

static const char *ang_unit(const app *a)
{
	return a->set.angle_unit == APP_DEG ? "deg" : "rad";
}

static int line(plot_grid *g, int x, int y, int w, int role, const char *label, int decimals, double v,
		const char *unit)
{
	char buf[64];
	if (isfinite(v))
		snprintf(buf, sizeof buf, "%.*f", decimals, v);
	else
		snprintf(buf, sizeof buf, "--");
	app_printf(g, x, y, w, role, "%-22s %10s %s", label, buf, unit);
	return y + 1;
}

void screen_simulate_plot_results(app *a, struct sim_state *s, plot_grid *g, int x, int y, int w)
{
	if (s->sweeping) {
		plot_text(g, x, y, w, "Sweeping the shoulder torque...", THEME_HEADING);
		int bw = w - 8, done = s->sweep_i * bw / SIM_SWEEP_N;
		for (int k = 0; k < bw; k++)
			plot_text(g, x + k, y + 1, 1, k < done ? "#" : ".", k < done ? THEME_GOOD : THEME_DIM);
		app_printf(g, x + bw + 1, y + 1, 0, THEME_NORMAL, "%3d%%", s->sweep_i * 100 / SIM_SWEEP_N);
		app_printf(g, x, y + 2, w, THEME_DIM, "%d of %d downswings   x cancels", s->sweep_i, SIM_SWEEP_N);
		return;
	}
	if (s->tune) {
		double el = app_now() - s->tune_start;
		app_printf(g, x, y, w, THEME_HEADING, "Tuning for %.3g m/s...", s->robot_speed);
		/* Simulations run of the budget (the search may end earlier,
		 * when the tolerances are met). */
		int ev = atomic_load(&s->tune->evals), max = s->tune->o.max_evals;
		if (ev > max)
			ev = max;
		int bw = w - 8, done = ev * bw / max;
		for (int k = 0; k < bw; k++)
			plot_text(g, x + k, y + 1, 1, k < done ? "#" : ".", k < done ? THEME_GOOD : THEME_DIM);
		app_printf(g, x + bw + 1, y + 1, 0, THEME_NORMAL, "%3d%%", ev * 100 / max);
		app_printf(g, x, y + 2, w, THEME_DIM, "%d of %d simulations, %.1f s   %s", ev, max, el,
			   atomic_load(&s->tune->cancel) ? "cancelling..." : "x cancels");
		return;
	}
	if (!s->have) {
		plot_text(g, x, y, w, "r runs the model with these values.", THEME_DIM);
		return;
	}
	if (s->failed) {
		plot_text(g, x, y, w, "The run failed:", THEME_BAD);
		plot_text(g, x, y + 1, w, s->error, THEME_BAD);
		return;
	}
	plot_text(g, x, y++, w, "Result", THEME_HEADING);
	if (s->model == APP_SIM_RELEASE) {
		const swl_pend_result *r = &s->pres;
		static const char *const cause[] = {"none", "natural", "hold limit", "release angle", "at the top"};
		app_printf(g, x, y++, w, THEME_NORMAL, "%-22s %10s", "Release",
			   cause[r->release_cause >= 0 && r->release_cause <= 4 ? r->release_cause : 0]);
		y = line(g, x, y, w, THEME_NORMAL, "Release time", 4, r->release_t, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Release arm angle", 2, ang(a, r->release_th1 / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Impact time", 4, r->impact.t, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Impact arm angle", 2, ang(a, r->impact.th1 / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_GOOD, "Head speed", 2, speed_val(a, r->impact.head_speed), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Head speed along x", 2, speed_val(a, r->impact.head_vx), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Most negative hold", 1, r->hold_min, "N m");
	} else {
		const swl_robot_result *r = &s->rres;
		y = line(g, x, y, w, THEME_NORMAL, "Energy target E*", 3, r->energy_target, "rad^2/s^2");
		y = line(g, x, y, w, THEME_NORMAL, "Energy at impact", 3, r->energy_at_impact, "rad^2/s^2");
		y = line(g, x, y, w, THEME_NORMAL, "Impact time", 4, r->impact_time, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Top to impact", 4, r->top_to_impact, "s");
		y = line(g, x, y, w, THEME_GOOD, "Head speed", 2, speed_val(a, r->head_speed), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "theta1 at impact", 2, ang(a, r->th1_impact / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "theta2 at impact", 2, ang(a, r->th2_impact / DEG), ang_unit(a));
		y = line(g, x, y, w, r->saturated ? THEME_WARN : THEME_NORMAL, "Peak shoulder torque", 1,
			 r->peak_tau1, r->saturated ? "N m (saturated)" : "N m");
		y = line(g, x, y, w, THEME_NORMAL, "Peak wrist torque", 1, r->peak_tau2, "N m");
	}
	(void)y;
}

/* A panel: label, range, traces of columns c1 (and c2 if >= 0) vs time. */
static void panel(plot_grid *g, plot_rect pr, const char *label, const double *t, const double *y1,
		  const double *y2, int n, double scale)
{
	if (pr.h < 2 || n < 1)
		return;
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < n; i++) {
		double v[2] = {y1[i] * scale, y2 ? y2[i] * scale : NAN};
		for (int k = 0; k < 2; k++)
			if (isfinite(v[k])) {
				lo = fmin(lo, v[k]);
				hi = fmax(hi, v[k]);
			}
	}
	plot_nice_range(lo, hi, &lo, &hi);
	plot_text(g, pr.x, pr.y, pr.w, label, THEME_HEADING);
	plot_axes ax = {{pr.x + 7, pr.y + 1, pr.w - 7, pr.h - 1}, t[0], t[n - 1] > t[0] ? t[n - 1] : t[0] + 1,
			lo, hi};
	app_printf(g, pr.x, ax.r.y, 6, THEME_DIM, "%6.4g", hi);
	app_printf(g, pr.x, ax.r.y + ax.r.h - 1, 6, THEME_DIM, "%6.4g", lo);
	plot_hline(g, &ax, 0, THEME_DIM);
	/* Scale on the axes: trace in data units with ranges divided back. */
	plot_axes raw = ax;
	raw.ymin = lo / scale;
	raw.ymax = hi / scale;
	plot_trace(g, &raw, t, y1, (size_t)n, THEME_TRACE1);
	if (y2)
		plot_trace(g, &raw, t, y2, (size_t)n, THEME_TRACE2);
}

void screen_simulate_plot_draw(app *a, struct sim_state *s, plot_grid *g, plot_rect area)
{
	if (s->have_sweep && !s->sweeping && (!s->have || s->failed)) {
		char lab[96];
		snprintf(lab, sizeof lab, "head speed (%s) vs shoulder torque %.0f..%.0f N m", speed_unit(a),
			 s->sweep_q[0], s->sweep_q[SIM_SWEEP_N - 1]);
		panel(g, area, lab, s->sweep_q, s->sweep_v, NULL, SIM_SWEEP_N, speed_val(a, 1.0));
		return;
	}
	if (!s->have || s->failed || s->n < 2)
		return;
	plot_rect pr[5];
	int np = plot_layout_rows(area, s->have_sweep ? 5 : 4, 0, pr);
	char lab[96];
	double as = a->set.angle_unit == APP_DEG ? 1.0 : DEG;
	snprintf(lab, sizeof lab, "angles (%s): arm theta1, club theta2", ang_unit(a));
	if (np > 0)
		panel(g, pr[0], lab, s->col[0], s->col[1], s->col[2], s->n, as);
	snprintf(lab, sizeof lab, "head speed (%s)", speed_unit(a));
	if (np > 1)
		panel(g, pr[1], lab, s->col[0], s->col[3], NULL, s->n, speed_val(a, 1.0));
	if (np > 2)
		panel(g, pr[2], s->model == APP_SIM_ROBOT ? "torques (N m): shoulder tau1, wrist tau2" :
		      "torques (N m): shoulder Q1, wrist Q2", s->col[0], s->col[4], s->col[5], s->n, 1.0);
	if (np > 3)
		panel(g, pr[3], s->model == APP_SIM_ROBOT ? "pseudo-energy E (rad^2/s^2)" :
		      "kinetic energy (J): arm, club", s->col[0], s->col[6],
		      s->model == APP_SIM_ROBOT ? NULL : s->col[7], s->n, 1.0);
	if (np > 4) {
		snprintf(lab, sizeof lab, "sweep: head speed (%s) vs shoulder torque", speed_unit(a));
		panel(g, pr[4], lab, s->sweep_q, s->sweep_v, NULL, SIM_SWEEP_N, speed_val(a, 1.0));
	}
}

