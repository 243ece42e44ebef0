#pragma once
// Shared by the material tests: the message of the InputError a call throws.
#include <string>

#include "core/error.h"

namespace brainshift::test {

/// what() of the InputError thrown by f(), or "" when f() does not throw one.
template <class F>
std::string inputErrorMessage(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace brainshift::test
