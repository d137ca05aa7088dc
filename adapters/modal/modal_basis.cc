#include "adapters/modal/modal_basis.h"

#include <cmath>

#include "adapters/modal/cantilever.h"
#include "dem/core/cavity_model.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

std::vector<ModeData> listed_modes(const ModeList& list) {
  std::vector<ModeData> modes;
  for (const Mode& m : list.mode()) {
    ModeData d;
    d.omega = kTwoPi * m.frequency();
    d.zeta = m.damping_ratio();
    d.mass = m.modal_mass() > 0 ? m.modal_mass() : 1;
    for (const ModeShapePoint& p : m.attachment())
      d.at_body.push_back({to_v3(p.translation()), to_v3(p.rotation())});
    d.drive = m.drive();
    d.measurement = m.measurement();
    modes.push_back(std::move(d));
  }
  return modes;
}

std::vector<ModeData> cantilever_modes(const CantileverBeam& beam, int bodies) {
  const V3d axis = unit(to_v3(beam.axis()));
  const V3d deflection = unit(to_v3(beam.deflection()));
  const V3d normal = unit(cross(axis, deflection));  // the slope turns the section about it
  const double length = beam.length();
  std::vector<double> attachment(beam.attachment().begin(), beam.attachment().end());
  if (attachment.empty()) attachment.assign(static_cast<size_t>(bodies), length);
  const double drive = beam.has_drive() ? beam.drive() : length;
  const double measurement = beam.has_measurement() ? beam.measurement() : attachment.front();
  const int count = beam.modes() > 0 ? static_cast<int>(beam.modes()) : kDefaultCantileverModes;
  std::vector<ModeData> modes;
  for (int n = 1; n <= count; ++n) {
    const CantileverMode shape(n, length, beam.bending_stiffness(), beam.mass_per_length());
    ModeData d;
    d.omega = shape.omega();
    d.zeta =
        beam.mode_damping_ratio_size() > 0 ? beam.mode_damping_ratio(n - 1) : beam.damping_ratio();
    for (double x : attachment)
      d.at_body.push_back({deflection * shape.shape(x), normal * shape.slope(x)});
    d.drive = shape.shape(drive);
    d.measurement = shape.shape(measurement);
    modes.push_back(std::move(d));
  }
  return modes;
}

}  // namespace

std::vector<ModeData> modal_basis(const ModalModel& model) {
  if (model.has_cantilever()) return cantilever_modes(model.cantilever(), model.body_size());
  return listed_modes(model.modes());
}

}  // namespace pdsim
