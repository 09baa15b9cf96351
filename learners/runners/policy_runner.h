/* Steer policy runner for C and C++ (C99, standard library only): raw state variables -> action.
 *
 * The same semantics as learners/policy_runner.py, bit for bit: the cell of each variable is
 * bisect_right(edges, x) - 1 clipped to the grid's end cells (NaN goes to the last cell), the
 * greedy action is, among the tied maxima of Q, the one the file's tie rule picks (version 1
 * and "lowest-index": the lowest index; "smallest-nudge": the smallest |value|, then the
 * lowest index), the expected action is the sum
 * of the tied values (in index order, from 0.0) divided by their number.
 *
 *     char err[512];
 *     steer_policy *p = steer_policy_load("policy.json", 0, err, sizeof err);
 *     if (!p) { fprintf(stderr, "%s\n", err); ... }
 *     double state[2] = {d, v};
 *     double nudge = steer_policy_decide(p, state);    // e.g. -20.0 (degrees)
 *     steer_policy_free(p);
 *
 * Numbers are read and written in the "C" numeric locale (the default unless the host calls
 * setlocale). Thread safety: a loaded policy is read-only; decide from any number of threads.
 */
#ifndef STEER_POLICY_RUNNER_H
#define STEER_POLICY_RUNNER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct steer_policy steer_policy;

/* Load a version-1 steer-policy JSON file. expected != 0: the expected action instead of the
 * greedy one. On failure: NULL, and the one-line message of the contract (GUIDE.md, "What every
 * runner refuses"; the same in every Steer runner) in err. */
steer_policy *steer_policy_load(const char *path, int expected, char *err, size_t err_size);

/* The same from JSON text in memory; name is used in messages (e.g. the file's path). */
steer_policy *steer_policy_parse(const char *text, size_t length, const char *name, int expected,
                                 char *err, size_t err_size);

void steer_policy_free(steer_policy *policy);

/* How many state variables a decision takes (the grid's axes, in the policy's order). */
size_t steer_policy_variables(const steer_policy *policy);

/* The state index of the raw state variables (clipped to the grid's end cells). */
long steer_policy_state(const steer_policy *policy, const double *variables);

/* The action value for the raw state variables (steer_policy_variables of them). */
double steer_policy_decide(const steer_policy *policy, const double *variables);

/* Decimal text ([+-] digits [. digits] [e [+-] digits], or inf, infinity, nan) to the double
 * Python's float() gives. Returns 1, or 0 when the text is not such a number. */
int steer_parse_number(const char *text, double *value);

/* The shortest text that reads back as value, laid out as Python's repr(float): "-20.0", "0.1",
 * "1e-05", "1.5e+300", "inf", "nan". Needs out_size >= 32. Returns the length written. */
int steer_format_number(double value, char *out, size_t out_size);

#ifdef __cplusplus
}
#endif

#endif
