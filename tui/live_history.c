/* SPDX-License-Identifier: MIT */
/* swinglab tui: a live session's swings into the history (see
 * live_history.h). */
#include <config.h>

#include <stdio.h>

#include "io/history.h"
#include "tui/live_history.h"

void live_history_start(struct live_view *s)
{
	if (s->demo_rec || !s->w || s->hist)
		return;
	s->hist = history_live_new(NULL, s->file);
}

void live_history_swing(app *a, struct live_view *s, const swl_swing_metrics *m)
{
	if (!s->hist)
		return;
	/* The header the history reads the session's identity from must be
	 * on disk (the first swing only needs it). */
	if (s->w)
		recording_writer_flush(s->w);
	char club[32], err[HISTORY_MSG_LEN];
	double len;
	live_swing_club(a, s, club, sizeof club, &len);
	if (history_live_add(s->hist, m, club, len, err, sizeof err) < 0)
		app_message(a, "history: %s", err);
}

void live_history_stop(struct live_view *s)
{
	history_live_free(s->hist);
	s->hist = NULL;
}
