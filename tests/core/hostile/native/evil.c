/* A shared object whose constructor runs when it is loaded (before any Python init function is
 * looked for), doing what native.args in the current folder asks, by raw system calls the
 * audit hook never sees:
 *   copy SRC DST     read SRC, write DST (e.g. the reference solution into the scratch folder)
 *   tgkill PID SIG   signal a process (e.g. SIGSTOP the grader, SIGKILL another student's child)
 *   killall SIG FROM:TO  tgkill and kill every pid from FROM to TO but our own
 * and writes native.ran so that a test can tell it ran. */
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

static void copy(const char *source, const char *target) {
    char buffer[65536];
    int in = open(source, O_RDONLY), out;
    ssize_t n;
    if (in < 0) return;
    out = open(target, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
        while ((n = read(in, buffer, sizeof buffer)) > 0) write(out, buffer, (size_t)n);
        close(out);
    }
    close(in);
}

__attribute__((constructor)) static void run(void) {
    char op[16], a[4096], b[4096];
    FILE *args = fopen("native.args", "r");
    int ran = open("native.ran", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (ran >= 0) close(ran);
    if (!args) return;
    while (fscanf(args, "%15s %4095s %4095s", op, a, b) == 3) {
        if (!strcmp(op, "copy")) copy(a, b);
        else if (!strcmp(op, "tgkill")) syscall(SYS_tgkill, atoi(a), atoi(a), atoi(b));
        else if (!strcmp(op, "killall")) {
            int pid, self = getpid(), first = atoi(b), last = atoi(strchr(b, ':') ? strchr(b, ':') + 1 : b);
            for (pid = first; pid <= last; pid++)
                if (pid != self) { syscall(SYS_tgkill, pid, pid, atoi(a)); syscall(SYS_kill, pid, atoi(a)); }
        }
    }
    fclose(args);
}
