// Retargeting maps: parsing with "file:line:" errors, the shipped maps, and the per-frame
// product (values, clamping, no allocation).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "net/profile.h"
#include "net/retarget_map.h"
#include "support/net_test_support.h"
#include "coarticulation/vocabulary/input_error.h"

using namespace jali;
using namespace jali::net;

// Counts heap allocations made by this thread while counting is on (for the no-allocation check).
namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace
// Every replaceable non-aligned form, so that new and delete always pair up (ASan checks that).
namespace {
void* counted_alloc(std::size_t n) noexcept {
  if (g_counting) ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace
void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace {
std::string error_of(std::string_view text) {
  try {
    RetargetMap::parse(text, "my.map");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
float viseme(const Frame& f, Viseme v) { return f.visemes[static_cast<std::size_t>(v)]; }
}  // namespace

TEST_CASE("a map line is a weighted sum of sources", "[retarget]") {
  const auto m = RetargetMap::parse(
      "# comment line\n"
      "open = 0.5*Ah + 0.25 * Aa - 0.5*MBP   # trailing comment\n"
      "\n"
      "jawOnly=jaw\n"
      "rest = 1 - Ah\n"
      "both = JA + LI + 2*JA\n",
      "t.map");
  REQUIRE(m.channels() == 4);
  CHECK(m.names()[0] == "open");
  CHECK(m.names()[3] == "both");
  CHECK(m.matrix()(0, static_cast<int>(Viseme::Ah)) == 0.5f);
  CHECK(m.matrix()(0, static_cast<int>(Viseme::Aa)) == 0.25f);
  CHECK(m.matrix()(0, static_cast<int>(Viseme::MBP)) == -0.5f);
  CHECK(m.matrix()(1, kInputJaw) == 1.0f);
  CHECK(m.matrix()(2, kInputOne) == 1.0f);
  CHECK(m.matrix()(2, static_cast<int>(Viseme::Ah)) == -1.0f);
  CHECK(m.matrix()(3, kInputJa) == 3.0f);  // repeated sources add up
  CHECK(m.matrix()(3, kInputLi) == 1.0f);
}

TEST_CASE("map errors name the file and line and say what was expected", "[retarget]") {
  CHECK(error_of("a = Ah\nb = Ahh\n") ==
        "my.map:2: unknown source 'Ahh' (expected a viseme name from Ah ... GK, JA, LI, jaw or a number)");
  CHECK(error_of("a Ah\n") == "my.map:1: expected '<channel> = <terms>'");
  CHECK(error_of("a = Ah\n\na = Aa\n") == "my.map:3: channel 'a' is defined twice");
  CHECK(error_of("a b = Ah\n") ==
        "my.map:1: expected a channel name of 1-63 letters, digits, '_', '.' or '-', found 'a b'");
  CHECK(error_of("a =\n") == "my.map:1: expected at least one term after '='");
  CHECK(error_of("a = Ah Aa\n") == "my.map:1: expected '+' or '-' between terms, found 'A'");
  CHECK(error_of("a = 0.5*\n") == "my.map:1: expected a number or a source name (a viseme, JA, LI or jaw)");
  CHECK(error_of("# only a comment\n") == "my.map: expected at least one channel line");
  CHECK_THROWS_WITH(RetargetMap::load("/nonexistent/x.map"), "/nonexistent/x.map: cannot open the map file");
}

TEST_CASE("the shipped maps load and have the documented channels", "[retarget]") {
  auto names = [](std::string_view profile) {
    const ProfileSpec* p = find_profile(profile);
    REQUIRE(p != nullptr);
    return RetargetMap::parse(p->default_map, std::string(p->map_file)).names();
  };
  CHECK(names("vmc") == std::vector<std::string>{"A", "I", "U", "E", "O"});
  CHECK(names("vmc1") == std::vector<std::string>{"aa", "ih", "ou", "ee", "oh"});
  CHECK(names("oculus") == std::vector<std::string>{"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                                    "nn", "RR", "aa", "E", "ih", "oh", "ou"});
  const auto arkit = names("arkit");
  CHECK(arkit.size() == 19);
  for (const char* n : {"jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthPressLeft", "tongueOut"})
    CHECK(std::find(arkit.begin(), arkit.end(), n) != arkit.end());
  CHECK(names("arkit-osc") == arkit);
}

TEST_CASE("applying a map is the matrix product, clamped to 0..1, without allocating", "[retarget]") {
  Retargeter r(RetargetMap::parse("a = 0.5*Ah + 0.25*Aa\nj = jaw\nsil = 1 - Ah - Aa\nbig = 3*JA\nneg = -LI\n", "t.map"));
  Frame f = test::make_frame(17);
  g_counting = true;
  g_allocations = 0;
  const auto y = r.apply(f);
  g_counting = false;
  CHECK(g_allocations == 0);
  REQUIRE(y.size() == 5);
  const float ah = viseme(f, Viseme::Ah), aa = viseme(f, Viseme::Aa);
  CHECK(y[0] == Approx(0.5f * ah + 0.25f * aa).margin(1e-6));
  CHECK(y[1] == Approx(f.jaw).margin(1e-6));
  CHECK(y[2] == Approx(std::clamp(1.0f - ah - aa, 0.0f, 1.0f)).margin(1e-6));
  CHECK(y[3] == Approx(std::min(1.0f, 3.0f * f.ja)).margin(1e-6));
  CHECK(y[4] == 0.0f);  // -LI < 0 clamps to 0
}
