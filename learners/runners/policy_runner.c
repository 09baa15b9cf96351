/* Steer policy runner for C and C++ (C99, standard library only). See policy_runner.h. */
#include "policy_runner.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct steer_policy {
    size_t n_axes;
    double **edges;   /* edges[k]: n_edges[k] cell boundaries of variable k */
    long *n_edges;
    long *cells;      /* n_edges - 1 */
    long *strides;    /* row-major */
    double *table;    /* the action value of each state */
    long n_table;
};

/* ---- a small JSON reader (only what a policy file needs) ---------------------------------- */

enum { J_NULL, J_FALSE, J_TRUE, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct jv {
    int type;
    double num;
    char *str;          /* J_STR: UTF-8, NUL-terminated */
    struct jv **items;  /* J_ARR, J_OBJ */
    char **keys;        /* J_OBJ */
    size_t n, cap;
} jv;

typedef struct {
    const char *start, *p, *end;
    int failed, deep;  /* not valid JSON; nested more than STEER_DEPTH levels */
} reader;

#define STEER_DEPTH 64  /* deepest nesting of JSON arrays and objects accepted */

static void jv_free(jv *v) {
    size_t i;
    if (!v) return;
    for (i = 0; i < v->n; i++) {
        jv_free(v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    free(v);
}

static void *fail(reader *r) {
    r->failed = 1;
    return NULL;
}

/* Strict UTF-8, as Python decodes it: no overlong forms, no surrogates, nothing above U+10FFFF. */
static int utf8_valid(const unsigned char *s, size_t n) {
    size_t i = 0;
    while (i < n) {
        unsigned char c = s[i];
        size_t k, more;
        unsigned char lo = 0x80, hi = 0xBF;
        if (c < 0x80) { i++; continue; }
        if (c >= 0xC2 && c <= 0xDF) more = 1;
        else if (c >= 0xE0 && c <= 0xEF) {
            more = 2;
            if (c == 0xE0) lo = 0xA0;
            if (c == 0xED) hi = 0x9F;
        } else if (c >= 0xF0 && c <= 0xF4) {
            more = 3;
            if (c == 0xF0) lo = 0x90;
            if (c == 0xF4) hi = 0x8F;
        } else return 0;
        if (n - i <= more) return 0;
        if (s[i + 1] < lo || s[i + 1] > hi) return 0;
        for (k = 2; k <= more; k++)
            if (s[i + k] < 0x80 || s[i + k] > 0xBF) return 0;
        i += more + 1;
    }
    return 1;
}

static void skip_ws(reader *r) {
    while (r->p < r->end && (*r->p == ' ' || *r->p == '\t' || *r->p == '\n' || *r->p == '\r')) r->p++;
}

static jv *jv_new(int type) {
    jv *v = (jv *)calloc(1, sizeof(jv));
    if (v) v->type = type;
    return v;
}

static int jv_push(jv *v, jv *item, char *key) {
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 8;
        jv **items = (jv **)realloc(v->items, cap * sizeof(jv *));
        if (!items) return 0;
        v->items = items;
        if (v->type == J_OBJ) {
            char **keys = (char **)realloc(v->keys, cap * sizeof(char *));
            if (!keys) return 0;
            v->keys = keys;
        }
        v->cap = cap;
    }
    v->items[v->n] = item;
    if (v->type == J_OBJ) v->keys[v->n] = key;
    v->n++;
    return 1;
}

static int hex4(reader *r, unsigned *out) {
    unsigned u = 0;
    int i;
    if (r->end - r->p < 4) return 0;
    for (i = 0; i < 4; i++) {
        char c = *r->p++;
        u <<= 4;
        if (c >= '0' && c <= '9') u |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f') u |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F') u |= (unsigned)(c - 'A' + 10);
        else return 0;
    }
    *out = u;
    return 1;
}

static size_t utf8(unsigned u, char *out) {
    if (u < 0x80) { out[0] = (char)u; return 1; }
    if (u < 0x800) { out[0] = (char)(0xC0 | (u >> 6)); out[1] = (char)(0x80 | (u & 0x3F)); return 2; }
    if (u < 0x10000) {
        out[0] = (char)(0xE0 | (u >> 12)); out[1] = (char)(0x80 | ((u >> 6) & 0x3F));
        out[2] = (char)(0x80 | (u & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | (u >> 18)); out[1] = (char)(0x80 | ((u >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((u >> 6) & 0x3F)); out[3] = (char)(0x80 | (u & 0x3F));
    return 4;
}

/* A string that held U+0000: it can equal no key or word a policy has (C strings end at NUL). */
static char *nul_string(char *s) {
    char *t = (char *)realloc(s, 3);
    if (t) { t[0] = t[1] = 0x7f; t[2] = 0; }
    return t;
}

static char *read_string(reader *r) {  /* at the opening quote */
    size_t cap = 16, n = 0;
    int nul = 0;
    char *s = (char *)malloc(cap);
    r->p++;
    while (s) {
        char c;
        if (r->p >= r->end) { free(s); return (char *)fail(r); }
        c = *r->p++;
        if (n + 5 > cap) {
            char *t = (char *)realloc(s, cap *= 2);
            if (!t) { free(s); return NULL; }
            s = t;
        }
        if (c == '"') { s[n] = 0; return nul ? nul_string(s) : s; }
        if ((unsigned char)c < 0x20) { free(s); return (char *)fail(r); }
        if (c != '\\') { s[n++] = c; continue; }
        if (r->p >= r->end) break;
        c = *r->p++;
        switch (c) {
        case '"': case '\\': case '/': s[n++] = c; break;
        case 'b': s[n++] = '\b'; break;
        case 'f': s[n++] = '\f'; break;
        case 'n': s[n++] = '\n'; break;
        case 'r': s[n++] = '\r'; break;
        case 't': s[n++] = '\t'; break;
        case 'u': {
            unsigned u, lo;
            if (!hex4(r, &u)) { free(s); return (char *)fail(r); }
            if (u >= 0xD800 && u < 0xDC00 && r->end - r->p >= 6 && r->p[0] == '\\' && r->p[1] == 'u') {
                const char *back = r->p;
                r->p += 2;
                if (hex4(r, &lo) && lo >= 0xDC00 && lo < 0xE000) u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
                else r->p = back;
            }
            if (u == 0) nul = 1;
            n += utf8(u, s + n);
            break;
        }
        default: free(s); return (char *)fail(r);
        }
    }
    free(s);
    return (char *)fail(r);
}

static jv *read_value(reader *r, int depth);

static jv *read_number(reader *r) {
    const char *start = r->p, *q = r->p;
    char buf[512];
    int is_int = 1;
    jv *v;
    if (q < r->end && *q == '-') q++;
    if (q < r->end && *q == '0') q++;
    else if (q < r->end && *q >= '1' && *q <= '9') while (q < r->end && *q >= '0' && *q <= '9') q++;
    else {
        return (jv *)fail(r);
    }
    if (q < r->end && *q == '.' && q + 1 < r->end && q[1] >= '0' && q[1] <= '9') {
        is_int = 0;
        q++;
        while (q < r->end && *q >= '0' && *q <= '9') q++;
    }
    if (q < r->end && (*q == 'e' || *q == 'E')) {
        const char *e = q + 1;
        if (e < r->end && (*e == '+' || *e == '-')) e++;
        if (e < r->end && *e >= '0' && *e <= '9') {
            is_int = 0;
            q = e;
            while (q < r->end && *q >= '0' && *q <= '9') q++;
        }
    }
    r->p = q;
    v = jv_new(J_NUM);
    if (!v) return NULL;
    if ((size_t)(q - start) < sizeof buf) {
        memcpy(buf, start, (size_t)(q - start));
        buf[q - start] = 0;
        v->num = strtod(buf, NULL);
    } else {
        char *big = (char *)malloc((size_t)(q - start) + 1);
        if (!big) { free(v); return NULL; }
        memcpy(big, start, (size_t)(q - start));
        big[q - start] = 0;
        v->num = strtod(big, NULL);
        free(big);
    }
    if (is_int && v->num == 0.0) v->num = 0.0;  /* JSON -0 is Python's int 0, which is +0.0 */
    return v;
}

static jv *read_container(reader *r, int depth, int type) {
    char close = type == J_ARR ? ']' : '}';
    jv *v = jv_new(type);
    if (!v) return NULL;
    r->p++;
    skip_ws(r);
    if (r->p < r->end && *r->p == close) { r->p++; return v; }
    for (;;) {
        char *key = NULL;
        jv *item;
        skip_ws(r);
        if (type == J_OBJ) {
            if (r->p >= r->end || *r->p != '"') { jv_free(v); return (jv *)fail(r); }
            key = read_string(r);
            if (!key) { jv_free(v); return NULL; }
            skip_ws(r);
            if (r->p >= r->end || *r->p != ':') { free(key); jv_free(v); return (jv *)fail(r); }
            r->p++;
        }
        item = read_value(r, depth + 1);
        if (!item || !jv_push(v, item, key)) { jv_free(item); free(key); jv_free(v); return NULL; }
        skip_ws(r);
        if (r->p < r->end && *r->p == ',') { r->p++; continue; }
        if (r->p < r->end && *r->p == close) { r->p++; return v; }
        jv_free(v);
        return (jv *)fail(r);
    }
}

static jv *read_value(reader *r, int depth) {  /* depth: the containers around the value */
    skip_ws(r);
    if (r->p >= r->end) return (jv *)fail(r);
    if ((*r->p == '{' || *r->p == '[') && depth >= STEER_DEPTH) {
        r->deep = 1;
        return (jv *)fail(r);
    }
    switch (*r->p) {
    case '{': return read_container(r, depth, J_OBJ);
    case '[': return read_container(r, depth, J_ARR);
    case '"': {
        char *s = read_string(r);
        jv *v = s ? jv_new(J_STR) : NULL;
        if (v) v->str = s;
        else free(s);
        return v;
    }
    default: break;
    }
    {
        static const char *words[] = {"null", "false", "true", "NaN", "Infinity"};
        static const int types[] = {J_NULL, J_FALSE, J_TRUE, -1, -1};
        int i;
        for (i = 0; i < 5; i++) {
            size_t len = strlen(words[i]);
            if ((size_t)(r->end - r->p) >= len && strncmp(r->p, words[i], len) == 0) {
                if (types[i] < 0) return (jv *)fail(r);
                r->p += len;
                return jv_new(types[i]);
            }
        }
    }
    return read_number(r);
}

static jv *get(const jv *obj, const char *key) {  /* the last of equal keys wins, as in Python */
    size_t i = obj->n;
    while (i-- > 0)
        if (strcmp(obj->keys[i], key) == 0) return obj->items[i];
    return NULL;
}

/* ---- numbers ------------------------------------------------------------------------------ */

static int word_is(const char *s, size_t n, const char *word) {
    size_t i;
    if (strlen(word) != n) return 0;
    for (i = 0; i < n; i++)
        if ((s[i] | 0x20) != word[i]) return 0;
    return 1;
}

int steer_parse_number(const char *text, double *value) {
    const char *s = text;
    size_t digits = 0, n;
    if (*s == '+' || *s == '-') s++;
    n = strlen(s);
    if (word_is(s, n, "inf") || word_is(s, n, "infinity") || word_is(s, n, "nan")) {
        double x = (s[0] | 0x20) == 'n' ? NAN : INFINITY;
        *value = text[0] == '-' ? -x : x;
        return 1;
    }
    while (*s >= '0' && *s <= '9') { s++; digits++; }
    if (*s == '.') {
        s++;
        while (*s >= '0' && *s <= '9') { s++; digits++; }
    }
    if (!digits) return 0;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-') s++;
        if (!(*s >= '0' && *s <= '9')) return 0;
        while (*s >= '0' && *s <= '9') s++;
    }
    if (*s) return 0;
    *value = strtod(text, NULL);
    return 1;
}

/* Digits d[0..n) and exponent e of x = d.ddd x 10^e; 0 when strtod does not give back x. */
static int reads_back(const char *d, int n, int e, double x) {
    char buf[48];
    int k = 0, i;
    buf[k++] = d[0];
    if (n > 1) buf[k++] = '.';
    for (i = 1; i < n; i++) buf[k++] = d[i];
    snprintf(buf + k, sizeof buf - (size_t)k, "e%d", e);
    return strtod(buf, NULL) == x;
}

/* The shortest digits that read back as x > 0 (finite), and their exponent; the nearest to x of
 * those (Python's repr, David Gay's mode 0). */
static int shortest(double x, char *d, int *e) {
    int p, i;
    for (p = 1; p <= 17; p++) {
        char buf[48], up[20], down[20];
        const char *mark;
        int k = 0, eu, ed;
        snprintf(buf, sizeof buf, "%.*e", p - 1, x);
        for (mark = buf; *mark && *mark != 'e'; mark++)
            if (*mark >= '0' && *mark <= '9') d[k++] = *mark;
        *e = atoi(mark + 1);
        if (reads_back(d, p, *e, x)) return p;
        /* next to an exact power of two the gap below is half the gap above: the correctly
         * rounded p digits may miss while their neighbour one unit away reads back */
        memcpy(up, d, (size_t)p);
        for (i = p - 1; i >= 0 && up[i] == '9'; i--) up[i] = '0';
        eu = *e;
        if (i >= 0) up[i]++;
        else { up[0] = '1'; eu++; }
        if (reads_back(up, p, eu, x)) { memcpy(d, up, (size_t)p); *e = eu; return p; }
        memcpy(down, d, (size_t)p);
        for (i = p - 1; i >= 0 && down[i] == '0'; i--) down[i] = '9';
        ed = *e;
        if (i >= 0) down[i]--;
        if (down[0] == '0') { memmove(down, down + 1, (size_t)p - 1); down[p - 1] = '9'; ed--; }
        if (down[0] != '0' && reads_back(down, p, ed, x)) { memcpy(d, down, (size_t)p); *e = ed; return p; }
    }
    return 17;  /* not reached: 17 digits always read back */
}

int steer_format_number(double x, char *out, size_t size) {
    char d[20], body[40];
    int n, e, decpt, k = 0, i;
    if (x != x) return snprintf(out, size, "nan");
    if (isinf(x)) return snprintf(out, size, x > 0 ? "inf" : "-inf");
    if (x == 0.0) return snprintf(out, size, signbit(x) ? "-0.0" : "0.0");
    n = shortest(fabs(x), d, &e);
    while (n > 1 && d[n - 1] == '0') n--;
    decpt = e + 1;  /* x = 0.ddd x 10^decpt */
    if (decpt > -4 && decpt <= 16) {
        if (decpt <= 0) {
            body[k++] = '0';
            body[k++] = '.';
            for (i = 0; i < -decpt; i++) body[k++] = '0';
            for (i = 0; i < n; i++) body[k++] = d[i];
        } else {
            for (i = 0; i < decpt; i++) body[k++] = i < n ? d[i] : '0';
            body[k++] = '.';
            if (decpt >= n) body[k++] = '0';
            for (i = decpt; i < n; i++) body[k++] = d[i];
        }
        body[k] = 0;
    } else {
        body[k++] = d[0];
        if (n > 1) body[k++] = '.';
        for (i = 1; i < n; i++) body[k++] = d[i];
        snprintf(body + k, sizeof body - (size_t)k, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    }
    return snprintf(out, size, "%s%s", x < 0 ? "-" : "", body);
}

/* ---- the policy --------------------------------------------------------------------------- */

typedef struct {
    char *err;
    size_t err_size;
    const char *name;
} context;

/* The contract's refusal "NAME: WHERE: WHAT" (GUIDE.md, "What every runner refuses"). */
static int refuse(context *c, const char *where, const char *what) {
    if (where) snprintf(c->err, c->err_size, "%s: %s: %s", c->name, where, what);
    else snprintf(c->err, c->err_size, "%s: %s", c->name, what);
    return 0;
}

static const jv *member(context *c, const jv *obj, const char *key, int type, const char *where) {
    const jv *v = get(obj, key);
    if (!v) { refuse(c, where, "missing"); return NULL; }
    if (v->type != type) { refuse(c, where, type == J_OBJ ? "not an object" : "not a list"); return NULL; }
    return v;
}

static int number(context *c, const jv *x, double *out, const char *where) {
    if (x->type != J_NUM) return refuse(c, where, "not a number");
    if (isinf(x->num)) return refuse(c, where, "out of range");
    *out = x->num;
    return 1;
}

static int edge(context *c, const jv *x, double *out, const char *where) {
    if (x->type == J_STR) {
        if (strcmp(x->str, "-inf") == 0) { *out = -INFINITY; return 1; }
        if (strcmp(x->str, "+inf") == 0 || strcmp(x->str, "inf") == 0) { *out = INFINITY; return 1; }
    }
    if (x->type != J_NUM) return refuse(c, where, "not a number, \"-inf\" or \"+inf\"");
    return number(c, x, out, where);
}

static int axes(context *c, steer_policy *p, const jv *grid) {
    const jv *list = member(c, grid, "axes", J_ARR, "grid.axes");
    char where[96];
    size_t k, i;
    if (!list) return 0;
    if (!list->n) return refuse(c, "grid.axes", "empty");
    p->n_axes = list->n;
    p->edges = (double **)calloc(list->n, sizeof(double *));
    p->n_edges = (long *)calloc(list->n, sizeof(long));
    p->cells = (long *)calloc(list->n, sizeof(long));
    p->strides = (long *)calloc(list->n, sizeof(long));
    if (!p->edges || !p->n_edges || !p->cells || !p->strides) return refuse(c, NULL, "out of memory");
    for (k = 0; k < list->n; k++) {
        const jv *axis = list->items[k], *edges;
        snprintf(where, sizeof where, "grid.axes[%lu]", (unsigned long)k);
        if (axis->type != J_OBJ) return refuse(c, where, "not an object");
        snprintf(where, sizeof where, "grid.axes[%lu].edges", (unsigned long)k);
        if (!(edges = member(c, axis, "edges", J_ARR, where))) return 0;
        if (edges->n < 2) return refuse(c, where, "fewer than 2 edges");
        if (!(p->edges[k] = (double *)malloc(edges->n * sizeof(double)))) return refuse(c, NULL, "out of memory");
        for (i = 0; i < edges->n; i++) {
            snprintf(where, sizeof where, "grid.axes[%lu].edges[%lu]", (unsigned long)k, (unsigned long)i);
            if (!edge(c, edges->items[i], &p->edges[k][i], where)) return 0;
            if (i && !(p->edges[k][i] > p->edges[k][i - 1])) return refuse(c, where, "not above the edge before it");
        }
        p->n_edges[k] = (long)edges->n;
        p->cells[k] = (long)edges->n - 1;
    }
    return 1;
}

/* The greedy (lowest index among the maxima) or expected action value of each row of Q. */
static int rows(context *c, steer_policy *p, const jv *q, const double *values, size_t n_values, int expected,
                int nudge) {
    char where[96], what[96];
    size_t r, a;
    for (r = 0; r < q->n; r++) {
        const jv *row = q->items[r];
        double best = 0.0, sum = 0.0, qa;
        size_t first = 0, tied = 0;
        snprintf(where, sizeof where, "q[%lu]", (unsigned long)r);
        if (row->type != J_ARR) return refuse(c, where, "not a list");
        if (row->n != n_values) {
            snprintf(what, sizeof what, "%lu values, not one per action", (unsigned long)row->n);
            return refuse(c, where, what);
        }
        for (a = 0; a < row->n; a++) {
            snprintf(where, sizeof where, "q[%lu][%lu]", (unsigned long)r, (unsigned long)a);
            if (!number(c, row->items[a], &qa, where)) return 0;
            if (a == 0 || qa > best) best = qa;  /* max(row) */
        }
        for (a = 0; a < row->n; a++) {
            if (row->items[a]->num != best) continue;
            if (!tied || (nudge && fabs(values[a]) < fabs(values[first]))) first = a;
            sum += values[a];
            tied++;
        }
        p->table[r] = expected ? sum / (double)tied : values[first];
    }
    return 1;
}

static int build(context *c, steer_policy *p, const jv *doc, int expected, int nudge) {
    const jv *grid, *actions, *jvalues, *q;
    double *values;
    size_t k, states = 1;
    char where[96], what[96];
    int ok;
    if (!(grid = member(c, doc, "grid", J_OBJ, "grid")) || !axes(c, p, grid)) return 0;
    if (!(actions = member(c, doc, "actions", J_OBJ, "actions"))) return 0;
    if (!(jvalues = member(c, actions, "values", J_ARR, "actions.values"))) return 0;
    if (!jvalues->n) return refuse(c, "actions.values", "empty");
    if (!(values = (double *)malloc(jvalues->n * sizeof(double)))) return refuse(c, NULL, "out of memory");
    for (k = 0; k < jvalues->n; k++) {
        snprintf(where, sizeof where, "actions.values[%lu]", (unsigned long)k);
        if (!number(c, jvalues->items[k], &values[k], where)) { free(values); return 0; }
    }
    if (!(q = member(c, doc, "q", J_ARR, "q"))) { free(values); return 0; }
    /* the number of states, checked against the rows before the product can grow past them (a
     * signed product that wraps is undefined behaviour in C) */
    for (k = 0; k < p->n_axes && states; k++)
        states = states > q->n / (size_t)p->cells[k] ? 0 : states * (size_t)p->cells[k];
    if (states != q->n || !q->n) {
        free(values);
        snprintf(what, sizeof what, "%lu rows, not one per state of the grid", (unsigned long)q->n);
        return refuse(c, "q", what);
    }
    p->strides[p->n_axes - 1] = 1;
    for (k = p->n_axes - 1; k-- > 0;) p->strides[k] = p->strides[k + 1] * p->cells[k + 1];
    if (!(p->table = (double *)malloc(q->n * sizeof(double)))) { free(values); return refuse(c, NULL, "out of memory"); }
    p->n_table = (long)q->n;
    ok = rows(c, p, q, values, jvalues->n, expected, nudge);
    free(values);
    return ok;
}

steer_policy *steer_policy_parse(const char *text, size_t length, const char *name, int expected,
                                 char *err, size_t err_size) {
    reader r;
    context c;
    jv *doc = NULL;
    const jv *format, *version, *ties = NULL;
    int nudge = 0;
    steer_policy *p;
    r.start = r.p = text;
    r.end = text + length;
    r.failed = r.deep = 0;
    c.err = err;
    c.err_size = err_size;
    c.name = name;
    if (!utf8_valid((const unsigned char *)text, length)) r.failed = 1;
    else doc = read_value(&r, 0);
    if (doc) {
        skip_ws(&r);
        if (r.p != r.end) { jv_free(doc); doc = (jv *)fail(&r); }
    }
    if (!doc) {
        refuse(&c, NULL, !r.failed ? "out of memory" : r.deep ? "nested more than 64 levels deep" : "not valid JSON");
        return NULL;
    }
    format = doc->type == J_OBJ ? get(doc, "format") : NULL;
    version = doc->type == J_OBJ ? get(doc, "version") : NULL;
    if (!format || format->type != J_STR || strcmp(format->str, "steer-policy") != 0 || !version ||
        version->type != J_NUM || (version->num != 1.0 && version->num != 2.0)) {
        jv_free(doc);
        refuse(&c, NULL, "not a version-1 or version-2 steer-policy file");
        return NULL;
    }
    if (version->num == 2.0) {  /* the tie rule */
        ties = get(doc, "ties");
        if (!ties || ties->type != J_STR || (strcmp(ties->str, "lowest-index") != 0
                                             && strcmp(ties->str, "smallest-nudge") != 0)) {
            refuse(&c, "ties", ties ? "not \"lowest-index\" or \"smallest-nudge\"" : "missing");
            jv_free(doc);
            return NULL;
        }
        nudge = strcmp(ties->str, "smallest-nudge") == 0;
    }
    p = (steer_policy *)calloc(1, sizeof(steer_policy));
    if (!p || !build(&c, p, doc, expected, nudge)) {
        if (!p) refuse(&c, NULL, "out of memory");
        steer_policy_free(p);
        jv_free(doc);
        return NULL;
    }
    jv_free(doc);
    return p;
}

steer_policy *steer_policy_load(const char *path, int expected, char *err, size_t err_size) {
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    size_t n = 0, cap = 0, got;
    int failed;
    steer_policy *p;
    if (!f) {
        snprintf(err, err_size, "%s: cannot read the policy file", path);
        return NULL;
    }
    do {
        if (n + 4096 > cap) {
            char *t = (char *)realloc(text, cap = 2 * cap + 4096);
            if (!t) { free(text); fclose(f); snprintf(err, err_size, "%s: out of memory", path); return NULL; }
            text = t;
        }
        got = fread(text + n, 1, cap - n, f);
        n += got;
    } while (got > 0);
    failed = ferror(f);  /* e.g. a folder */
    fclose(f);
    if (failed) {
        free(text);
        snprintf(err, err_size, "%s: cannot read the policy file", path);
        return NULL;
    }
    p = steer_policy_parse(text, n, path, expected, err, err_size);
    free(text);
    return p;
}

void steer_policy_free(steer_policy *p) {
    size_t k;
    if (!p) return;
    for (k = 0; p->edges && k < p->n_axes; k++) free(p->edges[k]);
    free(p->edges);
    free(p->n_edges);
    free(p->cells);
    free(p->strides);
    free(p->table);
    free(p);
}

size_t steer_policy_variables(const steer_policy *p) { return p->n_axes; }

/* bisect.bisect_right of Python: the number of edges <= x (NaN compares false: all of them). */
static long bisect_right(const double *a, long n, double x) {
    long lo = 0, hi = n;
    while (lo < hi) {
        long mid = (lo + hi) / 2;
        if (x < a[mid]) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

long steer_policy_state(const steer_policy *p, const double *x) {
    long s = 0;
    size_t k;
    for (k = 0; k < p->n_axes; k++) {
        long i = bisect_right(p->edges[k], p->n_edges[k], x[k]) - 1, c = p->cells[k];
        s += p->strides[k] * (i < 0 ? 0 : i >= c ? c - 1 : i);
    }
    return s;
}

double steer_policy_decide(const steer_policy *p, const double *x) {
    long s = steer_policy_state(p, x);
    if (s < 0) s += p->n_table;  /* a Python list's negative index */
    return s >= 0 && s < p->n_table ? p->table[s] : NAN;
}
