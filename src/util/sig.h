/* sig.h: SIGINT, SIGTERM, SIGHUP -> a clean exit (temporaries removed, status 128 + signal).
 *
 * sig_install blocks the three signals in the calling thread (so in every
 * thread started after it: call it first in main) and hands them to one
 * watcher thread.  On a signal the watcher stops the file functions of fs.h,
 * deletes the temporaries they have open and the folder registered with
 * sig_remove_on_exit (the report being built), and exits with 128 + the
 * signal number: 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP.  A critical
 * section (sig_hold .. sig_release, the report swap) is finished first.
 *
 * SIGXFSZ is ignored, so a write past the file size limit fails with EFBIG and
 * is reported as an output failure instead of killing the process. */
#ifndef CP_SIG_H
#define CP_SIG_H

#include <stddef.h>

/* Start the watcher.  Returns 0 or -1 + err. */
int sig_install(char *err, size_t errsz);

/* The folder to delete on a signal (copied; NULL: none). */
void sig_remove_on_exit(const char *dir);

/* Delay a signal's exit until sig_release (not nested). */
void sig_hold(void);
void sig_release(void);

#endif
