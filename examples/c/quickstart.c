/*
 * The quick start of include/decayfab.h with every status checked: a closed curve (an outer
 * ring with one hole) and an 8-bit grey image become toolpath points and G-code in seven
 * calls (shape, map, material, pipeline run, toolpath, points, G-code), then four frees.
 *
 *   quickstart [OUT.gcode]      writes the G-code (default part.gcode) and prints a summary
 *
 * ISO C89 (C90) on purpose: the header is C89-clean, and this file is compiled with
 * -std=c89 -Wall -Wextra -pedantic -Werror by scripts/packaging-tests.
 *   cc -std=c89 quickstart.c $(pkg-config --cflags --libs decayfab) -o quickstart
 */
#include <stdio.h>
#include <string.h>

#include "decayfab.h"

#define IMAGE_SIZE 64

/* Prints the failed call, its status and the library's message; returns 1. */
static int fail(const char *what, int32_t status) {
    char message[1024];
    size_t len = 0;
    if (decayfab_last_error_message(message, sizeof message, &len) != DECAYFAB_OK) {
        strcpy(message, "(message longer than 1 KiB)");
    }
    fprintf(stderr, "quickstart: %s failed: %s (%d): %s\n", what, decayfab_status_name(status), (int)status,
            message);
    return 1;
}

int main(int argc, char **argv) {
    /* The closed curve, in mm: a 150 x 150 square (any orientation), and one square hole. */
    static const double outer[] = {0, 0, 150, 0, 150, 150, 0, 150};
    static const double hole[] = {60, 60, 60, 90, 90, 90, 90, 60};
    static const size_t hole_counts[] = {4};
    /* The grey image: row 0 at the top, white (255) = dense = slow decay; here a left-to-right
       ramp from sparse to dense, stretched over the square. */
    static uint8_t grey[IMAGE_SIZE * IMAGE_SIZE];
    const char *gcode_path = argc > 1 ? argv[1] : "part.gcode";
    decayfab_shape *shape = NULL;
    decayfab_map *rho = NULL;
    decayfab_material *material = NULL;
    decayfab_pipeline_result *result = NULL;
    decayfab_toolpath *toolpath = NULL;
    const double *xyz = NULL;
    size_t count = 0, i;
    double min_z = 0, max_z = 0;
    int rc = 0;
    int32_t status;

    for (i = 0; i < IMAGE_SIZE * IMAGE_SIZE; i++) {
        grey[i] = (uint8_t)(255 * (i % IMAGE_SIZE) / (IMAGE_SIZE - 1));
    }

    status = decayfab_shape_new(outer, 4, hole, hole_counts, 1, &shape);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_shape_new", status);
        goto done;
    }
    status = decayfab_map_new_gray_pixels(grey, IMAGE_SIZE, IMAGE_SIZE, 8, 0, 0, 150, 150, NULL, &rho);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_map_new_gray_pixels", status);
        goto done;
    }
    /* Bead spacing 1.5 mm where the image is white, 6 mm where it is black. */
    status = decayfab_material_new(rho, 1.5, 6.0, DECAYFAB_STRANDS_TWO, &material);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_material_new", status);
        goto done;
    }
    /* NULL field: strands along x and y; NULL options: the defaults (two layers). */
    status = decayfab_pipeline_run(shape, material, NULL, NULL, NULL, NULL, &result);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_pipeline_run", status);
        goto done;
    }
    status = decayfab_pipeline_result_toolpath(result, &toolpath);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_pipeline_result_toolpath", status);
        goto done;
    }
    /* x, y, z (mm) of every point in print order, valid until the toolpath is freed. */
    status = decayfab_toolpath_points(toolpath, &xyz, &count);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_toolpath_points", status);
        goto done;
    }
    status = decayfab_toolpath_write_gcode(toolpath, NULL, gcode_path);
    if (status != DECAYFAB_OK) {
        rc = fail("decayfab_toolpath_write_gcode", status);
        goto done;
    }
    if (count == 0) {
        fprintf(stderr, "quickstart: the toolpath has no points\n");
        rc = 1;
        goto done;
    }
    min_z = max_z = xyz[2];
    for (i = 1; i < count; i++) {
        if (xyz[3 * i + 2] < min_z) min_z = xyz[3 * i + 2];
        if (xyz[3 * i + 2] > max_z) max_z = xyz[3 * i + 2];
    }
    printf("quickstart: %lu points, z from %.3f to %.3f mm, first (%.3f, %.3f), G-code in %s\n",
           (unsigned long)count, min_z, max_z, xyz[0], xyz[1], gcode_path);

done:
    decayfab_toolpath_free(toolpath);
    decayfab_pipeline_result_free(result);
    decayfab_material_free(material);
    decayfab_map_free(rho);
    decayfab_shape_free(shape);
    return rc;
}
