#include "walkex/terrain/export.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <png.h>

namespace walkex::terrain {
namespace {

/// Heights → 0…65535, and the sentence that says how to undo it.
std::vector<std::uint16_t> quantise(const HeightField& f, std::string& scale_note) {
  const double lo = f.minHeight(), hi = f.maxHeight();
  const double span = hi > lo ? hi - lo : 1.0;
  std::ostringstream os;
  os.precision(9);
  os << "walkex height field: z = " << lo << " + v/65535 * " << (hi - lo) << " m; origin ("
     << f.x0() << ", " << f.y0() << ") m; resolution " << f.resolution()
     << " m; first row is y max";
  scale_note = os.str();
  std::vector<std::uint16_t> v(static_cast<size_t>(f.nx()) * f.ny());
  size_t k = 0;
  for (int j = f.ny() - 1; j >= 0; --j)  // image rows from north (y max) to south
    for (int i = 0; i < f.nx(); ++i)
      v[k++] = static_cast<std::uint16_t>(std::lround((f.at(i, j) - lo) / span * 65535.0));
  return v;
}

void commit(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot be written (" + ec.message() + ")");
  }
}

}  // namespace

void writePgm16(const HeightField& field, const std::string& path) {
  std::string note;
  const auto v = quantise(field, note);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot be opened for writing");
    out << "P5\n# " << note << "\n" << field.nx() << " " << field.ny() << "\n65535\n";
    for (std::uint16_t x : v) {  // PGM samples above 255 are big-endian
      const char b[2] = {static_cast<char>(x >> 8), static_cast<char>(x & 0xff)};
      out.write(b, 2);
    }
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  commit(tmp, path);
}

void writePng16(const HeightField& field, const std::string& path) {
  std::string note;
  const auto v = quantise(field, note);
  const std::string tmp = path + ".tmp";
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) throw std::runtime_error(path + ": cannot be opened for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::filesystem::remove(tmp);
    throw std::runtime_error(path + ": PNG encoding failed");
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, field.nx(), field.ny(), 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = const_cast<char*>("Description");
  text.text = const_cast<char*>(note.c_str());
  png_set_text(png, info, &text, 1);
  png_write_info(png, info);
  png_set_swap(png);  // PNG is big-endian; our samples are host order
  for (int r = 0; r < field.ny(); ++r)
    png_write_row(
        png, reinterpret_cast<png_const_bytep>(v.data() + static_cast<size_t>(r) * field.nx()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) throw std::runtime_error(path + ": write failed");
  commit(tmp, path);
}

void writeCsv(const HeightField& field, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot be opened for writing");
    out << "x_m,y_m,z_m\n";
    char line[96];
    for (int j = 0; j < field.ny(); ++j)
      for (int i = 0; i < field.nx(); ++i) {
        std::snprintf(line, sizeof line, "%.4f,%.4f,%.6f\n", field.x0() + i * field.resolution(),
                      field.y0() + j * field.resolution(), field.at(i, j));
        out << line;
      }
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  commit(tmp, path);
}

}  // namespace walkex::terrain
