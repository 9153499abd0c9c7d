#include "study/data/study_schema.h"

#include <array>

namespace dc::study {
namespace {

// Version 1: participants, sessions, trials, feedback, and the trial_results view.
constexpr const char* kV1 = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (0);
CREATE TABLE participants (
  number INTEGER PRIMARY KEY,
  participant_id TEXT NOT NULL UNIQUE,
  source TEXT NOT NULL CHECK (source IN ('human', 'scripted')),
  enrolled_at TEXT NOT NULL
);
CREATE TABLE sessions (
  session_id INTEGER PRIMARY KEY,
  participant_number INTEGER NOT NULL UNIQUE REFERENCES participants (number),
  protocol_name TEXT NOT NULL,
  protocol_digest TEXT NOT NULL,
  protocol_text TEXT NOT NULL,
  plan TEXT NOT NULL,
  observer TEXT NOT NULL,
  started_at TEXT NOT NULL,
  finished_at TEXT,
  resumed_count INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE trials (
  session_id INTEGER NOT NULL REFERENCES sessions (session_id),
  trial_index INTEGER NOT NULL CHECK (trial_index >= 0),
  system TEXT NOT NULL CHECK (system IN ('xray', 'volume')),
  cue TEXT NOT NULL CHECK (cue IN ('stereo', 'motion', 'stereo_motion')),
  is_practice INTEGER NOT NULL CHECK (is_practice IN (0, 1)),
  dataset TEXT NOT NULL,
  feature TEXT NOT NULL,
  target_x REAL NOT NULL, target_y REAL NOT NULL, target_z REAL NOT NULL,
  placed_x REAL NOT NULL, placed_y REAL NOT NULL, placed_z REAL NOT NULL,
  distance REAL NOT NULL CHECK (distance >= 0),
  time_s REAL NOT NULL CHECK (time_s >= 0),
  timed_out INTEGER NOT NULL DEFAULT 0 CHECK (timed_out IN (0, 1)),
  completed_at TEXT NOT NULL,
  PRIMARY KEY (session_id, trial_index)
);
CREATE TABLE feedback (
  session_id INTEGER PRIMARY KEY REFERENCES sessions (session_id),
  comments TEXT NOT NULL,
  submitted_at TEXT NOT NULL
);
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number;
)sql";

// Version 2: per-trial frame timing, and the view extended with it (same leading columns).
constexpr const char* kV2 = R"sql(
CREATE TABLE frame_timing (
  session_id INTEGER NOT NULL,
  trial_index INTEGER NOT NULL,
  frame_count INTEGER NOT NULL CHECK (frame_count >= 0),
  dropped_frames INTEGER NOT NULL CHECK (dropped_frames >= 0),
  refresh_hz REAL NOT NULL,
  mean_interval_ms REAL,
  max_interval_ms REAL,
  intervals_ms BLOB NOT NULL,
  PRIMARY KEY (session_id, trial_index),
  FOREIGN KEY (session_id, trial_index) REFERENCES trials (session_id, trial_index)
);
DROP VIEW trial_results;
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at,
         t.dataset, t.feature, t.timed_out, f.frame_count, f.dropped_frames
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number
  LEFT JOIN frame_timing f ON f.session_id = t.session_id AND f.trial_index = t.trial_index;
)sql";

// Version 3: the target cue each trial was run with (how the participant was told which
// feature to mark); trials stored before it were told nothing but the window title: 'none'.
constexpr const char* kV3 = R"sql(
ALTER TABLE trials ADD COLUMN target_cue TEXT NOT NULL DEFAULT 'none'
  CHECK (target_cue IN ('none', 'reference', 'highlight', 'text'));
DROP VIEW trial_results;
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at,
         t.dataset, t.feature, t.timed_out, f.frame_count, f.dropped_frames, t.target_cue
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number
  LEFT JOIN frame_timing f ON f.session_id = t.session_id AND f.trial_index = t.trial_index;
)sql";

// Version 4: sessions ended early (Esc, SIGINT, SIGTERM) are marked aborted; they stay
// unfinished, so --resume continues them. trials.stimulus_wait_s: how long the participant
// waited, after the trial's turn came, for its stimulus to be ready (a window's scene switch;
// NULL where no window showed it).
constexpr const char* kV4 = R"sql(
ALTER TABLE sessions ADD COLUMN aborted_at TEXT;
ALTER TABLE sessions ADD COLUMN aborted_count INTEGER NOT NULL DEFAULT 0;
ALTER TABLE trials ADD COLUMN stimulus_wait_s REAL;
)sql";

// Version 5: the volume technique each trial was rendered with (seed 000's focus+context
// conditions) and its parameters as JSON (NULL for plain); trials before it were plain DVR.
// The names the later seeds add ('probe', 'visibility') are allowed already.
constexpr const char* kV5 = R"sql(
ALTER TABLE trials ADD COLUMN technique TEXT NOT NULL DEFAULT 'plain'
  CHECK (technique IN ('plain', 'region', 'dual', 'probe', 'visibility'));
ALTER TABLE trials ADD COLUMN technique_params TEXT;
DROP VIEW trial_results;
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at,
         t.dataset, t.feature, t.timed_out, f.frame_count, f.dropped_frames, t.target_cue,
         t.technique, t.technique_params
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number
  LEFT JOIN frame_timing f ON f.session_id = t.session_id AND f.trial_index = t.trial_index;
)sql";

// Version 6: multi-station studies. Every session keeps the station it ran at ('' where none
// was named) and the hash of its protocol's canonical content (protocolHash; NULL here, filled
// in by StudyStore::migrate from protocol_text). Participants are keyed by (station,
// participant_id), so a merged file holds two stations' "P01" apart; a station's own file
// still refuses a reused ID. The participants table is rebuilt for its new key (SQLite cannot
// drop a UNIQUE constraint), with foreign keys off around the migration as SQLite prescribes.
constexpr const char* kV6 = R"sql(
CREATE TABLE participants_v6 (
  number INTEGER PRIMARY KEY,
  participant_id TEXT NOT NULL,
  source TEXT NOT NULL CHECK (source IN ('human', 'scripted')),
  enrolled_at TEXT NOT NULL,
  station TEXT NOT NULL DEFAULT '',
  UNIQUE (station, participant_id)
);
INSERT INTO participants_v6 (number, participant_id, source, enrolled_at)
  SELECT number, participant_id, source, enrolled_at FROM participants;
DROP VIEW trial_results;
DROP TABLE participants;
ALTER TABLE participants_v6 RENAME TO participants;
ALTER TABLE sessions ADD COLUMN station TEXT NOT NULL DEFAULT '';
ALTER TABLE sessions ADD COLUMN protocol_hash TEXT;
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at,
         t.dataset, t.feature, t.timed_out, f.frame_count, f.dropped_frames, t.target_cue,
         t.technique, t.technique_params, s.station
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number
  LEFT JOIN frame_timing f ON f.session_id = t.session_id AND f.trial_index = t.trial_index;
)sql";

// Version 7: what a volume trial's stereo image was made with. eye_separation_mm: the virtual
// eye separation of the trial's stereo rig (from the parallax budget, or given), one value for
// the whole motion sequence; NULL where no stereo image was made (X-ray trials, motion-only
// cues, headless runs that draw nothing). renderer: 'raycast' (CPU ray caster, precomputed
// frames) or 'stack' (the texture stack drawn live); NULL for X-ray trials (and volume trials
// before version 7 were all 'raycast').
constexpr const char* kV7 = R"sql(
ALTER TABLE trials ADD COLUMN eye_separation_mm REAL;
ALTER TABLE trials ADD COLUMN renderer TEXT CHECK (renderer IS NULL OR renderer IN ('raycast', 'stack'));
UPDATE trials SET renderer = 'raycast' WHERE system = 'volume';
DROP VIEW trial_results;
CREATE VIEW trial_results AS
  SELECT p.participant_id, t.session_id, t.system, t.cue, t.trial_index, t.is_practice,
         t.target_x, t.target_y, t.target_z, t.placed_x, t.placed_y, t.placed_z,
         t.distance, t.time_s, p.source, t.completed_at,
         t.dataset, t.feature, t.timed_out, f.frame_count, f.dropped_frames, t.target_cue,
         t.technique, t.technique_params, s.station, t.eye_separation_mm, t.renderer
  FROM trials t
  JOIN sessions s ON s.session_id = t.session_id
  JOIN participants p ON p.number = s.participant_number
  LEFT JOIN frame_timing f ON f.session_id = t.session_id AND f.trial_index = t.trial_index;
)sql";

constexpr std::array<Migration, 7> kMigrations{
    {{1, kV1}, {2, kV2}, {3, kV3}, {4, kV4}, {5, kV5}, {6, kV6}, {7, kV7}}};

}  // namespace

std::span<const Migration> studyMigrations() {
  return kMigrations;
}

}  // namespace dc::study
