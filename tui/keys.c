/* SPDX-License-Identifier: MIT */
/* swinglab tui: the one key-binding table (see keys.h). */
#include <config.h>

#include <curses.h>
#include <stdio.h>
#include <string.h>

#include "tui/keys.h"

#define G KEYS_CTX_GLOBAL
#define L KEYS_CTX_LIST
#define ST KEYS_CTX_START
#define R KEYS_CTX_REPLAY
#define SE KEYS_CTX_SETTINGS
#define C KEYS_CTX_CONFIRM
#define SI KEYS_CTX_SIMULATE
#define LV KEYS_CTX_LIVE

/* Screen rows first, then shared lists, then global keys: keys_lookup
 * takes the first match, so a screen may rebind a global key. */
static const keys_binding table[] = {
	{'y', "y", C, KEYS_YES, "yes"},
	{'\n', "Enter", C, KEYS_YES, "yes"},
	{'n', "n", C, KEYS_NO, "no"},
	{27, "Esc", C, KEYS_NO, "no"},
	{'q', "q", C, KEYS_NO, "no"},
	{'x', "x", SI, KEYS_CANCEL, "cancel a running sweep or tuning"},

	{'r', "r", ST, KEYS_RESCAN, "look for ports and recordings again"},
	{' ', "Space", ST, KEYS_MARK, "pick the port (again: unpick) for a session of several; Enter opens them"},

	{' ', "Space", R, KEYS_PLAY, "play / pause"},
	{KEY_RIGHT, "Right", R, KEYS_STEP_FWD, "one sample forward (pauses)"},
	{'l', "l", R, KEYS_STEP_FWD, "one sample forward (pauses)"},
	{KEY_LEFT, "Left", R, KEYS_STEP_BACK, "one sample back (pauses)"},
	{'h', "h", R, KEYS_STEP_BACK, "one sample back (pauses)"},
	{KEY_NPAGE, "PgDn", R, KEYS_JUMP_FWD, "one second forward"},
	{KEY_PPAGE, "PgUp", R, KEYS_JUMP_BACK, "one second back"},
	{'+', "+", R, KEYS_FASTER, "play faster (up to 8x)"},
	{']', "]", R, KEYS_FASTER, "play faster (up to 8x)"},
	{'-', "-", R, KEYS_SLOWER, "play slower (down to 0.1x)"},
	{'[', "[", R, KEYS_SLOWER, "play slower (down to 0.1x)"},
	{'n', "n", R, KEYS_NEXT_EVENT, "jump to the next event"},
	{'p', "p", R, KEYS_PREV_EVENT, "jump to the previous event"},
	{'>', ">", R, KEYS_NEXT_SWING, "jump to the next swing's impact"},
	{'.', ".", R, KEYS_NEXT_SWING, "jump to the next swing's impact"},
	{'<', "<", R, KEYS_PREV_SWING, "jump to the previous swing's impact"},
	{',', ",", R, KEYS_PREV_SWING, "jump to the previous swing's impact"},
	{'m', "m", R, KEYS_COMPARE, "keep this swing; others show it overlaid at impact"},
	{'v', "v", R, KEYS_SUMMARY, "session summary: mean, spread, trend per metric"},
	{'a', "a", R, KEYS_HISTORY_ADD, "add this recording's swings to the history"},
	{KEY_HOME, "Home", R, KEYS_START_OF, "go to the start"},
	{KEY_END, "End", R, KEYS_END_OF, "go to the end"},
	{'z', "z", R, KEYS_ZOOM_IN, "shorter plot window (zoom in)"},
	{'Z', "Z", R, KEYS_ZOOM_OUT, "longer plot window (zoom out)"},
	{'c', "c", R, KEYS_CHANNEL, "plot angular speed / acceleration / field"},
	{'\t', "Tab", R, KEYS_NEXT_NODE, "next node in the readout"},

	{'\t', "Tab", LV, KEYS_NEXT_NODE, "plot the next nodes (more nodes than plots)"},
	{'b', "b", LV, KEYS_BELL_TOGGLE, "bell at impact and flash when a check fails, on/off"},
	{'z', "z", LV, KEYS_ZOOM_IN, "shorter plot window"},
	{'Z', "Z", LV, KEYS_ZOOM_OUT, "longer plot window"},
	{'q', "q", LV, KEYS_QUIT, "stop recording (asks first) and go back"},
	{27, "Esc", LV, KEYS_QUIT, "stop recording (asks first) and go back"},

	{'r', "r", SI, KEYS_RUN, "run the model with the values of the form"},
	{KEY_F(5), "F5", SI, KEYS_RUN, "run the model with the values of the form"},
	{'w', "w", SI, KEYS_SWEEP, "release model: sweep the shoulder torque (x cancels)"},
	{'t', "t", SI, KEYS_TUNE, "robot: tune omega, Ke, Kh, start posture for the target (x cancels)"},
	{'e', "e", SI, KEYS_EXPORT, "export the last run as CSV to the user's folder"},
	{'d', "d", SI, KEYS_DEFAULTS, "restore the default values (the thesis' tables)"},
	{KEY_RIGHT, "Right", SI, KEYS_VALUE_UP, "next value / one step up"},
	{'l', "l", SI, KEYS_VALUE_UP, "next value / one step up"},
	{KEY_LEFT, "Left", SI, KEYS_VALUE_DOWN, "previous value / one step down"},
	{'h', "h", SI, KEYS_VALUE_DOWN, "previous value / one step down"},
	{'\n', "Enter", SI, KEYS_OPEN, "type a value (digits also start typing)"},

	{KEY_RIGHT, "Right", SE, KEYS_VALUE_UP, "next value"},
	{'l', "l", SE, KEYS_VALUE_UP, "next value"},
	{'\n', "Enter", SE, KEYS_VALUE_UP, "next value; on the club length: type it (digits too)"},
	{' ', "Space", SE, KEYS_VALUE_UP, "next value"},
	{KEY_LEFT, "Left", SE, KEYS_VALUE_DOWN, "previous value"},
	{'h', "h", SE, KEYS_VALUE_DOWN, "previous value"},

	{KEY_UP, "Up", L, KEYS_UP, "move up"},
	{'k', "k", L, KEYS_UP, "move up"},
	{KEY_DOWN, "Down", L, KEYS_DOWN, "move down"},
	{'j', "j", L, KEYS_DOWN, "move down"},
	{KEY_PPAGE, "PgUp", L, KEYS_PAGE_UP, "page up"},
	{KEY_NPAGE, "PgDn", L, KEYS_PAGE_DOWN, "page down"},
	{KEY_HOME, "Home", L, KEYS_FIRST, "first item"},
	{'g', "g", L, KEYS_FIRST, "first item"},
	{KEY_END, "End", L, KEYS_LAST, "last item"},
	{'G', "G", L, KEYS_LAST, "last item"},
	{'\n', "Enter", L, KEYS_OPEN, "open the selected item"},
	{KEY_ENTER, "Enter", L, KEYS_OPEN, "open the selected item"},
	{KEY_RIGHT, "Right", L, KEYS_OPEN, "open the selected item"},

	{'?', "?", G, KEYS_HELP, "this help"},
	{KEY_F(1), "F1", G, KEYS_HELP, "this help"},
	{'o', "o", G, KEYS_SETTINGS, "settings: level, handedness, club, units, plots, colours"},
	{KEY_F(2), "F2", G, KEYS_SETTINGS, "settings: level, handedness, club, units, plots, colours"},
	{'q', "q", G, KEYS_QUIT, "back; quit from the start screen"},
	{27, "Esc", G, KEYS_QUIT, "back; quit from the start screen"},
	{12, "Ctrl-L", G, KEYS_REDRAW, "redraw the screen"},
};

#define N_KEYS ((int)(sizeof table / sizeof table[0]))

int keys_lookup(unsigned ctx_mask, int key)
{
	for (int i = 0; i < N_KEYS; i++)
		if (table[i].key == key && (table[i].ctx & ctx_mask))
			return table[i].action;
	return KEYS_NONE;
}

const keys_binding *keys_get(int i)
{
	return i >= 0 && i < N_KEYS ? &table[i] : NULL;
}

const char *keys_help_of(unsigned ctx, int action)
{
	for (int i = 0; i < N_KEYS; i++)
		if (table[i].action == action && (table[i].ctx & ctx))
			return table[i].help;
	return NULL;
}

char *keys_names(unsigned ctx, int action, char *buf, int len)
{
	int o = 0;
	buf[0] = '\0';
	for (int i = 0; i < N_KEYS; i++) {
		if (table[i].action != action || !(table[i].ctx & ctx))
			continue;
		/* Two codes may share a name (Enter): list it once. */
		int dup = 0;
		for (int j = 0; j < i; j++)
			if (table[j].action == action && (table[j].ctx & ctx) &&
			    strcmp(table[j].name, table[i].name) == 0)
				dup = 1;
		if (dup)
			continue;
		int k = snprintf(buf + o, (size_t)(len - o), "%s%s", o ? " " : "", table[i].name);
		if (k < 0 || k >= len - o)
			break;
		o += k;
	}
	return buf;
}

const char *keys_context_name(unsigned ctx)
{
	switch (ctx) {
	case KEYS_CTX_GLOBAL: return "Everywhere";
	case KEYS_CTX_LIST: return "Lists";
	case KEYS_CTX_START: return "Start";
	case KEYS_CTX_REPLAY: return "Replay";
	case KEYS_CTX_SETTINGS: return "Settings";
	case KEYS_CTX_HELP: return "Help";
	case KEYS_CTX_CONFIRM: return "Questions";
	case KEYS_CTX_SIMULATE: return "Simulate";
	case KEYS_CTX_LIVE: return "Live";
	default: return "?";
	}
}
