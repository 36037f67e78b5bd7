// PLY (Turk 1994): a text header ("ply", "format ascii|binary_little_endian|binary_big_endian 1.0",
// "element NAME COUNT", "property TYPE NAME", "property list COUNT_TYPE ITEM_TYPE NAME",
// "end_header"), then the elements in header order. The "vertex" element needs x, y, z; the "face"
// element a list named vertex_indices (or vertex_index). Every other element and property is read
// and skipped. Element names are unique, as are property names within an element, and every
// element has a property. Binary reads are bounds-checked; counts are checked against the bytes
// left before anything is read, so time and memory are bounded by the file's size.

#include "mesh_builder.hpp"
#include "readers.hpp"
#include "text_lines.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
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

struct Header {
  Format format;
  std::vector<Element> elements;
  std::size_t dataStart; ///< byte offset of the first data byte
  std::size_t lines;     ///< lines of the header, "end_header" included
};

/// An element of no properties takes no bytes, so its count bounds no loop by the file's size.
void checkHasProperties(const std::vector<Element>& elements, const std::string& file) {
  if (!elements.empty() && elements.back().properties.empty() && elements.back().count > 0)
    throw FileError(file, elements.back().headerLine,
                    "expected at least one property in element '" + elements.back().name + "'");
}

/// The header, line by line up to the line that is exactly "end_header" (a comment that mentions
/// end_header is still a comment). Elements and properties are unique by name: a second "vertex"
/// element would otherwise be read with the first one's property positions.
Header parseHeader(std::string_view bytes, const std::string& file) {
  if (bytes.substr(0, 3) != "ply" || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    throw FileError(file, 1, "expected the PLY magic 'ply' on the first line");
  TextLines header(bytes, file, /*hashComments=*/false);
  header.next(); // "ply"
  std::optional<Format> format;
  std::vector<Element> elements;
  bool ended = false;
  while (!ended && header.next()) {
    const auto& tk = header.tokens();
    if (tk[0] == "comment" || tk[0] == "obj_info") continue;
    if (tk[0] == "end_header") {
      if (tk.size() != 1) header.fail("expected 'end_header' alone on its line");
      ended = true;
    } else if (tk[0] == "format") {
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
      checkHasProperties(elements, file);
      Element e{
          std::string(header.token(1, "an element name")), header.integer(2, "an element count"), {}, header.line()};
      if (e.count < 0) header.fail("expected a non-negative element count");
      for (const Element& other : elements)
        if (other.name == e.name) header.fail("expected one '" + e.name + "' element, found a second");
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
      Element& e = elements.back();
      for (const Property& other : e.properties)
        if (other.name == p.name) header.fail("expected one property '" + p.name + "' in element '" + e.name + "'");
      e.properties.push_back(std::move(p));
    } else {
      header.fail("expected comment, format, element, property or end_header, found '" + std::string(tk[0]) + "'");
    }
  }
  if (!ended) throw FileError(file, 0, "expected 'end_header', not found");
  checkHasProperties(elements, file);
  if (!format) throw FileError(file, 0, "expected a 'format' line in the header");
  return {*format, std::move(elements), std::min(header.offset(), bytes.size()), header.line()};
}

/// Where x, y, z and the face list are.
struct Layout {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  std::size_t xyz[3] = {0, 0, 0};
  std::size_t faceList = 0;
};

Layout locate(const Header& h, const std::string& file) {
  Layout l;
  bool found[3] = {false, false, false}, list = false;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") {
      l.vertex = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int c = 0; c < 3; ++c)
          if (e.properties[i].name == std::string(1, char('x' + c)) && !e.properties[i].countType)
            l.xyz[c] = i, found[c] = true;
    } else if (e.name == "face") {
      l.face = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if ((e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") &&
            e.properties[i].countType && isInteger(e.properties[i].type))
          l.faceList = i, list = true;
    }
  }
  if (!l.vertex || !found[0] || !found[1] || !found[2])
    throw FileError(file, 0, "expected a 'vertex' element with properties x, y and z");
  if (!l.face || !list)
    throw FileError(file, 0, "expected a 'face' element with an integer list property 'vertex_indices'");
  return l;
}

/// Bounds the counts by the bytes that follow, before anything is read or allocated: an ASCII
/// value takes at least 2 bytes ("0 "), a binary one the size of its scalar or list count. Every
/// element has a property, so no loop runs longer than the data can back. In double: counts up to
/// 2^63 times a few bytes overflow int64.
void checkCounts(const Header& h, std::size_t dataBytes, const std::string& file) {
  double minBytes = 0;
  for (const Element& e : h.elements) {
    double per = 0;
    for (const Property& p : e.properties)
      per += h.format == Format::Ascii ? 2.0 : static_cast<double>(sizeOf(p.countType ? *p.countType : p.type));
    minBytes += per * static_cast<double>(e.count);
  }
  if (minBytes <= static_cast<double>(dataBytes) + 1) return;
  char need[32];
  std::snprintf(need, sizeof need, minBytes < 1e18 ? "%.0f" : "%.3g", minBytes);
  throw FileError(file, 0,
                  std::string("the header's element counts need at least ") + need + " bytes of data, the file has " +
                      std::to_string(dataBytes));
}

/// A vertex index as read (a double: PLY allows float lists), checked before any integer cast.
template <class Fail> std::int64_t vertexIndex(double v, Fail&& fail) {
  if (!(v == std::floor(v) && v >= -2147483648.0 && v <= 4294967295.0)) fail("expected an integer vertex index");
  return static_cast<std::int64_t>(v);
}

void readAscii(const Header& h, const Layout& l, std::string_view data, MeshBuilder& mesh, const std::string& file) {
  TextLines in(data, file, /*hashComments=*/false);
  auto fail = [&](const std::string& what) { throw FileError(file, h.lines + in.line(), what); };
  std::vector<double> values;
  std::vector<std::int64_t> indices;
  for (const Element& e : h.elements) {
    const bool isVertex = &e == l.vertex, isFace = &e == l.face;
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
      values.clear();
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (!p.countType) {
          values.push_back(value(p.type));
          continue;
        }
        values.push_back(0.0); // keeps values indexed by property
        const double n = value(*p.countType);
        if (!(n >= 0 && n <= 4294967295.0))
          fail("expected a list count in [0, 4294967295], found '" + std::string(in.tokens()[tok - 1]) + "'");
        const auto count = static_cast<std::size_t>(n);
        if (count > in.tokens().size() - tok)
          fail("expected a list of " + std::to_string(count) + " values on the line");
        const bool faceList = isFace && pi == l.faceList;
        if (faceList) indices.clear();
        for (std::size_t k = 0; k < count; ++k) {
          const double v = value(p.type);
          if (faceList) indices.push_back(vertexIndex(v, fail));
        }
      }
      if (isVertex)
        mesh.vertex(values[l.xyz[0]], values[l.xyz[1]], values[l.xyz[2]], h.lines + in.line());
      else if (isFace)
        mesh.polygon(indices, h.lines + in.line());
    }
  }
}

void readBinary(const Header& h, const Layout& l, std::string_view bytes, MeshBuilder& mesh, const std::string& file) {
  BinaryIn in(bytes, h.dataStart, h.format == Format::BigEndian, file);
  auto fail = [&](const std::string& what) -> void { throw FileError(file, 0, what); };
  std::vector<double> values;
  std::vector<std::int64_t> indices;
  for (const Element& e : h.elements) {
    const bool isVertex = &e == l.vertex, isFace = &e == l.face;
    for (std::int64_t r = 0; r < e.count; ++r) {
      values.clear();
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (!p.countType) {
          values.push_back(in.read(p.type, e, r));
          continue;
        }
        values.push_back(0.0);                        // keeps values indexed by property
        const double n = in.read(*p.countType, e, r); // an integer type of at most 32 bits: exact
        if (n < 0 || n * static_cast<double>(sizeOf(p.type)) > static_cast<double>(in.remaining()))
          fail("element '" + e.name + "' " + std::to_string(r) + ": a list of " +
               std::to_string(static_cast<long long>(n)) + " values does not fit in the remaining data");
        const bool faceList = isFace && pi == l.faceList;
        if (faceList) indices.clear();
        for (auto k = static_cast<std::int64_t>(n); k > 0; --k) {
          const double v = in.read(p.type, e, r);
          if (faceList) indices.push_back(vertexIndex(v, fail));
        }
      }
      if (isVertex) {
        if (!std::isfinite(values[l.xyz[0]]) || !std::isfinite(values[l.xyz[1]]) || !std::isfinite(values[l.xyz[2]]))
          throw FileError(file, 0, "expected finite coordinates, vertex " + std::to_string(r));
        mesh.vertex(values[l.xyz[0]], values[l.xyz[1]], values[l.xyz[2]], 0);
      } else if (isFace) {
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

} // namespace

Mesh readPly(std::string_view bytes, const std::string& file) {
  const Header h = parseHeader(bytes, file);
  const Layout l = locate(h, file);
  checkCounts(h, bytes.size() - h.dataStart, file);
  MeshBuilder mesh(file);
  if (h.format == Format::Ascii)
    readAscii(h, l, bytes.substr(h.dataStart), mesh, file);
  else
    readBinary(h, l, bytes, mesh, file);
  return mesh.finish();
}

} // namespace nprt::preprocess::detail
