// The VTK XML writer (see vtk_xml.h). Binary form: every non-empty DataArray is
// format="appended" with its offset into the AppendedData block (raw encoding, after
// the '_'); each array there is a UInt64 header [number of blocks, block size, size of
// the last block (0: full), compressed size of each block] followed by the blocks, each
// compressed by zlib (compress2) at its fastest level: on the 36k-triangle plate, the
// whole write took 1.0 s instead of 1.4 s (one thread) for VTK files 2-3% larger than at
// the default level. Empty arrays are written inline (format="ascii").
#include "skewframe/io/vtk_xml.h"

#include <zlib.h>

#include <bit>
#include <charconv>
#include <cstring>

#include "skewframe/core/errors.h"
#include "skewframe/io/output_error.h"

namespace skewframe::vtk {

namespace {

static_assert(std::endian::native == std::endian::little, "the VTK writer stores native little-endian bytes");

constexpr std::size_t kBlockSize = 32768;

const char* type_name(Type t) {
  switch (t) {
    case Type::Float64: return "Float64";
    case Type::Int64: return "Int64";
    case Type::Int32: return "Int32";
    case Type::UInt8: return "UInt8";
  }
  return "Float64";
}

// The array's values as little-endian bytes of its type.
std::string raw_bytes(const DataArray& a) {
  std::string b;
  switch (a.type) {
    case Type::Float64:
      b.resize(a.reals.size() * 8);
      if (!a.reals.empty()) std::memcpy(b.data(), a.reals.data(), b.size());
      break;
    case Type::Int64:
      b.resize(a.ints.size() * 8);
      if (!a.ints.empty()) std::memcpy(b.data(), a.ints.data(), b.size());
      break;
    case Type::Int32:
      b.resize(a.ints.size() * 4);
      for (std::size_t i = 0; i < a.ints.size(); ++i) {
        const auto v = static_cast<std::int32_t>(a.ints[i]);
        std::memcpy(b.data() + 4 * i, &v, 4);
      }
      break;
    case Type::UInt8:
      b.resize(a.ints.size());
      for (std::size_t i = 0; i < a.ints.size(); ++i) b[i] = static_cast<char>(static_cast<std::uint8_t>(a.ints[i]));
      break;
  }
  return b;
}

void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }

// Header and zlib blocks of one array, appended to `out`.
void append_compressed(std::string& out, const std::string& raw) {
  const std::size_t n = raw.size();
  const std::size_t blocks = (n + kBlockSize - 1) / kBlockSize;
  std::vector<std::string> packed(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t len = std::min(kBlockSize, n - b * kBlockSize);
    uLongf size = compressBound(static_cast<uLong>(len));
    packed[b].resize(size);
    const int rc = compress2(reinterpret_cast<Bytef*>(packed[b].data()), &size,
                             reinterpret_cast<const Bytef*>(raw.data() + b * kBlockSize), static_cast<uLong>(len),
                             Z_BEST_SPEED);
    SKEWFRAME_CHECK(rc == Z_OK);
    packed[b].resize(size);
  }
  put_u64(out, blocks);
  put_u64(out, kBlockSize);
  put_u64(out, n % kBlockSize);
  for (const std::string& p : packed) put_u64(out, p.size());
  for (const std::string& p : packed) out += p;
}

void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_number(std::string& out, std::int64_t v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// The values as text, one tuple (components values) per line.
void append_ascii(std::string& out, const DataArray& a) {
  const std::size_t n = a.size(), c = std::max(1, a.components);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % c == 0) out += "          ";
    else out += ' ';
    if (a.type == Type::Float64) append_number(out, a.reals[i]);
    else append_number(out, a.ints[i]);
    if (i % c == c - 1 || i + 1 == n) out += '\n';
  }
}

}  // namespace

Document::Document(std::string kind, std::vector<std::pair<std::string, long long>> piece)
    : kind_(std::move(kind)), piece_(std::move(piece)) {}

Document& Document::section(const std::string& tag, const std::string& attributes) {
  sections_.push_back({tag, attributes, {}});
  return *this;
}

Document& Document::add(DataArray array) {
  SKEWFRAME_CHECK(!sections_.empty());
  SKEWFRAME_CHECK(array.components >= 1 && array.size() % array.components == 0);
  sections_.back().arrays.push_back(std::move(array));
  return *this;
}

void Document::write(const std::string& path, VtkEncoding encoding) const {
  const bool binary = encoding == VtkEncoding::Binary;
  std::string xml, appended;
  xml += "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + kind_ + "\"";
  if (binary)
    xml += " version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n";
  else
    xml += " version=\"0.1\" byte_order=\"LittleEndian\">\n";
  xml += "  <" + kind_ + ">\n    <Piece";
  for (const auto& [key, value] : piece_) xml += " " + key + "=\"" + std::to_string(value) + "\"";
  xml += ">\n";
  for (const Section& s : sections_) {
    xml += "      <" + s.tag + (s.attributes.empty() ? "" : " " + s.attributes) + ">\n";
    for (const DataArray& a : s.arrays) {
      xml += "        <DataArray type=\"";
      xml += type_name(a.type);
      xml += "\"";
      if (!a.name.empty()) xml += " Name=\"" + a.name + "\"";
      if (a.components > 1) xml += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
      if (binary && a.size() > 0) {
        xml += " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\"></DataArray>\n";
        append_compressed(appended, raw_bytes(a));
      } else {
        xml += " format=\"ascii\">\n";
        append_ascii(xml, a);
        xml += "        </DataArray>\n";
      }
    }
    xml += "      </" + s.tag + ">\n";
  }
  xml += "    </Piece>\n  </" + kind_ + ">\n";

  std::ofstream out = open_output_file(path);
  out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
  if (binary) {
    out << "  <AppendedData encoding=\"raw\">\n   _";
    out.write(appended.data(), static_cast<std::streamsize>(appended.size()));
    out << "\n  </AppendedData>\n";
  }
  out << "</VTKFile>\n";
  close_output_file(out, path);
}

}  // namespace skewframe::vtk
