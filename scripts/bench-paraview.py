#!/usr/bin/env python3
"""RasterFlow's sort-last frame against ParaView's (pvbatch, IceT) on the same mesh and ranks.

  scripts/bench-paraview.py [--rasterflow BIN] [--graph G] [--ranks 1,2,4] [--repeat R]
                            [--runs K] [--out DIR]

Exports the graph's world-space mesh once (a probe on the input of its cut, a .vtp), then for
each N, interleaved: K runs of `mpirun -np N rasterflow run G --repeat R`, then one
`xvfb-run mpirun -np N pvbatch bench/paraview/render.py` that reads that mesh on every rank,
keeps RasterFlow's face range [⌊T·r/N⌋, ⌊T·(r+1)/N⌋) and times R renders after 2 warm-ups.
Prints one markdown table and writes it, results.json and both pictures per N into DIR.

RasterFlow's frame: the stages from the cut to the framebuffer (each rank's median over R
repeats, the slowest rank), plus rank 0's composite (fold and swap, waiting included) and
gather; the median over the K runs. ParaView's frame: the median wall time of Render() on
rank 0; its composite: ICET_COMPOSITE_TIME on rank 0 (IceT's draw-frame time less its render
and buffer-read times: compression, exchange, blending, collection to rank 0, waiting).
Standard library only; pvbatch runs the ParaView side.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RENDER = ROOT / "bench" / "paraview" / "render.py"
# The stages the engine cuts through (README, "Where the triangles are cut").
PER_TRIANGLE = {"transform.view", "transform.projection", "transform.viewport", "clip.homogeneous",
                "clip.frustum", "clip.guardband", "clip.none", "shade.lighting"}


def mpirun(n):
    cmd = ["mpirun", "--oversubscribe"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + ["-np", str(n)]


def run(cmd, **kw):
    result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if result.returncode != 0:
        # The first lines say what went wrong; stack-trace frames ("12  0x7f…") are left out.
        said = [l for l in result.stdout.splitlines() if not re.match(r"\s*\d+\s+0x[0-9a-f]+", l)]
        sys.stderr.write("\n".join(said[:60]) + "\n")
        sys.exit("error: %s exited with %d" % (" ".join(map(str, cmd)), result.returncode))
    return result.stdout


def nodes_of_type(graph, prefix):
    return [nid for nid, node in graph["nodes"].items() if node["type"].startswith(prefix)]


def one_node(graph, type_name):
    ids = nodes_of_type(graph, type_name)
    if len(ids) != 1:
        sys.exit("error: the graph needs exactly one %s node, has %d" % (type_name, len(ids)))
    return ids[0]


def source_of(graph, to):
    for a, b in graph["links"]:
        if b == to:
            return a
    sys.exit("error: nothing feeds %s" % to)


def chain_to(graph, visibility):
    """The per-triangle stages above the visibility node, topmost first (the cut's chain)."""
    chain = []
    node = source_of(graph, visibility + ".mesh").split(".")[0]
    while graph["nodes"][node]["type"] in PER_TRIANGLE:
        chain.insert(0, node)
        node = source_of(graph, node + ".mesh").split(".")[0]
    return chain


def scene_of(graph):
    """Camera, light and material params ParaView needs, with RasterFlow's defaults."""
    cam = graph["nodes"][one_node(graph, "scene.camera")].get("params", {})
    vis = graph["nodes"][one_node(graph, "visibility.zbuffer")].get("params", {})
    lights = graph["nodes"][one_node(graph, "scene.lights")].get("params", {})
    mesh = graph["nodes"][one_node(graph, "source.mesh")].get("params", {})
    points = [l for l in lights.get("lights", []) if l.get("type") == "point"]
    if len(points) != 1 or len(lights["lights"]) != 1:
        sys.exit("error: the graph's scene.lights must hold exactly one point light")
    ka = mesh.get("ka", [0.1, 0.1, 0.1])
    ambient = lights.get("ambient", [0.1, 0.1, 0.1])
    return {
        "eye": cam.get("eye", [0, 0, 5]), "target": cam.get("target", [0, 0, 0]),
        "up": cam.get("up", [0, 1, 0]), "fovy": cam.get("fovy_deg", 45.0),
        "size": "%dx%d" % (cam.get("width", 640), cam.get("height", 480)),
        "background": vis.get("background", [0.06, 0.06, 0.08]),
        "kd": mesh.get("kd", [0.8, 0.8, 0.8]), "ks": statistics.mean(mesh.get("ks", [0.5])),
        "shininess": mesh.get("shininess", 32),
        "ambient": statistics.mean(a * b for a, b in zip(ka, ambient)),
        "light": points[0]["position"], "light_color": points[0].get("intensity", [1, 1, 1]),
    }


def csv(v):
    return ",".join(repr(float(x)) for x in v)


def rasterflow_frame(stats, chain, visibility):
    mpi = stats["mpi"]
    cut = mpi["composites"][0]["cut_at"].split(".")[0]
    stages = (chain[chain.index(cut):] if cut in chain else chain) + [visibility]
    draw = max(sum(r["node_ms"][s] for s in stages) for r in mpi["per_rank"])
    r0 = mpi["per_rank"][0]
    return {"cut_at": mpi["composites"][0]["cut_at"], "stages": stages, "draw_ms": draw,
            "composite_ms": r0["composite_ms"] + r0["gather_ms"],
            "frame_ms": draw + r0["composite_ms"] + r0["gather_ms"]}


def icet_times(log, name):
    """Per rank, the values of one IceT timer entry in ParaView's timer log, in ms."""
    per_rank, rank = {}, None
    for line in log:
        m = re.match(r"# rank (\d+)", line)
        if m:
            rank = int(m.group(1))
            continue
        m = re.match(r"\s*%s,\s+([0-9.eE+-]+) seconds" % name, line)
        if m and rank is not None:
            per_rank.setdefault(rank, []).append(1e3 * float(m.group(1)))
    return per_rank


def gl_draw_times(log):
    """Rank 0, per Still Render, its longest "OpenGL Dev Render" entry (the draw with one rank,
    where IceT does not run), in ms."""
    frames, rank = [], None
    for line in log:
        m = re.match(r"# rank (\d+)", line)
        if m:
            rank = int(m.group(1))
        elif rank == 0 and line.startswith("Still Render"):
            frames.append(0.0)
        m = re.match(r"\s*OpenGL Dev Render,\s+([0-9.eE+-]+) seconds", line)
        if m and rank == 0 and frames:
            frames[-1] = max(frames[-1], 1e3 * float(m.group(1)))
    return frames


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def fmt(x):
    return "-" if x is None else "%.1f" % x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rasterflow", default=str(ROOT / "build" / "bin" / "rasterflow"))
    ap.add_argument("--graph", default=str(ROOT / "bench" / "scenes" / "sphere1m.json"))
    ap.add_argument("--ranks", default="1,2,4")
    ap.add_argument("--repeat", type=int, default=5, help="timed frames per run, both sides")
    ap.add_argument("--runs", type=int, default=3, help="RasterFlow runs per N (one composite each)")
    ap.add_argument("--out", default=str(ROOT / "build" / "bench-paraview"))
    args = ap.parse_args()

    if not shutil.which("pvbatch"):
        print("pvbatch not found: apt-get install paraview python3-paraview", file=sys.stderr)
        return 2
    for tool in ("mpirun", "xvfb-run"):
        if not shutil.which(tool):
            print("%s not found: apt-get install %s" % (tool, {"mpirun": "openmpi-bin",
                                                           "xvfb-run": "xvfb"}[tool]),
                  file=sys.stderr)
            return 2
    if not os.access(args.rasterflow, os.X_OK):
        print("error: %s is not built" % args.rasterflow, file=sys.stderr)
        return 2

    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    graph_path = Path(args.graph).resolve()
    graph = json.loads(graph_path.read_text())
    visibility = one_node(graph, "visibility.zbuffer")
    chain = chain_to(graph, visibility)
    if not chain:
        sys.exit("error: no per-triangle stage above %s to cut at" % visibility)
    scene = scene_of(graph)
    ranks = [int(n) for n in args.ranks.split(",")]
    load_before = os.getloadavg()

    # The world-space mesh with its vertex normals: what arrives at the topmost stage of the
    # chain, which is where RasterFlow cuts (checked against stats.json below).
    probe = source_of(graph, chain[0] + ".mesh")
    export = out / "export"
    run([args.rasterflow, "run", str(graph_path), "--probe", probe, "-o", str(export), "-q"])
    mesh = export / "probes" / (probe + ".vtp")
    print("mesh for ParaView: %s (%s)" % (mesh, (export / "probes" / (probe + ".txt")).read_text().strip()),
          file=sys.stderr)

    env = dict(os.environ, LP_NUM_THREADS="1")  # one llvmpipe thread per rank, as --threads 1
    rows = []
    for n in ranks:
        rf_runs = []
        for k in range(args.runs):
            rf_out = out / ("rasterflow-np%d" % n)
            run(mpirun(n) + [args.rasterflow, "run", str(graph_path), "--threads", "1",
                             "--repeat", str(args.repeat), "-o", str(rf_out), "-q"])
            rf_runs.append(rasterflow_frame(json.loads((rf_out / "stats.json").read_text()), chain,
                                           visibility))
        if rf_runs[0]["cut_at"] != chain[0] + ".mesh":
            sys.exit("error: RasterFlow cut at %s, the mesh was probed at %s.mesh"
                     % (rf_runs[0]["cut_at"], chain[0]))
        shutil.copy(rf_out / "image.png", out / ("rasterflow-np%d.png" % n))

        pv_out = out / ("paraview-np%d" % n)
        pv_cmd = mpirun(n) + [
            "-x", "LP_NUM_THREADS", "pvbatch", str(RENDER), "--mesh", str(mesh),
            "--out", str(pv_out), "--repeat", str(args.repeat), "--size", scene["size"],
            "--eye", csv(scene["eye"]), "--target", csv(scene["target"]), "--up", csv(scene["up"]),
            "--fovy", repr(float(scene["fovy"])), "--kd", csv(scene["kd"]),
            "--ks", repr(float(scene["ks"])), "--shininess", repr(float(scene["shininess"])),
            "--ambient", repr(float(scene["ambient"])), "--light", csv(scene["light"]),
            "--light-color", csv(scene["light_color"]), "--background", csv(scene["background"])]
        # One X server for all ranks. pvbatch now and then finds no X server at the number
        # xvfb-run picked ("bad X server connection"): a few tries, each at another number.
        for attempt in range(4):
            xvfb = ["xvfb-run", "-a", "-n", str(100 + (os.getpid() + 37 * attempt) % 800),
                    "-s", "-screen 0 %sx24" % scene["size"]]
            result = subprocess.run(xvfb + pv_cmd, stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True, env=env)
            (out / ("paraview-np%d.log" % n)).write_text(result.stdout)
            if result.returncode == 0 or "bad X server connection" not in result.stdout:
                break
            print("N = %d: pvbatch found no X server, again" % n, file=sys.stderr)
        if result.returncode != 0:
            said = [l for l in result.stdout.splitlines() if not re.match(r"\s*\d+\s+0x[0-9a-f]+", l)]
            sys.stderr.write("\n".join(said[:60]) + "\n")
            sys.exit("error: pvbatch exited with %d (log: %s)"
                     % (result.returncode, out / ("paraview-np%d.log" % n)))
        pv = json.loads((pv_out / "paraview.json").read_text())
        shutil.copy(pv_out / "paraview.png", out / ("paraview-np%d.png" % n))
        composite = icet_times(pv["log"], "ICET_COMPOSITE_TIME").get(0)
        render = icet_times(pv["log"], "ICET_RENDER_TIME").get(0) or gl_draw_times(pv["log"])
        row = {
            "ranks": n,
            "rf_frame_ms": statistics.median(r["frame_ms"] for r in rf_runs),
            "rf_draw_ms": statistics.median(r["draw_ms"] for r in rf_runs),
            "rf_composite_ms": statistics.median(r["composite_ms"] for r in rf_runs) if n > 1 else None,
            "pv_frame_ms": pv["frame_ms"],
            "pv_render_ms": statistics.median(render) if render else None,
            "pv_composite_ms": statistics.median(composite) if composite else None,
            "rf_runs": rf_runs, "pv_frames_ms": pv["frames_ms"],
            "pv_icet_entries": sorted({l.split(",")[0].strip() for l in pv["log"]
                                       if l.strip().startswith("ICET_")}),
        }
        row["ratio"] = row["pv_frame_ms"] / row["rf_frame_ms"]
        rows.append(row)
        print("N = %d: RasterFlow %.1f ms, ParaView %.1f ms" % (n, row["rf_frame_ms"], row["pv_frame_ms"]),
              file=sys.stderr)

    load_after = os.getloadavg()
    lines = [
        "%s, %s, nproc %d, load average %.2f %.2f %.2f before, %.2f %.2f %.2f after; %s, %s, "
        "%d timed frames per side, RasterFlow the median of %d runs"
        % (datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"), cpu_model(),
           os.cpu_count(), *load_before, *load_after, graph_path.name, scene["size"], args.repeat,
           args.runs),
        "",
        "| N | RasterFlow frame ms | RasterFlow composite ms | ParaView frame ms | "
        "ParaView composite ms | ParaView / RasterFlow frame | RasterFlow draw ms | ParaView draw ms |",
        # draw: RasterFlow's stages from the cut to the framebuffer (slowest rank); ParaView's
        # ICET_RENDER_TIME on rank 0, with one rank its "OpenGL Dev Render".
        "|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append("| %d | %s | %s | %s | %s | %.2f | %s | %s |" % (
            r["ranks"], fmt(r["rf_frame_ms"]), fmt(r["rf_composite_ms"]), fmt(r["pv_frame_ms"]),
            fmt(r["pv_composite_ms"]), r["ratio"], fmt(r["rf_draw_ms"]), fmt(r["pv_render_ms"])))
    table = "\n".join(lines)
    print(table)
    (out / "results.md").write_text(table + "\n")
    (out / "results.json").write_text(json.dumps(
        {"graph": str(graph_path), "scene": scene, "chain": chain, "rows": rows,
         "load_before": load_before, "load_after": load_after}, indent=1) + "\n")
    print("pictures and results: %s" % out, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
