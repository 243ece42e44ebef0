#pragma once
// An ITK HDF5 transform file (the layout ITK's HDF5TransformIO reads: /ITKVersion,
// /HDFVersion, /OSName, /OSVersion, /TransformGroup/0/{TransformType,
// TranformFixedParameters, TranformParameters}) built in memory with HDF5's core driver.
// ITK's own writer writes through HDF5 to disk, and HDF5 1.10 crashes in H5Fclose when that
// disk fills; built in memory, the bytes go to disk by a plain write whose failure is an
// OutputError (core/memory_file.h).
#include <string>
#include <vector>

namespace brainshift {

/// The bytes of an HDF5 file holding one ITK transform of type `transformType` (e.g.
/// "DisplacementFieldTransform_float_3_3") with these fixed parameters (doubles) and
/// parameters (floats, as in a transform of float precision). `what` names the file in an
/// OutputError.
std::string itkTransformH5Image(const std::string& transformType, const double* fixedParameters,
                                std::size_t fixedCount, const float* parameters, std::size_t count,
                                const std::string& what);

}  // namespace brainshift
