#include <math.h>
#include <stdio.h>

#include "rayproof.h"

int main(void) {
    /* A ray straight through the edge a-b of the triangle: exactly. */
    const float o[3] = {0.5f, 0.0f, -1.0f}, d[3] = {0.0f, 0.0f, 1.0f};
    const float a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
    RayproofTriangleF32 r = rayproof_triangle_f32(o, d, a, b, c, 0.0f, INFINITY);
    printf("hit %d, t %g, %s\n", r.hit, r.t, rayproof_location_name(r.location));

    /* A renderer that missed it, judged from its claim line. */
    char *row = rayproof_judge_json(
        "{\"query\": \"barycentric\", \"ray\": {\"origin\": [0.5, 0, -1], \"dir\": [0, 0, 1]},"
        " \"triangle\": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], \"claim\": {\"hit\": false}}", 0);
    printf("%s\n", row);
    rayproof_free_string(row);
    return 0;
}
