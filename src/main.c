/* main.c: command line -> pipeline.
 *
 *   options -> case files -> pipeline_load (cli.c: load and check; `check` ends here)
 *           -> engine module (engine.h) -> pipeline_main (the stage lists of pipeline.c:
 *              simulate -> analysis -> figures -> frames per case, in parallel;
 *              group figures -> page per group; then the index)
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case.h"
#include "engine.h"
#include "log.h"
#include "pipeline.h"
#include "plot.h"
#include "shard.h"
#include "version.h"

static void usage(FILE *fp) {
  fputs(
      "usage: cartpend [OPTIONS] COMMAND [CASE.yaml ...]\n"
      "\n"
      "Simulate, analyse, render and report the damped cart-pendulum of\n"
      "\"Resonance in the Cart-Pendulum System - An Asymptotic Approach\".\n"
      "\n"
      "Commands (each includes the stages before it that it needs):\n"
      "  simulate   integrate each case with CVODE: trajectory.csv, meta.json\n"
      "  analyse    + multiple scales, slow flows, steady states, exact response\n"
      "  plot       + figures (PNG/SVG/PDF and CSV of the plotted data)\n"
      "  render     + animation frames (PNG) and a still\n"
      "  run        the whole pipeline and the HTML report (OUT/index.html)\n"
      "  check      load the case files and report errors, write nothing\n"
      "  keys       print the case-file key reference (Markdown)\n"
      "\n"
      "With no CASE argument, the shipped paper cases (cases/paper/*.yaml) are used.\n"
      "\n"
      "Options:\n"
      "  -o, --out DIR        output folder (default: out/paper for the paper cases, else out)\n"
      "  -j, --jobs N         cases in parallel (default: number of cores)\n"
      "      --formats LIST   figure formats, e.g. png,svg,pdf (overrides the case files)\n"
      "      --dpi N          PNG resolution of figures\n"
      "      --width W        figure width: single (85 mm), double (175 mm), or e.g. 120mm, 300pt\n"
      "      --backend NAME   render back end: osmesa or egl (also CARTPEND_GL)\n"
      "      --no-frames      skip the animation frames (still only)\n"
      "      --force          recompute cases even when cached results are current\n"
      "      --shard I/N      run: compute only part I of N of the cases into OUT/.results\n"
      "                       (N shards may run at once, on machines sharing OUT); a plain\n"
      "                       run afterwards reuses them and writes the report\n"
      "  -q, --quiet          warnings and errors only\n"
      "  -v, --verbose        more detail\n"
      "  -h, --help           this help\n"
      "      --version        print the version\n"
      "\n"
      "Exit status:\n"
      "  0  every case succeeded\n"
      "  1  at least one case failed (the others were still completed), or the engine\n"
      "     module (cartpend-engine.so) could not be opened (nothing was written)\n"
      "  2  usage error, or a case file is invalid (nothing was written)\n"
      "  3  output could not be written (disk full, read-only, a link inside OUT); a run\n"
      "     then keeps the previous report byte-identical\n"
      "  130, 143  interrupted by SIGINT, SIGTERM (temporary files removed, previous report kept)\n",
      fp);
}

/* check: load and check the case files here; the rest: the engine module's run. */
static int run_command(pipe_opts *o, const char *const *cases, int ncases) {
  if (o->upto == STAGE_CHECK) {
    pipe_cases pc;
    int rc = pipeline_load(o, cases, ncases, &pc);
    pipeline_cases_free(&pc);
    return rc;
  }
  /* glctx.c asks llvmpipe to rasterise on the calling thread (unless the
   * user set LP_NUM_THREADS); set it here too, while this is the only
   * thread, so the render stage's own setenv (no overwrite) never changes
   * the environment while worker threads may read it. */
  if (setenv("LP_NUM_THREADS", "0", 0) != 0) {
    fprintf(stderr, "cartpend: setenv(LP_NUM_THREADS): out of memory\n");
    return 1;
  }
  const cp_engine *e;
  char err[1024];
  if (engine_open(&e, err, sizeof err) != 0) {
    fprintf(stderr, "cartpend: %s\n", err);
    return 1; /* README: exit status 1, nothing computed */
  }
  return e->run(o, cp_log_level, cases, ncases);
}

int main(int argc, char **argv) {
  pipe_opts o;
  pipeline_defaults(&o);
  static const struct option longopts[] = {
      {"out", required_argument, NULL, 'o'},   {"jobs", required_argument, NULL, 'j'},
      {"quiet", no_argument, NULL, 'q'},       {"verbose", no_argument, NULL, 'v'},
      {"help", no_argument, NULL, 'h'},        {"version", no_argument, NULL, 'V'},
      {"formats", required_argument, NULL, 'F'}, {"dpi", required_argument, NULL, 'D'},
      {"backend", required_argument, NULL, 'B'}, {"width", required_argument, NULL, 'W'}, {"no-frames", no_argument, NULL, 'N'},
      {"force", no_argument, NULL, 'f'},       {"shard", required_argument, NULL, 'S'},
      {NULL, 0, NULL, 0},
  };
  int ch;
  if (argc >= 2 && !strcmp(argv[1], "keys")) return case_keys_main(argc - 1, argv + 1); /* the key reference (case.h) */
  /* '+': stop at the command word; options may also follow it (re-parsed below) */
  const char *command = NULL;
  char **cases = calloc((size_t)argc + 1, sizeof(char *));
  int ncases = 0, rc = 2; /* 2 unless the run says otherwise: usage errors */
  if (!cases) return 2;
  while (optind < argc) {
    if ((ch = getopt_long(argc, argv, "+o:j:qvh", longopts, NULL)) != -1) {
      char *end = NULL;
      switch (ch) {
        case 'o': o.outdir = optarg; o.outdir_given = 1; break;
        case 'j':
          o.jobs = (int)strtol(optarg, &end, 10);
          if (!end || *end || o.jobs < 1 || o.jobs > 256) {
            fprintf(stderr, "cartpend: --jobs: expected a number 1..256, got '%s'\n", optarg);
            goto out;
          }
          break;
        case 'q': cp_log_level = 0; break;
        case 'v': cp_log_level = 2; break;
        case 'h': usage(stdout); rc = 0; goto out;
        case 'V': printf("cartpend %s (git %s)\n", CP_VERSION, CP_GIT_COMMIT); rc = 0; goto out;
        case 'F': o.formats = optarg; break;
        case 'D':
          o.dpi = strtod(optarg, &end);
          if (!end || *end || !(o.dpi >= 10 && o.dpi <= 2400)) {
            fprintf(stderr, "cartpend: --dpi: expected a number 10..2400, got '%s'\n", optarg);
            goto out;
          }
          break;
        case 'W': {
          char werr[256];
          if (pl_parse_width(optarg, &o.width_mm, werr, sizeof werr) != 0) {
            fprintf(stderr, "cartpend: --width: %s\n", werr);
            goto out;
          }
          break;
        }
        case 'B': o.backend = optarg; break;
        case 'N': o.no_frames = 1; break;
        case 'f': o.force = 1; break;
        case 'S': {
          char serr[160];
          if (shard_parse(optarg, &o.shard_i, &o.shard_n, serr, sizeof serr) != 0) {
            fprintf(stderr, "cartpend: %s\n", serr);
            goto out;
          }
          break;
        }
        default: usage(stderr); goto out;
      }
      continue;
    }
    /* a non-option word: the command, then case files */
    if (!command)
      command = argv[optind];
    else
      cases[ncases++] = argv[optind];
    optind++;
  }
  if (!command) {
    usage(stderr);
    goto out;
  }
  if (pipeline_set_command(&o, command) != 0) {
    fprintf(stderr, "cartpend: unknown command '%s' (try --help)\n", command);
    goto out;
  }
  if (o.shard_n > 0 && o.upto != STAGE_RUN) {
    fprintf(stderr, "cartpend: --shard goes with the run command only\n");
    goto out;
  }
  rc = run_command(&o, (const char *const *)cases, ncases);
out:
  free(cases);
  return rc;
}
