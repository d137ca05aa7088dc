// Device memory owned RAII-style, and CUDA errors turned into exceptions that say what failed.
#pragma once

#include <cuda_runtime_api.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace pdsim::cuda {

inline void check(cudaError_t err, const char* what) {
  if (err != cudaSuccess)
    throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(err));
}

template <class V>
class DeviceBuffer {
 public:
  using value_type = V;
  DeviceBuffer() = default;
  explicit DeviceBuffer(size_t count) { resize(count); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  ~DeviceBuffer() { if (ptr_) cudaFree(ptr_); }

  void resize(size_t count) {
    if (ptr_) cudaFree(ptr_);
    ptr_ = nullptr;
    count_ = count;
    if (!count) return;
    check(cudaMalloc(reinterpret_cast<void**>(&ptr_), count * sizeof(V)), "allocating device memory");
    // Waited for: the transfers below run on a non-blocking stream, which a pending clear on
    // the legacy stream would not hold back.
    check(cudaMemset(ptr_, 0, count * sizeof(V)), "clearing device memory");
    check(cudaStreamSynchronize(cudaStreamLegacy), "clearing device memory");
  }
  // Transfers in `stream`'s order, waited for: after the work already queued on it. The engine's
  // stream is non-blocking, so a plain cudaMemcpy would not wait for that work: a download right
  // after an advance could read storage its closing re-sort was still permuting (one grain's
  // position with another's id).
  void upload(cudaStream_t stream, const std::vector<V>& host, size_t offset = 0) {
    if (host.empty()) return;
    check(cudaMemcpyAsync(ptr_ + offset, host.data(), host.size() * sizeof(V), cudaMemcpyHostToDevice, stream),
          "upload");
    check(cudaStreamSynchronize(stream), "upload");
  }
  void download(cudaStream_t stream, std::vector<V>* host, size_t offset, size_t count) const {
    host->resize(count);
    if (!count) return;
    check(cudaMemcpyAsync(host->data(), ptr_ + offset, count * sizeof(V), cudaMemcpyDeviceToHost, stream),
          "download");
    check(cudaStreamSynchronize(stream), "download");
  }
  V* get() const { return ptr_; }
  size_t size() const { return count_; }
  size_t bytes() const { return count_ * sizeof(V); }

 private:
  V* ptr_ = nullptr;
  size_t count_ = 0;
};

}  // namespace pdsim::cuda
