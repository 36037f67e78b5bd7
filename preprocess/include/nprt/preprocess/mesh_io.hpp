#pragma once
// Strict mesh readers: OFF, OBJ, PLY (ascii, binary little and big endian) and STL (ascii, binary).
//
// Why our own readers: measured on malformed files (ARCHITECTURE.md, "Notes on the Debian 12
// packages"), OpenMesh 9 and assimp 5.2 each accept truncated files, NaN coordinates or
// out-of-range indices, crash or hang on some, and neither keeps vertex order and count on its own.
// These formats are small grammars; every reader here
//  - keeps vertices in file order and indices as written (STL, which has no shared vertices, gets
//    exactly equal positions merged in order of first appearance);
//  - triangulates a polygon v0 v1 ... vn-1 as the fan (v0, vi, vi+1), the GL_TRIANGLE_FAN order,
//    exact for the convex polygons these formats hold;
//  - rejects, with file:line and what was expected: truncation, NaN or infinite coordinates,
//    indices out of range, counts the file cannot hold (checked against its size before anything
//    is allocated), text where numbers belong, no faces, only degenerate faces;
//  - tolerates comments, CRLF, blank lines and the OFF header's edge count (ignored).

#include "nprt/preprocess/mesh.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace nprt::preprocess {

/// Reads a mesh, choosing the format by extension (any case; meshExtensions). Throws FileError.
Mesh readMesh(const std::filesystem::path& path);
/// The extensions of the formats read, for messages: ".off, .obj, .ply or .stl".
std::string meshExtensions();
/// The bytes readMesh parses: a regular file's, read whole (FileError otherwise).
std::string readMeshFile(const std::filesystem::path& path);

/// Reads a mesh from bytes already in memory; `name` is used in messages, `ext` chooses the format.
Mesh readMeshFromMemory(std::string_view bytes, const std::string& name, std::string_view ext);

/// A mesh from arrays already in memory (the Python module's numpy arrays): `xyz` 3 #V
/// coordinates, `faces` 3 #F vertex indices, checked and triangle-filtered as the readers do, with
/// the readers' words: "V[3]: expected finite vertex coordinates (single precision)", "F[7]:
/// expected vertex indices in [0, 99], found 100", "F: expected at least one face, found none".
Mesh meshFromArrays(std::span<const float> xyz, std::span<const std::int64_t> faces);

/// Resolves `--mesh`: an existing path is taken as is; otherwise a name such as "horse" is looked up
/// as NAME.{off,obj,ply,stl} in each folder of NPRT_MODEL_PATH (colon-separated), which defaults to
/// "data/models:../shared/meshes" (relative to the working directory, then to the source tree).
/// Throws nprt::UsageError when there is none, naming the meshes there and the nearest of them.
std::filesystem::path resolveMesh(const std::string& pathOrName);

/// What a mesh file does not say about itself, from its sidecar NAME.nprt: beside the mesh (same
/// name, extension .nprt), else, for a mesh in a folder of NPRT_MODEL_PATH, in another of its
/// folders (the shared meshes are read-only: the repository's data/models holds theirs).
/// One `key = value` per line, `#` comments:
///   up = x | y | z     the model's up axis, either way along it (`--up` overrides it)
///   rotate = RX,RY,RZ  the model turned about its centre (`--rotate`)
///   view = AZ,EL       its default view (`--view`; without one, `--view auto`)
/// No sidecar: every field empty. A malformed one: nprt::FileError naming its line.
struct MeshSidecar {
  std::filesystem::path file;                 ///< the sidecar read, or empty
  std::string up;                             ///< "x", "y", "z", "-x", "-y", "-z" (canonical), or "" (not said)
  std::optional<std::array<float, 3>> rotate; ///< `rotate = RX,RY,RZ` (degrees, as --rotate)
  std::optional<std::array<float, 2>> view;   ///< `view = AZ,EL` (degrees, as --view): the mesh's default view
};
MeshSidecar readSidecar(const std::filesystem::path& mesh);
/// A sidecar's text (`name` for the messages); its fuzzer's way in.
MeshSidecar parseSidecar(const std::string& text, const std::string& name);

} // namespace nprt::preprocess
