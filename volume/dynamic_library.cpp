#include "volume/dynamic_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace dc::volume {

Result<void*> loadLibrary(std::span<const std::string> candidates, std::string_view what) {
  std::string tried;
  for (const std::string& name : candidates) {
    if (void* library = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL)) return library;
    const char* why = dlerror();
    tried += (tried.empty() ? "" : "; ") + (why != nullptr ? std::string(why) : name);
  }
  return makeError(ErrorCode::kIo, "cannot load " + std::string(what) + " (" + tried + ")");
}

Result<void*> librarySymbol(void* library, const char* name, std::string_view what) {
  dlerror();
  void* symbol = dlsym(library, name);
  if (symbol == nullptr) {
    return makeError(ErrorCode::kIo,
                     std::string(what) + " has no symbol " + name + ": the wrong version?");
  }
  return symbol;
}

std::vector<std::string> moduleCandidates(std::string_view file) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  if (const char* dir = std::getenv("DEPTHCUE_MODULE_DIR"); dir != nullptr && *dir != '\0')
    out.push_back((fs::path(dir) / file).string());
#ifdef DC_MODULE_DIR
  out.push_back((fs::path(DC_MODULE_DIR) / file).string());
#endif
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((self.parent_path() / "modules" / file).string());
  return out;
}

}  // namespace dc::volume
