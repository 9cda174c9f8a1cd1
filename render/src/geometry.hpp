// Triangle soup builders in world coordinates: the static road and the per-frame
// vehicles are built on the CPU (a few thousand vertices) so that each layer is a
// single draw call, which is what keeps llvmpipe fast.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "gl.hpp"

namespace tl::render::detail {

using Rgba = std::array<float, 4>;

/// Appends a box with centre c, unit axes a[0..2] and half extents h (all in the frame
/// given by T) to out, transformed by T into the world.
void add_box(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& c,
             const std::array<Eigen::Vector3d, 3>& a, const Eigen::Vector3d& h, const Rgba& col);

/// Axis-aligned box in the frame T.
void add_box(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& c,
             const Eigen::Vector3d& h, const Rgba& col);

/// A flat quad on the ground (z = 0, normal up) spanning [x0, x1] x [y0, y1].
void add_ground_quad(std::vector<Vertex>& out, double x0, double x1, double y0, double y1, const Rgba& col);

/// A flat quad on the ground with corners p0..p3 (counter-clockwise seen from above).
void add_ground_quad(std::vector<Vertex>& out, const std::array<Eigen::Vector2d, 4>& p, const Rgba& col);

/// A tire with rim, spokes (spoke 0 marked) in the wheel frame (axle along +y, centre at
/// the origin); T places the spun wheel in the world. faces: bit 0 draws the rim on the
/// -y face, bit 1 on the +y face (the inner face of a car's wheel is never seen).
/// sweep: the angle the wheel turned during the frame's exposure (omega / fps, rad,
/// positive rolling forward). Above kBlurFrom the spokes are smeared over the angle
/// they swept (motion blur: a grey disc when the sweep exceeds their spacing) and the
/// marked spoke becomes a comet from where it was at the start of the exposure (faint)
/// to where it is now (full colour); a locked wheel keeps its crisp spokes.
void add_wheel(std::vector<Vertex>& out, const Eigen::Isometry3d& T, double radius, double width, int faces = 3,
               double sweep = 0.0);
inline constexpr double kBlurFrom = 0.12;  ///< rad swept per frame below which the wheel is drawn crisp

/// Where a wheel arch is cut, in the chassis frame: centre (x, z), radius, and the
/// distance from the centre plane of the wheelhouse's inner wall (0: no wall, the arch
/// is cut through the whole width, as for the quarter car's single centred wheel).
struct Arch {
  double x = 0, z = 0, radius = 0.35, inner_y = 0;
};

/// A procedural low-poly body in the chassis frame (x forward, y left, z up), placed in
/// the world by T, centred on the chassis origin in x and y. It spans bottom .. top in z;
/// the car's heights (bonnet, beltline, lamps) are fractions of top - ground.
struct BodyShape {
  double length = 4.4, width = 1.8;  ///< m
  double ground = -0.55;    ///< z of the road in the chassis frame, m
  double bottom = -0.4;     ///< z of the body's lowest edge in the chassis frame (the sill), m
  double top = 0.85;        ///< z of the roof in the chassis frame, m
  bool car = true;          ///< bonnet, cabin, boot (false: a block, the quarter car's rig)
  std::vector<Arch> arches;
  float brake = 0;          ///< 0..1: tail lamps dim .. lit (brake lights)
};

/// Appends the body: side panels with the arches cut (and dark wheelhouses), bonnet,
/// glass cabin with pillars and roof, boot, head lamps, tail lamps lit by shape.brake
/// and a third brake light. ghost: paint only (no glass or lamps), every vertex in `paint`.
void add_body(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const BodyShape& shape, const Rgba& paint,
              bool ghost = false);

/// A 3D arrow lying in the road plane from `from` (world, z = its height) along the
/// horizontal unit vector `dir`, `length` m long, shaft `thickness` m wide and high.
void add_arrow(std::vector<Vertex>& out, const Eigen::Vector3d& from, const Eigen::Vector2d& dir, double length,
               double thickness, const Rgba& col);

/// A flat ring (annulus) on a horizontal plane at height c.z(): radius r, band width w.
void add_ring(std::vector<Vertex>& out, const Eigen::Vector3d& c, double r, double w, const Rgba& col, int segments = 40);

}  // namespace tl::render::detail
