#!/usr/bin/env python3
"""The skewframe benchmark (issue 5): meshes the bench models at several sizes and runs
`skewframe field` on each mesh with three solvers, to compare them on the same meshes:

- `--solver manifold`, the 2D default (MBO explore and settle steps, then a Riemannian
  L-BFGS), on every mesh;
- `--solver gauss-newton`, the 3D default and the former 2D one, on every mesh (or up to
  --former-max-facets): manifold must end at or below its energy on every mesh;
- `--solver paper`, the paper's scheme as printed, up to --paper-max-2d / --paper-max-3d
  facets: the default must be >= 10x faster at equal or lower energy.

It writes results.csv (one row per run), results.md (the runs; per mesh the default
against gauss-newton and against paper: wall-time speedup, energy ratio, the targets met
or missed; the fitted exponents; every target) and scaling.png (time and memory against
facets, one series per model and solver). The time, exponent and memory targets are
judged on the solver `skewframe field` uses by default in each dimension (manifold in 2D,
gauss-newton in 3D). The models: the plate (planar), the bent plate (the plate's mesh of
each size wrapped onto a cylinder: the same triangles solved as a curved surface, for the
target that a surface takes no longer than a planar domain of its size), the notched
block and the twisted bar (tets).

Normally started by scripts/bench, which installs python3 and gnuplot, builds with
-DSKEWFRAME_BUILD_BENCH=ON and then calls this file with its own arguments. Plain
python3 standard library; the plot is drawn by gnuplot.

Per run it records the phase times of report.json (timings_s), the wall and CPU time of
the whole process, the iterations run (mbo.iterations_run: every MBO iteration, the 3D
continuation stage and rejected steps included; len(iterations) for reports without
it), the stop reason, the final projected gradient norm and its ratio to the initial
one (optimality), the thread count read back (parameters.threads), the final energy,
degenerate frames and the peak RSS of the child (getrusage of the child through
os.wait4: ru_maxrss, in KiB on Linux).

--resume also takes a results.csv of the earlier two-solver benchmark: its `default`
rows count as the solver their report named (solver_reported: manifold or
gauss-newton; rows without it run again), their iteration count is the accepted MBO
iterations of that version and the new columns stay empty.
"""
import argparse
import csv
import datetime
import hashlib
import json
import math
import os
import platform
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "bench", "models")
PHASES = ["read", "constraints", "init", "optimize", "analysis", "write"]

# (model file, dimension, size labels -> target facet counts). The 3D sizes are run on
# both 3D models.
SIZES_2D = [("10k", 10_000), ("36k", 36_000), ("100k", 100_000), ("256k", 256_000), ("1M", 1_000_000)]
SIZES_3D = [("5k", 5_000), ("13k", 13_000), ("50k", 50_000), ("200k", 200_000), ("520k", 520_000),
            ("1M", 1_000_000)]
MODEL_LIST = [("plate", 2, SIZES_2D), ("bent_plate", 2, SIZES_2D), ("notched_block", 3, SIZES_3D),
              ("twisted_bar", 3, SIZES_3D)]
# bent_plate: the plate's mesh of the same size wrapped onto a cylinder (bend_msh), the
# same triangles on a curved surface: skewframe solves it as a surface (per-triangle
# tangent bases, transported coefficients), the plate as a planar domain. The bend is an
# isometry, so the two solve the same problem and their times compare the code paths.
BENT_FROM = {"bent_plate": "plate"}
BEND_RADIUS = 5.0  # the plate is 10 long in x: the bent plate spans 2 rad (115 deg) of the cylinder
SMOKE_SIZE = ("smoke", 1_500)

# Fixed gmsh options: one thread, Frontal-Delaunay in 2D, Delaunay in 3D, fixed seed.
GMSH_OPTIONS = "General.NumThreads=1; Mesh.Algorithm=6; Mesh.Algorithm3D=1; Mesh.RandomSeed=1;"

# The targets of issue 5: (dim, size label, seconds).
TIME_TARGETS = [(2, "36k", 0.5), (2, "256k", 5.0), (2, "1M", 15.0),
                (3, "13k", 1.5), (3, "520k", 27.0), (3, "1M", 60.0)]
# Issue 14: a curved surface of a given size takes no longer than a planar domain of
# that size (the bent plate against the plate, same triangles).
SURFACE_TARGET = ("bent_plate", "plate", "36k")
KB_TARGET = {2: 0.5, 3: 1.0}
SPEEDUP_TARGET = 10.0
# The default must end at or below the former default's energy on every mesh; this much
# relative slack only absorbs round-off of the printed energies.
FORMER_ENERGY_SLACK = 1e-9
EXPONENT_TARGET = 1.15
ENERGY_TOLERANCE = 0.005

# The solvers compared, in run order: the default, the former default, the paper's scheme.
DEFAULT_SOLVER = "manifold"
FORMER_SOLVER = "gauss-newton"
# The solver `skewframe field` runs without --solver: manifold in 2D, gauss-newton in 3D.
# The time, exponent and memory targets are judged on it.
CLI_DEFAULT = {2: DEFAULT_SOLVER, 3: FORMER_SOLVER}
PAPER_SOLVER = "paper"
SOLVERS = [DEFAULT_SOLVER, FORMER_SOLVER, PAPER_SOLVER]
SOLVER_LABELS = {DEFAULT_SOLVER: "manifold (2D default)", FORMER_SOLVER: "gauss-newton (3D default)", PAPER_SOLVER: "paper"}


def plural(n, word):
    return "%d %s%s" % (n, word, "" if n == 1 else "es" if word.endswith("sh") else "s")


def label_of(solver):
    return SOLVER_LABELS.get(solver, solver)


def log(msg):
    print("bench: " + msg, file=sys.stderr, flush=True)


def sha1_of(path):
    with open(path, "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()


# ---------------------------------------------------------------- meshing ------------

def msh_element_count(path, dim):
    """Number of triangles (dim 2) or tets (dim 3) in a gmsh 4 ASCII .msh file."""
    want = 2 if dim == 2 else 4  # gmsh element types: 2 = 3-node triangle, 4 = 4-node tet
    total = 0
    with open(path, "r") as f:
        for line in f:
            if line.startswith("$Elements"):
                next(f)  # numEntityBlocks numElements minTag maxTag
                for header in f:
                    if header.startswith("$EndElements"):
                        return total
                    parts = header.split()
                    edim, etype, n = int(parts[0]), int(parts[2]), int(parts[3])
                    if etype == want and edim == dim:
                        total += n
                    for _ in range(n):
                        next(f)
    return total


def gmsh_mesh(geo, dim, scale, out):
    cmd = ["gmsh", "-%d" % dim, "-nt", "1", "-string", GMSH_OPTIONS, "-clscale", repr(scale),
           "-format", "msh4", "-o", out, geo]
    t0 = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0 or not os.path.exists(out):
        tail = "\n".join(r.stdout.splitlines()[-5:])
        raise RuntimeError("gmsh failed on %s (scale %g):\n%s" % (geo, scale, tail))
    return time.monotonic() - t0


def cached_mesh(cache, model, label, key):
    """(path, meta) of the cached mesh of `model` at size `label`; meta is None unless the
    mesh and its meta file exist and the meta has every item of `key` (what it was made
    from)."""
    meta_path = os.path.join(cache, "%s_%s.json" % (model, label))
    msh = os.path.join(cache, "%s_%s.msh" % (model, label))
    if os.path.exists(meta_path) and os.path.exists(msh):
        with open(meta_path) as f:
            meta = json.load(f)
        if all(meta.get(k) == v for k, v in key.items()):
            return msh, meta
    return msh, None


def bend_msh(src, dst, radius):
    """Writes the gmsh 4 ASCII mesh `src` to `dst` with every node of the plane z = 0
    wrapped onto the cylinder of the given radius about the axis parallel to y through
    the mesh's x centre, (x, y) -> (R sin(a), y, R (1 - cos a)), a = (x - xc) / R: an
    isometry, so triangles keep their shapes and sizes. Only the node coordinates change
    (nodes written without parametric coordinates, as gmsh_mesh writes them)."""
    with open(src) as f:
        lines = f.read().split("\n")
    start = lines.index("$Nodes")
    end = lines.index("$EndNodes")
    blocks = int(lines[start + 1].split()[0])
    coords = []  # (line index, x, y, z)
    i = start + 2
    for _ in range(blocks):
        edim, etag, parametric, n = (int(v) for v in lines[i].split())
        if parametric:
            raise RuntimeError("%s: parametric node coordinates are not handled" % src)
        i += 1 + n  # the block header, then n node tags
        for k in range(n):
            x, y, z = (float(v) for v in lines[i + k].split()[:3])
            coords.append((i + k, x, y, z))
        i += n
    if not coords:
        raise RuntimeError("%s: no nodes" % src)
    xs = [c[1] for c in coords]
    xc = 0.5 * (min(xs) + max(xs))
    for j, x, y, z in coords:
        if abs(z) > 1e-12:
            raise RuntimeError("%s: not a planar mesh in z = 0" % src)
        a = (x - xc) / radius
        lines[j] = "%.17g %.17g %.17g" % (radius * math.sin(a), y, radius * (1 - math.cos(a)))
    with open(dst, "w") as f:
        f.write("\n".join(lines))


def bent_model(cache, model, label, target):
    """The mesh of BENT_FROM[model] at this size, bent by bend_msh; cached beside it,
    keyed by the source mesh's hash and the radius."""
    src, src_meta = mesh_model(cache, BENT_FROM[model], 2, label, target)
    key = {"source_sha1": sha1_of(src)[:12], "radius": BEND_RADIUS}
    msh, meta = cached_mesh(cache, model, label, key)
    if meta:
        return msh, meta
    bend_msh(src, msh, BEND_RADIUS)
    meta = dict(key, facets=src_meta["facets"], model=model, dim=2, label=label, bent_from=BENT_FROM[model])
    with open(os.path.join(cache, "%s_%s.json" % (model, label)), "w") as f:
        json.dump(meta, f)
    log("  %s %s: %s %s bent onto a cylinder of radius %g (%d triangles)" %
        (model, label, BENT_FROM[model], label, BEND_RADIUS, meta["facets"]))
    return msh, meta


def mesh_model(cache, model, dim, label, target):
    """Meshes bench/models/<model>.geo to about `target` facets, cached in `cache`.

    The scale of gmsh's -clscale is predicted from the count at scale 1 (facets grow as
    scale^-dim), and corrected once from the first result when it is more than 8% off and
    the target is at most 100k facets. The cache is keyed by the .geo file's hash."""
    geo = os.path.join(MODELS, model + ".geo")
    digest = sha1_of(geo)[:12]
    os.makedirs(cache, exist_ok=True)
    meta_path = os.path.join(cache, "%s_%s.json" % (model, label))
    msh, meta = cached_mesh(cache, model, label, {"geo_sha1": digest, "options": GMSH_OPTIONS})
    if meta:
        return msh, meta
    base_meta_path = os.path.join(cache, "%s_scale1.json" % model)
    base = None
    if os.path.exists(base_meta_path):
        with open(base_meta_path) as f:
            base = json.load(f)
        if base.get("geo_sha1") != digest or base.get("options") != GMSH_OPTIONS:
            base = None
    if base is None:
        tmp = os.path.join(cache, "%s_scale1.msh" % model)
        gmsh_mesh(geo, dim, 1.0, tmp)
        base = {"geo_sha1": digest, "options": GMSH_OPTIONS, "facets": msh_element_count(tmp, dim)}
        os.remove(tmp)
        with open(base_meta_path, "w") as f:
            json.dump(base, f)
    scale = (base["facets"] / target) ** (1.0 / dim)
    log("meshing %s at %s (-clscale %.4f)" % (model, label, scale))
    seconds = gmsh_mesh(geo, dim, scale, msh)
    facets = msh_element_count(msh, dim)
    if abs(facets / target - 1) > 0.08 and target <= 100_000:
        scale *= (facets / target) ** (1.0 / dim)
        log("  %d facets, meshing again with -clscale %.4f" % (facets, scale))
        seconds = gmsh_mesh(geo, dim, scale, msh)
        facets = msh_element_count(msh, dim)
    meta = {"geo_sha1": digest, "options": GMSH_OPTIONS, "scale": scale, "facets": facets,
            "gmsh_s": round(seconds, 2), "model": model, "dim": dim, "label": label}
    with open(meta_path, "w") as f:
        json.dump(meta, f)
    log("  %s %s: %d facets (gmsh %.1f s)" % (model, label, facets, seconds))
    return msh, meta


# ---------------------------------------------------------------- runs ---------------

def run_child(cmd, timeout, pid_out=None):
    """Runs cmd; returns (exit code or None on timeout, wall seconds, peak RSS KiB, CPU
    seconds (user + system), stderr tail).

    The child is reaped with os.wait4, whose rusage is that child's own (ru_maxrss: peak
    resident set in KiB on Linux); a timer kills its process group after `timeout` s."""
    with tempfile.TemporaryFile() as err:
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
        timed_out = []
        if pid_out is not None:
            pid_out.append(p.pid)

        def kill():
            timed_out.append(True)
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        timer = threading.Timer(timeout, kill) if timeout else None
        if timer:
            timer.start()
        _, status, rusage = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        if timer:
            timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
        err.seek(0)
        tail = err.read().decode(errors="replace").strip().splitlines()[-3:]
    code = None if timed_out else p.returncode
    return code, wall, rusage.ru_maxrss, rusage.ru_utime + rusage.ru_stime, " | ".join(tail)


def available_solvers(exe):
    """The solvers of SOLVERS that `skewframe field --help` lists under --solver (none
    when the binary has no --solver option)."""
    r = subprocess.run([exe, "field", "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = r.stdout.splitlines()
    # The option's own line: "--solver TEXT  description" (not a wrapped line of another
    # option's description that happens to start with "--solver").
    start = next((i for i, l in enumerate(lines) if re.match(r"\s*--solver\s+[A-Z]", l)), None)
    if start is None:
        return []
    # The option's description, wrapped over the lines up to the next option.
    text = lines[start]
    for l in lines[start + 1:]:
        if l.strip().startswith("-"):
            break
        text += " " + l.strip()
    return [s for s in SOLVERS if re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(s), text)]


def trace_path(outdir, model, label, solver):
    return os.path.join(outdir, "traces", "%s_%s_%s.json" % (model, label, solver))


def seconds_to_reach(outdir, model, label, solver, energy):
    """Optimize-clock seconds at which a run's MBO energy first fell to `energy`, or None."""
    try:
        with open(trace_path(outdir, model, label, solver)) as f:
            trace = json.load(f)
    except (OSError, ValueError):
        return None
    for sec, e in trace:
        if e is not None and sec is not None and e <= energy:
            return max(sec, 1e-6)
    return None


def run_field(exe, msh, meta, solver, outdir, timeout, keep):
    out = os.path.join(outdir, "runs", "%s_%s_%s" % (meta["model"], meta["label"], solver))
    cmd = [exe, "field", msh, "-o", out, "-q", "--history", "--solver", solver]
    log("run %-14s %-5s %-12s (%d facets) ..." % (meta["model"], meta["label"], solver, meta["facets"]))
    load = os.getloadavg()[0]
    pid = []
    code, wall, rss_kb, cpu, err = run_child(cmd, timeout, pid)
    row = {"model": meta["model"], "dim": meta["dim"], "size": meta["label"], "facets": meta["facets"],
           "solver": solver, "status": "ok", "wall_s": round(wall, 3), "cpu_s": round(cpu, 3),
           "load_1min": round(load, 2), "peak_rss_mb": round(rss_kb / 1024, 1)}
    if code is None:
        row["status"] = "timeout after %d s" % timeout
    elif code != 0:
        row["status"] = "exit %d: %s" % (code, err)
    report_path = os.path.join(out, "report.json")
    if code == 0 and os.path.exists(report_path):
        with open(report_path) as f:
            rep = json.load(f)
        t = rep.get("timings_s", {})
        for ph in PHASES + ["total"]:
            row[ph + "_s"] = t.get(ph)
        row["facets"] = rep.get("facets", row["facets"])
        mbo = rep.get("mbo", {})
        # every iteration that ran (3D continuation stage and rejected steps included);
        # reports from before mbo.iterations_run: the recorded iterations
        row["iterations_run"] = mbo.get("iterations_run", len(rep.get("iterations", [])))
        row["stop_reason"] = rep.get("stop_reason", mbo.get("stop_reason"))
        opt = rep.get("optimality", {})
        g, g0 = opt.get("projected_gradient_norm"), opt.get("initial_projected_gradient_norm")
        row["projected_gradient_norm"] = g
        row["projected_gradient_ratio"] = g / g0 if g is not None and g0 else None
        row["threads"] = rep.get("parameters", {}).get("threads")
        row["energy_final"] = rep.get("energy", {}).get("final")
        row["degenerate"] = rep.get("frames", {}).get("degenerate")
        if "solver" in rep:
            row["solver_reported"] = rep["solver"] if isinstance(rep["solver"], str) else json.dumps(rep["solver"])
            if row["solver_reported"] != solver:
                log("    report.json names the solver %s, not %s" % (row["solver_reported"], solver))
        mem = rep.get("memory", {})
        if isinstance(mem, dict) and "peak_rss_mb" in mem:
            row["reported_rss_mb"] = mem["peak_rss_mb"]
        # The energy after each MBO iteration and when it was reached (optimize clock), to
        # compare solvers at equal energy.
        trace = [(it.get("seconds"), it.get("energy")) for it in rep.get("iterations", []) if "seconds" in it]
        if trace:
            os.makedirs(os.path.join(outdir, "traces"), exist_ok=True)
            with open(trace_path(outdir, meta["model"], meta["label"], solver), "w") as f:
                json.dump(trace, f)
    row["kb_per_facet"] = round(rss_kb / row["facets"], 3) if row["facets"] else None
    log("    %s, %.2f s wall, %.2f s CPU, %.0f MB" % (row["status"], wall, cpu, row["peak_rss_mb"]))
    if not keep and code == 0:
        shutil.rmtree(out, ignore_errors=True)
    # a killed run (timeout) leaves skewframe's staging folder beside its output folder
    shutil.rmtree(os.path.join(os.path.dirname(out), ".skewframe-partial-%d" % pid[0]), ignore_errors=True)
    return row


# ---------------------------------------------------------------- analysis -----------

def fit_loglog(points):
    """Least-squares fit of log y = log a_m + b log x with one intercept per group m and
    a common exponent b (points are (group, x, y); with one group, the plain fit).
    Returns (a, b) with a the intercept through the overall mean, or None when no group
    has two different sizes."""
    pts = [(g, math.log(x), math.log(y)) for g, x, y in points if x > 0 and y and y > 0]
    sxx = sxy = 0.0
    for g in set(p[0] for p in pts):
        gp = [p for p in pts if p[0] == g]
        mx = sum(p[1] for p in gp) / len(gp)
        my = sum(p[2] for p in gp) / len(gp)
        sxx += sum((p[1] - mx) ** 2 for p in gp)
        sxy += sum((p[1] - mx) * (p[2] - my) for p in gp)
    if sxx < 1e-12:
        return None
    bexp = sxy / sxx
    mx = sum(p[1] for p in pts) / len(pts)
    my = sum(p[2] for p in pts) / len(pts)
    return math.exp(my - bexp * mx), bexp


def fit_runs(rs):
    """Fits of wall time and peak RSS against facets (fit_loglog, one intercept per
    model) over the runs with >= 8k facets (the targets' range starts at 10k), or over
    all runs when those do not span a factor 2 within one model. None when no model's
    runs span a factor 2."""
    def spans(runs):
        for m in set(r["model"] for r in runs):
            f = [r["facets"] for r in runs if r["model"] == m]
            if max(f) >= 2 * min(f):
                return True
        return False
    big = [r for r in rs if r["facets"] >= 8_000]
    if spans(big):
        rs = big
    if not spans(rs):
        return None
    # only models with at least two sizes count
    rs = [r for r in rs if len(set(q["facets"] for q in rs if q["model"] == r["model"])) >= 2]
    per_it = [(r["model"], r["facets"], r["optimize_s"] / r["iterations_run"]) for r in rs
              if r.get("optimize_s") and r.get("iterations_run")]
    return {"time": fit_loglog([(r["model"], r["facets"], r["wall_s"]) for r in rs]),
            "per_iteration": fit_loglog(per_it) if len(per_it) == len(rs) else None,
            "rss": fit_loglog([(r["model"], r["facets"], r["peak_rss_mb"]) for r in rs]),
            "n": len(rs), "range": (min(r["facets"] for r in rs), max(r["facets"] for r in rs))}


def ok_rows(rows, **kw):
    return [r for r in rows if r["status"] == "ok" and all(r.get(k) == v for k, v in kw.items())]


def fmt(v, spec):
    if v is None or v == "":
        return ""
    try:
        return format(v, spec)
    except (TypeError, ValueError):
        return str(v)


def energy_ratio(e, e_ref):
    """e / e_ref; with e_ref = 0: 1 when e is 0 too, else infinity; None when one is missing."""
    if e is None or e_ref is None:
        return None
    if e_ref == 0:
        return 1.0 if e == 0 else float("inf")
    return e / e_ref


def compare(rows, outdir, other):
    """Per mesh with a successful default run and a successful `other` run: the default
    against `other` (wall and CPU speedup other / default, energy ratio default / other,
    how much sooner the default's optimize phase reaches other's final energy (within
    ENERGY_TOLERANCE), degenerate frames and iterations run of both)."""
    comps = []
    for d in ok_rows(rows, solver=DEFAULT_SOLVER):
        for o in ok_rows(rows, solver=other, model=d["model"], size=d["size"]):
            ratio = energy_ratio(d.get("energy_final"), o.get("energy_final"))
            reach = None
            if outdir and o.get("energy_final") and o.get("optimize_s"):
                t = seconds_to_reach(outdir, d["model"], d["size"], DEFAULT_SOLVER, o["energy_final"] * (1 + ENERGY_TOLERANCE))
                reach = float(o["optimize_s"]) / t if t else None
            comps.append({"model": d["model"], "dim": d["dim"], "size": d["size"], "facets": d["facets"],
                          "wall_default": d["wall_s"], "wall_other": o["wall_s"],
                          "speedup": o["wall_s"] / d["wall_s"], "energy_ratio": ratio, "reach_speedup": reach,
                          "cpu_speedup": o["cpu_s"] / d["cpu_s"] if o.get("cpu_s") and d.get("cpu_s") else None,
                          "energy_default": d.get("energy_final"), "energy_other": o.get("energy_final"),
                          "deg_default": d.get("degenerate"), "deg_other": o.get("degenerate"),
                          "it_default": d.get("iterations_run"), "it_other": o.get("iterations_run")})
    return comps


def former_energy_ok(c):
    return c["energy_ratio"] is not None and c["energy_ratio"] <= 1 + FORMER_ENERGY_SLACK


def paper_speed_ok(c):
    return c["speedup"] >= SPEEDUP_TARGET


def paper_quality_ok(c):
    return (c["energy_ratio"] is not None and c["energy_ratio"] <= 1 + ENERGY_TOLERANCE
            and (c["deg_default"] or 0) <= (c["deg_other"] or 0))


def former_target(rows, comps):
    """Target (a): the default's final energy at or below the former default's
    (gauss-newton) on every mesh the default ran on. Meshes without a successful
    gauss-newton run (above --former-max-facets, failed, timed out) are listed; with some
    left out the status says "partial"."""
    name = ("final energy at or below the former default (%s) on every benchmark mesh (ratio <= 1, %g relative "
            "round-off)" % (FORMER_SOLVER, FORMER_ENERGY_SLACK))
    compared = set((c["model"], c["size"]) for c in comps)
    left = []
    for d in ok_rows(rows, solver=DEFAULT_SOLVER):
        if (d["model"], d["size"]) in compared:
            continue
        o = [r for r in rows if r["solver"] == FORMER_SOLVER and r["model"] == d["model"] and r["size"] == d["size"]]
        left.append("%s %s (%s)" % (d["model"], d["size"], o[0]["status"] if o else "not run"))
    # a mesh where gauss-newton ended and the default failed or timed out misses the target
    failed = ["%s %s (default: %s)" % (r["model"], r["size"], r["status"]) for r in rows
              if r["solver"] == DEFAULT_SOLVER and r["status"] != "ok"
              and ok_rows(rows, solver=FORMER_SOLVER, model=r["model"], size=r["size"])]
    if not comps and not failed:
        return (name, "not measured", "no mesh run with both the default and %s%s" %
                (FORMER_SOLVER, ("; default runs without it: " + ", ".join(left)) if left else ""))
    if not comps:
        return (name, "missed", "; ".join(failed))
    bad = [c for c in comps if not former_energy_ok(c)]
    worst = max(comps, key=lambda c: c["energy_ratio"] if c["energy_ratio"] is not None else float("inf"))
    status = "missed" if bad or failed else "met"
    if left and status == "met":
        status += " (partial: %d of %d meshes)" % (len(comps), len(comps) + len(left))
    note = "highest ratio %s (%s %s), %s, %d above" % (fmt(worst["energy_ratio"], ".6f"), worst["model"],
                                                       worst["size"], plural(len(comps), "mesh"), len(bad))
    if bad:
        note += ": " + ", ".join("%s %s %s" % (c["model"], c["size"], fmt(c["energy_ratio"], ".6f")) for c in bad)
    if failed:
        note += "; " + ", ".join(failed)
    if left:
        note += "; not compared: " + ", ".join(left)
    return (name, status, note)


def summarize(rows, outdir=None):
    """Returns (fits, comparisons {solver: comparison rows}, target rows)."""
    fits = {}
    for dim in (2, 3):
        for solver in SOLVERS:
            models = sorted(set(r["model"] for r in ok_rows(rows, dim=dim, solver=solver)))
            for model in ["all"] + (models if len(models) > 1 else []):
                rs = ok_rows(rows, dim=dim, solver=solver)
                if model != "all":
                    rs = [r for r in rs if r["model"] == model]
                f = fit_runs(rs)
                if f:
                    fits[(dim, solver, model)] = f
    comps = {FORMER_SOLVER: compare(rows, outdir, FORMER_SOLVER), PAPER_SOLVER: compare(rows, outdir, PAPER_SOLVER)}
    targets = [former_target(rows, comps[FORMER_SOLVER])]
    for dim, label, limit in TIME_TARGETS:
        solver = CLI_DEFAULT[dim]
        rs = [r for r in ok_rows(rows, dim=dim, solver=solver) if r["size"] == label]
        name = "%dD %s %s: whole run < %g s (%s)" % (dim, label, "triangles" if dim == 2 else "tets", limit, solver)
        timeouts = [r for r in rows if r["dim"] == dim and r["solver"] == solver and r["size"] == label
                    and r["status"].startswith("timeout")]
        if timeouts:
            targets.append((name, "missed", "; ".join("%s %d: > %.0f s (killed by the timeout)" %
                                                      (r["model"], r["facets"], r["wall_s"]) for r in timeouts + rs)))
            continue
        if not rs:
            targets.append((name, "not measured", ""))
            continue
        status = "met" if all(r["wall_s"] < limit for r in rs) else "missed"
        targets.append((name, status, "; ".join("%s %d: %.2f s" % (r["model"], r["facets"], r["wall_s"]) for r in rs)))
    paper = comps[PAPER_SOLVER]
    if paper:
        worst = min(paper, key=lambda c: c["speedup"])
        targets.append(("default >= %gx faster than --solver paper (every mesh run with both)" % SPEEDUP_TARGET,
                        "met" if all(paper_speed_ok(c) for c in paper) else "missed",
                        "lowest %.2fx (%s %s), %s" % (worst["speedup"], worst["model"], worst["size"],
                                                      plural(len(paper), "mesh"))))
    else:
        targets.append(("default >= %gx faster than --solver paper" % SPEEDUP_TARGET, "not measured",
                        "no paper runs (binary without --solver paper, or above the cap)"))
    surface, planar, label = SURFACE_TARGET
    name = "%s triangles: a curved surface no slower than a planar domain (%s against %s, same triangles, %s)" % (
        label, surface, planar, CLI_DEFAULT[2])
    s_rows = [r for r in ok_rows(rows, model=surface, solver=CLI_DEFAULT[2]) if r["size"] == label]
    p_rows = [r for r in ok_rows(rows, model=planar, solver=CLI_DEFAULT[2]) if r["size"] == label]
    if s_rows and p_rows:
        a, b = s_rows[0], p_rows[0]

        def per_it(r):
            return r["optimize_s"] / r["iterations_run"] if r.get("optimize_s") and r.get("iterations_run") else None
        targets.append((name, "met" if a["wall_s"] <= b["wall_s"] else "missed",
                        "surface %.2f s (%s iterations, %s s each), planar %.2f s (%s iterations, %s s each)" %
                        (a["wall_s"], fmt(a.get("iterations_run"), "d"), fmt(per_it(a), ".4f"), b["wall_s"],
                         fmt(b.get("iterations_run"), "d"), fmt(per_it(b), ".4f"))))
    else:
        targets.append((name, "not measured", ""))
    for dim in (2, 3):
        f = fits.get((dim, CLI_DEFAULT[dim], "all"))
        name = "%dD growth exponent of time vs facets <= %g (10k to 1M, %s)" % (dim, EXPONENT_TARGET, CLI_DEFAULT[dim])
        if not f or not f["time"]:
            targets.append((name, "not measured", ""))
            continue
        lo, hi = f["range"]
        full = lo <= 15_000 and hi >= 900_000
        b = f["time"][1]
        status = ("met" if b <= EXPONENT_TARGET else "missed") + ("" if full else " (partial range)")
        targets.append((name, status, "%.3f over %d runs, %d to %d facets" % (b, f["n"], lo, hi)))
    for dim in (2, 3):
        unit = "triangle" if dim == 2 else "tet"
        name = "%dD peak memory < %g KB per %s at 1M (%s)" % (dim, KB_TARGET[dim], unit, CLI_DEFAULT[dim])
        rs = [r for r in ok_rows(rows, dim=dim, solver=CLI_DEFAULT[dim]) if r["size"] == "1M"]
        if rs:
            worst = max(r["kb_per_facet"] for r in rs)
            targets.append((name, "met" if worst < KB_TARGET[dim] else "missed", "%.3f KB/%s" % (worst, unit)))
        else:
            rs = ok_rows(rows, dim=dim, solver=CLI_DEFAULT[dim])
            note = ""
            if rs:
                big = max(rs, key=lambda r: r["facets"])
                note = "largest measured: %.3f KB/%s at %d (%s)" % (big["kb_per_facet"], unit, big["facets"], big["model"])
            targets.append((name, "not measured", note))
    qual = [c for c in paper if c["energy_ratio"] is not None]
    if qual:
        bad_e = [c for c in qual if c["energy_ratio"] > 1 + ENERGY_TOLERANCE]
        bad_d = [c for c in qual if (c["deg_default"] or 0) > (c["deg_other"] or 0)]
        worst = max(qual, key=lambda c: c["energy_ratio"])
        targets.append(("final energy within %g%% of (or below) paper's, no more degenerate frames" % (100 * ENERGY_TOLERANCE),
                        "met" if not bad_e and not bad_d else "missed",
                        "highest ratio %.4f (%s %s), %s; %d with more degenerate frames" %
                        (worst["energy_ratio"], worst["model"], worst["size"], plural(len(qual), "mesh"), len(bad_d))))
    else:
        targets.append(("final energy within %g%% of paper's, no more degenerate frames" % (100 * ENERGY_TOLERANCE),
                        "not measured", "no paper runs"))
    return fits, comps, targets


# ---------------------------------------------------------------- outputs ------------

CSV_FIELDS = ["model", "dim", "size", "facets", "solver", "status", "wall_s", "cpu_s", "load_1min", "threads"] + \
             [p + "_s" for p in PHASES] + \
             ["total_s", "iterations_run", "stop_reason", "projected_gradient_norm", "projected_gradient_ratio",
              "energy_final", "degenerate", "peak_rss_mb", "kb_per_facet", "reported_rss_mb", "solver_reported"]
INT_FIELDS = ("dim", "facets", "iterations_run", "degenerate", "threads")
FLOAT_FIELDS = ("peak_rss_mb", "kb_per_facet", "energy_final", "load_1min", "reported_rss_mb",
                "projected_gradient_norm", "projected_gradient_ratio")
# columns of the earlier two-solver results.csv under their new names
OLD_CSV_NAMES = {"mbo_iterations": "iterations_run", "mbo_stop": "stop_reason"}


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in CSV_FIELDS})


def read_csv(path):
    """Rows of an earlier results.csv (for --resume, --report-only), numbers converted
    back. A results.csv of the two-solver benchmark (solvers `default` and `paper`) is
    read too: its columns mbo_iterations and mbo_stop become iterations_run and
    stop_reason, and a `default` row becomes the solver its report named
    (solver_reported) when that is one of SOLVERS; other `default` rows are dropped (so
    run again)."""
    rows = []
    dropped = 0
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                k = OLD_CSV_NAMES.get(k, k) if k not in CSV_FIELDS else k
                if v is None or v == "":
                    row.setdefault(k, None)
                elif k in INT_FIELDS:
                    row[k] = int(float(v))
                elif k.endswith("_s") or k in FLOAT_FIELDS:
                    row[k] = float(v)
                else:
                    row[k] = v
            if row.get("solver") == "default":
                if row.get("solver_reported") in SOLVERS:
                    row["solver"] = row["solver_reported"]
                    rename_old_trace(os.path.dirname(path), row)
                else:
                    dropped += 1
                    continue
            rows.append(row)
    if dropped:
        log("%s: %s of an unnamed default solver left out (--resume runs them again)" % (path, plural(dropped, "run")))
    return rows


def rename_old_trace(outdir, row):
    """The energy trace of an old `default` row under its solver's name."""
    old = trace_path(outdir, row["model"], row["size"], "default")
    new = trace_path(outdir, row["model"], row["size"], row["solver"])
    if os.path.exists(old) and not os.path.exists(new):
        os.replace(old, new)


def machine_info():
    model = ""
    try:
        out = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        m = re.search(r"Model name:\s*(.+)", out)
        model = m.group(1).strip() if m else ""
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
            mem = "%.1f GB RAM" % (kb / 1024 / 1024)
    except OSError:
        pass
    return "%s, %d cores (nproc), %s, %s" % (model or platform.processor(), os.cpu_count(), mem, platform.platform())


def build_info():
    def git(*a):
        r = subprocess.run(["git", "-C", ROOT] + list(a), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        return r.stdout.strip()
    commit = git("rev-parse", "--short", "HEAD")
    dirty = " (with uncommitted changes)" if git("status", "--porcelain", "--untracked-files=no") else ""
    return "%s %s%s" % (git("rev-parse", "--abbrev-ref", "HEAD"), commit, dirty)


def md_cell(v):
    return str(v).replace("|", "/") if v is not None else ""


def comparison_table(L, rows, comps, other, marks):
    """One row per mesh run with the default and `other`; `marks` are (column title,
    test of a comparison row) for the per-mesh target columns. Then the default runs
    without a successful `other` run."""
    o = label_of(other)
    if not comps:
        L.append("No mesh was run with both the default and %s." % o)
        L.append("")
    else:
        comparison_rows(L, comps, o, marks)
    compared = set((c["model"], c["size"]) for c in comps)
    left = []
    for d in ok_rows(rows, solver=DEFAULT_SOLVER):
        if (d["model"], d["size"]) not in compared:
            r = [q for q in rows if q["solver"] == other and q["model"] == d["model"] and q["size"] == d["size"]]
            left.append("%s %s (%s)" % (d["model"], d["size"], md_cell(r[0]["status"]) if r else "not run"))
    if left:
        L.append("Default runs without a successful %s run: %s." % (o, ", ".join(left)))
        L.append("")


def comparison_rows(L, comps, o, marks):
    L.append("| mesh | facets | wall default / %s (s) | speedup (%s wall / default wall) | CPU time ratio | "
             "optimize speedup to %s's energy | final E default / %s | energy ratio (default / %s) | "
             "iterations run default / %s | degenerate default / %s |%s" %
             (o, o, o, o, o, o, o, "".join(" %s |" % m[0] for m in marks)))
    L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|" + "---|" * len(marks))
    for c in comps:
        L.append("| %s %s | %d | %s / %s | %s | %s | %s | %s / %s | %s | %s / %s | %s / %s |%s" % (
            c["model"], c["size"], c["facets"], fmt(c["wall_default"], ".2f"), fmt(c["wall_other"], ".2f"),
            fmt(c["speedup"], ".2f") + "x", fmt(c["cpu_speedup"], ".2f"), fmt(c.get("reach_speedup"), ".1f"),
            fmt(c["energy_default"], ".6g"), fmt(c["energy_other"], ".6g"), fmt(c["energy_ratio"], ".6f"),
            fmt(c["it_default"], "d"), fmt(c["it_other"], "d"), fmt(c["deg_default"], "d"), fmt(c["deg_other"], "d"),
            "".join(" %s |" % ("met" if m[1](c) else "missed") for m in marks)))
    L.append("")


def write_markdown(path, rows, fits, comps, targets, micro, context):
    L = []
    L.append("# skewframe benchmark results")
    L.append("")
    L.append("- date: %s" % context["date"])
    L.append("- machine: %s" % context["machine"])
    L.append("- build: %s; solvers of `skewframe field --solver`: %s" % (context["build"], context["has_solver"]))
    L.append("- command: `%s`" % context["command"])
    L.append("- solvers compared: %s" % context["plan"])
    L.append("- total = wall seconds of the whole `skewframe field MESH -o DIR -q --solver S` process, CPU = its "
             "user + system seconds; the phase columns are report.json `timings_s` (wall); threads = "
             "`parameters.threads` (read back); it. run = `mbo.iterations_run` (every MBO iteration that ran, the 3D "
             "continuation stage and rejected steps included); proj. grad. = `optimality.projected_gradient_norm` at "
             "the end and its ratio to the initial one; RSS is the child's peak resident set (getrusage); 1-min "
             "load average at the start of the runs: %s" % context.get("loads", ""))
    L.append("")
    L.append("| model | facets | solver | read | constraints | init | optimize | analysis | write | total (s) | CPU (s) | threads | it. run | optimize s/it. | stop reason | final E | proj. grad. | / initial | degenerate | peak RSS MB | KB/facet |")
    L.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if r["status"] != "ok":
            L.append("| %s %s | %d | %s | %s |  |  |  |  |  | %s | %s |  |  |  |  |  |  |  |  | %s |  |" %
                     (r["model"], r["size"], r["facets"], label_of(r["solver"]), md_cell(r["status"]),
                      fmt(r["wall_s"], ".2f"), fmt(r.get("cpu_s"), ".2f"), fmt(r["peak_rss_mb"], ".1f")))
            continue
        per_it = r["optimize_s"] / r["iterations_run"] if r.get("optimize_s") and r.get("iterations_run") else None
        cells = ["%s %s" % (r["model"], r["size"]), "%d" % r["facets"], label_of(r["solver"])]
        cells += [fmt(r.get(p + "_s"), ".3f") for p in PHASES]
        cells += [fmt(r["wall_s"], ".2f"), fmt(r.get("cpu_s"), ".2f"), fmt(r.get("threads"), "d"),
                  fmt(r.get("iterations_run"), "d"), fmt(per_it, ".4f"), md_cell(r.get("stop_reason")),
                  fmt(r.get("energy_final"), ".6g"), fmt(r.get("projected_gradient_norm"), ".3g"),
                  fmt(r.get("projected_gradient_ratio"), ".2e"), fmt(r.get("degenerate"), "d"),
                  fmt(r["peak_rss_mb"], ".1f"), fmt(r["kb_per_facet"], ".2f")]
        L.append("| " + " | ".join(cells) + " |")
    L.append("")
    L.append("## Default (manifold) against gauss-newton and paper, per mesh")
    L.append("")
    L.append("Speedup = the other solver's wall time / the default's (whole process); energy ratio = the "
             "default's final energy / the other's; optimize speedup to the other's energy = the other's "
             "optimize seconds / the optimize seconds at which the default's energy first fell to the other's "
             "final energy + %g%% (report.json `iterations`). The last columns mark the per-mesh targets." %
             (100 * ENERGY_TOLERANCE))
    L.append("")
    L.append("### Against gauss-newton (the former default)")
    L.append("")
    comparison_table(L, rows, comps[FORMER_SOLVER], FORMER_SOLVER,
                     [("E <= gauss-newton", former_energy_ok)])
    L.append("### Against paper (the paper's scheme as printed)")
    L.append("")
    comparison_table(L, rows, comps[PAPER_SOLVER], PAPER_SOLVER,
                     [(">= %gx faster" % SPEEDUP_TARGET, paper_speed_ok),
                      ("E within %g%%, no more degenerate" % (100 * ENERGY_TOLERANCE), paper_quality_ok)])
    L.append("## Fitted exponents")
    L.append("")
    L.append("Least squares on log-log over the runs with >= 8k facets (all runs when those do not span a "
             "factor 2 within a model); the `all` rows fit one exponent with one intercept per model.")
    L.append("")
    if not fits:
        L.append("No model has runs of one solver spanning a factor 2 in size: nothing to fit.")
    else:
        L.append("| dim | solver | models | runs | facets | time ~ facets^b | optimize time per iteration run ~ facets^b | peak RSS ~ facets^b |")
        L.append("|---|---|---|---:|---|---:|---:|---:|")
    for (dim, solver, model), f in sorted(fits.items(), key=lambda kv: (kv[0][0], SOLVERS.index(kv[0][1]), kv[0][2] != "all", kv[0][2])):
        L.append("| %dD | %s | %s | %d | %d - %d | %s | %s | %s |" % (dim, label_of(solver), model, f["n"], f["range"][0], f["range"][1],
                                                         fmt(f["time"][1] if f["time"] else None, ".3f"),
                                                         fmt(f["per_iteration"][1] if f.get("per_iteration") else None, ".3f"),
                                                         fmt(f["rss"][1] if f["rss"] else None, ".3f")))
    L.append("")
    L.append("## Targets (issue 5)")
    L.append("")
    L.append("The time, exponent and memory targets are judged on the runs of the solver `skewframe field` runs "
             "by default in that dimension (`manifold` in 2D, `gauss-newton` in 3D, named in each row); the "
             "energy and speedup targets on `--solver manifold` against the others; \"partial\": the runs do not "
             "cover the target's whole range or every mesh.")
    L.append("")
    L.append("| target | status | figure |")
    L.append("|---|---|---|")
    for name, status, note in targets:
        L.append("| %s | %s | %s |" % (name, status, md_cell(note)))
    L.append("")
    if micro:
        L.append("## Micro-benchmarks (Google Benchmark, `build/bench/skewframe_energy_bench`)")
        L.append("")
        L.append("ns per facet = CPU time of one evaluate / facets (CPU time: the machine is shared).")
        L.append("")
        L.append("| benchmark | facets | pairs | wall time per call (us) | CPU time per call (us) | ns per facet |")
        L.append("|---|---:|---:|---:|---:|---:|")
        for m in micro:
            L.append("| %s | %d | %d | %.1f | %.1f | %.2f |" % (m["name"], m["facets"], m["pairs"], m["time_us"],
                                                            m["cpu_us"], m["ns_per_facet"]))
        L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L))


def write_plot(outdir, rows, fits):
    """scaling.png: log-log wall time (left) and peak RSS (right) against facets, one
    series per model and solver (manifold, the default: circles; gauss-newton: triangles;
    paper: squares), and per dimension and solver the least-squares fit (dashed) with its
    exponent in the legend. Drawn by gnuplot from plot_*.dat."""
    gp = shutil.which("gnuplot")
    if not gp:
        log("gnuplot not found: no scaling.png")
        return False
    colors = {("plate", DEFAULT_SOLVER): "#1f77b4", ("plate", FORMER_SOLVER): "#9467bd", ("plate", PAPER_SOLVER): "#17becf",
              ("bent_plate", DEFAULT_SOLVER): "#000080", ("bent_plate", FORMER_SOLVER): "#7f7f7f",
              ("bent_plate", PAPER_SOLVER): "#556b2f",
              ("notched_block", DEFAULT_SOLVER): "#d62728", ("notched_block", FORMER_SOLVER): "#e377c2",
              ("notched_block", PAPER_SOLVER): "#ff7f0e",
              ("twisted_bar", DEFAULT_SOLVER): "#2ca02c", ("twisted_bar", FORMER_SOLVER): "#8c564b",
              ("twisted_bar", PAPER_SOLVER): "#bcbd22"}
    fit_colors = {(2, DEFAULT_SOLVER): "#1f77b4", (2, FORMER_SOLVER): "#9467bd", (2, PAPER_SOLVER): "#17becf",
                  (3, DEFAULT_SOLVER): "#8b0000", (3, FORMER_SOLVER): "#e377c2", (3, PAPER_SOLVER): "#ff7f0e"}
    points = {DEFAULT_SOLVER: 7, FORMER_SOLVER: 9, PAPER_SOLVER: 5}  # circle, triangle, square
    dashes = {DEFAULT_SOLVER: 2, FORMER_SOLVER: 3, PAPER_SOLVER: 4}
    series = []
    for model, dim, _ in MODEL_LIST:
        for solver in SOLVERS:
            rs = sorted(ok_rows(rows, model=model, solver=solver), key=lambda r: r["facets"])
            if not rs:
                continue
            name = "%s_%s" % (model, solver)
            with open(os.path.join(outdir, "plot_%s.dat" % name), "w") as f:
                f.write("# facets wall_s peak_rss_mb\n")
                for r in rs:
                    f.write("%d %g %g\n" % (r["facets"], r["wall_s"], r["peak_rss_mb"]))
            series.append((name, model, dim, solver))
    if not series:
        return False

    def plot_cmd(column, key):
        parts = []
        for name, model, dim, solver in series:
            parts.append("'plot_%s.dat' using 1:%d with linespoints pt %d lc rgb '%s' title '%dD %s, %s'" %
                         (name, column, points.get(solver, 1), colors.get((model, solver), "black"),
                          dim, model.replace("_", " "), label_of(solver)))
        for (dim, solver, model), f in sorted(fits.items(), key=lambda kv: (kv[0][0], SOLVERS.index(kv[0][1]), kv[0][2])):
            if model != "all" or not f[key]:
                continue
            fit_file = "fit_%dd_%s_%s.dat" % (dim, solver, key)
            with open(os.path.join(outdir, fit_file), "w") as out:
                lo, hi = f["range"]
                for x in (lo, hi):
                    out.write("%d %g\n" % (x, f[key][0] * x ** f[key][1]))
            parts.append("'%s' using 1:2 with lines dt %d lw 2 lc rgb '%s' title '%dD %s fit: b = %.2f'" %
                         (fit_file, dashes.get(solver, 2), fit_colors.get((dim, solver), "black"), dim, label_of(solver),
                          f[key][1]))
        return "plot " + ", ".join(parts)

    script = "\n".join([
        "set terminal pngcairo size 1500,650 font 'Sans,10'",
        "set output 'scaling.png'",
        "set logscale xy",
        "set grid",
        "set key top left box opaque",
        "set format x '10^{%L}'",
        "set multiplot layout 1,2 title 'skewframe field, solvers manifold (default), gauss-newton, paper: time and memory against mesh size (log-log; dashed: least-squares fit a facets^b)'",
        "set xlabel 'facets (triangles in 2D, tets in 3D)'",
        "set ylabel 'wall time of the whole run (s)'",
        plot_cmd(2, "time"),
        "set ylabel 'peak RSS (MB)'",
        "set key bottom right box opaque",
        plot_cmd(3, "rss"),
        "unset multiplot",
    ])
    with open(os.path.join(outdir, "scaling.gp"), "w") as f:
        f.write(script + "\n")
    r = subprocess.run([gp, "scaling.gp"], cwd=outdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        log("gnuplot failed: " + r.stdout.strip()[-300:])
        return False
    return True


def run_micro(build_dir, outdir, min_time):
    exe = os.path.join(build_dir, "bench", "skewframe_energy_bench")
    if not os.path.exists(exe):
        log("no %s: micro-benchmarks skipped (build with -DSKEWFRAME_BUILD_BENCH=ON)" % exe)
        return []
    out = os.path.join(outdir, "micro.json")
    log("micro-benchmarks ...")
    r = subprocess.run([exe, "--benchmark_out=" + out, "--benchmark_out_format=json",
                        "--benchmark_min_time=%g" % min_time], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0 or not os.path.exists(out):
        log("micro-benchmarks failed: " + r.stdout.strip()[-300:])
        return []
    return parse_micro(out)


def parse_micro(out):
    """The rows of the micro-benchmarks' Google Benchmark JSON output."""
    with open(out) as f:
        data = json.load(f)
    res = []
    for b in data.get("benchmarks", []):
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        res.append({"name": b["name"], "facets": int(b.get("facets", 0)), "pairs": int(b.get("pairs", 0)),
                    "time_us": b["real_time"] * scale, "cpu_us": b["cpu_time"] * scale,
                    "ns_per_facet": b.get("ns_per_facet", 0.0)})
    return res


# ---------------------------------------------------------------- main ---------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "bench-results"), help="results folder (default: bench-results/)")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"), help="where skewframe and bench/ were built")
    ap.add_argument("--max-facets", type=int, default=60_000,
                    help="largest target size to mesh and run (default 60000: 2D 10k, 36k; 3D 5k, 13k, 50k)")
    ap.add_argument("--quick", action="store_true", help="--max-facets 15000 (2D 10k; 3D 5k, 13k) and short micro-benchmarks")
    ap.add_argument("--full", action="store_true", help="every size up to 1M facets")
    ap.add_argument("--smoke", action="store_true",
                    help="one tiny 2D mesh (about 1.5k triangles) and its bent copy, no micro-benchmarks (seconds); "
                         "only the default solver unless --solvers is given")
    ap.add_argument("--models", default=",".join(m[0] for m in MODEL_LIST),
                    help="comma-separated subset of the models (default: %(default)s; bent_plate is the plate's mesh "
                         "of each size bent onto a cylinder, solved as a curved surface)")
    ap.add_argument("--paper-max-2d", type=int, default=40_000, help="largest 2D mesh run with --solver paper (default 40000)")
    ap.add_argument("--paper-max-3d", type=int, default=15_000, help="largest 3D mesh run with --solver paper (default 15000)")
    ap.add_argument("--former-max-facets", type=int, default=0,
                    help="largest mesh (2D or 3D) run with --solver gauss-newton, the former default; 0 (default): "
                         "every mesh, as the target 'final energy at or below the former default on every benchmark "
                         "mesh' asks. Its runs take about as long as the default's did before the manifold solver "
                         "(minutes at 256k triangles, far more at 1M), so with --full a cap can save hours; that "
                         "target is then judged on the meshes up to the cap and marked partial")
    ap.add_argument("--solvers", default=None,
                    help="comma-separated subset of manifold (the default; 'default' is taken for it), gauss-newton, "
                         "paper, run in that order on each mesh (default: all three; with --smoke: manifold)")
    ap.add_argument("--timeout", type=int, default=3600, help="seconds before a run is killed (default 3600)")
    ap.add_argument("--no-micro", action="store_true", help="skip the micro-benchmarks")
    ap.add_argument("--resume", action="store_true",
                    help="keep the successful and timed-out runs of OUT/results.csv and run only the others; a "
                         "results.csv of the earlier default-vs-paper benchmark is taken too (its 'default' rows as "
                         "the solver their report named, the others run again; see above)")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: rewrite results.md and scaling.png from OUT/results.csv (and micro.json)")
    ap.add_argument("--keep-outputs", action="store_true", help="keep each run's output folder under OUT/runs/")
    a = ap.parse_args()

    max_facets = a.max_facets
    if a.quick:
        max_facets = 15_000
    if a.full:
        max_facets = 10 ** 9
    exe = os.path.join(a.build_dir, "skewframe")
    if not os.access(exe, os.X_OK):
        sys.exit("bench: no %s (run scripts/build first)" % exe)
    outdir = os.path.abspath(a.output)
    os.makedirs(outdir, exist_ok=True)
    cache = os.path.join(a.build_dir, "bench-meshes")
    has_solver = available_solvers(exe)
    if a.solvers:
        asked = [DEFAULT_SOLVER if x.strip() == "default" else x.strip() for x in a.solvers.split(",") if x.strip()]
        unknown = [x for x in asked if x not in SOLVERS]
        if unknown:
            sys.exit("bench: unknown solver %s (choose from %s)" % (", ".join(unknown), ", ".join(SOLVERS)))
    else:
        asked = [DEFAULT_SOLVER] if a.smoke else list(SOLVERS)
    solvers = [x for x in SOLVERS if x in asked and x in has_solver]
    missing = [x for x in SOLVERS if x in asked and x not in has_solver]
    if missing and not a.report_only:
        log("%s lists no --solver %s: those runs are skipped" % (exe, ", ".join(missing)))
    if not solvers and not a.report_only:
        sys.exit("bench: %s has none of the solvers asked for (%s)" % (exe, ", ".join(asked)))
    wanted = set(a.models.split(","))

    plan = []
    for model, dim, sizes in MODEL_LIST:
        if model not in wanted:
            continue
        if a.smoke:
            if dim == 2:
                plan.append((model, dim, SMOKE_SIZE[0], SMOKE_SIZE[1]))
            continue
        for label, target in sizes:
            if target <= max_facets:
                plan.append((model, dim, label, target))
    if a.smoke:
        a.no_micro = True
    if a.report_only:
        plan = []
        a.resume = a.no_micro = True

    rows = []
    csv_path = os.path.join(outdir, "results.csv")
    if a.resume and os.path.exists(csv_path):
        rows = [r for r in read_csv(csv_path) if r["status"] == "ok" or r["status"].startswith("timeout")]
        log("resuming: %d runs kept from %s (successful or timed out; failed ones run again)" % (len(rows), csv_path))
    done = set((r["model"], r["size"], r["solver"]) for r in rows)
    t_start = time.monotonic()
    for model, dim, label, target in plan:
        if model in BENT_FROM:
            msh, meta = bent_model(cache, model, label, target)
        else:
            msh, meta = mesh_model(cache, model, dim, label, target)
        for solver in solvers:
            if solver == PAPER_SOLVER and meta["facets"] > (a.paper_max_2d if dim == 2 else a.paper_max_3d):
                continue
            if solver == FORMER_SOLVER and a.former_max_facets and meta["facets"] > a.former_max_facets:
                continue
            if (model, label, solver) in done:
                continue
            rows.append(run_field(exe, msh, meta, solver, outdir, a.timeout, a.keep_outputs))
            # results so far, in case a long run is interrupted
            write_csv(os.path.join(outdir, "results.csv"), rows)

    micro_json = os.path.join(outdir, "micro.json")
    if not a.no_micro:
        micro = run_micro(a.build_dir, outdir, 0.05 if a.quick else 0.3)
    elif a.resume and os.path.exists(micro_json):
        micro = parse_micro(micro_json)  # from the earlier run
    else:
        micro = []
    order = [m[0] for m in MODEL_LIST]
    rows.sort(key=lambda r: (order.index(r["model"]) if r["model"] in order else len(order), r["facets"],
                             SOLVERS.index(r["solver"]) if r["solver"] in SOLVERS else len(SOLVERS)))
    fits, comps, targets = summarize(rows, outdir)
    plan_text = []
    for x in SOLVERS:
        n = plural(len(set((r["model"], r["size"]) for r in rows if r["solver"] == x)), "mesh")
        if a.report_only or x not in solvers:
            if not n.startswith("0 "):
                plan_text.append("%s: %s" % (label_of(x), n))
        elif x == PAPER_SOLVER:
            plan_text.append("%s: up to %d triangles / %d tets, %s" % (label_of(x), a.paper_max_2d, a.paper_max_3d, n))
        elif x == FORMER_SOLVER and a.former_max_facets:
            plan_text.append("%s: up to %d facets, %s" % (label_of(x), a.former_max_facets, n))
        else:
            plan_text.append("%s: every mesh, %s" % (label_of(x), n))
    context = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
               "machine": machine_info(), "build": build_info(), "has_solver": ", ".join(has_solver) or "none",
               "plan": "; ".join(plan_text) or "none",
               "command": "scripts/bench " + " ".join(sys.argv[1:]),
               "loads": "%s - %s" % (fmt(min((r["load_1min"] for r in rows if r.get("load_1min") is not None), default=None), ".1f"),
                                     fmt(max((r["load_1min"] for r in rows if r.get("load_1min") is not None), default=None), ".1f"))}
    if not a.report_only:
        write_csv(os.path.join(outdir, "results.csv"), rows)
    write_markdown(os.path.join(outdir, "results.md"), rows, fits, comps, targets, micro, context)
    plotted = write_plot(outdir, rows, fits)
    try:
        os.rmdir(os.path.join(outdir, "runs"))  # only when empty (no --keep-outputs, no failures)
    except OSError:
        pass
    log("done in %.0f s: %s/results.csv, results.md%s" % (time.monotonic() - t_start, outdir,
                                                           ", scaling.png" if plotted else ""))
    failed = [r for r in rows if r["status"] != "ok"]
    return 1 if failed or not rows else 0


if __name__ == "__main__":
    sys.exit(main())
