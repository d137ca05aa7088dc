// Pair laws for every pair of materials a scene can bring into contact, prepared once.
#pragma once

#include <string>
#include <vector>

#include "dem/physics/contact_law.h"
#include "scene.pb.h"

namespace pdsim {

class ContactTable {
 public:
  static constexpr const char* kRigidWall = "wall";

  explicit ContactTable(const Scene& scene);

  const ContactConfig& config() const { return config_; }
  int size() const { return static_cast<int>(names_.size()); }  // materials + the rigid wall
  int rigid_wall() const { return size() - 1; }
  int index(const std::string& name) const;                     // -1 if unknown
  const std::string& name(int i) const { return names_[i]; }
  const Material& material(int i) const { return materials_[i]; }
  bool is_rigid(int i) const { return i == rigid_wall(); }

  const PairLaw<double>& law(int a, int b) const { return laws_[a * size() + b]; }
  // The history-free laws' relaxation rate depends on the contact duration, known only after
  // the time step is chosen.
  void set_relax_rate(double rate);

  const std::vector<std::string>& calibration_notes() const { return notes_; }
  double young_scale() const { return young_scale_; }

 private:
  void fill_pair(const InteractionPair& pair, int a, int b);

  ContactConfig config_;
  ContactModel model_;
  double young_scale_ = 1.0;
  std::vector<std::string> names_;
  std::vector<Material> materials_;
  std::vector<PairLaw<double>> laws_;
  std::vector<std::string> notes_;
};

ContactConfig contact_config(const ContactModel& model);

}  // namespace pdsim
