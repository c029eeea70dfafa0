/* chutesim off-screen renderer: reads a recorded run (never steps physics) and writes
 * PNG frames with OSMesa + libpng, optionally assembling a video with ffmpeg.
 * OSMesa/GL types never appear in this header. */
#ifndef CS_RENDER_H
#define CS_RENDER_H

#include <stddef.h>

enum { CS_CAM_CHASE = 0, CS_CAM_GROUND = 1 };

/* Render options; always start from cs_render_opts_default(). */
typedef struct {
    int width, height; /* frame size in pixels, 16..8192 */
    double fps;        /* frames per second of simulated time, > 0 */
    int camera;        /* CS_CAM_CHASE chases the payload, CS_CAM_GROUND fixed ground observer */
    int png_level;     /* zlib level 0..9 (1 = fast, the default) */
    int threads;       /* PNG encoder threads overlapping drawing (0 = encode inline) */
    int force;         /* replace an existing frames/ directory */
    int video;         /* also assemble descent.mp4 (compare.mp4) with ffmpeg (input error 2
                          before any frame is drawn when ffmpeg is not on PATH) */
    int progress;      /* progress bar on stderr */
} cs_render_opts;

/* 1280x720, 30 fps, chase camera, PNG level 1, 2 threads, progress on if stderr is a TTY. */
void cs_render_opts_default(cs_render_opts *o);

/* Render RUN_DIR/trajectory.csv (+ optional lines.csv, scene.json, summary.json) to
 * RUN_DIR/frames/frame_00000.png ...; frame k shows time t0 + k/fps, k = 0..floor(duration*fps).
 * Returns 0 ok, 2 input error (message in err naming the file, line and column), 1 other
 * failure. err may be NULL. */
int cs_render_run_dir(const char *run_dir, const cs_render_opts *o, char *err, size_t errsz);

/* Side-by-side frames (left: left_dir, e.g. lumped | right: right_dir, e.g. multibody,
 * each labelled with its dynamics) into OUT_DIR/frames/ (OUT_DIR is created if missing).
 * Same return codes as cs_render_run_dir. */
int cs_render_compare(const char *left_dir, const char *right_dir, const char *out_dir,
                      const cs_render_opts *o, char *err, size_t errsz);

/* Where the time of one render went (seconds of wall time unless noted). */
typedef struct {
    int frames;
    double total_s;       /* whole call, including loading inputs */
    double load_s;        /* parsing trajectory.csv, lines.csv, JSON */
    double draw_s;        /* main thread: GL drawing + glFinish (llvmpipe rasterisation) */
    double wait_s;        /* main thread blocked waiting for a free encoder slot */
    double hud_cpu_s;     /* summed over encoder threads: HUD text compositing */
    double encode_cpu_s;  /* summed over encoder threads: libpng/zlib encoding + write */
    double bytes_written; /* total PNG bytes */
} cs_render_stats;

/* cs_render_run_dir / cs_render_compare that also fill *stats (may be NULL). */
int cs_render_run_dir_stats(const char *run_dir, const cs_render_opts *o, cs_render_stats *stats,
                            char *err, size_t errsz);
int cs_render_compare_stats(const char *left_dir, const char *right_dir, const char *out_dir,
                            const cs_render_opts *o, cs_render_stats *stats, char *err,
                            size_t errsz);

/* Writes a synthetic run (trajectory.csv, lines.csv if with_lines, scene.json, summary.json)
 * of duration_s at rate_hz into dir (created if missing): cruise, failure, deploying,
 * inflating, descent. Used by the benchmark and tests. Returns 0 or 1 with err set. */
int cs_render_write_synthetic_run(const char *dir, double duration_s, double rate_hz,
                                  int with_lines, char *err, size_t errsz);

#endif
