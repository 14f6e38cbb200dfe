#pragma once
// libmatio (MAT-file export), loaded on the first MAT-file written rather than linked: Debian's libmatio brings
// HDF5 and through it curl, OpenSSL, GnuTLS, Kerberos and LDAP — about thirty shared libraries whose loading and
// relocation were most of armlab-cli's start-up once the 3D stack had left it (issue 16; docs/models.md, "Speed").
// The declarations still come from <matio.h>; only the symbols are looked up at run time.
#include <matio.h>

namespace armlab {

struct MatioLibrary {
  decltype(&Mat_CreateVer) createVer = nullptr;
  decltype(&Mat_Close) close = nullptr;
  decltype(&Mat_VarCreate) varCreate = nullptr;
  decltype(&Mat_VarWrite) varWrite = nullptr;
  decltype(&Mat_VarFree) varFree = nullptr;
  decltype(&Mat_VarSetCell) varSetCell = nullptr;
};

/// The library's functions, loaded once per process (thread-safe). Throws OutputError naming the library and the
/// loader's message when it cannot be loaded: the MAT-file cannot be written.
const MatioLibrary& matioLibrary();

}  // namespace armlab
