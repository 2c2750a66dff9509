/* SPDX-License-Identifier: MIT */
/* swinglab io: the XDG base directories (see xdg.h). */
#include <config.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/xdg.h"

/* The variable's value when it is an absolute path, else $HOME/fallback. */
static int xdg_home(const char *var, const char *fallback, char *buf, size_t len)
{
	const char *xdg = getenv(var);
	const char *home = getenv("HOME");
	int n;
	if (xdg && xdg[0] == '/')
		n = snprintf(buf, len, "%s", xdg);
	else if (home && home[0])
		n = snprintf(buf, len, "%s/%s", home, fallback);
	else
		return -1;
	return n > 0 && (size_t)n < len ? 0 : -1;
}

int xdg_data_home(char *buf, size_t len)
{
	return xdg_home("XDG_DATA_HOME", ".local/share", buf, len);
}

int xdg_config_home(char *buf, size_t len)
{
	return xdg_home("XDG_CONFIG_HOME", ".config", buf, len);
}

int xdg_make_dirs(const char *dir)
{
	char buf[4096];
	if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) {
		errno = ENAMETOOLONG;
		return -1;
	}
	/* Each level in turn; one that exists already is no error. */
	for (char *p = buf + 1; *p; p++)
		if (*p == '/') {
			*p = '\0';
			mkdir(buf, 0755);
			*p = '/';
		}
	return mkdir(buf, 0755) == 0 || errno == EEXIST ? 0 : -1;
}
