#include "image/gzip_check.h"

#include <zlib.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"

namespace brainshift {

namespace {

// Inflates from `offset` to the end of the stream: gzip (all members, CRC-32 and length
// trailers) or a single zlib stream (Adler-32 trailer). Returns the inflated size.
std::uint64_t verifiedInflatedSize(const std::filesystem::path& path, std::uint64_t offset, bool gzip) {
  const char* kind = gzip ? "gzip" : "zlib";
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError("cannot open " + path.string());
  if (std::fseek(f.get(), static_cast<long>(offset), SEEK_SET) != 0)
    throw InputError(path.string() + ": compressed data expected at byte " + std::to_string(offset) +
                     ", past the end of the file");
  z_stream z{};
  if (inflateInit2(&z, gzip ? 16 + MAX_WBITS : MAX_WBITS) != Z_OK) throw InputError(path.string() + ": cannot start zlib inflate");
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{z};
  std::vector<unsigned char> in(1 << 16), out(1 << 16);
  std::uint64_t total = 0;
  bool inMember = true;  // inside a gzip member (the first one is required)
  bool eof = false;
  for (;;) {
    if (z.avail_in == 0 && !eof) {
      z.avail_in = static_cast<uInt>(std::fread(in.data(), 1, in.size(), f.get()));
      z.next_in = in.data();
      if (std::ferror(f.get())) throw InputError("cannot read " + path.string());
      eof = z.avail_in == 0;
    }
    if (!inMember) {  // another member follows a complete one (concatenated gzip)
      if (z.avail_in == 0) break;
      if (inflateReset(&z) != Z_OK) throw InputError(path.string() + ": zlib inflate failed");
      inMember = true;
    }
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    const int rc = inflate(&z, Z_NO_FLUSH);
    total += out.size() - z.avail_out;
    if (rc == Z_STREAM_END) {
      inMember = false;
      if (!gzip) break;  // one zlib stream
      continue;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      std::string why = z.msg ? z.msg : "zlib error " + std::to_string(rc);
      if (why == "incorrect data check") why += gzip ? ": CRC-32 mismatch" : ": Adler-32 mismatch";
      if (why == "incorrect length check") why += ": length trailer mismatch";
      throw InputError(path.string() + ": corrupt " + kind + " data after " + std::to_string(total) + " inflated bytes (" +
                       why + ")");
    }
    if (eof && z.avail_in == 0 && z.avail_out != 0) break;  // all input used, no output pending: cut short
  }
  if (inMember)
    throw InputError(path.string() + ": " + kind + " data is truncated: the stream ends after " +
                     std::to_string(total) + " inflated bytes, without its " +
                     (gzip ? "CRC-32 and length" : "Adler-32") + " trailer");
  return total;
}

}  // namespace

std::uint64_t verifiedGzipSize(const std::filesystem::path& path, std::uint64_t offset) {
  return verifiedInflatedSize(path, offset, true);
}

std::uint64_t verifiedZlibSize(const std::filesystem::path& path, std::uint64_t offset) {
  return verifiedInflatedSize(path, offset, false);
}

}  // namespace brainshift
