/*
 * swinglab tui: the replay screen. A recording is loaded whole
 * (io/recording.h), split per node into time and channel arrays, and shown
 * as one plot panel per node (angular speed, specific force or magnetic
 * field magnitude) around a cursor that plays at 0.1x..8x, steps sample by
 * sample and jumps between the events written in the file (and in its
 * .truth sibling, marked as truth). A timeline shows the whole recording.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/recording.h"
#include "tui/app.h"
#include "tui/keys.h"

#define REPLAY_PANELS 4
#define REPLAY_MAX_EVENTS 512
#define RAD2DEG (180.0 / M_PI)

enum channel { CH_GYRO = 0, CH_ACC, CH_MAG, CH_COUNT };

static const char *const channel_name[CH_COUNT] = {"angular speed", "specific force", "magnetic field"};

struct node_data {
	int id, placement;
	size_t n;
	double *t;
	double *v[CH_COUNT];    /* magnitudes: rad/s, m/s^2, uT (nan: missing) */
	size_t *idx;            /* index of each sample in rec->samples */
	double vmin[CH_COUNT], vmax[CH_COUNT]; /* finite range over the recording */
};

struct event {
	double t;
	char name[40];
	int truth;              /* from the .truth sibling */
};

struct replay_state {
	recording *rec;
	char name[128];
	int n_nodes;
	struct node_data node[SWL_MAX_NODES];
	struct event ev[REPLAY_MAX_EVENTS];
	int n_ev;
	double t_first, t_last;
	double cur;             /* cursor time, s */
	int playing;
	double speed;
	double last_tick;
	double window;          /* plot width, s */
	int channel;
	int readout;            /* node index of the readout line */
	char right[160];
};

static const double speeds[] = {0.1, 0.25, 0.5, 1, 2, 4, 8};
#define N_SPEEDS (int)(sizeof speeds / sizeof speeds[0])
static const double windows[] = {0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256};
#define N_WINDOWS (int)(sizeof windows / sizeof windows[0])

static void free_nodes(struct replay_state *r)
{
	for (int i = 0; i < r->n_nodes; i++) {
		free(r->node[i].t);
		for (int c = 0; c < CH_COUNT; c++)
			free(r->node[i].v[c]);
		free(r->node[i].idx);
	}
	memset(r->node, 0, sizeof r->node);
	r->n_nodes = 0;
}

static double norm3(const double v[3])
{
	return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static int split_nodes(struct replay_state *r)
{
	const recording *rec = r->rec;
	size_t count[SWL_MAX_NODES] = {0};
	r->n_nodes = rec->session.n_nodes;
	for (size_t i = 0; i < rec->n_samples; i++) {
		int k = swl_session_node_index(&rec->session, rec->samples[i].node);
		if (k >= 0)
			count[k]++;
	}
	for (int k = 0; k < r->n_nodes; k++) {
		struct node_data *nd = &r->node[k];
		nd->id = rec->session.nodes[k].id;
		nd->placement = rec->session.nodes[k].placement;
		size_t n = count[k] ? count[k] : 1;
		nd->t = malloc(n * sizeof *nd->t);
		nd->idx = malloc(n * sizeof *nd->idx);
		for (int c = 0; c < CH_COUNT; c++)
			nd->v[c] = malloc(n * sizeof *nd->v[c]);
		if (!nd->t || !nd->idx || !nd->v[0] || !nd->v[1] || !nd->v[2])
			return -1;
		for (int c = 0; c < CH_COUNT; c++) {
			nd->vmin[c] = INFINITY;
			nd->vmax[c] = -INFINITY;
		}
	}
	for (size_t i = 0; i < rec->n_samples; i++) {
		const swl_sample *s = &rec->samples[i];
		int k = swl_session_node_index(&rec->session, s->node);
		if (k < 0)
			continue;
		struct node_data *nd = &r->node[k];
		size_t j = nd->n++;
		nd->t[j] = s->t;
		nd->idx[j] = i;
		nd->v[CH_GYRO][j] = s->flags & SWL_FLAG_GYRO_MISSING ? NAN : norm3(s->gyro);
		nd->v[CH_ACC][j] = s->flags & SWL_FLAG_ACC_MISSING ? NAN : norm3(s->acc);
		nd->v[CH_MAG][j] = s->flags & SWL_FLAG_MAG_MISSING ? NAN : norm3(s->mag);
		for (int c = 0; c < CH_COUNT; c++) {
			double v = nd->v[c][j];
			if (!isfinite(v))
				continue;
			if (v > nd->vmax[c])
				nd->vmax[c] = v;
			if (v < nd->vmin[c])
				nd->vmin[c] = v;
		}
	}
	for (int k = 0; k < r->n_nodes; k++)
		for (int c = 0; c < CH_COUNT; c++)
			if (!(r->node[k].vmax[c] >= r->node[k].vmin[c]))
				r->node[k].vmin[c] = r->node[k].vmax[c] = 0; /* no data */
	return 0;
}

static void add_event(struct replay_state *r, double t, const char *name, int from_truth)
{
	if (r->n_ev >= REPLAY_MAX_EVENTS || !isfinite(t))
		return;
	struct event *e = &r->ev[r->n_ev++];
	e->t = t;
	e->truth = from_truth;
	snprintf(e->name, sizeof e->name, "%s", name);
}

static int cmp_event(const void *pa, const void *pb)
{
	const struct event *a = pa, *b = pb;
	return (a->t > b->t) - (a->t < b->t);
}

/* Events of the .truth sibling (NAME.swrec -> NAME.truth), if there is one. */
static void load_truth_events(struct replay_state *r, const char *path)
{
	char tp[4096];
	size_t len = strlen(path);
	if (len < 6 || len + 1 > sizeof tp || strcmp(path + len - 6, ".swrec") != 0)
		return;
	snprintf(tp, sizeof tp, "%.*s.truth", (int)(len - 6), path);
	recording_reader *tr;
	char err[RECORDING_MSG_LEN];
	if (recording_open(tp, 1, &tr, err, sizeof err) != 0)
		return;
	/* Events come before the column line of a truth file, but the reader
	 * collects "# event" lines as it goes: read on until the first row. */
	double t, q[4];
	int node;
	(void)recording_next_truth(tr, &t, &node, q);
	const recording_event *ev;
	int n = recording_events(tr, &ev);
	for (int i = 0; i < n; i++)
		add_event(r, ev[i].t, ev[i].name, 1);
	recording_close(tr);
}

static void replay_leave(app *a, void *state)
{
	(void)a;
	struct replay_state *r = state;
	free_nodes(r);
	recording_free(r->rec);
	r->rec = NULL;
}

static int replay_enter(app *a, void *state, const void *arg)
{
	struct replay_state *r = state;
	const char *path = arg;
	char err[RECORDING_MSG_LEN];
	recording *rec = NULL;
	if (recording_load(path, &rec, err, sizeof err) != 0) {
		app_message(a, "%s", err);
		return -1;
	}
	if (rec->n_samples == 0) {
		app_message(a, "%s: no samples", path);
		recording_free(rec);
		return -1;
	}
	memset(r, 0, sizeof *r);
	r->rec = rec;
	const char *base = strrchr(path, '/');
	snprintf(r->name, sizeof r->name, "%s", base ? base + 1 : path);
	if (split_nodes(r) != 0) {
		replay_leave(a, r);
		app_message(a, "%s: out of memory", path);
		return -1;
	}
	for (int i = 0; i < rec->n_events; i++)
		add_event(r, rec->events[i].t, rec->events[i].name, 0);
	load_truth_events(r, path);
	qsort(r->ev, (size_t)r->n_ev, sizeof r->ev[0], cmp_event);
	r->t_first = rec->samples[0].t;
	r->t_last = rec->samples[rec->n_samples - 1].t;
	r->cur = r->t_first;
	r->speed = a->opt.speed > 0 ? a->opt.speed : 1.0;
	r->window = 4;
	if (r->t_last - r->t_first < r->window)
		r->window = windows[0];
	for (int i = 0; i < N_WINDOWS && windows[i] < r->t_last - r->t_first; i++)
		if (windows[i] <= 4)
			r->window = windows[i];
	if (rec->stats.bad_lines > 0)
		app_message(a, "%ld bad line%s skipped; first: %s", rec->stats.bad_lines,
			    rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
	return 0;
}

/* Last sample index of node nd with t <= cur, or -1. */
static long node_at(const struct node_data *nd, double cur)
{
	size_t lo = 0, hi = nd->n;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (nd->t[mid] <= cur)
			lo = mid + 1;
		else
			hi = mid;
	}
	return (long)lo - 1;
}

/* The first sample time after (dir > 0) or before (dir < 0) cur. */
static double step_time(const struct replay_state *r, double cur, int dir)
{
	const recording *rec = r->rec;
	size_t lo = 0, hi = rec->n_samples;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (rec->samples[mid].t <= cur)
			lo = mid + 1;
		else
			hi = mid;
	}
	/* lo: first sample with t > cur. */
	if (dir > 0)
		return lo < rec->n_samples ? rec->samples[lo].t : r->t_last;
	size_t i = lo;
	while (i > 0 && rec->samples[i - 1].t >= cur)
		i--;
	return i > 0 ? rec->samples[i - 1].t : r->t_first;
}

static double unit_scale(const app *a, int channel)
{
	return channel == CH_GYRO && a->set.angle_unit == APP_DEG ? RAD2DEG : 1.0;
}

static const char *unit_name(const app *a, int channel)
{
	switch (channel) {
	case CH_GYRO: return a->set.angle_unit == APP_DEG ? "deg/s" : "rad/s";
	case CH_ACC: return "m/s^2";
	default: return "uT";
	}
}

/* The event at the cursor (within half a sample period), or NULL. */
static const struct event *event_at(const struct replay_state *r)
{
	double tol = r->rec->session.rate_hz > 0 ? 0.5 / r->rec->session.rate_hz : 1e-6;
	for (int i = 0; i < r->n_ev; i++)
		if (fabs(r->ev[i].t - r->cur) <= tol)
			return &r->ev[i];
	return NULL;
}

static void draw_panel(app *a, struct replay_state *r, plot_grid *g, plot_rect pr, int k,
		       double t0, double t1)
{
	const struct node_data *nd = &r->node[k];
	const int label_w = 9;
	double sc = unit_scale(a, r->channel);
	double lo, hi;
	/* Angular speed from zero; force and field over their own range, so
	 * that gravity or the earth's field does not flatten the trace. */
	plot_nice_range(r->channel == CH_GYRO ? 0 : nd->vmin[r->channel] * sc,
			nd->vmax[r->channel] * sc, &lo, &hi);
	plot_axes ax = {{pr.x + label_w, pr.y + 1, pr.w - label_w, pr.h - 1}, t0, t1, lo, hi};
	if (ax.r.h < 1 || ax.r.w < 4)
		return;
	int role = THEME_TRACE1 + k % 4;
	long i = node_at(nd, r->cur);
	char val[48] = "";
	if (i >= 0 && isfinite(nd->v[r->channel][i]))
		snprintf(val, sizeof val, "%.1f %s", nd->v[r->channel][i] * sc, unit_name(a, r->channel));
	else
		snprintf(val, sizeof val, "--");
	app_printf(g, pr.x, pr.y, pr.w, role, "node %d %-12s |%s|  now %s  peak %.1f", nd->id,
		   swl_placement_name(nd->placement), channel_name[r->channel], val,
		   nd->vmax[r->channel] * sc);
	app_printf(g, pr.x, ax.r.y, label_w - 1, THEME_DIM, "%7.4g", hi);
	app_printf(g, pr.x, ax.r.y + ax.r.h - 1, label_w - 1, THEME_DIM, "%7.4g", lo);
	/* The trace in display units: scale a window's worth on the fly. */
	size_t i0 = 0, i1 = nd->n;
	long a0 = node_at(nd, t0);
	long a1 = node_at(nd, t1);
	i0 = a0 > 0 ? (size_t)a0 : 0;
	i1 = a1 >= 0 ? (size_t)a1 + 1 : 0;
	if (i1 > i0) {
		if (sc == 1.0) {
			plot_trace(g, &ax, nd->t + i0, nd->v[r->channel] + i0, i1 - i0, role);
		} else {
			/* Scaling changes the axes, not the data: map the range back. */
			plot_axes raw = ax;
			raw.ymin = lo / sc;
			raw.ymax = hi / sc;
			plot_trace(g, &raw, nd->t + i0, nd->v[r->channel] + i0, i1 - i0, role);
		}
	}
	for (int e = 0; e < r->n_ev; e++)
		plot_vline(g, &ax, r->ev[e].t, THEME_MARK);
	plot_vline(g, &ax, r->cur, THEME_CURSOR);
}

static void replay_draw(app *a, void *state, plot_grid *g)
{
	struct replay_state *r = state;
	const recording *rec = r->rec;
	int W = g->w, H = g->h;
	double dur = r->t_last - r->t_first;
	app_printf(g, 1, 1, W - 2, THEME_HEADING, "%s", r->name);
	app_printf(g, 1 + (int)strlen(r->name) + 2, 1, W - (int)strlen(r->name) - 4, THEME_DIM,
		   "%.6g Hz, %d node%s, %.3f s, %zu samples, bad %ld, missing %ld, saturated %ld",
		   rec->session.rate_hz, r->n_nodes, r->n_nodes == 1 ? "" : "s", dur, rec->n_samples,
		   rec->stats.bad_lines, rec->stats.missing_samples, rec->stats.saturated_samples);
	/* Cursor line. */
	const struct event *ev = event_at(r);
	int x = app_printf(g, 1, 2, 0, THEME_NORMAL, "t %8.3f s of %.3f s", r->cur - r->t_first, dur);
	x += 3;
	x += app_printf(g, x, 2, 0, r->playing ? THEME_GOOD : THEME_WARN, "%s %.2gx",
			r->playing ? "playing" : "paused", r->speed) + 3;
	x += app_printf(g, x, 2, 0, THEME_DIM, "window %.3g s", r->window) + 3;
	if (ev)
		app_printf(g, x, 2, 0, THEME_MARK, "event: %s%s", ev->name, ev->truth ? " (truth)" : "");
	/* Plot panels, one per node. */
	double t0 = r->cur - 0.75 * r->window, t1;
	if (t0 > r->t_last - r->window)
		t0 = r->t_last - r->window;
	if (t0 < r->t_first)
		t0 = r->t_first;
	t1 = t0 + r->window;
	int np = r->n_nodes < REPLAY_PANELS ? r->n_nodes : REPLAY_PANELS;
	plot_rect area = {1, 3, W - 2, H - 3 - 4};
	plot_rect panels[REPLAY_PANELS];
	np = plot_layout_rows(area, np, 0, panels);
	for (int k = 0; k < np; k++)
		draw_panel(a, r, g, panels[k], k, t0, t1);
	int axis_y = H - 4;
	app_printf(g, 10, axis_y, 0, THEME_DIM, "%.3f s", t0 - r->t_first);
	char rt[32];
	int n = snprintf(rt, sizeof rt, "%.3f s", t1 - r->t_first);
	plot_text(g, W - 1 - n, axis_y, 0, rt, THEME_DIM);
	if (r->n_nodes > REPLAY_PANELS)
		app_printf(g, W / 2 - 10, axis_y, 0, THEME_DIM, "(%d more nodes)", r->n_nodes - REPLAY_PANELS);
	/* Timeline of the whole recording with its events. */
	double marks[REPLAY_MAX_EVENTS];
	for (int e = 0; e < r->n_ev; e++)
		marks[e] = r->ev[e].t;
	plot_text(g, 1, H - 3, 0, "all", THEME_DIM);
	plot_timeline(g, 5, H - 3, W - 6, r->t_first, r->t_last > r->t_first ? r->t_last : r->t_first + 1,
		      marks, r->n_ev, g->style == PLOT_ASCII ? '^' : 0x25b2u, THEME_MARK, r->cur,
		      THEME_CURSOR, THEME_DIM);
	/* Readout of one node at the cursor. */
	const struct node_data *nd = &r->node[r->readout];
	long i = node_at(nd, r->cur);
	if (i >= 0) {
		const swl_sample *s = &rec->samples[nd->idx[i]];
		double sc = a->set.angle_unit == APP_DEG ? RAD2DEG : 1.0;
		int rx = app_printf(g, 1, H - 2, 0, THEME_HEADING, "node %d", nd->id) + 2;
		rx += app_printf(g, rx, H - 2, 0, THEME_NORMAL,
				 "acc %7.2f %7.2f %7.2f m/s^2  gyro %7.1f %7.1f %7.1f %s", s->acc[0],
				 s->acc[1], s->acc[2], s->gyro[0] * sc, s->gyro[1] * sc, s->gyro[2] * sc,
				 unit_name(a, CH_GYRO)) + 2;
		if (s->flags & SWL_FLAG_SAT_ANY)
			rx += app_printf(g, rx, H - 2, 0, THEME_WARN, "SATURATED") + 2;
		if (s->flags & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING))
			app_printf(g, rx, H - 2, 0, THEME_WARN, "MISSING");
	}
	app_fill_row(g, H - 1, THEME_STATUS);
	x = 1;
	x = app_hint(g, x, H - 1, "Space", "play");
	x = app_hint(g, x, H - 1, "Left/Right", "step");
	x = app_hint(g, x, H - 1, "n/p", "event");
	x = app_hint(g, x, H - 1, "+/-", "speed");
	x = app_hint(g, x, H - 1, "z/Z", "zoom");
	x = app_hint(g, x, H - 1, "c", "channel");
	app_hint(g, x, H - 1, "q", "back");
}

static void seek(struct replay_state *r, double t)
{
	if (t < r->t_first)
		t = r->t_first;
	if (t > r->t_last)
		t = r->t_last;
	r->cur = t;
}

static void set_playing(app *a, struct replay_state *r, int on)
{
	if (on && r->cur >= r->t_last)
		r->cur = r->t_first;
	r->playing = on;
	r->last_tick = app_now();
	app_want_ticks(a, on);
}

static int replay_key(app *a, void *state, int action, int ch)
{
	(void)ch;
	struct replay_state *r = state;
	int k;
	switch (action) {
	case KEYS_PLAY:
		set_playing(a, r, !r->playing);
		break;
	case KEYS_STEP_FWD:
		set_playing(a, r, 0);
		seek(r, step_time(r, r->cur, 1));
		break;
	case KEYS_STEP_BACK:
		set_playing(a, r, 0);
		seek(r, step_time(r, r->cur, -1));
		break;
	case KEYS_JUMP_FWD:
		seek(r, r->cur + 1.0);
		break;
	case KEYS_JUMP_BACK:
		seek(r, r->cur - 1.0);
		break;
	case KEYS_FASTER:
	case KEYS_SLOWER:
		for (k = 0; k < N_SPEEDS - 1 && speeds[k] < r->speed - 1e-9; k++)
			;
		if (action == KEYS_FASTER)
			k = speeds[k] > r->speed + 1e-9 ? k : k + 1;
		else
			k = k - 1;
		r->speed = speeds[k < 0 ? 0 : k >= N_SPEEDS ? N_SPEEDS - 1 : k];
		break;
	case KEYS_NEXT_EVENT:
	case KEYS_PREV_EVENT: {
		int found = -1;
		for (int e = 0; e < r->n_ev; e++) {
			if (action == KEYS_NEXT_EVENT && r->ev[e].t > r->cur + 1e-9) {
				found = e;
				break;
			}
			if (action == KEYS_PREV_EVENT && r->ev[e].t < r->cur - 1e-9)
				found = e;
		}
		if (found < 0) {
			app_message(a, r->n_ev ? "no %s event" : "this recording has no events",
				    action == KEYS_NEXT_EVENT ? "later" : "earlier");
			break;
		}
		set_playing(a, r, 0);
		seek(r, r->ev[found].t);
		break;
	}
	case KEYS_START_OF:
		seek(r, r->t_first);
		break;
	case KEYS_END_OF:
		seek(r, r->t_last);
		break;
	case KEYS_ZOOM_IN:
	case KEYS_ZOOM_OUT:
		for (k = 0; k < N_WINDOWS - 1 && windows[k] < r->window - 1e-9; k++)
			;
		k += action == KEYS_ZOOM_OUT ? 1 : -1;
		if (k < 0)
			k = 0;
		if (k >= N_WINDOWS)
			k = N_WINDOWS - 1;
		r->window = windows[k];
		break;
	case KEYS_CHANNEL:
		r->channel = (r->channel + 1) % CH_COUNT;
		break;
	case KEYS_NEXT_NODE:
		r->readout = (r->readout + 1) % (r->n_nodes > 0 ? r->n_nodes : 1);
		break;
	default:
		return 0;
	}
	app_dirty(a);
	return 1;
}

static void replay_tick(app *a, void *state, double now)
{
	struct replay_state *r = state;
	if (!r->playing)
		return;
	double dt = now - r->last_tick;
	r->last_tick = now;
	/* After a pause of the loop (help on top, a stopped terminal) go on
	 * from where we were instead of jumping. */
	if (dt > 0.25)
		dt = 0.25;
	if (dt > 0) {
		seek(r, r->cur + dt * r->speed);
		app_dirty(a);
	}
	if (r->cur >= r->t_last)
		set_playing(a, r, 0);
}

static const char *replay_title_right(app *a, void *state)
{
	(void)a;
	struct replay_state *r = state;
	snprintf(r->right, sizeof r->right, "%s", r->name);
	return r->right;
}

const app_screen screen_replay = {
	.title = "Replay",
	.keys = KEYS_CTX_REPLAY,
	.state_size = sizeof(struct replay_state),
	.enter = replay_enter,
	.leave = replay_leave,
	.draw = replay_draw,
	.key = replay_key,
	.tick = replay_tick,
	.title_right = replay_title_right,
};
