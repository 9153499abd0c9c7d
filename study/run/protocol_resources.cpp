#include "study/run/protocol_resources.h"

#include <optional>

#include "study/run/volume_source.h"
#include "viewer/stereo_options.h"
#include "viewer/two_volume_technique.h"
#include "volume/base/format.h"
#include "volume/transfer_function.h"
#include "volume/visibility_histogram.h"
#include "volume/volume_io.h"
#include "volume/volume_pair.h"

namespace dc::study {
using namespace dc::volume;
namespace {

std::string triple(const std::array<double, 3>& v) {
  return strf("[%g, %g, %g]", v[0], v[1], v[2]);
}

std::string presetList() {
  std::string s = nameList(kTissuePresetNames);
  for (const std::string& n : TransferFunction::presetNames()) s += ", " + n;
  return s;
}

bool usedBySystem(const Protocol& p, const DatasetSpec& d) {
  for (const SystemSpec& s : p.systems)
    if (s.dataset == d.id) return true;
  return false;
}

// Markups points (RAS mm) through the volume's world transform into its unit cube; a point
// outside the volume's cells is refused naming the markups file and the point's label.
void placeMarkups(const Volume& vol, DatasetSpec& d, std::vector<Error>& errors) {
  const glm::dmat4 voxelFromWorld = glm::inverse(vol.worldFromVoxel());
  for (FeaturePoint& f : d.features) {
    if (!f.rasMm) continue;
    const glm::dvec3 ras((*f.rasMm)[0], (*f.rasMm)[1], (*f.rasMm)[2]);
    const glm::dvec3 voxel(voxelFromWorld * glm::dvec4(ras, 1.0));
    const glm::dvec3 unit = vol.unitFromVoxel(voxel);
    f.unit = {unit.x, unit.y, unit.z};
    f.unitKnown = true;
    const bool inside = glm::all(glm::greaterThanEqual(unit, glm::dvec3(0.0))) &&
                        glm::all(glm::lessThanEqual(unit, glm::dvec3(1.0)));
    if (!inside) {
      const Dims& n = vol.dims();
      errors.push_back(
          Error{ErrorCode::kBadInput,
                strf("markups point \"%s\" at RAS (%g, %g, %g) mm lies outside data set \"%s\" "
                     "(voxel (%.1f, %.1f, %.1f) of dims %lld x %lld x %lld)",
                     f.id.c_str(), ras.x, ras.y, ras.z, d.id.c_str(), voxel.x, voxel.y, voxel.z,
                     static_cast<long long>(n[0]), static_cast<long long>(n[1]),
                     static_cast<long long>(n[2])),
                f.markupsFile, f.markupsLine});
    }
  }
}

// The first volume system technique on d that reads its second volume (null: none).
const TechniqueSetting* secondUser(const Protocol& p, const DatasetSpec& d) {
  for (const SystemSpec& s : p.systems)
    if (s.dataset == d.id && s.system == StudySystem::kVolume && s.volume.technique.needsSecond())
      return &s.volume.technique;
  return nullptr;
}

// The data set's second volume, when a technique reads it: it opens, overlaps the first one's
// box (different grids are resampled through the world transforms), and a visibility window
// selects some of its voxels. Errors name the second file at its protocol line.
void checkSecond(const Protocol& p, const DatasetSpec& d, const Volume& first,
                 std::vector<Error>& errors) {
  const TechniqueSetting* t = secondUser(p, d);
  if (!t || d.second.empty()) return;
  const auto fail = [&](const std::string& what) {
    errors.push_back(Error{ErrorCode::kBadInput,
                           "data set \"" + d.id + "\": second volume " + d.second + " " + what,
                           p.file, d.secondLine});
  };
  auto second = viewer::openSecondVolume(d.second, first);
  if (!second) return fail("cannot be read: " + second.error().str());
  auto pair = VolumePair::make(first, *second, d.source, d.second);
  if (!pair) return fail("does not fit the data set: " + pair.error().message);
  for (const SystemSpec& s : p.systems) {
    const VisibilitySetting& v = s.volume.technique.visibility;
    if (s.dataset != d.id || s.system != StudySystem::kVolume ||
        s.volume.technique.name != VolumeTechnique::kVisibility || !v.window)
      continue;
    const FunctionalWindow g{(*v.window)[0], (*v.window)[1], (*v.window)[2]};
    if (RoiMask::fromFunctional(*pair, g).empty()) {
      const auto r = second->valueRange();
      fail(strf("has no voxel in the visibility window [%g, %g] (its values span %g..%g)", g.lo,
                g.hi, r[0], r[1]));
    }
  }
}

// The data set opened: dims against the given ones, voxel features placed and inside.
void checkDataset(const Protocol& p, DatasetSpec& d, std::vector<Error>& errors,
                  std::vector<DatasetFacts>* facts) {
  std::optional<glm::dvec3> spacing;
  if (d.spacingMm) spacing = glm::dvec3((*d.spacingMm)[0], (*d.spacingMm)[1], (*d.spacingMm)[2]);
  auto vol = cli::openSource(d.source, spacing, d.orientation, "orientation");
  if (!vol) {
    errors.push_back(Error{ErrorCode::kBadInput,
                           "data set \"" + d.id + "\" cannot be read: " + vol.error().str(), p.file,
                           d.sourceLine});
    return;
  }
  const Dims& n = vol->dims();
  const std::array<double, 3> fileDims{static_cast<double>(n[0]), static_cast<double>(n[1]),
                                       static_cast<double>(n[2])};
  if (facts) {
    const glm::dvec3 s = vol->spacing();
    facts->push_back({d.id, {n[0], n[1], n[2]}, {s.x, s.y, s.z}});
  }
  checkSecond(p, d, *vol, errors);
  if (d.dims && *d.dims != fileDims) {
    errors.push_back(Error{ErrorCode::kBadInput,
                           "data set \"" + d.id + "\": dims " + triple(*d.dims) +
                               " given, but the file has " + triple(fileDims) +
                               " (leave dims out to use the file's)",
                           p.file, d.dimsLine});
    return;  // its voxel features were placed with the wrong dims
  }
  placeMarkups(*vol, d, errors);
  for (FeaturePoint& f : d.features) {
    if (!f.voxel) continue;
    for (int a = 0; a < 3; ++a) f.unit[a] = ((*f.voxel)[a] + 0.5) / fileDims[a];
    f.unitKnown = true;
    for (int a = 0; a < 3; ++a) {
      if (f.unit[a] > 1.0) {
        errors.push_back(Error{ErrorCode::kBadInput,
                               "feature \"" + f.id + "\" at voxel " + triple(*f.voxel) +
                                   " lies outside data set \"" + d.id + "\" of dims " +
                                   triple(fileDims),
                               p.file, f.line});
        break;
      }
    }
  }
}

}  // namespace

std::vector<Error> checkProtocolResources(Protocol& protocol, std::vector<DatasetFacts>* facts) {
  std::vector<Error> errors;
  for (DatasetSpec& d : protocol.datasets) {
    if (usedBySystem(protocol, d)) checkDataset(protocol, d, errors, facts);
  }
  for (std::size_t i = 0; i < protocol.systems.size(); ++i) {
    const SystemSpec& s = protocol.systems[i];
    const DatasetSpec* d = protocol.dataset(s.dataset);
    const TransferFunctionSetting& setting = s.volume.transferFunction;
    // A tissue preset always resolves; another name must, even for a phantom (which shows its
    // own colours), so that the protocol means what it says.
    if (s.system != StudySystem::kVolume || !d || setting.tissue) continue;
    auto tf = viewer::resolveTransferFunction(setting.nameOrPath);
    if (!tf) {
      errors.push_back(Error{
          ErrorCode::kBadInput,
          strf("systems[%zu].settings.transfer_function \"%s\" is neither a preset (%s) nor a "
               "readable transfer function file (%s)",
               i, setting.nameOrPath.c_str(), presetList().c_str(), tf.error().str().c_str()),
          protocol.file, s.volume.transferFunctionLine});
    }
  }
  return errors;
}

}  // namespace dc::study
