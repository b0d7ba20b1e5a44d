// module_symbol (module_loader.hpp).
#include "module_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <map>
#include <mutex>

#include "armtune/config/error.hpp"

#ifndef ARMTUNE_MODULE_DIR
#define ARMTUNE_MODULE_DIR "../lib/armtune"
#endif

namespace armtune::cli {

namespace {

// The folder of the running binary, with its trailing '/'.
std::string binary_dir() {
  char exe[4096];
  const ssize_t len = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  const std::string path = len > 0 ? std::string(exe, static_cast<std::size_t>(len)) : std::string("./armtune");
  return path.substr(0, path.find_last_of('/') + 1);
}

}  // namespace

void* module_symbol(const std::string& file, const char* symbol, int flags, const std::string& what) {
  static std::mutex mutex;
  static std::map<std::string, void*> opened;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string key = file + "\n" + symbol;
  if (const auto it = opened.find(key); it != opened.end()) return it->second;
  const std::string dir = binary_dir();
  std::string tried;
  for (const std::string& path : {dir + file, dir + ARMTUNE_MODULE_DIR "/" + file}) {
    void* h = ::dlopen(path.c_str(), flags);
    if (!h) {
      tried += (tried.empty() ? "" : "; ") + std::string(::dlerror());
      continue;
    }
    if (void* entry = ::dlsym(h, symbol)) return opened[key] = entry;
    tried += (tried.empty() ? "" : "; ") + path + ": no " + symbol;
  }
  throw ConfigError(what + ": cannot load the module " + file + " (" + tried + ")");
}

}  // namespace armtune::cli
