// One filled-in sample of every wire message, for round-trip tests and the test peer.
#pragma once

#include <string>

#include "wire.pb.h"

namespace pdsim::transport::testing {

wire::Header sample_header(const std::string& run_id, uint32_t case_id, uint64_t step);
wire::Kinematics sample_kinematics(const std::string& run_id, uint32_t case_id, uint64_t step);
wire::Wrench sample_wrench(const std::string& run_id, uint32_t case_id, uint64_t step);
wire::WindowReport sample_window_report(const std::string& run_id, uint32_t case_id);
wire::WindowCommand sample_window_command(const std::string& run_id, uint32_t case_id);
wire::CaseAssignment sample_case_assignment(const std::string& run_id, uint32_t case_id);
wire::ServiceStatus sample_service_status(const std::string& run_id, uint32_t case_id);
wire::Telemetry sample_telemetry(const std::string& run_id, uint32_t case_id);

}  // namespace pdsim::transport::testing
