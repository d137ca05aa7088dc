// Random packing on a jittered cubic lattice: non-overlapping by construction, reproducible from
// the seed, up to a solid fraction of about 0.45. Under gravity the lowest sites are filled first
// so that settling is short.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "dem/core/particle_init.h"
#include "dem/core/poured_packing.h"
#include "dem/scene/cavity_geometry.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/value_range.h"

namespace pdsim {
namespace {

constexpr double kSpacing = 2.1;  // lattice spacing in largest radii: leaves room to jitter
// Every site of the box is made and sorted before the lowest are taken: 2e7 sites are 0.8 GB
// and a few seconds. A box ~270 spacings wide holds that many, far more than a damper's grains.
constexpr double kMaxLatticeSites = 2e7;
// An upper estimate of the CPU backend's state per particle (kinematics, mass, 16 slots of
// contact history, neighbour list and grid share): about 0.8 KB counted, 1 KB with the rest.
constexpr double kBytesPerParticle = 1024;

struct Site {
  V3d p;
  double height;
  double key;
};

double set_max_radius(const ParticleSet& s) { return s.radius() > 0 ? s.radius() : s.radius_max(); }

// Lattice points along one axis of [lo, hi] with a radius' clearance to both ends.
double sites_along(double lo, double hi, double r, double s) {
  const double span = hi - lo - 2 * r;
  return span < 0 ? 0 : std::floor(span / s) + 1;
}

std::vector<Site> lattice_sites(const ParticleSet& set, const std::string& field,
                                const CavitySet& cavities, int cavity, const V3d& down,
                                std::mt19937_64& rng) {
  const double r = set_max_radius(set), s = kSpacing * r;
  V3d lo = cavities.cavities[cavity].lo, hi = cavities.cavities[cavity].hi;
  if (set.packing().has_region_min()) lo = to_v3(set.packing().region_min());
  if (set.packing().has_region_max()) hi = to_v3(set.packing().region_max());
  const double planned =
      sites_along(lo.x, hi.x, r, s) * sites_along(lo.y, hi.y, r, s) * sites_along(lo.z, hi.z, r, s);
  if (planned > kMaxLatticeSites)
    throw SceneError("field `" + field + ".packing`: the packing lattice (spacing 2.1 radii = " +
                     number_text(s) + " m) over the " + (set.packing().has_region_min() ? "region" : "cavity") +
                     " `" + set.cavity() + "` would have " + rounded_text(planned) +
                     " sites, more than the packer's limit of " + number_text(kMaxLatticeSites) +
                     "; give packing { region_min { ... } region_max { ... } } around where the particles "
                     "go, use larger particles, or place them explicitly");
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Site> sites;
  for (double z = lo.z + r; z <= hi.z - r + 1e-12; z += s)
    for (double y = lo.y + r; y <= hi.y - r + 1e-12; y += s)
      for (double x = lo.x + r; x <= hi.x - r + 1e-12; x += s) {
        const V3d p{x, y, z};
        if (cavities.clearance(cavity, p) < r * 1.0001) continue;
        sites.push_back({p, dot(p, down), u(rng)});
      }
  const bool layered = norm(down) > 0;
  std::sort(sites.begin(), sites.end(), [layered](const Site& a, const Site& b) {
    if (layered && std::fabs(a.height - b.height) > 1e-9) return a.height > b.height;
    return a.key < b.key;
  });
  return sites;
}

// The particles a set asks for (a fill fraction's, from the mean radius), before placing any.
double planned_count(const ParticleSet& set, double cavity_volume_estimate) {
  if (set.explicit__size() > 0) return set.explicit__size();
  if (set.amount_case() == ParticleSet::kCount) return set.count();
  const double r = set.radius() > 0 ? set.radius() : 0.5 * (set.radius_min() + set.radius_max());
  return std::floor(set.fill_fraction() * cavity_volume_estimate / (4.0 / 3.0 * M_PI * r * r * r));
}

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

// Refuses before allocating a scene whose particles would not fit this machine's memory.
void check_particle_memory(const Scene& scene, const CavitySet& cavities) {
  double total = 0, largest = 0;
  int largest_set = 0;
  for (int s = 0; s < scene.particles_size(); ++s) {
    const ParticleSet& set = scene.particles(s);
    const int cavity = cavities.index(set.cavity());
    const double n = planned_count(set, cavity_volume(cavities.cavities[cavity].shape));
    total += n;
    if (n > largest) largest = n, largest_set = s;
  }
  const double need = total * kBytesPerParticle, have = physical_memory_bytes();
  if (need <= have && total <= 4294967295.0) return;
  throw SceneError("field `particles[" + std::to_string(largest_set) + "]`: the scene's " +
                   rounded_text(total) + " particles (" + rounded_text(largest) + " in this set) need " +
                   rounded_text(need / 1e9) + " GB (about 1 KB a particle), more than this machine's " +
                   rounded_text(have / 1e9) +
                   " GB; use fewer particles (a smaller count or fill_fraction, or larger particles)");
}

void place_random(const Scene& scene, int set_index, const CavitySet& cavities, int cavity,
                  int material, std::vector<ParticleInit>* out) {
  const ParticleSet& set = scene.particles(set_index);
  const std::string field = "particles[" + std::to_string(set_index) + "]";
  if (!cavities.cavities[cavity].bounded &&
      !(set.packing().has_region_min() && set.packing().has_region_max()))
    throw SceneError("field `" + field + ".packing`: a random packing in the half-space cavity `" +
                     set.cavity() + "` needs packing.region_min and region_max (the box to fill)");
  std::mt19937_64 rng(set.packing().seed());
  const V3d g = to_v3(scene.gravity());
  const V3d down = norm(g) > 0 ? unit(g) : V3d{};
  const std::vector<Site> sites = lattice_sites(set, field, cavities, cavity, down, rng);
  const auto count =
      static_cast<uint32_t>(planned_count(set, cavity_volume(cavities.cavities[cavity].shape)));
  if (sites.size() < count)
    throw SceneError("field `" + field + ".count`: only " + std::to_string(sites.size()) + " of " +
                     std::to_string(count) + " particles fit in cavity `" + set.cavity() +
                     "` (lattice packing, spacing 2.1 radii); use fewer or smaller particles, a "
                     "larger cavity, or place them explicitly");
  std::uniform_real_distribution<double> u(-1, 1);
  const double r_max = set_max_radius(set);
  const double jitter = 0.5 * (kSpacing - 2) * r_max * 0.99;
  for (uint32_t i = 0; i < count; ++i) {
    ParticleInit p;
    p.radius = set.radius() > 0 ? set.radius()
                                : set.radius_min() + (set.radius_max() - set.radius_min()) * 0.5 * (u(rng) + 1);
    const V3d jittered = sites[i].p + V3d{u(rng), u(rng), u(rng)} * jitter;
    p.position = cavities.clearance(cavity, jittered) >= p.radius ? jittered : sites[i].p;
    p.material = material;
    p.cavity = cavity;
    p.set = set_index;
    out->push_back(p);
  }
}

void place_explicit(const ParticleSet& set, int set_index, int cavity, int material,
                    std::vector<ParticleInit>* out) {
  for (const ExplicitParticle& e : set.explicit_()) {
    ParticleInit p;
    p.position = to_v3(e.position());
    p.velocity = to_v3(e.velocity());
    p.spin = to_v3(e.angular_velocity());
    p.radius = e.radius() > 0 ? e.radius() : set.radius();
    p.material = material;
    p.cavity = cavity;
    p.set = set_index;
    p.probe = e.probe();
    out->push_back(p);
  }
}

}  // namespace

std::vector<ParticleInit> place_particles(const Scene& scene, const CavitySet& cavities,
                                          const ContactTable& table) {
  check_particle_memory(scene, cavities);
  std::vector<ParticleInit> out;
  for (int s = 0; s < scene.particles_size(); ++s) {
    const ParticleSet& set = scene.particles(s);
    const int cavity = cavities.index(set.cavity());
    const int material = table.index(set.material());
    const size_t first = out.size();
    if (set.explicit__size() > 0)
      place_explicit(set, s, cavity, material, &out);
    else if (set.packing().has_poured())
      place_poured(
          scene, s, cavities, cavity, material,
          static_cast<uint32_t>(planned_count(set, cavity_volume(cavities.cavities[cavity].shape))),
          &out);
    else
      place_random(scene, s, cavities, cavity, material, &out);
    for (uint32_t probe : set.probes())
      if (first + probe < out.size()) out[first + probe].probe = true;
  }
  return out;
}

}  // namespace pdsim
