// Constraints of a 2D frame field (MATH.md sec. 5 and 9, Desobry et al. Sec. 2.4), as
// directions in each facet's tangent basis (TriMesh2D::tangent):
//  - a triangle with a boundary edge has one direction fixed to that edge's tangent;
//    two boundary edges of one triangle meeting almost straight (turning below the
//    feature angle) count as one constraint (their mean tangent);
//  - every triangle incident to a sharp corner vertex has both directions fixed to the
//    two corner tangents;
//  - on a curved surface, the feature curves (feature_edges_2d) constrain one direction
//    of both their triangles to the edge's tangent, and their corners (three or more
//    curve edges meeting, boundary edges included, or a curve turning by at least the
//    feature angle) fix both directions of every triangle around them: the two curve
//    edges bounding the triangle's sector of the fan;
//  - user constraints (a file, see read_user_constraints_2d) win over boundary ones.
#pragma once
#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

enum class ConstraintSource { None = 0, Boundary = 1, Corner = 2, User = 3 };

struct FacetConstraint2D {
  int count = 0;                  // 0, 1 or 2 fixed directions
  std::array<Vec2, 2> dir{};      // fixed unit directions (sign irrelevant)
  ConstraintSource source = ConstraintSource::None;
};

// Constraint directions the boundary asked for but a facet could not hold, counted by
// reason, with the first facet that lost one: reported (report.json
// constraints.dropped) and warned about, never dropped silently.
struct DroppedConstraints {
  std::map<std::string, int> by_reason;
  int first_facet = -1;  // -1: none dropped
  void add(int facet, const std::string& reason) {
    ++by_reason[reason];
    if (first_facet < 0) first_facet = facet;
  }
  int count() const {
    int n = 0;
    for (const auto& [reason, k] : by_reason) n += k;
    return n;
  }
};

struct Constraints2D {
  std::vector<FacetConstraint2D> facets;  // #F
  std::vector<int> corner_vertices;       // sharp corners found (vertex ids; surfaces: feature corners too)
  std::vector<int> feature_edges;         // surfaces: interior feature edges (TriTopology edge ids)
  bool from_cad = false;                  // corners were looked for at the model's points only
  DroppedConstraints dropped;             // e.g. a triangle at two corners: two directions fit
  int fixed_directions() const;
  int constrained_facets() const;
};

struct ConstraintOptions2D {
  double feature_angle_deg = 30.0;  // a boundary vertex turning at least this much is a corner
};

// Sharp corners of the boundary loops. A vertex is a corner when its turning angle
// reaches the feature angle, except inside a uniformly turning run (both neighbours
// turn the same way by at least half as much: a discretized curve), where only a
// turning of at least max(2 * feature angle, 60 deg) counts. So a circle meshed with
// 12 segments (30 deg at every vertex) has no corner, while a rhombus's 150 deg corners
// (30 deg turning between straight sides) are corners.
// CAD corners: when the mesh carries the model's points (point elements, as gmsh writes
// them; TriMesh2D::corner_hints), only they are candidates, and they are sharp where the
// actual turning angle between the two curves reaches the feature angle: the chords
// next to the point are turned toward the curves' tangents by half the turning at their
// other ends (exact for arcs), so a tangent line-arc junction turns by 0 at any mesh
// size and is not a corner.
std::vector<int> detect_corners_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                   const ConstraintOptions2D& opt);

// Feature edges of a curved surface (none on a planar domain): the interior edges on
// the model's curves when the mesh carries them (TriMesh2D::line_hints, as gmsh writes
// a CAD model's curves), except seams (the same model surface on both sides, when the
// facets carry their surface tags), else the interior edges whose dihedral angle
// (between the two facet normals) is at least the feature angle.
std::vector<int> feature_edges_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                  const ConstraintOptions2D& opt);

Constraints2D boundary_constraints_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      const ConstraintOptions2D& opt);

// User constraints file: one line per facet, `facet_id angle_deg [angle_deg]`, angles in
// degrees from the x axis of the mesh's plane frame (the input's x axis for meshes in
// the z = const plane; on a curved surface from the facet's edge f[0] -> f[1], toward
// its third vertex), '#' starts a comment, blank lines are ignored. Facet ids are
// 0-based in the order of the input's triangles. Throws InputError naming the file and
// line for malformed lines, out-of-range ids, non-finite angles, repeated facets, and
// two directions closer than 1 deg (linearly dependent).
void apply_user_constraints_2d(const std::string& path, const TriMesh2D& mesh,
                               Constraints2D& constraints);
// The same on the text of such a file (`name` in messages; facets resized to
// num_facets if needed). For tests and the fuzz target.
void parse_user_constraints_2d(std::string_view text, const std::string& name, int num_facets,
                               Constraints2D& constraints);

// Reads a constraints file (2D or 3D). InputError "FILE: problem" when it is missing, a
// directory, not a regular file or unreadable; an empty file is fine (no constraints).
std::string read_constraints_file(const std::string& path);
// Its lines split into blank-separated tokens ('#' comments removed; NUL, CR, tabs are
// blanks), one entry per line, so that errors can name the line.
std::vector<std::vector<std::string>> constraint_lines(std::string_view text);

}  // namespace skewframe
