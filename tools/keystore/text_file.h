#pragma once

// Whole small files in and out, with the reason on failure; private keys are written 0600.

#include <filesystem>
#include <string>

namespace neurodmc::keystore {

/// The bytes of @p file. @throws std::runtime_error naming the file and the reason.
std::string ReadTextFile(const std::filesystem::path& file);

/// Writes @p text to @p file (replacing it) with permission bits @p mode exactly (0644 for
/// public files, 0600 for private keys), whatever the umask. @throws std::runtime_error.
void WriteTextFile(const std::filesystem::path& file, const std::string& text,
                   std::filesystem::perms mode);

inline constexpr std::filesystem::perms kPublicFileMode =
    std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
    std::filesystem::perms::group_read | std::filesystem::perms::others_read;
inline constexpr std::filesystem::perms kPrivateFileMode =
    std::filesystem::perms::owner_read | std::filesystem::perms::owner_write;

}  // namespace neurodmc::keystore
