/* SPDX-License-Identifier: MIT */
/* Unit tests: the sensor placements the interface remembers
 * (tui/placement.h) and their "placement IDENTITY NAME" lines in the
 * settings file (tui/settings.h): written, read back, a bad line named
 * by FILE:LINE while the good ones still count. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/base/sample.h"
#include "tests/testutil.h"
#include "tui/placement.h"
#include "tui/settings.h"

START_TEST(identity_names_port_and_node)
{
	char id[APP_IDENTITY_LEN];
	placement_identity(id, sizeof id, "tty:/dev/rfcomm0", 0);
	ck_assert_str_eq(id, "tty:/dev/rfcomm0");
	placement_identity(id, sizeof id, "/dev/ttyUSB0", 3);
	ck_assert_str_eq(id, "/dev/ttyUSB0 node 3");
}
END_TEST

START_TEST(remember_recall_forget)
{
	app_settings s;
	settings_default(&s);
	ck_assert_int_eq(placement_recall(&s, "tty:/a"), SWL_PLACE_UNKNOWN);
	ck_assert_int_eq(placement_remember(&s, "tty:/a", SWL_PLACE_PELVIS), 0);
	ck_assert_int_eq(placement_remember(&s, "tty:/b node 2", SWL_PLACE_CLUB), 0);
	ck_assert_int_eq(placement_remember(&s, "tty:/a", SWL_PLACE_THORAX), 0); /* changed, not added */
	ck_assert_int_eq(s.n_placements, 2);
	ck_assert_int_eq(placement_recall(&s, "tty:/a"), SWL_PLACE_THORAX);
	ck_assert_int_eq(placement_recall(&s, "tty:/b node 2"), SWL_PLACE_CLUB);
	ck_assert_int_eq(placement_recall(&s, "tty:/b"), SWL_PLACE_UNKNOWN);
	ck_assert_int_eq(placement_remember(&s, "tty:/a", SWL_PLACE_UNKNOWN), 0);
	ck_assert_int_eq(s.n_placements, 1);
	ck_assert_int_eq(placement_recall(&s, "tty:/a"), SWL_PLACE_UNKNOWN);
	ck_assert_int_eq(placement_recall(&s, "tty:/b node 2"), SWL_PLACE_CLUB);
}
END_TEST

START_TEST(table_full_refused)
{
	app_settings s;
	settings_default(&s);
	char id[32];
	for (int i = 0; i < APP_MAX_PLACEMENTS; i++) {
		snprintf(id, sizeof id, "tty:/p%d", i);
		ck_assert_int_eq(placement_remember(&s, id, SWL_PLACE_HEAD), 0);
	}
	ck_assert_int_eq(placement_remember(&s, "tty:/one-more", SWL_PLACE_HEAD), -1);
	ck_assert_int_eq(s.n_placements, APP_MAX_PLACEMENTS);
	ck_assert_int_eq(placement_recall(&s, "tty:/one-more"), SWL_PLACE_UNKNOWN);
}
END_TEST

START_TEST(settings_file_round_trip)
{
	char dir[] = "/tmp/test_placement.XXXXXX";
	ck_assert_ptr_nonnull(mkdtemp(dir));
	char path[128], err[300];
	snprintf(path, sizeof path, "%s/settings.conf", dir);
	app_settings s, back;
	settings_default(&s);
	placement_remember(&s, "tty:/dev/pts/3 node 2", SWL_PLACE_LEAD_WRIST);
	placement_remember(&s, "/dev/rfcomm0", SWL_PLACE_TRAIL_THIGH);
	ck_assert_int_eq(settings_save(&s, path, err, sizeof err), 0);
	settings_default(&back);
	ck_assert_int_eq(settings_load(&back, path, err, sizeof err), 0);
	ck_assert_int_eq(back.n_placements, 2);
	ck_assert_int_eq(placement_recall(&back, "tty:/dev/pts/3 node 2"), SWL_PLACE_LEAD_WRIST);
	ck_assert_int_eq(placement_recall(&back, "/dev/rfcomm0"), SWL_PLACE_TRAIL_THIGH);
	unlink(path);
	rmdir(dir);
}
END_TEST

START_TEST(bad_placement_line_named)
{
	char dir[] = "/tmp/test_placement.XXXXXX";
	ck_assert_ptr_nonnull(mkdtemp(dir));
	char path[128], err[300] = "";
	snprintf(path, sizeof path, "%s/settings.conf", dir);
	FILE *fp = fopen(path, "w");
	ck_assert_ptr_nonnull(fp);
	fputs("placement tty:/a pelvis\nplacement tty:/b elbow\nplacement\nplacement tty:/c club\n", fp);
	fclose(fp);
	app_settings s;
	settings_default(&s);
	ck_assert_int_eq(settings_load(&s, path, err, sizeof err), -1);
	char want[200];
	snprintf(want, sizeof want, "%s:2: placement: 'tty:/b elbow' does not end in a placement name", path);
	ck_assert_msg(strstr(err, want) != NULL, "message: %s", err);
	/* The good lines count all the same; the bad ones place nothing. */
	ck_assert_int_eq(placement_recall(&s, "tty:/a"), SWL_PLACE_PELVIS);
	ck_assert_int_eq(placement_recall(&s, "tty:/c"), SWL_PLACE_CLUB);
	ck_assert_int_eq(placement_recall(&s, "tty:/b"), SWL_PLACE_UNKNOWN);
	ck_assert_int_eq(s.n_placements, 2);
	unlink(path);
	rmdir(dir);
}
END_TEST

static Suite *placement_suite(void)
{
	Suite *s = suite_create("placement");
	TCase *tc = tcase_create("memory");
	tcase_add_test(tc, identity_names_port_and_node);
	tcase_add_test(tc, remember_recall_forget);
	tcase_add_test(tc, table_full_refused);
	tcase_add_test(tc, settings_file_round_trip);
	tcase_add_test(tc, bad_placement_line_named);
	suite_add_tcase(s, tc);
	return s;
}

SWL_TEST_MAIN(placement_suite)
