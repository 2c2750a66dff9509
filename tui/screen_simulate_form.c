/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the simulate screen's parameter form (screen_simulate.h):
 * the rows of the release model and of the robot, completed from the
 * models' parameter tables (core/physics/model_params.h) so that the form
 * and the command line agree on units and ranges, their drawing, the
 * step keys and the typing of a value.
 */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <curses.h>

#include "core/base/numparse.h"
#include "core/physics/model_params.h"
#include "tui/screen_simulate.h"

static const char *const wrist_choices[] = {"natural", "delayed", "active", "delayed-active"};
static const char *const criterion_choices[] = {"club vertical", "max head speed"};

#define OFF(m) offsetof(struct sim_state, m)

/* The rows naming a parameter are completed from its table row by
 * resolve_fields (unit, range, and the offset within pc or rp). */
static struct field release_fields[] = {
	{"Shoulder torque", NULL, F_NUM, OFF(pc), 0, 0, 10, NULL, 0, "--shoulder-torque", 0},
	{"Cock angle (alpha)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--cock-angle", 0},
	{"Top angle (theta10)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--top-angle", 0},
	{"Swing plane", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--plane", 0},
	{"Gravity", "", F_TOGGLE, OFF(pc.p.gravity), 0, 1, 1, NULL, 0, NULL, 0},
	{"Wrist action", "", F_CHOICE, OFF(pc.wrist), 0, 3, 1, wrist_choices, 4, NULL, 0},
	{"Hold limit (delayed)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--hold-limit", 0},
	{"Wrist torque (active)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--wrist-torque", 0},
	{"Impact criterion", "", F_CHOICE, OFF(pc.criterion), 0, 1, 1, criterion_choices, 2, NULL, 0},
	{"Arm mass m1", NULL, F_NUM, OFF(pc), 0, 0, 0.5, NULL, 0, "--m1", 0},
	{"Club mass m2", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--m2", 0},
	{"Arm length l1", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--l1", 0},
	{"Club length l2", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--l2", 0},
};

static struct field robot_fields[] = {
	{"Target head speed", "m/s", F_NUM, OFF(robot_speed), 1, 80, 1, NULL, 0, NULL, 0},
	{"omega", NULL, F_NUM, OFF(rp), 0, 0, 0.1, NULL, 0, "--omega", 0},
	{"Ke", NULL, F_NUM, OFF(rp), 0, 0, 0.005, NULL, 0, "--ke", 0},
	{"Kh", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--kh", 0},
	{"Initial wrist speed", NULL, F_NUM, OFF(rp), 0, 0, 0.01, NULL, 0, "--wrist-speed0", 0},
	{"Start arm angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--theta1-0", 0},
	{"Start wrist angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--theta2-0", 0},
	{"Finish arm angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--finish1", 0},
	{"Finish wrist angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--finish2", 0},
	{"Duration", NULL, F_NUM, OFF(rp), 0, 0, 0.5, NULL, 0, "--duration", 0},
	{"Link 1 length", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--l1", 0},
	{"Link 2 length", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--l2", 0},
};

#define N_REL (int)(sizeof release_fields / sizeof release_fields[0])
#define N_ROB (int)(sizeof robot_fields / sizeof robot_fields[0])

static void resolve_model_fields(struct field *f, int n, const swl_model_param *table, size_t nt)
{
	for (int i = 0; i < n; i++) {
		if (!f[i].param || f[i].unit)
			continue; /* not a parameter, or done before */
		const swl_model_param *p = swl_model_param_find(table, nt, f[i].param);
		if (!p) /* a form row naming no parameter: a bug caught by any test that opens the form */
			abort();
		f[i].unit = p->unit;
		f[i].lo = p->lo;
		f[i].hi = p->hi;
		f[i].open = p->open;
		f[i].off += p->off;
	}
}

void screen_simulate_form_resolve(void)
{
	resolve_model_fields(release_fields, N_REL, swl_pend_param_table, swl_pend_param_count);
	resolve_model_fields(robot_fields, N_ROB, swl_robot_param_table, swl_robot_param_count);
}

/* Whether v is in the field's range (bounds excluded when open). */
static int in_range(const struct field *f, double v)
{
	return f->open ? v > f->lo && v < f->hi : v >= f->lo && v <= f->hi;
}

const struct field *screen_simulate_form_fields(const struct sim_state *s, int *n)
{
	*n = s->model == APP_SIM_ROBOT ? N_ROB : N_REL;
	return s->model == APP_SIM_ROBOT ? robot_fields : release_fields;
}

double *screen_simulate_form_num(struct sim_state *s, const struct field *f)
{
	return (double *)(void *)((char *)s + f->off); /* offsetof of a double */
}

static int *int_at(struct sim_state *s, const struct field *f)
{
	return (int *)(void *)((char *)s + f->off); /* offsetof of an int */
}

void screen_simulate_form_draw(struct sim_state *s, plot_grid *g, int x, int y, int w)
{
	int n;
	const struct field *f = screen_simulate_form_fields(s, &n);
	plot_text(g, x, y, w, s->model == APP_SIM_ROBOT ? "Swing robot (chapter 5)" :
		  "Release point: double pendulum (chapter 3)", THEME_HEADING);
	for (int i = 0; i < n; i++) {
		int yy = y + 1 + i;
		int role = i == s->sel ? THEME_SELECT : THEME_NORMAL;
		if (i == s->sel)
			for (int k = 0; k < w; k++)
				plot_text(g, x + k, yy, 1, " ", role);
		plot_text(g, x + 1, yy, 22, f[i].label, role);
		char v[64];
		if (i == s->sel && s->editing)
			snprintf(v, sizeof v, "%s_", s->edit);
		else if (f[i].kind == F_NUM)
			snprintf(v, sizeof v, "%.6g %s", *screen_simulate_form_num(s, &f[i]), f[i].unit);
		else if (f[i].kind == F_TOGGLE)
			snprintf(v, sizeof v, "%s", *int_at(s, &f[i]) ? "on" : "off");
		else
			snprintf(v, sizeof v, "%s", f[i].choices[*int_at(s, &f[i])]);
		plot_text(g, x + 24, yy, w - 25, v, i == s->sel && s->editing ? THEME_WARN : role);
	}
}

/* Whether changing row f makes a tuned E* stale: it belongs to the old
 * target speed and link lengths. */
static int ends_tuning(const struct field *f)
{
	return f->off == OFF(robot_speed) || f->off == OFF(rp.l1) || f->off == OFF(rp.l2);
}

void screen_simulate_form_change(struct sim_state *s, const struct field *f, int dir)
{
	if (ends_tuning(f))
		s->energy_cmd = 0; /* a tuned E* belongs to the old speed */
	if (f->kind == F_NUM) {
		double *v = screen_simulate_form_num(s, f);
		double nv = *v + dir * f->step;
		/* Stay on the step grid, so 0.1 + 0.2 shows as 0.3. */
		nv = round(nv / f->step) * f->step;
		if (fabs(nv) < 1e-12)
			nv = 0;
		if (in_range(f, nv))
			*v = nv;
		else if (!f->open)
			*v = nv < f->lo ? f->lo : f->hi;
		/* else: at an open bound the value stays where it was */
	} else if (f->kind == F_TOGGLE) {
		*int_at(s, f) = !*int_at(s, f);
	} else {
		int *v = int_at(s, f);
		*v = (*v + dir + f->n_choices) % f->n_choices;
	}
}

int screen_simulate_form_edit_key(app *a, struct sim_state *s, const struct field *f, int ch)
{
	size_t len = strlen(s->edit);
	if (ch == '\n' || ch == '\r' || ch == KEY_ENTER) {
		double v;
		s->editing = 0;
		if (swl_parse_double_str(s->edit, &v) != 0 || !isfinite(v)) {
			app_message(a, "%s: '%s' is not a number", f->label, s->edit);
		} else if (!in_range(f, v)) {
			app_message(a, "%s: %g is outside %g..%g%s %s", f->label, v, f->lo, f->hi,
				    f->open ? " (bounds excluded)" : "", f->unit);
		} else {
			*screen_simulate_form_num(s, f) = v;
			if (ends_tuning(f))
				s->energy_cmd = 0;
		}
	} else if (ch == 27) {
		s->editing = 0;
	} else if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
		if (len > 0)
			s->edit[len - 1] = '\0';
	} else if (((ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == 'e' || ch == '+') &&
		   len + 1 < sizeof s->edit) {
		s->edit[len] = (char)ch;
		s->edit[len + 1] = '\0';
	}
	app_dirty(a);
	return 1;
}

