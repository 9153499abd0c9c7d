#include "study/data/session.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <tuple>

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

namespace {

// SQLite locks bytes from 2^30 up (the pending, reserved and shared bytes); sessions lock far
// above them, one byte each.
constexpr off_t kSessionLockBase = off_t{1} << 60;

}  // namespace

SessionLock::~SessionLock() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::shared_ptr<const SessionLock>> SessionLock::acquire(const std::string& dbPath,
                                                                std::int64_t sessionId,
                                                                const std::string& participantId) {
  if (dbPath == ":memory:") return std::shared_ptr<const SessionLock>();
  // One lock per file and session in this process; OFD locks would refuse a second one.
  using Key = std::tuple<dev_t, ino_t, std::int64_t>;
  static std::mutex mutex;
  static std::map<Key, std::weak_ptr<const SessionLock>> held;
  // Any close() of a descriptor of the file drops this process's POSIX locks on it, SQLite's
  // included: look the file up by name and open a descriptor only to keep it.
  struct stat st {};
  if (::stat(dbPath.c_str(), &st) != 0)
    return ioError(dbPath, strf("cannot lock the session: %s", std::strerror(errno)));
  const std::lock_guard guard(mutex);
  const Key key{st.st_dev, st.st_ino, sessionId};
  if (auto existing = held[key].lock()) return existing;
  const int fd = ::open(dbPath.c_str(), O_RDWR | O_CLOEXEC);  // a write lock needs it
  if (fd < 0)
    return ioError(dbPath, strf("cannot open to lock the session: %s", std::strerror(errno)));
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  fl.l_start = kSessionLockBase + static_cast<off_t>(sessionId);
  fl.l_len = 1;
  if (::fcntl(fd, F_OFD_SETLK, &fl) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EAGAIN || err == EACCES)
      return badInput(dbPath, "the session of participant \"" + participantId +
                                  "\" is being run by another process; a session runs in one "
                                  "process at a time (wait for it to end, then --resume)");
    return ioError(dbPath, strf("cannot lock the session: %s", std::strerror(err)));
  }
  std::shared_ptr<const SessionLock> lock(new SessionLock(fd));
  held[key] = lock;
  return lock;
}

Result<ActiveSession> openSession(StudyStore& store, const Protocol& protocol,
                                  const SessionRequest& req) {
  if (auto ok = checkParticipantId(req.participantId); !ok) return std::unexpected(ok.error());
  ActiveSession s;
  if (!req.resume) {
    NewSession n{req.participantId, req.source, protocol.name, protocol.digest, protocol.text,
                 req.observer,      {}};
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
