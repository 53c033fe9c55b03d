"""``quad-drake bench memory``: a long run keeps its memory flat and its log
linear in its duration.

Each duration runs ``quad-drake simulate`` of ``paper`` in a process of its
own, which reports its peak resident memory; the log's size on disk is
compared too."""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from quad_drake.bench.timing import save_report

_PROBE = """
import json, resource, sys
from quad_drake.cli import main
code = main(sys.argv[1:])
print(json.dumps({"code": code,
                  "peak_rss_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def _run(scenario_file, duration, out_dir):
    args = ["simulate", "--scenario_file", str(scenario_file), "--scenario_name", "paper",
            "--scenario_text", f"{{duration: {duration}}}", "--no-recording", "--no-figures",
            "--out", str(out_dir)]
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", _PROBE, *args], capture_output=True,
                            text=True, check=True)
    probe = json.loads(result.stdout.strip().splitlines()[-1])
    return {"duration": duration, "wall_time": time.perf_counter() - start,
            "exit_code": probe["code"], "peak_rss_MiB": probe["peak_rss_MiB"],
            "log_bytes": os.path.getsize(Path(out_dir) / "paper" / "log.npz")}


def bench_memory(scenario_file, out_dir, quick=False, progress=sys.stderr):
    """Peak memory and log size of a short and a 6× longer ``paper`` run."""
    durations = (1.0, 6.0) if quick else (10.0, 60.0)
    runs = []
    with tempfile.TemporaryDirectory() as scratch:
        for duration in durations:
            progress.write(f"  paper, {duration:g} s ...\n")
            runs.append(_run(scenario_file, duration, Path(scratch) / f"{duration:g}"))
    short, long = runs
    report = {"date": time.strftime("%Y-%m-%d"), "quick": quick, "runs": runs,
              "rss_growth": long["peak_rss_MiB"] / short["peak_rss_MiB"] - 1.0,
              "log_bytes_ratio": long["log_bytes"] / short["log_bytes"],
              "duration_ratio": long["duration"] / short["duration"]}
    return save_report(report, out_dir, "bench_memory")


def format_memory_report(report) -> str:
    lines = ["| paper run | peak resident memory (MiB) | log.npz (KiB) | wall time (s) |",
             "|---|---|---|---|"]
    for run in report["runs"]:
        lines.append(f"| {run['duration']:g} s | {run['peak_rss_MiB']:.0f} | "
                     f"{run['log_bytes'] / 1024:.0f} | {run['wall_time']:.1f} |")
    lines += ["", f"Peak memory growth {100 * report['rss_growth']:.1f} % for "
              f"{report['duration_ratio']:g}× the duration; log size ×"
              f"{report['log_bytes_ratio']:.2f}."]
    return "\n".join(lines)
