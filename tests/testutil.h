/* swinglab tests: shared helpers for the Check unit-test programs.
 * Each program defines one suite and ends with SWL_TEST_MAIN(suite_fn).
 * Under `make check` Check writes TAP (CK_TAP_LOG_FILE_NAME=-), so each
 * test case counts on its own. */
#ifndef SWL_TESTUTIL_H
#define SWL_TESTUTIL_H

#include <check.h>
#include <stdlib.h>

#ifndef SRCDIR
#define SRCDIR "."
#endif
#ifndef BUILDDIR
#define BUILDDIR "."
#endif
#ifndef SHARED_DATA
#define SHARED_DATA ""
#endif

#define SWL_TEST_MAIN(suite_fn)                                   \
	int main(void)                                            \
	{                                                         \
		SRunner *sr = srunner_create(suite_fn());         \
		srunner_run_all(sr, CK_ENV);                      \
		int nf = srunner_ntests_failed(sr);               \
		srunner_free(sr);                                 \
		return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;     \
	}

/* Path of a file in the source tree, in a static buffer per call site. */
#define SRC_PATH(rel) (SRCDIR "/" rel)

#endif
