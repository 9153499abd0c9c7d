#include "study/data/study_merge.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include "study/data/protocol.h"
#include "study/data/session.h"
#include "study/data/study_store.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

namespace fs = std::filesystem;

Error dbFail(const std::string& path, const db::DbError& e) {
  return Error{ErrorCode::kDatabase, e.str(), path, 0};
}

struct SourceSession {
  std::int64_t id = 0;  // in its own file
  std::string participantId, source, enrolledAt, station, protocolName, protocolHash, startedAt;
  std::optional<std::string> finishedAt;
};

struct Source {
  std::string path;
  std::optional<StudyStore> store;
  std::vector<SourceSession> sessions;
  MergeCounts counts;
};

Result<MergeCounts> countRows(db::Database& d, const std::string& path) {
  auto st = d.prepare(
      "SELECT (SELECT count(*) FROM sessions), (SELECT count(*) FROM trials), "
      "(SELECT count(*) FROM frame_timing), (SELECT count(*) FROM feedback)");
  if (!st) return std::unexpected(dbFail(path, st.error()));
  auto row = st->step();
  if (!row) return std::unexpected(dbFail(path, row.error()));
  return MergeCounts{st->getInt64(0), st->getInt64(1), st->getInt64(2), st->getInt64(3)};
}

// Opens a file read-only and reads its sessions (schema 5: no station, hash from the text).
Result<Source> readSource(const std::string& path, const std::string& station) {
  Source s;
  s.path = path;
  StoreOptions ro;
  ro.readOnly = true;
  auto store = StudyStore::open(path, ro);
  if (!store) return std::unexpected(store.error());
  auto version = store->schemaVersion();
  if (!version) return std::unexpected(version.error());
  if (*version < 5) {
    return badInput(path, strf("study database schema version %d is too old to merge (5 or newer "
                               "needed: run any session on it with this DepthCue first)",
                               *version));
  }
  db::Database& d = store->database();
  const std::string v6 = *version >= 6 ? "s.station, s.protocol_hash" : "'', NULL";
  auto st =
      d.prepare("SELECT s.session_id, p.participant_id, p.source, p.enrolled_at, " + v6 +
                ", s.protocol_name, s.protocol_text, s.started_at, s.finished_at FROM sessions s "
                "JOIN participants p ON p.number = s.participant_number ORDER BY s.session_id");
  if (!st) return std::unexpected(dbFail(path, st.error()));
  for (;;) {
    auto row = st->step();
    if (!row) return std::unexpected(dbFail(path, row.error()));
    if (!*row) break;
    SourceSession x;
    x.id = st->getInt64(0);
    x.participantId = st->getText(1);
    x.source = st->getText(2);
    x.enrolledAt = st->getText(3);
    x.station = st->getText(4);
    x.protocolHash = st->isNull(5) ? protocolHash(st->getText(7)) : st->getText(5);
    x.protocolName = st->getText(6);
    x.startedAt = st->getText(8);
    if (!st->isNull(9)) x.finishedAt = st->getText(9);
    if (!station.empty()) {
      if (x.station.empty()) {
        x.station = station;
      } else if (x.station != station) {
        return badUsage("--station " + station + " for " + path + ": its session of \"" +
                        x.participantId + "\" already ran at station \"" + x.station + "\"");
      }
    }
    s.sessions.push_back(std::move(x));
  }
  auto counts = countRows(d, path);
  if (!counts) return std::unexpected(counts.error());
  s.counts = *counts;
  s.store = std::move(*store);
  return s;
}

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// One protocol and one session per (station, participant) key across all files.
Result<void> checkConsistent(std::span<const Source> sources, MergeReport& report) {
  const SourceSession* first = nullptr;
  const std::string* firstPath = nullptr;
  struct Seen {
    const std::string* path;
    const SourceSession* session;
  };
  std::map<std::pair<std::string, std::string>, Seen> keys;
  // The same session (participant and start time) under two station names would be copied
  // twice: once merged without a station, it keeps that.
  std::map<std::pair<std::string, std::string>, Seen> identities;
  for (const Source& src : sources) {
    for (const SourceSession& x : src.sessions) {
      if (!first) {
        first = &x;
        firstPath = &src.path;
      } else if (x.protocolHash != first->protocolHash) {
        return badInput(src.path, "holds protocol \"" + x.protocolName + "\" (hash " +
                                      x.protocolHash + ") but " + *firstPath + " holds \"" +
                                      first->protocolName + "\" (hash " + first->protocolHash +
                                      "): only sessions of one protocol are merged");
      }
      auto [same, novel] =
          identities.try_emplace({x.participantId, x.startedAt}, Seen{&src.path, &x});
      if (!novel && same->second.session->station != x.station) {
        return badInput(src.path, "the session of \"" + x.participantId + "\" (started " +
                                      x.startedAt + ") is in " + *same->second.path +
                                      " at station \"" + same->second.session->station +
                                      "\" and here at \"" + x.station +
                                      "\": give it the same --station both times");
      }
      auto [it, fresh] = keys.try_emplace({x.station, x.participantId}, Seen{&src.path, &x});
      if (fresh || it->second.session->startedAt == x.startedAt) continue;
      const std::string where =
          x.station.empty() ? "with no station named" : "at station \"" + x.station + "\"";
      const std::string fix =
          x.station.empty()
              ? "name each file's station (study merge --station NAME, once per input in "
                "order, or study run --station)"
              : "one station cannot have two sessions of one participant";
      return badInput(src.path,
                      "participant \"" + x.participantId + "\" " + where + " is also in " +
                          *it->second.path + " as another session (started " +
                          it->second.session->startedAt + ", here " + x.startedAt + "): " + fix);
    }
  }
  if (first) {
    report.protocolName = first->protocolName;
    report.protocolHash = first->protocolHash;
  }
  return {};
}

// The column names of a table, but the listed ones.
Result<std::vector<std::string>> columnsOf(db::Database& d, const std::string& table,
                                           const std::vector<std::string>& except,
                                           const std::string& path) {
  auto st = d.prepare("SELECT name FROM pragma_table_info(?)");
  if (!st) return std::unexpected(dbFail(path, st.error()));
  if (auto b = st->bindAll(table); !b) return std::unexpected(dbFail(path, b.error()));
  std::vector<std::string> out;
  for (;;) {
    auto row = st->step();
    if (!row) return std::unexpected(dbFail(path, row.error()));
    if (!*row) break;
    std::string name = st->getText(0);
    if (std::find(except.begin(), except.end(), name) == except.end())
      out.push_back(std::move(name));
  }
  return out;
}

std::string joinedNames(const std::vector<std::string>& names, const std::string& prefix = "") {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + prefix + n;
  return s;
}

std::string placeholders(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += i ? ",?" : "?";
  return s;
}

// Copies the rows of `table` of one session whose key (the session and `keyColumn`) is not
// in the output yet; a row already there must have the same `sameColumn` (empty: not checked).
Result<std::int64_t> copyRows(Source& src, db::Database& out, const std::string& outPath,
                              const std::string& table, const std::string& keyColumn,
                              const std::string& sameColumn, std::int64_t fromId, std::int64_t toId,
                              const std::string& who) {
  db::Database& in = src.store->database();
  auto cols = columnsOf(in, table, {"session_id"}, src.path);
  if (!cols) return std::unexpected(cols.error());
  auto read =
      in.prepare("SELECT " + joinedNames(*cols) + " FROM " + table + " WHERE session_id = ?" +
                 (keyColumn.empty() ? "" : " ORDER BY " + keyColumn));
  if (!read) return std::unexpected(dbFail(src.path, read.error()));
  if (auto b = read->bindAll(fromId); !b) return std::unexpected(dbFail(src.path, b.error()));
  const auto keyAt = std::find(cols->begin(), cols->end(), keyColumn) - cols->begin();
  const auto sameAt = std::find(cols->begin(), cols->end(), sameColumn) - cols->begin();
  const std::string where = keyColumn.empty() ? "" : " AND " + keyColumn + " = ?";
  auto find = out.prepare("SELECT " + (sameColumn.empty() ? std::string("1") : sameColumn) +
                          " FROM " + table + " WHERE session_id = ?" + where);
  auto write = out.prepare("INSERT INTO " + table + " (session_id, " + joinedNames(*cols) +
                           ") VALUES (" + placeholders(cols->size() + 1) + ")");
  if (!find) return std::unexpected(dbFail(outPath, find.error()));
  if (!write) return std::unexpected(dbFail(outPath, write.error()));
  std::int64_t added = 0;
  for (;;) {
    auto row = read->step();
    if (!row) return std::unexpected(dbFail(src.path, row.error()));
    if (!*row) break;
    find->reset();
    auto fb = find->bindAll(toId);
    if (fb && !keyColumn.empty()) fb = find->bindColumn(2, *read, static_cast<int>(keyAt));
    if (!fb) return std::unexpected(dbFail(outPath, fb.error()));
    auto there = find->step();
    if (!there) return std::unexpected(dbFail(outPath, there.error()));
    if (*there) {
      if (!sameColumn.empty() && find->getText(0) != read->getText(static_cast<int>(sameAt))) {
        return badInput(
            src.path,
            strf("%s row %lld of participant \"%s\" differs from the one "
                 "already in %s (%s %s, there %s)",
                 table.c_str(), static_cast<long long>(read->getInt64(static_cast<int>(keyAt))),
                 who.c_str(), outPath.c_str(), sameColumn.c_str(),
                 read->getText(static_cast<int>(sameAt)).c_str(), find->getText(0).c_str()));
      }
      continue;
    }
    write->reset();
    auto wb = write->bindAll(toId);
    for (int i = 0; wb && i < static_cast<int>(cols->size()); ++i)
      wb = write->bindColumn(i + 2, *read, i);
    if (!wb) return std::unexpected(dbFail(outPath, wb.error()));
    if (auto r = write->run(); !r) return std::unexpected(dbFail(outPath, r.error()));
    ++added;
  }
  return added;
}

// The output's session for this key, adding participant and session when it has none.
Result<std::pair<std::int64_t, bool>> outputSession(Source& src, const SourceSession& x,
                                                    db::Database& out, const std::string& outPath) {
  auto find = out.prepare(
      "SELECT s.session_id FROM sessions s JOIN participants p ON p.number = "
      "s.participant_number WHERE p.station = ? AND p.participant_id = ?");
  if (!find) return std::unexpected(dbFail(outPath, find.error()));
  if (auto b = find->bindAll(x.station, x.participantId); !b)
    return std::unexpected(dbFail(outPath, b.error()));
  auto row = find->step();
  if (!row) return std::unexpected(dbFail(outPath, row.error()));
  if (*row) {
    const std::int64_t id = find->getInt64(0);
    // A session resumed and finished at its station since the last merge.
    auto up = out.prepare(
        "UPDATE sessions SET finished_at = coalesce(finished_at, ?) WHERE session_id = ?");
    if (!up) return std::unexpected(dbFail(outPath, up.error()));
    auto b = up->bindAll(x.finishedAt, id);
    if (b) b = up->run();
    if (!b) return std::unexpected(dbFail(outPath, b.error()));
    return std::pair{id, false};
  }
  // Participant numbers are the output's own enrolment order (the plan is stored as it was).
  auto next = out.queryText("SELECT coalesce(max(number), 0) + 1 FROM participants");
  if (!next) return std::unexpected(dbFail(outPath, next.error()));
  const std::int64_t number = std::stoll(next->value_or("1"));
  auto ins = out.prepare(
      "INSERT INTO participants (number, participant_id, source, enrolled_at, station) "
      "VALUES (?,?,?,?,?)");
  if (!ins) return std::unexpected(dbFail(outPath, ins.error()));
  auto b = ins->bindAll(number, x.participantId, x.source, x.enrolledAt, x.station);
  if (b) b = ins->run();
  if (!b) return std::unexpected(dbFail(outPath, b.error()));
  const std::vector<std::string> copied{
      "protocol_name", "protocol_digest", "protocol_text", "plan",       "observer",
      "started_at",    "finished_at",     "resumed_count", "aborted_at", "aborted_count"};
  auto read = src.store->database().prepare("SELECT " + joinedNames(copied) +
                                            " FROM sessions WHERE session_id = ?");
  if (!read) return std::unexpected(dbFail(src.path, read.error()));
  auto rb = read->bindAll(x.id);
  auto rr = rb ? read->step() : db::DbResult<bool>(std::unexpected(rb.error()));
  if (!rr || !*rr) return badInput(src.path, "session vanished while it was merged");
  auto ses =
      out.prepare("INSERT INTO sessions (participant_number, station, protocol_hash, " +
                  joinedNames(copied) + ") VALUES (" + placeholders(copied.size() + 3) + ")");
  if (!ses) return std::unexpected(dbFail(outPath, ses.error()));
  auto sb = ses->bindAll(number, x.station, x.protocolHash);
  for (int i = 0; sb && i < static_cast<int>(copied.size()); ++i)
    sb = ses->bindColumn(i + 4, *read, i);
  if (sb) sb = ses->run();
  if (!sb) return std::unexpected(dbFail(outPath, sb.error()));
  return std::pair{out.lastInsertRowId(), true};
}

Result<void> copySource(Source& src, db::Database& out, const std::string& outPath,
                        MergeCounts& added) {
  for (const SourceSession& x : src.sessions) {
    auto to = outputSession(src, x, out, outPath);
    if (!to) return std::unexpected(to.error());
    added.sessions += to->second ? 1 : 0;
    const std::int64_t id = to->first;
    auto trials = copyRows(src, out, outPath, "trials", "trial_index", "completed_at", x.id, id,
                           x.participantId);
    if (!trials) return std::unexpected(trials.error());
    added.trials += *trials;
    auto frames =
        copyRows(src, out, outPath, "frame_timing", "trial_index", "", x.id, id, x.participantId);
    if (!frames) return std::unexpected(frames.error());
    added.frameTimings += *frames;
    auto fb = copyRows(src, out, outPath, "feedback", "", "", x.id, id, x.participantId);
    if (!fb) return std::unexpected(fb.error());
    added.feedback += *fb;
  }
  return {};
}

// The temporary output: removed with its -wal and -shm unless it was renamed into place.
struct TempFile {
  fs::path path;
  bool renamed = false;
  void removeAll() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      fs::remove(path.string() + suffix, ec);
  }
  ~TempFile() {
    if (!renamed) removeAll();
  }
};

Result<void> syncFile(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    return ioError(path, "cannot flush to disk");
  }
  ::close(fd);
  return {};
}

MergeCounts plus(const MergeCounts& a, const MergeCounts& b) {
  return {a.sessions + b.sessions, a.trials + b.trials, a.frameTimings + b.frameTimings,
          a.feedback + b.feedback};
}

}  // namespace

Result<MergeReport> mergeStudies(std::span<const MergeInput> inputs, const std::string& outPath) {
  if (inputs.empty()) return badUsage("study merge needs at least one input database");
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (sameFile(inputs[i].path, outPath)) {
      return badInput(outPath,
                      "--out is also an input: merge into a new file (or into an "
                      "earlier merge's output)");
    }
    for (std::size_t j = 0; j < i; ++j)
      if (sameFile(inputs[i].path, inputs[j].path))
        return badInput(inputs[i].path, "is given twice");
    if (!inputs[i].station.empty()) {
      if (auto ok = checkStationName(inputs[i].station, "--station"); !ok)
        return std::unexpected(ok.error());
    }
  }
  std::error_code ec;
  const fs::path out(outPath);
  const fs::path folder = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(folder, ec))
    return badInput(outPath, "folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(out, ec)) return badInput(outPath, "is a folder, not a database file");
  MergeReport report;
  report.outputExisted = fs::exists(out, ec);
  if (report.outputExisted && fs::exists(outPath + "-wal", ec)) {
    return badInput(outPath,
                    "is open in another process or was not closed (its -wal file "
                    "exists): merge when nothing else uses it");
  }
  // Everything is read and checked before the output is touched.
  std::vector<Source> sources;
  if (report.outputExisted) {
    auto existing = readSource(outPath, "");
    if (!existing) return std::unexpected(existing.error());
    report.before = existing->counts;
    sources.push_back(std::move(*existing));
  }
  for (const MergeInput& in : inputs) {
    auto src = readSource(in.path, in.station);
    if (!src) return std::unexpected(src.error());
    report.inputs.push_back(src->counts);
    sources.push_back(std::move(*src));
  }
  if (auto ok = checkConsistent(sources, report); !ok) return std::unexpected(ok.error());

  TempFile temp{folder / ("." + out.filename().string() + strf(".merge-%d.tmp", getpid()))};
  temp.removeAll();
  if (report.outputExisted) {
    // A consistent copy of the earlier merge to add to; the original stays as it is until
    // the rename.
    db::Database& d = sources.front().store->database();
    auto vac = d.exec("PRAGMA query_only = OFF");
    if (vac) {
      auto st = d.prepare("VACUUM INTO ?");
      vac = st ? st->bindAll(temp.path.string()) : std::unexpected(st.error());
      if (vac) vac = st->run();
    }
    if (!vac) return std::unexpected(dbFail(outPath, vac.error()));
    sources.erase(sources.begin());
  }
  {
    auto merged = StudyStore::open(temp.path.string());
    if (!merged) return std::unexpected(merged.error());
    db::Database& d = merged->database();
    const std::string tempPath = temp.path.string();
    {
      auto tx = db::Transaction::begin(d);
      if (!tx) return std::unexpected(dbFail(tempPath, tx.error()));
      for (Source& src : sources)
        if (auto ok = copySource(src, d, outPath, report.added); !ok)
          return std::unexpected(ok.error());
      if (auto c = tx->commit(); !c) return std::unexpected(dbFail(tempPath, c.error()));
    }
    auto after = countRows(d, tempPath);
    if (!after) return std::unexpected(after.error());
    report.after = *after;
    auto integrity = merged->integrityCheck();
    if (!integrity) return std::unexpected(integrity.error());
    report.integrity = *integrity;
    auto fk = d.queryText("PRAGMA foreign_key_check");
    if (!fk) return std::unexpected(dbFail(tempPath, fk.error()));
    if (report.integrity != "ok" || *fk || report.after != plus(report.before, report.added)) {
      return std::unexpected(
          Error{ErrorCode::kDatabase,
                strf("the merged file failed its checks (integrity_check: %s; %lld trials "
                     "after, %lld + %lld expected); %s was not changed",
                     report.integrity.c_str(), static_cast<long long>(report.after.trials),
                     static_cast<long long>(report.before.trials),
                     static_cast<long long>(report.added.trials), outPath.c_str()),
                tempPath, 0});
    }
  }  // closed: the WAL is checkpointed into the file and removed
  sources.clear();
  if (report.outputExisted && report.added == MergeCounts{}) return report;  // nothing new
  if (fs::exists(temp.path.string() + "-wal", ec))
    return ioError(temp.path.string(), "the merged file kept its -wal file; nothing was renamed");
  if (auto ok = syncFile(temp.path.string(), O_RDONLY); !ok) return std::unexpected(ok.error());
  fs::rename(temp.path, out, ec);
  if (ec) return ioError(outPath, "cannot replace with the merged file: " + ec.message());
  temp.renamed = true;
  if (auto ok = syncFile(folder.string(), O_RDONLY | O_DIRECTORY); !ok)
    return std::unexpected(ok.error());
  report.written = true;
  return report;
}

}  // namespace dc::study
