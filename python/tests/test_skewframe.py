"""Tests of the Python module against the skewframe command, on small meshes.

Run by ctest (python_tests) with PYTHONPATH on the build's python/ folder and
SKEWFRAME_CLI naming the command; the comparisons with the command are skipped when
SKEWFRAME_CLI is not set.
"""

import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import skewframe

CLI = os.environ.get("SKEWFRAME_CLI")
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
STEP = os.path.join(ROOT, "examples", "skew_plate.step")
needs_cli = pytest.mark.skipif(not CLI, reason="SKEWFRAME_CLI not set")

SQUARE_WITH_HOLE = """h = 0.1;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {1.4, 0.5, 0, h}; Point(6) = {1.65, 0.5, 0, h}; Point(7) = {1.15, 0.5, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Circle(5) = {6, 5, 7}; Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4}; Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
"""

# A box sheared by 30 deg, a few hundred tets.
SHEARED_BOX = """h = 0.35;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2.58, 1, 0, h}; Point(4) = {0.58, 1, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Extrude {0, 0, 1} { Surface{1}; }
"""


@pytest.fixture(scope="module")
def geo2d(tmp_path_factory):
    p = tmp_path_factory.mktemp("geo") / "square.geo"
    p.write_text(SQUARE_WITH_HOLE)
    return str(p)


@pytest.fixture(scope="module")
def geo3d(tmp_path_factory):
    p = tmp_path_factory.mktemp("geo") / "box.geo"
    p.write_text(SHEARED_BOX)
    return str(p)


def run_cli(args, **kw):
    return subprocess.run([CLI] + args, capture_output=True, text=True, **kw)


def cli_field(mesh, out, *args):
    r = run_cli(["field", mesh, "-o", str(out), "-q", "--threads", "1"] + list(args))
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def field_txt(path):
    return np.loadtxt(path, comments="#")


def read_vtk_arrays(path):
    """The DataArrays of a VTK XML file skewframe wrote, by (section, name), as numpy
    arrays: text, or appended raw binary with zlib blocks and UInt64 headers."""
    import xml.etree.ElementTree as ET
    import zlib
    data = open(path, "rb").read()
    at = data.find(b"<AppendedData")
    appended = data[data.index(b"_", at) + 1:] if at >= 0 else b""
    root = ET.fromstring(data[:at] + b"</VTKFile>" if at >= 0 else data)
    types = {"Float64": np.float64, "Int64": np.int64, "Int32": np.int32, "UInt8": np.uint8}
    arrays = {}
    for section in root.iter():
        for a in section.findall("DataArray"):
            if a.get("format") == "ascii":
                values = np.array((a.text or "").split(), dtype=types[a.get("type")])
            else:
                o = int(a.get("offset"))
                n = int(np.frombuffer(appended, np.uint64, 1, o)[0])
                sizes = np.frombuffer(appended, np.uint64, n, o + 24)
                start, raw = o + 24 + 8 * n, b""
                for size in sizes:
                    raw += zlib.decompress(appended[start:start + int(size)])
                    start += int(size)
                values = np.frombuffer(raw, types[a.get("type")])
            arrays[(section.tag, a.get("Name"))] = values.reshape(-1, int(a.get("NumberOfComponents", 1))).squeeze()
    return arrays


def write_obj(path, points, triangles):
    with open(path, "w") as f:
        for p in points:
            f.write("v %r %r %r\n" % tuple(float(x) for x in p))
        for t in triangles:
            f.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))


def test_version_is_the_commands():
    assert skewframe.__version__ == "0.1.0"
    if CLI:
        assert run_cli(["--version"]).stdout.strip() == "skewframe " + skewframe.__version__


@needs_cli
def test_2d_energy_and_frames_equal_the_commands(geo2d, tmp_path):
    report = cli_field(geo2d, tmp_path / "cli", "--history")  # the module keeps the history
    f = skewframe.field(geo2d, threads=1)
    assert f.dim == 2
    F = report["facets"]
    assert 100 < F < 1000
    assert f.directions.shape == (F, 2, 3)
    assert f.fixed.shape == (F,)
    assert f.energy == pytest.approx(report["energy"]["final"], rel=1e-12, abs=1e-12)
    assert f.initial_energy == pytest.approx(report["energy"]["initial"], rel=1e-12)
    # field.txt: facet ux uy uz vx vy vz angle_deg fixed
    txt = field_txt(tmp_path / "cli" / "field.txt")
    np.testing.assert_allclose(f.directions[:, 0, :], txt[:, 1:4], atol=1e-12)
    np.testing.assert_allclose(f.directions[:, 1, :], txt[:, 4:7], atol=1e-12)
    np.testing.assert_array_equal(f.fixed, txt[:, 8].astype(int))
    # The report: the same keys and parameters as report.json.
    r = f.report
    assert set(r) == set(report)
    assert r["parameters"] == report["parameters"]
    assert r["warnings"] == report["warnings"]  # the same texts (e.g. a mesh under 1,000 triangles)
    assert r["version"] == report["version"] == skewframe.__version__
    assert r["interrupted"] is False
    assert r["singularity_summary"] == report["singularity_summary"]
    assert len(f.singularities["index"]) == report["singularity_summary"]["count"]
    np.testing.assert_array_equal(f.singularities["vertex"], [s["vertex"] for s in report["singularities"]])
    assert r["energy"] == report["energy"]


@needs_cli
def test_3d_energy_equals_the_commands(geo3d, tmp_path):
    report = cli_field(geo3d, tmp_path / "cli", "--history")
    f = skewframe.field(geo3d, threads=1)
    assert f.dim == 3
    K = report["facets"]
    assert 100 < K < 2000
    assert f.directions.shape == (K, 3, 3)
    assert f.energy == pytest.approx(report["energy"]["final"], rel=1e-12, abs=1e-12)
    txt = field_txt(tmp_path / "cli" / "field.txt")
    for i in range(3):
        np.testing.assert_allclose(f.directions[:, i, :], txt[:, 1 + 3 * i:4 + 3 * i], atol=1e-12)
    assert f.singularities is None
    edges = f.singular_edges
    assert edges["vertices"].shape == (len(report["singular_edges"]["edges"]), 2)
    # The type code of each other edge (singular_edges.vtu other_type), 0 elsewhere.
    assert edges["other_type"].shape == edges["valence"].shape
    assert ((edges["other_type"] != 0) == (edges["valence"] == -1)).all()
    assert f.report["parameters"] == report["parameters"]
    assert set(f.report) == set(report)
    assert f.report["warnings"] == report["warnings"]
    assert f.report["version"] == report["version"] == skewframe.__version__


def test_arrays_and_paths_give_the_same_field(geo2d, tmp_path):
    points, triangles = skewframe.read_mesh(geo2d)
    assert points.shape[1] == 3 and points.dtype == np.float64
    assert triangles.shape[1] == 3 and triangles.dtype == np.int64
    obj = str(tmp_path / "mesh.obj")
    write_obj(obj, points, triangles)
    from_path = skewframe.field(obj, threads=1)
    from_arrays = skewframe.field(points, triangles, threads=1)
    from_2d_arrays = skewframe.field(points[:, :2], triangles.astype(np.int32), threads=1)
    for other in (from_arrays, from_2d_arrays):
        assert other.energy == from_path.energy
        np.testing.assert_array_equal(other.directions, from_path.directions)
        np.testing.assert_array_equal(other.fixed, from_path.fixed)
    assert from_arrays.report["input"] == "<arrays>"
    # The mesh the field is on: the input's facets, in order.
    assert from_arrays.elements.shape == triangles.shape
    np.testing.assert_array_equal(np.sort(from_arrays.point_ids[from_arrays.elements], axis=1),
                                  np.sort(triangles, axis=1))
    np.testing.assert_allclose(from_arrays.centroids, points[triangles].mean(axis=1), atol=1e-12)


def test_read_mesh_gives_tets_for_a_volume(geo3d):
    points, tets = skewframe.read_mesh(geo3d)
    assert tets.shape[1] == 4
    assert len(points) == tets.max() + 1
    # As a 2D domain, the box is its boundary surface: a closed surface (chi 2) that
    # the field is computed on, its directions tangent to the triangles.
    points2, tris = skewframe.read_mesh(geo3d, dim=2)
    assert tris.shape[1] == 3
    f = skewframe.field(points2, tris, threads=1)
    assert f.report["surface"] is True
    assert f.report["euler_characteristic"] == 2
    assert f.report["index_sum"] + f.report["singularity_summary"]["corner_terms"] == 2
    p = f.points[f.elements]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    assert np.abs(np.einsum("fk,fdk->fd", n, f.directions)).max() < 1e-9


SQUARE_POINTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
SQUARE_TRIS = np.array([[0, 1, 2], [0, 2, 3]])


@pytest.mark.parametrize("points, elements, message", [
    (np.zeros((4, 4)), SQUARE_TRIS, "points must be an array of shape (N, 3) or (N, 2)"),
    (np.zeros(12), SQUARE_TRIS, "points must be an array of shape"),
    (SQUARE_POINTS, np.array([[0, 1, 2, 3, 0]]), "elements must be an array of shape (M, 3)"),
    (SQUARE_POINTS, np.array([0, 1, 2]), "elements must be an array of shape"),
    (SQUARE_POINTS, SQUARE_TRIS.astype(float), "elements must be integers"),
    (SQUARE_POINTS, np.array([[0, 1, 2], [0, 2, 4]]), "<arrays>: triangle 1: vertex index 4 out of range (4 points)"),
    (SQUARE_POINTS, np.array([[0, 1, 2], [0, -1, 3]]), "vertex index -1 out of range"),
    (SQUARE_POINTS, np.array([[0, 1, 2], [0, 2, 2**40]]), "vertex index 1099511627776 out of range"),
    (np.where(np.arange(12).reshape(4, 3) == 4, np.nan, SQUARE_POINTS), SQUARE_TRIS, "point 1 has a non-finite coordinate"),
    (np.where(np.arange(12).reshape(4, 3) == 0, np.inf, SQUARE_POINTS), SQUARE_TRIS, "non-finite coordinate"),
    (SQUARE_POINTS, np.zeros((0, 3), dtype=int), "no triangles to work on"),
    (SQUARE_POINTS, np.array([[0, 1, 1], [0, 2, 3]]), "<arrays>: triangle 0"),
    (np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]], float), np.array([[0, 1, 2], [4, 2, 3]]),
     "duplicate vertices"),
])
def test_bad_arrays_raise_value_error(points, elements, message):
    with pytest.raises(ValueError) as e:
        skewframe.field(points, elements)
    assert message in str(e.value)


def test_descent_option_picks_the_descent(geo2d):
    # The 2D default descends by Gauss-Newton steps (sparse factorizations); lbfgs by
    # the Riemannian L-BFGS (none). Both stop at a stationary point of the same minimum.
    gn = skewframe.field(geo2d, threads=1)
    lb = skewframe.field(geo2d, threads=1, descent="lbfgs")
    assert gn.report["parameters"]["descent"] == "gauss-newton"
    assert lb.report["parameters"]["descent"] == "lbfgs"
    assert gn.report["mbo"]["descent_factorizations"] > 0
    assert lb.report["mbo"]["descent_factorizations"] == 0
    assert gn.report["stop_reason"] == lb.report["stop_reason"] == "converged"
    assert gn.energy == pytest.approx(lb.energy, rel=1e-5)


def test_bad_options_raise_value_error(geo2d):
    for kw, message in [(dict(lambda_=-1), "lambda must be a finite number >= 0"),
                        (dict(tau=0), "tau must be a finite number > 0"),
                        (dict(solver="nope"), "unknown solver 'nope'"),
                        (dict(descent="nope"), "unknown descent 'nope'"),
                        (dict(c4="other"), "unknown c4 form 'other'"),
                        (dict(dim=7), "dim must be 2 or 3"),
                        (dict(size="-3"), "size must be a positive length"),
                        (dict(window=0), "window must be >= 1"),
                        (dict(feature_angle=200), "feature angle must be in (0, 180)")]:
        with pytest.raises(ValueError) as e:
            skewframe.field(SQUARE_POINTS, SQUARE_TRIS, **kw)
        assert message in str(e.value), kw
    with pytest.raises(ValueError, match="give a mesh path, or points and elements"):
        skewframe.field(SQUARE_POINTS)


@needs_cli
def test_bad_files_raise_the_commands_message(tmp_path):
    empty = tmp_path / "empty.obj"
    empty.write_text("")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    for path in [str(tmp_path / "missing.msh"), str(empty), str(bad), str(tmp_path / "x.xyz")]:
        r = run_cli(["field", path, "-o", str(tmp_path / "out"), "-q"])
        assert r.returncode == 3
        with pytest.raises(ValueError) as e:
            skewframe.field(path)
        assert "skewframe: " + str(e.value) == r.stderr.strip()
        with pytest.raises(ValueError):
            skewframe.read_mesh(path)


@needs_cli
def test_numerical_failure_raises_arithmetic_error(tmp_path):
    # A skewed plate (band 2 != 0) and a band-2 weight so large that the energy overflows.
    r = run_cli(["field", STEP, "--size", "10%", "--lambda", "1e308", "-o", str(tmp_path / "out"), "-q"])
    assert r.returncode == 4
    with pytest.raises(ArithmeticError) as e:
        skewframe.field(STEP, size="10%", lambda_=1e308)
    assert "skewframe: " + str(e.value) == r.stderr.strip()
    assert not os.path.exists(tmp_path / "out")


def test_progress_callback_and_its_exceptions(geo2d):
    seen = []
    f = skewframe.field(geo2d, threads=1, progress=lambda it, e, rel, s: seen.append((it, e, rel, s)))
    assert len(seen) >= 2
    assert all(np.isfinite(e) and s >= 0 for _, e, _, s in seen)
    assert seen[-1][1] == pytest.approx(f.energy, rel=1e-6)

    class Stop(Exception):
        pass

    def stop(it, *args):
        if it >= 2:
            raise Stop()

    with pytest.raises(Stop):
        skewframe.field(geo2d, threads=1, progress=stop)
    with pytest.raises(ValueError, match="progress must be callable"):
        skewframe.field(geo2d, progress=3)


def test_the_gil_is_released_while_solving():
    step = STEP
    stamps, done = [], threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    try:
        start = time.monotonic()
        skewframe.field(step, threads=1)
        end = time.monotonic()
    finally:
        done.set()
        t.join()
    assert end - start > 0.2
    inside = [s for s in stamps if start + 0.05 < s < end - 0.05]
    assert len(inside) > 10


def test_save_writes_the_commands_files_and_meshio_reads_them(geo2d, tmp_path):
    meshio = pytest.importorskip("meshio")
    f = skewframe.field(geo2d, threads=1, max_iterations=5)
    for ascii in (False, True):
        out = tmp_path / ("ascii" if ascii else "binary")
        f.save(out, vtu_ascii=ascii, png_size=400)
        names = sorted(os.listdir(out))
        assert names == sorted(["report.json", "field.vtu", "frames.vtp", "singularities.vtu", "features.vtu",
                                "result.pvd", "mesh.msh", "field.msh", "field.msh.opt", "frames.pos",
                                "field.txt", "field.png"])
        with open(out / "report.json") as fh:
            report = json.load(fh)
        assert report["energy"] == f.report["energy"]
        assert "write" in report["timings_s"]
        m = meshio.read(str(out / "field.vtu"))
        np.testing.assert_allclose(m.points, f.points, atol=0)
        assert [c.type for c in m.cells] == ["triangle"]
        np.testing.assert_array_equal(m.cells[0].data, f.elements)
        np.testing.assert_array_equal(m.cell_data["u"][0], f.directions[:, 0, :])
        np.testing.assert_array_equal(m.cell_data["v"][0], f.directions[:, 1, :])
        np.testing.assert_array_equal(m.cell_data["fixed"][0], f.fixed)
        np.testing.assert_array_equal(m.cell_data["energy_density"][0], f.energy_density)
        assert m.point_data["angle_deg"].shape == (len(f.points),)
        # frames.vtp (meshio does not read polydata): segments through the centroids.
        frames = read_vtk_arrays(out / "frames.vtp")
        seg = frames[("Points", "Points")].reshape(-1, 2, 3)
        assert len(seg) == 2 * len(f.elements)
        np.testing.assert_allclose(seg.mean(axis=1), np.repeat(f.centroids, 2, axis=0), atol=1e-12)
        d = (seg[:, 1] - seg[:, 0]) / np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)[:, None]
        np.testing.assert_allclose(np.abs(np.sum(d * f.directions.reshape(-1, 3), axis=1)), 1, atol=1e-12)
        np.testing.assert_array_equal(frames[("CellData", "direction")], np.tile([0, 1], len(f.elements)))
    assert os.path.getsize(tmp_path / "binary" / "field.vtu") < os.path.getsize(tmp_path / "ascii" / "field.vtu")


@needs_cli
def test_save_writes_what_the_command_writes(geo3d, tmp_path):
    cli_field(geo3d, tmp_path / "cli")
    f = skewframe.field(geo3d, threads=1)
    f.save(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    for name in ["field.vtu", "frames.vtp", "field.txt", "field.msh", "singular_edges.vtu", "result.pvd"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_quad_returns_the_quad_mesh_as_arrays(tmp_path):
    rect = tmp_path / "rect.geo"
    rect.write_text("h = 0.1;\nPoint(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h};"
                    " Point(4) = {0, 1, 0, h};\nLine(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4};"
                    " Line(4) = {4, 1};\nCurve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n")
    q = skewframe.quad(str(rect), edge_length=0.1, threads=1)
    assert q.quads.shape == (200, 4)
    assert q.points.shape == (231, 3)
    assert q.report["quads"] == 200
    assert q.report["warnings"] == []  # the first size was valid and clean
    assert q.valence.shape == (231,)
    assert q.field.dim == 2
    with pytest.raises(ValueError, match="edge_length must be a positive length"):
        skewframe.quad(str(rect), edge_length=-1)
    with pytest.raises(ValueError, match="2D only"):
        skewframe.quad(str(rect), dim=3)
    cube = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    with pytest.raises(ValueError, match="<arrays>: the mesh has tetrahedra: quad meshing is 2D only"):
        skewframe.quad(cube, np.array([[0, 1, 2, 3]]))


def test_quad_warns_as_the_command_does():
    # The demo plate's first size (0.435) folds its map; 0.4132 is used. The warnings are
    # the command's (its stderr and report.json "warnings"), from the same library call.
    q = skewframe.quad(os.path.join(ROOT, "data", "plate.geo"), threads=1)
    assert q.report["attempts"] == 2
    assert len(q.report["warnings"]) == 1
    assert "edge length 0.4132 was used (2 sizes tried)" in q.report["warnings"][0]


def test_surface_field(tmp_path):
    # A torus (chi 0) from arrays: a curved surface, tangent directions, no singularity.
    nu, nv, R, r = 24, 8, 2.0, 0.7
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv, indexing="ij")
    points = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1).reshape(-1, 3)
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    tris = []
    for i in range(nu):
        for j in range(nv):
            tris += [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)], [idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]]
    tris = np.array(tris)
    f = skewframe.field(points, tris, threads=1)
    assert f.report["surface"] is True
    assert f.report["euler_characteristic"] == 0 and f.report["index_sum"] == 0
    p = f.points[f.elements]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    assert np.abs(np.einsum("fk,fdk->fd", n, f.directions)).max() < 1e-9

def test_surface_quad():
    # A torus (chi 0) from arrays: a regular quad grid on it, every vertex of valence 4.
    nu, nv, R, r = 48, 16, 2.0, 0.7
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv, indexing="ij")
    points = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1).reshape(-1, 3)
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    tris = []
    for i in range(nu):
        for j in range(nv):
            tris += [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)], [idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]]
    q = skewframe.quad(points, np.array(tris), edge_length=0.4, threads=1)
    assert q.report["surface"] is True
    assert q.report["irregular_vertices"]["interior"] == 0
    assert (q.valence == 4).all()
    assert q.report["scaled_jacobian"]["inverted"] == 0
    # The quad vertices lie on the torus (within the chords' sag of the triangles).
    p = q.points
    rho = np.hypot(p[:, 0], p[:, 1])
    assert np.abs(np.hypot(rho - R, p[:, 2]) - r).max() < 0.05


@needs_cli
def test_momentum_and_continuation_tolerance_are_the_commands(geo2d, geo3d, tmp_path):
    # momentum= is --momentum (0: plain settle steps), continuation_tolerance= is
    # --continuation-tolerance; both land in the parameters and give the command's field.
    report = cli_field(geo2d, tmp_path / "cli2", "--momentum", "0")
    f = skewframe.field(geo2d, threads=1, momentum=0)
    assert f.report["parameters"] == report["parameters"]
    assert f.report["parameters"]["momentum"] == 0
    assert f.energy == pytest.approx(report["energy"]["final"], rel=1e-12, abs=1e-12)
    report = cli_field(geo3d, tmp_path / "cli3", "--continuation-tolerance", "1e-3")
    f = skewframe.field(geo3d, threads=1, continuation_tolerance=1e-3)
    assert f.report["parameters"] == report["parameters"]
    assert f.report["parameters"]["continuation_tolerance"] == 1e-3
    assert f.energy == pytest.approx(report["energy"]["final"], rel=1e-12, abs=1e-12)
    with pytest.raises(ValueError):
        skewframe.field(geo2d, momentum=-1)


@needs_cli
def test_quad_failure_names_the_mesh_as_the_command_does(tmp_path):
    # A triangle prism's .geo meshes its surface into 14 triangles; quad-meshing that
    # mesh fails, and both the command and the module name the file and say to mesh finer.
    geo = tmp_path / "prism.geo"
    geo.write_text('SetFactory("OpenCASCADE");\n'
                   "Point(1) = {-0.5, 0, 0, 1.0}; Point(2) = {0.5, 0, 0, 1.0}; Point(3) = {0, 0.8660254, 0, 1.0};\n"
                   "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 1};\n"
                   "Curve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};\n"
                   "Extrude {0, 0, 0.5} { Surface{1}; }\n")
    assert run_cli(["field", str(geo), "--surface", "-o", str(tmp_path / "f"), "-q"]).returncode == 0
    mesh = str(tmp_path / "f" / "mesh.msh")
    r = run_cli(["quad", mesh, "-o", str(tmp_path / "q"), "-q"])
    assert r.returncode == 4
    with pytest.raises(ArithmeticError) as e:
        skewframe.quad(mesh, threads=1)
    msg = str(e.value)
    assert msg.startswith("numerical failure: " + mesh + ": no valid quad mesh"), msg
    assert msg.endswith("; the mesh has only 14 triangles: mesh it finer (size= for .geo and CAD input)"), msg
    assert r.stderr.strip() == "skewframe: " + msg.replace("(size= for", "(--size for")
