#include "dem/app/vtk_writer.h"

#include <cmath>
#include <vector>

#include "files/atomic_file.h"

namespace pdsim {

namespace {

struct Mesh {
  std::vector<V3d> points;
  std::vector<std::vector<int>> polys;
};

// Any vector perpendicular to a, for building a frame around an axis.
V3d perpendicular(const V3d& a) {
  const V3d t = std::fabs(a.x) < 0.9 ? V3d{1, 0, 0} : V3d{0, 1, 0};
  return unit(cross(a, t));
}

void add_ring_mesh(Mesh* m, const V3d& c, const V3d& axis, double radius, double half, int k) {
  const V3d u = perpendicular(axis), v = cross(axis, u);
  const int base = static_cast<int>(m->points.size());
  for (int side = -1; side <= 1; side += 2)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * M_PI * i / k;
      m->points.push_back(c + axis * (side * half) + (u * std::cos(a) + v * std::sin(a)) * radius);
    }
  for (int i = 0; i < k; ++i)
    m->polys.push_back({base + i, base + (i + 1) % k, base + k + (i + 1) % k, base + k + i});
  std::vector<int> bottom, top;
  for (int i = 0; i < k; ++i) { bottom.push_back(base + i); top.push_back(base + k + i); }
  m->polys.push_back(bottom);
  m->polys.push_back(top);
}

void add_cavity_mesh(Mesh* m, const CavitySet& set, const CavityModel& c) {
  const WallSurface<double>& first = set.surfaces[c.first_surface];
  if (first.kind == SurfaceKind::kCylinderInside) {
    const WallSurface<double>& cap = set.surfaces[c.first_surface + 1];
    const double half = std::fabs(dot(first.origin - cap.origin, first.direction));
    add_ring_mesh(m, first.origin, first.direction, first.radius, half, 48);
  } else if (first.kind == SurfaceKind::kSphereInside) {
    for (int ring = 0; ring < 3; ++ring) {  // three great circles: enough to see the cavity
      const V3d axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      add_ring_mesh(m, first.origin, axes[ring], first.radius, 0.0, 48);
    }
  } else {
    // A box or a plane: draw the bounding box (a plane as a square around its point).
    V3d lo = c.lo, hi = c.hi;
    if (!c.bounded) {
      const V3d u = perpendicular(first.direction) * 0.05, v = cross(first.direction, u);
      const int base = static_cast<int>(m->points.size());
      for (const V3d& p : {first.origin - u - v, first.origin + u - v, first.origin + u + v, first.origin - u + v})
        m->points.push_back(p);
      m->polys.push_back({base, base + 1, base + 2, base + 3});
      return;
    }
    const int base = static_cast<int>(m->points.size());
    for (int i = 0; i < 8; ++i)
      m->points.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    for (const auto& f : faces) m->polys.push_back({base + f[0], base + f[1], base + f[2], base + f[3]});
  }
}

void write_particles(std::ostream& out, const ParticleSnapshot& s, double t) {
  const size_t n = s.position.size();
  out << "# vtk DataFile Version 3.0\npdsim particles t=" << t << "\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << n << " double\n";
  for (const V3d& p : s.position) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (double r : s.radius) out << r << '\n';
  out << "VECTORS velocity double\n";
  for (const V3d& v : s.velocity) out << v.x << ' ' << v.y << ' ' << v.z << '\n';
}

void write_mesh(std::ostream& out, const Mesh& mesh) {
  out << "# vtk DataFile Version 3.0\npdsim cavities (body frame)\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << mesh.points.size() << " double\n";
  for (const V3d& p : mesh.points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  size_t total = 0;
  for (const auto& p : mesh.polys) total += p.size() + 1;
  out << "POLYGONS " << mesh.polys.size() << ' ' << total << '\n';
  for (const auto& p : mesh.polys) {
    out << p.size();
    for (int i : p) out << ' ' << i;
    out << '\n';
  }
}

}  // namespace

// Each file whole or absent (files/atomic_file.h): a full disk leaves no empty snapshot.
void write_particles_vtk(const std::string& path, const ParticleSnapshot& s, double t) {
  write_file_atomically(path, [&](std::ostream& out) { write_particles(out, s, t); });
}

void write_cavities_vtk(const std::string& path, const SceneSetup& setup) {
  Mesh mesh;
  for (const CavityModel& c : setup.cavities.cavities) add_cavity_mesh(&mesh, setup.cavities, c);
  write_file_atomically(path, [&](std::ostream& out) { write_mesh(out, mesh); });
}

}  // namespace pdsim
