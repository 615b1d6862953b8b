#!/usr/bin/env python3
"""Peak memory per rank of a sort-last run against one process, on the same big mesh.

  scripts/bench-mpi-memory.py [--rasterflow BIN] [--graph G] [--set NODE.PARAM=V ...]
                              [--ranks 4] [--out DIR]

Runs G (default bench/scenes/grid131k.json at mesh.n=2048: 8 388 608 triangles, 1920x1080)
once in one process and once under `mpirun -np N`, both with --threads 1, checks that the two
images are the same bytes, and prints one markdown table from their stats.json: each process's
peak resident memory (`peak_rss_bytes`, getrusage), its triangles and halo, and its fraction of
the single process's peak. A second pair of runs at mesh.n=1 (two triangles, the same frame)
gives the part that does not depend on the mesh (the program, MPI, the full-size framebuffer
every rank draws into and the composite's buffers), so the table also shows what each rank
holds for its share of the mesh against one process's whole mesh. Standard library only.
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def mpirun(n):
    cmd = ["mpirun", "--oversubscribe"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + ["-np", str(n)]


def run(cmd):
    result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.stderr.write(result.stdout[-4000:])
        sys.exit("error: %s exited with %d" % (" ".join(map(str, cmd)), result.returncode))


def peaks(binary, graph, sets, ranks, out):
    """[(rank, peak bytes, triangles, halo)] of one run; one process when ranks is 0."""
    args = [str(binary), "run", str(graph), "-q", "--threads", "1", "-o", str(out)]
    for s in sets:
        args += ["--set", s]
    run(mpirun(ranks) + args if ranks else args)
    stats = json.loads((out / "stats.json").read_text())
    if not ranks:
        counters = next((n.get("counters", {}) for n in stats["nodes"].values()
                         if n.get("type") == "source.mesh"), {})
        return [(0, stats["peak_rss_bytes"], counters.get("triangles", 0), 0)]
    return [(r["rank"], r["peak_rss_bytes"], r["triangles"], r["halo_triangles"])
            for r in stats["mpi"]["per_rank"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rasterflow", default=str(ROOT / "build" / "bin" / "rasterflow"))
    ap.add_argument("--graph", default=str(ROOT / "bench" / "scenes" / "grid131k.json"))
    ap.add_argument("--set", action="append", default=None, dest="sets")
    ap.add_argument("--ranks", type=int, default=4)
    ap.add_argument("--out", default=str(ROOT / "build" / "bench-mpi-memory"))
    a = ap.parse_args()
    sets = a.sets if a.sets is not None else ["mesh.n=2048"]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    single = peaks(a.rasterflow, a.graph, sets, 0, out / "single")
    spread = peaks(a.rasterflow, a.graph, sets, a.ranks, out / ("np%d" % a.ranks))
    same = (out / "single" / "image.png").read_bytes() == \
        (out / ("np%d" % a.ranks) / "image.png").read_bytes()
    tiny = sets + ["mesh.n=1"]  # the last --set wins
    base1 = peaks(a.rasterflow, a.graph, tiny, 0, out / "single-tiny")[0][1]
    baseN = {r: b for r, b, _, _ in peaks(a.rasterflow, a.graph, tiny, a.ranks, out / "np-tiny")}

    mb = lambda b: "%.0f" % (b / 1e6)
    whole = single[0][1]
    print("%s, %s, %s %s, %d ranks on one machine, --threads 1, graph %s %s" % (
        datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        platform.node(), platform.system(), platform.release(), a.ranks,
        os.path.relpath(a.graph, ROOT), " ".join("--set " + s for s in sets)))
    print("images identical: %s" % ("yes" if same else "NO"))
    print()
    print("| process | triangles | halo | peak MB | of one process | without the mesh MB | "
          "for the mesh MB | of one process's mesh |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    print("| one process | %d | 0 | %s | 100 %% | %s | %s | 100 %% |" % (
        single[0][2], mb(whole), mb(base1), mb(whole - base1)))
    for r, b, t, h in spread:
        print("| rank %d of %d | %d | %d | %s | %.0f %% | %s | %s | %.0f %% |" % (
            r, a.ranks, t, h, mb(b), 100 * b / whole, mb(baseN[r]), mb(b - baseN[r]),
            100 * (b - baseN[r]) / (whole - base1)))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
