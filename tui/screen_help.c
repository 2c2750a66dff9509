/* SPDX-License-Identifier: MIT */
/* swinglab tui: the help screen, generated from the key table (keys.h).
 * The screen the help was opened from comes first, then the keys that
 * work everywhere, then the other screens. */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include "tui/app.h"
#include "tui/keys.h"

struct help_state {
	int top;       /* first line shown */
	int n_lines;   /* lines at the last draw */
	int page;      /* lines per page at the last draw */
};

/* The contexts of the help, in the order of the sections (after the
 * screen the help came from). */
static const unsigned sections[] = {
	KEYS_CTX_GLOBAL, KEYS_CTX_START, KEYS_CTX_LIVE, KEYS_CTX_PORTS, KEYS_CTX_REPLAY, KEYS_CTX_SIMULATE,
	KEYS_CTX_HISTORY, KEYS_CTX_SETTINGS,
	KEYS_CTX_LIST, KEYS_CTX_CONFIRM,
};
#define N_SECTIONS (int)(sizeof sections / sizeof sections[0])

static int help_enter(app *a, void *state, const void *arg)
{
	(void)a;
	(void)arg;
	struct help_state *h = state;
	h->top = 0;
	return 0;
}

/* Whether ctx has any row in the table. */
static int has_rows(unsigned ctx)
{
	const keys_binding *b;
	for (int i = 0; (b = keys_get(i)); i++)
		if (b->ctx & ctx)
			return 1;
	return 0;
}

/* Emit one section: its heading and one line per action. Returns the
 * next line number. Lines before h->top or past the page are skipped. */
static int section(plot_grid *g, struct help_state *h, int line, int y0, int rows, unsigned ctx)
{
	if (!has_rows(ctx))
		return line;
	int y = y0 + line - h->top;
	if (line >= h->top && y < y0 + rows)
		plot_text(g, 2, y, 0, keys_context_name(ctx), THEME_HEADING);
	line++;
	const keys_binding *b;
	for (int i = 0; (b = keys_get(i)); i++) {
		if (!(b->ctx & ctx))
			continue;
		/* One line per action: skip rows whose action came earlier. */
		int seen = 0;
		const keys_binding *p;
		for (int j = 0; j < i && (p = keys_get(j)); j++)
			if ((p->ctx & ctx) && p->action == b->action)
				seen = 1;
		if (seen)
			continue;
		y = y0 + line - h->top;
		if (line >= h->top && y < y0 + rows) {
			char names[64];
			keys_names(ctx, b->action, names, sizeof names);
			plot_text(g, 4, y, 22, names, THEME_KEY);
			plot_text(g, 28, y, g->w - 30, b->help, THEME_NORMAL);
		}
		line++;
	}
	return line + 1;
}

static void help_draw(app *a, void *state, plot_grid *g)
{
	struct help_state *h = state;
	int y0 = 2, rows = g->h - 3;
	unsigned first = 0;
	int below = app_below(a);
	if (below >= 0)
		first = a->screens[below]->keys & ~(unsigned)(KEYS_CTX_LIST | KEYS_CTX_GLOBAL);
	int line = 0;
	/* The screen the help came from first, then the rest in table order. */
	for (int i = 0; i < N_SECTIONS; i++)
		if (sections[i] & first)
			line = section(g, h, line, y0, rows, sections[i]);
	for (int i = 0; i < N_SECTIONS; i++)
		if (!(sections[i] & first))
			line = section(g, h, line, y0, rows, sections[i]);
	h->n_lines = line;
	h->page = rows;
	char st[120];
	snprintf(st, sizeof st, "keys %d-%d of %d lines   Up/Down PgUp/PgDn scroll   q back",
		 h->top + 1, h->top + rows < line ? h->top + rows : line, line);
	app_status(a, g, st);
}

static int help_key(app *a, void *state, int action, int ch)
{
	(void)ch;
	struct help_state *h = state;
	int max_top = h->n_lines - h->page;
	if (max_top < 0)
		max_top = 0;
	switch (action) {
	case KEYS_UP: h->top--; break;
	case KEYS_DOWN: h->top++; break;
	case KEYS_PAGE_UP: h->top -= h->page; break;
	case KEYS_PAGE_DOWN: h->top += h->page; break;
	case KEYS_FIRST: h->top = 0; break;
	case KEYS_LAST: h->top = max_top; break;
	case KEYS_HELP: app_pop(a); return 1; /* ? again closes the help */
	default: return 0;
	}
	if (h->top > max_top)
		h->top = max_top;
	if (h->top < 0)
		h->top = 0;
	app_dirty(a);
	return 1;
}

const app_screen screen_help = {
	.title = "Help",
	.keys = KEYS_CTX_HELP | KEYS_CTX_LIST,
	.state_size = sizeof(struct help_state),
	.enter = help_enter,
	.draw = help_draw,
	.key = help_key,
};
