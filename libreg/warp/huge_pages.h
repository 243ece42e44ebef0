#pragma once
// Internal to the warp layer: big zero-filled buffers backed by transparent huge pages
// (where granted, one first-touch page fault per 2 MiB instead of per 4 KiB). With THP in
// `madvise` mode (Debian's default) the kernel uses 2 MiB pages only for ranges advised so.
#include <cstddef>
#include <vector>

namespace brainshift::detail {

/// Advises the kernel to back [p, p + bytes) with huge pages (no-op where unsupported).
void adviseHugePages(void* p, std::size_t bytes);

/// v = n copies of `value`, the storage advised for huge pages before it is first touched.
template <class T, class A>
void assignHuge(std::vector<T, A>& v, std::size_t n, const T& value) {
  v.clear();
  v.shrink_to_fit();
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
  v.assign(n, value);
}

}  // namespace brainshift::detail
