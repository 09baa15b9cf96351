/* Steer run-time learner for C and C++ (C99, standard library only): SARSA(0) in the game.
 *
 * The same learner as learners/live.py, bit for bit: the policy's grid, SARSA(0) with
 * alpha = 1/n(s, a) and the policy's gamma, the rules egreedy / ucb / eta-ucb with the per-state
 * counters, random draws from PCG32 and UCB's logarithm from steer_log_int (both specified in
 * learners/rng.py). Compile with -ffp-contract=off (no fused multiply-add: the same doubles as
 * every other language).
 *
 *     char err[512];
 *     steer_learner *l = steer_learner_load("policy.json", err, sizeof err);
 *     if (!l) { fprintf(stderr, "%s\n", err); ... }
 *     double x[2] = {d, v};
 *     long a = steer_learner_step(l, x, 0.0, 0, err, sizeof err);     // an episode's first state
 *     a = steer_learner_step(l, x, reward, done, err, sizeof err);    // done: 0, 1 terminated, 2 truncated
 *     // a >= 0: play steer_learner_value(l, a); -1: the episode ended; -2: bad input (err says why)
 *     steer_learner_save(l, "learnt.json", err, sizeof err);
 *     steer_learner_free(l);
 *
 * Numbers are read and written in the "C" numeric locale (the default unless the host calls setlocale).
 */
#ifndef STEER_LEARNER_H
#define STEER_LEARNER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct steer_learner steer_learner;

/* Load a learner's policy file (steer learner export). NULL and the Python learner's message in err. */
steer_learner *steer_learner_load(const char *path, char *err, size_t err_size);

/* The same from JSON text in memory; name is used in messages (e.g. the file's path). */
steer_learner *steer_learner_parse(const char *text, size_t length, const char *name, char *err,
                                   size_t err_size);

void steer_learner_free(steer_learner *learner);

/* How many state variables a step takes (the grid's axes, in the policy's order). */
size_t steer_learner_variables(const steer_learner *learner);

/* One decision: the action index to play (>= 0), -1 when done ends the episode, -2 on bad input. */
long steer_learner_step(steer_learner *learner, const double *variables, double reward, int done, char *err,
                        size_t err_size);

/* The value of action index a (e.g. a steering nudge in degrees). */
double steer_learner_value(const steer_learner *learner, long a);

/* The learnt policy as JSON text (malloc'd; free it), meta.learner holding ssd and rng. */
char *steer_learner_text(const steer_learner *learner);

/* Write steer_learner_text to path (through a temporary file). 0, or -1 and a message in err. */
int steer_learner_save(const steer_learner *learner, const char *path, char *err, size_t err_size);

/* PCG32: pcg32_srandom_r and pcg32_random_r of the reference. */
void steer_pcg32_seed(uint64_t *state, uint64_t *inc, uint64_t seed, uint64_t stream);
uint32_t steer_pcg32_next(uint64_t *state, uint64_t inc);

/* ln n for integers 1 <= n < 2^53, learners/rng.py log_int. */
double steer_log_int(uint64_t n);

/* Decimal text to the double Python's float() gives (1), or 0 when it is not such a number. */
int steer_learner_parse_number(const char *text, double *value);

/* Python's repr(float) of value into out (out_size >= 32); the length written. */
int steer_learner_format_number(double value, char *out, size_t out_size);

#ifdef __cplusplus
}
#endif

#endif
