// An output folder that appears whole or not at all, and never replaces anything hvio did not
// write. Files are written into a fresh staging folder beside the target (unique name); commit()
// stamps it with a marker file and swaps it in: an existing target is renamed aside first and
// deleted only after the new folder is in place, so a crash at any point leaves either the old
// or the new output. An existing target is replaced only if it is empty or holds the same
// marker (a previous output of the same kind); anything else is refused with an InputError.
#pragma once

#include <string>

namespace hvio {

class StagedDirectory {
 public:
  // kind names the marker, e.g. "dataset" -> "<dir>/.hvio-dataset". field names the option
  // (e.g. "--out") in error messages. Throws InputError if dir may not be replaced.
  StagedDirectory(std::string dir, std::string kind, const std::string& field);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Throws InputError unless dir is absent (with an existing parent), empty, or a previous
  // output of this kind: for checking an --out option before any work is done.
  static void checkReplaceable(const std::string& dir, const std::string& kind,
                               const std::string& field);

  // For outputs written in place (whose files refer to each other by path, like the demo's):
  // checks dir as above, deletes a previous output of this kind, creates dir and stamps it.
  static void prepareInPlace(const std::string& dir, const std::string& kind,
                             const std::string& field);

  // The staging folder to write into.
  const std::string& path() const { return staging_; }
  void commit();

 private:
  std::string dir_;
  std::string kind_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace hvio
