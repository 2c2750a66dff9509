/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: each swing of a live session into the history as it is
 * found (io/history.h, history_live_*), with the club in use at that
 * moment. One call where the live view learns of a completed swing, so
 * that the call moves with that place. A history that cannot be opened
 * or written is a line in the status bar, never a stop.
 */
#ifndef SWL_TUI_LIVE_HISTORY_H
#define SWL_TUI_LIVE_HISTORY_H

#include "tui/live_swing.h"

/* Start storing the session whose file s->file was just opened (not the
 * demo's: its swings are never stored, shared/spec/cli.md). */
void live_history_start(struct live_view *s);

/* Store swing m (the card just computed) of the live session, if it is
 * stored. Blocks for the database, at most its busy timeout. */
void live_history_swing(app *a, struct live_view *s, const swl_swing_metrics *m);

/* Close the session's link (at leave). */
void live_history_stop(struct live_view *s);

#endif
