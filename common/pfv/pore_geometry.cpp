#include "pfv/pore_geometry.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace gouge::pfv {

double upper_atan2(double y, double x) {
  // Cephes' atan (S. L. Moshier): reduction of the ratio to [0, tan(pi/8)] and
  // the degree 4/5 rational approximant x + x^3 P(x^2) / Q(x^2) there.
  using namespace cephes_atan;
  const double ax = std::abs(x);
  const bool steep = y > ax; // the angle to the x axis is above pi/4: take its complement
  const double num = steep ? ax : y, den = steep ? y : ax;
  if (!(den > 0)) return den == 0 ? (x < 0 ? kPi : 0.0) : den + num; // NaN stays NaN
  // t = num / den in [0, 1]; above tan(pi/8), atan t = pi/4 + atan((t - 1) / (t + 1)),
  // the reduced ratio taken in one division.
  const bool upper = num > kTanPi8 * den;
  const double t = upper ? (num - den) / (num + den) : num / den;
  const double z = t * t;
  const double p = (((kP[0] * z + kP[1]) * z + kP[2]) * z + kP[3]) * z + kP[4];
  const double q = ((((z + kQ[0]) * z + kQ[1]) * z + kQ[2]) * z + kQ[3]) * z + kQ[4];
  double a = t + t * z * p / q;
  if (upper) a += 0.25 * kPi;
  if (steep) a = 0.5 * kPi - a;
  return x < 0 ? kPi - a : a;
}

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double nu = u.norm(), nv = v.norm(), nw = w.norm();
  const double triple = std::abs(u.dot(v.cross(w)));
  const double denom = nu * nv * nw + u.dot(v) * nw + u.dot(w) * nv + v.dot(w) * nu;
  // The two-argument form keeps the branch right for solid angles above pi
  // (denominator < 0).
  return 2 * upper_atan2(triple, denom);
}

double angle_between(const Vec3& u, const Vec3& v) {
  return upper_atan2(u.cross(v).norm(), u.dot(v));
}

namespace {

/// Height of y above plate k (positive inside the sample).
double height(const MeshFrame& f, int plate, double y) {
  return plate == kBottom ? y - f.plate_y[kBottom] : f.plate_y[kTop] - y;
}

struct Split {
  int plates = 0;
  int plate = -1;            ///< the (first) plate vertex's plate
  std::array<int, 4> real{}; ///< local indices of the particle vertices
  int reals = 0;
};

Split split(const std::array<MeshVertex, 4>& cell) {
  Split s;
  for (int i = 0; i < 4; ++i) {
    if (cell[i].is_plate()) {
      if (s.plates++ == 0) s.plate = cell[i].plate();
    } else {
      s.real[s.reals++] = i;
    }
  }
  return s;
}

double radius(const MeshFrame& f, const MeshVertex& v) {
  return f.radius[v.particle];
}

} // namespace

double region_volume(const MeshFrame& f, const std::array<MeshVertex, 4>& cell) {
  const Split s = split(cell);
  if (s.plates == 0) {
    const Vec3 a = f.vertex_position(cell[0]);
    return (f.vertex_position(cell[1]) - a)
               .dot((f.vertex_position(cell[2]) - a).cross(f.vertex_position(cell[3]) - a)) /
           6.0;
  }
  if (s.plates == 1) {
    const Vec3 a = f.vertex_position(cell[s.real[0]]);
    const Vec3 b = f.vertex_position(cell[s.real[1]]);
    const Vec3 c = f.vertex_position(cell[s.real[2]]);
    const double area_xz = 0.5 * std::abs((b - a).cross(c - a).y());
    const double h = std::max(0.0, height(f, s.plate, a.y())) +
                     std::max(0.0, height(f, s.plate, b.y())) +
                     std::max(0.0, height(f, s.plate, c.y()));
    return area_xz * h / 3.0;
  }
  return 0.0; // both plates: a flat cell between two spheres spanning the layer
}

double plate_face_area(const MeshFrame& f, const std::array<MeshVertex, 4>& cell) {
  const Split s = split(cell);
  if (s.plates != 1) return 0.0;
  const Vec3 a = f.vertex_position(cell[s.real[0]]);
  const Vec3 b = f.vertex_position(cell[s.real[1]]);
  const Vec3 c = f.vertex_position(cell[s.real[2]]);
  return 0.5 * std::abs((b - a).cross(c - a).y());
}

CellVolume cell_volume(const MeshFrame& f, const std::array<MeshVertex, 4>& cell,
                       double min_fluid_fraction) {
  const Split s = split(cell);
  CellVolume v;
  double solid = 0;
  if (s.plates == 0) {
    // The four vertex solid angles share the six edges and the triple product
    // (Van Oosterom & Strackee at each vertex, edges oriented away from it).
    const Vec3 x0 = f.vertex_position(cell[0]);
    const Vec3 e01 = f.vertex_position(cell[1]) - x0, e02 = f.vertex_position(cell[2]) - x0,
               e03 = f.vertex_position(cell[3]) - x0;
    const Vec3 e12 = e02 - e01, e13 = e03 - e01, e23 = e03 - e02;
    const double l01 = e01.norm(), l02 = e02.norm(), l03 = e03.norm(), l12 = e12.norm(),
                 l13 = e13.norm(), l23 = e23.norm();
    const double six_v = e01.dot(e02.cross(e03));
    const double triple = std::abs(six_v);
    v.signed_region = six_v / 6.0;
    v.region = triple / 6.0;
    const double d01_02 = e01.dot(e02), d01_03 = e01.dot(e03), d02_03 = e02.dot(e03);
    const double d01_12 = e01.dot(e12), d01_13 = e01.dot(e13), d12_13 = e12.dot(e13);
    const double d02_12 = e02.dot(e12), d02_23 = e02.dot(e23), d12_23 = e12.dot(e23);
    const double d03_13 = e03.dot(e13), d03_23 = e03.dot(e23), d13_23 = e13.dot(e23);
    const double denom[4] = {l01 * l02 * l03 + d01_02 * l03 + d01_03 * l02 + d02_03 * l01,
                             l01 * l12 * l13 - d01_12 * l13 - d01_13 * l12 + d12_13 * l01,
                             l02 * l12 * l23 + d02_12 * l23 - d02_23 * l12 - d12_23 * l02,
                             l03 * l13 * l23 + d03_13 * l23 + d03_23 * l13 + d13_23 * l03};
    for (int i = 0; i < 4; ++i) {
      const double r = radius(f, cell[i]);
      solid += r * r * r * 2 * upper_atan2(triple, denom[i]) / 3.0;
    }
  } else if (s.plates == 1) {
    v.region = v.signed_region = region_volume(f, cell);
    const Vec3 down = -plate_inward(s.plate);
    std::array<Vec3, 3> x;
    for (int i = 0; i < 3; ++i)
      x[i] = f.vertex_position(cell[s.real[i]]);
    for (int i = 0; i < 3; ++i) {
      const double r = radius(f, cell[s.real[i]]);
      // The prism's corner at a sphere: its two facet edges and the way down to the plate.
      solid += r * r * r * solid_angle(x[i], x[(i + 1) % 3], x[(i + 2) % 3], x[i] + down) / 3.0;
    }
  }
  v.fluid = std::max(v.region - solid, min_fluid_fraction * v.region);
  return v;
}

Vec3 power_centre(const MeshFrame& f, const std::array<MeshVertex, 4>& cell) {
  const Split s = split(cell);
  if (s.plates == 0) {
    const Vec3 x0 = f.vertex_position(cell[0]);
    const double w0 = radius(f, cell[0]) * radius(f, cell[0]);
    Eigen::Matrix3d m;
    Vec3 rhs;
    double scale = 0;
    for (int k = 1; k < 4; ++k) {
      const Vec3 d = f.vertex_position(cell[k]) - x0;
      const double r = radius(f, cell[k]);
      m.row(k - 1) = d.transpose();
      rhs[k - 1] = 0.5 * (d.squaredNorm() - (r * r - w0));
      scale = std::max(scale, d.squaredNorm());
    }
    const double det = m.determinant();
    if (std::abs(det) > 1e-12 * scale * std::sqrt(scale)) return x0 + m.inverse() * rhs;
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k)
      c += f.vertex_position(cell[k]);
    return 0.25 * c;
  }
  if (s.plates == 1) {
    // On the plate plane, equal power to the three spheres: two linear equations in (x, z).
    const double yp = f.plate_y[s.plate];
    const Vec3 a = f.vertex_position(cell[s.real[0]]);
    const double wa = radius(f, cell[s.real[0]]) * radius(f, cell[s.real[0]]);
    Eigen::Matrix2d m;
    Eigen::Vector2d rhs;
    double scale = 0;
    for (int k = 1; k < 3; ++k) {
      const Vec3 d = f.vertex_position(cell[s.real[k]]) - a;
      const double r = radius(f, cell[s.real[k]]);
      m(k - 1, 0) = d.x();
      m(k - 1, 1) = d.z();
      rhs[k - 1] = 0.5 * (d.squaredNorm() - (r * r - wa)) - d.y() * (yp - a.y());
      scale = std::max(scale, d.x() * d.x() + d.z() * d.z());
    }
    const double det = m.determinant();
    if (std::abs(det) > 1e-12 * scale) {
      const Eigen::Vector2d c = m.inverse() * rhs;
      return Vec3(a.x() + c.x(), yp, a.z() + c.y());
    }
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      c += f.vertex_position(cell[s.real[k]]);
    c /= 3.0;
    c.y() = yp;
    return c;
  }
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < s.reals; ++k)
    c += f.vertex_position(cell[s.real[k]]);
  c /= std::max(1, s.reals);
  c.y() = 0.5 * (f.plate_y[kBottom] + f.plate_y[kTop]);
  return c;
}

ThroatGeometry throat_geometry(const MeshFrame& f, const std::array<MeshVertex, 4>& cell, int j,
                               const Vec3& centre, const Vec3& neighbour_centre,
                               double min_fluid_fraction) {
  ThroatGeometry t;
  std::array<MeshVertex, 3> fv;
  int plates = 0, plate = -1;
  for (int k = 0; k < 3; ++k) {
    fv[k] = cell[kFacetVertex[j][k]];
    t.particle[k] = fv[k].is_plate() ? -1 : fv[k].particle;
    if (fv[k].is_plate()) {
      ++plates;
      plate = fv[k].plate();
    }
  }
  if (plates >= 2) return t; // a segment from plate to plate: no area

  const MeshVertex& opposite = cell[j];
  // The facet's spheres, with real[] the local facet slots of the particle vertices.
  std::array<int, 3> real{};
  int reals = 0;
  for (int k = 0; k < 3; ++k)
    if (!fv[k].is_plate()) real[reals++] = k;
  std::array<Vec3, 3> x;
  for (int k = 0; k < 3; ++k)
    if (!fv[k].is_plate()) x[k] = f.vertex_position(fv[k]);

  Vec3 area_vector;
  Vec3 down = Vec3::Zero();
  if (plates == 0) {
    area_vector = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]);
  } else {
    // Vertical quad from the two spheres down to the plate (YADE's single fictitious facet).
    down = -plate_inward(plate);
    const Vec3& a = x[real[0]];
    const Vec3& b = x[real[1]];
    const double mean_h =
        0.5 * (std::max(0.0, height(f, plate, a.y())) + std::max(0.0, height(f, plate, b.y())));
    area_vector = (mean_h * down).cross(b - a);
  }
  t.area = area_vector.norm();
  if (t.area <= 0) return t;
  Vec3 n = area_vector / t.area;
  const Vec3 on_facet = x[real[0]];
  const bool flip = opposite.is_plate() ? n.dot(plate_inward(opposite.plate())) < 0
                                        : n.dot(f.vertex_position(opposite) - on_facet) > 0;
  if (flip) n = -n;
  t.normal = n;

  // Sphere sections in the facet plane: circular sectors of the facet's angle at each sphere.
  double sections = 0;
  for (int q = 0; q < reals; ++q) {
    const int k = real[q];
    double theta;
    if (plates == 0) {
      theta = angle_between(x[(k + 1) % 3] - x[k], x[(k + 2) % 3] - x[k]);
    } else {
      theta = angle_between(x[real[1 - q]] - x[k], down);
    }
    const double r = f.radius[fv[k].particle];
    t.section[k] = 0.5 * r * r * theta;
    sections += t.section[k];
  }
  t.fluid_area = std::max(t.area - sections, min_fluid_fraction * t.area);

  // Throat region: the bipyramid on the facet with the two power centres as apices.
  double mean_r = 0;
  for (int q = 0; q < reals; ++q)
    mean_r += f.radius[fv[real[q]].particle];
  mean_r /= reals;
  const double min_length = kMinThroatLengthRatio * mean_r;
  Vec3 p1 = centre, p2 = neighbour_centre;
  t.length = std::abs((p2 - p1).dot(n));
  if (t.length < min_length) {
    const Vec3 mid = 0.5 * (p1 + p2);
    p1 = mid - 0.5 * min_length * n;
    p2 = mid + 0.5 * min_length * n;
    t.length = min_length;
  }
  const double v_total = t.area * t.length / 3.0;
  double v_solid = 0, s_solid = 0;
  std::array<double, 3> surf{};
  for (int q = 0; q < reals; ++q) {
    const int k = real[q];
    double omega;
    if (plates == 0) {
      omega = solid_angle(x[k], x[(k + 1) % 3], p1, p2) + solid_angle(x[k], x[(k + 2) % 3], p1, p2);
    } else {
      omega = solid_angle(x[k], x[real[1 - q]], p1, p2) + solid_angle(x[k], x[k] + down, p1, p2);
    }
    const double r = f.radius[fv[k].particle];
    surf[k] = r * r * omega;
    s_solid += surf[k];
    v_solid += r * surf[k] / 3.0;
  }
  t.pore_volume = v_total - v_solid;
  t.solid_surface = s_solid;
  if (s_solid > 0) {
    t.hydraulic_radius = std::max(t.pore_volume, min_fluid_fraction * v_total) / s_solid;
    for (int k = 0; k < 3; ++k)
      t.solid_share[k] = surf[k] / s_solid;
  }
  return t;
}

} // namespace gouge::pfv
