// PLY (Turk 1994): a text header ("ply", "format ascii|binary_little_endian|binary_big_endian 1.0",
// "element NAME COUNT", "property TYPE NAME", "property list COUNT_TYPE ITEM_TYPE NAME",
// "end_header"), then the elements in header order. The "vertex" element needs x, y, z; the "face"
// element a list named vertex_indices (or vertex_index). Every other element and property is read
// and skipped. Binary reads are bounds-checked; counts are checked against the bytes left before
// anything is allocated.

#include "mesh_builder.hpp"
#include "readers.hpp"
#include "text_lines.hpp"

#include <bit>
#include <cstring>
#include <optional>
#include <vector>

namespace nprt::preprocess::detail {

namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> parseType(std::string_view t) {
  if (t == "char" || t == "int8") return Type::Int8;
  if (t == "uchar" || t == "uint8") return Type::UInt8;
  if (t == "short" || t == "int16") return Type::Int16;
  if (t == "ushort" || t == "uint16") return Type::UInt16;
  if (t == "int" || t == "int32") return Type::Int32;
  if (t == "uint" || t == "uint32") return Type::UInt32;
  if (t == "float" || t == "float32") return Type::Float32;
  if (t == "double" || t == "float64") return Type::Float64;
  return std::nullopt;
}

std::size_t sizeOf(Type t) {
  switch (t) {
  case Type::Int8:
  case Type::UInt8: return 1;
  case Type::Int16:
  case Type::UInt16: return 2;
  case Type::Int32:
  case Type::UInt32:
  case Type::Float32: return 4;
  case Type::Float64: return 8;
  }
  return 1;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

struct Property {
  std::string name;
  Type type;
  std::optional<Type> countType; // set for a list property
};

struct Element {
  std::string name;
  std::int64_t count;
  std::vector<Property> properties;
  std::size_t headerLine;
};

enum class Format { Ascii, LittleEndian, BigEndian };

/// Reads binary scalars with bounds checks; every failure names the element being read.
class BinaryIn {
public:
  BinaryIn(std::string_view data, std::size_t offset, bool bigEndian, const std::string& file)
      : data_(data), pos_(offset), big_(bigEndian), file_(file) {}

  double read(Type t, const Element& e, std::int64_t index) {
    const std::size_t n = sizeOf(t);
    if (data_.size() - pos_ < n)
      throw FileError(file_, 0,
                      "unexpected end of data in element '" + e.name + "' " + std::to_string(index) + " of " +
                          std::to_string(e.count) + " (byte " + std::to_string(pos_) + ")");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (big_ != (std::endian::native == std::endian::big))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
    case Type::Int8: return static_cast<double>(static_cast<std::int8_t>(b[0]));
    case Type::UInt8: return static_cast<double>(b[0]);
    case Type::Int16: return static_cast<double>(load<std::int16_t>(b));
    case Type::UInt16: return static_cast<double>(load<std::uint16_t>(b));
    case Type::Int32: return static_cast<double>(load<std::int32_t>(b));
    case Type::UInt32: return static_cast<double>(load<std::uint32_t>(b));
    case Type::Float32: return static_cast<double>(load<float>(b));
    case Type::Float64: return load<double>(b);
    }
    return 0;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

private:
  template <class T> static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  std::string_view data_;
  std::size_t pos_;
  bool big_;
  const std::string& file_;
};

} // namespace

Mesh readPly(std::string_view bytes, const std::string& file) {
  // The header is text up to and including the "end_header" line.
  const std::size_t endTag = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply" || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    throw FileError(file, 1, "expected the PLY magic 'ply' on the first line");
  if (endTag == std::string_view::npos) throw FileError(file, 0, "expected 'end_header', not found");
  std::size_t dataStart = bytes.find('\n', endTag);
  dataStart = dataStart == std::string_view::npos ? bytes.size() : dataStart + 1;

  TextLines header(bytes.substr(0, dataStart), file, /*hashComments=*/false);
  header.next(); // "ply"
  std::optional<Format> format;
  std::vector<Element> elements;
  while (header.next()) {
    const auto& tk = header.tokens();
    if (tk[0] == "comment" || tk[0] == "obj_info") continue;
    if (tk[0] == "end_header") break;
    if (tk[0] == "format") {
      std::string_view f = header.token(1, "a format");
      if (f == "ascii")
        format = Format::Ascii;
      else if (f == "binary_little_endian")
        format = Format::LittleEndian;
      else if (f == "binary_big_endian")
        format = Format::BigEndian;
      else
        header.fail("expected ascii, binary_little_endian or binary_big_endian, found '" + std::string(f) + "'");
      if (header.token(2, "a format version") != "1.0") header.fail("expected format version 1.0");
    } else if (tk[0] == "element") {
      Element e{
          std::string(header.token(1, "an element name")), header.integer(2, "an element count"), {}, header.line()};
      if (e.count < 0) header.fail("expected a non-negative element count");
      elements.push_back(std::move(e));
    } else if (tk[0] == "property") {
      if (elements.empty()) header.fail("expected 'element' before 'property'");
      Property p;
      std::size_t at = 1;
      if (header.token(1, "a property type") == "list") {
        p.countType = parseType(header.token(2, "a list count type"));
        if (!p.countType || !isInteger(*p.countType)) header.fail("expected an integer list count type");
        at = 3;
      }
      std::optional<Type> t = parseType(header.token(at, "a property type"));
      if (!t)
        header.fail("expected a property type (char, uchar, short, ushort, int, uint, float, double), found '" +
                    std::string(header.token(at, "a property type")) + "'");
      p.type = *t;
      p.name = std::string(header.token(at + 1, "a property name"));
      elements.back().properties.push_back(std::move(p));
    } else {
      header.fail("expected comment, format, element, property or end_header, found '" + std::string(tk[0]) + "'");
    }
  }
  if (!format) throw FileError(file, 0, "expected a 'format' line in the header");

  // Where x, y, z and the face list are.
  const Element* vertexEl = nullptr;
  const Element* faceEl = nullptr;
  int xyz[3] = {-1, -1, -1};
  int faceList = -1;
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      vertexEl = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int c = 0; c < 3; ++c)
          if (e.properties[i].name == std::string(1, char('x' + c)) && !e.properties[i].countType)
            xyz[c] = static_cast<int>(i);
    } else if (e.name == "face") {
      faceEl = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if ((e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") &&
            e.properties[i].countType && isInteger(e.properties[i].type))
          faceList = static_cast<int>(i);
    }
  }
  if (!vertexEl || xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    throw FileError(file, 0, "expected a 'vertex' element with properties x, y and z");
  if (!faceEl || faceList < 0)
    throw FileError(file, 0, "expected a 'face' element with an integer list property 'vertex_indices'");

  // Bound the counts by the bytes that follow, before allocating: an ASCII element takes at least
  // 2 bytes per value ("0 "), a binary one the sizes of its scalars and list counts.
  double minBytes = 0;
  for (const Element& e : elements) {
    double per = 0;
    for (const Property& p : e.properties)
      per += *format == Format::Ascii ? 2.0 : static_cast<double>(sizeOf(p.countType ? *p.countType : p.type));
    minBytes += per * static_cast<double>(e.count);
  }
  if (minBytes > static_cast<double>(bytes.size() - dataStart) + 1)
    throw FileError(file, 0,
                    "the header's element counts need at least " + std::to_string(static_cast<long long>(minBytes)) +
                        " bytes of data, the file has " + std::to_string(bytes.size() - dataStart));

  MeshBuilder mesh(file);
  std::vector<double> values;
  std::vector<std::int64_t> indices;
  auto checkedIndex = [&](double v, auto&& fail) {
    if (v != std::floor(v) || v < -2147483648.0 || v > 4294967295.0) fail("expected an integer vertex index");
    return static_cast<std::int64_t>(v);
  };

  if (*format == Format::Ascii) {
    TextLines in(bytes.substr(dataStart), file, /*hashComments=*/false);
    const std::size_t lineBase = header.line();
    auto fail = [&](const std::string& what) { throw FileError(file, lineBase + in.line(), what); };
    for (const Element& e : elements) {
      for (std::int64_t r = 0; r < e.count; ++r) {
        if (!in.next())
          fail("expected " + std::to_string(e.count) + " '" + e.name + "' elements, found the end of the file after " +
               std::to_string(r));
        std::size_t tok = 0;
        auto value = [&](Type t) {
          if (tok >= in.tokens().size()) fail("expected more values for element '" + e.name + "'");
          std::string_view s = in.tokens()[tok++];
          double v = 0;
          auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
          if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
            fail("expected a finite number, found '" + std::string(s) + "'");
          if (isInteger(t) && v != std::floor(v)) fail("expected an integer, found '" + std::string(s) + "'");
          return v;
        };
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.countType) {
            double v = value(p.type);
            if (&e == vertexEl) values.push_back(v);
            continue;
          }
          if (&e == vertexEl) values.push_back(0.0); // keeps values indexed by property
          double n = value(*p.countType);
          if (n < 0 || n > static_cast<double>(in.tokens().size() - tok))
            fail("expected a list of " + std::to_string(static_cast<long long>(n)) + " values on the line");
          if (&e == faceEl && static_cast<int>(pi) == faceList) indices.clear();
          for (std::int64_t k = 0; k < static_cast<std::int64_t>(n); ++k) {
            double v = value(p.type);
            if (&e == faceEl && static_cast<int>(pi) == faceList) indices.push_back(checkedIndex(v, fail));
          }
        }
        if (&e == vertexEl) {
          mesh.vertex(values[xyz[0]], values[xyz[1]], values[xyz[2]], lineBase + in.line());
          values.clear();
        } else if (&e == faceEl) {
          mesh.polygon(indices, lineBase + in.line());
        }
      }
    }
  } else {
    BinaryIn in(bytes, dataStart, *format == Format::BigEndian, file);
    auto fail = [&](const std::string& what) -> void { throw FileError(file, 0, what); };
    for (const Element& e : elements) {
      for (std::int64_t r = 0; r < e.count; ++r) {
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.countType) {
            double v = in.read(p.type, e, r);
            if (&e == vertexEl) values.push_back(v);
            continue;
          }
          if (&e == vertexEl) values.push_back(0.0); // keeps values indexed by property
          double n = in.read(*p.countType, e, r);
          if (n < 0 || n * static_cast<double>(sizeOf(p.type)) > static_cast<double>(in.remaining()))
            fail("element '" + e.name + "' " + std::to_string(r) + ": a list of " +
                 std::to_string(static_cast<long long>(n)) + " values does not fit in the remaining data");
          const bool isFace = &e == faceEl && static_cast<int>(pi) == faceList;
          if (isFace) indices.clear();
          for (std::int64_t k = 0; k < static_cast<std::int64_t>(n); ++k) {
            double v = in.read(p.type, e, r);
            if (isFace) indices.push_back(checkedIndex(v, fail));
          }
        }
        if (&e == vertexEl) {
          if (!std::isfinite(values[xyz[0]]) || !std::isfinite(values[xyz[1]]) || !std::isfinite(values[xyz[2]]))
            throw FileError(file, 0, "expected finite coordinates, vertex " + std::to_string(r));
          mesh.vertex(values[xyz[0]], values[xyz[1]], values[xyz[2]], 0);
          values.clear();
        } else if (&e == faceEl) {
          try {
            mesh.polygon(indices, 0);
          } catch (const FileError&) {
            throw FileError(file, 0,
                            "face " + std::to_string(r) + ": expected at least 3 vertex indices in [0, " +
                                std::to_string(mesh.vertexCount()) + ")");
          }
        }
      }
    }
  }
  return mesh.finish();
}

} // namespace nprt::preprocess::detail
