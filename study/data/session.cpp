#include "study/data/session.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include "volume/base/format.h"

namespace dc::study {

Result<void> checkParticipantId(const std::string& id) {
  if (id.empty()) return badUsage("--participant must not be empty");
  for (unsigned char c : id) {
    if (c < 0x20 || c == 0x7f) {
      return badUsage("--participant must not contain control characters (tabs, newlines)");
    }
  }
  if (id.size() > 256) return badUsage("--participant is longer than 256 bytes");
  return {};
}

Result<void> checkStationName(const std::string& name, const std::string& option) {
  const bool ok = !name.empty() && name.size() <= 32 &&
                  std::all_of(name.begin(), name.end(), [](unsigned char c) {
                    return std::isalnum(c) || c == '-' || c == '_';
                  });
  if (!ok) {
    return badUsage(option + " must be 1 to 32 letters, digits, '-' or '_' (got \"" + name + "\")");
  }
  return {};
}

namespace {

// SQLite locks bytes from 2^30 up (the pending, reserved and shared bytes); sessions lock far
// above them, one byte each.
constexpr off_t kSessionLockBase = off_t{1} << 60;

std::mutex lockMutex;

struct flock sessionByte(short type, std::int64_t sessionId) {
  struct flock fl {};
  fl.l_type = type;
  fl.l_whence = SEEK_SET;
  fl.l_start = kSessionLockBase + static_cast<off_t>(sessionId);
  fl.l_len = 1;
  return fl;
}

}  // namespace

SessionLock::~SessionLock() {
  // Unlock only: the descriptor stays open (see acquire). A forked child's copy is not its.
  if (::getpid() != pid_) return;
  const std::lock_guard guard(lockMutex);
  struct flock fl = sessionByte(F_UNLCK, sessionId_);
  (void)::fcntl(fd_, F_OFD_SETLK, &fl);
}

Result<std::shared_ptr<const SessionLock>> SessionLock::acquire(const std::string& dbPath,
                                                                std::int64_t sessionId,
                                                                const std::string& participantId) {
  if (dbPath == ":memory:") return std::shared_ptr<const SessionLock>();
  // Any close() of a descriptor of the file would drop this process's POSIX locks on it,
  // SQLite's included; so each database file gets one descriptor, opened on first use and
  // kept until the process ends (an open descriptor also keeps its inode number unique).
  // Within the process a session's lock is shared: OFD locks would refuse a second one.
  // Keyed by process too: a forked child inherits these maps and descriptors, but a lock
  // taken through an inherited descriptor would be its parent's.
  using File = std::tuple<pid_t, dev_t, ino_t>;
  static std::map<File, int> descriptors;
  static std::map<std::pair<File, std::int64_t>, std::weak_ptr<const SessionLock>> held;
  struct stat st {};
  if (::stat(dbPath.c_str(), &st) != 0)
    return ioError(dbPath, strf("cannot lock the session: %s", std::strerror(errno)));
  const std::lock_guard guard(lockMutex);
  const File file{::getpid(), st.st_dev, st.st_ino};
  if (auto existing = held[{file, sessionId}].lock()) return existing;
  auto [it, fresh] = descriptors.try_emplace(file, -1);
  if (fresh) {
    it->second = ::open(dbPath.c_str(), O_RDWR | O_CLOEXEC);  // a write lock needs it
    if (it->second < 0) {
      const int err = errno;
      descriptors.erase(it);
      return ioError(dbPath, strf("cannot open to lock the session: %s", std::strerror(err)));
    }
  }
  struct flock fl = sessionByte(F_WRLCK, sessionId);
  if (::fcntl(it->second, F_OFD_SETLK, &fl) != 0) {
    const int err = errno;
    if (err == EAGAIN || err == EACCES)
      return badInput(dbPath, "the session of participant \"" + participantId +
                                  "\" is being run by another process; a session runs in one "
                                  "process at a time (wait for it to end, then --resume)");
    return ioError(dbPath, strf("cannot lock the session: %s", std::strerror(err)));
  }
  std::shared_ptr<const SessionLock> lock(new SessionLock(it->second, sessionId, ::getpid()));
  held[{file, sessionId}] = lock;
  return lock;
}

Result<ActiveSession> openSession(StudyStore& store, const Protocol& protocol,
                                  const SessionRequest& req) {
  if (auto ok = checkParticipantId(req.participantId); !ok) return std::unexpected(ok.error());
  ActiveSession s;
  if (!req.resume) {
    NewSession n{req.participantId, req.source, protocol.name, protocol.digest, protocol.text,
                 req.observer,      {},         req.station,   protocol.hash};
    n.makePlan = [&](int number) -> Result<std::string> {
      auto plan = makeSessionPlan(protocol, number);
      if (!plan) return std::unexpected(plan.error());
      return planToJson(*plan);
    };
    auto info = store.startSession(n);
    if (!info) return std::unexpected(info.error());
    s.info = std::move(*info);
    auto lock = SessionLock::acquire(store.path(), s.info.sessionId, req.participantId);
    if (!lock) return std::unexpected(lock.error());
    s.lock = std::move(*lock);
  } else {
    auto found = store.findSession(req.participantId);
    if (!found) return std::unexpected(found.error());
    if (!*found) {
      return badInput(store.path(), "participant \"" + req.participantId +
                                        "\" has no session to resume; run without --resume");
    }
    s.info = std::move(**found);
    s.resumed = true;
    if (s.info.source != req.source) {
      return badInput(store.path(), "participant \"" + req.participantId + "\" is " +
                                        s.info.source + ", this run is " + req.source +
                                        "; human and scripted data are never mixed");
    }
    if (!req.station.empty() && req.station != s.info.station) {
      return badUsage("--station " + req.station + ": the session of \"" + req.participantId +
                      "\" ran at station \"" + s.info.station + "\"");
    }
    if (s.info.protocolDigest != protocol.digest) {
      return badInput(protocol.file, "this is not the protocol the session of \"" +
                                         req.participantId + "\" started with (" +
                                         s.info.protocolName + ")");
    }
    if (s.info.finishedAt) {
      return badInput(store.path(), "the session of \"" + req.participantId +
                                        "\" is already complete (" + *s.info.finishedAt + ")");
    }
    auto lock = SessionLock::acquire(store.path(), s.info.sessionId, req.participantId);
    if (!lock) return std::unexpected(lock.error());
    s.lock = std::move(*lock);
    if (auto r = store.noteResumed(s.info.sessionId); !r) return std::unexpected(r.error());
  }
  auto plan = planFromJson(s.info.plan);
  if (!plan) return std::unexpected(plan.error());
  s.plan = std::move(*plan);
  auto done = store.completedTrials(s.info.sessionId);
  if (!done) return std::unexpected(done.error());
  for (const auto& t : s.plan.trials) {
    if (!std::binary_search(done->begin(), done->end(), t.index)) s.remaining.push_back(t.index);
  }
  return s;
}

Result<void> finishSession(StudyStore& store, const ActiveSession& session,
                           const std::string& feedback) {
  return store.finishSession(session.info.sessionId, feedback);
}

}  // namespace dc::study
