#pragma once
// The toolchain tag a plugin and the host must share: C++ types (std::string, vtables)
// cross the boundary, so compiler family, major version and libstdc++'s dual ABI must match.

#define MCDT_STRINGIFY_(x) #x
#define MCDT_STRINGIFY(x) MCDT_STRINGIFY_(x)

#if defined(__clang__)
#define MCDT_COMPILER_TAG_ "clang-" MCDT_STRINGIFY(__clang_major__)
#elif defined(__GNUC__)
#define MCDT_COMPILER_TAG_ "gcc-" MCDT_STRINGIFY(__GNUC__)
#else
#define MCDT_COMPILER_TAG_ "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define MCDT_STDLIB_TAG_ "libstdc++-cxx11abi" MCDT_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define MCDT_STDLIB_TAG_ "libc++"
#else
#include <string>  // defines _GLIBCXX_USE_CXX11_ABI on libstdc++
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define MCDT_STDLIB_TAG_ "libstdc++-cxx11abi" MCDT_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#else
#define MCDT_STDLIB_TAG_ "unknown-stdlib"
#endif
#endif

/// e.g. "gcc-12;libstdc++-cxx11abi1". Clang and GCC on libstdc++ interoperate, but the
/// host is strict: the tag must match exactly unless MCDT_ALLOW_TOOLCHAIN_MISMATCH is set.
#define MCDT_TOOLCHAIN_TAG MCDT_COMPILER_TAG_ ";" MCDT_STDLIB_TAG_
