#include "retarget/tensor_file.h"

#include <array>
#include <cstring>
#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry::retarget {

namespace {

using nlohmann::json;

uint32_t crc32(const char* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ static_cast<unsigned char>(data[i])) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T get(const std::string& in, size_t& at, const std::string& path, const std::string& kind) {
  if (at + sizeof(T) > in.size()) throw motion::Error(path + ": truncated " + kind + " file");
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  at += sizeof(T);
  return value;
}

}  // namespace

void write_tensor_file(const std::string& path, const std::string& magic, uint32_t version, const TensorFile& file) {
  json header = json::parse(file.header_json);
  std::string payload;
  json list = json::array();
  for (const auto& [name, t] : file.tensors) {
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    const bool integer = c.scalar_type() == torch::kLong;
    const torch::Tensor data = integer ? c : c.to(torch::kFloat);
    list.push_back({{"name", name}, {"shape", c.sizes().vec()}, {"dtype", integer ? "i64" : "f32"}, {"offset", payload.size()}});
    payload.append(static_cast<const char*>(data.data_ptr()), data.numel() * data.element_size());
  }
  header["tensors"] = list;
  const std::string head = header.dump();
  std::string out = magic;
  put<uint32_t>(out, version);
  put<uint64_t>(out, head.size());
  out += head;
  put<uint64_t>(out, payload.size());
  out += payload;
  put<uint32_t>(out, crc32(out.data(), out.size()));
  motion::write_file_atomic(path, out);
}

TensorFile read_tensor_file(const std::string& path, const std::string& magic, uint32_t version, const std::string& kind) {
  const std::string in = motion::read_file(path);
  const std::string tag = magic.substr(0, magic.size() - 1);
  if (in.size() < magic.size() || in.compare(0, magic.size(), magic) != 0)
    throw motion::Error(path + ": not a Puppetry " + kind + " (no " + tag + " header)");
  size_t at = magic.size();
  const uint32_t found = get<uint32_t>(in, at, path, kind);
  if (found != version)
    throw motion::Error(path + ": " + kind + " file version " + std::to_string(found) + "; this build reads version " +
                        std::to_string(version));
  if (in.size() < at + 4) throw motion::Error(path + ": truncated " + kind + " file");
  uint32_t stored = 0;
  std::memcpy(&stored, in.data() + in.size() - 4, 4);
  if (crc32(in.data(), in.size() - 4) != stored)
    throw motion::Error(path + ": corrupted or truncated " + kind + " file (checksum mismatch)");
  const uint64_t head_size = get<uint64_t>(in, at, path, kind);
  if (head_size > in.size() - at) throw motion::Error(path + ": truncated " + kind + " file");
  const std::string head = in.substr(at, head_size);
  at += head_size;
  const uint64_t payload_size = get<uint64_t>(in, at, path, kind);
  if (payload_size != in.size() - at - 4) throw motion::Error(path + ": payload size does not match the file");
  const char* payload = in.data() + at;
  TensorFile file;
  try {
    json header = json::parse(head);
    for (const json& t : header.at("tensors")) {
      const std::string name = t.at("name").get<std::string>();
      const std::vector<int64_t> shape = t.at("shape").get<std::vector<int64_t>>();
      const bool integer = t.at("dtype").get<std::string>() == "i64";
      const uint64_t offset = t.at("offset").get<uint64_t>();
      int64_t count = 1;
      for (int64_t d : shape) {
        if (d < 0) throw motion::Error(path + ": tensor '" + name + "' has a negative size");
        count *= d;
      }
      const uint64_t bytes = static_cast<uint64_t>(count) * (integer ? 8 : 4);
      if (offset > payload_size || bytes > payload_size - offset) throw motion::Error(path + ": tensor '" + name + "' runs past the payload");
      torch::Tensor data = torch::empty(shape, integer ? torch::kLong : torch::kFloat);
      std::memcpy(data.data_ptr(), payload + offset, bytes);
      file.tensors.emplace_back(name, data);
    }
    header.erase("tensors");
    file.header_json = header.dump();
  } catch (const json::exception& e) {
    throw motion::Error(path + ": bad " + kind + " header: " + e.what());
  }
  return file;
}

void load_tensors(std::map<std::string, torch::Tensor>& own, const TensorFile& file, const std::string& path,
                  std::map<std::string, torch::Tensor>* checkpoint) {
  size_t loaded = 0;
  torch::NoGradGuard no_grad;
  for (const auto& [name, data] : file.tensors) {
    if (name.rfind("checkpoint/", 0) == 0) {
      if (checkpoint) (*checkpoint)[name.substr(11)] = data;
      continue;
    }
    const auto it = own.find(name);
    if (it == own.end()) throw motion::Error(path + ": tensor '" + name + "' is not part of the network");
    if (it->second.sizes() != data.sizes())
      throw motion::Error(path + ": tensor '" + name + "' has the wrong shape for the network it describes");
    it->second.copy_(data);
    ++loaded;
  }
  if (loaded != own.size()) throw motion::Error(path + ": the file lacks some of the network's tensors");
}

}  // namespace puppetry::retarget
