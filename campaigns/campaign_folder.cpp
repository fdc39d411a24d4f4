#include "campaigns/campaign_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "campaigns/campaign_runner.h"

namespace railcosim::campaigns {
namespace fs = std::filesystem;

namespace {
constexpr const char* kDatabase = "campaign.sqlite";
constexpr const char* kLock = ".lock";

// An exclusive flock(2) on `lock` (created if absent): the descriptor, to be closed to drop it.
int lock_folder(const std::string& lock, const std::string& busy_message) {
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + lock + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw CampaignBusyError(busy_message);
  }
  return fd;
}

// A shared flock(2) on `lock` (created if absent and possible; flock needs no write access): the
// descriptor, or -1 when the file neither exists nor can be created.
int share_folder(const std::string& lock, const std::string& busy_message) {
  int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) fd = ::open(lock.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EACCES || errno == EROFS || errno == EPERM) return -1;
    throw std::runtime_error("cannot open " + lock + ": " + std::strerror(errno));
  }
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK) throw CampaignBusyError(busy_message);
    throw std::runtime_error("cannot lock " + lock + ": " + std::strerror(error));
  }
  return fd;
}
}  // namespace

bool is_campaign_folder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / kDatabase, ec);
}

CampaignFolder::CampaignFolder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  const fs::path path(dir);
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) {
      throw NotACampaignFolderError(dir + " exists and is not a folder; give --out a new folder or a campaign folder");
    }
    // A link would make this folder write another's database (under this folder's lock, not its).
    if (fs::is_symlink(fs::symlink_status(path / kDatabase, ec))) {
      throw NotACampaignFolderError(dir + " is not a campaign folder: " + (path / kDatabase).string() +
                                    " is a symbolic link; a campaign folder holds its own database");
    }
    if (!is_campaign_folder(dir)) {
      for (const auto& entry : fs::directory_iterator(path, ec)) {
        if (entry.path().filename() != kLock) {
          throw NotACampaignFolderError(dir + " exists and is not a campaign folder (no " + kDatabase +
                                        "); give --out a new folder, or the folder of this campaign to resume it");
        }
      }
    } else if (fs::file_size(path / kDatabase, ec) == 0 && !ec) {
      // SQLite takes an empty file for a new database. A campaign killed as it started (between
      // creating the file and committing its schema) leaves only that, .lock and perhaps SQLite's
      // -journal: then it starts again. Anything else beside it says the folder is someone else's
      // (a file of theirs named campaign.sqlite), whose files the campaign would write over.
      for (const auto& entry : fs::directory_iterator(path, ec)) {
        const std::string name = entry.path().filename().string();
        if (name != kLock && name != kDatabase && name != std::string(kDatabase) + "-journal") {
          throw NotACampaignFolderError(dir + " is not a campaign folder: " + (path / kDatabase).string() +
                                        " is empty (0 bytes) and " + dir + " holds " + name +
                                        " too, which a campaign killed as it started never leaves; give --out a new "
                                        "folder");
        }
      }
    }
  } else {
    fs::create_directories(path, ec);
    if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  }
  const std::string lock = (path / kLock).string();
  lock_fd_ = lock_folder(lock, "another railcosim process is writing " + dir + " (" + lock +
                                   " is locked); wait for it to finish, or use another --out");
}

bool is_campaign_folder_locked(const std::string& dir) {
  const int fd = ::open((fs::path(dir) / kLock).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  // Exclusive: refused by any other holder, a reader's shared lock (a merge) as a writer's.
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // drops the probe's own lock, if it got one
  return locked;
}

CampaignFolderLock::CampaignFolderLock(const std::string& dir, const std::string& busy_message, Mode mode)
    : fd_(mode == Mode::exclusive ? lock_folder((fs::path(dir) / kLock).string(), busy_message)
                                  : share_folder((fs::path(dir) / kLock).string(), busy_message)) {}

CampaignFolderLock::~CampaignFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

CampaignFolder::~CampaignFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // closing drops the flock
}

std::string CampaignFolder::database() const { return (fs::path(dir_) / kDatabase).string(); }

ResultsDb CampaignFolder::open_database(const CampaignIdentity& identity) const {
  try {
    return ResultsDb::create_or_open(database(), identity);
  } catch (const NotACampaignDatabaseError& e) {
    throw NotACampaignFolderError(dir_ + " is not a campaign folder: " + e.what() +
                                  "; give --out a new folder, or the folder of this campaign to resume it");
  }
}

}  // namespace railcosim::campaigns
