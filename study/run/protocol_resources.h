// The checks of a protocol that need its data (study/data cannot read volumes): every data
// set opens, with its real dims and spacing; given dims agree with the file's; voxel features
// are placed with the file's dims and lie inside the volume; every volume system's transfer
// function resolves. Run at load, before any session record exists.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "study/data/protocol.h"

namespace dc::study {

struct DatasetFacts {
  std::string id;
  std::array<std::int64_t, 3> dims{};
  std::array<double, 3> spacingMm{};
};

// Fills in voxel features' unit coordinates; returns every problem, each with the protocol's
// file and line (empty: the protocol can run). facts (optional) receives what was read.
[[nodiscard]] std::vector<Error> checkProtocolResources(Protocol& protocol,
                                                        std::vector<DatasetFacts>* facts = nullptr);

}  // namespace dc::study
