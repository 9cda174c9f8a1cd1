// Reading a whole file.
#pragma once

#include <string>

#include "tractionlab/io/error.hpp"

namespace tl::io {

/// The bytes of the file at path. Throws IoError ("cannot read PATH") if it cannot
/// be opened or read.
std::string read_file(const std::string& path);

}  // namespace tl::io
