#!/usr/bin/env python3
"""Size sweeps of "What accuracy costs": for each line of graphs/tradeoff_sizes.txt, one
`rasterflow compare` per size (its own exact reference each time), then per graph a Markdown
table (a row per variant: the median time with its 95 % interval and the error at every size)
and docs/tradeoffs/sizes_GRAPH.svg (time against size, log-log, one line per variant with its
intervals). The tables go into README.md between the sizes:begin and sizes:end markers."""
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("BUILD", os.path.join(ROOT, "build")), "bin", "rasterflow")
REPEAT = os.environ.get("REPEAT", "10")
MAX_RUNS = os.environ.get("MAX_RUNS", "20")
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"]


def sweeps():
    for line in open(os.path.join(ROOT, "graphs", "tradeoff_sizes.txt")):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, title, sizes, args = [part.strip() for part in line.split("|")]
        params = [s.split("=", 1) for s in sizes.split()]
        values = [p[1].split(",") for p in params]
        if len({len(v) for v in values}) != 1:
            sys.exit(f"graphs/tradeoff_sizes.txt: {name}: the size params need as many values each")
        points = [[(params[i][0], values[i][k]) for i in range(len(params))]
                  for k in range(len(values[0]))]
        yield name, title, points, args.split()


def size_of(stats):
    """The scene's size at this point: triangles drawn and pixels of the framebuffer."""
    triangles = 0
    pixels = 0
    for node in stats["nodes"].values():
        counters = node.get("counters", {})
        if node.get("type") == "source.mesh":
            triangles += counters.get("triangles", 0)
        if "pixels" in counters:
            pixels = max(pixels, counters["pixels"])
    return triangles, pixels


def run_point(name, point, args):
    tag = "-".join(f"{p.split('.')[-1]}{v}" for p, v in point)
    out = os.path.join(ROOT, "out", "tradeoff-sizes", f"{name}-{tag}")
    # The size is the graph's own (compare's --set would make it a variant, which the
    # reference would not share): a copy of the graph with the params set, its relative file
    # names made absolute.
    graph = json.load(open(os.path.join(ROOT, "graphs", name + ".json")))
    for node in graph["nodes"].values():
        for key, value in node.get("params", {}).items():
            if isinstance(value, str) and os.path.isfile(os.path.join(ROOT, "graphs", value)):
                node["params"][key] = os.path.join(ROOT, "graphs", value)
    for p, v in point:
        node, param = p.split(".", 1)
        graph["nodes"][node].setdefault("params", {})[param] = json.loads(v)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    copy = out + ".json"
    with open(copy, "w") as f:
        json.dump(graph, f, indent=1)
    command = [BIN, "compare", copy, *args, "--repeat", REPEAT, "--max-runs", MAX_RUNS, "-q",
               "-o", out]
    if not os.environ.get("DISPLAY"):
        command = ["xvfb-run", "-a", *command]
    print("==", " ".join(command[command.index(BIN):]), file=sys.stderr)
    subprocess.run(command, cwd=ROOT, check=True)
    rows = list(csv.DictReader(open(os.path.join(out, "compare.csv"))))
    compare = json.load(open(os.path.join(out, "compare.json")))
    triangles, pixels = 0, 0
    for variant in compare["variants"]:
        if variant.get("reference"):
            continue
        nodes = variant.get("nodes", {})
        t = sum(n.get("counters", {}).get("triangles", 0) for n in nodes.values()
                if n.get("type") == "source.mesh")
        triangles = max(triangles, t)
        break
    result = {}
    for r in rows:
        if r["reference"] != "1":
            result[r["label"]] = r
    return result, triangles


def svg_plot(title, xs, xlabel, series, path):
    """Time against size, log-log: one polyline per variant, its intervals as vertical bars."""
    w, h, left, right, top, bottom = 760, 420, 80, 230, 40, 60
    ys = [v for s in series.values() for (_, lo, _, hi) in s for v in (lo, hi) if v > 0]
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    x1 = max(x1, x0 + 1)
    y1 = max(y1, y0 + 1)

    def px(x):
        return left + (math.log10(x) - x0) / (x1 - x0) * (w - left - right)

    def py(y):
        return h - bottom - (math.log10(y) - y0) / (y1 - y0) * (h - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2 - 80}" y="22" font-size="15">{title}</text>']
    for e in range(x0, x1 + 1):
        x = px(10 ** e)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{h - bottom}" stroke="#ddd"/>')
        out.append(f'<text x="{x - 12:.1f}" y="{h - bottom + 18}">1e{e}</text>')
    for e in range(y0, y1 + 1):
        y = py(10 ** e)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{w - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 48}" y="{y + 4:.1f}">{10 ** e:g} ms</text>')
    out.append(f'<text x="{left + 120}" y="{h - 18}">{xlabel} (log)</text>')
    mid = (top + h - bottom) / 2
    out.append(f'<text x="16" y="{mid:.0f}" text-anchor="middle" '
               f'transform="rotate(-90 16 {mid:.0f})">ms per run: median, 95 % interval (log)</text>')
    for k, (label, points) in enumerate(series.items()):
        c = COLOURS[k % len(COLOURS)]
        pts = " ".join(f"{px(x):.1f},{py(m):.1f}" for (x, _, m, _) in points)
        out.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="2"/>')
        for (x, lo, m, hi) in points:
            out.append(f'<line x1="{px(x):.1f}" y1="{py(lo):.1f}" x2="{px(x):.1f}" '
                       f'y2="{py(hi):.1f}" stroke="{c}" stroke-width="3"/>')
            out.append(f'<circle cx="{px(x):.1f}" cy="{py(m):.1f}" r="4" fill="{c}"/>')
        ly = top + 10 + 18 * k
        out.append(f'<line x1="{w - right + 12}" y1="{ly}" x2="{w - right + 32}" y2="{ly}" '
                   f'stroke="{c}" stroke-width="3"/>')
        out.append(f'<text x="{w - right + 38}" y="{ly + 4}">{label}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    os.makedirs(os.path.join(ROOT, "docs", "tradeoffs"), exist_ok=True)
    tables = []
    for name, title, points, args in sweeps():
        results = []
        for point in points:
            results.append(run_point(name, point, args))
        labels = list(results[0][0].keys())
        byTriangles = len({t for _, t in results}) == len(results) and results[0][1] > 0
        if byTriangles:
            xs = [t for _, t in results]
            xlabel = "triangles"
            heads = [f"{int(t):,} triangles" for t in xs]
        else:
            xs = [int(point[0][1]) * int(point[1][1]) if len(point) > 1 else int(point[0][1])
                  for point in points]
            xlabel = "pixels"
            heads = [" × ".join(v for _, v in point) for point in points]
        series = {}
        for label in labels:
            series[label] = [(x, float(res[label]["total_ms_ci_low"]),
                              float(res[label]["total_ms_median"]),
                              float(res[label]["total_ms_ci_high"]))
                             for x, (res, _) in zip(xs, results) if label in res]
        svg = f"sizes_{name}.svg"
        svg_plot(title.split("(")[0].strip(), xs, xlabel, series,
                 os.path.join(ROOT, "docs", "tradeoffs", svg))
        lines = [f"#### {title}", "",
                 f"`rasterflow compare graphs/{name}.json {' '.join(args)}` with "
                 + ", ".join(f"`{p}`" for p, _ in points[0]) + " at each size", "",
                 "| variant | " + " | ".join(heads) + " | growth of time, first to last size |",
                 "|---|" + "---:|" * len(heads) + "---:|"]
        for label in labels:
            cells = []
            for res, _ in results:
                r = res.get(label)
                if not r or r["status"] != "ok":
                    cells.append("failed")
                    continue
                cells.append(f"{float(r['total_ms_median']):.2f} [{float(r['total_ms_ci_low']):.2f}, "
                             f"{float(r['total_ms_ci_high']):.2f}] ms, error "
                             f"{float(r['id_mismatch_percent']):.3f} % ids / "
                             f"{float(r['color_mean_error']):.5f}")
            first, last = series[label][0][2], series[label][-1][2]
            grow = f"{last / first:.1f}× for {xs[-1] / xs[0]:.0f}× the {xlabel}" if first > 0 else ""
            lines.append(f"| {label} | " + " | ".join(cells) + f" | {grow} |")
        lines += ["", f"![{title}](docs/tradeoffs/{svg})", ""]
        tables.append("\n".join(lines))
    readme = open(os.path.join(ROOT, "README.md")).read()
    begin, end = "<!-- sizes:begin -->", "<!-- sizes:end -->"
    if begin not in readme or end not in readme:
        sys.exit("README.md has no sizes:begin / sizes:end markers")
    head, rest = readme.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(os.path.join(ROOT, "README.md"), "w") as f:
        f.write(head + begin + "\n" + "\n".join(tables) + end + tail)
    print("updated README.md and docs/tradeoffs/sizes_*.svg", file=sys.stderr)


if __name__ == "__main__":
    main()
