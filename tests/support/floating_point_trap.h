// Traps invalid operations (NaN), divisions by zero and overflows inside a test case, restoring the
// previous mask afterwards (STYLE rule 14: tests trap floating-point errors). Put one at the top of
// every TEST_CASE that runs an operator, a driver or a cycle: a SIGFPE there is a bug in the library.
#pragma once

#include <cfenv>

namespace evomesh_test {

class FloatingPointTrap {
public:
  FloatingPointTrap() : previous_(fegetexcept()) {
    std::feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  }
  ~FloatingPointTrap() {
    fedisableexcept(FE_ALL_EXCEPT);
    feenableexcept(previous_);
  }
  FloatingPointTrap(const FloatingPointTrap&) = delete;
  FloatingPointTrap& operator=(const FloatingPointTrap&) = delete;

private:
  int previous_;
};

// Lifts the trap for a block that hands non-finite or overflowing values to the library ON PURPOSE,
// to test that it refuses them (a NaN rho, a NaN coordinate, products beyond the double range):
// comparing a NaN raises FE_INVALID (IEEE 754 ordered comparisons), which is how such input is told
// apart. The flags the block raised are cleared and the previous mask restored at its end. Keep the
// block to the calls that take the bad value.
class NonFiniteInput {
public:
  NonFiniteInput() : previous_(fegetexcept()) { fedisableexcept(FE_ALL_EXCEPT); }
  ~NonFiniteInput() {
    std::feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(previous_);
  }
  NonFiniteInput(const NonFiniteInput&) = delete;
  NonFiniteInput& operator=(const NonFiniteInput&) = delete;

private:
  int previous_;
};

}  // namespace evomesh_test
