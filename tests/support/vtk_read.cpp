// Test helper: VTK XML reader (see vtk_read.h).
#include "support/vtk_read.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace skewframe::test {

namespace {

std::string attribute(const std::string& tag, const std::string& key) {
  const std::string k = " " + key + "=\"";
  const auto at = tag.find(k);
  if (at == std::string::npos) return "";
  const auto begin = at + k.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

std::uint64_t u64(const std::string& data, std::size_t at) {
  std::uint64_t v = 0;
  if (at + 8 <= data.size()) std::memcpy(&v, data.data() + at, 8);
  return v;
}

// The uncompressed bytes of the appended array at `offset` of `data`.
std::string inflate_array(const std::string& data, std::size_t offset) {
  const std::uint64_t blocks = u64(data, offset), block = u64(data, offset + 8), last = u64(data, offset + 16);
  std::size_t at = offset + 24 + 8 * blocks;
  std::string out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t packed = u64(data, offset + 24 + 8 * b);
    const std::uint64_t size = (b + 1 == blocks && last != 0) ? last : block;
    std::string chunk(size, '\0');
    uLongf got = static_cast<uLongf>(size);
    EXPECT_LE(at + packed, data.size()) << "block past the end of the appended data";
    if (at + packed > data.size()) return "";
    const int rc = uncompress(reinterpret_cast<Bytef*>(chunk.data()), &got,
                              reinterpret_cast<const Bytef*>(data.data() + at), static_cast<uLong>(packed));
    EXPECT_EQ(rc, Z_OK) << "zlib block " << b;
    EXPECT_EQ(got, size);
    out += chunk;
    at += packed;
  }
  return out;
}

std::vector<double> decode(const std::string& bytes, const std::string& type) {
  std::vector<double> v;
  auto take = [&](auto sample) {
    using T = decltype(sample);
    EXPECT_EQ(bytes.size() % sizeof(T), 0u) << type;
    for (std::size_t i = 0; i + sizeof(T) <= bytes.size(); i += sizeof(T)) {
      T x;
      std::memcpy(&x, bytes.data() + i, sizeof(T));
      v.push_back(static_cast<double>(x));
    }
  };
  if (type == "Float64") take(double{});
  else if (type == "Float32") take(float{});
  else if (type == "Int64") take(std::int64_t{});
  else if (type == "Int32") take(std::int32_t{});
  else if (type == "UInt8") take(std::uint8_t{});
  else ADD_FAILURE() << "unexpected DataArray type " << type;
  return v;
}

}  // namespace

const VtkArray* VtkFile::find(const std::string& name, const std::string& section) const {
  for (const VtkArray& a : arrays)
    if (a.name == name && (section.empty() || a.section == section)) return &a;
  return nullptr;
}

std::vector<double> VtkFile::operator()(const std::string& name, const std::string& section) const {
  const VtkArray* a = find(name, section);
  return a ? a->values : std::vector<double>{};
}

VtkFile read_vtk(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  VtkFile f;
  const auto appended_at = text.find("<AppendedData");
  f.xml = text.substr(0, appended_at);
  std::string data;  // the bytes after '_'
  if (appended_at != std::string::npos) {
    EXPECT_NE(text.find("encoding=\"raw\"", appended_at), std::string::npos);
    const auto us = text.find('_', appended_at);
    data = text.substr(us + 1);
    EXPECT_NE(f.xml.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(f.xml.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  }
  std::string section;
  for (std::size_t p = f.xml.find('<'); p != std::string::npos; p = f.xml.find('<', p + 1)) {
    const auto close = f.xml.find('>', p);
    const std::string tag = f.xml.substr(p, close - p + 1);
    for (const char* s : {"PointData", "CellData", "Points", "Cells", "Lines", "Verts", "Polys", "Strips"})
      if (tag.rfind(std::string("<") + s + ">", 0) == 0 || tag.rfind(std::string("<") + s + " ", 0) == 0) section = s;
    if (tag.rfind("<DataArray", 0) != 0) continue;
    VtkArray a;
    a.section = section;
    a.name = attribute(tag, "Name");
    a.type = attribute(tag, "type");
    a.format = attribute(tag, "format");
    const std::string nc = attribute(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::stoi(nc);
    if (a.format == "ascii") {
      const auto end = f.xml.find("</DataArray>", close);
      std::istringstream values(f.xml.substr(close + 1, end - close - 1));
      for (double x; values >> x;) a.values.push_back(x);
    } else if (a.format == "appended") {
      a.values = decode(inflate_array(data, std::stoull(attribute(tag, "offset"))), a.type);
    } else {
      ADD_FAILURE() << path << ": DataArray format '" << a.format << "'";
    }
    f.arrays.push_back(std::move(a));
  }
  return f;
}

}  // namespace skewframe::test
