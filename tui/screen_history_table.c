/* SPDX-License-Identifier: MIT */
/* swinglab tui: the history screen's per-club table and trend plot (see
 * screen_history.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>

#include "core/swing/metric_table.h"
#include "tui/screen_history.h"
#include "tui/theme.h"

#define MPS_TO_MPH 2.2369362920544
#define RAD_PER_DEG (M_PI / 180.0)

const int history_screen_metrics[HISTORY_SCREEN_N_METRICS] = {
	SWL_METRIC_TEMPO, SWL_METRIC_BACKSWING, SWL_METRIC_DOWNSWING, SWL_METRIC_SHOULDER_TURN,
	SWL_METRIC_HIP_TURN, SWL_METRIC_X_FACTOR, SWL_METRIC_CLUB_SPEED,
};

double history_screen_value(const app *a, int id, double v, const char **unit)
{
	const swl_metric_desc *d = swl_metric_get(id);
	*unit = d->unit;
	if (d->kind == SWL_METRIC_KIND_SPEED && a->set.speed_unit == APP_MPH) {
		*unit = "mph";
		return v * MPS_TO_MPH;
	}
	if (d->kind == SWL_METRIC_KIND_ANGLE && a->set.angle_unit == APP_RAD) {
		*unit = "rad";
		return v * RAD_PER_DEG;
	}
	return v;
}

/* v in the user's unit with the row's decimals (radians get two more:
 * a degree is 0.017 rad), "--" when unknown. */
static const char *value_text(const app *a, int id, double v, char *buf, size_t len)
{
	const char *unit;
	double u = history_screen_value(a, id, v, &unit);
	int dec = swl_metric_get(id)->decimals + (unit[0] == 'r' ? 2 : 0);
	if (!isfinite(u))
		snprintf(buf, len, "--");
	else
		snprintf(buf, len, "%.*f", dec, u);
	return buf;
}

/* A club's block: its heading row, then one row per metric. Returns the
 * rows it takes. */
#define CLUB_BLOCK_ROWS (HISTORY_SCREEN_N_METRICS + 2)

static void draw_club(app *a, const history_group *c, plot_grid *g, int first, int y0, int y1)
{
	int y = y0 + first;
	if (y >= y0 && y < y1)
		app_printf(g, 1, y, g->w - 2, THEME_HEADING, "%-10s %d swing%s", c->club[0] ? c->club : "unknown",
			   c->count, c->count == 1 ? "" : "s");
	y++;
	if (y >= y0 && y < y1)
		app_printf(g, 3, y, g->w - 4, THEME_DIM, "%-14s%10s%10s%10s  %s", "metric", "mean", "sd", "best", "unit");
	y++;
	for (int k = 0; k < HISTORY_SCREEN_N_METRICS; k++, y++) {
		if (y < y0 || y >= y1)
			continue;
		int id = history_screen_metrics[k];
		const history_metric_stat *st = &c->metric[id];
		char m[32], sd[32], b[32];
		const char *unit;
		history_screen_value(a, id, 0, &unit);
		app_printf(g, 3, y, g->w - 4, THEME_NORMAL, "%-14s%10s%10s%10s  %s", swl_metric_get(id)->label,
			   value_text(a, id, st->n > 0 ? st->mean : NAN, m, sizeof m),
			   value_text(a, id, st->sd, sd, sizeof sd),
			   value_text(a, id, st->n > 0 ? st->best : NAN, b, sizeof b), unit);
	}
}

void history_screen_draw_table(app *a, struct history_screen *s, plot_grid *g, int y0, int y1)
{
	if (s->n_clubs == 0) {
		plot_text(g, 1, y0, g->w - 2, "No swings counted yet (add recordings: swinglab history add FILE)",
			  THEME_DIM);
		return;
	}
	int rows = s->n_clubs * CLUB_BLOCK_ROWS;
	if (s->table_top > rows - (y1 - y0))
		s->table_top = rows - (y1 - y0);
	if (s->table_top < 0)
		s->table_top = 0;
	for (int i = 0; i < s->n_clubs; i++)
		draw_club(a, &s->clubs[i], g, i * CLUB_BLOCK_ROWS - s->table_top, y0, y1);
}

/* The trend: the chosen metric's mean per session (or week), oldest on
 * the left, one point per period joined by a line, with the periods'
 * first and last names under it. */
void history_screen_draw_trends(app *a, struct history_screen *s, plot_grid *g, int y0, int y1)
{
	int id = history_screen_metrics[s->trend_metric];
	const char *unit;
	history_screen_value(a, id, 0, &unit);
	const char *by = s->trend_by == HISTORY_BY_WEEK ? "week" : "session";
	app_printf(g, 1, y0, g->w - 2, THEME_HEADING, "trend: %s (%s) per %s, mean of each; %d %ss",
		   swl_metric_get(id)->label, unit, by, s->n_periods, by);
	double t[512], v[512];
	int n = 0;
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < s->n_periods && n < 512; i++) {
		const history_metric_stat *st = &s->periods[i].metric[id];
		if (st->n == 0)
			continue;
		const char *u;
		t[n] = i;
		v[n] = history_screen_value(a, id, st->mean, &u);
		lo = fmin(lo, v[n]);
		hi = fmax(hi, v[n]);
		n++;
	}
	if (n == 0) {
		plot_text(g, 1, y0 + 2, g->w - 2, "no values of this metric yet", THEME_DIM);
		return;
	}
	plot_axes ax = {{10, y0 + 1, g->w - 12, y1 - y0 - 3}, -0.5, s->n_periods - 0.5, 0, 0};
	if (ax.r.h < 3)
		return;
	plot_nice_range(lo, hi, &ax.ymin, &ax.ymax);
	app_printf(g, 1, ax.r.y, 9, THEME_DIM, "%8.4g", ax.ymax);
	app_printf(g, 1, ax.r.y + ax.r.h - 1, 9, THEME_DIM, "%8.4g", ax.ymin);
	plot_trace(g, &ax, t, v, (size_t)n, THEME_TRACE1);
	const history_group *f = &s->periods[0], *l = &s->periods[s->n_periods - 1];
	int yl = ax.r.y + ax.r.h;
	if (s->trend_by == HISTORY_BY_WEEK) {
		plot_text(g, ax.r.x, yl, 20, f->week[0] ? f->week : "unknown", THEME_DIM);
		app_printf(g, ax.r.x + ax.r.w - 12, yl, 12, THEME_DIM, "%12s", l->week[0] ? l->week : "unknown");
	} else {
		plot_text(g, ax.r.x, yl, 30, f->session[0] ? f->session : "no session", THEME_DIM);
		app_printf(g, ax.r.x + ax.r.w - 30, yl, 30, THEME_DIM, "%30s", l->session[0] ? l->session : "no session");
	}
}
