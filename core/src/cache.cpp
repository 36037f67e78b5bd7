#include "nprt/core/cache.hpp"

#include <xxhash.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace nprt::cache {

namespace fs = std::filesystem;

namespace {
constexpr char kMagic[8] = {'N', 'P', 'R', 'T', 'C', 'A', 'C', '1'};
struct Header {
  char magic[8];
  std::uint64_t keyHigh, keyLow, size, sumHigh, sumLow;
};

std::mutex& settingsMutex() {
  static std::mutex m;
  return m;
}
Settings& settings() {
  static Settings s = settingsFromEnvironment();
  return s;
}
} // namespace

Settings settingsFromEnvironment() {
  Settings d;
  const char* env = std::getenv("NPRT_CACHE");
  if (env && (std::string(env) == "off" || std::string(env) == "0")) d.enabled = false;
  if (const char* dir = std::getenv("NPRT_CACHE_DIR"); dir && *dir) d.dir = dir;
  if (const char* max = std::getenv("NPRT_CACHE_MAX"); max && *max) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(max, &end, 10);
    if (end && *end == '\0') d.maxBytes = v;
  }
  return d;
}

namespace {

fs::path defaultFolder() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x == '/') return fs::path(x) / "nprt";
  if (const char* h = std::getenv("HOME"); h && *h == '/') return fs::path(h) / ".cache" / "nprt";
  return {};
}

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

fs::path entryPath(const fs::path& dir, std::string_view kind, const Key& key) {
  return dir / (std::string(kind) + "-" + key.hex() + ".bin");
}

/// The GNU build-id note of the loaded object that holds `address`.
std::string buildIdOf(const void* address) {
  struct Search {
    const void* address;
    std::string id;
  } search{address, {}};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto* s = static_cast<Search*>(data);
        const auto a = reinterpret_cast<ElfW(Addr)>(s->address);
        bool inside = false;
        for (int i = 0; i < info->dlpi_phnum && !inside; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          inside = ph.p_type == PT_LOAD && a >= info->dlpi_addr + ph.p_vaddr &&
                   a < info->dlpi_addr + ph.p_vaddr + ph.p_memsz;
        }
        if (!inside) return 0;
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          if (ph.p_type != PT_NOTE) continue;
          const auto* p = reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr);
          const auto* end = p + ph.p_memsz;
          while (p + sizeof(ElfW(Nhdr)) <= end) {
            const auto* n = reinterpret_cast<const ElfW(Nhdr)*>(p);
            const unsigned char* name = p + sizeof(ElfW(Nhdr));
            const unsigned char* desc = name + ((n->n_namesz + 3) & ~3U);
            if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
              for (std::uint32_t k = 0; k < n->n_descsz; ++k) {
                char b[3];
                std::snprintf(b, sizeof b, "%02x", desc[k]);
                s->id += b;
              }
              return 1;
            }
            p = desc + ((n->n_descsz + 3) & ~3U);
          }
        }
        return 1;
      },
      &search);
  return search.id;
}
} // namespace

namespace {
/// The memory layer: entries by "KIND-KEY", each with the tick of its last use.
struct Memory {
  std::mutex mutex;
  std::uint64_t limit = 0, bytes = 0, tick = 0;
  std::map<std::string, std::pair<std::string, std::uint64_t>> entries;
  void put(const std::string& name, std::string_view payload) {
    const std::lock_guard lock(mutex);
    if (limit == 0 || payload.size() > limit) return;
    auto [it, fresh] = entries.try_emplace(name);
    if (!fresh) bytes -= it->second.first.size();
    it->second = {std::string(payload), ++tick};
    bytes += payload.size();
    shrink();
  }
  /// The least recently used entries out until the rest fit (the mutex held).
  void shrink() {
    while (bytes > limit && !entries.empty()) {
      auto oldest = entries.begin();
      for (auto e = entries.begin(); e != entries.end(); ++e)
        if (e->second.second < oldest->second.second) oldest = e;
      bytes -= oldest->second.first.size();
      entries.erase(oldest);
    }
  }
  std::optional<std::string> get(const std::string& name) {
    const std::lock_guard lock(mutex);
    const auto it = entries.find(name);
    if (it == entries.end()) return std::nullopt;
    it->second.second = ++tick;
    return it->second.first;
  }
};
Memory& memory() {
  static Memory m;
  return m;
}
} // namespace

void keepInMemory(std::uint64_t bytes) {
  Memory& m = memory();
  const std::lock_guard lock(m.mutex);
  m.limit = bytes;
  m.shrink();
}

std::uint64_t inMemoryBytes() {
  const std::lock_guard lock(memory().mutex);
  return memory().limit;
}

std::string Key::hex() const { return cache::hex(high) + cache::hex(low); }

const std::string& buildIdentity() {
  static const std::string id = [] {
    std::string b = buildIdOf(reinterpret_cast<const void*>(&buildIdentity));
    if (!b.empty()) return b;
    Dl_info info{};
    if (::dladdr(reinterpret_cast<const void*>(&buildIdentity), &info) && info.dli_fname) {
      std::ifstream in(info.dli_fname, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      return "file-" + hex(XXH3_64bits(bytes.data(), bytes.size()));
    }
    return std::string("unknown");
  }();
  return id;
}

KeyBuilder::KeyBuilder(std::string_view kind) : state_(XXH3_createState()) {
  XXH3_128bits_reset(static_cast<XXH3_state_t*>(state_));
  text(kind);
  text(buildIdentity());
}
KeyBuilder::~KeyBuilder() { XXH3_freeState(static_cast<XXH3_state_t*>(state_)); }
KeyBuilder& KeyBuilder::bytes(const void* data, std::size_t n) {
  XXH3_128bits_update(static_cast<XXH3_state_t*>(state_), data, n);
  return *this;
}
KeyBuilder& KeyBuilder::text(std::string_view s) {
  const std::uint64_t n = s.size(); // length first: ("ab", "c") and ("a", "bc") differ
  value(n);
  return bytes(s.data(), s.size());
}
Key KeyBuilder::key() const {
  const XXH128_hash_t h = XXH3_128bits_digest(static_cast<XXH3_state_t*>(state_));
  return {h.high64, h.low64};
}

void configure(const Settings& s) {
  const std::lock_guard lock(settingsMutex());
  settings() = s;
}

fs::path folder() {
  const std::lock_guard lock(settingsMutex());
  const Settings& s = settings();
  if (!s.enabled) return {};
  return s.dir.empty() ? defaultFolder() : s.dir;
}

std::optional<std::string> load(std::string_view kind, const Key& key) {
  const fs::path dir = folder();
  if (dir.empty()) return std::nullopt;
  const fs::path path = entryPath(dir, kind, key);
  const std::string name = path.filename().string();
  if (auto hit = memory().get(name)) return hit;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return std::nullopt;
  std::string payload;
  bool ok = false;
  struct stat st {};
  Header h{};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) >= sizeof h &&
      ::read(fd, &h, sizeof h) == static_cast<ssize_t>(sizeof h) && std::memcmp(h.magic, kMagic, 8) == 0 &&
      h.keyHigh == key.high && h.keyLow == key.low && h.size == static_cast<std::uint64_t>(st.st_size) - sizeof h) {
    payload.resize(h.size);
    std::size_t done = 0;
    while (done < payload.size()) {
      const ssize_t n = ::read(fd, payload.data() + done, payload.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    const XXH128_hash_t sum = XXH3_128bits(payload.data(), payload.size());
    ok = done == payload.size() && sum.high64 == h.sumHigh && sum.low64 == h.sumLow;
  }
  ::close(fd);
  std::error_code ec;
  if (!ok) {
    fs::remove(path, ec); // damaged or another program's: rebuilt by the caller
    return std::nullopt;
  }
  ::utimensat(AT_FDCWD, path.c_str(), nullptr, 0); // used now: the last to be evicted
  memory().put(name, payload);
  return payload;
}

void store(std::string_view kind, const Key& key, std::string_view payload) {
  const fs::path dir = folder();
  if (dir.empty()) return;
  memory().put(entryPath(dir, kind, key).filename().string(), payload);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = dir / (".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return;
  const XXH128_hash_t sum = XXH3_128bits(payload.data(), payload.size());
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.keyHigh = key.high, h.keyLow = key.low, h.size = payload.size(), h.sumHigh = sum.high64, h.sumLow = sum.low64;
  auto writeAll = [fd](const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w <= 0) return false;
      p += w, n -= static_cast<std::size_t>(w);
    }
    return true;
  };
  const bool written = writeAll(&h, sizeof h) && writeAll(payload.data(), payload.size());
  if (::close(fd) != 0 || !written) {
    fs::remove(tmp, ec);
    return;
  }
  fs::rename(tmp, entryPath(dir, kind, key), ec);
  if (ec) {
    fs::remove(tmp, ec);
    return;
  }
  // Eviction: the least recently used entries go first until the folder fits; temporaries of
  // killed writers older than an hour go too.
  std::uint64_t maxBytes;
  {
    const std::lock_guard lock(settingsMutex());
    maxBytes = settings().maxBytes;
  }
  struct Entry {
    fs::file_time_type time;
    std::uint64_t size;
    fs::path path;
  };
  std::vector<Entry> entries;
  std::uint64_t total = 0;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code e;
    const auto t = fs::last_write_time(it->path(), e);
    if (e || !it->is_regular_file(e)) continue;
    if (name.rfind(".tmp-", 0) == 0) {
      if (now - t > std::chrono::hours(1)) fs::remove(it->path(), e);
      continue;
    }
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".bin") != 0) continue;
    const std::uint64_t size = it->file_size(e);
    if (e) continue;
    entries.push_back({t, size, it->path()});
    total += size;
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.time < b.time; });
  for (const Entry& e : entries) {
    if (total <= maxBytes) break;
    std::error_code r;
    if (fs::remove(e.path, r)) total -= e.size;
  }
}

} // namespace nprt::cache
