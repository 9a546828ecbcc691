// For the tests of SUNDIALS' generic entry points that the program defines itself
// (core/sim/src/serial_vector_ops.cpp, fixed_point_solver_ops.cpp, dense_solver_ops.cpp): the
// library's own definition of one, and the check that the program's are the ones bound.
#pragma once

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace passivearm::testing {

// CVODE's own definition of the entry point `name`, searched from the library (whose copy the
// program's definition hides from every other lookup); nullptr if CVODE has none.
inline void* LibraryEntryPoint(const char* name) {
  static void* const cvode = dlopen("libsundials_cvode.so.6", RTLD_NOW | RTLD_NOLOAD);
  return cvode != nullptr ? dlsym(cvode, name) : nullptr;
}

// Each (name, the program's function): the dynamic linker's global lookup, which binds the
// libraries' calls, finds the program's definition, and CVODE's own is another, inside CVODE.
// If a build made the program's definitions local (a shared core with hidden symbols), the
// unoptimised library ones would run again: this is what would say so.
inline void ExpectBoundToTheProgram(const std::vector<std::pair<const char*, void*>>& ours) {
  for (const auto& [name, address] : ours) {
    EXPECT_EQ(dlsym(RTLD_DEFAULT, name), address) << name;
    void* own = LibraryEntryPoint(name);
    ASSERT_NE(own, nullptr) << name;
    EXPECT_NE(own, address) << name;
    Dl_info info{};
    ASSERT_NE(dladdr(own, &info), 0) << name;
    EXPECT_NE(std::string(info.dli_fname).find("libsundials_cvode"), std::string::npos) << name;
  }
}

// The library's own entry point `name` as a function of type F.
template <typename F>
F LibraryEntryPointAs(const char* name) {
  return reinterpret_cast<F>(LibraryEntryPoint(name));
}

}  // namespace passivearm::testing
