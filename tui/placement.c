/* SPDX-License-Identifier: MIT */
/* swinglab tui: remembered sensor placements (placement.h). */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include "core/base/sample.h"
#include "tui/placement.h"

void placement_identity(char *buf, size_t len, const char *port, int node_id)
{
	if (node_id > 0)
		snprintf(buf, len, "%s node %d", port, node_id);
	else
		snprintf(buf, len, "%s", port);
}

static int find(const app_settings *s, const char *identity)
{
	for (int i = 0; i < s->n_placements; i++)
		if (strcmp(s->placements[i].identity, identity) == 0)
			return i;
	return -1;
}

int placement_recall(const app_settings *s, const char *identity)
{
	int i = find(s, identity);
	return i < 0 ? SWL_PLACE_UNKNOWN : s->placements[i].placement;
}

int placement_remember(app_settings *s, const char *identity, int placement)
{
	int i = find(s, identity);
	if (placement <= SWL_PLACE_UNKNOWN || placement >= SWL_PLACE_COUNT) {
		if (i >= 0) /* forget: the last entry takes its slot */
			s->placements[i] = s->placements[--s->n_placements];
		return 0;
	}
	if (i < 0) {
		if (s->n_placements >= APP_MAX_PLACEMENTS)
			return -1;
		i = s->n_placements++;
		snprintf(s->placements[i].identity, sizeof s->placements[i].identity, "%s", identity);
	}
	s->placements[i].placement = placement;
	return 0;
}
