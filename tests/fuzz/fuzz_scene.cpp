// libFuzzer harness: scene JSON, as `solve --scene` (parseScene) and `register --scene`
// (readRegistrationScene) read it. Paths named in a scene need not exist for the solve
// scene; the registration scene checks its files, so most inputs end there with an InputError.
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "pipeline/registration_scene.h"
#include "pipeline/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace brainshift;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fuzz::InputFile file(data, size, ".json");
  const std::string name = file.path().string();
  fuzz::expectReadOrInputError([&] { (void)parseScene(text, file.path()); }, name);
  fuzz::expectReadOrInputError([&] { (void)readRegistrationScene(file.path()); }, name);
  return 0;
}
