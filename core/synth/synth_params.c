/* SPDX-License-Identifier: MIT */
/* swinglab core: the synthesizer's presets, clubs, default parameters and their
 * checks. */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include "core/base/error.h"
#include "core/synth/synth_internal.h"

/* ---- presets and parameters ------------------------------------------------ */

static const char *const preset_names[SWL_SYNTH_PRESET_COUNT] = {"mid", "novice", "tour", "walk"};

const char *swl_synth_preset_name(int preset)
{
	if (preset < 0 || preset >= SWL_SYNTH_PRESET_COUNT)
		return NULL;
	return preset_names[preset];
}

int swl_synth_preset_from_name(const char *name)
{
	for (int i = 0; i < SWL_SYNTH_PRESET_COUNT; i++)
		if (strcmp(name, preset_names[i]) == 0)
			return i;
	return -1;
}

struct club { const char *name; double length; };
static const struct club clubs[] = {
	{"driver", 1.143}, {"wood3", 1.080}, {"iron5", 0.965}, {"iron7", 0.940},
	{"iron9", 0.915}, {"wedge", 0.890}, {NULL, 0}
};

int swl_synth_params_set_club(swl_synth_params *p, const char *name)
{
	for (const struct club *c = clubs; c->name; c++)
		if (strcmp(c->name, name) == 0) {
			snprintf(p->club, sizeof p->club, "%s", c->name);
			p->club_length_m = c->length;
			return 0;
		}
	return SWL_ERR_ARG;
}

void swl_synth_params_default(swl_synth_params *p, int preset)
{
	memset(p, 0, sizeof *p);
	if (preset < 0 || preset >= SWL_SYNTH_PRESET_COUNT)
		preset = SWL_SYNTH_MID;
	p->preset = preset;
	p->handedness = SWL_RIGHT_HANDED;
	p->seed = 1;
	p->rate_hz = 100;
	p->oversample_hz = 2000;
	p->errors = SWL_SYNTH_ERR_ALL;
	p->acc_range_g = 16;
	p->gyro_range_dps = 2000;
	p->has_mag = 1;
	p->swings = 3;
	p->waggles = 1;
	p->address_s = 2.0;
	p->finish_hold_s = 1.0;
	p->return_s = 1.5;
	p->variability = 0.03;
	swl_synth_params_set_club(p, "driver");

	/* mid-level player (thesis 6.4.2: thigh/shoulder 36/83 deg) */
	p->backswing_s = 0.84;
	p->downswing_s = 0.28;
	p->shoulder_turn_deg = 83;
	p->hip_turn_deg = 42;
	p->thigh_turn_deg = 36;
	p->spine_tilt_deg = 35;
	p->plane_deg = 0;
	p->arm_top_deg = 145;
	p->hinge_top_deg = 90;
	p->roll_top_deg = 80;
	p->release = 0.55;
	p->pelvis_lead_s = 0.05;
	p->thorax_lead_s = 0.01;
	p->sway_m = 0.04;
	if (preset == SWL_SYNTH_NOVICE) {
		/* 71/89 deg: the body axis does not twist enough; slow, casting. */
		p->backswing_s = 1.00;
		p->downswing_s = 0.36;
		p->shoulder_turn_deg = 89;
		p->hip_turn_deg = 74;
		p->thigh_turn_deg = 71;
		p->spine_tilt_deg = 28;
		p->arm_top_deg = 150;
		p->hinge_top_deg = 75;
		p->roll_top_deg = 90;
		p->release = 0.25;
		p->pelvis_lead_s = 0.0;
		p->thorax_lead_s = 0.02;
		p->sway_m = 0.09;
	} else if (preset == SWL_SYNTH_TOUR) {
		p->backswing_s = 0.87;
		p->downswing_s = 0.29;
		p->shoulder_turn_deg = 95;
		p->hip_turn_deg = 48;
		p->thigh_turn_deg = 32;
		p->spine_tilt_deg = 38;
		p->arm_top_deg = 150;
		p->hinge_top_deg = 95;
		p->roll_top_deg = 85;
		p->release = 0.6;
		p->pelvis_lead_s = 0.07;
		p->thorax_lead_s = 0.02;
		p->sway_m = 0.02;
	}

	p->walk_speed_mps = 0.8;
	p->duration_s = 20;

	p->gyro_bias_dps = 0.3;
	p->gyro_drift_dps_rts = 0.004;
	p->gyro_noise_dps_rthz = 0.01;
	p->acc_bias_mps2 = 0.04;
	p->acc_drift_mps2_rts = 0.0005;
	p->acc_noise_ug_rthz = 200;
	p->mag_bias_ut = 1.0;
	p->mag_noise_ut = 0.3;
	p->scale_err = 0.005;
	p->misalign_deg = 0.3;
	p->jitter_us = 5;
	p->shock_g = 30;

	p->mag_field_ut = 49;
	p->mag_incl_deg = 60;
	p->mag_decl_deg = 0;
	p->mag_disturbance = 0;
	p->mag_dipole_am2 = 150;
	p->mag_dist_in_s = 0;
	p->mag_dist_out_s = 0;
	p->calib_s = 0;

	if (preset == SWL_SYNTH_WALK) {
		p->n_nodes = 3;
		p->placement[0] = SWL_PLACE_TRAIL_THIGH;
		p->placement[1] = SWL_PLACE_TRAIL_SHANK;
		p->placement[2] = SWL_PLACE_TRAIL_FOOT;
		p->swings = 0;
		p->waggles = 0;
	} else {
		p->n_nodes = 5;
		p->placement[0] = SWL_PLACE_LEAD_WRIST;
		p->placement[1] = SWL_PLACE_LEAD_THUMB;
		p->placement[2] = SWL_PLACE_THORAX;
		p->placement[3] = SWL_PLACE_PELVIS;
		p->placement[4] = SWL_PLACE_TRAIL_THIGH;
	}
}

/* ---- construction --------------------------------------------------------------- */

int synth_check_params(const swl_synth_params *p)
{
	struct { const char *name; double v, lo, hi; } r[] = {
		{"rate", p->rate_hz, 10, 4000},
		{"acc range", p->acc_range_g, 2, 400},
		{"gyro range", p->gyro_range_dps, 125, 10000},
		{"backswing", p->backswing_s, 0.4, 2.5},
		{"downswing", p->downswing_s, 0.15, 1.0},
		{"shoulder turn", p->shoulder_turn_deg, 5, 130},
		{"hip turn", p->hip_turn_deg, 5, 100},
		{"thigh turn", p->thigh_turn_deg, 5, 100},
		{"spine tilt", p->spine_tilt_deg, 0, 60},
		{"arm top", p->arm_top_deg, 30, 200},
		{"hinge top", p->hinge_top_deg, 0, 130},
		{"roll top", p->roll_top_deg, 0, 120},
		{"release", p->release, 0, 0.9},
		{"pelvis lead", p->pelvis_lead_s, 0, 0.2},
		{"thorax lead", p->thorax_lead_s, 0, 0.2},
		{"sway", p->sway_m, 0, 0.2},
		{"variability", p->variability, 0, 0.2},
		{"club length", p->club_length_m, 0.6, 1.3},
		{"walking speed", p->walk_speed_mps, 0.2, 2.5},
	};
	for (size_t i = 0; i < sizeof r / sizeof r[0]; i++)
		if (!(r[i].v >= r[i].lo && r[i].v <= r[i].hi)) {
			swl_log(SWL_LOG_ERROR, "synth: %s %g out of range [%g, %g]", r[i].name, r[i].v, r[i].lo, r[i].hi);
			return SWL_ERR_ARG;
		}
	if (p->n_nodes < 1 || p->n_nodes > SWL_SYNTH_MAX_NODES) {
		swl_log(SWL_LOG_ERROR, "synth: %d nodes (1..%d)", p->n_nodes, SWL_SYNTH_MAX_NODES);
		return SWL_ERR_ARG;
	}
	if (p->preset != SWL_SYNTH_WALK && p->session_min <= 0 && p->swings < 1) {
		swl_log(SWL_LOG_ERROR, "synth: at least one swing");
		return SWL_ERR_ARG;
	}
	if (p->mag_dist_out_s > 0 && p->mag_dist_out_s <= p->mag_dist_in_s) {
		swl_log(SWL_LOG_ERROR, "synth: the disturbance leaves at %g s, not after it comes at %g s",
			p->mag_dist_out_s, p->mag_dist_in_s);
		return SWL_ERR_ARG;
	}
	if ((p->mag_dist_in_s > 0 || p->mag_dist_out_s > 0) && !p->mag_disturbance) {
		swl_log(SWL_LOG_ERROR, "synth: mag_dist_in_s / mag_dist_out_s without mag_disturbance");
		return SWL_ERR_ARG;
	}
	if (p->oversample_hz < p->rate_hz) {
		swl_log(SWL_LOG_ERROR, "synth: oversampling rate below the output rate");
		return SWL_ERR_ARG;
	}
	return 0;
}
