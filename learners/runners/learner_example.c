/* Example: one "state... reward done" line on standard input -> one action (or "end") per line out.
 *
 *     cc -O2 -std=c99 -ffp-contract=off learner_example.c learner.c -lm -o learner_example
 *     ./learner_example policy.json [--save learnt.json] [--bench N] < steps.txt
 *
 * Each output line is flushed. --save FILE: write the learnt policy at the end (also after a bad
 * line); --bench N: time N steps over the lines read (over and over, learning on), print ns/step
 * (CPU time). Bad input: a message on stderr, exit status 2. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "learner.h"

typedef struct { double *x; double r; int done; } step_line;

static int parse(char *line, size_t width, double *x, double *r, int *done, char *err, size_t n) {
    char *tokens[64];
    size_t count = 0;
    for (char *t = strtok(line, " \t\r\v\f\n"); t; t = strtok(NULL, " \t\r\v\f\n")) {
        if (count < 64) tokens[count] = t;
        count++;
    }
    if (count != width) {
        snprintf(err, n, "expected %zu fields (the state variables, reward, done), got %zu", width, count);
        return 0;
    }
    for (size_t i = 0; i + 1 < count; i++) {
        double v;
        if (!steer_learner_parse_number(tokens[i], &v)) { snprintf(err, n, "not a number: '%s'", tokens[i]); return 0; }
        if (i + 2 < count) x[i] = v;
        else *r = v;
    }
    const char *d = tokens[count - 1];
    if (strcmp(d, "0") && strcmp(d, "1") && strcmp(d, "2")) {
        snprintf(err, n, "done must be 0, 1 or 2, got '%s'", d);
        return 0;
    }
    *done = d[0] - '0';
    return 1;
}

/* --vectors: PCG32's first outputs and log_int for the test vectors of learners/rng.py */
static void vectors(void) {
    static const uint64_t seeds[3][2] = {{42, 54}, {2026, 0}, {9007199254740991ULL, 9007199254740991ULL}};
    static const uint64_t logs[] = {1, 2, 3, 10, 1000, 10001, 2147483647ULL, 4294967297ULL, 4503599627382841ULL,
                                    9007199254740991ULL};
    for (int i = 0; i < 3; i++) {
        uint64_t state, inc;
        steer_pcg32_seed(&state, &inc, seeds[i][0], seeds[i][1]);
        for (int k = 0; k < 6; k++) printf(k ? " %lu" : "%lu", (unsigned long)steer_pcg32_next(&state, inc));
        printf("\n");
    }
    for (size_t i = 0; i < sizeof logs / sizeof logs[0]; i++) {
        char t[40];
        steer_learner_format_number(steer_log_int(logs[i]), t, sizeof t);
        printf(i ? " %s" : "%s", t);
    }
    printf("\n");
}

int main(int argc, char **argv) {
    for (int i = 1; i < argc; i++) if (!strcmp(argv[i], "--vectors")) { vectors(); return 0; }
    const char *path = NULL, *save = NULL;
    long bench = 0;
    int usage = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--save") && i + 1 < argc) save = argv[++i];
        else if (!strcmp(argv[i], "--bench") && i + 1 < argc) bench = atol(argv[++i]);
        else if (!path) path = argv[i];
        else usage = 1;
    }
    if (!path || usage) {
        fprintf(stderr, "usage: learner_example POLICY.json [--save FILE] [--bench N] < steps\n");
        return 2;
    }
    char err[1024];
    steer_learner *l = steer_learner_load(path, err, sizeof err);
    if (!l) { fprintf(stderr, "%s\n", err); return 2; }
    size_t k = steer_learner_variables(l), width = k + 2, cap = 0, count = 0;
    step_line *steps = NULL;
    static char line[1 << 16];
    double x[64] = {0}, r = 0.0;
    int done = 0, status = 0;
    long n = 0;
    while (fgets(line, sizeof line, stdin)) {
        n++;
        if (!parse(line, width, x, &r, &done, err, sizeof err)) {
            fprintf(stderr, "line %ld: %s\n", n, err);
            status = 2;
            break;
        }
        if (bench) {
            if (count == cap) {
                cap = cap ? 2 * cap : 1024;
                steps = (step_line *)realloc(steps, cap * sizeof *steps);
                if (!steps) return 3;
            }
            steps[count].x = (double *)malloc(k * sizeof(double));
            memcpy(steps[count].x, x, k * sizeof(double));
            steps[count].r = r;
            steps[count].done = done;
            count++;
            continue;
        }
        long a = steer_learner_step(l, x, r, done, err, sizeof err);
        if (a == -2) {
            fprintf(stderr, "line %ld: %s\n", n, err);
            status = 2;
            break;
        }
        if (a < 0) {
            fputs("end\n", stdout);
        } else {
            char t[40];
            steer_learner_format_number(steer_learner_value(l, a), t, sizeof t);
            printf("%s\n", t);
        }
        fflush(stdout);
    }
    if (bench && count && !status) {
        steer_learner *fresh = steer_learner_load(path, err, sizeof err);
        long sum = 0;
        size_t j = 0;
        clock_t t0 = clock();
        for (long i = 0; i < bench; i++) {
            sum += steer_learner_step(fresh, steps[j].x, steps[j].r, steps[j].done, err, sizeof err);
            if (++j == count) j = 0;
        }
        double ns = (double)(clock() - t0) / CLOCKS_PER_SEC * 1e9 / (double)bench;
        printf("bench: %ld steps, %.1f ns/step (checksum %ld)\n", bench, ns, sum);
        steer_learner_free(fresh);
    }
    if (save && steer_learner_save(l, save, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        status = 2;
    }
    for (size_t i = 0; i < count; i++) free(steps[i].x);
    free(steps);
    steer_learner_free(l);
    return status;
}
