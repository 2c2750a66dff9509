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

enum history_view { HISTORY_VIEW_TABLE = 0, HISTORY_VIEW_TRENDS, HISTORY_VIEW_LIST, HISTORY_VIEW_COUNT };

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
};

/* Read the swings and the statistics again. Returns 0, or -1 with the
 * reason in msg. */
int history_screen_reload(struct history_screen *s, char *msg, size_t len);

/* v of metric id in the user's units (settings: deg/rad, m/s/mph), and
 * the unit's name. */
double history_screen_value(const app *a, int id, double v, const char **unit);

/* Draw the per-club table and the trend plot into rows y0..y1-1. */
void history_screen_draw_table(app *a, struct history_screen *s, plot_grid *g, int y0, int y1);
void history_screen_draw_trends(app *a, struct history_screen *s, plot_grid *g, int y0, int y1);

#endif
