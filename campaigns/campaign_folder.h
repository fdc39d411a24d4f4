#pragma once
// The folder of one campaign, held by one process at a time. Opening it creates it if absent and
// refuses a folder that exists but is not a campaign folder (one with campaign.sqlite, a file of
// its own and not a symbolic link, or empty; a campaign.sqlite of 0 bytes only with nothing else
// but .lock and campaign.sqlite-journal, what a campaign killed as it started leaves; a table-less
// one of more bytes is someone's: open_database refuses it),
// so that a mistyped --out never writes into someone else's files; then takes an exclusive
// flock(2) on DIR/.lock for the object's lifetime (the kernel drops it if the process dies, so a
// kill -9 never leaves a stale lock).
#include <string>

#include "campaigns/results_db.h"

namespace railcosim::campaigns {

class CampaignFolder {
 public:
  // Throws NotACampaignFolderError, CampaignBusyError (campaign_runner.h), or std::runtime_error
  // when the folder cannot be created.
  explicit CampaignFolder(const std::string& dir);
  ~CampaignFolder();
  CampaignFolder(const CampaignFolder&) = delete;
  CampaignFolder& operator=(const CampaignFolder&) = delete;

  const std::string& dir() const { return dir_; }
  std::string database() const;  // DIR/campaign.sqlite
  // ResultsDb::create_or_open of database(); a file that is not a campaign database or is
  // damaged (NotACampaignDatabaseError) means DIR is not a campaign folder: NotACampaignFolderError
  // naming the file and why, the file left as it was.
  ResultsDb open_database(const CampaignIdentity& identity) const;

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

// The flock(2) of DIR/.lock alone, for the object's lifetime, without CampaignFolder's checks.
// exclusive: `railcosim report DIR` rewrites summary.json, runs.csv and report.html, which the
// campaign writing DIR rewrites too, so it must not run while another process holds the folder.
// shared: `railcosim merge` only reads its input folders, but must not read one a campaign is
// still writing (its runs would be missing from OUT); several merges may read one folder at once,
// and a campaign on the folder is refused meanwhile. A folder in which DIR/.lock does not exist and
// cannot be created (read-only to this user) is then read without a lock.
class CampaignFolderLock {
 public:
  enum class Mode { exclusive, shared };
  // Throws CampaignBusyError(busy_message) if another process holds the lock (exclusively, for a
  // shared one), std::runtime_error if DIR/.lock cannot be opened (exclusive) or locked.
  CampaignFolderLock(const std::string& dir, const std::string& busy_message, Mode mode = Mode::exclusive);
  ~CampaignFolderLock();
  CampaignFolderLock(const CampaignFolderLock&) = delete;
  CampaignFolderLock& operator=(const CampaignFolderLock&) = delete;

 private:
  int fd_ = -1;
};

// True if `dir` holds a campaign database (railcosim report and merge tell campaign folders
// from run folders by it).
bool is_campaign_folder(const std::string& dir);

// True if another process holds DIR/.lock, exclusively or shared (a campaign or a report writing
// DIR, a merge reading it). Creates nothing: false if DIR/.lock does not exist.
bool is_campaign_folder_locked(const std::string& dir);

}  // namespace railcosim::campaigns
