// Putting a finished file under its final name so that it survives a machine crash, not only a kill.
#pragma once

#include <filesystem>
#include <system_error>

namespace durable {

// Flushes `from` to the disk (fsync), renames it to `to` (atomic within one file system), then flushes the
// directory that holds `to`, so that the new name is on the disk too. A rename alone is atomic against a kill
// of the process but not against a crash or a power loss: the kernel may write the new directory entry before
// the file's blocks, and after the reboot the final name would hold an empty or truncated file that Make or
// Snakemake take for a finished result (fsync(2), rename(2): POSIX; the order of fsync, rename, fsync of the
// directory is the one the Linux man page of fsync and the ext4 and XFS documentation give).
// On failure `ec` says why: fsync or rename of `from`; a file system that cannot fsync (EINVAL, e.g. some
// network or pseudo file systems) is not an error, and neither is a failed flush of the directory once the
// rename is done (the file is in place; only its durability is unknown).
void sync_and_rename(const std::filesystem::path& from, const std::filesystem::path& to, std::error_code& ec);

}  // namespace durable
