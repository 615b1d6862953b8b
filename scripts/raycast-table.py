#!/usr/bin/env python3
"""README's ray-casting table from one run of the benchmark (make bench-raycast).

Runs BENCH (default build/bin/rasterflow_bench) once with --benchmark_filter=Raycast and
REPETITIONS repetitions (default 3; the cases alternate per scene and thread count, so each
group is measured under the same load) and prints the Markdown table of README's section
"Ray casting": per scene and thread count the grid baseline, the BVH, Embree's default and its
fastest configuration (build + trace = total, medians) and the ratios BVH vs grid and
BVH / Embree fastest. Without Embree in the build its columns say "not built".

usage: scripts/raycast-table.py [BENCH] [REPETITIONS]
"""
import json
import re
import subprocess
import sys

bench = sys.argv[1] if len(sys.argv) > 1 else "build/bin/rasterflow_bench"
repetitions = sys.argv[2] if len(sys.argv) > 2 else "3"

run = subprocess.run(
    [bench, "--benchmark_filter=BM_Raycast(Bvh|Grid|Embree)", "--benchmark_format=json",
     f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true"],
    stdout=subprocess.PIPE, check=True, text=True)
report = json.loads(run.stdout)

# (method, scene, threads) -> the median's row; names look like
# BM_RaycastBvh/scene:6/threads:1/real_time_median or .../packets:1/...
medians = {}
for b in report["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    m = re.match(r"BM_Raycast(\w+)/scene:(\d+)/threads:(\d+)", b["name"])
    if not m:
        continue
    if b.get("error_occurred"):
        sys.exit(f"error: {b['name']}: {b.get('error_message', 'failed')}")
    medians[(m.group(1), int(m.group(2)), int(m.group(3)))] = b


def ms(value):
    return f"{value:.1f}" if value < 10 else f"{value:.0f}"


def parts(row):
    if row is None:
        return "not built"
    total = row["real_time"]
    return f"{ms(row['build_ms'])} + {ms(row['trace_ms'])} = {ms(total)} ms"


def scene_name(scene, row):
    triangles = f"{int(row['triangles']):,}"
    if scene == 0:
        return f"{triangles} large overlapping triangles (~100 per pixel)"
    return f"icosphere level {scene}, {triangles} triangles"


print(f"Machine: {report['context'].get('num_cpus')} CPUs, "
      f"load average {', '.join(f'{x:.1f}' for x in report['context'].get('load_avg', []))}; "
      f"medians of {repetitions} repetitions, {report['context'].get('date', '')}")
print()
print("| scene | threads | grid (before) | BVH: build + trace = total "
      "| Embree default: build + trace = total | Embree fastest: build + trace = total "
      "| BVH vs grid | BVH / Embree fastest |")
print("|---|---:|---:|---:|---:|---:|---:|---:|")
scenes = []
for (_, scene, threads) in medians:
    if (scene, threads) not in scenes:
        scenes.append((scene, threads))
for scene, threads in scenes:
    bvh = medians.get(("Bvh", scene, threads))
    grid = medians.get(("Grid", scene, threads))
    default = medians.get(("EmbreeDefault", scene, threads))
    fastest = medians.get(("EmbreePackets", scene, threads))
    if bvh is None or grid is None:
        continue
    speedup = grid["real_time"] / bvh["real_time"]
    ratio = f"{bvh['real_time'] / fastest['real_time']:.2f}" if fastest else "not built"
    print(f"| {scene_name(scene, bvh)} | {threads} | {ms(grid['real_time'])} ms | {parts(bvh)} "
          f"| {parts(default)} | {parts(fastest)} | {speedup:.1f}× faster | {ratio} |")
