// Optional parts of mpctune (the Ipopt backend, the plotter) live in shared modules loaded on
// first use, so that their heavy dependencies cost nothing to runs that do not need them. Each
// module speaks a small C ABI of its own (tuner/src/ipopt_abi.h, plot/plot_abi.h) and exports a
// function that returns its ABI version; a module of another version is refused.
//
// Private to mpctune_tuner and the program (the interface target mpctune_module_loader, which
// also defines the build and install folders); never installed.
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

/// Where a module is looked for, in order: next to the binary that holds `address`, in the
/// install tree beside it (the program in bin/, the modules in its lib folder, wherever the
/// tree was put: a package unpacked elsewhere, say), then in the build tree and in the
/// configured install tree.
inline std::vector<std::string> module_folders(const void* address) {
  const std::string here = folder_of(address);
  return {here, here + "/" MPCTUNE_MODULE_DIR_FROM_BIN, MPCTUNE_MODULE_BUILD_DIR, MPCTUNE_MODULE_INSTALL_DIR};
}

/// A module's ABI: the exported function `unsigned symbol(void)` must return `version`.
struct ModuleAbi {
  const char* symbol;
  unsigned version;
};

/// Loads `file_name` from the first of `folders` where it loads and speaks `abi`, and returns
/// the address of `symbol` in it; nullptr with `*error` listing every attempt otherwise. A
/// module of another ABI version (or none) is unloaded again; the one used stays loaded.
inline void* load_module_symbol(const std::string& file_name, const std::vector<std::string>& folders,
                                const ModuleAbi& abi, const char* symbol, std::string* error) {
  const auto refuse = [&](void* handle, const std::string& why) {
    *error += (error->empty() ? "" : "; ") + why;
    if (handle != nullptr) dlclose(handle);
  };
  for (const std::string& folder : folders) {
    const std::string path = folder + "/" + file_name;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      refuse(nullptr, why ? why : path);
      continue;
    }
    const auto version = reinterpret_cast<unsigned (*)()>(dlsym(handle, abi.symbol));
    if (version == nullptr) {
      refuse(handle, path + " has no " + abi.symbol);
    } else if (const unsigned found = version(); found != abi.version) {
      refuse(handle, path + " speaks ABI version " + std::to_string(found) + "; this mpctune needs version " +
                         std::to_string(abi.version));
    } else if (void* address = dlsym(handle, symbol)) {
      return address;
    } else {
      refuse(handle, path + " has no " + symbol);
    }
  }
  return nullptr;
}

}  // namespace mpctune
