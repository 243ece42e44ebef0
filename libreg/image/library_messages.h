#pragma once
// The C libraries under ITK's readers (niftilib, MetaIO) print their own lines to stderr
// ("** ERROR: nifti_convert_nhdr2nim: bad datatype") for a file they refuse, before ITK's
// exception, which our InputError reports naming the file. While a LibraryMessages lives,
// stderr (file descriptor 2) goes to a private temporary file; take() hands the lines to the
// caller, who puts them into its one message. The redirect is process-wide, so it is held only
// around header reads (where the libraries refuse a file), never around long voxel reads that
// run while other threads print progress.
#include <string>

namespace brainshift {

class LibraryMessages {
 public:
  LibraryMessages();   ///< holds back stderr (a no-op if no temporary file can be made)
  ~LibraryMessages();  ///< restores stderr; lines not taken are dropped
  LibraryMessages(const LibraryMessages&) = delete;
  LibraryMessages& operator=(const LibraryMessages&) = delete;

  /// Restores stderr and returns what was printed meanwhile as one line ("" if nothing):
  /// "** ERROR: " prefixes and line breaks become "; ".
  std::string take();

 private:
  int saved_ = -1;  ///< the original stderr, dup'ed
  int file_ = -1;   ///< the temporary file receiving stderr
};

}  // namespace brainshift
