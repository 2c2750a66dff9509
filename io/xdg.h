/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: where a user's files go (the XDG Base Directory rules).
 *
 * The history database lives under the data home, the interface's settings
 * under the config home; both callers find them through these two
 * functions so that a user who moves one moves the other the same way.
 *
 * Ownership: the caller owns buf. No allocation, no I/O beyond getenv();
 * the lookups create nothing: a caller makes its folder when it writes,
 * with xdg_make_dirs.
 */
#ifndef SWL_IO_XDG_H
#define SWL_IO_XDG_H

#include <stddef.h>

/* Write $XDG_DATA_HOME, else $HOME/.local/share, into buf[0..len-1]
 * (no trailing slash). A relative $XDG_DATA_HOME is ignored, as the XDG
 * specification asks. Returns 0, or -1 when neither variable gives an
 * absolute path or the path does not fit. */
int xdg_data_home(char *buf, size_t len);

/* The same for $XDG_CONFIG_HOME, else $HOME/.config. */
int xdg_config_home(char *buf, size_t len);

/* mkdir -p: make the folder dir and every missing folder above it (mode
 * 0755). Returns 0 when dir exists as a folder afterwards, else -1 with
 * errno set by the last mkdir(). Never blocks beyond the file system. */
int xdg_make_dirs(const char *dir);

#endif
