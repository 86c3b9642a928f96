/*
 * The C API seen from C: known answers through the header's structs (so a
 * layout that disagreed with the library's would show here), and every
 * failure path a C caller can reach. Compiled and run by tests/c_example.rs;
 * prints one line per failed check and "N checks, M failed".
 */
#include "rayproof.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int checks, failed;

#define CHECK(cond)                                                    \
    do {                                                               \
        checks++;                                                      \
        if (!(cond)) {                                                 \
            failed++;                                                  \
            printf("FAILED line %d: %s\n", __LINE__, #cond);           \
        }                                                              \
    } while (0)

static int contains(const char *s, const char *part) { return s && strstr(s, part) != NULL; }

int main(void) {
    const float o[3] = {0.25f, 0.5f, -1.0f}, d[3] = {0, 0, 1};
    const float a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};

    RayproofTriangleF32 r = rayproof_triangle_f32(o, d, a, b, c, 0.0f, INFINITY);
    CHECK(r.status == RAYPROOF_STATUS_OK);
    CHECK(r.hit && r.t == 1.0f);
    CHECK(r.location == RAYPROOF_LOCATION_INTERIOR);
    CHECK(r.front_face == 0);
    CHECK(strcmp(rayproof_location_name(r.location), "interior") == 0);
    CHECK(strcmp(rayproof_last_error(), "") == 0);

    const float on_edge[3] = {0.5f, 0.0f, -1.0f}, on_vertex[3] = {1.0f, 0.0f, -1.0f};
    CHECK(rayproof_triangle_f32(on_edge, d, a, b, c, 0.0f, INFINITY).location == RAYPROOF_LOCATION_EDGE);
    CHECK(rayproof_triangle_f32(on_vertex, d, a, b, c, 0.0f, INFINITY).location == RAYPROOF_LOCATION_VERTEX);
    CHECK(!rayproof_triangle_f32(o, d, a, b, c, 0.0f, 0.5f).hit);

    /* f64: the plane z = 0.1 from z = -1; exactly 1.1 once rounded. */
    const double o64[3] = {0.25, 0.25, -1}, d64[3] = {0, 0, 1};
    const double a64[3] = {0, 0, 0.1}, b64[3] = {1, 0, 0.1}, c64[3] = {0, 1, 0.1};
    RayproofTriangleF64 r64 = rayproof_triangle_f64(o64, d64, a64, b64, c64, 0.0, INFINITY);
    CHECK(r64.status == RAYPROOF_STATUS_OK && r64.hit && r64.t == 1.1);

    const float along[3] = {1, 0, 0}, top[3] = {0, 1, 0};
    const float lo[3] = {1, -1, -1}, hi[3] = {2, 1, 1};
    RayproofSlabF32 s = rayproof_slab_f32(top, along, lo, hi, 0.0f, INFINITY);
    CHECK(s.status == RAYPROOF_STATUS_OK && s.hit && s.t == 1.0f && s.t_exit == 2.0f);
    CHECK(s.location == RAYPROOF_LOCATION_EDGE);

    RayproofJudgementF32 j = rayproof_judge_triangle_f32(o, d, a, b, c, 0.0f, INFINITY, true, nextafterf(1.0f, 2.0f), 0);
    CHECK(j.status == RAYPROOF_STATUS_OK && j.verdict == RAYPROOF_VERDICT_CORRECT);
    CHECK(j.t_compared && j.t_ulps == 1 && !j.within);
    j = rayproof_judge_triangle_f32(o, d, a, b, c, 0.0f, INFINITY, false, NAN, 0);
    CHECK(j.verdict == RAYPROOF_VERDICT_FALSE_MISS && !j.t_compared);
    CHECK(strcmp(rayproof_verdict_name(j.verdict), "false_miss") == 0);

    /* Failures: statuses and messages, never a crash. */
    r = rayproof_triangle_f32(NULL, d, a, b, c, 0.0f, INFINITY);
    CHECK(r.status == RAYPROOF_STATUS_NULL_POINTER && !r.hit && isnan(r.t));
    CHECK(strcmp(rayproof_last_error(), "origin is a null pointer") == 0);
    const float nan_origin[3] = {NAN, 0, 0};
    r = rayproof_triangle_f32(nan_origin, d, a, b, c, 0.0f, INFINITY);
    CHECK(r.status == RAYPROOF_STATUS_INVALID_INPUT);
    CHECK(contains(rayproof_last_error(), "ray.origin[0] is NaN"));
    CHECK(strcmp(rayproof_status_name(r.status), "invalid_input") == 0);

    char *row = rayproof_check_json(
        "{\"query\": \"winding\", \"point\": [0.5, 0.5], \"polygon\": [[0, 0], [1, 0], [1, 1], [0, 1]]}");
    CHECK(contains(row, "\"winding\":1") && contains(row, "\"location\":\"inside\""));
    rayproof_free_string(row);
    row = rayproof_check_json(NULL);
    CHECK(contains(row, "\"error\":\"case_line is a null pointer\""));
    rayproof_free_string(row);
    row = rayproof_check_json("{\"query\": \"\xff\"}");
    CHECK(contains(row, "not valid UTF-8"));
    rayproof_free_string(row);
    row = rayproof_judge_json("{\"query\": \"slab\"}", 0);
    CHECK(contains(row, "\"line\":1,\"error\":"));
    rayproof_free_string(row);
    rayproof_free_string(NULL);

    printf("%d checks, %d failed\n", checks, failed);
    return failed != 0;
}
