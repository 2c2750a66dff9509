/* SPDX-License-Identifier: MIT */
/* swinglab core: placements, node info and sessions. */
#include <config.h>

#include <string.h>

#include "core/base/error.h"
#include "core/base/sample.h"

/* Indexed by enum swl_placement; the names are the recording format's. */
static const char *const placement_names[SWL_PLACE_COUNT] = {
	[SWL_PLACE_UNKNOWN] = "unknown",
	[SWL_PLACE_PELVIS] = "pelvis",
	[SWL_PLACE_THORAX] = "thorax",
	[SWL_PLACE_HEAD] = "head",
	[SWL_PLACE_LEAD_UPPER_ARM] = "lead_upper_arm",
	[SWL_PLACE_LEAD_FOREARM] = "lead_forearm",
	[SWL_PLACE_LEAD_WRIST] = "lead_wrist",
	[SWL_PLACE_LEAD_THUMB] = "lead_thumb",
	[SWL_PLACE_LEAD_HAND] = "lead_hand",
	[SWL_PLACE_TRAIL_UPPER_ARM] = "trail_upper_arm",
	[SWL_PLACE_TRAIL_FOREARM] = "trail_forearm",
	[SWL_PLACE_TRAIL_WRIST] = "trail_wrist",
	[SWL_PLACE_TRAIL_HAND] = "trail_hand",
	[SWL_PLACE_LEAD_THIGH] = "lead_thigh",
	[SWL_PLACE_LEAD_SHANK] = "lead_shank",
	[SWL_PLACE_LEAD_FOOT] = "lead_foot",
	[SWL_PLACE_TRAIL_THIGH] = "trail_thigh",
	[SWL_PLACE_TRAIL_SHANK] = "trail_shank",
	[SWL_PLACE_TRAIL_FOOT] = "trail_foot",
	[SWL_PLACE_CLUB] = "club",
};

const char *swl_placement_name(int placement)
{
	if (placement <= 0 || placement >= SWL_PLACE_COUNT)
		return placement_names[SWL_PLACE_UNKNOWN];
	return placement_names[placement];
}

int swl_placement_from_name(const char *name)
{
	if (!name)
		return SWL_PLACE_UNKNOWN;
	for (int i = 1; i < SWL_PLACE_COUNT; i++)
		if (strcmp(name, placement_names[i]) == 0)
			return i;
	return SWL_PLACE_UNKNOWN;
}

void swl_node_info_default(swl_node_info *info, uint8_t id)
{
	info->id = id;
	info->placement = SWL_PLACE_UNKNOWN;
	info->acc_range_g = SWL_DEFAULT_ACC_RANGE_G;
	info->gyro_range_dps = SWL_DEFAULT_GYRO_RANGE_DPS;
	info->has_mag = 1;
	info->has_mag_offset = info->has_acc_offset = 0;
	for (int i = 0; i < 3; i++)
		info->mag_offset[i] = info->acc_offset[i] = 0.0;
	info->mag_field_ut = 0.0;
	info->device[0] = info->model[0] = '\0';
	info->rate_hz = 0.0;
}

void swl_node_info_take_calibration(swl_node_info *info, const swl_node_info *cal)
{
	if (cal && cal->has_mag_offset) {
		info->has_mag_offset = 1;
		memcpy(info->mag_offset, cal->mag_offset, sizeof info->mag_offset);
		info->mag_field_ut = cal->mag_field_ut;
	}
	if (cal && cal->has_acc_offset) {
		info->has_acc_offset = 1;
		memcpy(info->acc_offset, cal->acc_offset, sizeof info->acc_offset);
	}
}

void swl_session_init(swl_session *s)
{
	memset(s, 0, sizeof *s);
	s->handedness = SWL_RIGHT_HANDED;
}

int swl_session_node_index(const swl_session *s, uint8_t id)
{
	for (int i = 0; i < s->n_nodes; i++)
		if (s->nodes[i].id == id)
			return i;
	return -1;
}

const swl_node_info *swl_session_node(const swl_session *s, uint8_t id)
{
	int i = swl_session_node_index(s, id);
	return i < 0 ? NULL : &s->nodes[i];
}

int swl_session_set_node(swl_session *s, const swl_node_info *info)
{
	if (info->id == 0)
		return SWL_ERR_ARG;
	int i = swl_session_node_index(s, info->id);
	if (i < 0) {
		if (s->n_nodes >= SWL_MAX_NODES)
			return SWL_ERR_ARG;
		i = s->n_nodes++;
	}
	s->nodes[i] = *info;
	return i;
}

int swl_session_find_placement(const swl_session *s, int placement)
{
	for (int i = 0; i < s->n_nodes; i++)
		if (s->nodes[i].placement == placement)
			return i;
	return -1;
}

double swl_session_node_rate(const swl_session *s, uint8_t id)
{
	const swl_node_info *ni = swl_session_node(s, id);
	if (ni && ni->rate_hz > 0)
		return ni->rate_hz;
	return s->rate_hz > 0 ? s->rate_hz : 0.0;
}
