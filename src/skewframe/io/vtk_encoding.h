// How the VTK XML writers (field.vtu, singularities.vtu, features.vtu, frames.vtp,
// quad.vtu, ...) store their arrays.
#pragma once

namespace skewframe {

enum class VtkEncoding {
  // Binary, appended after the XML, zlib-compressed in 32 KiB blocks (UInt64 headers,
  // vtkZLibDataCompressor): what ParaView writes itself; several times smaller and
  // faster to write and read than text.
  Binary,
  // Every number as text inside its DataArray (shortest round-trip form), readable by
  // any XML tool.
  Ascii,
};

}  // namespace skewframe
