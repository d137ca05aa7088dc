#include "dem/core/motion.h"

#include <cmath>
#include <string>

#include "dem/core/cavity_model.h"
#include "dem/scene/scene_io.h"

namespace pdsim {

Mat3d axis_angle(const V3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), k = 1 - c;
  Mat3d r;
  r.m[0][0] = c + a.x * a.x * k;       r.m[0][1] = a.x * a.y * k - a.z * s; r.m[0][2] = a.x * a.z * k + a.y * s;
  r.m[1][0] = a.y * a.x * k + a.z * s; r.m[1][1] = c + a.y * a.y * k;       r.m[1][2] = a.y * a.z * k - a.x * s;
  r.m[2][0] = a.z * a.x * k - a.y * s; r.m[2][1] = a.z * a.y * k + a.x * s; r.m[2][2] = c + a.z * a.z * k;
  return r;
}

namespace {

// All rotation terms of a body must share one axis (otherwise the angle would not add up).
void set_axis(const Vec3& given, const std::string& field, bool* have, V3d* axis) {
  const V3d a = unit(to_v3(given));
  if (*have && norm(a - *axis) > 1e-12)
    throw SceneError("field `" + field +
                     "`: every spin and rotation of a body must use the same axis; give them "
                     "the same axis or split the motion across bodies");
  *axis = a;
  *have = true;
}

}  // namespace

PrescribedMotion::PrescribedMotion(const Scene& scene) {
  for (int b = 0; b < scene.body_size(); ++b) {
    const Motion& m = scene.body(b).motion();
    BodyMotion bm;
    bool have_axis = false;
    const std::string base = "body[" + std::to_string(b) + "].motion.";
    for (int i = 0; i < m.spin_size(); ++i) {
      set_axis(m.spin(i).axis(), base + "spin[" + std::to_string(i) + "].axis", &have_axis, &bm.axis);
      bm.spin_rate += m.spin(i).rate();
    }
    for (int i = 0; i < m.rotation_size(); ++i) {
      set_axis(m.rotation(i).axis(), base + "rotation[" + std::to_string(i) + "].axis", &have_axis,
               &bm.axis);
      bm.rotations.push_back(m.rotation(i));
    }
    bm.translations.assign(m.translation().begin(), m.translation().end());
    bodies_.push_back(bm);
  }
}

BodyKinematics PrescribedMotion::at(int body, double t) const {
  const BodyMotion& bm = bodies_[body];
  BodyKinematics k;
  for (const SineTranslation& s : bm.translations) {
    const V3d a = unit(to_v3(s.axis()));
    const double w = 2 * M_PI * s.frequency(), ph = w * t + s.phase();
    k.position += a * (s.amplitude() * std::sin(ph));
    k.velocity += a * (s.amplitude() * w * std::cos(ph));
    k.acceleration += a * (-s.amplitude() * w * w * std::sin(ph));
  }
  double angle = bm.spin_rate * t, rate = bm.spin_rate, accel = 0;
  for (const SineRotation& r : bm.rotations) {
    const double w = 2 * M_PI * r.frequency(), ph = w * t + r.phase();
    angle += r.amplitude() * std::sin(ph);
    rate += r.amplitude() * w * std::cos(ph);
    accel += -r.amplitude() * w * w * std::sin(ph);
  }
  k.rotation = axis_angle(bm.axis, angle);
  k.omega = bm.axis * rate;
  k.alpha = bm.axis * accel;
  return k;
}

double PrescribedMotion::peak_speed(int body, double extent) const {
  const BodyMotion& bm = bodies_[body];
  double v = 0, w = std::fabs(bm.spin_rate);
  for (const SineTranslation& s : bm.translations) v += std::fabs(s.amplitude()) * 2 * M_PI * s.frequency();
  for (const SineRotation& r : bm.rotations) w += std::fabs(r.amplitude()) * 2 * M_PI * r.frequency();
  return v + w * extent;
}

}  // namespace pdsim
