/* SPDX-License-Identifier: MIT */
/* swinglab io: the table of device parsers (see device.h). A new device
 * family adds its table here. */
#include <config.h>

#include <string.h>

#include "io/device.h"

/* Every device table, in the order --help lists them. */
static const device_ops *const all_devices[] = {&device_swinglab, &device_witmotion, &device_ximu3};

const device_ops *device_by_name(const char *name)
{
	for (size_t i = 0; name && i < sizeof all_devices / sizeof all_devices[0]; i++)
		if (strcmp(name, all_devices[i]->name) == 0)
			return all_devices[i];
	return NULL;
}

const char *device_names(void) { return "swinglab, witmotion, ximu3"; }

void device_node_one_sensor(device_node *out, double acc_range_g, double gyro_range_dps, uint64_t samples,
			    uint64_t lost)
{
	memset(out, 0, sizeof *out);
	swl_node_info_default(&out->info, 1);
	out->info.acc_range_g = acc_range_g;
	out->info.gyro_range_dps = gyro_range_dps;
	/* Its ranges are known without an INFO: it has described itself
	 * once it delivered a sample. */
	out->info_seen = samples > 0;
	out->samples = (long)samples;
	out->lost = (long)lost;
}
