// What PETSc prints (PetscPrintf, PetscSynchronizedPrintf) with a prefix at the start of each line,
// while one is set: an ensemble's members print side by side, each line named by its member.
#pragma once
#include <string>

namespace icepd {
void console_prefix(const std::string &prefix); // "" : none
} // namespace icepd
