#include "dem/core/law_setup.h"

#include <algorithm>
#include <cmath>

#include "dem/core/restitution.h"

namespace pdsim {

template <NormalLaw>
struct NormalSetupOf;

template <>
struct NormalSetupOf<NormalLaw::kLsd> {
  static constexpr const char* kDampingSymbol = "zeta";
  static constexpr bool kElastic = false;
  static double damping_for_restitution(double e) { return lsd_damping_for_restitution(e); }
  static double closed_form_damping(double e) { return lsd_closed_form_zeta(e); }
  static double contact_duration(const PairLaw<double>& law, double, double m_eff, double) {
    const double w0 = std::sqrt(law.kn / m_eff);
    // The undamped half period: under the no-tension rule a damped contact ends sooner (0.59 of
    // it at e = 0.1, 0.98 at e = 0.9), while pi/omega_d grows without bound as zeta -> 1 and
    // left 3 steps in a contact meant to get 50.
    // An overdamped contact (low restitution) is over within the damping time m*/c: at
    // e = 0.01 (zeta = 4.8) steps of pi/(50 w0) made c dt/m* = 0.6 and the damping loss was
    // booked 25% high, so the duration is capped at pi m*/c.
    return M_PI / (w0 * std::max(1.0, 2 * law.damping));
  }
  static double impact_overlap(const PairLaw<double>& law, double, double m_eff, double v) {
    return v * std::sqrt(m_eff / law.kn);
  }
  static double resting_overlap(const PairLaw<double>& law, double, double m, double a) {
    return m * a / law.kn;
  }
};

template <>
struct NormalSetupOf<NormalLaw::kHertz> {
  static constexpr const char* kDampingSymbol = "g";
  static constexpr bool kElastic = true;
  static double damping_for_restitution(double e) { return hertz_damping_for_restitution(e); }
  static double closed_form_damping(double e) { return edem_closed_form_g(e); }
  // Elastic, at impact speed v.
  static double contact_duration(const PairLaw<double>& law, double r_eff, double m_eff, double v) {
    return 2.8683 * std::pow(m_eff * m_eff / (r_eff * law.e_star * law.e_star * v), 0.2);
  }
  // delta = (15 m* v^2 / (16 E* sqrt(R*)))^2/5.
  static double impact_overlap(const PairLaw<double>& law, double r_eff, double m_eff, double v) {
    return std::pow(15 * m_eff * v * v / (16 * law.e_star * std::sqrt(r_eff)), 0.4);
  }
  static double resting_overlap(const PairLaw<double>& law, double r_eff, double m, double a) {
    return std::pow(3 * m * a / (4 * law.e_star * std::sqrt(r_eff)), 2.0 / 3);
  }
};

namespace {

template <class Law>
using SetupOf = NormalSetupOf<Law::value>;

}  // namespace

double damping_for_restitution(NormalLaw law_kind, double e) {
  return on_normal_law(law_kind,
                       [&](auto k) { return SetupOf<decltype(k)>::damping_for_restitution(e); });
}

double closed_form_damping(NormalLaw law_kind, double e) {
  return on_normal_law(law_kind,
                       [&](auto k) { return SetupOf<decltype(k)>::closed_form_damping(e); });
}

const char* damping_symbol(NormalLaw law_kind) {
  return on_normal_law(law_kind, [](auto k) { return SetupOf<decltype(k)>::kDampingSymbol; });
}

double contact_duration(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m_eff,
                        double v) {
  return on_normal_law(law_kind, [&](auto k) {
    return SetupOf<decltype(k)>::contact_duration(law, r_eff, m_eff, v);
  });
}

double impact_overlap(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m_eff,
                      double v) {
  return on_normal_law(
      law_kind, [&](auto k) { return SetupOf<decltype(k)>::impact_overlap(law, r_eff, m_eff, v); });
}

double resting_overlap(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m,
                       double a) {
  return on_normal_law(
      law_kind, [&](auto k) { return SetupOf<decltype(k)>::resting_overlap(law, r_eff, m, a); });
}

bool elastic_law(NormalLaw law_kind) {
  return on_normal_law(law_kind, [](auto k) { return SetupOf<decltype(k)>::kElastic; });
}

}  // namespace pdsim
