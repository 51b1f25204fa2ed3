#include "slice_figures.hpp"

#include "dem/analysis_contacts.hpp"
#include "io/figure_axes.hpp"
#include "io/figure_colormap.hpp"
#include "io/png_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gouge::post {

using namespace figure;

namespace {

constexpr double kMm = 1e3; // figures are in mm

struct Frame {
  Canvas canvas;
  Axes axes;
};

/// A canvas with equal x and y scales showing the cell width and the layer with its plates.
Frame make_frame(const SliceView& v) {
  const Scene& s = *v.scene;
  const double lx = s.cell.size.x() * kMm;
  const double yb = s.plates[kBottom].position.y() * kMm, yt = s.plates[kTop].position.y() * kMm;
  const double pad = 0.04 * (yt - yb);
  const int left = 130, right = 250, top = 110, bottom = 90;
  double plot_w = 800, plot_h = plot_w * (yt - yb + 2 * pad) / lx;
  if (plot_h > 1400) { // a tall layer: fit the height instead
    plot_w *= 1400 / plot_h;
    plot_h = 1400;
  }
  Canvas c(left + int(plot_w) + right, top + int(plot_h) + bottom);
  Axes ax(left, top, left + plot_w, top + plot_h, {0, lx}, {yb - pad, yt + pad});
  return {std::move(c), ax};
}

/// The plates as dark bands outside the layer.
void draw_plates(Frame& f, const Scene& s) {
  const double yb = s.plates[kBottom].position.y() * kMm, yt = s.plates[kTop].position.y() * kMm;
  f.axes.clip(f.canvas);
  const Color plate{0.35, 0.35, 0.38, 1};
  f.canvas.fill_rect(f.axes.left(), f.axes.py(yb), f.axes.right(), f.axes.bottom(), plate);
  f.canvas.fill_rect(f.axes.left(), f.axes.top(), f.axes.right(), f.axes.py(yt), plate);
}

/// Particles of the slice far to near, each drawn at its periodic images that show.
template <class Paint>
void for_particles(const SliceView& v, const Paint& paint) {
  const Scene& s = *v.scene;
  std::vector<std::size_t> order = v.particles;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return slice_offset(v.slice, s.particles.position[a].z(), s.cell.size.z()) <
           slice_offset(v.slice, s.particles.position[b].z(), s.cell.size.z());
  });
  const double lx = s.cell.size.x();
  for (std::size_t p : order) {
    const Vec3& x = s.particles.position[p];
    const double r = s.particles.radius[p];
    for (double shift : {-lx, 0.0, lx})
      if (x.x() + shift + r >= 0 && x.x() + shift - r <= lx) paint(p, x.x() + shift, x.y(), r);
  }
}

void finish(Frame& f, const SliceView& v, const std::string& subtitle) {
  f.canvas.reset_clip();
  f.axes.draw(f.canvas, "x [mm]", "y [mm]");
  f.canvas.text(f.axes.left(), 14, v.title, kBlack, 2);
  char b[160];
  std::snprintf(b, sizeof b, "slice |z - %.3g mm| <= %.3g mm: %zu particles, seen along z",
                v.slice.center_z * kMm, 0.5 * v.slice.thickness * kMm, v.particles.size());
  const Color grey{0.25, 0.25, 0.25, 1};
  f.canvas.text(f.axes.left(), 40, b, grey, 2);
  f.canvas.text(f.axes.left(), 64, subtitle, grey, 2);
}

} // namespace

void write_rotation_figure(const std::string& path, const SliceView& v, double limit) {
  Frame f = make_frame(v);
  draw_plates(f, *v.scene);
  f.axes.clip(f.canvas);
  const double scale = f.axes.x_scale() * kMm;
  const Particles& ps = v.scene->particles;
  for_particles(v, [&](std::size_t p, double x, double y, double r) {
    const Color fill = ps.is_free(p) ? diverging(ps.rotation[p].z() / limit) : kGrey;
    f.canvas.fill_circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, fill);
    f.canvas.circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, 0.8, {0, 0, 0, 0.45});
  });
  draw_colorbar(
      f.canvas, f.axes.right() + 70, f.axes.top() + 60, f.axes.right() + 100, f.axes.bottom() - 20,
      {-limit, limit}, [&](double t) { return diverging(t / limit); }, "rot. z [rad]");
  finish(f, v, "colour: accumulated rotation about z (glued to a plate: grey)");
  write_png(path, f.canvas);
}

void write_force_figure(const std::string& path, const SliceView& v,
                        const std::vector<std::size_t>& contacts, const ForceRange& range) {
  Frame f = make_frame(v);
  draw_plates(f, *v.scene);
  f.axes.clip(f.canvas);
  const Scene& s = *v.scene;
  const double scale = f.axes.x_scale() * kMm;
  for_particles(v, [&](std::size_t p, double x, double y, double r) {
    f.canvas.fill_circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, {0.93, 0.93, 0.93, 1});
    f.canvas.circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, 0.6, {0, 0, 0, 0.25});
  });
  std::vector<std::size_t> order = contacts;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return s.contacts[a].normal_force < s.contacts[b].normal_force;
  });
  const double lx = s.cell.size.x();
  for (std::size_t k : order) {
    const Contact& c = s.contacts[k];
    const Branch b = contact_branch(s, c);
    const double t = range.normalise(c.normal_force);
    for (double shift : {-lx, 0.0, lx}) {
      const double xa = b.from.x() + shift, xb = b.to.x() + shift;
      if (std::max(xa, xb) < 0 || std::min(xa, xb) > lx) continue;
      f.canvas.line(f.axes.px(xa * kMm), f.axes.py(b.from.y() * kMm), f.axes.px(xb * kMm),
                    f.axes.py(b.to.y() * kMm), 0.6 + 6.0 * t, sequential(t));
    }
  }
  draw_colorbar(
      f.canvas, f.axes.right() + 70, f.axes.top() + 60, f.axes.right() + 100, f.axes.bottom() - 20,
      {0, 1}, [](double t) { return sequential(t); }, "F_n norm.");
  char b[160];
  std::snprintf(b, sizeof b, "%zu contacts; F_n normalised over [%.3g, %.3g] N, all stages",
                contacts.size(), range.empty() ? 0.0 : range.min, range.empty() ? 0.0 : range.max);
  finish(f, v, b);
  write_png(path, f.canvas);
}

void write_sliding_figure(const std::string& path, const SliceView& v,
                          const std::vector<std::size_t>& sliding, double exclusion) {
  Frame f = make_frame(v);
  draw_plates(f, *v.scene);
  f.axes.clip(f.canvas);
  const Scene& s = *v.scene;
  const double scale = f.axes.x_scale() * kMm;
  const double yb = s.plates[kBottom].position.y(), yt = s.plates[kTop].position.y();
  for_particles(v, [&](std::size_t p, double x, double y, double r) {
    f.canvas.fill_circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, {0.9, 0.9, 0.9, 1});
    f.canvas.circle(f.axes.px(x * kMm), f.axes.py(y * kMm), r * scale, 0.6, {0, 0, 0, 0.25});
  });
  // The bands next to the plates where sliding contacts are left out (SI §2.4).
  const Color band{0.55, 0.7, 0.95, 0.35};
  f.canvas.fill_rect(f.axes.left(), f.axes.py(yb * kMm), f.axes.right(),
                     f.axes.py((yb + exclusion) * kMm), band);
  f.canvas.fill_rect(f.axes.left(), f.axes.py((yt - exclusion) * kMm), f.axes.right(),
                     f.axes.py(yt * kMm), band);
  for (std::size_t k : sliding) {
    const Vec3 m = contact_midpoint(s, s.contacts[k]);
    f.canvas.fill_circle(f.axes.px(m.x() * kMm), f.axes.py(m.y() * kMm), 4.5,
                         {0.75, 0.05, 0.05, 1});
  }
  char b[160];
  std::snprintf(b, sizeof b, "%zu sliding contacts (red); blue bands (%.3g mm) left out",
                sliding.size(), exclusion * kMm);
  finish(f, v, b);
  write_png(path, f.canvas);
}

} // namespace gouge::post
