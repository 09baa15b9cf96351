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
    char *err;
    size_t err_size;
    const char *name;
    int failed;
} reader;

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

static void *fail(reader *r, const char *what) {
    if (!r->failed) {
        if (strcmp(what, "NaN") == 0 || strcmp(what, "Infinity") == 0 || strcmp(what, "-Infinity") == 0)
            snprintf(r->err, r->err_size, "%s is not allowed in a policy file", what);
        else
            snprintf(r->err, r->err_size, "%s: not valid JSON (%s at byte %ld)", r->name, what,
                     (long)(r->p - r->start));
    }
    r->failed = 1;
    return NULL;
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

static char *read_string(reader *r) {  /* at the opening quote */
    size_t cap = 16, n = 0;
    char *s = (char *)malloc(cap);
    r->p++;
    while (s) {
        char c;
        if (r->p >= r->end) { free(s); return (char *)fail(r, "unterminated string"); }
        c = *r->p++;
        if (n + 5 > cap) {
            char *t = (char *)realloc(s, cap *= 2);
            if (!t) { free(s); return NULL; }
            s = t;
        }
        if (c == '"') { s[n] = 0; return s; }
        if ((unsigned char)c < 0x20) { free(s); return (char *)fail(r, "control character in string"); }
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
            if (!hex4(r, &u)) { free(s); return (char *)fail(r, "bad \\u escape"); }
            if (u >= 0xD800 && u < 0xDC00 && r->end - r->p >= 6 && r->p[0] == '\\' && r->p[1] == 'u') {
                const char *back = r->p;
                r->p += 2;
                if (hex4(r, &lo) && lo >= 0xDC00 && lo < 0xE000) u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
                else r->p = back;
            }
            n += utf8(u, s + n);
            break;
        }
        default: free(s); return (char *)fail(r, "bad escape");
        }
    }
    free(s);
    return (char *)fail(r, "unterminated string");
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
        if (r->end - q >= 8 && strncmp(q, "Infinity", 8) == 0) return (jv *)fail(r, "-Infinity");
        return (jv *)fail(r, "expecting a value");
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
            if (r->p >= r->end || *r->p != '"') { jv_free(v); return (jv *)fail(r, "expecting a key"); }
            key = read_string(r);
            if (!key) { jv_free(v); return NULL; }
            skip_ws(r);
            if (r->p >= r->end || *r->p != ':') { free(key); jv_free(v); return (jv *)fail(r, "expecting ':'"); }
            r->p++;
        }
        item = read_value(r, depth + 1);
        if (!item || !jv_push(v, item, key)) { jv_free(item); free(key); jv_free(v); return NULL; }
        skip_ws(r);
        if (r->p < r->end && *r->p == ',') { r->p++; continue; }
        if (r->p < r->end && *r->p == close) { r->p++; return v; }
        jv_free(v);
        return (jv *)fail(r, "expecting ',' or a closing bracket");
    }
}

static jv *read_value(reader *r, int depth) {
    skip_ws(r);
    if (depth > 200) return (jv *)fail(r, "nested too deeply");
    if (r->p >= r->end) return (jv *)fail(r, "expecting a value");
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
                if (types[i] < 0) return (jv *)fail(r, words[i]);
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

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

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

static int refuse(context *c, const char *what) {
    snprintf(c->err, c->err_size, "%s: %s", c->name, what);
    return 0;
}

static int missing(context *c, const char *key) {
    snprintf(c->err, c->err_size, "%s: malformed steer-policy file (KeyError: '%s')", c->name, key);
    return 0;
}

static int type_error(context *c, const char *what) {
    snprintf(c->err, c->err_size, "%s: malformed steer-policy file (TypeError: %s)", c->name, what);
    return 0;
}

/* A member of an object: 1 found, 0 refused (KeyError or TypeError as Python's lookup gives). */
static int member(context *c, const jv *obj, const char *key, const jv **out) {
    if (obj->type != J_OBJ) {
        char what[96];
        snprintf(what, sizeof what, "cannot look up '%s' in a JSON %s", key,
                 obj->type == J_ARR ? "array" : obj->type == J_STR ? "string" : "scalar");
        return type_error(c, what);
    }
    *out = get(obj, key);
    return *out ? 1 : missing(c, key);
}

/* float(x) of Python: numbers, booleans and numeric strings. */
static int to_float(context *c, const jv *x, double *out) {
    if (x->type == J_NUM) { *out = x->num; return 1; }
    if (x->type == J_TRUE || x->type == J_FALSE) { *out = x->type == J_TRUE ? 1.0 : 0.0; return 1; }
    if (x->type == J_STR) {
        const char *s = x->str, *t;
        char buf[400];
        size_t n;
        while (is_space(*s)) s++;
        t = s + strlen(s);
        while (t > s && is_space(t[-1])) t--;
        n = (size_t)(t - s);
        if (n < sizeof buf) {
            memcpy(buf, s, n);
            buf[n] = 0;
            if (steer_parse_number(buf, out)) return 1;
        }
        snprintf(c->err, c->err_size, "could not convert string to float: '%s'", x->str);
        return 0;
    }
    return type_error(c, "float() argument must be a string or a real number");
}

static int build(context *c, steer_policy *p, const jv *doc, int expected) {
    const jv *grid, *axes, *actions, *jvalues, *q;
    double *values;
    size_t k, n_values, r;
    if (!member(c, doc, "grid", &grid) || !member(c, grid, "axes", &axes)) return 0;
    if (axes->type != J_ARR) return type_error(c, "'axes' is not a list");
    p->n_axes = axes->n;
    p->edges = (double **)calloc(axes->n + 1, sizeof(double *));
    p->n_edges = (long *)calloc(axes->n + 1, sizeof(long));
    p->cells = (long *)calloc(axes->n + 1, sizeof(long));
    p->strides = (long *)calloc(axes->n + 1, sizeof(long));
    if (!p->edges || !p->n_edges || !p->cells || !p->strides) return refuse(c, "out of memory");
    for (k = 0; k < axes->n; k++) {
        const jv *edges;
        size_t i;
        if (!member(c, axes->items[k], "edges", &edges)) return 0;
        if (edges->type != J_ARR) return type_error(c, "'edges' is not a list");
        p->edges[k] = (double *)malloc((edges->n + 1) * sizeof(double));
        if (!p->edges[k]) return refuse(c, "out of memory");
        for (i = 0; i < edges->n; i++)
            if (!to_float(c, edges->items[i], &p->edges[k][i])) return 0;
        p->n_edges[k] = (long)edges->n;
        p->cells[k] = (long)edges->n - 1;
    }
    for (k = 0; k < p->n_axes; k++) p->strides[k] = 1;
    for (k = p->n_axes; k-- > 1;) p->strides[k - 1] = p->strides[k] * p->cells[k];
    if (!member(c, doc, "actions", &actions) || !member(c, actions, "values", &jvalues)) return 0;
    if (jvalues->type != J_ARR) return type_error(c, "'values' is not a list");
    n_values = jvalues->n;
    values = (double *)malloc((n_values + 1) * sizeof(double));
    if (!values) return refuse(c, "out of memory");
    for (k = 0; k < n_values; k++)
        if (!to_float(c, jvalues->items[k], &values[k])) { free(values); return 0; }
    if (!member(c, doc, "q", &q)) { free(values); return 0; }
    if (q->type != J_ARR) { free(values); return type_error(c, "'q' is not a list"); }
    p->table = (double *)malloc((q->n + 1) * sizeof(double));
    if (!p->table) { free(values); return refuse(c, "out of memory"); }
    for (r = 0; r < q->n; r++) {
        const jv *row = q->items[r];
        double best, sum = 0.0, qa;
        size_t a, first = 0, tied = 0;
        if (row->type != J_ARR) { free(values); return type_error(c, "a row of 'q' is not a list"); }
        if (!n_values || row->n != n_values) {
            free(values);
            return refuse(c, "table shape does not match the grid and actions");
        }
        for (a = 0; a < row->n; a++) {
            const jv *x = row->items[a];
            if (x->type != J_NUM && x->type != J_TRUE && x->type != J_FALSE) {
                free(values);
                return type_error(c, "a Q value is not a number");
            }
        }
        to_float(c, row->items[0], &best);  /* max(row): the first of the largest */
        for (a = 1; a < row->n; a++) {
            to_float(c, row->items[a], &qa);
            if (qa > best) best = qa;
        }
        for (a = 0; a < row->n; a++) {
            to_float(c, row->items[a], &qa);
            if (qa == best) {
                if (!tied) first = a;
                sum += values[a];
                tied++;
            }
        }
        p->table[r] = expected ? sum / (double)tied : values[first];
    }
    free(values);
    p->n_table = (long)q->n;
    if (!p->n_axes || p->n_table != p->strides[0] * p->cells[0])
        return refuse(c, "table shape does not match the grid and actions");
    return 1;
}

steer_policy *steer_policy_parse(const char *text, size_t length, const char *name, int expected,
                                 char *err, size_t err_size) {
    reader r;
    context c;
    jv *doc;
    const jv *format, *version;
    steer_policy *p;
    r.start = r.p = text;
    r.end = text + length;
    r.err = err;
    r.err_size = err_size;
    r.name = name;
    r.failed = 0;
    c.err = err;
    c.err_size = err_size;
    c.name = name;
    doc = read_value(&r, 0);
    if (doc) {
        skip_ws(&r);
        if (r.p != r.end) { jv_free(doc); doc = (jv *)fail(&r, "extra data after the document"); }
    }
    if (!doc) {
        if (!r.failed) snprintf(err, err_size, "%s: out of memory", name);
        return NULL;
    }
    format = doc->type == J_OBJ ? get(doc, "format") : NULL;
    version = doc->type == J_OBJ ? get(doc, "version") : NULL;
    if (!format || format->type != J_STR || strcmp(format->str, "steer-policy") != 0 || !version ||
        !((version->type == J_NUM && version->num == 1.0) || version->type == J_TRUE)) {
        jv_free(doc);
        refuse(&c, "not a version-1 steer-policy file");
        return NULL;
    }
    p = (steer_policy *)calloc(1, sizeof(steer_policy));
    if (!p || !build(&c, p, doc, expected)) {
        if (!p) refuse(&c, "out of memory");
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
    fclose(f);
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
