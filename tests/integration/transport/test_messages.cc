#include "test_messages.h"

namespace pdsim::transport::testing {
namespace {

void set(wire::Vec3* v, double x, double y, double z) {
  v->set_x(x);
  v->set_y(y);
  v->set_z(z);
}

}  // namespace

wire::Header sample_header(const std::string& run_id, uint32_t case_id, uint64_t step) {
  wire::Header header;
  header.set_run_id(run_id);
  header.set_case_id(case_id);
  header.set_step(step);
  header.set_window(static_cast<uint32_t>(step / 100));
  header.set_time(1e-3 * static_cast<double>(step));
  header.set_sender("tester");
  return header;
}

wire::Kinematics sample_kinematics(const std::string& run_id, uint32_t case_id, uint64_t step) {
  wire::Kinematics message;
  *message.mutable_header() = sample_header(run_id, case_id, step);
  wire::BodyKinematics* body = message.add_bodies();
  set(body->mutable_position(), 0.0, 0.0, 0.009);
  set(body->mutable_velocity(), 0.0, 0.0, -0.85);
  set(body->mutable_acceleration(), 0.0, 0.0, -79.9);
  for (double m : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0})
    body->mutable_rotation_matrix()->add_m(m);
  set(body->mutable_omega(), 0.0, 0.0, 0.1);
  set(body->mutable_alpha(), 0.0, 0.0, 0.0);
  return message;
}

wire::Wrench sample_wrench(const std::string& run_id, uint32_t case_id, uint64_t step) {
  wire::Wrench message;
  *message.mutable_header() = sample_header(run_id, case_id, step);
  wire::BodyWrench* body = message.add_bodies();
  set(body->mutable_mean_force(), 0.1, -0.2, 3.5);
  set(body->mutable_mean_moment(), 0.0, 0.01, 0.0);
  set(body->mutable_end_force(), 0.2, -0.1, 4.0);
  set(body->mutable_end_moment(), 0.0, 0.02, 0.0);
  message.mutable_dissipation()->set_normal_damping(1.5e-4);
  message.mutable_dissipation()->set_sliding_friction(0.7e-4);
  message.set_dem_steps(45);
  return message;
}

wire::WindowReport sample_window_report(const std::string& run_id, uint32_t case_id) {
  wire::WindowReport message;
  *message.mutable_header() = sample_header(run_id, case_id, 1200);
  message.set_response_rms(0.0064);
  message.set_response_amplitude(0.009);
  message.set_response_phase(-1.2);
  message.set_force_amplitude(25.0);
  message.set_frequency(15.0);
  message.set_energy_in(0.31);
  message.mutable_dissipated()->set_normal_damping(0.2);
  return message;
}

wire::WindowCommand sample_window_command(const std::string& run_id, uint32_t case_id) {
  wire::WindowCommand message;
  *message.mutable_header() = sample_header(run_id, case_id, 1200);
  message.set_action(wire::WindowCommand::CHECKPOINT);
  message.set_amplitude(30.0);
  message.set_frequency(15.5);
  return message;
}

wire::CaseAssignment sample_case_assignment(const std::string& run_id, uint32_t case_id) {
  wire::CaseAssignment message;
  *message.mutable_header() = sample_header(run_id, case_id, 0);
  message.set_role(wire::PARTICLE_SOLVER);
  message.set_service("dem-0");
  message.set_scene_path("scenarios/pmb-cylinder.pbtxt");
  return message;
}

wire::ServiceStatus sample_service_status(const std::string& run_id, uint32_t case_id) {
  wire::ServiceStatus message;
  *message.mutable_header() = sample_header(run_id, case_id, 77);
  message.set_role(wire::STRUCTURE);
  message.set_state(wire::ServiceStatus::RUNNING);
  message.set_message("advancing window 0");
  return message;
}

wire::Telemetry sample_telemetry(const std::string& run_id, uint32_t case_id) {
  wire::Telemetry message;
  *message.mutable_header() = sample_header(run_id, case_id, 4500);
  message.set_steps_per_second(2.5e5);
  message.set_response_rms(0.0063);
  message.set_force_amplitude(25.0);
  message.set_dissipated_energy(0.42);
  return message;
}

}  // namespace pdsim::transport::testing
