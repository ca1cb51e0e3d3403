// Output folders that appear whole or not at all: the files are written into a fresh temporary
// sibling, which then replaces the folder. A failure midway leaves the previous folder as it
// was, never new files mixed with old ones.
#pragma once

#include <functional>
#include <string>

namespace hvio::eval {

// Whether `dir` may be replaced: it does not exist, is an empty folder, or is a folder that
// `is_ours` recognises (e.g. an earlier eval folder). Throws InputError(dir, 0, field, ...) for
// a file or any other non-empty folder, so that nothing of the user's is deleted.
void checkReplaceableFolder(const std::string& dir, const std::string& field,
                            const std::function<bool(const std::string&)>& is_ours);

// Checks `dir` as above, creates its parents, calls write(tmp) on a fresh "<dir>.partial", then
// moves the previous `dir` aside to "<dir>.previous", renames the partial folder to `dir` and
// deletes the previous one. If write or the rename throws, the partial folder is removed, the
// previous `dir` is put back and the exception propagates.
void writeFolderAtomically(const std::string& dir, const std::string& field,
                           const std::function<bool(const std::string&)>& is_ours,
                           const std::function<void(const std::string& tmp_dir)>& write);

}  // namespace hvio::eval
