/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the history screen's compare view (see screen_history.h):
 * a swing beside its club's benchmark. Both recordings are analysed again
 * (the history keeps the metrics, not the curves) and the driver node's
 * angular speed is overlaid, aligned at impact: the swing solid in the
 * first trace colour, the benchmark dashed in the second, so the two
 * read apart without colour. Below, the metric differences.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/swing/analysis.h"
#include "core/swing/metric_table.h"
#include "io/recording.h"
#include "tui/screen_history.h"
#include "tui/theme.h"

/* The window of the overlay around impact: the downswing and the
 * follow-through's start. */
#define BEFORE_S 1.2
#define AFTER_S 0.4
/* Dash length of the benchmark's line, in samples of the plot (a gap of
 * the same length follows each dash). */
#define DASH_COLS 2

/* The recording's path: the history keeps its base name, looked for in
 * the interface's recordings folders. Returns 0 or -1. */
static int find_recording(const app *a, const char *file, char *path, size_t len)
{
	for (int i = 0; i < a->opt.n_dirs; i++) {
		snprintf(path, len, "%s/%s", a->opt.dirs[i], file);
		FILE *fp = fopen(path, "rb");
		if (fp) {
			fclose(fp);
			return 0;
		}
	}
	return -1;
}

static void load_curve(const app *a, struct history_curve *c)
{
	char path[4096], err[512];
	recording *rec = NULL;
	swl_analysis *an = NULL;
	swl_analysis_opts o;
	double impact = c->sw.ev[HISTORY_EV_IMPACT];
	if (find_recording(a, c->sw.file, path, sizeof path) != 0) {
		snprintf(c->why, sizeof c->why, "%s: not found in the recordings folders", c->sw.file);
		return;
	}
	if (recording_load(path, &rec, err, sizeof err) < 0) {
		snprintf(c->why, sizeof c->why, "%.250s", err);
		return;
	}
	swl_analysis_opts_default(&o);
	if (swl_analysis_run(&rec->session, rec->samples, rec->n_samples, &o, &an) != 0 || an->driver < 0 ||
	    !isfinite(impact)) {
		snprintf(c->why, sizeof c->why, "%.250s: no driver node or impact to align", path);
		recording_free(rec);
		swl_analysis_free(an);
		return;
	}
	const swl_node_track *tr = &an->nodes[an->driver];
	c->t = malloc(tr->n * sizeof *c->t);
	c->w = malloc(tr->n * sizeof *c->w);
	for (size_t i = 0; c->t && c->w && i < tr->n; i++) {
		double dt = tr->t[i] - impact;
		if (dt < -BEFORE_S || dt > AFTER_S)
			continue;
		const swl_vec3 *g = &tr->gyro[i];
		c->t[c->n] = dt;
		c->w[c->n++] = sqrt(g->x * g->x + g->y * g->y + g->z * g->z);
	}
	if (!c->t || !c->w)
		snprintf(c->why, sizeof c->why, "out of memory");
	recording_free(rec);
	swl_analysis_free(an);
}

void history_screen_compare_free(struct history_screen *s)
{
	for (int i = 0; i < 2; i++) {
		free(s->cmp[i].t);
		free(s->cmp[i].w);
		memset(&s->cmp[i], 0, sizeof s->cmp[i]);
	}
	s->n_cmp = 0;
}

int history_screen_compare_open(app *a, struct history_screen *s, const history_swing *sw, char *msg, size_t len)
{
	char err[HISTORY_MSG_LEN] = "";
	long bench;
	int rc = history_benchmark_of(s->h, sw->id, &bench, err, sizeof err);
	if (rc == 1) {
		snprintf(msg, len, "no benchmark for %s yet: b on a swing makes one", sw->club[0] ? sw->club : "unknown");
		return -1;
	}
	history_screen_compare_free(s);
	s->cmp[0].sw = *sw;
	if (rc != 0 || history_swing_get(s->h, bench, &s->cmp[1].sw, err, sizeof err) != 0) {
		snprintf(msg, len, "history: %s", err);
		return -1;
	}
	for (int i = 0; i < 2; i++)
		load_curve(a, &s->cmp[i]);
	s->n_cmp = 2;
	return 0;
}

/* The benchmark's line with gaps: every other DASH_COLS-wide stretch of
 * the plot's columns blanked (NaN breaks plot_trace's line). */
static void dash(const plot_axes *ax, const double *t, double *w, size_t n)
{
	double col = (ax->t1 - ax->t0) / ax->r.w;
	for (size_t i = 0; i < n; i++)
		if (((long)floor((t[i] - ax->t0) / col) / DASH_COLS) % 2 == 1)
			w[i] = NAN;
}

static void draw_curves(app *a, struct history_screen *s, plot_grid *g, int y0, int h)
{
	double rate = a->set.angle_unit == APP_RAD ? 1.0 : 180.0 / M_PI;
	const char *unit = a->set.angle_unit == APP_RAD ? "rad/s" : "deg/s";
	plot_axes ax = {{9, y0, g->w - 10, h}, -BEFORE_S, AFTER_S, 0, 0};
	double hi = 0;
	for (int i = 0; i < 2; i++)
		for (size_t k = 0; k < s->cmp[i].n; k++)
			hi = fmax(hi, s->cmp[i].w[k] * rate);
	plot_nice_range(0, hi, &ax.ymin, &ax.ymax);
	app_printf(g, 0, y0, 9, THEME_DIM, "%7.0f", ax.ymax);
	app_printf(g, 0, y0 + h - 1, 9, THEME_DIM, "%7.0f", ax.ymin);
	plot_vline(g, &ax, 0.0, THEME_MARK);
	for (int i = 1; i >= 0; i--) { /* the swing drawn last, on top */
		struct history_curve *c = &s->cmp[i];
		double *w = c->n ? malloc(c->n * sizeof *w) : NULL;
		if (!w)
			continue;
		for (size_t k = 0; k < c->n; k++)
			w[k] = c->w[k] * rate;
		if (i == 1)
			dash(&ax, c->t, w, c->n);
		plot_trace(g, &ax, c->t, w, c->n, i == 0 ? THEME_TRACE1 : THEME_TRACE2);
		free(w);
	}
	app_printf(g, 1, y0 + h, g->w - 2, THEME_NORMAL,
		   "driver node angular speed (%s), -%.1f s .. +%.1f s around impact", unit, BEFORE_S, AFTER_S);
	app_printf(g, 1, y0 + h + 1, g->w - 2, THEME_TRACE1, "solid  swing %ld%s%s", s->cmp[0].sw.id,
		   s->cmp[0].n ? "" : ": ", s->cmp[0].why);
	app_printf(g, 1, y0 + h + 2, g->w - 2, THEME_TRACE2, "dashed benchmark %ld%s%s", s->cmp[1].sw.id,
		   s->cmp[1].n ? "" : ": ", s->cmp[1].why);
}

void history_screen_draw_compare(app *a, struct history_screen *s, plot_grid *g, int y0, int y1)
{
	if (s->n_cmp != 2)
		return;
	int table_rows = HISTORY_SCREEN_N_METRICS + 1;
	int h = y1 - y0 - table_rows - 3;
	if (h >= 4)
		draw_curves(a, s, g, y0, h);
	int y = y1 - table_rows;
	app_printf(g, 1, y++, g->w - 2, THEME_DIM, "%-14s%10s%11s%12s  %s", "metric", "swing", "benchmark",
		   "difference", "unit");
	for (int k = 0; k < HISTORY_SCREEN_N_METRICS && y < y1; k++) {
		int id = history_screen_metrics[k];
		const char *unit;
		double v = history_screen_value(a, id, s->cmp[0].sw.metric[id], &unit);
		double b = history_screen_value(a, id, s->cmp[1].sw.metric[id], &unit);
		int dec = swl_metric_get(id)->decimals + (unit[0] == 'r' ? 2 : 0);
		app_printf(g, 1, y++, g->w - 2, THEME_NORMAL, "%-14s%10.*f%11.*f%+12.*f  %s", swl_metric_get(id)->label,
			   dec, v, dec, b, dec, v - b, unit);
	}
}
