/* Steer run-time learner for C (C99, standard library only); see learner.h.
 * Build: cc -O2 -std=c99 -ffp-contract=off -c learner.c */
#include "learner.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- PCG32 and log_int (learners/rng.py) ------------------------------------------------ */

void steer_pcg32_seed(uint64_t *state, uint64_t *inc, uint64_t seed, uint64_t stream) {
    *state = 0u;
    *inc = (stream << 1u) | 1u;
    steer_pcg32_next(state, *inc);
    *state += seed;
    steer_pcg32_next(state, *inc);
}

uint32_t steer_pcg32_next(uint64_t *state, uint64_t inc) {
    uint64_t old = *state;
    *state = old * 6364136223846793005ULL + inc;
    uint32_t x = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = (uint32_t)(old >> 59u);
    return (x >> rot) | (x << ((-rot) & 31u));
}

double steer_log_int(uint64_t n) {
    int k = 0;
    uint64_t p = 1;
    while (p <= n / 2) { p *= 2; k++; }
    double m = (double)n / (double)p;
    if (m >= 1.4142135623730951) { m *= 0.5; k++; }
    double f = m - 1.0, s = f / (2.0 + f), z = s * s, w = z * z;
    double t1 = w * (3.999999999940941908e-01 + w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
    double t2 = z * (6.666666666666735130e-01 + w * (2.857142874366239149e-01 + w * (1.818357216161805012e-01
                + w * 1.479819860511658591e-01)));
    double r = t2 + t1, hfsq = 0.5 * f * f, dk = (double)k;
    return dk * 6.93147180369123816490e-01 - ((hfsq - (s * (hfsq + r) + dk * 1.90821492927058770002e-10)) - f);
}

/* ---- numbers ------------------------------------------------------------------------------ */

static int is_digit(char c) { return c >= '0' && c <= '9'; }

int steer_learner_parse_number(const char *t, double *value) {
    const char *s = t;
    int neg = 0;
    if (*s == '+' || *s == '-') neg = *s++ == '-';
    char low[16];
    size_t n = strlen(s);
    if (n < sizeof low) {
        for (size_t i = 0; i <= n; i++) low[i] = (char)(s[i] >= 'A' && s[i] <= 'Z' ? s[i] + 32 : s[i]);
        if (!strcmp(low, "inf") || !strcmp(low, "infinity")) { *value = neg ? -HUGE_VAL : HUGE_VAL; return 1; }
        if (!strcmp(low, "nan")) { *value = NAN; return 1; }
    }
    const char *p = s;
    int digits = 0;
    while (is_digit(*p)) { p++; digits++; }
    if (*p == '.') { p++; while (is_digit(*p)) { p++; digits++; } }
    if (!digits) return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!is_digit(*p)) return 0;
        while (is_digit(*p)) p++;
    }
    if (*p) return 0;
    *value = strtod(t, NULL);
    return 1;
}

int steer_learner_format_number(double x, char *out, size_t size) {
    if (isnan(x)) return snprintf(out, size, "nan");
    if (isinf(x)) return snprintf(out, size, x > 0 ? "inf" : "-inf");
    if (x == 0.0) return snprintf(out, size, signbit(x) ? "-0.0" : "0.0");
    char buf[40], d[24];
    int p, e = 0, nd = 0;
    for (p = 1; p <= 17; p++) {
        snprintf(buf, sizeof buf, "%.*e", p - 1, fabs(x));
        if (strtod(buf, NULL) == fabs(x)) break;
    }
    for (char *c = buf; *c && *c != 'e'; c++) if (is_digit(*c)) d[nd++] = *c;
    while (nd > 1 && d[nd - 1] == '0') nd--;
    d[nd] = 0;
    e = atoi(strchr(buf, 'e') + 1);
    int decpt = e + 1, at = 0;
    char body[64];
    if (decpt > -4 && decpt <= 16) {
        if (decpt <= 0) {
            at += sprintf(body + at, "0.");
            for (int i = 0; i < -decpt; i++) body[at++] = '0';
            at += sprintf(body + at, "%s", d);
        } else if (decpt >= nd) {
            at += sprintf(body + at, "%s", d);
            for (int i = 0; i < decpt - nd; i++) body[at++] = '0';
            at += sprintf(body + at, ".0");
        } else {
            at += sprintf(body + at, "%.*s.%s", decpt, d, d + decpt);
        }
    } else {
        at += sprintf(body + at, "%c", d[0]);
        if (nd > 1) at += sprintf(body + at, ".%s", d + 1);
        at += sprintf(body + at, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    }
    body[at] = 0;
    return snprintf(out, size, "%s%s", x < 0 ? "-" : "", body);
}

/* ---- a growing string ----------------------------------------------------------------------- */

typedef struct { char *p; size_t n, cap; } sb;

static void sb_put(sb *b, const char *s, size_t n) {
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->n + n + 1) cap *= 2;
        char *p = (char *)realloc(b->p, cap);
        if (!p) abort();
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = 0;
}

static void sb_puts(sb *b, const char *s) { sb_put(b, s, strlen(s)); }

static void sb_num(sb *b, double x) {
    char t[40];
    sb_put(b, t, (size_t)steer_learner_format_number(x, t, sizeof t));
}

static void sb_fmt(sb *b, const char *fmt, ...) {
    char t[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(t, sizeof t, fmt, ap);
    va_end(ap);
    sb_put(b, t, (size_t)(n < (int)sizeof t ? n : (int)sizeof t - 1));
}

/* ---- JSON as Python's json module reads it, keeping each value's text span ---------------- */

enum { J_OBJ = 'o', J_ARR = 'a', J_STR = 's', J_NUM = 'n', J_BOOL = 'b', J_NULL = 'z' };

typedef struct jn jn;
struct jn {
    int type, is_int, truth;
    double num;
    char *str;             /* J_STR: the decoded text (UTF-8) */
    size_t start, end;     /* the value's span in the text */
    size_t n, cap;
    jn **items;
    jn **keys;             /* J_OBJ: each member's key (a J_STR with its span) */
};

typedef struct {
    const char *t;
    size_t i, len;
    const char *name;
    char *err;
    size_t err_size;
    int failed;
} reader;

static void jn_free(jn *v) {
    if (!v) return;
    for (size_t i = 0; i < v->n; i++) {
        jn_free(v->items[i]);
        if (v->keys) jn_free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    free(v);
}

static jn *bad(reader *r, const char *what) {
    if (!r->failed) snprintf(r->err, r->err_size, "%s: not valid policy JSON (%s: char %zu)", r->name, what, r->i);
    r->failed = 1;
    return NULL;
}

static void ws(reader *r) {
    while (r->i < r->len && strchr(" \t\n\r", r->t[r->i]) && r->t[r->i]) r->i++;
}

static jn *jn_new(int type, size_t start) {
    jn *v = (jn *)calloc(1, sizeof *v);
    if (!v) abort();
    v->type = type;
    v->start = start;
    return v;
}

static void jn_push(jn *v, jn *item, jn *key) {
    if (v->n == v->cap) {
        v->cap = v->cap ? 2 * v->cap : 8;
        v->items = (jn **)realloc(v->items, v->cap * sizeof *v->items);
        if (v->type == J_OBJ) v->keys = (jn **)realloc(v->keys, v->cap * sizeof *v->keys);
        if (!v->items || (v->type == J_OBJ && !v->keys)) abort();
    }
    v->items[v->n] = item;
    if (v->type == J_OBJ) v->keys[v->n] = key;
    v->n++;
}

static int hexval(char c) {
    return is_digit(c) ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}

static jn *read_string(reader *r) {
    jn *v = jn_new(J_STR, r->i);
    sb b = {0};
    sb_put(&b, "", 0);
    r->i++;
    for (;;) {
        if (r->i >= r->len) { free(b.p); jn_free(v); return bad(r, "Unterminated string starting at"); }
        unsigned char c = (unsigned char)r->t[r->i++];
        if (c == '"') break;
        if (c < 0x20) { free(b.p); jn_free(v); return bad(r, "Invalid control character at"); }
        if (c != '\\') { sb_put(&b, (const char *)&c, 1); continue; }
        char e = r->i < r->len ? r->t[r->i++] : 0;
        const char *simple = strchr("\"\\/bfnrt", e);
        if (e && simple) {
            char out = "\"\\/\b\f\n\r\t"[simple - "\"\\/bfnrt"];
            sb_put(&b, &out, 1);
            continue;
        }
        unsigned u = 0;
        for (int k = 0; k < 4; k++) {
            int h = e == 'u' && r->i < r->len ? hexval(r->t[r->i]) : -1;
            if (h < 0) { free(b.p); jn_free(v); return bad(r, "Invalid \\escape"); }
            u = u * 16 + (unsigned)h;
            r->i++;
        }
        char o[4];
        size_t n;
        if (u < 0x80) { o[0] = (char)u; n = 1; }
        else if (u < 0x800) { o[0] = (char)(0xC0 | (u >> 6)); o[1] = (char)(0x80 | (u & 63)); n = 2; }
        else { o[0] = (char)(0xE0 | (u >> 12)); o[1] = (char)(0x80 | ((u >> 6) & 63)); o[2] = (char)(0x80 | (u & 63)); n = 3; }
        sb_put(&b, o, n);
    }
    v->str = b.p;
    v->end = r->i;
    return v;
}

static jn *read_value(reader *r, int depth);

static jn *read_container(reader *r, int depth, int type) {
    jn *v = jn_new(type, r->i);
    char close = type == J_OBJ ? '}' : ']';
    r->i++;
    ws(r);
    if (r->i < r->len && r->t[r->i] == close) { r->i++; v->end = r->i; return v; }
    for (;;) {
        jn *key = NULL;
        if (type == J_OBJ) {
            if (r->i >= r->len || r->t[r->i] != '"') { jn_free(v); return bad(r, "Expecting property name enclosed in double quotes"); }
            key = read_string(r);
            if (!key) { jn_free(v); return NULL; }
            ws(r);
            if (r->i >= r->len || r->t[r->i] != ':') { jn_free(key); jn_free(v); return bad(r, "Expecting ':' delimiter"); }
            r->i++;
            ws(r);
        }
        jn *item = read_value(r, depth + 1);
        if (!item) { jn_free(key); jn_free(v); return NULL; }
        jn_push(v, item, key);
        ws(r);
        if (r->i < r->len && r->t[r->i] == ',') { r->i++; ws(r); continue; }
        if (r->i < r->len && r->t[r->i] == close) { r->i++; break; }
        jn_free(v);
        return bad(r, "Expecting ',' delimiter");
    }
    v->end = r->i;
    return v;
}

static jn *read_value(reader *r, int depth) {
    if (depth > 64) {
        if (!r->failed) snprintf(r->err, r->err_size, "%s: nested more than 64 levels deep", r->name);
        r->failed = 1;
        return NULL;
    }
    if (r->i >= r->len) return bad(r, "Expecting value");
    char c = r->t[r->i];
    if (c == '{') return read_container(r, depth, J_OBJ);
    if (c == '[') return read_container(r, depth, J_ARR);
    if (c == '"') return read_string(r);
    static const char *words[] = {"true", "false", "null"};
    for (int k = 0; k < 3; k++) {
        size_t n = strlen(words[k]);
        if (r->len - r->i >= n && !strncmp(r->t + r->i, words[k], n)) {
            jn *v = jn_new(k == 2 ? J_NULL : J_BOOL, r->i);
            v->truth = k == 0;
            r->i += n;
            v->end = r->i;
            return v;
        }
    }
    static const char *constants[] = {"NaN", "Infinity", "-Infinity"};
    for (int k = 0; k < 3; k++) {
        size_t n = strlen(constants[k]);
        if (r->len - r->i >= n && !strncmp(r->t + r->i, constants[k], n)) return bad(r, "NaN or Infinity is not allowed");
    }
    size_t s = r->i, p = s;
    if (p < r->len && r->t[p] == '-') p++;
    if (p >= r->len || !is_digit(r->t[p])) return bad(r, "Expecting value");
    if (r->t[p] == '0') p++;
    else while (p < r->len && is_digit(r->t[p])) p++;
    int is_int = 1;
    if (p + 1 < r->len && r->t[p] == '.' && is_digit(r->t[p + 1])) {
        is_int = 0;
        p++;
        while (p < r->len && is_digit(r->t[p])) p++;
    }
    if (p < r->len && (r->t[p] == 'e' || r->t[p] == 'E')) {
        size_t q = p + 1;
        if (q < r->len && (r->t[q] == '+' || r->t[q] == '-')) q++;
        if (q < r->len && is_digit(r->t[q])) {
            is_int = 0;
            p = q;
            while (p < r->len && is_digit(r->t[p])) p++;
        }
    }
    jn *v = jn_new(J_NUM, s);
    v->str = (char *)malloc(p - s + 1);
    if (!v->str) abort();
    memcpy(v->str, r->t + s, p - s);
    v->str[p - s] = 0;
    v->num = strtod(v->str, NULL);
    v->is_int = is_int;
    r->i = p;
    v->end = p;
    return v;
}

static const jn *get(const jn *obj, const char *key) {  /* the last of equal keys, as a Python dict */
    if (!obj || obj->type != J_OBJ) return NULL;
    for (size_t i = obj->n; i-- > 0;) if (!strcmp(obj->keys[i]->str, key)) return obj->items[i];
    return NULL;
}

/* ---- repr() of the Python value json.loads gives, for messages ---------------------------- */

static void py_str(sb *b, const char *s) {
    char q = strchr(s, '\'') && !strchr(s, '"') ? '"' : '\'';
    sb_put(b, &q, 1);
    for (const char *c = s; *c; c++) {
        if (*c == q || *c == '\\') { sb_put(b, "\\", 1); sb_put(b, c, 1); }
        else if (*c == '\n') sb_puts(b, "\\n");
        else if (*c == '\r') sb_puts(b, "\\r");
        else if (*c == '\t') sb_puts(b, "\\t");
        else if ((unsigned char)*c < 0x20 || *c == 0x7f) sb_fmt(b, "\\x%02x", (unsigned char)*c);
        else sb_put(b, c, 1);
    }
    sb_put(b, &q, 1);
}

static void py_repr(sb *b, const jn *v) {
    switch (v->type) {
    case J_STR: py_str(b, v->str); break;
    case J_BOOL: sb_puts(b, v->truth ? "True" : "False"); break;
    case J_NULL: sb_puts(b, "None"); break;
    case J_NUM:
        if (v->is_int) {
            const char *s = v->str;
            int neg = *s == '-';
            if (neg) s++;
            if (!strcmp(s, "0")) neg = 0;
            if (neg) sb_puts(b, "-");
            sb_puts(b, s);
        } else {
            sb_num(b, v->num);
        }
        break;
    case J_ARR:
        sb_puts(b, "[");
        for (size_t i = 0; i < v->n; i++) { if (i) sb_puts(b, ", "); py_repr(b, v->items[i]); }
        sb_puts(b, "]");
        break;
    default:
        sb_puts(b, "{");
        for (size_t i = 0; i < v->n; i++) {
            if (i) sb_puts(b, ", ");
            py_str(b, v->keys[i]->str);
            sb_puts(b, ": ");
            py_repr(b, v->items[i]);
        }
        sb_puts(b, "}");
    }
}

/* ---- the learner ---------------------------------------------------------------------------- */

struct steer_learner {
    size_t n_axes, S, A;
    double **edges;
    size_t *n_edges, *cells, *strides;
    int clip;
    double *values, *q, *ssd;
    int64_t *n;
    int rule, clock_global, round_robin;  /* rule: 0 egreedy, 1 ucb, 2 eta-ucb */
    double epsilon, c, gamma;
    int64_t eta, seed, stream, updates;
    uint64_t state, inc;
    long s, a, pending;  /* the pair being played (s -1: between episodes); the pending pair's state */
    double *scores, *counts;
    char *text;  /* the file as read, and its parts kept as they were */
    size_t actions_at[2], grid_at[2];
    sb meta_rest;  /* the members of meta other than learner, as they were */
};

typedef struct {
    char *err;
    size_t size;
} msg;

static int fail(msg *m, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->err, m->size, fmt, ap);
    va_end(ap);
    return 0;
}

static int finite_num(const jn *v) { return v && v->type == J_NUM && isfinite(v->num); }

static const char *type_name(const jn *v) {
    switch (v->type) {
    case J_STR: return "str";
    case J_BOOL: return "bool";
    case J_NULL: return "NoneType";
    case J_OBJ: return "dict";
    case J_NUM: return v->is_int ? "int" : "float";
    default: return "list";
    }
}

static void tuple_repr(sb *b, const double *xs, size_t n) {
    sb_puts(b, "(");
    for (size_t i = 0; i < n; i++) { if (i) sb_puts(b, ", "); sb_num(b, xs[i]); }
    sb_puts(b, n == 1 ? ",)" : ")");
}

static void label(sb *b, const jn *name) {
    if (name->type == J_STR) { py_str(b, name->str); return; }
    sb inner = {0};
    py_repr(&inner, name);
    py_str(b, inner.p);
    free(inner.p);
}

static int read_grid(steer_learner *l, const jn *g, const char *where, msg *m) {
    if (g->type != J_OBJ) return fail(m, "%s: must be an object", where);
    const jn *axes = get(g, "axes");
    if (!axes) return fail(m, "%s: malformed grid (KeyError: 'axes')", where);
    if (axes->type != J_ARR) return fail(m, "%s: malformed grid (TypeError: axes is not a list)", where);
    l->n_axes = axes->n;
    l->edges = (double **)calloc(axes->n + 1, sizeof *l->edges);
    l->n_edges = (size_t *)calloc(axes->n + 1, sizeof(size_t));
    l->cells = (size_t *)calloc(axes->n + 1, sizeof(size_t));
    l->strides = (size_t *)calloc(axes->n + 1, sizeof(size_t));
    for (size_t k = 0; k < axes->n; k++) {
        const jn *a = axes->items[k];
        if (a->type != J_OBJ) return fail(m, "%s: malformed grid (TypeError: an axis is not an object)", where);
        static const char *keys[] = {"name", "unit", "edges"};
        for (int j = 0; j < 3; j++) if (!get(a, keys[j])) return fail(m, "%s: malformed grid (KeyError: '%s')", where, keys[j]);
        const jn *list = get(a, "edges");
        if (list->type != J_ARR) return fail(m, "%s: malformed grid (TypeError: edges is not a list)", where);
        double *e = (double *)calloc(list->n + 1, sizeof(double));
        l->edges[k] = e;
        l->n_edges[k] = list->n;
        for (size_t j = 0; j < list->n; j++) {
            const jn *x = list->items[j];
            if (x->type == J_STR && (!strcmp(x->str, "+inf") || !strcmp(x->str, "-inf") || !strcmp(x->str, "inf"))) {
                e[j] = x->str[0] == '-' ? -HUGE_VAL : HUGE_VAL;
            } else if (finite_num(x)) {
                e[j] = x->num;
            } else {
                sb b = {0};
                py_repr(&b, x);
                if (b.n > 60) b.p[60] = 0;
                fail(m, "%s.axes[%zu].edges: edge must be a finite number or '+inf'/'-inf', got %s", where, k, b.p);
                free(b.p);
                return 0;
            }
        }
        sb b = {0};
        label(&b, get(a, "name"));
        int ok = 1;
        if (list->n < 2) ok = fail(m, "%s: axis %s: needs at least 2 edges, got %zu", where, b.p, list->n);
        for (size_t j = 1; ok && j < list->n; j++) {
            if (!(e[j] > e[j - 1])) {
                sb t = {0};
                tuple_repr(&t, e, list->n);
                ok = fail(m, "%s: axis %s: edges must be strictly increasing, got %s", where, b.p, t.p);
                free(t.p);
            }
        }
        for (size_t j = 1; ok && j + 1 < list->n; j++) if (isinf(e[j])) ok = 0;
        if (ok && (e[0] == HUGE_VAL || e[list->n - 1] == -HUGE_VAL)) ok = 0;
        if (!ok && m->err[0] == 0) fail(m, "%s: axis %s: only the first edge may be -inf and the last +inf", where, b.p);
        free(b.p);
        if (!ok) return 0;
        l->cells[k] = list->n - 1;
    }
    if (!axes->n) return fail(m, "%s: grid: needs at least one axis", where);
    const jn *outside = get(g, "outside");
    l->clip = !outside || (outside->type == J_STR && !strcmp(outside->str, "clip"));
    if (!l->clip && !(outside->type == J_STR && !strcmp(outside->str, "report"))) {
        sb b = {0};
        py_repr(&b, outside);
        fail(m, "%s: grid: outside must be 'clip' or 'report', got %s", where, b.p);
        free(b.p);
        return 0;
    }
    l->strides[l->n_axes - 1] = 1;
    for (size_t k = l->n_axes - 1; k-- > 0;) l->strides[k] = l->strides[k + 1] * l->cells[k + 1];
    l->S = l->strides[0] * l->cells[0];
    return 1;
}

static int read_actions(steer_learner *l, const jn *a, const char *where, msg *m) {
    if (a->type != J_OBJ) return fail(m, "%s: must be an object", where);
    const jn *values = get(a, "values");
    if (!values) return fail(m, "%s: malformed action set (KeyError: 'values')", where);
    int numbers = values->type == J_ARR;
    for (size_t i = 0; numbers && i < values->n; i++) numbers = values->items[i]->type == J_NUM;
    if (!numbers) {
        sb b = {0};
        py_repr(&b, values);
        fail(m, "%s.values: must be numbers, got %s", where, b.p);
        free(b.p);
        return 0;
    }
    if (!get(a, "name")) return fail(m, "%s: malformed action set (KeyError: 'name')", where);
    if (!get(a, "unit")) return fail(m, "%s: malformed action set (KeyError: 'unit')", where);
    sb b = {0};
    label(&b, get(a, "name"));
    l->A = values->n;
    l->values = (double *)calloc(values->n + 1, sizeof(double));
    int ok = 1;
    for (size_t i = 0; i < values->n; i++) { l->values[i] = values->items[i]->num; ok = ok && isfinite(l->values[i]); }
    if (!values->n) fail(m, "%s: action set %s: needs at least one value", where, b.p);
    else if (!ok) {
        sb t = {0};
        tuple_repr(&t, l->values, values->n);
        fail(m, "%s: action set %s: values must be finite, got %s", where, b.p, t.p);
        free(t.p);
    }
    free(b.p);
    return values->n && ok;
}

static int is_count(const jn *x) {
    if (x->type != J_NUM || !x->is_int) return 0;
    const char *s = x->str;
    if (*s == '-') return !strcmp(s, "-0");
    size_t n = strlen(s);
    return n < 19 || (n == 19 && strcmp(s, "9223372036854775808") < 0);
}

static int read_table(const jn *rows, size_t S, size_t A, const char *where, int ints, double *out, int64_t *counts,
                      msg *m) {
    if (rows->type != J_ARR || rows->n != S) {
        if (rows->type == J_ARR) return fail(m, "%s: expected %zu rows of %zu, got %zu rows", where, S, A, rows->n);
        return fail(m, "%s: expected %zu rows of %zu, got %s rows", where, S, A, type_name(rows));
    }
    for (size_t i = 0; i < S; i++) {
        const jn *row = rows->items[i];
        if (row->type != J_ARR || row->n != A) return fail(m, "%s[%zu]: expected %zu values", where, i, A);
        for (size_t j = 0; j < A; j++) {
            const jn *x = row->items[j];
            if (ints ? !is_count(x) : !finite_num(x)) {
                sb b = {0};
                py_repr(&b, x);
                fail(m, "%s[%zu]: bad value %s (expected a finite %s)", where, i, b.p,
                     ints ? "count in [0, 2\xe2\x81\xb6\xc2\xb3)" : "number");
                free(b.p);
                return 0;
            }
            if (ints) counts[i * A + j] = strtoll(x->str, NULL, 10);
            else out[i * A + j] = x->num;
        }
    }
    return 1;
}

static int int53(const jn *v, int lo) {
    if (!v || v->type != J_NUM || !v->is_int) return 0;
    if (v->str[0] == '-') return lo == 0 && !strcmp(v->str, "-0");
    size_t n = strlen(v->str);
    if (n > 16 || (n == 16 && strcmp(v->str, "9007199254740992") >= 0)) return 0;
    return strtoll(v->str, NULL, 10) >= lo;
}

static int one_of(const jn *v, const char *a, const char *b, const char *c) {
    return v->type == J_STR && (!strcmp(v->str, a) || !strcmp(v->str, b) || (c && !strcmp(v->str, c)));
}

static int read_settings(steer_learner *l, const jn *d, const char *w, msg *m) {
    if (d->type != J_OBJ) return fail(m, "%s: must be an object", w);
    static const char *keys[] = {"rule", "epsilon", "eta", "c", "clock", "gamma", "first_action", "seed", "stream"};
    for (int k = 0; k < 9; k++) if (!get(d, keys[k])) return fail(m, "%s: missing key '%s'", w, keys[k]);
    if (!one_of(get(d, "rule"), "egreedy", "ucb", "eta-ucb")) return fail(m, "%s.rule: must be one of egreedy, ucb, eta-ucb", w);
    if (!one_of(get(d, "clock"), "global", "state", NULL)) return fail(m, "%s.clock: must be one of global, state", w);
    if (!one_of(get(d, "first_action"), "rule", "round-robin", NULL)) {
        return fail(m, "%s.first_action: must be one of rule, round-robin", w);
    }
    const jn *e = get(d, "epsilon"), *g = get(d, "gamma"), *c = get(d, "c");
    if (!(e->type == J_NUM && e->num >= 0.0 && e->num <= 1.0)) return fail(m, "%s.epsilon: must be a number in [0, 1]", w);
    if (!(g->type == J_NUM && g->num >= 0.0 && g->num <= 1.0)) return fail(m, "%s.gamma: must be a number in [0, 1]", w);
    if (!(c->type == J_NUM && c->num >= 0.0 && c->num <= 1e300)) return fail(m, "%s.c: must be a number in [0, 1e300]", w);
    if (!int53(get(d, "eta"), 1)) return fail(m, "%s.eta: must be an integer in [1, 2^53)", w);
    if (!int53(get(d, "seed"), 0)) return fail(m, "%s.seed: must be an integer in [0, 2^53)", w);
    if (!int53(get(d, "stream"), 0)) return fail(m, "%s.stream: must be an integer in [0, 2^53)", w);
    const char *rule = get(d, "rule")->str;
    l->rule = !strcmp(rule, "egreedy") ? 0 : !strcmp(rule, "ucb") ? 1 : 2;
    l->clock_global = !strcmp(get(d, "clock")->str, "global");
    l->round_robin = !strcmp(get(d, "first_action")->str, "round-robin");
    l->epsilon = e->num;
    l->gamma = g->num;
    l->c = c->num;
    l->eta = strtoll(get(d, "eta")->str, NULL, 10);
    l->seed = strtoll(get(d, "seed")->str, NULL, 10);
    l->stream = strtoll(get(d, "stream")->str, NULL, 10);
    return 1;
}

static int build(steer_learner *l, const jn *doc, const char *where, msg *m) {
    char w[1024];
    if (doc->type != J_OBJ) return fail(m, "%s: not a JSON object", where);
    if (!get(doc, "format")) {
        return fail(m, "%s: not a steer-policy file (no 'format' key; a policy is the policy.json a learning run writes)",
                    where);
    }
    static const char *keys[] = {"format", "version", "grid", "actions", "q", "counts", "meta"};
    for (int k = 0; k < 7; k++) if (!get(doc, keys[k])) return fail(m, "%s: missing key '%s'", where, keys[k]);
    const jn *format = get(doc, "format"), *version = get(doc, "version");
    if (!(format->type == J_STR && !strcmp(format->str, "steer-policy"))) {
        sb b = {0};
        py_repr(&b, format);
        fail(m, "%s: format is %s, expected 'steer-policy'", where, b.p);
        free(b.p);
        return 0;
    }
    if (!(version->type == J_NUM && version->num == 1.0)) {
        sb b = {0};
        py_repr(&b, version);
        fail(m, "%s: version %s not supported (this build reads 1)", where, b.p);
        free(b.p);
        return 0;
    }
    snprintf(w, sizeof w, "%s.grid", where);
    if (!read_grid(l, get(doc, "grid"), w, m)) return 0;
    snprintf(w, sizeof w, "%s.actions", where);
    if (!read_actions(l, get(doc, "actions"), w, m)) return 0;
    size_t S = l->S, A = l->A;
    l->q = (double *)calloc(S * A, sizeof(double));
    l->ssd = (double *)calloc(S * A, sizeof(double));
    l->n = (int64_t *)calloc(S * A, sizeof(int64_t));
    l->scores = (double *)calloc(A, sizeof(double));
    l->counts = (double *)calloc(A, sizeof(double));
    if (!l->q || !l->ssd || !l->n || !l->scores || !l->counts) abort();
    snprintf(w, sizeof w, "%s.q", where);
    if (!read_table(get(doc, "q"), S, A, w, 0, l->q, NULL, m)) return 0;
    snprintf(w, sizeof w, "%s.counts", where);
    if (!read_table(get(doc, "counts"), S, A, w, 1, NULL, l->n, m)) return 0;
    const jn *meta = get(doc, "meta");
    if (meta->type != J_OBJ) return fail(m, "%s.meta: must be an object", where);
    const jn *learner = get(meta, "learner");
    if (!learner) return fail(m, "%s: meta.learner missing (a learner's policy comes from steer learner export)", where);
    snprintf(w, sizeof w, "%s.meta.learner", where);
    if (!read_settings(l, learner, w, m)) return 0;
    const jn *ssd = get(learner, "ssd");
    if (ssd) {
        int ok = ssd->type == J_ARR && ssd->n == S;
        for (size_t i = 0; ok && i < S; i++) {
            const jn *row = ssd->items[i];
            ok = row->type == J_ARR && row->n == A;
            for (size_t j = 0; ok && j < A; j++) {
                ok = finite_num(row->items[j]) && row->items[j]->num >= 0.0;
                if (ok) l->ssd[i * A + j] = row->items[j]->num;
            }
        }
        if (!ok) return fail(m, "%s.ssd: expected %zu rows of %zu finite numbers \xe2\x89\xa5 0", w, S, A);
    }
    steer_pcg32_seed(&l->state, &l->inc, (uint64_t)l->seed, (uint64_t)l->stream);
    const jn *rng = get(learner, "rng");
    if (rng) {
        int ok = rng->type == J_STR && strlen(rng->str) == 16;
        for (int i = 0; ok && i < 16; i++) ok = is_digit(rng->str[i]) || (rng->str[i] >= 'a' && rng->str[i] <= 'f');
        if (!ok) return fail(m, "%s.rng: must be 16 lowercase hexadecimal digits", w);
        l->state = strtoull(rng->str, NULL, 16);
    }
    l->updates = 0;
    for (size_t i = 0; i < S * A; i++) l->updates += l->n[i];
    const jn *actions = get(doc, "actions"), *grid = get(doc, "grid");
    l->actions_at[0] = actions->start;
    l->actions_at[1] = actions->end;
    l->grid_at[0] = grid->start;
    l->grid_at[1] = grid->end;
    for (size_t i = 0; i < meta->n; i++) {
        if (!strcmp(meta->keys[i]->str, "learner")) continue;
        sb_puts(&l->meta_rest, "  ");
        sb_put(&l->meta_rest, l->text + meta->keys[i]->start, meta->keys[i]->end - meta->keys[i]->start);
        sb_puts(&l->meta_rest, ": ");
        sb_put(&l->meta_rest, l->text + meta->items[i]->start, meta->items[i]->end - meta->items[i]->start);
        sb_puts(&l->meta_rest, ",\n");
    }
    l->s = -1;
    l->pending = -1;
    return 1;
}

steer_learner *steer_learner_parse(const char *text, size_t length, const char *name, char *err, size_t err_size) {
    reader r = {text, 0, length, name, err, err_size, 0};
    msg m = {err, err_size};
    err[0] = 0;
    ws(&r);
    jn *doc = read_value(&r, 0);
    if (doc) {
        ws(&r);
        if (r.i != r.len) { jn_free(doc); doc = bad(&r, "Extra data"); }
    }
    if (!doc) return NULL;
    steer_learner *l = (steer_learner *)calloc(1, sizeof *l);
    if (!l) abort();
    l->text = (char *)malloc(length + 1);
    if (!l->text) abort();
    memcpy(l->text, text, length);
    l->text[length] = 0;
    int ok = build(l, doc, name, &m);
    jn_free(doc);
    if (!ok) { steer_learner_free(l); return NULL; }
    return l;
}

steer_learner *steer_learner_load(const char *path, char *err, size_t err_size) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_size, errno == ENOENT ? "%s: no such policy file" : "%s: cannot read policy file", path);
        return NULL;
    }
    sb b = {0};
    char chunk[65536];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) sb_put(&b, chunk, n);
    fclose(f);
    steer_learner *l = steer_learner_parse(b.p ? b.p : "", b.n, path, err, err_size);
    free(b.p);
    return l;
}

void steer_learner_free(steer_learner *l) {
    if (!l) return;
    for (size_t k = 0; l->edges && k < l->n_axes; k++) free(l->edges[k]);
    free(l->edges);
    free(l->n_edges);
    free(l->cells);
    free(l->strides);
    free(l->values);
    free(l->q);
    free(l->ssd);
    free(l->n);
    free(l->scores);
    free(l->counts);
    free(l->text);
    free(l->meta_rest.p);
    free(l);
}

size_t steer_learner_variables(const steer_learner *l) { return l->n_axes; }

double steer_learner_value(const steer_learner *l, long a) { return l->values[a]; }

static long state_of(const steer_learner *l, const double *x) {
    long s = 0;
    for (size_t k = 0; k < l->n_axes; k++) {
        const double *e = l->edges[k];
        size_t lo = 0, hi = l->n_edges[k], c = l->cells[k];
        double v = x[k];
        while (lo < hi) {
            size_t mid = (lo + hi) / 2;
            if (v < e[mid]) hi = mid;
            else lo = mid + 1;
        }
        long i = (long)lo - 1;
        if (i < 0 || i >= (long)c) {
            if (i >= (long)c && v == HUGE_VAL && e[c] == HUGE_VAL) i = (long)c - 1;
            else if (l->clip) i = i < 0 ? 0 : (long)c - 1;
            else return -1;
        }
        s += i * (long)l->strides[k];
    }
    return s;
}

static double draw(steer_learner *l) { return steer_pcg32_next(&l->state, l->inc) * 2.3283064365386963e-10; }

static long argmax_random(steer_learner *l, const double *row) {
    size_t A = l->A, tied = 0;
    long first = -1;
    double best = row[0];
    for (size_t a = 1; a < A; a++) if (row[a] > best) best = row[a];
    for (size_t a = 0; a < A; a++) if (row[a] == best) { if (first < 0) first = (long)a; tied++; }
    if (tied == 1) return first;
    long k = (long)(draw(l) * (double)tied);
    for (long a = first;; a++) if (row[a] == best && k-- == 0) return a;
}

static double *visits(steer_learner *l, long s) {
    for (size_t a = 0; a < l->A; a++) l->counts[a] = (double)l->n[s * (long)l->A + (long)a];
    if (l->pending == s) l->counts[l->a] += 1.0;
    return l->counts;
}

static long ucb(steer_learner *l, long s) {
    size_t A = l->A;
    double *c = visits(l, s), total = 0.0;
    int zeros = 0;
    for (size_t a = 0; a < A; a++) { zeros += c[a] == 0.0; total += c[a]; }
    if (zeros) {
        for (size_t a = 0; a < A; a++) l->scores[a] = c[a] == 0.0 ? 1.0 : 0.0;
        return argmax_random(l, l->scores);
    }
    uint64_t u = l->clock_global ? (uint64_t)l->updates : (uint64_t)total;
    double log_term = l->c * steer_log_int(u + 1);
    for (size_t a = 0; a < A; a++) l->scores[a] = l->q[s * (long)A + (long)a] + sqrt(log_term / c[a]);
    return argmax_random(l, l->scores);
}

static long eta_ucb(steer_learner *l, long s) {
    long A = (long)l->A;
    double *c = visits(l, s), low = HUGE_VAL;
    int64_t visit = 0;
    for (long a = 0; a < A; a++) { visit += (int64_t)c[a]; if (c[a] < low) low = c[a]; }
    if (A < 2 || visit == 0 || visit % l->eta || low < 2.0) return ucb(l, s);
    const double *q = l->q + s * A;
    long a1 = 0, a2;
    for (long a = 1; a < A; a++) if (q[a] > q[a1]) a1 = a;
    a2 = a1 == 0 ? 1 : 0;
    for (long a = 0; a < A; a++) if (a != a1 && q[a] > q[a2]) a2 = a;
    int64_t k1 = l->n[s * A + a1], k2 = l->n[s * A + a2];
    double v1 = k1 > 1 ? l->ssd[s * A + a1] / (double)(k1 - 1) : NAN;
    double v2 = k2 > 1 ? l->ssd[s * A + a2] / (double)(k2 - 1) : NAN;
    if (k1 < 2 || k2 < 2 || !isfinite(v1) || !isfinite(v2)) return k1 <= k2 ? a1 : a2;
    return v1 / (double)(k1 * k1) > v2 / (double)(k2 * k2) ? a1 : a2;
}

static long select_action(steer_learner *l, long s) {
    long a;
    if (l->rule == 0) {
        if (draw(l) < l->epsilon) {
            a = (long)(draw(l) * (double)l->A);
            if (a > (long)l->A - 1) a = (long)l->A - 1;
        } else {
            a = argmax_random(l, l->q + s * (long)l->A);
        }
    } else {
        a = l->rule == 1 ? ucb(l, s) : eta_ucb(l, s);
    }
    l->pending = s;
    return a;
}

static void update(steer_learner *l, long s, long a, double r, long s2, long a2, int terminated) {
    long i = s * (long)l->A + a;
    double q_sa = l->q[i];
    double target = terminated ? r : r + l->gamma * l->q[s2 * (long)l->A + a2];
    double delta = target - q_sa;
    int64_t k = l->n[i] + 1;
    l->n[i] = k;
    double q = q_sa + delta / (double)k;
    l->q[i] = q;
    l->ssd[i] += (target - q) * delta;
    l->updates++;
}

long steer_learner_step(steer_learner *l, const double *x, double reward, int done, char *err, size_t err_size) {
    for (size_t k = 0; k < l->n_axes; k++) {
        if (isnan(x[k])) { snprintf(err, err_size, "a state variable is NaN"); return -2; }
    }
    long s = state_of(l, x);
    if (l->s < 0) {
        if (done != 0) { snprintf(err, err_size, "an episode's first line must have done 0"); return -2; }
        if (s < 0) { snprintf(err, err_size, "the state lies outside the grid"); return -2; }
        long a;
        if (l->round_robin) {
            int64_t total = 0;
            for (size_t b = 0; b < l->A; b++) total += l->n[s * (long)l->A + (long)b];
            a = (long)(total % (int64_t)l->A);
            l->pending = s;
        } else {
            a = select_action(l, s);
        }
        l->s = s;
        l->a = a;
        return a;
    }
    if (!isfinite(reward)) { snprintf(err, err_size, "the reward is not finite"); return -2; }
    if (done == 1) {
        update(l, l->s, l->a, reward, 0, 0, 1);
        l->s = -1;
        l->pending = -1;
        return -1;
    }
    if (s < 0) { snprintf(err, err_size, "the state lies outside the grid"); return -2; }
    long a2 = select_action(l, s);
    update(l, l->s, l->a, reward, s, a2, 0);
    if (done == 2) {
        l->s = -1;
        l->pending = -1;
        return -1;
    }
    l->s = s;
    l->a = a2;
    return a2;
}

static void rows(sb *b, const steer_learner *l, const double *table, const int64_t *ints, const char *indent) {
    sb_puts(b, "[\n");
    for (size_t s = 0; s < l->S; s++) {
        sb_puts(b, indent);
        sb_puts(b, " [");
        for (size_t a = 0; a < l->A; a++) {
            if (a) sb_puts(b, ", ");
            if (ints) sb_fmt(b, "%lld", (long long)ints[s * l->A + a]);
            else sb_num(b, table[s * l->A + a]);
        }
        sb_puts(b, s + 1 < l->S ? "],\n" : "]\n");
    }
    sb_puts(b, indent);
    sb_puts(b, "]");
}

char *steer_learner_text(const steer_learner *l) {
    sb b = {0};
    sb_puts(&b, "{\n \"actions\": ");
    sb_put(&b, l->text + l->actions_at[0], l->actions_at[1] - l->actions_at[0]);
    sb_puts(&b, ",\n \"counts\": ");
    rows(&b, l, NULL, l->n, " ");
    sb_puts(&b, ",\n \"format\": \"steer-policy\",\n \"grid\": ");
    sb_put(&b, l->text + l->grid_at[0], l->grid_at[1] - l->grid_at[0]);
    sb_puts(&b, ",\n \"meta\": {\n");
    if (l->meta_rest.p) sb_puts(&b, l->meta_rest.p);
    sb_puts(&b, "  \"learner\": {\n   \"c\": ");
    sb_num(&b, l->c);
    sb_fmt(&b, ",\n   \"clock\": \"%s\",\n   \"epsilon\": ", l->clock_global ? "global" : "state");
    sb_num(&b, l->epsilon);
    sb_fmt(&b, ",\n   \"eta\": %lld,\n   \"first_action\": \"%s\",\n   \"gamma\": ", (long long)l->eta,
           l->round_robin ? "round-robin" : "rule");
    sb_num(&b, l->gamma);
    static const char *names[] = {"egreedy", "ucb", "eta-ucb"};
    sb_fmt(&b, ",\n   \"rng\": \"%016llx\",\n   \"rule\": \"%s\",\n   \"seed\": %lld,\n   \"ssd\": ",
           (unsigned long long)l->state, names[l->rule], (long long)l->seed);
    rows(&b, l, l->ssd, NULL, "   ");
    sb_fmt(&b, ",\n   \"stream\": %lld\n  }\n },\n \"q\": ", (long long)l->stream);
    rows(&b, l, l->q, NULL, " ");
    sb_puts(&b, ",\n \"version\": 1\n}\n");
    return b.p;
}

int steer_learner_save(const steer_learner *l, const char *path, char *err, size_t err_size) {
    char *text = steer_learner_text(l);
    size_t n = strlen(path) + 8;
    char *tmp = (char *)malloc(n);
    if (!tmp) abort();
    snprintf(tmp, n, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    int ok = f && fputs(text, f) >= 0;
    if (f) ok = fclose(f) == 0 && ok;
    ok = ok && rename(tmp, path) == 0;
    if (!ok) { snprintf(err, err_size, "%s: cannot write", path); remove(tmp); }
    free(tmp);
    free(text);
    return ok ? 0 : -1;
}
