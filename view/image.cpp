#include "view/image.h"

#include <algorithm>

#include "motion/error.h"
#include "motion/file_io.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

namespace puppetry::view {

std::string png_bytes(const Image& image) {
  std::string out;
  auto append = [](void* context, void* data, int size) { static_cast<std::string*>(context)->append(static_cast<char*>(data), size); };
  if (!stbi_write_png_to_func(append, &out, image.width, image.height, 3, image.rgb.data(), image.width * 3)) {
    throw std::runtime_error("PNG encoding failed");
  }
  return out;
}

void write_png(const std::string& path, const Image& image) { motion::write_file_atomic(path, png_bytes(image)); }

Image read_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!pixels) throw motion::Error(path + ": not a PNG image (" + stbi_failure_reason() + ")");
  Image image{w, h, std::vector<uint8_t>(pixels, pixels + static_cast<size_t>(w) * h * 3)};
  stbi_image_free(pixels);
  return image;
}

Image contact_sheet(const std::vector<Image>& tiles, int columns) {
  if (tiles.empty()) return {};
  constexpr int kGap = 2;
  const int w = tiles[0].width, h = tiles[0].height, n = static_cast<int>(tiles.size());
  columns = std::clamp(columns, 1, n);
  const int rows = (n + columns - 1) / columns;
  Image sheet{columns * w + (columns - 1) * kGap, rows * h + (rows - 1) * kGap, {}};
  sheet.rgb.assign(static_cast<size_t>(sheet.width) * sheet.height * 3, 255);
  for (int i = 0; i < n; ++i) {
    const int x0 = (i % columns) * (w + kGap), y0 = (i / columns) * (h + kGap);
    for (int y = 0; y < h; ++y) {
      std::copy_n(tiles[i].at(0, y), static_cast<size_t>(w) * 3, &sheet.rgb[(static_cast<size_t>(y0 + y) * sheet.width + x0) * 3]);
    }
  }
  return sheet;
}

}  // namespace puppetry::view
