/*
 * judge_mt: a textbook Moller-Trumbore ray-triangle test in C (f32, with
 * the usual EPSILON test on the determinant), judged by the rayproof
 * oracle through its C API.
 *
 * It reads a case file written by
 *
 *   rayproof cases --tests barycentric \
 *     --classes vertex,edge,mesh_edge,mesh_fan,nearly_parallel,near_boundary \
 *     --count 16 --out hard_cases.jsonl
 *
 * (rays exactly through vertices and edges, through the shared edges and
 * vertices of meshes, nearly parallel to the plane, near the boundary),
 * answers every case with moller_trumbore(), and judges each answer twice:
 * by the typed rayproof_judge_triangle_f32() and by rayproof_judge_json()
 * on the claim line (the case line plus "claim"), which must agree. It
 * prints the verdicts per class, how far the t of correct hits is, and the
 * holes of the mesh groups: rays the exact test says hit the mesh where
 * Moller-Trumbore misses every triangle.
 *
 * A wrong answer of Moller-Trumbore is what this shows, not a failure:
 * the exit status is 0 unless the file cannot be read or the API
 * misbehaves (an error row, or the two judges disagree).
 *
 * Build (from the repository root, after cargo build -p rayproof-c):
 *   cc -std=c11 -O2 -ffp-contract=off -Ibindings/c/include \
 *      bindings/c/examples/judge_mt.c -Ltarget/debug -lrayproof \
 *      -Wl,-rpath,"$PWD/target/debug" -o judge_mt
 *   ./judge_mt bindings/c/examples/hard_cases.jsonl
 */
#include "rayproof.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- The renderer's routine under test ------------------------------ */

#define EPSILON 1e-6f

static void sub(float r[3], const float a[3], const float b[3]) {
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

static void cross(float r[3], const float a[3], const float b[3]) {
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

static float dot(const float a[3], const float b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Moller & Trumbore, "Fast, minimum storage ray-triangle intersection"
 * (1997), two-sided: a hit in [tmin, tmax] stores t. */
static int moller_trumbore(const float orig[3], const float dir[3],
                           const float v0[3], const float v1[3],
                           const float v2[3], float tmin, float tmax,
                           float *t_out) {
    float e1[3], e2[3], p[3], s[3], q[3];
    sub(e1, v1, v0);
    sub(e2, v2, v0);
    cross(p, dir, e2);
    float det = dot(e1, p);
    if (det > -EPSILON && det < EPSILON) return 0; /* parallel */
    float inv_det = 1.0f / det;
    sub(s, orig, v0);
    float u = dot(s, p) * inv_det;
    if (u < 0.0f || u > 1.0f) return 0;
    cross(q, s, e1);
    float v = dot(dir, q) * inv_det;
    if (v < 0.0f || u + v > 1.0f) return 0;
    float t = dot(e2, q) * inv_det;
    if (t < tmin || t > tmax) return 0;
    *t_out = t;
    return 1;
}

/* ---- Reading the case lines ------------------------------------------ */

/* Reads "[x, y, z]" at *p (decimal numbers: strtof rounds each decimal
 * text once, correctly, to the nearest float, as the case format says). */
static int read_vec3(const char **p, float v[3]) {
    const char *s = *p;
    while (*s == ' ') s++;
    if (*s++ != '[') return 0;
    for (int i = 0; i < 3; i++) {
        char *end;
        while (*s == ' ') s++;
        v[i] = strtof(s, &end);
        if (end == s) return 0; /* a hex-float or bits string: not handled here */
        s = end;
        while (*s == ' ') s++;
        if (*s++ != (i < 2 ? ',' : ']')) return 0;
    }
    *p = s;
    return 1;
}

static const char *after_key(const char *line, const char *key) {
    const char *k = strstr(line, key);
    return k ? k + strlen(key) : NULL;
}

/* Reads a key's number, if the line has the key. */
static int read_opt(const char *line, const char *key, float *x) {
    const char *p = after_key(line, key);
    if (!p) return 1;
    char *end;
    *x = strtof(p, &end);
    return end != p;
}

/* Copies a key's string value (empty when absent). */
static void read_string(const char *line, const char *key, char *out, size_t n) {
    const char *p = after_key(line, key);
    size_t i = 0;
    if (p)
        while (*p && *p != '"' && i + 1 < n) out[i++] = *p++;
    out[i] = '\0';
}

typedef struct {
    float origin[3], dir[3], v[3][3], tmin, tmax;
    char class_name[64], group[128];
} Case;

static int read_case(const char *line, Case *c) {
    const char *p;
    c->tmin = 0.0f;
    c->tmax = INFINITY;
    if (!(p = after_key(line, "\"origin\":")) || !read_vec3(&p, c->origin)) return 0;
    if (!(p = after_key(line, "\"dir\":")) || !read_vec3(&p, c->dir)) return 0;
    if (!(p = after_key(line, "\"triangle\":[")) || !read_vec3(&p, c->v[0])) return 0;
    if (*p++ != ',' || !read_vec3(&p, c->v[1])) return 0;
    if (*p++ != ',' || !read_vec3(&p, c->v[2])) return 0;
    if (!read_opt(line, "\"tmin\":", &c->tmin) || !read_opt(line, "\"tmax\":", &c->tmax)) return 0;
    read_string(line, "\"class\":\"", c->class_name, sizeof c->class_name);
    read_string(line, "\"group\":\"", c->group, sizeof c->group);
    return 1;
}

/* ---- Counting ------------------------------------------------------- */

enum { CORRECT, FALSE_HIT, FALSE_MISS, KINDS };
static const char *const KIND_NAMES[KINDS] = {"correct", "false_hit", "false_miss"};

#define MAX_CLASSES 32
static char class_names[MAX_CLASSES][64];
static long class_counts[MAX_CLASSES][KINDS];
static int n_classes;

static long *counts_of(const char *name) {
    for (int i = 0; i < n_classes; i++)
        if (strcmp(class_names[i], name) == 0) return class_counts[i];
    if (n_classes == MAX_CLASSES) return NULL;
    snprintf(class_names[n_classes], sizeof class_names[0], "%s", name);
    return class_counts[n_classes++];
}

static int kind_of(const char *verdict) {
    for (int k = 0; k < KINDS; k++)
        if (strcmp(verdict, KIND_NAMES[k]) == 0) return k;
    return -1;
}

/* The "verdict" of a judge row, or "" (error rows have none). */
static void row_verdict(const char *row, char *out, size_t n) {
    read_string(row, "\"verdict\":\"", out, n);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s CASES.jsonl\n", argv[0]);
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 2;
    }
    printf("rayproof %s judging Moller-Trumbore (f32, EPSILON %g) on %s\n",
           rayproof_version(), (double)EPSILON, argv[1]);

    static char line[1 << 16], claim[(1 << 16) + 128];
    long lines = 0, error_rows = 0, disagreements = 0;
    long totals[KINDS] = {0}, t_exact = 0, t_one_ulp = 0, t_further = 0;
    long groups = 0, holes = 0;
    char group[128] = "";
    int group_claimed = 0, group_exact = 0;

    while (fgets(line, sizeof line, f)) {
        size_t len = strlen(line);
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r' || line[len - 1] == ' ')) line[--len] = '\0';
        if (len == 0) continue;
        lines++;
        Case c;
        if (!read_case(line, &c) || line[len - 1] != '}') {
            fprintf(stderr, "line %ld: not a barycentric case this example reads\n", lines);
            return 2;
        }

        float t = NAN;
        int hit = moller_trumbore(c.origin, c.dir, c.v[0], c.v[1], c.v[2], c.tmin, c.tmax, &t);

        /* The typed judge: exact answer, verdict and t error at once. */
        RayproofJudgementF32 j = rayproof_judge_triangle_f32(
            c.origin, c.dir, c.v[0], c.v[1], c.v[2], c.tmin, c.tmax, hit, t, 0);
        if (j.status != RAYPROOF_STATUS_OK) {
            fprintf(stderr, "line %ld: %s: %s\n", lines, rayproof_status_name(j.status), rayproof_last_error());
            error_rows++;
            continue;
        }

        /* The JSON judge, on the claim line: the case plus "claim".
         * %.9g is enough digits for the float to read back exactly. */
        if (hit)
            snprintf(claim, sizeof claim, "%.*s,\"claim\":{\"hit\":true,\"t\":%.9g}}", (int)(len - 1), line, (double)t);
        else
            snprintf(claim, sizeof claim, "%.*s,\"claim\":{\"hit\":false}}", (int)(len - 1), line);
        char *row = rayproof_judge_json(claim, 0);
        char verdict[32];
        row_verdict(row, verdict, sizeof verdict);
        if (strstr(row, "\"error\"")) {
            if (error_rows == 0) fprintf(stderr, "line %ld: error row %s\n", lines, row);
            error_rows++;
        } else if (strcmp(verdict, rayproof_verdict_name(j.verdict)) != 0) {
            if (disagreements == 0)
                fprintf(stderr, "line %ld: typed %s, JSON %s\n", lines, rayproof_verdict_name(j.verdict), row);
            disagreements++;
        }
        rayproof_free_string(row);

        int k = kind_of(rayproof_verdict_name(j.verdict));
        long *counts = counts_of(c.class_name);
        if (k < 0 || !counts) {
            fprintf(stderr, "line %ld: unexpected verdict %s\n", lines, rayproof_verdict_name(j.verdict));
            return 1;
        }
        counts[k]++;
        totals[k]++;
        if (k == CORRECT && j.t_compared) {
            if (j.t_ulps == 0) t_exact++;
            else if (j.t_ulps == 1) t_one_ulp++;
            else t_further++;
        }

        /* Groups are written whole: a new id closes the previous group. */
        if (strcmp(c.group, group) != 0) {
            if (group[0] && group_exact && !group_claimed) holes++;
            snprintf(group, sizeof group, "%s", c.group);
            group_claimed = group_exact = 0;
            if (group[0]) groups++;
        }
        group_claimed |= hit;
        group_exact |= j.exact.hit;
    }
    if (group[0] && group_exact && !group_claimed) holes++;
    fclose(f);

    printf("%-16s %8s %10s %11s\n", "class", "correct", "false_hit", "false_miss");
    for (int i = 0; i < n_classes; i++)
        printf("%-16s %8ld %10ld %11ld\n", class_names[i], class_counts[i][CORRECT],
               class_counts[i][FALSE_HIT], class_counts[i][FALSE_MISS]);
    printf("cases: %ld\n", lines);
    printf("total: correct %ld, false_hit %ld, false_miss %ld\n", totals[CORRECT], totals[FALSE_HIT], totals[FALSE_MISS]);
    printf("t of correct hits: exact %ld, 1 ulp %ld, more %ld\n", t_exact, t_one_ulp, t_further);
    printf("groups: %ld, holes %ld\n", groups, holes);
    printf("api: error rows %ld, typed/json disagreements %ld\n", error_rows, disagreements);
    return error_rows || disagreements ? 1 : 0;
}
