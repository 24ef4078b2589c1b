/* sim_main.c: snake-sim, the plant as a command: parse, pick the mode, run it. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "sim.h"

static void on_signal(int sig)
{
    if (sig == SIGUSR1)
        sim_start_request = 1;
    else
        sim_stop = 1;
}

int main(int argc, char **argv)
{
    sim_options o;
    const int rc = sim_parse(argc, argv, &o);
    if (rc == 1)
        return 0;
    if (rc != 0)
        return 2;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL); /* a closed terminal: write what ran, as on SIGTERM */
    sigaction(SIGUSR1, &sa, NULL); /* a new start request (--bus) */
    return o.mode->run(&o);
}
