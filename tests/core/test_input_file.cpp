#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/input_file.h"

using namespace brainshift;
namespace fs = std::filesystem;

// A missing file, a directory and a device (/dev/null exists but holds nothing to read) are
// told apart; a regular file passes.
TEST(InputFile, MissingDirectoryAndDeviceAreToldApart) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_input_file_test";
  fs::create_directories(dir);
  std::ofstream(dir / "ok.txt") << "x";
  EXPECT_EQ(inputFileProblem(dir / "ok.txt"), "");
  EXPECT_EQ(inputFileProblem(dir / "missing.nrrd"), "file not found: " + (dir / "missing.nrrd").string());
  EXPECT_NE(inputFileProblem(dir).find("not a regular file"), std::string::npos);
  EXPECT_NE(inputFileProblem("/dev/null").find("not a regular file (a directory, device or pipe): /dev/null"),
            std::string::npos);
  try {
    requireInputFile("/dev/null", "image");
    FAIL() << "/dev/null accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "image file is not a regular file (a directory, device or pipe): /dev/null");
  }
  EXPECT_NO_THROW(requireInputFile(dir / "ok.txt", "image"));
  fs::remove_all(dir);
}
