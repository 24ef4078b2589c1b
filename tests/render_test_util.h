/* render_test_util.h: what the renderer's and the plotter's tests share: a scratch folder
 * per test binary (made by the group setup, removed by the teardown), running a program
 * with its stderr captured to a file, and counting the outputs a run left in a folder. */
#ifndef RENDER_TEST_UTIL_H
#define RENDER_TEST_UTIL_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmpdir[256];

/* Makes /tmp/NAME.XXXXXX into tmpdir; 0 or -1 (cmocka group setup). */
static inline int tmpdir_make(const char *name)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/%s.XXXXXX", name);
    return mkdtemp(tmpdir) ? 0 : -1;
}

/* Removes tmpdir and all in it; 0 or -1 (cmocka group teardown). */
static inline int tmpdir_remove(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

/* Starts argv (argv[0] a path, or a name looked up in PATH) with stdout to /dev/null,
 * stderr to errfile and, when as_bytes > 0, its address space limited to as_bytes;
 * returns its pid. */
static inline pid_t rt_spawn(const char *const argv[], const char *errfile, long as_bytes)
{
    pid_t pid = fork();
    if (pid == 0) {
        if (as_bytes > 0) {
            struct rlimit rl = {(rlim_t)as_bytes, (rlim_t)as_bytes};
            setrlimit(RLIMIT_AS, &rl);
        }
        char *args[64];
        int n = 0;
        for (; argv[n] && n < 63; n++)
            args[n] = strdup(argv[n]);
        args[n] = NULL;
        FILE *e = freopen(errfile, "w", stderr);
        FILE *o = freopen("/dev/null", "w", stdout);
        (void)e;
        (void)o;
        execvp(args[0], args);
        _exit(127);
    }
    return pid;
}

/* Runs argv as rt_spawn does, unlimited; returns its exit status, or -1 when it did not
 * exit normally. */
static inline int run(const char *const argv[], const char *errfile)
{
    pid_t pid = rt_spawn(argv, errfile, 0);
    int st;
    if (pid < 0 || waitpid(pid, &st, 0) < 0)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Images (.png), videos (.mp4) and temporaries (.tmp) in dir and dir/frames (-1: a path
 * too long). */
static inline int count_outputs(const char *dir)
{
    int n = 0;
    char sub[4200];
    const char *dirs[2] = {dir, sub};
    if (snprintf(sub, sizeof sub, "%s/frames", dir) >= (int)sizeof sub)
        return -1;
    for (int i = 0; i < 2; i++) {
        DIR *d = opendir(dirs[i]);
        if (!d)
            continue;
        for (struct dirent *e; (e = readdir(d));)
            if (strstr(e->d_name, ".png") || strstr(e->d_name, ".tmp") || strstr(e->d_name, ".mp4"))
                n++;
        closedir(d);
    }
    return n;
}

#endif
