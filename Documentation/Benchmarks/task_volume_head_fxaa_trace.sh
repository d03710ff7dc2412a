#!/bin/bash
# Issue 23: where Task Volume's frame goes with FXAA on (head phantom, 1920x1080).
# Runs the task_volume_head spec's pipeline by hand for 7 frames per case, keeping
# the mapper's per-frame rows (RAYSUITE_TASK_VOLUME_TIMES) that the spec only
# summarises as medians, with llvmpipe's default threads (LP_NUM_THREADS unset:
# one per CPU, 2 here) and with LP_NUM_THREADS=0 (llvmpipe rasterises in the
# calling thread, inside ParaView's passes). From the source tree, its Release
# build in build/, RAYSUITE_BENCH_DATA holding head300x370x316.vti.
set -e
SRC=$(pwd); OUT=${1:-/tmp/fxtrace}
export PYTHONPATH="$SRC/Testing/Tools${PYTHONPATH:+:$PYTHONPATH}"  # the pipeline's helpers, from the copy
sed 's/^        os.unlink(times_file)$/        import shutil; shutil.copy(times_file, os.environ["KEEP_ROWS"]); print("VIEW_FRAMES", json.dumps(times))/' \
  "$SRC/Testing/Benchmarks/task_volume_vs_paraview_pipeline.py" > "$OUT/pipeline_keep_rows.py"
for lp in default 0; do
  for fx in 1 0; do
    rows="$OUT/rows_lp${lp}_fxaa${fx}.jsonl"; rm -f "$rows"
    env $( [ $lp = 0 ] && echo LP_NUM_THREADS=0 ) KEEP_ROWS="$rows" \
      RAYSUITE_PLUGIN_DIR="$SRC/build/lib/paraview-5.11/plugins" \
      xvfb-run -a -s '-screen 0 1280x1024x24 -noreset' pvbatch "$OUT/pipeline_keep_rows.py" \
      task head:300,370,316 1920 1080 7 $fx > "$OUT/log_lp${lp}_fxaa${fx}.txt" 2>&1
    python3 - "$rows" "$OUT/log_lp${lp}_fxaa${fx}.txt" $lp $fx <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])][1:8]
view = json.loads([l for l in open(sys.argv[2]) if l.startswith("VIEW_FRAMES")][0].split(" ", 1)[1])
f = lambda xs: " ".join("%.3f" % x for x in xs)
print("llvmpipe threads %s, FXAA %s" % ("default (2)" if sys.argv[3] == "default" else "0 (inline)", "on" if sys.argv[4] == "1" else "off"))
print("  view frame      ", f(view), " median %.3f" % statistics.median(view))
print("  mapper frame    ", f([r["frame"] for r in rows]), " median %.3f" % statistics.median(r["frame"] for r in rows))
print("  mapper render   ", f([r["render"] for r in rows]), " median %.3f" % statistics.median(r["render"] for r in rows))
print("  mapper quad     ", f([r["quad"] for r in rows]))
print("  outside mapper  ", f([t - r["frame"] for t, r in zip(view, rows)]), " median %.3f" % statistics.median(t - r["frame"] for t, r in zip(view, rows)))
PY
  done
done
