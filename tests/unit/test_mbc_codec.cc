// The MBDyn socket protocol without MBDyn: the libmbc nodal framing, the negotiation, the
// per-exchange blocks and the reply codes of LOOSE and TIGHT, against a scripted peer that
// plays MBDyn's side on a unix socket in a thread (adapters/mbdyn, docs/mbdyn.md).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "adapters/mbdyn/mbc_codec.h"
#include "adapters/mbdyn/mbdyn_scenario.h"
#include "adapters/mbdyn/mbdyn_structure.h"

namespace pdsim::mbdyn {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("pdsim-mbc-" + std::to_string(::getpid()) + "-" + name)).string();
}

// MBDyn's side: listens on a unix path, accepts one peer and runs `script` on it.
class ScriptedMbdyn {
 public:
  ScriptedMbdyn(const std::string& path, std::function<void(MbcChannel&)> script) : path_(path) {
    fs::remove(path_);
    listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path_.c_str(), sizeof addr.sun_path - 1);
    EXPECT_EQ(::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    EXPECT_EQ(::listen(listen_fd_, 1), 0);
    thread_ = std::thread([this, script] {
      const int fd = ::accept(listen_fd_, nullptr, nullptr);
      MbcChannel channel(fd, nullptr);
      try {
        script(channel);
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    });
  }
  ~ScriptedMbdyn() {
    thread_.join();
    ::close(listen_fd_);
    fs::remove(path_);
    EXPECT_EQ(error_, "") << "the scripted MBDyn failed";
  }

 private:
  std::string path_;
  int listen_fd_ = -1;
  std::thread thread_;
  std::string error_;
};

MbcLayout layout(uint32_t nodes) {
  MbcLayout l;
  l.nodes = nodes;
  return l;
}

NodalKinematics sample(const MbcLayout& l, double base) {
  NodalKinematics k;
  for (uint32_t i = 0; i < l.nodes; ++i) k.labels.push_back(10 + i);
  auto fill = [&](std::vector<double>* v, size_t n, double offset) {
    for (size_t i = 0; i < n; ++i) v->push_back(base + offset + static_cast<double>(i));
  };
  fill(&k.x, 3 * l.nodes, 0);
  for (uint32_t i = 0; i < l.nodes; ++i)
    for (double r : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) k.rotation.push_back(r);
  fill(&k.v, 3 * l.nodes, 100);
  fill(&k.omega, 3 * l.nodes, 200);
  fill(&k.a, 3 * l.nodes, 300);
  fill(&k.omega_dot, 3 * l.nodes, 400);
  return k;
}

// MBDyn's side of the negotiation: reads 7, flags, nodes; answers `answer`.
void answer_negotiation(MbcChannel& c, uint8_t answer, uint32_t* flags = nullptr, uint32_t* nodes = nullptr) {
  uint8_t code = 0;
  uint32_t words[2] = {};
  c.read_bytes(&code, 1, "code");
  c.read_bytes(words, sizeof words, "flags");
  if (code != 7) throw std::runtime_error("expected NEGOTIATION, got " + std::to_string(code));
  if (flags) *flags = words[0];
  if (nodes) *nodes = words[1];
  c.write_bytes(&answer, 1, "answer");
}

void send_kinematics(MbcChannel& c, uint8_t code, const MbcLayout& l, const NodalKinematics& k) {
  std::vector<char> msg(1, static_cast<char>(code));
  const std::vector<char> block = encode_kinematics(l, k);
  msg.insert(msg.end(), block.begin(), block.end());
  c.write_bytes(msg.data(), msg.size(), "kinematics");
}

uint8_t read_reply(MbcChannel& c, const MbcLayout& l, NodalForces* f) {
  uint8_t code = 0;
  c.read_bytes(&code, 1, "reply code");
  if (code == 2 || code == 6) {
    std::vector<char> block(l.forces_bytes());
    c.read_bytes(block.data(), block.size(), "forces");
    *f = decode_forces(l, block);
  }
  return code;
}

std::unique_ptr<MbcChannel> connect(const std::string& path, std::function<void()> alive = nullptr) {
  return std::make_unique<MbcChannel>(connect_unix(path, 5, nullptr), std::move(alive), 20);
}

// ---- Framing ----------------------------------------------------------------------------

TEST(MbcLayout, SizesFollowLibmbc) {
  // One node, labels padded to two words, x R v w a wdot: 8 + (3+9+3+3+3+3) * 8 bytes.
  EXPECT_EQ(layout(1).kinematics_bytes(), 8u + 24u * 8u);
  EXPECT_EQ(layout(1).forces_bytes(), 8u + 6u * 8u);
  EXPECT_EQ(layout(2).kinematics_bytes(), 8u + 48u * 8u);
  EXPECT_EQ(layout(3).kinematics_bytes(), 16u + 72u * 8u);  // 3 labels padded to 4
  MbcLayout bare = layout(2);
  bare.labels = false;
  bare.rotation = 0;
  bare.accelerations = false;
  EXPECT_EQ(bare.kinematics_bytes(), 12u * 8u);  // x, v only
  EXPECT_EQ(bare.forces_bytes(), 6u * 8u);       // no moments
  EXPECT_EQ(layout(1).flags(), 0x2u | 0x8u | 0x10u | 0x200u);
}

TEST(MbcLayout, BlockPutsFieldsAcrossNodesAfterPaddedLabels) {
  const MbcLayout l = layout(3);
  const NodalKinematics k = sample(l, 0.5);
  const std::vector<char> bytes = encode_kinematics(l, k);
  ASSERT_EQ(bytes.size(), l.kinematics_bytes());
  uint32_t words[4];
  std::memcpy(words, bytes.data(), sizeof words);
  EXPECT_EQ(words[0], 10u);
  EXPECT_EQ(words[2], 12u);
  EXPECT_EQ(words[3], 0u);  // padding
  double first_x, first_r, first_v;
  std::memcpy(&first_x, bytes.data() + 16, 8);
  std::memcpy(&first_r, bytes.data() + 16 + 9 * 8, 8);
  std::memcpy(&first_v, bytes.data() + 16 + 9 * 8 + 27 * 8, 8);
  EXPECT_EQ(first_x, 0.5);
  EXPECT_EQ(first_r, 1.0);
  EXPECT_EQ(first_v, 100.5);
  const NodalKinematics back = decode_kinematics(l, bytes);
  EXPECT_EQ(back.labels, k.labels);
  EXPECT_EQ(back.omega_dot, k.omega_dot);
  EXPECT_THROW(decode_kinematics(l, std::vector<char>(bytes.begin(), bytes.end() - 8)), MbcError);
}

TEST(MbcLayout, RefusesReferenceNodeAndModal) {
  EXPECT_THROW(MbcLayout::from_flags(0x1, 1), MbcError);
  EXPECT_THROW(MbcLayout::from_flags(0x2 | 0x4, 1), MbcError);
  EXPECT_EQ(MbcLayout::from_flags(0x21A, 4).describe(), "4 nodes, labels, orientation matrix, accelerations");
}

// ---- Negotiation and exchanges ------------------------------------------------------------

TEST(MbcChannel, NegotiatesFlagsAndNodeCount) {
  const std::string path = temp_path("neg.sock");
  uint32_t flags = 0, nodes = 0;
  {
    ScriptedMbdyn mbdyn(path, [&](MbcChannel& c) { answer_negotiation(c, 8, &flags, &nodes); });
    connect(path)->negotiate(layout(2));
  }
  EXPECT_EQ(flags, 0x21Au);
  EXPECT_EQ(nodes, 2u);
}

TEST(MbcChannel, NodeCountMismatchIsAClearError) {
  const std::string path = temp_path("abort.sock");
  ScriptedMbdyn mbdyn(path, [](MbcChannel& c) { answer_negotiation(c, 5); });
  try {
    connect(path)->negotiate(layout(3));
    FAIL() << "no error";
  } catch (const MbcError& e) {
    EXPECT_NE(std::string(e.what()).find("MBDyn refused the negotiation (3 nodes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("node number mismatch"), std::string::npos) << e.what();
  }
}

TEST(MbcChannel, KinematicsInForcesOut) {
  const std::string path = temp_path("x.sock");
  const MbcLayout l = layout(2);
  NodalForces got;
  uint8_t code = 0;
  {
    ScriptedMbdyn mbdyn(path, [&](MbcChannel& c) {
      answer_negotiation(c, 8);
      send_kinematics(c, 6, l, sample(l, 1.0));
      code = read_reply(c, l, &got);
      const uint8_t end = 5;
      c.write_bytes(&end, 1, "end");
    });
    auto peer = connect(path);
    peer->negotiate(l);
    NodalKinematics k;
    EXPECT_EQ(peer->receive(&k), MbcCode::kRegularDataAndGotoNextStep);
    EXPECT_EQ(k.x[4], 5.0);
    EXPECT_EQ(k.a[0], 301.0);
    NodalForces f{{10, 11}, {1, 2, 3, 4, 5, 6}, {7, 8, 9, 10, 11, 12}};
    peer->reply(MbcCode::kRegularDataAndGotoNextStep, f);
    EXPECT_EQ(peer->receive(&k), MbcCode::kAbort);  // MBDyn's end
    EXPECT_EQ(peer->messages(), 2u);
  }
  EXPECT_EQ(code, 6);
  EXPECT_EQ(got.labels, (std::vector<uint32_t>{10, 11}));
  EXPECT_EQ(got.m[5], 12.0);
}

TEST(MbcChannel, UnknownCodeAndShortBlockAreErrors) {
  const std::string path = temp_path("bad.sock");
  const MbcLayout l = layout(1);
  {
    ScriptedMbdyn mbdyn(path, [](MbcChannel& c) {
      answer_negotiation(c, 8);
      const uint8_t nine = 9;
      c.write_bytes(&nine, 1, "code");
    });
    auto peer = connect(path);
    peer->negotiate(l);
    NodalKinematics k;
    try {
      peer->receive(&k);
      FAIL() << "no error";
    } catch (const MbcError& e) {
      EXPECT_NE(std::string(e.what()).find("unknown code 9"), std::string::npos) << e.what();
    }
  }
  {
    ScriptedMbdyn mbdyn(path, [&](MbcChannel& c) {
      answer_negotiation(c, 8);
      std::vector<char> msg(1, 2);
      msg.resize(1 + l.kinematics_bytes() / 2);  // half a block, then the socket closes
      c.write_bytes(msg.data(), msg.size(), "half");
    });
    auto peer = connect(path);
    peer->negotiate(l);
    NodalKinematics k;
    try {
      peer->receive(&k);
      FAIL() << "no error";
    } catch (const MbcError& e) {
      EXPECT_NE(std::string(e.what()).find("MBDyn closed the connection"), std::string::npos) << e.what();
    }
  }
}

TEST(MbcChannel, ADeadMbdynIsReportedWhileWaiting) {
  const std::string path = temp_path("dead.sock");
  ScriptedMbdyn mbdyn(path, [](MbcChannel& c) {
    answer_negotiation(c, 8);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  });
  auto peer = connect(path, [] { throw std::runtime_error("MBDyn exited with status 1; see its log"); });
  peer->negotiate(layout(1));
  NodalKinematics k;
  try {
    peer->receive(&k);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "MBDyn exited with status 1; see its log");
  }
}

TEST(MbcChannel, ConnectTimesOutNamingTheSocket) {
  const std::string path = temp_path("none.sock");
  try {
    connect_unix(path, 0.2, nullptr);
    FAIL() << "no error";
  } catch (const MbcError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---- The model's reply codes per coupling mode (connect_only: no MBDyn started) -------------

Scenario scenario_for(const std::string& socket, MbdynModel::CouplingMode mode, const std::string& input) {
  std::ofstream(input) << "begin: initial value; time step: 1e-3; derivatives max iterations: 10; end: initial value;\n"
                       << "force: 1, external structural, socket, create, yes, path, \"" << socket
                       << "\", coupling, " << (mode == MbdynModel::TIGHT ? "tight" : "loose")
                       << ", labels, yes, orientation, orientation matrix, accelerations, yes, 1, 7;\n";
  Scenario s;
  s.set_name("mbc-test");
  s.mutable_scene()->add_body()->set_name("mass");
  s.mutable_scene()->mutable_time_step()->set_absolute(1e-4);
  s.mutable_coupling()->set_dem_steps_per_exchange(10);
  MbdynModel* m = s.mutable_structure()->mutable_mbdyn();
  m->set_input_file(input);
  m->set_coupling(mode);
  m->set_time_step(1e-3);
  m->set_connect_only(true);
  m->set_output_prefix(temp_path("out/mbdyn"));
  MbdynBodyNode* d = m->add_damper();
  d->set_node(7);
  d->set_body("mass");
  m->mutable_excitation()->add_node(7);
  m->mutable_excitation()->mutable_direction()->set_z(1);
  m->mutable_excitation()->set_amplitude(2);
  m->mutable_excitation()->set_frequency(250);  // sin(2 pi 250 t): 1 at t = 1 ms
  m->mutable_measurement()->set_node(7);
  m->mutable_measurement()->mutable_direction()->set_z(1);
  return s;
}

NodalKinematics at_height(const MbcLayout& l, double z) {
  NodalKinematics k = sample(l, 0);
  k.labels = {7};
  k.x = {0, 0, z};
  k.a = {0, 0, 10 * z};
  return k;
}

BodyWrench up(double fz) {
  BodyWrench w;
  w.force.z = fz;
  return w;
}

TEST(MbdynStructure, LooseRepliesConvergedOnceAStepWithTheWrenchOfThatStep) {
  const std::string socket = temp_path("loose.sock"), input = temp_path("loose.mbd");
  const MbcLayout l = layout(1);
  std::vector<uint8_t> codes;
  std::vector<double> fz;
  {
    ScriptedMbdyn mbdyn(socket, [&](MbcChannel& c) {
      answer_negotiation(c, 8);
      NodalForces f;
      send_kinematics(c, 6, l, at_height(l, 0.0));  // initial
      codes.push_back(read_reply(c, l, &f));
      fz.push_back(f.f[2]);
      send_kinematics(c, 6, l, at_height(l, 0.1));  // prediction of step 1
      codes.push_back(read_reply(c, l, &f));
      fz.push_back(f.f[2]);
      send_kinematics(c, 6, l, at_height(l, 0.2));  // prediction of step 2
      codes.push_back(read_reply(c, l, &f));        // the adapter ends: ABORT
    });
    Scenario s = scenario_for(socket, MbdynModel::LOOSE, input);
    s.mutable_structure()->mutable_mbdyn()->mutable_measurement()->set_stiffness(100);
    MbdynStructure model(s);
    model.preload({up(1.0)});
    EXPECT_EQ(model.strain_energy(), 0.0);
    EXPECT_EQ(model.advance(1e-3, {up(1.0)}).at(0).position.z, 0.1);  // the prediction, no reply yet
    EXPECT_EQ(model.measured().at(0), 1.0);
    EXPECT_DOUBLE_EQ(model.strain_energy(), 0.5 * 100 * 0.1 * 0.1);  // the measurement point's spring
    EXPECT_EQ(model.advance(1e-3, {up(5.0)}).at(0).position.z, 0.2);
  }
  EXPECT_EQ(codes, (std::vector<uint8_t>{6, 6, 5}));
  EXPECT_DOUBLE_EQ(fz[0], 1.0);        // preload, no sine at t = 0
  EXPECT_NEAR(fz[1], 5.0 + 2.0, 1e-9); // the wrench of [0, 1 ms] plus the sine at 1 ms
}

TEST(MbdynStructure, TightIteratesUntilMbdynSettlesThenRepliesConverged) {
  const std::string socket = temp_path("tight.sock"), input = temp_path("tight.mbd");
  const MbcLayout l = layout(1);
  std::vector<uint8_t> codes;
  {
    ScriptedMbdyn mbdyn(socket, [&](MbcChannel& c) {
      answer_negotiation(c, 8);
      NodalForces f;
      for (double z : {0.0, 0.0}) {  // initial derivatives: two equal iterates
        send_kinematics(c, 2, l, at_height(l, z));
        codes.push_back(read_reply(c, l, &f));
      }
      for (double z : {0.05, 0.1, 0.1}) {  // step 1: prediction, correction, settled
        send_kinematics(c, 2, l, at_height(l, z));
        codes.push_back(read_reply(c, l, &f));
      }
      const uint8_t end = 5;
      c.write_bytes(&end, 1, "end");
    });
    MbdynStructure model(scenario_for(socket, MbdynModel::TIGHT, input));
    model.preload({up(0.0)});
    EXPECT_EQ(model.advance(1e-3, {up(3.0)}).at(0).position.z, 0.1);
    try {
      model.advance(1e-3, {up(3.0)});
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("MBDyn ended its simulation"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("final time"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(codes, (std::vector<uint8_t>{2, 6, 2, 2, 6}));
}

// TIGHT with the particles: each MBDyn iterate goes to the probe (the DEM repeating the
// interval), its wrench back as "not converged"; when the next iterate agrees, the same forces
// as "converged". The step ends in the probed iterate and books only its wrench's work.
TEST(MbdynStructure, TightProbesEveryIterateAndAcceptsTheLastProbed) {
  const std::string socket = temp_path("probe.sock"), input = temp_path("probe.mbd");
  const MbcLayout l = layout(1);
  std::vector<uint8_t> codes;
  std::vector<double> fz;
  std::vector<double> probed;
  {
    ScriptedMbdyn mbdyn(socket, [&](MbcChannel& c) {
      answer_negotiation(c, 8);
      NodalForces f;
      for (double z : {0.0, 0.0, 0.05, 0.1, 0.1 + 1e-13}) {  // t = 0 twice; step 1: prediction, 2 iterates
        send_kinematics(c, 2, l, at_height(l, z));
        codes.push_back(read_reply(c, l, &f));
        fz.push_back(f.f[2]);
      }
      send_kinematics(c, 2, l, at_height(l, 0.2));  // the next prediction
      codes.push_back(read_reply(c, l, &f));        // the adapter ends: ABORT
    });
    MbdynStructure model(scenario_for(socket, MbdynModel::TIGHT, input));
    model.preload({up(0.0)});
    const auto kin = model.advance_iterated(1e-3, [&](const std::vector<BodyKinematics>& trial) {
      probed.push_back(trial.at(0).position.z);
      return std::vector<BodyWrench>{up(100 * trial.at(0).position.z)};
    });
    EXPECT_EQ(kin.at(0).position.z, 0.1);  // the probed iterate, not MBDyn's last one
    EXPECT_EQ(model.measured().at(0), 1.0);
    EXPECT_DOUBLE_EQ(model.energy().damper_work, 10.0 * 0.1);  // the accepted wrench x displacement
  }
  EXPECT_EQ(probed, (std::vector<double>{0.05, 0.1}));
  EXPECT_EQ(codes, (std::vector<uint8_t>{2, 6, 2, 2, 6, 5}));
  EXPECT_NEAR(fz[2], 5.0 + 2.0, 1e-9);   // W(0.05) + the sine at 1 ms
  EXPECT_NEAR(fz[3], 10.0 + 2.0, 1e-9);  // W(0.1)
  EXPECT_NEAR(fz[4], 10.0 + 2.0, 1e-9);  // converged: the same forces
}

TEST(MbdynStructure, TightThatDoesNotSettleNamesTheLimitAndTheField) {
  const std::string socket = temp_path("nosettle.sock"), input = temp_path("nosettle.mbd");
  const MbcLayout l = layout(1);
  Scenario s = scenario_for(socket, MbdynModel::TIGHT, input);
  s.mutable_structure()->mutable_mbdyn()->set_tight_max_iterations(3);
  ScriptedMbdyn mbdyn(socket, [&](MbcChannel& c) {
    answer_negotiation(c, 8);
    NodalForces f;
    for (double z : {0.0, 0.0, 0.1, 0.2, 0.1, 0.2}) {  // step 1 flips between two iterates
      send_kinematics(c, 2, l, at_height(l, z));
      read_reply(c, l, &f);
    }
  });
  try {
    MbdynStructure model(s);
    model.preload({up(0.0)});
    model.advance_iterated(1e-3, [](const std::vector<BodyKinematics>&) { return std::vector<BodyWrench>{up(1)}; });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("structure.mbdyn.tight_max_iterations = 3"), std::string::npos) << m;
    EXPECT_NE(m.find("in position"), std::string::npos) << m;
    EXPECT_NE(m.find("tight_tolerance = 1e-9"), std::string::npos) << m;
  }
}

TEST(MbdynStructure, ANodeMissingFromMbdynIsNamed) {
  const std::string socket = temp_path("label.sock"), input = temp_path("label.mbd");
  const MbcLayout l = layout(1);
  ScriptedMbdyn mbdyn(socket, [&](MbcChannel& c) {
    answer_negotiation(c, 8);
    NodalKinematics k = at_height(l, 0);
    k.labels = {8};
    send_kinematics(c, 6, l, k);
  });
  try {
    MbdynStructure model(scenario_for(socket, MbdynModel::LOOSE, input));
    EXPECT_EQ(model.kinematics().at(0).position.z, 0.0);  // MBDyn not started yet: at rest
    model.preload({BodyWrench{}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not list node 7"), std::string::npos) << e.what();
  }
}

TEST(MbdynValidate, TimeStepMismatchNamesBothValuesAndTheFile) {
  const std::string input = temp_path("dt.mbd");
  Scenario s = scenario_for(temp_path("dt.sock"), MbdynModel::LOOSE, input);
  s.mutable_structure()->mutable_mbdyn()->set_time_step(2e-3);
  s.mutable_scene()->mutable_time_step()->set_absolute(2e-4);
  std::string all;
  for (const SceneProblem& p : validate_mbdyn(s)) all += p.field + ": " + p.message + "\n";
  EXPECT_NE(all.find("structure.mbdyn.time_step"), std::string::npos) << all;
  EXPECT_NE(all.find("time step: 0.001"), std::string::npos) << all;
  EXPECT_NE(all.find(input), std::string::npos) << all;
}

std::string problems_of(const Scenario& s) {
  std::string all;
  for (const SceneProblem& p : validate_mbdyn(s)) all += p.field + " = " + p.value + ": " + p.message + "\n";
  return all;
}

TEST(MbdynValidate, TightNeedsTheSerialScheme) {
  Scenario s = scenario_for(temp_path("par.sock"), MbdynModel::TIGHT, temp_path("par.mbd"));
  EXPECT_EQ(problems_of(s), "");
  s.mutable_coupling()->set_scheme(Coupling::PARALLEL);
  const std::string all = problems_of(s);
  EXPECT_NE(all.find("coupling.scheme = PARALLEL"), std::string::npos) << all;
  EXPECT_NE(all.find("write scheme: SERIAL"), std::string::npos) << all;
}

// Every case's MBDyn listens on the input's one socket.
TEST(MbdynValidate, SeveralCasesRunOneAfterAnother) {
  Scenario s = scenario_for(temp_path("cases.sock"), MbdynModel::LOOSE, temp_path("cases.mbd"));
  for (double g : {0.5, 1.0, 2.0}) s.mutable_control()->mutable_amplitude_control()->mutable_level()->add_values(g);
  const std::string all = problems_of(s);
  EXPECT_NE(all.find("control.concurrent_cases = 0: the 3 cases"), std::string::npos) << all;
  EXPECT_NE(all.find("write concurrent_cases: 1"), std::string::npos) << all;
  s.mutable_control()->set_concurrent_cases(1);
  EXPECT_EQ(problems_of(s), "");
}

}  // namespace
}  // namespace pdsim::mbdyn
