#include "study/data/session.h"

#include <algorithm>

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
