#include "control/device_placement.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <queue>
#include <stdexcept>

namespace pdsim {
namespace {

// A list as the source writes it: "devices: [0, 1]" or "--devices 0,1".
std::string written(const DeviceSource& source, const std::vector<int>& devices) {
  if (source.indexed) {
    std::string text;
    for (int d : devices) text += (text.empty() ? "" : ", ") + std::to_string(d);
    return "devices: [" + text + "]";
  }
  return source.field + " " + device_list_text(devices);
}

// The first devices of `count` (two at most), as a fix: what to write instead.
std::string example(const DeviceSource& source, int count) {
  return written(source, count == 1 ? std::vector<int>{0} : std::vector<int>{0, 1});
}

std::string field_at(const DeviceSource& source, size_t i) {
  return source.indexed ? source.field + "[" + std::to_string(i) + "]" : source.field;
}

// What to do about an index beyond the devices found.
std::string beyond(const DevicesFound& found, const DeviceSource& source) {
  if (found.count == 0) return found.what + "; unset CUDA_VISIBLE_DEVICES, or run with --devices none";
  return found.what + " (0-" + std::to_string(found.count - 1) + "); give indices below " +
         std::to_string(found.count) + ", e.g. " + example(source, found.count) +
         ", or run with --devices auto for all of them";
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

int to_index(const std::string& digits, const std::string& text) {
  if (digits.size() > 6) throw std::invalid_argument("--devices " + text + ": `" + digits + "` is not a device index");
  return std::stoi(digits);
}

// One item of the flag: "3", "-1" (left for device_problems to refuse), or a range "0-3".
void add_item(const std::string& item, const std::string& text, std::vector<int>* out) {
  const bool negative = item.size() > 1 && item[0] == '-';
  if (all_digits(negative ? item.substr(1) : item)) {
    const int v = to_index(negative ? item.substr(1) : item, text);
    out->push_back(negative ? -v : v);
    return;
  }
  const size_t dash = item.find('-');
  const std::string lo = item.substr(0, dash), hi = dash == std::string::npos ? "" : item.substr(dash + 1);
  if (!all_digits(lo) || !all_digits(hi))
    throw std::invalid_argument("--devices " + text + ": `" + item +
                                "` is not a device index; give CUDA device indices separated by commas "
                                "(--devices 0,1,2), a range (--devices 0-3), auto (every CUDA device) or none");
  const int a = to_index(lo, text), b = to_index(hi, text);
  if (b < a)
    throw std::invalid_argument("--devices " + text + ": the range `" + item + "` runs backwards; write it low-high, e.g. " +
                                std::to_string(b) + "-" + std::to_string(a));
  for (int d = a; d <= b; ++d) out->push_back(d);
}

}  // namespace

const DeviceSource& scenario_devices() {
  static const DeviceSource s{"control.devices", true};
  return s;
}

const DeviceSource& flag_devices() {
  static const DeviceSource s{"--devices", false};
  return s;
}

std::vector<SceneProblem> device_problems(const std::vector<int>& devices, const DeviceSource& source,
                                          const DevicesFound& found) {
  std::vector<SceneProblem> problems;
  std::map<int, size_t> first;  // device -> where it was first named
  for (size_t i = 0; i < devices.size(); ++i) {
    const int d = devices[i];
    const std::string value = std::to_string(d);
    if (d < 0) {
      problems.push_back({field_at(source, i), value,
                          "device " + value + " is negative: CUDA numbers its devices from 0; give indices >= 0, e.g. " +
                              example(source, found.count)});
      continue;
    }
    const auto [it, fresh] = first.emplace(d, i);
    if (!fresh) {
      problems.push_back({field_at(source, i), value,
                          "device " + value + " is named twice" +
                              (source.indexed ? " (also " + field_at(source, it->second) + ")" : "") +
                              "; name each device once, e.g. " + example(source, found.count) +
                              ", and raise control.concurrent_cases to run several cases on each device"});
      continue;
    }
    if (found.count >= 0 && d >= found.count)
      problems.push_back({field_at(source, i), value, "there is no device " + value + ": " + beyond(found, source)});
  }
  return problems;
}

DeviceFlag parse_device_flag(const std::string& text) {
  DeviceFlag flag;
  if (text == "auto") flag.kind = DeviceFlag::kAuto;
  if (text == "none") flag.kind = DeviceFlag::kNone;
  if (flag.kind != DeviceFlag::kList) return flag;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    add_item(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), text, &flag.devices);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return flag;
}

std::string device_list_text(const std::vector<int>& devices) {
  std::string text;
  for (int d : devices) text += (text.empty() ? "" : ",") + std::to_string(d);
  return text;
}

size_t least_loaded(const std::vector<int>& load) {
  return static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
}

DevicePool::DevicePool(std::vector<int> devices) : devices_(std::move(devices)), load_(devices_.size(), 0) {
  if (devices_.empty()) throw std::invalid_argument("DevicePool: no devices");
}

int DevicePool::acquire() {
  const size_t k = least_loaded(load_);
  ++load_[k];
  return devices_[k];
}

void DevicePool::release(int device) { --load_[position(device)]; }

int DevicePool::load(int device) const { return load_[position(device)]; }

size_t DevicePool::position(int device) const {
  const auto it = std::find(devices_.begin(), devices_.end(), device);
  if (it == devices_.end()) throw std::invalid_argument("DevicePool: device " + std::to_string(device) + " is not in the pool");
  return static_cast<size_t>(it - devices_.begin());
}

std::vector<int> place_cases(const std::vector<double>& durations, const std::vector<int>& devices,
                             unsigned concurrent) {
  DevicePool pool(devices);
  std::vector<int> placed(durations.size(), -1);
  // Running cases by end time (then case index: of two ending at once, the earlier case
  // frees its device first, as a deterministic stand-in for the orchestrator's race).
  using Running = std::pair<double, size_t>;
  std::priority_queue<Running, std::vector<Running>, std::greater<Running>> running;
  double now = 0;
  for (size_t k = 0; k < durations.size(); ++k) {
    if (running.size() >= std::max(1u, concurrent)) {
      now = running.top().first;
      pool.release(placed[running.top().second]);
      running.pop();
    }
    placed[k] = pool.acquire();
    running.push({now + durations[k], k});
  }
  return placed;
}

}  // namespace pdsim
