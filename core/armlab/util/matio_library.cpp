#include "armlab/util/matio_library.hpp"

#include <dlfcn.h>

#include <string>

#include "armlab/util/error.hpp"

#ifndef ARMLAB_MATIO_SONAME
#define ARMLAB_MATIO_SONAME "libmatio.so"
#endif

namespace armlab {

namespace {

template <typename Function>
void bind(void* handle, const char* symbol, Function& function) {
  function = reinterpret_cast<Function>(dlsym(handle, symbol));
  if (function == nullptr)
    throw OutputError(std::string("MAT-file export: ") + ARMLAB_MATIO_SONAME + " has no " + symbol);
}

MatioLibrary load() {
  // Kept loaded for the process's life (never dlclosed): files may be written from several threads.
  void* handle = dlopen(ARMLAB_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    throw OutputError(std::string("MAT-file export: cannot load ") + ARMLAB_MATIO_SONAME + " (" +
                      (reason != nullptr ? reason : "unknown reason") + "; install libmatio)");
  }
  MatioLibrary library;
  bind(handle, "Mat_CreateVer", library.createVer);
  bind(handle, "Mat_Close", library.close);
  bind(handle, "Mat_VarCreate", library.varCreate);
  bind(handle, "Mat_VarWrite", library.varWrite);
  bind(handle, "Mat_VarFree", library.varFree);
  bind(handle, "Mat_VarSetCell", library.varSetCell);
  return library;
}

}  // namespace

const MatioLibrary& matioLibrary() {
  static const MatioLibrary library = load();  // a throwing initialiser is retried by the next call
  return library;
}

}  // namespace armlab
