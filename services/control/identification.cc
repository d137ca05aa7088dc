#include "control/identification.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace pdsim {
namespace {

using Complex = std::complex<double>;

// Frequency where the magnitude crosses `level` between points a and b (linear in |H|).
double crossing(const OperatingPoint& a, const OperatingPoint& b, double level) {
  const double t = (level - a.frf_magnitude()) / (b.frf_magnitude() - a.frf_magnitude());
  return a.frequency() + t * (b.frequency() - a.frequency());
}

void half_power(std::vector<OperatingPoint> p, size_t peak, Identification* id) {
  const double level = p[peak].frf_magnitude() / std::sqrt(2.0);
  double f1 = 0, f2 = 0;
  for (size_t k = peak; k > 0 && f1 == 0; --k)
    if (p[k - 1].frf_magnitude() <= level) f1 = crossing(p[k - 1], p[k], level);
  for (size_t k = peak; k + 1 < p.size() && f2 == 0; ++k)
    if (p[k + 1].frf_magnitude() <= level) f2 = crossing(p[k], p[k + 1], level);
  if (f1 > 0 && f2 > 0) {
    id->set_half_power_damping_ratio((f2 - f1) / (2 * p[peak].frequency()));
    return;
  }
  id->set_half_power_note(std::string("the sweep does not reach peak/sqrt(2) on ") + (f1 == 0 && f2 == 0 ? "" : "the ") +
                          (f1 == 0 && f2 == 0 ? "either side" : f1 == 0 ? "low side" : "high side") +
                          (f1 == 0 && f2 == 0 ? "" : " of the peak") + "; widen control.sweep");
}

void sdof_fit(const std::vector<OperatingPoint>& p, bool acceleration, Identification* id) {
  // Re Z = k - m w^2: normal equations of [1, -w^2] (k, m); Im Z = c w.
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0, cw = 0, ww = 0;
  std::vector<std::pair<double, Complex>> z;
  for (const OperatingPoint& q : p) {
    const double w = 2 * M_PI * q.frequency();
    const Complex h = std::polar(q.frf_magnitude(), q.frf_phase());
    const Complex zi = acceleration ? -w * w / h : 1.0 / h;
    z.emplace_back(w, zi);
    s11 += 1, s12 += -w * w, s22 += w * w * w * w;
    r1 += zi.real(), r2 += -w * w * zi.real();
    cw += zi.imag() * w, ww += w * w;
  }
  const double det = s11 * s22 - s12 * s12;
  const double k = (r1 * s22 - s12 * r2) / det, m = (s11 * r2 - s12 * r1) / det, c = cw / ww;
  if (!(k > 0 && m > 0 && std::isfinite(c))) return;
  id->set_fit_natural_frequency(std::sqrt(k / m) / (2 * M_PI));
  id->set_fit_damping_ratio(c / (2 * std::sqrt(k * m)));
  id->set_fit_mass(m);
  double misfit = 0;
  for (const auto& [w, zi] : z) {
    const Complex model(k - m * w * w, c * w);
    misfit += std::norm((zi - model) / zi);
  }
  id->set_fit_residual(std::sqrt(misfit / static_cast<double>(z.size())));
}

}  // namespace

Identification identify(const std::vector<OperatingPoint>& points, const std::string& excitation_unit,
                        const std::string& output_unit) {
  Identification id;
  std::vector<OperatingPoint> p;
  for (const OperatingPoint& q : points)
    if (q.converged() && q.frf_magnitude() > 0) p.push_back(q);
  if (p.empty()) return id;
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.frequency() < b.frequency(); });
  const auto top = std::max_element(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.frf_magnitude() < b.frf_magnitude();
  });
  const size_t peak = static_cast<size_t>(top - p.begin());
  id.set_peak_frequency(top->frequency());
  id.set_energy_damping_ratio(top->damping_ratio_energy());
  id.set_energy_damper_damping_ratio(top->damper_damping_ratio_energy());
  if (p.size() >= 3) half_power(p, peak, &id);
  else id.set_half_power_note("fewer than 3 frequencies");
  const bool force = excitation_unit == "N";
  if (p.size() >= 3 && force && (output_unit == "m/s^2" || output_unit == "m")) sdof_fit(p, output_unit == "m/s^2", &id);
  return id;
}

}  // namespace pdsim
