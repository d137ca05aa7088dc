#include "adapters/mbdyn/mbdyn_structure.h"

#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "adapters/mbdyn/mbdyn_input.h"
#include "adapters/mbdyn/mbdyn_scenario.h"
#include "dem/core/cavity_model.h"
#include "structure/binary_io.h"
#include "structure/problems.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

namespace fs = std::filesystem;
using mbdyn::MbcCode;
constexpr double kTwoPi = 6.283185307179586476925;
constexpr char kMagic[] = "pdsim-mbdyn-checkpoint-1";

V3d at3(const std::vector<double>& v, size_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
void put3(std::vector<double>* v, size_t i, const V3d& x) {
  (*v)[3 * i] += x.x;
  (*v)[3 * i + 1] += x.y;
  (*v)[3 * i + 2] += x.z;
}

Mat3d multiply(const Mat3d& a, const Mat3d& b, bool transpose_b) {
  Mat3d c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      c.m[i][j] = 0;
      for (int k = 0; k < 3; ++k) c.m[i][j] += a.m[i][k] * (transpose_b ? b.m[j][k] : b.m[k][j]);
    }
  return c;
}

// The rotation vector of a (small) rotation matrix, for the moment's work over one step.
V3d rotation_vector(const Mat3d& r) {
  const V3d axis2{r.m[2][1] - r.m[1][2], r.m[0][2] - r.m[2][0], r.m[1][0] - r.m[0][1]};  // 2 sin(phi) n
  const double s = 0.5 * norm(axis2), c = 0.5 * (r.m[0][0] + r.m[1][1] + r.m[2][2] - 1);
  const double phi = std::atan2(s, c);
  return s < 1e-300 ? axis2 * 0.5 : axis2 * (0.5 * phi / s);
}

// A unix socket left by an earlier run: remove it when nobody listens, refuse otherwise.
void clear_stale_socket(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;
  if (!S_ISSOCK(st.st_mode))
    throw std::runtime_error("`" + path + "` (MBDyn's socket path) exists and is not a socket; remove it or choose another path");
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const bool live = fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  if (fd >= 0) ::close(fd);
  if (live)
    throw std::runtime_error("another program (an MBDyn of another run?) is listening on `" + path +
                             "`; stop it or give this run another socket path in the MBDyn input");
  spdlog::warn("mbdyn: removing the socket `{}` left by an earlier run (nobody listens on it)", path);
  fs::remove(path);
}

// The largest change between two MBDyn iterates, relative to its field's largest magnitude.
struct Change {
  double relative = 0;
  const char* field = "";
};

double relative_change(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 0, diff = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max({scale, std::fabs(a[i]), std::fabs(b[i])});
    diff = std::max(diff, std::fabs(a[i] - b[i]));
  }
  return diff == 0 ? 0 : scale > 0 ? diff / scale : HUGE_VAL;
}

Change largest_change(const mbdyn::NodalKinematics& a, const mbdyn::NodalKinematics& b) {
  const std::pair<const char*, double> fields[] = {
      {"position", relative_change(a.x, b.x)},          {"orientation", relative_change(a.rotation, b.rotation)},
      {"velocity", relative_change(a.v, b.v)},          {"angular velocity", relative_change(a.omega, b.omega)},
      {"acceleration", relative_change(a.a, b.a)},      {"angular acceleration", relative_change(a.omega_dot, b.omega_dot)}};
  Change c;
  for (const auto& [field, r] : fields)
    if (r > c.relative) c = {r, field};
  return c;
}

bool same_kinematics(const mbdyn::NodalKinematics& a, const mbdyn::NodalKinematics& b, double rtol) {
  return largest_change(a, b).relative <= rtol;
}

}  // namespace

BodyKinematics point_kinematics(const MbdynNodeState& n, const V3d& offset) {
  const V3d r = n.R.apply(offset);
  BodyKinematics k;
  k.position = n.x + r;
  k.velocity = n.v + cross(n.omega, r);
  k.acceleration = n.a + cross(n.omega_dot, r) + cross(n.omega, cross(n.omega, r));
  k.rotation = n.R;
  k.omega = n.omega;
  k.alpha = n.omega_dot;
  return k;
}

std::vector<SceneProblem> MbdynStructure::validate(const Scenario& s) { return mbdyn::validate_mbdyn(s); }

MbdynStructure::MbdynStructure(const Scenario& s) {
  const MbdynModel& m = s.structure().mbdyn();
  tight_ = m.coupling() == MbdynModel::TIGHT;
  time_step_ = m.time_step();
  if (m.tight_tolerance() > 0) tolerance_ = m.tight_tolerance();
  if (m.tight_max_iterations() > 0) max_iterations_ = m.tight_max_iterations();
  labels_ = mbdyn::node_labels(m);
  auto index = [&](uint32_t label) {
    return static_cast<size_t>(std::find(labels_.begin(), labels_.end(), label) - labels_.begin());
  };
  for (const MbdynBodyNode& d : m.damper()) {
    int b = 0;
    while (s.scene().body(b).name() != d.body()) ++b;
    dampers_.push_back({d.body(), b, index(d.node()), to_v3(d.offset())});
  }
  for (const uint32_t n : m.excitation().node()) excitation_nodes_.push_back(index(n));
  excitation_direction_ = unit(to_v3(m.excitation().direction()));
  drive_ = {m.excitation().amplitude(), m.excitation().frequency(), m.excitation().phase()};
  measurement_node_ = index(m.measurement().node());
  measurement_offset_ = to_v3(m.measurement().offset());
  measurement_direction_ = unit(to_v3(m.measurement().direction()));
  measurement_stiffness_ = m.measurement().stiffness();
  input_ = mbdyn::input_path(m);
  prefix_ = mbdyn::output_prefix(s);
  log_ = prefix_ + ".log";
  connect_only_ = m.connect_only();
  connect_timeout_ = m.connect_timeout() > 0 ? m.connect_timeout() : 60;
  socket_ = m.socket_path();
}

void MbdynStructure::check_startable() const {
  if (!connect_only_) mbdyn::require_mbdyn();
}

// MBDyn starts at the first call that needs it (preload or advance): the orchestrator and the
// validator build models too, only to ask for their bodies, outputs and excitation.
void MbdynStructure::start() {
  if (started_) return;
  check_startable();
  if (process_ || channel_) fail("MBDyn failed to start earlier in this run");
  MbdynModel m;
  m.set_input_file(input_);
  m.set_socket_path(socket_);
  const std::string socket = mbdyn::socket_path(m, mbdyn::scan_mbdyn_input(input_).force.path);
  if (!connect_only_) {
    clear_stale_socket(socket);
    process_ = std::make_unique<mbdyn::MbdynProcess>(input_, prefix_, fs::path(input_).parent_path().string());
    spdlog::info("mbdyn: started {} -f {} (log {})", process_->executable(), input_, log_);
  }
  try {
    channel_ = std::make_unique<mbdyn::MbcChannel>(mbdyn::connect_unix(socket, connect_timeout_, [this] { alive(); }),
                                                   [this] { alive(); });
    mbdyn::MbcLayout layout;
    layout.nodes = static_cast<uint32_t>(labels_.size());
    channel_->negotiate(layout);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  receive_expecting_data("the initial kinematics");
  // MBDyn lists the nodes in its input's order; pdsim finds each by label.
  for (const uint32_t label : labels_) {
    const auto it = std::find(last_.labels.begin(), last_.labels.end(), label);
    if (it == last_.labels.end())
      fail("MBDyn's external structural force does not list node " + std::to_string(label) +
           " that the scenario names; list exactly the nodes of structure.mbdyn (dampers, excitation, measurement)");
    wire_index_.push_back(static_cast<size_t>(it - last_.labels.begin()));
  }
  now_ = start_ = states(last_);
  started_ = true;
}

MbdynStructure::~MbdynStructure() {
  if (tight_steps_ > 0)
    spdlog::info("mbdyn: TIGHT: {} steps, {} particle runs ({:.3f} per step, at most {})", tight_steps_, tight_probes_,
                 static_cast<double>(tight_probes_) / static_cast<double>(tight_steps_), tight_most_);
  try {
    if (channel_ && started_ && !owe_reply_) {  // TIGHT: MBDyn is about to send the next prediction
      mbdyn::NodalKinematics next;
      owe_reply_ = channel_->receive(&next) != MbcCode::kAbort;
    }
    if (channel_ && owe_reply_) channel_->reply(MbcCode::kAbort);  // stop at the end of this step
    channel_.reset();  // MBDyn sees the socket close after its last step
    if (process_ && !process_->wait_exit(10))
      spdlog::warn("mbdyn: MBDyn did not exit within 10 s of the end; stopped it ({})", log_);
  } catch (const std::exception& e) {
    spdlog::warn("mbdyn: while ending MBDyn: {}", e.what());
  }
}

void MbdynStructure::alive() {
  if (process_) process_->check_running();
}

void MbdynStructure::fail(const std::string& what) const {
  std::string msg = what.rfind("mbdyn: ", 0) == 0 ? what : "mbdyn: " + what;
  if (process_ && msg.find(process_->log_path()) == std::string::npos) msg += "; " + process_->where_to_look();
  if (!process_) msg += " (input " + input_ + "; MBDyn was started outside pdsim: see its own log)";
  throw std::runtime_error(msg);
}

void MbdynStructure::receive_expecting_data(const char* when) {
  MbcCode code;
  try {
    code = channel_->receive(&last_);
  } catch (const std::exception& e) {
    fail(std::string(e.what()) + " (waiting for " + when + " at t = " + number_text(t_) + " s)");
  }
  if (code == MbcCode::kAbort)
    fail("MBDyn ended its simulation at t = " + number_text(t_) + " s while pdsim waited for " + when +
         "; if it reached its `final time`, set `final time: forever;` (pdsim ends it) or a later time");
  owe_reply_ = true;
}

std::vector<MbdynNodeState> MbdynStructure::states(const mbdyn::NodalKinematics& k) const {
  std::vector<MbdynNodeState> out;
  for (size_t i = 0; i < labels_.size(); ++i) {
    const size_t w = wire_index_.empty() ? i : wire_index_[i];
    MbdynNodeState n;
    n.x = at3(k.x, w);
    n.v = at3(k.v, w);
    n.a = at3(k.a, w);
    n.omega = at3(k.omega, w);
    n.omega_dot = at3(k.omega_dot, w);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) n.R.m[r][c] = k.rotation[9 * w + static_cast<size_t>(r + 3 * c)];  // column-major
    out.push_back(n);
  }
  return out;
}

V3d MbdynStructure::excitation_force(double t) const {
  return excitation_direction_ *
         (drive_.amplitude * std::sin(kTwoPi * drive_.frequency * t + drive_.phase));
}

// The moment arm of each damper's offset comes from `at`, the node states the wrench acts at.
mbdyn::NodalForces MbdynStructure::forces(const std::vector<BodyWrench>& w, double t,
                                          const std::vector<MbdynNodeState>& at) const {
  mbdyn::NodalForces f;
  f.labels = last_.labels;
  f.f.assign(3 * labels_.size(), 0.0);
  f.m.assign(3 * labels_.size(), 0.0);
  for (size_t d = 0; d < dampers_.size(); ++d) {
    const size_t wi = wire_index_[dampers_[d].node];
    const V3d r = at[dampers_[d].node].R.apply(dampers_[d].offset);
    put3(&f.f, wi, w.at(d).force);
    put3(&f.m, wi, w.at(d).moment + cross(r, w.at(d).force));  // about the node
  }
  for (const size_t n : excitation_nodes_) put3(&f.f, wire_index_[n], excitation_force(t));
  return f;
}

void MbdynStructure::fail_to_settle(const mbdyn::NodalKinematics& a, const mbdyn::NodalKinematics& b) const {
  const Change c = largest_change(a, b);
  fail("MBDyn's iterates did not settle within structure.mbdyn.tight_max_iterations = " +
       std::to_string(max_iterations_) + " iterations in the step from t = " + number_text(t_) +
       " s: the last two differ by " + number_text(c.relative) + " (relative) in " + c.field +
       ", above structure.mbdyn.tight_tolerance = " + number_text(tolerance_) +
       "; raise tight_max_iterations or tight_tolerance, or check the model (stiff contact may need a smaller time step)");
}

// TIGHT, the initial-derivatives phase (no particle interval to repeat): reply "not converged"
// with the same forces until two successive MBDyn iterates agree, then "converged".
void MbdynStructure::iterate_tight(const mbdyn::NodalForces& f, const char* when) {
  for (uint32_t it = 0;; ++it) {
    const mbdyn::NodalKinematics previous = last_;
    channel_->reply(MbcCode::kRegularData, f);
    owe_reply_ = false;
    receive_expecting_data(when);
    if (same_kinematics(previous, last_, tolerance_)) {
      channel_->reply(MbcCode::kRegularDataAndGotoNextStep, f);
      owe_reply_ = false;
      return;
    }
    if (it + 1 >= max_iterations_) fail_to_settle(previous, last_);
  }
}

void MbdynStructure::settle_initial(const std::vector<BodyWrench>& w) {
  if (initial_done_) return;
  initial_done_ = true;
  const mbdyn::NodalForces f = forces(w, t_, now_);
  if (tight_) {
    iterate_tight(f, "the initial-derivatives iterations");
  } else {
    channel_->reply(MbcCode::kRegularDataAndGotoNextStep, f);  // LOOSE: always "converged"
    owe_reply_ = false;
  }
}

void MbdynStructure::preload(const std::vector<BodyWrench>& wrenches) {
  start();
  settle_initial(wrenches);
}

void MbdynStructure::check_step(double dt) const {
  if (std::fabs(dt - time_step_) > 1e-9 * time_step_)
    fail("the coupling advances by " + number_text(dt) + " s but MBDyn's time step (" + input_ + ") is " +
         number_text(time_step_) + " s; make structure.mbdyn.time_step = scene.time_step.absolute x coupling.dem_steps_per_exchange");
}

std::vector<BodyKinematics> MbdynStructure::advance(double dt, const std::vector<BodyWrench>& w) {
  check_step(dt);
  start();
  if (!initial_done_) settle_initial(w);
  if (tight_) return advance_iterated(dt, [&w](const std::vector<BodyKinematics>&) { return w; });
  // LOOSE: MBDyn waits with its prediction for t; the wrench of the interval ending at t acts
  // on its step to t; it then predicts t + dt.
  const std::vector<MbdynNodeState> before = now_;
  if (owe_reply_) {
    channel_->reply(MbcCode::kRegularDataAndGotoNextStep, forces(w, t_, now_));
    owe_reply_ = false;
    book_energy(w, prev_, now_, t_ - dt, t_);
  }
  receive_expecting_data("the predicted kinematics of the next step");
  prev_ = before;
  t_ += dt;
  now_ = states(last_);
  return kinematics();
}

// TIGHT: MBDyn's prediction of t + dt, then each Newton iterate: the particles run the interval
// on it, their wrench (and the sine at t + dt, MBDyn's residual time) goes back as "not
// converged"; when MBDyn's next iterate agrees with the one probed, the same forces go back as
// "converged" and the probed iterate is the step's end state (MBDyn's own differs from it by
// less than tight_tolerance).
std::vector<BodyKinematics> MbdynStructure::advance_iterated(double dt, const ParticleProbe& probe) {
  if (!tight_) fail("only structure.mbdyn.coupling: TIGHT iterates with the particles");
  check_step(dt);
  start();
  if (!initial_done_) settle_initial(std::vector<BodyWrench>(dampers_.size()));  // no preload: no load at t = 0
  receive_if_needed();
  const std::vector<MbdynNodeState> before = now_;
  const double t0 = t_, t1 = t_ + dt;
  for (uint32_t it = 0;; ++it) {
    const std::vector<MbdynNodeState> trial = states(last_);
    const std::vector<BodyWrench> w = probe(body_kinematics(trial));
    ++tight_probes_;
    const mbdyn::NodalForces f = forces(w, t1, trial);
    const mbdyn::NodalKinematics probed = last_;
    channel_->reply(MbcCode::kRegularData, f);
    owe_reply_ = false;
    receive_expecting_data("MBDyn's next iterate of the step");
    if (same_kinematics(probed, last_, tolerance_)) {
      channel_->reply(MbcCode::kRegularDataAndGotoNextStep, f);
      owe_reply_ = false;
      now_ = trial;
      t_ = t1;
      ++tight_steps_;
      tight_most_ = std::max(tight_most_, it + 1);
      book_energy(w, before, now_, t0, t_);  // the accepted iterate only
      return kinematics();
    }
    if (it + 1 >= max_iterations_) fail_to_settle(probed, last_);
  }
}

void MbdynStructure::receive_if_needed() {
  if (!owe_reply_) receive_expecting_data("the next step's prediction");
}

void MbdynStructure::book_energy(const std::vector<BodyWrench>& w, const std::vector<MbdynNodeState>& a,
                                 const std::vector<MbdynNodeState>& b, double t0, double t1) {
  if (a.empty() || b.empty()) return;
  for (size_t d = 0; d < dampers_.size(); ++d) {
    const Damper& dm = dampers_[d];
    const BodyKinematics ka = point_kinematics(a[dm.node], dm.offset), kb = point_kinematics(b[dm.node], dm.offset);
    const V3d turn = rotation_vector(multiply(kb.rotation, ka.rotation, true));
    energy_.damper_work += dot(w.at(d).force, kb.position - ka.position) + dot(w.at(d).moment, turn);
  }
  for (const size_t n : excitation_nodes_)
    energy_.input += 0.5 * (t1 - t0) * (dot(excitation_force(t0), a[n].v) + dot(excitation_force(t1), b[n].v));
}

std::vector<StructuralBody> MbdynStructure::bodies() const {
  std::vector<StructuralBody> out;
  for (const Damper& d : dampers_) out.push_back({d.body, d.scene_body});
  return out;
}

// Each body's frame is the world frame at t = 0 and turns with its node; positions are
// displacements from t = 0.
std::vector<BodyKinematics> MbdynStructure::kinematics() const { return body_kinematics(now_); }

std::vector<BodyKinematics> MbdynStructure::body_kinematics(const std::vector<MbdynNodeState>& nodes) const {
  std::vector<BodyKinematics> out;
  if (nodes.empty()) return std::vector<BodyKinematics>(dampers_.size());  // MBDyn not started yet
  for (const Damper& d : dampers_) {
    BodyKinematics k = point_kinematics(nodes[d.node], d.offset);
    const BodyKinematics k0 = point_kinematics(start_[d.node], d.offset);
    k.position = k.position - k0.position;
    k.rotation = multiply(k.rotation, k0.rotation, true);
    out.push_back(k);
  }
  return out;
}

std::vector<double> MbdynStructure::measured() const {
  if (now_.empty()) return {0.0};
  return {dot(point_kinematics(now_[measurement_node_], measurement_offset_).acceleration, measurement_direction_)};
}

// An equivalent spring at the measurement point: the driven mode's strain energy when one mode
// dominates the response there (the user's stiffness says which).
double MbdynStructure::strain_energy() const {
  if (now_.empty() || measurement_stiffness_ <= 0) return 0;
  const V3d u = point_kinematics(now_[measurement_node_], measurement_offset_).position -
                point_kinematics(start_[measurement_node_], measurement_offset_).position;
  const double along = dot(u, measurement_direction_);
  return 0.5 * measurement_stiffness_ * along * along;
}

void MbdynStructure::set_excitation(double amplitude, double frequency) {
  drive_.retune(amplitude, frequency, t_);
}

void MbdynStructure::checkpoint(std::ostream& out) const {
  write_checkpoint_header(out, kMagic);
  for (double v : {t_, drive_.amplitude, drive_.frequency, energy_.input, energy_.damper_work})
    put(out, v);
}

void MbdynStructure::restore(std::istream&) {
  throw std::runtime_error("mbdyn: an MBDyn run cannot be restored from a checkpoint (MBDyn's state does not "
                           "travel over its socket); run the scenario again from the start");
}

PDSIM_REGISTER_STRUCTURAL_MODEL("mbdyn", MbdynStructure)

}  // namespace pdsim
