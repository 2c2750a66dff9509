/* SPDX-License-Identifier: MIT */
/* swinglab io: a live session's swings into the history as they are found
 * (see history.h, history_live_*): a thin layer over history_add that
 * keeps the handle and the session's identity between swings. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/history.h"

struct history_live {
	char db[4096];          /* "" : the default path, looked up at open */
	char file[4096];        /* the session file */
	history *h;             /* NULL until opened */
	int have_src;
	history_source src;
};

history_live *history_live_new(const char *db_path, const char *session_file)
{
	history_live *hl = calloc(1, sizeof *hl);
	if (!hl)
		return NULL;
	snprintf(hl->db, sizeof hl->db, "%s", db_path ? db_path : "");
	snprintf(hl->file, sizeof hl->file, "%s", session_file);
	return hl;
}

/* The handle and the identity, whichever is missing. Returns 0 or -1. */
static int live_ready(history_live *hl, char *err, size_t errlen)
{
	if (!hl->have_src) {
		if (history_source_read(hl->file, &hl->src, err, errlen) < 0)
			return -1;
		if (!hl->src.session[0]) {
			snprintf(err, errlen, "%s: no session id in its header", hl->file);
			history_source_clear(&hl->src);
			return -1;
		}
		/* The file grows: its content hash would change at every swing.
		 * A fixed text per session stands for it (history.h). */
		snprintf(hl->src.hash, sizeof hl->src.hash, "%.16s", hl->src.session);
		hl->have_src = 1;
	}
	if (!hl->h) {
		char path[4096];
		if (hl->db[0])
			snprintf(path, sizeof path, "%s", hl->db);
		else if (history_default_path(path, sizeof path) < 0) {
			snprintf(err, errlen, "no history path: set SWINGLAB_HISTORY or HOME");
			return -1;
		}
		if (history_open(path, &hl->h, err, errlen) < 0) {
			hl->h = NULL;
			return -1;
		}
	}
	return 0;
}

int history_live_add(history_live *hl, const swl_swing_metrics *sw, const char *club, double club_length_m,
		     char *err, size_t errlen)
{
	if (!hl) {
		snprintf(err, errlen, "no history for this session");
		return -1;
	}
	if (live_ready(hl, err, errlen) < 0)
		return -1;
	/* The club in use now, for this swing: a club changed in the
	 * settings during the session is the club of the swings after it. */
	history_add_opts o = {.club = club && club[0] ? club : NULL, .club_length_m = club_length_m};
	if (history_add(hl->h, &hl->src, sw, 1, &o, NULL, err, errlen) < 0) {
		/* Open again at the next swing: the file may be back by then. */
		history_close(hl->h);
		hl->h = NULL;
		return -1;
	}
	return 0;
}

void history_live_free(history_live *hl)
{
	if (!hl)
		return;
	history_close(hl->h);
	if (hl->have_src)
		history_source_clear(&hl->src);
	free(hl);
}
