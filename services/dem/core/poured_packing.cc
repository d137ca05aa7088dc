#include "dem/core/poured_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

constexpr double kTouch = 1e-4;      // gap (in radii) below which two surfaces touch
constexpr double kAtRest = 1e-9;     // |projected descent| below which a grain is at rest
constexpr int kMaxMoves = 20000;     // falls and rolls per grain (a grain that has not come to
                                     // rest by then stays where it is: still non-overlapping)
constexpr int kMaxStartTries = 400;  // random start places tried before the bed counts as full
constexpr int kResolveSweeps = 12;
constexpr double kSmallestRoll =
    1e-4;  // in radii: a roll that must be shorter to lower the grain ends it

struct Obstacle {
  V3d normal;  // unit, from the obstacle towards the grain
  double gap;  // m, surface to surface (negative: overlap)
};

// The first t >= 0 at which |q + t d| = reach, approaching from outside (+inf: no hit).
double sphere_hit(const V3d& q, const V3d& d, double reach) {
  const double b = dot(q, d), c = norm2(q) - reach * reach;
  if (b >= 0) return std::numeric_limits<double>::infinity();  // moving away (or along)
  const double disc = b * b - c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  return std::max(0.0, -b - std::sqrt(disc));
}

// The first t >= 0 at which a grain of radius r at p + t d, inside the surface, touches it.
double wall_hit(const WallSurface<double>& w, const V3d& p, const V3d& d, double r) {
  const double inf = std::numeric_limits<double>::infinity();
  const V3d q = p - w.origin;
  if (w.kind == SurfaceKind::kPlane) {
    const double approach = dot(w.direction, d);
    if (approach >= 0) return inf;
    return std::max(0.0, (dot(q, w.direction) - r) / -approach);
  }
  // Inside a cylinder (radial parts only) or a sphere: |q + t d| reaches R - r from inside.
  V3d qr = q, dr = d;
  if (w.kind == SurfaceKind::kCylinderInside) {
    qr = q - w.direction * dot(q, w.direction);
    dr = d - w.direction * dot(d, w.direction);
  }
  const double a = norm2(dr), reach = w.radius - r;
  if (a <= 0) return inf;
  const double b = dot(qr, dr), c = norm2(qr) - reach * reach;
  const double disc = b * b - a * c;
  if (disc < 0) return inf;
  return std::max(0.0, (-b + std::sqrt(disc)) / a);
}

// The grains placed so far in a uniform grid of cells of 3 largest radii, with the cavity's
// walls: every obstacle a grain of radius r at p can touch after a move of half a radius.
class Bed {
 public:
  Bed(const CavitySet& cavities, int cavity, double largest_radius)
      : cavities_(cavities), cavity_(cavity), cell_(3 * largest_radius), r_max_(largest_radius) {
    const CavityModel& c = cavities.cavities[cavity];
    lo_ = c.lo;
    for (int a = 0; a < 3; ++a) {
      const double span = (a == 0 ? c.hi.x - c.lo.x : a == 1 ? c.hi.y - c.lo.y : c.hi.z - c.lo.z);
      n_[a] = std::max(1, static_cast<int>(std::ceil(span / cell_)));
    }
    cells_.resize(static_cast<size_t>(n_[0]) * n_[1] * n_[2]);
  }

  void add(const V3d& c, double r) {
    centres_.push_back(c);
    radii_.push_back(r);
    cells_[cell_of(c)].push_back(static_cast<int>(centres_.size() - 1));
  }

  // The grains whose centres lie within 3 largest radii of p (a move of up to half a radius
  // meets no other), as (centre, radius) pairs.
  void near(const V3d& p, std::vector<std::pair<V3d, double>>* out) const {
    out->clear();
    int i[3];
    index(p, i);
    for (int z = std::max(0, i[2] - 1); z <= std::min(n_[2] - 1, i[2] + 1); ++z)
      for (int y = std::max(0, i[1] - 1); y <= std::min(n_[1] - 1, i[1] + 1); ++y)
        for (int x = std::max(0, i[0] - 1); x <= std::min(n_[0] - 1, i[0] + 1); ++x)
          for (int j : cells_[(static_cast<size_t>(z) * n_[1] + y) * n_[0] + x])
            out->push_back({centres_[j], radii_[j]});
  }

  // Walls and the grains of `around` as obstacles of a grain of radius r at p.
  void obstacles(const V3d& p, double r, const std::vector<std::pair<V3d, double>>& around,
                 std::vector<Obstacle>* out) const {
    out->clear();
    const CavityModel& c = cavities_.cavities[cavity_];
    for (int s = c.first_surface; s < c.first_surface + c.surface_count; ++s) {
      Obstacle o;
      o.gap = surface_distance(cavities_.surfaces[s], p, &o.normal) - r;
      out->push_back(o);
    }
    for (const auto& [centre, radius] : around) {
      const V3d d = p - centre;
      const double dist = norm(d);
      if (dist <= 0) continue;
      out->push_back({d * (1 / dist), dist - r - radius});
    }
  }

  // How far a grain of radius r at p can move along the unit direction d before it touches a
  // wall or a grain (+infinity: nothing ahead); every grain is tested, the walls analytically.
  double ray_cast(const V3d& p, const V3d& d, double r) const {
    double t = std::numeric_limits<double>::infinity();
    const CavityModel& c = cavities_.cavities[cavity_];
    for (int s = c.first_surface; s < c.first_surface + c.surface_count; ++s)
      t = std::min(t, wall_hit(cavities_.surfaces[s], p, d, r));
    for (size_t j = 0; j < centres_.size(); ++j)
      t = std::min(t, sphere_hit(p - centres_[j], d, r + radii_[j]));
    return t;
  }

 private:
  void index(const V3d& p, int i[3]) const {
    const double q[3] = {p.x - lo_.x, p.y - lo_.y, p.z - lo_.z};
    for (int a = 0; a < 3; ++a)
      i[a] = std::clamp(static_cast<int>(std::floor(q[a] / cell_)), 0, n_[a] - 1);
  }
  size_t cell_of(const V3d& p) const {
    int i[3];
    index(p, i);
    return (static_cast<size_t>(i[2]) * n_[1] + i[1]) * n_[0] + i[0];
  }

  const CavitySet& cavities_;
  int cavity_;
  double cell_, r_max_;
  V3d lo_;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<int>> cells_;
  std::vector<V3d> centres_;
  std::vector<double> radii_;
};

double det3(const double m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// Solves G mu = b for |S| <= 3 (Cramer); false when the normals are dependent.
bool solve_small(int k, const double g[3][3], const double b[3], double mu[3]) {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, rhs[3] = {0, 0, 0};
  for (int i = 0; i < k; ++i) {
    rhs[i] = b[i];
    for (int j = 0; j < k; ++j) m[i][j] = g[i][j];
  }
  const double d = det3(m);
  if (std::fabs(d) < 1e-10) return false;
  for (int c = 0; c < 3; ++c) {
    double t[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = j == c ? rhs[i] : m[i][j];
    mu[c] = det3(t) / d;
  }
  return true;
}

// The descent a grain can take: the field direction g projected onto the cone of moves that
// leave every touching support (n . d >= 0), i.e. min |d - g| subject to those; d = g + sum mu n
// with mu >= 0 on the supports that hold. Active sets of up to three supports are tried.
V3d cone_projection(const V3d& g, const std::vector<V3d>& n) {
  const auto feasible = [&](const V3d& d) {
    for (const V3d& k : n)
      if (dot(k, d) < -1e-12) return false;
    return true;
  };
  if (feasible(g)) return g;
  const int count = static_cast<int>(n.size());
  for (int size = 1; size <= 3; ++size) {
    std::vector<int> pick(static_cast<size_t>(size));
    for (int i = 0; i < size; ++i) pick[static_cast<size_t>(i)] = i;
    while (true) {
      double gram[3][3], b[3], mu[3];
      for (int i = 0; i < size; ++i) {
        b[i] = -dot(n[pick[i]], g);
        for (int j = 0; j < size; ++j) gram[i][j] = dot(n[pick[i]], n[pick[j]]);
      }
      if (solve_small(size, gram, b, mu) &&
          std::all_of(mu, mu + size, [](double m) { return m >= -1e-12; })) {
        V3d d = g;
        for (int i = 0; i < size; ++i) d += n[pick[i]] * mu[i];
        if (size == 3) d = V3d{};  // three independent supports leave no move
        if (feasible(d)) return d;
      }
      int i = size - 1;  // next combination
      while (i >= 0 && pick[i] == count - size + i) --i;
      if (i < 0) break;
      ++pick[i];
      for (int j = i + 1; j < size; ++j) pick[j] = pick[j - 1] + 1;
    }
  }
  return {};
}

class Pourer {
 public:
  Pourer(const CavitySet& cavities, int cavity, const PourField& field, double r_max)
      : cavities_(cavities), cavity_(cavity), field_(field), bed_(cavities, cavity, r_max) {}

  Bed& bed() { return bed_; }

  // q itself, when a grain of radius r fits there.
  bool free_at(const V3d& q, double r, V3d* p) const {
    if (cavities_.clearance(cavity_, q) < r * (1 + 1e-12)) return false;
    bed_.near(q, &around_);
    bed_.obstacles(q, r, around_, &scratch_);
    for (const Obstacle& o : scratch_)
      if (o.gap < 0) return false;
    *p = q;
    return true;
  }

  // A free place on the top of the field line through q, or false.
  bool start(const V3d& q, double r, V3d* p) const {
    const CavityModel& c = cavities_.cavities[cavity_];
    V3d origin, along;
    double s_end = 0;
    if (field_.radial) {
      origin = field_.axis * dot(q, field_.axis);
      along = unit(q - origin);
      for (int k = 0; k < 8; ++k) {
        const V3d corner{k & 1 ? c.hi.x : c.lo.x, k & 2 ? c.hi.y : c.lo.y, k & 4 ? c.hi.z : c.lo.z};
        s_end = std::max(s_end, norm(corner - field_.axis * dot(corner, field_.axis)));
      }
    } else {
      along = field_.direction;
      double s_lo = 1e300, s_hi = -1e300;
      for (int k = 0; k < 8; ++k) {
        const V3d corner{k & 1 ? c.hi.x : c.lo.x, k & 2 ? c.hi.y : c.lo.y, k & 4 ? c.hi.z : c.lo.z};
        s_lo = std::min(s_lo, dot(corner - q, along));
        s_hi = std::max(s_hi, dot(corner - q, along));
      }
      origin = q + along * s_lo;
      s_end = s_hi - s_lo;
    }
    for (double s = 0; s <= s_end; s += 0.25 * r) {
      const V3d at = origin + along * s;
      if (cavities_.clearance(cavity_, at) < r * (1 + 1e-9)) continue;
      bed_.near(at, &around_);
      bed_.obstacles(at, r, around_, &scratch_);
      for (const Obstacle& o : scratch_)
        if (o.gap < 0) return false;  // the column is filled to the top here
      *p = at;
      return true;
    }
    return false;
  }

  // Falls and rolls from p to rest; the place it ends at.
  V3d settle(V3d p, double r) const {
    double h = 0.25 * r;
    std::vector<V3d> touching;
    for (int move = 0; move < kMaxMoves; ++move) {
      bed_.near(p, &around_);
      bed_.obstacles(p, r, around_, &scratch_);
      touching.clear();
      for (const Obstacle& o : scratch_)
        if (o.gap < kTouch * r) touching.push_back(o.normal);
      const V3d d = cone_projection(field_.descent(p), touching);
      if (norm(d) < kAtRest) break;
      if (touching.empty()) {  // free fall, straight along the field line, onto what is below
        const double t = bed_.ray_cast(p, field_.descent(p), r);
        if (!std::isfinite(t)) break;
        p += field_.descent(p) * t;
        continue;
      }
      V3d trial = p + d * h;
      if (!resolve(&trial, r) || field_.height(trial) > field_.height(p) - 1e-12 * r) {
        h *= 0.5;
        if (h < kSmallestRoll * r) break;  // wedged: no move lowers it any more
        continue;
      }
      p = trial;
      h = std::min(0.25 * r, 2 * h);
    }
    return p;
  }

 private:
  // Pushes p out of every overlap, deepest first; false when it does not come free.
  bool resolve(V3d* p, double r) const {
    for (int sweep = 0; sweep < kResolveSweeps; ++sweep) {
      bed_.obstacles(*p, r, around_, &scratch_);
      const Obstacle* worst = nullptr;
      for (const Obstacle& o : scratch_)  // round-off below 1e-12 r is no overlap
        if (o.gap < -1e-12 * r && (worst == nullptr || o.gap < worst->gap)) worst = &o;
      if (worst == nullptr) return true;
      *p += worst->normal * (-worst->gap);
    }
    return false;
  }

  const CavitySet& cavities_;
  int cavity_;
  PourField field_;
  Bed bed_;
  mutable std::vector<Obstacle> scratch_;
  mutable std::vector<std::pair<V3d, double>> around_;  // the grains near the moving one
};

}  // namespace

V3d PourField::descent(const V3d& p) const {
  if (!radial) return direction;
  const V3d out = p - axis * dot(p, axis);
  const double n = norm(out);
  if (n > 0) return out * (1 / n);
  // On the axis any direction across it will do; take one that is repeatable.
  return unit(std::fabs(axis.x) < 0.9 ? cross(axis, V3d{1, 0, 0}) : cross(axis, V3d{0, 1, 0}));
}

double PourField::height(const V3d& p) const {
  if (!radial) return -dot(p, direction);
  return -norm(p - axis * dot(p, axis));
}

PourResult pour_grains(const CavitySet& cavities, int cavity, const std::vector<double>& radii,
                       const PourField& field, uint64_t seed,
                       const std::vector<ParticleInit>& existing) {
  PourResult result;
  result.requested = radii.size();
  double r_max = 0;
  for (double r : radii) r_max = std::max(r_max, r);
  for (const ParticleInit& e : existing)
    if (e.cavity == cavity) r_max = std::max(r_max, e.radius);
  Pourer pourer(cavities, cavity, field, r_max);
  for (const ParticleInit& e : existing)
    if (e.cavity == cavity) pourer.bed().add(e.position, e.radius);
  const CavityModel& c = cavities.cavities[cavity];
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (double r : radii) {
    V3d p;
    bool found = false;
    for (int tries = 0; tries < kMaxStartTries && !found; ++tries) {
      const V3d q{c.lo.x + (c.hi.x - c.lo.x) * u(rng), c.lo.y + (c.hi.y - c.lo.y) * u(rng),
                  c.lo.z + (c.hi.z - c.lo.z) * u(rng)};
      found = pourer.start(q, r, &p);
    }
    // A cavity barely wider than the grain has room only near its middle, which random field
    // lines miss: the middle of its bounds is the last try.
    if (!found) found = pourer.free_at((c.lo + c.hi) * 0.5, r, &p);
    if (!found) break;
    p = pourer.settle(p, r);
    pourer.bed().add(p, r);
    result.centres.push_back(p);
  }
  return result;
}

PourField pour_field(const Scene& scene, const RandomPacking& packing) {
  PourField f;
  const PouredPacking& poured = packing.poured();
  if (poured.field_case() == PouredPacking::kSpinAxis) {
    f.radial = true;
    f.axis = unit(to_v3(poured.spin_axis()));
  } else {
    f.direction = unit(poured.field_case() == PouredPacking::kDirection ? to_v3(poured.direction())
                                                                        : to_v3(scene.gravity()));
  }
  return f;
}

void place_poured(const Scene& scene, int set_index, const CavitySet& cavities, int cavity,
                  int material, uint32_t count, std::vector<ParticleInit>* out) {
  const ParticleSet& set = scene.particles(set_index);
  std::mt19937_64 sizes(set.packing().seed() ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> radii;
  for (uint32_t i = 0; i < count; ++i)
    radii.push_back(set.radius() > 0
                        ? set.radius()
                        : set.radius_min() + (set.radius_max() - set.radius_min()) * u(sizes));
  const PourResult bed = pour_grains(cavities, cavity, radii, pour_field(scene, set.packing()),
                                     set.packing().seed(), *out);
  if (bed.centres.size() < count) {
    const std::string field =
        "particles[" + std::to_string(set_index) + "]." +
        (set.amount_case() == ParticleSet::kFillFraction ? "fill_fraction" : "count");
    throw SceneError("field `" + field + "`: only " + std::to_string(bed.centres.size()) + " of " +
                     std::to_string(count) + " grains fit in cavity `" + set.cavity() +
                     "` as a poured bed; use fewer or smaller grains, or a bigger cavity");
  }
  for (size_t i = 0; i < bed.centres.size(); ++i) {
    ParticleInit p;
    p.position = bed.centres[i];
    p.radius = radii[i];
    p.material = material;
    p.cavity = cavity;
    p.set = set_index;
    out->push_back(p);
  }
}

}  // namespace pdsim
