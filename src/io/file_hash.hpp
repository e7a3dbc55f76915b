#pragma once
/// The SHA-256 of a file (OpenSSL's EVP digest, Debian's libssl-dev), hex, as sha256sum prints
/// it: how a report names the exact data it was made from.
#include <string>

namespace pendular::io {

/// Throws InputError if the file cannot be read.
std::string sha256_of_file(const std::string& path);

}  // namespace pendular::io
