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
    if (count) check(cudaMalloc(reinterpret_cast<void**>(&ptr_), count * sizeof(V)), "allocating device memory");
    if (count) check(cudaMemset(ptr_, 0, count * sizeof(V)), "clearing device memory");
  }
  void upload(const std::vector<V>& host, size_t offset = 0) {
    if (!host.empty())
      check(cudaMemcpy(ptr_ + offset, host.data(), host.size() * sizeof(V), cudaMemcpyHostToDevice), "upload");
  }
  void download(std::vector<V>* host, size_t offset, size_t count) const {
    host->resize(count);
    if (count)
      check(cudaMemcpy(host->data(), ptr_ + offset, count * sizeof(V), cudaMemcpyDeviceToHost), "download");
  }
  V* get() const { return ptr_; }
  size_t size() const { return count_; }
  size_t bytes() const { return count_ * sizeof(V); }

 private:
  V* ptr_ = nullptr;
  size_t count_ = 0;
};

}  // namespace pdsim::cuda
