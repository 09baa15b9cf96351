/* Example: one state per line on standard input -> one action per line on standard output.
 *
 *     cc -O2 -o example example.c policy_runner.c && ./example policy.json < states.txt
 *
 * Options: --expected (the expected action instead of the greedy one), --bench N (time N
 * decisions over the states read, print ns/decision), --echo (print each number as read: a
 * check of number reading and printing), --each (each input line names a policy file: print
 * "refused" and the message, or "ok" and the actions for five probe states; a check of the
 * malformed-policy contract). Bad input: a message on stderr, exit status 2. Each
 * answer is flushed as soon as its line is read, so a game can keep this running as a co-process
 * (write a state line, read an action line).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "policy_runner.h"

static int is_space(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

static long read_line(char **buf, size_t *cap) {  /* length, or -1 at the end of the input */
    long n = 0;
    int c;
    while ((c = getchar()) != EOF && c != '\n') {
        if ((size_t)n + 2 > *cap) {
            char *t = (char *)realloc(*buf, *cap = 2 * *cap + 256);
            if (!t) exit(3);
            *buf = t;
        }
        (*buf)[n++] = (char)c;
    }
    if (c == EOF && n == 0) return -1;
    if (!*buf && !(*buf = (char *)malloc(*cap = 256))) exit(3);
    (*buf)[n] = 0;
    return n;
}

/* --each: each input line names a policy file; print "refused MESSAGE", or "ok" and the actions
 * for the probe states (every variable 0, -1e300, 1e300, 0.5, -0.5): a check of the contract. */
static int each(int expected) {
    static const double probes[] = {0.0, -1e300, 1e300, 0.5, -0.5};
    char err[1024], *buf = NULL, out[40];
    size_t cap = 0;
    while (read_line(&buf, &cap) >= 0) {
        steer_policy *p = steer_policy_load(buf, expected, err, sizeof err);
        size_t k, i, n;
        double *x;
        if (!p) { printf("refused %s\n", err); fflush(stdout); continue; }
        n = steer_policy_variables(p);
        if (!(x = (double *)malloc(n * sizeof(double)))) return 3;
        fputs("ok", stdout);
        for (k = 0; k < sizeof probes / sizeof probes[0]; k++) {
            for (i = 0; i < n; i++) x[i] = probes[k];
            steer_format_number(steer_policy_decide(p, x), out, sizeof out);
            printf(" %s", out);
        }
        putchar('\n');
        fflush(stdout);
        free(x);
        steer_policy_free(p);
    }
    free(buf);
    return 0;
}

/* The token as text for a terminal: control characters (C0, DEL, C1) as \xNN. */
static void shown(const char *token) {
    const unsigned char *s = (const unsigned char *)token;
    for (; *s; s++) {
        if (*s < 0x20 || *s == 0x7f) fprintf(stderr, "\\x%02x", *s);
        else if (*s == 0xc2 && s[1] >= 0x80 && s[1] <= 0x9f) fprintf(stderr, "\\x%02x", *++s);
        else fputc(*s, stderr);
    }
}

static int bad(long line, const char *message, const char *token) {
    fflush(stdout);
    fprintf(stderr, "line %ld: %s", line, message);
    if (token) {
        fputs(": '", stderr);
        shown(token);
        fputc('\'', stderr);
    }
    fputc('\n', stderr);
    return 2;
}

int main(int argc, char **argv) {
    const char *path = NULL;
    int expected = 0, echo = 0, check = 0, i;
    long bench = 0, line = 0, n_states = 0, cap_states = 0;
    double *states = NULL;
    char err[1024], *buf = NULL, out[40];
    size_t cap = 0, n_vars;
    steer_policy *policy;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--expected") == 0) expected = 1;
        else if (strcmp(argv[i], "--echo") == 0) echo = 1;
        else if (strcmp(argv[i], "--each") == 0) check = 1;
        else if (strcmp(argv[i], "--bench") == 0 && i + 1 < argc) bench = atol(argv[++i]);
        else if (!path) path = argv[i];
        else path = NULL, i = argc;
    }
    if (!path) {
        fprintf(stderr, "usage: example POLICY.json [--expected] [--bench N] [--echo] [--each] < states\n");
        return 2;
    }
    if (check) return each(expected);
    policy = steer_policy_load(path, expected, err, sizeof err);
    if (!policy) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    n_vars = steer_policy_variables(policy);
    if (!(states = (double *)malloc((n_vars + 1) * sizeof(double)))) return 3;
    while (read_line(&buf, &cap) >= 0) {
        char *p = buf;
        size_t got = 0;
        line++;
        if (bench && n_states + 1 > cap_states) {
            double *t = (double *)realloc(states, (size_t)(cap_states = 2 * cap_states + 64) * (n_vars + 1) * sizeof(double));
            if (!t) return 3;
            states = t;
        }
        for (;;) {
            char *token;
            double x;
            while (is_space((unsigned char)*p)) p++;
            if (!*p) break;
            token = p;
            while (*p && !is_space((unsigned char)*p)) p++;
            if (*p) *p++ = 0;
            if (!steer_parse_number(token, &x)) return bad(line, "not a number", token);
            if (echo) {
                steer_format_number(x, out, sizeof out);
                printf(got ? " %s" : "%s", out);
            } else if (got < n_vars) {
                states[(bench ? (size_t)n_states : 0) * (n_vars + 1) + got] = x;
            }
            got++;
        }
        if (echo) { putchar('\n'); fflush(stdout); continue; }
        if (got != n_vars) {
            char message[96];
            snprintf(message, sizeof message, "expected %lu numbers, got %lu", (unsigned long)n_vars,
                     (unsigned long)got);
            return bad(line, message, NULL);
        }
        if (bench) { n_states++; continue; }
        steer_format_number(steer_policy_decide(policy, states), out, sizeof out);
        puts(out);
        fflush(stdout);  /* each answer as soon as its line is read: a game can run this as a co-process */
    }
    if (bench && n_states) {
        double sum = 0.0, seconds;
        long k, s = 0;
        clock_t t0 = clock();
        for (k = 0; k < bench; k++) {
            sum += steer_policy_decide(policy, states + (size_t)s * (n_vars + 1));
            if (++s == n_states) s = 0;
        }
        seconds = (double)(clock() - t0) / CLOCKS_PER_SEC;
        printf("bench: %ld decisions, %.1f ns/decision (checksum %g)\n", bench, seconds / (double)bench * 1e9, sum);
    }
    steer_policy_free(policy);
    free(states);
    free(buf);
    return 0;
}
