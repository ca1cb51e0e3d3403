// Output files appear whole or not at all: written under a temporary name, then renamed.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace hvio {

// Calls write(stream) on "<path>.tmp", then renames it to path. Throws std::runtime_error (and
// removes the temporary) if the stream fails or write throws.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace hvio
