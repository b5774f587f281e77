// The range transform runs Debian's kissfft even in programs that also link PCL, whose
// libpcl_common exports functions of the same names (see radar_io/signal/CMakeLists.txt): the
// definition every call binds to at run time is the first one in the global scope.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <string>

namespace {

std::string library_defining(const char* symbol) {
  void* address = dlsym(RTLD_DEFAULT, symbol);
  if (address == nullptr) return "(not found)";
  Dl_info info{};
  if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "(unknown)";
  return info.dli_fname;
}

}  // namespace

TEST(SignalLink, KissFftComesFromDebiansLibrary) {
  for (const char* symbol : {"kiss_fft", "kiss_fft_alloc", "kiss_fftr", "kiss_fftr_alloc"}) {
    const std::string library = library_defining(symbol);
    EXPECT_NE(library.find("libkissfft-float"), std::string::npos) << symbol << " is bound to " << library;
  }
}
