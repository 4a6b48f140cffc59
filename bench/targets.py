#!/usr/bin/env python3
"""Issue 18's performance targets, each measured on this build and on a previous one.

Usage: targets.py NEW_DIR BASE_DIR [--repeat N] [--only NAME,...] [--scaling OUT_PREFIX]
  NEW_DIR, BASE_DIR: build directories holding flexmbd and bench/flexmbd_bench.

Every scene runs through the `flexmbd run` command line (the contract both builds share).
CPU time per step is taken from two runs of the same scene to two end times, so that the
start-up (compile, modes, initial conditions, stiffest-mode check) cancels:
    per step = (cpu(T2) - cpu(T1)) / (steps(T2) - steps(T1)).
The runs of the two builds are interleaved and repeated; the medians are printed, with the
ratio previous / now (> 1: faster now). Thread speed-ups use wall time, on this build only.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models")
TMP = tempfile.mkdtemp(prefix="flexmbd-bench-")


def cable(n, h, threads=None, output_step=1e-3):
    m = {"bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
                     "up": [0, 0, 1],
                     "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
                     "material": {"density": 7800, "youngs_modulus": 2e11},
                     "formulation": {"type": "ancf-cable", "elements": n}}],
         "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "beam", "s": 0},
                     "b": {"body": "ground"}}],
         "sensors": [{"name": "tip", "type": "position", "at": {"body": "beam", "s": 1}}],
         "solver": {"integrator": "hht", "step": h, "output_step": output_step}}
    if threads is not None:
        m["solver"]["threads"] = threads
    return m


def plate(k, threads=None):
    # A 1 m square steel sheet, 2 mm, k x k ANCF plate elements, pinned at two corners.
    m = {"bodies": [{"name": "sheet", "type": "plate", "origin": [0, 0, 0], "u": [1, 0, 0],
                     "v": [0, 1, 0], "thickness": 0.002,
                     "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
                     "formulation": {"type": "ancf-plate", "elements": [k, k]}}],
         "joints": [{"name": "p1", "type": "spherical", "a": {"body": "sheet", "uv": [0, 0]},
                     "b": {"body": "ground"}},
                    {"name": "p2", "type": "spherical", "a": {"body": "sheet", "uv": [1, 0]},
                     "b": {"body": "ground"}}],
         "sensors": [{"name": "corner", "type": "position",
                      "at": {"body": "sheet", "uv": [1, 1]}}],
         "solver": {"integrator": "hht", "step": 1e-3, "output_step": 1e-3}}
    if threads is not None:
        m["solver"]["threads"] = threads
    return m


def chain(n):
    # N rigid links (0.1 m steel rods) in a row, revolute joints about y, falling from
    # horizontal under gravity.
    L = 0.1
    bodies, joints = [], []
    for i in range(n):
        bodies.append({"name": "l%d" % i, "type": "rigid", "mass": 0.5,
                       "inertia": [1e-4, 4e-4, 4e-4], "position": [(i + 0.5) * L, 0, 0]})
        joints.append({"name": "j%d" % i, "type": "revolute", "axis": [0, 1, 0],
                       "a": {"body": "l%d" % i, "point": [-L / 2, 0, 0]},
                       "b": {"body": "ground" if i == 0 else "l%d" % (i - 1),
                             "point": [0, 0, 0] if i == 0 else [L / 2, 0, 0]}})
    return {"bodies": bodies, "joints": joints,
            "sensors": [{"name": "end", "type": "position",
                         "at": {"body": "l%d" % (n - 1), "point": [L / 2, 0, 0]}}],
            "solver": {"integrator": "hht", "step": 1e-3, "output_step": 1e-3}}


def squeezer(output_step):
    m = json.load(open(os.path.join(MODELS, "andrews-squeezer.json")))
    m["solver"] = {"integrator": "hht", "step": 1e-6, "output_step": output_step}
    return m


def seed_modal(modes):
    m = json.load(open(os.path.join(MODELS, "seed-modal-beam.json")))
    m["solver"]["output_step"] = 1e-3
    m["bodies"][0]["formulation"]["modes"] = modes
    return m


def run(binary, model, t_end, tag):
    m = json.loads(json.dumps(model))
    m["solver"]["t_end"] = t_end
    path = os.path.join(TMP, tag + ".json")
    with open(path, "w") as f:
        json.dump(m, f)
    out = os.path.join(TMP, tag + ".csv")
    r = subprocess.run([binary, "run", path, "--out", out, "--quiet"], capture_output=True,
                       text=True)
    lines = (r.stdout + r.stderr).strip().splitlines()
    summary = json.loads(lines[-1])
    if summary.get("status") != "ok":
        raise RuntimeError("%s: %s" % (tag, summary.get("error")))
    return summary, out


def per_step(binary, model, t1, t2, tag, clock="cpu_s"):
    a, _ = run(binary, model, t1, tag + "-1")
    b, csv = run(binary, model, t2, tag + "-2")
    steps = b["steps"] - a["steps"]
    wall = lambda s: s.get("wall_s", s["cpu_s"])
    d = (b[clock] - a[clock]) if clock == "cpu_s" else (wall(b) - wall(a))
    return d / steps, b, csv


def last_row(csv):
    with open(csv) as f:
        lines = f.read().strip().splitlines()
    return [float(x) for x in lines[-1].split(",")]


def gbench(build, name):
    exe = os.path.join(build, "bench", "flexmbd_bench")
    r = subprocess.run([exe, "--benchmark_filter=^%s$" % name, "--benchmark_min_time=0.5",
                        "--benchmark_format=json"], capture_output=True, text=True)
    b = json.loads(r.stdout)["benchmarks"][0]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3}[b["time_unit"]]
    return b["cpu_time"] * scale


def us(x):
    return "%.1f us" % (x * 1e6)


ROWS = []


def report(name, now, before, goal, met, note=""):
    ratio = before / now if before and now else float("nan")
    ROWS.append((name, now, before, ratio, goal, met, note))
    print("%-46s %12s %12s %7s  %-34s %s %s" % (
        name, us(now), us(before) if before else "-", ("%.2fx" % ratio) if before else "-",
        goal, "MET " if met else "NOT MET", note), flush=True)


def median_pair(fn_new, fn_base, repeat):
    new, base = [], []
    for _ in range(repeat):
        base.append(fn_base())
        new.append(fn_new())
    return statistics.median(new), statistics.median(base)


def main():
    args = sys.argv[1:]
    new_dir, base_dir = args[0], args[1]
    repeat = 3
    only = None
    scaling = None
    i = 2
    while i < len(args):
        if args[i] == "--repeat":
            repeat = int(args[i + 1]); i += 2
        elif args[i] == "--only":
            only = set(args[i + 1].split(",")); i += 2
        elif args[i] == "--scaling":
            scaling = args[i + 1]; i += 2
        else:
            raise SystemExit("unknown argument " + args[i])
    NEW = os.path.join(new_dir, "flexmbd")
    BASE = os.path.join(base_dir, "flexmbd")
    want = lambda k: only is None or k in only
    print("%-46s %12s %12s %7s  %-34s" % ("target", "now", "previous", "ratio", "goal"))

    if want("cable"):
        for h, t1, t2, goal in ((1e-4, 0.05, 0.15, 2.0), (1e-3, 0.3, 1.0, 1.0)):
            m = cable(64, h)
            n, b = median_pair(lambda: per_step(NEW, m, t1, t2, "c64n")[0],
                               lambda: per_step(BASE, m, t1, t2, "c64b")[0], repeat)
            report("ANCF cable 64 el., h = %g, per step" % h, n, b,
                   "previous / now >= %g" % goal, b / n >= goal)

    if want("modal"):
        m4 = seed_modal(4)
        n, b = median_pair(lambda: per_step(NEW, m4, 0.3, 1.0, "m4n")[0],
                           lambda: per_step(BASE, m4, 0.3, 1.0, "m4b")[0], repeat)
        report("modal pinned-pinned beam, 4 modes, per step", n, b, "previous / now >= 3", b / n >= 3)
        m10 = seed_modal(10)
        n, b = median_pair(lambda: per_step(NEW, m10, 0.3, 1.0, "m10n")[0],
                           lambda: per_step(BASE, m10, 0.3, 1.0, "m10b")[0], repeat)
        report("modal pinned-pinned beam, 10 modes, per step", n, b, "<= 15 us", n <= 15e-6)

    if want("squeezer"):
        for os_, label in ((1e-3, "output every 1 ms"), (1e-6, "a row every step")):
            m = squeezer(os_)
            res = {}

            def one(binary, tag):
                d, s, csv = per_step(binary, m, 0.002, 0.006, tag)
                res[tag] = last_row(csv)
                return d
            n, b = median_pair(lambda: one(NEW, "sqn"), lambda: one(BASE, "sqb"), repeat)
            diff = max(abs(x - y) for x, y in zip(res["sqn"][1:], res["sqb"][1:]))
            report("Andrews' squeezer (hht, h = 1e-6), %s" % label, n, b, "<= 25 us",
                   n <= 25e-6, "last row differs by %.1e" % diff)

    if want("chain"):
        per_body = []
        for nb in (10, 100, 1000):
            m = chain(nb)
            n, b = median_pair(lambda: per_step(NEW, m, 0.05, 0.15, "chn")[0],
                               lambda: per_step(BASE, m, 0.05, 0.15, "chb")[0], repeat)
            per_body.append(n / nb)
            report("revolute chain, N = %d, per body per step" % nb, n / nb, b / nb,
                   "<= 3 us per body", n / nb <= 3e-6)
        print("  chain: per body per step at N = 1000 over N = 10: %.2f (1 = linear)" %
              (per_body[-1] / per_body[0]))

    if want("threads"):
        for label, make, t1, t2 in (("ANCF cable 10000 el.", lambda th: cable(10000, 1e-3, th), 0.15, 0.25),
                                    ("ANCF plate 32 x 32", lambda th: plate(32, th), 0.02, 0.06)):
            one = []
            two = []
            for _ in range(repeat):
                one.append(per_step(NEW, make(1), t1, t2, "th1", clock="wall_s")[0])
                two.append(per_step(NEW, make(2), t1, t2, "th2", clock="wall_s")[0])
            o, t = statistics.median(one), statistics.median(two)
            report("%s, wall per step, 2 threads vs 1" % label, t, o, "1 thread / 2 threads >= 1.6",
                   o / t >= 1.6)

    if want("linsolve"):
        # The 32 x 32 plate on one thread: the "auto" linear solver (UMFPACK with METIS here)
        # against the previous build's KLU.
        n, b = median_pair(lambda: per_step(NEW, plate(32, 1), 0.02, 0.06, "lsn", clock="wall_s")[0],
                           lambda: per_step(BASE, plate(32), 0.02, 0.06, "lsb", clock="wall_s")[0],
                           repeat)
        report("ANCF plate 32 x 32, wall per step, 1 thread", n, b, "(linear solver)", True)

    if want("plate"):
        n, b = median_pair(lambda: gbench(new_dir, "plate-element/force\\+tangent/1"),
                           lambda: gbench(base_dir, "plate-element/force\\+tangent/1"), repeat)
        report("ANCF plate element force + tangent", n, b, "<= 10 us", n <= 10e-6)

    if scaling:
        scale(NEW, scaling)


def replot(prefix):
    """The SVG again from a scaling CSV (targets.py --replot PREFIX)."""
    rows = []
    with open(prefix + ".csv") as f:
        next(f)
        for line in f:
            k, size, coords, rest, steady, threads = line.strip().split(",")
            rows.append((k, int(size), int(coords), float(rest), float(steady), int(threads)))
    svg(rows, prefix + ".svg")


def scale(NEW, prefix):
    """Time per step against coordinates, from rest (the first 50 steps) and settled (the 50
    after 100), for cable and plate meshes up to about 1e5 coordinates; CSV and SVG."""
    rows = []
    for kind, sizes, make in (("cable", (1000, 2000, 4000, 8000, 16000), lambda k: cable(k, 1e-3)),
                              ("plate", (8, 16, 24, 32), lambda k: plate(k))):
        for k in sizes:
            m = make(k)
            s0, _ = run(NEW, m, 0.001, "s0")   # the start-up alone (the soft-start step)
            s1, _ = run(NEW, m, 0.051, "s1")
            s2, _ = run(NEW, m, 0.101, "s2")
            s3, _ = run(NEW, m, 0.151, "s3")
            coords = 6 * (k + 1) if kind == "cable" else 12 * (k + 1) ** 2
            rest = (s1["wall_s"] - s0["wall_s"]) / (s1["steps"] - s0["steps"])
            steady = (s3["wall_s"] - s2["wall_s"]) / (s3["steps"] - s2["steps"])
            rows.append((kind, k, coords, rest, steady, s3["threads"]))
            print("scaling %s %5d: %6d coordinates, from rest %8.2f ms/step, settled %8.2f ms/step" %
                  (kind, k, coords, rest * 1e3, steady * 1e3), flush=True)
    with open(prefix + ".csv", "w") as f:
        f.write("mesh,size,coordinates,from_rest_s_per_step,settled_s_per_step,threads\n")
        for r in rows:
            f.write("%s,%d,%d,%.6g,%.6g,%d\n" % r)
    svg(rows, prefix + ".svg")


def svg(rows, path):
    import math
    W, H, L, B = 640, 420, 70, 50
    xs = [r[2] for r in rows]
    ys = [v for r in rows for v in (r[3], r[4])]
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    X = lambda x: L + (math.log10(x) - x0) / (x1 - x0) * (W - L - 20)
    Y = lambda y: H - B - (math.log10(y) - y0) / (y1 - y0) * (H - B - 20)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
           '<rect width="100%" height="100%" fill="white"/>']
    for e in range(x0, x1 + 1):
        out.append('<line x1="%.1f" y1="20" x2="%.1f" y2="%d" stroke="#ddd"/>' % (X(10 ** e), X(10 ** e), H - B))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">1e%d</text>' % (X(10 ** e), H - B + 16, e))
    for e in range(y0, y1 + 1):
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, Y(10 ** e), W - 20, Y(10 ** e)))
        out.append('<text x="%d" y="%.1f" text-anchor="end">1e%d s</text>' % (L - 6, Y(10 ** e) + 4, e))
    # A line of slope 1 (time proportional to coordinates) through the first settled cable point.
    c = [r for r in rows if r[0] == "cable"][0]
    k = c[4] / c[2]
    xa, xb = max(10 ** x0, 10 ** y0 / k), min(10 ** x1, 10 ** y1 / k)
    out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#999" stroke-dasharray="4 4"/>' %
               (X(xa), Y(k * xa), X(xb), Y(k * xb)))
    colors = {("cable", 3): "#c33", ("cable", 4): "#e99", ("plate", 3): "#33c", ("plate", 4): "#99e"}
    for kind in ("cable", "plate"):
        for col, label in ((3, "from rest"), (4, "settled")):
            pts = [(X(r[2]), Y(r[col])) for r in rows if r[0] == kind]
            out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' %
                       (colors[(kind, col)], " ".join("%.1f,%.1f" % p for p in pts)))
            for p in pts:
                out.append('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"/>' % (p[0], p[1], colors[(kind, col)]))
    legend = [("cable, from rest", "#c33"), ("cable, settled", "#e99"), ("plate, from rest", "#33c"),
              ("plate, settled", "#99e"), ("time proportional to coordinates", "#999")]
    for i, (t, col) in enumerate(legend):
        out.append('<rect x="%d" y="%d" width="12" height="4" fill="%s"/><text x="%d" y="%d">%s</text>' %
                   (L + 10, 28 + 16 * i, col, L + 28, 33 + 16 * i, t))
    out.append('<text x="%d" y="%d" text-anchor="middle">coordinates</text>' % ((W + L) / 2, H - 12))
    out.append('<text x="16" y="%d" transform="rotate(-90 16 %d)" text-anchor="middle">wall time per step (hht, h = 1e-3)</text>' % (H / 2, H / 2))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--replot":
        replot(sys.argv[2])
    else:
        main()
