// Optional parts of mpctune (the Ipopt backend, the plotter) live in shared modules loaded on
// first use, so that their heavy dependencies cost nothing to runs that do not need them.
#pragma once

#include <dlfcn.h>

#include <string>
#include <vector>

namespace mpctune {

/// The folder of the binary (executable or shared library) that holds `address`; "" if unknown.
inline std::string folder_of(const void* address) {
  Dl_info info{};
  if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "";
  const std::string path = info.dli_fname;
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

/// Loads `file_name` from the first of `folders` where it loads and returns the address of
/// `symbol` in it; nullptr with `*error` listing every attempt otherwise. Modules stay loaded.
inline void* load_module_symbol(const std::string& file_name, const std::vector<std::string>& folders,
                                const char* symbol, std::string* error) {
  for (const std::string& folder : folders) {
    const std::string path = folder + "/" + file_name;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      *error += (error->empty() ? "" : "; ") + (why ? std::string(why) : path);
      continue;
    }
    if (void* address = dlsym(handle, symbol)) return address;
    *error += (error->empty() ? "" : "; ") + path + " has no " + symbol;
  }
  return nullptr;
}

}  // namespace mpctune
