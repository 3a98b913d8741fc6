// The example modules of the thesis's statics chapter, declared once for the
// tests that use them (statics, revolute FK, tetrahedron FK).
#ifndef CDRA_TESTS_CORE_THESIS_EXAMPLES_H_
#define CDRA_TESTS_CORE_THESIS_EXAMPLES_H_

#include "cdra/core/module.h"

namespace cdra::core::testing_support {

// §4.3.5(a): b1 = (-100, 0, -100), b2 = (100, 0, -100), p1 = (-75, 0, 50),
// p2 = (75, 0, 50).
template <typename T>
ModuleGeometry<T> OneDofExample() {
  ModuleGeometry<T> g;
  g.type = JointType::kRevolute;
  g.base.resize(3, 2);
  g.platform.resize(3, 2);
  g.base << T(-100), T(100), T(0), T(0), T(-100), T(-100);
  g.platform << T(-75), T(75), T(0), T(0), T(50), T(50);
  return g;
}

// Table 4.1: b1..b4 = (+-50, +-50, -100); cables 1 and 4 end at
// p1 = (30, 0, 75), cables 2 and 3 at p2 = (-30, 0, 75)
// (docs/conventions.md, "Table 4.1").
template <typename T>
ModuleGeometry<T> FourCableExample() {
  ModuleGeometry<T> g;
  g.type = JointType::kSpherical;
  g.base.resize(3, 4);
  g.platform.resize(3, 4);
  g.base << T(50), T(-50), T(-50), T(50),  //
      T(50), T(50), T(-50), T(-50),        //
      T(-100), T(-100), T(-100), T(-100);
  g.platform << T(30), T(-30), T(-30), T(30),  //
      T(0), T(0), T(0), T(0),                  //
      T(75), T(75), T(75), T(75);
  return g;
}

}  // namespace cdra::core::testing_support

#endif  // CDRA_TESTS_CORE_THESIS_EXAMPLES_H_
