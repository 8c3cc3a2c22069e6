// Exports read back: PGM and PNG heights within one quantisation step, CSV row for row, and no
// temporary file left behind.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <png.h>

#include "walkex/terrain/export.hpp"

namespace walkex::terrain {
namespace {

HeightField field() {
  HeightField h(-1.0, 2.0, 0.5, 7, 5);
  for (int j = 0; j < h.ny(); ++j)
    for (int i = 0; i < h.nx(); ++i) h.at(i, j) = 0.1 * i - 0.3 * j + 0.05 * i * j;
  return h;
}

std::filesystem::path scratch(const char* name) {
  auto dir = std::filesystem::temp_directory_path() / ("walkex_export_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(Export, Pgm16RoundTripsWithinOneStep) {
  const HeightField h = field();
  const auto path = scratch("h.pgm");
  writePgm16(h, path.string());
  std::ifstream in(path, std::ios::binary);
  std::string magic, comment;
  in >> magic;
  in.get();
  std::getline(in, comment);
  int nx, ny, maxval;
  in >> nx >> ny >> maxval;
  in.get();
  ASSERT_EQ(magic, "P5");
  ASSERT_EQ(nx, 7);
  ASSERT_EQ(ny, 5);
  ASSERT_EQ(maxval, 65535);
  const double lo = h.minHeight(), span = h.maxHeight() - h.minHeight();
  for (int row = 0; row < ny; ++row)
    for (int i = 0; i < nx; ++i) {
      unsigned char b[2];
      in.read(reinterpret_cast<char*>(b), 2);
      const double z = lo + (b[0] << 8 | b[1]) / 65535.0 * span;
      EXPECT_NEAR(z, h.at(i, ny - 1 - row), span / 65535.0) << i << "," << row;
    }
  EXPECT_NE(comment.find("first row is y max"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(Export, Png16RoundTripsWithinOneStep) {
  const HeightField h = field();
  const auto path = scratch("h.png");
  writePng16(h, path.string());
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&img, path.c_str()));
  img.format = PNG_FORMAT_LINEAR_Y;  // 16-bit gray, linear
  std::vector<png_uint_16> buf(PNG_IMAGE_SIZE(img) / 2);
  ASSERT_TRUE(png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr));
  ASSERT_EQ(img.width, 7u);
  ASSERT_EQ(img.height, 5u);
  const double lo = h.minHeight(), span = h.maxHeight() - h.minHeight();
  for (int row = 0; row < 5; ++row)
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(lo + buf[row * 7 + i] / 65535.0 * span, h.at(i, 4 - row), span / 65535.0 + 1e-12);
}

TEST(Export, CsvHasOneRowPerVertex) {
  const HeightField h = field();
  const auto path = scratch("h.csv");
  writeCsv(h, path.string());
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x_m,y_m,z_m");
  int rows = 0;
  double x, y, z;
  char c1, c2;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    ss >> x >> c1 >> y >> c2 >> z;
    const int i = static_cast<int>(std::lround((x + 1.0) / 0.5)),
              j = static_cast<int>(std::lround((y - 2.0) / 0.5));
    EXPECT_NEAR(z, h.at(i, j), 1e-6);
    ++rows;
  }
  EXPECT_EQ(rows, 35);
}

TEST(Export, UnwritablePathThrowsAndLeavesNothing) {
  EXPECT_THROW(writeCsv(field(), "/nonexistent-dir/h.csv"), std::runtime_error);
  EXPECT_THROW(writePgm16(field(), "/nonexistent-dir/h.pgm"), std::runtime_error);
  EXPECT_THROW(writePng16(field(), "/nonexistent-dir/h.png"), std::runtime_error);
}

}  // namespace
}  // namespace walkex::terrain
