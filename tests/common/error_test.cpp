// The library's error types (common/error.h): one hierarchy under evomesh::Error, InputError naming
// file and line, EVOMESH_ASSERT naming the source file and line.
#include <catch2/catch.hpp>

#include "common/error.h"
#include "tests/support/floating_point_trap.h"

#include <stdexcept>
#include <string>
#include <type_traits>

using namespace evomesh;

namespace {

static_assert(std::is_base_of_v<std::runtime_error, Error>);
static_assert(std::is_base_of_v<Error, InputError>);
static_assert(std::is_base_of_v<Error, RequestError>);
static_assert(std::is_base_of_v<Error, InternalError>);
static_assert(!std::is_base_of_v<InputError, RequestError> && !std::is_base_of_v<RequestError, InputError>);
static_assert(!std::is_base_of_v<InputError, InternalError> && !std::is_base_of_v<RequestError, InternalError>);

// The handler the header describes: bugs apart, then every other evomesh error, then the rest.
template <class Throw>
std::string handled_as(Throw thrower) {
  try {
    thrower();
  } catch (const InternalError&) {
    return "bug";
  } catch (const InputError&) {
    return "input";
  } catch (const RequestError&) {
    return "request";
  } catch (const Error&) {
    return "error";
  } catch (const std::exception&) {
    return "other";
  }
  return "none";
}

void failing_check(int value) { EVOMESH_ASSERT_MSG(value > 0, "value must be positive, not " + std::to_string(value)); }

}  // namespace

TEST_CASE("InputError names the file and the line", "[error]") {
  evomesh_test::FloatingPointTrap trap;
  const InputError e("mesh.msh", 12, "triangle 3 (nodes 4 7 9) is clockwise");
  CHECK(std::string(e.what()) == "mesh.msh:12: triangle 3 (nodes 4 7 9) is clockwise");
  CHECK(e.file() == "mesh.msh");
  CHECK(e.line() == 12);
  CHECK(e.problem() == "triangle 3 (nodes 4 7 9) is clockwise");
  CHECK(e.reason() == InputError::Reason::Other);

  CHECK(std::string(InputError("mesh.msh", 0, "the mesh has no triangles").what()) == "mesh.msh: the mesh has no triangles");
  CHECK(std::string(InputError("", 0, "no field 'rho'").what()) == "<input>: no field 'rho'");

  const InputError reversed("a.vtu", 5, "tetrahedron 1 is inverted", InputError::Reason::ConsistentlyReversed);
  CHECK(reversed.reason() == InputError::Reason::ConsistentlyReversed);
  CHECK(std::string(reversed.what()) == "a.vtu:5: tetrahedron 1 is inverted");
}

TEST_CASE("every error is an evomesh::Error, and a handler can tell them apart", "[error]") {
  evomesh_test::FloatingPointTrap trap;
  CHECK(handled_as([] { throw InputError("f", 1, "bad"); }) == "input");
  CHECK(handled_as([] { throw RequestError("unknown domain 'cube'"); }) == "request");
  CHECK(handled_as([] { throw InternalError("broken"); }) == "bug");
  CHECK(handled_as([] { failing_check(-1); }) == "bug");
  CHECK(handled_as([] { throw std::invalid_argument("not ours"); }) == "other");
  CHECK(handled_as([] { failing_check(1); }) == "none");

  // One catch of Error takes them all, bugs too.
  for (auto thrower : {+[] { throw InputError("f", 1, "bad"); }, +[] { throw RequestError("no"); }, +[] { failing_check(0); }})
    CHECK_THROWS_AS(thrower(), Error);
}

TEST_CASE("EVOMESH_ASSERT names the source file, the line, the expression and the message", "[error]") {
  evomesh_test::FloatingPointTrap trap;
  const int line = __LINE__ + 2;
  try {
    EVOMESH_ASSERT(1 + 1 == 3);
    FAIL("no throw");
  } catch (const InternalError& e) {
    CHECK(std::string(e.what()) == std::string(__FILE__) + ":" + std::to_string(line) + ": internal check failed: 1 + 1 == 3");
  }
  CHECK_THROWS_WITH(failing_check(-2), Catch::Contains("error_test.cpp:") && Catch::Contains("value > 0") &&
                                           Catch::Contains("(value must be positive, not -2)"));
}
