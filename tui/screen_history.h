/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the history screen's state, shared by its files:
 * screen_history.c (opening the default history, keys, the list of
 * swings) and screen_history_table.c (the per-club table and the trend
 * plot). The swings and the statistics are read from the database when
 * the screen opens and again after every change (x, b), so what is shown
 * is what `swinglab history stats` would print.
 *
 * Ownership: the state owns the handle, the swing array and the groups;
 * history_screen_reload frees and reads them again. Reading blocks for
 * the database (up to its busy timeout).
 */
#ifndef SWL_TUI_SCREEN_HISTORY_H
#define SWL_TUI_SCREEN_HISTORY_H

#include "io/history.h"
#include "tui/app.h"

/* Tab cycles the first three; Enter on a swing of the list opens the
 * compare view, q goes back to the list. */
enum history_view { HISTORY_VIEW_TABLE = 0, HISTORY_VIEW_TRENDS, HISTORY_VIEW_LIST, HISTORY_VIEW_COUNT,
		    HISTORY_VIEW_COMPARE = HISTORY_VIEW_COUNT };

/* One swing of the compare view: its row, and the driver node's angular
 * speed (rad/s) against the time from its impact, from its recording
 * analysed again; n 0 with why set when the recording cannot be read. */
struct history_curve {
	history_swing sw;
	double *t, *w;
	size_t n;
	char why[320];
};

/* The metrics of the table and the trends, in the order. */
#define HISTORY_SCREEN_N_METRICS 7
extern const int history_screen_metrics[HISTORY_SCREEN_N_METRICS];

struct history_screen {
	history *h;             /* NULL: not open (why: in app->msg) */
	char path[4096];
	int view;               /* enum history_view */
	history_swing *swings;  /* every swing, excluded ones too, by id */
	int n_swings, cap_swings;
	history_group *clubs;   /* history_stats by club */
	int n_clubs;
	history_group *periods; /* by session or by week (trend_by) */
	int n_periods;
	int trend_by;           /* HISTORY_BY_SESSION or HISTORY_BY_WEEK */
	int trend_metric;       /* index into history_screen_metrics */
	int sel, top;           /* the list's selection (0: newest) and scroll */
	int table_top;          /* the table's first row shown */
	int n_cmp;              /* 2 in the compare view: the swing, its benchmark */
	struct history_curve cmp[2];
};

/* Read the swings and the statistics again. Returns 0, or -1 with the
 * reason in msg. */
int history_screen_reload(struct history_screen *s, char *msg, size_t len);

/* v of metric id in the user's units (settings: deg/rad, m/s/mph), and
 * the unit's name. */
double history_screen_value(const app *a, int id, double v, const char **unit);

/* Draw the per-club table and the trend plot into rows y0..y1-1. */
void history_screen_draw_table(app *a, struct history_screen *s, plot_grid *g, int y0, int y1);
/* The compare view of the selected swing and its club's benchmark:
 * loads both recordings (looked for in the recordings folders). Returns
 * 0, or -1 with msg (no benchmark). Blocks for two analyses. */
int history_screen_compare_open(app *a, struct history_screen *s, const history_swing *sw, char *msg, size_t len);
void history_screen_compare_free(struct history_screen *s);
void history_screen_draw_compare(app *a, struct history_screen *s, plot_grid *g, int y0, int y1);
void history_screen_draw_trends(app *a, struct history_screen *s, plot_grid *g, int y0, int y1);

#endif
