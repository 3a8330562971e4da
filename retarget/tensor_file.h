// The container of every trained network's file: a 12-byte magic, a version, a JSON header, the
// tensors' bytes and a CRC-32 over all of it. Written atomically; read back with every fault
// (another kind of file, another version, truncation, corruption) named.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace puppetry::retarget {

struct TensorFile {
  std::string header_json;  // the file's own description; the tensors' list is added beside it
  std::vector<std::pair<std::string, torch::Tensor>> tensors;  // f32 (any float is stored as f32) or i64
};

// `magic` is 12 characters ending in '\n' ("PUPPETRY-AE\n"); `kind` names the file in errors
// ("autoencoder model").
void write_tensor_file(const std::string& path, const std::string& magic, uint32_t version, const TensorFile& file);
// Throws motion::Error naming `path`.
TensorFile read_tensor_file(const std::string& path, const std::string& magic, uint32_t version, const std::string& kind);

// Copies the file's tensors into a network's own (`own`, by name), each of the same shape, every
// one of them present; tensors named "checkpoint/…" go to `checkpoint` (dropped when null).
// Throws motion::Error naming `path` and the tensor.
void load_tensors(std::map<std::string, torch::Tensor>& own, const TensorFile& file, const std::string& path,
                  std::map<std::string, torch::Tensor>* checkpoint);

}  // namespace puppetry::retarget
