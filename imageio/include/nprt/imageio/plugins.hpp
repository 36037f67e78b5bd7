#pragma once
// Finding and opening one of nprt's plugins (plugins.cpp says where it looks).

#include <string>

namespace nprt::imageio {

/// The table that plugin `library`'s function `entry` returns, when the table's first field, its
/// abi, is `abi`; null with `error` set (the library named, and why) otherwise. Opened once by
/// each caller's own static; never closed.
const void* openPlugin(const char* library, const char* entry, int abi, std::string& error);

} // namespace nprt::imageio
