#!/usr/bin/env python3
"""The skewframe benchmark (issue 5): meshes the bench models at several sizes, runs
`skewframe field` on each with the default solver and (up to a size cap) with
`--solver paper`, and writes results.csv, results.md and scaling.png.

Normally started by scripts/bench, which installs python3 and gnuplot, builds with
-DSKEWFRAME_BUILD_BENCH=ON and then calls this file with its own arguments. Plain
python3 standard library; the plot is drawn by gnuplot.

Per run it records the phase times of report.json (timings_s), the wall time of the
whole process, MBO iterations, the final energy, degenerate frames and the peak RSS of
the child (getrusage of the child through os.wait4: ru_maxrss, in KiB on Linux).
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
MODEL_LIST = [("plate", 2, SIZES_2D), ("notched_block", 3, SIZES_3D), ("twisted_bar", 3, SIZES_3D)]
SMOKE_SIZE = ("smoke", 1_500)

# Fixed gmsh options: one thread, Frontal-Delaunay in 2D, Delaunay in 3D, fixed seed.
GMSH_OPTIONS = "General.NumThreads=1; Mesh.Algorithm=6; Mesh.Algorithm3D=1; Mesh.RandomSeed=1;"

# The targets of issue 5: (dim, size label, seconds).
TIME_TARGETS = [(2, "36k", 0.5), (2, "256k", 5.0), (2, "1M", 15.0),
                (3, "13k", 1.5), (3, "520k", 27.0), (3, "1M", 60.0)]
KB_TARGET = {2: 0.5, 3: 1.0}
SPEEDUP_TARGET = 10.0
EXPONENT_TARGET = 1.15
ENERGY_TOLERANCE = 0.005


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


def mesh_model(cache, model, dim, label, target):
    """Meshes bench/models/<model>.geo to about `target` facets, cached in `cache`.

    The scale of gmsh's -clscale is predicted from the count at scale 1 (facets grow as
    scale^-dim), and corrected once from the first result when it is more than 8% off and
    the target is at most 100k facets. The cache is keyed by the .geo file's hash."""
    geo = os.path.join(MODELS, model + ".geo")
    digest = sha1_of(geo)[:12]
    os.makedirs(cache, exist_ok=True)
    meta_path = os.path.join(cache, "%s_%s.json" % (model, label))
    msh = os.path.join(cache, "%s_%s.msh" % (model, label))
    if os.path.exists(meta_path) and os.path.exists(msh):
        with open(meta_path) as f:
            meta = json.load(f)
        if meta.get("geo_sha1") == digest and meta.get("options") == GMSH_OPTIONS:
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


def supports_solver_flag(exe):
    r = subprocess.run([exe, "field", "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return "--solver" in r.stdout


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
    cmd = [exe, "field", msh, "-o", out, "-q"]
    if solver != "default":
        cmd += ["--solver", solver]
    log("run %-14s %-5s %-8s (%d facets) ..." % (meta["model"], meta["label"], solver, meta["facets"]))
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
        row["mbo_iterations"] = rep.get("mbo", {}).get("iterations", len(rep.get("iterations", [])))
        row["mbo_stop"] = rep.get("mbo", {}).get("stop_reason")
        row["energy_final"] = rep.get("energy", {}).get("final")
        row["degenerate"] = rep.get("frames", {}).get("degenerate")
        if "solver" in rep:
            row["solver_reported"] = rep["solver"] if isinstance(rep["solver"], str) else json.dumps(rep["solver"])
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
    per_it = [(r["model"], r["facets"], r["optimize_s"] / r["mbo_iterations"]) for r in rs
              if r.get("optimize_s") and r.get("mbo_iterations")]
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


def summarize(rows, outdir=None):
    """Returns (fits, comparison rows, target rows)."""
    fits = {}
    for dim in (2, 3):
        for solver in ("default", "paper"):
            models = sorted(set(r["model"] for r in ok_rows(rows, dim=dim, solver=solver)))
            for model in ["all"] + (models if len(models) > 1 else []):
                rs = ok_rows(rows, dim=dim, solver=solver)
                if model != "all":
                    rs = [r for r in rs if r["model"] == model]
                f = fit_runs(rs)
                if f:
                    fits[(dim, solver, model)] = f
    comps = []
    for d in ok_rows(rows, solver="default"):
        for p in ok_rows(rows, solver="paper", model=d["model"], size=d["size"]):
            ratio = d["energy_final"] / p["energy_final"] if p.get("energy_final") else None
            reach = None
            if outdir and p.get("energy_final") and p.get("optimize_s"):
                t = seconds_to_reach(outdir, d["model"], d["size"], "default", p["energy_final"] * (1 + ENERGY_TOLERANCE))
                reach = float(p["optimize_s"]) / t if t else None
            comps.append({"model": d["model"], "size": d["size"], "facets": d["facets"],
                          "speedup": p["wall_s"] / d["wall_s"], "energy_ratio": ratio, "reach_speedup": reach,
                          "cpu_speedup": p["cpu_s"] / d["cpu_s"] if p.get("cpu_s") and d.get("cpu_s") else None,
                          "deg_default": d.get("degenerate"), "deg_paper": p.get("degenerate")})
    targets = []
    for dim, label, limit in TIME_TARGETS:
        rs = [r for r in ok_rows(rows, dim=dim, solver="default") if r["size"] == label]
        name = "%dD %s %s: whole run < %g s" % (dim, label, "triangles" if dim == 2 else "tets", limit)
        timeouts = [r for r in rows if r["dim"] == dim and r["solver"] == "default" and r["size"] == label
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
    if comps:
        worst = min(comps, key=lambda c: c["speedup"])
        targets.append(("default >= %gx faster than --solver paper (every mesh run with both)" % SPEEDUP_TARGET,
                        "met" if worst["speedup"] >= SPEEDUP_TARGET else "missed",
                        "lowest %.2fx (%s %s), %d meshes" % (worst["speedup"], worst["model"], worst["size"], len(comps))))
    else:
        targets.append(("default >= %gx faster than --solver paper" % SPEEDUP_TARGET, "not measured",
                        "no paper runs (binary without --solver, or above the cap)"))
    for dim in (2, 3):
        f = fits.get((dim, "default", "all"))
        name = "%dD growth exponent of time vs facets <= %g (10k to 1M)" % (dim, EXPONENT_TARGET)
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
        name = "%dD peak memory < %g KB per %s at 1M" % (dim, KB_TARGET[dim], unit)
        rs = [r for r in ok_rows(rows, dim=dim, solver="default") if r["size"] == "1M"]
        if rs:
            worst = max(r["kb_per_facet"] for r in rs)
            targets.append((name, "met" if worst < KB_TARGET[dim] else "missed", "%.3f KB/%s" % (worst, unit)))
        else:
            rs = ok_rows(rows, dim=dim, solver="default")
            note = ""
            if rs:
                big = max(rs, key=lambda r: r["facets"])
                note = "largest measured: %.3f KB/%s at %d (%s)" % (big["kb_per_facet"], unit, big["facets"], big["model"])
            targets.append((name, "not measured", note))
    qual = [c for c in comps if c["energy_ratio"] is not None]
    if qual:
        bad_e = [c for c in qual if c["energy_ratio"] > 1 + ENERGY_TOLERANCE]
        bad_d = [c for c in qual if (c["deg_default"] or 0) > (c["deg_paper"] or 0)]
        worst = max(qual, key=lambda c: c["energy_ratio"])
        targets.append(("final energy within %g%% of (or below) paper's, no more degenerate frames" % (100 * ENERGY_TOLERANCE),
                        "met" if not bad_e and not bad_d else "missed",
                        "highest ratio %.4f (%s %s); %d meshes with more degenerate frames" %
                        (worst["energy_ratio"], worst["model"], worst["size"], len(bad_d))))
    else:
        targets.append(("final energy within %g%% of paper's, no more degenerate frames" % (100 * ENERGY_TOLERANCE),
                        "not measured", "no paper runs"))
    return fits, comps, targets


# ---------------------------------------------------------------- outputs ------------

CSV_FIELDS = ["model", "dim", "size", "facets", "solver", "status", "wall_s", "cpu_s", "load_1min"] + [p + "_s" for p in PHASES] + \
             ["total_s", "mbo_iterations", "mbo_stop", "energy_final", "degenerate", "peak_rss_mb", "kb_per_facet",
              "reported_rss_mb", "solver_reported"]


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in CSV_FIELDS})


def read_csv(path):
    """Rows of an earlier results.csv (for --resume), numbers converted back."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if v == "":
                    row[k] = None
                elif k in ("dim", "facets", "mbo_iterations", "degenerate"):
                    row[k] = int(v)
                elif k.endswith("_s") or k in ("peak_rss_mb", "kb_per_facet", "energy_final", "load_1min", "reported_rss_mb"):
                    row[k] = float(v)
                else:
                    row[k] = v
            rows.append(row)
    return rows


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


def write_markdown(path, rows, fits, comps, targets, micro, context):
    L = []
    L.append("# skewframe benchmark results")
    L.append("")
    L.append("- date: %s" % context["date"])
    L.append("- machine: %s" % context["machine"])
    L.append("- build: %s; `--solver` flag: %s" % (context["build"], "yes" if context["has_solver"] else
                                                   "no (paper runs skipped)"))
    L.append("- command: `%s`" % context["command"])
    L.append("- total = wall seconds of the whole `skewframe field MESH -o DIR -q` process, CPU = its user + "
             "system seconds; the phase columns are report.json `timings_s` (wall); RSS is the child's peak "
             "resident set (getrusage); 1-min load average at the start of the runs: %s" % context.get("loads", ""))
    L.append("")
    L.append("| model | facets | solver | read | constraints | init | optimize | analysis | write | total (s) | CPU (s) | MBO it. | optimize s/it. | final E | degenerate | peak RSS MB | KB/facet |")
    L.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if r["status"] != "ok":
            L.append("| %s %s | %d | %s | %s |  |  |  |  |  | %s | %s |  |  |  |  | %s |  |" %
                     (r["model"], r["size"], r["facets"], r["solver"], r["status"], fmt(r["wall_s"], ".2f"),
                      fmt(r.get("cpu_s"), ".2f"),
                      fmt(r["peak_rss_mb"], ".1f")))
            continue
        per_it = r["optimize_s"] / r["mbo_iterations"] if r.get("optimize_s") and r.get("mbo_iterations") else None
        L.append("| %s %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["model"], r["size"], r["facets"], r["solver"],
            *[fmt(r.get(p + "_s"), ".3f") for p in PHASES], fmt(r["wall_s"], ".2f"), fmt(r.get("cpu_s"), ".2f"),
            fmt(r.get("mbo_iterations"), "d"), fmt(per_it, ".4f"), fmt(r.get("energy_final"), ".5g"), fmt(r.get("degenerate"), "d"),
            fmt(r["peak_rss_mb"], ".1f"), fmt(r["kb_per_facet"], ".2f")))
    L.append("")
    L.append("## Default vs paper")
    L.append("")
    if comps:
        L.append("| model | facets | speedup (paper wall / default wall) | CPU time ratio | optimize speedup to the paper's energy | energy ratio (default / paper) | degenerate default / paper |")
        L.append("|---|---:|---:|---:|---:|---:|---:|")
        for c in comps:
            L.append("| %s %s | %d | %.2fx | %s | %s | %s | %s / %s |" % (c["model"], c["size"], c["facets"], c["speedup"],
                                                              fmt(c["cpu_speedup"], ".2f"), fmt(c.get("reach_speedup"), ".1f"),
                                                              fmt(c["energy_ratio"], ".4f"), c["deg_default"], c["deg_paper"]))
    else:
        L.append("No mesh was run with both solvers.")
    L.append("")
    L.append("## Fitted exponents")
    L.append("")
    L.append("Least squares on log-log over the runs with >= 8k facets (all runs when those do not span a "
             "factor 2 within a model); the `all` rows fit one exponent with one intercept per model.")
    L.append("")
    L.append("| dim | solver | models | runs | facets | time ~ facets^b | optimize time per MBO iteration ~ facets^b | peak RSS ~ facets^b |")
    L.append("|---|---|---|---:|---|---:|---:|---:|")
    for (dim, solver, model), f in sorted(fits.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2] != "all", kv[0][2])):
        L.append("| %dD | %s | %s | %d | %d - %d | %s | %s | %s |" % (dim, solver, model, f["n"], f["range"][0], f["range"][1],
                                                         fmt(f["time"][1] if f["time"] else None, ".3f"),
                                                         fmt(f["per_iteration"][1] if f.get("per_iteration") else None, ".3f"),
                                                         fmt(f["rss"][1] if f["rss"] else None, ".3f")))
    L.append("")
    L.append("## Targets (issue 5)")
    L.append("")
    L.append("| target | status | figure |")
    L.append("|---|---|---|")
    for name, status, note in targets:
        L.append("| %s | %s | %s |" % (name, status, note))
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
    series per model and solver, and per dimension and solver the least-squares fit
    (dashed) with its exponent in the legend. Drawn by gnuplot from plot_*.dat."""
    gp = shutil.which("gnuplot")
    if not gp:
        log("gnuplot not found: no scaling.png")
        return False
    colors = {("plate", "default"): "#1f77b4", ("plate", "paper"): "#17becf",
              ("notched_block", "default"): "#d62728", ("notched_block", "paper"): "#ff7f0e",
              ("twisted_bar", "default"): "#2ca02c", ("twisted_bar", "paper"): "#bcbd22"}
    fit_colors = {(2, "default"): "#1f77b4", (2, "paper"): "#17becf", (3, "default"): "#8b0000", (3, "paper"): "#ff7f0e"}
    series = []
    for model, dim, _ in MODEL_LIST:
        for solver in ("default", "paper"):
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
                         (name, column, 7 if solver == "default" else 5, colors.get((model, solver), "black"),
                          dim, model.replace("_", " "), solver))
        for (dim, solver, model), f in sorted(fits.items()):
            if model != "all" or not f[key]:
                continue
            fit_file = "fit_%dd_%s_%s.dat" % (dim, solver, key)
            with open(os.path.join(outdir, fit_file), "w") as out:
                lo, hi = f["range"]
                for x in (lo, hi):
                    out.write("%d %g\n" % (x, f[key][0] * x ** f[key][1]))
            parts.append("'%s' using 1:2 with lines dt 2 lw 2 lc rgb '%s' title '%dD %s fit: b = %.2f'" %
                         (fit_file, fit_colors[(dim, solver)], dim, solver, f[key][1]))
        return "plot " + ", ".join(parts)

    script = "\n".join([
        "set terminal pngcairo size 1500,650 font 'Sans,10'",
        "set output 'scaling.png'",
        "set logscale xy",
        "set grid",
        "set key top left box opaque",
        "set format x '10^{%L}'",
        "set multiplot layout 1,2 title 'skewframe field: time and memory against mesh size (log-log; dashed: least-squares fit a facets^b)'",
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
    ap.add_argument("--smoke", action="store_true", help="one tiny 2D mesh, default solver only, no micro-benchmarks (seconds)")
    ap.add_argument("--models", default="plate,notched_block,twisted_bar", help="comma-separated subset of the models")
    ap.add_argument("--paper-max-2d", type=int, default=40_000, help="largest 2D mesh run with --solver paper (default 40000)")
    ap.add_argument("--paper-max-3d", type=int, default=15_000, help="largest 3D mesh run with --solver paper (default 15000)")
    ap.add_argument("--solvers", default="default,paper", help="solvers to run (default: default,paper)")
    ap.add_argument("--timeout", type=int, default=3600, help="seconds before a run is killed (default 3600)")
    ap.add_argument("--no-micro", action="store_true", help="skip the micro-benchmarks")
    ap.add_argument("--resume", action="store_true",
                    help="keep the successful and timed-out runs of OUT/results.csv and run only the others")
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
    has_solver = supports_solver_flag(exe)
    solvers = [s for s in a.solvers.split(",") if s]
    if not has_solver and any(s != "default" for s in solvers):
        log("this skewframe has no --solver option: only the default solver is run")
        solvers = ["default"]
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
        solvers = ["default"]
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
        msh, meta = mesh_model(cache, model, dim, label, target)
        for solver in solvers:
            cap = a.paper_max_2d if dim == 2 else a.paper_max_3d
            if solver != "default" and meta["facets"] > cap:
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
    fits, comps, targets = summarize(rows, outdir)
    context = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
               "machine": machine_info(), "build": build_info(), "has_solver": has_solver,
               "command": "scripts/bench " + " ".join(sys.argv[1:]),
               "loads": "%s - %s" % (fmt(min((r["load_1min"] for r in rows if r.get("load_1min") is not None), default=None), ".1f"),
                                     fmt(max((r["load_1min"] for r in rows if r.get("load_1min") is not None), default=None), ".1f"))}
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
