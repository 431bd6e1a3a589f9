/* tempname.c - temporaries beside their targets (see tempname.h). */
#include <config.h>
#include "tempname.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The live temporaries: process-wide by nature (a signal reaches the
 * process).  A slot is filled after its name is complete and emptied
 * before the name is freed, so the handler reads only whole names. */
#define TEMPNAME_SLOTS 32
static char *volatile live[TEMPNAME_SLOTS];

static void
on_end(int sig)
{
    for (int i = 0; i < TEMPNAME_SLOTS; i++) {
        char *p = live[i];
        if (p != NULL)
            unlink(p);        /* async-signal-safe */
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

void
tempname_signals(void)
{
    static const int sigs[] = {SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa, old;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_end;
        sigemptyset(&sa.sa_mask);
        sigaddset(&sa.sa_mask, SIGTERM);
        sigaddset(&sa.sa_mask, SIGHUP);
        /* A signal ignored by whoever started us stays ignored (nohup). */
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(sigs[i], &sa, NULL);
    }
}

int
tempname_create(const char *target, char **tmp, int *fd)
{
    static const char suffix[] = TEMPNAME_MARK "XXXXXX";
    const size_t slen = sizeof suffix - 1;
    const char *slash = strrchr(target, '/');
    const size_t dlen = slash != NULL ? (size_t)(slash - target) + 1 : 0;
    const char *base = target + dlen;
    /* The directory's longest name (255 on every common file system). */
    char *dir = malloc(dlen + 2);
    if (dir == NULL)
        return ENOMEM;
    if (dlen > 0) {
        memcpy(dir, target, dlen);
        dir[dlen] = '\0';
    } else {
        strcpy(dir, ".");
    }
    errno = 0;
    long nm = pathconf(dir, _PC_NAME_MAX);
    free(dir);
    if (nm <= 0)
        nm = 255;
    size_t blen = strlen(base);
    if (blen + slen > (size_t)nm)
        blen = (size_t)nm > slen ? (size_t)nm - slen : 0;
    char *t = malloc(dlen + blen + slen + 1);
    if (t == NULL)
        return ENOMEM;
    memcpy(t, target, dlen + blen);
    memcpy(t + dlen + blen, suffix, slen + 1);
    int f = mkstemp(t);       /* O_CREAT | O_EXCL, mode 0600 */
    if (f < 0) {
        int e = errno;
        free(t);
        return e;
    }
    for (int i = 0; i < TEMPNAME_SLOTS; i++)
        if (live[i] == NULL) {
            char *copy = strdup(t);
            live[i] = copy;   /* NULL when out of memory: not listed, still removed on error paths */
            break;
        }
    *tmp = t;
    *fd = f;
    return 0;
}

void
tempname_forget(const char *tmp)
{
    for (int i = 0; i < TEMPNAME_SLOTS; i++) {
        char *p = live[i];
        if (p != NULL && strcmp(p, tmp) == 0) {
            live[i] = NULL;
            free(p);
            return;
        }
    }
}

void
tempname_remove(const char *tmp)
{
    unlink(tmp);
    tempname_forget(tmp);
}
