/* cs_render_bench: synthesises a 10 s run in a temp dir, renders it at 1280x720 30 fps and
 * prints "render: N frames WxH in T s = F frames/s"; where the time went goes to stderr.
 * Usage: cs_render_bench [--width W] [--height H] [--fps F] [--threads N] [--level L]
 *                        [--lines] [--keep] */
#include "render.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void rm_run(const char *dir)
{
    const char *files[] = {"trajectory.csv", "lines.csv", "scene.json", "summary.json"};
    char p[1200];
    snprintf(p, sizeof p, "%s/frames", dir);
    char cmd_dir[1200];
    snprintf(cmd_dir, sizeof cmd_dir, "%s", p);
    /* frames/ is flat: remove its files, then it. */
    for (int k = 0; k < 1000000; k++) {
        char f[1300];
        snprintf(f, sizeof f, "%s/frame_%05d.png", cmd_dir, k);
        if (unlink(f) != 0) break;
    }
    rmdir(cmd_dir);
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        unlink(p);
    }
    rmdir(dir);
}

int main(int argc, char **argv)
{
    cs_render_opts o;
    cs_render_opts_default(&o);
    o.progress = 0;
    int lines = 0, keep = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--width") && i + 1 < argc)
            o.width = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--height") && i + 1 < argc)
            o.height = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--fps") && i + 1 < argc)
            o.fps = atof(argv[++i]);
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            o.threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--level") && i + 1 < argc)
            o.png_level = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--ground"))
            o.camera = CS_CAM_GROUND;
        else if (!strcmp(argv[i], "--lines"))
            lines = 1;
        else if (!strcmp(argv[i], "--keep"))
            keep = 1;
        else {
            fprintf(stderr,
                    "usage: %s [--width W] [--height H] [--fps F] [--threads N] [--level L] "
                    "[--ground] [--lines] [--keep]\n",
                    argv[0]);
            return 2;
        }
    }
    const char *tmp = getenv("TMPDIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/cs_render_bench_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    char err[1024];
    if (cs_render_write_synthetic_run(dir, 10.0, 100.0, lines, err, sizeof err) != 0) {
        fprintf(stderr, "cs_render_bench: %s\n", err);
        return 1;
    }
    cs_render_stats st;
    int rc = cs_render_run_dir_stats(dir, &o, &st, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "cs_render_bench: %s\n", err);
        if (!keep) rm_run(dir);
        return rc;
    }
    double render_s = st.total_s - st.load_s;
    printf("render: %d frames %dx%d in %.2f s = %.1f frames/s\n", st.frames, o.width, o.height,
           render_s, st.frames / render_s);
    fprintf(stderr,
            "render: load %.3f s; main thread: draw+glFinish %.2f s (%.1f ms/frame), waiting for "
            "encoders %.2f s; encoder threads (%d): HUD %.2f s (%.2f ms/frame), PNG %.2f s "
            "(%.1f ms/frame); %.1f MB written (%.0f kB/frame)\n",
            st.load_s, st.draw_s, 1e3 * st.draw_s / st.frames, st.wait_s, o.threads, st.hud_cpu_s,
            1e3 * st.hud_cpu_s / st.frames, st.encode_cpu_s, 1e3 * st.encode_cpu_s / st.frames,
            st.bytes_written / 1e6, st.bytes_written / 1e3 / st.frames);
    if (keep)
        fprintf(stderr, "render: kept %s\n", dir);
    else
        rm_run(dir);
    return 0;
}
