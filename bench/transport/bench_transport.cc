// pdsim-bench-transport [--exchanges N] [--warmup N] [--spin-us US] [--dds-config FILE]
//   1. encoding: protobuf serialise + parse of a 1-body Kinematics and Wrench, ns per message,
//      and the envelope's MAC;
//   2. round trip: the structure side writes Kinematics(k), a second process (this program with
//      --responder) answers Wrench(k); median and 99th percentile over N exchanges. Both sides
//      hold a run's secret, as a run's services do: every envelope is signed and checked.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "process/spawn.h"
#include "transport/envelope_mac.h"
#include "transport/transport.h"

namespace pdsim::transport {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTimeout = std::chrono::seconds(10);
constexpr int kEncodeIterations = 1000000;

void set(wire::Vec3* v, double x, double y, double z) {
  v->set_x(x);
  v->set_y(y);
  v->set_z(z);
}

wire::Kinematics one_body_kinematics(const Participant& p, uint64_t step) {
  wire::Kinematics message;
  *message.mutable_header() = p.header(0, step, 0, 1e-4 * static_cast<double>(step));
  wire::BodyKinematics* body = message.add_bodies();
  set(body->mutable_position(), 1e-3, 2e-3, 9e-3);
  set(body->mutable_velocity(), 0.1, 0.2, -0.85);
  set(body->mutable_acceleration(), 1.0, 2.0, -79.9);
  for (double m : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0})
    body->mutable_rotation_matrix()->add_m(m);
  set(body->mutable_omega(), 0.01, 0.02, 0.1);
  set(body->mutable_alpha(), 0.1, 0.2, 0.3);
  return message;
}

wire::Wrench one_body_wrench(const Participant& p, uint64_t step) {
  wire::Wrench message;
  *message.mutable_header() = p.header(0, step, 0, 1e-4 * static_cast<double>(step));
  wire::BodyWrench* body = message.add_bodies();
  set(body->mutable_mean_force(), 0.1, -0.2, 3.5);
  set(body->mutable_mean_moment(), 0.001, 0.01, 0.002);
  set(body->mutable_end_force(), 0.2, -0.1, 4.0);
  set(body->mutable_end_moment(), 0.002, 0.02, 0.001);
  message.mutable_dissipation()->set_normal_damping(1.5e-4);
  message.mutable_dissipation()->set_tangential_damping(0.3e-4);
  message.mutable_dissipation()->set_sliding_friction(0.7e-4);
  message.set_dem_steps(45);
  return message;
}

// ns per serialise + parse, buffers and messages reused as the Writer/Reader do.
template <class Msg>
double encode_ns(const Msg& message) {
  std::string buffer;
  Msg parsed;
  const auto start = Clock::now();
  for (int i = 0; i < kEncodeIterations; ++i) {
    message.SerializeToString(&buffer);
    parsed.ParseFromString(buffer);
  }
  const std::chrono::duration<double, std::nano> elapsed = Clock::now() - start;
  return elapsed.count() / kEncodeIterations;
}

// The MAC a run's writer adds to an envelope carrying `message` (a reader computes it again).
template <class Msg>
double mac_ns(const Msg& message) {
  const std::string payload = message.SerializeAsString();
  const RunSecret secret = generate_run_secret();
  const EnvelopeFields fields{"bench-run", 0, "bench-structure", "bench-structure", 1, "pdsim_kinematics", payload};
  uint8_t sink = 0;
  const auto start = Clock::now();
  for (int i = 0; i < kEncodeIterations; ++i) sink ^= envelope_mac(secret, fields)[0];
  const std::chrono::duration<double, std::nano> elapsed = Clock::now() - start;
  if (sink == 0x5a) std::printf(" ");  // keeps the loop
  return elapsed.count() / kEncodeIterations;
}

// The DEM side: answers every Kinematics(k) with Wrench(k) until the last step.
int respond(const std::string& run_id, uint64_t last_step, long spin_us, int secret_fd) {
  Participant dem(run_id, "bench-dem", read_run_secret_fd(secret_fd));
  ReaderOptions options;
  options.spin = std::chrono::microseconds(spin_us);
  Reader<wire::Kinematics> kinematics(dem, options);
  Writer<wire::Wrench> wrench(dem);
  if (!wrench.wait_for_readers(1, kTimeout)) return 1;
  for (uint64_t step = 1; step <= last_step; ++step) {
    kinematics.expect_step("bench-structure", 0, step, kTimeout);
    wrench.write(one_body_wrench(dem, step));
  }
  return 0;
}

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(fraction * static_cast<double>(values.size() - 1))];
}

pid_t spawn_responder(const std::string& run_id, uint64_t last_step, long spin_us, const RunSecret& secret) {
  try {
    const process::UniqueFd pipe(secret_pipe(secret));
    process::SpawnOptions options;
    options.pass_fds = {pipe.get()};
    return process::spawn({"/proc/self/exe", "--responder", run_id, std::to_string(last_step), std::to_string(spin_us),
                           std::to_string(pipe.get())},
                          options);
  } catch (const std::exception& e) {
    throw TransportError(std::string("cannot start the responder process: ") + e.what());
  }
}

// The structure side: returns the round-trip times of the measured exchanges, in us.
std::vector<double> round_trips(int warmup, int exchanges, long spin_us) {
  const std::string run_id = "bench-" + std::to_string(::getpid());
  const uint64_t last_step = static_cast<uint64_t>(warmup + exchanges);
  const RunSecret secret = generate_run_secret();
  Participant structure(run_id, "bench-structure", secret);
  Writer<wire::Kinematics> kinematics(structure);
  ReaderOptions options;
  options.spin = std::chrono::microseconds(spin_us);
  Reader<wire::Wrench> wrench(structure, options);
  const pid_t responder = spawn_responder(run_id, last_step, spin_us, secret);
  if (!kinematics.wait_for_readers(1, kTimeout)) throw TransportError("no responder reader");
  while (wrench.alive_writers() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<double> times;
  times.reserve(static_cast<size_t>(exchanges));
  for (uint64_t step = 1; step <= last_step; ++step) {
    const wire::Kinematics message = one_body_kinematics(structure, step);  // built outside the clock
    const auto start = Clock::now();
    kinematics.write(message);
    wrench.expect_step("bench-dem", 0, step, kTimeout);
    const std::chrono::duration<double, std::micro> elapsed = Clock::now() - start;
    if (step > static_cast<uint64_t>(warmup)) times.push_back(elapsed.count());
  }
  if (!process::wait_exit(responder, kTimeout)) process::stop(responder, std::chrono::milliseconds(0));
  return times;
}

int bench(int warmup, int exchanges, long spin_us) {
  Participant local("bench-encode", "bench");
  std::printf("encoding (serialise + parse, 1 body): Kinematics %.0f ns, Wrench %.0f ns\n",
              encode_ns(one_body_kinematics(local, 1)), encode_ns(one_body_wrench(local, 1)));
  std::printf("wire size: Kinematics %zu B, Wrench %zu B\n",
              one_body_kinematics(local, 1).ByteSizeLong(), one_body_wrench(local, 1).ByteSizeLong());
  std::printf("envelope MAC (HMAC-SHA256, made by the writer, again by each reader): Kinematics %.0f ns, Wrench %.0f ns\n",
              mac_ns(one_body_kinematics(local, 1)), mac_ns(one_body_wrench(local, 1)));
  const std::vector<double> times = round_trips(warmup, exchanges, spin_us);
  std::printf("round trip Kinematics -> Wrench (reader spin %ld us) over %zu exchanges (after %d warm-up): "
              "median %.1f us, p90 %.1f us, p99 %.1f us, max %.1f us\n",
              spin_us, times.size(), warmup, percentile(times, 0.5), percentile(times, 0.9),
              percentile(times, 0.99), *std::max_element(times.begin(), times.end()));
  return 0;
}

}  // namespace
}  // namespace pdsim::transport

int main(int argc, char** argv) {
  using namespace pdsim::transport;
  try {
    if (argc == 6 && std::string(argv[1]) == "--responder")
      return respond(argv[2], std::strtoull(argv[3], nullptr, 10), std::atol(argv[4]), std::atoi(argv[5]));
    int warmup = 2000, exchanges = 20000;
    long spin_us = 0;
    std::string dds_config;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string flag = argv[i];
      if (flag == "--exchanges") exchanges = std::atoi(argv[i + 1]);
      else if (flag == "--warmup") warmup = std::atoi(argv[i + 1]);
      else if (flag == "--spin-us") spin_us = std::atol(argv[i + 1]);
      else if (flag == "--dds-config") dds_config = argv[i + 1];
    }
    std::printf("DDS config: %s\n", configure_dds(dds_config).c_str());
    return bench(warmup, exchanges, spin_us);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pdsim-bench-transport: %s\n", error.what());
    return 1;
  }
}
