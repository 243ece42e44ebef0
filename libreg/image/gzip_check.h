#pragma once
// Integrity of compressed image data, checked before ITK reads it: ITK's NIfTI, NRRD and
// MetaImage readers hand back whatever a damaged stream inflates to (half an image,
// flipped bytes) without an error.
#include <cstdint>
#include <filesystem>

namespace brainshift {

/// Inflates the gzip stream (one or more members) that starts `offset` bytes into `path`
/// and returns its inflated size in bytes. Every member's CRC-32 and length trailer is
/// verified; the data is streamed through a small buffer, never held whole.
/// Throws InputError naming the file when the stream is corrupt or cut short.
std::uint64_t verifiedGzipSize(const std::filesystem::path& path, std::uint64_t offset = 0);

/// The same for one zlib stream (RFC 1950, as MetaImage's CompressedData holds): its
/// Adler-32 trailer is verified; bytes after the stream's end are not read.
std::uint64_t verifiedZlibSize(const std::filesystem::path& path, std::uint64_t offset = 0);

}  // namespace brainshift
