/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the session screen, one live session over every port the
 * golfer asked for (-p repeated, or several picked on the start screen):
 * a row per port (what it speaks, connected or gone, its counters and
 * reconnects) and a compact row per node (placement, port, rate actually
 * received, samples, lost, the newest acceleration and rate magnitudes),
 * so that every node of a session is on the screen at 80x24 and more.
 *
 * Enter on a node opens the placement menu (the placements of the
 * recording format); the choice is remembered for that sensor in the
 * settings file (tui/placement.h) and refused, naming both ports, when
 * another node of the session has it.
 *
 * The session itself is tui/ports_session.h; this file only shows it.
 * v opens the live view of the same session (plots, phases, the card,
 * the session file: tui/screen_live.c), which borrows it; p there comes
 * back here on top of the live view, borrowing it in turn, so that the
 * live view goes on recording while a node is placed (v or q return).
 */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/live.h"
#include "tui/app.h"
#include "tui/keys.h"
#include "tui/ports_session.h"
#include "tui/settings.h"

/* The menu's entries: "unplaced" (forget), then every placement. */
#define MENU_ENTRIES SWL_PLACE_COUNT

struct ports_view {
	ports_session *ps;
	int sel;       /* selected node's index, follows sel_id */
	uint8_t sel_id; /* its session id: a node heard later may come before it */
	int menu;      /* the placement menu is open */
	int menu_sel;  /* its entry: the placement (0: unplaced) */
	int borrowed;  /* the live view's session, shown over it: not ours to close */
};

static int ports_enter(app *a, void *state, const void *arg)
{
	struct ports_view *v = state;
	const app_ports_arg *pa = arg;
	memset(v, 0, sizeof *v);
	if (pa && pa->session) {
		v->ps = pa->session;
		v->borrowed = 1;
		app_want_ticks(a, 1);
		return 0;
	}
	const portspec *ports = pa && pa->n > 0 ? pa->ports : a->opt.port_specs;
	int n = pa && pa->n > 0 ? pa->n : a->opt.n_port_specs;
	char err[LIVE_MSG_LEN + 200];
	if (portspec_check(ports, n, err, sizeof err) != 0 ||
	    ports_session_open(a, ports, n, &v->ps, err, sizeof err) != 0) {
		app_message(a, "%s", err);
		return -1;
	}
	app_want_ticks(a, 1);
	return 0;
}

static void ports_leave(app *a, void *state)
{
	struct ports_view *v = state;
	if (v->borrowed) {
		v->ps = NULL;
		return;
	}
	if (a->opt.stats_path && ports_session_write_stats(v->ps, a->opt.stats_path) != 0)
		app_message(a, "%s: cannot write the statistics", a->opt.stats_path);
	ports_session_close(a, v->ps);
	v->ps = NULL;
}

static void ports_tick(app *a, void *state, double now)
{
	(void)now;
	struct ports_view *v = state;
	/* live_now, not the app's clock: the session's axis is the port's. */
	ports_session_service(a, v->ps, live_now());
	app_dirty(a); /* rates and counters move without samples too */
}

/* The index of the selected node now (0 when it is not known). */
static int selected(struct ports_view *v)
{
	for (int i = 0; i < ports_session_n_nodes(v->ps); i++)
		if (ports_session_node_at(v->ps, i)->id == v->sel_id)
			return v->sel = i;
	v->sel = 0;
	if (ports_session_n_nodes(v->ps) > 0)
		v->sel_id = ports_session_node_at(v->ps, 0)->id;
	return 0;
}

static const char *placed_word(int placed)
{
	switch (placed) {
	case PORTS_PLACED_PORT: return "";
	case PORTS_PLACED_MEMORY: return "  remembered";
	case PORTS_PLACED_MENU: return "  placed now";
	default: return "";
	}
}

/* A node's row under a heading that names the columns and their units. */
#define NODE_HEAD "node placement        port   rate    samples   lost  |a| m/s2  |w| rad/s"
#define NODE_ROW "node %-2d %-15s %4d %4.0f Hz %10ld %6ld %9.2f %10.2f%s"

static void node_row(const ports_session *ps, const ports_session_node *nd, char *buf, size_t len)
{
	(void)ps;
	const swl_sample *s = &nd->last;
	double acc = sqrt(s->acc[0] * s->acc[0] + s->acc[1] * s->acc[1] + s->acc[2] * s->acc[2]);
	double gyr = sqrt(s->gyro[0] * s->gyro[0] + s->gyro[1] * s->gyro[1] + s->gyro[2] * s->gyro[2]);
	char place[40];
	if (nd->placement != SWL_PLACE_UNKNOWN)
		snprintf(place, sizeof place, "%s", swl_placement_name(nd->placement));
	else
		snprintf(place, sizeof place, "unplaced");
	snprintf(buf, len, NODE_ROW, nd->id, place, nd->port + 1, nd->rate_hz, nd->samples, nd->lost, acc, gyr,
		 placed_word(nd->placed));
}

/* The placement menu, a box at the right. */
static void draw_menu(struct ports_view *v, plot_grid *g)
{
	int w = 22, rows = g->h - 4 < MENU_ENTRIES ? g->h - 4 : MENU_ENTRIES;
	int x = g->w - w - 2, y = 2;
	int first = v->menu_sel >= rows ? v->menu_sel - rows + 1 : 0;
	app_fill_row(g, y - 1, THEME_HEADING);
	plot_text(g, 1, y - 1, g->w - 2, "Place the selected node: Enter chooses, Esc leaves it", THEME_HEADING);
	for (int r = 0; r < rows; r++) {
		int e = first + r;
		int role = e == v->menu_sel ? THEME_SELECT : THEME_HEADING;
		for (int i = 0; i < w; i++)
			plot_text(g, x + i, y + r, 1, " ", role);
		plot_text(g, x + 1, y + r, w - 2, e == 0 ? "unplaced" : swl_placement_name(e), role);
	}
}

static void ports_draw(app *a, void *state, plot_grid *g)
{
	struct ports_view *v = state;
	const ports_session *ps = v->ps;
	char line[600];
	int np = ports_session_n_ports(ps), nn = ports_session_n_nodes(ps);
	int y = 1;
	app_printf(g, 1, y++, g->w - 2, THEME_HEADING, "Ports %d  nodes %d", np, nn);
	for (int p = 0; p < np && y < g->h - 3; p++) {
		int o = snprintf(line, sizeof line, "port %d ", p + 1);
		ports_session_port_line(ps, p, line + o, sizeof line - (size_t)o);
		const live *l = livesession_port(ports_session_live(ps), p);
		plot_text(g, 1, y++, g->w - 2, line, live_state(l) == LIVE_GONE ? THEME_BAD : THEME_NORMAL);
	}
	y++;
	plot_text(g, 1, y++, g->w - 2, NODE_HEAD, THEME_DIM);
	/* Rows beyond the screen scroll with the selection. */
	selected(v);
	int room = g->h - 2 - y;
	int first = v->sel >= room ? v->sel - room + 1 : 0;
	for (int i = first; i < nn && y < g->h - 1; i++) {
		const ports_session_node *nd = ports_session_node_at(ps, i);
		node_row(ps, nd, line, sizeof line);
		int role = i == v->sel ? THEME_SELECT : nd->placement == SWL_PLACE_UNKNOWN ? THEME_WARN : THEME_GOOD;
		app_fill_row(g, y, i == v->sel ? THEME_SELECT : THEME_NORMAL);
		plot_text(g, 1, y++, g->w - 2, line, role);
	}
	if (nn == 0)
		plot_text(g, 1, y, g->w - 2, "no node heard yet", THEME_DIM);
	if (v->menu)
		draw_menu(v, g);
	/* The frame is on the screen right after this draw (app.c). */
	ports_session_frame(v->ps, live_now());
	app_status(a, g, v->menu ? "Up/Down placement  Enter choose  Esc leave"
				 : v->borrowed ? "Up/Down node  Enter place the node  v or q back to the live view"
			     : "Up/Down node  Enter place the node  v live view  q leave the session");
}

/* Enter in the menu: place, save the settings, say what happened. */
static void choose(app *a, struct ports_view *v)
{
	char err[600];
	v->menu = 0;
	selected(v);
	if (ports_session_place(a, v->ps, v->sel, v->menu_sel, err, sizeof err) != 0) {
		app_message(a, "%s", err);
		return;
	}
	const ports_session_node *nd = ports_session_node_at(v->ps, v->sel);
	char serr[400];
	if (a->opt.settings_path && settings_save(&a->set, a->opt.settings_path, serr, sizeof serr) != 0)
		app_message(a, "node %d placed, not remembered: %s", nd->id, serr);
	else
		app_message(a, "node %d: %s, remembered for %s", nd->id,
			    v->menu_sel ? swl_placement_name(v->menu_sel) : "unplaced", nd->identity);
}

static int menu_key(app *a, struct ports_view *v, int action)
{
	switch (action) {
	case KEYS_UP: v->menu_sel = v->menu_sel > 0 ? v->menu_sel - 1 : MENU_ENTRIES - 1; break;
	case KEYS_DOWN: v->menu_sel = (v->menu_sel + 1) % MENU_ENTRIES; break;
	case KEYS_OPEN: choose(a, v); break;
	case KEYS_QUIT: v->menu = 0; break;
	default: return 0;
	}
	app_dirty(a);
	return 1;
}

/* v: the live view of this session; over a live view (borrowed) the
 * live view is the one below. */
static void open_live(app *a, struct ports_view *v)
{
	if (v->borrowed) {
		app_pop(a);
		return;
	}
	app_live_arg la = {.session = v->ps};
	app_push(a, APP_SCREEN_LIVE, &la);
}

static int ports_key(app *a, void *state, int action, int ch)
{
	(void)ch;
	struct ports_view *v = state;
	if (v->menu)
		return menu_key(a, v, action);
	int nn = ports_session_n_nodes(v->ps);
	int i = selected(v);
	switch (action) {
	case KEYS_UP:
	case KEYS_DOWN:
		i += action == KEYS_UP ? (i > 0 ? -1 : 0) : (i + 1 < nn ? 1 : 0);
		if (nn > 0)
			v->sel_id = ports_session_node_at(v->ps, i)->id;
		break;
	case KEYS_OPEN:
		if (nn == 0)
			return 1;
		v->menu = 1;
		v->menu_sel = ports_session_node_at(v->ps, i)->placement;
		break;
	case KEYS_LIVE_VIEW:
		open_live(a, v);
		return 1;
	default: return 0;
	}
	app_dirty(a);
	return 1;
}

const app_screen screen_ports = {
	.title = "Session",
	.keys = KEYS_CTX_PORTS | KEYS_CTX_LIST,
	.state_size = sizeof(struct ports_view),
	.enter = ports_enter,
	.leave = ports_leave,
	.draw = ports_draw,
	.key = ports_key,
	.tick = ports_tick,
};
