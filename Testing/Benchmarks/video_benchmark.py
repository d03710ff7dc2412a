#!/usr/bin/env python3
"""VideoDelivery benchmarks (not part of the tests): renders a ParaView 1080p
and 4K sequence once, measures ParaView's own compressors and JPEG on it in
the same pvbatch run, then runs raysuite_video_benchmark (codec sweep,
pipeline latency and throughput against the bare libavcodec loop, 4 tile
servers) and writes tables and plots.

    python3 video_benchmark.py BUILD_DIR OUTPUT_DIR [--runs N] [--quick | --smoke]

--smoke runs every part once on small frames (320x180 and 640x360, a few
frames each) with its data and plots in OUTPUT_DIR: the ctest
benchmark-smoke.video_benchmark, so that a broken benchmark fails CI. Its
figures are not results.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
XVFB = [os.path.join(SOURCE, "Testing", "Tools", "xvfb-run-retry")]
sys.path.insert(0, os.path.join(SOURCE, "Testing", "Tools"))
from run_benchmarks import run_record  # noqa: E402


def frames(data, width, height, count):
    os.makedirs(data, exist_ok=True)
    raw = os.path.join(data, "video_%dx%d_%d.rgba" % (width, height, count))
    peers = raw.replace(".rgba", "_peers.json")
    if not (os.path.exists(raw) and os.path.exists(peers)):
        subprocess.run(XVFB + ["pvbatch", os.path.join(HERE, "video_frames_and_peers.py"), "--output", raw,
                               "--width", str(width), "--height", str(height), "--frames", str(count),
                               "--json", peers], check=True, stdout=subprocess.DEVNULL)
    return raw, json.load(open(peers))


def run(binary, mode, raw, width, height, count, out, env=None):
    subprocess.run([binary, mode, raw, str(width), str(height), str(count), out], check=True,
                   env=dict(os.environ, **(env or {})))
    return json.load(open(out))


def median_of(runs, path):
    values = []
    for r in runs:
        v = r
        for key in path:
            v = v[key]
        if v is not None:
            values.append(v)
    return statistics.median(values) if values else None


def pipeline_summary(runs):
    keys = ["pipeline_grab_to_displayable_ms.median", "bare_loop_ms.total", "overhead_vs_bare_loop",
            "throughput_shown_hz"]
    summary = {k: median_of(runs, k.split(".")) for k in keys}
    summary["min_max"] = {k: [min(r[k.split(".")[0]][k.split(".")[1]] if "." in k else r[k] for r in runs),
                              max(r[k.split(".")[0]][k.split(".")[1]] if "." in k else r[k] for r in runs)]
                          for k in keys}
    stages = sorted(runs[0]["pipeline_stage_median_ms"])
    summary["stages_ms"] = {s: median_of(runs, ["pipeline_stage_median_ms", s]) for s in stages}
    summary["bare_loop_ms"] = {s: median_of(runs, ["bare_loop_ms", s]) for s in runs[0]["bare_loop_ms"]}
    summary["runs"] = len(runs)
    return summary


def plots(codecs, peers, pipe1080, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for codec in ("h264", "hevc"):
        for preset, style in (("ultrafast", "-o"), ("veryfast", "--s")):
            rows = [r for r in codecs["runs"] if r["codec"] == codec and r["preset"] == preset]
            axes[0].plot([r["mbps"] for r in rows], [r["ssim"] for r in rows], style, label="%s %s" % (codec, preset))
            axes[1].plot([r["bytes_per_frame"] / 1e3 for r in rows], [r["encode_ms"] for r in rows], style,
                         label="%s %s" % (codec, preset))
    axes[0].axhline(0.98, color="gray", lw=0.8, ls=":")
    axes[0].set_xscale("log", base=2)
    axes[0].set_xlabel("bit rate (Mb/s at 60 Hz)")
    axes[0].set_ylabel("SSIM against the rendered frame")
    axes[0].legend()
    axes[0].set_title("Quality per bit rate, 1080p ParaView frames")
    for name, p in peers["peers"].items():
        axes[1].plot(p["bytes_per_frame_median"] / 1e3, p["compress_ms_median"], "k^")
        axes[1].annotate(name.split(" (")[0], (p["bytes_per_frame_median"] / 1e3, p["compress_ms_median"]),
                         fontsize=7, xytext=(3, 3), textcoords="offset points")
    axes[1].set_xscale("log")
    axes[1].set_xlabel("bytes per 1080p frame (KB)")
    axes[1].set_ylabel("encode / compress ms")
    axes[1].set_title("Bytes against time: video vs ParaView's compressors")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "video_quality_bitrate.png"), dpi=110)
    fig, ax = plt.subplots(figsize=(7, 3.2))
    order = ["server.convert", "server.encode", "server.queue_send", "network", "client.decode", "client.to_rgba"]
    left = 0
    for stage in order:
        value = pipe1080["stages_ms"].get(stage) or 0
        ax.barh(["1080p"], [value], left=[left], label=stage)
        left += value
    ax.set_xlabel("milliseconds (medians per stage), grab to displayable RGBA")
    ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.35))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "video_latency_stages.png"), dpi=110)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build")
    parser.add_argument("out")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--reuse-codecs", action="store_true", help="keep the codec sweep of the last run")
    parser.add_argument("--smoke", action="store_true", help="every part once on small frames (ctest)")
    args = parser.parse_args()
    binary = os.path.join(args.build, "bin", "raysuite_video_benchmark")
    os.makedirs(args.out, exist_ok=True)
    images = args.out if args.smoke else os.path.join(SOURCE, "Documentation", "images")
    # Taken before the run: the plots below rewrite Documentation/images.
    record = run_record(SOURCE, [args.out, images])
    record["smoke"] = args.smoke
    tmp = os.path.join(args.out if args.smoke else args.build, "bench-data")
    os.makedirs(tmp, exist_ok=True)
    # (width, height, frames) of the "1080p" and "2160p" sequences.
    hd, uhd = ((320, 180, 8), (640, 360, 4)) if args.smoke else ((1920, 1080, 60), (3840, 2160, 16))
    if args.smoke:
        args.runs, args.quick = 1, True
    raw1080, peers1080 = frames(tmp, *hd)
    raw2160, peers2160 = frames(tmp, *uhd)

    def count(n, seq):
        return min(n, seq[2])
    sweep = os.path.join(tmp, "codecs.json")
    if args.reuse_codecs and os.path.exists(sweep):
        codecs = json.load(open(sweep))
    else:
        codecs = run(binary, "codecs", raw1080, hd[0], hd[1], count(12 if args.quick else 30, hd), sweep)
    convert = {"1080p": run(binary, "convert", raw1080, hd[0], hd[1], count(30, hd), os.path.join(tmp, "convert_1080.json")),
               "2160p": run(binary, "convert", raw2160, uhd[0], uhd[1], count(16, uhd), os.path.join(tmp, "convert_2160.json"))}
    p1080 = [run(binary, "pipeline", raw1080, hd[0], hd[1], count(30, hd), os.path.join(tmp, "p1080_%d.json" % i))
             for i in range(args.runs)]
    p2160 = [run(binary, "pipeline", raw2160, uhd[0], uhd[1], count(16, uhd), os.path.join(tmp, "p2160_%d.json" % i))
             for i in range(max(1, args.runs // 2))]
    # Offered above the target rate (120 Hz: what is assembled is then the
    # capacity) and at 60 Hz.
    tiles = {hz: [run(binary, "tiles", raw1080, hd[0], hd[1], count(10, hd), os.path.join(tmp, "tiles_%d_%d.json" % (hz, i)),
                      {"RAYSUITE_TILES_HZ": str(hz)}) for i in range(max(1, args.runs // 2))] for hz in (120, 60)}
    lz4 = peers1080["peers"]["LZ4 (ParaView default, vtkLZ4Compressor 0 3)"]["bytes_per_frame_median"]
    best = [r for r in codecs["runs"] if r["ssim"] is not None and r["ssim"] >= 0.98]
    smallest = min(best, key=lambda r: r["bytes_per_frame"]) if best else None
    at16 = [r for r in codecs["runs"] if r["codec"] == "h264" and r["preset"] == "ultrafast" and r["mbps"] == 16][0]
    result = {
        "machine": record, "cpus": os.cpu_count(), "runs": args.runs,
        "codecs_1080p": codecs, "peers_1080p": peers1080, "peers_2160p": peers2160,
        "conversion": convert,
        "pipeline_1080p": pipeline_summary(p1080), "pipeline_2160p": pipeline_summary(p2160),
        "tiles_4x960x540": {str(hz): {"assembled_hz_median": statistics.median(t["assembled_hz"] for t in runs),
                                      "assembled_hz_min_max": [min(t["assembled_hz"] for t in runs),
                                                               max(t["assembled_hz"] for t in runs)],
                                      "runs": runs} for hz, runs in tiles.items()},
        "bandwidth": {"lz4_bytes_per_frame": lz4, "h264_16mbps_ultrafast_bytes": at16["bytes_per_frame"],
                      "h264_16mbps_ultrafast_ssim": at16["ssim"], "ratio_at_16mbps": lz4 / at16["bytes_per_frame"],
                      "smallest_at_ssim_0_98": smallest,
                      "ratio_smallest": lz4 / smallest["bytes_per_frame"] if smallest else None},
    }
    with open(os.path.join(args.out, "video_delivery.json"), "w") as f:
        json.dump(result, f, indent=1)
    plots(codecs, peers1080, result["pipeline_1080p"], images)
    print(json.dumps({k: result[k] for k in ("bandwidth", "pipeline_1080p", "pipeline_2160p")}, indent=1))
    print("tiles:", {hz: r["assembled_hz_median"] for hz, r in result["tiles_4x960x540"].items()})


if __name__ == "__main__":
    sys.exit(main())
