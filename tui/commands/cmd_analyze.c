/* SPDX-License-Identifier: MIT */
/* swinglab analyze FILE [--json]: the swings of a recording, their events
 * and metrics (shared/spec/cli.md); a thin call into core/analysis. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/swing/analysis.h"
#include "core/base/error.h"
#include "io/recording.h"
#include "io/recording_analysis.h"
#include "tui/commands/commands.h"
#include "tui/commands/json.h"
#include "tui/cmdtable.h"


static const char *const analyze_levels[] = {"tour", "mid", "novice", NULL};

static const cmdtable_opt analyze_opts[] = {
	{CT_FLAG("--json", "one JSON object on stdout (keys: doc/json.md)")},
	{CT_CHOICE("--level", "LEVEL", analyze_levels, "mid", "bands of the checks")},
	{CT_FLAG("--no-mag", "fuse without magnetometers (relative heading)")},
	{CT_FLAG("--smooth", "offline forward-backward fusion (replay accuracy)")},
	{CT_DOUBLE("--club-length", "M", 0.5, 1.5, NULL, "m",
		   "club length for the head-speed estimate (default: the recording's club line, else 1.0)")},
	{CT_INT("--threads", "N", 1, 16, NULL, "", "fusion threads (default: one per core)")},
};

static int analyze_exec(const cmdtable_args *a);

const cmdtable_command cmd_analyze_table = {
	.name = "analyze",
	.synopsis = "FILE [OPTIONS]",
	.about = "Find the swings in a recording, their events (takeaway, top, impact,\n"
		 "finish) and metrics, checked against the textbook bands of a level;\n"
		 "and the gait phases of walking when leg nodes are present.\n",
	.opts = analyze_opts,
	.n_opts = CT_COUNT(analyze_opts),
	.min_args = 1,
	.max_args = 1,
	.exec = analyze_exec,
};

int cmd_analyze(int argc, char **argv)
{
	return cmdtable_run(&cmd_analyze_table, argc, argv);
}

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');
	return s ? s + 1 : path;
}

static void json_translation(json_out *j, const char *key, const swl_translation *t)
{
	if (t->placement == SWL_PLACE_UNKNOWN || !isfinite(t->sway_cm)) {
		json_null(j, key);
		return;
	}
	json_obj_begin(j, key);
	json_str(j, "node", swl_placement_name(t->placement));
	json_fixed(j, "sway_cm", t->sway_cm, 1);
	json_fixed(j, "lift_cm", t->lift_cm, 1);
	json_fixed(j, "at_impact_cm", t->at_impact_cm, 1);
	json_fixed(j, "expected_error_cm", t->error_cm, 1);
	json_fixed(j, "band_cm", t->band_cm, 1);
	if (t->flagged < 0)
		json_null(j, "flagged");
	else
		json_bool(j, "flagged", t->flagged);
	json_str(j, "note", "estimate: double-integrated acceleration, zero velocity at address and finish");
	json_obj_end(j);
}

/* The metrics of one block of a swing's JSON object, in the table's
 * order (core/swing/metric_table.h holds the keys and decimals). */
static void json_metrics(json_out *j, const swl_swing_metrics *m, int block)
{
	for (int k = 0; k < SWL_METRIC_COUNT; k++) {
		const swl_metric_desc *d = swl_metric_get(k);
		if (d->json_block == block)
			json_fixed(j, d->json_key, swl_metric_value(m, k), d->json_decimals);
	}
}

/* One swing of the "swings" array: events, metrics, sequence, hinge,
 * translations, the club speed and the checks (cli.md's order). */
static void json_swing(json_out *j, const swl_swing_metrics *m)
{
	json_obj_begin(j, NULL);
	json_obj_begin(j, "events");
	json_fixed(j, "address", m->ev.address, 4);
	json_fixed(j, "takeaway", m->ev.takeaway, 4);
	json_fixed(j, "top", m->ev.top, 4);
	json_fixed(j, "impact", m->ev.impact, 4);
	json_fixed(j, "finish", m->ev.finish, 4);
	json_obj_end(j);
	json_str(j, "impact_from", swl_impact_cue_name(m->ev.impact_from));
	json_fixed(j, "impact_confidence", m->ev.impact_confidence, 3);
	json_metrics(j, m, SWL_METRIC_JSON_TURNS);
	json_obj_begin(j, "peak_speed_dps");
	for (int k = 0; k < m->n_peaks; k++)
		json_fixed(j, swl_placement_name(m->peaks[k].placement), m->peaks[k].speed_dps, 1);
	json_obj_end(j);
	json_arr_begin(j, "peak_saturated");
	for (int k = 0; k < m->n_peaks; k++)
		if (m->peaks[k].saturated)
			json_str(j, NULL, swl_placement_name(m->peaks[k].placement));
	json_arr_end(j);
	json_arr_begin(j, "sequence");
	for (int k = 0; k < m->n_peaks; k++)
		json_str(j, NULL, swl_placement_name(m->peaks[k].placement));
	json_arr_end(j);
	json_arr_begin(j, "sequence_lags_s");
	for (int k = 0; k + 1 < m->n_peaks; k++)
		json_fixed(j, NULL, m->lag_s[k], 4);
	json_arr_end(j);
	json_arr_begin(j, "speed_gains");
	for (int k = 0; k + 1 < m->n_peaks; k++)
		json_fixed(j, NULL, m->gain[k], 3);
	json_arr_end(j);
	json_metrics(j, m, SWL_METRIC_JSON_HINGE);
	json_obj_begin(j, "translations");
	json_translation(j, "thigh", &m->thigh);
	json_translation(j, "wrist", &m->wrist);
	json_translation(j, "shoulder", &m->shoulder);
	json_obj_end(j);
	json_metrics(j, m, SWL_METRIC_JSON_SPEED);
	json_str(j, "club_speed_from", m->club_speed_from_hand ? "hand" : "arm");
	json_arr_begin(j, "checks");
	for (int k = 0; k < m->n_checks; k++) {
		const swl_check *c = &m->checks[k];
		json_obj_begin(j, NULL);
		json_str(j, "id", c->id);
		json_fixed(j, "value", c->value, 3);
		json_num(j, "target", c->target);
		json_num(j, "tolerance", c->tolerance);
		json_bool(j, "pass", c->pass);
		json_str(j, "unit", c->unit);
		json_str(j, "source", c->source);
		/* Added keys (readers ignore keys they do not know): the words
		 * the card shows, the verdict null inside the band. */
		const swl_check_words *w = swl_check_words_get(c->id);
		json_str(j, "label", w ? w->label : NULL);
		json_str(j, "verdict", c->pass ? NULL : swl_check_words_verdict(w, c->value, c->target, c->tolerance));
		json_obj_begin(j, "bands"); /* every level's band, whichever was chosen */
		for (int l = 0; l < SWL_LEVEL_COUNT; l++) {
			json_obj_begin(j, swl_level_name(l));
			json_num(j, "tolerance", c->tolerance_level[l]);
			json_bool(j, "pass", c->pass_level[l]);
			json_obj_end(j);
		}
		json_obj_end(j);
		json_obj_end(j);
	}
	json_arr_end(j);
	json_obj_end(j);
}

static void print_json(const char *path, const recording *rec, const swl_analysis *a, int level)
{
	json_out j;
	json_init(&j, stdout, 1);
	json_obj_begin(&j, NULL);
	json_str(&j, "file", base_name(path));
	json_num(&j, "rate_hz", a->session.rate_hz);
	json_int(&j, "nodes", a->n_nodes);
	json_int(&j, "samples", a->samples);
	json_int(&j, "bad_lines", rec->stats.bad_lines);
	json_int(&j, "missing_samples", a->missing_samples);
	json_int(&j, "saturated_samples", a->saturated_samples);
	json_str(&j, "level", swl_level_name(level));
	json_str(&j, "handedness", a->session.handedness == SWL_LEFT_HANDED ? "left" : "right");
	json_str(&j, "driver_node", a->driver >= 0 ? swl_placement_name(a->nodes[a->driver].info.placement) : NULL);
	json_arr_begin(&j, "swings");
	for (int i = 0; i < a->n_swings; i++) {
		json_swing(&j, &a->swings[i]);
	}
	json_arr_end(&j);
	json_int(&j, "rejected_candidates", a->n_rejected);
	json_obj_begin(&j, "session");
	for (int m = 0; m < SWL_METRIC_COUNT; m++) {
		const swl_stat *st = &a->summary[m];
		const char *key = swl_metric_get(m)->stat_key;
		if (st->n == 0 || !key)
			continue;
		json_obj_begin(&j, key);
		json_int(&j, "n", st->n);
		json_fixed(&j, "mean", st->mean, 4);
		json_fixed(&j, "sd", st->sd, 4);
		json_fixed(&j, "min", st->min, 4);
		json_fixed(&j, "max", st->max, 4);
		json_fixed(&j, "trend_per_swing", st->trend, 5);
		json_obj_end(&j);
	}
	json_obj_end(&j);
	json_arr_begin(&j, "gait");
	for (int l = 0; l < a->n_legs; l++) {
		const swl_leg_gait *g = &a->legs[l];
		json_obj_begin(&j, NULL);
		json_str(&j, "leg", g->lead ? "lead" : "trail");
		json_int(&j, "strides", g->summary.n_strides);
		json_fixed(&j, "stride_time_s", g->summary.stride_time_s, 4);
		json_fixed(&j, "cadence_steps_per_min", g->summary.cadence_spm, 2);
		json_fixed(&j, "stance_pct", g->summary.stance_pct, 1);
		json_arr_begin(&j, "cycles");
		for (int s = 0; s < g->n_strides; s++) {
			const swl_stride *st = &g->strides[s];
			json_obj_begin(&j, NULL);
			json_fixed(&j, "initial_contact", st->ic, 4);
			json_fixed(&j, "loading_response", st->ic, 4);
			json_fixed(&j, "mid_stance", st->ff, 4);
			json_fixed(&j, "terminal_stance", st->ho, 4);
			json_fixed(&j, "pre_swing", st->oic, 4);
			json_fixed(&j, "initial_swing", st->to, 4);
			json_fixed(&j, "mid_swing", st->mfk, 4);
			json_fixed(&j, "terminal_swing", st->vt, 4);
			json_fixed(&j, "end", st->next_ic, 4);
			json_obj_end(&j);
		}
		json_arr_end(&j);
		json_obj_end(&j);
	}
	json_arr_end(&j);
	json_obj_end(&j);
	json_finish(&j);
}

/* One line in words: "label value unit  target T +- B  [bar]  (source)",
 * then, outside the band, "did value unit, target T +- B: verdict" (the
 * cards' words: core/swing/metric_table.h). */
static void print_worded(const char *label, const char *val, const char *unit, int has_band, double target,
			 double tol, const char *source, const swl_check_words *w, double v, const char *note)
{
	char bar[20], line[320];
	int n = snprintf(line, sizeof line, "    %-22s %7s %-4s", label, val, isfinite(v) ? unit : "");
	if (has_band) {
		swl_metric_range_bar(v, target, tol, bar, sizeof bar);
		n += snprintf(line + n, sizeof line - n, "  target %.3g +- %.3g  %-15s  (%s)", target, tol, bar, source);
	}
	if (note)
		n += snprintf(line + n, sizeof line - n, "  %s", note);
	while (n > 0 && (size_t)n < sizeof line && line[n - 1] == ' ')
		line[--n] = '\0'; /* no trailing blanks after a row without a band */
	printf("%s\n", line);
	const char *verdict = has_band ? swl_check_words_verdict(w, v, target, tol) : NULL;
	if (verdict)
		printf("      %s %s %s, target %.3g +- %.3g: %s\n", w->did, val, unit, target, tol, verdict);
}

/* The shown rows of the metric table ("--" where the nodes cannot give
 * it), with the band of the swing's check or the club's backswing band;
 * an estimate says so. */
static void print_metrics(const swl_swing_metrics *m, int level, const char *club)
{
	for (int k = 0; k < SWL_METRIC_COUNT; k++) {
		const swl_metric_desc *d = swl_metric_get(k);
		if (!d->shown)
			continue;
		char val[32];
		double v = swl_metric_value(m, k), target = 0, tol = 0, seen;
		const char *src = NULL;
		int has = swl_metric_swing_band(m, k, level, club, &target, &tol, &src);
		const char *note = !d->estimate ? NULL : m->club_speed_from_hand ? "estimate from hand speed and club length"
										   : "estimate from arm speed and club length";
		print_worded(d->label, swl_metric_format(k, v, val, sizeof val), d->unit, has, target, tol, src,
			     swl_metric_words(k), v, note);
		if (swl_metric_observed(k, level, &seen, &src))
			printf("      %s players turn %.2f (%s): what they do, not a target\n", swl_level_name(level), seen,
			       src);
	}
}

/* The checks no metric row carries (speed gain, sequence, sway). */
static void print_checks(const swl_swing_metrics *m)
{
	int pass = 0;
	for (int k = 0; k < m->n_checks; k++) {
		const swl_check *c = &m->checks[k];
		const swl_check_words *w = swl_check_words_get(c->id);
		pass += c->pass;
		if (!w || swl_metric_check_on_row(c->id))
			continue;
		char val[32];
		if (strcmp(c->unit, "bool") == 0) {
			printf("    %-22s %s  (%s)\n", w->label, c->pass ? "in order" : w->under, c->source);
			continue;
		}
		snprintf(val, sizeof val, "%.2f", c->value);
		print_worded(w->label, val, strcmp(c->unit, "ratio") == 0 ? "" : c->unit, 1, c->target, c->tolerance,
			     c->source, w, c->value, NULL);
	}
	if (m->n_checks > 0)
		printf("    %d of %d checks in their band\n", pass, m->n_checks);
}

static void print_text(const char *path, const recording *rec, const swl_analysis *a, int level)
{
	printf("%s: %d nodes, %ld samples at %g Hz, %ld bad lines, %ld missing, %ld saturated\n",
	       base_name(path), a->n_nodes, a->samples, a->session.rate_hz, rec->stats.bad_lines,
	       a->missing_samples, a->saturated_samples);
	printf("%d swing%s (checks for level %s), %d other movement%s not counted\n",
	       a->n_swings, a->n_swings == 1 ? "" : "s", swl_level_name(level),
	       a->n_rejected, a->n_rejected == 1 ? "" : "s");
	for (int i = 0; i < a->n_swings; i++) {
		const swl_swing_metrics *m = &a->swings[i];
		printf("\nswing %d: takeaway %.3f s, top %.3f s, impact %.3f s, finish ", i + 1,
		       m->ev.takeaway, m->ev.top, m->ev.impact);
		if (isfinite(m->ev.finish))
			printf("%.3f s\n", m->ev.finish);
		else
			printf("-\n");
		print_metrics(m, level, a->session.club[0] ? a->session.club : NULL);
		if (m->n_peaks > 0) {
			printf("    %-22s", "sequence");
			for (int k = 0; k < m->n_peaks; k++)
				printf("%s %s %.0f", k ? " ->" : "", swl_placement_name(m->peaks[k].placement),
				       m->peaks[k].speed_dps);
			printf(" deg/s\n");
		}
		print_checks(m);
	}
	for (int l = 0; l < a->n_legs; l++) {
		const swl_leg_gait *g = &a->legs[l];
		printf("\n%s leg: %d strides, stride time %.3f s, cadence %.1f steps/min, stance %.0f %%\n",
		       g->lead ? "lead" : "trail", g->summary.n_strides, g->summary.stride_time_s,
		       g->summary.cadence_spm, g->summary.stance_pct);
	}
}

static int analyze_exec(const cmdtable_args *args)
{
	swl_analysis_opts o;
	swl_analysis_opts_default(&o);
	int json = cmdtable_given(args, "--json");
	o.level = cmdtable_choice(args, "--level");
	if (cmdtable_given(args, "--no-mag"))
		o.use_mag = 0;
	if (cmdtable_given(args, "--smooth"))
		o.smooth = 1;
	if (cmdtable_given(args, "--club-length"))
		o.club_length_m = cmdtable_double(args, "--club-length");
	if (cmdtable_given(args, "--threads"))
		o.threads = (int)cmdtable_long(args, "--threads");
	const char *path = args->argv[0];
	char err[RECORDING_MSG_LEN];
	recording *rec = NULL;
	swl_analysis *a = NULL;
	int rc = recording_analysis_run(path, &o, &rec, &a, err, sizeof err);
	if (rec && rec->stats.bad_lines > 0)
		fprintf(stderr, "swinglab analyze: %ld bad line%s skipped; first: %s\n", rec->stats.bad_lines,
			rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
	if (rec && rec->stats.dropped_bytes > 0)
		fprintf(stderr, "swinglab analyze: %s: the last line is cut off (%ld bytes dropped)\n", path,
			rec->stats.dropped_bytes);
	if (rc < 0) {
		fprintf(stderr, "swinglab analyze: %s\n", err);
		recording_free(rec);
		return 1;
	}
	if (json)
		print_json(path, rec, a, o.level);
	else
		print_text(path, rec, a, o.level);
	swl_analysis_free(a);
	recording_free(rec);
	return 0;
}
