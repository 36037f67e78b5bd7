#pragma once
// The on-disk cache of preprocessing products (the latency issue): what makeScene computes from a
// mesh and its options (hatch coordinates with their direction field and offsets solves) and
// what it computes from options alone (the tonal art map), stored once and read back by later
// processes, byte for byte what they would compute.
//
// - Keys: XXH3-128 of the product's kind, this build's identity (the ELF build-id of the object
//   holding this code, so that any change of the program is a new key) and every input the
//   product reads (the mesh's floats and indices, the options); a KeyBuilder adds them.
// - Entries: DIR/KIND-KEY.bin, a header (magic, key, payload size, the payload's XXH3-128) and the
//   payload. Written to a unique temporary in DIR and renamed, so concurrent writers and a kill -9
//   never leave a half entry; one that fails its checks is ignored (and removed) and rebuilt.
// - Bounded: after each store the oldest entries (by modification time, touched on every hit)
//   are removed until the folder holds at most maxBytes (least recently used eviction).
// - Where: --cache DIR (NPRT_CACHE_DIR), else $XDG_CACHE_HOME/nprt, else ~/.cache/nprt;
//   --no-cache (NPRT_CACHE=off) turns it off, --cache-max (NPRT_CACHE_MAX, bytes) bounds it. The
//   command line sets the variables, so that child processes (batch jobs) share the choice. Failing to read or write
//   the cache is never an error: the product is computed as if there were none.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace nprt::cache {

struct Key {
  std::uint64_t high = 0, low = 0;
  std::string hex() const;
  bool operator==(const Key&) const = default;
};

/// The inputs of a product, hashed as they are added (the kind and the build's identity first).
class KeyBuilder {
public:
  explicit KeyBuilder(std::string_view kind);
  ~KeyBuilder();
  KeyBuilder(const KeyBuilder&) = delete;
  KeyBuilder& operator=(const KeyBuilder&) = delete;
  KeyBuilder& bytes(const void* data, std::size_t n);
  template <class T> KeyBuilder& value(const T& v) { return bytes(&v, sizeof v); }
  KeyBuilder& text(std::string_view s);
  Key key() const;

private:
  void* state_;
};

struct Settings {
  bool enabled = true;
  std::filesystem::path dir; ///< empty: the default folder (above)
  std::uint64_t maxBytes = 2ULL << 30;
};
/// Sets where and whether the process caches; until then, settingsFromEnvironment()'s.
void configure(const Settings& settings);
/// NPRT_CACHE, NPRT_CACHE_DIR and NPRT_CACHE_MAX as they are now (the command line sets them).
Settings settingsFromEnvironment();
/// The folder in use, or empty when caching is off.
std::filesystem::path folder();

/// The payload stored under (kind, key), verified; nothing when absent, off or damaged.
std::optional<std::string> load(std::string_view kind, const Key& key);
/// Stores the payload (atomically; best effort), then evicts down to the size bound.
void store(std::string_view kind, const Key& key, std::string_view payload);

/// A payload of plain values and arrays, each array as its element count and then its bytes: what
/// store() takes for a product made of such arrays (the parsed mesh, the lines' feature edges).
class PayloadWriter {
public:
  template <class T> PayloadWriter& value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    return *this;
  }
  template <class T> PayloadWriter& array(const std::vector<T>& v) {
    value(std::uint64_t{v.size()});
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    return *this;
  }
  std::string bytes;
};

/// Reads what a PayloadWriter wrote, in the same order. Once a value or an array does not fit
/// what is left, nothing more is read and ok() is false; complete() is ok() with every byte read.
class PayloadReader {
public:
  explicit PayloadReader(std::string_view bytes) : rest_(bytes) {}
  template <class T> PayloadReader& value(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (!ok_ || rest_.size() < sizeof v) return ok_ = false, *this;
    std::memcpy(&v, rest_.data(), sizeof v);
    rest_.remove_prefix(sizeof v);
    return *this;
  }
  template <class T> PayloadReader& array(std::vector<T>& v) {
    std::uint64_t n = 0;
    value(n);
    if (!ok_ || n > rest_.size() / sizeof(T)) return ok_ = false, *this; // never a huge allocation
    v.resize(n);
    std::memcpy(v.data(), rest_.data(), n * sizeof(T));
    rest_.remove_prefix(n * sizeof(T));
    return *this;
  }
  bool ok() const { return ok_; }
  bool complete() const { return ok_ && rest_.empty(); }

private:
  std::string_view rest_;
  bool ok_ = true;
};

/// A long-lived process (the batch worker, the viewer) keeps up to `bytes` of entries in memory
/// too, most recently used first, in front of the folder (0, the default: none, so that a
/// one-shot command holds no second copy of what it loaded). Off with the cache.
void keepInMemory(std::uint64_t bytes);
/// The bytes keepInMemory allows (0: the memory layer is off).
std::uint64_t inMemoryBytes();

/// This build's identity: the build-id of the object holding this code (hex), or, without one,
/// a hash of that file's bytes.
const std::string& buildIdentity();

} // namespace nprt::cache
