#include "warp/h5_transform_image.h"

#include <itkVersion.h>
#include <itk_hdf5.h>
#include <sys/utsname.h>

#include <atomic>
#include <mutex>

#include "core/error.h"

namespace brainshift {
namespace {

// Owns one HDF5 identifier; `close` is its H5?close function.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t id, herr_t (*close)(hid_t)) : id(id), close(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) close(id);
  }
};

hid_t check(hid_t id, const std::string& what, const char* step) {
  if (id < 0) throw OutputError("cannot write transform file " + what + ": HDF5 failed to " + step);
  return id;
}

void check(herr_t status, const std::string& what, const char* step) {
  if (status < 0) throw OutputError("cannot write transform file " + what + ": HDF5 failed to " + step);
}

// A one-element variable-length string dataset (ITK's WriteString).
void writeString(hid_t file, const char* path, const std::string& value, const std::string& what) {
  Handle type(check(H5Tcopy(H5T_C_S1), what, "copy the string type"), H5Tclose);
  check(H5Tset_size(type.id, H5T_VARIABLE), what, "size the string type");
  const hsize_t one = 1;
  Handle space(check(H5Screate_simple(1, &one, nullptr), what, "make a dataspace"), H5Sclose);
  Handle set(check(H5Dcreate2(file, path, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what, path),
             H5Dclose);
  const char* text = value.c_str();
  check(H5Dwrite(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), what, path);
}

// A 1-D dataset of `type` (H5T_NATIVE_DOUBLE or _FLOAT: ITK's WriteParameters).
void writeArray(hid_t file, const char* path, hid_t type, const void* values, std::size_t count,
                const std::string& what) {
  const hsize_t n = count;
  Handle space(check(H5Screate_simple(1, &n, nullptr), what, "make a dataspace"), H5Sclose);
  Handle set(check(H5Dcreate2(file, path, type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what, path),
             H5Dclose);
  check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), what, path);
}

}  // namespace

std::string itkTransformH5Image(const std::string& transformType, const double* fixedParameters,
                                std::size_t fixedCount, const float* parameters, std::size_t count,
                                const std::string& what) {
  // One file at a time: register writes two fields on two threads, and HDF5 is thread-safe
  // only when built so. Its automatic error printing is off on this thread too (the switch
  // is per thread in a thread-safe build): a failure is our OutputError alone.
  static std::mutex hdf5;
  const std::lock_guard<std::mutex> lock(hdf5);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // The core driver keeps the file in memory (no backing store); it grows in steps of the
  // expected size, so a field is allocated once.
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), what, "make file access properties"), H5Pclose);
  const std::size_t expected = fixedCount * sizeof(double) + count * sizeof(float) + (1u << 16);
  check(H5Pset_fapl_core(fapl.id, expected, 0), what, "select the in-memory driver");
  // HDF5 refuses two open files of one name, even in memory.
  static std::atomic<unsigned> serial{0};
  const std::string name = "brainshift-transform-" + std::to_string(serial++) + ".h5";
  Handle file(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), what, "create the file"), H5Fclose);

  utsname os{};
  ::uname(&os);
  writeString(file.id, "/ITKVersion", itk::Version::GetITKVersion(), what);
  writeString(file.id, "/HDFVersion", H5_VERS_INFO, what);
  writeString(file.id, "/OSName", os.sysname, what);
  writeString(file.id, "/OSVersion", os.release, what);
  Handle group(check(H5Gcreate2(file.id, "/TransformGroup", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what,
                     "create /TransformGroup"),
               H5Gclose);
  Handle first(check(H5Gcreate2(file.id, "/TransformGroup/0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what,
                     "create /TransformGroup/0"),
               H5Gclose);
  writeString(file.id, "/TransformGroup/0/TransformType", transformType, what);
  // ITK's dataset names, misspelt as ITK spells them.
  writeArray(file.id, "/TransformGroup/0/TranformFixedParameters", H5T_NATIVE_DOUBLE, fixedParameters, fixedCount, what);
  writeArray(file.id, "/TransformGroup/0/TranformParameters", H5T_NATIVE_FLOAT, parameters, count, what);

  check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), what, "flush the file");
  const ssize_t size = H5Fget_file_image(file.id, nullptr, 0);
  check(static_cast<hid_t>(size), what, "size the file image");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  check(static_cast<hid_t>(H5Fget_file_image(file.id, bytes.data(), bytes.size())), what, "copy the file image");
  return bytes;
}

}  // namespace brainshift
