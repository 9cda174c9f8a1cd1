#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl::render::detail {

namespace {
Vertex make_vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Rgba& c) {
  return Vertex{{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
                {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
                {c[0], c[1], c[2], c[3]}};
}

// Two triangles p0 p1 p2, p0 p2 p3, world normal n.
void add_quad(std::vector<Vertex>& out, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
              const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, const Eigen::Vector3d& n, const Rgba& c) {
  const Vertex v0 = make_vertex(p0, n, c), v1 = make_vertex(p1, n, c), v2 = make_vertex(p2, n, c),
               v3 = make_vertex(p3, n, c);
  out.insert(out.end(), {v0, v1, v2, v0, v2, v3});
}
}  // namespace

void add_box(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& c,
             const std::array<Eigen::Vector3d, 3>& a, const Eigen::Vector3d& h, const Rgba& col) {
  const Eigen::Matrix3d R = T.linear();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d u = a[static_cast<std::size_t>((axis + 1) % 3)] * h[(axis + 1) % 3];
    const Eigen::Vector3d v = a[static_cast<std::size_t>((axis + 2) % 3)] * h[(axis + 2) % 3];
    for (double sgn : {-1.0, 1.0}) {
      const Eigen::Vector3d n = a[static_cast<std::size_t>(axis)] * sgn;
      const Eigen::Vector3d fc = c + n * h[axis];
      add_quad(out, T * (fc - u - v), T * (fc + u - v), T * (fc + u + v), T * (fc - u + v), R * n, col);
    }
  }
}

void add_box(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& c,
             const Eigen::Vector3d& h, const Rgba& col) {
  add_box(out, T, c, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}, h, col);
}

void add_ground_quad(std::vector<Vertex>& out, double x0, double x1, double y0, double y1, const Rgba& col) {
  add_quad(out, {x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, Eigen::Vector3d::UnitZ(), col);
}

void add_ground_quad(std::vector<Vertex>& out, const std::array<Eigen::Vector2d, 4>& p, const Rgba& col) {
  add_quad(out, {p[0].x(), p[0].y(), 0}, {p[1].x(), p[1].y(), 0}, {p[2].x(), p[2].y(), 0},
           {p[3].x(), p[3].y(), 0}, Eigen::Vector3d::UnitZ(), col);
}

namespace {
Rgba mix(const Rgba& a, const Rgba& b, double t) {
  const float u = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return {a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]), a[3] + u * (b[3] - a[3])};
}

void add_triangle(std::vector<Vertex>& out, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                  const Eigen::Vector3d& p2, const Eigen::Vector3d& n, const Rgba& c) {
  out.push_back(make_vertex(p0, n, c));
  out.push_back(make_vertex(p1, n, c));
  out.push_back(make_vertex(p2, n, c));
}

/// Unit normal of the plane through p0 p1 p2, turned to point along `hint`.
Eigen::Vector3d normal_of(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                          const Eigen::Vector3d& hint) {
  Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
  if (n.squaredNorm() < 1e-18) return hint.normalized();
  n.normalize();
  return n.dot(hint) < 0 ? Eigen::Vector3d(-n) : n;
}

// A lamp: a quad with a zero normal, which the shader leaves unlit (it glows).
void add_lamp(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& p0,
              const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, const Rgba& c) {
  add_quad(out, T * p0, T * p1, T * p2, T * p3, Eigen::Vector3d::Zero(), c);
}

// A quad in frame T given by local corners, with its normal (local) turned along `hint`.
void add_local_quad(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& p0,
                    const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                    const Eigen::Vector3d& hint, const Rgba& c) {
  const Eigen::Vector3d n = normal_of(p0, p1, p2, hint);
  add_quad(out, T * p0, T * p1, T * p2, T * p3, T.linear() * n, c);
}
}  // namespace

void add_wheel(std::vector<Vertex>& out, const Eigen::Isometry3d& T, double r, double w, int faces, double sweep) {
  // Kept lean on purpose: llvmpipe pays per triangle, and a car has four of these.
  constexpr int kSegments = 24;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const Rgba tread{0.05f, 0.05f, 0.055f, 1.0f};
  const Rgba sidewall{0.10f, 0.10f, 0.11f, 1.0f};
  const Rgba rim{0.70f, 0.71f, 0.74f, 1.0f};
  const Rgba spoke{0.16f, 0.16f, 0.18f, 1.0f};
  const Rgba marked{1.0f, 0.42f, 0.0f, 1.0f};
  const double r_rim = 0.64 * r, hw = 0.5 * w;
  const Eigen::Matrix3d R = T.linear();
  // Motion blur: the spokes (angular width ws at mid-radius) smear over the sweep;
  // once a smear reaches the next spoke the rim reads as one grey (their coverage).
  constexpr int kSpokes = 5;
  const double b = std::clamp(sweep, -(kTwoPi - 0.05), kTwoPi - 0.05);
  const bool blur = std::abs(b) > kBlurFrom;
  const double ws = 0.30, spacing = kTwoPi / kSpokes;
  const bool uniform = blur && ws + std::abs(b) >= spacing;
  const Rgba rim_col = uniform ? mix(rim, spoke, kSpokes * ws / kTwoPi) : rim;
  auto ring = [&](int i, double rad, double y) {
    const double a = kTwoPi * i / kSegments;
    return Eigen::Vector3d(rad * std::sin(a), y, rad * std::cos(a));
  };
  auto at = [](double a, double rad, double y) { return Eigen::Vector3d(rad * std::sin(a), y, rad * std::cos(a)); };
  std::vector<double> sides;
  if (faces & 1) sides.push_back(-1.0);
  if (faces & 2) sides.push_back(1.0);
  for (int i = 0; i < kSegments; ++i) {
    const double am = kTwoPi * (i + 0.5) / kSegments;
    const Eigen::Vector3d radial(std::sin(am), 0, std::cos(am));
    // Tread: the cylinder r x w.
    add_quad(out, T * ring(i, r, -hw), T * ring(i + 1, r, -hw), T * ring(i + 1, r, hw), T * ring(i, r, hw), R * radial,
             tread);
    for (double s : sides) {
      const Eigen::Vector3d n = R * Eigen::Vector3d(0, s, 0);
      // Sidewall annulus r_rim..r, then the rim disc as a fan.
      add_quad(out, T * ring(i, r_rim, s * hw), T * ring(i + 1, r_rim, s * hw), T * ring(i + 1, r, s * hw),
               T * ring(i, r, s * hw), n, sidewall);
      out.push_back(make_vertex(T * Eigen::Vector3d(0, s * hw, 0), n, rim_col));
      out.push_back(make_vertex(T * ring(i, r_rim, s * hw), n, rim_col));
      out.push_back(make_vertex(T * ring(i + 1, r_rim, s * hw), n, rim_col));
    }
  }
  // An annular sector a0..a1 (a0 < a1), radii r0..r1, just proud of face s, with the
  // colour going from c0 at a0 to c1 at a1 (staying near the colour of the head: c1
  // when head_last, else c0).
  auto sector = [&](double s, double lift, double a0, double a1, double r0, double r1, const Rgba& c0, const Rgba& c1,
                    bool head_last) {
    const Eigen::Vector3d n = R * Eigen::Vector3d(0, s, 0);
    const double y = s * (hw + lift);
    const int steps = std::max(1, static_cast<int>(std::ceil((a1 - a0) / 0.16)));
    // Colours along the sector: from c0 to c1 on a square-root curve, so a comet's
    // bright head fades only towards its tail.
    for (int k = 0; k < steps; ++k) {
      const double u0 = double(k) / steps, u1 = double(k + 1) / steps;
      const double b0 = a0 + (a1 - a0) * u0, b1 = a0 + (a1 - a0) * u1;
      auto curve = [&](double u) { return head_last ? std::sqrt(u) : 1.0 - std::sqrt(1.0 - u); };
      const Rgba k0 = mix(c0, c1, curve(u0)), k1 = mix(c0, c1, curve(u1));
      const Vertex v00 = make_vertex(T * at(b0, r0, y), n, k0), v01 = make_vertex(T * at(b0, r1, y), n, k0),
                   v10 = make_vertex(T * at(b1, r0, y), n, k1), v11 = make_vertex(T * at(b1, r1, y), n, k1);
      out.insert(out.end(), {v00, v10, v11, v00, v11, v01});
    }
  };
  for (double s : sides) {
    const Eigen::Vector3d n = R * Eigen::Vector3d(0, s, 0);
    const Eigen::Vector3d off(0, s * (hw + 0.004), 0);
    if (!blur) {
      // Five spokes painted just proud of each visible face; spoke 0 is marked and runs
      // out over the sidewall so the wheel's angle reads from any camera.
      for (int k = 0; k < kSpokes; ++k) {
        const double a = kTwoPi * k / kSpokes;
        const Eigen::Vector3d along(std::sin(a), 0, std::cos(a)), across(std::cos(a), 0, -std::sin(a));
        const double r0 = 0.10 * r, r1 = k == 0 ? 0.93 * r : 0.62 * r;
        const Eigen::Vector3d hx = across * ((k == 0 ? 0.075 : 0.055) * r);
        add_quad(out, T * (off + along * r0 - hx), T * (off + along * r1 - hx), T * (off + along * r1 + hx),
                 T * (off + along * r0 + hx), n, k == 0 ? marked : spoke);
      }
    } else {
      // The angles the wheel passed through during the exposure lie behind the spokes:
      // local angles -b..0 (the spin transform T turns local angle a to a + spin).
      const double lo = std::min(-b, 0.0), hi = std::max(-b, 0.0);
      if (!uniform) {
        const Rgba smear = mix(rim, spoke, ws / (ws + std::abs(b)));
        for (int k = 1; k < kSpokes; ++k) {
          const double a = kTwoPi * k / kSpokes;
          sector(s, 0.003, a + lo - 0.5 * ws, a + hi + 0.5 * ws, 0.10 * r, 0.62 * r, smear, smear, true);
        }
      }
      // The marked spoke as a comet: full colour where it is now, fading to where it was
      // when the exposure began; over the rim and, outside it, over the sidewall.
      const double wm = 0.24;
      const Rgba head_rim = marked, tail_rim = mix(rim_col, marked, 0.18);
      const Rgba head_wall = marked, tail_wall = mix(sidewall, marked, 0.18);
      if (b > 0) {  // rolling forward: the head is at the high end (0)
        sector(s, 0.004, -b, 0.5 * wm, 0.10 * r, r_rim, tail_rim, head_rim, true);
        sector(s, 0.004, -b, 0.5 * wm, r_rim, 0.93 * r, tail_wall, head_wall, true);
      } else {
        sector(s, 0.004, -0.5 * wm, -b, 0.10 * r, r_rim, head_rim, tail_rim, false);
        sector(s, 0.004, -0.5 * wm, -b, r_rim, 0.93 * r, head_wall, tail_wall, false);
      }
    }
    const Eigen::Vector3d hub = off + Eigen::Vector3d(0, s * 0.002, 0);
    const double h = 0.09 * r;
    add_quad(out, T * (hub + Eigen::Vector3d(-h, 0, -h)), T * (hub + Eigen::Vector3d(h, 0, -h)),
             T * (hub + Eigen::Vector3d(h, 0, h)), T * (hub + Eigen::Vector3d(-h, 0, h)), n, spoke);
  }
}

void add_body(std::vector<Vertex>& out, const Eigen::Isometry3d& T, const BodyShape& b, const Rgba& paint, bool ghost) {
  using V3 = Eigen::Vector3d;
  const double L = b.length, W = b.width, hwid = 0.5 * W, xf = 0.5 * L, xr = -0.5 * L;
  const double zb = b.bottom, zt = std::max(b.top, b.bottom + 0.05), g = std::min(b.ground, zb);
  auto zg = [&](double frac) { return g + frac * (zt - g); };  // a height as a fraction of the car's
  const Rgba glass = ghost ? paint : Rgba{0.14f, 0.18f, 0.24f, paint[3]};
  const Rgba dark{0.05f, 0.05f, 0.06f, 1.0f};
  // The lower body's top edge, rear to front: boot, beltline under the cabin, bonnet, nose.
  std::vector<std::array<double, 2>> top;
  double xg0 = 0, xw1 = 0, xr1 = 0, xg1 = 0, zbelt = zt;
  if (b.car) {
    xg0 = xf - 0.30 * L;  // windscreen base
    xw1 = xf - 0.47 * L;  // windscreen top
    xr1 = xr + 0.30 * L;  // rear window top
    xg1 = xr + 0.15 * L;  // rear window base
    zbelt = zg(0.62);
    top = {{xr, zg(0.50)}, {xr + 0.03 * L, zg(0.61)}, {xg1, zbelt}, {xg0, zbelt}, {xf - 0.04 * L, zg(0.55)}, {xf, zg(0.46)}};
  } else {
    top = {{xr, zt}, {xf, zt}};
  }
  auto top_at = [&](double x) {
    for (std::size_t i = 1; i < top.size(); ++i)
      if (x <= top[i][0] || i + 1 == top.size()) {
        const double u = std::clamp((x - top[i - 1][0]) / std::max(1e-9, top[i][0] - top[i - 1][0]), 0.0, 1.0);
        return top[i - 1][1] + u * (top[i][1] - top[i - 1][1]);
      }
    return top.back()[1];
  };
  // The panel's lower edge: the sill, or an arch's upper arc where one is cut.
  auto bot_at = [&](double x) {
    double z = zb;
    for (const Arch& a : b.arches)
      if (std::abs(x - a.x) < a.radius) z = std::max(z, a.z + std::sqrt(a.radius * a.radius - (x - a.x) * (x - a.x)));
    return z;
  };
  std::vector<double> xs = {xr, xf};
  for (const auto& p : top) xs.push_back(p[0]);
  for (const Arch& a : b.arches)
    for (int k = 0; k <= 14; ++k) xs.push_back(a.x - a.radius * std::cos(std::numbers::pi * k / 14.0));
  std::sort(xs.begin(), xs.end());
  std::vector<double> st;
  for (double x : xs)
    if (x >= xr - 1e-9 && x <= xf + 1e-9 && (st.empty() || x - st.back() > 1e-4)) st.push_back(std::clamp(x, xr, xf));
  for (std::size_t i = 0; i + 1 < st.size(); ++i) {
    const double xa = st[i], xb = st[i + 1], xm = 0.5 * (xa + xb);
    const double ta = top_at(xa), tb = top_at(xb);
    const double ba = std::min(bot_at(xa), ta), bb = std::min(bot_at(xb), tb);
    if (ta - ba > 1e-4 || tb - bb > 1e-4) {
      for (double s : {-1.0, 1.0})
        add_local_quad(out, T, V3(xa, s * hwid, ba), V3(xb, s * hwid, bb), V3(xb, s * hwid, tb), V3(xa, s * hwid, ta),
                       V3(0, s, 0), paint);
    }
    const bool under_cabin = b.car && xm > xg1 && xm < xg0;
    if (!under_cabin)
      add_local_quad(out, T, V3(xa, -hwid, ta), V3(xb, -hwid, tb), V3(xb, hwid, tb), V3(xa, hwid, ta), V3(0, 0, 1), paint);
    const double bm = bot_at(xm);
    if (!ghost && bm > zb + 1e-4) {
      // In an arch: the wheelhouse's liner across the width, and its inner walls.
      const Arch* arch = nullptr;
      for (const Arch& a : b.arches)
        if (std::abs(xm - a.x) < a.radius) arch = &a;
      const V3 towards = arch ? V3(arch->x - xm, 0, arch->z - bm) : V3(0, 0, -1);
      add_local_quad(out, T, V3(xa, -hwid, ba), V3(xb, -hwid, bb), V3(xb, hwid, bb), V3(xa, hwid, ba), towards, dark);
      if (arch && arch->inner_y > 0)
        for (double s : {-1.0, 1.0}) {
          const double y = s * std::min(arch->inner_y, hwid);
          add_local_quad(out, T, V3(xa, y, zb), V3(xb, y, zb), V3(xb, y, bb), V3(xa, y, ba), V3(0, s, 0), dark);
        }
    }
  }
  // Front and rear faces.
  add_local_quad(out, T, V3(xf, -hwid, bot_at(xf)), V3(xf, hwid, bot_at(xf)), V3(xf, hwid, top_at(xf)),
                 V3(xf, -hwid, top_at(xf)), V3(1, 0, 0), paint);
  add_local_quad(out, T, V3(xr, -hwid, bot_at(xr)), V3(xr, hwid, bot_at(xr)), V3(xr, hwid, top_at(xr)),
                 V3(xr, -hwid, top_at(xr)), V3(-1, 0, 0), paint);
  const double lift = 0.006;  // lamps and windows sit just proud of their panels
  const Rgba tail = mix(Rgba{0.32f, 0.03f, 0.03f, 1}, Rgba{1.0f, 0.10f, 0.07f, 1}, b.brake);
  if (b.car) {
    // The cabin: windscreen, roof, rear window, and sides with two windows a side.
    const double wb = 0.46 * W, wr = 0.39 * W, zr = zt, hc = zr - zbelt;
    add_local_quad(out, T, V3(xg0, -wb, zbelt), V3(xg0, wb, zbelt), V3(xw1, wr, zr), V3(xw1, -wr, zr), V3(1, 0, 1), glass);
    add_local_quad(out, T, V3(xw1, -wr, zr), V3(xw1, wr, zr), V3(xr1, wr, zr), V3(xr1, -wr, zr), V3(0, 0, 1), paint);
    add_local_quad(out, T, V3(xr1, -wr, zr), V3(xr1, wr, zr), V3(xg1, wb, zbelt), V3(xg1, -wb, zbelt), V3(-1, 0, 1), glass);
    // A strip of paint below the windscreen and the rear window closes them to the bonnet and boot.
    for (double s : {-1.0, 1.0}) {
      add_local_quad(out, T, V3(xg1, s * wb, zbelt), V3(xg0, s * wb, zbelt), V3(xw1, s * wr, zr), V3(xr1, s * wr, zr),
                     V3(0, s, 0.3), paint);
      if (ghost) continue;
      auto edge = [&](double z, bool front) {  // the cabin's front or rear edge at height z
        const double u = (z - zbelt) / hc;
        return front ? xg0 + u * (xw1 - xg0) : xg1 + u * (xr1 - xg1);
      };
      const double z0 = zbelt + 0.10 * hc, z1 = zr - 0.10 * hc, xb = 0.5 * (xw1 + xr1) + 0.02 * L, inset = 0.05 * L;
      auto yat = [&](double z) { return s * (wb + (z - zbelt) / hc * (wr - wb) + lift); };
      // Rear door window, front door window (the B pillar between them).
      add_local_quad(out, T, V3(edge(z0, false) + inset, yat(z0), z0), V3(xb - 0.03 * L, yat(z0), z0),
                     V3(xb - 0.03 * L, yat(z1), z1), V3(edge(z1, false) + inset, yat(z1), z1), V3(0, s, 0.3), glass);
      add_local_quad(out, T, V3(xb + 0.03 * L, yat(z0), z0), V3(edge(z0, true) - inset, yat(z0), z0),
                     V3(edge(z1, true) - inset, yat(z1), z1), V3(xb + 0.03 * L, yat(z1), z1), V3(0, s, 0.3), glass);
    }
    if (ghost) return;
    // Head lamps and grille at the front; tail lamps (brake lights) at the rear and a
    // third brake light at the top of the rear window.
    const double zh0 = zg(0.33), zh1 = zg(0.42);
    for (double s : {-1.0, 1.0}) {
      add_lamp(out, T, V3(xf + lift, s * 0.30 * W, zh0), V3(xf + lift, s * 0.46 * W, zh0),
               V3(xf + lift, s * 0.46 * W, zh1), V3(xf + lift, s * 0.30 * W, zh1), Rgba{1.0f, 0.96f, 0.78f, 1});
      add_lamp(out, T, V3(xr - lift, s * 0.27 * W, zg(0.36)), V3(xr - lift, s * 0.46 * W, zg(0.36)),
               V3(xr - lift, s * 0.46 * W, zg(0.46)), V3(xr - lift, s * 0.27 * W, zg(0.46)), tail);
    }
    add_local_quad(out, T, V3(xf + lift, -0.24 * W, zg(0.22)), V3(xf + lift, 0.24 * W, zg(0.22)),
                   V3(xf + lift, 0.24 * W, zg(0.34)), V3(xf + lift, -0.24 * W, zg(0.34)), V3(1, 0, 0), dark);
    const double u0 = 0.80, u1 = 0.90;  // along the rear window, base to top
    auto rw = [&](double u, double s) { return V3(xg1 + u * (xr1 - xg1) - lift, s * 0.12 * W, zbelt + u * hc + lift); };
    add_lamp(out, T, rw(u0, -1), rw(u0, 1), rw(u1, 1), rw(u1, -1),
             mix(Rgba{0.22f, 0.05f, 0.06f, 1}, Rgba{1.0f, 0.10f, 0.07f, 1}, b.brake));
  } else if (!ghost) {
    // The rig: a head lamp at the front, a tail lamp (brake light) at the rear.
    const double h = zt - zb, z0 = zt - 0.42 * h, z1 = zt - 0.18 * h;
    add_lamp(out, T, V3(xf + lift, -0.36 * W, z0), V3(xf + lift, 0.36 * W, z0), V3(xf + lift, 0.36 * W, z1),
             V3(xf + lift, -0.36 * W, z1), Rgba{1.0f, 0.96f, 0.78f, 1});
    add_lamp(out, T, V3(xr - lift, -0.36 * W, z0), V3(xr - lift, 0.36 * W, z0), V3(xr - lift, 0.36 * W, z1),
             V3(xr - lift, -0.36 * W, z1), tail);
  }
}

void add_arrow(std::vector<Vertex>& out, const Eigen::Vector3d& from, const Eigen::Vector2d& dir, double length,
               double thickness, const Rgba& col) {
  if (!(length > 1e-3) || dir.squaredNorm() < 1e-12) return;
  const Eigen::Vector3d d(dir.x(), dir.y(), 0), side(-dir.y(), dir.x(), 0), up(0, 0, 1);
  const double head = std::min(0.45 * length, 3.2 * thickness), shaft = length - head;
  if (shaft > 1e-4)
    add_box(out, Eigen::Isometry3d::Identity(), from + d * (0.5 * shaft), {d, side, up},
            Eigen::Vector3d(0.5 * shaft, 0.5 * thickness, 0.5 * thickness), col);
  // The head: a pyramid on a base 2.4 thicknesses wide.
  const Eigen::Vector3d base = from + d * shaft, tip = from + d * length;
  const double hs = 1.2 * thickness, hz = 0.6 * thickness;
  const Eigen::Vector3d c[4] = {base - side * hs - up * hz, base + side * hs - up * hz, base + side * hs + up * hz,
                                base - side * hs + up * hz};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& a = c[k];
    const Eigen::Vector3d& e = c[(k + 1) % 4];
    add_triangle(out, a, e, tip, normal_of(a, e, tip, 0.5 * (a + e) - base), col);
  }
  add_quad(out, c[0], c[1], c[2], c[3], -d, col);
}

void add_ring(std::vector<Vertex>& out, const Eigen::Vector3d& c, double r, double w, const Rgba& col, int segments) {
  if (!(r > 0)) return;
  const double r0 = std::max(0.0, r - 0.5 * w), r1 = r + 0.5 * w;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / segments, a1 = 2.0 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d u0(std::cos(a0), std::sin(a0), 0), u1(std::cos(a1), std::sin(a1), 0);
    add_quad(out, c + u0 * r0, c + u1 * r0, c + u1 * r1, c + u0 * r1, Eigen::Vector3d::UnitZ(), col);
  }
}

}  // namespace tl::render::detail
