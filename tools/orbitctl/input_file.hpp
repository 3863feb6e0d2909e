#pragma once
// Opening a user-named input file with the same sentence for every failure, whatever reads it.

#include <fstream>
#include <string>
#include <string_view>

namespace orbitctl {

// Opens `path` for binary reading. Throws InputError "path: cannot open <noun>: <reason>" (or
// "...: it is a directory"); noun is e.g. "the file" or "the config file".
[[nodiscard]] std::ifstream open_input_file(const std::string& path, std::string_view noun);

}  // namespace orbitctl
