"""skewframe: smooth non-orthogonal frame fields on triangle and tetrahedral meshes.

The Python interface of the skewframe library (the calls ``skewframe field`` and
``skewframe quad`` make), with the command's options as keyword arguments::

    import skewframe
    points, triangles = skewframe.read_mesh("plate.step", size="4%")
    f = skewframe.field(points, triangles, lambda_=1.5)
    f.directions      # (F, 2, 3) in 2D, (F, 3, 3) in 3D: unit vectors, sign-free
    f.energy, f.fixed, f.singularities, f.report
    f.save("out")     # the files of `skewframe field -o out`

Bad input raises ValueError with the command's one-line message (``FILE: problem``,
``<arrays>: ...`` for arrays), a numerical failure ArithmeticError, an unwritable
output OSError. The GIL is released while meshing and solving; ``progress`` is called
between iterations (with the GIL) and Ctrl-C stops a solve.
"""

import os as _os

from . import _core

__version__ = _core.__version__
Field = _core.Field

__all__ = ["read_mesh", "field", "quad", "Field", "QuadMesh", "__version__"]


def read_mesh(path, *, dim=None, size=None):
    """Reads (or meshes) a file as ``skewframe field`` does.

    Returns ``(points, elements)``: points (N, 3) float64 and elements (M, 3) triangles
    or (M, 4) tetrahedra int64 (0-based indices into points), whichever the file holds
    for the dimension given or inferred (3 when it has tetrahedra or volumes). Meshes,
    .geo scripts and CAD files (.step .stp .brep .iges) are read as by the command;
    ``size`` is its ``--size`` (a length, or a string "P%" of the bounding box diagonal).
    The mesh is checked as the command checks it (ValueError otherwise).
    """
    return _core.read_mesh(path, dim=dim, size=size)


def field(source, elements=None, *, dim=None, surface=None, size=None, lambda_=None, continuation=None,
          continuation_check=None, continuation_tolerance=None,
          tau=None, boundary_weight=None, c4=None, energy=None, weights=None, init=None,
          seed=None, feature_angle=None, constraints=None, solver=None, descent=None,
          settle_tolerance=None, momentum=None, threads=None, max_iterations=None, tolerance=None,
          window=None, explore_iterations=None, inner_iterations=None, progress=None):
    """Computes the frame field of a mesh: ``skewframe field`` without the files.

    ``source`` is a path (a mesh, a .geo script or a CAD file), or a points array
    (N, 3) or (N, 2) with ``elements`` (M, 3) triangles or (M, 4) tetrahedra. The
    keywords are the command's options (``lambda_`` is ``--lambda``,
    ``boundary_weight`` ``--boundary-weight``, ``feature_angle`` ``--feature-angle``,
    ...), with its defaults when None; ``constraints`` is a constraints file.
    Non-planar triangles are a curved surface (directions tangent to each triangle);
    ``surface=True`` is ``--surface``: a model's surfaces meshed, the 2D field on them.
    ``progress(iteration, energy, decrease, seconds)`` is called after each MBO or
    descent iteration; an exception it raises stops the solve and propagates.

    Returns a Field: ``directions`` (F, 2, 3) / (F, 3, 3), ``fixed`` (fixed directions
    per facet), ``energy`` (final E_s), ``initial_energy``, ``energy_density``,
    ``singularities`` (2D: dict of arrays vertex, index, position, boundary) or
    ``singular_edges`` (3D: dict of arrays vertices (E, 2), valence, other_type: the type code of
    an other edge as in singular_edges.vtu, 0 elsewhere), ``points``,
    ``elements``, ``centroids`` and ``point_ids`` of the mesh the field is on (facets in
    the input's order; point_ids: each mesh point's index in the input), ``report``
    (the dict report.json holds) and ``save(outdir, png_size=1600, vtu_ascii=False)``.
    """
    options = dict(dim=dim, surface=surface, size=size, lambda_=lambda_, continuation=continuation,
                   continuation_check=continuation_check, continuation_tolerance=continuation_tolerance, tau=tau,
                   boundary_weight=boundary_weight, c4=c4, energy=energy, weights=weights,
                   init=init, seed=seed, feature_angle=feature_angle, constraints=constraints,
                   solver=solver, descent=descent, settle_tolerance=settle_tolerance, momentum=momentum, threads=threads,
                   max_iterations=max_iterations, tolerance=tolerance, window=window,
                   explore_iterations=explore_iterations, inner_iterations=inner_iterations)
    options = {k: v for k, v in options.items() if v is not None}
    return _core.field(source, elements, progress=progress, **options)


class QuadMesh:
    """The result of quad(): ``points`` (V, 3), ``quads`` (Q, 4) counter-clockwise,
    ``valence`` (V,), ``report`` (the ``quad`` section of report.json, with
    ``warnings``: the command's warnings on the mesh, e.g. that another size was used)
    and ``field`` (the Field it follows)."""

    def __init__(self, d):
        self.points = d["points"]
        self.quads = d["quads"]
        self.valence = d["valence"]
        self.report = d["report"]
        self.field = d["field"]

    def __repr__(self):
        return "<skewframe.QuadMesh: %d quads, %d vertices>" % (len(self.quads), len(self.points))


def quad(source, elements=None, *, edge_length=None, **options):
    """The all-quad mesh of a 2D domain or a curved surface aligned with its field:
    ``skewframe quad`` (quads counter-clockwise about the surface normal).

    ``source`` and ``elements`` as for field(), whose keywords apply too;
    ``edge_length`` is the target quad edge length (default: 3 x the mean triangle
    edge). Returns a QuadMesh; ArithmeticError when no valid quad mesh was found.
    """
    progress = options.pop("progress", None)
    options = {k: v for k, v in options.items() if v is not None}
    return QuadMesh(_core.quad(source, elements, edge_length=edge_length, progress=progress, **options))
