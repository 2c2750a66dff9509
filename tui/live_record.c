/* SPDX-License-Identifier: MIT */
/* swinglab tui: the live view's session file (see live_swing.h): opened
 * at the first sample, every node declared once described (again when
 * its rate is known, over several ports), a club changed mid-session. */
#include <config.h>

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "io/liverec.h"
#include "io/xdg.h"
#include "tui/live_history.h"
#include "tui/live_swing.h"

/* Open the session file in the user's folder, at the first sample, so that
 * its header note can say which wall-clock time t_s 0 is (t0_unix), as
 * record's does. */
void live_record_open(app *a, struct live_view *s, double t0_unix)
{
	char stamp[32];
	time_t now = time(NULL);
	struct tm tm;
	localtime_r(&now, &tm);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	if (!a->opt.out_dir) {
		snprintf(s->werr, sizeof s->werr, "no user folder: not recording");
		return;
	}
	char dir[900];
	snprintf(dir, sizeof dir, "%s", a->opt.out_dir);
	xdg_make_dirs(dir);
	/* The demo's sessions are named apart: a golfer's history is made of
	 * real ones. */
	snprintf(s->file, sizeof s->file, "%s/%s-%s.swrec", dir, s->demo_rec ? "demo" : "live", stamp);
	swl_session ses;
	swl_session_init(&ses);
	ses.rate_hz = s->known_rate;
	ses.handedness = live_swing_handedness(a, s);
	live_swing_club(a, s, ses.club, sizeof ses.club, &ses.club_length_m);
	char err[RECORDING_MSG_LEN], note[LIVEREC_NOTE_LEN];
	liverec_note(note, sizeof note, s->demo_rec ? s->title : s->port, t0_unix);
	/* The session's own identity, by which the history finds it however
	 * the file is copied or renamed (liverec_uuid). */
	char uuid[LIVEREC_UUID_LEN];
	liverec_uuid(uuid);
	recording_header_extra extra = {.session = uuid, .golfer = a->opt.golfer, .note = a->opt.note};
	if (recording_writer_open_extra(s->file, &ses, note, &extra, &s->w, err, sizeof err) != 0) {
		snprintf(s->werr, sizeof s->werr, "%s", err);
		s->w = NULL;
	}
	snprintf(s->club_written, sizeof s->club_written, "%s", ses.club);
	s->club_len_written = ses.club_length_m;
	live_history_start(s);
}

/* The golfer took another club in the settings during the session: the
 * file says so from now on ("# club_at"), the header keeping the first. */
void live_record_club_change(app *a, struct live_view *s)
{
	if (!s->w)
		return;
	char club[32];
	double len;
	live_swing_club(a, s, club, sizeof club, &len);
	if (strcmp(club, s->club_written) == 0 && len == s->club_len_written)
		return;
	if (recording_writer_club_at(s->w, s->t_last, club, len) == 0) {
		snprintf(s->club_written, sizeof s->club_written, "%s", club);
		s->club_len_written = len;
	}
}

/* The sample into the session file; its node declared (again) as soon
 * as its INFO is known: placement and ranges come with INFO, which may
 * follow the first samples. */
void live_record_sample(app *a, struct live_view *s, struct live_node *nd, const swl_sample *smp)
{
	/* Over several ports the nodes' rates differ: each node line says
	 * its own, once the node's clock has told it (declared again). */
	double rate = s->ps ? nd->rate : 0;
	swl_node_info ni;
	if (s->w && (!nd->declared || rate != nd->declared_rate) && live_swing_node_info(s, nd->id, &ni)) {
		swl_node_info_take_calibration(&ni, live_swing_calibration(a, s, nd->id));
		ni.rate_hz = rate;
		if (recording_writer_node(s->w, &ni) == 0) {
			nd->declared = 1;
			nd->declared_rate = rate;
		}
	}
	if (!s->w)
		return;
	if (recording_writer_add(s->w, smp) == 0) {
		s->written++;
	} else {
		snprintf(s->werr, sizeof s->werr, "%s", recording_writer_error(s->w));
		recording_writer_close(s->w);
		s->w = NULL;
	}
}
