#pragma once
// Writing a whole file with every system call checked. Buffered streams (and
// libraries writing through them, such as OpenEXR via OpenImageIO) report a
// write that fails at the final flush — a full disk, a file-size limit — only
// in a destructor that cannot throw, so the file is left short and the error
// lost. Encoding to memory and writing the bytes here catches it.

#include <cstddef>
#include <span>
#include <string>

namespace smear {

// Creates or truncates `path`, writes every byte, fsyncs and closes it.
// Throws std::system_error whose what() names the file and whose code() is
// the system's reason (ENOSPC, EFBIG, ...); the partial file is removed.
void WriteFileChecked(const std::string& path, std::span<const unsigned char> bytes);

}  // namespace smear
