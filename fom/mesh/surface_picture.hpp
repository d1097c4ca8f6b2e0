#pragma once
/// @file surface_picture.hpp
/// A small self-contained renderer for mesh pictures (ParaView-free): the tagged boundary triangles
/// of a TetMesh, orthographic projection, painter's algorithm, Lambert shading, one colour per tag
/// (or a colour map of a vertex scalar), optional clipping by a plane to show the wall, and a legend.
/// Output is an SVG document (docs/geometry.md shows these; `mesh generate` writes preview.svg).

#include <array>
#include <string>
#include <vector>

#include "fom/mesh/tet_mesh.hpp"

namespace heartemu::mesh {

struct PictureView {
  double azimuth_deg = -60.0;   ///< rotation about z of the camera
  double elevation_deg = 20.0;  ///< camera height angle above the xy-plane
  int width = 480, height = 420;
  std::string title;
  /// Keep only triangles whose centroid satisfies n·x ≤ offset (n = clip_normal; zero: no clip) [m].
  std::array<double, 3> clip_normal = {0.0, 0.0, 0.0};
  double clip_offset = 0.0;
  bool edges = true;  ///< draw triangle edges
  /// scalar_svg: legend text of the faces without a value (a non-finite vertex value), drawn grey.
  std::string no_value_label = "no value";
};

/// Colour of the faces without a value in scalar_svg (grey; shaded like every face).
inline constexpr const char* kNoValueColour = "#8c8c8c";

/// SVG of the boundary triangles coloured by tag.
std::string surface_svg(const TetMesh& mesh, const PictureView& view);

/// SVG of the boundary triangles coloured by a vertex scalar (blue → red over [min, max] of the finite
/// values), with the given label; the mesh exterior faces are used when the mesh has no tagged
/// triangles. Faces with a non-finite (NaN or infinite) vertex value are drawn in kNoValueColour and
/// get the legend entry view.no_value_label (e.g. never-activated, non-conductive tissue).
std::string scalar_svg(const TetMesh& mesh, const std::vector<double>& vertex_values, const std::string& label,
                       const PictureView& view);

/// Several SVG pictures side by side in one SVG.
std::string combine_svgs(const std::vector<std::string>& pictures, int width, int height);

}  // namespace heartemu::mesh
