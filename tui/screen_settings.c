/* swinglab tui: the settings screen: units, plot style, colours.
 * Each row is a setting with its choices; Left/Right change the value and
 * the whole interface follows at the next frame. */
#include <config.h>

#include <stdio.h>

#include "core/metrics.h"
#include "tui/app.h"
#include "tui/keys.h"

struct settings_state {
	int sel;
};

enum { ROW_LEVEL, ROW_ANGLE, ROW_SPEED, ROW_PLOT, ROW_COLOR, N_ROWS };

static const char *const angle_names[] = {"degrees (deg, deg/s)", "radians (rad, rad/s)"};
static const char *const speed_names[] = {"m/s", "mph"};
static const char *const plot_names[] = {"braille (2x4 dots a cell)", "blocks (1x2 a cell)",
					 "ASCII"};

static int settings_enter(app *a, void *state, const void *arg)
{
	(void)a;
	(void)arg;
	(void)state;
	return 0;
}

static const char *value_text(app *a, int row, char *buf, size_t len)
{
	switch (row) {
	case ROW_ANGLE:
		return angle_names[a->set.angle_unit];
	case ROW_SPEED:
		return speed_names[a->set.speed_unit];
	case ROW_LEVEL:
		return swl_level_name(a->set.level);
	case ROW_PLOT:
		if (a->opt.ascii && a->set.plot_style != PLOT_ASCII)
			return "ASCII (forced: --ascii or no UTF-8 locale)";
		return plot_names[a->set.plot_style];
	case ROW_COLOR:
		if (a->set.color && !a->th.color) {
			snprintf(buf, len, "off (%s)", theme_no_color_env() ? "NO_COLOR is set" :
				 "the terminal has no colours");
			return buf;
		}
		return a->set.color ? "on" : "off";
	default:
		return "";
	}
}

static void settings_draw(app *a, void *state, plot_grid *g)
{
	struct settings_state *s = state;
	static const char *const labels[N_ROWS] = {"Level for the checks", "Angles and rates", "Club-head speed", "Plots", "Colours"};
	plot_text(g, 2, 2, 0, "Settings", THEME_HEADING);
	for (int r = 0; r < N_ROWS; r++) {
		char buf[96];
		int y = 4 + r;
		int role = r == s->sel ? THEME_SELECT : THEME_NORMAL;
		if (r == s->sel)
			for (int x = 2; x < 70 && x < g->w; x++)
				plot_text(g, x, y, 1, " ", role);
		plot_text(g, 4, y, 22, labels[r], role);
		app_printf(g, 28, y, 42, role, "< %s >", value_text(a, r, buf, sizeof buf));
	}
	plot_text(g, 4, 4 + N_ROWS + 1, g->w - 6,
		  "Settings last for this run of the program.", THEME_DIM);
	int x = 1;
	app_fill_row(g, g->h - 1, THEME_STATUS);
	x = app_hint(g, x, g->h - 1, "Up/Down", "choose");
	x = app_hint(g, x, g->h - 1, "Left/Right", "change");
	app_hint(g, x, g->h - 1, "q", "back");
}

static void change(app *a, int row, int dir)
{
	switch (row) {
	case ROW_ANGLE:
		a->set.angle_unit = !a->set.angle_unit;
		break;
	case ROW_SPEED:
		a->set.speed_unit = !a->set.speed_unit;
		break;
	case ROW_LEVEL:
		a->set.level = (a->set.level + dir + SWL_LEVEL_COUNT) % SWL_LEVEL_COUNT;
		break;
	case ROW_PLOT:
		a->set.plot_style = (a->set.plot_style + dir + PLOT_STYLE_COUNT) % PLOT_STYLE_COUNT;
		break;
	case ROW_COLOR:
		a->set.color = !a->set.color;
		theme_init(&a->th, a->set.color);
		break;
	}
}

static int settings_key(app *a, void *state, int action, int ch)
{
	(void)ch;
	struct settings_state *s = state;
	switch (action) {
	case KEYS_UP: s->sel = (s->sel + N_ROWS - 1) % N_ROWS; break;
	case KEYS_DOWN: s->sel = (s->sel + 1) % N_ROWS; break;
	case KEYS_FIRST: s->sel = 0; break;
	case KEYS_LAST: s->sel = N_ROWS - 1; break;
	case KEYS_VALUE_UP: change(a, s->sel, 1); break;
	case KEYS_VALUE_DOWN: change(a, s->sel, -1); break;
	case KEYS_SETTINGS: app_pop(a); return 1;
	default: return 0;
	}
	app_dirty(a);
	return 1;
}

const app_screen screen_settings = {
	.title = "Settings",
	.keys = KEYS_CTX_SETTINGS | KEYS_CTX_LIST,
	.state_size = sizeof(struct settings_state),
	.enter = settings_enter,
	.draw = settings_draw,
	.key = settings_key,
};
